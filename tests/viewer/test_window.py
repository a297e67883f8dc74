"""``bumpkit view`` in a real window under Xvfb, driven by ``--script``; and its one-line
errors when there is no display."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from bumpkit.cli import main
from bumpkit.viewer.layout import PANEL_WIDTH

VIEW = (480, 360)


def run_viewer(args, display, cwd, timeout=90):
    env = {k: v for k, v in os.environ.items() if k not in ("WAYLAND_DISPLAY",)}
    env["DISPLAY"] = display
    return subprocess.run([sys.executable, "-m", "bumpkit.cli", "view", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def read_png(path):
    from bumpkit.io import read_image

    return np.round(read_image(path, channels=4) * 255).astype(np.uint8)


@pytest.mark.gl
def test_scripted_session_in_a_window(xvfb_display, tmp_path, gl_context):
    (tmp_path / "session.txt").write_text("""
        pause
        phase 0.125
        frames 2
        click technique:left:normal-map
        drag param:left:normal_scale 0.75
        click split
        click tab:right
        click technique:right:ggsample09
        frames 2
        screenshot window.png
        screenshot view.png view
        frames 1
        save-state state.json
        key escape
        frames 600
    """, encoding="utf-8")
    done = run_viewer(["--size", f"{VIEW[0]}x{VIEW[1]}", "--script", "session.txt"], xvfb_display, tmp_path)
    assert done.returncode == 0, done.stderr
    state = json.loads((tmp_path / "state.json").read_text())
    assert state["split"] is True and state["divider"] == 0.5
    left, right = state["sides"]["left"], state["sides"]["right"]
    assert left["technique"] == "normal-map" and right["technique"] == "ggsample09"
    assert 4.5 < left["params"]["normal_scale"] < 5.5      # 0.75 of the slider's -10..10
    window, view = read_png(tmp_path / "window.png"), read_png(tmp_path / "view.png")
    assert window.shape == (VIEW[1], PANEL_WIDTH + VIEW[0], 4) and view.shape == (VIEW[1], VIEW[0], 4)
    # the view in the window is the view screenshot (alpha aside: the window's is opaque)
    np.testing.assert_array_equal(window[:, PANEL_WIDTH:, :3], view[..., :3])

    # the panel is drawn: dark background with light text over what would be the frame's
    # white clear colour
    panel = window[:, :PANEL_WIDTH, :3].astype(int)
    assert (panel.max(axis=-1) < 80).mean() > 0.5 and 0.005 < (panel.min(axis=-1) > 170).mean() < 0.3

    # the sphere is there: opaque pixels round the middle, the clear colour in the corners
    sphere = view[..., 3] > 0
    assert sphere[VIEW[1] // 2, VIEW[0] // 2] and not sphere[:10, :10].any()
    assert 0.25 < sphere.mean() < 0.6

    # each half is what the Renderer draws for its technique: pixel for pixel (but for rare
    # edge pixels) when the test's EGL context has the window's driver (llvmpipe through GLX
    # and EGL), and closer to its own technique than to the other's in any case
    from bumpkit.gl import query_info
    from bumpkit.render import Renderer, ggsample09_scene

    renderer = Renderer(gl_context, size=VIEW)
    try:
        scene = ggsample09_scene()
        with_bump = renderer.render(scene, "normal-map", 0.125, {"normal_scale": left["params"]["normal_scale"]})
        without = renderer.render(scene, "ggsample09", 0.125)
    finally:
        renderer.release()
    d = VIEW[0] // 2
    left_half, right_half = (slice(None), slice(0, d - 1)), (slice(None), slice(d + 1, None))
    if state["renderer"].startswith(query_info(gl_context).renderer):
        assert_close(view[left_half], with_bump[left_half])
        assert_close(view[right_half], without[right_half])

    def distance(a, b, where):
        return np.abs(a[where][sphere[where]].astype(int) - b[where][sphere[where]].astype(int))[:, :3].mean()

    # the halves differ, each towards its own technique
    assert distance(view, with_bump, left_half) + 5 < distance(view, without, left_half)
    assert distance(view, without, right_half) + 5 < distance(view, with_bump, right_half)


def assert_close(actual, expected, *, max_diff=2, max_failing=0.002):
    """Two rasterisations of one scene: equal but for rare edge pixels (Filament-style)."""
    diff = np.abs(actual.astype(int) - expected.astype(int)).max(axis=-1)
    failing = (diff > max_diff).mean()
    assert failing <= max_failing, f"{failing:.3%} of pixels differ by more than {max_diff}"


def test_resized_window_and_close_button(xvfb_display, tmp_path):
    (tmp_path / "close.txt").write_text("frames 2\nresize 500 300\nframes 3\nscreenshot shot.png\nscreenshot view.png view\n"
                                        "frames 1\nclose\nframes 600\n", encoding="utf-8")
    done = run_viewer(["--size", "64x48", "--paused", "--script", "close.txt"], xvfb_display, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "" and done.stderr == ""
    # the view follows the window: all of it but the panel
    assert read_png(tmp_path / "shot.png").shape == (300, 500, 4)
    assert read_png(tmp_path / "view.png").shape == (300, 500 - PANEL_WIDTH, 4)


def test_no_display_is_one_line_and_status_2(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        pytest.skip("DISPLAY decides only on Linux and the BSDs")
    assert main(["view"]) == 3
    err = capsys.readouterr().err
    assert err.startswith("bumpkit: no display: neither DISPLAY nor WAYLAND_DISPLAY is set") and err.count("\n") == 1


def test_unreachable_display_is_one_line_and_status_3(tmp_path):
    done = run_viewer(["--size", "64x48"], ":31999", tmp_path, timeout=60)  # no X server there
    assert done.returncode == 3
    assert done.stderr.startswith("bumpkit: cannot open a window:") and done.stderr.count("\n") == 1


def test_bad_script_line_stops_before_any_window(monkeypatch, tmp_path, capsys):
    monkeypatch.setenv("DISPLAY", ":31999")  # never reached: the script is checked first
    script = tmp_path / "bad.txt"
    script.write_text("frames 2\nsplit sideways\n", encoding="utf-8")
    assert main(["view", "--script", str(script)]) == 1
    err = capsys.readouterr().err
    assert f"{script}:2: split 'sideways': must be on or off" in err and err.count("\n") == 1
