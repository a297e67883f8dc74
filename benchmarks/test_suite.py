"""pytest-benchmark entry points over the suite's own scenes and functions: every
catalogue technique on the benchmark frame, each bake method, tangent generation.

Run with ``.venv/bin/python -m pytest benchmarks`` (timings are reported, never
asserted); ``bumpkit bench`` measures the same things with baselines and ratios.
"""

import numpy as np
import pytest

from bumpkit.techniques import CATALOGUE


@pytest.fixture(scope="module")
def renderer_and_scenes():
    from bumpkit.bench.render_suite import bench_scenes
    from bumpkit.render import Renderer

    renderer = Renderer(size=(640, 480))
    yield renderer, bench_scenes()
    renderer.release()


@pytest.mark.parametrize("size", [(640, 480), (1280, 720)], ids=["640x480", "1280x720"])
@pytest.mark.parametrize("technique", list(CATALOGUE))
def test_technique_frame(benchmark, renderer_and_scenes, size, technique):
    from bumpkit.bench.render_suite import mesh_for

    renderer, scenes = renderer_and_scenes
    renderer.resize(size)
    scene = scenes[mesh_for(technique)]
    renderer.render(scene, technique)  # compile and upload outside the timing

    def frame():
        renderer.draw_technique(scene, technique, 0.125)
        renderer.ctx.finish()

    benchmark(frame)


@pytest.mark.parametrize("method", ["central", "sobel", "scharr", "sobel5"])
def test_bake_method(benchmark, method):
    from bumpkit.maps import normal_from_height
    from bumpkit.maps.gradients import warm_up

    height = np.random.default_rng(0).integers(0, 256, (512, 1024), dtype=np.uint8)
    warm_up()
    benchmark(normal_from_height, height, method=method)


@pytest.mark.parametrize("triangles", [10_000, 100_000])
def test_tangents(benchmark, triangles):
    from bumpkit.bench.tangents import torus_for
    from bumpkit.mesh.tangents import generate_tangents

    mesh = torus_for(triangles)
    benchmark.pedantic(generate_tangents, args=(mesh,), rounds=3, iterations=1, warmup_rounds=1)
