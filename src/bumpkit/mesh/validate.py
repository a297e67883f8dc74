"""The geometry rules every mesh obeys before it is drawn, wherever it comes from.

glTF and OBJ loaders, the ``tangents`` command and the built-in shapes check their
meshes here, so that the same mesh is accepted or refused, with the same message,
whichever way it came in. A mesh is refused when:

* it has no vertices or no triangles (an empty primitive: nothing to draw, and OpenGL
  cannot make an empty buffer);
* a triangle refers to a vertex that does not exist (index < 0 or >= vertex count);
* a position, normal, texture coordinate, tangent or colour is NaN or infinite;
* every triangle has zero area: ``|(p1 - p0) x (p2 - p0)| <= 1e-12 · extent²`` for all of
  them, ``extent`` the largest side of the mesh's bounding box (a mesh whose points all
  coincide or lie on one line draws nothing).

Messages are one line, ``"<file>: <where>: <problem>"``; ``where`` names the mesh (and the
primitive) in the file's own terms.
"""

from __future__ import annotations

import os

import numpy as np

from bumpkit.errors import InputError
from bumpkit.io._text import one_line, show_path
from bumpkit.i18n import N_, Text

ZERO_AREA = 1e-12
"""Relative threshold of a zero-area triangle (times the bounding box's largest side squared)."""


def _error(source, where: str, problem: str) -> InputError:
    if source is None:
        return InputError(Text(N_("{where}: {problem}"), where=one_line(where), problem=problem))
    return InputError(Text(N_("{path}: {where}: {problem}"), path=show_path(source), where=one_line(where),
                           problem=problem))


def validate_geometry(positions: np.ndarray, triangles: np.ndarray, *, attributes: dict | None = None,
                      source: str | os.PathLike[str] | None = None, where: str = "mesh",
                      vertex_numbers: np.ndarray | None = None) -> None:
    """Check vertex arrays and triangles ``(M, 3)`` against the rules of this module.

    ``attributes`` maps a name for messages (``"NORMAL"``, ``"normal"``) to a per-vertex
    array (or None); each must be finite. ``vertex_numbers`` are the vertices' numbers in
    messages (the file's own, e.g. an OBJ ``v`` counted from 1; default 0, 1, ...).
    Raises :class:`InputError` naming ``source`` and ``where``.
    """
    positions = np.asarray(positions)
    triangles = np.asarray(triangles)
    count = len(positions)
    if count == 0:
        raise _error(source, where, Text(N_("has no vertices (an empty primitive: nothing to draw)")))
    if triangles.size == 0:
        raise _error(source, where, Text(N_("has no triangles (an empty primitive: nothing to draw)")))
    low, high = int(triangles.min()), int(triangles.max())
    if low < 0 or high >= count:
        bad = low if low < 0 else high
        raise _error(source, where, Text(N_("a triangle uses vertex {bad}, but there are {count} (0..{last})"), bad=bad, count=count, last=count - 1))
    for name, values in (("position", positions), *(attributes or {}).items()):
        if values is None:
            continue
        finite = np.isfinite(values)
        if not finite.all():
            row = int(np.argmin(finite.reshape(len(values), -1).all(axis=1)))
            number = int(vertex_numbers[row]) if vertex_numbers is not None else row
            raise _error(source, where, Text(N_("{name} of vertex {number} is NaN or infinite"), name=name, number=number))
    _check_area(positions, triangles, source, where)


def _check_area(positions: np.ndarray, triangles: np.ndarray, source, where: str) -> None:
    p = positions.astype(np.float64, copy=False)
    extent = float(np.max(p.max(axis=0) - p.min(axis=0)))
    limit = ZERO_AREA * extent * extent
    # in blocks of triangles: three corner arrays of a few MiB at a time
    step = 1 << 18
    for start in range(0, len(triangles), step):
        tri = triangles[start:start + step]
        a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
        twice_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
        if np.any(twice_area > limit):
            return
    raise _error(source, where, Text(N_("all {count} triangles have zero area (nothing to draw)"), count=len(triangles)))


def validate_mesh(mesh, *, source: str | os.PathLike[str] | None = None, where: str | None = None) -> None:
    """:func:`validate_geometry` for a :class:`~bumpkit.mesh.mesh.Mesh` (all its attributes).

    ``where`` defaults to ``"mesh '<name>'"``.
    """
    attributes = {"normal": mesh.normals, "texture coordinate": mesh.uvs, "tangent": mesh.tangents,
                  "colour": mesh.colors}
    validate_geometry(mesh.positions, mesh.indices, attributes=attributes, source=source,
                      where=where or f"mesh {mesh.name!r}")
