"""Values a student's shaders read but never write, found in the source text.

Two mistakes draw an *undefined* picture, which no gallery frame can match (llvmpipe
draws noise or zeros, another GPU something else):

* ``fc-not-written``: the fragment shader declares ``out vec4 fc;`` and never assigns it;
* ``input-not-written``: the fragment shader reads an ``in`` that the vertex shader does
  not declare as ``out`` (Mesa links such a pair without a word), or declares and never
  sets in its code.

They are found by reading the declarations and assignments, not from the linked program:
OpenGL's program interface lists only the vertex shader's inputs and the fragment
shader's outputs (the varyings between the stages are not queryable once linked), and
whether a variable is *written* is in no reflection at all. The reading is conservative:
an assignment (``=``, ``+=``..., a swizzle or an index), ``++``/``--``, or the bare name
passed to a function that may have an ``out`` parameter (one defined in the file, or
``modf``/``frexp``/...) counts as a write, so a value is only called unwritten when
nothing in the file can write it. A name used anywhere in a function counts as read.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from bumpkit.homework.diagnostics import StudentSource, code_only
from bumpkit.homework.hints import Hint
from bumpkit.homework.names import FRAGMENT_FILE, VERTEX_FILE
from bumpkit.i18n import N_, Text
from bumpkit.homework.program import OUTPUT
from bumpkit.homework.starter import template_text

FC_NOT_WRITTEN = "fc-not-written"
INPUT_NOT_WRITTEN = "input-not-written"
NAMES = (FC_NOT_WRITTEN, INPUT_NOT_WRITTEN)
"""The mistakes this module names (the ``mistake`` of their :class:`Hint`)."""

_OUT_PARAMETER_BUILTINS = frozenset({"modf", "frexp", "uaddCarry", "usubBorrow", "umulExtended", "imulExtended"})
_QUALIFIERS = r"(?:(?:flat|smooth|noperspective|centroid|sample|invariant|precise|highp|mediump|lowp)\s+)*"
_DECLARATION = re.compile(rf"^(?:layout\s*\([^)]*\)\s*)?{_QUALIFIERS}(in|out)\s+{_QUALIFIERS}([A-Za-z_]\w*)\s+(.+)$", re.DOTALL)
_NAME = re.compile(r"\s*([A-Za-z_]\w*)")


@dataclass(frozen=True)
class Declared:
    """A global ``in``/``out`` variable: its type, name and line in its file."""

    qualifier: str
    type: str
    name: str
    line: int


@dataclass(frozen=True)
class ShaderText:
    """One file's code split into what its global declarations and its function bodies say."""

    source: StudentSource
    declared: tuple[Declared, ...]
    body: str  # the code inside the functions' braces, everything else blanked (offsets kept), then the #defines
    functions: frozenset[str]  # names defined or declared at global scope as functions

    @classmethod
    def read(cls, source: StudentSource) -> ShaderText:
        # comments and preprocessor lines blanked: `#version 410 core` has no `;` of its own;
        # a macro may write a value, so the lines of #define count as code of the functions
        text = code_only(source.text)
        macros = "\n".join(re.findall(r"(?m)^[ \t]*#[ \t]*define\b.*$", text))
        code = re.sub(r"(?m)^[ \t]*#.*$", lambda m: " " * len(m.group(0)), text)
        body, declared, functions = [], [], set()
        depth, start = 0, 0
        for i, c in enumerate(code):
            body.append(c if depth > 0 or c == "\n" else " ")
            if c == "{":
                if depth == 0:
                    functions.update(re.findall(r"([A-Za-z_]\w*)\s*\(", code[start:i]))
                depth += 1
            elif c == "}":
                depth = max(depth - 1, 0)
                if depth == 0:
                    start = i + 1
            elif c == ";" and depth == 0:
                raw = code[start:i]
                statement = raw.strip()
                line = code.count("\n", 0, start + len(raw) - len(raw.lstrip())) + 1
                if (m := _DECLARATION.match(statement)) is not None:
                    for part in m.group(3).split(","):
                        if (name := _NAME.match(part)) is not None:
                            declared.append(Declared(m.group(1), m.group(2), name.group(1), line))
                elif "(" in statement:  # a prototype
                    functions.update(re.findall(r"([A-Za-z_]\w*)\s*\(", statement)[:1])
                start = i + 1
        return cls(source, tuple(declared), "".join(body) + "\n" + macros, frozenset(functions))

    def declaration(self, qualifier: str, name: str) -> Declared | None:
        return next((d for d in self.declared if d.qualifier == qualifier and d.name == name), None)

    def reads(self, name: str) -> bool:
        """``name`` appears in a function (any use is a static use)."""
        return re.search(rf"(?<![\w.]){re.escape(name)}(?!\w)", self.body) is not None

    def writes(self, name: str) -> bool:
        """Something in a function may write ``name`` (see the module notes)."""
        n = re.escape(name)
        target = rf"(?<![\w.]){n}\s*(?:\[[^\]]*\]\s*)*(?:\.\s*[A-Za-z_]\w*\s*)?"
        if re.search(target + r"(?:<<|>>|[-+*/%&|^])?=(?!=)", self.body) or \
                re.search(rf"(?:\+\+|--)\s*{n}(?!\w)|{target}(?:\+\+|--)", self.body):
            return True
        for m in re.finditer(rf"[(,]\s*{n}\s*(?=[,)])", self.body):
            if _called_at(self.body, m.start()) in self.functions | _OUT_PARAMETER_BUILTINS:
                return True
        return False


def _called_at(code: str, comma_or_paren: int) -> str | None:
    """The name of the function whose argument list holds position ``comma_or_paren``."""
    depth = 0
    for i in range(comma_or_paren, -1, -1):
        c = code[i]
        if c == ")":
            depth += 1
        elif c == "(":
            if depth == 0:
                m = re.search(r"([A-Za-z_]\w*)\s*$", code[:i])
                return m.group(1) if m else None
            depth -= 1
    return None


def _shipped_statement(file: str, name: str) -> str | None:
    """The statement that writes ``name`` in the shipped file (one source for the fix)."""
    m = re.search(rf"(?m)^\s*({re.escape(name)} = [^;]*;)", template_text(file))
    return m.group(1) if m else None


def _fc_hint(fragment: ShaderText, output: Declared) -> Hint:
    where = f"{fragment.source.path.name}:{output.line}"
    statement = _shipped_statement(FRAGMENT_FILE, output.name)
    look = Text(N_("the sphere shows colours that have nothing to do with the planet: the colour your fragment shader "
                   "works out never reaches the screen, so each pixel shows whatever the driver leaves there (on "
                   "another GPU another picture)"))
    step = Text(N_("the output {name} ({where}: `out {type} {name};`) is declared but never assigned in main(): "
                   "ggsample09 shows only what the fragment shader writes to {name}"),
                name=output.name, where=where, type=output.type)
    fix = Text(N_("end main() by writing the colour to the output: {statement}"), statement=statement)
    return Hint(FC_NOT_WRITTEN, (look, step, fix))


def _input_hint(fragment: ShaderText, vertex: ShaderText, read: Declared, output: Declared | None) -> Hint:
    frag, vert = fragment.source.path.name, vertex.source.path.name
    names = {"frag": frag, "vert": vert, "line": read.line, "type": read.type, "name": read.name}
    if output is None:
        step = Text(N_("{frag}:{line} reads `in {type} {name}`, but {vert} declares no `out {type} {name}`: nothing "
                       "is handed over to it (Mesa links such a pair without a word), so {name} is undefined"), **names)
    else:
        step = Text(N_("{vert} declares `out {type} {name}` but never sets it: {frag}:{line} reads `in {type} "
                       "{name}`, which is then undefined"), **names)
    shipped = _shipped_statement(VERTEX_FILE, read.name)
    passed_on = ", ".join(d.name for d in vertex.declared if d.qualifier == "out" and vertex.writes(d.name))
    if shipped is not None and output is None:
        fix = Text(N_("declare `out {type} {name};` in {vert} and set it in the main() of {vert}, as the shipped file "
                      "does: {statement}"), statement=shipped, **names)
    elif shipped is not None:
        fix = Text(N_("set it in the main() of {vert}, as the shipped file does: {statement}"), statement=shipped, **names)
    elif output is None:
        fix = Text(N_("declare `out {type} {name};` in {vert} and set it in the main() of {vert} (`{name} = ...;`), "
                      "or read one of the values it does hand over instead ({names})"),
                   names=passed_on or Text(N_("none")), **names)
    else:
        fix = Text(N_("set it in the main() of {vert} (`{name} = ...;`), or read one of the values it does hand over "
                      "instead ({names})"), names=passed_on or Text(N_("none")), **names)
    look = Text(N_("the sphere is lit or coloured from a value the vertex shader never hands to the fragment shader: "
                   "it holds whatever the driver leaves there, so the picture is wrong here and may be wrong in "
                   "another way on another GPU"))
    return Hint(INPUT_NOT_WRITTEN, (look, step, fix))


def unwritten_hint(sources: Mapping[str, StudentSource]) -> Hint | None:
    """The hint for the first value the shaders read and never write (``sources`` as
    :func:`~bumpkit.homework.program.build_student_program` keeps them), or None."""
    fragment = ShaderText.read(sources["fragment_shader"])
    vertex = ShaderText.read(sources["vertex_shader"])
    output = fragment.declaration("out", OUTPUT)
    if output is not None and not fragment.writes(output.name):
        return _fc_hint(fragment, output)
    for read in (d for d in fragment.declared if d.qualifier == "in"):
        if not fragment.reads(read.name):
            continue  # declared and never used: harmless
        written = vertex.declaration("out", read.name)
        if written is None or not vertex.writes(read.name):
            return _input_hint(fragment, vertex, read, written)
    return None
