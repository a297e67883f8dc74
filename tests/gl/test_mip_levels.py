"""Mip levels given one by one (bumpkit.gl.mip_levels): each level samples as given, by
the direct upload and by the build_mipmaps fallback alike, and an environment's chain
draws as before."""

import numpy as np
import pytest

from bumpkit.gl import mip_levels

VERTEX = """#version 410
void main() { vec2 p = vec2(gl_VertexID & 1, gl_VertexID >> 1) * 4.0 - 1.0; gl_Position = vec4(p, 0.0, 1.0); }"""
FRAGMENT = """#version 410
uniform sampler2D chain;
uniform float lod;
out vec4 colour;
void main() { colour = vec4(textureLod(chain, vec2(0.3, 0.6), lod).rgb, 1.0); }"""


def _levels(components: int) -> list[np.ndarray]:
    """Six levels from 64 x 32 down to 2 x 1, level k all (k + 1) / 8 (plus 0.01 per channel)."""
    return [np.full((32 >> k, 64 >> k, components), (k + 1) / 8.0, np.float32) + np.arange(components) * 0.01
            for k in range(6)]


def _sampled(ctx, tex, lods) -> np.ndarray:
    program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
    target = ctx.texture((1, 1), 4, dtype="f4")
    fbo = ctx.framebuffer([target])
    vao = ctx.vertex_array(program, [])
    tex.filter = (ctx.NEAREST_MIPMAP_NEAREST, ctx.NEAREST)
    out, previous = [], ctx.fbo
    try:
        fbo.use()
        tex.use(location=3)
        program["chain"] = 3
        for lod in lods:
            program["lod"] = float(lod)
            vao.render(mode=ctx.TRIANGLE_STRIP, vertices=3)
            out.append(np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32)[:3])
    finally:
        kept = ()
        if previous is not None:
            previous.use()  # not the released one: binding a deleted framebuffer is an error
        else:
            kept = (fbo, target)  # nothing to go back to: left bound, and so not released
        for thing in (vao, fbo, target, program):
            if thing not in kept:
                thing.release()
    return np.array(out)


@pytest.mark.gl
@pytest.mark.parametrize("direct", [True, False], ids=["direct", "build_mipmaps"])
@pytest.mark.parametrize("components,dtype", [(3, "f2"), (2, "f4"), (4, "f2")])
def test_each_level_samples_as_given(ctx, monkeypatch, direct, components, dtype):
    if direct:
        assert mip_levels.direct_upload_available()  # bumpkit's contexts are EGL's here
    else:
        monkeypatch.setattr(mip_levels, "direct_upload_available", lambda: False)
    levels = _levels(components)
    tex = mip_levels.upload_levels(ctx, levels, dtype=dtype)
    try:
        got = _sampled(ctx, tex, range(6))
    finally:
        tex.release()
    want = np.array([np.resize(level[0, 0], 3) if components >= 3 else [*level[0, 0], 0.0] for level in levels])
    assert np.allclose(got, want, atol=1e-3), (got, want)
    # past the last given level the chain is clamped there (complete at 6 levels, not 1 x 1)
    assert np.allclose(_sampled_last(ctx, levels, dtype), want[-1], atol=1e-3)


def _sampled_last(ctx, levels, dtype):
    tex = mip_levels.upload_levels(ctx, levels, dtype=dtype)
    try:
        return _sampled(ctx, tex, [9.0])[0]
    finally:
        tex.release()


@pytest.mark.gl
def test_the_environment_draws_the_same_by_either_upload(ctx, monkeypatch):
    """A silver sphere lit by the studio: the picture with the chain uploaded directly
    equals the one with build_mipmaps and written levels, pixel for pixel."""
    from bumpkit.render import Renderer
    from tests.render.test_environment import metal_sphere

    pictures = []
    for direct in (True, False):
        monkeypatch.setattr(mip_levels, "direct_upload_available", lambda d=direct: d)
        fresh = Renderer(ctx, size=(96, 72))  # its own environment textures
        try:
            pictures.append(metal_sphere(fresh, "pbr"))
        finally:
            fresh.release()
    assert pictures[0][..., 3].any() and pictures[0][..., :3].std() > 10  # a lit sphere, not a blank
    assert np.array_equal(pictures[0], pictures[1])


@pytest.mark.gl
def test_the_direct_upload_leaves_the_units_bindings_as_they_were(ctx):
    """The renderer binds a draw's maps before it makes the environment's textures: the
    upload must not take a unit's texture away (it would draw the wrong map)."""
    import ctypes

    gl = mip_levels._egl_functions()[1]
    value = ctypes.c_int()

    def get(what):
        gl["glGetIntegerv"](what, ctypes.byref(value))
        return value.value

    colour = ctx.texture((2, 2), 4)
    colour.use(location=0)
    alignment = get(mip_levels.GL_UNPACK_ALIGNMENT)
    chain = mip_levels.upload_levels(ctx, _levels(3))
    try:
        # moderngl itself makes textures on a unit of its own (the last); unit 0 keeps the map
        assert get(mip_levels.GL_ACTIVE_TEXTURE) != 0x84C0
        assert get(mip_levels.GL_UNPACK_ALIGNMENT) == alignment
        gl["glActiveTexture"](0x84C0)  # GL_TEXTURE0
        assert get(mip_levels.GL_TEXTURE_BINDING_2D) == colour.glo
    finally:
        chain.release()
        colour.release()
