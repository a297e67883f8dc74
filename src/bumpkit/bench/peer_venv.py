"""The peer's environment for ``bumpkit bench --only model``: a venv with pyrender and its
pins, kept apart from bumpkit's (pyrender 0.1.45 needs numpy < 2; bumpkit has numpy 2).

``bumpkit bench --make-peer-venv [DIR]`` builds it; the model part finds it at
``--peer-venv DIR``, else ``$BUMPKIT_PEER_VENV``, else :func:`default_peer_venv`.

pyrender 0.1.45's own metadata pins PyOpenGL 3.1.0, whose EGL loader fails on current
Mesa, so it is installed with ``--no-deps`` after its dependencies at :data:`PEER_PINS`
(PyOpenGL 3.1.7 among them): the usual way of running pyrender headless today.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from bumpkit.i18n import N_, Text

PEER_ENV = "BUMPKIT_PEER_VENV"
PYRENDER_PIN = "pyrender==0.1.45"
PEER_PINS = ("numpy==1.26.4", "PyOpenGL==3.1.7", "pyglet==1.5.31", "trimesh==4.5.3", "pillow==13.0.0",
             "scipy==1.17.1", "networkx==3.6.1", "imageio==2.39.0", "freetype-py==2.5.1", "six==1.17.0", "packaging==26.4")
"""pyrender 0.1.45's dependencies, pinned (installed first; pyrender after them, --no-deps)."""


def default_peer_venv() -> Path:
    """``$BUMPKIT_PEER_VENV``, else ``pyrender-venv`` in ``$XDG_CACHE_HOME/bumpkit`` (else
    ``~/.cache/bumpkit``), beside bumpkit's disk cache."""
    explicit = os.environ.get(PEER_ENV)
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "bumpkit" / "pyrender-venv"


def peer_python(venv: Path) -> Path:
    return venv / "bin" / "python"


def make_command(venv: Path) -> str:
    return f"bumpkit bench --make-peer-venv {venv}"


def peer_problem(venv: Path) -> str | None:
    """None when ``venv`` can run the peer, else one line saying what is wrong and how to
    make it."""
    python = peer_python(venv)
    if not python.is_file():
        return f"no pyrender peer at {venv} (make it with `{make_command(venv)}`)"
    done = subprocess.run([str(python), "-c", "import pyrender, trimesh, PIL"], capture_output=True, text=True,
                          timeout=120)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["exit status " + str(done.returncode)])[-1]
        return f"the pyrender peer at {venv} does not import ({last}); remake it with `{make_command(venv)}`"
    return None


def install_commands(venv: Path, base_python: str | None = None) -> list[list[str]]:
    """The commands that build the peer's venv, in order."""
    python = base_python or getattr(sys, "_base_executable", None) or sys.executable
    pip = [str(peer_python(venv)), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    return [[python, "-m", "venv", str(venv)], [*pip, *PEER_PINS], [*pip, "--no-deps", PYRENDER_PIN]]


def make_peer_venv(venv: Path, *, echo=print) -> None:
    """Build the peer's venv at ``venv`` (module notes); raises
    :class:`~bumpkit.errors.EnvironmentProblem` naming the step that failed."""
    from bumpkit.errors import EnvironmentProblem

    for argv in install_commands(venv):
        echo(" ".join(argv))
        done = subprocess.run(argv, capture_output=True, text=True)
        if done.returncode != 0:
            tail = (done.stderr.strip().splitlines() or [""])[-1]
            raise EnvironmentProblem(Text(N_("making the pyrender peer failed at `{names} ...`: {tail}"), names=' '.join(argv[:4]), tail=tail))
    problem = peer_problem(venv)
    if problem:
        raise EnvironmentProblem(problem)


__all__ = ["PEER_ENV", "PEER_PINS", "PYRENDER_PIN", "default_peer_venv", "install_commands", "make_peer_venv",
           "peer_problem", "peer_python"]
