"""The memory budget: what one input may cost, checked before it is decoded or allocated.

Every reader estimates the memory an input will need from what its header says (an
image's width x height x bytes per pixel x copies; a glTF accessor's count x element
size; an OBJ file's statements as they are read) and refuses, with one line, an input
that would need more than the budget:

* ``BUMPKIT_MAX_MEMORY``: bytes, or a number with a ``K``, ``M``, ``G`` or ``T`` suffix
  (powers of 1024; ``4G``, ``512M``, ``1.5G``, ``8GiB``);
* otherwise half of the memory the machine has available (``MemAvailable`` in
  ``/proc/meminfo``; elsewhere the free physical pages ``os.sysconf`` reports);
* otherwise :data:`FALLBACK_BUDGET`.

The budget is read at each check (available memory changes while bumpkit runs). Inputs
that pass are processed in place or in row blocks (:func:`row_blocks`), so that no
conversion holds more than a small block beyond its source and its result.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

ENV_VARIABLE = "BUMPKIT_MAX_MEMORY"
FALLBACK_BUDGET = 4 << 30
"""The budget where neither the variable nor the machine says more: 4 GiB."""

_UNITS = {"": 0, "k": 10, "m": 20, "g": 30, "t": 40}
_SIZE = re.compile(r"^\s*(\d+(?:\.\d*)?|\.\d+)\s*([kmgt]?)(?:i?b)?\s*$", re.IGNORECASE)
_BLOCK_BYTES = 8 << 20
_MIN_BLOCK_BYTES = 64 << 10


def _one_line(text: str) -> str:
    # as bumpkit.io._text.one_line; bumpkit.io imports this module, not the reverse
    return text.replace("\r", "\\r").replace("\n", "\\n")


def parse_size(text: str) -> int:
    """Bytes from ``"4096"``, ``"512K"``, ``"1.5G"``, ``"8GiB"`` (suffixes are powers of 1024).

    Raises
    ------
    ValueError
        Not such a size, or not positive.
    """
    match = _SIZE.match(text)
    if match is None:
        raise ValueError(f"{text!r} is not a size")
    value = int(float(match.group(1)) * (1 << _UNITS[match.group(2).lower()]))
    if value <= 0:
        raise ValueError(f"{text!r} is not a positive size")
    return value


def available_memory() -> int | None:
    """Bytes the machine can still give, or None where it does not say."""
    try:
        with open("/proc/meminfo", encoding="ascii") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None


def memory_budget() -> tuple[int, str]:
    """(bytes one input may cost, where that figure comes from, for messages).

    Raises
    ------
    InputError
        ``BUMPKIT_MAX_MEMORY`` is set to something that is not a size.
    """
    text = os.environ.get(ENV_VARIABLE)
    if text is not None and text.strip():
        try:
            return parse_size(text), Text(N_("set by {variable}"), variable=ENV_VARIABLE)
        except ValueError:
            raise InputError(Text(N_("{variable}={text} is not a memory size (give bytes, or a number with K, M, G "
                                     "or T, e.g. 4G)"), variable=ENV_VARIABLE, text=_one_line(repr(text)))) from None
    available = available_memory()
    if available:
        return available // 2, Text(N_("half the available memory; set {variable} to change it"), variable=ENV_VARIABLE)
    return FALLBACK_BUDGET, Text(N_("the default; set {variable} to change it"), variable=ENV_VARIABLE)


def format_bytes(count: int) -> str:
    """``"512 bytes"``, ``"3.0 KiB"``, ``"8.0 GiB"``: powers of 1024, one decimal."""
    if count < 1024:
        return f"{count} bytes"
    value = float(count)
    for unit in ("KiB", "MiB", "GiB", "TiB", "PiB"):
        value /= 1024.0
        if value < 1024.0 or unit == "PiB":
            return f"{value:.1f} {unit}"
    raise AssertionError("unreachable")


def check_memory(source, need: int, what: str) -> None:
    """Refuse ``source`` (a path, or None) when ``what`` would need more than the budget.

    The message is one line: ``"<source>: <what> would need 8.0 GiB of memory, more than
    the budget of 2.0 GiB (half the available memory; set BUMPKIT_MAX_MEMORY ...)"``.
    """
    budget, origin = memory_budget()
    if need > budget:
        where = f"{_one_line(os.fspath(source))}: " if source is not None else ""
        raise InputError(Text(N_("{where}{what} would need {need} of memory, more than the budget of {budget} "
                                 "({origin})"), where=where, what=what, need=format_bytes(need),
                              budget=format_bytes(budget), origin=origin))


def row_blocks(rows: int, row_bytes: int) -> Iterator[slice]:
    """Slices of ``range(rows)`` whose rows hold about 1/64 of the whole (``row_bytes``
    each), between 64 KiB and 8 MiB: a conversion done block by block needs its
    source, its result and one block's temporaries."""
    total = rows * max(row_bytes, 1)
    block = min(_BLOCK_BYTES, max(_MIN_BLOCK_BYTES, total // 64))
    step = max(1, block // max(row_bytes, 1))
    for start in range(0, rows, step):
        yield slice(start, min(rows, start + step))
