"""Every technique compiles with every material feature and every choice
(docs/architecture.md#every-combination-compiles), and the defines the GLSL tests are exactly those Python can produce."""

import itertools
import re
from dataclasses import dataclass, field
from importlib import resources

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.techniques import CATALOGUE, Choice, get_technique


def glsl_files() -> dict[str, str]:
    root = resources.files("bumpkit").joinpath("shaders")
    out, stack = {}, [root]
    while stack:
        node = stack.pop()
        for child in node.iterdir():
            if child.is_dir():
                stack.append(child)
            elif child.name.endswith(".glsl"):
                out[child.name] = child.read_text()
    return out


@dataclass
class FakeMesh:
    tangents: object
    uvs1: object = None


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


def _tiny_maps():
    from bumpkit.render import SurfaceMaps

    return SurfaceMaps(color=np.ones((2, 2, 4), np.float32), height=np.zeros((2, 2), np.float32))


def variants(technique):
    """Every combination of the technique's choices x normal-map format x tangent source."""
    choices = [p for p in technique.parameters if isinstance(p, Choice)]
    for values in itertools.product(*[list(c.options) for c in choices]):
        params = dict(zip([c.name for c in choices], values))
        for fmt in ("rgba8", "rgba32f"):
            for tangents in (None, np.zeros((1, 4))):
                yield params, FakeScene(fmt, FakeMesh(tangents))
        yield params, FakeScene("rgba8", FakeMesh(None), FakeMaps("mirror", "mirror"), double_sided=True)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_every_combination_compiles(renderer, name):
    technique = get_technique(name)
    count = 0
    for params, scene in variants(technique):
        recipes = [technique.recipe(scene, params)] + [technique.recipe(scene, params, extra=p.defines) for p in technique.passes]
        for recipe in recipes:
            program = renderer.programs.get(recipe)
            assert program.glo > 0
            count += 1
    assert count >= 4
    # and once with the lighting compiled in, as Renderer(specialise=True) draws it
    from bumpkit.render.renderer import lighting_constants, technique_uniforms
    from bumpkit.render import Scene
    from bumpkit.mesh import ggsample09_sphere

    defaults = technique_uniforms(technique, Scene(mesh=ggsample09_sphere(8, 4), maps=_tiny_maps()))
    assert renderer.programs.get(technique.recipe(None, {}, extra=lighting_constants(defaults))).glo > 0


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_every_technique_compiles_with_the_pbr_core(renderer, name):
    """The shared ``lighting`` choice: each option of each of the technique's choices once
    (the others at their defaults) on the model path (mesh tangents) with the environment's
    light, and the defaults on every kind of scene without it, with glTF's BRDF."""
    technique = get_technique(name)
    choices = [p for p in technique.parameters if isinstance(p, Choice)]
    one_at_a_time = [{c.name: option} for c in choices for option in c.options] or [{}]
    scenes = [scene for _, scene in itertools.islice(variants(technique), 5)]  # the first choice set's scenes
    cases = [(params, FakeScene("rgba8", FakeMesh(np.zeros((1, 4))), environment="default")) for params in one_at_a_time]
    cases += [({}, scene) for scene in scenes]  # without an environment: the directional light alone
    model_maps = FakeMaps(uv_transforms={"color": np.zeros((2, 3, 3))})  # a second uv set, texture transforms
    cases += [({"lighting": core}, FakeScene("rgba8", FakeMesh(np.zeros((1, 4)), uvs1=np.zeros((1, 2))), model_maps))
              for core in ("pbr", "blinn-phong")]
    for params, scene in cases:
        params = {"lighting": "pbr", **params}
        for extra in [{}] + [p.defines for p in technique.passes]:
            assert renderer.programs.get(technique.recipe(scene, params, extra=extra)).glo > 0


def test_defines_tested_in_glsl_are_produced_by_python_and_back():
    texts = glsl_files()
    tested, defined = set(), set()
    for text in texts.values():
        tested |= set(re.findall(r"#\s*if(?:n?def)?\s+(?:defined\s*\(\s*)?([A-Z][A-Z0-9_]+)", text))
        defined |= set(re.findall(r"#\s*define\s+([A-Z][A-Z0-9_]+)", text))
    from bumpkit.techniques.model import RECIPE_DEFINES, SCENE_DEFINES

    produced = set(SCENE_DEFINES) | set(RECIPE_DEFINES) | {"LIGHTING_CONSTANTS"}  # the renderer's, see render/renderer.py
    for t in CATALOGUE.values():
        produced |= set(t.features)
        for p in t.all_parameters():  # the shared lighting choices too
            if isinstance(p, Choice):
                for defines in p.options.values():
                    produced |= set(defines)
        for p in t.passes:
            produced |= set(p.defines)
    for t in material_techniques():  # a loaded model's materials
        produced |= set(t.features)
    external = tested - defined  # what only Python can switch on
    assert external == produced - defined


def material_techniques():
    """The techniques loaded models are drawn with, one per kind of material: glTF
    metallic-roughness and OBJ/MTL specular-gloss, opaque, cut out and blended, with and
    without a normal map (render/model_scene.py assembles them)."""
    from bumpkit.mesh.model import MaterialDesc, TextureRef
    from bumpkit.render.model_scene import material_technique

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


@pytest.mark.parametrize("lighting", ["blinn-phong", "pbr"])
def test_every_material_technique_compiles_with_either_core(renderer, lighting):
    for technique in material_techniques():
        for tangents in (None, np.zeros((1, 4))):
            for uv_sets in (False, True):  # TEXCOORD_1 and KHR_texture_transform
                scene = FakeScene("rgba8", FakeMesh(tangents, uvs1=np.zeros((1, 2)) if uv_sets else None),
                                  FakeMaps(uv_transforms={"color": np.zeros((2, 3, 3))} if uv_sets else {}),
                                  environment="default")
                assert renderer.programs.get(technique.recipe(scene, {"lighting": lighting})).glo > 0


def test_every_chunk_file_is_used_by_a_technique():
    techniques = [*CATALOGUE.values(), *material_techniques()]
    used = {c.rsplit("/", 1)[-1] for t in techniques for c in t.chunks}
    chunk_files = {name for name in glsl_files() if name.endswith((".frag.glsl", ".vert.glsl", ".tesc.glsl", ".tese.glsl"))}
    programs = {child.name for child in resources.files("bumpkit").joinpath("shaders", "programs").iterdir()}
    assert chunk_files - programs <= used | {n for n in chunk_files if n.startswith(("displacement", "programs"))}


def test_the_normal_map_is_decoded_in_one_place():
    """Only common/normal_decode.glsl turns normal-map texels into normals; other files may
    read the map's alpha (the height, ggsample09's highlight mask) and nothing else."""
    sampling = re.compile(r"texture\w*\(\s*normal\s*,[^;]*")
    for name, text in glsl_files().items():
        if name == "normal_decode.glsl":
            continue
        for call in sampling.findall(text):
            assert re.search(r"\)\s*\.\s*[wa]\b", call), f"{name} decodes the normal map itself: {call.strip()}"
    readers = {name for name, t in CATALOGUE.items() if t.reads_normal_map}
    assert {"normal-map", "dot3", "pom", "ggsample09-bump"} <= readers and "phong" not in readers


def test_unknown_technique_and_parameter_errors():
    with pytest.raises(InputError, match="unknown technique 'nope'"):
        get_technique("nope")
    with pytest.raises(InputError, match="no parameter 'bogus'.*kshi"):
        get_technique("ggsample09-bump").uniforms({"bogus": 1})
    with pytest.raises(InputError, match="outside"):
        get_technique("ggsample09-bump").uniforms({"normal_scale": 100})
    with pytest.raises(InputError, match="takes 4 numbers"):
        get_technique("ggsample09").uniforms({"kdiff": "1,2"})


def test_vector_parameters_accept_grey_shorthand_and_lists():
    t = get_technique("ggsample09")
    assert t.uniforms({"kspec": "0.5"})["kspec"] == (0.5, 0.5, 0.5, 0.5)
    assert t.uniforms({"kdiff": "0.1,0.2,0.3,1"})["kdiff"] == (0.1, 0.2, 0.3, 1.0)
    assert "kshi" not in t.uniforms({})  # shared lighting values come from the scene unless set
