"""Run the examples of a Markdown page the way a reader would, notebook style.

Fenced blocks marked ``python`` run in one namespace per page, in order; blocks marked
``sh`` run with ``sh -e`` (so every command must succeed), each starting in the page's
folder, with ``bumpkit`` on the PATH meaning this checkout's (``python -m bumpkit`` with
``src/`` first on the path). Other blocks (``console``, ``text``, ``glsl``, ``toml``...) are
shown, not run. Every page runs in a fresh temporary folder.
"""

from __future__ import annotations

import contextlib
import os
import re
import subprocess
import sys
import traceback
from dataclasses import dataclass
from pathlib import Path

RUN = ("python", "sh")
_OPEN = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>```+|~~~+)[ \t]*(?P<info>[^\s`]*)")


@dataclass(frozen=True)
class Block:
    language: str
    code: str
    line: int  # of the opening fence, 1-based


def code_blocks(markdown: str) -> list[Block]:
    """Every fenced block of a page, with its language (the info string's first word)."""
    blocks: list[Block] = []
    lines = markdown.splitlines()
    i = 0
    while i < len(lines):
        m = _OPEN.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, language = m.group("indent"), m.group("fence"), m.group("info").lower()
        body, j = [], i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            text = lines[j]
            body.append(text[len(indent):] if text.startswith(indent) else text.lstrip())
            j += 1
        if j == len(lines):
            raise ValueError(f"line {i + 1}: a code block that is never closed")
        blocks.append(Block(language, "\n".join(body) + "\n", i + 1))
        i = j + 1
    return blocks


def runnable(markdown: str) -> list[Block]:
    return [b for b in code_blocks(markdown) if b.language in RUN]


@contextlib.contextmanager
def _inside(folder: Path):
    before = Path.cwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(before)


def bumpkit_shim(folder: Path, source: Path) -> dict[str, str]:
    """An environment whose ``bumpkit`` is this checkout's (a script in ``folder``)."""
    folder.mkdir(parents=True, exist_ok=True)
    script = folder / "bumpkit"
    script.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m bumpkit "$@"\n', encoding="utf-8")
    script.chmod(0o755)
    env = dict(os.environ)
    env["PATH"] = f"{folder}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(source), env.get("PYTHONPATH", "")) if p)
    env.pop("BUMPKIT_VIEW", None)
    env["CI"] = "true"  # no viewer windows from examples
    return env


def run_page(page: Path, folder: Path, env: dict[str, str], *, timeout: float = 120.0) -> None:
    """Run the page's examples in ``folder``; raise AssertionError naming the block that failed."""
    namespace: dict = {"__name__": "__doc_example__"}
    for block in runnable(page.read_text(encoding="utf-8")):
        where = f"{page.name}, the {block.language} block at line {block.line}"
        if block.language == "python":
            with _inside(folder):
                try:
                    exec(compile(block.code, f"{page.name}:{block.line}", "exec"), namespace)
                except Exception as exc:  # the example's own failure, reported with its block
                    raise AssertionError(f"{where} failed:\n{block.code}\n{traceback.format_exc()}") from exc
        else:
            done = subprocess.run(["sh", "-e", "-c", block.code], cwd=folder, env=env, capture_output=True, text=True,
                                  timeout=timeout)
            if done.returncode != 0:
                raise AssertionError(f"{where} exited with status {done.returncode}:\n{block.code}\n"
                                     f"--- stdout\n{done.stdout[-3000:]}\n--- stderr\n{done.stderr[-3000:]}")


__all__ = ["Block", "RUN", "bumpkit_shim", "code_blocks", "run_page", "runnable"]
