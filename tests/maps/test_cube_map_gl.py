"""The normalisation cube map as OpenGL samples it: the texel found is the one pointing there."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bumpkit.maps import normalization_cube_map

GLSL = Path(__file__).with_name("glsl")


@pytest.mark.parametrize("bits", [8, None], ids=["rgb8", "rgb32f"])
def test_gl_lookup_returns_the_direction(ctx, bits):
    import moderngl

    size, width, height = 8, 64, 48
    directions = np.random.default_rng(0).normal(size=(height, width, 3)).astype(np.float32)
    faces = normalization_cube_map(size, bits=bits)
    dtype = "f1" if bits == 8 else "f4"
    resources = []
    previous = ctx.fbo or ctx.detect_framebuffer()  # bound again before ours is released
    try:
        cube = ctx.texture_cube((size, size), 3, faces.tobytes(), dtype=dtype)
        lookups = ctx.texture((width, height), 3, directions.tobytes(), dtype="f4")
        target = ctx.texture((width, height), 4, dtype="f4")
        fbo = ctx.framebuffer(color_attachments=[target])
        program = ctx.program(
            vertex_shader=(GLSL / "fullscreen.vert.glsl").read_text(),
            fragment_shader=(GLSL / "cube_lookup.frag.glsl").read_text(),
        )
        triangle = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], np.float32).tobytes())
        vao = ctx.vertex_array(program, [(triangle, "2f", "position")])
        resources = [vao, triangle, program, fbo, target, lookups, cube]
        for tex in (cube, lookups):
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        cube.use(0)
        lookups.use(1)
        program["cube"].value = 0
        program["directions"].value = 1
        fbo.use()
        vao.render(moderngl.TRIANGLES)
        got = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(height, width, 4)[..., :3]
    finally:
        previous.use()
        for resource in resources:
            resource.release()
    if bits == 8:
        got = got * 2.0 - 1.0
    unit = directions / np.linalg.norm(directions, axis=-1, keepdims=True)
    cosine = (got * unit).sum(axis=-1) / np.linalg.norm(got, axis=-1)
    angle = np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))
    # Nearest sampling is off by at most half a texel diagonal, largest at a face centre;
    # a flipped face or a wrong face order would be off by tens of degrees.
    assert angle.max() <= np.degrees(np.arctan(np.sqrt(2) / size)) + 0.5
