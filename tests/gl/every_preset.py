"""Every preset of the catalogue drawn small, in this process or in another one that makes
its own context (``python -m tests.gl.every_preset OUT.npz``: the context the environment
chooses, e.g. GLX under ``BUMPKIT_GL_BACKEND=native``, or Mesa capped at OpenGL 4.1)."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import numpy as np

SIZE = (96, 72)
ROOT = pathlib.Path(__file__).resolve().parents[2]


def render_every_preset(renderer) -> dict[str, np.ndarray]:
    """{preset name: its picture at :data:`SIZE`}, checking for a GL error after each."""
    from bumpkit.gl import check_gl_error
    from bumpkit.presets import build_preset_scene
    from bumpkit.techniques import PRESETS

    renderer.resize(SIZE)
    pictures = {}
    for name, preset in sorted(PRESETS.items()):
        pictures[name] = np.asarray(renderer.render(build_preset_scene(preset), preset.technique, preset.phase,
                                                    dict(preset.params)))
        check_gl_error(renderer.ctx, f"after preset {name}")
    return pictures


def render_elsewhere(out: pathlib.Path, **env_extra) -> dict:
    """Every preset drawn by another process with its own context, chosen by the
    environment given; also ``backend`` (its label) and ``version_code``."""
    env = dict(os.environ, **env_extra)
    done = subprocess.run([sys.executable, "-m", "tests.gl.every_preset", str(out)], cwd=ROOT, capture_output=True,
                          text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    with np.load(out) as data:
        return {name: data[name] for name in data.files}


def main(out: str) -> None:
    from bumpkit.gl.context import open_context
    from bumpkit.render import Renderer

    ctx, report = open_context()
    with Renderer(ctx, size=SIZE) as renderer:
        pictures = render_every_preset(renderer)
    np.savez(out, backend=np.array(report.used.label), version_code=np.array(ctx.version_code), **pictures)


if __name__ == "__main__":
    main(sys.argv[1])
