r"""Batch machinery behind ``bumpkit bake``: inputs to outputs, checks, jobs, progress, summary.

A batch is a list of :class:`Task` objects, each one input file and the output files it
makes, planned and checked before anything is written: no output may be an input, two
inputs may not make the same output, and an existing output is refused unless ``--force``
is given. Tasks then run in this process or in worker processes (spawned, so numba's
thread pool is never forked), each output written atomically.

Processes and threads are chosen together (:func:`plan_jobs`). Every process of a batch
runs three thread pools, numba's kernels, the PNG encoder's
blocks and the map encoder's bands; :class:`JobPlan` sets all three to ``threads``, so
that processes x threads never exceeds the cores. (Two processes that each run two numba
threads on two cores made ``--jobs 2`` slower than ``--jobs 1``.)

``--jobs N`` is N processes (no more than there are files) with
:math:`\max(1, \lfloor \text{cores} / N \rfloor)` threads each; one process runs the
batch in the command's own process with every core. ``--jobs auto`` (the default) picks
the plan of least estimated wall time under :class:`CostModel`: a file of :math:`P`
megapixels costs

.. math::

    t(P, T) = f + P \left(a + \frac{b}{T}\right)

seconds with :math:`T` threads (:math:`a`: the part threads do not share, reading and
inflating the PNG, Python; :math:`b`: kernels and encoding, which they do), files go to the
least loaded of :math:`p` processes largest first, and :math:`p > 1` processes add their
start-up :math:`s` (a spawned interpreter importing numpy, numba and the kernels). A plan
with more processes must beat the best one with fewer by :data:`AUTO_MARGIN`. On 2 cores
:math:`s` outweighs what 2 processes save on any batch of a few large files, so auto runs
them in one process with both threads.

Workers die with their parent: a signal to the parent (:mod:`bumpkit.interrupts`) stops
them at once, each removing its task's temporary files, and a parent killed outright
(SIGKILL) takes them along too (``PR_SET_PDEATHSIG``); with them gone, multiprocessing's
resource tracker, which lives as long as one of them holds its pipe, ends as well.
"""

from __future__ import annotations

import contextlib
import heapq
import multiprocessing
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

from bumpkit.errors import BumpkitError, InputError, OutputError, message
from bumpkit.i18n import N_, shown, Text, tr

__all__ = [
    "AUTO",
    "AUTO_MARGIN",
    "COST_MODEL",
    "IMAGE_SUFFIXES",
    "CostModel",
    "JobPlan",
    "Outcome",
    "Task",
    "check_outputs",
    "expand_inputs",
    "parse_jobs",
    "pixels_of",
    "plan_jobs",
    "report",
    "run_tasks",
    "timed",
]

#: Suffixes taken from an input folder.
IMAGE_SUFFIXES = (".png", ".tga", ".jpg", ".jpeg", ".bmp", ".gif", ".webp", ".exr", ".npy")


@dataclass(frozen=True)
class Task:
    """One unit of work: ``kind`` applied to ``source`` (None for generated maps)."""

    kind: str
    source: Path | None
    outputs: tuple[Path, ...]
    options: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Outcome:
    """What became of a task: written outputs, warnings and notes, or the one-line error."""

    task: Task
    written: tuple[Path, ...] = ()
    megapixels: float = 0.0
    warnings: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    error: str | None = None


def expand_inputs(paths: Sequence[Path]) -> list[Path]:
    """Files as given; folders replaced by their image files (sorted, not recursive)."""
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES)
            if not found:
                raise InputError(Text(N_("{path}: folder holds no image files ({names})"), path=path, names=', '.join(IMAGE_SUFFIXES)))
            files.extend(found)
        elif not path.exists():
            raise InputError(Text(N_("{path}: no such file"), path=path))
        else:
            files.append(path)
    return files


def check_outputs(tasks: Iterable[Task], inputs: Iterable[Path], *, force: bool) -> None:
    """Refuse the batch, before any work, if an output is an input, is made twice, or
    exists already and ``force`` is not set."""
    from bumpkit.io.atomic import check_not_protected, refuse_existing

    inputs = list(inputs)
    seen: dict[Path, Path | None] = {}
    outputs: list[Path] = []
    for task in tasks:
        for out in task.outputs:
            check_not_protected(out, inputs)
            key = out.resolve()
            if key in seen:
                raise OutputError(Text(N_("{out}: made from both {seen} and {source}; give inputs distinct "
                                            "names"), out=out, seen=seen[key], source=task.source))
            seen[key] = task.source
            if out.is_dir():
                raise OutputError(Text(N_("{out}: is a folder, not a file"), out=out))
            outputs.append(out)
    refuse_existing(outputs, force=force)


AUTO = "auto"
"""The ``--jobs`` value that lets :func:`plan_jobs` choose."""

AUTO_MARGIN = 0.10
"""A plan with more processes is taken only if its estimate is this much (10 %) lower:
processes cost memory and start-up the model does not see exactly."""


@dataclass(frozen=True)
class CostModel:
    """The per-file cost estimate of the module notes (seconds, megapixels).

    The defaults come from the 2-core VM of ``docs/reference/benchmarks.md``: a quiet
    ``bake normal`` of six 2048 x 2048 8-bit PNGs in 1.6 s, start-up included, and, under
    load, its stages per file (read 45 ms, kernel 25 ms, map encoding 135 ms, PNG
    encoding 450 ms, only the last three shared by threads) and a spawned worker's
    start-up (1.4 s under load). Load slows both alike; the plan depends on their ratio.
    """

    start_s: float = 0.8
    file_s: float = 0.01
    serial_s_per_mpx: float = 0.015
    parallel_s_per_mpx: float = 0.05

    def file_cost(self, pixels: int, threads: int) -> float:
        """:math:`t(P, T)` for one file of ``pixels`` texels."""
        return self.file_s + pixels / 1e6 * (self.serial_s_per_mpx + self.parallel_s_per_mpx / threads)

    def batch_cost(self, pixels: Sequence[int], processes: int, threads: int) -> float:
        """Estimated wall time: files largest first to the least loaded process, plus start-up."""
        loads = [0.0] * processes
        for size in sorted(pixels, reverse=True):
            heapq.heapreplace(loads, loads[0] + self.file_cost(size, threads))
        return max(loads) + (self.start_s if processes > 1 else 0.0)


COST_MODEL = CostModel()


@dataclass(frozen=True)
class JobPlan:
    """``processes`` (1: the command's own) with ``threads`` each; ``estimate_s`` for auto."""

    processes: int
    threads: int
    estimate_s: float | None = None

    def describe(self) -> str:
        where = "1 process" if self.processes == 1 else f"{self.processes} processes"
        return f"{where} x {self.threads} thread{'s' if self.threads != 1 else ''}"


def parse_jobs(text: str) -> int | str:
    """``--jobs``: ``auto`` or a whole number >= 1 (argparse type)."""
    import argparse

    if text.strip().lower() == AUTO:
        return AUTO
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(shown(Text(N_("{text} is neither 'auto' nor a whole number"), text=repr(text)))) from None
    if value < 1:
        raise argparse.ArgumentTypeError(shown(Text(N_("{text} must be 'auto' or at least 1"), text=repr(text))))
    return value


def plan_jobs(jobs: int | str, *, cores: int, pixels: Sequence[int], model: CostModel = COST_MODEL) -> JobPlan:
    """The plan for ``jobs`` (``"auto"`` or N) and a batch of files of ``pixels`` texels each.

    Always ``processes * threads <= max(cores, processes)``, ``1 <= processes <= files``.
    """
    cores = max(1, int(cores))
    files = max(1, len(pixels))
    if jobs != AUTO:
        processes = max(1, min(int(jobs), files))
        return JobPlan(processes, cores if processes == 1 else max(1, cores // int(jobs)))
    best = JobPlan(1, cores, model.batch_cost(pixels, 1, cores))
    for processes in range(2, min(cores, files) + 1):
        threads = max(1, cores // processes)
        estimate = model.batch_cost(pixels, processes, threads)
        if estimate < best.estimate_s * (1.0 - AUTO_MARGIN):
            best = JobPlan(processes, threads, estimate)
    return best


def pixels_of(path: Path | None) -> int:
    """Texels of an input file from its header, for the cost estimate only (0 if unknown).

    A file that cannot be read here is estimated from its size; the task reports its error.
    """
    if path is None:
        return 0
    from PIL import Image

    try:
        if path.suffix.lower() == ".npy":
            import numpy as np

            shape = np.load(path, mmap_mode="r").shape
            return int(shape[0]) * int(shape[1]) if len(shape) >= 2 else 0
        with warnings.catch_warnings():  # a large image is the reader's business, not the estimate's
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as image:  # reads the header only
                width, height = image.size
        return width * height
    except (OSError, ValueError, Image.DecompressionBombError):  # unreadable, or EXR: guess from the size
        try:
            return path.stat().st_size // 4
        except OSError:
            return 0


def _worker_init(threads: int, parent_pid: int) -> None:
    from bumpkit.interrupts import worker_handlers

    worker_handlers(parent_pid)  # signals end it (its task's temporary files removed), and so does its parent's end
    limit_threads(threads)


def limit_threads(threads: int) -> None:
    """At most ``threads`` threads in each of this process's pools (module notes); a pool's
    own smaller cap (4 for both encoders) stays."""
    from bumpkit.io import png_writer
    from bumpkit.maps import unorm

    threads = max(1, int(threads))
    # Both encoders read these caps whenever they start their pools, so setting them once
    # in a worker's initialiser holds for all its tasks.
    png_writer.MAX_THREADS = min(png_writer.MAX_THREADS, threads)
    unorm.set_workers(min(unorm.workers(), threads))
    try:
        import numba
    except ImportError:
        return
    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))


def thread_counts() -> dict[str, int]:
    """The thread caps of this process's pools (what :func:`limit_threads` set)."""
    from bumpkit.io import png_writer
    from bumpkit.maps import unorm

    counts = {"png": png_writer.MAX_THREADS, "encode": unorm.workers()}
    try:
        import numba
    except ImportError:
        return counts
    return {**counts, "numba": numba.get_num_threads()}


def _worker_run(work: Callable[[Task], Outcome], task: Task) -> Outcome:
    from bumpkit.interrupts import worker_task

    with worker_task():
        return _guarded(work, task)


WORKER_GRACE_S = 10.0
"""How long stopped workers get to remove their temporary files before they are killed."""


def _wake_manager(pool: ProcessPoolExecutor) -> None:
    """Make the pool's manager thread look at all its workers again.

    ``submit`` wakes it before it starts the worker it adds (CPython 3.11); a manager
    already waiting then never sees that worker die, and a killed worker (SIGKILL, the
    out-of-memory killer) would hang the batch instead of breaking the pool.
    """
    wakeup = getattr(pool, "_executor_manager_thread_wakeup", None)
    if wakeup is not None:
        wakeup.wakeup()


def _end_workers(pool: ProcessPoolExecutor, unfinished: Sequence[Task]) -> None:
    """Stop every worker of ``pool`` now: SIGTERM (each removes its task's temporary
    files and exits), SIGKILL for any still there after :data:`WORKER_GRACE_S`; then
    remove what a killed worker left of the ``unfinished`` tasks' outputs."""
    from bumpkit.io.atomic import discard_leftovers

    # pid -> Process; Python 3.14's terminate_workers() is the first public way to this
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            process.terminate()
    deadline = time.monotonic() + WORKER_GRACE_S
    for process in processes:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            process.join(max(0.0, deadline - time.monotonic()))
            if process.is_alive():
                process.kill()
                process.join()
    pool.shutdown(wait=False, cancel_futures=True)
    for task in unfinished:
        for output in task.outputs:
            discard_leftovers(output)


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_tasks(
    tasks: Sequence[Task],
    work: Callable[[Task], Outcome],
    *,
    jobs: int | str,
    label: str,
) -> list[Outcome]:
    """Run ``work`` on every task with a progress bar on stderr; outcomes in task order.

    ``jobs`` (``"auto"`` or N) becomes a :class:`JobPlan` (:func:`plan_jobs`); with more
    than one process the tasks run in spawned workers, each with the plan's threads. A
    task's :class:`~bumpkit.errors.BumpkitError` becomes its outcome's error; other
    exceptions are bugs and propagate, and so does :class:`~bumpkit.errors.Interrupted`,
    after the workers have been stopped. A worker that dies (killed, out of memory) ends
    the batch with a :class:`~bumpkit.errors.BumpkitError`.
    """
    from bumpkit.commands.progress import progress_bar

    plan = batch_plan(tasks, jobs)
    outcomes: dict[int, Outcome] = {}
    with progress_bar() as progress:
        bar = progress.add_task(label, total=len(tasks))
        if plan.processes == 1:
            from bumpkit.maps.numba_policy import BATCH_TASKS, preload

            if len(tasks) >= BATCH_TASKS:
                preload()  # one start-up for the whole batch (bumpkit.maps.numba_policy)
            for index, task in enumerate(tasks):
                outcomes[index] = _guarded(work, task)
                progress.advance(bar)
        else:
            context = multiprocessing.get_context("spawn")
            pool = ProcessPoolExecutor(plan.processes, mp_context=context, initializer=_worker_init,
                                       initargs=(plan.threads, os.getpid()))
            try:
                futures = {pool.submit(_worker_run, work, task): index for index, task in enumerate(tasks)}
                _wake_manager(pool)
                for future in as_completed(futures):
                    outcomes[futures[future]] = future.result()
                    progress.advance(bar)
            except BrokenProcessPool:
                _end_workers(pool, [task for index, task in enumerate(tasks) if index not in outcomes])
                raise BumpkitError(Text(N_("bake: a worker process ended unexpectedly (killed, or out of "
                                             "memory?)"))) from None
            except BaseException:  # a signal (Interrupted), a bug: the workers go too, at once
                _end_workers(pool, [task for index, task in enumerate(tasks) if index not in outcomes])
                raise
            pool.shutdown(wait=True)
    return [outcomes[index] for index in range(len(tasks))]


def batch_plan(tasks: Sequence[Task], jobs: int | str) -> JobPlan:
    """The :class:`JobPlan` of ``tasks`` on this machine's cores (headers read only for auto)."""
    if jobs == AUTO and len(tasks) > 1:
        pixels = [pixels_of(task.source) for task in tasks]
    else:
        pixels = [0] * len(tasks)
    return plan_jobs(jobs, cores=_cores(), pixels=pixels)


def _guarded(work: Callable[[Task], Outcome], task: Task) -> Outcome:
    try:
        return work(task)
    except BumpkitError as err:
        return Outcome(task, error=message(err))  # a Text, shown in the command's language


def report(outcomes: Sequence[Outcome], *, command: str, elapsed: float, out=None, err=None) -> int:
    """Print warnings and errors (stderr), notes and the summary line (stdout); exit status."""
    out = out or sys.stdout
    err = err or sys.stderr
    for outcome in outcomes:
        for warning in outcome.warnings:
            print(tr("bumpkit: warning: {warning}", warning=warning), file=err)
        if outcome.error:
            print("bumpkit: " + " ".join(shown(outcome.error).split()), file=err)
        for note in outcome.notes:
            print(shown(note), file=out)
    written = [path for outcome in outcomes for path in outcome.written]
    failed = sum(1 for outcome in outcomes if outcome.error)
    megapixels = sum(outcome.megapixels for outcome in outcomes)
    where = Text(N_(" ({path})"), path=written[0]) if len(written) == 1 else (
        Text(N_(" in {folder}"), folder=_common_folder(written)) if written else "")
    rate = Text(N_(", {rate} Mpx/s"), rate=f"{megapixels / elapsed:.3g}") if elapsed > 0 and megapixels else ""
    print(tr("bake {command}: {count} file(s) written{where}, {failed} failed, {seconds} s{rate}", command=command,
             count=len(written), where=where, failed=failed, seconds=f"{elapsed:.2f}", rate=rate), file=out)
    return 1 if failed else 0


def _common_folder(paths: Sequence[Path]) -> Path:
    return Path(os.path.commonpath([str(p.parent) for p in paths]))


def timed(fn: Callable[[], list[Outcome]]) -> tuple[list[Outcome], float]:
    start = time.perf_counter()
    outcomes = fn()
    return outcomes, time.perf_counter() - start
