"""OBJ + MTL: geometry, the vt flip, triangulation, and the lecture's material maps."""

import numpy as np
import pytest
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.mesh import ensure_tangents, load_model

QUAD = """\
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
"""


def write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


def png(folder, name, pixels):
    Image.fromarray(np.asarray(pixels, np.uint8)).save(folder / name)


def test_vt_is_flipped_to_top_down(tmp_path):
    mesh = load_model(write(tmp_path, "q.obj", QUAD + "f 1/1/1 2/2/1 3/3/1 4/4/1\n")).meshes[0][0]
    # OBJ's v = 0 is the bottom of the image: the vertex at (-1, -1) with vt (0, 0) gets t = 1
    by_position = {tuple(p): tuple(uv) for p, uv in zip(mesh.positions.tolist(), mesh.uvs.tolist())}
    assert by_position[(-1.0, -1.0, 0.0)] == (0.0, 1.0)
    assert by_position[(-1.0, 1.0, 0.0)] == (0.0, 0.0)
    # an upright quad gets the upright tangent frame
    tangents = ensure_tangents(mesh, source="q.obj").tangents
    np.testing.assert_allclose(tangents, np.tile([1, 0, 0, 1], (4, 1)), atol=1e-7)


def test_polygon_fan_and_negative_indices(tmp_path):
    text = QUAD + "v 0 2 0\nf -5 -4 -3 -1 -2\n"
    mesh = load_model(write(tmp_path, "p.obj", text)).meshes[0][0]
    assert mesh.triangle_count == 3 and mesh.vertex_count == 5
    order = [tuple(mesh.positions[i]) for i in mesh.indices.reshape(-1)]
    v = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (0, 2, 0), (-1, 1, 0)]
    assert order == [v[0], v[1], v[2], v[0], v[2], v[3], v[0], v[3], v[4]]
    assert not mesh.has_uvs
    with pytest.raises(InputError, match=r"p\.obj: mesh 'p' has no texture coordinates \(no vt"):
        ensure_tangents(mesh, source=tmp_path / "p.obj")


def test_corner_forms_share_vertices(tmp_path):
    text = QUAD + "f 1//1 2//1 3//1\nf 1/1 3/3 4/4\n"
    mesh = load_model(write(tmp_path, "c.obj", text)).meshes[0][0]
    # (v, vt, vn) differ between the two faces, so no vertex is shared
    assert mesh.vertex_count == 6 and mesh.triangle_count == 2
    np.testing.assert_allclose(mesh.normals, np.tile([0, 0, 1], (6, 1)), atol=1e-7)


def test_missing_normals_follow_smoothing_groups(tmp_path):
    # two faces folded along x = 0 at 90 degrees
    text = "v -1 0 1\nv 0 0 0\nv 0 1 0\nv -1 1 1\nv 1 0 1\nv 1 1 1\n"
    folded = text + "s 1\nf 1 2 3 4\nf 2 5 6 3\n"
    smooth = load_model(write(tmp_path, "s.obj", folded)).meshes[0][0]
    assert smooth.vertex_count == 6
    shared = np.nonzero(np.all(smooth.positions == [0, 0, 0], axis=1))[0]
    np.testing.assert_allclose(smooth.normals[shared[0]], [0, 0, 1], atol=1e-6)  # the two faces averaged
    flat = load_model(write(tmp_path, "f.obj", text + "s off\nf 1 2 3 4\nf 2 5 6 3\n")).meshes[0][0]
    assert flat.vertex_count == 8  # the fold's vertices split, each face flat
    r = np.sqrt(0.5)
    normals = {tuple(np.round(n, 6)) for n in flat.normals.tolist()}
    assert normals == {(round(r, 6), 0.0, round(r, 6)), (-round(r, 6), 0.0, round(r, 6))}


def test_usemtl_splits_meshes_and_mtl_maps_land_on_the_lecture_fields(tmp_path):
    png(tmp_path, "kd.png", np.full((4, 4, 4), [200, 100, 50, 128]))
    png(tmp_path, "ks.png", np.full((4, 4), 90))
    png(tmp_path, "ns.png", np.full((4, 4, 3), [255, 0, 0]))
    png(tmp_path, "height.png", np.tile(np.arange(4, dtype=np.uint8) * 60, (4, 1)))
    normal = np.zeros((4, 4, 3), np.uint8)
    normal[...] = [128, 128, 255]
    normal[1, 1] = [200, 128, 220]
    png(tmp_path, "normal.png", normal)
    write(tmp_path, "m.mtl", """\
# the lecture's material maps
newmtl brick
Kd 0.8 0.4 0.2
Ks 0.3 0.3 0.3
Ns 25
Tr 0.25
map_Kd kd.png
map_Ks ks.png
map_Ns -imfchan r ns.png
map_d kd.png
bump -bm 0.5 height.png
disp height.png

newmtl tile
Kd 0.5
d 1
map_Bump -bm 2 normal.png
map_Kd -clamp on kd.png
""")
    text = "mtllib m.mtl\no wall\n" + QUAD + "usemtl brick\nf 1/1/1 2/2/1 3/3/1\nusemtl tile\nf 1/1/1 3/3/1 4/4/1\n"
    model = load_model(write(tmp_path, "m.obj", text))
    assert [m.name for m, _ in model.meshes] == ["wall/brick", "wall/tile"]
    brick, tile = model.material_of(0), model.material_of(1)
    assert brick.base_color == (0.8, 0.4, 0.2, 0.75) and brick.specular == (0.3, 0.3, 0.3)
    assert brick.shininess == 25.0 and brick.alpha_mode == "MASK"  # an alpha map is a cutout
    assert brick.base_color_texture.srgb and brick.base_color_texture.image.shape == (4, 4, 4)
    np.testing.assert_array_equal(brick.specular_texture.image[..., 0], 90)  # 8-bit samples
    np.testing.assert_array_equal(brick.gloss_texture.image[..., 0], 255)  # -imfchan r
    np.testing.assert_array_equal(brick.alpha_texture.image[..., 0], 128)  # map_d: the alpha channel
    assert brick.bump_texture.image.shape == (4, 4, 1) and brick.bump_scale == 0.5
    np.testing.assert_allclose(brick.bump_texture.single()[0], np.arange(4) * 60 / 255)
    assert brick.displacement_texture is not None and brick.normal_texture is None
    # a bump map that is a normal map becomes the normal texture, with -bm as its scale
    assert tile.normal_texture is not None and tile.normal_scale == 2.0 and tile.bump_texture is None
    assert tile.base_color == (0.5, 0.5, 0.5, 1.0) and tile.alpha_mode == "OPAQUE"
    assert tile.base_color_texture.wrap_s == "clamp"
    # defaults where the MTL is silent: the lecture's K_spec and K_shi
    assert tile.specular == (0.4, 0.4, 0.4) and tile.shininess == 40.0


def test_d_below_one_blends(tmp_path):
    write(tmp_path, "g.mtl", "newmtl glass\nKd 1 1 1\nd 0.3\n")
    model = load_model(write(tmp_path, "g.obj", "mtllib g.mtl\n" + QUAD + "usemtl glass\nf 1 2 3\n"))
    assert model.materials[0].alpha_mode == "BLEND" and model.materials[0].alpha == pytest.approx(0.3)


def test_missing_texture_names_texture_and_material(tmp_path):
    write(tmp_path, "t.mtl", "newmtl rusty\nmap_Kd textures\\rust.png\n")
    with pytest.raises(InputError, match=r"t\.mtl:2: material 'rusty': map_kd texture 'textures/rust\.png' not found"):
        load_model(write(tmp_path, "t.obj", "mtllib t.mtl\n" + QUAD + "usemtl rusty\nf 1 2 3\n"))


def test_bad_obj_input(tmp_path):
    with pytest.raises(InputError, match=r"a\.obj:10: face vertex index 7 is out of range \(4 defined so far\)"):
        load_model(write(tmp_path, "a.obj", QUAD + "f 1 2 7\n"))
    with pytest.raises(InputError, match=r"b\.obj:10: a face needs at least 3 corners"):
        load_model(write(tmp_path, "b.obj", QUAD + "f 1 2\n"))
    with pytest.raises(InputError, match=r"c\.obj:1: v with a value that is not a number"):
        load_model(write(tmp_path, "c.obj", "v 1 x 2\n"))
    with pytest.raises(InputError, match=r"d\.obj: no faces"):
        load_model(write(tmp_path, "d.obj", QUAD + "l 1 2\n"))
    with pytest.raises(InputError, match=r"missing\.mtl: material library not found"):
        load_model(write(tmp_path, "e.obj", "mtllib missing.mtl\n" + QUAD + "f 1 2 3\n"))
    write(tmp_path, "f.mtl", "newmtl one\n")
    with pytest.raises(InputError, match=r"f\.obj:11: material 'two' is not defined"):
        load_model(write(tmp_path, "f.obj", "mtllib f.mtl\n" + QUAD + "usemtl two\nf 1 2 3\n"))


def test_obj_without_material_uses_the_default(tmp_path):
    model = load_model(write(tmp_path, "n.obj", QUAD + "f 1/1/1 2/2/1 3/3/1\n"))
    assert model.materials[0].name == "OBJ default material"
    assert model.materials[0].base_color == (0.6, 0.6, 0.6, 1.0)
