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
import os
import secrets
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from bumpkit.assets.noise import MaterialMaps
from bumpkit.cache import cache_dir  # the one cache folder rule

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


def entry_path(name: str, options: dict) -> Path | None:
    folder = cache_dir()
    if folder is None:
        return None
    key = repr((FORMAT, name, sorted(options.items()), _generators_digest())).encode()
    return folder / "materials" / f"{name}-{hashlib.sha256(key).hexdigest()[:20]}.npz"


def _to_u8(values: np.ndarray) -> np.ndarray:
    return np.rint(values * np.float32(255.0)).astype(np.uint8)


def _from_u8(values: np.ndarray) -> np.ndarray:
    out = values.astype(np.float32) / np.float32(255.0)
    out.setflags(write=False)
    return out


def _read(path: Path, name: str) -> MaterialMaps | None:
    try:
        with np.load(path, allow_pickle=False) as data:
            return MaterialMaps(name=name, color=_from_u8(data["color"]), height=_from_u8(data["height"]))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None  # missing, truncated or from elsewhere: made again


def _write(path: Path, maps: MaterialMaps) -> None:
    color, height = _to_u8(maps.color), _to_u8(maps.height)
    if not (np.array_equal(_from_u8(color), maps.color) and np.array_equal(_from_u8(height), maps.height)):
        return  # not exact multiples of 1/255: not cached rather than changed
    temp = path.with_name(f".{path.stem}-{secrets.token_hex(4)}.tmp.npz")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(temp, "wb") as stream:
            np.savez(stream, color=color, height=height)
        os.replace(temp, path)
    except OSError:
        pass
    finally:
        try:
            temp.unlink()
        except OSError:
            pass


def cached_material(name: str, factory: Callable[..., MaterialMaps], **options) -> MaterialMaps:
    """``factory(**options)``, from the disk cache when it holds it (bit for bit the same)."""
    path = entry_path(name, options)
    if path is not None and path.is_file():
        maps = _read(path, name)
        if maps is not None:
            return maps
    maps = factory(**options)
    if path is not None:
        _write(path, maps)
    return maps
