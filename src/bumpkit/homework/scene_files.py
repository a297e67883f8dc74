"""The homework scene as its files and options, loaded where it is drawn.

``bumpkit homework run`` and ``check`` send a :class:`SceneFiles` to the drawing process,
which reads the maps and makes the scene itself: this process then never holds the maps
(nor imports numpy to read them) and sends a few bytes instead of the maps' megabytes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from bumpkit.validation import DEFAULT_NZ


@dataclass(frozen=True)
class SceneFiles:
    """ggsample09's scene with the maps in these files (None: the built-in planet's map)."""

    color: Path | None
    height: Path | None
    nz: float = DEFAULT_NZ
    normal_format: str = "rgba8"

    def load(self):
        """The :class:`~bumpkit.render.Scene` (InputError for a map that cannot be read)."""
        from bumpkit.homework.maps import homework_maps
        from bumpkit.homework.scene import homework_scene

        return homework_scene(homework_maps(self.color, self.height), nz=self.nz, normal_format=self.normal_format)
