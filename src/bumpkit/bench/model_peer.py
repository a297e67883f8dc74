"""Whole-process ``bumpkit render --mesh`` against pyrender on the same models: the
``whole_process`` section of ``bumpkit bench --only model`` (issue #25, item 7).

For each model (:data:`PEER_MODELS`, ``NAME.glb`` in the models folder), two programs are
timed as separate processes at :data:`PEER_SIZE`, each writing a PNG:

* ``bumpkit``: ``python -m bumpkit render --mesh NAME.glb --size 480x480 -o OUT.png``
  (its default look: glTF's BRDF, the built-in studio's image-based light, the default
  3/4 orbit of :mod:`bumpkit.scenes.framing`);
* ``pyrender``: :mod:`bumpkit.bench.pyrender_peer` run by the peer's python
  (:mod:`bumpkit.bench.peer_venv`), with the camera bumpkit frames the model with
  (computed here, once, before the timing) and a directional light.

Order: one warm-up round (the OS's file cache, bytecode, bumpkit's disk cache, which is a
folder of the run's own), then ``runs`` rounds; in each round every model runs both
programs back to back, the first of the two alternating by round and model
(:func:`schedule`), so that a change in the machine's load falls on both. Each process is
started by :mod:`bumpkit.bench.child_usage`, which reports its wall time and peak RSS
(why a launcher: see there). A row gives the medians, the ratios bumpkit / pyrender and
the issue's targets (time at most 0.5x, peak memory at most 1x).

**The picture kept.** ``reference/NAME-480x480.png`` in the models folder is bumpkit's
render of that model by an earlier version (``--save-model-references`` writes it from the
code that runs); each row gives the PSNR of this run's picture against it (target: at
least 40 dB).

**The models** are not part of bumpkit: ``--models DIR``, else ``$BUMPKIT_BENCH_MODELS``.
Without a folder, and in ``--quick`` runs (CI), a small torus made in code
(:func:`bumpkit.bench.model_shading.write_bench_model`) stands in, and the report says so.
Without the peer, bumpkit is timed alone and the report says in one line how to make it.
"""

from __future__ import annotations

import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence
from bumpkit.i18n import N_, Text

PEER_MODELS = ("DamagedHelmet", "WaterBottle", "Avocado", "Duck")
MODELS_ENV = "BUMPKIT_BENCH_MODELS"
PEER_SIZE = (480, 480)
PROGRAMS = ("bumpkit", "pyrender")
TIME_TARGET = 0.5
MEMORY_TARGET = 1.0
PSNR_TARGET_DB = 40.0
REFERENCE_FOLDER = "reference"
STAND_IN = "torus-quick"
STAND_IN_SEGMENTS, STAND_IN_MAP = (64, 32), 256
PEER_RUNS = 3

_HERE = Path(__file__).resolve().parent
LAUNCHER = _HERE / "child_usage.py"
PEER_SCRIPT = _HERE / "pyrender_peer.py"
_RECORD = re.compile(r"^wall_s=(\d+(?:\.\d+)?) maxrss_kb=(\d+) status=(-?\d+)$")


@dataclass(frozen=True)
class Usage:
    """One process: wall seconds, peak resident bytes, exit status."""

    wall_s: float
    peak_bytes: int
    status: int


def parse_usage(text: str) -> Usage:
    """The launcher's record (:mod:`bumpkit.bench.child_usage`) as a :class:`Usage`."""
    match = _RECORD.match(text.strip())
    if not match:
        raise ValueError(f"not a child_usage record: {text.strip()[:80]!r}")
    return Usage(float(match[1]), int(match[2]) * 1024, int(match[3]))


def schedule(models: Sequence[str], runs: int, programs: Sequence[str] = PROGRAMS) -> list[tuple[int, str, str]]:
    """(round, model, program) in the order they run: round 0 is the warm-up, rounds
    1..``runs`` are timed; with two programs the first alternates by round and model."""
    order = []
    for round_ in range(runs + 1):
        for i, model in enumerate(models):
            pair = list(programs) if (round_ + i) % 2 == 0 else list(reversed(programs))
            order += [(round_, model, program) for program in pair]
    return order


def _side(samples: list[Usage]) -> dict:
    walls = [u.wall_s for u in samples]
    peaks = [u.peak_bytes / 1e6 for u in samples]
    return {"seconds": statistics.median(walls), "min_s": min(walls), "max_s": max(walls), "runs": len(samples),
            "peak_mb": statistics.median(peaks), "peak_mb_max": max(peaks)}


def summarise_model(model: str, samples: dict[str, list[Usage]]) -> dict:
    """A report row from the timed samples of one model ({program: [Usage, ...]}): the
    medians, the ratios bumpkit / pyrender and whether they meet the targets."""
    row: dict = {"model": model, "bumpkit": _side(samples["bumpkit"])}
    peer = samples.get("pyrender")
    if peer:
        row["pyrender"] = _side(peer)
        row["time_ratio"] = row["bumpkit"]["seconds"] / row["pyrender"]["seconds"]
        row["memory_ratio"] = row["bumpkit"]["peak_mb"] / row["pyrender"]["peak_mb"]
        row["meets_time"] = row["time_ratio"] <= TIME_TARGET
        row["meets_memory"] = row["memory_ratio"] <= MEMORY_TARGET
    return row


def models_folder(given: Path | None = None) -> Path | None:
    """``given``, else ``$BUMPKIT_BENCH_MODELS``, else None."""
    if given is not None:
        return Path(given)
    env = os.environ.get(MODELS_ENV)
    return Path(env) if env else None


def find_models(folder: Path | None, names: Sequence[str] = PEER_MODELS) -> tuple[list[tuple[str, Path]], list[str]]:
    """(the models found as ``NAME.glb`` in ``folder``, the names missing)."""
    found, missing = [], []
    for name in names:
        path = folder / f"{name}.glb" if folder is not None else None
        (found.append((name, path)) if path is not None and path.is_file() else missing.append(name))
    return found, missing


def reference_path(folder: Path, model: str, size: tuple[int, int] = PEER_SIZE) -> Path:
    return folder / REFERENCE_FOLDER / f"{model}-{size[0]}x{size[1]}.png"


def picture_psnr(picture: Path, reference: Path) -> float:
    """PSNR (dB, RGB, 8-bit) of ``picture`` against ``reference``
    (:func:`bumpkit.analysis.metrics.psnr`)."""
    import numpy as np
    from PIL import Image

    from bumpkit.analysis.metrics import psnr

    with Image.open(picture) as a, Image.open(reference) as b:
        return psnr(np.asarray(a.convert("RGB")), np.asarray(b.convert("RGB")))


def camera_args(path: Path, size: tuple[int, int]) -> list[str]:
    """The peer's camera options: the camera ``bumpkit render --mesh`` frames ``path`` with."""
    from bumpkit.mesh.load import load_model
    from bumpkit.scenes.framing import model_camera

    cam = model_camera(load_model(path), size[0] / size[1])
    vectors = [f"--{name}={','.join(repr(float(v)) for v in value)}"
               for name, value in (("eye", cam.eye), ("target", cam.target), ("up", cam.up))]
    return vectors + [f"--yfov={cam.fovy!r}", f"--znear={cam.near!r}", f"--zfar={cam.far!r}"]


def measure(argv: list[str], env: dict, record: Path, label: str) -> Usage:
    """Run ``argv`` under the launcher; raises :class:`~bumpkit.errors.BumpkitError`
    naming ``label`` with the end of its standard error when it fails."""
    from bumpkit.errors import BumpkitError

    done = subprocess.run([sys.executable, "-S", str(LAUNCHER), str(record), "--", *argv], env=env,
                          stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, timeout=600)
    usage = parse_usage(record.read_text()) if done.returncode == 0 and record.is_file() else None
    if usage is None or usage.status != 0:
        tail = done.stderr.decode(errors="replace").strip().splitlines()[-1:] or ["no message"]
        raise BumpkitError(Text(N_("{label} failed: {tail}"), label=label, tail=tail[0][:300]))
    return usage


@dataclass(frozen=True)
class PeerPlan:
    """What the whole-process section measures (module notes)."""

    models_dir: Path | None = None
    peer_venv: Path | None = None
    runs: int = PEER_RUNS
    size: tuple[int, int] = PEER_SIZE
    quick: bool = False
    save_references: bool = False

    def folder(self) -> Path | None:
        return None if self.quick and self.models_dir is None else models_folder(self.models_dir)

    def venv(self) -> Path:
        from bumpkit.bench.peer_venv import default_peer_venv

        return self.peer_venv or default_peer_venv()

    def steps(self, with_peer: bool) -> int:
        found, _ = find_models(self.folder())
        count = max(len(found), 1) * (self.runs + 1) * (2 if with_peer else 1)
        return count + (1 if with_peer else 0)


def run_whole_process(plan: PeerPlan = PeerPlan(), *, progress: Callable[..., None] | None = None) -> dict:
    """The section (module notes), JSON-ready: ``size``, ``runs``, ``models`` (the folder or
    the stand-in), ``notes`` (what was left out, one line each), ``peer`` (pyrender's
    version line, or None), ``targets``, ``rows`` (:func:`summarise_model`, plus ``psnr_db``
    against the stored reference, None without one or when ``identical``, and
    ``meets_psnr``)."""
    from bumpkit.bench.peer_venv import PYRENDER_PIN, peer_problem, peer_python

    note = progress or (lambda _msg, steps=1: None)
    notes: list[str] = []
    folder = plan.folder()
    found, missing = find_models(folder)
    venv = plan.venv()
    problem = peer_problem(venv)
    if problem:
        notes.append(Text(N_("{problem}: bumpkit timed alone"), problem=problem))
    with tempfile.TemporaryDirectory(prefix="bumpkit-bench-peer-") as tmp:
        work = Path(tmp)
        stand_in = not found
        if stand_in:
            from bumpkit.bench.model_shading import write_bench_model

            why = "--quick" if plan.quick else (f"no models in {folder}" if folder else f"no --models DIR (or ${MODELS_ENV})")
            notes.append(Text(N_("{why}: a {triangles}-triangle torus made in code stands in for {names}"), why=why, triangles=format(2 * STAND_IN_SEGMENTS[0] * STAND_IN_SEGMENTS[1], ","), names=', '.join(PEER_MODELS)))
            found = [(STAND_IN, write_bench_model(work / f"{STAND_IN}.glb", STAND_IN_SEGMENTS, STAND_IN_MAP))]
        elif missing:
            notes.append(Text(N_("not in {folder}: {names}"), folder=folder, names=', '.join(f'{m}.glb' for m in missing)))
        programs = ("bumpkit",) if problem else PROGRAMS
        env = {**os.environ, "BUMPKIT_CACHE_DIR": str(work / "cache")}
        env.pop("PYTHONDONTWRITEBYTECODE", None)  # as installed: the warm-up writes the bytecode
        peer_env = {k: v for k, v in env.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
        peer_env["PYOPENGL_PLATFORM"] = "egl"
        w, h = plan.size
        cameras = {}
        if not problem:
            note("model vs pyrender: framing the models")
            cameras = {name: camera_args(path, plan.size) for name, path in found}
        paths = dict(found)
        samples: dict[str, dict[str, list[Usage]]] = {name: {p: [] for p in programs} for name in paths}
        for round_, name, program in schedule(list(paths), plan.runs, programs):
            label = "warm-up" if round_ == 0 else f"run {round_}/{plan.runs}"
            note(f"model vs pyrender: {name} {program} ({label})")
            out = work / f"{name}-{program}.png"
            if program == "bumpkit":
                argv = [sys.executable, "-m", "bumpkit", "render", "--mesh", str(paths[name]), "--size", f"{w}x{h}",
                        "--force", "-o", str(out)]
                usage = measure(argv, env, work / "record", f"bumpkit render --mesh {name}")
            else:
                argv = [str(peer_python(venv)), str(PEER_SCRIPT), str(paths[name]), str(out), "--size", str(w), str(h),
                        *cameras[name]]
                usage = measure(argv, peer_env, work / "record", f"the pyrender peer on {name}")
            if round_ > 0:
                samples[name][program].append(usage)
        rows = []
        for name in paths:
            row = summarise_model(name, samples[name])
            row["psnr_db"] = None
            if not stand_in:
                reference = reference_path(folder, name, plan.size)
                picture = work / f"{name}-bumpkit.png"
                if plan.save_references:
                    reference.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(picture, reference)
                if reference.is_file():
                    db = picture_psnr(picture, reference)
                    # JSON has no infinity: identical pictures say so instead
                    row.update(psnr_db=None if db == float("inf") else db, identical=db == float("inf"),
                               meets_psnr=db >= PSNR_TARGET_DB)
            rows.append(row)
    if not stand_in and not any("meets_psnr" in r for r in rows):
        notes.append(Text(N_("no reference pictures in {folder} (write them with --save-model-references)"), folder=folder / REFERENCE_FOLDER))
    return {"size": f"{w}x{h}", "runs": plan.runs, "models": STAND_IN if stand_in else str(folder), "notes": notes,
            "peer": None if problem else f"{PYRENDER_PIN} at {venv}",
            "targets": {"time_ratio": f"<= {TIME_TARGET:g}", "memory_ratio": f"<= {MEMORY_TARGET:g}",
                        "psnr_db": f">= {PSNR_TARGET_DB:g}"},
            "clock": "wall, whole process; memory: peak RSS (ru_maxrss via bumpkit.bench.child_usage)", "rows": rows}


def _yes(flag) -> str:
    return "" if flag is None else (" ok" if flag else " NO")


def format_whole_process(section: dict) -> str:
    """The section as plain text: one line a model, then the notes."""
    lines = [f"render --mesh, whole process at {section['size']} against "
             f"{section['peer'] or 'no peer'} (median of {section['runs']}; targets: time {section['targets']['time_ratio']}x, "
             f"memory {section['targets']['memory_ratio']}x, PSNR {section['targets']['psnr_db']} dB)",
             f"  {'model':<14} {'bumpkit s':>9} {'MB':>6} {'pyrender s':>10} {'MB':>6} {'time':>9} {'memory':>9} {'PSNR dB':>10}"]
    for row in section["rows"]:
        b, p = row["bumpkit"], row.get("pyrender")
        peer = f"{p['seconds']:10.2f} {p['peak_mb']:6.0f}" if p else f"{'-':>10} {'-':>6}"
        time_ = f"{row['time_ratio']:.2f}x{_yes(row['meets_time'])}" if p else "-"
        memory = f"{row['memory_ratio']:.2f}x{_yes(row['meets_memory'])}" if p else "-"
        psnr = "identical" if row.get("identical") else (
            "-" if row["psnr_db"] is None else f"{row['psnr_db']:.1f}{_yes(row.get('meets_psnr'))}")
        lines.append(f"  {row['model']:<14} {b['seconds']:9.2f} {b['peak_mb']:6.0f} {peer} {time_:>9} {memory:>9} {psnr:>10}")
    lines += [f"  note: {n}" for n in section["notes"]]
    return "\n".join(lines)


__all__ = ["MODELS_ENV", "PEER_MODELS", "PEER_SIZE", "PeerPlan", "Usage", "find_models", "format_whole_process",
           "parse_usage", "run_whole_process", "schedule", "summarise_model"]
