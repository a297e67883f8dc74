"""meshoptimizer's own C functions, the reference the meshopt tests compare bumpkit with:
called through ctypes in almeshopt's compiled module, which exports them on Linux only
(its Windows wheels export ``PyInit_almeshopt_avx2`` alone; bumpkit.mesh.meshopt_index_sequence),
so a test that needs them is skipped elsewhere. :class:`WindowsExports` makes a Linux
machine load the module as Windows does."""

from __future__ import annotations

import ctypes
import functools

import numpy as np
import pytest

REAL_CDLL = ctypes.CDLL


def meshoptimizer():
    """almeshopt's compiled module as a C library, with the signatures of the functions
    the tests call; the test is skipped where they are not exported."""
    import almeshopt.almeshopt_avx2 as native

    if not hasattr(ctypes.CDLL(native.__file__), "meshopt_decodeIndexSequence"):
        pytest.skip("almeshopt's compiled module exports no meshopt_* C function here (as on Windows)")
    return _typed(native.__file__)


@functools.cache
def _typed(path: str):
    library = ctypes.CDLL(path)
    size, pointer, status = ctypes.c_size_t, ctypes.c_void_p, ctypes.c_int
    signatures = {  # name: (argument types, result type)
        "meshopt_encodeFilterOct": ([pointer, size, size, ctypes.c_int, pointer], None),
        "meshopt_encodeFilterQuat": ([pointer, size, size, ctypes.c_int, pointer], None),
        "meshopt_encodeFilterExp": ([pointer, size, size, ctypes.c_int, pointer, ctypes.c_int], None),
        "meshopt_decodeFilterOct": ([pointer, size, size], None),
        "meshopt_decodeFilterQuat": ([pointer, size, size], None),
        "meshopt_decodeFilterExp": ([pointer, size, size], None),
        "meshopt_decodeIndexBuffer": ([pointer, size, size, ctypes.c_char_p, size], status),
        "meshopt_encodeIndexSequenceBound": ([size, size], size),
        "meshopt_encodeIndexSequence": ([pointer, size, pointer, size], size),
        "meshopt_decodeIndexSequence": ([pointer, size, size, ctypes.c_char_p, size], status),
    }
    for name, (arguments, result) in signatures.items():
        function = getattr(library, name)
        function.argtypes, function.restype = arguments, result
    return library


def encode_sequence(indices: np.ndarray) -> bytes:
    """``indices`` (any order, repeats, jumps) by meshoptimizer's encoder,
    ``meshopt_encodeIndexSequence``."""
    c = meshoptimizer()
    indices = np.ascontiguousarray(indices, np.uint32)
    buffer = np.zeros(c.meshopt_encodeIndexSequenceBound(len(indices), int(indices.max(initial=0)) + 1), np.uint8)
    size = c.meshopt_encodeIndexSequence(buffer.ctypes.data, len(buffer), indices.ctypes.data, len(indices))
    assert 0 < size <= len(buffer)
    return buffer[:size].tobytes()


def native_decode(source: bytes, count: int, stride: int) -> bytes | int:
    """meshoptimizer's ``meshopt_decodeIndexSequence``: the bytes, or its status where it
    refuses the stream."""
    out = np.zeros(count * stride, np.uint8)
    status = meshoptimizer().meshopt_decodeIndexSequence(out.ctypes.data, count, stride, source, len(source))
    return out.tobytes() if status == 0 else status


class WindowsExports:
    """A ``ctypes.CDLL`` that loads a library as almeshopt's Windows module is: with
    ``PyInit_almeshopt_avx2`` as its one export (the PE export table of the cp311, cp312
    and cp313 win_amd64 wheels of almeshopt 0.1.12)."""

    EXPORTS = ("PyInit_almeshopt_avx2",)

    def __init__(self, name, *args, **kwargs):
        self._library = REAL_CDLL(name, *args, **kwargs)

    def __getattr__(self, symbol):
        if symbol not in self.EXPORTS:
            raise AttributeError(f"function '{symbol}' not found")
        return getattr(self._library, symbol)

    __getitem__ = __getattr__
