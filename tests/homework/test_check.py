"""``homework check``: the numbers, the thresholds, and the hints for the usual mistakes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bumpkit.homework import Thresholds, build_student_program, check_program, compare_frames, homework_scene
from bumpkit.homework.compare import heat_map, montage
from bumpkit.homework.hints import NOTHING_DRAWN
from bumpkit.render import builtin_maps

from .conftest import with_normal

ANSWER_LINE = "vec3 nn = normalize(texture(normal, tc).xyz * 2.0 - 1.0);"


def test_compare_frames_by_hand():
    a = np.zeros((10, 20, 4), np.uint8)
    b = a.copy()
    b[3, 4, 1] = 10   # one channel of one pixel off by 10
    b[5, 6, 3] = 200  # alpha is not compared
    c = compare_frames(b, a, phase=0.25, tolerance=2)
    # MSE = 10^2 / (200 pixels * 3 channels)
    assert c.psnr == pytest.approx(10 * math.log10(255 ** 2 * 600 / 100))
    assert (c.max_error, c.differing_share, c.phase) == (10, 1 / 200, 0.25)
    assert compare_frames(a, a).psnr == math.inf
    within = a.copy()
    within[0, 0, 0] = 2
    assert compare_frames(within, a, tolerance=2).differing_share == 0.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compare_frames_is_the_rgb_formula_on_random_frames(seed):
    """PSNR, largest error and differing share against float64 numpy on RGB only (alpha
    random too, never compared), for frames near each other and far apart."""
    from bumpkit.homework.compare import max_channel_error

    rng = np.random.default_rng(seed)
    a = rng.integers(0, 256, (37, 53, 4), dtype=np.uint8)
    near = np.clip(a.astype(int) + rng.integers(-4, 5, a.shape), 0, 255).astype(np.uint8)
    for b in (near, rng.integers(0, 256, a.shape, dtype=np.uint8)):
        a0, b0 = a.copy(), b.copy()
        d = np.abs(b[..., :3].astype(np.float64) - a[..., :3])
        largest = d.max(axis=2)
        c = compare_frames(b, a, tolerance=2)
        assert c.psnr == pytest.approx(10 * math.log10(255 ** 2 / np.mean(d ** 2)), rel=1e-12)
        assert c.max_error == largest.max() and c.differing_share == np.mean(largest > 2)
        assert np.array_equal(max_channel_error(b, a), largest)
        assert np.array_equal(a, a0) and np.array_equal(b, b0)  # the inputs are left as they were


def test_thresholds_decide():
    t = Thresholds()
    ok = compare_frames(np.zeros((4, 4, 4), np.uint8), np.zeros((4, 4, 4), np.uint8))
    assert ok.passes(t)
    from bumpkit.homework.compare import FrameComparison

    assert not FrameComparison(0.0, psnr=39.9, max_error=1, differing_share=0.0).passes(t)
    assert not FrameComparison(0.0, psnr=60.0, max_error=9, differing_share=0.0011).passes(t)
    assert FrameComparison(0.0, psnr=40.0, max_error=9, differing_share=0.001).passes(t)


def test_heat_map_ramp():
    ref = np.zeros((1, 4, 4), np.uint8)
    frame = ref.copy()
    frame[0, :, 2] = [0, 32, 64, 255]
    assert heat_map(frame, ref)[0].tolist() == [[0, 0, 0, 255], [255, 128, 0, 255], [255, 255, 255, 255], [255, 255, 255, 255]]
    tiles = montage([(frame, ref), (ref, ref)], gap=1)
    assert tiles.shape == (3, 14, 4)
    assert tiles[0, 5:9, :3].tolist() == ref[0, :, :3].tolist()  # the reference tile
    assert tiles[1, 0, :3].tolist() == [128, 128, 128]  # the gap


@pytest.fixture
def check(renderer, tmp_path, vert_file):
    scene = homework_scene(builtin_maps("planet"))
    built = []

    def run(frag_text: str, vert=None):
        frag = tmp_path / "ggsample09.frag"
        frag.write_text(frag_text)
        program = build_student_program(renderer.ctx, vert or vert_file, frag)
        built.append(program)
        return check_program(renderer, program, scene, heat_map_name="diff.png")

    yield run
    for program in built:
        program.release()


def test_answer_passes_with_identical_frames(check, answer_frag):
    result = check(answer_frag)
    assert result.passed and result.hint is None
    assert [c.psnr for c in result.comparisons] == [math.inf] * 4
    assert [c.phase for c in result.comparisons] == [0.0, 0.0625, 0.125, 0.1875]
    assert result.montage.shape == (4 * 120 + 3 * 4, 3 * 160 + 2 * 4, 4)


@pytest.mark.parametrize("line", [
    "vec3 nn = normalize(2.0 * texture(normal, tc).rgb - vec3(1.0));",
    "vec3 nn = normalize(texture(normal, tc).xyz - 0.5);",
])
def test_equivalent_answers_pass(check, shipped_frag, line):
    assert check(with_normal(shipped_frag, line)).passed


def test_shipped_shader_fails_with_normal_map_not_used(check, shipped_frag):
    result = check(shipped_frag)
    assert not result.passed
    assert result.hint.mistake == "flat"
    assert result.hint.text(1).startswith("the planet looks smooth")
    # the flat normal changes a clear share of the sphere at every phase
    assert all(c.differing_share > 0.05 and c.psnr < 40 for c in result.comparisons)


@pytest.mark.parametrize("line, mistake", [
    (ANSWER_LINE + " nn.y = -nn.y;", "green-inverted"),
    ("vec4 q = texture(normal, tc); q.g = 1.0 - q.g; vec3 nn = normalize(q.xyz * 2.0 - 1.0);", "green-inverted"),
    (ANSWER_LINE + " nn.x = -nn.x;", "red-inverted"),
    (ANSWER_LINE + " nn.xy = -nn.xy;", "red-green-inverted"),
    ("vec3 nn = normalize(texture(normal, tc).xyz);", "not-decoded"),
    ("vec3 nn = texture(normal, tc).xyz * 2.0 - 1.0;", "not-normalized"),
])
def test_usual_mistakes_get_their_hint(check, shipped_frag, line, mistake):
    result = check(with_normal(shipped_frag, line))
    assert not result.passed
    assert result.hint.mistake == mistake


def test_highlight_everywhere_gets_its_hint(check, shipped_frag):
    text = with_normal(shipped_frag, ANSWER_LINE).replace("step(texture(normal, tc).w, 0.0) * ispec", "ispec")
    hint = check(text).hint
    assert hint.mistake == "highlight-everywhere" and "highlights shine on the land too" in hint.text(1)


def test_unrecognised_result_points_at_the_heat_map(check, shipped_frag):
    result = check(with_normal(shipped_frag, "vec3 nn = normalize(texture(normal, tc).zyx * 2.0 - 1.0);"))
    assert not result.passed and result.hint.mistake is None
    assert "the heat map diff.png shows where" in result.hint.text(1)


def test_nothing_drawn(check, shipped_frag, tmp_path):
    from bumpkit.homework.starter import template_text

    vert = tmp_path / "v.vert"
    vert.write_text(template_text("ggsample09.vert").replace("gl_Position = mc * pv;", "gl_Position = vec4(0.0, 0.0, 2.0, 1.0);"))
    assert check(shipped_frag, vert).hint == NOTHING_DRAWN
