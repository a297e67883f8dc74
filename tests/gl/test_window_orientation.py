"""Window-orientation framebuffers: the same picture, the same way up, read back the same
way; only the rasteriser's last bits follow a window's (tests/viewer/test_window_raster.py
compares with a real window)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.gl.window_orientation import EXTENSION, use_window_orientation


def test_without_the_extension_nothing_is_touched():
    class NoExtension:
        extensions = frozenset()

        @property
        def mglo(self):
            raise AssertionError("the loader must not be asked")

    assert use_window_orientation(NoExtension(), fbo=None) is False


def test_flipped_frames_are_the_same_picture_the_same_way_up(ctx):
    from bumpkit.render import Renderer, ggsample09_scene

    if EXTENSION not in ctx.extensions:
        pytest.skip(f"the driver lacks {EXTENSION}")
    scene = ggsample09_scene()
    frames, depths = {}, {}
    for flipped in (True, False):
        renderer = Renderer(ctx, size=(200, 150), window_orientation=flipped)
        try:
            frames[flipped] = renderer.render(scene, "ggsample09-bump", 0.1)
            depths[flipped] = renderer.read_depth()
        finally:
            renderer.release()
    # (upside down, the lit planet would differ almost everywhere)
    a, b = frames[True].astype(int), frames[False].astype(int)
    assert np.abs(a - b).max() <= 2 and (a != b).any(axis=2).mean() < 0.01
    assert np.abs(np.flipud(a) - b).max(axis=2).mean() > 5
    np.testing.assert_allclose(depths[True], depths[False], atol=1e-6)
