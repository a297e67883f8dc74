"""``--map KIND=FILE`` (the ``map_files`` scene option): every material map kind
(bumpkit.map_kinds.MAP_KINDS) is read from a file, its samples reach the texture its sampler
reads, ``--color/--height/--normal`` are its short forms, and a kind the technique drawn
does not read is refused in one line."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit import scenes
from bumpkit.errors import InputError
from bumpkit.io import write_png
from bumpkit.map_kinds import MAP_KINDS, MATERIAL_KINDS
from bumpkit.scenes.applies import NotApplicable
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

TECHNIQUES = {"color": "phong", "height": "height-bump", "normal": "normal-map", "specular": "specular-map",
              "gloss": "gloss-map", "decal": "decal"}
"""A technique that reads each kind on a built-in stage; the glTF kinds are read by a model's material."""


def _samples(kind) -> np.ndarray:
    """8-bit samples of a 4 x 4 file for the kind: grey for one-channel kinds, bluish unit-ish
    vectors for normals, else varied RGBA."""
    rng = np.random.default_rng(kind.unit)
    if kind.channels == (1,):
        return rng.integers(0, 256, (4, 4)).astype(np.uint8)
    if kind.name == "normal":
        rgb = np.stack([rng.integers(100, 156, (4, 4)), rng.integers(100, 156, (4, 4)), np.full((4, 4), 250)], axis=2)
        return rgb.astype(np.uint8)
    return rng.integers(0, 256, (4, 4, 4)).astype(np.uint8)


def _model(tmp_path):
    """A quad whose material has a metallic-roughness, occlusion and emission texture, and a
    clearcoat and a sheen colour texture (the packed layer maps)."""
    b = GltfBuilder()
    tex = b.texture(b.png_image(np.full((2, 2, 3), 128, np.uint8)))
    layers = {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatTexture": {"index": tex}},
              "KHR_materials_sheen": {"sheenColorFactor": [1.0, 1.0, 1.0], "sheenColorTexture": {"index": tex}}}
    b.json["extensionsUsed"] = list(layers)
    material = b.material(name="m", pbrMetallicRoughness={"metallicRoughnessTexture": {"index": tex}},
                          occlusionTexture={"index": tex}, emissiveTexture={"index": tex}, emissiveFactor=[1, 1, 1],
                          extensions=layers)
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                       indices=QUAD_INDICES, material=material))
    return b.write_glb(tmp_path / "m.glb")


def _texels(tex) -> np.ndarray:
    """The texels, (H, W, C); a 2D array's layers stacked top to bottom, as its file holds them."""
    dtype = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}[tex.dtype]
    w, h, *layers = tex.size
    return np.frombuffer(tex.read(), dtype).reshape(h * (layers or [1])[0], w, tex.components).astype(np.float64)


@pytest.mark.parametrize("kind", MATERIAL_KINDS, ids=lambda k: k.name)
def test_every_material_kind_is_read_from_a_file_and_its_samples_reach_its_texture(renderer, tmp_path, kind):
    samples = _samples(kind)
    path = write_png(tmp_path / f"{kind.name}.png", samples)
    where = {"technique": TECHNIQUES[kind.name]} if kind.name in TECHNIQUES else {"mesh": str(_model(tmp_path))}
    built = scenes.request(map_files={kind.name: path}, **where).build()
    maps = built.scene.maps
    assert path.name in maps.name
    tex = renderer.textures_for(maps, nz=built.scene.nz, normal_format="rgba8").get(kind.sampler)
    texels = _texels(tex)
    want = samples.astype(np.float64)
    want = want[..., None] if want.ndim == 2 else want
    if kind.name == "normal":  # 0.5 n + 0.5 of n = 2 c / 255 - 1: the file's RGB again
        texels, want = texels[..., :3], want[..., :3]
    elif tex.dtype != "f1":  # float texels: the samples / full scale
        want = want / 255.0
    np.testing.assert_allclose(texels, want, atol=1e-3 if tex.dtype == "f2" else 1e-6, err_msg=kind.name)
    assert kind.sampler in built.technique.samplers
    if kind.layers:  # each layer a block of the file's rows
        assert tex.size == (4, 4 // len(kind.layers), len(kind.layers))


@pytest.mark.parametrize("kind", [k for k in MATERIAL_KINDS if k.layers], ids=lambda k: k.name)
def test_a_2d_array_kinds_file_needs_a_height_its_layers_divide(tmp_path, kind):
    path = write_png(tmp_path / f"{kind.name}.png", np.zeros((3, 4, 4), np.uint8))
    with pytest.raises(InputError, match=rf"^{tmp_path / kind.name}\.png: a map of 2 layers stacked top to bottom "
                                         r"needs a height that is a multiple of 2, not 3$"):
        scenes.request(map_files={kind.name: path}, mesh=str(_model(tmp_path))).build()


@pytest.mark.parametrize("kind", ["color", "height", "normal"])
def test_the_short_forms_are_the_map_option(tmp_path, kind):
    path = write_png(tmp_path / f"{kind}.png", _samples(MAP_KINDS[kind]))
    short = scenes.request(technique="normal-map", **{kind: path}).build().scene.maps
    long = scenes.request(technique="normal-map", map_files={kind: path}).build().scene.maps
    assert short.name == long.name
    for name in ("color", "height", "normal"):
        a, b = short.array(name), long.array(name)
        assert (a is None and b is None) or np.array_equal(a, b), name


def test_a_kind_the_technique_does_not_read_is_refused(tmp_path):
    path = write_png(tmp_path / "s.png", _samples(MAP_KINDS["specular"]))
    with pytest.raises(NotApplicable, match=r"^map specular=.*s\.png \(--map\): phong reads no specular map "
                                            r"\(it reads color\); draw it with a technique that does$"):
        scenes.request(technique="phong", map_files={"specular": path}).build()


@pytest.mark.parametrize("maps,message", [
    ({"sheen": "s.png"}, r"^map sheen=s\.png: 'sheen' is no map kind; choose from color, normal, specular, "),
    ([("gloss", "a.png"), ("gloss", "b.png")], r"^map gloss=b\.png: the gloss map is given twice \(a\.png before\)$"),
    ("s.png", r"^map 's\.png': must be KIND=FILE pairs"),
])
def test_a_bad_map_option_is_one_line_naming_it(maps, message):
    with pytest.raises(InputError, match=message):
        scenes.request(map_files=maps)


def test_a_kind_given_by_both_forms_is_refused(tmp_path):
    twice = r"^map color=b\.png: the color map is given twice \(also as color=.*, --color on the command line\); give it once$"
    with pytest.raises(InputError, match=twice):
        scenes.request(color="a.png", map_files={"color": "b.png"})


@pytest.mark.parametrize("argv", [["--map", "normal=a.png", "--map", "normal=b.png"],
                                  ["--normal", "a.png", "--map", "normal=b.png"]])
def test_a_map_given_twice_on_the_command_line_is_a_usage_error(argv, capsys, tmp_path):
    """Every way of giving one kind twice is refused as argparse refuses a bad option:
    exit status 2, one line, before any file is read (a.png and b.png do not exist)."""
    from bumpkit.cli import main

    assert main(["render", "--technique", "normal-map", *argv, "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the normal map is given twice" in err


def test_the_command_line_takes_map_pairs(tmp_path, capsys, gl_context):
    from bumpkit.cli import main
    from bumpkit.io import read_image

    path = write_png(tmp_path / "s.png", np.full((4, 4, 3), 10, np.uint8))
    outs = []
    for argv in ([], ["--map", f"specular={path}"]):
        out = tmp_path / f"o{len(outs)}.png"
        assert main(["render", "--technique", "specular-map", *argv, "--size", "48x36", "-o", str(out)]) == 0
        outs.append(read_image(out))
    assert np.abs(outs[0] - outs[1]).max() > 0.05  # a dark specular map takes the highlight away
    assert main(["render", "--technique", "phong", "--map", f"specular={path}", "-o", str(tmp_path / "x.png")]) == 2
    assert "phong reads no specular map" in capsys.readouterr().err
