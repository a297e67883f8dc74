"""``bumpkit web -o DIR``: the static site, plain files any static host serves.

The pages (``bumpkit/web/pages/*``: HTML, CSS, JavaScript ES modules, no framework, no
build step) are copied as they are; the data they draw is written beside them:
``site.json`` (the presets the page draws, and why the others are not drawn), one
``frames/<preset>.json.gz`` each (:func:`bumpkit.web.scene_data.frame_data`: the program in
GLSL ES 3.00, the uniforms, the camera) and the binary data under ``data/``
(:class:`bumpkit.web.blobs.Blobs`, each array once). The decoders a compressed glTF file
needs are copied under ``vendor/`` as they are vendored in the package (``bumpkit/web/vendor``,
its ``manifest.json``: each file's sha256, each package's licence files), loaded by the page
only for a file that needs them. Nothing is fetched from outside the site at run time.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from bumpkit.web.bake_controls import BAKE_PAGE_FILES, bake_page_data
from bumpkit.web.blobs import Blobs, write_json
from bumpkit.web.glsl_es import NotDrawable
from bumpkit.web.gltf_programs import GLTF_PAGE_FILES, write_gltf_data
from bumpkit.web.homework_page import HOMEWORK_DATA, HOMEWORK_FILES, write_homework_data
from bumpkit.web.index_page import index_body
from bumpkit.web.page_texts import texts_in, texts_written, translations
from bumpkit.web.playground_labels import playground_texts

PAGE_FILES = ("index.html", "index.js", "playground.html", "playground.js", "draw.js", "matrices.js", "data.js", "png.js",
              "query.js", "controls.js", "library.js", "words.js", "style.css", *GLTF_PAGE_FILES, *HOMEWORK_FILES, *BAKE_PAGE_FILES)
"""The site's own files, copied from the package (``bumpkit/web/pages``)."""

FRAME_SIZE = (320, 240)
"""The size the native renderer that reads the textures back is made at (any size: the
textures do not depend on it)."""


@dataclass
class SiteReport:
    """What :func:`write_site` wrote: the presets drawn, those not drawn with the reason,
    the bytes of each file."""

    folder: Path
    drawn: list[str] = field(default_factory=list)
    not_drawn: dict[str, str] = field(default_factory=dict)
    techniques: dict[str, dict] = field(default_factory=dict)  # technique -> {"preset", "frame"?}
    techniques_not_drawn: dict[str, str] = field(default_factory=dict)
    sizes: dict[str, int] = field(default_factory=dict)

    @property
    def total_bytes(self) -> int:
        return sum(self.sizes.values())


TECHNIQUE_STAGE = "ggsample09-bump"
"""The preset whose scene draws a technique that no drawn preset draws (``technique=NAME``)."""


def write_site(folder: Path, presets: list[str] | None = None) -> SiteReport:
    """Write the site into ``folder`` (made if missing; the site's own files in it are
    replaced, anything else there is left alone): every preset of the catalogue by
    default, else those named, and (for the whole catalogue) every technique that none
    of them draws, on :data:`TECHNIQUE_STAGE`'s scene, as ``bumpkit render --preset
    ggsample09-bump --technique NAME`` draws it."""
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    # the whole site is made in a stage beside the folder and moved in at the end: a
    # failure (a full disk, Ctrl-C) leaves the folder as it was and no stage behind
    stage = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    try:
        report = _write_into(stage, presets)
        folder.mkdir(exist_ok=True)
        for entry in sorted(stage.iterdir()):
            target = folder / entry.name
            if target.is_dir() and not target.is_symlink():
                shutil.rmtree(target)
            os.replace(entry, target)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    report.folder = folder
    return report


def _write_into(folder: Path, presets: list[str] | None) -> SiteReport:
    """:func:`write_site` into an empty ``folder``."""
    from bumpkit import scenes
    from bumpkit.render import Renderer
    from bumpkit.techniques import PRESETS
    from bumpkit.web.library_data import write_library
    from bumpkit.web.scene_data import frame_data

    (folder / "frames").mkdir()
    blobs = Blobs(folder)
    report = SiteReport(folder)
    entries = {}
    with texts_written() as written, Renderer(size=FRAME_SIZE, specialise=False) as renderer:
        for name in presets or list(PRESETS):
            built = scenes.build(preset=name)
            try:
                frame = frame_data(built, renderer, blobs)
            except NotDrawable as reason:
                report.not_drawn[name] = reason.text
                continue
            path = write_json(folder, f"frames/{name}", frame)
            entries[name] = {"frame": path, "technique": built.technique.name,
                             "description": PRESETS[name].description}
            report.drawn.append(name)
        if presets is None:
            _technique_frames(folder, entries, report, renderer, blobs)
            site_library = write_library(folder, renderer, blobs)
        write_gltf_data(folder, renderer, blobs)  # a glTF file dropped onto the playground
    write_homework_data(folder, blobs)
    default = "ggsample09-bump" if "ggsample09-bump" in entries else next(iter(entries), None)
    site = {"presets": entries, "not_drawn": report.not_drawn, "default_preset": default,
            "techniques": report.techniques, "techniques_not_drawn": report.techniques_not_drawn,
            "texts": playground_texts()}
    if presets is None:
        site["library"] = site_library
    # every reason the site gives in English (here and in the frames' files), in the other languages
    site["reasons"] = translations(written | texts_in(site))
    (folder / "site.json").write_text(json.dumps(site, indent=1), encoding="utf-8")
    pages = resources.files("bumpkit.web").joinpath("pages")
    for name in PAGE_FILES:
        text = pages.joinpath(name).read_text(encoding="utf-8")
        if name == "index.html":
            text = text.replace("<!-- index -->", index_body(entries, report.not_drawn, report.techniques,
                                                             report.techniques_not_drawn,
                                                             site_library if presets is None else None))
        if name == "playground.html":  # the index in the page: the frame's file is asked for at once
            text = text.replace("<!-- site -->", json.dumps(site).replace("</", "<\\/"))
        if name == "bake.html":
            text = text.replace("<!-- bake controls -->", bake_page_data())
        (folder / name).write_text(text, encoding="utf-8")
    _copy_vendored(folder / "vendor")
    for path in sorted(folder.rglob("*")):
        if path.is_file() and (path.parent.name in ("frames", "data", "library", "gltf")
                               or path.relative_to(folder).parts[0] == "vendor"
                               or path.name in (*PAGE_FILES, "site.json", HOMEWORK_DATA)):
            report.sizes[path.relative_to(folder).as_posix()] = path.stat().st_size
    return report


def vendored_files() -> dict[str, str]:
    """The vendored decoders' files (paths under ``bumpkit/web/vendor``, licences included)
    and their sha256, as its ``manifest.json`` (written by ``scripts/vendor-web``) lists them."""
    manifest = resources.files("bumpkit.web").joinpath("vendor", "manifest.json").read_text(encoding="utf-8")
    return json.loads(manifest)["files"]


def _copy_vendored(folder: Path) -> None:
    """Every vendored file into ``folder`` at its path in the package's vendor folder."""
    vendor = resources.files("bumpkit.web").joinpath("vendor")
    for name in vendored_files():
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(vendor.joinpath(*name.split("/")).read_bytes())


def _technique_frames(folder: Path, entries: dict, report: SiteReport, renderer, blobs: Blobs) -> None:
    """Each catalogue technique: the first drawn preset of it, else a frame of it on
    :data:`TECHNIQUE_STAGE`'s scene, else the reason it is not drawn."""
    from bumpkit import scenes
    from bumpkit.techniques import CATALOGUE
    from bumpkit.web.scene_data import frame_data

    for name in CATALOGUE:
        own = next((p for p, entry in entries.items() if entry["technique"] == name), None)
        if own is not None:
            report.techniques[name] = {"preset": own}
            continue
        try:
            frame = frame_data(scenes.build(preset=TECHNIQUE_STAGE, technique=name), renderer, blobs)
        except NotDrawable as reason:
            report.techniques_not_drawn[name] = reason.text
            continue
        path = write_json(folder, f"frames/technique-{name}", frame)
        report.techniques[name] = {"preset": TECHNIQUE_STAGE, "frame": path}
