"""A loaded material's alpha, measured in rendered pixels: glTF 2.0's rule (and OBJ/MTL's).

glTF 2.0 (§3.9.2, "Alpha Coverage"): alpha = baseColorFactor.a · baseColorTexture.a ·
COLOR_0.a, applied once; MASK draws where alpha >= alphaCutoff (default 0.5), BLEND
blends with it, OPAQUE ignores it (alpha 1). OBJ/MTL: alpha = d · map_d, once.

Each model is a head-on quad filling most of the frame, written by the test: glTF as JSON
with a data: URI buffer and an embedded PNG, OBJ as text with an MTL and a PNG. Its
texture's alpha runs 0 -> 1 linearly from left to right (or is constant), so the share
of the quad that MASK keeps is the share of s in [0, 1] where the product reaches the
cutoff, computed below from the formula.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpkit.scenes.model_scene import model_scene
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

SIZE = (200, 200)
BACKGROUND = np.array([255, 255, 255, 0])  # the clear colour (1, 1, 1, 0)
RGB = (200, 80, 40)
RAMP_WIDTH = 256
CLAMP = {"wrapS": 33071, "wrapT": 33071}


def ramp_texture(rgb=RGB) -> np.ndarray:
    """RGBA8, alpha = column index: texel i (centre s = (i + 0.5) / 256) holds i / 255, so
    bilinear sampling gives alpha(s) = (256 s - 0.5) / 255, within 0.2 % of s."""
    pixels = np.empty((4, RAMP_WIDTH, 4), np.uint8)
    pixels[..., :3] = rgb
    pixels[..., 3] = np.arange(RAMP_WIDTH, dtype=np.uint8)
    return pixels


def constant_texture(alpha: int | None, rgb=RGB) -> np.ndarray:
    """4 x 4 texels of one colour; RGB only (no alpha channel) when ``alpha`` is None."""
    return np.broadcast_to(np.array([*rgb] + ([] if alpha is None else [alpha]), np.uint8),
                           (4, 4, 3 if alpha is None else 4)).copy()


def texture_alpha(pixels: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The texture's alpha at s as the sampler reads it (1 without an alpha channel)."""
    if pixels.shape[2] == 3:
        return np.ones_like(s)
    if pixels.shape[1] == RAMP_WIDTH:
        return np.clip((RAMP_WIDTH * s - 0.5) / 255.0, 0.0, 1.0)
    return np.full_like(s, pixels[0, 0, 3] / 255.0)


def gltf_quad(tmp_path: Path, pixels: np.ndarray, *, vertex_color=None, name="quad.gltf", **material) -> Path:
    """One quad facing +z with a base colour texture (embedded PNG, clamped) and an optional
    COLOR_0 (a float RGBA, or a uint8 RGBA written as normalised unsigned bytes)."""
    b = GltfBuilder()
    texture = b.texture(b.png_image(pixels, uri="data"), sampler=CLAMP)
    pbr = material.pop("pbr", {})
    index = b.material(name="m", pbrMetallicRoughness={"baseColorTexture": {"index": texture}, "metallicFactor": 0.0,
                                                       **pbr}, **material)
    attributes = {"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS}
    if vertex_color is not None:
        colors = np.tile(np.asarray(vertex_color), (4, 1))
        attributes["COLOR_0"] = b.accessor(colors, normalized=colors.dtype == np.uint8)
    b.node(mesh=b.mesh(attributes, indices=QUAD_INDICES, material=index))
    return b.write_gltf(tmp_path / name, embed=True)


OBJ_QUAD = ("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
            "usemtl m\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")  # OBJ's t runs up: row 0 at the top


def obj_quad(tmp_path: Path, mtl: str, images: dict[str, np.ndarray]) -> Path:
    for file, pixels in images.items():
        Image.fromarray(pixels).save(tmp_path / file)
    (tmp_path / "quad.mtl").write_text("newmtl m\nKs 0 0 0\n" + mtl)
    path = tmp_path / "quad.obj"
    path.write_text("mtllib quad.mtl\n" + OBJ_QUAD)
    return path


def render(renderer, path: Path):
    """(RGBA8 picture, the quad's pixel mask) of a model drawn with its materials."""
    from bumpkit.scenes.framing import ViewRequest

    # head-on (--view 0,0): the quad fills the frame face to face
    scene, technique, params = model_scene(path, aspect=SIZE[0] / SIZE[1], view=ViewRequest(azimuth=0.0, elevation=0.0))
    renderer.resize(SIZE)
    image = renderer.render(scene, technique, 0.0, params)
    return image, quad_pixels(scene)


def over_background(image: np.ndarray) -> np.ndarray:
    """A straight-alpha picture (what the renderer writes) composited over the clear colour."""
    a = image[..., 3:4].astype(np.float64) / 255.0
    return image[..., :3] * a + BACKGROUND[:3] * (1.0 - a)


def quad_pixels(scene) -> np.ndarray:
    """Pixels whose centre the quad x, y in [-1, 1] covers, through the scene's camera."""
    aspect = SIZE[0] / SIZE[1]
    corners = []
    for x, y in ((-1.0, -1.0), (1.0, 1.0)):
        clip = scene.camera.projection(aspect) @ scene.camera.view() @ np.array([x, y, 0.0, 1.0])
        ndc = clip[:2] / clip[3]
        corners.append(((ndc[0] + 1) / 2 * SIZE[0], (1 - ndc[1]) / 2 * SIZE[1]))
    (x0, y1), (x1, y0) = corners
    cx, cy = np.arange(SIZE[0]) + 0.5, np.arange(SIZE[1]) + 0.5
    inside = ((cy >= y0) & (cy <= y1))[:, None] & ((cx >= x0) & (cx <= x1))[None, :]
    assert 0.5 < inside.mean() < 0.95  # the quad fills most of the frame
    return inside


def drawn(image: np.ndarray) -> np.ndarray:
    """Pixels that differ from the background."""
    return np.any(image != BACKGROUND, axis=2)


def expected_share(factor_alpha, pixels, vertex_alpha, cutoff) -> float:
    """The share of s in [0, 1] where baseColorFactor.a · texture alpha · COLOR_0.a >= cutoff."""
    s = (np.arange(100000) + 0.5) / 100000
    return float(np.mean(factor_alpha * texture_alpha(pixels, s) * vertex_alpha >= cutoff))


MASK_CASES = [
    # id, baseColorFactor.a, texture, COLOR_0 (None: no attribute), alphaCutoff (None: default)
    ("ramp-default-cutoff", 1.0, "ramp", None, None),
    ("ramp-factor-0.8", 0.8, "ramp", None, 0.4),
    ("ramp-color0-float-0.5", 1.0, "ramp", np.float32([1, 1, 1, 0.5]), 0.2),
    ("ramp-color0-unorm8-128", 1.0, "ramp", np.uint8([255, 255, 255, 128]), 0.2),
    ("ramp-color0-vec3", 1.0, "ramp", np.float32([1, 1, 1]), 0.25),
    ("factor-0.5-cutoff-0.4-visible", 0.5, 255, None, 0.4),
    ("factor-0.5-cutoff-0.6-invisible", 0.5, 255, None, 0.6),
    ("factor-0.5-texture-0.5-cutoff-0.2-visible", 0.5, 128, None, 0.2),
    ("factor-0.5-texture-0.5-cutoff-0.3-invisible", 0.5, 128, None, 0.3),
    ("rgb-texture-factor-0.6-cutoff-0.5-visible", 0.6, None, None, 0.5),
    ("rgb-texture-factor-0.6-cutoff-0.7-invisible", 0.6, None, None, 0.7),
]


@pytest.mark.parametrize("factor_alpha, texture, vertex_color, cutoff", [c[1:] for c in MASK_CASES],
                         ids=[c[0] for c in MASK_CASES])
def test_gltf_mask_keeps_the_share_where_alpha_reaches_the_cutoff(renderer, tmp_path, factor_alpha, texture,
                                                                  vertex_color, cutoff):
    pixels = ramp_texture() if texture == "ramp" else constant_texture(texture)
    material = {"alphaMode": "MASK", "pbr": {"baseColorFactor": [1.0, 1.0, 1.0, factor_alpha]}}
    if cutoff is not None:
        material["alphaCutoff"] = cutoff
    image, quad = render(renderer, gltf_quad(tmp_path, pixels, vertex_color=vertex_color, **material))
    vertex_alpha = 1.0 if vertex_color is None or len(vertex_color) == 3 else (
        vertex_color[3] / 255.0 if vertex_color.dtype == np.uint8 else float(vertex_color[3]))
    expected = expected_share(factor_alpha, pixels, vertex_alpha, 0.5 if cutoff is None else cutoff)
    visible = drawn(image)
    assert visible[quad].mean() == pytest.approx(expected, abs=0.01)
    assert not visible[~quad].any()
    # MASK: each pixel is either the opaque surface or untouched background
    assert set(np.unique(image[..., 3][visible])) <= {255}


@pytest.mark.parametrize("cutoff, share", [(0.25, 0.75), (0.5, 0.5), (0.75, 0.25)])
def test_gltf_mask_cutoffs_on_a_linear_ramp(renderer, tmp_path, cutoff, share):
    """The figures of the specification's own example: a 0 -> 1 ramp keeps 1 - cutoff."""
    image, quad = render(renderer, gltf_quad(tmp_path, ramp_texture(), alphaMode="MASK", alphaCutoff=cutoff))
    assert drawn(image)[quad].mean() == pytest.approx(share, abs=0.01)
    # the cut runs across the ramp at s = cutoff: the kept part is the right-hand one
    columns = np.flatnonzero(quad.any(axis=0))
    kept = drawn(image)[quad.any(axis=1)][:, columns].mean(axis=0)
    edge = columns[0] + cutoff * len(columns)
    assert np.all(kept[columns < edge - 1.5] == 0) and np.all(kept[columns > edge + 1.5] == 1)


def test_gltf_opaque_ignores_every_alpha(renderer, tmp_path):
    """OPAQUE: a texture alpha of 0..1, a factor alpha of 0.3 and a COLOR_0 alpha of 0.2
    change nothing: the quad is fully covered, PNG alpha 255, the colour the same as the
    fully opaque material's."""
    low = gltf_quad(tmp_path, ramp_texture(), name="low.gltf", vertex_color=np.float32([1, 1, 1, 0.2]),
                    pbr={"baseColorFactor": [1.0, 1.0, 1.0, 0.3]})
    opaque = gltf_quad(tmp_path, constant_texture(255), name="opaque.gltf")
    image, quad = render(renderer, low)
    reference, _ = render(renderer, opaque)
    assert drawn(image)[quad].all()
    assert np.all(image[..., 3][quad] == 255)
    np.testing.assert_array_equal(image, reference)


@pytest.mark.parametrize("factor_alpha, texture_alpha_value, vertex_color", [
    (0.5, 255, None),
    (1.0, 128, None),
    (1.0, 255, np.float32([1, 1, 1, 0.5])),
], ids=["factor", "texture", "color0"])
def test_gltf_blend_mixes_by_alpha_once(renderer, tmp_path, factor_alpha, texture_alpha_value, vertex_color):
    """BLEND of alpha 0.5 (from the factor, the texture or COLOR_0): the 50 % mix of the
    opaque surface's colour and the background, within 2/255."""
    blended = gltf_quad(tmp_path, constant_texture(texture_alpha_value), name="blend.gltf", vertex_color=vertex_color,
                        alphaMode="BLEND", pbr={"baseColorFactor": [1.0, 1.0, 1.0, factor_alpha]})
    image, quad = render(renderer, blended)
    reference, _ = render(renderer, gltf_quad(tmp_path, constant_texture(255), name="opaque.gltf"))
    alpha = factor_alpha * texture_alpha_value / 255.0 * (1.0 if vertex_color is None else float(vertex_color[3]))
    expected = alpha * reference[..., :3].astype(np.float64) + (1 - alpha) * BACKGROUND[:3]
    np.testing.assert_allclose(over_background(image)[quad], expected[quad], atol=2.0)
    np.testing.assert_allclose(image[..., 3][quad], 255 * alpha, atol=2.0)


def test_gltf_color0_rgb_multiplies_the_base_colour(renderer, tmp_path):
    """COLOR_0's RGB is a factor of the base colour, like baseColorFactor's."""
    tint = (0.5, 1.0, 0.25)
    image, quad = render(renderer, gltf_quad(tmp_path, constant_texture(255), name="c.gltf",
                                             vertex_color=np.float32([*tint, 1.0])))
    reference, _ = render(renderer, gltf_quad(tmp_path, constant_texture(255), name="f.gltf",
                                              pbr={"baseColorFactor": [*tint, 1.0]}))
    assert np.abs(image.astype(int) - reference.astype(int))[quad].max() <= 1


@pytest.mark.parametrize("mtl, images, share", [
    ("map_d ramp.png\n", {"ramp.png": ramp_texture()}, 0.5),
    ("d 0.8\nmap_d ramp.png\n", {"ramp.png": ramp_texture()}, 1 - 0.5 / 0.8),
    # the colour map carries the same alpha that map_d names: still applied once
    ("map_Kd ramp.png\nmap_d ramp.png\n", {"ramp.png": ramp_texture()}, 0.5),
    # an alpha map of another size than the colour map
    ("map_Kd c.png\nmap_d ramp.png\n", {"c.png": constant_texture(None), "ramp.png": ramp_texture()}, 0.5),
], ids=["map_d", "d-and-map_d", "map_Kd-is-map_d", "sizes-differ"])
def test_obj_mtl_alpha_is_d_times_map_d_once(renderer, tmp_path, mtl, images, share):
    image, quad = render(renderer, obj_quad(tmp_path, mtl, images))  # map_d: MASK at 0.5
    assert drawn(image)[quad].mean() == pytest.approx(share, abs=0.01)


def test_obj_mtl_d_blends_and_colour_alpha_is_not_coverage(renderer, tmp_path):
    """``d 0.5`` without map_d: BLEND by 0.5, though map_Kd's own alpha is 0.5 too (MTL's
    coverage is d and map_d; the colour map's alpha is not a second factor)."""
    image, quad = render(renderer, obj_quad(tmp_path, "d 0.5\nmap_Kd c.png\n", {"c.png": constant_texture(128)}))
    reference, _ = render(renderer, obj_quad(tmp_path, "map_Kd c.png\n", {"c.png": constant_texture(255)}))
    expected = 0.5 * reference[..., :3].astype(np.float64) + 0.5 * BACKGROUND[:3]
    np.testing.assert_allclose(over_background(image)[quad], expected[quad], atol=2.0)
    np.testing.assert_allclose(image[..., 3][quad], 127.5, atol=2.0)
