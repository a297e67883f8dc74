"""numba's on-disk cache, made optional: a cache that cannot be written costs time, never the run.

numba compiles a kernel on first use and keeps the machine code in a cache folder
(``__pycache__`` next to the module, or ``NUMBA_CACHE_DIR``) so the next run starts at
once. When that folder cannot be written (a full disk, ``ulimit -f``, a read-only
installation) numba raises from the kernel's first call, an ``OSError`` traceback in
the middle of a bake. :func:`njit_cached` is ``numba.njit(cache=True)`` without that
failure: the first cache write that fails prints one note and turns caching off for the
rest of the process; the kernels run as compiled.
"""

from __future__ import annotations

import sys

from bumpkit.io._text import describe, one_line

_saving = [True]  # False once a cache write has failed: the rest would fail too


def njit_cached(**options):
    """``numba.njit(cache=True, **options)``, falling back to no cache as the module says."""
    import numba

    def decorate(function):
        dispatcher = numba.njit(**options)(function)
        if not hasattr(dispatcher, "enable_caching"):  # NUMBA_DISABLE_JIT: a plain function
            return dispatcher
        try:
            dispatcher.enable_caching()
        except (OSError, RuntimeError) as exc:  # numba found no folder it can write
            _give_up(None, exc)
            return dispatcher
        dispatcher._cache = _TolerantCache(dispatcher._cache)
        return dispatcher

    return decorate


class _TolerantCache:
    """A numba cache (``load_overload``/``save_overload``) whose file errors are not errors."""

    def __init__(self, cache):
        self._cache = cache

    def load_overload(self, sig, target_context):
        try:
            return self._cache.load_overload(sig, target_context)
        except OSError:  # an unreadable cache entry: compile instead
            return None

    def save_overload(self, sig, data):
        if not _saving[0]:
            return
        try:
            self._cache.save_overload(sig, data)
        except OSError as exc:
            _give_up(self._cache.cache_path, exc)

    def __getattr__(self, name):
        return getattr(self._cache, name)


def _give_up(folder, exc: BaseException) -> None:
    if not _saving[0]:
        return
    _saving[0] = False
    reason = (exc.strerror or describe(exc)).lower() if isinstance(exc, OSError) else describe(exc)
    where = f" in {folder}" if folder else ""
    print(one_line(f"note: numba's cache{where} cannot be written ({reason}); compiling without it, "
                   "so each run compiles again"), file=sys.stderr)


__all__ = ["njit_cached"]
