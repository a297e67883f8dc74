"""Text on Pillow pictures, one way for every figure bumpkit draws (comparison grids, the
atlas sheet and chart, explain's figures): the scalable default font and word wrapping."""

from __future__ import annotations

from PIL import ImageFont

__all__ = ["font", "wrap"]


def font(size: int):
    """Pillow's default font at ``size`` pixels (the fixed bitmap font on Pillow < 10.1)."""
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1 has only the fixed bitmap font
        return ImageFont.load_default()


def wrap(draw, text: str, typeface, width: int) -> list[str]:
    """``text`` broken at spaces into lines no wider than ``width`` pixels in ``typeface``
    (a single word wider than that keeps its own line)."""
    lines, line = [], ""
    for word in text.split():
        trial = f"{line} {word}".strip()
        if line and draw.textlength(trial, font=typeface) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    return lines + ([line] if line else [])
