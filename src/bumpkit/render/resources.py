"""What a renderer keeps on the GPU between frames, each within a budget (least recently
used out first, :mod:`bumpkit.gl.lru`): the texture sets of map sets (texture bytes), the
vertex and index buffers of meshes (bytes) and, per program, its active inputs and vertex
arrays (a count of programs).

Map sets and meshes are held by identity and weakly, so dropping them frees their GPU
copies at the next lookup: a notebook or batch loop that draws many map sets does not
keep them all alive.
"""

from __future__ import annotations

import os
import weakref
from dataclasses import dataclass, field

import numpy as np

from bumpkit.errors import InputError
from bumpkit.gl.lru import DeathWatch, LruCache
from bumpkit.mesh import Mesh
from bumpkit.render.scene_textures import SceneTextures
from bumpkit.i18n import N_, Text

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
        raise InputError(Text(N_("{texture_budget_variable}={text}: must be a number of MiB >= 0"), texture_budget_variable=TEXTURE_BUDGET_VARIABLE, text=repr(text)))
    return int(mib * 2**20)


@dataclass
class GpuMesh:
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
class ProgramState:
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


class GpuResources:
    def __init__(self, ctx, *, texture_budget: int, mesh_budget: int, program_budget: int):
        self.ctx = ctx
        # map sets and meshes by id, held weakly: the watch says when one has died, so
        # that its entries go before its id can be reused
        self._watch = DeathWatch()
        self.textures = LruCache(texture_budget, cost=lambda textures: textures.nbytes, evict=self._drop_texture_set)
        self.meshes = LruCache(mesh_budget, cost=lambda gpu: gpu.nbytes, evict=self._drop_mesh)
        self.program_states = LruCache(program_budget, evict=lambda key, state: state.release())

    @property
    def caches(self) -> tuple:
        return self.program_states, self.meshes, self.textures

    def collect_dead(self) -> None:
        # before every lookup: an object that reuses an id was made after its old owner
        # died, so by then the watch has queued the old one
        dead = self._watch.collect()
        if dead:
            self.textures.discard_where(lambda key: key[0] in dead)
            self.meshes.discard_where(lambda key: key in dead)

    def usage(self) -> dict:
        return {
            "texture_bytes": int(self.textures.total),
            "texture_sets": len(self.textures),
            "mesh_bytes": int(self.meshes.total),
            "meshes": len(self.meshes),
            "vertex_arrays": sum(len(state.vaos) for _, state in self.program_states.items()),
        }

    # --- programs ----------------------------------------------------------------------
    def program_state(self, program) -> ProgramState:
        state = self.program_states.get(id(program))
        if state is None or state.program is not program:  # held, so its id is not reused
            state = ProgramState(program, frozenset(program))
            self.program_states.put(id(program), state)
        return state

    def forget_program(self, program) -> None:
        """Drop a program's vertex arrays and inputs (before it is released)."""
        state = self.program_states.peek(id(program))
        if state is not None and state.program is program:
            self.program_states.discard(id(program))

    # --- textures ----------------------------------------------------------------------
    def textures_for(self, maps, *, nz: float, normal_format: str) -> SceneTextures:
        """The texture set of one map set, made once per maps/nz/format (and again after
        the budget or :meth:`forget_maps` dropped it)."""
        self.collect_dead()
        key = (id(maps), nz, normal_format)
        textures = self.textures.get(key)
        if textures is not None and textures.maps is not maps:  # a dead map set's id reused
            self.textures.discard(key)
            textures = None
        if textures is None:
            textures = SceneTextures(self.ctx, maps, nz=nz, normal_format=normal_format)
            self.textures.put(key, textures)
            self._watch.watch(maps)
        return textures

    def forget_maps(self, maps) -> None:
        self.textures.discard_where(lambda key: key[0] == id(maps) and self.textures.peek(key).maps is maps)

    def release_textures(self, maps) -> None:
        for key in [k for k, textures in self.textures.items() if textures.maps is maps]:
            self.textures.pop(key).release()

    def _drop_texture_set(self, key, textures: SceneTextures) -> None:
        textures.release()
        if not any(other[0] == key[0] for other in self.textures.keys()):
            self._watch.unwatch(key[0])

    # --- meshes ------------------------------------------------------------------------
    def gpu_mesh(self, mesh: Mesh) -> GpuMesh:
        self.collect_dead()
        gpu = self.meshes.get(id(mesh))
        if gpu is not None and gpu.mesh() is not mesh:  # a dead mesh's id reused
            self.meshes.discard(id(mesh))
            gpu = None
        if gpu is None:
            rows = mesh.interleaved()
            gpu = GpuMesh(
                mesh=weakref.ref(mesh),
                vbo=self.ctx.buffer(rows.tobytes()),
                ibo=self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype=np.uint32).tobytes()),
                stride_floats=rows.shape[1],
            )
            self.meshes.put(id(mesh), gpu)
            self._watch.watch(mesh)
        return gpu

    def forget_mesh(self, mesh) -> None:
        gpu = self.meshes.peek(id(mesh))
        if gpu is not None and gpu.mesh() is mesh:
            self.meshes.discard(id(mesh))

    def _drop_mesh(self, mesh_id: int, gpu: GpuMesh) -> None:
        for _, state in self.program_states.items():
            state.drop_mesh(mesh_id)
        gpu.release()
        self._watch.unwatch(mesh_id)

    def vertex_array(self, program, mesh: Mesh):
        """The vertex array of ``program`` over ``mesh``'s buffers, made once. Attributes a
        program does not use are optimised out of it: the layout pads over them, so any
        shader with a subset of ggsample09's inputs still binds."""
        gpu = self.gpu_mesh(mesh)  # first: it drops the vertex arrays of a stale mesh id
        state = self.program_state(program)
        vao = state.vaos.get(id(mesh))
        if vao is not None:
            return vao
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

    def release(self) -> None:
        self.program_states.clear()
        self.meshes.clear()
        self.textures.clear()
        self._watch.close()
