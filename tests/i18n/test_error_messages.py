"""Every error a command can print is a message of the catalogue: a static check of the
syntax of every module the commands run (bumpkit.i18n.catalogues.ERROR_SOURCES), so that
a new ``raise InputError(f"...")`` anywhere below a command fails here before any user
meets it in English under BUMPKIT_LANG=ja."""

from __future__ import annotations

import argparse
import ast
import importlib
import re

from bumpkit import errors
from bumpkit.errors import BumpkitError
from bumpkit.i18n import catalogues

MAKERS = ("Text", "tr", "message", "said", "shown")
"""A message: ``Text(...)``/``tr(...)``, an error's own message raised again
(``message(err)``, ``said(err)``), ``shown(Text(...))``, or a name (a message made before)."""
TRANSLATED_NOW = ("tr", "said", "shown")
"""What argparse's own errors take: argparse keeps ``str()`` of its type errors, so a
:class:`~bumpkit.i18n.Text` would be English there; it is translated when raised."""
ARGPARSE_ERRORS = (argparse.ArgumentTypeError, argparse.ArgumentError)


def _is_message(node, makers=MAKERS) -> bool:
    return (isinstance(node, ast.Name) or (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in makers) or isinstance(node, ast.IfExp)
            and _is_message(node.body, makers) and _is_message(node.orelse, makers))


QUOTED = ("diagnostics_from_log", "os_reason", "describe")
"""Another program's own words, quoted as they are: the GLSL compiler's log, the system's
reason (``strerror``) and a library's exception described on one line."""


def _their_words(node, quoting: set[str]) -> bool:
    """``str(exc)`` or ``" ".join(str(exc).split())`` of an exception that is not bumpkit's
    (``quoting``: the names ``except ... as`` binds to one): a library's own words."""
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "join" and node.args:
        node = node.args[0].func.value if isinstance(node.args[0], ast.Call) and isinstance(
            node.args[0].func, ast.Attribute) and node.args[0].func.attr == "split" else node.args[0]
    return (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "str"
            and len(node.args) == 1 and isinstance(node.args[0], ast.Name) and node.args[0].id in quoting)


def _message_functions(tree) -> set[str]:
    """The module's functions whose every ``return`` is a message (one that makes the
    no-OpenGL line from its causes), found to a fixed point."""
    functions = {node.name: node for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}
    found: set[str] = set()
    while True:
        more = {name for name, fn in functions.items() if name not in found and (returns := [
            r.value for r in ast.walk(fn) if isinstance(r, ast.Return) and r.value is not None])
            and all(_is_message(r, (*MAKERS, *found)) and not isinstance(r, ast.Name) for r in returns)}
        if not more:
            return found
        found |= more


def unmarked_nodes(tree, module) -> list[ast.expr]:
    """The text of each error ``tree`` raises that is not a message: a bumpkit error
    (InputError, UsageError, a scene's NotApplicable ...) or argparse's type error, a
    document's ``.error()``, ``input_error``/``fail``/``_fail``/``cannot_write`` (a path, then the message), a model's
    note, a missing extra's ``what``, what would need the memory (``check_memory``), a
    parser's ``.error(...)``. A document's ``.error()``
    also takes a marked msgid and its fields (``N_("...")``); a function of the module that
    returns only messages makes one; a library's own words (:func:`_their_words`) and
    :data:`QUOTED` are quoted as they are."""

    def user_error(name: str) -> bool:
        kind = getattr(module, name, None) or getattr(errors, name, None) or getattr(argparse, name, None)
        return isinstance(kind, type) and issubclass(kind, (BumpkitError, *ARGPARSE_ERRORS))

    makers = (*MAKERS, *QUOTED, *_message_functions(tree))
    quoting = {handler.name for handler in ast.walk(tree) if isinstance(handler, ast.ExceptHandler) and handler.name
               and not (isinstance(handler.type, ast.Name) and user_error(handler.type.id))}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Return) and isinstance(node.value, ast.Call):
            node = ast.Raise(exc=node.value)  # a helper that makes the error: return InputError(...)
        call = node.exc if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) else node
        if not isinstance(call, ast.Call) or not call.args:
            continue
        func = call.func
        name = func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else ""
        maker = name.lstrip("_")  # a module's own _fail(path, line, message) too
        if isinstance(node, ast.Raise) and (maker in ("error", "input_error", "fail") or maker.startswith("cannot_")
                                            or user_error(name)):
            # a module's helper (a path, then the message) takes it last; a document's .error() first
            helper = (maker in ("input_error", "fail") or maker.startswith("cannot_")
                      or maker == "error" and isinstance(func, ast.Name))
            text = call.args[-1] if helper else call.args[0]
        elif name == "error" and isinstance(func, ast.Attribute) and "parser" in ast.unparse(func.value):
            text = call.args[0]  # parser.error(...): argparse's usage error, exit status 2
        elif name == "append" and (isinstance(func.value, ast.Attribute) and func.value.attr == "notes"
                                   or isinstance(func.value, ast.Name) and func.value.id == "notes"):
            text = call.args[0]
        elif name == "check_memory" and len(call.args) == 3:
            text = call.args[2]  # what would need the memory: a part of the refusal
        elif name == "require_extra" and len(call.args) == 3:
            text = call.args[2]
            if isinstance(text, ast.Constant) and str(text.value).startswith("bumpkit "):
                continue  # what needs the extra: a command line, as it is typed
        else:
            continue
        if _their_words(text, quoting):
            continue
        if name in ("ArgumentTypeError", "ArgumentError") and isinstance(text, ast.Call):
            if not _is_message(text, TRANSLATED_NOW):
                found.append(text)
        elif not _is_message(text, (*makers, *(("N_",) if name == "error" and isinstance(node, ast.Raise) else ()))):
            found.append(text)
    return found


def _unmarked(tree, module) -> list[tuple[int, str]]:
    return sorted((text.lineno, ast.unparse(text)[:80]) for text in unmarked_nodes(tree, module))


def _module(path):
    parts = path.relative_to(catalogues.PACKAGE).with_suffix("").parts
    return importlib.import_module("bumpkit." + ".".join(parts).removesuffix(".__init__"))


def test_every_error_of_every_command_is_a_message():
    """A message written as an f-string or a plain string stays English in every language:
    no module a command runs (ERROR_SOURCES) may raise one."""
    unmarked = []
    for path in catalogues.source_files(catalogues.ERROR_SOURCES):
        unmarked += [f"{path.relative_to(catalogues.PACKAGE)}:{line}: {text}"
                     for line, text in _unmarked(ast.parse(path.read_text(encoding="utf-8")), _module(path))]
    assert unmarked == []


def test_the_errors_checked_are_every_command_and_what_it_runs():
    """ERROR_SOURCES is the whole package but for what no command says to a user; and
    every one of them is a source of the catalogue (its messages are extracted)."""
    every = {p for p in catalogues.PACKAGE.rglob("*.py") if "__pycache__" not in p.parts}
    checked = set(catalogues.source_files(catalogues.ERROR_SOURCES))
    assert checked == every - set(catalogues.source_files(catalogues.NOT_SAID_TO_USERS))
    assert checked <= set(catalogues.source_files(catalogues.SOURCES))
    for command in ("bake", "_bake_batch", "compare", "tangents", "view", "explain", "bench", "web", "render"):
        assert catalogues.PACKAGE / "commands" / f"{command}.py" in checked
    assert {catalogues.PACKAGE / "gl" / "context.py", catalogues.PACKAGE / "mesh" / "mtl.py"} <= checked


def test_the_check_of_raised_messages_finds_an_f_string():
    import bumpkit.scenes.applies as module

    source = ('def f(doc, path, exc, parser):\n    raise doc.error(f"{path}: broken")\n    raise InputError(Text(N_("ok")))\n'
              '    raise input_error(path, "not a file")\n    raise NotApplicable(message(exc))\n'
              '    raise doc.error(N_("{n} accessors"), n=2)\n    raise NotApplicable(N_("not a Text"))\n'
              '    raise ArgumentTypeError(f"{path} is bad")\n    parser.error("no")\n'
              'def g(path):\n    try:\n        pass\n    except ValueError as exc:\n        raise InputError(str(exc))\n'
              '    except InputError as err:\n        raise InputError(str(err))\n    raise InputError(h())\n'
              'def h():\n    return Text(N_("ok"))\n'
              'def k(text):\n    raise ArgumentTypeError(Text(N_("{text} is bad"), text=text))\n'
              'def _fail(path, line, message):\n    return InputError(f"{path}:{line}: {message}")\n'
              'def m(path):\n    raise _fail(path, 3, "no name")\n')
    assert _unmarked(ast.parse(source), module) == [(2, "f'{path}: broken'"), (4, "'not a file'"),
                                                    (7, "N_('not a Text')"), (8, "f'{path} is bad'"), (9, "'no'"),
                                                    (16, "str(err)"), (21, "Text(N_('{text} is bad'), text=text)"),
                                                    (23, "f'{path}:{line}: {message}'"), (25, "'no name'")]


# --- every line a command prints is a message ---------------------------------------------

PRINTS = ("print", "_say", "add_task")
"""The calls a command says a line with (a progress bar's task too); ``description=`` of a
progress bar's update is one as well."""


def untranslated_lines(tree) -> list[tuple[int, str]]:
    """(line, text) of each line ``tree`` prints whose text is English written in place: a
    string or f-string with a word outside its fields (``f"wrote {path}"``); a line of data
    only (``f"  {path}"``, ``f"bumpkit: {said}"``) or a message (``tr(...)``) is none."""
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
        texts = [node.args[0]] if name in PRINTS and node.args else []
        texts += [k.value for k in node.keywords if k.arg == "description" and name == "update"]
        for text in texts:
            parts = [text.value] if isinstance(text, ast.Constant) and isinstance(text.value, str) else [
                v.value for v in text.values if isinstance(v, ast.Constant)] if isinstance(text, ast.JoinedStr) else []
            if any(re.search(r"[A-Za-z]{2,}", part.replace("bumpkit", "")) for part in parts):
                found.append((text.lineno, ast.unparse(text)[:80]))
    return sorted(found)


def test_every_line_a_command_prints_is_a_message():
    """Notes, progress lines and summaries of every command (COMMAND_SOURCES) are in the
    catalogue: none is an English string printed as it is."""
    found = []
    for path in catalogues.source_files(catalogues.COMMAND_SOURCES):
        found += [f"{path.relative_to(catalogues.PACKAGE)}:{line}: {text}"
                  for line, text in untranslated_lines(ast.parse(path.read_text(encoding="utf-8")))]
    assert found == []


def test_the_check_of_printed_lines_finds_english():
    source = ('print(f"wrote {path}")\nprint(f"  {path}")\nprint(tr("wrote {path}", path=p))\n'
              'bar.add_task("rendering turntable", total=3)\nbar.update(t, description=f"encoding {name}")\n'
              'print(f"bumpkit: {said}")\nsub.add_parser("x", description="help text")\n')
    assert untranslated_lines(ast.parse(source)) == [(1, "f'wrote {path}'"), (4, "'rendering turntable'"),
                                                     (5, "f'encoding {name}'")]
