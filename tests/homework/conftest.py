"""Fixtures of the homework tests: a starting folder made once, shader texts, frames."""

from __future__ import annotations

from pathlib import Path

import pytest

from bumpkit.homework.starter import ANSWER_FILE, template_text


@pytest.fixture(scope="session")
def starter_dir(tmp_path_factory) -> Path:
    """``bumpkit homework init`` output, shared read-only by the tests."""
    from bumpkit.homework import init_folder

    folder = tmp_path_factory.mktemp("starter")
    init_folder(folder)
    return folder


@pytest.fixture
def shipped_frag() -> str:
    return template_text("ggsample09.frag")


@pytest.fixture
def answer_frag() -> str:
    return template_text(ANSWER_FILE)


@pytest.fixture
def vert_file(tmp_path) -> Path:
    path = tmp_path / "ggsample09.vert"
    path.write_text(template_text("ggsample09.vert"))
    return path


FLAT = "vec3 nn = vec3(0.0, 0.0, 1.0);"
"""The line of the shipped fragment shader the homework replaces."""


def with_normal(fragment: str, line: str) -> str:
    """The shipped fragment shader with its flat-normal line replaced by ``line``."""
    assert FLAT in fragment
    return fragment.replace(FLAT, line)
