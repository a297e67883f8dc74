"""How long the student's frames take against the answer's, and the hint for a slow one.

llvmpipe ends every shader loop after 65535 rounds (``docs/reference/homework.md``), so a
loop that never ends on a GPU, and would hang it, still gives the right picture here,
only slowly. The check therefore times each frame of the student's and of the answer's,
drawn the same way (a draw and its read-back, in the same process, at the same size),
and compares the least of each side's times:

    ratio = min(student's frame seconds) / min(answer's frame seconds)

The least, not the mean: a frame slowed by another process on a busy machine, or by the
driver compiling the program on its first draw, does not count against the student. A
ratio above :attr:`~bumpkit.homework.compare.Thresholds.max_time_ratio` fails the check.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TypeVar

from bumpkit.homework.diagnostics import StudentSource, code_only
from bumpkit.homework.hints import Hint
from bumpkit.i18n import N_, Text

TOO_SLOW = "too-slow"
"""The ``mistake`` of the hint for a frame too slow against the answer's."""

_LOOP = re.compile(r"\b(while|for)\s*\(")
T = TypeVar("T")


def timed(draw: Callable[[], T]) -> tuple[T, float]:
    """``draw()``'s result and the wall-clock seconds it took."""
    start = time.perf_counter()
    result = draw()
    return result, time.perf_counter() - start


@dataclass(frozen=True)
class FrameSpeed:
    """The seconds of each frame of the student's and of the answer's (see the module notes)."""

    seconds: tuple[float, ...]
    answer_seconds: tuple[float, ...]

    @property
    def ratio(self) -> float:
        return min(self.seconds) / max(min(self.answer_seconds), 1e-9)

    def too_slow(self, max_ratio: float) -> bool:
        return self.ratio > max_ratio

    def shown(self) -> str:
        """The ratio as the hint writes it: ``402x``, ``8.1x``."""
        return f"{self.ratio:.0f}x" if self.ratio >= 10 else f"{self.ratio:.1f}x"


def loops(source: StudentSource) -> list[tuple[int, str]]:
    """(line, text) of each ``while``/``for`` loop in a file, comments left out."""
    code = code_only(source.text).split("\n")
    return [(number, source.line(number).strip()) for number, line in enumerate(code, start=1) if _LOOP.search(line)]


def too_slow_hint(speed: FrameSpeed, sources: Mapping[str, StudentSource] | None, decode: str) -> Hint:
    """The hint for a frame :meth:`FrameSpeed.too_slow`; names the fragment shader's loops
    when ``sources`` are known; ``decode`` is the homework's normal line (the fix)."""
    found = loops(sources["fragment_shader"]) if sources else []
    if found:
        line, text = found[0]
        more = Text(N_(" (and {count} more)"), count=len(found) - 1) if len(found) > 1 else ""
        step = Text(N_("the loop at {file}:{line} (`{code}`){more}: on a GPU it goes round until its condition is "
                       "false, and if nothing in it makes the condition false it never ends and hangs the GPU; "
                       "llvmpipe stops every loop after 65535 rounds, which is why the picture can still look right "
                       "here"), file=sources["fragment_shader"].path.name, line=line, code=text, more=more)
    else:
        step = Text(N_("no while or for loop in the fragment shader: then each pixel does far more work than the "
                       "homework needs (many texture() reads, or a long chain of pow() and normalize())"))
    fix = Text(N_("give every loop a fixed largest number of rounds, e.g. for (int i = 0; i < 16 && k > 0.0; ++i) "
                  "{{ ... }}; the homework needs no loop at all: {decode}"), decode=decode)
    return Hint(TOO_SLOW, (Text(N_("your shader takes {ratio} the answer's time: a loop that may never end on a GPU"),
                                ratio=speed.shown()), step, fix))
