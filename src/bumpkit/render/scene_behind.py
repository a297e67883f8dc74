"""What lies behind a transmissive surface (``KHR_materials_transmission``), drawn as the
Khronos sample viewer draws it (docs/reference/lighting.md#material-extensions): before a
frame whose programs read the ``scene_behind`` map kind (unit 13), its opaque objects that
do not read it, and the environment where the scene's background is the environment, are
drawn in linear light (``OUTPUT_LINEAR_LIGHT``: not tone mapped, not encoded) into a
half-float texture of the frame's size, cleared to (0, 0, 0, 0) so that its alpha says
where something was drawn, and its mip chain is made. The transmissive surfaces then read
it at the pixel where their transmitted ray leaves them, at the level
``log2(width) r clamp(2 ior - 2, 0, 1)`` (``shaders/common/pbr_layers.glsl``): a rougher
surface reads a blurrier level.

The texture is not drawn with the picture's window orientation
(:mod:`bumpkit.gl.window_orientation`): a fragment's ``gl_FragCoord`` / size is its texel
either way, as the tests' red quad behind a clear plane shows.
"""

from __future__ import annotations

from dataclasses import replace

from bumpkit.gl.textures import FRAME_SAMPLERS
from bumpkit.render.gl_state import begin_target

LINEAR_OUTPUT = {"OUTPUT_LINEAR_LIGHT": 1}
"""The define that makes a program write the glTF core's light unencoded."""

NOTHING_BEHIND = (0.0, 0.0, 0.0, 0.0)
"""The clear colour of the texture: no light, and alpha 0 where nothing is drawn (the
environment shows through there, ``shaders/common/pbr_layers.glsl``)."""


def reads_behind(members: frozenset) -> bool:
    """True where a program with these active members samples what lies behind."""
    return bool(FRAME_SAMPLERS & members)


class SceneBehind:
    """The texture (with its depth buffer) the objects behind are drawn into, one per
    renderer, made again when the frame's size changes."""

    def __init__(self, ctx):
        self.ctx = ctx
        self._made = None  # (size, framebuffer, texture, depth)

    def target(self, size: tuple[int, int]):
        """(framebuffer, texture) of ``size``: RGBA16F, trilinear, clamped to the edge."""
        if self._made is None or self._made[0] != tuple(size):
            self.release()
            texture = self.ctx.texture(tuple(size), 4, dtype="f2")
            texture.repeat_x = texture.repeat_y = False
            texture.filter = (self.ctx.LINEAR_MIPMAP_LINEAR, self.ctx.LINEAR)
            depth = self.ctx.depth_renderbuffer(tuple(size))
            framebuffer = self.ctx.framebuffer(color_attachments=[texture], depth_attachment=depth)
            self._made = (tuple(size), framebuffer, texture, depth)
        return self._made[1], self._made[2]

    def draw(self, size, items, issue, background=None):
        """Draw ``items`` (:class:`~bumpkit.render.draws.Draw`, their programs writing
        linear light) with ``issue(item)``, over ``background()`` where given, into the
        texture; its mip chain made. Returns ``{sampler: texture}`` for the frame's draws."""
        framebuffer, texture = self.target(size)
        begin_target(self.ctx, framebuffer, size, NOTHING_BEHIND)
        if background is not None:
            background()
        for item in items:
            issue(item)
        texture.build_mipmaps()
        return {name: texture for name in FRAME_SAMPLERS}

    def release(self) -> None:
        if self._made is None:
            return
        self.ctx.detect_framebuffer(0).use()  # as Targets.release: never rebind a deleted one
        _, framebuffer, texture, depth = self._made
        framebuffer.release()
        texture.release()
        depth.release()
        self._made = None


def behind_draws(pairs) -> list:
    """The draws that lie behind: of ``(technique, draw, linear program, reads behind)``
    each opaque one that does not read behind itself, drawn with its linear program."""
    return [replace(item, program=linear) for tech, item, linear, reads in pairs
            if tech.blend == "opaque" and not tech.passes and not reads]
