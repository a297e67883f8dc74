"""Labelled comparison sheets: images side by side with a caption above each."""

from __future__ import annotations

from typing import Sequence

import numpy as np
from PIL import Image, ImageDraw

from bumpkit.text_drawing import font as _font


def labelled_grid(
    images: Sequence[np.ndarray],
    labels: Sequence[str],
    *,
    columns: int | None = None,
    background: tuple[int, int, int] = (255, 255, 255),
    gap: int = 8,
    title: str | None = None,
) -> np.ndarray:
    """Arrange equally sized (H, W, 3|4) uint8 images in a grid with a caption over each.

    Returns an (H', W', 3) uint8 sheet. Alpha is composited over ``background``.
    """
    if len(images) != len(labels) or not images:
        raise ValueError("labelled_grid needs one label per image and at least one image")
    h, w = images[0].shape[:2]
    if any(im.shape[:2] != (h, w) for im in images):
        raise ValueError("labelled_grid needs images of one size")
    columns = columns or len(images)
    rows = -(-len(images) // columns)
    font_size = max(12, min(28, w // 22))
    font = _font(font_size)
    caption = font_size + 2 * gap
    top = caption if title else 0
    sheet = Image.new("RGB", (columns * w + (columns + 1) * gap, top + rows * (h + caption) + gap), background)
    draw = ImageDraw.Draw(sheet)
    if title:
        draw.text((gap, gap // 2), title, fill=(0, 0, 0), font=font)
    bg = np.array(background, dtype=np.float32)
    for index, (image, label) in enumerate(zip(images, labels)):
        row, col = divmod(index, columns)
        x = gap + col * (w + gap)
        y = top + row * (h + caption)
        rgb = image[..., :3].astype(np.float32)
        if image.shape[2] == 4:
            a = image[..., 3:4].astype(np.float32) / 255.0
            rgb = rgb * a + bg * (1.0 - a)
        sheet.paste(Image.fromarray(np.round(rgb).astype(np.uint8)), (x, y + caption))
        draw.text((x, y + gap), label, fill=(0, 0, 0), font=font)
    return np.asarray(sheet)
