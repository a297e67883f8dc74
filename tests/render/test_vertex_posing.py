"""Skins and morph targets posed in the vertex stage (shaders/common/deformation.glsl)
against the CPU pose (bumpkit.mesh.gltf_deform, the reference): whole frames of the
conformance models, and the chunk's output vertex by vertex against numpy."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from bumpkit.mesh.deformation import (
    JOINT_LIMIT,
    build_deformation,
    fits_the_gpu,
    skinned_positions,
)
from bumpkit.techniques.model import scene_defines
from bumpkit.validation import DEFORMATION_DEFINES
from tests.mesh.test_conformance import ROOT

MODELS = {"RiggedSimple": "RiggedSimple.glb", "AnimatedMorphCube": "AnimatedMorphCube.glb",
          "SimpleMorph": "SimpleMorph.gltf", "MorphPrimitivesTest": "MorphPrimitivesTest.glb"}
SIZE = (96, 72)
MIN_PSNR, MAX_LEVELS = 45.0, 4  # dB over the RGBA frame; the largest difference of one 8-bit level


def _scenes(name, technique=None):
    """(built, posed: seconds -> the vertex stage's scene, the CPU's, times to look at)."""
    from bumpkit import scenes
    from bumpkit.mesh.load import model_poser
    from bumpkit.scenes.vertex_posing import VertexPosedScenes

    path = ROOT / name / MODELS[name]
    built = scenes.build(mesh=path, aspect=SIZE[0] / SIZE[1], technique=technique)
    if built.vertex_posed is not None:
        return built, built.vertex_posed.at, built.cpu_scene_at, [0.0, 0.37 * built.clip_seconds,
                                                                  0.8 * built.clip_seconds]
    # no animation (MorphPrimitivesTest: the mesh's own weights): posed once, at rest
    posed = VertexPosedScenes(built.scene, model_poser(path), path)
    return built, posed.at, lambda seconds: built.scene, [None]


@pytest.mark.parametrize("name", sorted(MODELS))
def test_the_vertex_stage_poses_as_the_cpu_does(renderer, name):
    renderer.resize(SIZE)
    built, gpu_at, cpu_at, times = _scenes(name)
    rest = gpu_at(times[0])
    assert {"USE_SKINNING", "USE_MORPH_TARGETS"} & set(scene_defines(rest))
    for seconds in times:
        gpu_scene = gpu_at(seconds)
        assert gpu_scene.mesh is rest.mesh  # the same rest mesh each frame: uploaded once
        gpu = np.asarray(renderer.render(gpu_scene, built.binding, built.phase)).astype(int)
        cpu = np.asarray(renderer.render(cpu_at(seconds), built.binding, built.phase)).astype(int)
        assert (cpu[..., 3] > 0).mean() > 0.02  # the model is in the frame
        assert psnr(gpu.astype(np.float64), cpu.astype(np.float64)) >= MIN_PSNR
        assert np.abs(gpu - cpu).max() <= MAX_LEVELS
        meshes = renderer.usage()["meshes"]
        renderer.render(gpu_at(seconds), built.binding, built.phase)
        assert renderer.usage()["meshes"] == meshes  # a pose adds no vertex buffer
    if len(times) > 1:  # the clip moves the model: a check that cannot pass on a frozen pose
        first = np.asarray(renderer.render(gpu_at(times[0]), built.binding, built.phase)).astype(int)
        later = np.asarray(renderer.render(gpu_at(times[1]), built.binding, built.phase)).astype(int)
        assert np.abs(first - later).max() > 16


@pytest.mark.parametrize("technique", ["normal-map", "displacement"])
def test_a_tangent_frame_and_the_tessellated_program_pose_as_the_cpu_does(renderer, technique):
    """AnimatedMorphCube's node scales it by 100: its tangents must come out unit, as the
    CPU bakes them (the per-pixel MikkTSpace frame is not renormalised); displacement
    poses in programs/displacement.vert.glsl, before tessellation."""
    renderer.resize(SIZE)
    built, gpu_at, cpu_at, times = _scenes("AnimatedMorphCube", technique)
    gpu = np.asarray(renderer.render(gpu_at(times[1]), built.binding, built.phase)).astype(int)
    cpu = np.asarray(renderer.render(cpu_at(times[1]), built.binding, built.phase)).astype(int)
    assert (cpu[..., 3] > 0).mean() > 0.05
    assert psnr(gpu.astype(np.float64), cpu.astype(np.float64)) >= MIN_PSNR
    assert np.abs(gpu - cpu).max() <= MAX_LEVELS


PROBE = """#version 410 core
#include "common/deformation.glsl"
layout (location = 0) in vec3 pv;
layout (location = 1) in vec3 nv;
out vec3 posed_position;
out vec3 posed_normal;
void main()
{
    vec3 p = pv, n = nv;
    vec4 t = vec4(1.0, 0.0, 0.0, 1.0);
    deform_vertex(p, n, t);
    posed_position = p;
    posed_normal = n;
}
"""


def _probe(ctx, deformation, positions, normals, pose):
    """The chunk's (positions, normals) for these vertices, read back by transform feedback."""
    import moderngl

    from bumpkit.gl.shader_source import assemble, package_shader_text
    from bumpkit.render.pose_uniforms import write_pose

    source = assemble("probe.vert.glsl", defines=deformation.defines(),
                      read=lambda name: PROBE if name == "probe.vert.glsl" else package_shader_text(name))
    program = ctx.program(vertex_shader=source.text, varyings=["posed_position", "posed_normal"])
    arrays = [positions, normals] + [a for _, a in deformation.attributes()]
    names = ["pv", "nv"] + [n for n, _ in deformation.attributes()]
    rows = np.ascontiguousarray(np.hstack(arrays), dtype=np.float32)
    vbo, out = ctx.buffer(rows.tobytes()), ctx.buffer(reserve=len(rows) * 6 * 4)
    fmt = " ".join(f"{a.shape[1]}f" for a in arrays)
    vao = ctx.vertex_array(program, [(vbo, fmt, *names)])
    try:
        write_pose(program, frozenset(program), SimpleNamespace(deformation=deformation, name="probe"), pose)
        vao.transform(out, mode=moderngl.POINTS, vertices=len(rows))
        result = np.frombuffer(out.read(), dtype=np.float32).reshape(-1, 6)
    finally:
        for thing in (vao, vbo, out, program):
            thing.release()
    return result[:, :3], result[:, 3:]


@pytest.mark.parametrize("influences", [1, 2, 3, 4])
def test_a_skinned_vertex_is_the_weighted_sum_of_its_joints(ctx, influences):
    """p' = Σ_i w_i J_{j_i} (p + Σ_k u_k Δp_k) and n' ∥ M₃⁻ᵀ (n + Σ_k u_k Δn_k) (M = Σ w_i J_{j_i}),
    for random joints, weights (the first ``influences`` of four non-zero), morph weights and
    affine joint matrices (some mirroring)."""
    from bumpkit.mesh.deformation import Pose

    rng = np.random.default_rng(influences)
    count, joint_count = 200, 5
    positions, normals = rng.normal(size=(count, 3)), rng.normal(size=(count, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    joints = rng.integers(0, joint_count, size=(count, 4))
    weights = rng.random((count, 4))
    weights[:, influences:] = 0.0
    targets = [{"POSITION": rng.normal(size=(count, 3)) * 0.3, "NORMAL": rng.normal(size=(count, 3)) * 0.3}
               for _ in range(2)]
    deformation = build_deformation(count, joints=joints, weights=weights, joint_count=joint_count,
                                    targets=targets, tangents=False)
    assert deformation.defines()["SKIN_INFLUENCES"] == influences
    matrices = np.tile(np.eye(4), (joint_count, 1, 1))
    matrices[:, :3, :] = rng.normal(size=(joint_count, 3, 4))
    morph_weights = rng.random(2)
    got_p, got_n = _probe(ctx, deformation, positions, normals, Pose(joint_matrices=matrices,
                                                                     morph_weights=morph_weights))

    unit = weights / weights.sum(axis=1, keepdims=True)
    morphed = positions + sum(u * t["POSITION"] for u, t in zip(morph_weights, targets))
    want_p = skinned_positions(morphed, joints, unit, matrices)
    blended = np.einsum("vi,vijk->vjk", unit, matrices[joints])[:, :3, :3]
    n = normals + sum(u * t["NORMAL"] for u, t in zip(morph_weights, targets))
    want_n = np.einsum("vkj,vk->vj", np.linalg.inv(blended), n)  # (M⁻¹)ᵀ n
    want_n /= np.linalg.norm(want_n, axis=1, keepdims=True)
    scale = np.abs(want_p).max(axis=1, keepdims=True) + 1
    np.testing.assert_allclose(got_p / scale, want_p / scale, atol=2e-5)
    well_conditioned = np.linalg.cond(blended) < 1e3
    np.testing.assert_allclose(got_n[well_conditioned], want_n[well_conditioned], atol=1e-3)
    assert well_conditioned.mean() > 0.8


def test_the_skin_formula_is_the_cpu_paths():
    """numpy's p' = Σ w_i J_i p here is gltf_deform's, so the frames above and this probe check one formula."""
    from bumpkit.mesh import gltf_deform

    rng = np.random.default_rng(7)
    positions, joints, weights = rng.normal(size=(50, 3)), rng.integers(0, 3, (50, 4)), rng.random((50, 4))
    matrices = np.tile(np.eye(4), (3, 1, 1))
    matrices[:, :3, :] = rng.normal(size=(3, 3, 4))
    doc = SimpleNamespace(read_accessor=lambda a, as_float=True: {"j": joints, "w": weights}[a], error=ValueError)
    primitive = SimpleNamespace(attributes=SimpleNamespace(JOINTS_0="j", WEIGHTS_0="w"))
    cpu, _, _ = gltf_deform.skinned(doc, primitive, "probe", matrices, positions.astype(np.float32), None, None)
    unit = weights / weights.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(skinned_positions(positions.astype(np.float32), joints, unit, matrices), cpu,
                               rtol=1e-5, atol=1e-5)


def test_a_static_model_draws_with_the_static_programs():
    """No deformation define reaches a model that does not move, so its programs are today's."""
    from bumpkit import scenes

    built = scenes.build(mesh=ROOT / "Box" / "Box.gltf")
    assert built.vertex_posed is None
    assert not set(DEFORMATION_DEFINES) & set(dict(built.binding.recipe(built.scene).defines))


def test_beyond_the_limits_the_cpu_poses_it():
    joints, weights = np.zeros((3, 4)), np.ones((3, 4))
    assert fits_the_gpu(build_deformation(3, joints=joints, weights=weights, joint_count=JOINT_LIMIT)) is None
    assert "49 joints" in fits_the_gpu(build_deformation(3, joints=joints, weights=weights,
                                                         joint_count=JOINT_LIMIT + 1))
    target = {"POSITION": np.zeros((3, 3)), "NORMAL": np.zeros((3, 3)), "TANGENT": np.zeros((3, 3))}
    assert "9 vertex attributes" in fits_the_gpu(build_deformation(3, targets=[target] * 3))
    flat = build_deformation(3, joints=joints, weights=weights, joint_count=2, corners=np.arange(3),
                             rest_positions=np.zeros((3, 3)))
    assert "no normals" in fits_the_gpu(flat)


def test_the_viewer_poses_a_model_in_the_vertex_stage():
    """The viewer's model stage plays the clip as ``--animate`` does: one rest mesh, a pose per time."""
    from bumpkit.viewer.sources import load_model_stage

    stage = load_model_stage(ROOT / "RiggedSimple" / "RiggedSimple.glb", aspect=4 / 3)
    early, late = stage.posed_fields(0.2), stage.posed_fields(1.0)
    assert early["mesh"] is late["mesh"] and early["mesh"].deformation is not None
    assert np.abs(early["pose"].joint_matrices - late["pose"].joint_matrices).max() > 0.1


def test_a_model_beyond_the_limits_is_posed_on_the_cpu(monkeypatch):
    """scene_at falls back to the CPU pose (new meshes, no deformation) and says why."""
    from bumpkit import scenes
    from bumpkit.mesh import deformation

    monkeypatch.setattr(deformation, "JOINT_LIMIT", 1)  # RiggedSimple's skin has 2
    built = scenes.build(mesh=ROOT / "RiggedSimple" / "RiggedSimple.glb")
    assert "2 joints (the vertex stage takes 1)" in built.vertex_posed.why_not
    posed = built.scene_at(1.0)
    assert posed.mesh.deformation is None and posed.pose is None
    np.testing.assert_array_equal(posed.mesh.positions, built.cpu_scene_at(1.0).mesh.positions)


# -- what a frame costs: only what the time changes ---------------------------------------
def test_check_scene_reads_no_pose_field_so_a_posed_frame_need_not_be_checked_again():
    """Scene.posed skips check_scene; sound only while check_scene reads none of POSE_FIELDS."""
    from bumpkit.render.scene import POSE_FIELDS, check_scene, ggsample09_scene

    scene, read = ggsample09_scene(), set()

    class Recording:
        def __getattr__(self, name):
            read.add(name)
            return getattr(scene, name)

    check_scene(Recording())
    assert {"camera", "lighting"} <= read and not read & set(POSE_FIELDS)


def test_a_posed_scene_is_the_scene_with_those_fields_replaced():
    from dataclasses import fields, replace

    from bumpkit.render.scene import ggsample09_scene

    scene, pose, extras = ggsample09_scene(), object(), (object(),)
    posed = scene.posed(pose=pose, extras=extras)
    expected = replace(scene, pose=pose, extras=extras)
    assert all(getattr(posed, f.name) is getattr(expected, f.name) for f in fields(scene))
    assert scene.pose is None and scene.extras == ()  # the scene it was made from is as it was
    with pytest.raises(TypeError, match="not camera"):
        scene.posed(camera=scene.camera)


def test_a_frame_of_the_clip_reads_and_checks_nothing_that_its_rest_did(monkeypatch):
    """After the first frame, ``scene_at`` neither reads the file's accessors (the inverse
    bind matrices are constant per clip) nor checks the scene again: only the pose moves."""
    from bumpkit import scenes
    from bumpkit.mesh.gltf_document import GltfDocument
    from bumpkit.render import scene as scene_module

    built = scenes.build(mesh=ROOT / "RiggedSimple" / "RiggedSimple.glb")
    rest = built.scene_at(0.0)

    def refused(*args, **kwargs):
        raise AssertionError("done again for a frame")

    monkeypatch.setattr(GltfDocument, "read_accessor", refused)
    monkeypatch.setattr(scene_module, "check_scene", refused)
    early, late = built.scene_at(0.2), built.scene_at(1.0)
    assert early.mesh is late.mesh is rest.mesh and early.camera is rest.camera
    assert np.abs(early.pose.joint_matrices - late.pose.joint_matrices).max() > 0.1
