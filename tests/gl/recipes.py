"""Every program the catalogue can ask for, as recipes (no GL needed to list them): each
technique with every combination of its choices on every kind of scene, with the lighting
compiled in, with the glTF core; the materials of loaded models; the background. The
compile tests (test_catalogue.py) and the assembly tests (test_shader_source.py) share it."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from bumpkit.gl.programs import ProgramRecipe
from bumpkit.techniques import CATALOGUE, Choice, get_technique


@dataclass
class FakeMesh:
    tangents: object
    uvs1: object = None
    deformation: object = None


@dataclass
class FakeMaps:
    color_wrap: str = "clamp"
    color_wrap_t: str | None = None
    uv_transforms: dict = field(default_factory=dict)


@dataclass
class FakeScene:
    normal_format: str
    mesh: FakeMesh
    maps: FakeMaps = field(default_factory=FakeMaps)
    double_sided: bool = False
    environment: object = None
    lights: tuple = ()  # the file's lights (KHR_lights_punctual): only their count reaches the defines
    default_light: bool = True


def variants(technique):
    """Every combination of the technique's choices x normal-map format x tangent source."""
    choices = [p for p in technique.parameters if isinstance(p, Choice)]
    for values in itertools.product(*[list(c.options) for c in choices]):
        params = dict(zip([c.name for c in choices], values))
        for fmt in ("rgba8", "rgba32f"):
            for tangents in (None, np.zeros((1, 4))):
                yield params, FakeScene(fmt, FakeMesh(tangents))
        yield params, FakeScene("rgba8", FakeMesh(None), FakeMaps("mirror", "mirror"), double_sided=True)


def with_passes(technique, scene, params) -> list[ProgramRecipe]:
    """The technique's program and one per pass of a multi-pass technique."""
    return [technique.recipe(scene, params)] + [technique.recipe(scene, params, extra=p.defines) for p in technique.passes]


def combination_recipes(technique) -> list[ProgramRecipe]:
    return [r for params, scene in variants(technique) for r in with_passes(technique, scene, params)]


def _tiny_maps():
    from bumpkit.render import SurfaceMaps

    return SurfaceMaps(color=np.ones((2, 2, 4), np.float32), height=np.zeros((2, 2), np.float32))


def constants_recipe(technique) -> ProgramRecipe:
    """The lighting compiled in, as ``Renderer(specialise=True)`` draws it."""
    from bumpkit.mesh import ggsample09_sphere
    from bumpkit.render import Scene
    from bumpkit.render.uniforms import lighting_constants, technique_uniforms

    defaults = technique_uniforms(technique, Scene(mesh=ggsample09_sphere(8, 4), maps=_tiny_maps()))
    return technique.recipe(None, {}, extra=lighting_constants(defaults))


def pbr_core_recipes(technique) -> list[ProgramRecipe]:
    """The shared ``lighting`` choice: each option of each of the technique's choices once
    (the others at their defaults) on the model path (mesh tangents) with the environment's
    light, and the defaults on every kind of scene without it, with glTF's BRDF."""
    choices = [p for p in technique.parameters if isinstance(p, Choice)]
    one_at_a_time = [{c.name: option} for c in choices for option in c.options] or [{}]
    scenes = [scene for _, scene in itertools.islice(variants(technique), 5)]  # the first choice set's scenes
    cases = [(params, FakeScene("rgba8", FakeMesh(np.zeros((1, 4))), environment="default")) for params in one_at_a_time]
    cases += [({}, scene) for scene in scenes]  # without an environment: the directional light alone
    model_maps = FakeMaps(uv_transforms={"color": np.zeros((2, 3, 3))})  # a second uv set, texture transforms
    cases += [({"lighting": core}, FakeScene("rgba8", FakeMesh(np.zeros((1, 4)), uvs1=np.zeros((1, 2))), model_maps))
              for core in ("pbr", "blinn-phong")]
    # a model file's lights (--lights both, and file: the default light off), either core
    cases += [({"lighting": core}, FakeScene("rgba8", FakeMesh(tangents), lights=(None, None), default_light=both,
                                             environment="default" if both else None))
              for core, tangents, both in (("pbr", np.zeros((1, 4)), True), ("blinn-phong", None, False))]
    return [r for params, scene in cases for r in with_passes(technique, scene, {"lighting": "pbr", **params})]


def material_techniques():
    """The techniques loaded models are drawn with, one per kind of material: glTF
    metallic-roughness and OBJ/MTL specular-gloss, opaque, cut out and blended, with and
    without a normal map (scenes/model_scene.py assembles them)."""
    from bumpkit.mesh.model import MaterialDesc, TextureRef
    from bumpkit.scenes.model_scene import material_technique

    tex = TextureRef(image=np.ones((2, 2, 4), np.float32), source="test")
    for lighting in ("pbr", "blinn-phong"):
        for mode in ("OPAQUE", "MASK", "BLEND"):
            for normal in (None, tex):
                maps = {"specular_texture": tex, "gloss_texture": tex} if lighting == "blinn-phong" else {}
                yield material_technique(MaterialDesc(name=f"{lighting}-{mode}", lighting=lighting, alpha_mode=mode,
                                                      normal_texture=normal, **maps))
    # glTF's occlusion and emission, and an unlit material
    yield material_technique(MaterialDesc(name="glow", lighting="pbr", occlusion_texture=tex, emissive_texture=tex))
    yield material_technique(MaterialDesc(name="flat", lighting="pbr", unlit=True, alpha_mode="MASK"))
    # every layer of the material extensions at once, and each alone (mesh/material_layers.py)
    from bumpkit.mesh.material_layers import MaterialLayers

    every = dict(ior=1.4, specular=0.5, clearcoat=1.0, sheen_color=(1.0, 1.0, 1.0), transmission=1.0, thickness=1.0,
                 attenuation_distance=1.0)
    for layers in (every, dict(ior=2.0), dict(clearcoat=1.0), dict(sheen_color=(1.0, 1.0, 1.0)),
                   dict(transmission=1.0), dict(transmission=1.0, thickness=1.0, attenuation_distance=1.0)):
        yield material_technique(MaterialDesc(name="layered", lighting="pbr", layers=MaterialLayers(**layers)))
    # the layers' textures (the arrays on units 14 and 15): every one with every layer, and
    # the specular layer's and the coat normal's alone
    from bumpkit.techniques.material_layers import LAYER_MAPS

    every_texture = {name: tex for _, names in LAYER_MAPS.values() for name in names}
    yield material_technique(MaterialDesc(name="textured", lighting="pbr", layers=MaterialLayers(**every),
                                          **every_texture))
    yield material_technique(MaterialDesc(name="specular-textured", lighting="pbr", normal_texture=tex,
                                          specular_color_texture=tex, specular_weight_texture=tex))
    yield material_technique(MaterialDesc(name="coat-normal", lighting="pbr", clearcoat_normal_texture=tex,
                                          layers=MaterialLayers(clearcoat=1.0)))


def material_recipes(lighting: str) -> list[ProgramRecipe]:
    """Each model material with either core, with and without mesh tangents, one or two uv
    sets (TEXCOORD_1 and KHR_texture_transform), under the environment's light."""
    from bumpkit.techniques.material_layers import LAYER_PARAMETERS

    recipes = []
    for technique in material_techniques():
        for tangents in (None, np.zeros((1, 4))):
            for uv_sets in (False, True):
                scene = FakeScene("rgba8", FakeMesh(tangents, uvs1=np.zeros((1, 2)) if uv_sets else None),
                                  FakeMaps(uv_transforms={"color": np.zeros((2, 3, 3))} if uv_sets else {}),
                                  environment="default")
                recipes.append(technique.recipe(scene, {"lighting": lighting}))
        lit = [(None, True, "default"), (np.zeros((1, 4)), False, "default")]  # with the file's lights
        if set(technique.features) & set(LAYER_PARAMETERS):  # each light through the layers, with no environment
            lit += [(np.zeros((1, 4)), False, None), (None, True, None)]
        for tangents, both, environment in lit:
            scene = FakeScene("rgba8", FakeMesh(tangents), lights=(None,) * 3, default_light=both,
                              environment=environment)
            recipes.append(technique.recipe(scene, {"lighting": lighting}))
    return recipes


def background_recipes() -> list[ProgramRecipe]:
    """The environment behind everything, with each tone map (render/renderer.py)."""
    from bumpkit.render.renderer import OUTPUT_DEFINES

    return [ProgramRecipe(vertex="programs/background.vert.glsl", fragment="programs/background.frag.glsl",
                          defines=tuple(sorted({**extra, "ENVIRONMENT_LIGHT": 1}.items())))
            for extra in [{}] + [{name: 1} for name in OUTPUT_DEFINES]]


def deformations() -> list:
    """One of each kind a mesh posed in the vertex stage brings (bumpkit.mesh.deformation):
    a skin of one influence per vertex; a skin of four with morph targets moving positions,
    normals and tangents; a mesh without a skin (its node's matrix, one joint) with such
    targets, and flat-shaded (the targets move its edges: all eight attributes)."""
    from bumpkit.mesh.deformation import build_deformation

    joints, weights = np.zeros((3, 4)), np.full((3, 4), 0.25)
    target = {s: np.zeros((3, 3)) for s in ("POSITION", "NORMAL", "TANGENT")}
    return [build_deformation(3, joints=joints, weights=np.eye(4)[[0, 0, 0]], joint_count=3),
            build_deformation(3, joints=joints, weights=weights, joint_count=2, targets=[target, target]),
            build_deformation(3, targets=[target, target], rigid=True),
            build_deformation(3, targets=[target, target], corners=np.arange(3), rest_positions=np.zeros((3, 3)),
                              rigid=True)]


def deformation_recipes() -> list[ProgramRecipe]:
    """Each kind of :func:`deformations` on the model materials (opaque glTF, with and
    without a normal map and mesh tangents), the vertex-stage and the tessellated
    displacement (the other vertex program)."""
    pbr = [t for t in material_techniques() if t.name == "material:pbr-OPAQUE"]
    out = []
    for deformation in deformations():
        tangents = None if deformation.flat else np.zeros((1, 4))
        scene = FakeScene("rgba8", FakeMesh(tangents, deformation=deformation), environment="default")
        out += [t.recipe(scene, {"lighting": "pbr"}) for t in pbr]
        out += [get_technique(name).recipe(scene, {}) for name in ("displacement", "displacement-vertex")]
    return out


def every_recipe() -> list[ProgramRecipe]:
    """All of the above once each, in a fixed order."""
    recipes = []
    for name in sorted(CATALOGUE):
        technique = get_technique(name)
        recipes += combination_recipes(technique) + [constants_recipe(technique)] + pbr_core_recipes(technique)
    for lighting in ("blinn-phong", "pbr"):
        recipes += material_recipes(lighting)
    recipes += background_recipes() + deformation_recipes()
    return list(dict.fromkeys(recipes))


def main() -> None:
    """The shader figures of docs/reference/benchmarks.md, for this process's bumpkit:
    the largest assembled stage (lines, and files pasted into it), the seconds to list
    and assemble every recipe above (the package's texts not yet read), and the seconds to
    build (assemble, compile, link) each technique's default program and the background
    on a fresh context (run with ``MESA_SHADER_CACHE_DISABLE=true`` for a cold compiler)."""
    import json
    import time

    from bumpkit.gl.context import create_headless_context
    from bumpkit.gl.programs import ProgramCache
    from bumpkit.gl.shader_source import assemble

    start = time.perf_counter()
    recipes = every_recipe()
    largest = (0, 0)
    for recipe in recipes:
        for stage, name in recipe.stages().items():
            src = assemble(name, defines=dict(recipe.defines), chunks=recipe.stage_chunks(stage))
            largest = max(largest, (src.text.count("\n"), len(src.files)))
    assembled = time.perf_counter() - start
    ctx = create_headless_context()
    start = time.perf_counter()
    cache = ProgramCache(ctx)
    defaults = [get_technique(name).recipe() for name in sorted(CATALOGUE)] + background_recipes()[:1]
    for recipe in defaults:
        cache.get(recipe)
    built = time.perf_counter() - start
    print(json.dumps({"recipes": len(recipes), "largest_stage_lines": largest[0], "files_pasted": largest[1],
                      "assemble_all_s": round(assembled, 3), "programs_built": len(defaults),
                      "build_defaults_s": round(built, 3)}))


if __name__ == "__main__":
    main()
