"""The GPU's sRGB decode (``GL_SRGB8_ALPHA8``, gl/textures.py) against the numpy oracle
(:func:`bumpkit.maps.color_space.srgb_decode`): every 8-bit level, and mipmaps made in
linear light."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.gl.textures import color_texture
from bumpkit.maps.color_space import srgb_decode, srgb_encode

FETCH = """#version 410
uniform sampler2D color;
uniform int lod;
out vec4 frag;
void main() { frag = texelFetch(color, ivec2(gl_FragCoord.xy), lod); }
"""
DECODE_TOLERANCE = 1.5e-3
"""Largest |GPU - oracle| in linear light for one level: llvmpipe decodes by a polynomial
fit, not a table; 1.2e-3 at worst (near level 218), a third of an 8-bit sRGB step."""
MIP_TOLERANCE = 1.5
"""Largest |GPU - oracle| of a generated level, in 8-bit sRGB steps (1.17 seen: the level is
rounded to 8 bits, and read back through the decode above); the oracle rounds each
level to 8 bits as the texture stores it; a filter in encoded values misses by ~50 steps."""


@pytest.fixture
def fetch(ctx):
    """fetch(tex, lod): the texels of level ``lod`` as the sampler returns them (float32 RGBA)."""
    prog = ctx.program(vertex_shader="#version 410\nin vec2 p; void main() { gl_Position = vec4(p, 0, 1); }",
                       fragment_shader=FETCH)
    vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], np.float32).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    target = ctx.texture((64, 64), 4, dtype="f4")
    fbo = ctx.framebuffer([target])

    def texels(tex, lod: int) -> np.ndarray:
        w, h = max(1, tex.width >> lod), max(1, tex.height >> lod)
        fbo.use()
        fbo.viewport = (0, 0, w, h)
        tex.use(0)
        prog["color"] = 0
        prog["lod"] = lod
        vao.render()
        return np.frombuffer(fbo.read(viewport=(0, 0, w, h), components=4, dtype="f4"), np.float32).reshape(h, w, 4).copy()

    yield texels
    ctx.detect_framebuffer(0).use()  # not ours, bound while ours is released (as Renderer does)
    for obj in (vao, vbo, prog, fbo, target):
        obj.release()


def every_level() -> np.ndarray:
    """16 x 16 RGBA8: texel k holds level k in R, 255 - k in G, (7 k) mod 256 in B, k in A."""
    k = np.arange(256).reshape(16, 16)
    return np.stack([k, 255 - k, (7 * k) % 256, k], axis=2).astype(np.uint8)


def test_every_8bit_level_decodes_as_the_numpy_oracle(ctx, fetch):
    texels = every_level()
    tex = color_texture(ctx, texels, srgb=True)
    try:
        got = fetch(tex, 0)
    finally:
        tex.release()
    want = srgb_decode(texels[..., :3] / 255.0)
    assert np.abs(got[..., :3] - want).max() <= DECODE_TOLERANCE
    # within half a step: re-encoding gives back the stored level
    np.testing.assert_array_equal(np.round(srgb_encode(got[..., :3]) * 255.0), texels[..., :3])
    np.testing.assert_allclose(got[..., 3], texels[..., 3] / 255.0, atol=1e-6)  # alpha is not decoded


def test_an_rgb_image_decodes_alike_and_samples_alpha_1(ctx, fetch):
    """uint8 RGB is uploaded as a 3-component sRGB texture (no RGBA copy): the same decode."""
    texels = np.ascontiguousarray(every_level()[..., :3])
    tex = color_texture(ctx, texels, srgb=True)
    try:
        got = fetch(tex, 0)
    finally:
        tex.release()
    assert np.abs(got[..., :3] - srgb_decode(texels / 255.0)).max() <= DECODE_TOLERANCE
    np.testing.assert_array_equal(got[..., 3], 1.0)


def linear_light_mips(texels: np.ndarray, count: int) -> list[np.ndarray]:
    """The oracle's chain: each level the 2 x 2 box of the last one's decoded RGB (alpha as
    it is), stored again as 8-bit sRGB."""
    levels, level = [], texels
    for _ in range(count):
        h, w = level.shape[0] // 2, level.shape[1] // 2
        rgb = srgb_decode(level[..., :3] / 255.0).astype(np.float64).reshape(h, 2, w, 2, 3).mean(axis=(1, 3))
        alpha = (level[..., 3] / 255.0).reshape(h, 2, w, 2).mean(axis=(1, 3))
        level = np.round(np.concatenate([srgb_encode(rgb), alpha[..., None]], axis=2) * 255.0).astype(np.uint8)
        levels.append(level)
    return levels


def test_mipmaps_of_an_srgb_texture_are_made_in_linear_light(ctx, fetch):
    rng = np.random.default_rng(7)
    texels = rng.integers(0, 256, (64, 64, 4), dtype=np.uint8)
    texels[::2, ::2, :3], texels[1::2, 1::2, :3] = 0, 255  # black and white meet in every box
    tex = color_texture(ctx, texels, srgb=True, mipmaps=True)
    try:
        for lod, want in enumerate(linear_light_mips(texels, 4), start=1):
            got = fetch(tex, lod)
            steps = np.abs(srgb_encode(got[..., :3]) * 255.0 - want[..., :3])
            assert steps.max() <= MIP_TOLERANCE, (lod, steps.max())
            assert np.abs(got[..., 3] * 255.0 - want[..., 3]).max() <= MIP_TOLERANCE
    finally:
        tex.release()


def test_an_srgb_texture_holds_8bit_texels(ctx):
    with pytest.raises(ValueError, match="8-bit"):
        color_texture(ctx, np.zeros((1, 1, 4), np.float32), srgb=True, dtype="f2")


@pytest.mark.parametrize("shape", [(64, 64, 3), (32, 8, 4)])
def test_8bit_mipmaps_made_on_the_cpu_are_the_drivers_box(ctx, fetch, shape):
    """cpu_mips: each level is the 2 x 2 box of the last, (a + b + c + d + 2) // 4, read back
    exactly as given, and within ``lod`` steps at level ``lod`` of what glGenerateMipmap
    makes of the same texels."""
    from bumpkit.gl.textures import box_mips

    rng = np.random.default_rng(3)
    texels = rng.integers(0, 256, shape, dtype=np.uint8)
    levels = box_mips(texels)
    assert len(levels) == 1 + int(np.log2(max(shape[:2])))
    ours = color_texture(ctx, texels, mipmaps=True, cpu_mips=True)
    generated = color_texture(ctx, texels, mipmaps=True)
    try:
        for lod in range(1, len(levels)):
            h, w = levels[lod].shape[:2]
            previous = levels[lod - 1].astype(int)
            if previous.shape[0] > 1 and previous.shape[1] > 1:  # the formula, where both sides halve
                box = (previous[0::2, 0::2] + previous[1::2, 0::2] + previous[0::2, 1::2] + previous[1::2, 1::2] + 2) // 4
                np.testing.assert_array_equal(levels[lod], box)
            got = np.round(fetch(ours, lod)[..., :shape[2]] * 255.0)
            np.testing.assert_array_equal(got, levels[lod])
            driver = np.round(fetch(generated, lod)[..., :shape[2]] * 255.0)
            # llvmpipe's generated levels round up more often (a mean 0.37 steps above the exact
            # box at level 1); each level may add one step to the last one's difference
            assert np.abs(driver - levels[lod]).max() <= lod, lod
    finally:
        ours.release()
        generated.release()
    assert box_mips(np.zeros((6, 4, 3), np.uint8)) is None  # an odd side: left to the driver
