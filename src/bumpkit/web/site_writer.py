"""``bumpkit web -o DIR``: the static site, plain files any static host serves.

The pages (``bumpkit/web/pages/*``: HTML, CSS, JavaScript ES modules, no framework, no
build step) are copied as they are; the data they draw is written beside them:
``site.json`` (the presets the page draws, and why the others are not drawn), one
``frames/<preset>.json`` each (:func:`bumpkit.web.scene_data.frame_data`: the program in
GLSL ES 3.00, the uniforms, the camera) and the binary data under ``data/``
(:class:`bumpkit.web.blobs.Blobs`, each array once). Nothing is fetched from outside
the site at run time.
"""

from __future__ import annotations

import html
import json
import shutil
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from bumpkit.web.blobs import Blobs
from bumpkit.web.glsl_es import NotDrawable

PAGE_FILES = ("index.html", "playground.html", "playground.js", "draw.js", "matrices.js", "data.js", "png.js",
              "query.js", "controls.js", "style.css")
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
    sizes: dict[str, int] = field(default_factory=dict)

    @property
    def total_bytes(self) -> int:
        return sum(self.sizes.values())


def write_site(folder: Path, presets: list[str] | None = None) -> SiteReport:
    """Write the site into ``folder`` (made if missing; the site's own files in it are
    replaced, anything else there is left alone): every preset of the catalogue by
    default, else those named."""
    from bumpkit import scenes
    from bumpkit.render import Renderer
    from bumpkit.techniques import PRESETS
    from bumpkit.web.scene_data import frame_data

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for old in ("frames", "data"):
        shutil.rmtree(folder / old, ignore_errors=True)
    (folder / "frames").mkdir()
    blobs = Blobs(folder)
    report = SiteReport(folder)
    entries = {}
    with Renderer(size=FRAME_SIZE, specialise=False) as renderer:
        for name in presets or list(PRESETS):
            built = scenes.build(preset=name)
            try:
                frame = frame_data(built, renderer, blobs)
            except NotDrawable as reason:
                report.not_drawn[name] = str(reason)
                continue
            path = f"frames/{name}.json"
            (folder / path).write_text(json.dumps(frame, separators=(",", ":")), encoding="utf-8")
            entries[name] = {"frame": path, "technique": built.technique.name,
                             "description": PRESETS[name].description}
            report.drawn.append(name)
    default = "ggsample09-bump" if "ggsample09-bump" in entries else next(iter(entries), None)
    site = {"presets": entries, "not_drawn": report.not_drawn, "default_preset": default}
    (folder / "site.json").write_text(json.dumps(site, indent=1), encoding="utf-8")
    pages = resources.files("bumpkit.web").joinpath("pages")
    for name in PAGE_FILES:
        text = pages.joinpath(name).read_text(encoding="utf-8")
        if name == "index.html":
            text = text.replace("<!-- presets -->", _preset_table(entries, report.not_drawn))
        if name == "playground.html":  # the index in the page: the frame's file is asked for at once
            text = text.replace("<!-- site -->", json.dumps(site).replace("</", "<\\/"))
        (folder / name).write_text(text, encoding="utf-8")
    for path in sorted(folder.rglob("*")):
        if path.is_file() and (path.parent.name in ("frames", "data") or path.name in (*PAGE_FILES, "site.json")):
            report.sizes[path.relative_to(folder).as_posix()] = path.stat().st_size
    return report


def _preset_table(entries: dict, not_drawn: dict) -> str:
    """The index page's table: each preset, a link to its frame or the reason it is not drawn."""
    rows = [f'<tr><td><a href="playground.html?preset={html.escape(name)}">{html.escape(name)}</a></td>'
            f"<td>{html.escape(entry['technique'])}</td><td>{html.escape(entry['description'])}</td></tr>"
            for name, entry in entries.items()]
    rows += [f"<tr><td>{html.escape(name)}</td><td>not drawn</td><td>{html.escape(why)}</td></tr>"
             for name, why in not_drawn.items()]
    return "<table><tr><th>preset</th><th>technique</th><th>what it shows</th></tr>\n" + "\n".join(rows) + "\n</table>"
