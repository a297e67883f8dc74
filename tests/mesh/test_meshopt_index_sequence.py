"""meshoptimizer's index-sequence codec as bumpkit decodes it, by known answers that need
no almeshopt: the specification's varint examples, the 5-byte limit, two baselines with
wrapping deltas in 2- and 4-byte views. (Against meshoptimizer's own decoder:
tests/mesh/test_gltf_meshopt_indices.py.)"""

from __future__ import annotations

import numpy as np

from bumpkit.mesh.meshopt_index_sequence import decode_index_sequence, varints


# The specification's varint examples. Its third says 0x1fd005, which reads the groups most
# significant first, against LEB128 and its own second example; meshoptimizer reads 0x1507f
# (tests/mesh/test_gltf_meshopt_indices.py, where meshoptimizer's decoder is exported).
VARINT_EXAMPLES = {b"\x7f": 0x7f, b"\x81\x04": 0x201, b"\xff\xa0\x05": 0x1507f}


def test_the_specifications_varint_examples_decode_to_their_values():
    for stream, value in VARINT_EXAMPLES.items():
        assert varints(np.frombuffer(stream, np.uint8)).tolist() == [value]
    # a 5th byte ends a varint whatever its top bit; its bits above 32 are dropped
    assert varints(np.frombuffer(b"\xff" * 5 + b"\x01", np.uint8)).tolist() == [0xFFFFFFFF, 1]


def test_two_baselines_each_sum_their_own_deltas():
    """Values ``(zigzag(delta) << 1) | baseline``: 5 on baseline 0, then 100 on baseline 1,
    then +1 on 0, -3 on 1, -7 on 0 (below 0: wraps to 2^32 - 1; a 2-byte view keeps 16 bits)."""
    def value(delta, baseline):
        zigzag = delta << 1 if delta >= 0 else (-delta << 1) - 1
        return zigzag << 1 | baseline

    deltas = [(5, 0), (100, 1), (1, 0), (-3, 1), (-7, 0)]
    body = b"".join(_leb128(value(d, b)) for d, b in deltas)
    stream = b"\xd1" + body + bytes(4)
    assert np.frombuffer(decode_index_sequence(stream, 5, 4), "<u4").tolist() == [5, 100, 6, 97, 2**32 - 1]
    assert np.frombuffer(decode_index_sequence(stream, 5, 2), "<u2").tolist() == [5, 100, 6, 97, 65535]


def _leb128(value: int) -> bytes:
    out = bytearray()
    while True:
        out.append(value & 0x7F | (0x80 if value > 0x7F else 0))
        value >>= 7
        if not value:
            return bytes(out)


def test_no_indices_is_a_header_and_a_tail():
    assert decode_index_sequence(b"\xd1" + bytes(4), 0, 2) == b""
