"""The window's picture, drawn offscreen: the Renderer's frame(s) composited into the view
rectangle, then the panel over it. The window copies the canvas to the screen; screenshots
read it (reading the default framebuffer through moderngl raises a GL error) and the
headless tests draw the very same canvas on an EGL context.

Rectangles are ``(x, y, width, height)`` in canvas pixels with y up (OpenGL's convention).
"""

from __future__ import annotations

from importlib import resources

import numpy as np

from bumpkit.gl.programs import build_program
from bumpkit.gl.shader_source import assemble

BACKGROUND = (0.12, 0.12, 0.13, 1.0)
"""Where neither the view nor the panel is (a window wider than both)."""
DIVIDER_COLOR = (1.0, 0.8, 0.2, 1.0)


def viewer_shader_text(name: str) -> str:
    return resources.files("bumpkit.viewer").joinpath("shaders").joinpath(name).read_text(encoding="utf-8")


class Canvas:
    def __init__(self, ctx):
        self.ctx = ctx
        sources = {
            "vertex_shader": assemble("composite.vert.glsl", read=viewer_shader_text),
            "fragment_shader": assemble("composite.frag.glsl", read=viewer_shader_text),
        }
        self.program = build_program(ctx, sources)
        self.program["left_frame"].value = 0
        self.program["right_frame"].value = 1
        self.program["divider_color"].value = DIVIDER_COLOR
        self._vao = ctx.vertex_array(self.program, [])
        self.fbo = None
        self.size = (0, 0)
        self._frames: dict[str, object] = {}

    def resize(self, size: tuple[int, int]) -> None:
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if size == self.size:
            return
        if self.fbo is not None:
            attachment = self.fbo.color_attachments[0]
            self.ctx.detect_framebuffer(0).use()  # see Renderer._release_framebuffer
            self.fbo.release()
            attachment.release()
        self.fbo = self.ctx.framebuffer(color_attachments=[self.ctx.renderbuffer(size, 4)])
        self.size = size

    def clear(self) -> None:
        self.fbo.use()
        self.ctx.viewport = (0, 0, *self.size)
        self.fbo.clear(*BACKGROUND)

    def _frame_texture(self, side: str, size: tuple[int, int]):
        texture = self._frames.get(side)
        if texture is None or texture.size != tuple(size):
            if texture is not None:
                texture.release()
            texture = self.ctx.texture(tuple(size), 4)
            texture.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
            self._frames[side] = texture
        return texture

    def keep_frame(self, side: str, renderer) -> None:
        """Copy the Renderer's current frame into this side's texture (GPU to GPU)."""
        self.ctx.copy_framebuffer(self._frame_texture(side, renderer.size), renderer.fbo)

    def blank_frame(self, side: str, size: tuple[int, int]) -> None:
        """A side with nothing to show (its shader never compiled) shows the background."""
        pixel = np.round(np.asarray(BACKGROUND) * 255.0).astype(np.uint8)
        self._frame_texture(side, size).write(np.ascontiguousarray(np.broadcast_to(pixel, (size[1], size[0], 4))).tobytes())

    def composite(self, view: tuple[int, int, int, int], divider: float | None) -> None:
        """Draw the left frame (and right, split at ``divider`` view pixels) into ``view``."""
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = tuple(int(v) for v in view)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        self.program["view_origin"].value = (float(view[0]), float(view[1]))
        self.program["divider"].value = -1.0 if divider is None else float(divider)
        left = self._frames["left"]
        left.use(0)
        self._frames.get("right", left).use(1)
        self._vao.render(mode=ctx.TRIANGLES, vertices=3)

    def read(self, rect: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """Canvas pixels as (H, W, 4) uint8, row 0 = top."""
        x, y, w, h = rect if rect is not None else (0, 0, *self.size)
        data = self.fbo.read(viewport=(int(x), int(y), int(w), int(h)), components=4, alignment=1)
        return np.frombuffer(data, dtype=np.uint8).reshape(int(h), int(w), 4)[::-1].copy()

    def release(self) -> None:
        for texture in self._frames.values():
            texture.release()
        self._frames.clear()
        self._vao.release()
        self.program.release()
        if self.fbo is not None:
            attachment = self.fbo.color_attachments[0]
            self.ctx.detect_framebuffer(0).use()
            self.fbo.release()
            attachment.release()
            self.fbo = None
