"""bumpkit.interrupts in this process: signals become Interrupted once, ignored signals
stay ignored, deferred blocks are never split, and atomic_output's clean-up and report."""

from __future__ import annotations

import os
import signal

import pytest

from bumpkit import interrupts
from bumpkit.errors import Interrupted
from bumpkit.io import atomic_output

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGHUP"), reason="POSIX signals")


@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_a_signal_raises_interrupted_and_the_old_handler_comes_back(signum, status):
    # a test run under nohup or in a shell's background inherits an ignore, which bumpkit
    # keeps (test_an_inherited_ignore_is_kept): here the signal is handled as in a terminal
    inherited = signal.getsignal(signum)
    if inherited is signal.SIG_IGN:
        signal.signal(signum, signal.default_int_handler if signum == signal.SIGINT else signal.SIG_DFL)
    try:
        before = signal.getsignal(signum)
        with pytest.raises(Interrupted) as caught, interrupts.handled():
            signal.raise_signal(signum)
            pytest.fail("the signal must raise at once")
        assert (caught.value.signum, caught.value.exit_code) == (signum, status)
        assert str(caught.value) == f"interrupted by {signal.Signals(signum).name}"
        assert signal.getsignal(signum) is before
    finally:
        signal.signal(signum, inherited)


def test_only_the_first_signal_raises_so_cleaning_up_is_not_cut_short():
    cleaned = []
    with interrupts.handled():
        try:
            signal.raise_signal(signal.SIGTERM)
        except Interrupted:
            signal.raise_signal(signal.SIGINT)  # a second one, while cleaning up
            cleaned.append(True)
    assert cleaned == [True]


def test_an_inherited_ignore_is_kept(monkeypatch):
    previous = signal.signal(signal.SIGHUP, signal.SIG_IGN)  # as under nohup
    try:
        with interrupts.handled():
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
            signal.raise_signal(signal.SIGHUP)
    finally:
        signal.signal(signal.SIGHUP, previous)


def test_a_deferred_block_runs_to_its_end_then_the_signal_raises():
    steps = []
    with pytest.raises(Interrupted) as caught, interrupts.handled():
        with interrupts.deferred():
            steps.append("before")
            signal.raise_signal(signal.SIGTERM)
            steps.append("after")
        steps.append("past the block")
    assert steps == ["before", "after"]
    assert caught.value.signum == signal.SIGTERM


def test_interrupted_inside_a_write_removes_the_temporary_file_and_names_the_output(tmp_path):
    target = tmp_path / "out.png"
    with pytest.raises(Interrupted) as caught, interrupts.handled(), atomic_output(target) as temp:
        temp.write_bytes(b"half")
        signal.raise_signal(signal.SIGTERM)
    assert list(tmp_path.iterdir()) == []
    assert str(caught.value) == f"interrupted by SIGTERM; {target} was not written"


def test_a_signal_during_the_rename_waits_for_it_and_the_file_is_whole(tmp_path, monkeypatch):
    real_replace = os.replace

    def replace_then_signal(src, dst):
        signal.raise_signal(signal.SIGTERM)  # arrives as the rename starts
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace_then_signal)
    target = tmp_path / "out.png"
    with pytest.raises(Interrupted) as caught, interrupts.handled():
        with atomic_output(target) as temp:
            temp.write_bytes(b"complete")
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]
    assert target.read_bytes() == b"complete"
    assert caught.value.unfinished is None  # the output was written: nothing to report
