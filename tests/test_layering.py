"""The source tree's shape: packages import only the layers below them (so the route of
one ``render --mesh M`` goes down the layers once), and no source file is so long that it
holds more than one job."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "bumpkit"

LAYERS = (
    # shared facts and plumbing: errors, limits, checks, files and numpy-only maps
    {"__init__", "errors", "i18n", "budget", "interrupts", "cache", "validation", "numba_cache", "io", "maps",
     "map_kinds", "text_drawing", "animation", "compose", "wheel_platforms"},
    {"assets", "mesh", "gl"},
    {"techniques"},
    {"render"},                       # draws, and only draws
    {"scenes", "presets", "analysis"},  # what is drawn: scenes by keywords, model files, ground truth
    {"homework", "explain", "atlas", "bench", "viewer", "commands", "cli", "docs_build", "web", "__main__"},
)
"""Lowest first; a module may import its own layer and the ones below."""

MAX_LINES = 500
SPLIT_PENDING: set[str] = set()
"""Files being split as this is written (strict: one that is split must leave this set)."""


def _layer(part: str) -> int:
    for level, names in enumerate(LAYERS):
        if part in names:
            return level
    raise AssertionError(f"bumpkit.{part} is in no layer of tests/test_layering.py: add it where it belongs")


def _imports(path: Path):
    """(line, bumpkit subpackage) of every import of bumpkit in ``path``, function-level ones too."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names = []
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
            if node.module == "bumpkit":  # a submodule, or a name of the package itself (__version__)
                names = [f"bumpkit.{alias.name}" if _is_module(alias.name) else "bumpkit.__init__"
                         for alias in node.names]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        for name in names:
            parts = name.split(".")
            if parts[0] == "bumpkit" and len(parts) > 1:
                yield node.lineno, parts[1]


def _is_module(name: str) -> bool:
    return (SOURCE / name).is_dir() or (SOURCE / f"{name}.py").is_file()


def _home(path: Path) -> str:
    rel = path.relative_to(SOURCE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _sources():
    return sorted(p for p in SOURCE.rglob("*.py") if "__pycache__" not in p.parts)


def test_every_package_imports_only_its_layer_and_below():
    upward = []
    for path in _sources():
        home = _home(path)
        for line, part in _imports(path):
            if part != home and _layer(part) > _layer(home):
                upward.append(f"{path.relative_to(SOURCE)}:{line} imports bumpkit.{part} "
                              f"(layer {_layer(part)}) from layer {_layer(home)}")
    assert not upward, "\n".join(upward)


def test_the_layer_check_sees_an_upward_import(tmp_path):
    # the check must be able to fail: a function-level import of scenes from render
    probe = tmp_path / "probe.py"
    probe.write_text("def f():\n    from bumpkit.scenes.applies import RULES\n    import bumpkit.viewer\n")
    assert [part for _, part in _imports(probe)] == ["scenes", "viewer"]
    assert _layer("scenes") > _layer("render") and _layer("viewer") > _layer("render")


def _marked(path: Path):
    name = path.relative_to(SOURCE).as_posix()
    if name in SPLIT_PENDING:
        return pytest.param(path, marks=pytest.mark.xfail(strict=True, reason="being split"), id=name)
    return pytest.param(path, id=name)


@pytest.mark.parametrize("path", [_marked(p) for p in _sources()])
def test_no_source_file_is_over_500_lines(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{path.relative_to(SOURCE)}: {lines} lines; split it by concern (at most {MAX_LINES})"
