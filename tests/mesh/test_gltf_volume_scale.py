"""KHR_materials_volume's thickness is in the mesh's own units: a node's scale scales it, by
the mean length of its world matrix's first three columns (the Khronos Sample Viewer's
``modelScale``, which for a uniform scale ``s`` makes its ray ``s`` times longer), on the
loader's baked meshes and on the vertex stage's rest meshes alike; each checked against
that formula in numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bumpkit.mesh import load_model
from bumpkit.mesh.gltf import GltfPoser
from bumpkit.mesh.gltf_vertex_pose import VertexStagePoser
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, GltfBuilder

THICKNESS = 0.25
QUARTER_Z = [0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)]


def volume_file(path, scales, *, animated: bool = False):
    """One volume quad drawn by one node per entry of ``scales``, each below a parent turned a
    quarter about +z (turns leave column lengths alone); with ``animated`` a clip scales the
    first node from 1 to 3 over one second."""
    b = GltfBuilder()
    material = b.material(name="glass", extensions={
        "KHR_materials_transmission": {"transmissionFactor": 1.0},
        "KHR_materials_volume": {"thicknessFactor": THICKNESS, "attenuationColor": [0.9, 0.5, 0.1],
                                 "attenuationDistance": 0.5}})
    b.json["extensionsUsed"] = ["KHR_materials_transmission", "KHR_materials_volume"]
    quad = b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS}, indices=QUAD_INDICES, material=material)
    nodes = []
    for k, scale in enumerate(scales):
        nodes.append(b.node(mesh=quad, root=False, scale=list(scale), translation=[3.0 * k, 0.0, 0.0]))
        b.node(children=[nodes[-1]], rotation=QUARTER_Z)
    if animated:
        times = b.accessor(np.float32([0.0, 1.0]), minmax=True)
        values = b.accessor(np.float32([[1.0, 1.0, 1.0], [3.0, 3.0, 3.0]]))
        b.json["animations"] = [{"name": "grow", "samplers": [{"input": times, "output": values}],
                                 "channels": [{"sampler": 0, "target": {"node": nodes[0], "path": "scale"}}]}]
    return b.write_glb(path)


SCALES = [(1.0, 1.0, 1.0), (2.0, 2.0, 2.0), (1.0, 2.0, 3.0), (-2.0, 2.0, 2.0)]


def expected_thickness(scale) -> float:
    """The formula: thickness · mean of the world matrix's column lengths (turned: R · S,
    so the lengths are |s_x|, |s_y|, |s_z|)."""
    return THICKNESS * float(np.mean(np.abs(scale)))


def thicknesses(model) -> list[float]:
    return [model.materials[index].layers.thickness for _, index in model.meshes]


@pytest.fixture(scope="module")
def volumes(tmp_path_factory):
    return volume_file(tmp_path_factory.mktemp("volume") / "volumes.glb", SCALES)


def test_each_nodes_scale_scales_its_volumes_thickness(volumes):
    model = load_model(volumes)
    assert thicknesses(model) == pytest.approx([expected_thickness(s) for s in SCALES], rel=1e-12)
    # the file's, then one copy per distinct s other than 1: all three scaled nodes have s = 2
    assert len(model.materials) == 2 and {index for _, index in model.meshes[1:]} == {1}
    unscaled = model.materials[model.meshes[0][1]]
    assert unscaled.layers.thickness == THICKNESS  # the file's own material is left as it is


def test_the_vertex_stage_rest_meshes_carry_the_same_thickness(volumes, tmp_path):
    stage = VertexStagePoser(GltfPoser(volumes))
    assert thicknesses(stage.rest_model()) == pytest.approx([expected_thickness(s) for s in SCALES], rel=1e-12)


def test_an_animated_scale_poses_the_thickness_each_time_on_the_cpu(tmp_path):
    """The vertex stage uploads materials once: where a clip scales a volume's node it
    gives way to the CPU path, whose model at each time carries that time's thickness."""
    path = volume_file(tmp_path / "grow.glb", [(1.0, 1.0, 1.0)], animated=True)
    for seconds, scale in ((0.0, 1.0), (0.5, 2.0), (1.0, 3.0)):
        assert thicknesses(load_model(path, seconds=seconds)) == pytest.approx([THICKNESS * scale], rel=1e-6)
    stage = VertexStagePoser(GltfPoser(path, animation="grow"))
    stage.rest_model()
    assert stage.why_not is not None and "thickness" in stage.why_not
