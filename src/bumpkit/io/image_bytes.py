"""An image held in memory (a glTF buffer view or data URI) where the image readers take a
path: :func:`bumpkit.io.images.load_image` decodes it from its bytes, with no temporary
file, and names it in errors by its label."""

from __future__ import annotations

import io
import os
from types import SimpleNamespace


class ImageBytes(os.PathLike):
    """``data``, an encoded image; ``label`` stands for the path in messages (``"<label>:
    <problem>"``); ``suffix`` (``".tga"``) tells a format without a magic number."""

    def __init__(self, data: bytes, label: str, suffix: str = ""):
        self.data, self.label, self.suffix = data, label, suffix

    def __fspath__(self) -> str:
        return self.label

    def __repr__(self) -> str:
        return f"ImageBytes({len(self.data)} bytes, {self.label!r})"

    def head(self, size: int) -> bytes:
        return self.data[:size]

    def read_bytes(self) -> bytes:
        return self.data

    def stat(self) -> SimpleNamespace:
        return SimpleNamespace(st_size=len(self.data))

    def stream(self) -> io.BytesIO:
        return io.BytesIO(self.data)
