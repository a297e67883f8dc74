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


PLATFORMS = [(system, machine) for system in ("linux", "win32", "darwin")
             for machine in ("x86_64", "AMD64", "arm64", "aarch64")]


def test_platform_markers_are_the_wheel_table():
    """An extra whose module has wheels for a few platforms only carries a marker that
    installs it exactly there (so `bumpkit[all]` installs on every platform), and the
    runtime table (bumpkit.wheel_platforms.WHEELS) says the same platforms."""
    from packaging.requirements import Requirement

    from bumpkit.wheel_platforms import WHEELS

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    marked = {}
    for requirements in config["project"]["optional-dependencies"].values():
        for text in requirements:
            requirement = Requirement(text)
            if requirement.marker is not None:
                marked[requirement.name.lower()] = requirement.marker
    assert set(marked) == set(WHEELS), "markers in pyproject.toml and WHEELS name different modules"
    for module, marker in marked.items():
        installs = {(s, m) for s, m in PLATFORMS if marker.evaluate({"sys_platform": s, "platform_machine": m})}
        assert installs == set(WHEELS[module].platforms), module


def test_an_extra_that_cannot_run_here_says_why(monkeypatch):
    from bumpkit import wheel_platforms
    from bumpkit.errors import MissingExtraError, require_extra

    assert wheel_platforms.why_not_here("almeshopt", system="linux", machine="x86_64",
                                        cpu_flags=frozenset({"sse2", "avx2"})) is None
    assert "AVX2" in wheel_platforms.why_not_here("almeshopt", system="linux", machine="x86_64",
                                                  cpu_flags=frozenset({"sse2"}))
    assert "not macOS arm64" in wheel_platforms.why_not_here("alktx2", system="darwin", machine="arm64")
    assert wheel_platforms.why_not_here("DracoPy", system="darwin", machine="arm64") is None

    monkeypatch.setattr(wheel_platforms, "_cpu_flags", lambda: frozenset({"sse2"}))
    monkeypatch.setattr(wheel_platforms.platform, "machine", lambda: "x86_64")
    monkeypatch.setattr(wheel_platforms.sys, "platform", "linux")
    try:
        require_extra("almeshopt", "meshopt", "m.glb: its meshopt-compressed buffer views")
    except MissingExtraError as error:
        message = str(error)
    else:
        raise AssertionError("require_extra passed on a CPU without AVX2")
    assert message.startswith("m.glb: its meshopt-compressed buffer views needs the 'meshopt' extra")
    assert "AVX2" in message and "pip install" not in message and "\n" not in message


def test_package_data_covers_the_site_pages_and_the_vendored_decoders():
    """Every file the site is written from (bumpkit/web/pages, bumpkit/web/vendor: the
    decoders, their licences, the lockfile and manifest) is in the wheel and the sdist."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["bumpkit"]
    package = ROOT / "src" / "bumpkit"
    covered = {p for pattern in patterns for p in package.glob(pattern) if p.is_file()}
    site_files = {p for folder in ("web/pages", "web/vendor") for p in (package / folder).rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts}
    assert (package / "web/vendor/manifest.json") in site_files
    assert site_files <= covered, sorted(str(p.relative_to(package)) for p in site_files - covered)
    assert "graft src/bumpkit/web/vendor" in (ROOT / "MANIFEST.in").read_text().splitlines()
