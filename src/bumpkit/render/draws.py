"""One object to draw, as the renderer issues it, and the rules a list of them follows:
which samplers a program may declare, and the back-to-front order of see-through ones."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.errors import ShaderCompileError
from bumpkit.gl.textures import SAMPLER_UNITS
from bumpkit.mesh import Mesh
from bumpkit.render.scene import Scene
from bumpkit.render.scene_textures import SceneTextures
from bumpkit.i18n import N_, Text


@dataclass(frozen=True)
class Draw:
    """One object to draw: its program, mesh, textures, model matrix and uniforms."""

    program: object
    mesh: Mesh
    textures: SceneTextures
    model: np.ndarray
    uniforms: dict
    texture_options: dict
    # refuse a sampler without a unit (bumpkit's programs); a student's program (draw) keeps
    # GL's default, unit 0, as the original ggsample09 would give it
    strict_samplers: bool = True
    double_sided: bool = False     # no back-face culling (glTF doubleSided)
    patches: bool = False  # tessellated: drawn as 3-vertex patches
    pose: object = None    # a bumpkit.mesh.deformation.Pose: the mesh posed in the vertex stage


@dataclass(frozen=True)
class ObjectView:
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

    @property
    def lights(self):
        return self.scene.lights

    @property
    def default_light(self):
        return self.scene.default_light

    normal_format = "rgba8"


def back_to_front(draws: list[Draw], view: np.ndarray) -> list[Draw]:
    """See-through draws sorted farthest first: by the eye-space z of each object's origin,
    :math:`(V M (0, 0, 0, 1)^T)_z`, most negative first (blending "over" needs the far
    ones under the near ones)."""
    origin = np.array([0, 0, 0, 1.0])
    return sorted(draws, key=lambda item: float((view @ item.model @ origin)[2]))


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
                raise ShaderCompileError(Text(N_("the program declares the sampler {base}, which has no "
                                                   "texture unit (samplers: {names}; "
                                                   "bumpkit.gl.textures.SAMPLER_UNITS)"), base=repr(base), names=', '.join(SAMPLER_UNITS)))
