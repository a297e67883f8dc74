"""Pillow drawing primitives shared by explain's figures: fonts, arrows, a plot area that
maps data to pixels, labelled panels. Figures are RGB uint8 arrays."""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw

from bumpkit.text_drawing import font

INK = (30, 30, 35)
MUTED = (110, 110, 120)
PAPER = (255, 255, 255)
GRID = (225, 225, 230)
# one colour per vector, in every figure
COLOURS = {"T": (215, 50, 40), "B": (40, 160, 60), "N": (40, 90, 220), "N'": (0, 170, 190), "L": (235, 170, 0),
           "V": (120, 120, 130), "H": (190, 60, 190)}
KIND_COLOURS = {"layer": (40, 90, 220), "interpolated": (0, 170, 120), "binary": (235, 120, 0), "refined": (190, 40, 190),
                "lookup": (40, 90, 220)}


def canvas(width: int, height: int) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    image = Image.new("RGB", (int(width), int(height)), PAPER)
    return image, ImageDraw.Draw(image)


def arrow(draw, start, end, colour, *, width: int = 3, head: float = 9.0) -> None:
    """A line from ``start`` to ``end`` with a filled head at ``end`` (a dot when shorter than the head)."""
    (x0, y0), (x1, y1) = start, end
    length = math.hypot(x1 - x0, y1 - y0)
    if length < head:
        draw.ellipse((x1 - 4, y1 - 4, x1 + 4, y1 + 4), fill=colour)
        return
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    base = (x1 - head * ux, y1 - head * uy)
    draw.line((x0, y0, base[0], base[1]), fill=colour, width=width)
    side = head * 0.5
    draw.polygon([(x1, y1), (base[0] - side * uy, base[1] + side * ux), (base[0] + side * uy, base[1] - side * ux)], fill=colour)


def ring(draw, centre, radius: float, colour, width: int = 2) -> None:
    x, y = centre
    draw.ellipse((x - radius, y - radius, x + radius, y + radius), outline=colour, width=width)


def cross(draw, centre, radius: float, colour, width: int = 2) -> None:
    x, y = centre
    draw.line((x - radius, y - radius, x + radius, y + radius), fill=colour, width=width)
    draw.line((x - radius, y + radius, x + radius, y - radius), fill=colour, width=width)


def dashed(draw, start, end, colour, *, dash: float = 6.0, width: int = 1) -> None:
    (x0, y0), (x1, y1) = start, end
    length = math.hypot(x1 - x0, y1 - y0)
    steps = max(int(length / dash), 1)
    for k in range(0, steps, 2):
        a, b = k / steps, min((k + 1) / steps, 1.0)
        draw.line((x0 + a * (x1 - x0), y0 + a * (y1 - y0), x0 + b * (x1 - x0), y0 + b * (y1 - y0)), fill=colour, width=width)


@dataclass(frozen=True)
class Plot:
    """A rectangle ``box = (x0, y0, x1, y1)`` of the image showing data ``x_range`` x ``y_range``."""

    box: tuple[float, float, float, float]
    x_range: tuple[float, float]
    y_range: tuple[float, float]

    def __call__(self, x: float, y: float) -> tuple[float, float]:
        (x0, y0, x1, y1), (a, b), (c, d) = self.box, self.x_range, self.y_range
        return x0 + (x - a) / (b - a) * (x1 - x0), y1 - (y - c) / (d - c) * (y1 - y0)

    @contextmanager
    def inside(self, image: Image.Image):
        """A draw whose strokes are clipped to the plot's box (drawn on a copy, pasted back)."""
        layer = image.copy()
        yield ImageDraw.Draw(layer)
        box = tuple(int(round(v)) for v in self.box)
        image.paste(layer.crop(box), box[:2])

    def axes(self, draw, x_label: str, y_label: str, *, size: int = 12) -> None:
        """Frame, grid lines at round values and their numbers, axis labels."""
        x0, y0, x1, y1 = self.box
        small = font(size)
        for value in nice_ticks(*self.x_range):
            px, _ = self(value, self.y_range[0])
            draw.line((px, y0, px, y1), fill=GRID)
            draw.text((px, y1 + 3), f"{value:g}", fill=MUTED, font=small, anchor="ma")
        for value in nice_ticks(*self.y_range):
            _, py = self(self.x_range[0], value)
            draw.line((x0, py, x1, py), fill=GRID)
            draw.text((x0 - 4, py), f"{value:g}", fill=MUTED, font=small, anchor="rm")
        draw.rectangle(self.box, outline=MUTED)
        draw.text(((x0 + x1) / 2, y1 + size + 6), x_label, fill=INK, font=small, anchor="ma")
        draw.text((x0, y0 - 4), y_label, fill=INK, font=small, anchor="ld")


def nice_ticks(low: float, high: float, count: int = 6) -> list[float]:
    """Round values (1, 2, 5 x 10^k apart) inside [low, high]."""
    span = high - low
    if not span > 0:
        return [low]
    raw = span / count
    magnitude = 10.0 ** math.floor(math.log10(raw))
    step = next(m * magnitude for m in (1.0, 2.0, 5.0, 10.0) if m * magnitude >= raw)
    first = math.ceil(low / step) * step
    return [round(first + k * step, 12) for k in range(int((high - first) / step + 1e-9) + 1)]


def title(draw, text: str, at=(10, 8), size: int = 15) -> None:
    draw.text(at, text, fill=INK, font=font(size))


def as_array(image: Image.Image) -> np.ndarray:
    return np.asarray(image.convert("RGB")).copy()


def paste(image: Image.Image, pixels: np.ndarray, at) -> None:
    image.paste(Image.fromarray(np.ascontiguousarray(pixels)), (int(at[0]), int(at[1])))
