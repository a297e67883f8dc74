"""Presets by name (they live with their techniques in :mod:`bumpkit.techniques`)."""

from bumpkit.techniques import PRESETS, Preset, get_preset
from bumpkit.validation import DEFAULT_NZ

__all__ = ["PRESETS", "Preset", "build_preset_scene", "get_preset"]


def build_preset_scene(preset: Preset | str, *, nz: float = DEFAULT_NZ):
    """The scene a preset draws: its built-in material on its stage, in its normal format."""
    from bumpkit.scenes.library import material, stage
    from bumpkit.render.scene import Scene

    if isinstance(preset, str):
        preset = get_preset(preset)
    return Scene(maps=material(preset.material), nz=nz, normal_format=preset.normal_format, **stage(preset.mesh))
