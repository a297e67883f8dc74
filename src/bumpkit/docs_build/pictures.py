"""The pictures of the technique pages: every preset, and each preset's "without" picture.

A preset with ``compare_with`` is shown as ``bumpkit compare PRESET`` shows it: the
comparison preset on the left ("without"), the preset on the right ("with"), both at the
preset's own phase. So a picture is a (preset, phase) pair, drawn with the preset's
technique, parameters, material and stage through the one Renderer, and named
``<preset>.png`` at the preset's own phase, ``<preset>-t<phase>.png`` at another one.

Pictures are small (:data:`SIZE`) straight-alpha RGBA PNGs; regenerating one on another
driver may differ in a few levels here and there, hence :func:`difference` and the
tolerance in :data:`TOLERANCE`, which the reproducibility test applies.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

SIZE = (320, 240)
"""Width and height of a preset picture."""

FOLDER = "images/presets"
"""Where the preset pictures live, relative to ``docs/``."""

README_PICTURE = "images/compare.png"
"""The README's picture: ``bumpkit demo``'s ``compare.png`` (ggsample09 without / with bump mapping)."""
README_SIZE = (640, 480)


@dataclass(frozen=True)
class Picture:
    """One picture: a preset drawn at a phase."""

    preset: str
    phase: float

    @property
    def file_name(self) -> str:
        from bumpkit.techniques import get_preset

        if self.phase == get_preset(self.preset).phase:
            return f"{self.preset}.png"
        return f"{self.preset}-t{self.phase:g}.png"

    @property
    def path(self) -> str:
        """Relative to ``docs/``."""
        return f"{FOLDER}/{self.file_name}"


def own_picture(preset) -> Picture:
    return Picture(preset.name, preset.phase)


def without_picture(preset) -> Picture | None:
    """The comparison preset at this preset's phase (``bumpkit compare``'s rule), or None."""
    if preset.compare_with is None:
        return None
    return Picture(preset.compare_with, preset.phase)


def all_pictures() -> list[Picture]:
    """Every picture the pages show, each once, in a stable order."""
    from bumpkit.techniques import PRESETS

    wanted: dict[str, Picture] = {}
    for preset in PRESETS.values():
        for picture in (own_picture(preset), without_picture(preset)):
            if picture is not None:
                wanted.setdefault(picture.file_name, picture)
    return [wanted[name] for name in sorted(wanted)]


def render_picture(renderer, picture: Picture) -> np.ndarray:
    """The picture as an (H, W, 4) uint8 array, drawn as ``bumpkit render --preset`` draws it."""
    from bumpkit.presets import build_preset_scene
    from bumpkit.techniques import get_preset

    preset = get_preset(picture.preset)
    return renderer.render(build_preset_scene(preset), preset.technique, picture.phase, dict(preset.params))


def readme_picture(renderer) -> np.ndarray:
    """``bumpkit demo``'s comparison sheet: ggsample09 as shipped next to the homework answer."""
    from bumpkit.commands.demo import COMPARE_PHASE
    from bumpkit.compose import labelled_grid
    from bumpkit.render import ggsample09_scene

    scene = ggsample09_scene()
    without = renderer.render(scene, "ggsample09", COMPARE_PHASE)
    with_bump = renderer.render(scene, "ggsample09-bump", COMPARE_PHASE)
    return labelled_grid([without, with_bump], ["without: ggsample09 as shipped", "with: bump mapping (normal map, nz = 10)"])


def write_pictures(docs: Path, renderer, *, size: tuple[int, int] = SIZE, progress=None) -> list[Path]:
    """Draw every picture into ``docs/images/presets/`` (replacing what is there, removing
    pictures no preset shows any more) and the README's picture; returns the paths. A
    stored picture with exactly the new pixels is left as it is, so that a change of the
    PNG encoder alone does not rewrite every file in the history."""
    folder = docs / FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    pictures = all_pictures()
    renderer.resize(size)
    written = []
    for picture in pictures:
        path = folder / picture.file_name
        _keep_or_write(path, render_picture(renderer, picture))
        written.append(path)
        if progress is not None:
            progress(path)
    for stale in sorted(set(folder.glob("*.png")) - set(written)):
        stale.unlink()
    renderer.resize(README_SIZE)
    path = docs / README_PICTURE
    _keep_or_write(path, readme_picture(renderer))
    written.append(path)
    return written


def _keep_or_write(path: Path, pixels: np.ndarray) -> None:
    from bumpkit.errors import InputError
    from bumpkit.io import read_image, write_png

    if path.is_file():
        try:
            stored = np.round(read_image(path, channels=pixels.shape[2]) * 255).astype(np.uint8)
        except InputError:  # unreadable: replaced below
            stored = None
        if stored is not None and stored.shape == pixels.shape and np.array_equal(stored, pixels):
            return
    write_png(path, pixels, compression="small")  # committed files: size over speed


@dataclass(frozen=True)
class Tolerance:
    """How far a regenerated picture may be from the stored one (8-bit levels)."""

    pixel_levels: int = 3               # a pixel "differs" when a channel is off by more
    max_differing_share: float = 0.002  # at most this share of the pixels may differ
    max_mean_levels: float = 0.25       # mean absolute difference over all channels


TOLERANCE = Tolerance()


@dataclass(frozen=True)
class Difference:
    mean_levels: float
    differing_share: float
    max_levels: int

    def within(self, tolerance: Tolerance = TOLERANCE) -> bool:
        return self.mean_levels <= tolerance.max_mean_levels and self.differing_share <= tolerance.max_differing_share


def difference(a: np.ndarray, b: np.ndarray, tolerance: Tolerance = TOLERANCE) -> Difference:
    """How two pictures of one size differ, in 8-bit levels. With straight alpha a colour
    under alpha 0 is not part of the picture, so it counts as black there."""
    if a.shape != b.shape:
        raise ValueError(f"pictures of different shapes: {a.shape} and {b.shape}")
    a = a.astype(np.int16)
    b = b.astype(np.int16)
    if a.shape[2] == 4:
        # under alpha 0 the colour is not part of the picture (straight alpha)
        a[..., :3] *= a[..., 3:4] > 0
        b[..., :3] *= b[..., 3:4] > 0
    diff = np.abs(a - b)
    per_pixel = diff.max(axis=2)
    return Difference(float(diff.mean()), float(np.mean(per_pixel > tolerance.pixel_levels)), int(diff.max()))


__all__ = ["FOLDER", "Picture", "README_PICTURE", "SIZE", "TOLERANCE", "Difference", "Tolerance", "all_pictures",
           "difference", "own_picture", "readme_picture", "render_picture", "without_picture", "write_pictures"]
