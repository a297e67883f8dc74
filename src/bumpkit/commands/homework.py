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
from bumpkit.errors import BumpkitError, GLUnavailableError, InputError, message
from bumpkit.i18n import N_, said, Text, tr
from bumpkit.io.output_names import add_output_option, path_argument


_CHECK_SIZE = (640, 480)
ANIMATION_FPS, ANIMATION_SECONDS = 30.0, 5.0
"""homework run --animate's frame rate and length unless --fps and --duration say."""
RUN_FILE = "ggsample09.png"
DIFF_FILE = "ggsample09-diff.png"
GRADES_FOLDER = "grades"
"""The default outputs of run, check and grade: the command's own, replaced by the next run."""


def register(sub) -> None:
    from bumpkit.cli import (frame_rate, non_negative_seconds, non_negative_time, normal_format, nz_value, parse_size,
                             positive_float, positive_int)
    from bumpkit.homework.names import DEFAULT_COLOR, DEFAULT_HEIGHT, FRAGMENT_FILE, HINT_LEVELS, SETTINGS_FILE, VERTEX_FILE
    from bumpkit.homework.watchdog import DEFAULT_TIME_LIMIT, TIME_LIMIT_ENV
    from bumpkit.i18n import N_, Text
    from bumpkit.i18n.help import add_language_option, translating_errors
    from bumpkit.validation import DEFAULT_NZ, NORMAL_FORMATS

    # the help is English Text here, translated when printed (after --lang is read)
    files = {"vert": VERTEX_FILE, "frag": FRAGMENT_FILE, "color": DEFAULT_COLOR, "height": DEFAULT_HEIGHT}
    p = sub.add_parser("homework", help=N_("run and check a student's own ggsample09 shaders"),
                       description=N_("Homework mode: run your own ggsample09.vert / ggsample09.frag unchanged, "
                                      "with the original program's scene, textures and frame, and check the result."))
    add_language_option(p)
    # the actions' usage errors (a bad --hint) in the chosen language, as their help
    actions = p.add_subparsers(dest="homework_command", metavar="ACTION", parser_class=translating_errors(type(p)))
    actions.required = True

    def action(name: str, **kwargs) -> argparse.ArgumentParser:
        q = actions.add_parser(name, **kwargs)
        add_language_option(q)
        return q

    init = action("init", help=N_("write the starting files into a folder"),
                  description=Text(N_("Write {vert}, {frag}, {color} and {height} into DIR (made if missing), as the "
                                      "original program's folder has them."), **files))
    add_output_option(init, "dir", kinds=("folder",), metavar="DIR")
    add_force_option(init, N_("replace starting files already in DIR (your work, once you edit them)"))
    init.set_defaults(run=_speaking(run_init))

    def add_inputs(q: argparse.ArgumentParser, default_size: tuple[int, int]) -> None:
        q.add_argument("--vert", type=path_argument, default=Path(VERTEX_FILE), metavar="F",
                       help=Text(N_("vertex shader (default ./{file})"), file=VERTEX_FILE))
        q.add_argument("--frag", type=path_argument, default=Path(FRAGMENT_FILE), metavar="F",
                       help=Text(N_("fragment shader (default ./{file})"), file=FRAGMENT_FILE))
        q.add_argument("--color", type=path_argument, default=None, metavar="IMG",
                       help=Text(N_("colour map (default ./{file}, else the built-in planet); TGA is read as the "
                                    "original reads it"), file=DEFAULT_COLOR))
        q.add_argument("--height", type=path_argument, default=None, metavar="IMG",
                       help=Text(N_("height map the normal map is made from (default ./{file}, else the built-in "
                                    "planet)"), file=DEFAULT_HEIGHT))
        add_scene_options(q)
        add_size(q, default_size)
        add_time_limit(q)
        q.add_argument("--watch", action="store_true", help=N_("go again whenever a shader file changes (Ctrl-C stops)"))
        q.add_argument("--watch-iterations", type=int, default=None, help=argparse.SUPPRESS)
        add_force_option(q)

    def add_size(q: argparse.ArgumentParser, default_size: tuple[int, int]) -> None:
        q.add_argument("--size", type=parse_size, default=default_size, metavar="WxH",
                       help=Text(N_("frame size (default {size}, the original's window)"),
                                 size=f"{default_size[0]}x{default_size[1]}"))

    def add_time_limit(q: argparse.ArgumentParser) -> None:
        q.add_argument("--time-limit", type=positive_float, default=None, metavar="S",
                       help=Text(N_("seconds your shaders may take to build or to draw one frame before they are "
                                    "stopped (default ${variable}, else {seconds})"),
                                 variable=TIME_LIMIT_ENV, seconds=f"{DEFAULT_TIME_LIMIT:g}"))

    def add_scene_options(q: argparse.ArgumentParser) -> None:
        q.add_argument("--nz", type=nz_value, default=DEFAULT_NZ,
                       help=Text(N_("z share of the normals made from the height map (default {nz}, as the original)"),
                                 nz=f"{DEFAULT_NZ:g}"))
        q.add_argument("--normal-format", type=normal_format, metavar="|".join(NORMAL_FORMATS), default="rgba8",
                       help=N_("normal map texture format (default rgba8)"))

    run = action("run", help=N_("draw the student's shaders as the original program does"),
                 description=N_("Compile the shader files as they are and draw the ggsample09 frame with them."))
    add_inputs(run, (640, 480))
    when = run.add_mutually_exclusive_group()
    when.add_argument("--time", type=non_negative_time, default=None, metavar="T",
                      help=N_("ggsample09's t: the fraction of the 5 s cycle, two turns per cycle (default 0)"))
    when.add_argument("--seconds", type=non_negative_seconds, default=None,
                      help=N_("the time in seconds instead (t = fmod(seconds, 5) / 5)"))
    add_output_option(run, "-o", "--output", kinds=("picture",), default=None, metavar="OUT",
                      help=N_("output picture: .png, .jpg/.jpeg, .webp or .tif/.tiff (default ./ggsample09.png unless "
                              "--animate is given)"))
    add_output_option(run, "--animate", kinds=("animation",), default=None, metavar="OUT.mp4",
                      help=N_("write an animation (.mp4 or .gif) of the turning sphere (and the picture too if -o is "
                              "given)"))
    run.add_argument("--fps", type=frame_rate, default=None,
                     help=Text(N_("animation frames per second (default {fps})"), fps=f"{ANIMATION_FPS:g}"))
    run.add_argument("--duration", type=positive_float, default=None, metavar="SECONDS",
                     help=Text(N_("animation length (default {seconds}: one cycle, two turns)"),
                               seconds=f"{ANIMATION_SECONDS:g}"))
    for option in ("--fps", "--duration"):
        needs(run, option, "--animate", Text(N_("they shape the animation; a picture is one frame")))
    for option in ("--time", "--seconds"):
        excludes(run, option, "--animate", Text(N_("an animation shows the cycle from 0; the time is the -o picture's")),
                 unless="-o")
    run.set_defaults(run=_speaking(run_run))

    check = action("check", help=N_("compare the student's result with bumpkit's answer"),
                   description=N_("Draw the student's shaders and bumpkit's answer at four phases, print PSNR, maximum "
                                  "error and the share of differing pixels per phase, write a heat map, and exit 0 when "
                                  "they match (PSNR >= 40 dB and at most 0.1% of the pixels off by more than 2/255 at "
                                  "every phase), 1 when not. A frame many times slower than the answer's fails too (a "
                                  "loop that may never end on a GPU), and so does a value the shaders read but never "
                                  "write."))
    add_inputs(check, _CHECK_SIZE)
    add_output_option(check, "--diff", kinds=("picture",), default=None, metavar="OUT",
                      help=Text(N_("heat map picture: one row per phase with your frame, the answer and the difference "
                                   "(default ./{file})"), file=DIFF_FILE))
    check.add_argument("--hint", type=int, choices=HINT_LEVELS, default=1, metavar="N",
                       help=N_("how much a failing check tells: 1 what the picture shows and where (default), "
                               "2 also the variable or step, 3 also the fix"))
    check.add_argument("--max-hint", type=int, choices=HINT_LEVELS, default=None, metavar="N",
                       help=Text(N_("the highest level --hint may reach (a teacher's cap; so does max_hint = N in a "
                                    "{file} beside the fragment shader)"), file=SETTINGS_FILE))
    check.set_defaults(run=_speaking(run_check))

    from bumpkit.homework.submissions.layouts import LAYOUTS

    grade = action("grade", help=N_("grade a class's submissions and write the grades and feedback for the platform"),
                   description=Text(N_("Read SUBMISSIONS as the learning platform hands it out (a folder, a .zip or a "
                                       ".tar.gz, in Moodle's or Canvas's layout or one folder per student; archives "
                                       "inside are unpacked too), find each student's {frag} (with the {vert} beside "
                                       "it, else the shipped one, and their own {color} / {height} if present), check "
                                       "it as `homework check` does, each in a drawing process under the time limit, "
                                       "several at once, and write into DIR grades.csv, grades.html, each student's "
                                       "frame and heat map, Moodle's grading worksheet, a Canvas gradebook and a zip of "
                                       "feedback pages for Moodle's feedback-file upload. A compile error, a shader "
                                       "that never finishes a frame or a crash is that student's result. Exit 0 when "
                                       "every student was graded."), **files))
    grade.add_argument("submissions", type=path_argument, metavar="SUBMISSIONS")
    add_output_option(grade, "-o", "--output-dir", kinds=("folder",), default=Path(GRADES_FOLDER), metavar="DIR",
                      help=Text(N_("where the report goes (default ./{folder}; made if missing, its files replaced)"),
                                folder=GRADES_FOLDER))
    grade.add_argument("--layout", choices=LAYOUTS, default="auto",
                       help=N_("how the download names its students: moodle, canvas or folders (one folder per "
                               "student); default auto, from the names (the report says which)"))
    grade.add_argument("--roster", type=path_argument, default=None, metavar="CSV",
                       help=N_("the class list (columns id,name[,email,section], or Moodle's grading worksheet, or "
                               "Canvas's gradebook export): students in it who handed in nothing are graded too"))
    grade.add_argument("--rubric", type=path_argument, default=None, metavar="TOML",
                       help=N_("points for building, for each phase that matches and the feedback's hint level "
                               "(default: a pass is full marks, anything else 0)"))
    grade.add_argument("--assignment", default=None, metavar="NAME",
                       help=N_("the Canvas gradebook's assignment column, as Canvas names it: 'Name (ID)' (default "
                               "ggsample09)"))
    grade.add_argument("--jobs", type=positive_int, default=None, metavar="N",
                       help=N_("students graded at once, each job in its own drawing process (default: one per core)"))
    grade.add_argument("--builtin-maps", action="store_true",
                       help=N_("draw every student with the built-in planet maps, ignoring maps in their folders"))
    grade.add_argument("--csv-labels", action="store_true",
                       help=N_("add a second header row to grades.csv with the columns' names in the language of "
                               "the report (the first row keeps the English keys scripts read)"))
    add_scene_options(grade)
    add_size(grade, _CHECK_SIZE)
    add_time_limit(grade)
    grade.set_defaults(run=_speaking(run_grade))


def _settings_folder(args: argparse.Namespace) -> Path | None:
    """Where the teacher's bumpkit-homework.toml may set the language: beside the fragment
    shader (run, check) or in the submissions folder (grade)."""
    if getattr(args, "submissions", None) is not None:
        return args.submissions
    return args.frag.parent if getattr(args, "frag", None) is not None else None


def _speaking(run):
    """``run`` in the language chosen (:func:`bumpkit.i18n.choose`), with no OpenGL told
    in it; the driver's and the backends' own words are kept as they are."""
    def speaking(args: argparse.Namespace) -> int:
        from bumpkit import i18n

        folder = _settings_folder(args)
        setting = None
        if folder is not None and folder.is_dir():
            from bumpkit.homework.settings import read_settings

            setting = read_settings(folder).lang
        try:
            language = i18n.choose(args.lang, setting)
        except i18n.LanguageError as err:
            raise InputError(message(err)) from None
        with i18n.speaking(language):  # messages are made in it; the language goes with the command
            try:
                return run(args)
            except GLUnavailableError as err:
                raise GLUnavailableError(tr(
                    "no OpenGL 4.1 to draw your shaders with: {reason} (what to do: install the packages named there, "
                    "or run on a machine with a GPU driver or Mesa; `bumpkit info` shows what was tried)",
                    reason=" ".join(str(err).split()))) from err

    speaking.__name__ = speaking.__qualname__ = run.__name__
    return speaking


def run_init(args: argparse.Namespace) -> int:
    from bumpkit.homework.starter import init_folder

    for path in init_folder(args.dir, force=args.force):
        print(path)
    print(tr("next: cd {folder} && bumpkit homework run   (then edit ggsample09.frag and run bumpkit homework check)",
             folder=args.dir), file=sys.stderr)
    return 0


def _given_inputs(args: argparse.Namespace) -> list[Path]:
    """The input files named on the command line (the session adds the default maps)."""
    return [p for p in (args.vert, args.frag, args.color, args.height) if p is not None]


_BUILTIN_NOTES = {"colour map": N_("note: no ./{file} here: using the built-in planet colour map"),
                  "height map": N_("note: no ./{file} here: using the built-in planet height map")}


def _map_path(given: Path | None, default: str, what: str) -> Path | None:
    if given is not None:
        return given
    if Path(default).is_file():
        return Path(default)
    print(tr(_BUILTIN_NOTES[what], file=default), file=sys.stderr)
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
            print(f"bumpkit: {' '.join(said(err).split())}", file=sys.stderr)
            status["code"] = err.exit_code
        if args.watch:
            print(tr("[{time}] watching {vert} and {frag} (Ctrl-C stops)", time=time.strftime("%H:%M:%S"),
                     vert=args.vert, frag=args.frag), file=sys.stderr)
            sys.stderr.flush()
        sys.stdout.flush()

    try:
        if not args.watch:
            once()
            return status["code"]
        if args.watch_iterations is not None and args.watch_iterations < 1:
            raise InputError(Text(N_("--watch-iterations {watch_iterations}: must be at least 1"), watch_iterations=args.watch_iterations))  # tests' option: English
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
                from bumpkit.i18n import shown

                print(shown(note), file=sys.stderr)
            print(output)
            if blank:
                print(tr("warning: nothing was drawn (every pixel is the background): does the vertex shader set "
                         "gl_Position = mc * pv?"), file=sys.stderr)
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

        settings = read_settings(args.frag.parent)
        level, note = hint_level(args.hint, max_hint=args.max_hint, settings=settings)
        drawing = session.build()
        for phase in CHECK_PHASES:
            drawing.frame(phase, send=False)  # kept there: only the result crosses
        result = drawing.judge(None, CHECK_PHASES, Thresholds(), heat_map_name=str(diff))
        print("\n".join(result.report(level, note)))
        if settings.record_hints and not result.passed:
            from bumpkit.homework.hint_record import record_hint_level

            record, highest = record_hint_level(args.frag.parent, level, protect=session.inputs)
            print(tr("hint level {level} shown; the highest so far ({highest}) is kept in {file} for your teacher",
                     level=level, highest=highest, file=record))
        sys.stdout.flush()  # the verdict first: the heat map takes longer to write
        save_picture(diff, result.montage, protect=session.inputs)
        print(tr("heat map: {file} (a row per phase: yours, the answer, the difference)", file=diff))
        return 0 if result.passed else 1

    return _go(args, session, attempt)


def run_grade(args: argparse.Namespace) -> int:
    from bumpkit.commands.progress import progress_bar
    from bumpkit.homework.class_grading import default_jobs, grade_class
    from bumpkit.homework.class_report import OUTPUT_FILES, ClassReport
    from bumpkit.homework.exports import DEFAULT_ASSIGNMENT
    from bumpkit.homework.grade import summary
    from bumpkit.homework.rubric import read_rubric
    from bumpkit.homework.submissions import read_download
    from bumpkit.homework.watchdog import time_limit

    out = args.output_dir
    rubric = read_rubric(args.rubric)
    limit = time_limit(args.time_limit)
    jobs = args.jobs or default_jobs()
    with read_download(args.submissions, layout=args.layout, roster=args.roster, skip=(out,)) as download:
        check_outputs(own=[out / name for name in OUTPUT_FILES], protect=[p for p in (args.roster, args.rubric) if p])
        report = ClassReport(out, download.submissions, rubric=rubric, assignment=args.assignment or DEFAULT_ASSIGNMENT)
        with progress_bar() as progress:
            bar = progress.add_task(tr("grading"), total=len(download.submissions))
            for index, grade in grade_class(download.submissions, jobs=jobs, time_limit=limit, size=args.size, nz=args.nz,
                                            normal_format=args.normal_format, builtin_maps=args.builtin_maps):
                report.add(index, grade)
                progress.update(bar, description=tr("graded {name}", name=grade.name))
                progress.advance(bar)
        written = report.finish(labels=args.csv_labels)
    print(tr("graded {summary} ({layout} layout, time limit {seconds} s per frame); report: {csv}, {html}",
             summary=summary(report.grades), layout=download.layout, seconds=f"{limit:g}", csv=written[0],
             html=written[1]))
    print(tr("for the platform: {files}", files=tr(", ").join(str(p) for p in written[2:])))
    return 0
