"""bumpkit's disk cache: arrays that take seconds to compute and never change for the same
input (an environment's prefiltered maps, the split-sum table), kept between runs.

The folder is ``$BUMPKIT_CACHE_DIR``, else ``$XDG_CACHE_HOME/bumpkit``, else
``~/.cache/bumpkit``. An entry is one ``.npz`` file named by a hash of everything its
contents depend on (the inputs' bytes, the parameters, :data:`CACHE_VERSION`), written
atomically, so concurrent runs and interrupted writes leave either a whole entry or none.
The cache is only a shortcut: a folder that cannot be made or written, or an entry that
cannot be read, means computing again, never an error.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import secrets
from pathlib import Path
from typing import Callable

import numpy as np

CACHE_VERSION = "1"
"""Part of every key: bump it when a cached computation changes."""


def cache_dir() -> Path | None:
    """The cache folder; None when ``BUMPKIT_CACHE_DIR`` is ``off`` (or empty, ``0``, ``none``)."""
    explicit = os.environ.get("BUMPKIT_CACHE_DIR")
    if explicit is not None:
        return None if explicit.strip().lower() in ("", "off", "0", "none") else Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "bumpkit"


def cache_key(kind: str, *parts) -> str:
    """``kind-<sha256>`` of the parts (bytes, arrays, or anything with a stable ``repr``)."""
    digest = hashlib.sha256(CACHE_VERSION.encode())
    for part in parts:
        if isinstance(part, np.ndarray):
            digest.update(repr((part.dtype.str, part.shape)).encode())
            digest.update(np.ascontiguousarray(part).tobytes())
        elif isinstance(part, (bytes, bytearray, memoryview)):
            digest.update(bytes(part))
        else:
            digest.update(repr(part).encode())
        digest.update(b"\0")
    return f"{kind}-{digest.hexdigest()[:32]}"


def cached_arrays(key: str, compute: Callable[[], dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The arrays stored under ``key``, or ``compute()``'s, stored for next time."""
    folder = cache_dir()
    if folder is None:
        return compute()
    path = folder / f"{key}.npz"
    with contextlib.suppress(Exception):  # missing, partial or foreign: compute again
        with np.load(path, allow_pickle=False) as stored:
            return {name: stored[name] for name in stored.files}
    arrays = compute()
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        temp = path.with_name(f".{path.stem}-{secrets.token_hex(4)}.npz")
        try:
            with open(temp, "wb") as stream:
                np.savez(stream, **arrays)
            os.replace(temp, path)
        finally:
            with contextlib.suppress(FileNotFoundError):
                temp.unlink()
    return arrays
