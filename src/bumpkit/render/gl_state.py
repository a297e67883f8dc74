"""The GL state around the renderer's draws: a target made ready for a frame, one pass's
blending and depth, alpha-to-coverage, and culling off for a double-sided object. Each
restores what it changed, so a draw never inherits the state of the one before it."""

from __future__ import annotations

from contextlib import contextmanager

_GL_SAMPLE_ALPHA_TO_COVERAGE = 0x809E
_GL_SAMPLE_ALPHA_TO_ONE = 0x809F


def begin_target(ctx, fbo, size: tuple[int, int], clear_color) -> None:
    """Bind ``fbo`` for a frame: the whole viewport, depth test and back-face culling on
    (counter-clockwise fronts), depth writes on, cleared to ``clear_color`` and depth 1."""
    fbo.use()
    ctx.viewport = (0, 0, *size)
    ctx.enable_only(ctx.DEPTH_TEST | ctx.CULL_FACE)
    ctx.front_face = "ccw"
    ctx.cull_face = "back"
    ctx.depth_func = "<"
    fbo.depth_mask = True
    fbo.clear(*clear_color, depth=1.0)


@contextmanager
def culling_off(ctx, off: bool = True):
    """No back-face culling inside (a double-sided object, glTF ``doubleSided``)."""
    if not off:
        yield
        return
    ctx.disable(ctx.CULL_FACE)
    try:
        yield
    finally:
        ctx.enable(ctx.CULL_FACE)


@contextmanager
def depth_test_off(ctx):
    """Neither depth test nor writes inside (the environment behind everything)."""
    ctx.disable(ctx.DEPTH_TEST)
    try:
        yield
    finally:
        ctx.enable(ctx.DEPTH_TEST)


class pass_state:
    """Blending and depth state of one pass: replace, add, subtract (target - fragment),
    or alpha (straight alpha, depth test on, depth writes off); restored on exit."""

    def __init__(self, ctx, fbo, blend: str):
        self.ctx, self.fbo, self.blend = ctx, fbo, blend

    def __enter__(self):
        import moderngl

        ctx = self.ctx
        if self.blend == "replace":
            return self
        ctx.enable(ctx.BLEND)
        if self.blend == "alpha":
            ctx.blend_func = (ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA, ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA)
            ctx.blend_equation = moderngl.FUNC_ADD
        else:
            ctx.blend_func = (ctx.ONE, ctx.ONE)
            ctx.blend_equation = moderngl.FUNC_REVERSE_SUBTRACT if self.blend == "subtract" else moderngl.FUNC_ADD
            ctx.depth_func = "<="  # the same surface again: its own depth must pass
        self.fbo.depth_mask = False
        return self

    def __exit__(self, *exc):
        import moderngl

        ctx = self.ctx
        ctx.disable(ctx.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.blend_func = ctx.DEFAULT_BLENDING
        ctx.depth_func = "<"
        self.fbo.depth_mask = True
        return False


class coverage_state:
    """Alpha-to-coverage on for a multisampled draw."""

    def __init__(self, ctx, samples: int):
        self.ctx, self.on = ctx, samples > 0

    def __enter__(self):
        if self.on:
            # alpha picks the covered samples, which then store alpha 1: the resolved
            # alpha is the share of the pixel covered, as for any other edge
            self.ctx.enable_direct(_GL_SAMPLE_ALPHA_TO_COVERAGE)
            self.ctx.enable_direct(_GL_SAMPLE_ALPHA_TO_ONE)
        return self

    def __exit__(self, *exc):
        if self.on:
            self.ctx.disable_direct(_GL_SAMPLE_ALPHA_TO_COVERAGE)
            self.ctx.disable_direct(_GL_SAMPLE_ALPHA_TO_ONE)
        return False
