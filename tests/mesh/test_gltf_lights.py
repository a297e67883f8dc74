"""KHR_lights_punctual as read: each light placed by its node's world matrix (position
the origin, direction the node's -Z, through parents), the extension's defaults, and a bad
light refused in one line naming the file and the light."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.mesh import load_model
from tests.mesh.gltf_builder import quad_builder


def with_lights(lights, nodes):
    b = quad_builder()
    b.json["extensions"] = {"KHR_lights_punctual": {"lights": lights}}
    b.json["extensionsUsed"] = ["KHR_lights_punctual"]
    for node in nodes:
        b.node(**node)
    return b


def test_a_light_is_placed_by_its_nodes_world_matrix_through_its_parents(tmp_path):
    b = with_lights([{"type": "spot"}], [])
    child = b.node(extensions={"KHR_lights_punctual": {"light": 0}}, translation=[0.0, 0.0, 2.0], root=False)
    half = math.sqrt(0.5)  # a quarter turn about +x takes -Z to +Y
    b.node(children=[child], rotation=[half, 0.0, 0.0, half], translation=[1.0, 0.0, 0.0], scale=[3.0, 3.0, 3.0])
    (light,) = load_model(b.write_glb(tmp_path / "spot.glb")).lights
    np.testing.assert_allclose(light.position, (1.0, -6.0, 0.0), atol=1e-12)  # T R S of (0, 0, 2)
    np.testing.assert_allclose(light.direction, (0.0, 1.0, 0.0), atol=1e-12)  # unit despite the scale
    assert (light.kind, light.colour, light.intensity, light.range) == ("spot", (1.0, 1.0, 1.0), 1.0, None)
    assert (light.inner_cone, light.outer_cone) == (0.0, math.pi / 4)  # the extension's defaults


def test_a_file_without_the_extension_has_no_lights(tmp_path):
    assert load_model(quad_builder().write_glb(tmp_path / "plain.glb")).lights == []


@pytest.mark.parametrize("light, node, words", [
    ({"type": "area"}, 0, r"light 0: type 'area' is none of directional, point, spot"),
    ({"type": "point"}, 3, r"node \d+: KHR_lights_punctual light 3 does not exist \(the file has 1\)"),
    ({"type": "point", "intensity": -1}, 0, r"light 0: intensity must be 1 finite number\(s\) >= 0"),
    ({"type": "point", "range": 0}, 0, r"light 0: range must be > 0"),
    ({"type": "point", "color": [1, 1]}, 0, r"light 0: color must be 3 finite number"),
    ({"type": "spot", "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.4}}, 0,
     r"light 0: spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2"),
])
def test_a_bad_light_is_one_line_naming_the_file_and_the_light(tmp_path, light, node, words):
    b = with_lights([light], [{"extensions": {"KHR_lights_punctual": {"light": node}}}])
    with pytest.raises(InputError, match=r"bad\.glb: .*" + words) as caught:
        load_model(b.write_glb(tmp_path / "bad.glb"))
    assert "\n" not in str(caught.value)


QUARTER_X = [math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)]  # takes -Z to +Y
QUARTER_Y = [0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)]  # takes -Z to -X


def _quarter_turns() -> tuple[np.ndarray, np.ndarray]:
    """The two quarter turns above as matrices, written out (not through bumpkit)."""
    about_x = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    about_y = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    return about_x, about_y


def hidden_light_file(path, kind: str, scale, *, animated: bool = False):
    """A ``kind`` light on a node turned a quarter about +y and scaled by ``scale`` (or, with
    ``animated``, by a clip going from 1 at 0 s to ``scale`` at 1 s), below a parent turned
    a quarter about +x, scaled by 2 and moved to (1, 0, 0); the light's node sits at (0, 0, 0.5)."""
    b = with_lights([{"type": kind}], [])
    stored = [1.0, 1.0, 1.0] if animated else scale
    light = b.node(root=False, extensions={"KHR_lights_punctual": {"light": 0}}, rotation=QUARTER_Y,
                   translation=[0.0, 0.0, 0.5], scale=stored)
    b.node(children=[light], rotation=QUARTER_X, translation=[1.0, 0.0, 0.0], scale=[2.0, 2.0, 2.0])
    if animated:
        times = b.accessor(np.float32([0.0, 1.0]), minmax=True)
        scales = b.accessor(np.float32([[1.0, 1.0, 1.0], scale]))
        b.json["animations"] = [{"name": "hide", "samplers": [{"input": times, "output": scales}],
                                 "channels": [{"sampler": 0, "target": {"node": light, "path": "scale"}}]}]
    return b.write_glb(path)


HIDDEN_AT = np.array([1.0, 0.0, 0.0]) + _quarter_turns()[0] @ (2.0 * np.array([0.0, 0.0, 0.5]))
"""The hidden light's world position: the parent's T · R · S of the node's translation."""
HIDDEN_POINTING = _quarter_turns()[0] @ _quarter_turns()[1] @ np.array([0.0, 0.0, -1.0])
"""Its direction: the chain's rotations of -Z (the scales, 0 among them, play no part)."""


@pytest.mark.parametrize("kind", ["directional", "spot"])
@pytest.mark.parametrize("scale", [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], ids=["all-zero", "zero-along-the-axis"])
def test_a_light_on_a_node_scaled_to_zero_points_as_its_nodes_rotations_say(tmp_path, kind, scale):
    (light,) = load_model(hidden_light_file(tmp_path / "hidden.glb", kind, scale)).lights
    np.testing.assert_allclose(light.position, HIDDEN_AT, atol=1e-12)
    np.testing.assert_allclose(light.direction, HIDDEN_POINTING, atol=1e-12)
    assert (light.kind, light.intensity, light.range) == (kind, 1.0, None)  # scale leaves the light's properties


def test_a_light_animated_to_scale_zero_keeps_its_direction_and_renders(tmp_path, capsys):
    """At 0 s (scale 1) and at 1 s (scale 0) the spot points the same way, through the loader
    (``--seconds``) and through the vertex-stage poser (``--animate``); both commands succeed."""
    from bumpkit.cli import main

    path = hidden_light_file(tmp_path / "hiding.glb", "spot", [0.0, 0.0, 0.0], animated=True)
    for seconds in (0.0, 1.0):
        (light,) = load_model(path, seconds=seconds).lights
        np.testing.assert_allclose(light.direction, HIDDEN_POINTING, atol=1e-6)
        np.testing.assert_allclose(light.position, HIDDEN_AT, atol=1e-6)
    assert main(["render", "--mesh", str(path), "--size", "32x24", "--seconds", "1",
                 "-o", str(tmp_path / "still.png")]) == 0
    assert main(["render", "--mesh", str(path), "--size", "32x24", "--animate", str(tmp_path / "clip.gif"),
                 "--fps", "2"]) == 0
    assert "singular" not in capsys.readouterr().err


def test_the_vertex_stage_poser_places_a_hidden_light_as_the_loader_does(tmp_path):
    """``--animate``'s per-frame lights (:meth:`VertexStagePoser.frame`) follow the same rule."""
    from bumpkit.mesh.gltf import GltfPoser
    from bumpkit.mesh.gltf_vertex_pose import VertexStagePoser

    path = hidden_light_file(tmp_path / "hiding.glb", "directional", [0.0, 0.0, 0.0], animated=True)
    stage = VertexStagePoser(GltfPoser(path))
    for seconds in (0.0, 0.5, 1.0):
        _, (light,) = stage.frame(seconds)
        np.testing.assert_allclose(light.direction, HIDDEN_POINTING, atol=1e-6)
        np.testing.assert_allclose(light.position, HIDDEN_AT, atol=1e-6)


def test_a_singular_matrix_node_still_gives_no_direction(tmp_path):
    """A node's ``matrix`` holds no rotation apart from its scale: flattened to 0 it gives
    the light no direction, the one case left for the one-line error."""
    b = with_lights([{"type": "directional"}], [{"extensions": {"KHR_lights_punctual": {"light": 0}},
                                                  "matrix": [0.0] * 15 + [1.0]}])
    with pytest.raises(InputError, match=r"flat\.glb: KHR_lights_punctual light 0: its node's matrix is singular"):
        load_model(b.write_glb(tmp_path / "flat.glb"))
