"""The viewer's controls as numbers: orbit camera, light angles and gizmo, animation clock."""

import math

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.render.camera import Camera
from bumpkit.viewer import light
from bumpkit.viewer.clock import AnimationClock
from bumpkit.viewer.orbit import ORBIT_RADIANS_PER_PIXEL, PITCH_LIMIT, Orbit


def test_orbit_at_rest_is_the_home_camera_exactly():
    assert Orbit().camera() == Camera()  # ggsample09's: eye (0, 0, 5), fovy 0.5, near 1, far 15
    stage_camera = Camera(eye=(0.0, 4.0, 3.0))
    orbit = Orbit(home=stage_camera)
    assert orbit.camera() is stage_camera
    assert orbit.distance == pytest.approx(5.0) and orbit.pitch == pytest.approx(math.asin(0.8))


def test_orbit_quarter_turn_and_pitch_limit():
    pixels = (math.pi / 2) / ORBIT_RADIANS_PER_PIXEL  # a quarter turn's drag
    turned = Orbit().orbited(pixels, 0.0)
    # dragging right moves the eye to the left (-x): the model follows the mouse
    np.testing.assert_allclose(turned.eye(), (-5.0, 0.0, 0.0), atol=1e-12)
    up = Orbit().orbited(0.0, 1e6)
    assert up.pitch == PITCH_LIMIT
    np.testing.assert_allclose(up.eye(), (0.0, 5 * math.sin(PITCH_LIMIT), 5 * math.cos(PITCH_LIMIT)), atol=1e-12)
    # a moved orbit keeps the home camera's near/far scaled by the distance
    assert turned.camera().near == pytest.approx(1.0) and turned.camera().far == pytest.approx(15.0)


def test_zoom_scales_distance_and_depth_range():
    closer = Orbit().zoomed(1)
    assert closer.distance == pytest.approx(4.5)
    cam = closer.camera()
    assert (cam.near, cam.far) == (pytest.approx(0.9), pytest.approx(13.5))
    np.testing.assert_allclose(cam.eye, (0.0, 0.0, 4.5), atol=1e-12)
    assert Orbit().zoomed(-1).distance == pytest.approx(5 / 0.9)


def test_pan_keeps_the_point_under_the_mouse():
    # at the target's depth one pixel of a 480-pixel-high view is 2 d tan(fovy/2) / 480
    per_pixel = 2 * 5 * math.tan(0.25) / 480
    panned = Orbit().panned(100.0, 40.0, 480)
    np.testing.assert_allclose(panned.target, (-100 * per_pixel, 40 * per_pixel, 0.0), atol=1e-12)
    # the eye moves with the target: the view direction is unchanged
    np.testing.assert_allclose(np.subtract(panned.eye(), panned.target), (0.0, 0.0, 5.0), atol=1e-12)


def test_framing_a_bounding_sphere():
    framed = Orbit().framing((1.0, 2.0, 3.0), 2.0)
    assert framed.target == (1.0, 2.0, 3.0)
    assert framed.distance == pytest.approx(2.0 / math.sin(0.25) * 1.05)


def test_light_angles_round_trip_ggsample09_light():
    azimuth, elevation = light.angles_of((4.0, 5.0, 6.0))
    assert azimuth == pytest.approx(math.atan2(4, 6))
    assert elevation == pytest.approx(math.asin(5 / math.sqrt(77)))
    np.testing.assert_allclose(light.direction_of(azimuth, elevation), np.array([4, 5, 6]) / math.sqrt(77), atol=1e-12)
    with pytest.raises(ValueError):
        light.angles_of((0.0, 0.0, 0.0))


def test_light_gizmo_disc():
    assert light.direction_from_disc(0.0, 0.0) == (0.0, 0.0, 1.0)          # the centre: towards the viewer
    np.testing.assert_allclose(light.direction_from_disc(0.6, 0.0), (0.6, 0.0, 0.8))
    np.testing.assert_allclose(light.direction_from_disc(0.6, 0.0, back=True), (0.6, 0.0, -0.8))
    np.testing.assert_allclose(light.direction_from_disc(3.0, 4.0), (0.6, 0.8, 0.0))  # outside: onto the rim
    u, v, behind = light.disc_of((4.0, 5.0, -6.0))
    assert (u, v) == (pytest.approx(4 / math.sqrt(77)), pytest.approx(5 / math.sqrt(77))) and behind


def test_clock_advances_wraps_pauses_and_checks_speed():
    clock = AnimationClock()
    assert clock.advance(1.0) == pytest.approx(0.2)          # 1 s of a 5 s cycle
    clock.set_speed(-1.0)
    clock.scrub(0.1)
    assert clock.advance(1.0) == pytest.approx(0.9)          # backwards, wrapped into [0, 1)
    clock.playing = False
    assert clock.advance(3.0) == pytest.approx(0.9)
    clock.scrub(1.0)
    assert clock.phase == 0.0                                 # the end of the cycle is its start
    with pytest.raises(InputError, match="animation speed 5: must be a number in -4..4"):
        clock.set_speed(5.0)


class _FakeQuery:
    """A timer query that reports the times it is given (ns), as GL_TIME_ELAPSED would."""

    def __init__(self, times_ns):
        self._times = iter(times_ns)
        self.elapsed = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.elapsed = next(self._times)
        return False


class _FakeContext:
    def __init__(self, times_ns):
        self.times_ns = times_ns

    def query(self, *, time):
        assert time
        return _FakeQuery(self.times_ns)


def test_frame_rate_and_gpu_time():
    from bumpkit.viewer.stats import RECENT, FrameStats

    stats = FrameStats(_FakeContext([900_000_000] + [2_000_000] * RECENT))   # a 0.9 s compile, then 2 ms frames
    for _ in range(10):
        stats.tick(0.02)
    assert stats.fps == pytest.approx(50.0) and stats.frame_ms == pytest.approx(20.0)
    for _ in range(RECENT + 1):
        with stats.gpu_timer():
            pass
    assert stats.gpu_ms_now == pytest.approx(2.0)      # the median leaves the compile out
    np.testing.assert_allclose(stats.frame_ms_history(), [20.0] * 10, rtol=1e-6)


def test_demo_opens_the_viewer_only_with_a_display_and_a_terminal(monkeypatch):
    import sys

    from bumpkit.viewer import launch

    assert launch.demo_opens_viewer(True) == (True, "--view")
    assert launch.demo_opens_viewer(False) == (False, "--no-view")
    monkeypatch.setattr(launch, "display_available", lambda: False)
    assert launch.demo_opens_viewer(None) == (False, "no display (DISPLAY / WAYLAND_DISPLAY not set)")
    monkeypatch.setattr(launch, "display_available", lambda: True)
    monkeypatch.setattr(sys.stdout, "isatty", lambda: False)
    assert launch.demo_opens_viewer(None) == (False, "standard output is not a terminal")
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    monkeypatch.setenv("CI", "true")
    assert launch.demo_opens_viewer(None) == (False, "CI is set")
    monkeypatch.delenv("CI")
    assert launch.demo_opens_viewer(None) == (True, "a display is available")


def test_display_variables(monkeypatch):
    import sys

    from bumpkit.viewer.window import display_available

    if not sys.platform.startswith("linux"):
        pytest.skip("DISPLAY decides only on Linux and the BSDs")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert not display_available()
    monkeypatch.setenv("WAYLAND_DISPLAY", "wayland-0")
    assert display_available()


def test_layout_panel_left_view_right_in_window_units_and_pixels():
    from bumpkit.viewer.layout import PANEL_WIDTH, layout

    plain = layout((PANEL_WIDTH + 640, 480), (1.0, 1.0), True)
    assert plain.panel == (0.0, 0.0, PANEL_WIDTH, 480) and plain.view_pixels == (PANEL_WIDTH, 0, 640, 480)
    assert plain.contains(PANEL_WIDTH, 0) and not plain.contains(PANEL_WIDTH - 1, 10)
    hidpi = layout((PANEL_WIDTH + 640, 480), (2.0, 2.0), True)          # two pixels per window unit
    assert hidpi.view == plain.view and hidpi.view_pixels == (2 * PANEL_WIDTH, 0, 1280, 960)
    hidden = layout((800, 600), (1.0, 1.0), False)
    assert hidden.panel is None and hidden.view_pixels == (0, 0, 800, 600)
