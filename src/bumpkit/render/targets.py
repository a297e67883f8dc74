"""The framebuffers a renderer draws into, all of its size: the final RGBA8 one (what
:meth:`~bumpkit.render.renderer.Renderer.read` returns) and, made on first use, a float
accumulation target (multi-pass techniques), a 4x MSAA one (alpha-to-coverage) and an
RGBA32F one for data (``draw_data``). Each has a 24-bit depth buffer.

They rasterise as a window's does (:mod:`bumpkit.gl.window_orientation`) unless told
not to: ggsample09 draws into a window, and on Mesa a window and a plain framebuffer
object differ in the last bit.
"""

from __future__ import annotations

import numpy as np

from bumpkit.gl.window_orientation import use_window_orientation
from bumpkit.validation import MAX_FRAME_SIDE, frame_size

TARGET_KINDS = {"msaa": ("f1", 4), "float": ("f2", 0), "data": ("f4", 0)}
"""The extra targets: kind -> (colour texel type, samples)."""


class Targets:
    def __init__(self, ctx, size: tuple[int, int], *, window_orientation: bool = True):
        self.ctx = ctx
        self.window_orientation = window_orientation
        self._extra: dict[str, object] = {}
        self.final = None
        self.size = (0, 0)
        self.resize(size)

    def resize(self, size: tuple[int, int]) -> None:
        """Make every target ``size`` pixels (checked against the driver's largest
        renderbuffer); the extra ones are made again on first use."""
        width, height = frame_size(size, limit=int(self.ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", MAX_FRAME_SIDE)))
        if self.final is not None and self.size == (width, height):
            return
        self.release()
        self.size = (width, height)
        self.final = self._framebuffer(samples=0, dtype="f1")

    def _framebuffer(self, *, samples: int, dtype: str):
        fbo = self.ctx.framebuffer(
            color_attachments=[self.ctx.renderbuffer(self.size, 4, samples=samples, dtype=dtype)],
            depth_attachment=self.ctx.depth_renderbuffer(self.size, samples=samples),
        )
        if self.window_orientation:
            use_window_orientation(self.ctx, fbo)
        return fbo

    def get(self, kind: str):
        """The framebuffer of ``kind``: ``final`` or one of :data:`TARGET_KINDS`."""
        if kind == "final":
            return self.final
        fbo = self._extra.get(kind)
        if fbo is None:
            dtype, samples = TARGET_KINDS[kind]
            fbo = self._framebuffer(samples=samples, dtype=dtype)
            self._extra[kind] = fbo
        return fbo

    def read(self) -> np.ndarray:
        """The final target as (H, W, 4) uint8, row 0 = top of the picture."""
        data = self.final.read(components=4, alignment=1)
        width, height = self.size
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 4)[::-1].copy()

    def read_depth(self) -> np.ndarray:
        """The final target's depth as (H, W) float32 in [0, 1], row 0 = top."""
        data = self.final.read(components=1, attachment=-1, dtype="f4")
        width, height = self.size
        return np.frombuffer(data, dtype=np.float32).reshape(height, width)[::-1].copy()

    def release(self) -> None:
        # moderngl rebinds the last used framebuffer when it makes a new one; if that is
        # a deleted one, GL raises GL_INVALID_OPERATION. Bind the default (0) first.
        fbos = [f for f in (self.final, *self._extra.values()) if f is not None]
        if not fbos:
            return
        self.ctx.detect_framebuffer(0).use()
        for fbo in fbos:
            attachments = (*fbo.color_attachments, fbo.depth_attachment)
            fbo.release()
            for attachment in attachments:
                attachment.release()
        self.final = None
        self._extra.clear()
