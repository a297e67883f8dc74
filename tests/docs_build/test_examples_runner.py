"""The runner that executes the docs' examples (tests/doc_examples.py): it runs what it
should, in order and in one namespace, and fails where an example fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.doc_examples import Skip, bumpkit_shim, claims, code_blocks, indented_blocks, recipe_problems, run_page, runnable

ROOT = Path(__file__).resolve().parents[2]

PAGE = """# A page

```python
x = 2
```

Some text.

```console
$ not run
```

1. In a list:

    ```sh
    echo "$((3 * 4))" > twelve.txt
    ```

```python
assert x == 2 and open("twelve.txt").read() == "12\\n"
y = x + 1
```
"""


def test_blocks_and_languages():
    blocks = code_blocks(PAGE)
    assert [b.language for b in blocks] == ["python", "console", "sh", "python"]
    assert [b.language for b in runnable(PAGE)] == ["python", "sh", "python"]
    assert blocks[2].code == 'echo "$((3 * 4))" > twelve.txt\n'  # the list's indentation removed
    assert blocks[0].line == 3


def test_a_page_runs_in_order_in_its_folder(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(PAGE, encoding="utf-8")
    folder = tmp_path / "work"
    folder.mkdir()
    run_page(page, folder, bumpkit_shim(tmp_path / "bin", ROOT / "src"))
    assert (folder / "twelve.txt").read_text() == "12\n"


@pytest.mark.parametrize("block, message", [
    ("```python\nassert 1 == 2\n```\n", "python block at line 1 failed"),
    ("```sh\ntrue\nfalse\necho never\n```\n", "sh block at line 1 exited with status 1"),
    ("```sh\nbumpkit no-such-command\n```\n", "exited with status 2"),
])
def test_a_failing_example_fails(tmp_path, block, message):
    page = tmp_path / "page.md"
    page.write_text(block, encoding="utf-8")
    with pytest.raises(AssertionError, match=message):
        run_page(page, tmp_path, bumpkit_shim(tmp_path / "bin", ROOT / "src"))


def test_an_unclosed_block_is_an_error():
    with pytest.raises(ValueError, match="never closed"):
        code_blocks("```python\nx = 1\n")


def test_the_shim_runs_this_checkout(tmp_path):
    import subprocess
    import sys

    env = bumpkit_shim(tmp_path / "bin", ROOT / "src")
    done = subprocess.run(["sh", "-c", "bumpkit --help"], env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "usage: bumpkit" in done.stdout
    where = subprocess.run([sys.executable, "-c", "import bumpkit; print(bumpkit.__file__)"], env=env, capture_output=True,
                           text=True, timeout=60)
    assert Path(where.stdout.strip()).resolve().parent == (ROOT / "src" / "bumpkit").resolve()


# --- claims and the recipe check ---------------------------------------------------------

CLAIMED = """# Claims

```sh
echo 12 > twelve.txt
echo done
```
<!-- claim: holds twelve.txt "12" -->

```text
done
```
<!-- claim: printed-above -->
"""


def _holds(context, name, text):
    value = (context.folder / name).read_text().strip()
    assert value == text, f"{name} holds {value!r}"
    return f"{name} holds {value!r}"


def _printed_above(context):
    assert context.shown.strip() in context.output, context.output
    return "shown"


CHECKS = {"holds": _holds, "printed-above": _printed_above}


def test_claims_are_read_in_page_order():
    found = claims(CLAIMED)
    assert [(c.check, c.args, c.line) for c in found] == [("holds", ("twelve.txt", "12"), 7), ("printed-above", (), 12)]
    assert str(found[0]) == "holds twelve.txt 12"
    assert claims("```text\n<!-- claim: inside a block is text -->\n```\n") == []


def test_claims_run_after_their_recipe(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(CLAIMED, encoding="utf-8")
    folder = tmp_path / "work"
    folder.mkdir()
    checked = run_page(page, folder, bumpkit_shim(tmp_path / "bin", ROOT / "src"), checks=CHECKS)
    assert [(c.claim.check, c.found) for c in checked] == [("holds", "twelve.txt holds '12'"), ("printed-above", "shown")]


@pytest.mark.parametrize("claim, message", [
    ('holds twelve.txt "13"', r"the claim at line 7 \(holds twelve.txt 13\) does not hold: twelve.txt holds '12'"),
    ("no-such-check", "no check is called 'no-such-check' \\(known: holds, printed-above\\)"),
    ("holds twelve.txt", r"the claim at line 7 \(holds twelve.txt\) could not be checked: TypeError"),
])
def test_a_claim_that_does_not_hold_fails_the_page(tmp_path, claim, message):
    page = tmp_path / "page.md"
    page.write_text(CLAIMED.replace('holds twelve.txt "12"', claim), encoding="utf-8")
    with pytest.raises(AssertionError, match=message):
        run_page(page, tmp_path, bumpkit_shim(tmp_path / "bin", ROOT / "src"), checks=CHECKS)


@pytest.mark.parametrize("page, problem", [
    ("```console\n$ bumpkit render -o x.png\n```\n", "p.md:1: a console block that looks like a recipe but does not run"),
    ("```text\nbumpkit bake normal h.png -o n.png\n```\n", "p.md:1: a text block that looks like a recipe"),
    ("```bash\necho hi\n```\n", "p.md:1: a bash block: a language that is neither run"),
    ("```Python\nx = 1\n```\n", None),  # the info string is read in lower case: it runs
    ("```sh\necho hi\n```\n\nIt prints:\n\n```text\nhi\n```\n", "p.md:7: a text block shows the output of the recipe"),
    ("```sh\necho hi\n```\n\n```text\nhi\n```\n<!-- claim: prints hi -->\n", None),
    ("```glsl\nfc = vec4(1.0);\n```\n\n```text\nn = 2 t - 1\n```\n", None),
    ("```toml\npreset = \"phong\"\n```\n", "p.md:1: a toml block is a file a reader would save, and no claim"),
    ("```toml\npreset = \"phong\"\n```\n<!-- claim: scene-file-above --preset phong -->\n", None),
])
def test_recipes_that_do_not_run_are_found(page, problem):
    found = recipe_problems("p.md", page, [])
    if problem is None:
        assert found == []
    else:
        assert len(found) == 1 and found[0].startswith(problem), found


def test_a_skip_excuses_one_block_by_its_first_line():
    page = "```console\n$ make site\n```\n\n```console\n$ bumpkit view\n```\n"
    skips = [Skip("p.md", "$ make site", "writes the site into the repository")]
    assert recipe_problems("p.md", page, skips) == [
        "p.md:5: a console block that looks like a recipe but does not run (make it sh or python, or add a reasoned skip)"]
    assert recipe_problems("q.md", page, skips)[0].startswith("q.md:1:")


def test_indented_commands_must_run_too():
    page = ("# A\n\nSynopsis:\n\n    bumpkit bake normal HEIGHT -o OUT [--clamp]\n    bumpkit render ... --size WxH\n\n"
            "For example:\n\n    bumpkit render --preset phong -o phong.png\n    X=1 bumpkit info\n\n"
            "* a list item\n\n    continued, with bumpkit render -o x.png in it\n\n"
            "```text\nbefore\n\n    indented inside a fence\n```\n")
    blocks = indented_blocks(page)
    assert [(b.line, b.code.splitlines()[0]) for b in blocks] == [
        (5, "bumpkit bake normal HEIGHT -o OUT [--clamp]"), (10, "bumpkit render --preset phong -o phong.png")]
    assert recipe_problems("p.md", page, []) == [
        "p.md:10: an indented block with a command that does not run (make it a fenced sh block, or add a reasoned skip)"]
    assert recipe_problems("p.md", page, [Skip("p.md", "bumpkit render --preset phong -o phong.png", "a reason")]) == []
