"""homework.html in a real browser (headless Chromium, WebGL2 on SwiftShader): the verdict
and hint of ``bumpkit homework check`` for the shipped shader, the answer and the
gallery's mistakes as students make them; a syntax error named at the student's file and
line; an endless loop stopped and the page usable after it; Japanese with ?lang=ja; the
page's translation equal to glsl_es.student_to_es300; no answer shader in the site; the page's
too-slow verdict the check's, from a shader as fast as the answer to a loop that never ends
on a GPU (both ratios printed); a vertex shader's loop past the page's bound said; the page's
own time limit named when it ends a check."""

from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path

import pytest

from bumpkit.homework.compare import Thresholds
from bumpkit.homework.starter import template_text
from bumpkit.i18n import speaking, tr
from bumpkit.web.blobs import read_json
from bumpkit.web.homework_page import HOMEWORK_DATA, LABELS
from tests.homework.conftest import ANSWER, ENDLESS_LOOP, FLAT, with_normal
from tests.homework.test_named_mistakes import CASES, ISSUE_LOOP
from tests.web.conftest import browser_on
from tests.web.site_contents import site_texts

PAGE_MISTAKES = [c for c in CASES if c.normal_format == "rgba8"]
"""The gallery's mistakes as students make them, on the RGBA8 normal map the page draws."""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    from bumpkit.web.site_writer import write_site

    folder = tmp_path_factory.mktemp("hwsite") / "site"
    write_site(folder, presets=["ggsample09-bump"])
    # the submissions the deep link loads: served beside the site, never part of it
    submissions = folder / "submissions"
    submissions.mkdir()
    (submissions / "ggsample09.vert").write_text(template_text("ggsample09.vert"), encoding="utf-8")
    (submissions / "starter.frag").write_text(template_text("ggsample09.frag"), encoding="utf-8")
    (submissions / "answer.frag").write_text(ANSWER.read_text(encoding="utf-8"), encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def browser(site):
    with browser_on(site) as chromium:
        yield chromium


@pytest.fixture(scope="module")
def page(browser):
    """The page opened by a deep link on the shipped shader, for the checks that follow."""
    browser.visit(browser.base + "homework.html?vert=submissions/ggsample09.vert&frag=submissions/starter.frag", settle=0)
    found = browser.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))
    return browser, found


def submit(browser, frag: str, vert: str | None = None) -> dict:
    """Edit the page's files (as a student types) and press Check; <html>'s attributes after."""
    vert = template_text("ggsample09.vert") if vert is None else vert
    browser.evaluate(
        "document.documentElement.removeAttribute('data-bumpkit-verdict');"
        f"document.getElementById('vertex').value = {json.dumps(vert)};"
        f"document.getElementById('fragment').value = {json.dumps(frag)};"
        "document.getElementById('check').click(); 0")
    return browser.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))


@pytest.fixture(scope="module")
def native(session_renderer):
    """``check(frag, vert=None, timed=False)``: the native check's result at the page's size (the
    judgement of check.judge_frames on the student's frames, with one gallery and reference for
    the module; ``timed``: each frame timed, and the answer's, as check_program times them)."""
    from bumpkit.homework import build_student_program, homework_scene
    from bumpkit.homework.check import CHECK_PHASES, judge_frames, reference_frames
    from bumpkit.homework.hints import MistakeGallery
    from bumpkit.homework.scene import render_frame
    from bumpkit.homework.speed import timed as timed_draw
    from bumpkit.render import builtin_maps
    from bumpkit.web.homework_page import PAGE_SIZE

    renderer = session_renderer
    renderer.resize(PAGE_SIZE)
    scene = homework_scene(builtin_maps("planet"))
    reference = reference_frames(renderer, scene)
    gallery = MistakeGallery(renderer)
    folder = Path(tempfile.mkdtemp(prefix="bumpkit-hw-"))

    def check(frag: str, vert: str | None = None, timed: bool = False):
        renderer.resize(PAGE_SIZE)
        (folder / "ggsample09.frag").write_text(frag, encoding="utf-8")
        (folder / "ggsample09.vert").write_text(vert or template_text("ggsample09.vert"), encoding="utf-8")
        program = build_student_program(renderer.ctx, folder / "ggsample09.vert", folder / "ggsample09.frag")
        try:
            drawn = [timed_draw(lambda p=phase: render_frame(renderer, program, scene, p)) for phase in CHECK_PHASES]
            seconds = [s for _, s in drawn] if timed else None  # the answer is then timed again, right after
            return judge_frames(renderer, [frame for frame, _ in drawn], scene, reference=reference, gallery=gallery,
                                sources=program.extra, seconds=seconds)
        finally:
            renderer.forget(program)
            program.release()

    yield check
    gallery.release()
    shutil.rmtree(folder, ignore_errors=True)


def test_the_shipped_shader_fails_with_the_checks_level_1_hint(page, native):
    _, found = page
    result = native(template_text("ggsample09.frag"))
    assert not result.passed and result.hint.mistake == "flat"
    assert found["bumpkitVerdict"] == "fail", found
    assert found["bumpkitMistake"] == "flat" and found["bumpkitHint"] == result.hint.text(1)


def test_the_answer_passes_and_draws_the_references_frames(page):
    browser, _ = page
    found = submit(browser, ANSWER.read_text(encoding="utf-8"))
    assert found["bumpkitVerdict"] == "pass" and found["bumpkitHint"] == ""
    # every phase: the browser's answer equals the browser's reference (bumpkit's technique)
    assert json.loads(found["bumpkitComparisons"]) == [["inf", 0, 0]] * 4
    seconds = json.loads(found["bumpkitSeconds"])
    assert len(seconds["student"]) == len(seconds["answer"]) == 4 and min(seconds["answer"]) > 0
    assert seconds["rounds"] is None  # no loop to bound
    assert min(seconds["student"]) / min(seconds["answer"]) < Thresholds().max_time_ratio  # timed as fast as itself


@pytest.mark.parametrize("case", PAGE_MISTAKES, ids=lambda c: f"{c.name}-{len(c.frag)}{len(c.vert)}")
def test_each_mistake_gets_the_native_verdict_and_hint(page, native, case):
    browser, _ = page
    frag, vert = case.texts()
    result = native(frag, vert)
    found = submit(browser, frag, vert)
    assert not result.passed and result.hint.mistake == case.name
    assert found["bumpkitVerdict"] == "fail", found
    assert (found["bumpkitMistake"], found["bumpkitHint"]) == (case.name, result.hint.text(1))
    if case.name in ("fc-not-written", "input-not-written"):  # the port names the files' lines and the fix
        browser.evaluate("document.getElementById('level').value = '3'; document.getElementById('level').onchange(); 0")
        shown = browser.evaluate("document.getElementById('verdict').textContent")
        assert all(result.hint.text(level) in shown for level in (2, 3)), shown


ANSWER_FC = "  fc = texture(color, tc) * (iamb + idiff) + step(texture(normal, tc).w, 0.0) * ispec;"
UNRECOGNISED = {
    "tilted": ("vec3 nn = normalize(texture(normal, tc).xyz * 2.0 - 1.0);", "vec3 nn = normalize(vec3(0.5, 0.0, 1.0));"),
    "darker": (ANSWER_FC, ANSWER_FC.replace("fc =", "fc = 0.8 *")),
    "top-darker": (ANSWER_FC, ANSWER_FC + "\n  if (gl_FragCoord.y > 80.0) fc = fc * 0.5;"),
    "upper-left-brighter": (ANSWER_FC, ANSWER_FC + "\n  if (gl_FragCoord.x < 62.0 && gl_FragCoord.y > 75.0) fc = fc * 1.5;"),
}
"""Answers changed in ways no mistake of the gallery is: the hint says how and where."""


@pytest.mark.parametrize("name", sorted(UNRECOGNISED))
def test_an_unrecognised_difference_gets_the_native_where(page, native, name):
    browser, _ = page
    old, new = UNRECOGNISED[name]
    answer = ANSWER.read_text(encoding="utf-8")
    assert old in answer
    frag = answer.replace(old, new)
    result = native(frag)
    assert not result.passed and result.hint.mistake is None
    found = submit(browser, frag)
    assert (found["bumpkitVerdict"], found["bumpkitMistake"], found["bumpkitHint"]) == ("fail", "", result.hint.text(1))


def test_a_syntax_error_names_the_students_file_and_line(page):
    browser, _ = page
    frag = with_normal(template_text("ggsample09.frag"), "vec3 nn = nm;")
    line = frag.split("\n").index("  vec3 nn = nm;  // the surface normal in tangent space: still flat") + 1
    found = submit(browser, frag)
    assert found["bumpkitVerdict"] == "compile-error"
    assert found["bumpkitHint"].startswith(f"ggsample09.frag:{line}: error: "), found
    assert "'nm'" in found["bumpkitHint"]
    shown = browser.evaluate("document.getElementById('verdict').textContent")
    assert f"{line:>5} |   vec3 nn = nm;" in shown


def test_an_output_not_named_fc_is_the_checks_interface_error(page, renderer, tmp_path):
    """WebGL draws a single output of any name; ggsample09 (and the check) only `fc`."""
    from bumpkit.homework import StudentShaderError, build_student_program

    browser, _ = page
    frag = ANSWER.read_text(encoding="utf-8").replace("out vec4 fc;", "out vec4 colour;").replace("  fc = ", "  colour = ")
    (tmp_path / "ggsample09.frag").write_text(frag, encoding="utf-8")
    (tmp_path / "ggsample09.vert").write_text(template_text("ggsample09.vert"), encoding="utf-8")
    with pytest.raises(StudentShaderError) as native:
        build_student_program(renderer.ctx, tmp_path / "ggsample09.vert", tmp_path / "ggsample09.frag")
    found = submit(browser, frag)
    assert found["bumpkitVerdict"] == "compile-error"
    assert found["bumpkitHint"] == native.value.diagnostics[0].headline()


def test_an_endless_loop_is_stopped_and_the_page_recovers(page):
    browser, _ = page
    frag = with_normal(template_text("ggsample09.frag"), ENDLESS_LOOP)
    loop = frag.split("\n").index("  while (sum > 0.0) {") + 1
    found = submit(browser, frag)
    assert found["bumpkitVerdict"] == "timeout" and found["bumpkitMistake"] == "too-slow"
    shown = browser.evaluate("document.getElementById('verdict').textContent")
    assert "ran past" in found["bumpkitHint"] and found["bumpkitHint"] in shown
    browser.evaluate("document.getElementById('level').value = '2'; document.getElementById('level').onchange(); 0")
    assert f"ggsample09.frag:{loop} (`while (sum > 0.0) {{`)" in browser.evaluate("document.getElementById('verdict').textContent")
    # the next edit draws again
    assert submit(browser, ANSWER.read_text(encoding="utf-8"))["bumpkitVerdict"] == "pass"
    assert browser.problems() == []


VERTEX_POSITION = "  gl_Position = mc * pv;"


def vertex_loop(rounds: int) -> str:
    """The shipped vertex shader with a loop of ``rounds`` rounds that moves no vertex (its sum
    times 0): the desktop draws the shipped frame whatever ``rounds``."""
    vert = template_text("ggsample09.vert")
    assert VERTEX_POSITION in vert
    loop = f"\n  float acc = 0.0;\n  for (int i = 0; i < {rounds}; ++i) {{ acc += 1e-3; }}\n  gl_Position.x += acc * 0.0;"
    return vert.replace(VERTEX_POSITION, VERTEX_POSITION + loop)


def test_a_vertex_shader_loop_past_the_pages_bound_is_said(page):
    """The page bounds the vertex shader's loops at MAX_ROUNDS: one that runs past is said,
    in the page's language, and no verdict is given on frames that are not the student's;
    one within the bound is drawn and judged."""
    browser, _ = page
    max_rounds = browser.evaluate("import('./homework_es.js').then(m => m.MAX_ROUNDS)")
    answer = ANSWER.read_text(encoding="utf-8")
    assert submit(browser, answer, vertex_loop(max_rounds // 2))["bumpkitVerdict"] == "pass"
    found = submit(browser, answer, vertex_loop(2 * max_rounds))
    with speaking(browser.evaluate("document.documentElement.lang")):
        said = tr(LABELS["vertex_rounds"], rounds=max_rounds)
    assert (found["bumpkitVerdict"], found["bumpkitHint"]) == ("timeout", said), found
    assert said in browser.evaluate("document.getElementById('verdict').textContent")


def test_the_pages_time_limit_says_what_ended_the_check(page):
    """When the page's own timer ends the worker, the words name that limit (the delay the
    timer was set with), not rounds the page never counted; the next check draws again."""
    browser, _ = page
    # every long timer fires at once, and is recorded: the check then outlasts it
    browser.evaluate("window.bumpkitLimits = []; window.bumpkitSetTimeout = window.setTimeout;"
                     "window.setTimeout = (f, ms, ...rest) => { if (ms >= 1000) { bumpkitLimits.push(ms); ms = 0; }"
                     " return bumpkitSetTimeout(f, ms, ...rest); }; 0")
    try:
        found = submit(browser, ANSWER.read_text(encoding="utf-8"))
        limits = browser.evaluate("bumpkitLimits")
    finally:
        browser.evaluate("window.setTimeout = window.bumpkitSetTimeout; 0")
    assert len(limits) == 1 and found["bumpkitVerdict"] == "timeout", (limits, found)
    with speaking(browser.evaluate("document.documentElement.lang")):
        said = tr(LABELS["timer"], seconds=f"{limits[0] / 1000:g}")
    assert found["bumpkitHint"] == said, found
    assert submit(browser, ANSWER.read_text(encoding="utf-8"))["bumpkitVerdict"] == "pass"


ANSWER_NN = "vec3 nn = normalize(texture(normal, tc).xyz * 2.0 - 1.0);"


SINES = "acc += sin(float(i) * tc.x) * cos(acc);"
"""A round of a loop that costs about as much on llvmpipe as on SwiftShader."""


def finite_loop(rounds: int, body: str = SINES) -> str:
    """The answer followed by a loop of ``rounds`` rounds of ``body`` (arithmetic on ``acc``)
    that ends; it changes the normal by far less than a step of 1/255."""
    answer = ANSWER.read_text(encoding="utf-8")
    assert ANSWER_NN in answer
    loop = f"\n  float acc = 0.0;\n  for (int i = 0; i < {rounds}; ++i) {{ {body} }}\n  nn.z += acc * 1e-9;"
    return answer.replace(ANSWER_NN, ANSWER_NN + loop)


def page_ratio(seconds: dict) -> float:
    """homework_check.js's frameRatio, as its notes write it: on the check's renderer
    (llvmpipe) whole frames, as speed.FrameSpeed.ratio; elsewhere each side less the base,
    the base at most half the answer's frame."""
    answer = min(seconds["answer"])
    if "llvmpipe" in seconds["renderer"].lower():
        return min(seconds["student"]) / answer
    base = min(min(seconds["base"]), answer / 2)
    return max(min(seconds["student"]) - base, 0) / (answer - base)


SPEED_CASES = {
    "answer": ANSWER.read_text(encoding="utf-8"),
    "loop-30": finite_loop(30),
    "loop-2000": finite_loop(2000),
    "issue-loop": ANSWER.read_text(encoding="utf-8").replace(ANSWER_NN, ANSWER_NN + ISSUE_LOOP),
}
"""Shaders whose frames match the answer's, from as fast as it to a loop that never ends on a
GPU (llvmpipe cuts it at 65535 rounds), each far from the too-slow limit on both renderers
(docs/reference/web.md's table: on a busy machine a loop of 100 rounds comes near the limit
on llvmpipe itself, one of 500 near it here)."""


@pytest.mark.parametrize("name", sorted(SPEED_CASES))
def test_the_pages_speed_verdict_is_the_checks(page, native, name):
    """The native check's verdict, hint name and level-1 hint (with the page's own ratio); the
    page's ratio is frameRatio's of the times it reports; a loop cut before its end is said."""
    seconds = speed_verdict_is_the_checks(page, native, name)
    assert "swiftshader" in seconds["renderer"].lower()  # Chromium's: the ratio less the base


def speed_verdict_is_the_checks(page, native, name) -> dict:
    """test_the_pages_speed_verdict_is_the_checks in the page's browser; the times the page reported."""
    browser, _ = page
    frag = SPEED_CASES[name]
    result = native(frag, timed=True)
    assert result.frames_match
    found = submit(browser, frag)
    assert "bumpkitSeconds" in found, found
    seconds = json.loads(found["bumpkitSeconds"])
    ratio = page_ratio(seconds)
    print(f"{name}: native {result.speed.ratio:.1f}x, page {ratio:.1f}x (whole frames {min(seconds['student']) / min(seconds['answer']):.1f}x, "
          f"base {min(seconds['base']) * 1e3:.2f} ms, answer {min(seconds['answer']) * 1e3:.2f} ms, rounds {seconds['rounds']}, "
          f"ended {seconds['ended']})")
    assert seconds["ratio"] == pytest.approx(ratio)
    expected = ("pass", "") if result.passed else ("fail", result.hint.mistake)
    assert (found["bumpkitVerdict"], found["bumpkitMistake"]) == expected, found
    if result.passed:
        return seconds
    shown = f"{ratio:.0f}x" if ratio >= 10 else f"{ratio:.1f}x"
    assert found["bumpkitHint"] == result.hint.text(1).replace(result.speed.shown(), shown)
    browser.evaluate("document.getElementById('level').value = '3'; document.getElementById('level').onchange(); 0")
    said = browser.evaluate("document.getElementById('verdict').textContent")
    assert result.hint.text(2) in said and result.hint.text(3) in said, said
    with speaking(browser.evaluate("document.documentElement.lang")):
        cut = tr(LABELS["cut"], rounds=seconds["rounds"])
    assert (cut in said) is (not seconds["ended"]), said
    return seconds


def test_a_finite_loop_past_max_rounds_that_is_fast_enough_passes(page, native):
    """A loop longer than the first bound (MAX_ROUNDS), of cheap rounds, is followed to its end,
    not called endless."""
    browser, _ = page
    max_rounds = browser.evaluate("import('./homework_es.js').then(m => m.MAX_ROUNDS)")
    frag = finite_loop(2 * max_rounds, "acc += tc.x * 1e-3;")
    result = native(frag, timed=True)
    found = submit(browser, frag)
    seconds = json.loads(found["bumpkitSeconds"])
    print(f"{2 * max_rounds} rounds: native {result.speed.ratio:.1f}x, page {page_ratio(seconds):.1f}x")
    assert result.passed and found["bumpkitVerdict"] == "pass", found
    assert seconds["rounds"] > max_rounds


def test_the_page_speaks_japanese_with_lang_ja(browser, native):
    from bumpkit.i18n import speaking

    browser.visit(browser.base + "homework.html?lang=ja&vert=submissions/ggsample09.vert&frag=submissions/starter.frag",
                  settle=0)
    found = browser.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))
    result = native(template_text("ggsample09.frag"))
    with speaking("ja"):
        expected = result.hint.levels[0].shown()
        verdict = result.verdict_lines()[0]
    assert found["bumpkitHint"] == expected and expected != result.hint.text(1)
    assert browser.evaluate("document.documentElement.lang") == "ja"
    assert browser.evaluate("document.getElementById('verdict').textContent").startswith(verdict)


def test_the_pages_translation_is_glsl_es_student_to_es300(page, site):
    """The rules written into homework.json, applied by the page, give Python's text."""
    from bumpkit.web.glsl_es import student_to_es300

    browser, _ = page
    texts = [template_text("ggsample09.vert"), template_text("ggsample09.frag"), ANSWER.read_text(encoding="utf-8"),
             "\n\n#version 150 core\n/* a\n comment */ precise vec4 x; // more\n",
             "// ggsample09.frag: my header\n/* over\n   lines */\n#version 410 core\nout vec4 fc;\n"]
    got = browser.evaluate("import('./homework_es.js').then(async m => { const d = await (await import('./data.js')).fetchJSON('homework.json.gz');"
                           f" return {json.dumps(texts)}.map(t => m.toEs300(t, d.rules)); }})")
    assert got == [student_to_es300(t) for t in texts]
    assert got[-1].split("\n")[3:6] == ["#version 300 es", "precision highp float;", "precision highp int;"]
    lines = got[-1].split("\n")
    after = lines.index("#line 5")  # line 5 of the file, after the precision of each sampler type
    assert lines[after + 1] == "out vec4 fc;" and all(line.startswith("precision highp ") for line in lines[4:after])


INITIALISED = ["uniform float k = 40.0;\nuniform vec3 c = vec3(0.5, 1, 2e-1);\n", "uniform vec4 c = vec4(0.25);\n",
               "  uniform mat3 m = mat3(2.0);\nuniform int n = 3;\n", "uniform mat2 m = mat2(1, 2, 3, 4);\n",
               "/* uniform float hidden = 1.0;\n */ uniform float shown = -1.5;\n// uniform float gone = 2.0;\n"]
REFUSED = ["uniform float k = 2.0 * 3.0;\n", "uniform vec3 c = vec3(1.0, 2.0);\n", "\nuniform bool b = true;\n"]


def test_the_pages_uniform_defaults_are_glsl_es_uniform_defaults(page):
    """The initialisers the page cuts from a student's file are set as Python reads them, and
    the ones it cannot carry are refused with Python's words, at their line."""
    from bumpkit.web.glsl_es import uniform_defaults

    browser, _ = page
    got = browser.evaluate("import('./homework_es.js').then(async m => { const d = await (await import('./data.js')).fetchJSON('homework.json.gz');"
                           f" return {json.dumps(INITIALISED + REFUSED)}.map(t => {{ try {{ return m.uniformDefaults(t, d.rules); }}"
                           " catch (e) { return [e.message, e.line]; } }); })")
    assert got[:len(INITIALISED)] == [uniform_defaults(t) for t in INITIALISED]
    for text, (message, line) in zip(REFUSED, got[len(INITIALISED):]):
        with pytest.raises(ValueError) as info:
            uniform_defaults(text)
        assert message == str(info.value) and line == text.count("\n", 0, text.index("uniform")) + 1


def test_a_students_initialised_uniform_keeps_its_value(page, native):
    """GL 4.1 gives an initialised uniform its value at link time; ES forbids the initialiser,
    so the page sets it: the answer scaled by a uniform that is 1.0 passes as natively (cut
    to 0, the frame would be black)."""
    answer = ANSWER.read_text(encoding="utf-8")
    scaled = answer.replace("void main", "uniform float kgain = 1.0;\nvoid main", 1)
    body_end = scaled.rindex("}")
    scaled = scaled[:body_end] + "  fc *= kgain;\n" + scaled[body_end:]
    assert native(scaled).passed
    browser, _ = page
    assert submit(browser, scaled)["bumpkitVerdict"] == "pass"
    refused = scaled.replace("uniform float kgain = 1.0;", "uniform float kgain = 0.5 + 0.5;")
    line = refused.split("\n").index("uniform float kgain = 0.5 + 0.5;") + 1
    found = submit(browser, refused)
    assert found["bumpkitVerdict"] == "compile-error", found
    with speaking(browser.evaluate("document.documentElement.lang")):  # the page may speak Japanese by now
        said = tr(LABELS["initialiser"], name="kgain", value="0.5 + 0.5")
        assert found["bumpkitHint"] == f"ggsample09.frag:{line}: {tr('error')}: {said}", found
    assert f"{line:>5} | uniform float kgain = 0.5 + 0.5;" in browser.evaluate(
        "document.getElementById('verdict').textContent")


def test_no_answer_shader_is_in_the_site(site):
    """No file of the site holds the answer, as written or translated, nor its main():
    the site's only ggsample09-shaped program is the shipped one."""
    from bumpkit.web.glsl_es import student_to_es300

    answer = ANSWER.read_text(encoding="utf-8")
    body = answer[answer.index("void main"):]
    translated = student_to_es300(answer)
    needles = [answer, body, translated[translated.index("void main"):], json.dumps(body)[1:-1]]
    texts = site_texts(site)
    assert any(name.endswith(".json.gz") for name in texts) and any(name.startswith("data/") for name in texts)
    for name, text in texts.items():
        if not name.startswith("submissions/"):
            assert not any(n in text for n in needles), f"{name} holds the answer"
    data = read_json(site, HOMEWORK_DATA)
    assert data["starter"]["fragment"] == template_text("ggsample09.frag") and FLAT in data["starter"]["fragment"]
    assert all("#error" in m["program"]["fragment"] for m in data["mistakes"])  # mistakes.frag.glsl, never an answer


def test_files_opened_from_disk_are_checked(page, site):
    """The file input (a student's own two files): both are read, named and checked (last:
    the page then names the files as opened)."""
    browser, _ = page
    browser.evaluate("document.documentElement.removeAttribute('data-bumpkit-verdict'); 0")
    browser.set_files("#open", [str(site / "submissions" / "ggsample09.vert"), str(site / "submissions" / "answer.frag")])
    found = browser.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))
    assert found["bumpkitVerdict"] == "pass", found
    assert browser.evaluate("document.getElementById('fragment-name').textContent") == "answer.frag"
    assert browser.evaluate("document.getElementById('fragment').value") == ANSWER.read_text(encoding="utf-8")


def test_a_submission_from_another_site_is_refused(browser):
    """The deep link loads files of this site only: one line naming the URL."""
    browser.visit(browser.base + "homework.html?vert=http://example.invalid/a.vert&frag=submissions/answer.frag", settle=0)
    found = browser.wait_for_attribute(("bumpkitVerdict", "bumpkitError"))
    assert found.get("bumpkitError", "").startswith("http://example.invalid/a.vert: not on this site"), found


def test_the_pages_numbers_are_the_checks(site):
    """homework.json carries the check's phases, thresholds and gallery, not copies."""
    from dataclasses import asdict

    from bumpkit.homework.check import CHECK_PHASES, REFERENCE_TECHNIQUE
    from bumpkit.homework.compare import Thresholds
    from bumpkit.homework.hints import MISTAKES

    data = read_json(site, HOMEWORK_DATA)
    assert data["check_phases"] == list(CHECK_PHASES) == data["turn_phases"][:len(CHECK_PHASES)]
    assert data["thresholds"] == asdict(Thresholds())
    assert [m["name"] for m in data["mistakes"]] == [m.name for m in MISTAKES if m.applies_to("rgba8")]
    assert data["reference"]["technique"] == REFERENCE_TECHNIQUE
    for lang in data["languages"]:
        assert set(data["texts"]["labels"][lang]) >= {"title", "check", "timeout", "no_webgl2"}
        assert all(len(m["hint"][lang]) == 3 for m in data["mistakes"])
