"""The homework page's data (``homework.json.gz``): ``bumpkit homework check`` as programs,
numbers and texts, for ``pages/homework.*`` to check a student's shaders in the browser.

The page draws every frame it compares in the browser, with the browser's one renderer:
frames of another renderer differ too much to compare with (llvmpipe's and SwiftShader's
answers differ by about 37 dB at the page's size, silhouette pixels and the pole's
texture level, where the nearest mistake is 50 dB from the answer), so what ships is
what draws them, and no answer shader:

* the check's reference, bumpkit's technique ``ggsample09-bump``
  (:data:`bumpkit.homework.check.REFERENCE_TECHNIQUE`), as the playground draws it
  (:func:`bumpkit.web.scene_data.frame_data`: chunks assembled and translated, not a
  ggsample09.frag; it is the playground's own frame);
* each mistake of the gallery (:data:`bumpkit.homework.hints.MISTAKES` that apply to the
  RGBA8 normal map the page draws) as the program the native gallery draws
  (``mistakes.frag.glsl`` with its define, which by construction never draws the answer),
  with its hint;
* the scene a student's program is drawn in (the sphere, the colour map and the original
  program's normal map, the camera), in :func:`~bumpkit.web.scene_data.frame_data`'s shape
  with no program: the page puts the student's there;
* the thresholds (:class:`~bumpkit.homework.compare.Thresholds`), the check's phases and
  the turning planets' (:data:`TURN_PHASES`), at :data:`PAGE_SIZE`; the drawing process's
  time limit per frame (:data:`~bumpkit.homework.watchdog.DEFAULT_TIME_LIMIT`), past which a
  frame whose loops never end is stopped; the base program (:func:`base_program`) whose frame
  time the page takes from both sides of its time ratio;
* every text the page shows, rendered here from the homework catalogues in each language
  of :data:`bumpkit.i18n.LANGUAGES`; what only the page knows (a ratio, a file's line) is
  a slot ``\\u0001name\\u0001`` that the page fills;
* the translation rules of :mod:`bumpkit.web.glsl_es` (:func:`~bumpkit.web.glsl_es.rules`),
  which the page applies to the student's files, and the shipped starting files.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from bumpkit.homework.starter import template_text
from bumpkit.i18n import LANGUAGES, N_, shown, tr
from bumpkit.web.blobs import JSON_SUFFIX, Blobs, write_json
from bumpkit.web.page_errors import page_error_texts
from bumpkit.web.page_texts import NO_WEBGL2, SLOT, in_languages, shown_all, slot  # noqa: F401 - SLOT: the page's

PAGE_SIZE = (160, 120)
"""The size the page checks at: one of the two the thresholds were measured at
(:class:`~bumpkit.homework.compare.Thresholds`), small enough for a CPU renderer."""

TURN_FRAMES = 8
TURN_PHASES = tuple(k / (2 * TURN_FRAMES) for k in range(TURN_FRAMES))
"""Phases of the turning planets: half a ggsample09 cycle (one full turn, 4π t), in
steps of 1/16, so the check's phases (0, 1/16, 2/16, 3/16) are the first four."""

HOMEWORK_DATA = "homework" + JSON_SUFFIX
"""The page's data, as ``pages/homework.js`` fetches it."""

HOMEWORK_FILES = ("homework.html", "homework.js", "homework_es.js", "homework_check.js", "homework_worker.js",
                  "homework_unwritten.js")
"""The page's own files (``bumpkit/web/pages``), which the site writer copies."""


LABELS = {
    "title": N_("ggsample09 homework"),
    "vertex": N_("vertex shader"),
    "fragment": N_("fragment shader"),
    "open": N_("Open files"),
    "check": N_("Check"),
    "student": N_("your planet"),
    "answer": N_("the answer"),
    "hint_level": N_("hint level"),
    "checking": N_("checking…"),
    "no_webgl2": NO_WEBGL2,
    "timeout": N_("your shader did not finish a frame: a loop in it ran past {rounds} rounds and was stopped. "
                  "The page goes on; change the shader and check again."),
    "timer": N_("your shader did not finish a frame within {seconds} s, so the page stopped drawing it. "
                "The page goes on; change the shader and check again."),
    "cut": N_("(a loop in your fragment shader had not ended after {rounds} rounds, where the page stopped it: "
              "the whole frame takes longer still)"),
    "vertex_rounds": N_("a loop in your vertex shader ran past {rounds} rounds, where this page stops the vertex "
                        "shader's loops, so the planet drawn here is not yours and the page gives no verdict. "
                        "The homework needs no loop; bumpkit homework check runs such a loop to its end."),
    "loading": N_("loading…"),
    "initialiser": N_("uniform {name} = {value}: this page can set a uniform's first value only when it is written "
                      "as numbers (a literal, or a constructor of literals); bumpkit homework check takes any constant"),
}
"""The page's own labels (msgids: the homework catalogues translate them)."""


_slot = slot


class _SlotSpeed:
    """A :class:`~bumpkit.homework.speed.FrameSpeed` whose ratio is the page's slot."""

    def too_slow(self, max_ratio):
        return True

    def shown(self):
        return _slot("ratio")


_in_languages = in_languages
_shown = shown_all


def _hint_levels(hint) -> dict[str, list[str]]:
    return _in_languages(lambda: [hint.text(level) for level in (1, 2, 3)])


def texts() -> dict:
    """Every text of the page in every language (see the module notes)."""
    from bumpkit.homework.check import CheckResult
    from bumpkit.homework.compare import FrameComparison, Thresholds
    from bumpkit.homework.diagnostics import StudentSource
    from bumpkit.homework.hints import HINT_LEVELS, correct_decode
    from bumpkit.homework.hints import NOTHING_DRAWN as NOTHING
    from bumpkit.homework.speed import too_slow_hint

    thresholds = Thresholds()
    passing = FrameComparison(0.0, math.inf, 0, 0.0)
    failing = FrameComparison(0.0, 10.0, 255, 1.0)

    def verdicts():
        slow = CheckResult((passing,), thresholds, None, (), (), _SlotSpeed())
        unwritten = CheckResult((passing,), thresholds, None, (), (), None, unwritten=NOTHING)
        return {"pass": CheckResult((passing,), thresholds, None, (), ()).verdict_lines(),
                "unwritten": unwritten.verdict_lines(),
                "differ": CheckResult((failing,), thresholds, None, (), ()).verdict_lines(),
                "slow": slow.verdict_lines()}

    loop = StudentSource(Path("ggsample09.frag"), "\n" * (_LOOP_LINE - 1) + _LOOP_CODE + "\n")
    decode = correct_decode("rgba8")
    slow_hint = too_slow_hint(_SlotSpeed(), None, decode)
    loop_hint = too_slow_hint(_SlotSpeed(), {"fragment_shader": loop}, decode)

    def labels():
        slots = {"rounds": _slot("rounds"), "name": _slot("name"), "value": _slot("value"), "seconds": _slot("seconds")}
        out = {key: tr(msgid, **slots) for key, msgid in LABELS.items()}
        out.update(error=tr("error"), note=tr("note"), hint_names=[tr("hint"), tr("hint 2"), tr("hint 3 (the fix)")],
                   hint=tr("{label}: {hint}", label=_slot("label"), hint=_slot("hint")),
                   does_not_compile=tr("{file} does not compile", file=_slot("file")),
                   do_not_link=tr("the shaders do not link"))
        return out

    return {"labels": _in_languages(labels), "verdicts": _in_languages(verdicts),
            "too_slow": _hint_levels(slow_hint), "too_slow_loop": _loop_slots(_hint_levels(loop_hint)),
            "unrecognised": unrecognised_texts(), "unwritten": unwritten_texts(), "output": output_texts(),
            "hint_levels": list(HINT_LEVELS), "page": page_error_texts()}


_NAME, _NAMES, _TYPE, _LINE = "bumpkitslotname", "bumpkitslotnames", "bumpkitslottype", 7777
"""Stand-ins in the unwritten values' hints, made slots (:func:`_slotted`)."""


def _slotted(value):
    if isinstance(value, list):
        return [_slotted(v) for v in value]
    if isinstance(value, dict):
        return {k: _slotted(v) for k, v in value.items()}
    for stand_in, name in ((_NAMES, "names"), (_NAME, "name"), (_TYPE, "type"), (str(_LINE), "line")):
        value = value.replace(stand_in, _slot(name))
    return value


def unwritten_texts() -> dict:
    """What :mod:`bumpkit.homework.unwritten` finds, as data for the page's port
    (``pages/homework_unwritten.js``): its patterns, and its hints with the student's
    names as slots: ``fc`` (the output never written), ``input`` by case (``declared``:
    the vertex shader declares the ``out``; ``shipped``: the shipped vertex shader sets a
    value of that name, then one text per such name, else ``other``), ``none`` (no value
    handed over)."""
    from bumpkit.homework import unwritten as u
    from bumpkit.homework.diagnostics import StudentSource
    from bumpkit.homework.names import FRAGMENT_FILE, VERTEX_FILE

    def read(file: str, text: str):
        return u.ShaderText.read(StudentSource(Path(file), text))

    shipped = [d.name for d in read(VERTEX_FILE, template_text(VERTEX_FILE)).declared if d.qualifier == "out"]
    fragment = read(FRAGMENT_FILE, "")
    passing = read(VERTEX_FILE, f"out vec3 {_NAMES};\nvoid main() {{ {_NAMES} = vec3(0.0); }}\n")
    fc = u._fc_hint(fragment, u.Declared("out", _TYPE, u.OUTPUT, _LINE))
    inputs = {}
    for declared in (False, True):
        for name in (*shipped, _NAME):
            read_in = u.Declared("in", _TYPE, name, _LINE)
            output = u.Declared("out", _TYPE, name, 1) if declared else None
            hint = u._input_hint(fragment, passing, read_in, output)
            inputs.setdefault("declared" if declared else "undeclared", {})[name if name in shipped else "other"] = \
                _slotted(_hint_levels(hint))
    return {"patterns": {"declaration": u._DECLARATION.pattern, "name": u._NAME.pattern},
            "out_parameter_builtins": sorted(u._OUT_PARAMETER_BUILTINS), "output": u.OUTPUT, "shipped": shipped,
            "fc": _slotted(_hint_levels(fc)), "input": inputs, "none": _in_languages(lambda: tr("none")),
            "names": {"fc": u.FC_NOT_WRITTEN, "input": u.INPUT_NOT_WRITTEN}}


def output_texts() -> dict:
    """:func:`bumpkit.homework.program.interface_problems`' message for a fragment shader with
    no output named ``fc``, for the page's port: the pattern of an ``out`` declaration, and
    the message when the file declares others (``found``: a slot for their list) or none."""
    from bumpkit.homework import program as p
    from bumpkit.homework.diagnostics import StudentSource
    from bumpkit.homework.names import FRAGMENT_FILE

    def message(text: str) -> str:
        source = StudentSource(Path(FRAGMENT_FILE), text)
        return p.interface_problems({}, source, source)[0].message

    declared = f"`out {_TYPE} {_NAME}`"
    return {"pattern": p._OUT_DECLARATION.pattern, "output": p.OUTPUT,
            "others": _in_languages(lambda: shown(message(f"out {_TYPE} {_NAME};")).replace(declared, _slot("found"))),
            "none": _in_languages(lambda: shown(message("void main() {}")))}


SHADE_SHIFTS = (-3.0, 3.0, 0.0)
"""A mean shift of each of where_text's three shades: darker, brighter, neither."""


def unrecognised_texts() -> dict:
    """The hint for frames like no known mistake (:func:`bumpkit.homework.hints.unrecognised`)
    for every clause :func:`~bumpkit.homework.hints.where_text` can give, keyed as the page
    names them (``few``; ``cell-S-R-C``, ``band-S-I`` with rows 0-2 then columns 3-5,
    ``all-S``; S the shade, :data:`SHADE_SHIFTS`' order): level 1 by key, levels 2 and 3 once
    (they do not depend on it). ``bands`` are the bands' msgids, which break a tie as
    ``max()`` does there."""
    from bumpkit.homework.hints import _COLUMNS, _ROWS, unrecognised_hint, where_text

    def first(counts, shift, differing):
        return _in_languages(lambda: unrecognised_hint(where_text(counts, shift, differing), "rgba8", None).text(1))

    keys = {"few": first(np.zeros((3, 3)), 0.0, 0)}
    for shade, shift in enumerate(SHADE_SHIFTS):
        for row in range(3):
            for col in range(3):
                counts = np.zeros((3, 3))
                counts[row, col] = 1.0
                keys[f"cell-{shade}-{row}-{col}"] = first(counts, shift, 1)
        for band in range(6):
            counts = np.zeros((3, 3))
            if band < 3:
                counts[band, :] = 1 / 3
            else:
                counts[:, band - 3] = 1 / 3
            keys[f"band-{shade}-{band}"] = first(counts, shift, 1)
        keys[f"all-{shade}"] = first(np.full((3, 3), 1 / 9), shift, 1)
    later = _in_languages(lambda: [unrecognised_hint(where_text(np.zeros((3, 3)), 0.0, 0), "rgba8", None).text(level)
                                   for level in (2, 3)])
    return {"first": keys, "later": later, "bands": [*_ROWS, *_COLUMNS]}


_LOOP_LINE, _LOOP_CODE = 7, "while (x) {}"
"""The loop the too-slow hint is made with, its line and code then made slots."""


def _loop_slots(levels: dict[str, list[str]]) -> dict[str, list[str]]:
    """The loop hint's levels with the loop's line and code as slots (no ``(and N more)``)."""
    def slotted(text: str) -> str:
        return text.replace(f"ggsample09.frag:{_LOOP_LINE}", f"ggsample09.frag:{_slot('line')}").replace(_LOOP_CODE, _slot("code"))

    return {lang: [slotted(t) for t in lines] for lang, lines in levels.items()}


def scene_description(renderer, scene, blobs: Blobs) -> dict:
    """The homework scene as the page draws it: :func:`bumpkit.web.scene_data.frame_data`'s
    shape for one turning object, its program left for the page (the student's), the two
    samplers of ggsample09 (``color`` on unit 0, ``normal`` on 1, the original program's
    normal map: :data:`bumpkit.homework.scene.ORIGINAL_MAPS`)."""
    from bumpkit.gl.textures import SAMPLER_UNITS
    from bumpkit.homework.scene import ORIGINAL_MAPS
    from bumpkit.web.scene_data import _matrix, texture_data

    textures = renderer.scene_textures(scene)
    samplers = {name: {"unit": SAMPLER_UNITS[name], **texture_data(textures.get(name, **ORIGINAL_MAPS.get(name, {})), blobs)}
                for name in ("color", "normal")}
    mesh = scene.mesh
    rows = mesh.interleaved()
    layout = {name: [count, offset] for name, (count, offset) in mesh.attribute_layout().items()}
    camera = scene.camera
    base = np.asarray(scene.base_model, np.float64).reshape(4, 4)
    draw = {"main": True, "blend": "opaque", "double_sided": bool(scene.double_sided), "samplers": samplers,
            "mesh": {"vertices": blobs.put(rows, width=4), "indices": blobs.put(np.asarray(mesh.indices, np.uint32), width=4),
                     "stride": int(rows.shape[1]), "layout": layout, "count": int(np.asarray(mesh.indices).size)}}
    return {"draws": [draw], "view": _matrix(camera.view()),
            "camera": {"fovy": float(camera.fovy), "near": float(camera.near), "far": float(camera.far),
                       "eye": [float(v) for v in camera.eye], "target": [float(v) for v in camera.target],
                       "up": [float(v) for v in camera.up]},
            "base_model": None if np.array_equal(base, np.identity(4)) else _matrix(base),
            "spin_rate": float(scene.spin_rate), "cycle_seconds": float(scene.cycle_seconds),
            "clear_color": [float(c) for c in scene.clear_color], "passes": False, "samples": 0}


def mistake_program(mistake, normal_format: str) -> dict:
    """The gallery's program of ``mistake`` (:meth:`~bumpkit.homework.hints.MistakeGallery.program`'s
    sources) in GLSL ES 3.00."""
    from bumpkit.gl.shader_source import assemble
    from bumpkit.homework.starter import MISTAKES_FILE, template_text
    from bumpkit.web.glsl_es import to_es300

    return {"vertex": to_es300(assemble("ggsample09.vert", read=template_text).text),
            "fragment": to_es300(assemble(MISTAKES_FILE, defines=mistake.defines(normal_format), read=template_text).text),
            "defaults": {}}


BASE_FRAGMENT = "#version 300 es\nprecision highp float;\nout vec4 fc;\nvoid main() { fc = vec4(0.5, 0.5, 0.5, 1.0); }\n"
"""The base's fragment shader: one constant colour, no texture read, no lighting."""


def base_program() -> dict:
    """The base the page's frame times are measured from: the shipped vertex shader and
    :data:`BASE_FRAGMENT`, drawn in the homework scene (``pages/homework_worker.js``)."""
    from bumpkit.gl.shader_source import assemble
    from bumpkit.homework.starter import template_text
    from bumpkit.web.glsl_es import to_es300

    return {"vertex": to_es300(assemble("ggsample09.vert", read=template_text).text), "fragment": BASE_FRAGMENT,
            "defaults": {}}


BASE_FRAGMENT = "#version 300 es\nprecision highp float;\nout vec4 fc;\nvoid main() { fc = vec4(0.5, 0.5, 0.5, 1.0); }\n"
"""The base's fragment shader: one constant colour, no texture read, no lighting (a
stand-in for the fixed cost of a frame, not a shader of the catalogue)."""


def base_program() -> dict:
    """The base the page's frame times are taken less (``pages/homework_check.js``'s
    ``frameRatio``): the shipped vertex shader and :data:`BASE_FRAGMENT`, drawn in the
    homework scene as the student's program is."""
    from bumpkit.gl.shader_source import assemble
    from bumpkit.homework.starter import template_text
    from bumpkit.web.glsl_es import to_es300

    return {"vertex": to_es300(assemble("ggsample09.vert", read=template_text).text), "fragment": BASE_FRAGMENT,
            "defaults": {}}


def homework_data(blobs: Blobs) -> dict:
    """The page's data (module notes); the scene's arrays go into ``blobs``."""
    from dataclasses import asdict

    from bumpkit import scenes
    from bumpkit.homework import homework_scene
    from bumpkit.homework.check import CHECK_PHASES, REFERENCE_TECHNIQUE
    from bumpkit.homework.compare import Thresholds
    from bumpkit.homework.hints import MISTAKES, NOTHING_DRAWN
    from bumpkit.homework.names import FRAGMENT_FILE, VERTEX_FILE
    from bumpkit.homework.starter import template_text
    from bumpkit.homework.watchdog import DEFAULT_TIME_LIMIT
    from bumpkit.render import Renderer, builtin_maps
    from bumpkit.web.glsl_es import rules
    from bumpkit.web.scene_data import frame_data

    assert TURN_PHASES[:len(CHECK_PHASES)] == CHECK_PHASES
    scene = homework_scene(builtin_maps("planet"))
    with Renderer(size=PAGE_SIZE, specialise=False) as renderer:
        reference = frame_data(scenes.build(preset=REFERENCE_TECHNIQUE), renderer, blobs)
        description = scene_description(renderer, scene, blobs)
    mistakes = [{"name": m.name, "program": mistake_program(m, scene.normal_format),
                 "hint": _hint_levels(m.hint(scene.normal_format))}
                for m in MISTAKES if m.applies_to(scene.normal_format)]
    return {
        "size": list(PAGE_SIZE), "check_phases": list(CHECK_PHASES), "turn_phases": list(TURN_PHASES),
        "thresholds": asdict(Thresholds()), "normal_format": scene.normal_format,
        "reference": reference, "mistakes": mistakes, "base": base_program(), "time_limit": DEFAULT_TIME_LIMIT, "base": base_program(),
        "nothing_drawn": {"name": NOTHING_DRAWN.mistake, "hint": _hint_levels(NOTHING_DRAWN)},
        "scene": description, "rules": rules(),
        "files": {"vertex": VERTEX_FILE, "fragment": FRAGMENT_FILE},
        "starter": {"vertex": template_text(VERTEX_FILE), "fragment": template_text(FRAGMENT_FILE)},
        "languages": list(LANGUAGES), "texts": texts(),
    }


def write_homework_data(folder: Path, blobs: Blobs) -> Path:
    """``folder/homework.json.gz`` (:data:`HOMEWORK_DATA`; the site's stage: site_writer moves
    it in with the rest)."""
    return Path(folder) / write_json(folder, HOMEWORK_DATA.removesuffix(JSON_SUFFIX), homework_data(blobs))
