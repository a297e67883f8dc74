"""``bumpkit.scenes``: scenes by keywords, the same as the command line's, without it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpkit import scenes
from bumpkit.errors import InputError

CONFORMANCE = Path(__file__).parent.parent / "data" / "conformance"
MODEL = CONFORMANCE / "NormalTangentTest" / "NormalTangentTest.glb"
SIZE = (96, 72)


def covered(image: np.ndarray) -> float:
    return float((image[..., 3] > 0).mean())


def test_importing_the_api_imports_no_numpy():
    import subprocess
    import sys

    code = "import sys, bumpkit.scenes; sys.exit('numpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


def test_a_preset_gives_its_technique_values_phase_and_stage():
    from bumpkit.techniques import get_preset

    built = scenes.build(preset="pom-shadows")
    preset = get_preset("pom-shadows")
    assert built.technique.name == preset.technique and built.params == dict(preset.params)
    assert built.phase == preset.phase and built.name == "pom-shadows" and built.model is None
    assert built.scene.maps.name == scenes.surface_maps(preset.material).name


def test_the_keywords_override_the_preset_piece_by_piece():
    built = scenes.build(preset="pom-shadows", technique="relief", material="planet", mesh="sphere-low",
                         params={"height_scale": 0.08}, time=0.25, nz=4, normal_format="rgba16f")
    assert built.technique.name == "relief" and built.params == {"height_scale": 0.08}  # another technique: none of the preset's
    assert built.scene.maps is scenes.surface_maps("planet") and built.phase == 0.25
    assert (built.scene.nz, built.scene.normal_format) == (4.0, "rgba16f")


@pytest.mark.parametrize("keywords, message", [
    ({"preset": "nope"}, "unknown preset 'nope'"),
    ({"material": 3}, "unknown built-in material 3"),
    ({"mesh": "cube.stl"}, "unknown stage 'cube.stl'; .*or a model file"),
    ({"time": 1, "seconds": 2}, "give time or seconds, not both"),
    ({"view": "30"}, "view '30' is not AZIMUTH,ELEVATION"),
    ({"fov": 200}, "field of view 200 must be between 0 and 180"),
    ({"background": "grey"}, "background 'grey': choose from color, env"),
    ({"mesh": "missing.glb"}, "missing.glb: model file not found"),
])
def test_bad_choices_are_one_line_input_errors(keywords, message):
    with pytest.raises(InputError, match=message) as err:
        scenes.request(**keywords)
    assert "\n" not in str(err.value) and not isinstance(err.value, scenes.ParameterError)


def test_parameters_are_checked_once_when_given_texture_options_too():
    """A cube map size that is not a power of two is refused by the request, before any GL."""
    with pytest.raises(scenes.ParameterError, match="parameter cube_size=3 is not a power of two"):
        scenes.request(preset="dot3", params={"cube_size": 3})
    with pytest.raises(scenes.ParameterError, match="technique phong has no parameter 'cube_size'"):
        scenes.request(preset="phong", params=[("cube_size", 4)])
    binding = scenes.request(preset="dot3", params={"cube_size": 8}).technique.bind({"cube_size": 8})
    assert binding.texture_options["normalize_cube"] == {"cube_size": 8.0}
    assert binding.values == {"cube_size": 8.0} and not binding.writes_data


def test_a_scene_file_fills_what_the_keywords_leave(tmp_path):
    scene = tmp_path / "wall.toml"
    scene.write_text('preset = "pom-shadows"\nmaterial = "planet"\ntime = 0.25\nview = [30, 10]\nfov = 40\n'
                     'environment = "none"\nbackground = "color"\n[params]\nheight_scale = 0.07\nshadow = "hard"\n'
                     'lighting = "pbr"\n',
                     encoding="utf-8")
    built = scenes.build(scene_file=scene, params={"shadow": "off"})
    assert built.technique.name == "pom" and built.params["height_scale"] == 0.07 and built.params["shadow"] == "off"
    assert built.phase == 0.25 and built.scene.environment is None and built.scene.background == "color"
    same = scenes.build(preset="pom-shadows", material="planet", time=0.25, view=(30, 10), fov=40, environment="none",
                        params={"height_scale": 0.07, "shadow": "off", "lighting": "pbr"})
    assert built.scene.camera == same.scene.camera and built.params == same.params
    assert built.scene.camera != scenes.build(preset="pom-shadows").scene.camera  # the view moved it


@pytest.mark.parametrize("text, message", [
    ('view = "30,95"', "wall.toml: view '30,95': the elevation must be within -90..90 degrees"),
    ("distance = -2", "wall.toml: distance -2 must be positive"),
    ("camera = 1.5", "wall.toml: camera 1.5: must be a whole number >= 0"),
    ("background = 1", "wall.toml: background 1: choose from color, env"),
    ("environment = []", "wall.toml: environment \\[\\]: must be a name"),
    ("[params]\nheight_scale = 9", "wall.toml: parameter height_scale=9 is outside"),
])
def test_a_scene_files_camera_and_look_keys_are_checked_as_the_options_are(tmp_path, text, message):
    scene = tmp_path / "wall.toml"
    scene.write_text('preset = "pom-shadows"\n' + text + "\n", encoding="utf-8")
    with pytest.raises(InputError, match=message) as err:
        scenes.request(scene_file=scene)
    assert not isinstance(err.value, scenes.ParameterError)  # the file's, not the caller's


def test_a_material_changes_the_picture_and_its_maps_show(renderer):
    renderer.resize(SIZE)
    planet = scenes.build(preset="phong").render(renderer)
    bricks = scenes.build(preset="phong", material="bricks")
    assert bricks.scene.maps.name == scenes.surface_maps("bricks").name
    image = bricks.render(renderer)
    assert covered(image) > 0.2 and np.abs(image.astype(int) - planet).mean() > 5


def test_a_gltf_model_is_drawn_with_its_materials(renderer):
    renderer.resize(SIZE)
    built = scenes.build(mesh=MODEL, aspect=SIZE[0] / SIZE[1])
    assert built.model == MODEL and built.name == "NormalTangentTest"
    assert built.technique.name.startswith("material:") and built.params["lighting"] == "pbr"
    image = built.render(renderer)
    assert covered(image) > 0.05 and np.isfinite(image).all()
    with pytest.raises(scenes.ParameterError, match="none of the techniques the model is drawn with has"):
        scenes.build(mesh=MODEL, params={"cube_size": 8})


def test_the_api_and_the_command_line_draw_the_same_picture(renderer, tmp_path, capsys):
    from bumpkit.cli import main

    out = tmp_path / "cli.png"
    argv = ["render", "--preset", "pom-shadows", "--material", "planet", "--set", "height_scale=0.07",
            "--view", "20,10", "--size", f"{SIZE[0]}x{SIZE[1]}", "-o", str(out)]
    assert main(argv) == 0, capsys.readouterr().err
    renderer.resize(SIZE)
    image = scenes.build(preset="pom-shadows", material="planet", params={"height_scale": 0.07}, view="20,10",
                         aspect=SIZE[0] / SIZE[1]).render(renderer)
    np.testing.assert_array_equal(np.asarray(Image.open(out)), image)


def test_a_sampler_without_a_unit_is_an_error_not_a_read_of_unit_0(renderer):
    """A program of bumpkit's declaring a sampler the unit table lacks is refused when drawn;
    a student's program (Renderer.draw) reads unit 0 as the original program would."""
    from bumpkit.errors import ShaderCompileError

    vertex = "#version 410 core\nin vec4 pv;\nuniform mat4 mc;\nvoid main() { gl_Position = mc * pv; }\n"
    fragment = ("#version 410 core\nuniform sampler2D mystery_map;\nout vec4 fc;\n"
                "void main() { fc = texture(mystery_map, vec2(0.5)); }\n")
    program = renderer.ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    scene = scenes.build(preset="phong").scene
    try:
        with pytest.raises(ShaderCompileError, match="the program declares the sampler 'mystery_map', which has no texture unit"):
            renderer.draw_data(program, scene, 0.0)
        renderer.draw(program, scene, 0.0)  # the student's path: unit 0, the colour map
        assert renderer.read()[..., 3].max() > 0
    finally:
        renderer.forget(program)
        program.release()


def test_a_scene_files_camera_and_look_keys_are_the_options(tmp_path, capsys):
    """``view``, ``fov``, ``distance``, ``environment`` and ``background`` in a scene file draw
    what the options of the same names draw."""
    from bumpkit.cli import main

    scene = tmp_path / "look.toml"
    scene.write_text('preset = "phong"\nview = "25,15"\nfov = 35\ndistance = 6\nenvironment = "default"\n'
                     'background = "env"\n[params]\nlighting = "pbr"\n', encoding="utf-8")
    size = ["--size", f"{SIZE[0]}x{SIZE[1]}"]
    pictures = {}
    for name, argv in (("file", ["--scene", str(scene)]),
                       ("options", ["--preset", "phong", "--view", "25,15", "--fov", "35", "--distance", "6",
                                    "--environment", "default", "--background", "env", "--lighting", "pbr"]),
                       ("plain", ["--preset", "phong", "--lighting", "pbr"])):
        out = tmp_path / f"{name}.png"
        assert main(["render", *argv, *size, "-o", str(out)]) == 0, capsys.readouterr().err
        pictures[name] = np.asarray(Image.open(out))
    np.testing.assert_array_equal(pictures["file"], pictures["options"])
    assert (pictures["file"][..., 3] == 255).all(), "the environment fills the background"
    assert np.abs(pictures["file"].astype(int) - pictures["plain"]).mean() > 5, "the keys moved the camera"


@pytest.mark.parametrize("argv", [["compare", "normal-map", "phong"], ["demo", "--no-view"]])
def test_commands_of_presets_on_stages_refuse_a_model_in_one_line(tmp_path, capsys, argv):
    from bumpkit.cli import main

    code = main([*argv, "--mesh", str(MODEL), *(["-o", str(tmp_path / "c.png")] if argv[0] == "compare" else
                                                ["--output-dir", str(tmp_path)])])
    err = capsys.readouterr().err
    assert code == 1 and "draws on a built-in stage" in err and "--technique NAME" in err and err.count("\n") == 1


def test_files_a_scene_file_names_are_found_beside_it(tmp_path, monkeypatch):
    """``mesh`` and ``environment`` in a scene file are relative to the scene file's folder,
    not to the working directory: the scene and its files move together."""
    import shutil

    folder = tmp_path / "project"
    folder.mkdir()
    shutil.copy(MODEL, folder / MODEL.name)
    scene = folder / "wall.toml"
    scene.write_text(f'mesh = "{MODEL.name}"\nenvironment = "sky.hdr"\n', encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    read = scenes.read_scene_file(scene)
    assert Path(read["mesh"]) == folder / MODEL.name and Path(read["environment"]) == folder / "sky.hdr"
    absolute = tmp_path / "abs.toml"
    absolute.write_text(f'mesh = "{folder / MODEL.name}"\nenvironment = "none"\n', encoding="utf-8")
    read = scenes.read_scene_file(absolute)
    assert Path(read["mesh"]) == folder / MODEL.name and read["environment"] == "none"
    built = scenes.build(scene_file=scene, environment="none")  # the model is read from beside the file
    assert built.model == folder / MODEL.name
