"""The one Renderer: CLI, demo, homework mode, viewer, benchmarks and tests draw through it.

A :class:`Renderer` owns an offscreen framebuffer (RGBA8 colour + 24-bit depth) and
caches GPU resources per mesh, per map set and per program, each within a budget (least
recently used out first, :mod:`bumpkit.gl.lru`): texture bytes, mesh bytes, a count of
programs. Map sets and meshes are held by identity and weakly, so dropping them frees
their GPU copies at the renderer's next call; :meth:`Renderer.forget` drops them at once.
:meth:`Renderer.release` (or leaving ``with Renderer(...) as renderer:``) frees every GL
object, and the context when the renderer made it.

* :meth:`Renderer.render` draws a scene with a catalogue technique: the static objects
  first, then the turning one (multi-pass techniques accumulate in a float target,
  alpha-blended ones go after the opaque ones with depth writes off, alpha-to-coverage
  ones into a 4x MSAA target that is resolved), and reads the picture back.
* :meth:`Renderer.draw` takes any linked program with ggsample09's interface
  (attributes ``pv``, ``nv``, ``tv``; uniforms ``mw``, ``mc``, ``mg``; samplers ``color``
  on unit 0 and ``normal`` on unit 1), which is how a student's shaders run unchanged.

The framebuffers rasterise as a window's does (:mod:`bumpkit.gl.window_orientation`,
``window_orientation=False`` turns it off): ggsample09 draws into a window, and on Mesa a
window and a plain framebuffer object differ in the last bit.
"""

from __future__ import annotations

import os
import weakref
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from bumpkit.errors import InputError, ShaderCompileError
from bumpkit.gl.context import create_headless_context, make_current, release_context
from bumpkit.gl.lru import DeathWatch, LruCache
from bumpkit.gl.programs import DEFAULT_PROGRAM_BUDGET, ProgramCache
from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS
from bumpkit.gl.window_orientation import use_window_orientation
from bumpkit.mesh import Mesh
from bumpkit.render.camera import aspect_ratio, gl_matrix, multiply, normal_matrix
from bumpkit.render.picture import Picture
from bumpkit.render.scene import Scene, SurfaceMaps
from bumpkit.render.scene_textures import SceneTextures
from bumpkit.validation import MAX_FRAME_SIDE, frame_size

OUTPUT_DEFINES = ("TONE_MAP_ACES", "TONE_MAP_NEUTRAL")
"""The technique's defines the background program shares: how the picture is encoded."""
_GL_SAMPLE_ALPHA_TO_COVERAGE = 0x809E
_GL_SAMPLE_ALPHA_TO_ONE = 0x809F
_GGSAMPLE09_SAMPLERS = {"color": SAMPLER_UNITS["color"], "normal": SAMPLER_UNITS["normal"]}


DEFAULT_TEXTURE_BUDGET = 256 * 2**20
"""Texture bytes a renderer keeps by default (``BUMPKIT_TEXTURE_BUDGET`` in MiB overrides)."""

DEFAULT_MESH_BUDGET = 128 * 2**20
"""Vertex and index buffer bytes a renderer keeps by default."""

TEXTURE_BUDGET_VARIABLE = "BUMPKIT_TEXTURE_BUDGET"


def default_texture_budget() -> int:
    """``BUMPKIT_TEXTURE_BUDGET`` (MiB) when set, else :data:`DEFAULT_TEXTURE_BUDGET`."""
    text = os.environ.get(TEXTURE_BUDGET_VARIABLE, "").strip()
    if not text:
        return DEFAULT_TEXTURE_BUDGET
    try:
        mib = float(text)
    except ValueError:
        mib = -1.0
    if not mib >= 0.0 or mib == float("inf"):
        raise InputError(f"{TEXTURE_BUDGET_VARIABLE}={text!r}: must be a number of MiB >= 0")
    return int(mib * 2**20)


@dataclass
class _GpuMesh:
    mesh: object  # a weak reference: the mesh is the caller's
    vbo: object
    ibo: object
    stride_floats: int

    @property
    def nbytes(self) -> int:
        return self.vbo.size + self.ibo.size

    def release(self) -> None:
        self.vbo.release()
        self.ibo.release()


@dataclass
class _ProgramState:
    """What the renderer keeps for a program: the names of its active inputs (moderngl's
    ``in`` walks them all on every call) and its vertex arrays, one per mesh id."""

    program: object
    members: frozenset
    vaos: dict = field(default_factory=dict)
    samplers_checked: bool = False

    def drop_mesh(self, mesh_id: int) -> None:
        vao = self.vaos.pop(mesh_id, None)
        if vao is not None:
            vao.release()

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.vaos.clear()


@dataclass(frozen=True)
class _Draw:
    """One object to draw: its program, mesh, textures, model matrix and uniforms."""

    program: object
    mesh: Mesh
    textures: SceneTextures
    model: np.ndarray
    uniforms: dict
    texture_options: dict
    ggsample09_only: bool = False  # bind only ggsample09's interface (a student's program)
    # refuse a sampler without a unit (bumpkit's programs); a student's program (draw) keeps
    # GL's default, unit 0, as the original ggsample09 would give it
    strict_samplers: bool = True
    double_sided: bool = False     # no back-face culling (glTF doubleSided)
    patches: bool = False  # tessellated: drawn as 3-vertex patches


class Renderer:
    """Offscreen renderer of ``size = (width, height)`` pixels.

    GPU copies are kept within budgets, least recently used out first: ``texture_budget``
    bytes of textures (default :data:`DEFAULT_TEXTURE_BUDGET`, or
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
        # rasterise as into a window (gl/window_orientation.py): ggsample09 draws into its
        # window, and on Mesa that gives other last bits than a plain framebuffer object
        self.window_orientation = window_orientation
        # compile the lighting values into the programs (faster on llvmpipe); the viewer
        # turns this off so that moving a slider changes a uniform, not the program
        self.specialise = specialise
        self.programs = ProgramCache(self.ctx, budget=program_budget)
        # map sets and meshes by id, held weakly: the watch says when one has died, so
        # that its entries go before its id can be reused
        self._watch = DeathWatch()
        self._textures = LruCache(texture_budget, cost=lambda textures: textures.nbytes, evict=self._drop_texture_set)
        self._meshes = LruCache(mesh_budget, cost=lambda gpu: gpu.nbytes, evict=self._drop_mesh)
        self._program_states = LruCache(program_budget, evict=lambda key, state: state.release())
        self._targets: dict[str, object] = {}
        self._released = False
        self._environments: dict[int, tuple[object, dict]] = {}
        self.fbo = None
        self.size = (0, 0)
        self.resize(size)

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
        cache.on_release = self._forget_program
        self._programs = cache

    # --- framebuffers ------------------------------------------------------------------
    def resize(self, size: tuple[int, int]) -> None:
        make_current(self.ctx)
        width, height = frame_size(size, limit=int(self.ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", MAX_FRAME_SIDE)))
        if self.fbo is not None and self.size == (width, height):
            return
        self._release_framebuffers()
        self.size = (width, height)
        self.fbo = self._framebuffer(samples=0, dtype="f1")

    def _framebuffer(self, *, samples: int, dtype: str):
        fbo = self.ctx.framebuffer(
            color_attachments=[self.ctx.renderbuffer(self.size, 4, samples=samples, dtype=dtype)],
            depth_attachment=self.ctx.depth_renderbuffer(self.size, samples=samples),
        )
        if self.window_orientation:
            use_window_orientation(self.ctx, fbo)
        return fbo

    def _target(self, kind: str):
        """The framebuffer a technique draws into: the final one, a float accumulation
        buffer (multi-pass), a 4x MSAA one (alpha-to-coverage) or an RGBA32F one for data
        (:meth:`draw_data`), made on first use."""
        if kind == "final":
            return self.fbo
        fbo = self._targets.get(kind)
        if fbo is None:
            dtype = {"msaa": "f1", "float": "f2", "data": "f4"}[kind]
            fbo = self._framebuffer(samples=4 if kind == "msaa" else 0, dtype=dtype)
            self._targets[kind] = fbo
        return fbo

    def _release_framebuffers(self) -> None:
        # moderngl rebinds the last used framebuffer when it makes a new one; if that is
        # a deleted one, GL raises GL_INVALID_OPERATION. Bind the default (0) first.
        fbos = [f for f in (self.fbo, *self._targets.values()) if f is not None]
        if not fbos:
            return
        self.ctx.detect_framebuffer(0).use()
        for fbo in fbos:
            attachments = (*fbo.color_attachments, fbo.depth_attachment)
            fbo.release()
            for attachment in attachments:
                attachment.release()
        self.fbo = None
        self._targets.clear()

    @property
    def aspect(self) -> np.float32:
        """``float(width) / float(height)``, as ggsample09's window computes it."""
        return aspect_ratio(*self.size)

    # --- resources ---------------------------------------------------------------------
    @contextmanager
    def _frame(self) -> Iterator[None]:
        """One draw: this context current, the dead collected, and nothing evicted until
        the draw is issued (a resource it has bound must stay valid until then)."""
        if self._released:
            raise RuntimeError("this Renderer was released")
        make_current(self.ctx)
        self._collect_dead()
        caches = (self.programs, self._program_states, self._meshes, self._textures)
        for cache in caches:
            cache.begin_hold()
        try:
            yield
        finally:
            for cache in caches:
                cache.end_hold()

    def _collect_dead(self) -> None:
        # before every lookup: an object that reuses an id was made after its old owner
        # died, so by then the watch has queued the old one
        dead = self._watch.collect()
        if dead:
            self._textures.discard_where(lambda key: key[0] in dead)
            self._meshes.discard_where(lambda key: key in dead)

    def usage(self) -> dict:
        """What the renderer holds now, once what belonged to dropped map sets and meshes is
        freed: ``texture_bytes`` (:func:`~bumpkit.gl.textures.texture_bytes` summed),
        ``texture_sets`` (map set x nz x normal format), ``programs`` (cached),
        ``mesh_bytes``, ``meshes`` and ``vertex_arrays``."""
        if not self._released:
            make_current(self.ctx)
            self._collect_dead()
        return {
            "texture_bytes": int(self._textures.total),
            "texture_sets": len(self._textures),
            "programs": len(self.programs),
            "mesh_bytes": int(self._meshes.total),
            "meshes": len(self._meshes),
            "vertex_arrays": sum(len(state.vaos) for _, state in self._program_states.items()),
        }

    def members(self, program) -> frozenset:
        """The names of a program's active uniforms and attributes (moderngl's ``in``
        walks them all on every call, which costs more than the draw on small frames)."""
        return self._program_state(program).members

    def _program_state(self, program) -> _ProgramState:
        state = self._program_states.get(id(program))
        if state is None or state.program is not program:  # held, so its id is not reused
            state = _ProgramState(program, frozenset(program))
            self._program_states.put(id(program), state)
        return state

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
                self._forget_maps(maps)
            for mesh in (what.mesh, *(obj.mesh for obj in what.extras)):
                self._forget_mesh(mesh)
        elif isinstance(what, SurfaceMaps):
            self._forget_maps(what)
        elif isinstance(what, Mesh):
            self._forget_mesh(what)
        else:
            self._forget_program(what)

    def _forget_maps(self, maps) -> None:
        self._textures.discard_where(lambda key: key[0] == id(maps) and self._textures.peek(key).maps is maps)

    def _forget_mesh(self, mesh) -> None:
        gpu = self._meshes.peek(id(mesh))
        if gpu is not None and gpu.mesh() is mesh:
            self._meshes.discard(id(mesh))

    def _forget_program(self, program) -> None:
        """Drop a program's vertex arrays and inputs (before it is released)."""
        state = self._program_states.peek(id(program))
        if state is not None and state.program is program:
            self._program_states.discard(id(program))

    def _drop_texture_set(self, key, textures: SceneTextures) -> None:
        textures.release()
        if not any(other[0] == key[0] for other in self._textures.keys()):
            self._watch.unwatch(key[0])

    def _drop_mesh(self, mesh_id: int, gpu: _GpuMesh) -> None:
        for _, state in self._program_states.items():
            state.drop_mesh(mesh_id)
        gpu.release()
        self._watch.unwatch(mesh_id)

    def _gpu_mesh(self, mesh: Mesh) -> _GpuMesh:
        self._collect_dead()
        gpu = self._meshes.get(id(mesh))
        if gpu is not None and gpu.mesh() is not mesh:  # a dead mesh's id reused
            self._meshes.discard(id(mesh))
            gpu = None
        if gpu is None:
            rows = mesh.interleaved()
            gpu = _GpuMesh(
                mesh=weakref.ref(mesh),
                vbo=self.ctx.buffer(rows.tobytes()),
                ibo=self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype=np.uint32).tobytes()),
                stride_floats=rows.shape[1],
            )
            self._meshes.put(id(mesh), gpu)
            self._watch.watch(mesh)
        return gpu

    def _vao(self, program, mesh: Mesh):
        gpu = self._gpu_mesh(mesh)  # first: it drops the vertex arrays of a stale mesh id
        state = self._program_state(program)
        vao = state.vaos.get(id(mesh))
        if vao is not None:
            return vao
        # Unused attributes are optimised out of a program: pad over them so that any
        # shader with a subset of ggsample09's inputs still binds.
        fmt, names, cursor = [], [], 0
        active = state.members
        layout = mesh.attribute_layout()
        for name in ("tangent", "cv", "tv1"):
            if name in active and name not in layout:
                raise ValueError(f"{mesh.name}: the program needs the vertex attribute {name!r}, which the mesh lacks")
        for name, (count, offset) in layout.items():
            if name in active:
                if offset > cursor:
                    fmt.append(f"{(offset - cursor) * 4}x")
                fmt.append(f"{count}f")
                names.append(name)
                cursor = offset + count
        if gpu.stride_floats > cursor:
            fmt.append(f"{(gpu.stride_floats - cursor) * 4}x")
        content = [(gpu.vbo, " ".join(fmt), *names)] if names else []
        vao = self.ctx.vertex_array(program, content, gpu.ibo)
        state.vaos[id(mesh)] = vao
        return vao

    def _environment(self, scene: Scene) -> dict:
        """The scene environment's textures and uniforms on this context, made once per
        environment (the prefiltered chain as one mipmapped float texture, the split-sum
        table, the irradiance coefficients)."""
        from bumpkit.gl.textures import float_texture_levels
        from bumpkit.render.environment import resolve, split_sum_table

        env = resolve(scene.environment)
        if env is None:
            raise ValueError("a program samples the environment, but the scene has none")
        entry = self._environments.get(id(env))
        if entry is None or entry[0] is not env:
            lighting = env.lighting()
            textures = {
                "environment_specular": float_texture_levels(self.ctx, list(lighting.specular), repeat_x=True),
                "brdf_lut": float_texture_levels(self.ctx, [split_sum_table()], repeat_x=False, dtype="f4"),
                "sh_irradiance": np.ascontiguousarray(lighting.irradiance, np.float32).tobytes(),
                "environment_levels": float(len(lighting.specular)),
            }
            if entry is not None:
                self._release_environment(entry[1])
            entry = (env, textures)
            self._environments[id(env)] = entry
        return entry[1]

    @staticmethod
    def _release_environment(textures: dict) -> None:
        for name in ENVIRONMENT_SAMPLERS:
            textures[name].release()

    def textures_for(self, maps, *, nz: float, normal_format: str) -> SceneTextures:
        """The texture set of one map set, made once per maps/nz/format (and again after
        the budget or :meth:`forget` dropped it)."""
        self._collect_dead()
        key = (id(maps), nz, normal_format)
        textures = self._textures.get(key)
        if textures is not None and textures.maps is not maps:  # a dead map set's id reused
            self._textures.discard(key)
            textures = None
        if textures is None:
            textures = SceneTextures(self.ctx, maps, nz=nz, normal_format=normal_format)
            self._textures.put(key, textures)
            self._watch.watch(maps)
        return textures

    def scene_textures(self, scene: Scene) -> SceneTextures:
        return self.textures_for(scene.maps, nz=scene.nz, normal_format=scene.normal_format)

    def release_textures(self, maps) -> None:
        """Free the textures made for ``maps``: a map set that will not be drawn again
        (grading draws one per student)."""
        for key in [k for k, textures in self._textures.items() if textures.maps is maps]:
            self._textures.pop(key).release()

    # --- drawing -----------------------------------------------------------------------
    def _begin(self, fbo, scene: Scene) -> None:
        ctx = self.ctx
        fbo.use()
        ctx.viewport = (0, 0, *self.size)
        ctx.enable_only(ctx.DEPTH_TEST | ctx.CULL_FACE)
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        ctx.depth_func = "<"
        fbo.depth_mask = True
        fbo.clear(*scene.clear_color, depth=1.0)

    def _issue(self, item: _Draw, scene: Scene, phase: float) -> None:
        program = item.program
        # ggsample09's products in its order and float32: mw = mv · model, mc = mp · mw,
        # mg = mw.normal() (so a student's shader gets the original's uniforms exactly)
        model_view = multiply(scene.camera.view(), item.model)
        state = self._program_state(program)
        active = state.members
        if item.strict_samplers and not state.samplers_checked:
            check_samplers(program, active)
            state.samplers_checked = True
        matrices = {
            "mw": gl_matrix(model_view),
            "mc": gl_matrix(multiply(scene.camera.projection(self.aspect), model_view)),
            "mg": gl_matrix(normal_matrix(model_view)),
        }
        for name, data in matrices.items():
            if name in active:
                program[name].write(data)
        environment = self._environment(scene) if ENVIRONMENT_SAMPLERS & active else None
        for name, unit in SAMPLER_UNITS.items():
            if name in active:
                program[name].value = unit
                if name in ENVIRONMENT_SAMPLERS:
                    environment[name].use(unit)
                else:
                    item.textures.get(name, **item.texture_options.get(name, {})).use(unit)
        for name, (from_uv0, from_uv1) in item.textures.maps.uv_transforms.items():
            for uniform, matrix in ((f"{name}_uv0", from_uv0), (f"{name}_uv1", from_uv1)):
                if uniform in active:
                    program[uniform].write(np.asarray(matrix, np.float32).T.tobytes())  # column-major
        if environment is not None:
            if "sh_irradiance" in active:
                program["sh_irradiance"].write(environment["sh_irradiance"])
            if "environment_levels" in active:
                program["environment_levels"].value = environment["environment_levels"]
            if "eye_to_world" in active:
                # the view's rotation turned back: eye-space vectors to the environment's world
                program["eye_to_world"].write(np.asarray(scene.camera.view()[:3, :3].T, np.float32).T.tobytes())
        clock = {"anim_phase": phase, "anim_time": phase * scene.cycle_seconds,
                 "viewport_size": (float(self.size[0]), float(self.size[1]))}
        for name, value in (*clock.items(), *item.uniforms.items()):
            if name in active:
                program[name].value = value
        if item.double_sided:
            self.ctx.disable(self.ctx.CULL_FACE)
        if item.patches:
            import moderngl

            self.ctx.patch_vertices = 3
            self._vao(program, item.mesh).render(mode=moderngl.PATCHES)
        else:
            self._vao(program, item.mesh).render()
        if item.double_sided:
            self.ctx.enable(self.ctx.CULL_FACE)

    def draw(self, program, scene: Scene, phase: float, uniforms: dict | None = None,
             texture_options: dict | None = None, patches: bool = False) -> None:
        """Draw the scene's turning object at phase ``t`` with ``program`` into the final
        framebuffer, cleared first (no static objects: ggsample09's frame exactly).

        Every sampler the program declares is bound to its unit (``SAMPLER_UNITS``) with
        the scene's texture; ``texture_options`` maps a sampler name to build options. A
        sampler the table lacks keeps GL's default, unit 0, as in the original program (a
        student's shader runs as it would there); :meth:`render` and :meth:`draw_data`
        refuse one (:func:`check_samplers`).
        """
        model = scene.model(phase)  # checks the time before the frame is cleared
        with self._frame():
            self._begin(self.fbo, scene)
            item = _Draw(program, scene.mesh, self.scene_textures(scene), model, dict(uniforms or {}),
                         dict(texture_options or {}), patches=patches, strict_samplers=False)
            self._issue(item, scene, phase)

    def draw_data(self, program, scene: Scene, phase: float, uniforms: dict | None = None,
                  texture_options: dict | None = None, patches: bool = False,
                  box: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """:meth:`draw` into an RGBA32F target cleared to zeros, read back as float32
        (H, W, 4), row 0 = top: debug outputs (``output=explain``) whose values must be
        neither clamped nor rounded to 8 bits. ``box = (x, row, w, h)`` (pixels, row 0 =
        top) draws and reads only that rectangle (scissored: the fragments around it still
        run in their quads, so derivatives are as in the whole frame)."""
        fbo = self._target("data")
        self._begin(fbo, scene)
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        width, height = self.size
        x, row, w, h = box if box is not None else (0, 0, width, height)
        gl_box = (int(x), int(height - row - h), int(w), int(h))  # GL counts rows from the bottom
        fbo.scissor = gl_box
        try:
            item = _Draw(program, scene.mesh, self.scene_textures(scene), scene.model(phase), dict(uniforms or {}),
                         dict(texture_options or {}), patches=patches)
            self._issue(item, scene, phase)
        finally:
            fbo.scissor = None
        data = fbo.read(viewport=gl_box, components=4, alignment=1, dtype="f4")
        return np.frombuffer(data, dtype=np.float32).reshape(int(h), int(w), 4)[::-1].copy()

    def read(self) -> np.ndarray:
        """The framebuffer as (H, W, 4) uint8, row 0 = top of the picture."""
        make_current(self.ctx)
        data = self.fbo.read(components=4, alignment=1)
        width, height = self.size
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 4)[::-1].copy()

    def read_depth(self) -> np.ndarray:
        """The last frame's depth buffer as (H, W) float32 in [0, 1], row 0 = top."""
        make_current(self.ctx)
        data = self.fbo.read(components=1, attachment=-1, dtype="f4")
        width, height = self.size
        return np.frombuffer(data, dtype=np.float32).reshape(height, width)[::-1].copy()

    def _object_draws(self, scene: Scene):
        from bumpkit.techniques import get_technique

        for obj in scene.extras:
            tech = get_technique(obj.technique) if isinstance(obj.technique, str) else obj.technique
            binding = tech.bind(dict(obj.params))
            uniforms = binding_uniforms(binding, scene)
            program = self.programs.get(binding.recipe(_ObjectView(obj, scene), extra=self._constants(uniforms)))
            textures = self.textures_for(obj.maps, nz=scene.nz, normal_format="rgba8")
            yield tech, _Draw(program, obj.mesh, textures, obj.model_matrix(), uniforms,
                              binding.texture_options, patches=tech.patches, double_sided=obj.double_sided)

    def reads_clock(self, scene: Scene, technique, params: dict | None = None) -> bool:
        """Whether any program that draws ``scene`` with ``technique`` (its passes, the
        scene's other objects) reads the animation clock (an active ``anim_phase`` or
        ``anim_time`` uniform): asked of the compiled programs, so a chunk that declares
        the clock but never uses it does not count."""
        from bumpkit.scenes.applies import CLOCK_UNIFORMS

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
        the clear colour mixed in (:func:`straight_alpha`). Data outputs (``output=hit-uv``)
        are returned as drawn."""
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
            self._draw_binding(scene, binding, phase)

    def _draw_binding(self, scene: Scene, binding, phase: float) -> None:
        # the time and the parameters are checked before anything is drawn
        tech = binding.technique
        model = scene.model(phase)
        uniforms = binding_uniforms(binding, scene)
        options = binding.texture_options
        kind = "float" if tech.passes else ("msaa" if tech.samples else "final")
        target = self._target(kind)
        self._begin(target, scene)
        if scene.background == "environment":
            self._draw_background(scene, binding.defines, uniforms)

        statics = list(self._object_draws(scene))
        for obj_tech, item in statics:
            if obj_tech.blend == "opaque":
                self._issue(item, scene, phase)

        textures = self.scene_textures(scene)
        if tech.passes:
            for p in tech.passes:
                program = self.programs.get(binding.recipe(scene, extra={**p.defines, **self._constants(uniforms)}))
                with _pass_state(self.ctx, target, p.blend):
                    self._issue(_Draw(program, scene.mesh, textures, model, uniforms, options, patches=tech.patches), scene, phase)
        else:
            main = _Draw(self.programs.get(binding.recipe(scene, extra=self._constants(uniforms))), scene.mesh, textures, model,
                         uniforms, options, patches=tech.patches, double_sided=scene.double_sided)
            transparent = [item for t, item in statics if t.blend != "opaque"]
            if tech.blend == "opaque":
                with _coverage_state(self.ctx, tech.samples):
                    self._issue(main, scene, phase)
            else:
                transparent.append(main)
            # back to front: the farthest (most negative eye-space z) first
            view = scene.camera.view()
            transparent.sort(key=lambda item: float((view @ item.model @ np.array([0, 0, 0, 1.0]))[2]))
            with _pass_state(self.ctx, target, "alpha"):
                for item in transparent:
                    self._issue(item, scene, phase)
        if target is not self.fbo:
            self.ctx.copy_framebuffer(self.fbo, target)

    def _draw_background(self, scene: Scene, technique_defines: dict, technique_values: dict) -> None:
        """The environment behind everything: a viewport-filling triangle at the far plane,
        no depth test or writes, output encoded as the technique's (its tone map)."""
        from bumpkit.gl.programs import ProgramRecipe
        from bumpkit.render.environment import resolve

        if resolve(scene.environment) is None:
            raise ValueError("background 'environment' needs an environment (the scene has none)")
        defines = {k: v for k, v in technique_defines.items() if k in OUTPUT_DEFINES}
        program = self.programs.get(ProgramRecipe(vertex="programs/background.vert.glsl",
                                                  fragment="programs/background.frag.glsl",
                                                  defines=tuple(sorted({**defines, "ENVIRONMENT_LIGHT": 1}.items()))))
        active = self.members(program)
        environment = self._environment(scene)
        for name in ENVIRONMENT_SAMPLERS & active:
            program[name].value = SAMPLER_UNITS[name]
            environment[name].use(SAMPLER_UNITS[name])
        uniforms = {"environment_levels": environment["environment_levels"],
                    "environment_intensity": technique_values["environment_intensity"]}
        for name, value in uniforms.items():
            if name in active:
                program[name].value = value
        if "eye_to_world" in active:
            program["eye_to_world"].write(np.asarray(scene.camera.view()[:3, :3].T, np.float32).T.tobytes())
        if "inverse_projection" in active:
            program["inverse_projection"].write(gl_matrix(np.linalg.inv(scene.camera.projection(self.aspect))))
        state = self._program_state(program)  # its vertex arrays go with the program
        vao = state.vaos.get("background")
        if vao is None:
            vao = state.vaos["background"] = self.ctx.vertex_array(program, [])
        self.ctx.disable(self.ctx.DEPTH_TEST)
        vao.render(vertices=3)
        self.ctx.enable(self.ctx.DEPTH_TEST)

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
        self._program_states.clear()
        for _, textures in self._environments.values():
            self._release_environment(textures)
        self._environments.clear()
        self._meshes.clear()
        self._textures.clear()
        self.programs.release()
        self._release_framebuffers()
        self._watch.close()
        if self._owns_context:
            release_context(self.ctx)


@dataclass(frozen=True)
class _ObjectView:
    """What ``Technique.recipe`` reads from a scene, for a static object."""

    obj: object
    scene: Scene

    @property
    def mesh(self):
        return self.obj.mesh

    @property
    def maps(self):
        return self.obj.maps

    @property
    def double_sided(self):
        return self.obj.double_sided

    @property
    def environment(self):
        return self.scene.environment

    normal_format = "rgba8"


class _pass_state:
    """Blending and depth state of one pass: replace, add, subtract (target - fragment),
    or alpha (straight alpha, depth test on, depth writes off); restored on exit."""

    def __init__(self, ctx, fbo, blend: str):
        self.ctx, self.fbo, self.blend = ctx, fbo, blend

    def __enter__(self):
        import moderngl

        ctx = self.ctx
        if self.blend == "replace":
            return self
        ctx.enable(ctx.BLEND)
        if self.blend == "alpha":
            ctx.blend_func = (ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA, ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA)
            ctx.blend_equation = moderngl.FUNC_ADD
        else:
            ctx.blend_func = (ctx.ONE, ctx.ONE)
            ctx.blend_equation = moderngl.FUNC_REVERSE_SUBTRACT if self.blend == "subtract" else moderngl.FUNC_ADD
            ctx.depth_func = "<="  # the same surface again: its own depth must pass
        self.fbo.depth_mask = False
        return self

    def __exit__(self, *exc):
        import moderngl

        ctx = self.ctx
        ctx.disable(ctx.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.blend_func = ctx.DEFAULT_BLENDING
        ctx.depth_func = "<"
        self.fbo.depth_mask = True
        return False


class _coverage_state:
    """Alpha-to-coverage on for a multisampled draw."""

    def __init__(self, ctx, samples: int):
        self.ctx, self.on = ctx, samples > 0

    def __enter__(self):
        if self.on:
            # alpha picks the covered samples, which then store alpha 1: the resolved
            # alpha is the share of the pixel covered, as for any other edge
            self.ctx.enable_direct(_GL_SAMPLE_ALPHA_TO_COVERAGE)
            self.ctx.enable_direct(_GL_SAMPLE_ALPHA_TO_ONE)
        return self

    def __exit__(self, *exc):
        if self.on:
            self.ctx.disable_direct(_GL_SAMPLE_ALPHA_TO_COVERAGE)
            self.ctx.disable_direct(_GL_SAMPLE_ALPHA_TO_ONE)
        return False


_SAMPLER_GL_TYPES = frozenset((*range(0x8B5D, 0x8B65), *range(0x8DC0, 0x8DC6), *range(0x8DC9, 0x8DD9),
                                *range(0x900C, 0x9010), *range(0x9108, 0x910E)))
"""GL's sampler types (float, int and unsigned; 1D to cube arrays, shadow, multisample)."""


def check_samplers(program, members=None) -> None:
    """Refuse a program that declares a sampler :data:`~bumpkit.gl.textures.SAMPLER_UNITS`
    has no unit for: unbound, it would silently read whatever is on unit 0 (the colour
    map). One-line :class:`~bumpkit.errors.ShaderCompileError` naming the sampler and the
    table's names (a program's fault, not a value's)."""
    import moderngl

    for name in sorted(members if members is not None else frozenset(program)):
        member = program[name]
        if isinstance(member, moderngl.Uniform) and member.gl_type in _SAMPLER_GL_TYPES:
            base = name.split("[", 1)[0]
            if base not in SAMPLER_UNITS:
                raise ShaderCompileError(f"the program declares the sampler {base!r}, which has no texture unit "
                                 f"(samplers: {', '.join(SAMPLER_UNITS)}; bumpkit.gl.textures.SAMPLER_UNITS)")


def straight_alpha(frame: np.ndarray, clear_color) -> np.ndarray:
    r"""A frame composited over the clear colour :math:`B`, as the framebuffer holds it, as
    straight alpha: the colour the scene put there, without :math:`B`.

    Blending "over" is associative, so whatever was drawn the framebuffer holds
    :math:`P = C + (1 - \alpha) B` with :math:`C` the premultiplied colour of everything
    drawn and :math:`\alpha` its coverage (the alpha channel, blended with
    ``ONE, ONE_MINUS_SRC_ALPHA``). Hence

    .. math::

        S = \frac{P - (1 - \alpha) B}{\alpha}, \qquad \alpha > 0,

    and :math:`S = B` where :math:`\alpha = 0`. Opaque pixels (:math:`\alpha = 1`) are
    returned unchanged. Rounding to 8 bits grows as :math:`1/\alpha` at faint pixels.
    """
    alpha = frame[..., 3]
    partial = (alpha > 0) & (alpha < 255)
    if not partial.any():
        return frame
    out = frame.copy()
    a = alpha[partial].astype(np.float32)[:, None] / np.float32(255.0)
    background = np.asarray(clear_color[:3], np.float32) * np.float32(255.0)
    colour = (frame[partial][:, :3].astype(np.float32) - (1.0 - a) * background) / a
    out[partial, :3] = np.clip(np.rint(colour), 0, 255).astype(np.uint8)
    return out


def bind(technique, params: dict | None = None):
    """A :class:`~bumpkit.techniques.model.Binding` of ``technique`` (a catalogue name, a
    Technique, or a Binding already, which takes no further ``params``)."""
    from bumpkit.techniques import get_technique
    from bumpkit.techniques.model import Binding

    if isinstance(technique, Binding):
        if params:
            raise ValueError("a Binding has its parameters already; give params to Technique.bind instead")
        return technique
    tech = get_technique(technique) if isinstance(technique, str) else technique
    return tech.bind(params)


def technique_uniforms(tech, scene: Scene, params: dict | None = None) -> dict:
    """The scene's lighting and light, overridden by the technique's parameter values, with
    the products the shaders use (:func:`lighting_products`)."""
    return binding_uniforms(tech.bind(params), scene)


def binding_uniforms(binding, scene: Scene) -> dict:
    """:func:`technique_uniforms` of a :class:`~bumpkit.techniques.model.Binding`."""
    from bumpkit.techniques.lighting import SHARED_UNIFORM_DEFAULTS

    uniforms = {**SHARED_UNIFORM_DEFAULTS, **scene.lighting.uniforms()}
    uniforms["light_eye"] = tuple(float(c) for c in scene.light_eye)
    uniforms.update(binding.uniforms)
    uniforms.update(lighting_products(uniforms))
    return uniforms


def lighting_products(values: dict) -> dict:
    """K_amb (x) L_amb, K_diff (x) L_diff, K_spec (x) L_spec, in float32 as the GPU would
    multiply them (``shaders/common/material.glsl`` says why they are precomputed)."""
    def product(k: str, l: str) -> tuple:
        return tuple(float(v) for v in np.float32(values[k]) * np.float32(values[l]))

    return {"ambient_term": product("kamb", "lamb"), "diffuse_factor": product("kdiff", "ldiff"),
            "specular_factor": product("kspec", "lspec")}


def _glsl_float(value: float) -> str:
    # repr of a float32 value widened to double: parsed back as float32 it is the same value
    return repr(float(np.float32(value)))


def lighting_constants(uniforms: dict) -> dict:
    """``LIGHTING_CONSTANTS`` and the values of the products and K_shi as GLSL literals."""
    def vec4(values) -> str:
        return "vec4(" + ", ".join(_glsl_float(v) for v in values) + ")"

    return {"LIGHTING_CONSTANTS": 1, "AMBIENT_TERM": vec4(uniforms["ambient_term"]),
            "DIFFUSE_FACTOR": vec4(uniforms["diffuse_factor"]), "SPECULAR_FACTOR": vec4(uniforms["specular_factor"]),
            "KSHI": _glsl_float(uniforms["kshi"])}
