"""meshoptimizer's index-sequence codec (``EXT_meshopt_compression`` mode ``INDICES``),
decoded in numpy, so that it works wherever numpy does.

Why not meshoptimizer's own ``meshopt_decodeIndexSequence``: almeshopt (the ``meshopt``
extra) wraps the vertex and triangle decoders in Python but not this one, and its compiled
module exports the C function only on Linux. Read from almeshopt 0.1.12's wheels (the
newest, 25 Dec 2026):

* Linux (``cp311-manylinux_2_17_x86_64``, ``almeshopt_avx2.so``): ``nm -D --defined-only``
  lists 76 symbols, every ``meshopt_*`` function among them, ``meshopt_decodeIndexSequence``
  and ``meshopt_encodeIndexSequence`` included (a shared object exports every non-static
  symbol by default).
* Windows (``cp311``, ``cp312`` and ``cp313-win_amd64``, ``almeshopt_avx2.pyd``): the PE
  export table (read with ``pefile``) holds one name, ``PyInit_almeshopt_avx2``; a DLL
  exports only what is marked for export, so ``ctypes`` finds no
  ``meshopt_decodeIndexSequence`` there.

The stream (the extension's specification, Appendix A, mode 2; what meshoptimizer's
decoder accepts): a header byte ``0xd0 | version`` (version 1, ``0xd1``, is what the
specification names; meshoptimizer also reads version 0, which is the same format), then
one varint per index, then a 4-byte tail. A varint is unsigned LEB128 of at most 5 bytes:
the low 7 bits of each byte, least significant first; a byte below ``0x80`` ends it, and
so does its 5th byte whatever its top bit (the value is 32-bit, wrapping). (The
specification's third example, ``0xff 0xa0 0x05 => 0x1fd005``, takes the groups most
significant first; LEB128, its second example and meshoptimizer give ``0x1507f``.)
Of a value ``v``, the low bit picks one of two baselines, both starting at 0, and the
rest is a zig-zag delta from it:

.. math::

    b = v \\bmod 2,\\quad w = \\lfloor v / 2 \\rfloor,\\quad
    \\delta = \\begin{cases} \\lfloor w / 2 \\rfloor & w \\text{ even} \\\\
                             \\lnot \\lfloor w / 2 \\rfloor & w \\text{ odd} \\end{cases},\\quad
    i_k = \\mathit{last}_b \\mathrel{+}= \\delta \\pmod{2^{32}}

so each index is the running sum, modulo 2^32, of the deltas that share its baseline: a
cumulative sum per baseline, vectorised. A 2-byte view keeps each index's low 16 bits, as
meshoptimizer writes them. The varints must fill the bytes between header and tail
exactly: fewer or more indices than ``count``, or a last varint that runs into the tail,
is a malformed stream (meshoptimizer's statuses -2 and -3). Tested byte for byte, and
refusal for refusal, against meshoptimizer's decoder where it is exported
(tests/mesh/test_gltf_meshopt_indices.py). About 0.25 µs an index (3 million in 0.7 s on
this project's machine; meshoptimizer's C: 0.02 s), a cost only point and line files pay.
"""

from __future__ import annotations

import numpy as np

HEADER = 0xD0
"""The header byte's high nibble; its low nibble is the version."""
VERSIONS = (0, 1)
TAIL_SIZE = 4
VARINT_MAX_BYTES = 5
_WORD = np.uint64(0xFFFFFFFF)


def decode_index_sequence(source: bytes, count: int, stride: int) -> bytes:
    """``count`` indices of ``stride`` bytes (2 or 4, little-endian) from an INDICES
    stream (module docstring); a malformed stream is a :class:`ValueError` saying how."""
    data = np.frombuffer(source, np.uint8)
    if len(data) < 1 + count + TAIL_SIZE:
        raise ValueError(f"{len(data)} bytes cannot hold {count} indices (a header byte, at least one byte each, "
                         f"a {TAIL_SIZE}-byte tail)")
    if data[0] & 0xF0 != HEADER or data[0] & 0x0F not in VERSIONS:
        raise ValueError(f"header byte 0x{data[0]:02x} is not an index sequence's (0xd0 or 0xd1)")
    values = varints(data[1:len(data) - TAIL_SIZE])
    if len(values) != count:
        raise ValueError(f"the stream holds {len(values)} indices, not {count}")
    step = values >> np.uint64(1)
    half = step >> np.uint64(1)
    delta = np.where(step & np.uint64(1), ~half, half) & _WORD
    indices = np.empty(count, np.uint64)
    for baseline in (0, 1):
        chosen = (values & np.uint64(1)) == baseline
        indices[chosen] = np.cumsum(delta[chosen])  # wraps modulo 2^64, a multiple of 2^32
    indices &= _WORD
    return indices.astype("<u2" if stride == 2 else "<u4").tobytes()  # astype keeps the low bits


def varints(body: np.ndarray) -> np.ndarray:
    """The unsigned LEB128 values (at most 5 bytes each, 32-bit) that exactly fill
    ``body``, as uint64; a :class:`ValueError` where the last one is cut off.

    A byte below 0x80 always ends a value, so a run of high bytes after one is split
    into values of 5 bytes from its start, and the rest of the run ends with the low byte
    that follows it."""
    if not len(body):
        return np.zeros(0, np.uint64)
    position = np.arange(len(body))
    high = body >= 0x80
    starts_run = high & ~np.concatenate([[False], high[:-1]])
    run_start = np.maximum.accumulate(np.where(starts_run, position, 0))
    last = ~high | ((position - run_start) % VARINT_MAX_BYTES == VARINT_MAX_BYTES - 1)
    if not last[-1]:
        raise ValueError("the last index runs into the stream's 4-byte tail")
    first = np.flatnonzero(np.concatenate([[True], last[:-1]]))
    shift = 7 * (position - np.repeat(first, np.diff(np.append(first, len(body)))))
    groups = (body & 0x7F).astype(np.uint64) << shift.astype(np.uint64)
    return np.bitwise_or.reduceat(groups, first) & _WORD
