"""A built wheel must carry every shader: pyproject's package-data globs cover them all."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_package_data_covers_every_glsl_file():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["bumpkit"]
    package = ROOT / "src" / "bumpkit"
    covered = {p for pattern in patterns for p in package.glob(pattern)}
    shaders = set(package.rglob("*.glsl"))
    assert shaders, "no shaders found"
    assert shaders <= covered, sorted(str(p.relative_to(package)) for p in shaders - covered)


def test_readme_quick_start_is_what_ci_runs():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    assert "    scripts/run demo\n    scripts/run test\n" in readme
    assert "scripts/run test" in ci
