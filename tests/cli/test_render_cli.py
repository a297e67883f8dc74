"""``bumpkit render`` end to end, and its bad-input behaviour (one line, non-zero, no file)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.cli import main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.gl
def test_render_writes_png_and_half_phase_equals_zero(tmp_path, capsys):
    outs = {}
    for t in ("0", "0.5", "0.125"):
        path = tmp_path / f"t{t}.png"
        code, out, err = run(capsys, "render", "--preset", "ggsample09-bump", "--time", t, "--size", "160x120", "-o", str(path))
        assert code == 0, err
        assert out.strip() == str(path)
        outs[t] = np.asarray(Image.open(path))
    assert outs["0"].shape == (120, 160, 4)
    # two turns per cycle: t = 0.5 is one full turn
    assert np.abs(outs["0"].astype(int) - outs["0.5"].astype(int)).max() <= 1
    assert np.abs(outs["0"].astype(int) - outs["0.125"].astype(int)).mean() > 2


@pytest.mark.gl
def test_seconds_option_is_the_ggsample09_clock(tmp_path, capsys):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert run(capsys, "render", "--seconds", "0.625", "--size", "96x72", "-o", str(a))[0] == 0
    assert run(capsys, "render", "--time", "0.125", "--size", "96x72", "-o", str(b))[0] == 0
    assert np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))


def test_list_presets(capsys):
    code, out, _ = run(capsys, "render", "--list-presets")
    assert code == 0
    names = [line.split()[0] for line in out.strip().splitlines()]
    assert {"ggsample09", "ggsample09-bump"} <= set(names)


@pytest.mark.gl
def test_user_maps_are_used_and_never_overwritten(tmp_path, capsys):
    color = tmp_path / "c.png"
    height = tmp_path / "h.png"
    Image.fromarray(np.full((32, 64, 3), (200, 30, 30), np.uint8)).save(color)
    Image.fromarray(np.zeros((32, 64), np.uint8)).save(height)
    before = color.read_bytes()
    out = tmp_path / "o.png"
    code, _, err = run(capsys, "render", "--color", str(color), "--height", str(height), "--size", "96x72", "-o", str(out))
    assert code == 0, err
    img = np.asarray(Image.open(out))
    centre = img[36, 48]
    assert centre[0] > 2 * centre[1]  # the red map shows
    code, _, err = run(capsys, "render", "--color", str(color), "--size", "96x72", "-o", str(color))
    assert code == 1 and "refusing to overwrite an input" in err
    assert color.read_bytes() == before


@pytest.mark.parametrize(
    "args, message",
    [
        (["--color", "{tmp}/missing.png"], "missing.png: colour map not found"),
        (["--height", "{tmp}/trunc.png"], "trunc.png"),
        (["--height", "{tmp}/empty.png"], "empty.png"),
        (["-o", "{tmp}/no/such/dir/out.png"], "out.png"),
    ],
)
@pytest.mark.gl
def test_bad_input_is_one_line_and_non_zero(tmp_path, capsys, args, message):
    full = tmp_path / "full.png"
    Image.fromarray((np.arange(64 * 64).reshape(64, 64) % 256).astype(np.uint8)).save(full)
    (tmp_path / "trunc.png").write_bytes(full.read_bytes()[: len(full.read_bytes()) // 2])
    (tmp_path / "empty.png").write_bytes(b"")
    before = set(tmp_path.rglob("*"))
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    code, out, err = run(capsys, "render", "--size", "64x48", *args, *([] if "-o" in args else ["-o", str(tmp_path / "out.png")]))
    assert code == 1
    assert err.count("\n") == 1 and err.startswith("bumpkit: ") and message in err, err
    assert set(tmp_path.rglob("*")) == before  # no partial output, no temp files


def test_bad_size_is_rejected(capsys):
    with pytest.raises(SystemExit) as info:
        main(["render", "--size", "0x10"])
    assert info.value.code == 2
    assert "each side must be 1..16384" in capsys.readouterr().err


@pytest.mark.parametrize("args, message", [
    (["--preset", "nope"], "unknown preset 'nope'"),            # refused by argparse
    (["--param", "bogus=1"], "no parameter 'bogus'"),           # refused once the technique is known
])
def test_a_refused_option_is_a_usage_error(tmp_path, capsys, args, message):
    try:
        code = main(["render", *args, "-o", str(tmp_path / "out.png")])
    except SystemExit as exit_:
        code = exit_.code
    assert code == 2 and message in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


@pytest.mark.gl
def test_scene_file_sets_the_same_parameters_as_the_command_line(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text('preset = "normal-map"\n[params]\nnormal_scale = 2.0\nlight_eye = [3.0, 3.0, 2.0]\n')
    a, b, c = (tmp_path / f"{n}.png" for n in "abc")
    assert run(capsys, "render", "--scene", str(scene), "--size", "96x72", "-o", str(a))[0] == 0
    assert run(capsys, "render", "--preset", "normal-map", "--set", "normal_scale=2", "--set", "light_eye=3,3,2",
               "--size", "96x72", "-o", str(b))[0] == 0
    assert np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))
    # the command line wins over the file
    assert run(capsys, "render", "--scene", str(scene), "--set", "normal_scale=0", "--size", "96x72", "-o", str(c))[0] == 0
    assert not np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(c)))


def test_scene_file_errors_are_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("bogus = 1\n")
    code, _, err = run(capsys, "render", "--scene", str(bad), "-o", str(tmp_path / "x.png"))
    assert code == 1 and "bad.toml: unknown key 'bogus'" in err and err.count("\n") == 1
    bad.write_text("preset = [\n")
    code, _, err = run(capsys, "render", "--scene", str(bad), "-o", str(tmp_path / "x.png"))
    assert code == 1 and "not valid TOML" in err


@pytest.mark.gl
def test_compare_writes_a_labelled_pair(tmp_path, capsys):
    out = tmp_path / "c.png"
    code, printed, err = run(capsys, "compare", "emboss-limits", "--size", "96x72", "-o", str(out))
    assert code == 0, err
    sheet = np.asarray(Image.open(out))
    assert sheet.shape[1] > 2 * 96
    left, right = sheet[-72:, 8:104, :3].astype(int), sheet[-72:, 112:208, :3].astype(int)
    assert np.abs(left - right).mean() > 3  # grazing vs head-on light differ


@pytest.mark.gl
def test_render_animate_writes_a_gif_of_one_cycle(tmp_path, capsys):
    out = tmp_path / "a.gif"
    code, printed, err = run(capsys, "render", "--preset", "flames", "--animate", str(out), "--fps", "4", "--size", "64x48")
    assert code == 0, err
    gif = Image.open(out)
    assert gif.n_frames == 20  # 5 s at 4 fps


@pytest.mark.gl
def test_normal_map_and_height_map_given_to_the_wrong_option(tmp_path, capsys):
    from bumpkit.maps import encode_unorm8, height_to_normal

    height = (np.add.outer(np.arange(64), np.arange(64)) % 256).astype(np.uint8)
    normal = encode_unorm8(height_to_normal(height))
    hpath, npath = tmp_path / "h.png", tmp_path / "n.png"
    Image.fromarray(height).save(hpath)
    Image.fromarray(normal[..., :3]).save(npath)
    code, _, err = run(capsys, "render", "--height", str(npath), "-o", str(tmp_path / "o.png"))
    assert code == 1 and "looks like a normal map" in err and "--normal" in err
    code, _, err = run(capsys, "render", "--normal", str(hpath), "-o", str(tmp_path / "o.png"))
    assert code == 1 and "height map rather than a normal map" in err
    out = tmp_path / "ok.png"
    code, _, err = run(capsys, "render", "--preset", "normal-map", "--normal", str(npath), "--size", "64x48", "-o", str(out))
    assert code == 0, err


def test_map_kind_detection():
    from bumpkit.io.map_kinds import looks_like_height_map, looks_like_normal_map

    flat = np.zeros((8, 8, 3)) + [0.5, 0.5, 1.0]
    grey = np.repeat(np.linspace(0, 1, 64).reshape(8, 8, 1), 3, axis=2)
    assert looks_like_normal_map(flat) and not looks_like_height_map(flat)
    assert looks_like_height_map(grey) and not looks_like_normal_map(grey)
    photo = np.random.default_rng(0).random((8, 8, 3))
    assert not looks_like_normal_map(photo) and not looks_like_height_map(photo)


@pytest.mark.gl
def test_compare_reports_the_dot3_cube_error_falling_with_size(tmp_path, capsys):
    means = []
    for size in (2, 16, 128):
        code, printed, err = run(capsys, "compare", "dot3", "dot3", "--set-a", f"cube_size={size}", "--set-b", "dot3_light=alu",
                                 "--size", "96x72", "-o", str(tmp_path / f"d{size}.png"))
        assert code == 0, err
        line = printed.strip().splitlines()[-1]
        assert line.startswith("difference (A vs B")
        means.append(float(line.split("mean ")[1].split("/255")[0]))
    assert means[0] > means[1] > means[2]


@pytest.mark.gl
def test_colour_map_without_alpha_is_opaque_with_a_note(tmp_path, capsys):
    color = tmp_path / "rgb.png"
    Image.fromarray(np.full((16, 16, 3), 200, np.uint8)).save(color)
    code, _, err = run(capsys, "render", "--preset", "cutout", "--color", str(color), "--size", "64x48", "-o", str(tmp_path / "o.png"))
    assert code == 0
    assert "rgb.png has no alpha channel" in err


@pytest.mark.parametrize("baked, setting, noted", [
    ("up", None, False), ("down", None, True), ("down", "normal_y=down", False), ("up", "normal_y=down", True),
])
def test_a_normal_map_read_with_the_wrong_y_convention_gets_a_note(tmp_path, capsys, baked, setting, noted):
    from bumpkit.maps import encode_unorm8, normal_from_height
    from bumpkit.scenes.library import material

    path = tmp_path / f"bricks-{baked}.png"
    Image.fromarray(encode_unorm8(normal_from_height(material("bricks").height, y=baked))[..., :3]).save(path)
    args = ["render", "--preset", "normal-map", "--normal", str(path), "--size", "64x48", "-o", str(tmp_path / "o.png")]
    if setting:
        args += ["--set", setting]
    code, _, err = run(capsys, *args)
    assert code == 0
    assert ("add --set normal_y=" in err) == noted, err
    if noted:
        assert len(err.strip().splitlines()) == 1 and str(path) in err


@pytest.mark.gl
def test_a_one_texel_height_map_renders_as_bake_takes_it(tmp_path, capsys):
    """1x1 is the one minimum of render and bake: a flat map, so every technique draws the
    surface as with a constant height map of any size (the normal-map family used to fail)."""
    one, flat = tmp_path / "one.png", tmp_path / "flat.png"
    Image.fromarray(np.full((1, 1), 90, np.uint8)).save(one)
    Image.fromarray(np.full((8, 8), 90, np.uint8)).save(flat)
    for technique in ("ggsample09-bump", "normal-map"):
        a, b = tmp_path / f"{technique}-1.png", tmp_path / f"{technique}-8.png"
        for src, out in ((one, a), (flat, b)):
            code, _, err = run(capsys, "render", "--technique", technique, "--height", str(src), "--size", "64x48",
                               "-o", str(out))
            assert code == 0, err
        assert np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b))), technique


def test_a_pipe_given_as_a_map_is_named_as_a_pipe(tmp_path, capsys):
    """``--height <(cat h.png)`` is a pipe, not a corrupt PNG; refused before it is opened
    (a named pipe without a writer would block)."""
    import os

    fifo = tmp_path / "h.png"
    os.mkfifo(fifo)
    code, _, err = run(capsys, "render", "--height", str(fifo), "-o", str(tmp_path / "o.png"))
    assert code == 1 and err.count("\n") == 1
    assert err.startswith(f"bumpkit: {fifo}: height map is a pipe, not a file") and "save it to a file first" in err


@pytest.mark.gl
def test_the_renderer_refuses_a_bad_time_before_drawing(renderer):
    from bumpkit.errors import InputError
    from bumpkit.render import ggsample09_scene

    scene = ggsample09_scene()
    renderer.render(scene, "phong", 0.25)
    before = renderer.read()
    for phase in (-1.0, float("nan"), "abc"):
        with pytest.raises(InputError, match=r"^time .*: must be a finite number >= 0$"):
            renderer.render(scene, "phong", phase)
        with pytest.raises(InputError, match=r"^time .*: must be a finite number >= 0$"):
            renderer.draw_technique(scene, "phong", phase)
    assert np.array_equal(renderer.read(), before)  # nothing was drawn
