"""Where an optional dependency can be installed at all: some decoders are published as
wheels for a few platforms only (no source distribution), so ``pip install
'bumpkit[EXTRA]'`` cannot help elsewhere, and one ships a build that needs a CPU feature.

:data:`WHEELS` is the one table: pyproject.toml's environment markers on those extras say
the same (tests/test_packaging.py compares them), and :func:`bumpkit.errors.require_extra`
asks :func:`why_not_here` before it suggests the install command.
"""

from __future__ import annotations

import platform
import sys
from dataclasses import dataclass
from pathlib import Path

from bumpkit.i18n import N_, Text


@dataclass(frozen=True)
class Wheels:
    """The (sys.platform, platform.machine()) pairs a module has wheels for, and the CPU
    flag (as /proc/cpuinfo names it) its only compiled build needs, if any."""

    platforms: tuple[tuple[str, str], ...]
    cpu_flag: str | None = None


_X86_64 = (("linux", "x86_64"), ("win32", "AMD64"))

WHEELS: dict[str, Wheels] = {
    "almeshopt": Wheels(_X86_64, cpu_flag="avx2"),  # its one build is almeshopt_avx2
    "alktx2": Wheels(_X86_64),
}
"""Modules with wheels for a few platforms only, by import name."""

PLATFORM_NAMES = {"linux": "Linux", "win32": "Windows", "darwin": "macOS"}


def why_not_here(module: str, *, system: str | None = None, machine: str | None = None,
                 cpu_flags: frozenset[str] | None = None) -> Text | None:
    """None where ``module`` can be installed and run on this machine, else the reason in
    words (this platform has no wheel; this CPU lacks the flag its build needs).
    ``system``, ``machine``, ``cpu_flags``: this machine's unless given."""
    wheels = WHEELS.get(module)
    if wheels is None:
        return None
    system = sys.platform if system is None else system
    machine = platform.machine() if machine is None else machine
    if (system, machine) not in wheels.platforms:
        where = ", ".join(f"{PLATFORM_NAMES.get(s, s)} {m}" for s, m in wheels.platforms)
        return Text(N_("{module} has wheels only for {where}, not {system} {machine}"), module=module, where=where,
                    system=PLATFORM_NAMES.get(system, system), machine=machine)
    flags = _cpu_flags() if cpu_flags is None else cpu_flags
    if wheels.cpu_flag and flags is not None and wheels.cpu_flag not in flags:
        return Text(N_("{module}'s build needs a CPU with {flag}, which this one lacks"), module=module,
                    flag=wheels.cpu_flag.upper())
    return None


def _cpu_flags() -> frozenset[str] | None:
    """The CPU's feature flags from /proc/cpuinfo (Linux), None where they cannot be read."""
    try:
        text = Path("/proc/cpuinfo").read_text(encoding="ascii", errors="replace")
    except OSError:
        return None
    for line in text.splitlines():
        name, _, value = line.partition(":")
        if name.strip() == "flags":
            return frozenset(value.split())
    return None
