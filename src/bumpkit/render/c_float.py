"""The C library's single-precision functions, as ggsample09 calls them (``cosf``, ``sinf``,
``tanf``): its rotation and projection matrices are made with them.

numpy's float32 ``cos``/``sin`` are its own SIMD code and differ from the C library in the
last bit for about one argument in seven; even ``float32(math.cos(x))`` (the correctly
rounded value) differs from glibc's ``cosf`` for about one in a hundred. So the functions
are called from the C library itself, through ctypes. Where no C maths library can be
loaded (a platform without one under that name) the correctly rounded value stands in.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import math
from functools import lru_cache

import numpy as np

_NAMES = ("cosf", "sinf", "tanf")


_USUAL_NAMES = ("libm.so.6", "libm.dylib", "ucrtbase")
"""The C maths library's file name on glibc Linux, macOS and Windows: opening one by name
costs microseconds, where ``ctypes.util.find_library`` runs ``ldconfig -p`` (or a
compiler) in a child process on Linux."""


def _library_names():
    yield from _USUAL_NAMES
    yield ctypes.util.find_library("m")
    yield ctypes.util.find_library("c")


@lru_cache(maxsize=1)
def _library() -> dict:
    """name -> ctypes function, or {} when the C maths library cannot be loaded."""
    for name in _library_names():
        if not name:
            continue
        try:
            lib = ctypes.CDLL(name)
            functions = {n: getattr(lib, n) for n in _NAMES}
        except (OSError, AttributeError):
            continue
        for function in functions.values():
            function.restype, function.argtypes = ctypes.c_float, [ctypes.c_float]
        return functions
    return {}


def _call(name: str, fallback, x) -> np.float32:
    x = np.float32(x)
    function = _library().get(name)
    if function is None:
        return np.float32(fallback(float(x)))
    return np.float32(function(float(x)))  # a float32 widened to a C float is exact


def cosf(x) -> np.float32:
    """C ``cosf`` of ``float32(x)``."""
    return _call("cosf", math.cos, x)


def sinf(x) -> np.float32:
    """C ``sinf`` of ``float32(x)``."""
    return _call("sinf", math.sin, x)


def tanf(x) -> np.float32:
    """C ``tanf`` of ``float32(x)``."""
    return _call("tanf", math.tan, x)


def sqrtf(x) -> np.float32:
    """``sqrtf``: IEEE 754 rounds the square root correctly, so numpy's float32 one is it."""
    return np.sqrt(np.float32(x))
