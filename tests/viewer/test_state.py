"""The viewer's state and actions without OpenGL: halves, parameters, light, maps, meshes."""

import json
import math

import numpy as np
import pytest
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.techniques import CATALOGUE
from bumpkit.viewer import sources
from bumpkit.viewer.state import initial_state


def test_halves_start_from_the_options(scene):
    state = initial_state(scene, left=("normal-map", {"normal_scale": 2.0, "light_eye": (0.0, 0.0, 1.0)}),
                          right=("phong", {}), split=True)
    assert state.left.technique == "normal-map" and state.right.technique == "phong"
    # a light_eye among the values lights that half; the others keep the scene's
    assert state.left.light == (0.0, 0.0, 1.0) and state.right.light == (4.0, 5.0, 6.0)
    assert state.left.params() == {"normal_scale": 2.0, "light_eye": (0.0, 0.0, 1.0)}
    # without a right half the partner is another technique of the catalogue
    alone = initial_state(scene, left=("ggsample09", {}))
    assert alone.right.technique != "ggsample09" and alone.right.technique in CATALOGUE


def test_parameters_are_checked_and_kept_per_technique(scene):
    state = initial_state(scene, left=("normal-map", {}))
    state.set_param("left", "normal_scale", 3.5)
    state.set_param("left", "normal_y", "down")           # a choice takes an option name
    state.set_param("left", "kspec", "0.1,0.2,0.3,1")     # a vector as a comma list
    assert state.left.value("kspec") == (0.1, 0.2, 0.3, 1.0)
    with pytest.raises(InputError, match="normal_scale=11 is outside -10..10"):
        state.set_param("left", "normal_scale", 11)
    with pytest.raises(InputError, match="no parameter 'bogus'"):
        state.set_param("left", "bogus", 1)
    state.set_technique("left", "phong")
    assert "normal_scale" not in state.left.params()
    state.set_technique("left", "normal-map")               # coming back keeps the values
    assert state.left.params()["normal_scale"] == 3.5 and state.left.value("normal_y") == "down"
    state.left.reset_params()
    assert state.left.value("normal_scale") == 1.0


def test_light_moves_both_halves_or_one(scene):
    state = initial_state(scene, left=("phong", {}), right=("normal-map", {}), split=True)
    state.set_light_angles(0.0, math.pi / 2)                # straight up
    np.testing.assert_allclose(state.left.light, (0, 1, 0), atol=1e-12)
    np.testing.assert_allclose(state.right.light, (0, 1, 0), atol=1e-12)
    state.set_light_sides("right")
    state.set_light((1.0, 0.0, 0.0))
    assert state.right.light == (1.0, 0.0, 0.0)
    np.testing.assert_allclose(state.left.light, (0, 1, 0), atol=1e-12)
    assert state.light == (1.0, 0.0, 0.0)                   # the panel shows the half it moves
    state.reset_light()
    assert state.right.light == (4.0, 5.0, 6.0)
    with pytest.raises(InputError):
        state.set_light((0.0, 0.0, 0.0))


def test_split_divider_and_swap(scene):
    state = initial_state(scene, left=("ggsample09", {}), right=("ggsample09-bump", {}))
    assert state.visible_sides() == ("left",)
    state.set_split(True)
    assert state.visible_sides() == ("left", "right")
    state.set_divider(0.25)
    with pytest.raises(InputError, match="divider 1.5: must be a number in 0..1"):
        state.set_divider(1.5)
    state.set_split("off")                                  # text as a script gives it
    assert state.visible_sides() == ("left",)
    with pytest.raises(InputError, match="split 'maybe': must be on or off"):
        state.set_split("maybe")
    state.swap_sides()
    assert (state.left.technique, state.right.technique) == ("ggsample09-bump", "ggsample09")


def test_scene_of_a_frame_uses_the_orbit_and_the_chosen_maps(scene):
    state = initial_state(scene, left=("ggsample09", {}))
    assert state.scene().camera == scene.camera and state.scene().maps is scene.maps
    state.orbit = state.orbit.zoomed(2)
    assert state.scene().camera.eye == pytest.approx((0.0, 0.0, 5 * 0.81))
    state.use_material("bricks")
    assert state.scene().maps.name == "bricks"


def test_dropped_images_go_by_content(scene, tmp_path):
    grey = tmp_path / "bumps.png"
    Image.fromarray(np.tile(np.arange(64, dtype=np.uint8) * 4, (32, 1))).save(grey)
    rgb_grey = tmp_path / "grey-rgb.png"
    Image.fromarray(np.repeat(np.asarray(Image.open(grey))[..., None], 3, axis=2)).save(rgb_grey)
    colour = tmp_path / "colour.png"
    Image.fromarray(np.dstack([np.full((8, 8), 200, np.uint8), np.zeros((8, 8), np.uint8), np.zeros((8, 8), np.uint8)])).save(colour)
    assert sources.dropped_map_kind(grey) == "height"
    assert sources.dropped_map_kind(rgb_grey) == "height"
    assert sources.dropped_map_kind(colour) == "color"
    state = initial_state(scene, left=("ggsample09-bump", {}))
    state.drop(grey)
    np.testing.assert_allclose(state.maps.height[0, :3], np.array([0, 4, 8]) / 255.0, atol=1e-7)
    state.drop(colour)
    np.testing.assert_allclose(state.maps.color[0, 0], (200 / 255, 0, 0, 1), atol=1e-7)
    assert state.protected_paths() == [grey, colour]
    state.set_drop_target("color")
    state.drop(grey)                                           # told: a grey image as the colour map
    np.testing.assert_allclose(state.maps.color[0, 1], (4 / 255, 4 / 255, 4 / 255, 1), atol=1e-7)
    with pytest.raises(InputError, match="missing.png"):
        state.drop(tmp_path / "missing.png")


def test_mesh_choices_stages_primitives_and_files(scene, tmp_path):
    state = initial_state(scene, left=("normal-map", {}))
    names = [c.name for c in state.mesh_choices]
    from bumpkit.scenes.library import STAGES

    assert names[:len(STAGES)] == list(STAGES)
    state.set_mesh("plane")                                    # a stage: its camera becomes home
    assert state.mesh_name == "plane" and state.stage["turns_per_cycle"] == 0.0
    primitives = [n for n in names if n.startswith(sources.PRIMITIVE_PREFIX)]
    if primitives:
        state.set_mesh(primitives[0])
        assert state.mesh.tangents is not None                 # MikkTSpace frame for normal maps
        assert state.stage["extras"] == () and state.orbit.camera() == state.stage["camera"]
    with pytest.raises(InputError, match="unknown mesh 'teapot'"):
        state.set_mesh("teapot")
    with pytest.raises(InputError, match="nothing.obj: model file not found"):
        state.set_mesh(str(tmp_path / "nothing.obj"))


def test_merged_model_meshes_offset_their_indices():
    from bumpkit.mesh import ggsample09_sphere

    a, b = ggsample09_sphere(4, 2), ggsample09_sphere(3, 2)
    both = sources.merged([a, b], "two")
    assert both.vertex_count == a.vertex_count + b.vertex_count
    np.testing.assert_array_equal(both.indices[len(a.indices):], b.indices + a.vertex_count)


def test_snapshot_is_json(scene):
    state = initial_state(scene, left=("normal-map", {"normal_y": "down"}))
    data = json.loads(json.dumps(state.snapshot()))
    assert data["sides"]["left"] == {"technique": "normal-map", "params": {"normal_y": "down"}, "light": [4.0, 5.0, 6.0]}
    assert data["camera"]["eye"] == [0.0, 0.0, 5.0] and data["mesh"] == "sphere"


QUAD_OBJ = """v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
"""


def test_model_file_becomes_the_mesh_and_is_framed(scene, tmp_path):
    import bumpkit.mesh

    if not hasattr(bumpkit.mesh, "load_model"):
        pytest.skip("bumpkit.mesh has no load_model")
    path = tmp_path / "quad.obj"
    path.write_text(QUAD_OBJ, encoding="utf-8")
    state = initial_state(scene, left=("normal-map", {}))
    state.drop(path)                                   # a dropped model replaces the mesh
    assert state.mesh_name == "quad.obj" and state.mesh.triangle_count == 2
    assert state.mesh.tangents is not None
    np.testing.assert_allclose(state.mesh.tangents[:, :3], np.tile([1.0, 0.0, 0.0], (state.mesh.vertex_count, 1)), atol=1e-6)
    # framed as bumpkit render frames it: the three-quarter view of the box, at the view's aspect
    from bumpkit.mesh.load import load_model
    from bumpkit.scenes.framing import model_camera

    assert state.orbit.camera() == model_camera(load_model(path), state.aspect)
    assert state.left.technique == "model"                # drawn with its own material
    state.set_technique("left", "normal-map")             # or a catalogue technique on its maps
    state.set_mesh("sphere")                              # a stage again: the model's material goes
    assert state.left.technique == "normal-map" and state.left.own is None


def test_the_look_reaches_both_halves_and_every_object_of_a_model(scene):
    from pathlib import Path

    model = Path(__file__).resolve().parents[1] / "data" / "conformance" / "AlphaBlendModeTest" / "AlphaBlendModeTest.glb"
    state = initial_state(scene, left=("normal-map", {}), right=("phong", {}), mesh=str(model))
    drawn = state.scene()
    assert drawn.extras and {dict(o.params).get("lighting") for o in drawn.extras} == {"pbr"}  # the file's own
    assert state.left.params()["lighting"] == "pbr"
    state.set_look("lighting", "blinn-phong")
    state.set_look("tone_map", "aces")
    drawn = state.scene()
    assert {dict(o.params)["lighting"] for o in drawn.extras} == {"blinn-phong"}
    assert {dict(o.params)["tone_map"] for o in drawn.extras} == {"aces"}
    for side in ("left", "right"):
        assert state.side(side).params()["lighting"] == "blinn-phong"
    state.set_technique("left", "pom")                      # another technique gets the look too
    assert state.left.params()["lighting"] == "blinn-phong"
    with pytest.raises(InputError, match="tone_map"):
        state.set_look("tone_map", "filmic")
    state.set_background("env")
    with pytest.raises(InputError, match="background"):
        state.set_environment("none")                       # env background needs an environment
    assert drawn.background == "color" and state.scene().background == "environment"
    state.set_mesh("sphere")                                # a stage again: the model's material goes
    assert state.left.technique == "pom" and state.right.technique == "phong" and state.scene().extras == ()


def test_every_map_kind_is_a_drop_target_and_a_dropped_file_fills_its_kind(scene, tmp_path):
    from bumpkit.map_kinds import MATERIAL_KINDS
    from bumpkit.viewer.state import DROP_TARGETS

    assert DROP_TARGETS == ("auto", *(k.name for k in MATERIAL_KINDS))
    state = initial_state(scene, left=("specular-map", {}))
    dark = tmp_path / "dark.png"
    Image.fromarray(np.full((4, 4, 3), 51, np.uint8)).save(dark)
    state.set_drop_target("specular")
    state.drop(dark)
    np.testing.assert_allclose(state.scene().maps.specular[0, 0], (0.2, 0.2, 0.2, 1.0), atol=1e-7)
    assert state.protected_paths() == [dark] and state.maps.name.endswith("+ specular dark.png")
    with pytest.raises(InputError, match="drop target 'sheen': choose from auto, color, normal, specular"):
        state.set_drop_target("sheen")
