"""A skinned or morphed glTF mesh whose material needs a tangent frame (a normal texture, a
coat normal texture) in the playground, posed at a time (``&time=T``) as ``bumpkit render
--mesh FILE --seconds T`` poses it: the page's MikkTSpace split (gltf_tangents.js) carries
every per-vertex array with its vertex, those that deform it in the vertex stage too
(joints, weights, morph displacements), as :func:`bumpkit.mesh.tangents.generate_tangents`
carries a mesh's :class:`~bumpkit.mesh.deformation.Deformation` (``rows``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from tests.web.frames import page_frame
from tests.web.test_playground_gltf import MIN_PSNR, _awkward_mesh, native

SIZE = (256, 192)  # 4:3 as bumpkit render's default; the deformed sphere covers a third of it
SECONDS = 1.0
"""Where both clips are furthest from rest (the joint turned 50 degrees, the bulge at its full weight)."""


def _bumps(b) -> int:
    """A tangent-space normal map of tilted stripes and rings (a texture index of ``b``)."""
    v, u = np.mgrid[0:32, 0:32] / np.float32(32)
    slope = np.stack([0.5 * np.sin(u * 10 * np.pi), 0.5 * np.cos((u + v) * 6 * np.pi)], axis=2)
    normal = np.concatenate([slope, np.ones_like(u)[..., None]], axis=2)
    normal /= np.linalg.norm(normal, axis=2, keepdims=True)
    return b.texture(b.png_image(np.round((normal * 0.5 + 0.5) * 255).astype(np.uint8)))


MATERIALS = {"normal": lambda t: {"normalTexture": {"index": t}},
             "coat": lambda t: {"extensions": {"KHR_materials_clearcoat": {
                 "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.2, "clearcoatNormalTexture": {"index": t}}}}}
"""Materials that need a tangent frame: the loader makes it for a normal texture (natively
the vertex stage then gives way to the CPU path, whose tangents are made on the posed
mesh); the scene makes it for the coat's alone (on the rest mesh, posed in the vertex stage)."""


def _deformed(folder: Path, deform: str, material: str) -> Path:
    """A sphere (the uvs of its left half mirrored: MikkTSpace splits it there) with ``material`` of
    :data:`MATERIALS`: ``skin`` stretched into a capsule whose upper half follows a second
    joint that the clip turns about z; ``morph`` with one target that bulges its upper
    half, which the clip weighs in."""
    from bumpkit.mesh.sphere import ggsample09_sphere
    from tests.mesh.gltf_builder import GltfBuilder

    sphere, b = ggsample09_sphere(slices=16, stacks=8), GltfBuilder()
    positions = sphere.positions * np.float32([0.6, 1.2, 0.6])
    upper = np.clip(positions[:, 1] / 0.6 + 0.5, 0.0, 1.0).astype(np.float32)  # 0 below y = -0.3, 1 above 0.3
    uvs = sphere.uvs.copy()
    uvs[positions[:, 0] < 0, 0] = 1.0 - uvs[positions[:, 0] < 0, 0]  # a mirrored half: two orientations, split apart
    attributes = {"POSITION": positions, "NORMAL": sphere.normals, "TEXCOORD_0": uvs}
    mat = b.material(name=material, pbrMetallicRoughness={"baseColorFactor": [0.8, 0.5, 0.3, 1.0], "metallicFactor": 0.0,
                                                          "roughnessFactor": 0.5}, **MATERIALS[material](_bumps(b)))
    if deform == "skin":
        n = len(positions)
        joints = np.zeros((n, 4), np.uint8)
        joints[:, 1] = 1
        attributes.update(JOINTS_0=joints, WEIGHTS_0=np.stack([1 - upper, upper, np.zeros(n), np.zeros(n)], axis=1).astype(np.float32))
        tip = b.node(root=False)
        root = b.node(children=[tip])
        b.json["skins"] = [{"joints": [root, tip]}]
        b.node(mesh=b.mesh(attributes, indices=sphere.indices.astype(np.uint32).ravel(), material=mat), skin=0)
        half = np.radians(25.0)
        turn = np.float32([[0, 0, 0, 1], [0, 0, np.sin(half), np.cos(half)], [0, 0, 0, 1]])
        channel, output = {"node": tip, "path": "rotation"}, b.accessor(turn)
    else:
        mesh = b.mesh(attributes, indices=sphere.indices.astype(np.uint32).ravel(), material=mat)
        bulge = (sphere.normals * (0.5 * upper)[:, None]).astype(np.float32)
        b.json["meshes"][mesh]["primitives"][0]["targets"] = [{"POSITION": b.accessor(bulge, minmax=True)}]
        b.json["meshes"][mesh]["weights"] = [0.0]
        node = b.node(mesh=mesh)
        channel, output = {"node": node, "path": "weights"}, b.accessor(np.float32([0.0, 1.0, 0.0]))
    b.json["animations"] = [{"channels": [{"sampler": 0, "target": channel}],
                             "samplers": [{"input": b.accessor(np.float32([0.0, 1.0, 2.0]), minmax=True), "output": output}]}]
    if material == "coat":
        b.json["extensionsUsed"] = ["KHR_materials_clearcoat"]
    return b.write_glb(folder / f"{deform}_{material}.glb")


@pytest.mark.parametrize("material", MATERIALS)
@pytest.mark.parametrize("deform", ("skin", "morph"))
def test_a_deformed_mesh_with_a_tangent_frame_is_posed_as_bumpkit_render_poses_it(own_page, module_renderer, own_site, deform, material):
    """The page's frame at SECONDS against native's (>= MIN_PSNR), which the frame at rest
    would not pass, with the programs' defines native's (the vertex stage for the coat, the
    CPU path for the normal texture, as natively)."""
    path = _deformed(own_site, deform, material)
    picture, data, problems = page_frame(own_page, f"model={path.name}&size={SIZE[0]}x{SIZE[1]}&time={SECONDS}")
    assert "bumpkitError" not in data, data["bumpkitError"]
    assert problems == []
    want, defines = native(module_renderer, path, SECONDS)
    assert json.loads(data["bumpkitDefines"]) == defines
    assert ("USE_SKINNING" in defines[-1]) == (material == "coat")  # the loader's split sends the normal texture's to the CPU
    score = psnr(picture, want)
    print(f"{path.name} at {SECONDS} s: {score:.2f} dB")
    assert score >= MIN_PSNR
    assert psnr(want, native(module_renderer, path)[0]) < MIN_PSNR - 5  # the pose does show


def test_the_page_splits_the_deforming_arrays_with_their_vertices_as_bumpkit_does(own_page):
    """generateTangents (gltf_tangents.js) given a mesh with joints, weights and morph
    displacements (gltf_pose.js's attributes) against generate_tangents of the same mesh
    with its :class:`~bumpkit.mesh.deformation.Deformation`: every array's rows equal."""
    from dataclasses import replace

    from bumpkit.mesh.deformation import build_deformation
    from bumpkit.mesh.tangents import generate_tangents

    mesh = _awkward_mesh()
    n, rng = mesh.vertex_count, np.random.default_rng(2)
    targets = [{"POSITION": rng.normal(size=(n, 3)).astype(np.float32), "NORMAL": rng.normal(size=(n, 3)).astype(np.float32)}]
    deformation = build_deformation(n, joints=rng.integers(0, 3, (n, 4)), weights=rng.uniform(0.1, 1, (n, 4)), joint_count=3,
                                    targets=targets, normals=True, tangents=False)
    want = generate_tangents(replace(mesh, deformation=deformation))
    assert want.vertex_count > n  # the mesh does split
    arrays = {name: np.asarray(getattr(mesh, name)).ravel().tolist() for name in ("positions", "normals", "uvs", "indices")}
    arrays["deformation"] = [[name, array.ravel().tolist(), array.shape[1]] for name, array in deformation.attributes()]
    own_page.visit(own_page.base + "index.html")
    made = own_page.evaluate("import('./gltf_tangents.js').then(m => { const a = " + json.dumps(arrays) + "; const out = "
                         "m.generateTangents({ positions: Float32Array.from(a.positions), normals: Float32Array.from(a.normals), "
                         "uvs: Float32Array.from(a.uvs), indices: Uint32Array.from(a.indices), uvs1: null, colors: null, "
                         "deformation: { props: ['skin'], attributes: a.deformation.map(([n, v, w]) => [n, Float32Array.from(v), w]) } }); "
                         "return out.deformation.attributes.map(([n, v, w]) => [n, Array.from(v), w]); })")
    assert [name for name, _, _ in made] == [name for name, _ in want.deformation.attributes()]
    for (name, values, width), (_, rows) in zip(made, want.deformation.attributes()):
        np.testing.assert_array_equal(np.float32(values).reshape(-1, width), rows, err_msg=name)
