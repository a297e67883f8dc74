"""Mesh connectivity in vectorised numpy: welding, edge neighbours, connected components.

These are the building blocks of the tangent generator (:mod:`bumpkit.mesh.tangents`),
each written without a Python loop over triangles.
"""

from __future__ import annotations

import numpy as np

_HASH_MULTIPLIERS = (0x9E3779B97F4A7C15, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9, 0xD6E8FEB86659FD93)


def weld(*attributes: np.ndarray) -> tuple[np.ndarray, int]:
    """Give vertices whose attributes are all exactly equal the same id.

    Parameters
    ----------
    attributes
        Arrays with one row per vertex, e.g. positions (N, 3), normals (N, 3), uvs (N, 2).
        Compared as float32 values: ``-0.0`` equals ``0.0`` (as ``==`` has it).

    Returns
    -------
    ids, count
        ``ids`` (N,) int64 in ``0..count-1``; rows get equal ids exactly when they are equal.
    """
    rows = np.concatenate([np.asarray(a, dtype=np.float32).reshape(len(a), -1) for a in attributes], axis=1)
    n = len(rows)
    if n == 0:
        return np.zeros(0, dtype=np.int64), 0
    if rows.shape[1] % 2:
        rows = np.concatenate([rows, np.zeros((n, 1), dtype=np.float32)], axis=1)
    rows += np.float32(0.0)  # -0.0 + 0.0 == +0.0, so both zeros get one bit pattern
    words = np.ascontiguousarray(rows).view(np.uint64)  # two floats per word
    with np.errstate(over="ignore"):
        digest = np.zeros(n, dtype=np.uint64)
        for k in range(words.shape[1]):
            mixed = words[:, k] * np.uint64(_HASH_MULTIPLIERS[k % len(_HASH_MULTIPLIERS)])
            digest ^= mixed ^ (mixed >> np.uint64(31))
            digest *= np.uint64(0xBF58476D1CE4E5B9)
    order = np.argsort(digest)
    ordered = digest[order]
    starts = np.r_[True, ordered[1:] != ordered[:-1]]
    ids = np.empty(n, dtype=np.int64)
    ids[order] = np.cumsum(starts) - 1
    representative = order[starts]
    if not np.array_equal(words, words[representative[ids]]):
        # a 64-bit hash collision between different rows: sort the rows themselves
        _, inverse = np.unique(words, axis=0, return_inverse=True)
        ids = inverse.reshape(-1).astype(np.int64)
        return ids, int(ids.max()) + 1
    return ids, len(representative)


def sort_with_order(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(sorted keys, order)`` with ties kept in input order, for non-negative int64 keys.

    When the keys leave room for the position in their low bits, one ``np.sort`` of the
    packed values does it (several times faster than a stable argsort); otherwise a
    stable argsort.
    """
    n = len(keys)
    if n == 0:
        return keys.copy(), np.zeros(0, dtype=np.int64)
    shift = max(int(n - 1).bit_length(), 1)
    if int(keys.max()) < (1 << (62 - shift)):
        packed = np.sort((keys << shift) | np.arange(n, dtype=np.int64))
        return packed >> shift, packed & ((1 << shift) - 1)
    order = np.argsort(keys, kind="stable")
    return keys[order], order


def _run_starts(sorted_values: np.ndarray) -> np.ndarray:
    """Positions where a run of equal values begins in a sorted array."""
    starts = np.empty(len(sorted_values), dtype=bool)
    starts[:1] = True
    np.not_equal(sorted_values[1:], sorted_values[:-1], out=starts[1:])
    return np.flatnonzero(starts)


def pair_edges(triangles: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
    """The neighbour across each edge, as a corner id.

    Edge ``e`` of triangle ``f`` (corner id ``3 f + e``) runs from ``triangles[f, e]`` to
    ``triangles[f, (e+1) % 3]``. Its partner is the edge of another triangle that runs the
    other way between the same two vertices (consistent winding). Where more than two
    triangles share an edge, the k-th triangle (in index order) using it in one direction
    pairs with the k-th using it in the other, as MikkTSpace's ``BuildNeighborsFast``
    does. Only ``active`` triangles (all by default) take part.

    Returns
    -------
    np.ndarray
        (M, 3) int64: the partner edge's corner id ``3 g + e'``, or -1 where there is none.
        The relation is symmetric.
    """
    tri = np.asarray(triangles, dtype=np.int64)
    m = len(tri)
    partner = np.full(3 * m, -1, dtype=np.int64)
    if m == 0:
        return partner.reshape(m, 3)
    corner = np.arange(3 * m, dtype=np.int64)
    start = tri.reshape(-1)
    end = tri[:, [1, 2, 0]].reshape(-1)
    if active is not None and not np.all(active):
        keep = np.repeat(np.asarray(active, dtype=bool), 3)
        corner, start, end = corner[keep], start[keep], end[keep]
        if len(corner) == 0:
            return partner.reshape(m, 3)
    span = np.int64(int(tri.max()) + 1)
    # an undirected edge's key, doubled, plus 1 when it is walked from high to low
    low = np.minimum(start, end)
    key = (low * span + (start + end - low)) * 2 + (start > end)
    sorted_key, order = sort_with_order(key)
    run_start = _run_starts(sorted_key)
    run_length = np.diff(run_start, append=len(sorted_key))
    run_key = sorted_key[run_start]
    # a forward run (even key) is followed directly by its backward run (key + 1), if any
    forward = np.flatnonzero(((run_key[:-1] & 1) == 0) & (run_key[1:] == run_key[:-1] + 1))
    pairs = np.minimum(run_length[forward], run_length[forward + 1])
    if np.all(pairs == 1):
        a = corner[order[run_start[forward]]]
        b = corner[order[run_start[forward + 1]]]
    else:
        run_of_pair = np.repeat(forward, pairs)
        rank = np.arange(len(run_of_pair)) - np.repeat(np.cumsum(pairs) - pairs, pairs)
        a = corner[order[run_start[run_of_pair] + rank]]
        b = corner[order[run_start[run_of_pair + 1] + rank]]
    partner[a] = b
    partner[b] = a
    return partner.reshape(m, 3)


def connected_components(count: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Label nodes ``0..count-1`` joined by the links ``a[k] - b[k]``.

    Returns (count,) int64: each node's label is the smallest node id of its component.
    Hook-and-compress: each round points every root at the smallest root it is linked to,
    then jumps pointers until each node points at its root; mesh-like graphs take a few
    rounds.
    """
    label = np.arange(count, dtype=np.int64)
    la = np.asarray(a, dtype=np.int64)
    lb = np.asarray(b, dtype=np.int64)
    a, b = la, lb
    while len(a):
        np.minimum.at(label, np.maximum(la, lb), np.minimum(la, lb))
        while True:
            jumped = np.take(label, label)
            if np.array_equal(jumped, label):
                break
            label = jumped
        la, lb = np.take(label, a), np.take(label, b)
        differ = la != lb
        a, b, la, lb = a[differ], b[differ], la[differ], lb[differ]
    return label
