"""The geometry rules: the same defect is refused with the same words whatever brings it in
(an OBJ file, a glTF file, the ``tangents`` command, a built-in shape), on one line naming
the file, the mesh and the primitive."""

from __future__ import annotations

import re

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.mesh import load_model, plane
from bumpkit.mesh.gltf_document import GltfDocument
from bumpkit.mesh.gltf_tangents import add_tangents
from bumpkit.mesh.validate import validate_geometry
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

NAN, INF = float("nan"), float("inf")

# (defect, positions, normals, triangles, the rule's words)
DEFECTS = {
    "nan position": (np.array([[-1, -1, 0], [1, -1, 0], [NAN, 1, 0], [-1, 1, 0]]), QUAD_NORMALS, QUAD_INDICES,
                     r"position of vertex {v2} is NaN or infinite"),
    "infinite position": (np.array([[-1, -1, 0], [INF, -1, 0], [1, 1, 0], [-1, 1, 0]]), QUAD_NORMALS, QUAD_INDICES,
                          r"position of vertex {v1} is NaN or infinite"),
    "infinite normal": (QUAD_POSITIONS, np.array([[0, 0, 1], [0, 0, 1], [0, 0, 1], [0, INF, 1]]), QUAD_INDICES,
                        r"(normal|NORMAL) of vertex {v3} is NaN or infinite"),
    "zero area only": (np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]]), QUAD_NORMALS, QUAD_INDICES,
                       r"all 2 triangles have zero area \(nothing to draw\)"),
    "one point": (np.zeros((4, 3)), QUAD_NORMALS, QUAD_INDICES, r"all 2 triangles have zero area"),
}


def obj_text(positions, normals, triangles) -> str:
    lines = [f"v {' '.join(repr(float(c)) for c in p)}" for p in positions]
    lines += [f"vn {' '.join(repr(float(c)) for c in n)}" for n in normals]
    lines += ["o Quad"] + [f"f {' '.join(f'{i + 1}//{i + 1}' for i in tri)}" for tri in np.reshape(triangles, (-1, 3))]
    return "\n".join(lines) + "\n"


def gltf_file(tmp_path, positions, normals, triangles, name="Quad"):
    b = GltfBuilder()
    b.node(mesh=b.mesh({"POSITION": np.asarray(positions, np.float32), "NORMAL": np.asarray(normals, np.float32),
                        "TEXCOORD_0": QUAD_UVS}, indices=np.asarray(triangles, np.uint16).reshape(-1), name=name))
    return b.write_glb(tmp_path / "q.glb")


def one_line_error(excinfo, *patterns):
    text = str(excinfo.value)
    assert "\n" not in text
    for pattern in patterns:
        assert re.search(pattern, text), (pattern, text)


@pytest.mark.parametrize("defect", DEFECTS)
def test_obj_and_gltf_and_tangents_refuse_alike(tmp_path, defect):
    positions, normals, triangles, words = DEFECTS[defect]
    obj = tmp_path / "q.obj"
    obj.write_text(obj_text(positions, normals, triangles))
    with pytest.raises(InputError) as got:
        load_model(obj)
    # OBJ numbers vertices as its v statements do, from 1
    one_line_error(got, r"q\.obj: mesh 'Quad': ", words.format(v1=2, v2=3, v3=4))
    glb = gltf_file(tmp_path, positions, normals, triangles)
    with pytest.raises(InputError) as got:
        load_model(glb)
    one_line_error(got, r"q\.glb: mesh 'Quad' primitive 0: ", words.format(v1=1, v2=2, v3=3))
    with pytest.raises(InputError) as got:
        add_tangents(GltfDocument(glb))
    one_line_error(got, r"q\.glb: mesh 'Quad' primitive 0: ", words.format(v1=1, v2=2, v3=3))


@pytest.mark.parametrize("mode", [4, 5, 6])
def test_an_empty_primitive_is_refused_by_the_loader_and_the_tangents_command(tmp_path, mode):
    b = GltfBuilder()
    empty = b.accessor(np.zeros(0, np.uint16), view=b.view(b"\0\0"), count=0)
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                       indices=empty, mode=mode, name="Hollow"))
    glb = b.write_glb(tmp_path / "e.glb")
    for call in (lambda: load_model(glb), lambda: add_tangents(GltfDocument(glb))):
        with pytest.raises(InputError) as got:
            call()
        one_line_error(got, r"e\.glb: mesh 'Hollow' primitive 0: has no triangles \(an empty primitive")


def test_a_strip_of_repeated_vertices_only_has_no_triangles(tmp_path):
    glb = gltf_file(tmp_path, QUAD_POSITIONS, QUAD_NORMALS, [0, 0, 1, 1, 2, 2])
    doc = GltfDocument(glb)
    doc.gltf.meshes[0].primitives[0].mode = 5
    doc.json["meshes"][0]["primitives"][0]["mode"] = 5
    with pytest.raises(InputError, match=r"mesh 'Quad' primitive 0: has no triangles"):
        add_tangents(doc)


def test_out_of_range_indices_name_the_accessor_in_both_glTF_readers(tmp_path):
    b = GltfBuilder()
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                       indices=np.array([0, 1, 7], np.uint16), name="Far"))
    glb = b.write_glb(tmp_path / "far.glb")
    message = r"far\.glb: mesh 'Far' primitive 0: index 7 \(accessor 3\) is out of range, the primitive has 4 vertices"
    with pytest.raises(InputError, match=message):
        load_model(glb)
    with pytest.raises(InputError, match=message):
        add_tangents(GltfDocument(glb))


def test_the_second_primitive_is_named(tmp_path):
    b = GltfBuilder()
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS}, indices=QUAD_INDICES, name="Two"))
    bad = {"attributes": {"POSITION": b.accessor(np.full((4, 3), NAN, np.float32)),
                          "NORMAL": b.accessor(QUAD_NORMALS)}, "indices": b.accessor(QUAD_INDICES)}
    b.json["meshes"][0]["primitives"].append(bad)
    with pytest.raises(InputError, match=r"two\.glb: mesh 'Two' primitive 1: position of vertex 0 is NaN"):
        load_model(b.write_glb(tmp_path / "two.glb"))


def test_a_node_matrix_that_is_not_finite_is_refused(tmp_path):
    b = GltfBuilder()
    mesh = b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS}, indices=QUAD_INDICES)
    b.node(mesh=mesh, scale=[1.0, 1e309, 1.0])  # JSON 1e309 reads as infinity
    path = tmp_path / "s.gltf"
    b.write_gltf(path)
    path.write_text(path.read_text().replace("Infinity", "1e309"))
    with pytest.raises(InputError, match=r"s\.gltf: node 0: scale holds NaN or infinite values"):
        load_model(path)


def test_the_built_in_shapes_follow_the_same_rules():
    with pytest.raises(InputError, match=r"mesh 'plane-1x1': all 2 triangles have zero area"):
        plane(size=(0.0, 2.0))
    with pytest.raises(InputError, match=r"mesh 'plane-1x1': position of vertex 0 is NaN or infinite"):
        plane(size=(NAN, 2.0))
    plane(size=(2.0, 2.0))  # the ordinary shape passes


def test_a_sliver_among_good_triangles_is_kept():
    # only meshes whose every triangle has zero area are refused
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], float)
    validate_geometry(positions, np.array([[0, 1, 2], [0, 1, 3]]))
    with pytest.raises(InputError, match="all 1 triangles have zero area"):
        validate_geometry(positions, np.array([[0, 1, 3]]))


def test_a_degenerate_triangle_is_judged_relative_to_the_mesh_size():
    # a perfectly good triangle a millionth of a unit across is not zero area
    tiny = np.array([[0, 0, 0], [1e-6, 0, 0], [0, 1e-6, 0]])
    validate_geometry(tiny, np.array([[0, 1, 2]]))
