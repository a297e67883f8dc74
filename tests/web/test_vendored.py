"""The decoders vendored for the playground (``bumpkit/web/vendor``, written by
``scripts/vendor-web`` from the npm registry): each file as its manifest's sha256 says (as
the pinned package ships it), each package pinned alike in package.json, the lockfile and the
manifest, every file the page loads among them, and every package's licence written into
the site beside its code."""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import bumpkit.web

VENDOR = Path(bumpkit.web.__file__).parent / "vendor"
PINS = ("package.json", "package-lock.json", "manifest.json")
"""The folder's own files: what is vendored and at which version."""


def _manifest() -> dict:
    return json.loads((VENDOR / "manifest.json").read_text(encoding="utf-8"))


def test_every_vendored_file_is_the_one_the_manifest_names():
    files = _manifest()["files"]
    found = {p.relative_to(VENDOR).as_posix() for p in VENDOR.rglob("*") if p.is_file()} - set(PINS)
    assert found == set(files)
    for name, digest in files.items():
        assert hashlib.sha256((VENDOR / name).read_bytes()).hexdigest() == digest, f"{name} differs from its manifest"


def test_every_package_is_pinned_alike_in_package_json_the_lockfile_and_the_manifest():
    wanted = json.loads((VENDOR / "package.json").read_text(encoding="utf-8"))["dependencies"]
    lock = json.loads((VENDOR / "package-lock.json").read_text(encoding="utf-8"))["packages"]
    packages = _manifest()["packages"]
    assert set(packages) == set(wanted)
    for name, entry in packages.items():
        assert re.fullmatch(r"\d+\.\d+\.\d+", wanted[name]), f"{name}: {wanted[name]} is not one version"
        assert entry["version"] == wanted[name] == lock[f"node_modules/{name}"]["version"]
        assert entry["integrity"] == lock[f"node_modules/{name}"]["integrity"] and entry["integrity"].startswith("sha512-")
        assert entry["licence"] and all(path.startswith(f"{name}/") for path in entry["licence"])
    assert {f.split("/", 1)[0] for f in _manifest()["files"]} == set(packages)


def test_the_page_loads_only_vendored_files():
    script = (VENDOR.parent / "pages" / "gltf_vendor.js").read_text(encoding="utf-8")
    block = script[script.index("DECODER_FILES = {"):script.index("};", script.index("DECODER_FILES = {"))]
    loaded = re.findall(r"'([^']+)'", block)
    assert loaded and set(loaded) <= set(_manifest()["files"]), set(loaded) - set(_manifest()["files"])


def test_every_vendored_package_ships_its_licence_in_the_site(site):
    for name, entry in _manifest()["packages"].items():
        for path in entry["licence"]:
            shipped = site.folder / "vendor" / path
            assert shipped.read_bytes() == (VENDOR / path).read_bytes(), f"{name}: {path} not in the site"
    for path in _manifest()["files"]:
        assert (site.folder / "vendor" / path).is_file(), path
