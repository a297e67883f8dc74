"""What a technique is, as data: features (``USE_*`` defines), parameters bound to
uniforms, choices bound to defines, and (for multi-pass methods) a list of passes.

A parameter's name is the GLSL uniform it sets; its range and default serve the CLI
(``--set``), scene files, the Python API and the viewer's widgets alike.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from bumpkit.errors import InputError
from bumpkit.gl.programs import ProgramRecipe
from bumpkit.techniques.chunks import Chunk

Value = float | tuple[float, ...]

from bumpkit.validation import NORMAL_FORMATS  # noqa: E402,F401 - one definition (light to import)
from bumpkit.validation import DEFORMATION_DEFINES  # noqa: E402
from bumpkit.i18n import N_, Text



@dataclass(frozen=True)
class Parameter:
    """A uniform a user may set: default, inclusive range per component, one-line help."""

    name: str
    default: Value
    minimum: float
    maximum: float
    help: str
    components: int = 1
    texture: str | None = None  # set: also a build option of that sampler's texture
    uniform: bool = True        # False: only a texture option (a cube map's size, a pre-blur)

    direction: bool = False     # a direction vector: all components zero points nowhere
    power_of_two: bool = False  # a texture size that must be 2^k (a cube map's edge)

    def check(self, value) -> Value:
        """The value as the uniform takes it: a number, or a tuple of ``components``
        numbers (text as a comma list; one number for a vector is a grey shorthand), each
        finite and in ``minimum..maximum``; a direction must not be all zeros, a texture
        size a power of two. The one check for ``--set``, scene files, the API and the
        viewer, so a bad texture option is refused when given, not when drawn."""
        from bumpkit.validation import parse_number, shown, vector_text

        if isinstance(value, str):
            items = value.split(",")
        else:
            items = value.tolist() if hasattr(value, "tolist") else value  # numpy arrays and scalars
            if not isinstance(items, (list, tuple)):
                items = [items]
        values = [parse_number(v) for v in items]
        if not values or any(v is None for v in values):
            raise InputError(Text(N_("parameter {name}={value} is not a number or a comma-separated vector"), name=self.name, value=shown(value)))
        if len(values) == 1 and self.components > 1:
            values = values * self.components  # a grey shorthand: kspec=0.4 means (0.4, 0.4, 0.4, 0.4)
        if len(values) != self.components:
            raise InputError(Text(N_("parameter {name} takes {components} numbers, got {count}"), name=self.name, components=self.components, count=len(values)))
        if not all(math.isfinite(v) and self.minimum <= v <= self.maximum for v in values):
            raise InputError(Text(N_("parameter {name}={vector_text} is outside {minimum}..{maximum}"), name=self.name, vector_text=vector_text(values), minimum=format(self.minimum, "g"), maximum=format(self.maximum, "g")))
        if self.direction and not any(values):
            raise InputError(Text(N_("parameter {name}={vector_text} is a zero vector; a direction needs a "
                                       "non-zero component"), name=self.name, vector_text=vector_text(values)))
        if self.power_of_two and not all(v == int(v) and int(v) & (int(v) - 1) == 0 for v in values):
            raise InputError(Text(N_("parameter {name}={vector_text} is not a power of two (1, 2, 4 ... "
                                       "{maximum})"), name=self.name, vector_text=vector_text(values), maximum=format(self.maximum, "g")))
        return values[0] if self.components == 1 else tuple(values)


@dataclass(frozen=True)
class Choice:
    """A switch between shader variants: each option names the defines it adds."""

    name: str
    options: Mapping[str, Mapping[str, object]]
    default: str
    help: str
    # why every option gives the same picture, for a choice that only changes how it is
    # computed (speed); None: each option changes the picture (a test checks either way)
    same_picture: str | None = None

    def check(self, value) -> str:
        """An option's name (a number is taken as its text: ``steps=16``); an on/off
        choice also takes what :func:`bumpkit.validation.boolean` does (TOML's true)."""
        from bumpkit.validation import boolean, is_number, shown

        if set(self.options) == {"off", "on"} and not (isinstance(value, str) and value in self.options):
            with contextlib.suppress(InputError):  # else refused below, with the options
                return "on" if boolean(value, self.name) else "off"
        text = value if isinstance(value, str) else (f"{value:g}" if is_number(value) else None)
        if text not in self.options:
            raise InputError(Text(N_("choice {name}={value}: choose from {names}"), name=self.name, value=shown(value), names=', '.join(self.options)))
        return text


@dataclass(frozen=True)
class Pass:
    """One pass of a multi-pass technique: extra defines and how it blends into the target."""

    defines: Mapping[str, object]
    blend: str = "replace"  # replace | add | subtract (target - fragment)


@dataclass(frozen=True)
class Technique:
    name: str
    title: str
    section: str
    summary: str
    chunks: tuple[Chunk, ...]  # each declared (bumpkit.techniques.chunks); a plain path is looked up
    parameters: tuple[Parameter | Choice, ...] = ()
    features: tuple[str, ...] = ()
    passes: tuple[Pass, ...] = ()
    vertex: str = "programs/surface.vert.glsl"
    fragment: str = "programs/surface.frag.glsl"
    tess_control: str | None = None     # both set: drawn as 3-vertex patches (displacement, §9)
    tess_evaluation: str | None = None
    family: str = "ggsample09"
    needs_tangents: bool = True
    blend: str = "opaque"  # opaque | alpha (straight alpha, drawn after opaque objects, no depth writes)
    samples: int = 0       # 4: drawn into a 4x MSAA target with alpha-to-coverage, then resolved
    # the normal map made for a material that has only heights: "up" (+Y up, what
    # normal_y=up reads) or "ggsample09" (the original program's own map, its quirk included)
    material_normal_map: str = "up"
    # the height map's levels the technique reads: "all" (the marches pick a mip level per
    # pixel) or "base" (it reads level 0 only, with textureLod(..., 0.0): the height
    # texture is made without mipmaps, the same texels, which a software rasteriser
    # samples on its cheapest path, about 40 % less per lookup on llvmpipe)
    height_levels: str = "all"
    # shaded by Lambert's share of the material's diffuse colour alone (Dot3, §5.6): under
    # the glTF core a metal has no diffuse colour and draws black (the render command says so)
    lambert_only: bool = False

    def __post_init__(self):
        from bumpkit.techniques.chunks import chunk

        object.__setattr__(self, "chunks", tuple(chunk(c) for c in self.chunks))

    def all_parameters(self) -> tuple[Parameter | Choice, ...]:
        """The technique's own parameters, then the shared lighting/material ones."""
        from bumpkit.techniques.lighting import LIGHTING_PARAMETERS

        return self.parameters + LIGHTING_PARAMETERS

    def parameter(self, name: str) -> Parameter | Choice:
        for p in self.all_parameters():
            if p.name == name:
                return p
        names = ", ".join(p.name for p in self.all_parameters())
        raise InputError(Text(N_("technique {name} has no parameter {name2} (parameters: {names})"), name=self.name, name2=repr(name), names=names))

    def bind(self, params: Mapping[str, object] | None = None) -> "Binding":
        """The parameter values resolved once into a :class:`Binding` (defines, uniforms,
        texture options): unknown names and bad values (out of range, a zero direction, a
        cube map size that is not a power of two) are refused here, when they are given,
        not when something is drawn."""
        from bumpkit.techniques.lighting import LIGHTING

        given = dict(params or {})
        values = {name: self.parameter(name).check(value) for name, value in given.items()}
        defines: dict[str, object] = {feature: 1 for feature in self.features}
        uniforms: dict[str, Value] = {}
        options: dict[str, dict[str, Value]] = {"normal": {"material_normal_map": self.material_normal_map}}
        if self.height_levels == "base":
            options["height_map"] = {"levels": "base"}
        for p in self.all_parameters():
            value = values.get(p.name, p.default)
            if isinstance(p, Choice):
                defines.update(p.options[p.check(value)])
            elif p.uniform and (p.name in values or p in self.parameters):
                uniforms[p.name] = p.check(value) if p.name not in values else value
        if LIGHTING.check(values.get("lighting", LIGHTING.default)) == "pbr":
            options["color"] = {"linear": 1}  # the glTF core reads colour maps in linear light
            options["emissive_map"] = {"linear": 1}
        for p in self.parameters:
            if isinstance(p, Parameter) and p.texture is not None:
                options.setdefault(p.texture, {})[p.name] = values.get(p.name, p.default)
        return Binding(technique=self, values=values, defines=defines, uniforms=uniforms, texture_options=options)

    def resolve(self, params: Mapping[str, object] | None = None) -> tuple[dict[str, object], dict[str, Value]]:
        """(defines, uniforms) for the given parameter values (:meth:`bind`)."""
        binding = self.bind(params)
        return dict(binding.defines), dict(binding.uniforms)

    def texture_options(self, params: Mapping[str, object] | None = None) -> dict[str, dict[str, Value]]:
        """Build options per sampler from the parameters that shape a texture (e.g. a cube map's size)."""
        return {name: dict(options) for name, options in self.bind(params).texture_options.items()}

    def recipe(self, scene=None, params: Mapping[str, object] | None = None, extra: Mapping[str, object] | None = None) -> ProgramRecipe:
        """The program for this technique; the scene adds features its maps and mesh imply."""
        return self.bind(params).recipe(scene, extra)

    @property
    def reads_normal_map(self) -> bool:
        """True when one of the technique's chunks shades with the normal map's normal
        (:attr:`bumpkit.techniques.chunks.Chunk.decodes_normals`)."""
        return any(c.decodes_normals for c in self.chunks)

    @property
    def samplers(self) -> frozenset[str]:
        """The samplers the technique's chunks and stage programs read (their declarations,
        :mod:`bumpkit.techniques.chunks`): the map kinds it draws with."""
        from bumpkit.techniques.chunks import PROGRAM_MAPS

        programs = (self.vertex, self.fragment, self.tess_control, self.tess_evaluation)
        return (frozenset(m for c in self.chunks for m in c.maps)
                | frozenset(m for p in programs if p is not None for m in PROGRAM_MAPS.get(p, ())))

    @property
    def patches(self) -> bool:
        """True when the technique tessellates: its meshes are drawn as triangle patches."""
        return self.tess_evaluation is not None

    def uniforms(self, params: Mapping[str, object] | None = None) -> dict[str, Value]:
        return dict(self.bind(params).uniforms)


@dataclass(frozen=True)
class Binding:
    """A technique with its parameter values resolved once (:meth:`Technique.bind`): the
    checked ``values`` as given, the ``defines`` the choices and features build the
    program with, the ``uniforms`` it is drawn with (the technique's own parameters, and
    the shared lighting ones that were given) and the ``texture_options`` per sampler
    (a cube map's size, a pre-blur, linear colour for the glTF core). The renderer draws a
    binding as it is; nothing is checked or resolved again at draw time."""

    technique: Technique
    values: Mapping[str, object]
    defines: Mapping[str, object]
    uniforms: Mapping[str, Value]
    texture_options: Mapping[str, Mapping[str, Value]]

    def draw_options(self, maps) -> dict[str, Mapping[str, Value]]:
        """The texture options to draw ``maps`` with: :attr:`texture_options`, and for a
        map set without heights of its own (``maps.no_heights``: a model whose material
        brings none) the height texture as a flat field on the polygon for these values
        (:func:`~bumpkit.techniques.placement.flush_height`), so that a marching technique
        shows the material as it is instead of sliding it by a depth it does not have. The
        one place a flat field is decided: the renderer, the viewer's sliders and explain
        all draw through it."""
        options = dict(self.texture_options)
        if getattr(maps, "no_heights", False):
            from bumpkit.techniques.placement import flush_height

            options["height_map"] = {**options.get("height_map", {}), "flat": flush_height(self.technique, self.values)}
        return options

    @property
    def writes_data(self) -> bool:
        """True when the program writes data instead of a picture (``output=hit-uv``)."""
        return bool(DATA_OUTPUTS & set(self.defines))

    def recipe(self, scene=None, extra: Mapping[str, object] | None = None) -> ProgramRecipe:
        """The program: the technique's files and chunks with these defines, plus
        ``OUTPUT_OPAQUE`` for an opaque single-pass technique, the features the scene's
        maps and mesh imply (:func:`scene_defines`) and ``extra``."""
        tech = self.technique
        defines = dict(self.defines)
        if tech.blend == "opaque" and not tech.samples and not tech.passes and not self.writes_data:
            # an opaque surface covers its pixel whatever alpha its maps hold (multi-pass
            # methods write their own alpha per pass; alpha-to-coverage needs alpha)
            defines["OUTPUT_OPAQUE"] = 1
        if scene is not None:
            defines.update(scene_defines(scene))
            if "LIGHTING_PBR" not in defines:
                defines.pop("ENVIRONMENT_LIGHT", None)  # only the glTF core samples the environment
        defines.update(extra or {})
        return ProgramRecipe(vertex=tech.vertex, fragment=tech.fragment, tess_control=tech.tess_control,
                             tess_evaluation=tech.tess_evaluation, defines=tuple(sorted(defines.items())),
                             chunks=tech.chunks)


DATA_OUTPUTS = frozenset({"DEBUG_HIT_UV", "DEBUG_EXPLAIN"})
"""Defines that make a program write data instead of a picture (every channel a value)."""

RECIPE_DEFINES = ("OUTPUT_OPAQUE",)
"""Defines :meth:`Technique.recipe` adds from the technique's kind (opaque or not)."""

SCENE_DEFINES = ("NORMAL_MAP_SIGNED", "USE_VERTEX_TANGENT", "USE_VERTEX_COLOR", "DOUBLE_SIDED", "ENVIRONMENT_LIGHT",
                 "USE_TEXCOORD_1", "USE_UV_TRANSFORMS", "PUNCTUAL_LIGHTS", "DEFAULT_LIGHT_OFF", *DEFORMATION_DEFINES)
"""Every define :func:`scene_defines` can produce."""


def scene_defines(scene) -> dict[str, object]:
    """Features that follow from the scene (its maps, mesh, formats) rather than the technique."""
    defines: dict[str, object] = {}
    if scene.normal_format != "rgba8":
        defines["NORMAL_MAP_SIGNED"] = 1
    if getattr(scene.mesh, "tangents", None) is not None:
        defines["USE_VERTEX_TANGENT"] = 1
    if getattr(scene.mesh, "colors", None) is not None:
        defines["USE_VERTEX_COLOR"] = 1
    if getattr(scene.mesh, "uvs1", None) is not None:
        defines["USE_TEXCOORD_1"] = 1
    if getattr(scene.mesh, "deformation", None) is not None:
        defines.update(scene.mesh.deformation.defines())  # posed in the vertex stage
    if getattr(scene, "double_sided", False):
        defines["DOUBLE_SIDED"] = 1
    if getattr(scene, "environment", None) is not None:
        defines["ENVIRONMENT_LIGHT"] = 1  # kept by Technique.recipe for the glTF core only
    lights = getattr(scene, "lights", ())
    if lights:  # the file's lights: a loop of this many (common/punctual_lights.glsl)
        defines["PUNCTUAL_LIGHTS"] = len(lights)
        if not getattr(scene, "default_light", True):
            defines["DEFAULT_LIGHT_OFF"] = 1
    maps = getattr(scene, "maps", None)
    if maps is not None:
        if getattr(maps, "uv_transforms", None):
            defines["USE_UV_TRANSFORMS"] = 1
    return defines


@dataclass(frozen=True)
class Preset:
    """A named choice of technique, built-in maps, mesh and parameter values."""

    name: str
    technique: str
    description: str
    material: str = "planet"
    params: Mapping[str, object] = field(default_factory=dict)
    compare_with: str | None = None  # a second preset: the lecture's "without" picture
    phase: float = 0.125
    mesh: str = "sphere"
    normal_format: str = "rgba8"


def index(items: Sequence, kind: str) -> dict:
    out = {}
    for item in items:
        if item.name in out:
            raise ValueError(f"duplicate {kind} {item.name!r}")
        out[item.name] = item
    return out
