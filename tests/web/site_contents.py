"""Every file of a written site as the page reads it: JSON documents unpacked, each blob
unpacked through its descriptor (gzip, delta, shuffle), so a test that searches the site's
text searches what the page gets, not compressed bytes."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

from bumpkit.web.blobs import descriptors, unpack


def _documents(site: Path) -> dict[Path, object]:
    """The site's JSON documents (``*.json``, ``*.json.gz``) by path, parsed."""
    found = {}
    for path in site.rglob("*"):
        if path.name.endswith(".json"):
            found[path] = json.loads(path.read_text(encoding="utf-8"))
        elif path.name.endswith(".json.gz"):
            found[path] = json.loads(gzip.decompress(path.read_bytes()).decode("utf-8"))
    return found


def site_texts(site: Path) -> dict[str, str]:
    """Every file of the site (relative path -> its text as the page reads it, UTF-8 with
    replacement). A blob no document refers to is an error: nothing would read it."""
    site = Path(site)
    documents = _documents(site)
    blob_descriptors = {d["file"]: d for document in documents.values() for d in descriptors(document)}
    texts = {}
    for path in sorted(p for p in site.rglob("*") if p.is_file()):
        name = path.relative_to(site).as_posix()
        if path in documents:
            texts[name] = json.dumps(documents[path], ensure_ascii=False)
        elif name.startswith("data/"):
            assert name in blob_descriptors, f"{name}: no document of the site refers to it"
            texts[name] = unpack(path.read_bytes(), blob_descriptors[name]).decode("utf-8", errors="replace")
        else:
            texts[name] = path.read_bytes().decode("utf-8", errors="replace")
    return texts
