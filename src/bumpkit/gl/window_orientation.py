"""Framebuffer objects that rasterise as a window does (``GL_MESA_framebuffer_flip_y``).

Mesa stores a window's pixels top row first, so it draws into a window with y flipped:
in the viewport transform, in the front-face test and in ``gl_FragCoord`` / ``dFdy``. A
framebuffer object is bottom row first. The picture is the same either way, but the
rasteriser's arithmetic is not: ggsample09 drawn into its window and the same draw into a
framebuffer object differ by 1/255 on about a hundred pixels of 640x480 on llvmpipe.
The extension gives a framebuffer object the window's orientation; ``glReadPixels``
still returns the bottom row first, so reading back is unchanged.
"""

from __future__ import annotations

import ctypes

EXTENSION = "GL_MESA_framebuffer_flip_y"
_GL_FRAMEBUFFER = 0x8D40
_GL_FRAMEBUFFER_FLIP_Y_MESA = 0x8BBB
_SIGNATURE = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_uint, ctypes.c_int)


def _framebuffer_parameteri(ctx):
    """``glFramebufferParameteri`` through moderngl's own loader, or None."""
    loader = getattr(getattr(ctx.mglo, "_context", None), "load", None)
    if loader is None:
        return None
    address = loader("glFramebufferParameteri")
    return _SIGNATURE(address) if address else None


def use_window_orientation(ctx, fbo) -> bool:
    """Make ``fbo`` rasterise as a window framebuffer does; binds it.

    Returns False (and changes nothing) where the driver lacks the extension: there a
    window need not be drawn flipped either.
    """
    if EXTENSION not in ctx.extensions:
        return False
    function = _framebuffer_parameteri(ctx)
    if function is None:
        return False
    fbo.use()
    function(_GL_FRAMEBUFFER, _GL_FRAMEBUFFER_FLIP_Y_MESA, 1)
    return ctx.error == "GL_NO_ERROR"
