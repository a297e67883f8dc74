"""A glTF primitive's triangles: the one index reader for the loader and the tangents command.

A primitive is drawn as TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN (POINTS and lines are
refused); its vertex list is its ``indices`` accessor (unsigned integer scalars, each
below the primitive's vertex count) or, without one, ``0 .. count - 1``. TRIANGLES need a
whole number of triangles. Every problem is one line naming the file, the mesh and the
primitive (and the accessor at fault).
"""

from __future__ import annotations

import numpy as np

from bumpkit.i18n import N_, Text

MODE_NAMES = {0: "POINTS", 1: "LINES", 2: "LINE_LOOP", 3: "LINE_STRIP", 4: "TRIANGLES", 5: "TRIANGLE_STRIP",
              6: "TRIANGLE_FAN"}
TRIANGLE_MODES = (4, 5, 6)


def primitive_where(mesh_name: str | None, mesh_index: int, primitive: int) -> str:
    """``"mesh 'Name' primitive k"`` (``'mesh i'`` for an unnamed mesh), for messages."""
    return f"mesh {(mesh_name or f'mesh {mesh_index}')!r} primitive {primitive}"


def check_mode(doc, mode, where: str) -> int:
    """The primitive's mode (default TRIANGLES); an error for anything but triangles."""
    mode = 4 if mode is None else mode
    if not isinstance(mode, int) or mode not in TRIANGLE_MODES:
        name = MODE_NAMES.get(mode) if isinstance(mode, int) else None
        raise doc.error(Text(N_("{where} is drawn as {mode}: bumpkit draws triangles only (TRIANGLES, TRIANGLE_STRIP, "
                                "TRIANGLE_FAN)"), where=where, mode=name or f"mode {mode!r}"))
    return mode


def primitive_triangles(doc, indices, mode, count: int, where: str) -> np.ndarray:
    """Triangles ``(K, 3)`` int64 of a primitive with ``count`` vertices.

    ``doc`` is the :class:`~bumpkit.mesh.gltf_document.GltfDocument`, ``indices`` the
    primitive's index accessor (or None), ``mode`` its mode (None: TRIANGLES).
    """
    mode = check_mode(doc, mode, where)
    if indices is not None:
        raw = doc.read_accessor(indices, as_float=False)
        if raw.dtype.kind != "u" or raw.shape[1] != 1:
            raise doc.error(Text(N_("{where}: indices (accessor {indices}) must be unsigned integer scalars"),
                                 where=where, indices=indices))
        vertex_list = raw.reshape(-1).astype(np.int64)
        if vertex_list.size and vertex_list.max() >= count:
            raise doc.error(Text(N_("{where}: index {index} (accessor {indices}) is out of range, the primitive has {count} "
                                    "vertices"),
                             where=where, index=int(vertex_list.max()), indices=indices, count=count))
    else:
        vertex_list = np.arange(count, dtype=np.int64)
    if mode == 4 and len(vertex_list) % 3:
        raise doc.error(Text(N_("{where}: {count} indices is not a whole number of triangles"),
                             where=where, count=len(vertex_list)))
    return triangulate(vertex_list, mode)


def triangulate(vertex_list: np.ndarray, mode: int) -> np.ndarray:
    """Triangles (K, 3) from an index list drawn as TRIANGLES, TRIANGLE_STRIP or FAN.

    Strip triangle i is ``(v_i, v_{i+1}, v_{i+2})`` for even i and ``(v_{i+1}, v_i, v_{i+2})``
    for odd i (keeping the winding); fan triangle i is ``(v_{i+1}, v_{i+2}, v_0)``.
    Triangles with a repeated vertex (strip restarts) are dropped.
    """
    if mode == 4:
        return vertex_list.reshape(-1, 3)
    n = len(vertex_list) - 2
    if n <= 0:
        return np.zeros((0, 3), dtype=np.int64)
    i = np.arange(n)
    if mode == 5:
        odd = i % 2 == 1
        tri = np.stack([vertex_list[i + odd], vertex_list[i + 1 - odd], vertex_list[i + 2]], axis=1)
    else:
        tri = np.stack([vertex_list[i + 1], vertex_list[i + 2], np.full(n, vertex_list[0])], axis=1)
    repeated = (tri[:, 0] == tri[:, 1]) | (tri[:, 1] == tri[:, 2]) | (tri[:, 0] == tri[:, 2])
    return tri[~repeated]
