"""``bumpkit homework``: run a student's ggsample09 shaders unchanged, check and grade them.

``init DIR`` writes the starting folder; ``run`` draws the student's files as the
original program does; ``check`` compares them with bumpkit's answer, with a hint in
levels; ``grade SUBMISSIONS`` checks every student's folder and writes a report. ``run``
and ``check`` take ``--watch`` to go again whenever a shader file changes. Students'
shaders are drawn only in the drawing process, under a time limit per frame
(:mod:`bumpkit.homework.watchdog`).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from bumpkit.commands.option_rules import excludes, needs
from bumpkit.commands.outputs import add_force_option, check_outputs, save_picture
from bumpkit.errors import BumpkitError, InputError
from bumpkit.io.output_names import add_output_option, path_argument


_CHECK_SIZE = (640, 480)
ANIMATION_FPS, ANIMATION_SECONDS = 30.0, 5.0
"""homework run --animate's frame rate and length unless --fps and --duration say."""
RUN_FILE = "ggsample09.png"
DIFF_FILE = "ggsample09-diff.png"
GRADES_FOLDER = "grades"
"""The default outputs of run, check and grade: the command's own, replaced by the next run."""


def register(sub) -> None:
    from bumpkit.cli import frame_rate, non_negative_seconds, non_negative_time, normal_format, nz_value, parse_size, positive_float
    from bumpkit.homework.names import DEFAULT_COLOR, DEFAULT_HEIGHT, FRAGMENT_FILE, HINT_LEVELS, SETTINGS_FILE, VERTEX_FILE
    from bumpkit.homework.watchdog import DEFAULT_TIME_LIMIT, TIME_LIMIT_ENV
    from bumpkit.validation import DEFAULT_NZ, NORMAL_FORMATS

    p = sub.add_parser("homework", help="run and check a student's own ggsample09 shaders",
                       description="Homework mode: run your own ggsample09.vert / ggsample09.frag unchanged, "
                                   "with the original program's scene, textures and frame, and check the result.")
    actions = p.add_subparsers(dest="homework_command", metavar="ACTION")
    actions.required = True

    init = actions.add_parser("init", help="write the starting files into a folder",
                              description=f"Write {VERTEX_FILE}, {FRAGMENT_FILE}, {DEFAULT_COLOR} and {DEFAULT_HEIGHT} into DIR "
                                          "(made if missing), as the original program's folder has them.")
    add_output_option(init, "dir", kinds=("folder",), metavar="DIR")
    add_force_option(init, "replace starting files already in DIR (your work, once you edit them)")
    init.set_defaults(run=run_init)

    def add_inputs(q: argparse.ArgumentParser, default_size: tuple[int, int]) -> None:
        q.add_argument("--vert", type=path_argument, default=Path(VERTEX_FILE), metavar="F", help=f"vertex shader (default ./{VERTEX_FILE})")
        q.add_argument("--frag", type=path_argument, default=Path(FRAGMENT_FILE), metavar="F", help=f"fragment shader (default ./{FRAGMENT_FILE})")
        q.add_argument("--color", type=path_argument, default=None, metavar="IMG",
                       help=f"colour map (default ./{DEFAULT_COLOR}, else the built-in planet); TGA is read as the original reads it")
        q.add_argument("--height", type=path_argument, default=None, metavar="IMG",
                       help=f"height map the normal map is made from (default ./{DEFAULT_HEIGHT}, else the built-in planet)")
        add_scene_options(q)
        q.add_argument("--size", type=parse_size, default=default_size, metavar="WxH", help=f"frame size (default {default_size[0]}x{default_size[1]}, the original's window)")
        add_time_limit(q)
        q.add_argument("--watch", action="store_true", help="go again whenever a shader file changes (Ctrl-C stops)")
        q.add_argument("--watch-iterations", type=int, default=None, help=argparse.SUPPRESS)
        add_force_option(q)

    def add_time_limit(q: argparse.ArgumentParser) -> None:
        q.add_argument("--time-limit", type=positive_float, default=None, metavar="S",
                       help=f"seconds your shaders may take to build or to draw one frame before they are stopped "
                            f"(default ${TIME_LIMIT_ENV}, else {DEFAULT_TIME_LIMIT:g})")

    def add_scene_options(q: argparse.ArgumentParser) -> None:
        q.add_argument("--nz", type=nz_value, default=DEFAULT_NZ,
                       help=f"z share of the normals made from the height map (default {DEFAULT_NZ:g}, as the original)")
        q.add_argument("--normal-format", type=normal_format, metavar="|".join(NORMAL_FORMATS), default="rgba8", help="normal map texture format (default rgba8)")

    run = actions.add_parser("run", help="draw the student's shaders as the original program does",
                             description="Compile the shader files as they are and draw the ggsample09 frame with them.")
    add_inputs(run, (640, 480))
    when = run.add_mutually_exclusive_group()
    when.add_argument("--time", type=non_negative_time, default=None, metavar="T",
                      help="ggsample09's t: the fraction of the 5 s cycle, two turns per cycle (default 0)")
    when.add_argument("--seconds", type=non_negative_seconds, default=None, help="the time in seconds instead (t = fmod(seconds, 5) / 5)")
    add_output_option(run, "-o", "--output", kinds=("picture",), default=None, metavar="OUT",
                     help="output picture: .png, .jpg/.jpeg, .webp or .tif/.tiff (default ./ggsample09.png unless --animate is given)")
    add_output_option(run, "--animate", kinds=("animation",), default=None, metavar="OUT.mp4", help="write an animation (.mp4 or .gif) of the turning sphere (and the picture too if -o is given)")
    run.add_argument("--fps", type=frame_rate, default=None, help=f"animation frames per second (default {ANIMATION_FPS:g})")
    run.add_argument("--duration", type=positive_float, default=None, metavar="SECONDS",
                     help=f"animation length (default {ANIMATION_SECONDS:g}: one cycle, two turns)")
    for option in ("--fps", "--duration"):
        needs(run, option, "--animate", "they shape the animation; a picture is one frame")
    for option in ("--time", "--seconds"):
        excludes(run, option, "--animate", "an animation shows the cycle from 0; the time is the -o picture's",
                 unless="-o")
    run.set_defaults(run=run_run)

    check = actions.add_parser("check", help="compare the student's result with bumpkit's answer",
                               description="Draw the student's shaders and bumpkit's answer at four phases, print PSNR, maximum error "
                                           "and the share of differing pixels per phase, write a heat map, and exit 0 when they match "
                                           "(PSNR >= 40 dB and at most 0.1% of the pixels off by more than 2/255 at every phase), 1 when not. "
                                           "A frame many times slower than the answer's fails too (a loop that may never end on a "
                                           "GPU), and so does a value the shaders read but never write.")
    add_inputs(check, _CHECK_SIZE)
    add_output_option(check, "--diff", kinds=("picture",), default=None, metavar="OUT",
                       help=f"heat map picture: one row per phase with your frame, the answer and the difference (default ./{DIFF_FILE})")
    check.add_argument("--hint", type=int, choices=HINT_LEVELS, default=1, metavar="N",
                       help="how much a failing check tells: 1 what the picture shows and where (default), "
                            "2 also the variable or step, 3 also the fix")
    check.add_argument("--max-hint", type=int, choices=HINT_LEVELS, default=None, metavar="N",
                       help=f"the highest level --hint may reach (a teacher's cap; so does max_hint = N in a "
                            f"{SETTINGS_FILE} beside the fragment shader)")
    check.set_defaults(run=run_check)

    grade = actions.add_parser("grade", help="check every student's folder and write grades.csv and grades.html",
                               description=f"Check each folder in SUBMISSIONS (one per student, each with its own {VERTEX_FILE} "
                                           f"and {FRAGMENT_FILE}, and its own {DEFAULT_COLOR} / {DEFAULT_HEIGHT} if present) "
                                           "as `homework check` does, each in the drawing process under the time limit, and "
                                           "write grades.csv, grades.html and each student's frame and heat map into DIR. "
                                           "A compile error, a shader that never finishes a frame or a crash is that "
                                           "student's result. Exit 0 when every folder was graded.")
    grade.add_argument("submissions", type=path_argument, metavar="SUBMISSIONS")
    add_output_option(grade, "-o", "--output-dir", kinds=("folder",), default=Path(GRADES_FOLDER), metavar="DIR",
                       help=f"where the report goes (default ./{GRADES_FOLDER}; made if missing, its files replaced)")
    grade.add_argument("--builtin-maps", action="store_true",
                       help="draw every student with the built-in planet maps, ignoring maps in their folders")
    add_scene_options(grade)
    grade.add_argument("--size", type=parse_size, default=_CHECK_SIZE, metavar="WxH",
                       help=f"frame size (default {_CHECK_SIZE[0]}x{_CHECK_SIZE[1]}, the original's window)")
    add_time_limit(grade)
    grade.set_defaults(run=run_grade)


def run_init(args: argparse.Namespace) -> int:
    from bumpkit.homework.starter import init_folder

    for path in init_folder(args.dir, force=args.force):
        print(path)
    print(f"next: cd {args.dir} && bumpkit homework run   (then edit ggsample09.frag and run bumpkit homework check)", file=sys.stderr)
    return 0


def _given_inputs(args: argparse.Namespace) -> list[Path]:
    """The input files named on the command line (the session adds the default maps)."""
    return [p for p in (args.vert, args.frag, args.color, args.height) if p is not None]


def _map_path(given: Path | None, default: str, what: str) -> Path | None:
    if given is not None:
        return given
    if Path(default).is_file():
        return Path(default)
    print(f"note: no ./{default} here: using the built-in planet {what}", file=sys.stderr)
    return None


class _Session:
    """What one command draws with: the drawing process and the scene, made once."""

    def __init__(self, args: argparse.Namespace, check_outputs, *, answer: bool = True):
        """Start the drawing process, then ``check_outputs()`` (refusing the outputs before
        any work; its imports overlap the process's start), and have the drawing process
        load the maps and make the scene (:class:`~bumpkit.homework.scene_files.SceneFiles`:
        a map that cannot be read ends the command here, --watch or not). ``answer``: the
        drawing process draws the answer once first (not for run, which compares nothing)."""
        from bumpkit.homework.names import DEFAULT_COLOR, DEFAULT_HEIGHT
        from bumpkit.homework.scene_files import SceneFiles
        from bumpkit.homework.watchdog import DrawingProcess, time_limit

        self.args = args
        self.drawing = DrawingProcess(time_limit=time_limit(args.time_limit), answer=answer)
        self.drawing.start()  # first: its OpenGL context is made while this process checks the files
        try:
            check_outputs()
            from bumpkit.homework.program import read_student_source

            if not args.watch:  # a missing file is worth waiting for only when watching
                for path in (args.vert, args.frag):
                    read_student_source(path)
            self.color = _map_path(args.color, DEFAULT_COLOR, "colour map")
            self.height = _map_path(args.height, DEFAULT_HEIGHT, "height map")
            self.scene = SceneFiles(self.color, self.height, nz=args.nz, normal_format=args.normal_format)
            self.drawing.use_scene(self.scene, args.size)
        except BaseException:
            self.drawing.close()
            raise
        self.inputs = [p for p in (args.vert, args.frag, self.color, self.height) if p is not None]

    @property
    def clear_color(self) -> tuple[float, ...]:
        return self.drawing.scene_facts["clear_color"]

    @property
    def cycle_seconds(self) -> float:
        return self.drawing.scene_facts["cycle_seconds"]

    def build(self):
        """The drawing process with the student's program built and the scene ready."""
        self.drawing.use_scene(self.scene, self.args.size)
        self.drawing.build(self.args.vert, self.args.frag)
        return self.drawing

    def close(self) -> None:
        self.drawing.close()


def _go(args: argparse.Namespace, session: _Session, attempt) -> int:
    """Run ``attempt()`` once, or on every change with --watch; shader errors in full.
    The session's drawing process ends with the command."""
    from bumpkit.homework.diagnostics import StudentShaderError
    from bumpkit.homework.watcher import watch

    status = {"code": 0}

    def once() -> None:
        try:
            status["code"] = attempt()
        except StudentShaderError as err:
            print(err.report(), file=sys.stderr)
            status["code"] = 1
        except BumpkitError as err:
            if not args.watch:
                raise
            print(f"bumpkit: {' '.join(str(err).split())}", file=sys.stderr)
            status["code"] = err.exit_code
        if args.watch:
            print(f"[{time.strftime('%H:%M:%S')}] watching {args.vert} and {args.frag} (Ctrl-C stops)", file=sys.stderr)
            sys.stderr.flush()
        sys.stdout.flush()

    try:
        if not args.watch:
            once()
            return status["code"]
        if args.watch_iterations is not None and args.watch_iterations < 1:
            raise InputError(f"--watch-iterations {args.watch_iterations}: must be at least 1")
        watch([args.vert, args.frag], once, max_runs=args.watch_iterations)
        return status["code"]
    finally:
        session.close()


def run_run(args: argparse.Namespace) -> int:
    def refuse_outputs() -> None:
        from bumpkit.io import picture_format

        if args.animate is not None:
            from bumpkit.animation import animation_format

            animation_format(args.animate, size=args.size)
        if args.output is not None:
            picture_format(args.output)
        check_outputs([args.output, args.animate], force=args.force, protect=_given_inputs(args))

    session = _Session(args, refuse_outputs, answer=False)
    output = args.output if args.output is not None or args.animate is not None else Path(RUN_FILE)
    # ggsample09's t = fmod(seconds, cycle) / cycle (Scene.phase_at; --seconds is checked)
    phase = math.fmod(args.seconds, session.cycle_seconds) / session.cycle_seconds if args.seconds is not None \
        else (args.time or 0.0)

    def attempt() -> int:
        drawing = session.build()
        if output is not None:
            # drawn, kept and written there: the frame's bytes never cross to this process
            drawing.frame(phase, send=False)
            note, blank = drawing.save_frame(output, protect=session.inputs)
            if note:
                print(note, file=sys.stderr)
            print(output)
            if blank:
                print("warning: nothing was drawn (every pixel is the background): does the vertex shader set gl_Position = mc * pv?", file=sys.stderr)
        if args.animate is not None:
            _write_animation(session, drawing, args)
            print(args.animate)
        return 0

    return _go(args, session, attempt)


def _write_animation(session: _Session, drawing, args: argparse.Namespace) -> None:
    from bumpkit.animation import write_animation_file
    from bumpkit.homework.scene import cycle_phases

    fps, duration = args.fps or ANIMATION_FPS, args.duration or ANIMATION_SECONDS
    phases = cycle_phases(fps, duration, session.cycle_seconds)
    stream = (drawing.frame(phase) for phase in phases)
    write_animation_file(args.animate, stream, fps=fps, seconds=duration, background=session.clear_color,
                         protect=session.inputs)


def run_check(args: argparse.Namespace) -> int:
    def refuse_outputs() -> None:
        from bumpkit.io import picture_format

        if args.diff is not None:
            picture_format(args.diff)
        check_outputs([args.diff], force=args.force, protect=_given_inputs(args))

    diff = args.diff if args.diff is not None else Path(DIFF_FILE)
    session = _Session(args, refuse_outputs)

    def attempt() -> int:
        from bumpkit.homework.check import CHECK_PHASES
        from bumpkit.homework.compare import Thresholds
        from bumpkit.homework.settings import hint_level, read_settings

        level, note = hint_level(args.hint, max_hint=args.max_hint, settings=read_settings(args.frag.parent))
        drawing = session.build()
        for phase in CHECK_PHASES:
            drawing.frame(phase, send=False)  # kept there: only the result crosses
        result = drawing.judge(None, CHECK_PHASES, Thresholds(), heat_map_name=str(diff))
        print(result.table())
        for line in result.verdict_lines():
            print(line)
        if not result.passed:
            for line in result.hint.lines(level):
                print(line)
            if note:
                print(note)
            elif level < 3:
                print(f"(more with --hint {level + 1})")
        sys.stdout.flush()  # the verdict first: the heat map takes longer to write
        save_picture(diff, result.montage, protect=session.inputs)
        print(f"heat map: {diff} (a row per phase: yours, the answer, the difference)")
        return 0 if result.passed else 1

    return _go(args, session, attempt)


def run_grade(args: argparse.Namespace) -> int:
    from bumpkit.commands.progress import progress_bar
    from bumpkit.homework.grade import grade_all, student_folders, summary
    from bumpkit.homework.report import GRADES_CSV, GRADES_HTML, ReportWriter
    from bumpkit.homework.watchdog import DrawingProcess, time_limit

    out = args.output_dir
    folders = student_folders(args.submissions, skip=(out,))
    check_outputs(own=[out / GRADES_CSV, out / GRADES_HTML])
    limit = time_limit(args.time_limit)
    report = ReportWriter(out)
    grades = []
    with DrawingProcess(time_limit=limit) as drawing, progress_bar() as progress:
        drawing.start()
        bar = progress.add_task("grading", total=len(folders))

        def on_student(name: str) -> None:
            progress.update(bar, description=f"grading {name}")

        for grade in grade_all(drawing, folders, size=args.size, nz=args.nz, normal_format=args.normal_format,
                               builtin_maps=args.builtin_maps, on_student=on_student):
            grades.append(report.add(grade))
            progress.advance(bar)
    written = report.finish(grades)
    print(f"graded {summary(grades)} (time limit {limit:g} s per frame); report: {written[0]}, {written[1]}")
    return 0
