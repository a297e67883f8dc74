"""pytest-benchmark entry points over the same code as ``bumpkit bench``.

Run with ``.venv/bin/python -m pytest benchmarks`` (not part of the test suite: timings
are reported, never asserted).
"""

import numpy as np
import pytest

from bumpkit.maps import height_to_normal, height_to_normal_reference, warm_up


@pytest.fixture(scope="module")
def renderer_and_scene():
    from bumpkit.render import Renderer, ggsample09_scene

    renderer = Renderer(size=(640, 480))
    yield renderer, ggsample09_scene()
    renderer.release()


@pytest.mark.parametrize("size", [(640, 480), (1280, 720)], ids=["640x480", "1280x720"])
@pytest.mark.parametrize("technique", ["ggsample09", "ggsample09-bump"])
def test_frame_wall(benchmark, renderer_and_scene, size, technique):
    renderer, scene = renderer_and_scene
    renderer.resize(size)
    renderer.render(scene, technique)  # compile and upload outside the timing

    def frame():
        renderer.render(scene, technique, 0.125)

    benchmark(frame)


@pytest.mark.parametrize("size", [(1024, 512), (4096, 4096)], ids=["1024x512", "4096x4096"])
@pytest.mark.parametrize("path", ["fast", "reference"])
def test_height_to_normal(benchmark, size, path):
    height = np.random.default_rng(0).integers(0, 256, size[::-1], dtype=np.uint8)
    warm_up()
    fn = height_to_normal if path == "fast" else height_to_normal_reference
    benchmark.pedantic(fn, args=(height,), rounds=3 if size[0] > 2000 else 10, iterations=1)
