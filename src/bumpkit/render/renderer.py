"""The one Renderer: CLI, demo, homework mode, viewer, benchmarks and tests draw through it.

A :class:`Renderer` owns offscreen framebuffers (:mod:`bumpkit.render.targets`) and
caches GPU resources per mesh, per map set and per program, each within a budget
(:mod:`bumpkit.render.resources`); :meth:`Renderer.forget` drops them at once.
:meth:`Renderer.release` (or leaving ``with Renderer(...) as renderer:``) frees every GL
object, and the context when the renderer made it.

* :meth:`Renderer.render` draws a scene with a catalogue technique: the static objects
  first, then the turning one (multi-pass techniques accumulate in a float target,
  alpha-blended ones go after the opaque ones with depth writes off, alpha-to-coverage
  ones into a 4x MSAA target that is resolved), and reads the picture back.
* :meth:`Renderer.draw` takes any linked program with ggsample09's interface
  (attributes ``pv``, ``nv``, ``tv``; uniforms ``mw``, ``mc``, ``mg``; samplers ``color``
  on unit 0 and ``normal`` on unit 1), which is how a student's shaders run unchanged.

What it sets around a draw is :mod:`bumpkit.render.gl_state`; the uniforms beside a
technique's own, :mod:`bumpkit.render.uniforms`; the environment's textures,
:mod:`bumpkit.render.environment_textures`.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import Iterator

import numpy as np

from bumpkit.gl.context import create_headless_context, make_current, release_context
from bumpkit.gl.programs import DEFAULT_PROGRAM_BUDGET, ProgramCache
from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS
from bumpkit.mesh import Mesh
from bumpkit.render.camera import aspect_ratio, gl_matrix, multiply, normal_matrix
from bumpkit.render.draws import Draw, ObjectView, back_to_front, check_samplers
from bumpkit.render.environment_textures import EnvironmentTextures, bind_environment
from bumpkit.render.gl_state import begin_target, coverage_state, culling_off, depth_test_off, pass_state
from bumpkit.render.picture import Picture, straight_alpha
from bumpkit.render.pose_uniforms import write_pose
from bumpkit.render.punctual_lights import punctual_uniforms
from bumpkit.render.resources import DEFAULT_MESH_BUDGET, GpuResources, default_texture_budget
from bumpkit.render.scene import Scene, SurfaceMaps
from bumpkit.render.scene_behind import LINEAR_OUTPUT, SceneBehind, behind_draws, reads_behind
from bumpkit.render.scene_textures import SceneTextures
from bumpkit.render.targets import Targets
from bumpkit.render.uniforms import CLOCK_UNIFORMS, bind, binding_uniforms, clock_uniforms, lighting_constants
from bumpkit.validation import frame_size

OUTPUT_DEFINES = ("TONE_MAP_ACES", "TONE_MAP_NEUTRAL")
"""The technique's defines the background program shares: how the picture is encoded."""


class Renderer:
    """Offscreen renderer of ``size = (width, height)`` pixels.

    GPU copies are kept within budgets, least recently used out first: ``texture_budget``
    bytes of textures (default :data:`~bumpkit.render.resources.DEFAULT_TEXTURE_BUDGET`, or
    ``BUMPKIT_TEXTURE_BUDGET`` MiB), ``program_budget`` programs (with their vertex
    arrays) and ``mesh_budget`` bytes of vertex and index buffers. What one frame uses is
    never evicted during it, so between frames a cache holds at most the larger of its
    budget and the last frame's needs. :meth:`usage` reports what is held.

    Use it as a context manager, or call :meth:`release`: a renderer that made its own
    context releases it too.
    """

    def __init__(self, ctx=None, *, size: tuple[int, int] = (640, 480), specialise: bool = True,
                 window_orientation: bool = True, texture_budget: int | None = None,
                 program_budget: int = DEFAULT_PROGRAM_BUDGET, mesh_budget: int = DEFAULT_MESH_BUDGET):
        texture_budget = default_texture_budget() if texture_budget is None else texture_budget
        for name, value in (("texture_budget", texture_budget), ("program_budget", program_budget),
                            ("mesh_budget", mesh_budget)):
            if value < 0:
                raise ValueError(f"{name}={value}: must be >= 0")
        frame_size(size)  # a bad size fails before a context is made
        self._owns_context = ctx is None
        self.ctx = ctx if ctx is not None else create_headless_context()
        make_current(self.ctx)
        # compile the lighting values into the programs (faster on llvmpipe); the viewer
        # turns this off so that moving a slider changes a uniform, not the program
        self.specialise = specialise
        self.resources = GpuResources(self.ctx, texture_budget=texture_budget, mesh_budget=mesh_budget,
                                      program_budget=program_budget)
        self.programs = ProgramCache(self.ctx, budget=program_budget)
        self._environments = EnvironmentTextures(self.ctx)
        self._behind = SceneBehind(self.ctx)
        self._frame_textures: dict = {}  # this frame's scene behind (FRAME_SAMPLERS), while it is drawn
        self._released = False
        # rasterise as into a window (gl/window_orientation.py): ggsample09 draws into its
        # window, and on Mesa that gives other last bits than a plain framebuffer object
        self.targets = Targets(self.ctx, size, window_orientation=window_orientation)

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc) -> bool:
        self.release()
        return False

    @property
    def programs(self) -> ProgramCache:
        """The program cache; a cache set here tells the renderer of every program it
        releases (so that the renderer drops that program's vertex arrays first)."""
        return self._programs

    @programs.setter
    def programs(self, cache: ProgramCache) -> None:
        cache.on_release = self.resources.forget_program
        self._programs = cache

    # --- framebuffers ------------------------------------------------------------------
    @property
    def fbo(self):
        """The final framebuffer: what :meth:`read` returns (the viewer copies it to the window)."""
        return self.targets.final

    @property
    def size(self) -> tuple[int, int]:
        return self.targets.size

    @property
    def window_orientation(self) -> bool:
        return self.targets.window_orientation

    def resize(self, size: tuple[int, int]) -> None:
        make_current(self.ctx)
        self.targets.resize(size)

    @property
    def aspect(self) -> np.float32:
        """``float(width) / float(height)``, as ggsample09's window computes it."""
        return aspect_ratio(*self.size)

    def read(self) -> np.ndarray:
        """The framebuffer as (H, W, 4) uint8, row 0 = top of the picture."""
        make_current(self.ctx)
        return self.targets.read()

    def read_depth(self) -> np.ndarray:
        """The last frame's depth buffer as (H, W) float32 in [0, 1], row 0 = top."""
        make_current(self.ctx)
        return self.targets.read_depth()

    # --- resources ---------------------------------------------------------------------
    @contextmanager
    def _frame(self) -> Iterator[None]:
        """One draw: this context current, the dead collected, and nothing evicted until
        the draw is issued (a resource it has bound must stay valid until then)."""
        if self._released:
            raise RuntimeError("this Renderer was released")
        make_current(self.ctx)
        self.resources.collect_dead()
        caches = (self.programs, *self.resources.caches)
        for cache in caches:
            cache.begin_hold()
        try:
            yield
        finally:
            for cache in caches:
                cache.end_hold()

    def usage(self) -> dict:
        """What the renderer holds now, once what belonged to dropped map sets and meshes is
        freed: ``texture_bytes`` (:func:`~bumpkit.gl.textures.texture_bytes` summed),
        ``texture_sets`` (map set x nz x normal format), ``programs`` (cached),
        ``mesh_bytes``, ``meshes`` and ``vertex_arrays``."""
        if not self._released:
            make_current(self.ctx)
            self.resources.collect_dead()
        return {**self.resources.usage(), "programs": len(self.programs)}

    def members(self, program) -> frozenset:
        """The names of a program's active uniforms and attributes (moderngl's ``in``
        walks them all on every call, which costs more than the draw on small frames)."""
        return self.resources.program_state(program).members

    def forget(self, what) -> None:
        """Drop what the renderer holds for ``what`` now, rather than when the budget or
        the garbage collector would:

        * a :class:`~bumpkit.render.scene.Scene`: the textures of its map sets (its own and
          its objects') and the buffers of its meshes;
        * a :class:`~bumpkit.render.scene.SurfaceMaps`: its textures (every nz and normal
          format they were made for);
        * a :class:`~bumpkit.mesh.Mesh`: its vertex and index buffers and vertex arrays;
        * a program: its vertex arrays, before the caller releases a program of its own
          (hot reload and ``--watch`` replace programs many times; the renderer's own
          programs are released by :attr:`programs`, which tells it).

        Drawing ``what`` again builds it again, the same.
        """
        if self._released:
            return
        make_current(self.ctx)
        if isinstance(what, Scene):
            for maps in (what.maps, *(obj.maps for obj in what.extras)):
                self.resources.forget_maps(maps)
            for mesh in (what.mesh, *(obj.mesh for obj in what.extras)):
                self.resources.forget_mesh(mesh)
        elif isinstance(what, SurfaceMaps):
            self.resources.forget_maps(what)
        elif isinstance(what, Mesh):
            self.resources.forget_mesh(what)
        else:
            self.resources.forget_program(what)

    def textures_for(self, maps, *, nz: float, normal_format: str) -> SceneTextures:
        """The texture set of one map set, made once per maps/nz/format (and again after
        the budget or :meth:`forget` dropped it)."""
        return self.resources.textures_for(maps, nz=nz, normal_format=normal_format)

    def scene_textures(self, scene: Scene) -> SceneTextures:
        return self.textures_for(scene.maps, nz=scene.nz, normal_format=scene.normal_format)

    def release_textures(self, maps) -> None:
        """Free the textures made for ``maps``: a map set that will not be drawn again
        (grading draws one per student)."""
        self.resources.release_textures(maps)

    # --- drawing -----------------------------------------------------------------------
    def _issue(self, item: Draw, scene: Scene, phase: float) -> None:
        program = item.program
        # ggsample09's products in its order and float32: mw = mv · model, mc = mp · mw,
        # mg = mw.normal() (so a student's shader gets the original's uniforms exactly)
        model_view = multiply(scene.camera.view(), item.model)
        state = self.resources.program_state(program)
        active = state.members
        if item.strict_samplers and not state.samplers_checked:
            check_samplers(program, active)
            state.samplers_checked = True
        matrices = {
            "mw": gl_matrix(model_view),
            "mc": gl_matrix(multiply(scene.camera.projection(self.aspect), model_view)),
            "mg": gl_matrix(normal_matrix(model_view)),
        }
        if "eye_to_clip" in active:  # a volume's exit point behind a transmissive surface
            matrices["eye_to_clip"] = gl_matrix(scene.camera.projection(self.aspect))
        for name, data in matrices.items():
            if name in active:
                program[name].write(data)
        for name, unit in SAMPLER_UNITS.items():
            if name in active and name not in ENVIRONMENT_SAMPLERS:
                program[name].value = unit
                texture = self._frame_textures.get(name)
                if texture is None:  # the map set's (a frame kind's stand-in: nothing behind)
                    texture = item.textures.get(name, **item.texture_options.get(name, {}))
                texture.use(unit)
        if ENVIRONMENT_SAMPLERS & active:
            bind_environment(program, active, self._environments.get(scene), scene.camera.view())
        for name, (from_uv0, from_uv1) in item.textures.maps.uv_transforms.items():
            for uniform, matrix in ((f"{name}_uv0", from_uv0), (f"{name}_uv1", from_uv1)):
                if uniform in active:
                    program[uniform].write(np.asarray(matrix, np.float32).T.tobytes())  # column-major
        for name, data in punctual_uniforms(scene.lights, scene.camera.view()).items():  # the file's lights
            if name in active:
                program[name].write(data)
        clock = clock_uniforms(phase, scene.cycle_seconds, self.size)
        for name, value in (*clock.items(), *item.uniforms.items()):
            if name in active:
                program[name].value = value
        write_pose(program, active, item.mesh, item.pose)
        vao = self.resources.vertex_array(program, item.mesh)
        with culling_off(self.ctx, item.double_sided):
            if item.patches:
                import moderngl

                self.ctx.patch_vertices = 3
                vao.render(mode=moderngl.PATCHES)
            else:
                vao.render()

    def draw(self, program, scene: Scene, phase: float, uniforms: dict | None = None,
             texture_options: dict | None = None, patches: bool = False) -> None:
        """Draw the scene's turning object at phase ``t`` with ``program`` into the final
        framebuffer, cleared first (no static objects: ggsample09's frame exactly).

        Every sampler the program declares is bound to its unit (``SAMPLER_UNITS``) with
        the scene's texture; ``texture_options`` maps a sampler name to build options. A
        sampler the table lacks keeps GL's default, unit 0, as in the original program (a
        student's shader runs as it would there); :meth:`render` and :meth:`draw_data`
        refuse one (:func:`~bumpkit.render.draws.check_samplers`).
        """
        model = scene.model(phase)  # checks the time before the frame is cleared
        with self._frame():
            begin_target(self.ctx, self.fbo, self.size, scene.clear_color)
            item = Draw(program, scene.mesh, self.scene_textures(scene), model, dict(uniforms or {}),
                        dict(texture_options or {}), patches=patches, strict_samplers=False, pose=scene.pose)
            self._issue(item, scene, phase)

    def draw_data(self, program, scene: Scene, phase: float, uniforms: dict | None = None,
                  texture_options: dict | None = None, patches: bool = False,
                  box: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """:meth:`draw` into an RGBA32F target cleared to zeros, read back as float32
        (H, W, 4), row 0 = top: debug outputs (``output=explain``) whose values must be
        neither clamped nor rounded to 8 bits. ``box = (x, row, w, h)`` (pixels, row 0 =
        top) draws and reads only that rectangle (scissored: the fragments around it still
        run in their quads, so derivatives are as in the whole frame)."""
        model = scene.model(phase)
        width, height = self.size
        x, row, w, h = box if box is not None else (0, 0, width, height)
        gl_box = (int(x), int(height - row - h), int(w), int(h))  # GL counts rows from the bottom
        with self._frame():
            fbo = self.targets.get("data")
            begin_target(self.ctx, fbo, self.size, (0.0, 0.0, 0.0, 0.0))
            fbo.scissor = gl_box
            try:
                item = Draw(program, scene.mesh, self.scene_textures(scene), model, dict(uniforms or {}),
                            dict(texture_options or {}), patches=patches, pose=scene.pose)
                self._issue(item, scene, phase)
            finally:
                fbo.scissor = None
            data = fbo.read(viewport=gl_box, components=4, alignment=1, dtype="f4")
        return np.frombuffer(data, dtype=np.float32).reshape(int(h), int(w), 4)[::-1].copy()

    def _object_draws(self, scene: Scene, extra: dict | None = None):
        from bumpkit.techniques import get_technique

        for obj in scene.extras:
            tech = get_technique(obj.technique) if isinstance(obj.technique, str) else obj.technique
            binding = tech.bind(dict(obj.params))
            uniforms = binding_uniforms(binding, scene)
            program = self.programs.get(binding.recipe(ObjectView(obj, scene),
                                                       extra={**self._constants(uniforms), **(extra or {})}))
            textures = self.textures_for(obj.maps, nz=scene.nz, normal_format="rgba8")
            yield tech, Draw(program, obj.mesh, textures, obj.model_matrix(), uniforms,
                             binding.draw_options(obj.maps), patches=tech.patches, double_sided=obj.double_sided,
                             pose=obj.pose)

    def reads_clock(self, scene: Scene, technique, params: dict | None = None) -> bool:
        """Whether any program that draws ``scene`` with ``technique`` (its passes, the
        scene's other objects) reads the animation clock (an active one of
        :data:`~bumpkit.render.uniforms.CLOCK_UNIFORMS`): asked of the compiled programs,
        so a chunk that declares the clock but never uses it does not count."""
        binding = bind(technique, params)
        uniforms = binding_uniforms(binding, scene)
        extras = [{**p.defines, **self._constants(uniforms)} for p in binding.technique.passes] or [
            self._constants(uniforms)]
        programs = [self.programs.get(binding.recipe(scene, extra=extra)) for extra in extras]
        programs += [item.program for _, item in self._object_draws(scene)]
        return any(program.get(name, None) is not None for program in programs for name in CLOCK_UNIFORMS)

    def render(self, scene: Scene, technique, phase: float = 0.0, params: dict | None = None) -> Picture:
        """Draw a catalogue technique (name or :class:`~bumpkit.techniques.Technique`, or a
        :class:`~bumpkit.techniques.model.Binding` of one with its parameters resolved) at
        animation phase ``t`` (see :class:`~bumpkit.render.scene.Scene`) and read back:
        an ``(H, W, 4)`` uint8 :class:`~bumpkit.render.picture.Picture`, a numpy array
        that Jupyter displays (arithmetic on it gives plain arrays).

        The picture is straight (unassociated) alpha, as PNG stores it: alpha is the share
        of the pixel the scene covers (0 background, 1 opaque surfaces, the coverage of
        blended ones and of multisampled edges) and the colour is the scene's own, without
        the clear colour mixed in (:func:`~bumpkit.render.picture.straight_alpha`). Data
        outputs (``output=hit-uv``) are returned as drawn."""
        binding = bind(technique, params)
        self.draw_technique(scene, binding, phase)
        if binding.writes_data:  # every channel is a value (output=hit-uv)
            return Picture(self.read())
        return Picture(straight_alpha(self.read(), scene.clear_color))

    def draw_technique(self, scene: Scene, technique, phase: float = 0.0, params: dict | None = None) -> None:
        """:meth:`render` without the read-back: the picture stays in :attr:`fbo` (the
        viewer copies it to the window; a read-back would stall a real GPU every frame)."""
        binding = bind(technique, params)
        with self._frame():
            try:
                self._draw_binding(scene, binding, phase)
            finally:
                self._frame_textures = {}

    def _draw_binding(self, scene: Scene, binding, phase: float) -> None:
        # the time and the parameters are checked before anything is drawn
        tech = binding.technique
        model = scene.model(phase)
        uniforms = binding_uniforms(binding, scene)
        options = binding.draw_options(scene.maps)
        kind = "float" if tech.passes else ("msaa" if tech.samples else "final")
        target = self.targets.get(kind)
        statics = list(self._object_draws(scene))
        textures = self.scene_textures(scene)
        main = None if tech.passes else Draw(
            self.programs.get(binding.recipe(scene, extra=self._constants(uniforms))), scene.mesh, textures, model,
            uniforms, options, patches=tech.patches, double_sided=scene.double_sided, pose=scene.pose)
        self._frame_textures = self._scene_behind(scene, binding, uniforms, statics, main, phase)
        begin_target(self.ctx, target, self.size, scene.clear_color)
        if scene.background == "environment":
            self._draw_background(scene, binding.defines, uniforms)

        for obj_tech, item in statics:
            if obj_tech.blend == "opaque":
                self._issue(item, scene, phase)

        if tech.passes:
            for p in tech.passes:
                program = self.programs.get(binding.recipe(scene, extra={**p.defines, **self._constants(uniforms)}))
                with pass_state(self.ctx, target, p.blend):
                    self._issue(Draw(program, scene.mesh, textures, model, uniforms, options, patches=tech.patches,
                                     pose=scene.pose), scene, phase)
        else:
            transparent = [item for t, item in statics if t.blend != "opaque"]
            if tech.blend == "opaque":
                with coverage_state(self.ctx, tech.samples):
                    self._issue(main, scene, phase)
            else:
                transparent.append(main)
            with pass_state(self.ctx, target, "alpha"):
                for item in back_to_front(transparent, scene.camera.view()):
                    self._issue(item, scene, phase)
        if target is not self.fbo:
            self.ctx.copy_framebuffer(self.fbo, target)

    def _scene_behind(self, scene: Scene, binding, uniforms: dict, statics: list, main, phase: float) -> dict:
        """What lies behind the frame's transmissive surfaces, where a program reads it
        (:mod:`bumpkit.render.scene_behind`): ``{sampler: texture}``, else ``{}``."""
        drawn = [(tech, item) for tech, item in statics] + ([(binding.technique, main)] if main is not None else [])
        reading = [reads_behind(self.members(item.program)) for _, item in drawn]
        if not any(reading):
            return {}
        linear = [item.program for _, item in self._object_draws(scene, LINEAR_OUTPUT)]
        if main is not None:
            linear.append(self.programs.get(binding.recipe(scene, extra={**self._constants(uniforms), **LINEAR_OUTPUT})))
        items = behind_draws((tech, item, program, reads) for (tech, item), program, reads in zip(drawn, linear, reading))
        background = None
        if scene.background == "environment":
            background = lambda: self._draw_background(scene, {**binding.defines, **LINEAR_OUTPUT}, uniforms)
        return self._behind.draw(self.size, items, lambda item: self._issue(item, scene, phase), background)

    def _draw_background(self, scene: Scene, technique_defines: dict, technique_values: dict) -> None:
        """The environment behind everything: a viewport-filling triangle at the far plane,
        no depth test or writes, output encoded as the technique's (its tone map), or in
        linear light (behind a transmissive surface)."""
        from bumpkit.gl.programs import ProgramRecipe
        from bumpkit.render.environment import resolve

        if resolve(scene.environment) is None:
            raise ValueError("background 'environment' needs an environment (the scene has none)")
        defines = {k: v for k, v in technique_defines.items() if k in (*OUTPUT_DEFINES, *LINEAR_OUTPUT)}
        program = self.programs.get(ProgramRecipe(vertex="programs/background.vert.glsl",
                                                  fragment="programs/background.frag.glsl",
                                                  defines=tuple(sorted({**defines, "ENVIRONMENT_LIGHT": 1}.items()))))
        state = self.resources.program_state(program)  # its vertex arrays go with the program
        active = state.members
        bind_environment(program, active, self._environments.get(scene), scene.camera.view())
        if "environment_intensity" in active:
            program["environment_intensity"].value = technique_values["environment_intensity"]
        if "inverse_projection" in active:
            program["inverse_projection"].write(gl_matrix(np.linalg.inv(scene.camera.projection(self.aspect))))
        vao = state.vaos.get("background")
        if vao is None:
            vao = state.vaos["background"] = self.ctx.vertex_array(program, [])
        with depth_test_off(self.ctx):
            vao.render(vertices=3)

    def _constants(self, uniforms: dict) -> dict:
        """The defines that compile the lighting values in, when specialising."""
        return lighting_constants(uniforms) if self.specialise else {}

    def release(self) -> None:
        """Free every GL object the renderer made, and its context if it made that too
        (a context passed in stays the caller's). Calling it again does nothing."""
        if self._released:
            return
        self._released = True
        make_current(self.ctx)
        self._environments.release()
        self._behind.release()
        self.resources.release()
        self.programs.release()
        self.targets.release()
        if self._owns_context:
            release_context(self.ctx)
