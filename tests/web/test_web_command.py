"""``bumpkit web``: -o writes the site (the presets asked for, the others' reasons said),
--serve serves it on 127.0.0.1, and a wrong invocation is one line naming the option."""

from __future__ import annotations

import json
import subprocess
import sys
import time
import urllib.request

import pytest

from bumpkit.cli import main
from bumpkit.web.blobs import read_json


def test_web_writes_the_site_of_the_presets_asked_for(tmp_path, capsys):
    out = tmp_path / "site"
    assert main(["web", "-o", str(out), "--presets", "phong,bump-vs-displacement"]) == 0
    said = capsys.readouterr().out
    assert "1 presets drawn in the browser, 1 not" in said and "not drawn: bump-vs-displacement: WebGL2 has no" in said
    index = json.loads((out / "site.json").read_text())
    assert list(index["presets"]) == ["phong"] and index["default_preset"] == "phong"
    frame = read_json(out, index["presets"]["phong"]["frame"])
    last = frame["draws"][-1]
    assert last["main"] and last["program"]["fragment"].startswith("#version 300 es\n")
    assert all((out / d["file"]).is_file() for d in last["samplers"]["color"]["levels"])
    assert (out / "playground.html").is_file() and (out / "playground.js").is_file()


@pytest.mark.parametrize("argv, words", [
    (["web"], "bumpkit: give -o DIR (write the site) or --serve (serve it), or both"),
    (["web", "-o", "x", "--port", "9"], "bumpkit: --port 9: applies to --serve (the port of the server)"),
    (["web", "-o", "x", "--open"], "bumpkit: --open: applies to --serve"),
    (["web", "-o", "x.png"], "bumpkit: x.png: -o writes a folder, not '.png'"),
])
def test_a_wrong_invocation_is_one_line(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) in (1, 2)
    err = capsys.readouterr().err
    assert err.startswith(words) and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("argv, words", [
    (["web", "--serve", "--port", "99999"], "argument --port: port 99999: must be a whole number in 0..65535"),
    (["web", "--presets", "nope", "-o", "x"], "argument --presets: unknown preset 'nope'"),
])
def test_a_bad_value_is_a_usage_error(argv, words, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2 and words in capsys.readouterr().err


def test_serve_answers_on_localhost_and_stops(tmp_path):
    """The server of ``--serve --port 0`` hands out the playground, then stops on SIGINT
    (Ctrl-C; SIGTERM where this process ignores SIGINT, as under nohup: the server inherits
    the ignore and keeps it, as it should), leaving no temporary folder behind (bounded: 60 s
    for the site, 10 s for the stop)."""
    import os
    import signal

    stop = signal.SIGTERM if signal.getsignal(signal.SIGINT) is signal.SIG_IGN else signal.SIGINT

    env = {**os.environ, "TMPDIR": str(tmp_path)}
    process = subprocess.Popen([sys.executable, "-m", "bumpkit", "web", "--serve", "--port", "0", "--presets", "phong"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + 60
        line = ""
        while "serving" not in line and time.monotonic() < deadline:
            line = process.stdout.readline()
        url = line.split()[1]
        assert url.startswith("http://127.0.0.1:") and url.endswith("/playground.html")
        with urllib.request.urlopen(url, timeout=10) as answer:
            assert answer.status == 200 and b"playground.js" in answer.read()
        with urllib.request.urlopen(url.replace("playground.html", "playground.js"), timeout=10) as answer:
            assert answer.headers["Content-Type"].startswith("text/javascript")
    finally:
        process.send_signal(stop)
        process.wait(timeout=10)
    assert not list(tmp_path.glob("bumpkit-web-*"))


def test_a_port_in_use_is_one_line_naming_the_port(capsys):
    import socket

    with socket.socket() as held:
        held.bind(("127.0.0.1", 0))
        held.listen()
        port = held.getsockname()[1]
        assert main(["web", "--serve", "--port", str(port), "--presets", "phong"]) == 3
    err = capsys.readouterr().err
    assert err.startswith(f"bumpkit: --port {port}: cannot serve there: address already in use") and err.count("\n") == 1


def test_every_page_file_is_package_data_and_copied():
    """A wheel carries the pages (pyproject's package-data), and write_site copies each."""
    import tomllib
    from pathlib import Path

    from bumpkit.web.site_writer import PAGE_FILES

    root = Path(__file__).resolve().parents[2]
    patterns = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["bumpkit"]
    package = root / "src" / "bumpkit"
    covered = {p for pattern in patterns for p in package.glob(pattern)}
    pages = set((package / "web" / "pages").iterdir())
    assert pages <= covered
    assert sorted(p.name for p in pages) == sorted(PAGE_FILES)


def test_a_site_that_fails_half_way_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    """The site is made in a stage beside the folder and moved in at the end: a failure
    after the first preset's frame (a full disk, Ctrl-C) changes nothing in the folder
    and leaves no stage behind."""
    from bumpkit.web import scene_data, site_writer

    out = tmp_path / "site"
    site_writer.write_site(out, ["phong"])
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    real, calls = scene_data.frame_data, []

    def fail_on_the_second(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real(*args, **kwargs)

    monkeypatch.setattr(scene_data, "frame_data", fail_on_the_second)
    with pytest.raises(OSError):
        site_writer.write_site(out, ["ggsample09", "decal"])
    assert len(calls) == 2
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["site"]
