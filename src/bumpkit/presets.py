"""Presets by name (they live with their techniques in :mod:`bumpkit.techniques`)."""

from bumpkit.techniques import PRESETS, Preset, get_preset

__all__ = ["PRESETS", "Preset", "get_preset"]
