"""A glTF file's own motion: morph targets with their default weights, skins, and
animations sampled at a time, checked against hand-computed values and the formulas of
the glTF specification, on small files made here and on the Khronos sample models
(tests/data/conformance: AnimatedMorphCube, SimpleMorph CC0; MorphPrimitivesTest,
RiggedSimple CC-BY 4.0, credits in its README)."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.mesh import load_model
from bumpkit.mesh.gltf import load_gltf
from bumpkit.mesh.gltf_animation import Track, slerp
from bumpkit.mesh.gltf_document import GltfDocument
from tests.mesh.gltf_builder import GltfBuilder
from tests.mesh.test_conformance import ROOT


def test_a_cubic_spline_track_is_the_hermite_form_of_the_specification():
    """Keys at 1 s and 3 s, values 2 and 10, out-tangent 4 of the first key, in-tangent
    -6 of the second; at t = 1.5 (u = 1/4, Δ = 2) the basis is 27/32, 9/64, 5/32, -3/64."""
    values = np.array([[[0.0], [2.0], [4.0]], [[-6.0], [10.0], [0.0]]])
    track = Track(node=0, path="translation", times=np.array([1.0, 3.0]), values=values, interpolation="CUBICSPLINE")
    expected = 27 / 32 * 2 + 9 / 64 * 2 * 4 + 5 / 32 * 10 + (-3 / 64) * 2 * -6
    assert track.at(1.5)[0] == pytest.approx(expected)
    assert track.at(0.0)[0] == 2.0 and track.at(9.0)[0] == 10.0  # held before the first key and after the last


def test_linear_step_and_rotation_tracks():
    times = np.array([0.0, 2.0])
    linear = Track(0, "scale", times, np.array([[1.0, 1.0, 1.0], [3.0, 5.0, 1.0]]))
    assert linear.at(0.5) == pytest.approx([1.5, 2.0, 1.0])
    step = Track(0, "scale", times, linear.values, "STEP")
    assert step.at(1.99) == pytest.approx([1.0, 1.0, 1.0])
    quarter = [0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]  # 90 degrees about z
    turn = Track(0, "rotation", times, np.array([[0.0, 0.0, 0.0, 1.0], quarter]))
    assert turn.at(1.0) == pytest.approx([0.0, 0.0, np.sin(np.pi / 8), np.cos(np.pi / 8)])  # 45 degrees
    # the shorter arc: -q is the same rotation, and slerp must not go the long way round
    assert slerp([0, 0, 0, 1], -np.asarray(quarter), 0.5) == pytest.approx(turn.at(1.0))


def _one_triangle(b: GltfBuilder, **attributes) -> dict:
    positions = np.array([[1.0, 0, 0], [2.0, 0, 0], [1.0, 1.0, 0]], np.float32)
    normals = np.tile(np.float32([0, 0, 1]), (3, 1))
    return {"POSITION": b.accessor(positions, minmax=True), "NORMAL": b.accessor(normals), **attributes}


def skinned_file(path, *, key_angle_deg: float = 90.0):
    """A triangle bound wholly to joint 1, a child of joint 0 at (0, 0, 0); an animation
    turns joint 1 about z from 0 at t = 0 to ``key_angle_deg`` at t = 1 (linear)."""
    b = GltfBuilder()
    attributes = _one_triangle(b, JOINTS_0=b.accessor(np.tile(np.uint8([1, 0, 0, 0]), (3, 1))),
                               WEIGHTS_0=b.accessor(np.tile(np.float32([1, 0, 0, 0]), (3, 1))))
    b.mesh(attributes, indices=np.uint16([0, 1, 2]))
    mesh_node = b.node(mesh=0, skin=0, translation=[50.0, 0, 0])  # ignored: the joints place it
    joint1 = b.node(root=False)
    joint0 = b.node(children=[joint1])
    inverse_binds = np.tile(np.eye(4, dtype=np.float32).T.reshape(16), (2, 1))
    b.json["skins"] = [{"joints": [joint0, joint1], "inverseBindMatrices": b.accessor(inverse_binds, type_="MAT4")}]
    half = np.radians(key_angle_deg) / 2
    times = b.accessor(np.float32([0.0, 1.0]), minmax=True)
    turns = b.accessor(np.float32([[0, 0, 0, 1], [0, 0, np.sin(half), np.cos(half)]]))
    b.json["animations"] = [{"name": "bend", "samplers": [{"input": times, "output": turns}],
                             "channels": [{"sampler": 0, "target": {"node": joint1, "path": "rotation"}}]}]
    assert mesh_node == 0
    return b.write_gltf(path)


def test_a_skinned_vertex_follows_its_joint(tmp_path):
    path = skinned_file(tmp_path / "skin.gltf")
    (rest, _), = load_gltf(path).meshes
    np.testing.assert_allclose(rest.positions, [[1, 0, 0], [2, 0, 0], [1, 1, 0]], atol=1e-6)  # node translation ignored
    (half, _), = load_gltf(path, seconds=0.5).meshes  # 45 degrees about z
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)
    np.testing.assert_allclose(half.positions, [[c, s, 0], [2 * c, 2 * s, 0], [c - s, s + c, 0]], atol=1e-5)
    np.testing.assert_allclose(half.normals, np.tile([0, 0, 1], (3, 1)), atol=1e-6)
    model = load_gltf(path, seconds=0.5, animation="bend")
    assert model.posed == ("bend", 0.5) and model.animations == [("bend", 1.0)]


def test_an_unknown_animation_is_one_line_listing_the_files(tmp_path):
    path = skinned_file(tmp_path / "skin.gltf")
    with pytest.raises(InputError, match=r"skin\.gltf: no animation 'walk'; the file's: 0 \(bend\)$"):
        load_gltf(path, seconds=0.5, animation="walk")


def _raw(path, accessor) -> np.ndarray:
    return GltfDocument(path).read_accessor(accessor).astype(np.float64)


def test_the_default_weights_move_the_morphed_primitives():
    """MorphPrimitivesTest: the mesh's weight 0.5 raises the red part in a still frame."""
    path = ROOT / "MorphPrimitivesTest" / "MorphPrimitivesTest.glb"
    mesh = GltfDocument(path).json["meshes"][0]
    weight = mesh["weights"][0]
    assert weight == 0.5
    model = load_model(path)
    for k, primitive in enumerate(mesh["primitives"]):
        if not primitive.get("targets"):
            continue
        base = _raw(path, primitive["attributes"]["POSITION"])
        delta = _raw(path, primitive["targets"][0]["POSITION"])
        assert np.abs(delta).max() > 0.01
        drawn = model.meshes[k][0].positions  # the file's node is the identity
        np.testing.assert_allclose(np.sort(drawn, axis=0), np.sort(base + weight * delta, axis=0), atol=1e-5)


def test_at_full_weight_a_target_moves_the_silhouette_as_it_says(tmp_path):
    """AnimatedMorphCube: at the key where a weight reaches 1 the cube's bounds are the
    base positions plus that target's displacements."""
    path = ROOT / "AnimatedMorphCube" / "AnimatedMorphCube.glb"
    doc = GltfDocument(path)
    sampler = doc.gltf.animations[0].samplers[0]
    times = doc.read_accessor(sampler.input).reshape(-1)
    weights = doc.read_accessor(sampler.output).reshape(len(times), -1)
    key = int(np.argmax(weights[:, 0]))
    assert weights[key, 0] == pytest.approx(1.0)
    primitive = doc.json["meshes"][0]["primitives"][0]
    base = _raw(path, primitive["attributes"]["POSITION"])
    expected = base + sum(w * _raw(path, t["POSITION"]) for w, t in zip(weights[key], primitive["targets"]))
    (posed, _), = load_model(path, seconds=float(times[key])).meshes
    (rest, _), = load_model(path).meshes
    world = np.asarray(rest.positions, np.float64)  # the file's node transform, applied to the rest
    assert np.abs(np.sort(posed.positions, 0) - np.sort(world, 0)).max() > 0.1  # it moved
    # same node transform for both: compare in the file's space through the rest's own mapping
    to_world = np.linalg.lstsq(np.hstack([base, np.ones((len(base), 1))]), world, rcond=None)[0]
    np.testing.assert_allclose(np.hstack([expected, np.ones((len(base), 1))]) @ to_world,
                               np.asarray(posed.positions, np.float64), atol=1e-4)


def test_a_rigged_model_bends_away_from_its_bind_pose():
    path = ROOT / "RiggedSimple" / "RiggedSimple.glb"
    (rest, _), = load_model(path).meshes
    (bent, _), = load_model(path, seconds=1.0).meshes
    moved = np.linalg.norm(bent.positions - rest.positions, axis=1)
    assert moved.max() > 0.5 and (moved < 1e-4).any()  # the top bends, the root stays


def test_bad_weights_are_named(tmp_path):
    folder = tmp_path / "m"
    shutil.copytree(ROOT / "SimpleMorph", folder)
    path = folder / "SimpleMorph.gltf"
    document = json.loads(path.read_text())
    document["meshes"][0]["weights"] = [0.5, 0.5, 0.5]
    path.write_text(json.dumps(document))
    with pytest.raises(InputError, match=r"SimpleMorph\.gltf: mesh 0 weights: 3 weights for 2 morph targets"):
        load_model(path)


def test_render_poses_a_model_at_seconds_and_says_so(tmp_path, capsys):
    from bumpkit.cli import main

    path = ROOT / "RiggedSimple" / "RiggedSimple.glb"
    pictures = {}
    for name, extra in (("rest", []), ("bent", ["--seconds", "1"])):
        out = tmp_path / f"{name}.png"
        assert main(["render", "--mesh", str(path), "--size", "64x48", "-o", str(out), *extra]) == 0
        pictures[name] = np.asarray(Image.open(out)).astype(int)
    notes = capsys.readouterr().err
    assert "RiggedSimple.glb: drawn at rest; the file's animation(s): animation 0 (2.08333 s)" in notes
    assert "RiggedSimple.glb: posed by animation 'animation 0' at 1 s" in notes
    changed = np.abs(pictures["rest"] - pictures["bent"]).max(axis=2) > 16
    assert changed.sum() > 20  # the bend shows in the frame
    refused = main(["render", "--mesh", str(path), "--size", "64x48", "-o", str(tmp_path / "t.png"), "--time", "0.3"])
    assert refused == 2 and "--seconds SECONDS" in capsys.readouterr().err


def test_animate_plays_a_models_own_animation_for_its_length(renderer, tmp_path, capsys):
    """Each frame of the clip draws the model posed at that frame's time, seen by one
    camera (the rest pose's framing: a still posed elsewhere is framed on its own bounds);
    the frames are posed in the vertex stage, the CPU's pose is the reference."""
    from PIL import ImageSequence

    from bumpkit import scenes
    from bumpkit.cli import main
    from bumpkit.commands.turntable import turntable_frames

    path = ROOT / "RiggedSimple" / "RiggedSimple.glb"
    renderer.resize((48, 36))
    built = scenes.build(mesh=path, environment="none", aspect=48 / 36)
    assert built.clip_seconds == pytest.approx(2.0833, abs=1e-3)
    frames = turntable_frames(renderer, built.scene, built.binding, fps=4, seconds=built.clip_seconds,
                              scene_at=built.scene_at)
    assert len(frames) == 8  # round(2.083 s x 4 fps)
    for k in (0, 3, 6):
        still = scenes.build(mesh=path, environment="none", seconds=k / 4, aspect=48 / 36)
        np.testing.assert_array_equal(built.cpu_scene_at(k / 4).mesh.positions, still.scene.mesh.positions)
        assert built.scene_at(k / 4).camera == built.scene.camera
        assert built.scene_at(k / 4).mesh.deformation is not None  # the rest mesh, posed on the GPU
        cpu = np.asarray(renderer.render(built.cpu_scene_at(k / 4), built.binding, built.scene.phase_at(k / 4)))
        assert np.abs(np.asarray(frames[k]).astype(int) - cpu).max() <= 2
    assert np.abs(np.asarray(frames[0]).astype(int) - np.asarray(frames[3]).astype(int)).max() > 16
    out = tmp_path / "clip.gif"
    assert main(["render", "--mesh", str(path), "--size", "48x36", "--animate", str(out), "--fps", "4"]) == 0
    assert len(list(ImageSequence.Iterator(Image.open(out)))) == 8
    assert "plays animation 'animation 0' (2.08333 s)" in capsys.readouterr().err


QUAD_OBJ = ("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
            "f 1/1/1 2/2/1 3/3/1 4/4/1\n")


@pytest.mark.parametrize("suffix", [".obj", ".glb"])
def test_seconds_on_a_model_that_does_not_move_runs_the_clock(tmp_path, suffix):
    """Every model format: --seconds with a technique that reads the clock draws that time
    (a file without an animation is still; the shader's clock still runs), as on a stage."""
    from bumpkit.cli import main
    from tests.mesh.gltf_builder import quad_builder

    path = tmp_path / f"quad{suffix}"
    if suffix == ".obj":
        path.write_text(QUAD_OBJ)
    else:
        quad_builder().write_glb(path)
    stripes = np.zeros((16, 16, 3), np.uint8)
    stripes[:, ::4] = 255
    Image.fromarray(stripes).save(tmp_path / "stripes.png")
    pictures = []
    for seconds in ("0", "1.3"):
        out = tmp_path / f"{seconds}.png"
        argv = ["render", "--mesh", str(path), "--technique", "uv-scroll", "--color", str(tmp_path / "stripes.png"),
                "--seconds", seconds, "--size", "48x36", "-o", str(out)]
        assert main(argv) == 0, suffix
        pictures.append(np.asarray(Image.open(out)).astype(int))
    assert np.abs(pictures[0] - pictures[1]).max() > 8


def test_a_nodes_local_matrix_is_t_r_s_multiplied_out():
    """local_matrix writes T · R · S out (no products, as a pose asks for it every frame):
    the same numbers as the three matrices multiplied, a pose's rotation replacing the node's."""
    from types import SimpleNamespace

    from bumpkit.mesh.gltf_nodes import local_matrix

    rng = np.random.default_rng(7)
    for _ in range(50):
        t, q, s = rng.normal(size=3) * 5, rng.normal(size=4), rng.normal(size=3) * 3
        node = SimpleNamespace(matrix=None, translation=list(t), rotation=list(q), scale=list(s))
        posed_q = rng.normal(size=4)
        for rotation, posed in ((q, None), (posed_q, {"rotation": posed_q, "weights": np.ones(2)})):
            x, y, z, w = rotation / np.linalg.norm(rotation)
            r = np.eye(4)
            r[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
            moved = np.eye(4)
            moved[:3, 3] = t
            np.testing.assert_allclose(local_matrix(node, None, 0, posed), moved @ r @ np.diag([*s, 1.0]),
                                       rtol=1e-14, atol=1e-14)
    bare = SimpleNamespace(matrix=None, translation=None, rotation=None, scale=[2.0, 3.0, 4.0])
    np.testing.assert_array_equal(local_matrix(bare, None, 0), np.diag([2.0, 3.0, 4.0, 1.0]))


def test_world_matrices_walk_the_tree_depth_first_and_refuse_a_cycle():
    from types import SimpleNamespace

    from bumpkit.mesh.gltf_nodes import world_matrices

    def document(children):
        nodes = [SimpleNamespace(children=c) for c in children]
        return SimpleNamespace(item=lambda collection, index, what: nodes[index],
                               error=lambda message, **fields: InputError(f"file.gltf: {message.format(**fields)}"))

    shift = {i: np.diag([1.0, 1.0, 1.0, 1.0]) for i in range(4)}
    for i in shift:
        shift[i][0, 3] = 10.0 ** i  # node i moves x by 10^i: a world's x sums its ancestors'
    found = world_matrices(document([[1, 3], [2], None, None]), [0], lambda index, node: shift[index])
    assert [index for index, _ in found] == [0, 1, 2, 3]
    assert [world[0, 3] for _, world in found] == [1.0, 11.0, 111.0, 1001.0]
    with pytest.raises(InputError, match="node 0 is its own ancestor"):
        world_matrices(document([[1], [0]]), [0], lambda index, node: shift[index])
