"""Wavefront OBJ (with its MTL libraries) to a :class:`Model`.

Read: ``v`` (extra colour values ignored), ``vt``, ``vn``, ``f`` with ``v``, ``v/vt``,
``v//vn`` or ``v/vt/vn`` corners and negative (relative) indices, polygons triangulated as
a fan from their first corner, ``usemtl``, ``mtllib``, ``o``, ``g`` and ``s``. Points and
lines (``p``, ``l``) and free-form geometry are skipped. Each (name, material) pair becomes
one mesh, the name being the latest ``o`` or ``g`` (else the file's stem); each distinct
(v, vt, vn) corner becomes one vertex.

OBJ's ``vt`` has v up (v = 0 at the bottom of the image); bumpkit's t is 0 at the top, so
``t = 1 - v``. Corners without ``vn`` get normals from the faces: averaged over the faces
of their smoothing group (``s 1``, ``s 2``, ...) around the vertex, weighted by area; with
smoothing off (``s off`` / ``s 0``, the default) each face is flat. A mesh whose corners
have no ``vt`` has ``has_uvs = False``. OBJ has no scene graph: positions are world space.

Untrusted files: ``mtllib`` libraries (and the textures they name) must lie under the OBJ
file's folder unless ``allow_external_files`` is given (:mod:`bumpkit.mesh.external_files`);
each mesh passes :func:`~bumpkit.mesh.validate.validate_geometry`; the file is read line by
line into flat arrays, and the memory the statements read so far will need is checked
against the budget (:mod:`bumpkit.budget`) as they grow.
"""

from __future__ import annotations

import os
from array import array
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from bumpkit.budget import check_memory
from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.io._text import cannot_read, show_path
from bumpkit.io.image_files import input_error
from bumpkit.mesh.external_files import contained_path
from bumpkit.mesh.mesh import Mesh
from bumpkit.mesh.model import MaterialDesc, Model
from bumpkit.mesh.mtl import load_mtl
from bumpkit.mesh.validate import validate_geometry

DEFAULT_MATERIAL_NAME = "OBJ default material"
BUILD_COPIES = 4
"""Building the meshes holds the parsed numbers about this many times over (numpy
copies, triangle corner tables, the sort that finds distinct corners)."""
_CHECK_EVERY = 4096  # statements between two memory checks


class _Faces:
    """Corners of every face as flat int64 arrays, plus per-face attributes."""

    def __init__(self):
        self.v = array("q")
        self.vt = array("q")
        self.vn = array("q")
        self.sizes = array("q")
        self.group = array("q")      # index into the (object, material) list
        self.smoothing = array("q")
        self.lines = array("q")

    def nbytes(self) -> int:
        return 8 * (3 * len(self.v) + 4 * len(self.sizes))


def _lines(file: Path) -> Iterator[str]:
    """The file's lines, decoded as UTF-8 (bad bytes replaced), read as they are used."""
    try:
        with open(file, encoding="utf-8", errors="replace") as stream:
            yield from stream
    except FileNotFoundError:
        raise input_error(file, Text(N_("file not found"))) from None
    except IsADirectoryError:
        raise input_error(file, Text(N_("is a folder, not a file"))) from None
    except OSError as exc:
        raise cannot_read(file, exc) from None


def _floats(values: array, width: int) -> np.ndarray:
    return np.frombuffer(values, dtype=np.float64).reshape(-1, width) if len(values) else np.zeros((0, width))


def _ints(values: array) -> np.ndarray:
    return np.frombuffer(values, dtype=np.int64) if len(values) else np.zeros(0, dtype=np.int64)


def load_obj(path: str | os.PathLike[str], *, allow_external_files: bool = False) -> Model:
    """Read an OBJ file and the MTL libraries it names.

    ``allow_external_files`` lets ``mtllib`` and texture paths lead outside the OBJ
    file's folder (refused by default).

    Raises
    ------
    InputError
        ``"<file>:<line>: ..."`` for a malformed statement or an index out of range;
        a missing material library or texture (naming the texture and material); a
        library or texture outside the folder; no faces; a mesh the geometry rules
        refuse (:mod:`bumpkit.mesh.validate`); more than the memory budget.
    """
    file = Path(path)
    positions = array("d")
    texcoords = array("d")
    normals = array("d")
    faces = _Faces()
    smoothing_ids: dict[int, int] = {}
    libraries: dict[str, MaterialDesc] = {}
    groups: list[tuple[str, str | None]] = []
    group_index: dict[tuple[str, str | None], int] = {}
    obj_name = file.stem
    material: str | None = None
    smoothing = 0

    def fail(number: int, message: str) -> InputError:
        return input_error(f"{file}:{number}", message)

    def numbers(number: int, parts: list[str], least: int, keyword: str) -> list[float]:
        try:
            values = [float(p) for p in parts]
        except ValueError:
            raise fail(number, Text(N_("{keyword} with a value that is not a number: {values}"), keyword=keyword,
                                        values=repr(" ".join(parts)))) from None
        if len(values) < least:
            raise fail(number, Text(N_("{keyword} needs at least {least} numbers, got {count}"),
                                    keyword=keyword, least=least,
                                    count=len(values)))
        return values

    def resolve(number: int, text: str, count: int, what: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise fail(number, Text(N_("face {what} index {text} is not an integer"),
                                    what=what, text=repr(text))) from None
        index = value - 1 if value > 0 else count + value
        if value == 0 or not 0 <= index < count:
            raise fail(number, Text(N_("face {what} index {value} is out of range ({count} defined so far)"), what=what,
                                    value=value, count=count))
        return index

    def check_growth() -> None:
        stored = 8 * (len(positions) + len(texcoords) + len(normals)) + faces.nbytes()
        check_memory(file, stored * BUILD_COPIES, Text(N_("reading this OBJ file ({value} vertices and {count} face "
                                                            "corners so far)"), value=len(positions) // 3, count=len(faces.v)))

    for number, raw in enumerate(_lines(file), start=1):
        if number % _CHECK_EVERY == 0:
            check_growth()
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        keyword = parts[0]
        if keyword == "v":
            positions.extend(numbers(number, parts[1:], 3, "v")[:3])
        elif keyword == "vt":
            uv = numbers(number, parts[1:], 1, "vt")
            texcoords.extend([uv[0], uv[1] if len(uv) > 1 else 0.0])
        elif keyword == "vn":
            normals.extend(numbers(number, parts[1:], 3, "vn")[:3])
        elif keyword == "f":
            corners = parts[1:]
            if len(corners) < 3:
                raise fail(number, Text(N_("a face needs at least 3 corners, got {count}"), count=len(corners)))
            key = (obj_name, material)
            if key not in group_index:
                group_index[key] = len(groups)
                groups.append(key)
            for corner in corners:
                fields = corner.split("/")
                if len(fields) > 3:
                    raise fail(number, Text(N_("face corner {corner} is not v, v/vt, v//vn or v/vt/vn"),
                                            corner=repr(corner)))
                faces.v.append(resolve(number, fields[0], len(positions) // 3, Text(N_("vertex"))))
                faces.vt.append(resolve(number, fields[1], len(texcoords) // 2, Text(N_("texture coordinate")))
                                if len(fields) > 1 and fields[1] else -1)
                faces.vn.append(resolve(number, fields[2], len(normals) // 3, Text(N_("normal")))
                                if len(fields) > 2 and fields[2] else -1)
            faces.sizes.append(len(corners))
            faces.group.append(group_index[key])
            faces.smoothing.append(smoothing)
            faces.lines.append(number)
        elif keyword == "usemtl":
            material = " ".join(parts[1:]) or None
            if material is not None and libraries and material not in libraries:
                raise fail(number, Text(N_("material {material} is not defined in the material libraries"),
                                        material=repr(material)))
        elif keyword == "mtllib":
            for name in _library_names(line):
                library = contained_path(file.parent, name, owner=f"{show_path(file)}:{number}", what="mtllib",
                                         allow=allow_external_files)
                libraries.update(load_mtl(library, root=file.parent, allow_external_files=allow_external_files))
        elif keyword in ("o", "g"):
            obj_name = " ".join(parts[1:]) or file.stem
        elif keyword == "s":
            value = parts[1].lower() if len(parts) > 1 else "off"
            # groups numbered 1, 2, ... in order of appearance: any number in the file is fine
            group = int(value) if value.isdigit() else 1
            smoothing = 0 if value == "off" or group == 0 else smoothing_ids.setdefault(group, len(smoothing_ids) + 1)
    if not faces.sizes:
        raise input_error(file, Text(N_("no faces (f statements) in the file")))
    for name, mat in groups:
        if mat is not None and mat not in libraries:
            raise input_error(file, Text(N_("material {material} is used but no material library defines it"),
                                         material=repr(mat)))
    check_growth()
    return _build_model(file, _floats(positions, 3), _floats(texcoords, 2), _floats(normals, 3), faces, groups,
                        libraries)


def _library_names(line: str) -> list[str]:
    """``mtllib a.mtl b.mtl``; a single name with spaces is taken whole when it ends in .mtl."""
    rest = line.split(None, 1)[1] if len(line.split(None, 1)) > 1 else ""
    names = rest.split()
    if len(names) > 1 and not all(n.lower().endswith(".mtl") for n in names) and rest.lower().endswith(".mtl"):
        return [rest.replace("\\", "/")]
    return [n.replace("\\", "/") for n in names]


def _build_model(file: Path, positions, texcoords, normals, faces: _Faces, groups, libraries) -> Model:
    sizes = _ints(faces.sizes)
    starts = np.cumsum(sizes) - sizes
    v = _ints(faces.v)
    vt = _ints(faces.vt)
    vn = _ints(faces.vn)

    # fan triangulation: polygon corners (0, i, i + 1) for i = 1 .. size - 2
    fans = sizes - 2
    face_of_tri = np.repeat(np.arange(len(sizes)), fans)
    step = np.arange(fans.sum()) - np.repeat(np.cumsum(fans) - fans, fans)
    first = starts[face_of_tri]
    tri_corners = np.stack([first, first + step + 1, first + step + 2], axis=1)

    with np.errstate(invalid="ignore", over="ignore"):  # non-finite input is refused below, per mesh
        vn = _fill_missing_normals(positions, v, vn, normals, tri_corners, face_of_tri, faces)
    all_normals = np.concatenate([normals, vn.generated]) if len(vn.generated) else normals

    materials: list[MaterialDesc] = []
    material_slot: dict[str | None, int] = {}
    meshes: list[tuple[Mesh, int]] = []
    tri_group = _ints(faces.group)[face_of_tri]
    for g, (obj_name, mat_name) in enumerate(groups):
        tris = tri_corners[tri_group == g]
        if not len(tris):
            continue
        several = sum(1 for other, _ in groups if other == obj_name) > 1
        name = f"{obj_name}/{mat_name or 'default'}" if several else obj_name
        corner_ids = tris.reshape(-1)
        keys = np.stack([v[corner_ids], vt[corner_ids], vn.index[corner_ids]], axis=1)
        unique, inverse = np.unique(keys, axis=0, return_inverse=True)
        has_uvs = bool(np.all(unique[:, 1] >= 0))
        uv = np.zeros((len(unique), 2), dtype=np.float64)
        known = unique[:, 1] >= 0
        uv[known, 0] = texcoords[unique[known, 1], 0]
        uv[known, 1] = 1.0 - texcoords[unique[known, 1], 1]
        n = all_normals[unique[:, 2]]
        triangles = inverse.reshape(-1, 3)
        # messages number vertices as the file does (its v statements, counted from 1)
        validate_geometry(positions[unique[:, 0]], triangles, source=file, where=f"mesh {name!r}",
                          attributes={"texture coordinate": uv, "normal": n}, vertex_numbers=unique[:, 0] + 1)
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
        if mat_name not in material_slot:
            material_slot[mat_name] = len(materials)
            materials.append(libraries[mat_name] if mat_name is not None else MaterialDesc(name=DEFAULT_MATERIAL_NAME))
        mesh = Mesh(positions=positions[unique[:, 0]].astype(np.float32), normals=n.astype(np.float32),
                    uvs=uv.astype(np.float32), indices=triangles.astype(np.uint32), name=name,
                    has_uvs=has_uvs)
        meshes.append((mesh, material_slot[mat_name]))
    return Model(meshes=meshes, materials=materials, source=file)


class _NormalIndex:
    def __init__(self, index: np.ndarray, generated: np.ndarray):
        self.index = index
        self.generated = generated


def _fill_missing_normals(positions, v, vn, normals, tri_corners, face_of_tri, faces: _Faces) -> _NormalIndex:
    """Normals for corners without ``vn``: area-weighted over the smoothing group around
    the vertex, or the face's own normal with smoothing off. Generated normals are
    appended after the file's, and ``index`` points each corner at its normal."""
    missing = vn < 0
    if not missing.any():
        return _NormalIndex(vn, np.zeros((0, 3)))
    p = positions[v[tri_corners]]
    tri_normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])  # length = 2 x area
    corner_face = np.repeat(np.arange(len(faces.sizes)), _ints(faces.sizes))
    face_normal = np.zeros((len(faces.sizes), 3))
    np.add.at(face_normal, face_of_tri, tri_normal)
    smoothing = _ints(faces.smoothing)[corner_face]
    # a smoothing key per corner: (vertex, group) when smoothed, (face) when flat
    flat = smoothing == 0
    key = np.where(flat, -1 - corner_face, v * (int(smoothing.max()) + 1) + smoothing)
    wanted = np.nonzero(missing)[0]
    unique_key, key_of = np.unique(key[wanted], return_inverse=True)
    sums = np.zeros((len(unique_key), 3))
    # each missing corner adds its face's normal to its key (flat keys hold one face)
    np.add.at(sums, key_of.reshape(-1), face_normal[corner_face[wanted]])
    length = np.linalg.norm(sums, axis=1, keepdims=True)
    sums = np.where(length > 0, sums / np.where(length > 0, length, 1), [0.0, 0.0, 1.0])
    index = vn.copy()
    index[wanted] = len(normals) + key_of.reshape(-1)
    return _NormalIndex(index, sums)
