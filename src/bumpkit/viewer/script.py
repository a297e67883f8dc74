"""``bumpkit view --script FILE``: a viewer session as a list of commands, one a line.

Blank lines and ``#`` comments are skipped; arguments are split like a shell's (quote a
path with spaces). The whole file is checked before the window opens: an unknown command,
a wrong argument or an unknown technique stops with ``FILE:LINE: problem``. Commands run at
the start of a frame, in order, until one that waits (``frames``, ``wait``, ``click``,
``drag``, ``key``, ``close``, ``quit``); one that fails while running (a parameter out of
range, a missing map file, a widget not on screen) also stops the viewer with
``FILE:LINE: problem`` (exit status 1).

Pacing
    ``frames N`` (draw N frames first), ``wait SECONDS`` (wall time)
Techniques
    ``technique NAME``, ``param NAME VALUE`` (the left or only half; VALUE as ``--set``
    takes it: a number, a comma list, an option name); ``right-technique``,
    ``right-param`` for the right half; ``split on|off``, ``divider FRACTION``, ``swap``
Scene
    ``light AZIMUTH ELEVATION`` (degrees), ``phase T``, ``play``, ``pause``, ``speed K``,
    ``orbit DX DY``, ``pan DX DY`` (pixels), ``zoom NOTCHES``, ``reset-camera``,
    ``material NAME``, ``color PATH``, ``height PATH``, ``drop PATH`` (as a file dropped on
    the window), ``mesh NAME|PATH``, ``frame-mesh``, ``panel on|off``, ``hot-reload on|off``
Look and camera (as ``bumpkit render``'s options of the same names)
    ``lighting blinn-phong|pbr``, ``tone-map none|aces|neutral`` (both halves, every object
    of a model), ``environment default|none|PATH``, ``background env|color``, ``view
    AZIMUTH ELEVATION`` (degrees), ``distance D``, ``fov DEGREES``, ``frame-model`` (fit the
    model at the current angles and field of view), ``file-camera N``
The real widgets and keys
    ``click KEY`` presses a panel widget by its key (``split``, ``technique:left:NAME``,
    ``param:right:NAME``, ``tab:right``, ...: :class:`~bumpkit.viewer.panel.Panel` lists
    them); ``drag KEY FRACTION`` presses a slider at that fraction of its width;
    ``key NAME`` presses a shortcut (escape, f12, shift+f12, space, v, r, h); ``close``
    acts as the window's close button; ``resize W H`` resizes the window (window units);
    ``view-click X Y [ctrl]`` clicks pixel (X, Y) of the view's frame (row 0 at the top),
    with Ctrl held if asked (which explains that pixel)
Output
    ``screenshot PATH [window|view]`` (the window as shown, panel included, or the view's
    frame alone; PNG, JPEG, WebP or TIFF as PATH's extension says), ``save-state PATH``
    (the state as JSON), ``quit``. A PATH that exists is refused before the window opens
    unless ``bumpkit view --force``.
"""

from __future__ import annotations

import json
import math
import shlex
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from bumpkit import validation
from bumpkit.errors import BumpkitError, InputError
from bumpkit.io._text import cannot_read
from bumpkit.scenes.options import VIEWER_CONTROLS
from bumpkit.techniques import get_technique
from bumpkit.viewer.clock import SPEED_RANGE
from bumpkit.i18n import N_, Text


# argument parsers: (text, the command's name) -> value; the checks are bumpkit.validation's,
# so a value a script refuses is refused with the same message by --time, a scene file, the API
def _count(text: str, what: str) -> int:
    return validation.whole_number(text, what)


def _number(text: str, what: str) -> float:
    return validation.number(text, what)


def _seconds(text: str, what: str) -> float:
    return validation.seconds(text, what)


def _fraction(text: str, what: str) -> float:
    return validation.number(text, what, low=0.0, high=1.0)


def _speed(text: str, what: str) -> float:
    return validation.number(text, "animation speed", low=SPEED_RANGE[0], high=SPEED_RANGE[1])


def _window_side(text: str, what: str) -> int:
    return validation.whole_number(text, "window size", low=1, high=validation.MAX_FRAME_SIDE)


def _on_off(text: str, what: str) -> bool:
    return validation.boolean(text, what)


def _text(text: str, what: str) -> str:
    return text


def _technique(text: str, what: str) -> str:
    get_technique(text)
    return text


KEYS = ("escape", "f12", "shift+f12", "space", "v", "r", "h")
"""The viewer's shortcuts, as ``key`` takes them."""


def _key(text: str, what: str) -> str:
    return validation.choice(text, "key", KEYS)


def _picture_path(text: str, what: str) -> str:
    from bumpkit.io import picture_format

    picture_format(text)  # the format follows the name: .png, .jpg, .webp, .tif ...
    return text


def _modifier(text: str, what: str) -> str:
    return validation.choice(text, what, ("ctrl",))


def _kind(text: str, what: str) -> str:
    return validation.choice(text, "screenshot kind", ("window", "view"))


@dataclass(frozen=True)
class Command:
    """A script command: the checks of its required and optional arguments, and what it does
    (``run(runner, app, state, args)``)."""

    required: tuple
    optional: tuple
    run: Callable
    check: Callable | None = None  # the arguments together, when the script is read


def _option_command(option) -> Command:
    """A scene option's viewer control as a command (:data:`bumpkit.scenes.options.VIEWER_CONTROLS`):
    its arguments make the value (one, or a list), checked when the script is read as
    ``--NAME`` checks it, and set by :meth:`~bumpkit.viewer.state.ViewerState.set_option`."""
    def value(args):
        return args[0] if option.viewer.arity == 1 else list(args)

    return Command((_text,) * option.viewer.arity, (),
                   lambda r, app, state, args: state.set_option(option.name, value(args)),
                   check=lambda args: option.parse(value(args), primitives=True))


COMMANDS: dict[str, Command] = {
    "frames": Command((_count,), (), lambda r, app, state, args: setattr(r, "_frames_left", max(args[0] - 1, 0))),
    "wait": Command((_seconds,), (), lambda r, app, state, args: setattr(r, "_until", r._clock() + args[0])),
    "technique": Command((_technique,), (), lambda r, app, state, args: state.set_technique("left", args[0])),
    "right-technique": Command((_technique,), (), lambda r, app, state, args: state.set_technique("right", args[0])),
    "param": Command((_text, _text), (), lambda r, app, state, args: state.set_param("left", args[0], args[1])),      # checked by the parameter: a number, a comma list, an option
    "right-param": Command((_text, _text), (), lambda r, app, state, args: state.set_param("right", args[0], args[1])),
    "split": Command((_on_off,), (), lambda r, app, state, args: state.set_split(args[0])),
    "divider": Command((_fraction,), (), lambda r, app, state, args: state.set_divider(args[0])),
    "swap": Command((), (), lambda r, app, state, args: state.swap_sides()),
    "light": Command((_number, _number), (), lambda r, app, state, args: state.set_light_angles(math.radians(args[0]), math.radians(args[1]))),
    "play": Command((), (), lambda r, app, state, args: setattr(state.clock, "playing", True)),
    "pause": Command((), (), lambda r, app, state, args: setattr(state.clock, "playing", False)),
    "speed": Command((_speed,), (), lambda r, app, state, args: state.clock.set_speed(args[0])),
    "orbit": Command((_number, _number), (), lambda r, app, state, args: setattr(state, "orbit", state.orbit.orbited(*args))),
    "pan": Command((_number, _number), (), lambda r, app, state, args: setattr(state, "orbit", state.orbit.panned(*args, app.view_height))),
    "zoom": Command((_number,), (), lambda r, app, state, args: setattr(state, "orbit", state.orbit.zoomed(args[0]))),
    "reset-camera": Command((), (), lambda r, app, state, args: state.reset_camera()),
    "drop": Command((_text,), (), lambda r, app, state, args: state.drop(args[0])),
    "frame-mesh": Command((), (), lambda r, app, state, args: state.frame_mesh()),
    "lighting": Command((_text,), (), lambda r, app, state, args: state.set_look("lighting", args[0])),
    "tone-map": Command((_text,), (), lambda r, app, state, args: state.set_look("tone_map", args[0])),
    "frame-model": Command((), (), lambda r, app, state, args: state.frame_model()),
    "panel": Command((_on_off,), (), lambda r, app, state, args: setattr(state, "panel_visible", args[0])),
    "hot-reload": Command((_on_off,), (), lambda r, app, state, args: setattr(state, "watch_shaders", args[0])),
    "click": Command((_text,), (), lambda r, app, state, args: r._press(app, args[0], 0.5)),
    "drag": Command((_text, _number), (), lambda r, app, state, args: r._press(app, args[0], min(max(args[1], 0.0), 1.0))),
    "key": Command((_key,), (), lambda r, app, state, args: r._press_key(args[0])),
    "view-click": Command((_count, _count), (_modifier,), lambda r, app, state, args: r._click_view(app, args[0], args[1], ctrl=len(args) > 2)),
    "close": Command((), (), lambda r, app, state, args: app.request_close()),
    "resize": Command((_window_side, _window_side), (), lambda r, app, state, args: app.request_resize(*args)),
    "screenshot": Command((_picture_path,), (_kind,), lambda r, app, state, args: state.request_screenshot(args[1] if len(args) > 1 else "window", args[0], strict=True)),
    "save-state": Command((_text,), (), lambda r, app, state, args: write_state(app, Path(args[0]))),
    "quit": Command((), (), lambda r, app, state, args: state.request_quit()),
    **{command: _option_command(option) for command, option in VIEWER_CONTROLS.items()},
}
"""Every script command: its arguments' checks and its action, in one table (the scene
options' controls from their declaration)."""


@dataclass(frozen=True)
class Step:
    line: int
    command: str
    args: tuple


@dataclass(frozen=True)
class Script:
    path: Path
    steps: tuple[Step, ...]

    def outputs(self) -> list[Path]:
        return [Path(s.args[0]) for s in self.steps if s.command in ("screenshot", "save-state")]


def parse_script(path) -> Script:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(Text(N_("{path}: script not found"), path=path)) from None
    except OSError as exc:
        raise cannot_read(path, exc) from None
    except UnicodeDecodeError as exc:
        raise InputError(Text(N_("{path}: cannot read the script: {exc}"), path=path, exc=exc)) from None
    steps = []
    for number, line in enumerate(text.splitlines(), start=1):
        try:
            words = shlex.split(line, comments=True)
        except ValueError as exc:
            raise InputError(Text(N_("{path}:{number}: {exc}"), path=path, number=number, exc=exc)) from None
        if not words:
            continue
        command, args = words[0], words[1:]
        if command not in COMMANDS:
            raise InputError(Text(N_("{path}:{number}: unknown command {command}; commands: {names}"), path=path, number=number, command=repr(command), names=', '.join(COMMANDS)))
        required, optional = COMMANDS[command].required, COMMANDS[command].optional
        if not (len(required) <= len(args) <= len(required) + len(optional)):
            count = f"{len(required)}" + (f" or {len(required) + len(optional)}" if optional else "")
            raise InputError(Text(N_("{path}:{number}: {command} takes {count} argument(s), got {count2}"), path=path, number=number, command=command, count=count, count2=len(args)))
        parsed = []
        try:
            for parser, arg in zip(required + optional, args):
                parsed.append(parser(arg, command))
            if COMMANDS[command].check is not None:
                COMMANDS[command].check(tuple(parsed))
        except BumpkitError as exc:
            raise InputError(Text(N_("{path}:{number}: {exc}"), path=path, number=number, exc=exc)) from None
        steps.append(Step(number, command, tuple(parsed)))
    return Script(path, tuple(steps))


WAITS = {"frames", "wait", "click", "drag", "key", "view-click", "close", "resize", "quit"}
PRESS_PATIENCE = 10
"""Frames a click waits for its widget to get a place on screen."""


class ScriptRunner:
    """Feeds a script's steps to a :class:`~bumpkit.viewer.app.ViewerApp`, frame by frame."""

    def __init__(self, script: Script, *, clock=time.monotonic):
        self.script = script
        self._clock = clock
        self._next = 0
        self._frames_left = 0
        self._until = None
        self.inputs: deque = deque()  # per frame: a function of ImGui's io, or None
        self._press_wanted: tuple[Step, str, float, int] | None = None

    @property
    def finished(self) -> bool:
        return (self._next >= len(self.script.steps) and not self.inputs and self._frames_left == 0
                and self._press_wanted is None)

    def before_frame(self, app) -> None:
        if self._press_wanted is not None:
            step = self._press_wanted[0]
            try:
                self._try_press(app)
            except BumpkitError as err:
                raise InputError(Text(N_("{path}:{line}: {command}: {err}"), path=self.script.path, line=step.line, command=step.command, err=err)) from err
        if self.inputs or self._press_wanted is not None:
            return
        if self._frames_left > 0:
            self._frames_left -= 1
            return
        if self._until is not None:
            if self._clock() < self._until:
                return
            self._until = None
        while self._next < len(self.script.steps):
            step = self.script.steps[self._next]
            self._next += 1
            try:
                self._run(app, step)
            except BumpkitError as err:
                raise InputError(Text(N_("{path}:{line}: {command}: {err}"), path=self.script.path, line=step.line, command=step.command, err=err)) from err
            if step.command in WAITS and step.args != (0,):
                return  # "frames 0" waits for nothing

    def feed(self, io) -> None:
        """Give ImGui this frame's scripted input (a pointer move or button, a key)."""
        event = self.inputs.popleft() if self.inputs else None
        if event is not None:
            event(io)

    def _try_press(self, app) -> None:
        """Press a widget once it has a place on screen: a widget that just appeared (a tab
        bar's tabs) has an empty rectangle for its first frame, and one scrolled out of
        view is scrolled in first."""
        step, key, fraction, frames_left = self._press_wanted
        marks = app.panel.marks
        box = marks.boxes.get(key) if app.state.panel_visible else None
        if box is None or box.empty:
            if frames_left > 0 and (box is not None or key in marks.hidden or key in marks.settling):
                if box is None and key in marks.hidden:
                    marks.reveal(key)  # drawn but scrolled away
                self._press_wanted = (step, key, fraction, frames_left - 1)
                return
            self._press_wanted = None
            known = ", ".join(sorted(marks.boxes)) or "none (the panel is hidden)"
            raise InputError(Text(N_("no panel widget {key} on screen; widgets: {known}"), key=repr(key), known=known))
        self._press_wanted = None
        x, y = box.point(fraction, 0.5)

        def pointer(down):
            def event(io):
                io.add_mouse_pos_event(x, y)
                io.add_mouse_button_event(0, down)
            return event

        # frame 1 moves the pointer, 2 presses, 3 releases (a button acts on release), and
        # frame 4 lets the panel show the result before the next command looks for widgets
        self.inputs.extend([pointer(False), pointer(True), pointer(False), None])

    def _click_view(self, app, x: int, row: int, *, ctrl: bool) -> None:
        """Press and release the left button over pixel (x, row) of the view's frame."""
        from imgui_bundle import imgui

        width, height = app.layout.view_pixels[2:]
        if not (0 <= x < width and 0 <= row < height):
            raise InputError(Text(N_("pixel {x},{row} is outside the {width}x{height} view"), x=x, row=row, width=width, height=height))
        vx, vy, vw, vh = app.layout.view
        px, py = vx + (x + 0.5) * vw / width, vy + (row + 0.5) * vh / height

        def pointer(down):
            def event(io):
                if ctrl:
                    io.add_key_event(imgui.Key.mod_ctrl, True)
                io.add_mouse_pos_event(px, py)
                io.add_mouse_button_event(0, down)
            return event

        def release_ctrl(io):
            if ctrl:
                io.add_key_event(imgui.Key.mod_ctrl, False)

        self.inputs.extend([pointer(False), pointer(True), pointer(False), release_ctrl, None])

    def _press_key(self, name: str) -> None:
        from imgui_bundle import imgui

        shift = name.startswith("shift+")
        key = getattr(imgui.Key, name.removeprefix("shift+"))

        def keys(down):
            def event(io):
                if shift:
                    io.add_key_event(imgui.Key.mod_shift, down)
                io.add_key_event(key, down)
            return event

        self.inputs.extend([keys(True), keys(False), None])

    def _run(self, app, step: Step) -> None:
        self._step = step  # a press that waits for its control names its line
        COMMANDS[step.command].run(self, app, app.state, step.args)

    def _press(self, app, name: str, where: float) -> None:
        """Press the panel control ``name`` at ``where`` (0..1 across it), waiting for it to show."""
        self._press_wanted = (self._step, name, where, PRESS_PATIENCE)
        self._try_press(app)


def write_state(app, path: Path) -> None:
    from bumpkit.io import atomic_output

    data = app.state.snapshot()
    data["shader_errors"] = [line for err in app.watcher.errors.values() for line in err.lines]
    data["renderer"] = app.renderer_name
    data["explain"] = app.explain.snapshot()
    protect = app.state.protected_paths() + ([app.script_path] if app.script_path else [])
    with atomic_output(path, protect=protect) as tmp:
        tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
