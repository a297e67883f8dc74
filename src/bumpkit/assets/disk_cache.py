"""Built-in materials cached on disk, so that a command does not rebuild them every run.

Generating the planet takes about half a second on a small machine, reading it back a few
milliseconds. The maps are exact multiples of 1/255, so they are stored as 8-bit arrays
(``.npz``, uncompressed) and read back bit for bit. The key is the material's name, its
generator's keyword arguments and a digest of the generators' own source files
(:mod:`bumpkit.assets`), so any change to a generator makes a new entry by itself.

Where: ``$BUMPKIT_CACHE_DIR``, else ``$XDG_CACHE_HOME/bumpkit``, else ``~/.cache/bumpkit``;
``BUMPKIT_CACHE_DIR=off`` turns the cache off. Entries are written to a temporary file and
renamed, so concurrent runs never see half a file; a cache that cannot be read or written
(a read-only home, a full disk) is skipped without a word: it only saves time.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Callable
from pathlib import Path

import numpy as np

from bumpkit.assets.noise import MaterialMaps
from bumpkit.cache import cache_dir, cached_arrays  # the one cache folder rule, the one atomic write

FORMAT = 1
"""Bumped when the stored layout changes."""


@functools.cache
def _generators_digest() -> str:
    """A digest of the source of every module in this package: generators and helpers."""
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _entry_key(name: str, options: dict) -> str:
    key = repr((FORMAT, name, sorted(options.items()), _generators_digest())).encode()
    return f"materials/{name}-{hashlib.sha256(key).hexdigest()[:20]}"


def entry_path(name: str, options: dict) -> Path | None:
    folder = cache_dir()
    if folder is None:
        return None
    return folder / f"{_entry_key(name, options)}.npz"


def _to_u8(values: np.ndarray) -> np.ndarray:
    return np.rint(values * np.float32(255.0)).astype(np.uint8)


def _from_u8(values: np.ndarray) -> np.ndarray:
    out = values.astype(np.float32) / np.float32(255.0)
    out.setflags(write=False)
    return out


class _NotExact(Exception):
    """Maps that are not exact multiples of 1/255: given back as they are, not cached."""

    def __init__(self, maps: MaterialMaps):
        self.maps = maps


def cached_material(name: str, factory: Callable[..., MaterialMaps], **options) -> MaterialMaps:
    """``factory(**options)``, from the disk cache when it holds it (bit for bit the same).

    The entry is :func:`bumpkit.cache.cached_arrays`'s (written atomically, skipped when
    the folder cannot be used), holding the maps as 8-bit arrays; maps that 8 bits would
    change are not cached rather than changed.
    """
    if cache_dir() is None:
        return factory(**options)

    def make() -> dict[str, np.ndarray]:
        maps = factory(**options)
        color, height = _to_u8(maps.color), _to_u8(maps.height)
        if not (np.array_equal(_from_u8(color), maps.color) and np.array_equal(_from_u8(height), maps.height)):
            raise _NotExact(maps)
        return {"color": color, "height": height}

    try:
        stored = cached_arrays(_entry_key(name, options), make)
    except _NotExact as given:
        return given.maps
    if set(stored) != {"color", "height"} or any(a.dtype != np.uint8 for a in stored.values()):
        return factory(**options)  # an entry from elsewhere: made again, left alone
    return MaterialMaps(name=name, color=_from_u8(stored["color"]), height=_from_u8(stored["height"]))
