"""When the numba kernels are worth their start-up.

Importing numba and loading its compiled kernels from the cache costs about half a second
on a small machine, more than the numpy references take for a map of a few megapixels
(~7 Mpx/s for central differences on 2 cores), so a single small bake or a render of a
built-in map is faster without numba. The kernels are used when they are asked for
(``accelerated=True``), when numba is loaded already (its start-up is paid), or when a map
(or a batch of maps) has at least :data:`BREAK_EVEN_PIXELS`; ``BUMPKIT_NUMBA=always|never``
overrides the rule. Either way the results are bit-identical.
"""

from __future__ import annotations

import os
import sys

BREAK_EVEN_PIXELS = 4 * 1024 * 1024
"""Pixels from which numba's start-up pays for itself (2048 x 2048), measured as above."""


BATCH_TASKS = 4
"""A batch of this many maps pays numba's start-up once for all of them."""


def preload() -> bool:
    """Import numba now (a batch is coming); False where it is not installed."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def worth_numba(pixels: int, accelerated: bool | None = None) -> bool:
    """Whether to use the numba kernels for ``pixels`` (``accelerated``: None = by the rule,
    True = whenever numba is importable, False = never)."""
    if accelerated is not None:
        return bool(accelerated)
    mode = os.environ.get("BUMPKIT_NUMBA", "auto").strip().lower()
    if mode in ("never", "0", "off"):
        return False
    if mode in ("always", "1", "on"):
        return True
    return "numba" in sys.modules or pixels >= BREAK_EVEN_PIXELS
