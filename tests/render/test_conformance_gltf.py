"""Conformance models for the glTF features beyond the lecture's maps, decided by pixels
(tests/data/conformance, Khronos sample models: TextureTransformTest CC0, MultiUVTest and
OrientationTest CC-BY 4.0, see the folder's README): KHR_texture_transform, a texture on
TEXCOORD_1 (with emission), and node rotations as quaternions and matrices."""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from bumpkit.mesh.load import load_model
from bumpkit.mesh.model import unit_floats
from bumpkit.scenes.framing import ViewRequest
from bumpkit.scenes.model_scene import model_scene

CONFORMANCE = Path(os.environ.get("BUMPKIT_CONFORMANCE", Path(__file__).resolve().parents[1] / "data" / "conformance"))
pytestmark = pytest.mark.skipif(not (CONFORMANCE / "OrientationTest").is_dir(), reason="conformance models not present")
HEAD_ON = ViewRequest(azimuth=0.0, elevation=0.0)


def draw(renderer, path, size, view=HEAD_ON, scene_edit=None, settings=()):
    scene, technique, params = model_scene(path, aspect=size[0] / size[1], view=view, settings=settings)
    if scene_edit is not None:
        scene = scene_edit(scene)
    renderer.resize(size)
    return renderer.render(scene, technique, 0.0, params).astype(np.float64) / 255.0, scene


def project(scene, size, point) -> np.ndarray:
    clip = scene.camera.projection(size[0] / size[1]) @ scene.camera.view() @ np.r_[point, 1.0]
    ndc = clip[:3] / clip[3]
    return np.array([(ndc[0] + 1) / 2 * size[0], (1 - ndc[1]) / 2 * size[1]])


def objects(scene):
    return [(scene.mesh, scene.maps), *((o.mesh, o.maps) for o in scene.extras)]


# --- TextureTransformTest -----------------------------------------------------------------
TRANSFORM = CONFORMANCE / "TextureTransformTest" / "TextureTransformTest.gltf"
TT_SIZE = (480, 360)


ARROW_CELLS = ("Rotation", "Scale", "All")


def markers(scene):
    """Arrow cell -> [(marker kind, pixel)]: each marker quad (Correct, Not Supported,
    Error) belongs to the arrow cell nearest to it."""
    cells = {m.name: m.positions.mean(axis=0) for m, _ in objects(scene) if m.name in ARROW_CELLS}
    out = {name: [] for name in cells}
    for mesh, _ in objects(scene):
        kind = mesh.name.removesuffix(" Marker")
        if kind in ("Correct", "Not Supported", "Error"):
            centre = mesh.positions.mean(axis=0)
            cell = min(cells, key=lambda name: np.linalg.norm(cells[name] - centre))
            out[cell].append((kind, project(scene, TT_SIZE, centre)))
    return out


def arrow_tip(black: np.ndarray) -> np.ndarray:
    """The point of an arrow's pixels: the far end of their long axis on the side where
    they spread widest (the head)."""
    centre = black.mean(axis=0)
    axis, across = np.linalg.svd(black - centre, full_matrices=False)[2]
    along = (black - centre) @ axis
    spread = np.abs((black - centre) @ across)
    ends = np.quantile(along, [0.15, 0.85])
    if spread[along > ends[1]].mean() < spread[along < ends[0]].mean():
        axis, along = -axis, -along
    return black[np.argmax(along)]


def arrow_tip_distances(image, scene):
    """For each arrow cell: marker kind -> pixel distance from the arrow's tip."""
    result = {}
    cell_markers = markers(scene)
    for mesh, _ in objects(scene):
        if mesh.name not in ARROW_CELLS:
            continue
        lo, hi = project(scene, TT_SIZE, mesh.positions.min(axis=0)), project(scene, TT_SIZE, mesh.positions.max(axis=0))
        x0, x1 = sorted((lo[0], hi[0]))
        y0, y1 = sorted((lo[1], hi[1]))
        cell = image[int(y0):int(y1), int(x0):int(x1)]
        ys, xs = np.nonzero(cell[..., :3].max(axis=2) < 0.2)
        black = np.c_[xs + int(x0), ys + int(y0)].astype(float)
        assert len(black) > 50, mesh.name
        tip = arrow_tip(black)
        result[mesh.name] = {kind: float(np.linalg.norm(tip - at)) for kind, at in cell_markers[mesh.name]}
    return result


def points_at_correct(by_marker: dict) -> bool:
    """The arrow's tip is nearest the green marker and within 25 pixels of it (about a
    fifth of the cell at this size)."""
    return min(by_marker, key=by_marker.get) == "Correct" and by_marker["Correct"] < 25


def edit_uv_transforms(scene, change):
    return replace(scene, maps=replace(scene.maps, uv_transforms=change(scene.maps.uv_transforms)),
                   extras=tuple(replace(o, maps=replace(o.maps, uv_transforms=change(o.maps.uv_transforms)))
                                for o in scene.extras))


def reverse_rotation(transforms: dict) -> dict:
    """The same transforms turned the other way (R S -> R^T S): the red marker's failure."""
    out = {}
    for sampler, matrices in transforms.items():
        matrices = np.array(matrices)
        for m in matrices:
            scale = np.linalg.norm(m[:2, :2], axis=0)
            if scale.all():
                m[:2, :2] = (m[:2, :2] / scale).T * scale
        out[sampler] = matrices
    return out


def test_texture_transform_arrows_point_at_the_green_markers(renderer):
    image, scene = draw(renderer, TRANSFORM, TT_SIZE)
    distances = arrow_tip_distances(image, scene)
    assert set(distances) == set(ARROW_CELLS)
    for cell, by_marker in distances.items():
        assert points_at_correct(by_marker), (cell, by_marker)
    # the check can fail: without the transforms, and turned the wrong way, no cell passes
    for change in (lambda transforms: {}, reverse_rotation):
        wrong = arrow_tip_distances(*draw(renderer, TRANSFORM, TT_SIZE, scene_edit=lambda s: edit_uv_transforms(s, change)))
        failing = {cell for cell, by_marker in wrong.items() if not points_at_correct(by_marker)}
        assert failing >= ({"Rotation", "All"} if change is reverse_rotation else set(ARROW_CELLS)), wrong


EXPECTED_OFFSET_CELLS = {"Offset U": "green", "Offset V": "blue", "Offset UV": "cyan"}


def dominant(rgb) -> str:
    r, g, b = rgb
    if g > 2 * r and g > 2 * b:
        return "green"
    if b > 2 * r and b > 2 * g:
        return "blue"
    if g > 2 * r and b > 2 * r:
        return "cyan"
    if r > 2 * b and g > 2 * b:
        return "yellow"  # the quadrant shown when the offset is not applied
    return "other"


def test_texture_transform_offsets_show_the_right_quadrant(renderer):
    image, scene = draw(renderer, TRANSFORM, TT_SIZE)
    for mesh, _ in objects(scene):
        if mesh.name not in EXPECTED_OFFSET_CELLS:
            continue
        c = project(scene, TT_SIZE, mesh.positions.mean(axis=0)).astype(int)
        patch = image[c[1] - 25:c[1] + 25, c[0] - 40:c[0] - 20, :3]  # the cell's left part: colour, not the check mark
        assert dominant(np.median(patch.reshape(-1, 3), axis=0)) == EXPECTED_OFFSET_CELLS[mesh.name], mesh.name


# --- MultiUVTest ----------------------------------------------------------------------------
MULTI_UV = CONFORMANCE / "MultiUVTest" / "MultiUVTest.glb"


def test_the_emissive_texture_on_texcoord_1_lands_where_its_coordinates_say(renderer):
    """Head-on the cube's front face (z = 1) is a square; at each pixel the emission
    texture, read at TEXCOORD_1 (interpolated affinely on the face), says whether the
    glTF logo glows there. Without lights the picture is that glow alone; read at
    TEXCOORD_0 (which the base colour uses) the texture would glow elsewhere."""
    size = (200, 200)
    unlit = [("light_intensity", "0")]  # and no environment: what shows is the emission alone

    def dark_room(scene):
        return replace(scene, environment=None)

    def no_emission(scene):
        return replace(scene, environment=None, maps=replace(scene.maps, emission=None))

    lit, scene = draw(renderer, MULTI_UV, size, scene_edit=dark_room, settings=unlit)
    dark, _ = draw(renderer, MULTI_UV, size, scene_edit=no_emission, settings=unlit)
    assert dark[dark[..., 3] == 1.0][:, :3].max() == 0.0
    model = load_model(MULTI_UV)
    mesh = model.meshes[0][0]
    front = mesh.normals[:, 2] > 0.99  # the front face's own vertices (its edges' belong to other faces too)
    # uv1 = A (x, y, 1) on the face, exact for its affine mapping
    basis = np.c_[mesh.positions[front][:, :2], np.ones(front.sum())]
    to_uv1 = np.linalg.lstsq(basis, mesh.uvs1[front], rcond=None)[0]
    emission = unit_floats(model.materials[0].emissive_texture.image)
    h, w = emission.shape[:2]
    expected, observed = [], []
    for x in np.linspace(-0.9, 0.9, 40):
        for y in np.linspace(-0.9, 0.9, 40):
            uv1 = np.array([x, y, 1.0]) @ to_uv1
            texel = emission[min(int(uv1[1] * h), h - 1), min(int(uv1[0] * w), w - 1), :3].mean()
            px = project(scene, size, (x, y, 1.0)).astype(int)
            expected.append(texel > 0.5)
            observed.append((lit[px[1], px[0], :3] - dark[px[1], px[0], :3]).max() > 0.15)
    expected, observed = np.array(expected), np.array(observed)
    assert 0.02 < expected.mean() < 0.5  # the logo is part of the face
    agreement = (expected == observed).mean()
    assert agreement > 0.95, agreement
    # read at TEXCOORD_0 instead, the same texture would put its glow elsewhere
    on_uv0 = np.linalg.lstsq(basis, mesh.uvs[front], rcond=None)[0]
    wrong = [emission[min(int(uv[1] * h), h - 1), min(int(uv[0] * w), w - 1), :3].mean() > 0.5
             for uv in (np.array([x, y, 1.0]) @ on_uv0 for x in np.linspace(-0.9, 0.9, 40) for y in np.linspace(-0.9, 0.9, 40))]
    assert (np.array(wrong) == observed).mean() < agreement - 0.05


# --- OrientationTest ------------------------------------------------------------------------
ORIENTATION = CONFORMANCE / "OrientationTest" / "OrientationTest.glb"
FACES = {  # arrow -> (azimuth, elevation) looking at its face, its colour
    "X1": (90, 0, "red"), "X2": (-90, 0, "cyan"), "Y1": (0, 90, "green"), "Y2": (0, -90, "magenta"),
    "Z1": (0, 0, "blue"), "Z2": (180, 0, "yellow"),
}


def colour_mask(image, colour):
    r, g, b = image[..., 0], image[..., 1], image[..., 2]

    def low(a, ref):
        return a < 0.3 * ref

    masks = {"red": low(g, r) & low(b, r), "green": low(r, g) & low(b, g), "blue": low(r, b) & low(g, b),
             "cyan": low(r, g) & low(r, b), "magenta": low(g, r) & low(g, b), "yellow": low(b, r) & low(b, g)}
    return masks[colour] & (image[..., :3].max(axis=2) > 0.15)


def misalignment(image, scene, size, target) -> float:
    """How far the target's centre (its own vertices: no node transform) lies off the long
    axis of the arrow's pixels, as a share of their length."""
    ys, xs = np.nonzero(image)
    points = np.c_[xs, ys].astype(float)
    centre = points.mean(axis=0)
    axis = np.linalg.svd(points - centre, full_matrices=False)[2][0]
    t = project(scene, size, target) - centre
    return abs(t[0] * axis[1] - t[1] * axis[0]) / np.ptp((points - centre) @ axis)


@pytest.mark.parametrize("arrow", sorted(FACES))
def test_each_arrow_points_at_its_target(renderer, arrow):
    size = (200, 200)
    azimuth, elevation, colour = FACES[arrow]
    view = ViewRequest(azimuth=float(azimuth), elevation=float(elevation))
    image, scene = draw(renderer, ORIENTATION, size, view=view)
    target = next(m.positions.mean(axis=0) for m, _ in objects(scene) if m.name == f"TargetMesh{arrow}")
    mask = colour_mask(image, colour)
    assert mask.sum() > 300
    assert misalignment(mask, scene, size, target) < 0.02

    if arrow == "X1":  # the measure sees a 10 degree turn of the arrow about its face's normal
        def turned(scene):
            def turn(obj):
                if obj.mesh.name != "ArrowMeshX1":
                    return obj
                p = obj.mesh.positions.astype(np.float64)
                c = p.mean(axis=0)
                a = np.radians(10.0)
                q = p - c
                q[:, 1], q[:, 2] = np.cos(a) * q[:, 1] - np.sin(a) * q[:, 2], np.sin(a) * q[:, 1] + np.cos(a) * q[:, 2]
                return replace(obj, mesh=replace(obj.mesh, positions=(q + c).astype(np.float32)))
            return replace(scene, extras=tuple(turn(o) for o in scene.extras))

        wrong, _ = draw(renderer, ORIENTATION, size, view=view, scene_edit=turned)
        assert misalignment(colour_mask(wrong, colour), scene, size, target) > 0.03
