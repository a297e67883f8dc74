"""Tangent generation benchmark: MikkTSpace tangents plus vertex splitting, per mesh size.

The meshes are tori (:func:`bumpkit.mesh.primitives.torus`) with ``2 · segments ·
tube_segments`` triangles, so every size has the same shape: a closed surface of valence-6
vertices with one UV seam in each direction. The issue's target is a million triangles in
under 2 s on two cores.
"""

from __future__ import annotations

import math
import time
from typing import Callable

from bumpkit.bench.stats import summarise

TANGENT_SIZES = (10_000, 100_000, 1_000_000)
TARGET_MS = {1_000_000: 2000.0}


def torus_for(triangles: int):
    """A torus with about ``triangles`` triangles (segments : tube segments = 2 : 1)."""
    from bumpkit.mesh.primitives import torus

    tube = max(3, round(math.sqrt(triangles / 4)))
    segments = max(3, round(triangles / (2 * tube)))
    return torus(segments=segments, tube_segments=tube)


def time_tangents(sizes: tuple[int, ...] = TANGENT_SIZES, *, runs: int = 3, warmup: int = 1,
                  progress: Callable[[str], None] | None = None) -> list[dict]:
    """Wall-clock time of :func:`bumpkit.mesh.tangents.generate_tangents` per mesh size.

    Returns one JSON-ready dict per size: ``triangles``, ``vertices`` (in and out),
    ``timing`` (median/min/max ms over ``runs``), ``mtriangles_per_s`` (from the median)
    and, where the issue sets one, ``target_ms`` and ``meets_target``.
    """
    from bumpkit.mesh.tangents import generate_tangents

    note = progress or (lambda _msg: None)
    rows = []
    for size in sizes:
        mesh = torus_for(size)
        note(f"tangents {mesh.triangle_count} triangles")
        result = None
        for _ in range(warmup):
            result = generate_tangents(mesh)
        samples = []
        for _ in range(runs):
            start = time.perf_counter()
            result = generate_tangents(mesh)
            samples.append(time.perf_counter() - start)
        timing = summarise(samples, "wall, generate_tangents")
        row = {
            "triangles": mesh.triangle_count,
            "vertices_in": mesh.vertex_count,
            "vertices_out": result.vertex_count,
            "timing": timing.as_dict(),
            "mtriangles_per_s": mesh.triangle_count / 1e6 / (timing.median_ms / 1000.0),
        }
        target = TARGET_MS.get(size)
        if target is not None:
            row["target_ms"] = target
            row["meets_target"] = timing.median_ms < target
        rows.append(row)
    return rows
