"""One viewer frame, with or without a window: input, panel, the scene through the
Renderer, the composite, the panel's pixels, screenshots.

:class:`ViewerApp` draws into its :class:`~bumpkit.viewer.canvas.Canvas`; the window
(:mod:`bumpkit.viewer.window`) copies that to the screen, and the headless tests read it
on an EGL context. The scene is drawn by :meth:`Renderer.render` exactly as ``bumpkit
render`` draws it; the viewer only copies the Renderer's framebuffer into place.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from imgui_bundle import imgui

from bumpkit.errors import BumpkitError, OutputError
from bumpkit.render import Renderer
from bumpkit.render.scene import Scene
from bumpkit.viewer import hot_reload
from bumpkit.viewer.canvas import Canvas
from bumpkit.viewer.imgui_layer import ImGuiLayer
from bumpkit.viewer.panel import WIDTH as PANEL_WIDTH
from bumpkit.viewer.panel import Panel
from bumpkit.viewer.script import Script, ScriptRunner
from bumpkit.viewer.state import ViewerState, initial_state
from bumpkit.viewer.stats import FrameStats

DRAW_FAILURES = (BumpkitError, ValueError, OSError, KeyError)
"""What a draw can fail with that the viewer survives: shader build errors (a bad edit),
missing files, values a texture builder rejects. The half shows nothing and the panel
says why."""
DIVIDER_GRAB = 6.0
"""How close (window units) to the divider a press must be to drag it."""


@dataclass
class ViewerOptions:
    """What ``bumpkit view`` (or the demo) starts with."""

    scene: Scene
    left: tuple[str, dict] = field(default_factory=lambda: ("ggsample09-bump", {}))  # technique, values
    right: tuple[str, dict] | None = None               # None: another technique
    split: bool = False
    view_size: tuple[int, int] = (640, 480)
    stage_name: str = "sphere"                          # the stage ``scene`` was built on
    mesh: str | None = None                             # a mesh choice or model file instead
    playing: bool = True
    phase: float = 0.0
    script: Script | None = None
    screenshot_dir: Path = Path(".")
    protect: tuple[Path, ...] = ()

    def window_size(self) -> tuple[int, int]:
        """The window that shows a ``view_size`` frame beside the panel."""
        return self.view_size[0] + PANEL_WIDTH, self.view_size[1]

    def initial_state(self) -> ViewerState:
        state = initial_state(self.scene, left=self.left, right=self.right, split=self.split,
                              stage_name=self.stage_name, mesh=self.mesh, playing=self.playing, phase=self.phase)
        state.map_files.extend(self.protect)
        return state


@dataclass(frozen=True)
class Layout:
    """Where the panel and the view are, in window units (y down) and canvas pixels (y up)."""

    panel: tuple[float, float, float, float] | None   # x, y, w, h in window units
    view: tuple[float, float, float, float]           # x, y, w, h in window units
    view_pixels: tuple[int, int, int, int]            # x, y, w, h in canvas pixels, y up

    def contains(self, x: float, y: float) -> bool:
        vx, vy, vw, vh = self.view
        return vx <= x < vx + vw and vy <= y < vy + vh


def layout(display: tuple[float, float], scale: tuple[float, float], panel_visible: bool) -> Layout:
    """Panel on the left, full height; the view takes the rest of the window."""
    width, height = display
    panel_w = min(float(PANEL_WIDTH), width - 1.0) if panel_visible else 0.0
    view = (panel_w, 0.0, max(width - panel_w, 1.0), max(height, 1.0))
    sx, sy = scale
    canvas_h = round(height * sy)
    x0, x1 = round(view[0] * sx), round((view[0] + view[2]) * sx)
    y1 = round((view[1] + view[3]) * sy)
    pixels = (x0, canvas_h - y1, max(x1 - x0, 1), max(y1 - round(view[1] * sy), 1))
    return Layout((0.0, 0.0, panel_w, height) if panel_visible else None, view, pixels)


class ViewerApp:
    def __init__(self, ctx, options: ViewerOptions, *, window=None, state: ViewerState | None = None):
        from bumpkit.gl import query_info

        self.ctx = ctx
        self.options = options
        self.state = state if state is not None else options.initial_state()
        self.renderer = Renderer(ctx, size=options.view_size)
        self.canvas = Canvas(ctx)
        self.watcher = hot_reload.ShaderWatcher(self.renderer.programs)
        self.watcher.track(hot_reload.package_shader_names())
        self.stats = FrameStats(ctx)
        info = query_info(ctx)
        self.software = info.software
        self.renderer_name = f"{info.renderer} ({info.version})"
        self.screenshot_dir = Path(options.screenshot_dir)
        self.script_path = options.script.path if options.script else None
        self.runner = ScriptRunner(options.script) if options.script else None
        self.window = window
        self.imgui = ImGuiLayer(window)
        if self.runner is not None:
            # scripted clicks and keys arrive in consecutive frames: every event must
            # count in the frame it is given
            imgui.get_io().config_input_trickle_event_queue = False
        self.panel = Panel(self)
        self.layout = layout(options.view_size, (1.0, 1.0), False)
        self._drag: tuple[str, int] | None = None
        self.draw_keys: dict[str, tuple] = {}
        self.frames = 0

    @property
    def view_height(self) -> float:
        return self.layout.view[3]

    # --- one frame -----------------------------------------------------------------------
    def frame(self, canvas_size: tuple[int, int], seconds: float) -> None:
        """Draw one frame of ``seconds`` (the previous frame's wall time) into the canvas."""
        state = self.state
        self.stats.tick(seconds)
        if self.runner is not None:
            self.runner.before_frame(self)
        if state.watch_shaders:
            self.watcher.poll()
        self.imgui.new_frame(display_size=canvas_size, seconds=seconds, before=self._scripted_input)
        io = imgui.get_io()
        display = (io.display_size.x, io.display_size.y)
        scale = (io.display_framebuffer_scale.x, io.display_framebuffer_scale.y)
        self.layout = layout(display, scale, state.panel_visible)
        if state.panel_visible:
            self.panel.draw(*self.layout.panel)
        else:
            self.panel.boxes = {}
        self._keys(io)
        self._mouse(io)
        state.clock.advance(seconds)

        self.canvas.resize(canvas_size)
        self._draw_scene()
        self._screenshots("view")
        self.imgui.render_into(self.canvas.fbo)
        self._screenshots("window")
        self.frames += 1

    def _scripted_input(self, io) -> None:
        if self.runner is not None:
            self.runner.feed(io)

    def request_resize(self, width: int, height: int) -> None:
        """Resize the window (window units); the view follows. Headless, the caller
        chooses the canvas size, so this does nothing."""
        if self.window is not None:
            import glfw

            glfw.set_window_size(self.window, max(int(width), 1), max(int(height), 1))

    def request_close(self) -> None:
        """As the window's close button: the loop ends after this frame (status 0)."""
        if self.window is not None:
            import glfw

            glfw.set_window_should_close(self.window, True)
        else:
            self.state.request_quit()

    def _draw_scene(self) -> None:
        state = self.state
        x, y, w, h = self.layout.view_pixels
        self.renderer.resize((w, h))
        scene = state.scene()
        with self.stats.gpu_timer():
            for name in state.visible_sides():
                side = state.side(name)
                params = side.params()
                # what was drawn: a failed draw is retried when this changes or a file does
                key = (name, side.technique, repr(sorted(params.items())), state.mesh_name, id(state.maps))
                self.draw_keys[name] = key
                if not self.watcher.blocked(key):
                    try:
                        self.renderer.render(scene, side.spec, state.clock.phase, params)
                    except DRAW_FAILURES as exc:
                        self.watcher.record_failure(key, exc)
                    else:
                        self.canvas.keep_frame(name, self.renderer)
                        continue
                self.canvas.blank_frame(name, self.renderer.size)
        self.canvas.clear()
        divider = round(state.divider * w) if state.split else None
        self.canvas.composite(self.layout.view_pixels, divider)

    def draw_failure(self, side: str):
        """Why a half shows nothing (its program never built, or drawing failed), or None."""
        key = self.draw_keys.get(side)
        return self.watcher.unbuilt.get(key) if key is not None else None

    def recipes_of(self, side: str) -> set:
        """The programs a half draws with (one per pass for multi-pass techniques)."""
        s = self.state.side(side)
        scene, params, tech = self.state.scene(), s.params(), s.spec
        try:
            recipes = {tech.recipe(scene, params)}
            recipes.update(tech.recipe(scene, params, extra=p.defines) for p in tech.passes)
        except BumpkitError:
            return set()
        return recipes

    # --- input ---------------------------------------------------------------------------
    def _keys(self, io) -> None:
        if io.want_capture_keyboard:
            return
        state = self.state
        if imgui.is_key_pressed(imgui.Key.escape, False):
            state.request_quit()
        if imgui.is_key_pressed(imgui.Key.f12, False):
            state.request_screenshot("view" if io.key_shift else "window")
        if imgui.is_key_pressed(imgui.Key.space, False):
            state.toggle_play()
        if imgui.is_key_pressed(imgui.Key.v, False):
            state.set_split(not state.split)
        if imgui.is_key_pressed(imgui.Key.r, False):
            state.reset_camera()
        if imgui.is_key_pressed(imgui.Key.h, False):
            state.panel_visible = not state.panel_visible

    def _mouse(self, io) -> None:
        """Left-drag orbits (or moves the divider when pressed on it), right/middle-drag or
        Shift+left pans, the wheel zooms; only when the press is in the view, not the panel."""
        state = self.state
        mx, my = io.mouse_pos.x, io.mouse_pos.y
        vx, _, vw, vh = self.layout.view
        if self._drag is None and not io.want_capture_mouse and self.layout.contains(mx, my):
            if imgui.is_mouse_clicked(0):
                divider_x = vx + state.divider * vw
                if state.split and abs(mx - divider_x) <= DIVIDER_GRAB:
                    self._drag = ("divider", 0)
                else:
                    self._drag = ("pan" if io.key_shift else "orbit", 0)
            elif imgui.is_mouse_clicked(1) or imgui.is_mouse_clicked(2):
                self._drag = ("pan", 1 if imgui.is_mouse_clicked(1) else 2)
            if io.mouse_wheel:
                state.orbit = state.orbit.zoomed(io.mouse_wheel)
        if self._drag is None:
            return
        mode, button = self._drag
        if not imgui.is_mouse_down(button):
            self._drag = None
            return
        dx, dy = io.mouse_delta.x, io.mouse_delta.y
        if mode == "divider":
            state.set_divider(min(max((mx - vx) / vw, 0.0), 1.0))
        elif mode == "orbit" and (dx or dy):
            state.orbit = state.orbit.orbited(dx, dy)
        elif mode == "pan" and (dx or dy):
            state.orbit = state.orbit.panned(dx, dy, vh)

    # --- screenshots ---------------------------------------------------------------------
    def _screenshots(self, kind: str) -> None:
        requests = [r for r in self.state.screenshots if r.kind == kind]
        if not requests:
            return
        self.state.screenshots = [r for r in self.state.screenshots if r.kind != kind]
        image = self.canvas.read(self.layout.view_pixels if kind == "view" else None)
        if kind == "window":
            image[..., 3] = 255  # what the screen shows; the frame's own alpha stays in "view"
        for request in requests:
            try:
                path = self._write_screenshot(request.path, image)
            except BumpkitError as err:
                if request.strict:
                    raise
                self.state.notify(str(err), error=True)
            else:
                self.state.saved.append(path)
                self.state.notify(f"saved {path}")

    def _write_screenshot(self, path: Path | None, image) -> Path:
        from bumpkit.io import write_png

        if path is None:
            path = self._next_screenshot_path()
        protect = self.state.protected_paths() + ([self.script_path] if self.script_path else [])
        write_png(path, image, protect=protect)
        return Path(path)

    def _next_screenshot_path(self) -> Path:
        folder = self.screenshot_dir
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"{folder}: cannot create the screenshot folder: {exc.strerror or exc}") from exc
        number = 1
        while (folder / f"bumpkit-view-{number:04d}.png").exists():
            number += 1
        return folder / f"bumpkit-view-{number:04d}.png"

    def release(self) -> None:
        self.imgui.shutdown()
        self.canvas.release()
        self.renderer.release()
