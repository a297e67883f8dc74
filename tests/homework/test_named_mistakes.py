"""Every mistake ``homework check`` can name, each made as a student makes it (a small edit
of the answer), is recognised by its own name with a hint at every level; a frame far
slower than the answer's is a failure of its own."""

from __future__ import annotations

import re
from dataclasses import dataclass

import pytest

from bumpkit.homework import Thresholds, build_student_program
from bumpkit.homework.check import CHECK_PHASES, NAMED_MISTAKES, judge_frames, reference_frames
from bumpkit.homework.starter import template_text

from .conftest import ANSWER

ANSWER_NN = "vec3 nn = normalize(texture(normal, tc).xyz * 2.0 - 1.0);"
FC_LINE = "  fc = texture(color, tc) * (iamb + idiff) + step(texture(normal, tc).w, 0.0) * ispec;"
CODE_WORDS = re.compile(r"\b(nn|nl|nh|ispec|idiff|iamb|fc|tc|texel|vec[234]|texture|step|normalize|gl_Position)\b|\w\(|;")


@dataclass(frozen=True)
class Mistaken:
    """A student's mistake: edits (old, new) of the answer's fragment shader and of the
    shipped vertex shader, and the normal map format it is checked with."""

    name: str
    frag: tuple[tuple[str, str], ...] = ()
    vert: tuple[tuple[str, str], ...] = ()
    normal_format: str = "rgba8"

    def texts(self) -> tuple[str, str]:
        frag, vert = ANSWER.read_text(encoding="utf-8"), template_text("ggsample09.vert")
        for old, new in self.frag:
            assert old in frag, old
            frag = frag.replace(old, new)
        for old, new in self.vert:
            assert old in vert, old
            vert = vert.replace(old, new)
        return frag, vert


def nn(line: str) -> tuple[tuple[str, str], ...]:
    return ((ANSWER_NN, line),)


CASES = [
    Mistaken("flat", nn("vec3 nn = vec3(0.0, 0.0, 1.0);")),
    Mistaken("green-inverted", nn(ANSWER_NN + " nn.y = -nn.y;")),
    Mistaken("red-inverted", nn(ANSWER_NN + " nn.x = -nn.x;")),
    Mistaken("red-green-inverted", nn(ANSWER_NN + " nn.xy = -nn.xy;")),
    Mistaken("not-decoded", nn("vec3 nn = normalize(texture(normal, tc).xyz);")),
    Mistaken("decoded-signed", normal_format="rgba16f"),
    Mistaken("not-normalized", nn("vec3 nn = texture(normal, tc).xyz * 2.0 - 1.0;")),
    Mistaken("highlight-everywhere", (("step(texture(normal, tc).w, 0.0) * ispec", "ispec"),)),
    Mistaken("color-as-normal", nn("vec3 nn = normalize(texture(color, tc).xyz * 2.0 - 1.0);")),
    Mistaken("normalized-before-decode", nn("vec3 nn = normalize(texture(normal, tc).xyz) * 2.0 - 1.0;")),
    Mistaken("fc-not-written", ((FC_LINE, FC_LINE.replace("fc =", "vec4 colour ="),),)),
    # the fragment shader reads an `in` the vertex shader does not declare (Mesa links it)
    Mistaken("input-not-written", (("in vec2 tc;", "in vec2 tc;\nin vec3 n;"),
                                   ("vec3 nl = normalize(l);", "vec3 nl = normalize(l + n);"))),
    # the vertex shader declares the `out` and never sets it
    Mistaken("input-not-written", vert=(("  h = normalize(l + v);\n", ""),)),
    Mistaken("nothing-drawn", vert=(("gl_Position = mc * pv;", "gl_Position = vec4(0.0, 0.0, 2.0, 1.0);"),)),
]
SLOW = "too-slow"
"""Named from the frames' time (test_a_frame_far_slower_than_the_answers_fails), not a picture."""


def test_every_named_mistake_has_a_case():
    assert {case.name for case in CASES} | {SLOW} == set(NAMED_MISTAKES)
    assert len(NAMED_MISTAKES) == len(set(NAMED_MISTAKES))


@pytest.fixture
def check(student_check):
    return lambda frag_text, vert_text, normal_format="rgba8": student_check(frag_text, normal_format,
                                                                              vert_text=vert_text)


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c.name}-{len(c.frag)}{len(c.vert)}")
def test_each_mistake_is_named_at_every_level(check, case):
    """Failed, named, and three hints that differ: level 1 without code, levels 2 and 3
    with it (the variable, then the fix as GLSL)."""
    frag, vert = case.texts()
    result = check(frag, vert, case.normal_format)
    assert not result.passed
    assert result.hint.mistake == case.name
    levels = [result.hint.text(level) for level in (1, 2, 3)]
    assert len(set(levels)) == 3 and all(len(text) > 40 for text in levels)
    assert not CODE_WORDS.search(levels[0]), levels[0]
    assert CODE_WORDS.search(levels[1]) and CODE_WORDS.search(levels[2])
    assert "does not recognise" not in " ".join(levels)


def test_an_unwritten_input_is_named_with_its_file_and_the_fix(check):
    declared, unset = [case for case in CASES if case.name == "input-not-written"]
    hint = check(*declared.texts()).hint
    assert "`in vec3 n`" in hint.text(2) and "ggsample09.vert declares no `out vec3 n`" in hint.text(2)
    assert "out vec3 n;" in hint.text(3)
    hint = check(*unset.texts()).hint
    assert "ggsample09.vert declares `out vec3 h` but never sets it" in hint.text(2)
    assert hint.text(3).endswith("h = normalize(l + v);")  # the shipped vertex shader's line


def test_the_fixes_of_the_unwritten_values_pass(check):
    """Level 3's statement put back where the student left it out passes the check."""
    frag, vert = next(c for c in CASES if c.name == "fc-not-written").texts()
    fix = check(frag, vert).hint.text(3)
    statement = fix[fix.rindex("fc = "):]
    assert check(frag.replace("  vec4 colour =", "  " + statement + "\n  vec4 colour ="), vert).passed
    unset = [c for c in CASES if c.name == "input-not-written"][1]
    frag, vert = unset.texts()
    fix = check(frag, vert).hint.text(3)
    statement = fix[fix.rindex("h = "):]
    assert check(frag, vert.replace("  tc = tv;", f"  {statement}\n  tc = tv;")).passed


def test_values_written_in_other_ways_are_not_called_unwritten(check):
    """A swizzle, a compound assignment, an out parameter and a macro all write; a comment
    does not read."""
    frag, vert = ANSWER.read_text(encoding="utf-8"), template_text("ggsample09.vert")
    frag = frag.replace(FC_LINE, "  fc = vec4(0.0);\n  fc.rgb = (texture(color, tc) * (iamb + idiff)).rgb;\n"
                                 "  fc += step(texture(normal, tc).w, 0.0) * ispec;\n  fc.a = 1.0;")
    vert = vert.replace("  h = normalize(l + v);", "  half_vector(l, v, h);").replace("  tc = tv;", "  SET_TC;").replace(
        "void main(void)", "void half_vector(vec3 a, vec3 b, out vec3 result) { result = normalize(a + b); }\n"
                           "#define SET_TC tc = tv\n\nvoid main(void)")
    frag = frag.replace("in vec2 tc;", "in vec2 tc;\nin vec3 unused;  // the comment names unused: not a read")
    result = check(frag, vert)
    assert result.passed, result.hint and result.hint.text(2)


# --- a frame far slower than the answer's ----------------------------------------------------

ISSUE_LOOP = "\n  float k = 1.0;\n  while (k > 0.0) { k = k * 0.5 + tc.x; }\n  nn *= sign(k);"
"""A loop that never ends on a GPU (k tends to 2 tc.x, never to 0); llvmpipe cuts it."""

@pytest.fixture
def answer_frames(renderer, scenes):
    return reference_frames(renderer, scenes["rgba8"], CHECK_PHASES)


@pytest.mark.parametrize("ratio, passed", [(0.5, True), (Thresholds().max_time_ratio, True),
                                           (Thresholds().max_time_ratio * 1.01, False), (402.0, False)])
def test_a_frame_far_slower_than_the_answers_fails(renderer, scenes, answer_frames, ratio, passed):
    """The decision, on a measured ratio given in: the slowest phase does not decide (the
    least of each side's times is compared), the limit itself passes."""
    answer = (0.004, 0.0042, 0.005, 0.004)
    student = (0.004 * ratio, 0.006 * ratio, 0.5 * ratio, 0.0041 * ratio)
    result = judge_frames(renderer, list(answer_frames), scenes["rgba8"], seconds=student, answer_seconds=answer)
    assert result.speed.ratio == pytest.approx(ratio)
    assert result.passed is passed and all(c.passes(result.thresholds) for c in result.comparisons)
    if passed:
        assert result.hint is None and result.verdict_lines()[0].startswith("PASS")
        return
    assert result.hint.mistake == SLOW
    shown = f"{ratio:.0f}x" if ratio >= 10 else f"{ratio:.1f}x"
    assert result.hint.text(1) == f"your shader takes {shown} the answer's time: a loop that may never end on a GPU"
    verdict = f"FAIL: your shader takes {shown} the answer's time to draw a frame (needed: at most {8.0:g}x)"
    assert result.thresholds.max_time_ratio == 8.0 and result.verdict_lines() == [verdict]


def test_a_slow_frame_names_the_loop_in_the_file(renderer, scenes, answer_frames, tmp_path, vert_file):
    frag_text = ANSWER.read_text(encoding="utf-8").replace(ANSWER_NN, ANSWER_NN + ISSUE_LOOP)
    line = frag_text.split("\n").index("  while (k > 0.0) { k = k * 0.5 + tc.x; }") + 1
    frag = tmp_path / "ggsample09.frag"
    frag.write_text(frag_text)
    program = build_student_program(renderer.ctx, vert_file, frag)
    try:
        result = judge_frames(renderer, list(answer_frames), scenes["rgba8"], seconds=(1.0,) * 4,
                              answer_seconds=(0.01,) * 4, sources=program.extra)
    finally:
        renderer.forget(program)
        program.release()
    assert f"the loop at ggsample09.frag:{line} (`while (k > 0.0) {{ k = k * 0.5 + tc.x; }}`)" in result.hint.text(2)
    assert "for (int i = 0; i <" in result.hint.text(3)


def test_the_answer_drawn_in_this_process_is_timed_as_fast_as_itself(check):
    """check_program times both sides (no speed verdict is left out)."""
    result = check(ANSWER.read_text(encoding="utf-8"), template_text("ggsample09.vert"))
    assert result.passed and len(result.speed.seconds) == len(result.speed.answer_seconds) == 4
    assert 0 < result.speed.ratio < result.thresholds.max_time_ratio


@pytest.mark.slow
def test_cli_check_fails_a_loop_that_would_hang_a_gpu(homework_dir, capsys):
    """End to end, timed for real in the drawing process: the picture is right (llvmpipe
    ends the loop after 65535 rounds), the frame far too slow."""
    from bumpkit.cli import main

    (homework_dir / "ggsample09.frag").write_text(ANSWER.read_text(encoding="utf-8").replace(ANSWER_NN, ANSWER_NN + ISSUE_LOOP))
    code = main(["homework", "check", "--size", "160x120", "--hint", "2"])
    out = capsys.readouterr().out
    assert code == 1
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert len(rows) == 4 and all(row[-1] == "ok" for row in rows)  # the frames match
    slow = re.search(r"^FAIL: your shader takes (\d+)x the answer's time to draw a frame \(needed: at most 8x\)$", out, re.MULTILINE)
    assert slow and int(slow.group(1)) > 3 * Thresholds().max_time_ratio, out
    assert f"hint: your shader takes {slow.group(1)}x the answer's time: a loop that may never end on a GPU" in out
    assert "hint 2: the loop at ggsample09.frag:" in out


@pytest.mark.parametrize("cached, retimed", [(0.004, False), (1e-5, True)])
def test_the_drawing_process_times_the_answer_again_before_it_believes_a_slow_frame(
        renderer, scenes, answer_frames, tmp_path, vert_file, cached, retimed):
    """The answer's times kept from when the scene came stand when the ratio is under the
    limit; over it, the answer is drawn and timed again (a real frame takes far more than
    the 10 microseconds given in)."""
    from bumpkit.homework.worker import _Drawing

    frag = tmp_path / "ggsample09.frag"
    frag.write_text(ANSWER.read_text(encoding="utf-8"))
    drawing = _Drawing.__new__(_Drawing)  # its state, with this session's renderer instead of a context of its own
    drawing.renderer, drawing.scene, drawing.gallery = renderer, scenes["rgba8"], None
    drawing.program = build_student_program(renderer.ctx, vert_file, frag)
    try:
        drawing.drawn = dict(zip(CHECK_PHASES, answer_frames))
        drawing.seconds = dict.fromkeys(CHECK_PHASES, 0.005)
        drawing.reference = {(CHECK_PHASES, renderer.size): (list(answer_frames), (cached,) * 4)}
        result = drawing.judge_request(None, CHECK_PHASES, Thresholds(), None)
    finally:
        renderer.forget(drawing.program)
        drawing.program.release()
    assert result.speed.seconds == (0.005,) * 4
    if retimed:
        assert min(result.speed.answer_seconds) > 1e-4
    else:
        assert result.speed.answer_seconds == (cached,) * 4 and result.passed
