"""``bumpkit bench --only model``'s whole-process section: the launcher's records, the
interleaving, the ratios from given samples, the one line without the peer, the picture's
PSNR against a stored reference, and one real run with a stand-in peer."""

import sys
from argparse import Namespace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpkit.bench import model_peer, peer_venv
from bumpkit.errors import BumpkitError
from bumpkit.bench.model_peer import (PeerPlan, Usage, find_models, parse_usage, picture_psnr, run_whole_process,
                                      schedule, summarise_model)

MB = 1_000_000


def test_parse_usage_reads_the_launchers_record():
    assert parse_usage("wall_s=1.250000 maxrss_kb=456789 status=0\n") == Usage(1.25, 456789 * 1024, 0)
    assert parse_usage("wall_s=0.5 maxrss_kb=10 status=-9").status == -9
    with pytest.raises(ValueError, match="not a child_usage record: 'wall=1'"):
        parse_usage("wall=1")


def _launch(tmp_path, code: str) -> Usage:
    record = tmp_path / "record"
    model_peer.measure([sys.executable, "-S", "-c", code], {}, record, "the child")
    return parse_usage(record.read_text())


def test_the_launcher_measures_the_child_not_the_parent(tmp_path):
    ballast = np.ones(40_000_000)  # 320 MB in this process: a forked child would report at least that
    ballast[::512] = 2.0
    small = _launch(tmp_path, "pass")
    big = _launch(tmp_path, "b = b'x' * 200_000_000")
    assert small.status == 0 and small.peak_bytes < 40 * MB
    assert 200 * MB < big.peak_bytes < 200 * MB + 40 * MB
    assert small.wall_s > 0 and ballast.sum() > 0


def test_a_failing_child_is_one_line_naming_it(tmp_path):
    with pytest.raises(BumpkitError, match=r"^the child failed: ValueError: no\.$"):
        _launch(tmp_path, "raise ValueError('no.')")


def test_schedule_warms_up_then_alternates_which_program_goes_first():
    order = schedule(["A", "B"], runs=2)
    assert order == [(0, "A", "bumpkit"), (0, "A", "pyrender"), (0, "B", "pyrender"), (0, "B", "bumpkit"),
                     (1, "A", "pyrender"), (1, "A", "bumpkit"), (1, "B", "bumpkit"), (1, "B", "pyrender"),
                     (2, "A", "bumpkit"), (2, "A", "pyrender"), (2, "B", "pyrender"), (2, "B", "bumpkit")]
    assert schedule(["A"], runs=1, programs=("bumpkit",)) == [(0, "A", "bumpkit"), (1, "A", "bumpkit")]


def test_ratios_and_targets_come_from_the_medians():
    bumpkit = [Usage(1.0, 500 * MB, 0), Usage(3.0, 300 * MB, 0), Usage(0.9, 400 * MB, 0)]
    pyrender = [Usage(2.0, 450 * MB, 0), Usage(2.2, 460 * MB, 0), Usage(1.9, 440 * MB, 0)]
    row = summarise_model("Duck", {"bumpkit": bumpkit, "pyrender": pyrender})
    assert row["bumpkit"] == {"seconds": 1.0, "min_s": 0.9, "max_s": 3.0, "runs": 3, "peak_mb": 400.0,
                              "peak_mb_max": 500.0}
    assert row["pyrender"]["seconds"] == 2.0 and row["pyrender"]["peak_mb"] == 450.0
    assert row["time_ratio"] == pytest.approx(0.5) and row["meets_time"] is True
    assert row["memory_ratio"] == pytest.approx(400 / 450) and row["meets_memory"] is True
    slower = summarise_model("Duck", {"bumpkit": [Usage(1.1, 500 * MB, 0)], "pyrender": [Usage(2.0, 450 * MB, 0)]})
    assert slower["meets_time"] is False and slower["meets_memory"] is False
    alone = summarise_model("Duck", {"bumpkit": bumpkit})
    assert "pyrender" not in alone and "time_ratio" not in alone


def test_without_the_peer_one_line_says_how_to_make_it(tmp_path):
    missing = tmp_path / "no-venv"
    assert peer_venv.peer_problem(missing) == (
        f"no pyrender peer at {missing} (make it with `bumpkit bench --make-peer-venv {missing}`)")
    broken = tmp_path / "broken"
    (broken / "bin").mkdir(parents=True)
    (broken / "bin" / "python").write_text(f"#!/bin/sh\nexec {sys.executable} \"$@\"\n")  # no pyrender there
    (broken / "bin" / "python").chmod(0o755)
    problem = peer_venv.peer_problem(broken)
    assert "\n" not in problem and problem.startswith(f"the pyrender peer at {broken} does not import (")
    assert "No module named 'pyrender'" in problem and problem.endswith(f"`bumpkit bench --make-peer-venv {broken}`")


def test_the_peer_venv_has_the_issues_pins_and_pyrender_goes_last_without_deps(tmp_path):
    venv, base = tmp_path / "v", "/usr/bin/python3"
    commands = peer_venv.install_commands(venv, base)
    assert commands[0] == [base, "-m", "venv", str(venv)]
    pins = dict(p.split("==") for p in commands[1] if "==" in p)
    assert pins["numpy"].startswith("1.") and pins["PyOpenGL"] == "3.1.7" and pins["pyglet"].startswith("1.5")
    assert "trimesh" in pins and "pyrender" not in pins
    assert commands[2][-2:] == ["--no-deps", "pyrender==0.1.45"]
    assert all(c[0] == str(venv / "bin" / "python") for c in commands[1:])


def test_models_are_found_by_name_and_the_missing_named(tmp_path):
    (tmp_path / "Duck.glb").write_bytes(b"x")
    (tmp_path / "Avocado.gltf").write_bytes(b"x")  # only .glb counts
    found, missing = find_models(tmp_path)
    assert found == [("Duck", tmp_path / "Duck.glb")]
    assert missing == ["DamagedHelmet", "WaterBottle", "Avocado"]
    assert find_models(None) == ([], list(model_peer.PEER_MODELS))


def test_picture_psnr_of_a_known_error(tmp_path):
    a = np.full((8, 8, 4), 100, np.uint8)
    b = a.copy()
    b[..., :3] += 10  # every RGB sample off by 10: MSE 100
    b[..., 3] = 0  # alpha is not compared
    Image.fromarray(a).save(tmp_path / "a.png")
    Image.fromarray(b).save(tmp_path / "b.png")
    assert picture_psnr(tmp_path / "a.png", tmp_path / "b.png") == pytest.approx(10 * np.log10(255**2 / 100))
    assert picture_psnr(tmp_path / "a.png", tmp_path / "a.png") == float("inf")


def test_look_at_points_the_camera_at_the_target():
    from bumpkit.bench.pyrender_peer import look_at

    pose = look_at((3.0, 2.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    forward = -pose[:3, 2]
    assert np.allclose(forward, -np.array([3.0, 2.0, 5.0]) / np.linalg.norm([3.0, 2.0, 5.0]))
    assert np.allclose(pose[:3, :3].T @ pose[:3, :3], np.eye(3)) and np.linalg.det(pose[:3, :3]) == pytest.approx(1)
    assert pose[:3, 3].tolist() == [3.0, 2.0, 5.0] and pose[1, 1] > 0  # the picture's up is world up-ish


def test_plan_from_args_carries_the_model_options(tmp_path):
    from bumpkit.commands.bench import plan_from_args

    args = Namespace(quick=True, frames=60, only="model", original=None, sizes=None, techniques=None, gpu_report=None,
                     models=tmp_path, peer_venv=tmp_path / "v", save_model_references=True)
    peer = plan_from_args(args).peer
    assert (peer.models_dir, peer.peer_venv, peer.save_references, peer.quick, peer.runs) == (
        tmp_path, tmp_path / "v", True, True, 1)
    assert peer.folder() == tmp_path  # --models given: used even in --quick
    assert PeerPlan(quick=True).folder() is None


STAND_IN_PEER = """
import sys
from PIL import Image
out = sys.argv[2]
assert sys.argv[3:6] == ["--size", "64", "48"] and sys.argv[6].startswith("--eye="), sys.argv
Image.new("RGBA", (64, 48), (10, 20, 30, 255)).save(out)
"""


@pytest.mark.gl
def test_a_run_pairs_each_model_with_the_peer_and_keeps_the_picture(tmp_path, monkeypatch):
    from bumpkit.bench.model_shading import write_bench_model

    models = tmp_path / "models"
    models.mkdir()
    write_bench_model(models / "Duck.glb", (16, 8), 16)  # a small stand-in for the Duck
    script = tmp_path / "peer.py"
    script.write_text(STAND_IN_PEER)
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").write_text(f"#!/bin/sh\nexec {sys.executable} \"$@\"\n")
    (venv / "bin" / "python").chmod(0o755)
    monkeypatch.setattr(model_peer, "PEER_SCRIPT", script)
    monkeypatch.setattr(peer_venv, "peer_problem", lambda _venv: None)
    plan = PeerPlan(models_dir=models, peer_venv=venv, runs=1, size=(64, 48), save_references=True)
    steps = []
    first = run_whole_process(plan, progress=lambda msg, steps_=1: steps.append(msg))
    assert len(steps) == plan.steps(with_peer=True) == 1 + 2 * 2
    (row,) = first["rows"]
    assert row["model"] == "Duck" and row["bumpkit"]["runs"] == row["pyrender"]["runs"] == 1
    assert row["time_ratio"] == pytest.approx(row["bumpkit"]["seconds"] / row["pyrender"]["seconds"])
    assert row["identical"] is True and row["meets_psnr"] is True  # the reference was this run's picture
    assert first["notes"] == ["not in {}: DamagedHelmet.glb, WaterBottle.glb, Avocado.glb".format(models)]
    reference = models / "reference" / "Duck-64x48.png"
    with Image.open(reference) as picture:
        assert picture.size == (64, 48)
        darker = (np.asarray(picture, np.int16) * [1, 1, 1, 1] - [0, 0, 4, 0]).clip(0, 255).astype(np.uint8)
    Image.fromarray(darker).save(reference)  # as if an earlier version drew blue 4 levels brighter
    second = run_whole_process(PeerPlan(models_dir=models, peer_venv=venv, runs=1, size=(64, 48)))
    (row,) = second["rows"]
    assert row["identical"] is False and 35 < row["psnr_db"] < 60


@pytest.mark.gl
def test_quick_without_models_or_peer_times_bumpkit_on_a_torus_and_says_so(tmp_path):
    section = run_whole_process(PeerPlan(quick=True, runs=1, peer_venv=tmp_path / "none"))
    (row,) = section["rows"]
    assert row["model"] == model_peer.STAND_IN and "pyrender" not in row and row["bumpkit"]["seconds"] > 0
    assert section["peer"] is None and section["models"] == model_peer.STAND_IN
    assert section["notes"] == [
        f"no pyrender peer at {tmp_path / 'none'} (make it with `bumpkit bench --make-peer-venv {tmp_path / 'none'}`): "
        "bumpkit timed alone",
        "--quick: a 4,096-triangle torus made in code stands in for DamagedHelmet, WaterBottle, Avocado, Duck"]
    text = model_peer.format_whole_process(section)
    assert "torus-quick" in text and text.count("note: ") == 2


def test_the_peer_reads_camera_vectors_with_a_leading_minus_and_an_exponent(monkeypatch, capsys):
    from bumpkit.bench import pyrender_peer

    parser_args = ["m.glb", "o.png", "--size", "4", "4", "--eye=-1e-05,2,3", "--target=-4.77e-05,0,-0.5",
                   "--up=0,1,0", "--yfov=0.5", "--znear=-1e-3", "--zfar=9"]
    monkeypatch.setitem(sys.modules, "pyrender", None)  # parsing comes before any import of pyrender
    with pytest.raises(ImportError):
        pyrender_peer.main(parser_args)
    with pytest.raises(SystemExit):
        pyrender_peer.main([*parser_args[:5], "--eye=1,2", *parser_args[6:]])
    assert "expected X,Y,Z, got '1,2'" in capsys.readouterr().err
