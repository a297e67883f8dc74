"""The runner that executes the docs' examples (tests/doc_examples.py): it runs what it
should, in order and in one namespace, and fails where an example fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.doc_examples import bumpkit_shim, code_blocks, run_page, runnable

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
