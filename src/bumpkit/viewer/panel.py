"""The ImGui panel: every control is built from data (the technique catalogue, the built-in
materials, the mesh choices), so new techniques and parameters appear without changes here.

Each control also records where it was drawn under a stable key (``split``,
``technique:left:ggsample09``, ``param:right:normal_scale``, ...): ``click`` and ``drag``
in ``--script`` files press the real widgets through these.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from imgui_bundle import imgui

from bumpkit.errors import BumpkitError
from bumpkit.techniques import CATALOGUE, Choice, Technique
from bumpkit.viewer import light as light_math
from bumpkit.viewer import sources
from bumpkit.viewer.clock import SPEED_RANGE
from bumpkit.viewer.state import LIGHT

WIDTH = 340
"""Panel width in window units (logical pixels)."""
GIZMO_RADIUS = 48.0
LABEL_WIDTH = 110.0
"""Room kept right of each slider for its label."""
TECHNIQUE_ROWS = 10
"""Rows of the technique list before it scrolls (the catalogue grows)."""
RED = imgui.ImVec4(1.0, 0.45, 0.4, 1.0)
AMBER = imgui.ImVec4(1.0, 0.8, 0.35, 1.0)
GREY = imgui.ImVec4(0.7, 0.7, 0.7, 1.0)
_OPEN = imgui.TreeNodeFlags_.default_open
_SECTION = re.compile(r"§\s*(\d+(?:\.\d+)*)")


def section_key(technique: Technique) -> tuple:
    """Order techniques by their first lecture section (§5.5 before §10), keeping those of
    one section together in catalogue order."""
    match = _SECTION.search(technique.section)
    numbers = tuple(int(n) for n in match.group(1).split(".")) if match else (math.inf,)
    return numbers, technique.section, list(CATALOGUE).index(technique.name)


@dataclass(frozen=True)
class Box:
    """A widget's rectangle in window units (y down, ImGui's convention)."""

    x0: float
    y0: float
    x1: float
    y1: float

    def point(self, fx: float = 0.5, fy: float = 0.5) -> tuple[float, float]:
        return self.x0 + fx * (self.x1 - self.x0), self.y0 + fy * (self.y1 - self.y0)


class Panel:
    def __init__(self, app):
        self.app = app
        self.state = app.state
        self.boxes: dict[str, Box] = {}
        self._path_text = ""
        self._model_text = ""
        self._pending: dict[str, object] = {}
        self.hidden: set[str] = set()
        self._reveal: set[str] = set()
        self._shown_selection: dict[tuple, str] = {}
        self._failure_shown = False

    # --- helpers -----------------------------------------------------------------------
    def _mark(self, key: str, *, framed: bool = False) -> None:
        """Record where the last widget is, if it is on screen (a scrolled-away one is
        listed in ``hidden``; :meth:`reveal` scrolls it into view). ``framed``: a slider or
        combo, whose rectangle is its frame without the label beside it."""
        if key in self._reveal:
            self._reveal.discard(key)
            imgui.set_scroll_here_y(0.5)
        if imgui.is_item_visible():
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            right = min(hi.x, lo.x + imgui.calc_item_width()) if framed else hi.x
            self.boxes[key] = Box(lo.x, lo.y, right, hi.y)
        else:
            self.hidden.add(key)

    def reveal(self, key: str) -> None:
        """Scroll the widget ``key`` into view in the next frame."""
        self._reveal.add(key)

    def _attempt(self, action, *args) -> None:
        """Run an action; a bad file or value becomes the panel's message, not a crash."""
        try:
            action(*args)
        except BumpkitError as err:
            self.state.notify(str(err), error=True)

    def _button(self, label: str, key: str) -> bool:
        pressed = imgui.button(label)
        self._mark(key)
        return pressed

    # --- the panel ---------------------------------------------------------------------
    def draw(self, x: float, y: float, width: float, height: float) -> None:
        self.boxes = {}
        self.hidden = set()
        imgui.set_next_window_pos((x, y))
        imgui.set_next_window_size((width, height))
        flags = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize | imgui.WindowFlags_.no_collapse
                 | imgui.WindowFlags_.no_saved_settings)
        imgui.begin("bumpkit view", None, flags)
        imgui.push_item_width(-LABEL_WIDTH)
        self._message()
        failures = [err for err in self.app.watcher.errors.values()]
        failures += [err for err in map(self.app.draw_failure, self.state.visible_sides()) if err is not None]
        failing = bool(failures)
        if failing:  # seen without scrolling; the Shaders section has the whole log
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(RED, f"shader: {failures[0].lines[0] if failures[0].lines else failures[0]}")
            imgui.pop_text_wrap_pos()
        sections = (("Technique", True, self._techniques), ("Compare", True, self._compare),
                    ("Light", True, self._light), ("Animation", True, self._animation), ("Maps", False, self._maps),
                    ("Mesh", False, self._mesh), ("Camera", False, self._camera), ("Shaders", False, self._shaders),
                    ("Performance", True, self._performance), ("Screenshot", True, self._screenshot))
        for title, is_open, body in sections:
            if title == "Shaders" and failing and not self._failure_shown:
                imgui.set_next_item_open(True)  # a broken shader opens its section (once per failure)
            if title == "Shaders":
                self._failure_shown = failing
            shown = imgui.collapsing_header(title, _OPEN if is_open else 0)
            self._mark(f"header:{title.lower()}")
            if shown:
                body()
        imgui.pop_item_width()
        imgui.end()

    def _message(self) -> None:
        message = self.state.message
        if message is not None:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(RED if message.error else GREY, message.text)
            imgui.pop_text_wrap_pos()
            imgui.separator()

    # --- technique and parameters ------------------------------------------------------
    def _techniques(self) -> None:
        if not self.state.split:
            self._side("left")
            return
        if imgui.begin_tab_bar("sides"):
            for side in ("left", "right"):
                selected, _ = imgui.begin_tab_item(f"{side.capitalize()} half###tab-{side}")
                self._mark(f"tab:{side}")
                if selected:
                    self._side(side)
                    imgui.end_tab_item()
            imgui.end_tab_bar()

    def _side(self, side_name: str) -> None:
        side = self.state.side(side_name)
        imgui.push_id(side_name)
        rows = len(CATALOGUE) + len({t.section for t in CATALOGUE.values()})
        height = min(rows, TECHNIQUE_ROWS) * imgui.get_text_line_height_with_spacing() + 8.0
        revealing = any(key.startswith(f"technique:{side_name}:") for key in self._reveal)
        imgui.begin_child("techniques", (0.0, height), imgui.ChildFlags_.borders)
        shown = (side_name, self.state.split)  # the list is another widget in split view
        if self._shown_selection.get(shown) != side.technique:  # new or changed elsewhere: show it
            self._shown_selection[shown] = side.technique
            self.reveal(f"technique:{side_name}:{side.technique}")
        last_section = None
        for tech in sorted(CATALOGUE.values(), key=section_key):
            if tech.section != last_section:
                imgui.text_disabled(tech.section)
                last_section = tech.section
            clicked, _ = imgui.selectable(f"{tech.title}##{tech.name}", side.technique == tech.name)
            self._mark(f"technique:{side_name}:{tech.name}")
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"{tech.name} ({tech.section}): {tech.summary}")
            if clicked:
                self._attempt(side.select, tech.name)
        imgui.end_child()
        if revealing:  # the list itself may be scrolled out of the panel
            imgui.set_scroll_here_y(0.5)
        spec = side.spec
        imgui.text_wrapped(spec.summary)
        if not spec.parameters:
            imgui.text_disabled("(no parameters of its own)")
        for p in spec.parameters:
            self._parameter(side_name, side, p)
        core = [p for p in spec.all_parameters() if p not in spec.parameters and p.name != LIGHT]
        if core and imgui.tree_node("Lighting core (§1)"):
            for p in core:
                self._parameter(side_name, side, p)
            imgui.tree_pop()
        if self._button("Reset parameters", f"reset-params:{side_name}"):
            side.reset_params()
        imgui.pop_id()

    def _parameter(self, side_name: str, side, p) -> None:
        """One widget per parameter: a combo for a choice, a slider (one per component) for a
        number, logarithmic over wide ranges. Parameters that rebuild a texture (a blur, a
        cube map's size) apply when the slider is let go, not at every step of a drag."""
        key = f"param:{side_name}:{p.name}"
        value = self._pending.get(key, side.value(p.name))
        if isinstance(p, Choice):
            options = list(p.options)
            changed, index = imgui.combo(p.name, options.index(value) if value in options else 0, options)
            self._mark(key, framed=True)
            self._parameter_tooltip(p, f"options: {', '.join(options)}; default {p.default}")
            if changed:
                self._attempt(side.set_param, p.name, options[index])
            return
        flags = imgui.SliderFlags_.always_clamp
        if p.minimum > 0 and p.maximum / p.minimum >= 100.0:
            flags |= imgui.SliderFlags_.logarithmic
        if p.components == 1:
            changed, new = imgui.slider_float(p.name, float(value), float(p.minimum), float(p.maximum), "%.3g", flags)
        else:
            slider = {2: imgui.slider_float2, 3: imgui.slider_float3, 4: imgui.slider_float4}[p.components]
            changed, new = slider(p.name, [float(v) for v in value], float(p.minimum), float(p.maximum), "%.3g", flags)
            new = tuple(new)
        self._mark(key, framed=True)
        default = p.default if p.components == 1 else ", ".join(f"{v:g}" for v in p.default)
        self._parameter_tooltip(p, f"range {p.minimum:g} .. {p.maximum:g}, default {default}")
        if imgui.is_item_clicked(imgui.MouseButton_.right):
            changed, new = True, p.default
            self._pending.pop(key, None)
            self._attempt(side.set_param, p.name, new)
            return
        if p.texture is None:
            if changed:
                self._attempt(side.set_param, p.name, new)
            return
        if changed:
            self._pending[key] = new
        if imgui.is_item_deactivated_after_edit() and key in self._pending:
            self._attempt(side.set_param, p.name, self._pending.pop(key))

    def _parameter_tooltip(self, p, facts: str) -> None:
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"{p.help}\n{facts} (right-click: default; Ctrl+click: type a value)")

    def _compare(self) -> None:
        changed, on = imgui.checkbox("Split view (V)", self.state.split)
        self._mark("split")
        if changed:
            self.state.set_split(on)
        if not self.state.split:
            imgui.text_disabled("two techniques or two parameter sets, side by side")
            return
        changed, fraction = imgui.slider_float("Divider", self.state.divider, 0.0, 1.0, "%.2f")
        self._mark("divider", framed=True)
        if changed:
            self._attempt(self.state.set_divider, min(max(fraction, 0.0), 1.0))
        imgui.same_line()
        if self._button("Swap", "swap"):
            self.state.swap_sides()
        left, right = self.state.left.spec, self.state.right.spec
        imgui.text_disabled(f"left: {left.name} | right: {right.name}; drag the line in the view")

    # --- light ---------------------------------------------------------------------------
    def _light(self) -> None:
        if self.state.split:
            imgui.text("Moves:")
            for which in ("both", "left", "right"):
                imgui.same_line()
                if imgui.radio_button(f"{which}##light", self.state.light_sides == which):
                    self.state.set_light_sides(which)
                self._mark(f"light-sides:{which}")
        azimuth, elevation = self.state.light_angles()
        changed_a, azimuth = imgui.slider_angle("Azimuth", azimuth, -180.0, 180.0)
        self._mark("light-azimuth", framed=True)
        changed_e, elevation = imgui.slider_angle("Elevation", elevation, -90.0, 90.0)
        self._mark("light-elevation", framed=True)
        if changed_a or changed_e:
            self._attempt(self.state.set_light_angles, azimuth, elevation)
        self._gizmo()
        imgui.same_line()
        imgui.begin_group()
        imgui.text_disabled("drag on the sphere;\nShift: the far side")
        x, y, z = self.state.light
        imgui.text(f"eye-space\n({x:.2f}, {y:.2f}, {z:.2f})")
        if self._button("Reset light", "reset-light"):
            self.state.reset_light()
        imgui.end_group()

    def _gizmo(self) -> None:
        r = GIZMO_RADIUS
        corner = imgui.get_cursor_screen_pos()
        imgui.invisible_button("light gizmo", (2 * r, 2 * r))
        self._mark("light-gizmo")
        cx, cy = corner.x + r, corner.y + r
        if imgui.is_item_active():
            mouse = imgui.get_io().mouse_pos
            u, v = (mouse.x - cx) / r, (cy - mouse.y) / r
            self._attempt(self.state.set_light, light_math.direction_from_disc(u, v, back=imgui.get_io().key_shift))
        draw = imgui.get_window_draw_list()
        draw.add_circle_filled((cx, cy), r, imgui.IM_COL32(40, 44, 52, 255), 48)
        draw.add_circle((cx, cy), r, imgui.IM_COL32(150, 150, 160, 255), 48)
        draw.add_line((cx - r, cy), (cx + r, cy), imgui.IM_COL32(80, 80, 90, 255))
        draw.add_line((cx, cy - r), (cx, cy + r), imgui.IM_COL32(80, 80, 90, 255))
        u, v, behind = light_math.disc_of(self.state.light)
        dot = (cx + u * r, cy - v * r)
        if behind:
            draw.add_circle(dot, 5.0, imgui.IM_COL32(255, 210, 80, 255), 16, 2.0)
        else:
            draw.add_circle_filled(dot, 5.0, imgui.IM_COL32(255, 210, 80, 255), 16)

    # --- animation -----------------------------------------------------------------------
    def _animation(self) -> None:
        clock = self.state.clock
        if self._button("Pause (Space)" if clock.playing else "Play (Space)", "play"):
            clock.playing = not clock.playing
        imgui.same_line()
        if self._button("Restart", "restart"):
            clock.scrub(0.0)
        changed, phase = imgui.slider_float("Time t", clock.phase, 0.0, 1.0, "%.3f")
        self._mark("phase", framed=True)
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"ggsample09's t: the fraction of the {clock.cycle_seconds:g} s cycle (two turns per cycle)")
        if changed:
            clock.scrub(phase)
        changed, speed = imgui.slider_float("Speed", clock.speed, *SPEED_RANGE, "%.2fx")
        self._mark("speed", framed=True)
        if changed:
            self._attempt(clock.set_speed, min(max(speed, SPEED_RANGE[0]), SPEED_RANGE[1]))

    # --- maps and mesh -------------------------------------------------------------------
    def _maps(self) -> None:
        state = self.state
        imgui.push_text_wrap_pos(0.0)
        imgui.text(f"maps: {state.maps.name}")
        imgui.pop_text_wrap_pos()
        names = sources.builtin_material_names()
        current = names.index(state.maps.name) if state.maps.name in names else -1
        changed, index = imgui.combo("Built-in", current, list(names))
        self._mark("material", framed=True)
        if changed and 0 <= index < len(names):
            self._attempt(state.use_material, names[index])
        _, self._path_text = imgui.input_text("Image file", self._path_text)
        if self._button("Load colour", "load-color") and self._path_text.strip():
            self._attempt(state.load_color, self._path_text.strip())
        imgui.same_line()
        if self._button("Load height", "load-height") and self._path_text.strip():
            self._attempt(state.load_height, self._path_text.strip())
        imgui.text("Dropped images:")
        for target in ("auto", "color", "height"):
            imgui.same_line()
            if imgui.radio_button(target, state.drop_target == target):
                state.set_drop_target(target)
            self._mark(f"drop:{target}")
        imgui.text_disabled("drop image or model files on the window")

    def _mesh(self) -> None:
        state = self.state
        names = [choice.name for choice in state.mesh_choices]
        current = names.index(state.mesh_name) if state.mesh_name in names else -1
        changed, index = imgui.combo("Mesh", current, names)
        self._mark("mesh", framed=True)
        if changed and 0 <= index < len(names):
            self._attempt(state.set_mesh, names[index])
        imgui.text(f"{state.mesh_name}: {state.mesh.vertex_count} vertices, {state.mesh.triangle_count} triangles")
        if state.mesh_loader_available():
            _, self._model_text = imgui.input_text("Model file", self._model_text)
            if self._button("Load model", "load-model") and self._model_text.strip():
                self._attempt(state.set_mesh, self._model_text.strip())
        else:
            imgui.text_disabled("glTF / OBJ files need bumpkit.mesh.load_model")
        if self._button("Frame mesh", "frame-mesh"):
            state.frame_mesh()

    def _camera(self) -> None:
        orbit = self.state.orbit
        x, y, z = orbit.eye()
        imgui.text(f"eye ({x:.2f}, {y:.2f}, {z:.2f}), distance {orbit.distance:.2f}")
        if self._button("Reset camera (R)", "reset-camera"):
            self.state.reset_camera()
        imgui.text_disabled("left-drag: orbit; right/middle or Shift+left: pan;\nwheel: zoom; H: hide the panel")

    # --- shaders, performance, screenshots ---------------------------------------------
    def _shaders(self) -> None:
        watcher = self.app.watcher
        changed, on = imgui.checkbox("Hot reload .glsl", self.state.watch_shaders)
        self._mark("hot-reload")
        if changed:
            self.state.watch_shaders = on
        imgui.text_disabled(f"watching {len(watcher.watched)} files")
        report = watcher.last_report
        if report is not None:
            imgui.text(f"last change: {len(report.rebuilt)} rebuilt, {len(report.failed)} failed in {report.seconds * 1000:.0f} ms")
        users = {name: self.app.recipes_of(name) for name in self.state.visible_sides()}
        for recipe, err in watcher.errors.items():
            halves = [name for name, recipes in users.items() if recipe in recipes]
            self._error_block(f"{' and '.join(halves) or 'another'} program: the edit does not build", err.lines,
                              "the last good program keeps running")
        for name in self.state.visible_sides():
            err = self.app.draw_failure(name)
            if err is not None:
                self._error_block(f"{name} half ({self.state.side(name).technique}) cannot draw", err.lines,
                                  "it shows nothing until a shader file or a setting changes")

    def _error_block(self, title: str, lines, note: str) -> None:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(RED, title)
        for line in list(lines)[:8]:
            imgui.text_colored(RED, line)
        imgui.text_disabled(note)
        imgui.pop_text_wrap_pos()

    def _performance(self) -> None:
        stats = self.app.stats
        imgui.text(f"{stats.fps:6.1f} fps   {stats.frame_ms:6.2f} ms / frame")
        imgui.text(f"GPU (scene): {stats.gpu_ms_now:6.2f} ms")
        if self.app.software:
            imgui.same_line()
            imgui.text_colored(AMBER, "(unreliable)")
            if imgui.is_item_hovered():
                imgui.set_tooltip("software rasteriser (llvmpipe): the timer query does not measure the rasterisation")
        history = stats.frame_ms_history()
        if history.size:
            imgui.plot_lines("##frame-ms", history, overlay_text="frame ms", scale_min=0.0, graph_size=(0, 40))
        imgui.text_disabled(self.app.renderer_name)

    def _screenshot(self) -> None:
        if self._button("Window (F12)", "screenshot-window"):
            self.state.request_screenshot("window")
        imgui.same_line()
        if self._button("View only (Shift+F12)", "screenshot-view"):
            self.state.request_screenshot("view")
        imgui.push_text_wrap_pos(0.0)
        imgui.text_disabled(f"into {self.app.screenshot_dir}")
        if self.state.saved:
            imgui.text(f"saved {self.state.saved[-1].name}")
        imgui.pop_text_wrap_pos()
