"""Hot reload: an edited .glsl file rebuilds its programs; a broken edit keeps the last good
program and reports file:line."""

import os
import shutil
import time
from importlib import resources

import numpy as np
import pytest

from bumpkit.gl.programs import ProgramCache, ProgramRecipe
from bumpkit.render import Renderer, ggsample09_scene
from bumpkit.viewer.hot_reload import ShaderWatcher

VERTEX = """#version 410 core
uniform mat4 mc;
layout (location = 0) in vec4 pv;
void main() { gl_Position = mc * pv; }
"""
FRAGMENT = """#version 410 core
#include "tint.glsl"
layout (location = 0) out vec4 fc;
void main() { fc = tint(); }
"""


def tint(rgb: str) -> str:
    return f"vec4 tint()\n{{\n    return vec4({rgb}, 1.0);\n}}\n"


def rewrite(path, text):
    """Write and move the modification time on by a second, as a later save would."""
    before = path.stat().st_mtime_ns
    path.write_text(text, encoding="utf-8")
    os.utime(path, ns=(before + 1_000_000_000, before + 1_000_000_000))


@pytest.fixture
def user_shaders(tmp_path):
    for name, text in (("user.vert.glsl", VERTEX), ("user.frag.glsl", FRAGMENT), ("tint.glsl", tint("1.0, 0.0, 0.0"))):
        (tmp_path / name).write_text(text, encoding="utf-8")
    return tmp_path


def centre(renderer, program, scene):
    renderer.draw(program, scene, 0.0)
    image = renderer.read()
    return tuple(image[image.shape[0] // 2, image.shape[1] // 2])


def test_edit_rebuilds_and_a_broken_edit_keeps_the_last_good_program(ctx, user_shaders):
    cache = ProgramCache(ctx, read=lambda name: (user_shaders / name).read_text(encoding="utf-8"))
    now = [0.0]
    watcher = ShaderWatcher(cache, locate=lambda name: user_shaders / name, clock=lambda: now[0])
    renderer = Renderer(ctx, size=(32, 24))
    scene = ggsample09_scene()
    recipe = ProgramRecipe(vertex="user.vert.glsl", fragment="user.frag.glsl")
    try:
        assert centre(renderer, cache.get(recipe), scene) == (255, 0, 0, 255)
        assert watcher.check() is None                     # nothing changed; now watching its files
        assert set(watcher.watched) == {"user.vert.glsl", "user.frag.glsl", "tint.glsl"}

        rewrite(user_shaders / "tint.glsl", tint("0.0, 1.0, 0.0"))
        report = watcher.check()
        assert report.changed == ("tint.glsl",) and report.rebuilt == (recipe,) and report.failed == ()
        assert centre(renderer, cache.get(recipe), scene) == (0, 255, 0, 255)

        rewrite(user_shaders / "tint.glsl", "vec4 tint()\n{\n    return vec4(0.0, 0.0, 1.0, 1.0)\n}\n")  # no ';'
        report = watcher.check()
        assert report.failed == (recipe,)
        lines = watcher.errors[recipe].lines
        assert any(line.startswith(("tint.glsl:3:", "tint.glsl:4:")) for line in lines), lines
        assert centre(renderer, cache.get(recipe), scene) == (0, 255, 0, 255)   # the last good one

        assert watcher.poll() is None                      # at t = 0: nothing new
        rewrite(user_shaders / "tint.glsl", tint("0.0, 0.0, 1.0"))
        now[0] = 0.1
        assert watcher.poll() is None                      # within the poll period: not looked at
        now[0] = 1.0
        assert watcher.poll().rebuilt == (recipe,)
        assert watcher.errors == {}
        assert centre(renderer, cache.get(recipe), scene) == (0, 0, 255, 255)

        (user_shaders / "tint.glsl").unlink()              # a deleted include fails the same way
        report = watcher.check()
        assert report.failed == (recipe,) and "tint.glsl" in watcher.errors[recipe].lines[0]
    finally:
        renderer.release()
        cache.release()


def copy_package_shaders(tmp_path):
    root = resources.files("bumpkit").joinpath("shaders")
    target = tmp_path / "shaders"
    shutil.copytree(root, target, ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    return target


def test_viewer_reloads_package_shaders_within_a_second(ctx, tmp_path):
    """The app's watcher on a copy of bumpkit's shaders (the real ones are shared by every
    test worker): a broken chunk shows file:line in the panel while the picture stays."""
    from bumpkit.viewer.app import ViewerApp, ViewerOptions
    from bumpkit.viewer.hot_reload import package_shader_names

    shaders = copy_package_shaders(tmp_path)
    options = ViewerOptions(scene=ggsample09_scene(), view_size=(96, 72), playing=False, phase=0.125)
    app = ViewerApp(ctx, options)
    try:
        app.renderer.programs.release()
        app.renderer.programs = ProgramCache(ctx, read=lambda name: (shaders / name).read_text(encoding="utf-8"))
        app.watcher = ShaderWatcher(app.renderer.programs, locate=lambda name: shaders / name)
        app.watcher.track(package_shader_names())
        size = options.window_size()
        app.frame(size, 1 / 60)
        before = app.canvas.read(app.layout.view_pixels)

        chunk = shaders / "chunks" / "albedo_map.frag.glsl"
        good = chunk.read_text(encoding="utf-8")
        bad_line = good.count("\n") + 1
        rewrite(chunk, good + "this is not GLSL;\n")
        start = time.perf_counter()
        while not app.watcher.errors and time.perf_counter() - start < 5.0:
            app.frame(size, 1 / 60)
        seen = time.perf_counter() - start
        assert seen < 1.0, f"the error showed after {seen:.2f} s"
        lines = [line for err in app.watcher.errors.values() for line in err.lines]
        assert any(line.startswith(f"chunks/albedo_map.frag.glsl:{bad_line}:") for line in lines), lines
        app.frame(size, 1 / 60)
        np.testing.assert_array_equal(app.canvas.read(app.layout.view_pixels), before)  # last good program

        rewrite(chunk, good)
        start = time.perf_counter()
        while app.watcher.errors and time.perf_counter() - start < 5.0:
            app.frame(size, 1 / 60)
        assert time.perf_counter() - start < 1.0 and not app.watcher.errors
    finally:
        app.release()
