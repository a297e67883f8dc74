"""Explain mode in a real window under Xvfb: Ctrl+click through GLFW's input path, the
panel's section and the march overlay on screen, the explanation in ``save-state``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bumpkit.viewer.explain_drawing import overlay_rect
from bumpkit.viewer.layout import PANEL_WIDTH

from .test_window import read_png, run_viewer

VIEW = (400, 600)


@pytest.mark.gl
def test_explain_in_a_window(xvfb_display, tmp_path):
    (tmp_path / "session.txt").write_text("""
        frames 2
        view-click 200 450 ctrl
        frames 3
        screenshot window.png
        click show-march
        frames 2
        screenshot plain.png
        save-state state.json
        key escape
        frames 600
    """, encoding="utf-8")
    done = run_viewer(["--preset", "pom-shadows", "--size", f"{VIEW[0]}x{VIEW[1]}", "--paused", "--script", "session.txt"],
                      xvfb_display, tmp_path)
    assert done.returncode == 0, done.stderr
    state = json.loads((tmp_path / "state.json").read_text())["explain"]
    assert state["pick"] == {"side": "left", "pixel": [200, 450]} and state["show_march"] is False
    data = state["data"]
    assert data["technique"] == "pom" and data["march"]["samples"] and data["shading"]["lighting"]["terms"]
    shown, plain = read_png(tmp_path / "window.png"), read_png(tmp_path / "plain.png")
    x, y, w, h = (int(round(v)) for v in overlay_rect((PANEL_WIDTH, 0, *VIEW)))
    box = np.abs(shown[y:y + h, x:x + w, :3].astype(int) - plain[y:y + h, x:x + w, :3]).max(axis=-1)
    assert (box > 30).mean() > 0.3  # the overlay was on screen, and is gone once unticked
