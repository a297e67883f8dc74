"""A camera that frames anything (bumpkit.scenes.framing): the orbit puts every corner of
the bounds in the picture, tightly; every conformance model and a horizontal plane fill
part of the default picture; the file's own cameras see what they look at."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.scenes.framing import ViewRequest, covered_share, frame_bounds, orbit_basis
from bumpkit.scenes.model_scene import model_scene

from ..mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

CONFORMANCE = Path(os.environ.get("BUMPKIT_CONFORMANCE", Path(__file__).resolve().parents[1] / "data" / "conformance"))
SIZE = (64, 48)


def project(camera, aspect, points):
    clip = (camera.projection(aspect) @ camera.view() @ np.c_[points, np.ones(len(points))].T).T
    return clip[:, :3] / clip[:, 3:]


@pytest.mark.parametrize("azimuth, elevation, aspect", [(30, 20, 4 / 3), (0, 0, 1.0), (-120, 65, 2.0), (200, -40, 0.5),
                                                        (45, 90, 1.0), (10, -90, 1.5)])
def test_every_corner_is_inside_the_picture_and_one_touches_the_margin(azimuth, elevation, aspect):
    lo, hi = np.array([-1.0, -0.2, -3.0]), np.array([2.0, 0.5, 1.0])
    camera = frame_bounds(lo, hi, aspect, azimuth=azimuth, elevation=elevation)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    ndc = project(camera, aspect, corners)
    extent = np.abs(ndc[:, :2]).max()
    assert extent <= 1 / 1.08 + 1e-6 and extent > 1 / 1.08 - 1e-5  # inside, and no farther than needed (float32 matrices)
    assert np.all(np.abs(ndc[:, 2]) < 1)  # between the near and far planes
    direction, up = orbit_basis(azimuth, elevation)
    eye_dir = np.asarray(camera.eye) - (lo + hi) / 2
    np.testing.assert_allclose(eye_dir / np.linalg.norm(eye_dir), direction, atol=1e-12)
    assert abs(direction @ up) < 1e-12 and abs(np.linalg.norm(up) - 1) < 1e-12


def test_azimuth_and_elevation_mean_what_they_say():
    front, _ = orbit_basis(0, 0)
    right, _ = orbit_basis(90, 0)
    top, top_up = orbit_basis(0, 90)
    np.testing.assert_allclose(front, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(right, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(top, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(top_up, [0, 0, -1], atol=1e-12)  # from above, the far side is up


MODELS = sorted(p for p in CONFORMANCE.glob("*/*.gl*") if "embedded" not in p.name) if CONFORMANCE.is_dir() else []


@pytest.mark.skipif(not MODELS, reason="the conformance models are not present")
@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.parent.name)
def test_every_conformance_model_fills_part_of_the_default_picture(renderer, path):
    scene, technique, params = model_scene(path, aspect=SIZE[0] / SIZE[1])
    renderer.resize(SIZE)
    assert covered_share(renderer.render(scene, technique, 0.0, params)) > 0.05


def horizontal_plane(tmp_path, *, double_sided=False) -> Path:
    """A single-sided 2 x 2 quad lying in y = 0, facing up (+y)."""
    b = GltfBuilder()
    positions = QUAD_POSITIONS[:, [0, 2, 1]].copy()
    positions[:, 2] *= -1  # (x, y, 0) -> (x, 0, -y): counter-clockwise seen from above
    normals = np.tile(np.float32([0, 1, 0]), (4, 1))
    material = b.material(name="floor", pbrMetallicRoughness={"baseColorFactor": [0.6, 0.7, 0.8, 1], "metallicFactor": 0},
                          doubleSided=double_sided)
    b.node(mesh=b.mesh({"POSITION": positions, "NORMAL": normals, "TEXCOORD_0": QUAD_UVS}, indices=QUAD_INDICES,
                       material=material))
    return b.write_glb(tmp_path / "plane.glb")


def test_a_horizontal_plane_is_not_empty(renderer, tmp_path):
    renderer.resize(SIZE)
    scene, technique, params = model_scene(horizontal_plane(tmp_path), aspect=SIZE[0] / SIZE[1])
    assert covered_share(renderer.render(scene, technique, 0.0, params)) > 0.1
    below, technique, params = model_scene(horizontal_plane(tmp_path), aspect=SIZE[0] / SIZE[1],
                                           view=ViewRequest(azimuth=0.0, elevation=-30.0))
    assert covered_share(renderer.render(below, technique, 0.0, params)) == 0.0  # its back: culled


def camera_model(tmp_path, *, rotation=None, orthographic=False, eye=(0.0, 0.0, 4.0)) -> Path:
    """A quad at the origin facing +z, and a camera node (yfov 0.6) at ``eye`` looking down
    its -z, turned by ``rotation`` (a quaternion), plus a far-off second quad."""
    b = GltfBuilder()
    material = b.material(name="m", pbrMetallicRoughness={"metallicFactor": 0})
    mesh = b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS}, indices=QUAD_INDICES,
                  material=material)
    b.node(mesh=mesh)
    b.node(mesh=mesh, translation=[30.0, 0.0, 0.0])  # widens the bounds: the orbit would see it too
    camera = {"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}} if orthographic \
        else {"type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.1}}
    b.json["cameras"] = [camera]
    node = {"camera": 0, "translation": list(eye)}
    if rotation is not None:
        node["rotation"] = rotation
    b.json["nodes"].append(node)
    b.json["scenes"][0]["nodes"].append(len(b.json["nodes"]) - 1)
    return b.write_glb(tmp_path / "camera.glb")


def quad_share(distance: float, yfov: float = 0.6, aspect: float = SIZE[0] / SIZE[1]) -> float:
    """The picture share a 2 x 2 quad facing the camera at this distance covers."""
    half = math.tan(yfov / 2) * distance
    return min(1 / half, 1.0) * min(1 / (half * aspect), 1.0)


def test_the_files_first_camera_is_the_default_and_camera_n_picks_it(renderer, tmp_path):
    renderer.resize(SIZE)
    path = camera_model(tmp_path)
    for view in (None, ViewRequest(camera=0)):
        scene, technique, params = model_scene(path, aspect=SIZE[0] / SIZE[1], view=view)
        assert scene.camera.eye == (0.0, 0.0, 4.0) and scene.camera.fovy == pytest.approx(0.6)
        share = covered_share(renderer.render(scene, technique, 0.0, params))
        assert share == pytest.approx(quad_share(4.0), abs=0.02)
    orbit, technique, params = model_scene(path, aspect=SIZE[0] / SIZE[1], view=ViewRequest(azimuth=0, elevation=0))
    assert covered_share(renderer.render(orbit, technique, 0.0, params)) < 0.5 * quad_share(4.0)  # both quads, far away


def test_a_turned_camera_looks_where_its_node_points(renderer, tmp_path):
    """A camera at +x turned 90 degrees about y looks down -x, at the quad's edge: nothing."""
    renderer.resize(SIZE)
    half = math.sqrt(0.5)
    path = camera_model(tmp_path, rotation=[0.0, half, 0.0, half], eye=(4.0, 0.0, 0.0))
    scene, technique, params = model_scene(path, aspect=SIZE[0] / SIZE[1])
    np.testing.assert_allclose(np.asarray(scene.camera.target) - scene.camera.eye, [-1, 0, 0], atol=1e-12)
    assert covered_share(renderer.render(scene, technique, 0.0, params)) < 0.05


def test_bad_camera_requests_are_one_line(tmp_path):
    path = camera_model(tmp_path)
    with pytest.raises(InputError, match=r"--camera 3: the file has cameras 0..0"):
        model_scene(path, view=ViewRequest(camera=3))
    with pytest.raises(InputError, match="does not combine"):
        model_scene(path, view=ViewRequest(camera=0, azimuth=10.0, elevation=0.0))
    with pytest.raises(InputError, match="orthographic; bumpkit draws perspective cameras only"):
        model_scene(camera_model(tmp_path, orthographic=True), view=ViewRequest(camera=0))
    flat = horizontal_plane(tmp_path)
    with pytest.raises(InputError, match="the file has no cameras"):
        model_scene(flat, view=ViewRequest(camera=0))
