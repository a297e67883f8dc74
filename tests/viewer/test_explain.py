"""The viewer's explain mode on a headless EGL context, driven through the real input path
(scripted pointer and Ctrl events) and the panel's widgets: a picked pixel gets the same
explanation ``bumpkit explain`` computes, kept live as parameters and the view change, and
the "show march" overlay is drawn over the view."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.explain import Probe, explain_pixel
from bumpkit.presets import build_preset_scene
from bumpkit.techniques import get_preset
from bumpkit.viewer.explain_drawing import overlay_rect
from bumpkit.viewer.script import parse_script

VIEW = (240, 480)  # tall: the panel's Explain section is on screen without scrolling
PIXEL = (120, 400)


@pytest.fixture
def app_for(make_app, tmp_path):
    def make(lines: str, technique: str = "pom", preset: str = "pom-shadows", **options):
        script = tmp_path / "session.txt"
        script.write_text(lines, encoding="utf-8")
        chosen = get_preset(preset)
        return make_app(**{"scene": build_preset_scene(chosen), "view_size": VIEW, "playing": False, "phase": 0.0,
                           "left": (technique, dict(chosen.params)), "script": parse_script(script), **options})

    return make


def run(app, limit: int = 80) -> None:
    for _ in range(limit):
        app.frame(app.options.window_size(), 1 / 60)
        if app.runner.finished:
            return
    raise AssertionError("the script did not finish")


def expected_at(app, pixel, side="left"):
    state = app.state
    s = state.side(side)
    probe = Probe(app.renderer, state.scene(), s.spec, s.params(), state.clock.phase)
    return explain_pixel(probe, pixel)


def test_ctrl_click_explains_the_pixel_as_bumpkit_explain_does(app_for):
    app = app_for(f"frames 2\nview-click {PIXEL[0]} {PIXEL[1]} ctrl\nframes 2\n")
    run(app)
    explain = app.explain
    assert explain.pick is not None and explain.pixel() == PIXEL and explain.error is None
    assert explain.data == expected_at(app, PIXEL)
    march = explain.data["march"]
    assert march["samples"] and march["truth"] is not None and march["shadow"]["samples"]


def test_a_plain_click_orbits_unless_explain_mode_is_on(app_for):
    app = app_for(f"frames 2\nview-click {PIXEL[0]} {PIXEL[1]}\nframes 2\nclick explain-mode\n"
                  f"view-click 60 300\nframes 2\n")
    run(app)
    assert app.explain.mode is True                    # the panel's checkbox, clicked
    assert app.explain.pixel() == (60, 300)           # only the click in explain mode picked
    assert app.explain.data["pixel"] == [60, 300]


def test_the_explanation_follows_the_sliders_and_the_view_live(app_for):
    app = app_for(f"frames 2\nview-click {PIXEL[0]} {PIXEL[1]} ctrl\nframes 3\n")
    run(app)
    first = app.explain.data
    updates = app.explain.updates
    for _ in range(3):                                 # nothing changed: nothing recomputed
        app.frame(app.options.window_size(), 1 / 60)
    assert app.explain.updates == updates
    app.state.set_param("left", "height_scale", 0.1)
    app.state.set_param("left", "height_bias", -0.1)
    app.frame(app.options.window_size(), 1 / 60)
    deeper = app.explain.data
    assert app.explain.updates == updates + 1
    assert deeper["march"]["height_scale"] == pytest.approx(0.1) and deeper == expected_at(app, PIXEL)
    assert deeper["march"]["samples"] != first["march"]["samples"]
    app.state.orbit = app.state.orbit.orbited(25.0, 0.0)
    app.frame(app.options.window_size(), 1 / 60)
    turned = app.explain.data
    assert turned["pixel"] == list(PIXEL)             # the pick stays where it was on the view
    assert turned["shading"]["uv"]["polygon"] != deeper["shading"]["uv"]["polygon"]
    assert turned == expected_at(app, PIXEL)


def test_the_march_overlay_is_drawn_over_the_view_and_can_be_hidden(app_for, tmp_path):
    from bumpkit.io import read_image

    app = app_for(f"frames 2\nview-click {PIXEL[0]} {PIXEL[1]} ctrl\nframes 3\n")
    run(app)

    def frame_with(show: bool, name: str):
        app.explain.show_march = show
        app.state.request_screenshot("view", tmp_path / name)
        app.frame(app.options.window_size(), 1 / 60)
        x, y, w, h = (int(round(v)) for v in overlay_rect(app.layout.view))
        return app.canvas.read()[y:y + h, x:x + w, :3].astype(int), read_image(tmp_path / name, channels=4)

    shown, view_shown = frame_with(True, "shown.png")
    hidden, view_hidden = frame_with(False, "hidden.png")
    changed = np.abs(shown - hidden).max(axis=-1) > 30
    assert changed.mean() > 0.3  # the box and its lines cover the view's corner
    # the view's own frame (what "screenshot view" writes) is the Renderer's, without the overlay
    np.testing.assert_array_equal(view_shown, view_hidden)


def test_split_view_explains_the_half_clicked(app_for):
    app = app_for("frames 2\nsplit on\ndivider 0.5\nright-technique relief\nframes 2\n"
                  "view-click 200 400 ctrl\nframes 2\n")
    run(app)
    assert app.explain.pick.side == "right"
    assert app.explain.data["technique"] == "relief"
    assert app.explain.data == expected_at(app, (200, 400), side="right")


def test_a_background_pixel_says_so_in_the_panel(app_for):
    app = app_for("frames 2\nview-click 5 5 ctrl\nframes 2\n", technique="ggsample09-bump", preset="ggsample09-bump")
    run(app)
    assert app.explain.data is None
    assert "pixel 5,5 shows no surface of ggsample09-bump" in app.explain.error


def test_save_state_holds_the_explanation(app_for, tmp_path):
    path = tmp_path / "state.json"
    app = app_for(f"frames 2\nview-click {PIXEL[0]} {PIXEL[1]} ctrl\nframes 2\nsave-state {path}\n")
    run(app)
    saved = json.loads(path.read_text())["explain"]
    assert saved["pick"] == {"side": "left", "pixel": list(PIXEL)}
    assert saved["data"]["technique"] == "pom" and saved["data"]["march"]["samples"]


@pytest.mark.parametrize("line, message", [
    ("view-click 3", "view-click takes 2 or 3 argument(s), got 1"),
    ("view-click 3 4 shift", "view-click 'shift': choose from ctrl"),
    ("view-click -1 4", "view-click -1: must be a whole number >= 0"),
])
def test_view_click_lines_are_checked(tmp_path, line, message):
    path = tmp_path / "s.txt"
    path.write_text(f"frames 1\n{line}\n", encoding="utf-8")
    with pytest.raises(InputError, match=re.escape(message)):
        parse_script(path)


def test_a_view_click_outside_the_view_stops_the_script(app_for):
    app = app_for("frames 2\nview-click 5000 5 ctrl\n")
    with pytest.raises(InputError, match="session.txt:2: view-click: pixel 5000,5 is outside the 240x480 view"):
        run(app)


@pytest.mark.parametrize("key, flag", [("show-march", "show_march"), ("explain-mode", "mode")])
def test_a_click_on_a_widget_scrolled_out_of_the_panel_presses_that_widget(app_for, tmp_path, key, flag):
    """The panel scrolls the widget in first; ImGui moves it at the next frame, so the press
    waits for the rectangle it lands on (pressing the old one hit whatever was there)."""
    app = app_for(f"frames 2\nview-click {PIXEL[0]} {PIXEL[1]} ctrl\nframes 3\nscreenshot {tmp_path / 'a.png'}\n"
                  f"click {key}\nframes 2\n", view_size=(400, 600))
    before = getattr(app.explain, flag)
    for _ in range(3):
        app.frame(app.options.window_size(), 1 / 60)
    assert key in app.panel.marks.hidden  # below the panel's fold at first
    run(app)
    assert getattr(app.explain, flag) is (not before)


@pytest.mark.parametrize("technique, preset, turning", [("pom", "pom-shadows", False),
                                                        ("ggsample09-bump", "ggsample09-bump", True)])
def test_a_running_clock_explains_again_only_when_the_surface_moves(app_for, technique, preset, turning):
    pixel = (120, 400) if not turning else (120, 240)
    app = app_for(f"frames 2\nview-click {pixel[0]} {pixel[1]} ctrl\nframes 2\n", technique=technique, preset=preset,
                  playing=True)
    run(app)
    updates = app.explain.updates
    for _ in range(4):
        app.frame(app.options.window_size(), 1 / 30)
    assert (app.explain.updates > updates) is turning
    assert app.explain.data == expected_at(app, pixel)
