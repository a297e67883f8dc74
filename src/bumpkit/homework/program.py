"""Build a student's ``ggsample09.vert`` + ``ggsample09.frag`` as the original program does.

The files are compiled exactly as they are. As in the original, the fragment output
``fc`` is bound to colour attachment 0 before linking; attributes and uniforms are found
by name when drawing, so a shader may leave any of them out (the original ignores
missing ones too). After linking, the interface is checked against what ggsample09
binds: ``fc`` must exist, ``color`` and ``normal`` must be ``sampler2D``, ``mw``/``mc``/
``mg`` ``mat4``, and ``pv``/``nv``/``tv`` float vectors. Every problem is raised as one
:class:`~bumpkit.homework.diagnostics.StudentShaderError` with all diagnostics.
"""

from __future__ import annotations

import re
from pathlib import Path

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text, tr
from bumpkit.homework.diagnostics import (
    Diagnostic,
    StudentShaderError,
    StudentSource,
    code_only,
    declaration_line,
    diagnostics_from_log,
)
from bumpkit.io._text import cannot_read

OUTPUT = "fc"
SAMPLERS = {"color": N_("the colour map, on unit 0"), "normal": N_("the normal map, on unit 1")}
MATRICES = {"mw": N_("the model-view matrix"), "mc": N_("projection * model-view"), "mg": N_("the normal matrix")}
ATTRIBUTES = {"pv": N_("the vertex position"), "nv": N_("the vertex normal"), "tv": N_("the texture coordinate")}

# GL type enums (glGetActiveUniform / glGetActiveAttrib) and their GLSL names
GL_TYPE_NAMES = {
    0x1404: "int", 0x1405: "uint", 0x1406: "float", 0x8B56: "bool",
    0x8B50: "vec2", 0x8B51: "vec3", 0x8B52: "vec4",
    0x8B53: "ivec2", 0x8B54: "ivec3", 0x8B55: "ivec4",
    0x8B5A: "mat2", 0x8B5B: "mat3", 0x8B5C: "mat4",
    0x8B5D: "sampler1D", 0x8B5E: "sampler2D", 0x8B5F: "sampler3D", 0x8B60: "samplerCube",
    0x8B62: "sampler2DShadow", 0x8B63: "sampler2DRect", 0x8DC1: "sampler2DArray",
    0x8DCA: "isampler2D", 0x8DD2: "usampler2D",
}
_SAMPLER_2D = 0x8B5E
_MAT4 = 0x8B5C
_FLOAT_VECTORS = {0x1406, 0x8B50, 0x8B51, 0x8B52}
_OUT_DECLARATION = re.compile(
    r"(?:layout\s*\([^)]*\)\s*)?(?<![\w.])out\s+(?:(?:flat|smooth|noperspective|highp|mediump|lowp|invariant)\s+)*"
    r"([A-Za-z_]\w*)\s+([A-Za-z_]\w*)\s*(?:\[[^\]]*\])?\s*;"
)

from bumpkit.homework.names import FRAGMENT_FILE, VERTEX_FILE  # noqa: E402 - named here too

# moderngl replaces every match of this (comments included) from ctx.includes before the
# driver sees the text, and fails on an unknown name: the original resolves no #include
_INCLUDE = re.compile(r'#include\s+"([^"]+)"')


def read_student_source(path: Path) -> StudentSource:
    """A shader file's text as the driver will get it.

    UTF-8 is tried first, then Shift_JIS (cp932, common for Japanese comments) and
    Latin-1; only comments can hold such characters in GLSL, so the choice changes
    nothing the compiler sees except inside comments.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        if path.name in (VERTEX_FILE, FRAGMENT_FILE):
            raise InputError(tr("{path}: no such shader file (run `bumpkit homework init DIR` for the starting files, "
                                "or name the file with --vert/--frag)", path=path)) from None
        raise InputError(tr("{path}: no such shader file", path=path)) from None
    except IsADirectoryError:
        raise InputError(tr("{path}: is a folder, not a shader file", path=path)) from None
    except OSError as exc:
        raise cannot_read(path, exc) from exc
    if not data.strip():
        raise InputError(tr("{path}: the shader file is empty", path=path))
    for encoding in ("utf-8", "cp932"):
        try:
            return StudentSource(path, data.decode(encoding))
        except UnicodeDecodeError:
            continue
    return StudentSource(path, data.decode("latin-1"))


def fragment_outputs(source: StudentSource) -> list[tuple[str, str, int]]:
    """The global ``out`` declarations of a fragment shader: (type, name, line)."""
    code = code_only(source.text)
    found = []
    for m in _OUT_DECLARATION.finditer(code):
        found.append((m.group(1), m.group(2), code.count("\n", 0, m.start()) + 1))
    return found


def _type_name(gl_type: int) -> str:
    return GL_TYPE_NAMES.get(gl_type, f"GL type 0x{gl_type:04X}")


def _at_declaration(source: StudentSource, name: str, qualifiers: tuple[str, ...], message: str) -> Diagnostic:
    line = declaration_line(source, name, qualifiers)
    return Diagnostic(message=message, file=source.path, line=line, source_line=source.line(line) if line else None)


def interface_problems(program, vertex: StudentSource, fragment: StudentSource) -> list[Diagnostic]:
    """What in a linked program does not fit what ggsample09 binds (empty when all fits)."""
    problems = []
    outputs = fragment_outputs(fragment)
    if not any(name == OUTPUT for _, name, _ in outputs):
        found = ", ".join(f"`out {t} {n}`" for t, n, _ in outputs)
        line = outputs[0][2] if outputs else None
        problems.append(Diagnostic(
            message=Text(N_("no fragment output named `{name}`: ggsample09 draws the colour written to `out vec4 {name};` "
                            "(this file declares {found})"), name=OUTPUT, found=found) if found else
            Text(N_("no fragment output named `{name}`: ggsample09 draws the colour written to `out vec4 {name};` "
                    "(this file declares no output)"), name=OUTPUT),
            file=fragment.path, line=line, source_line=fragment.line(line) if line else None,
        ))
    members = set(program)
    for name, role in SAMPLERS.items():
        if name in members and program[name].gl_type != _SAMPLER_2D:
            declared = _type_name(program[name].gl_type)
            problems.append(_at_declaration(fragment if declaration_line(fragment, name, ("uniform",)) else vertex, name, ("uniform",),
                Text(N_("uniform `{name}` is a {declared}, but ggsample09 binds a 2D texture to it ({role}): declare "
                        "`uniform sampler2D {name};`"), name=name, declared=declared, role=Text(role))))
    for name, role in MATRICES.items():
        if name in members and program[name].gl_type != _MAT4:
            declared = _type_name(program[name].gl_type)
            problems.append(_at_declaration(vertex if declaration_line(vertex, name, ("uniform",)) else fragment, name, ("uniform",),
                Text(N_("uniform `{name}` is a {declared}, but ggsample09 sets it to a 4x4 matrix ({role}): declare "
                        "`uniform mat4 {name};`"), name=name, declared=declared, role=Text(role))))
    for name, role in ATTRIBUTES.items():
        if name in members and program[name].gl_type not in _FLOAT_VECTORS:
            declared = _type_name(program[name].gl_type)
            problems.append(_at_declaration(vertex, name, ("in",),
                Text(N_("attribute `{name}` is a {declared}, but ggsample09 feeds it floats ({role}): declare it "
                        "`in vec4 {name};` (or vec2 for tv)"), name=name, declared=declared, role=Text(role))))
    return problems


def build_student_program(ctx, vertex: Path, fragment: Path):
    """Compile and link a student's two files into a moderngl program; its ``extra`` is
    ``{"vertex_shader": StudentSource, "fragment_shader": StudentSource}``, the files as
    compiled.

    Raises
    ------
    InputError
        A file is missing, a folder, unreadable or empty.
    StudentShaderError
        A compile or link error, or an interface that does not fit ggsample09 (see the
        module notes); ``err.report()`` has every problem with its source line.
    """
    sources = {"vertex_shader": read_student_source(vertex), "fragment_shader": read_student_source(fragment)}
    includes = [d for source in sources.values() for d in include_problems(source)]
    if includes:
        raise StudentShaderError(includes, Text(N_("the shaders use #include")))
    try:
        program = ctx.program(
            vertex_shader=sources["vertex_shader"].text,
            fragment_shader=sources["fragment_shader"].text,
            fragment_outputs={OUTPUT: 0},
        )
    except Exception as exc:  # moderngl.Error carries the driver's log
        if exc.__class__.__name__ != "Error":
            raise
        log = str(exc)
        what = Text(N_("the shaders do not link")) if "Linker" in log else \
            Text(N_("{file} does not compile"), file=_failed_file(log, sources))
        raise StudentShaderError(diagnostics_from_log(log, sources), what, driver=True) from None
    problems = interface_problems(program, sources["vertex_shader"], sources["fragment_shader"])
    if problems:
        program.release()
        raise StudentShaderError(problems, Text(N_("the shaders do not fit ggsample09's interface")))
    # the files as compiled go with the program (moderngl's slot for the caller's data):
    # the check reads them for what a picture cannot show (bumpkit.homework.unwritten)
    program.extra = sources
    return program


def include_problems(source: StudentSource) -> list[Diagnostic]:
    """Every ``#include "name"`` in a file: ggsample09 compiles each file as it is."""
    code = code_only(source.text)
    found = []
    for m in _INCLUDE.finditer(source.text):
        line = source.text.count("\n", 0, m.start()) + 1
        column = m.start() - (source.text.rfind("\n", 0, m.start()) + 1) + 1
        if code[m.start()] == " ":
            message = Text(N_('#include "{name}": ggsample09 compiles each file as it is, with no #include; put that '
                              "code in the file (even in a comment: bumpkit's OpenGL binding reads such lines itself)"),
                           name=m.group(1))
        else:
            message = Text(N_('#include "{name}": ggsample09 compiles each file as it is, with no #include; put that '
                              "code in the file"), name=m.group(1))
        found.append(Diagnostic(
            message=message,
            file=source.path, line=line, column=column, source_line=source.line(line)))
    return found


def _failed_file(log: str, sources) -> str:
    for line in log.splitlines():
        if line.strip() in sources:
            return sources[line.strip()].path.name
    return Text(N_("a shader"))
