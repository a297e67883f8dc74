"""The one Renderer: CLI, demo, homework mode, benchmarks and tests all draw through it.

A :class:`Renderer` owns an offscreen framebuffer (RGBA8 colour + 24-bit depth) and
caches GPU resources per mesh, per map set and per program. :meth:`Renderer.render`
draws a scene with a catalogue technique; :meth:`Renderer.draw` takes any linked
program with ggsample09's interface (attributes ``pv``, ``nv``, ``tv``; uniforms ``mw``,
``mc``, ``mg``; samplers ``color`` on unit 0 and ``normal`` on unit 1), which is how a
student's own shaders run unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.gl.context import create_headless_context
from bumpkit.gl.programs import ProgramCache
from bumpkit.gl.textures import color_texture, normal_texture
from bumpkit.maps import height_to_normal
from bumpkit.mesh import Mesh
from bumpkit.render.camera import gl_matrix, normal_matrix
from bumpkit.render.scene import Scene

# attribute name -> (components, offset in floats) in Mesh.interleaved() rows
_ATTRIBUTES = {"pv": (3, 0), "nv": (3, 3), "tv": (2, 6)}
_TEXTURE_UNITS = {"color": 0, "normal": 1}


@dataclass
class _GpuMesh:
    vbo: object
    ibo: object
    stride_floats: int


class Renderer:
    """Offscreen renderer of ``size = (width, height)`` pixels."""

    def __init__(self, ctx=None, *, size: tuple[int, int] = (640, 480)):
        self.ctx = ctx if ctx is not None else create_headless_context()
        self.programs = ProgramCache(self.ctx)
        self._meshes: dict[int, tuple[Mesh, _GpuMesh]] = {}
        self._vaos: dict[tuple[int, int], object] = {}
        self._textures: dict[tuple, tuple[object, object]] = {}
        self._members: dict[int, tuple[object, frozenset]] = {}
        self.fbo = None
        self.resize(size)

    # --- framebuffer -------------------------------------------------------------------
    def resize(self, size: tuple[int, int]) -> None:
        width, height = int(size[0]), int(size[1])
        limit = self.ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", 16384)
        if not (1 <= width <= limit and 1 <= height <= limit):
            raise ValueError(f"frame size {width}x{height} outside 1..{limit}")
        if self.fbo is not None:
            if self.fbo.size == (width, height):
                return
            self._release_framebuffer()
        self.size = (width, height)
        self.fbo = self.ctx.framebuffer(
            color_attachments=[self.ctx.renderbuffer((width, height), 4)],
            depth_attachment=self.ctx.depth_renderbuffer((width, height)),
        )

    def _release_framebuffer(self) -> None:
        # moderngl rebinds the last used framebuffer when it makes a new one; if that is
        # the deleted one, GL raises GL_INVALID_OPERATION. Bind the default (0) first.
        attachments = (*self.fbo.color_attachments, self.fbo.depth_attachment)
        self.ctx.detect_framebuffer(0).use()
        self.fbo.release()
        for attachment in attachments:
            attachment.release()
        self.fbo = None

    @property
    def aspect(self) -> float:
        return self.size[0] / self.size[1]

    # --- resources ---------------------------------------------------------------------
    def _gpu_mesh(self, mesh: Mesh) -> _GpuMesh:
        entry = self._meshes.get(id(mesh))
        if entry is None or entry[0] is not mesh:
            rows = mesh.interleaved()
            gpu = _GpuMesh(
                vbo=self.ctx.buffer(rows.tobytes()),
                ibo=self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype=np.uint32).tobytes()),
                stride_floats=rows.shape[1],
            )
            entry = (mesh, gpu)
            self._meshes[id(mesh)] = entry
        return entry[1]

    def members(self, program) -> frozenset:
        """The names of a program's active uniforms and attributes (moderngl's ``in``
        walks them all on every call, which costs more than the draw on small frames)."""
        entry = self._members.get(id(program))
        if entry is None or entry[0] is not program:
            entry = (program, frozenset(program))
            self._members[id(program)] = entry
        return entry[1]

    def _vao(self, program, mesh: Mesh):
        key = (id(program), id(mesh))
        entry = self._vaos.get(key)
        # ids can be reused once a program is rebuilt (hot reload): check identity too
        if entry is not None and entry[0] is program and entry[1] is mesh:
            return entry[2]
        if entry is not None:
            entry[2].release()
        gpu = self._gpu_mesh(mesh)
        # Unused attributes are optimised out of a program: pad over them so that any
        # shader with a subset of ggsample09's inputs still binds.
        fmt, names, cursor = [], [], 0
        active = self.members(program)
        for name, (count, offset) in sorted(_ATTRIBUTES.items(), key=lambda kv: kv[1][1]):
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
        self._vaos[key] = (program, mesh, vao)
        return vao

    def scene_textures(self, scene: Scene):
        """The (colour, normal) textures of a scene's maps, made once per maps/nz/format."""
        key = (id(scene.maps), scene.nz, scene.normal_format)
        entry = self._textures.get(key)
        if entry is None:
            normal_map = height_to_normal(scene.maps.height, nz=scene.nz)
            entry = (
                color_texture(self.ctx, scene.maps.color),
                normal_texture(self.ctx, normal_map, scene.normal_format),
            )
            # keep the maps object alive so its id() is not reused by another
            self._textures[key] = (*entry, scene.maps)
        return entry[0], entry[1]

    # --- drawing -----------------------------------------------------------------------
    def draw(self, program, scene: Scene, phase: float, uniforms: dict | None = None) -> None:
        """Draw ``scene`` at animation phase ``t`` with ``program`` (framebuffer cleared first)."""
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = (0, 0, *self.size)
        ctx.enable_only(ctx.DEPTH_TEST | ctx.CULL_FACE)
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        self.fbo.clear(*scene.clear_color, depth=1.0)

        model_view = scene.camera.view() @ scene.model(phase)
        values = {
            "mw": gl_matrix(model_view),
            "mc": gl_matrix(scene.camera.projection(self.aspect) @ model_view),
            "mg": gl_matrix(normal_matrix(model_view)),
        }
        active = self.members(program)
        for name, data in values.items():
            if name in active:
                program[name].write(data)
        color, normal = self.scene_textures(scene)
        for name, unit in _TEXTURE_UNITS.items():
            if name in active:
                program[name].value = unit
        color.use(_TEXTURE_UNITS["color"])
        normal.use(_TEXTURE_UNITS["normal"])
        for name, value in (uniforms or {}).items():
            if name in active:
                program[name].value = value
        self._vao(program, scene.mesh).render()

    def read(self) -> np.ndarray:
        """The framebuffer as (H, W, 4) uint8, row 0 = top of the picture."""
        data = self.fbo.read(components=4, alignment=1)
        width, height = self.size
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 4)[::-1].copy()

    def render(self, scene: Scene, technique, phase: float = 0.0, params: dict | None = None) -> np.ndarray:
        """Draw a catalogue technique (name or :class:`~bumpkit.techniques.Technique`) at
        animation phase ``t`` (see :class:`~bumpkit.render.scene.Scene`) and read back."""
        from bumpkit.techniques import get_technique

        tech = get_technique(technique) if isinstance(technique, str) else technique
        program = self.programs.get(tech.recipe(scene))
        uniforms = scene.lighting.uniforms()
        uniforms["light_eye"] = tuple(float(c) for c in scene.light_eye)
        uniforms.update(tech.uniforms(params))
        self.draw(program, scene, phase, uniforms)
        return self.read()

    def release(self) -> None:
        for _, _, vao in self._vaos.values():
            vao.release()
        for _, gpu in self._meshes.values():
            gpu.vbo.release()
            gpu.ibo.release()
        for color, normal, _ in self._textures.values():
            color.release()
            normal.release()
        self.programs.release()
        if self.fbo is not None:
            self._release_framebuffer()
        self._vaos.clear()
        self._members.clear()
        self._meshes.clear()
        self._textures.clear()
