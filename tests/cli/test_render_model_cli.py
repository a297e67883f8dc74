"""``bumpkit render --mesh MODEL --set NAME=VALUE``: a setting is checked against the
techniques the model's materials are drawn with, and goes to those that have it.

The model: two quads side by side, the left one MASK (the cutout technique, with
alpha_threshold) over a texture whose alpha runs 0 -> 1 from left to right, the right one
BLEND at a constant alpha 0.5 (the alpha-blend family, no alpha_threshold)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.cli import build_parser, main
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

SIZE = "240x120"
HEAD_ON = ("--view", "0,0")  # the quads face the camera: the checks measure them face to face
BACKGROUND = np.array([255, 255, 255, 0])


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def two_quads(tmp_path):
    b = GltfBuilder()
    ramp = np.empty((4, 256, 4), np.uint8)
    ramp[..., :3] = (200, 80, 40)
    ramp[..., 3] = np.arange(256)
    half = np.broadcast_to(np.uint8([40, 90, 200, 128]), (4, 4, 4)).copy()
    clamp = {"wrapS": 33071, "wrapT": 33071}
    for name, pixels, mode, x in (("Cut", ramp, {"alphaMode": "MASK", "alphaCutoff": 0.5}, -1.2),
                                  ("Glass", half, {"alphaMode": "BLEND"}, 1.2)):
        texture = b.texture(b.png_image(pixels, uri="data"), sampler=clamp)
        material = b.material(name=name, pbrMetallicRoughness={"baseColorTexture": {"index": texture},
                                                               "metallicFactor": 0.0}, **mode)
        mesh = b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                      indices=QUAD_INDICES, material=material)
        b.node(mesh=mesh, translation=[x, 0.0, 0.0])
    return b.write_gltf(tmp_path / "pair.gltf", embed=True)


def render(capsys, tmp_path, *settings, name="out.png"):
    out = tmp_path / name
    code, stdout, err = run(capsys, "render", "--mesh", two_quads(tmp_path), "--size", SIZE, "-o", out, *HEAD_ON, *settings)
    assert code == 0, err
    assert stdout.strip() == str(out)
    return np.asarray(Image.open(out))


def visible_columns(image, half: str) -> int:
    """Columns of one half of the picture where the quad is drawn (differs from the background)."""
    width = image.shape[1] // 2
    part = image[:, :width] if half == "left" else image[:, width:]
    return int(np.any(np.any(part != BACKGROUND, axis=2), axis=0).sum())


@pytest.mark.parametrize("threshold", [0.3, 0.5, 0.8])
def test_set_reaches_the_materials_that_have_the_parameter(tmp_path, capsys, threshold):
    default = render(capsys, tmp_path, name="default.png")
    image = render(capsys, tmp_path, "--set", f"alpha_threshold={threshold}")
    # the cutout keeps 1 - threshold of the ramp quad; the glass quad (fully drawn) gives the width
    width = visible_columns(image, "right")
    assert visible_columns(image, "left") / width == pytest.approx(1 - threshold, abs=0.03)
    # the blended quad has no alpha_threshold: its pixels are exactly as without the setting
    right = slice(image.shape[1] // 2, None)
    np.testing.assert_array_equal(image[:, right], default[:, right])


def test_a_shared_parameter_reaches_every_material(tmp_path, capsys):
    default = render(capsys, tmp_path, name="default.png")
    dim = render(capsys, tmp_path, "--set", "light_intensity=0.6", name="dim.png")  # the pbr core's light
    middle = dim.shape[0] // 2
    for column in (dim.shape[1] * 3 // 8, dim.shape[1] * 5 // 8):  # the kept part of the cutout, the glass
        assert dim[middle, column, :3].astype(int).sum() < default[middle, column, :3].astype(int).sum() - 40


@pytest.mark.parametrize("setting, message", [
    ("bogus=1", "--set bogus: none of the techniques the model is drawn with has this parameter"),
    ("normal_scale=2", "--set normal_scale: none of the techniques"),
    ("alpha_threshold=5", "parameter alpha_threshold=5 is outside 0..1"),
    ("alpha_threshold=x", "is not a number"),
])
def test_a_setting_no_material_takes_is_one_line(tmp_path, capsys, setting, message):
    model = two_quads(tmp_path)
    before = set(tmp_path.iterdir())
    code, out, err = run(capsys, "render", "--mesh", model, "--size", SIZE, "-o", tmp_path / "out.png", "--set", setting)
    assert code == 2 and out == ""  # an option refused: a usage error
    assert err.count("\n") == 1 and err.startswith("bumpkit: ") and message in err, err
    if "none of" in message:
        # it names the techniques the model is drawn with and their parameters (the base
        # colour factor is a uniform of every material)
        assert "material:Cut: base_color_factor, alpha_threshold" in err and "material:Glass: base_color_factor;" in err
        assert "all of them: " in err and "kshi" in err and "pair.gltf" in err
        assert "ggsample09" not in err  # not the default preset's technique
    assert set(tmp_path.iterdir()) == before  # nothing written


def test_scene_file_params_take_the_same_path(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text("[params]\nalpha_threshold = 0.3\n")
    from_file = render(capsys, tmp_path, "--scene", scene, name="file.png")
    from_option = render(capsys, tmp_path, "--set", "alpha_threshold=0.3", name="option.png")
    np.testing.assert_array_equal(from_file, from_option)
    scene.write_text("[params]\nbogus = 1\n")
    code, _, err = run(capsys, "render", "--mesh", two_quads(tmp_path), "--scene", scene, "--size", SIZE, *HEAD_ON,
                       "-o", tmp_path / "bad.png")
    assert code == 1 and "--set bogus: none of the techniques" in err


def test_technique_option_draws_the_first_mesh_and_settings_follow_it(tmp_path, capsys):
    """--technique replaces the first mesh's technique: a setting only it has is taken."""
    image = render(capsys, tmp_path, "--technique", "cutout", "--set", "alpha_threshold=0.3", name="t.png")
    width = visible_columns(image, "right")
    assert visible_columns(image, "left") / width == pytest.approx(0.7, abs=0.03)
    code, _, err = run(capsys, "render", "--mesh", two_quads(tmp_path), "--technique", "phong", "--size", SIZE, *HEAD_ON,
                       "-o", tmp_path / "p.png", "--set", "cube_size=8")
    # techniques grouped by parameters; phong drawn on the MASK material keeps its cutout
    assert code == 2 and "(phong: base_color_factor, alpha_threshold; material:Glass: base_color_factor;" in err


def test_viewer_checks_settings_against_the_technique_it_draws(tmp_path):
    """The viewer shows a model's geometry with the chosen technique (not its materials):
    --set is checked against that technique, through the same one-line error."""
    from bumpkit.commands.view import view_options
    from bumpkit.errors import InputError

    model = str(two_quads(tmp_path))
    with pytest.raises(InputError, match="technique ggsample09-bump has no parameter 'alpha_threshold'"):
        view_options(build_parser().parse_args(["view", "--mesh", model, "--set", "alpha_threshold=0.3"]))
    opts = view_options(build_parser().parse_args(["view", "--mesh", model, "--technique", "cutout",
                                                   "--set", "alpha_threshold=0.3"]))
    assert opts.left == ("cutout", {"alpha_threshold": 0.3}) and opts.mesh == model


MIRROR = __import__("pathlib").Path(__file__).resolve().parents[1] / "data" / "conformance" / "NormalTangentMirrorTest" / "NormalTangentMirrorTest.glb"


@pytest.mark.parametrize("options, noted", [
    (("--technique", "dot3"), True),                                # Lambert alone on a metal, glTF core
    (("--technique", "dot3", "--lighting", "blinn-phong"), False),  # the lecture's core lights the base colour
    (("--technique", "normal-map"), False),                         # a technique with the specular lobe
    ((), False),                                                    # the file's own materials
])
def test_a_lambert_only_technique_on_a_metal_says_why_it_is_black(tmp_path, capsys, options, noted):
    """NormalTangentMirrorTest (tests/data/conformance, CC-BY 4.0) is a metal: Dot3 shades
    with the diffuse term alone, which a metal lacks under the glTF core."""
    out = tmp_path / "m.png"
    code, _, err = run(capsys, "render", "--mesh", MIRROR, "--size", "160x120", "-o", out, *options)
    assert code == 0 and out.is_file()
    assert ("reflects no diffuse light" in err) == noted, err
    if noted:
        assert str(MIRROR) in err and "--lighting blinn-phong" in err and len(err.strip().splitlines()) == 1


MULTI_UV = __import__("pathlib").Path(__file__).resolve().parents[1] / "data" / "conformance" / "MultiUVTest" / "MultiUVTest.glb"


@pytest.mark.parametrize("technique, placement", [
    ("pom", ("height_scale=0.1",)),                          # the default bias -0.05: h = 0.5 lies on the polygon
    ("relief", ("height_scale=0.08", "height_bias=-0.02")),
    ("parallax", ("height_bias=-0.03",)),
    ("displacement", ("displacement_bias=-0.1",)),
])
def test_without_heights_every_placement_draws_the_material_as_it_is(tmp_path, capsys, technique, placement):
    """MultiUVTest (tests/data/conformance, CC-BY 4.0) has no heights: the flat field lies on
    the polygon for the placement --set gives (height_scale h + height_bias = 0), so the
    picture is the default placement's; it used to be placed for the defaults only."""
    pictures = []
    for settings in ((), placement):
        out = tmp_path / f"{technique}-{len(settings)}.png"
        code, _, err = run(capsys, "render", "--mesh", MULTI_UV, "--technique", technique, "--size", "160x120", "-o", out,
                           *[a for s in settings for a in ("--set", s)])
        assert code == 0, err
        pictures.append(np.asarray(Image.open(out)).astype(int))
    diff = np.abs(pictures[0] - pictures[1]).max(axis=-1)
    assert diff.max() <= 8 and (diff > 2).mean() < 0.002, (diff.max(), (diff > 2).mean())  # float rounding of uv + 0
    assert (pictures[0][..., 3] > 0).mean() > 0.1  # the model is in the picture
