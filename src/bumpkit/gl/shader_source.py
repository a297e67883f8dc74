"""GLSL assembly: ``#include`` resolution, a ``#define`` block after ``#version``, ``#line``.

bumpkit's shaders are package data under ``bumpkit/shaders``. A program file pulls in
chunks with ``#include "common/lighting.glsl"`` (paths relative to that folder). ``#line``
directives number file k's line n as ``k * LINES_PER_FILE + n``, so a driver's error maps
back to ``chunks/normal_map.frag.glsl:12``. Each file is pasted once per program, where it
is first included in a branch the defines switch on (``#pragma once``, decided in Python:
the chunks include what they use, so the same file is asked for dozens of times). (The line number carries the file rather than
the GLSL source-string number because Mesa reports some errors with source string 0
whatever ``#line`` said.) Features arrive as data (a mapping of names to
values) and become ``#define`` lines right after ``#version``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Mapping, Sequence

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$')
_VERSION = re.compile(r"^\s*#\s*version\b")
_CHUNKS = re.compile(r"^\s*#\s*pragma\s+bumpkit\s+chunks\s*$")
_DEFINE_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
LINES_PER_FILE = 100000


_TEXTS: dict[str, str] = {}


def package_shader_text(name: str) -> str:
    """``bumpkit/shaders/<name>`` from the installed package (works from a wheel), read
    once per process: every program, and every look at a chunk's text (its slot, its
    explain groups), shares the copy. Hot reload forgets it (:func:`forget_shader_texts`)."""
    text = _TEXTS.get(name)
    if text is None:
        text = _TEXTS[name] = read_package_shader(name)
    return text


def forget_shader_texts() -> None:
    """Drop every kept text, so that the next :func:`package_shader_text` reads the files again."""
    _TEXTS.clear()


def read_package_shader(name: str) -> str:
    """Read ``bumpkit/shaders/<name>`` from the package now (no copy kept)."""
    node = resources.files("bumpkit").joinpath("shaders")
    for part in name.split("/"):
        node = node.joinpath(part)
    try:
        return node.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileNotFoundError(f"bumpkit shader '{name}' is not in the package") from None


@dataclass
class AssembledSource:
    """One shader stage's final text plus the file name behind each source-string number."""

    text: str
    files: list[str] = field(default_factory=list)

    def locate(self, line: int) -> tuple[str, int]:
        """The (file, line in that file) behind a driver-reported line number."""
        number, local = divmod(line, LINES_PER_FILE)
        name = self.files[number] if 0 <= number < len(self.files) else f"<source {number}>"
        return name, local


def _format_define(name: str, value) -> str:
    if not _DEFINE_NAME.match(name):
        raise ValueError(f"invalid GLSL define name {name!r}")
    if value is True or value is None:
        return f"#define {name} 1"
    if isinstance(value, float):
        return f"#define {name} {value!r}"
    return f"#define {name} {value}"


def assemble(
    name: str,
    *,
    defines: Mapping[str, object] | None = None,
    chunks: Sequence[str] = (),
    read=package_shader_text,
) -> AssembledSource:
    """Assemble the shader ``name`` with its includes and the given defines.

    ``read(name) -> str`` loads a file; the default reads package data. Each included file
    is pasted once per program: a later ``#include`` of it becomes a comment line (so the
    numbering of the lines after it stays), as does an include in a branch that
    ``defines`` switch off (:class:`_Branches`). A line ``#pragma bumpkit chunks`` is
    replaced by an include of each of ``chunks``, in order: that is how a technique's
    recipe (an ordered list of chunk files) enters a program.

    Where the injector cannot tell whether an include's branch is compiled (its condition
    names a macro some file defines or undefines), the file is pasted there and again at
    its next include; each paste is wrapped in a GLSL ``#ifndef`` guard, so the driver
    keeps the first it compiles and skips the others.
    """
    out = AssembledSource(text="")
    lines: list[str] = []
    stack: list[str] = []
    pasted: set[str] = set()  # files pasted where they are surely compiled
    branches = _Branches(defines or {})
    version_seen = False

    def include(fname: str, compiled: bool | None, lineno: int, number: int) -> None:
        """Paste ``fname`` for line ``lineno`` of file ``number``, or leave one comment line."""
        if fname in stack:
            raise ValueError(f"{fname}: #include cycle through {' -> '.join(stack)}")
        if compiled is False or fname in pasted:
            why = "included above" if fname in pasted else "in a branch these defines leave out"
            lines.append(f"// {fname}: {why}")  # no '#include "': moderngl would resolve it
            return
        emit_file(fname, compiled)
        lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")

    def emit_file(fname: str, compiled: bool | None) -> None:
        nonlocal version_seen
        stack.append(fname)
        if compiled:
            pasted.add(fname)
        number = len(out.files)
        out.files.append(fname)
        text = read(fname)
        if text.count("\n") >= LINES_PER_FILE:
            raise ValueError(f"{fname}: more than {LINES_PER_FILE - 1} lines")
        guard = None
        if version_seen:
            guard = "BUMPKIT_INCLUDED_" + re.sub(r"[^A-Za-z0-9]", "_", fname).upper()
            lines.extend([f"#ifndef {guard}", f"#define {guard}", f"#line {number * LINES_PER_FILE + 1}"])
        branches.enter(compiled)
        for piece in _pieces(text):
            if isinstance(piece, str):
                lines.append(piece)
                continue
            lineno, line = piece
            if not version_seen and _VERSION.match(line):
                version_seen = True
                lines.append(line)
                for key, value in sorted((defines or {}).items()):
                    lines.append(_format_define(key, value))
                lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")
                continue
            if _CHUNKS.match(line):
                for chunk in chunks:
                    include(chunk, branches.compiled(), lineno, number)
                lines.append(f"#line {number * LINES_PER_FILE + lineno + 1}")
                continue
            match = _INCLUDE.match(line)
            if match:
                include(_resolve(fname, match.group(1)), branches.compiled(), lineno, number)
                continue
            branches.directive(line)
            lines.append(line)
        branches.leave()
        if guard:
            lines.append(f"#endif // {guard}")
        stack.pop()
        if not stack and not version_seen:
            raise ValueError(f"{fname}: no #version line")

    emit_file(name, True)
    out.text = "\n".join(lines) + "\n"
    return out


@lru_cache(maxsize=512)
def _pieces(text: str) -> tuple[str | tuple[int, str], ...]:
    """``text`` as runs of plain lines (one string each) and ``(line number, line)`` for
    each preprocessor line: only those need looking at, and the chunks of a file are
    pasted into hundreds of programs."""
    pieces: list = []
    run: list[str] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().startswith("#"):
            if run:
                pieces.append("\n".join(run))
                run = []
            pieces.append((lineno, line))
        else:
            run.append(line)
    if run:
        pieces.append("\n".join(run))
    return tuple(pieces)


_DIRECTIVE = re.compile(r"^\s*#\s*(ifdef|ifndef|if|elif|else|endif|define|undef)\b(.*)$")
_TOKEN = re.compile(r"\s*(defined|[A-Za-z_]\w*|\d+[uU]?|&&|\|\||==|!=|<=|>=|[()!<>])")


class _Unknown(Exception):
    """The injector cannot decide this condition: the driver will."""


class _Branches:
    """Which lines the GLSL preprocessor will compile, as far as the injector can tell.

    Each open ``#if``/``#ifdef``/``#ifndef`` keeps ``[state, taken, unknown]``: state
    True (compiled), False (skipped) or None (cannot tell); ``taken`` when an earlier
    branch of it was surely compiled, ``unknown`` when one may have been. A condition is
    decided from ``defines`` alone (the block after ``#version``), so it is decided only
    when none of the macros it names is ``#define``d or ``#undef``d in a file read so far,
    anywhere (also in skipped branches: conservative). Undefined names count 0, as in C.
    """

    def __init__(self, defines: Mapping[str, object]):
        self.defines = defines
        self.touched: set[str] = set()
        self.frames: list[list] = []
        self.marks: list[tuple[int, bool | None]] = []  # per open file: (depth, state it was included in)

    def enter(self, compiled: bool | None) -> None:
        self.marks.append((len(self.frames), compiled))

    def leave(self) -> None:
        depth, _ = self.marks.pop()
        del self.frames[depth:]  # a file that leaves an #if open: the driver reports it

    def compiled(self) -> bool | None:
        """True: the current line is compiled; False: it is not; None: cannot tell."""
        states = [self.marks[-1][1]] + [f[0] for f in self.frames[self.marks[-1][0]:]]
        if False in states:
            return False
        return None if None in states else True

    def directive(self, line: str) -> None:
        m = _DIRECTIVE.match(line)
        if not m:
            return
        kind, rest = m.group(1), m.group(2).split("//", 1)[0].strip()
        if kind in ("define", "undef"):
            self.touched.add(rest.split("(", 1)[0].split()[0] if rest else "")
        elif kind in ("if", "ifdef", "ifndef"):
            state = self._decide(kind, rest)
            self.frames.append([state, state is True, state is None])
        elif len(self.frames) > self.marks[-1][0]:
            frame = self.frames[-1]
            if kind == "endif":
                self.frames.pop()
                return
            if frame[1]:
                frame[0] = False
                return
            state = True if kind == "else" else self._decide("if", rest)
            if frame[2] and state is not False:
                state = None
            frame[0] = state
            frame[1] = state is True
            frame[2] = frame[2] or state is None

    def _decide(self, kind: str, expression: str) -> bool | None:
        try:
            if kind == "if":
                return bool(_Condition(expression, self).value())
            return self._defined(expression.split()[0] if expression else "") == (kind == "ifdef")
        except (_Unknown, IndexError, ValueError):
            return None

    def _defined(self, name: str) -> bool:
        if name in self.touched or not name:
            raise _Unknown(name)
        return name in self.defines

    def _value(self, name: str) -> int:
        if not self._defined(name):
            return 0
        value = self.defines[name]
        if value is True or value is None:
            return 1
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise _Unknown(name)


class _Condition:
    """A ``#if`` expression over ``defined``, ``! && ||``, comparisons of integers and
    parentheses; anything else raises :class:`_Unknown`."""

    _COMPARE = {"==": int.__eq__, "!=": int.__ne__, "<": int.__lt__, ">": int.__gt__, "<=": int.__le__,
                ">=": int.__ge__}

    def __init__(self, text: str, branches: _Branches):
        self.tokens, self.branches, position = [], branches, 0
        while position < len(text):
            m = _TOKEN.match(text, position)
            if not m:
                if text[position:].strip():
                    raise _Unknown(text)
                break
            self.tokens.append(m.group(1))
            position = m.end()
        self.tokens.append("")

    def value(self) -> int:
        result = self._or()
        if self.tokens[0]:
            raise _Unknown(self.tokens[0])
        return result

    def _take(self, token: str | None = None) -> str:
        if token is not None and self.tokens[0] != token:
            raise _Unknown(self.tokens[0])
        return self.tokens.pop(0)

    def _or(self) -> int:
        result = self._and()
        while self.tokens[0] == "||":
            self._take()
            right = self._and()
            result = int(bool(result) or bool(right))
        return result

    def _and(self) -> int:
        result = self._compare()
        while self.tokens[0] == "&&":
            self._take()
            right = self._compare()
            result = int(bool(result) and bool(right))
        return result

    def _compare(self) -> int:
        left = self._unary()
        if self.tokens[0] in self._COMPARE:
            op = self._COMPARE[self._take()]
            return int(op(left, self._unary()))
        return left

    def _unary(self) -> int:
        if self.tokens[0] == "!":
            self._take()
            return int(not self._unary())
        return self._primary()

    def _primary(self) -> int:
        token = self._take()
        if token == "(":
            result = self._or()
            self._take(")")
            return result
        if token == "defined":
            parens = self.tokens[0] == "("
            if parens:
                self._take()
            name = self._take()
            if parens:
                self._take(")")
            return int(self.branches._defined(name))
        if token[:1].isdigit():
            return int(token.rstrip("uU"))
        if token[:1].isalpha() or token[:1] == "_":
            return self.branches._value(token)
        raise _Unknown(token)


def _resolve(current: str, target: str) -> str:
    """Includes are relative to the shaders root unless they start with ./ or ../."""
    if target.startswith("./") or target.startswith("../"):
        return str((Path(current).parent / target).as_posix()).replace("/./", "/")
    return target


def user_shader_reader(path: Path):
    """A ``read`` function for a user's shader file: includes resolve next to it."""
    base = Path(path).parent

    def read(name: str) -> str:
        candidate = Path(name) if Path(name).is_absolute() else base / name
        if name == str(path):
            candidate = Path(path)
        return candidate.read_text(encoding="utf-8")

    return read


_MESA_MSG = re.compile(r"^\s*(\d+):(\d+)\((\d+)\):\s*(.*)$")
_NVIDIA_MSG = re.compile(r"^\s*(\d+)\((\d+)\)\s*:\s*(.*)$")


def map_driver_log(log: str, source: AssembledSource) -> list[str]:
    """Rewrite a driver's compile log into ``file:line: message`` lines.

    Understands Mesa's ``0:12(5): error: ...`` and NVIDIA's ``0(12) : error C1008: ...``.
    Lines in neither form are kept as they are.
    """
    mapped = []
    for raw in log.splitlines():
        raw = raw.strip()
        if not raw:
            continue
        m = _MESA_MSG.match(raw)
        if m:
            name, line = source.locate(int(m.group(2)))
            mapped.append(f"{name}:{line}: {m.group(4)}")
            continue
        m = _NVIDIA_MSG.match(raw)
        if m:
            name, line = source.locate(int(m.group(2)))
            mapped.append(f"{name}:{line}: {m.group(3)}")
            continue
        mapped.append(raw)
    return mapped
