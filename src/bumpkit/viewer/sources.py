"""What the viewer can draw: built-in and file maps, the mesh choices and model files.

Meshes come from three places, looked up when the viewer starts so that new ones appear
without viewer changes:

* the stages of :mod:`bumpkit.scenes.library` (``sphere``, ``plane``, ...: a mesh with its
  placement, camera and any static objects), the names ``--mesh`` takes everywhere;
* the shapes of ``bumpkit.mesh.primitives`` (its ``PRIMITIVES`` mapping of names to
  functions of no arguments, or else every public function whose arguments all have
  defaults), offered as ``primitive:NAME``, turning as the sphere does;
* model files (``.gltf``, ``.glb``, ``.obj``) as ``bumpkit render --mesh`` draws them
  (:func:`load_model_stage`: every mesh with its own material, the file's first camera or
  the three-quarter view); the file's materials are the halves' technique ``model``, and a
  catalogue technique chosen instead draws the first mesh on its material
  (:meth:`ModelStage.on_material`), as ``bumpkit render --technique`` does.

Primitives and models get MikkTSpace tangents (``bumpkit.mesh.tangents.ensure_tangents``,
where present), since the sphere's tangent formula is wrong for them.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from bumpkit.errors import BumpkitError, InputError
from bumpkit.mesh import Mesh
from bumpkit.render.scene import Scene, SurfaceMaps

from bumpkit.validation import is_model_file as _is_model_name  # noqa: E402 - the one list of suffixes
from bumpkit.i18n import N_, Text

PRIMITIVE_PREFIX = "primitive:"
STAGE_FIELDS = ("mesh", "camera", "turns_per_cycle", "base_model", "extras")
"""The scene fields a mesh choice sets; the others (maps, light, lighting) stay."""


def _one_line(exc: Exception) -> str:
    from bumpkit.i18n import said

    return " ".join(said(exc).split())  # a bumpkit error's Text in the language spoken


# --- maps ------------------------------------------------------------------------------
def builtin_material_names() -> tuple[str, ...]:
    from bumpkit.scenes.library import MATERIALS

    return tuple(MATERIALS)


def builtin_material(name: str) -> SurfaceMaps:
    from bumpkit.scenes.library import material

    return material(name)


def with_map_file(maps: SurfaceMaps, kind: str, path: Path, word: str | None = None) -> SurfaceMaps:
    """``maps`` with its map of ``kind`` (:data:`bumpkit.map_kinds.MAP_KINDS`) read from
    ``path`` as every way in reads one (:func:`bumpkit.scenes.maps.with_map_files`, ``--map
    KIND=FILE``); the set's name says so (``word``: what it calls the kind)."""
    from bumpkit.scenes.maps import with_map_files

    return replace(with_map_files(maps, files={kind: path}), name=f"{maps.name} + {word or kind} {Path(path).name}")


def with_color_file(maps: SurfaceMaps, path: Path) -> SurfaceMaps:
    """``maps`` with its colour map read from ``path`` (grey is copied to R, G, B)."""
    return with_map_file(maps, "color", path, "colour")


def with_height_file(maps: SurfaceMaps, path: Path) -> SurfaceMaps:
    """``maps`` with its height map read from ``path`` (colour images as their luminance;
    a normal map is refused); a normal map given with the old heights no longer fits and
    is dropped (:func:`bumpkit.scenes.maps.with_map_files`)."""
    return with_map_file(maps, "height", path)


def dropped_map_kind(path: Path) -> str:
    """``"height"`` for a grey image (L, LA, or RGB(A) with R = G = B), else ``"color"``:
    what a map dropped on the window replaces when the panel says "auto"."""
    from bumpkit.io.map_files import read_map_pixels

    pixels = read_map_pixels(path)
    if pixels.shape[2] <= 2:
        return "height"
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    return "height" if np.array_equal(r, g) and np.array_equal(g, b) else "color"


# --- meshes ----------------------------------------------------------------------------
def is_model_file(path) -> bool:
    return _is_model_name(Path(path).name)


@dataclass(frozen=True)
class MeshChoice:
    name: str
    kind: str                        # "stage" or "primitive"
    make: Callable[[], dict]         # -> the scene fields of STAGE_FIELDS


def stage_fields(**given) -> dict:
    """All of :data:`STAGE_FIELDS`: those given, Scene's defaults for the rest (the default
    camera, turning as ggsample09's sphere, no tilt, no static objects)."""
    from bumpkit.render.camera import Camera

    defaults = {"camera": Camera(), "turns_per_cycle": Scene.__dataclass_fields__["turns_per_cycle"].default,
                "base_model": Scene.__dataclass_fields__["base_model"].default, "extras": ()}
    return {**defaults, **given}


def free_standing(mesh: Mesh) -> dict:
    """Scene fields for a mesh on its own."""
    return stage_fields(mesh=mesh)


def with_tangents(mesh: Mesh, source=None) -> Mesh:
    """The mesh with a MikkTSpace frame for the catalogue's techniques, where it can have
    one: a mesh without texture coordinates stays as it is (a technique that needs the
    frame says so when it is chosen, as ``bumpkit render`` does)."""
    if mesh.tangents is not None or not mesh.has_uvs or importlib.util.find_spec("bumpkit.mesh.tangents") is None:
        return mesh
    from bumpkit.mesh.tangents import ensure_tangents

    return ensure_tangents(mesh, source=source)


def _stage_choices() -> list[MeshChoice]:
    from bumpkit.scenes.library import STAGES, stage

    return [MeshChoice(name, "stage", lambda name=name: stage_fields(**stage(name))) for name in STAGES]


def _primitive_choices() -> tuple[list[MeshChoice], str | None]:
    if importlib.util.find_spec("bumpkit.mesh.primitives") is None:
        return [], None
    try:
        module = importlib.import_module("bumpkit.mesh.primitives")
    except Exception as exc:  # another area's module: report it and keep the viewer usable
        return [], f"bumpkit.mesh.primitives failed to import: {_one_line(exc)}"
    table = getattr(module, "PRIMITIVES", None)
    if table is None:
        table = dict(_public_functions(module))
    choices = []
    for name, factory in table.items():
        label = f"{PRIMITIVE_PREFIX}{name}"
        choices.append(MeshChoice(label, "primitive", lambda f=factory, label=label: free_standing(with_tangents(_call(f, label)))))
    return choices, None


def _public_functions(module):
    names = getattr(module, "__all__", None) or [n for n in vars(module) if not n.startswith("_")]
    for name in names:
        obj = getattr(module, name, None)
        if not inspect.isfunction(obj) or obj.__module__ != module.__name__:
            continue  # re-exports (the ggsample09 sphere is a stage already)
        parameters = inspect.signature(obj).parameters.values()
        if all(p.default is not p.empty or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) for p in parameters):
            yield name, obj


def _call(factory, label: str) -> Mesh:
    try:
        mesh = factory()
    except BumpkitError:
        raise
    except Exception as exc:
        raise InputError(Text(N_("mesh {label}: {one_line}"), label=label, one_line=_one_line(exc))) from exc
    if not isinstance(mesh, Mesh):
        raise InputError(Text(N_("mesh {label}: its factory returned {kind}, not a Mesh"), label=label, kind=type(mesh).__name__))
    return mesh


def mesh_choices() -> tuple[tuple[MeshChoice, ...], str | None]:
    """The choices to offer, and a one-line warning when the primitives failed to import."""
    primitives, warning = _primitive_choices()
    return tuple(_stage_choices() + primitives), warning


def merged(meshes: list[Mesh], name: str) -> Mesh:
    """Several meshes as one: vertices concatenated, indices offset; tangents kept only
    when every part has them."""
    if len(meshes) == 1:
        return meshes[0]
    offsets = np.cumsum([0] + [m.vertex_count for m in meshes[:-1]])
    tangents = None
    if all(m.tangents is not None for m in meshes):
        tangents = np.concatenate([m.tangents for m in meshes]).astype(np.float32)
    extra = {}
    if "has_uvs" in Mesh.__dataclass_fields__:
        extra["has_uvs"] = all(m.has_uvs for m in meshes)
    return Mesh(
        positions=np.concatenate([m.positions for m in meshes]).astype(np.float32),
        normals=np.concatenate([m.normals for m in meshes]).astype(np.float32),
        uvs=np.concatenate([m.uvs for m in meshes]).astype(np.float32),
        indices=np.concatenate([m.indices + np.uint32(o) for m, o in zip(meshes, offsets)]).astype(np.uint32),
        tangents=tangents,
        name=name,
        **extra,
    )


def load_model_file(path, *, allow_external_files: bool = False) -> Mesh:
    """A glTF / GLB / OBJ file through ``bumpkit.mesh.load_model`` (a Mesh, or a model
    whose ``meshes`` are (mesh, material) pairs), with tangents; ``allow_external_files``
    is ``load_model``'s."""
    import bumpkit.mesh

    path = Path(path)
    if not path.is_file():
        raise InputError(Text(N_("{path}: model file not found"), path=path) if not path.exists() else Text(N_("{path}: model is not a file"), path=path))
    loader = getattr(bumpkit.mesh, "load_model", None)
    if loader is None:
        raise InputError(Text(N_("{path}: this bumpkit cannot load model files yet (bumpkit.mesh has no "
                                   "load_model)"), path=path))
    try:
        loaded = loader(path, allow_external_files=allow_external_files)
    except BumpkitError:
        raise
    except Exception as exc:
        raise InputError(Text(N_("{path}: cannot load the model: {one_line}"), path=path, one_line=_one_line(exc))) from exc
    if isinstance(loaded, Mesh):
        parts = [loaded]
    else:
        parts = [item[0] if isinstance(item, tuple) else item for item in getattr(loaded, "meshes", ())]
    if not parts or not all(isinstance(m, Mesh) for m in parts):
        raise InputError(Text(N_("{path}: load_model gave no meshes"), path=path))
    return with_tangents(merged(parts, path.name), source=path)


@dataclass(frozen=True, eq=False)
class ModelStage:
    """A model file as ``bumpkit render --mesh FILE`` draws it: the scene fields of its
    first mesh (the others are ``extras`` with their own materials), its maps, the
    technique and values of its own material, and what framing needs (bounds, cameras)."""

    path: Path
    fields: dict          # STAGE_FIELDS, and light_eye, double_sided and lights (the file's, at rest)
    maps: SurfaceMaps
    technique: object     # a bumpkit.techniques.Technique (not in the catalogue)
    params: dict
    model: object         # the loaded bumpkit.mesh.model.Model: its cameras and bounds
    material: object = None  # the first mesh's bumpkit.mesh.model.MaterialDesc
    poser: object = None     # a bumpkit.mesh.gltf.GltfPoser where the file has an animation
    _on_material: dict = field(default_factory=dict, repr=False)  # catalogue name -> (Technique, values)
    _posed: dict = field(default_factory=dict, repr=False)  # the last pose: {seconds: fields}
    _vertex: dict = field(default_factory=dict, repr=False)  # the vertex stage's poser and rest meshes

    @property
    def clip_seconds(self) -> float | None:
        """The length of the file's animation the viewer plays, None where it has none."""
        return self.poser.clip.duration if self.poser is not None else None

    def posed_fields(self, seconds: float) -> dict:
        """:attr:`fields` with the meshes and the file's lights posed at ``seconds`` of its
        animation (as ``bumpkit render --mesh FILE --seconds S`` poses them; the last pose
        is kept, so a paused clock poses nothing)."""
        if self.poser is None:
            return self.fields
        if seconds not in self._posed:
            posed = self._vertex_posed(seconds)
            if posed is None:  # the CPU poses it: new meshes
                from bumpkit.scenes.model_scene import drawn_meshes

                model = self.poser.model(seconds)
                meshes = [mesh for mesh, _ in drawn_meshes(model, self.path, None)]
                extras = tuple(replace(o, mesh=m) for o, m in zip(self.fields["extras"], meshes[1:]))
                posed = {"mesh": with_tangents(meshes[0], source=self.path), "extras": extras, "pose": None,
                         "lights": tuple(model.lights)}
            self._posed.clear()
            self._posed[seconds] = {**self.fields, **posed}
        return self._posed[seconds]

    def _vertex_posed(self, seconds: float) -> dict | None:
        """The fields ``mesh``, ``extras``, ``pose`` and ``lights`` with the meshes at rest,
        uploaded once, and their poses and the file's lights at ``seconds`` (:mod:`bumpkit.scenes.vertex_posing`, as
        ``render --animate`` draws them); None where the vertex stage cannot pose the file."""
        if "stage" not in self._vertex:
            from bumpkit.mesh.gltf_vertex_pose import VertexStagePoser
            from bumpkit.scenes.model_scene import drawn_meshes

            stage = VertexStagePoser(self.poser)
            meshes = [mesh for mesh, _ in drawn_meshes(stage.rest_model(), self.path, None)]
            self._vertex.update(stage=stage, meshes=[with_tangents(meshes[0], source=self.path), *meshes[1:]])
        stage, meshes = self._vertex["stage"], self._vertex["meshes"]
        if stage.why_not is not None:
            return None
        poses, lights = stage.frame(seconds)
        extras = tuple(replace(o, mesh=m, pose=p) for o, m, p in zip(self.fields["extras"], meshes[1:], poses[1:]))
        return {"mesh": meshes[0], "extras": extras, "pose": poses[0], "lights": tuple(lights)}

    @property
    def bounds(self):
        return self.model.bounds()

    @property
    def has_heights(self) -> bool:
        """Whether the first mesh's material brings heights (glTF has none; an OBJ's
        ``disp`` or ``bump`` map)."""
        return self.material is not None and (self.material.displacement_texture or self.material.bump_texture) is not None

    def on_material(self, name: str):
        """(technique, values): the catalogue technique ``name`` drawing the first mesh's
        material and the material's values for it, as ``bumpkit render --mesh FILE
        --technique NAME`` draws it (:func:`bumpkit.scenes.model_scene.technique_on_material`);
        one object per name, so programs and panels see the same technique each frame."""
        if name not in self._on_material:
            from bumpkit.scenes.model_scene import material_values_for, technique_on_material
            from bumpkit.techniques import get_technique

            technique = technique_on_material(get_technique(name), self.material)
            self._on_material[name] = (technique, material_values_for(technique, self.material))
        return self._on_material[name]

    def perspective_cameras(self) -> list[int]:
        """Indices of the file's cameras bumpkit can draw with (``--camera N``)."""
        return [k for k, c in enumerate(self.model.cameras) if c.kind == "perspective"]


def load_model_stage(path, *, aspect: float, allow_external_files: bool = False) -> ModelStage:
    """:func:`bumpkit.scenes.model_scene.model_scene` of the file (the call ``bumpkit
    render`` makes), as a :class:`ModelStage`."""
    from bumpkit.mesh.load import model_poser
    from bumpkit.scenes.model_scene import model_scene

    path = Path(path)
    if not path.is_file():
        raise InputError(Text(N_("{path}: model file not found"), path=path) if not path.exists() else Text(N_("{path}: model is not a file"), path=path))
    try:
        poser = model_poser(path, allow_external_files=allow_external_files)
        model = poser.model()  # kept for its cameras; at rest, as render draws it without --seconds
        poser = poser if poser.clip is not None else None
        scene, technique, params = model_scene(path, aspect=aspect, allow_external_files=allow_external_files,
                                               model=model)
    except BumpkitError:
        raise
    except Exception as exc:
        raise InputError(Text(N_("{path}: cannot load the model: {one_line}"), path=path, one_line=_one_line(exc))) from exc
    fields = {name: getattr(scene, name) for name in (*STAGE_FIELDS, "light_eye", "double_sided")}
    # tangents for the catalogue's techniques too (a material without a normal map has none);
    # the file's own material draws the same with them
    fields["mesh"] = with_tangents(scene.mesh, source=path)
    fields["lights"] = tuple(model.lights)  # lit as the choice asks by the state (viewer.model_lights)
    return ModelStage(path, fields, scene.maps, technique, dict(params), model,
                      material=model.materials[model.meshes[0][1]], poser=poser)


def resolve_mesh(spec: str, choices: tuple[MeshChoice, ...], *, allow_external_files: bool = False,
                 aspect: float = 4.0 / 3.0):
    """``--mesh`` / the panel / a script: a choice's name -> (name, scene fields); a model
    file -> (name, :class:`ModelStage`)."""
    for choice in choices:
        if choice.name == spec:
            return choice.name, choice.make()
    if is_model_file(spec) or Path(spec).exists():
        return Path(spec).name, load_model_stage(spec, aspect=aspect, allow_external_files=allow_external_files)
    names = ", ".join(c.name for c in choices)
    raise InputError(Text(N_("unknown mesh {spec}; choose from: {names}, or give a .gltf/.glb/.obj file"), spec=repr(spec), names=names))


def bounding_sphere(mesh: Mesh) -> tuple[tuple[float, float, float], float]:
    """Centre of the bounding box and the largest distance from it to a vertex."""
    if not len(mesh.positions):
        return (0.0, 0.0, 0.0), 1.0
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    center = (lo + hi) / 2.0
    radius = float(np.linalg.norm(mesh.positions - center, axis=1).max())
    return tuple(float(c) for c in center), max(radius, 1e-6)
