"""Which lines of a shader the GLSL preprocessor will compile, as far as the injector can
tell from the defines it writes after ``#version`` (:mod:`bumpkit.gl.shader_source` pastes
an include only where it is compiled, and once).

The rule: a condition is decided when every macro it names has the value the define block
gave it (present or not), i.e. no file read so far ``#define``s or ``#undef``s it; an
undefined name counts 0, as in C. Anything else (a macro a chunk defines, a float, a
function-like macro) is undecided, and the driver decides it as before.
"""

from __future__ import annotations

import re
from typing import Mapping

_DIRECTIVE = re.compile(r"^\s*#\s*(ifdef|ifndef|if|elif|else|endif|define|undef)\b(.*)$")
_TOKEN = re.compile(r"\s*(defined|[A-Za-z_]\w*|\d+[uU]?|&&|\|\||==|!=|<=|>=|[()!<>])")


class Unknown(Exception):
    """The injector cannot decide this condition: the driver will."""


class Branches:
    """Which lines the GLSL preprocessor will compile, as far as the injector can tell.

    Fed every preprocessor line in the order the program is assembled (:meth:`directive`),
    with :meth:`enter` and :meth:`leave` around each pasted file. Each open
    ``#if``/``#ifdef``/``#ifndef`` keeps ``[state, taken, unknown]``: state True
    (compiled), False (skipped) or None (cannot tell); ``taken`` when an earlier branch of
    it was surely compiled, ``unknown`` when one may have been. A ``#define`` or ``#undef``
    anywhere, in a skipped branch too, makes its name undecided from then on (conservative).
    """

    def __init__(self, defines: Mapping[str, object]):
        self.defines = defines
        self.touched: set[str] = set()
        self.frames: list[list] = []
        self.marks: list[tuple[int, bool | None]] = []  # per open file: (depth, state it was included in)

    def enter(self, compiled: bool | None) -> None:
        """A file starts, included where ``compiled`` (see :meth:`compiled`)."""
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
        """Follow one line that starts with ``#`` (others than conditionals and (un)defines are ignored)."""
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
                return bool(Condition(expression, self).value())
            return self.is_defined(expression.split()[0] if expression else "") == (kind == "ifdef")
        except (Unknown, IndexError, ValueError):
            return None

    def is_defined(self, name: str) -> bool:
        if name in self.touched or not name:
            raise Unknown(name)
        return name in self.defines

    def macro_value(self, name: str) -> int:
        if not self.is_defined(name):
            return 0
        value = self.defines[name]
        if value is True or value is None:
            return 1
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise Unknown(name)


class Condition:
    """A ``#if`` expression over ``defined``, ``! && ||``, comparisons of integers and
    parentheses; anything else raises :class:`Unknown`."""

    _COMPARE = {"==": int.__eq__, "!=": int.__ne__, "<": int.__lt__, ">": int.__gt__, "<=": int.__le__,
                ">=": int.__ge__}

    def __init__(self, text: str, branches: Branches):
        self.tokens, self.branches, position = [], branches, 0
        while position < len(text):
            m = _TOKEN.match(text, position)
            if not m:
                if text[position:].strip():
                    raise Unknown(text)
                break
            self.tokens.append(m.group(1))
            position = m.end()
        self.tokens.append("")

    def value(self) -> int:
        result = self._or()
        if self.tokens[0]:
            raise Unknown(self.tokens[0])
        return result

    def _take(self, token: str | None = None) -> str:
        if token is not None and self.tokens[0] != token:
            raise Unknown(self.tokens[0])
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
            return int(self.branches.is_defined(name))
        if token[:1].isdigit():
            return int(token.rstrip("uU"))
        if token[:1].isalpha() or token[:1] == "_":
            return self.branches.macro_value(token)
        raise Unknown(token)
