"""Run the examples of a Markdown page the way a reader would, notebook style, and check
what the page claims about their results.

Fenced blocks marked ``python`` run in one namespace per page, in order; blocks marked
``sh`` run with ``sh -e`` (so every command must succeed), each starting in the page's
folder, with ``bumpkit`` on the PATH meaning this checkout's (``python -m bumpkit`` with
``src/`` first on the path). Other blocks (``console``, ``text``, ``glsl``, ``toml``...) are
shown, not run. Every page runs in a fresh temporary folder.

A page states what a recipe gives in an HTML comment after it, invisible on GitHub and on
the site::

    <!-- claim: mortar-below-bricks photo_normal.png -->

The first word names a check of :data:`tests.doc_claims.CHECKS`, the rest are its
arguments (split as a shell would). A claim runs after the last runnable block above it,
in the page's folder, and computes its verdict from what that recipe wrote (files, its
output, the notebook's namespace); a claim that does not hold fails the page like a
command that fails. :func:`recipe_problems` is the other half: every block that looks
like a recipe (a ``console`` block, ``$ `` or ``>>> `` prompts, a ``bumpkit ...`` line, an
unknown language) must be one that runs, and a shown block right after a run one (its
output) or a file to save (``toml``) must be checked by a claim right after it, unless a
reasoned skip entry says why not.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import subprocess
import sys
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

RUN = ("python", "sh")
SHOWN = ("text", "glsl", "toml", "json", "")
"""Languages shown as they are: output, formulas, shader lines, file contents, trees."""
FILES = ("toml",)
"""Shown languages whose blocks are files to save (scene files): each needs a claim."""
_OPEN = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>```+|~~~+)[ \t]*(?P<info>[^\s`]*)")
_CLAIM = re.compile(r"^[ \t]*<!--[ \t]*claim:(?P<text>.*?)-->[ \t]*$")
_COMMAND = re.compile(r"^\s*(\$ |>>> |([A-Z_]+=\S* )*bumpkit [a-z])")
_INDENTED = re.compile(r"^(    |\t)")
_LIST_ITEM = re.compile(r"^([*+-]|\d+[.)])\s")  # what follows it indented is the item's own text


@dataclass(frozen=True)
class Block:
    language: str
    code: str
    line: int  # of the opening fence, 1-based


@dataclass(frozen=True)
class Claim:
    check: str
    args: tuple[str, ...]
    line: int  # 1-based

    def __str__(self) -> str:
        return shlex.join((self.check, *self.args))


def page_items(markdown: str) -> list[Block | Claim]:
    """Every fenced block and every claim of a page, in page order."""
    items: list[Block | Claim] = []
    lines = markdown.splitlines()
    i = 0
    while i < len(lines):
        m = _OPEN.match(lines[i])
        if not m:
            c = _CLAIM.match(lines[i])
            if c:
                words = shlex.split(c.group("text"))
                if not words:
                    raise ValueError(f"line {i + 1}: a claim that names no check")
                items.append(Claim(words[0], tuple(words[1:]), i + 1))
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
        items.append(Block(language, "\n".join(body) + "\n", i + 1))
        i = j + 1
    return items


def code_blocks(markdown: str) -> list[Block]:
    """Every fenced block of a page, with its language (the info string's first word)."""
    return [b for b in page_items(markdown) if isinstance(b, Block)]


def claims(markdown: str) -> list[Claim]:
    return [c for c in page_items(markdown) if isinstance(c, Claim)]


def runnable(markdown: str) -> list[Block]:
    return [b for b in code_blocks(markdown) if b.language in RUN]


# --- which blocks must run ---------------------------------------------------------------


def indented_blocks(markdown: str) -> list[Block]:
    """Markdown's other code blocks: lines indented by four spaces after a blank line that
    follows unindented text other than a list item (outside fenced blocks), language
    ``indented``. They never run."""
    blocks, lines, fence, i = [], markdown.splitlines(), None, 0
    while i < len(lines):
        m = _OPEN.match(lines[i])
        if m and (fence is None or lines[i].strip().startswith(fence)):
            fence = m.group("fence") if fence is None else None
            i += 1
            continue
        before = next((lines[k] for k in range(i - 2, -1, -1) if lines[k].strip()), "")
        if (fence is None and _INDENTED.match(lines[i]) and lines[i].strip() and i and not lines[i - 1].strip()
                and not _INDENTED.match(before) and not before.startswith(" ") and not _LIST_ITEM.match(before)):
            j = i
            while j < len(lines) and (_INDENTED.match(lines[j]) or not lines[j].strip()):
                j += 1
            body = [line[4:] if line.startswith("    ") else line.lstrip("\t") for line in lines[i:j]]
            blocks.append(Block("indented", "\n".join(body).rstrip("\n") + "\n", i + 1))
            i = j
            continue
        i += 1
    return blocks


def _concrete(line: str) -> bool:
    """A command to type as it is, not a synopsis (``[--option]``, ``...``)."""
    return bool(_COMMAND.match(line)) and "[" not in line and "..." not in line


def looks_like_a_recipe(block: Block) -> bool:
    """A block a reader would type: a shell or Python session, or a ``bumpkit`` command."""
    return block.language in ("console", "shell-session", "pycon") or any(
        _COMMAND.match(line) for line in block.code.splitlines())


@dataclass(frozen=True)
class Skip:
    """A block that may stay unrun: the page, the block's first line, and why."""

    page: str  # relative to docs/
    first_line: str
    reason: str

    def matches(self, page: str, block: Block) -> bool:
        return page == self.page and block.code.splitlines()[:1] == [self.first_line]


def recipe_problems(page: str, markdown: str, skips: list[Skip]) -> list[str]:
    """What keeps a page's recipes from being tests: a fenced block that looks like a recipe
    but does not run, a block in a language neither run nor known to be shown, a recipe's
    shown output or a file to save that no claim checks, an indented block with a command
    to type as it is (not a synopsis). ``skips`` may excuse a block (by its first line)."""
    problems = []
    items = page_items(markdown)
    previous_block: Block | None = None
    for index, item in enumerate(items):
        if not isinstance(item, Block):
            continue
        block, after_run, previous_block = item, previous_block is not None and previous_block.language in RUN, item
        if block.language in RUN or any(s.matches(page, block) for s in skips):
            continue
        where = f"{page}:{block.line}: a {block.language or 'plain'} block"
        if block.language not in SHOWN and not looks_like_a_recipe(block):
            problems.append(f"{where}: a language that is neither run ({', '.join(RUN)}) nor shown "
                            f"({', '.join(repr(s) for s in SHOWN)})")
        elif looks_like_a_recipe(block):
            problems.append(f"{where} that looks like a recipe but does not run (make it sh or python, "
                            f"or add a reasoned skip)")
        elif after_run or block.language in FILES:
            following = items[index + 1:]
            until_next = following[:next((k for k, it in enumerate(following) if isinstance(it, Block)),
                                         len(following))]
            if not until_next:
                what = "is a file a reader would save" if block.language in FILES else \
                    "shows the output of the recipe above it"
                problems.append(f"{where} {what}, and no claim checks it")
    for block in indented_blocks(markdown):
        if any(_concrete(line) for line in block.code.splitlines()) and not any(s.matches(page, block) for s in skips):
            problems.append(f"{page}:{block.line}: an indented block with a command that does not run (make it a "
                            f"fenced sh block, or add a reasoned skip)")
    return problems


# --- running -----------------------------------------------------------------------------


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


@dataclass
class Context:
    """What a claim's check sees: the page's folder after the recipe above the claim."""

    page: Path
    folder: Path
    env: dict[str, str]
    namespace: dict
    output: str = ""  # what that recipe printed: stdout, then stderr
    shown: str | None = None  # the shown (unrun) block between that recipe and the claim, if any
    timeout: float = 120.0

    def path(self, name: str) -> Path:
        return self.folder / name

    def bumpkit(self, *args: str) -> subprocess.CompletedProcess:
        """Run this checkout's ``bumpkit`` in the page's folder; a failure fails the check."""
        done = subprocess.run(["bumpkit", *args], cwd=self.folder, env=self.env, capture_output=True, text=True,
                              timeout=self.timeout)
        assert done.returncode == 0, f"bumpkit {shlex.join(args)} exited with {done.returncode}:\n{done.stderr[-2000:]}"
        return done


@dataclass(frozen=True)
class Checked:
    claim: Claim
    found: str  # what the check measured, in words


Check = Callable[..., str]


def _checks() -> Mapping[str, Check]:
    from tests.doc_claims import CHECKS

    return CHECKS


def run_page(page: Path, folder: Path, env: dict[str, str], *, timeout: float = 120.0,
             checks: Mapping[str, Check] | None = None) -> list[Checked]:
    """Run the page's examples in ``folder`` and check its claims after them; raise
    AssertionError naming the block that failed or the claim that does not hold. Returns
    the claims checked, each with what its check found."""
    checks = _checks() if checks is None else checks
    namespace: dict = {"__name__": "__doc_example__"}
    context = Context(page, folder, env, namespace, timeout=timeout)  # claims before any recipe: the empty folder
    checked: list[Checked] = []
    for item in page_items(page.read_text(encoding="utf-8")):
        if isinstance(item, Claim):
            where = f"{page.name}, the claim at line {item.line} ({item})"
            if item.check not in checks:
                raise AssertionError(f"{where}: no check is called {item.check!r} "
                                     f"(known: {', '.join(sorted(checks))})")
            try:
                found = checks[item.check](context, *item.args)
            except AssertionError as exc:
                raise AssertionError(f"{where} does not hold: {exc}") from exc
            except Exception as exc:  # a claim the check cannot take (its arguments), or a broken check
                raise AssertionError(f"{where} could not be checked: {exc!r}\n{traceback.format_exc()}") from exc
            checked.append(Checked(item, found))
            continue
        block = item
        if block.language not in RUN:
            context.shown = block.code
            continue
        where = f"{page.name}, the {block.language} block at line {block.line}"
        if block.language == "python":
            printed = io.StringIO()
            with _inside(folder), contextlib.redirect_stdout(printed):
                try:
                    exec(compile(block.code, f"{page.name}:{block.line}", "exec"), namespace)
                except Exception as exc:  # the example's own failure, reported with its block
                    raise AssertionError(f"{where} failed:\n{block.code}\n{traceback.format_exc()}") from exc
            output = printed.getvalue()
        else:
            done = subprocess.run(["sh", "-e", "-c", block.code], cwd=folder, env=env, capture_output=True, text=True,
                                  timeout=timeout)
            if done.returncode != 0:
                raise AssertionError(f"{where} exited with status {done.returncode}:\n{block.code}\n"
                                     f"--- stdout\n{done.stdout[-3000:]}\n--- stderr\n{done.stderr[-3000:]}")
            output = done.stdout + done.stderr
        context = Context(page, folder, env, namespace, output=output, timeout=timeout)
    return checked


__all__ = ["FILES", "RUN", "SHOWN", "Block", "Check", "Checked", "Claim", "Context", "Skip", "bumpkit_shim", "claims",
           "code_blocks", "indented_blocks", "looks_like_a_recipe", "page_items", "recipe_problems", "run_page", "runnable"]
