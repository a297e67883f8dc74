"""NormalTangentMirrorTest (tests/data/conformance, CC-BY 4.0, Copyright 2017-2018 Analytical
Graphics, Inc., model and textures by Ed Mackey) with the default camera and glTF's own core:
its metal half lights like its non-metal half.

The board has two blocks of 5 rows x 4 cells: a real bump (the geometry cell), then three
normal-mapped flat quads: the map as it is, mirrored in v and in u (supplied tangents with
w = -1). A renderer that mishandles the bitangent sign (w) shows the mirrored cells lit from
the wrong side, as if turned over. Measured by pixels, on a disc of sample points in each
cell projected through the scene's camera (the geometry cell's points on its bump):

* shape within a block: the luminance of each normal-mapped cell correlates with the
  geometry cell of its row (Pearson r >= ``MIN_CORRELATION``), in the metal block as in the
  dielectric one;
* shape across the blocks: the direction of the luminance gradient (a plane fitted over the
  disc) of each metal cell is within ``MAX_GRADIENT_ANGLE`` of the dielectric cell in the same
  place (both are lit from above: the studio's sky, the light);
* the check can fail: the same model with its tangents' w forced to +1 (supplied handedness
  ignored) breaks the correlation of the mirrored cells in both blocks. (It turns both
  blocks alike, so the gradient angle, which compares the blocks with each other, is not
  what it breaks: that one is for faults of one block's path alone.)
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from bumpkit.scenes.model_scene import model_scene

MODEL = Path(__file__).resolve().parents[1] / "data" / "conformance" / "NormalTangentMirrorTest" / "NormalTangentMirrorTest.glb"
SIZE = (480, 360)
MIN_CORRELATION = 0.85   # measured 0.90..0.98 (llvmpipe); ignoring w gives -0.73..0.85
MAX_GRADIENT_ANGLE = 25.0  # degrees
COLUMNS = {"dielectric": (-1.275, -0.955, -0.629, -0.291), "metal": (0.30, 0.62, 0.941, 1.264)}
"""Cell centres' x: geometry, normal map, v mirror, u mirror (the mesh's quads, 0.3 wide)."""
ROWS = (-0.8, -0.4, 0.0, 0.4, 0.8)
DISC = 0.1
"""Sample radius about a cell's centre: inside the bump (radius 0.15) and its shading."""

pytestmark = pytest.mark.skipif(not MODEL.is_file(), reason="the conformance model is not present")


def luminance(image: np.ndarray) -> np.ndarray:
    """Rec. 709 luminance of the encoded picture, in [0, 1]."""
    return image[..., :3].astype(np.float64) / 255.0 @ np.array([0.2126, 0.7152, 0.0722])


class Cells:
    """Sample points of each cell, projected to pixels once per scene."""

    def __init__(self, scene):
        self.scene = scene
        grid = np.linspace(-DISC, DISC, 21)
        gx, gy = np.meshgrid(grid, -grid)
        inside = np.hypot(gx, gy) <= DISC
        self.dx, self.dy = gx[inside], gy[inside]
        # the geometry cells' bump is round: its height as a function of the distance from
        # the centre, read off the first geometry cell's vertices
        p = scene.mesh.positions
        cx, cy = COLUMNS["dielectric"][0], ROWS[-1]
        near = (np.abs(p[:, 0] - cx) < 0.15) & (np.abs(p[:, 1] - cy) < 0.15)
        radius = np.hypot(p[near, 0] - cx, p[near, 1] - cy)
        order = np.argsort(radius)
        self.bump = np.interp(np.hypot(self.dx, self.dy), radius[order], p[near, 2][order])

    def samples(self, lum: np.ndarray, x: float, y: float, geometry: bool) -> np.ndarray:
        """Bilinear luminance at the cell's sample points (on the bump for a geometry cell)."""
        z = self.bump if geometry else np.zeros_like(self.dx)
        points = np.stack([x + self.dx, y + self.dy, z, np.ones_like(z)], axis=1)
        camera = self.scene.camera
        clip = (camera.projection(SIZE[0] / SIZE[1]) @ camera.view() @ points.T).T
        ndc = clip[:, :3] / clip[:, 3:]
        px = (ndc[:, 0] + 1.0) / 2.0 * SIZE[0] - 0.5
        py = (1.0 - ndc[:, 1]) / 2.0 * SIZE[1] - 0.5
        x0, y0 = np.floor(px).astype(int), np.floor(py).astype(int)
        fx, fy = px - x0, py - y0
        return (lum[y0, x0] * (1 - fx) * (1 - fy) + lum[y0, x0 + 1] * fx * (1 - fy)
                + lum[y0 + 1, x0] * (1 - fx) * fy + lum[y0 + 1, x0 + 1] * fx * fy)

    def gradient(self, values: np.ndarray) -> np.ndarray:
        """(a, b) of the least-squares plane L = a dx + b dy + c over the disc."""
        design = np.stack([self.dx, self.dy, np.ones_like(self.dx)], axis=1)
        return np.linalg.lstsq(design, values, rcond=None)[0][:2]


def measure(image: np.ndarray, cells: Cells) -> tuple[dict, np.ndarray]:
    """({block: (rows, 3) correlations with the row's geometry cell}, (rows, 4) angles in
    degrees between the metal and the dielectric cell's luminance gradient)."""
    lum = luminance(image)
    correlations, gradients = {}, {}
    for block, xs in COLUMNS.items():
        r, g = [], []
        for y in ROWS:
            cell = [cells.samples(lum, x, y, geometry=k == 0) for k, x in enumerate(xs)]
            r.append([np.corrcoef(cell[0], c)[0, 1] for c in cell[1:]])
            g.append([cells.gradient(c) for c in cell])
        correlations[block], gradients[block] = np.array(r), np.array(g)
    a, b = gradients["metal"], gradients["dielectric"]
    cosine = (a * b).sum(-1) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
    return correlations, np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))


@pytest.fixture(scope="module")
def loaded():
    return model_scene(MODEL, aspect=SIZE[0] / SIZE[1])  # the default camera, the file's own (pbr) material


def test_metal_half_lights_like_the_dielectric_half(renderer, loaded):
    scene, technique, params = loaded
    assert params["lighting"] == "pbr"
    renderer.resize(SIZE)
    correlations, angles = measure(renderer.render(scene, technique, 0.0, params), Cells(scene))
    for block, r in correlations.items():
        assert r.min() >= MIN_CORRELATION, f"{block}: normal-mapped cells vs the geometry cell, r = {np.round(r, 3).tolist()}"
    assert angles.max() <= MAX_GRADIENT_ANGLE, f"metal vs dielectric gradient angles {np.round(angles, 1).tolist()}"


def test_the_check_fails_when_the_supplied_handedness_is_ignored(renderer, loaded):
    scene, technique, params = loaded
    tangents = scene.mesh.tangents.copy()
    assert set(np.unique(tangents[:, 3])) == {-1.0, 1.0}, "the model supplies mirrored tangents"
    tangents[:, 3] = 1.0
    broken = replace(scene, mesh=replace(scene.mesh, tangents=tangents))
    renderer.resize(SIZE)
    correlations, _ = measure(renderer.render(broken, technique, 0.0, params), Cells(scene))
    for block, r in correlations.items():
        mirrored = r[:, 1:]  # the v- and u-mirrored columns
        assert mirrored.min() < 0.5, f"{block}: {np.round(mirrored, 3).tolist()}"
        assert r[:, 0].min() >= MIN_CORRELATION, "the unmirrored column does not depend on w"
