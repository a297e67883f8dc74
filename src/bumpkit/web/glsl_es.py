"""The catalogue's programs as GLSL ES 3.00 for WebGL2, translated from the assembled
GLSL 4.10 text when the site is written: one shader source, no hand-ported copy.

:func:`es_program` assembles a :class:`~bumpkit.gl.programs.ProgramRecipe` with
bumpkit's own injector (:func:`bumpkit.gl.shader_source.assemble`) and rewrites the few
lines that differ between the two languages (:func:`to_es300`):

* ``#version 410 core`` becomes ``#version 300 es``;
* default precisions follow it: ``highp`` for ``float`` and ``int`` (the desktop
  shaders assume 32-bit floats everywhere) and for ``sampler2D`` / ``samplerCube``,
  whose ES default is ``lowp``, and ``sampler2DArray``, which has none (a ``lowp`` sampler may return 8-bit values, which
  would round the float height and normal maps);
* ``precise`` (a tessellation-stage qualifier) is dropped;
* comments are cut (a third of the text the browser parses on the first frame's path),
  each line kept, so the ``#line`` numbering holds;
* a uniform's initialiser (``uniform float kshi = 40.0;``, which ES forbids) is cut from
  the declaration and kept as data, :func:`uniform_defaults`, which the page sets once
  after linking: the same value GL 4.1 gives the uniform at link time.

Everything else the shaders use (``layout(location)``, ``inverse``, ``textureSize``,
``gl_FragDepth``, ``gl_DepthRange``, ``fwidth``) is in GLSL ES 3.00, and the compile
test (tests/web/test_glsl_es.py) holds every program of the catalogue to that with
``glslangValidator``. What WebGL2 has no stage for (tessellation: the ``displacement``
technique) is refused by :class:`NotDrawable` with the reason, for the site's table.
"""

from __future__ import annotations

import re

from bumpkit.gl.programs import ProgramRecipe
from bumpkit.gl.shader_source import assemble
from bumpkit.i18n import N_, Text

ES_VERSION = "#version 300 es"
PRECISION = ("precision highp float;", "precision highp int;", "precision highp sampler2D;",
             "precision highp samplerCube;", "precision highp sampler2DArray;")
"""The default precisions every translated stage declares (see the module's docstring)."""

_VERSION = re.compile(r"^\s*#\s*version\s+410(\s+core)?\s*$")
_STUDENT_VERSION = re.compile(r"^\s*#\s*version\s+(410|150)(\s+core)?\s*$")
"""A student's file may say either: ggsample09's own shaders say 410, the lecture's older ones 150."""
STUDENT_LINE = "#line {next}"
"""After the header of a student's file: its second line is line 2 again (GLSL ES 3.00's
``#line N`` numbers the line after it N; ``{next}`` is the number of the line after the
file's ``#version``), so the browser's errors name the file's lines."""
_PRECISE = re.compile(r"\bprecise\s+")
_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_INITIALISED = re.compile(r"^(\s*uniform\s+(\w+)\s+(\w+))\s*=\s*([^;]+);")
_CONSTRUCTOR = re.compile(r"^(float|int|vec[234]|mat[234])\s*\((.*)\)$")
UNIFORM_SIZES = {"float": 1, "int": 1, "vec2": 2, "vec3": 3, "vec4": 4, "mat2": 4, "mat3": 9, "mat4": 16}
"""The uniform types an initialiser can be carried for, and their numbers of components."""


class NotDrawable(ValueError):
    """A program (or scene) the page cannot draw; ``str()`` is the one-line reason in English
    for the site's table, :attr:`text` the same reason as a :class:`~bumpkit.i18n.Text`, which
    the site carries in every language (``site.json``'s ``reasons``)."""

    @property
    def text(self) -> Text:
        return self.args[0]


def rules() -> dict:
    """The translation's rules as data (patterns in the syntax Python's ``re`` and
    JavaScript's ``RegExp`` share), for the homework page, which translates a student's
    files in the browser with them (``pages/homework_es.js``) as :func:`student_to_es300`
    does here."""
    return {"version": _VERSION.pattern, "student_version": _STUDENT_VERSION.pattern, "es_version": ES_VERSION,
            "precision": list(PRECISION), "student_line": STUDENT_LINE, "drop": _PRECISE.pattern,
            "comment": _COMMENT.pattern, "comment_dotall": bool(_COMMENT.flags & re.S),
            "initialised": _INITIALISED.pattern, "constructor": _CONSTRUCTOR.pattern, "uniform_sizes": UNIFORM_SIZES}


def student_to_es300(text: str) -> str:
    """A student's ``ggsample09.vert`` / ``.frag`` (``#version 410 core`` or ``150 core``,
    compiled as it is: no injector) as GLSL ES 3.00, each of its lines on the line it has
    in the file (:data:`STUDENT_LINE` after the header)."""
    return to_es300(text, version=_STUDENT_VERSION, after=(STUDENT_LINE,))


def to_es300(text: str, *, version: re.Pattern = _VERSION, after: tuple[str, ...] = ()) -> str:
    """The assembled GLSL 4.10 ``text`` of one stage as GLSL ES 3.00 (module docstring).

    The precision lines go right after ``#version``: the injector's ``#define`` block and
    its ``#line`` directive follow them, so a compiler's line numbers still map back to
    the chunk files (:meth:`~bumpkit.gl.shader_source.AssembledSource.locate`); ``after``
    are lines put after them (:func:`student_to_es300`'s ``#line``).
    """
    # comments go first: GLSL allows them before #version (a file's header comment)
    lines = _COMMENT.sub(lambda m: "\n" * m.group(0).count("\n"), text).split("\n")
    for i, line in enumerate(lines):
        if line.strip():
            if not version.match(line):
                raise ValueError(f"expected '#version 410 core' first, found {line.strip()!r}")
            lines[i:i + 1] = [ES_VERSION, *PRECISION, *(a.format(next=i + 2) for a in after)]
            break
    else:
        raise ValueError("empty shader source")
    text = _PRECISE.sub("", "\n".join(lines))
    return "\n".join(_INITIALISED.sub(r"\1;", line) for line in text.split("\n"))


def uniform_defaults(text: str) -> dict[str, list[float]]:
    """The initialised uniforms of an assembled stage: name -> the value's components in
    GL's order (a matrix column by column). Literals and constructors only (``vec4(0.12,
    0.12, 0.12, 1.0)``, ``mat3(1.0)``: a scalar fills a vector, or a matrix's diagonal),
    which is all the chunks write; anything else is refused, naming the uniform. The
    homework page does the same to a student's file (``uniformDefaults`` in
    ``pages/homework_es.js``, from :func:`rules`; a test holds the two equal)."""
    sizes = UNIFORM_SIZES
    out: dict[str, list[float]] = {}
    for line in _COMMENT.sub(lambda m: "\n" * m.group(0).count("\n"), text).split("\n"):
        match = _INITIALISED.match(line)
        if not match:
            continue
        kind, name, value = match.group(2), match.group(3), match.group(4).strip()
        if kind not in sizes:
            raise ValueError(f"uniform {name}: cannot carry an initialiser of type {kind} to GLSL ES")
        call = _CONSTRUCTOR.match(value)
        try:
            numbers = [float(v) for v in (call.group(2).split(",") if call else [value])]
        except ValueError:
            raise ValueError(f"uniform {name} = {value}: not a literal or a constructor of literals") from None
        size = sizes[kind]
        if len(numbers) == 1 and kind.startswith("mat"):
            side = int(kind[3])
            numbers = [numbers[0] if i % (side + 1) == 0 else 0.0 for i in range(size)]
        elif len(numbers) == 1:
            numbers = numbers * size
        if len(numbers) != size:
            raise ValueError(f"uniform {name} = {value}: {len(numbers)} numbers for a {kind}")
        out[name] = numbers
    return out


def why_not_drawable(recipe: ProgramRecipe) -> Text | None:
    """The reason WebGL2 cannot draw ``recipe``, or None."""
    if recipe.tess_control or recipe.tess_evaluation:
        return Text(N_("WebGL2 has no tessellation stages; the displacement-vertex technique "
                       "(the vertex-stage form on a dense mesh) is drawn instead"))
    return None


def es_program(recipe: ProgramRecipe) -> dict:
    """``recipe`` for WebGL2: ``{"vertex": text, "fragment": text, "defaults": {uniform:
    components}}``, the two stages in GLSL ES 3.00 and the initialisers they lost
    (:func:`uniform_defaults` of both); or :class:`NotDrawable`."""
    reason = why_not_drawable(recipe)
    if reason is not None:
        raise NotDrawable(reason)
    defines = dict(recipe.defines)
    out: dict = {"defaults": {}}
    for key, stage, name in (("vertex", "vertex_shader", recipe.vertex), ("fragment", "fragment_shader", recipe.fragment)):
        text = assemble(name, defines=defines, chunks=recipe.stage_chunks(stage)).text
        out[key] = to_es300(text)
        out["defaults"].update(uniform_defaults(text))
    return out
