"""glTF's material-extension layers (shaders/common/pbr_layers.glsl) on the pixels of a
camera-facing quad, each against its README's formula in numpy (tests/render/layers_model.py):
KHR_materials_ior and _specular change the dielectric's F0 and weigh its Fresnel term,
KHR_materials_clearcoat adds the coat's Fresnel-weighted lobe, KHR_materials_transmission
shows the environment through the surface and KHR_materials_volume attenuates it; a
material without a layer compiles to the program it had."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps.color_space import srgb_decode, srgb_encode
from bumpkit.mesh.material_layers import MaterialLayers
from bumpkit.mesh.model import MaterialDesc
from bumpkit.render import Scene
from bumpkit.render import environment as environments
from bumpkit.scenes.model_scene import material_maps, material_params, material_technique

from . import layers_model
from .quad_scene import pixel_ray, quad
from .test_pbr import LIGHT, SIZE

CENTRE = (32, 32)
HEAD_ON = (0.0, 0.0, 1.0)
OBLIQUE = (0.3, 0.4, 1.0)


def draw(renderer, material, *, light=HEAD_ON, environment=None, **params):
    """The quad's linear radiance at the centre pixel (tone mapping off, decoded), and the
    unit vector from that point to the eye."""
    maps = material_maps(material)
    scene = Scene(mesh=quad(), maps=maps, environment=environment, light_eye=light)
    values = {**material_params(material), "tone_map": "none", "light_intensity": LIGHT, "light_eye": light, **params}
    renderer.resize(SIZE)
    image = renderer.render(scene, material_technique(material), 0.0, values)
    pixel = image[CENTRE[1], CENTRE[0], :3].astype(np.float64) / 255.0
    return srgb_decode(pixel), -pixel_ray(*CENTRE, scene, SIZE)


def gltf(name="m", base=(0.5, 0.3, 0.2), metallic=0.0, roughness=0.4, **layers) -> MaterialDesc:
    return MaterialDesc(name=name, lighting="pbr", base_color=(*base, 1.0), metallic=metallic, roughness=roughness,
                        layers=MaterialLayers(**layers))


def assert_radiance(got, expected, what=""):
    """Within 2 of 255 in the picture (sRGB-encoded), where the comparison is made."""
    np.testing.assert_allclose(srgb_encode(got), srgb_encode(np.clip(expected, 0, 1)), atol=2.5 / 255, err_msg=what)


@pytest.mark.parametrize("light", [HEAD_ON, OBLIQUE])
@pytest.mark.parametrize("layers", [dict(ior=0.0), dict(ior=1.0), dict(ior=2.0), dict(ior=1.5, specular=0.3),
                                    dict(ior=1.8, specular_color=(4.0, 1.0, 0.25)), dict(specular=0.0)])
def test_ior_and_specular_give_the_dielectric_its_f0(renderer, light, layers):
    material = gltf(roughness=0.3, **layers)
    got, v = draw(renderer, material, light=light)
    expected = layers_model.punctual(HEAD_ON, light, v, (0.5, 0.3, 0.2), 0.0, 0.3, LIGHT, **layers)
    assert_radiance(got, expected, str(layers))


def test_ior_changes_the_picture_as_the_formula_says(renderer):
    """Head-on on a black dielectric only the highlight is left: its F0 goes from 0.04
    (ior 1.5) to ((2 - 1) / (2 + 1))^2 = 1/9 (ior 2), and to 0 at ior 1."""
    black = dict(base=(0.0, 0.0, 0.0), roughness=0.6)
    plain, _ = draw(renderer, gltf(**black))
    glass, v = draw(renderer, gltf(ior=2.0, **black))
    vacuum, _ = draw(renderer, gltf(ior=1.0, **black))
    assert MaterialDesc().layers.features() == () and gltf(ior=2.0).layers.features() == ("MATERIAL_SPECULAR",)
    np.testing.assert_allclose(glass / plain, (1 / 9) / 0.04, rtol=0.08)
    np.testing.assert_allclose(vacuum, 0.0, atol=1e-3)


def test_specular_under_the_lecture_core_is_k_specs_dielectric_part(renderer):
    from .lighting_model import blinn_phong
    from .quad_scene import quad_pixel

    material = gltf(ior=2.0, specular=0.5, specular_color=(1.0, 0.5, 0.25))
    maps = material_maps(material)
    scene = Scene(mesh=quad(), maps=maps, light_eye=OBLIQUE)
    renderer.resize(SIZE)
    values = {**material_params(material), "lighting": "blinn-phong", "light_eye": OBLIQUE}
    image = renderer.render(scene, material_technique(material), 0.0, values).astype(np.float64) / 255.0
    from bumpkit.mesh import pbr as pbr_rule
    from bumpkit.render import Lighting

    lighting = Lighting(kspec=(1.0, 1.0, 1.0, 1.0), kdiff=(0.8, 0.8, 0.8, 1.0), kamb=(0.35, 0.35, 0.35, 1.0))
    q = quad_pixel(scene, *CENTRE, SIZE)
    specular = (*(0.5 * np.array([1.0, 0.5, 0.25]) / 9), 1.0)
    expected = blinn_phong((0.5, 0.3, 0.2, 1.0), (0, 0, 1), q.l, q.h(), lighting=lighting, specular=specular,
                           shininess=pbr_rule.roughness_to_shininess(0.4))
    np.testing.assert_allclose(image[CENTRE[1], CENTRE[0], :3], np.clip(expected[:3], 0, 1), atol=2 / 255)


@pytest.mark.parametrize("light", [HEAD_ON, OBLIQUE])
@pytest.mark.parametrize("factor, roughness", [(1.0, 0.0), (1.0, 0.5), (0.4, 0.2)])
def test_clearcoat_adds_the_coats_fresnel_weighted_lobe(renderer, light, factor, roughness):
    material = gltf(roughness=0.8, clearcoat=factor, clearcoat_roughness=roughness)
    got, v = draw(renderer, material, light=light)
    below = layers_model.punctual(HEAD_ON, light, v, (0.5, 0.3, 0.2), 0.0, 0.8, LIGHT)
    assert_radiance(got, layers_model.clearcoat_over(below, HEAD_ON, light, v, factor, roughness, LIGHT))
    if light == HEAD_ON:  # the coat's highlight is in view: the check above can fail
        plain, _ = draw(renderer, gltf(roughness=0.8), light=light)
        assert np.abs(srgb_encode(got) - srgb_encode(plain)).max() > 3 / 255


@pytest.mark.parametrize("factor", [1.0, 0.5])
def test_the_coat_lies_over_the_emission(renderer, factor):
    """KHR_materials_clearcoat layers the coat over the emission too: the emission shows
    through it as the base does, E (1 - k F_c(n_c.v)), on top of the coated frame."""
    import dataclasses

    emission = (0.7, 0.6, 0.5)  # bright on a dark base: the coat's 4 % head on is 4 to 7 levels
    material = gltf(base=(0.05, 0.05, 0.05), roughness=0.8, clearcoat=factor, clearcoat_roughness=0.5)
    dark, v = draw(renderer, material, light=OBLIQUE)
    lit, _ = draw(renderer, dataclasses.replace(material, emissive=emission), light=OBLIQUE)
    nv = float(np.clip(np.dot(HEAD_ON, v), 0.0, 1.0))
    fresnel = 0.04 + 0.96 * (1.0 - nv) ** 5
    assert_radiance(lit, dark + np.float64(emission) * (1.0 - factor * fresnel))


@pytest.mark.parametrize("light", [HEAD_ON, OBLIQUE])
def test_specular_glossiness_is_lit_as_its_own_brdf(renderer, tmp_path, light):
    """KHR_materials_pbrSpecularGlossiness, loaded from a file, against its own BRDF:
    c_diff = d (1 - max s), F0 = s, alpha = (1 - g)^2, f = (1 - F) c_diff / pi + F D Vis."""
    from ..mesh.test_gltf_material_extensions import one_material

    d, s, g = np.array([0.7, 0.5, 0.3]), np.array([0.3, 0.2, 0.1]), 0.6
    model = one_material(tmp_path, extensions={"KHR_materials_pbrSpecularGlossiness": {
        "diffuseFactor": [*d, 1.0], "specularFactor": list(s), "glossinessFactor": g}})
    got, v = draw(renderer, model.materials[0], light=light)
    nl, nv, nh, vh = layers_model.angles(HEAD_ON, light, v)
    fresnel = s + (1 - s) * (1 - vh) ** 5
    expected = ((1 - fresnel) * d * (1 - s.max()) / np.pi + fresnel * layers_model.ggx(nh, nl, nv, 1 - g)) * LIGHT * nl
    assert_radiance(got, expected)


def split_sum(nv: float, roughness: float):
    from .pbr_model import split_sum_lookup

    return split_sum_lookup(environments.split_sum_table(), nv, roughness)


@pytest.mark.parametrize("transmission, volume", [(1.0, None), (0.6, None), (1.0, (0.8, 0.5, 0.2))])
def test_transmission_passes_the_uniform_environment_through_attenuated_by_the_volume(renderer, transmission, volume):
    """f_t = (1 - (f0 A + B)) c T L added as transmission, the diffuse lobe keeping
    1 - transmission of its share, T = attenuation_color ^ (thickness / distance) (thickness 1,
    distance 0.5: the colour squared), in a uniform environment of radiance L."""
    from .pbr_model import uniform_environment_light

    base, roughness, radiance = np.array([0.9, 0.8, 0.6]), 0.3, 0.5
    extra = dict(thickness=1.0, attenuation_distance=0.5, attenuation_color=volume) if volume else {}
    material = gltf(base=tuple(base), roughness=roughness, transmission=transmission, **extra)
    got, v = draw(renderer, material, environment=environments.uniform(radiance), light_intensity=0.0)
    lut = environments.split_sum_table()
    kept = uniform_environment_light(lut, HEAD_ON, v, base * (1 - transmission), 0.0, roughness, radiance)
    a, b = split_sum(float(v[2]), roughness)
    through = np.asarray(volume) ** 2 if volume else 1.0
    expected = kept + transmission * (1 - (0.04 * a + b)) * base * through * radiance
    assert_radiance(got, expected)


def test_what_shows_through_thin_glass_is_the_environment_behind(renderer):
    """Clear thin glass (white, smooth) less the same glass black (which passes nothing)
    is the environment in the direction the pixel looks, (1 - (0.04 A + B)) of it: the
    ggsample09 camera looks down -z, so eye and world agree."""
    from bumpkit.maps.environment_light import sample_equirect

    env = environments.studio()
    clear, v = draw(renderer, gltf(base=(1.0, 1.0, 1.0), roughness=0.0, transmission=1.0), environment=env,
                    light_intensity=0.0)
    black, _ = draw(renderer, gltf(base=(0.0, 0.0, 0.0), roughness=0.0, transmission=1.0), environment=env,
                    light_intensity=0.0)
    a, b = split_sum(float(v[2]), 0.0)
    behind = sample_equirect(env.lighting().specular[0].astype(np.float64), -v)
    assert behind.max() > 0.1  # something to see
    assert_radiance(clear, black + (1 - (0.04 * a + b)) * behind)


GRAZING = (0.0, -0.9, 0.25)  # from below, near the plane: where the fibres' lobe is


def table_albedo(nv, roughness):
    """E as the shader reads the table: bilinear at (n.v, roughness), clamped to the edge."""
    from bumpkit.render.environment import sheen_albedo_table

    from .pbr_model import split_sum_lookup

    return float(split_sum_lookup(sheen_albedo_table()[..., None], nv, roughness)[0])


@pytest.mark.parametrize("light", [OBLIQUE, GRAZING])
@pytest.mark.parametrize("color, roughness", [((1.0, 1.0, 1.0), 0.5), ((0.9, 0.3, 0.6), 0.3), ((0.5, 0.5, 0.2), 1.0)])
def test_sheen_adds_the_charlie_lobe_over_the_albedo_scaled_base(renderer, light, color, roughness):
    material = gltf(roughness=0.6, sheen_color=color, sheen_roughness=roughness)
    got, v = draw(renderer, material, light=light)
    below = layers_model.punctual(HEAD_ON, light, v, (0.5, 0.3, 0.2), 0.0, 0.6, LIGHT)
    expected = layers_model.sheen_over(below, HEAD_ON, light, v, color, roughness, LIGHT, albedo=table_albedo)
    assert_radiance(got, expected)
    if light == GRAZING and roughness >= 0.5:  # the broad lobe reaches the view: the check above can fail
        assert np.abs(srgb_encode(np.clip(expected, 0, 1)) - srgb_encode(below)).max() > 3 / 255


def test_the_sheen_albedo_table_is_the_lobes_integral():
    """E(n.v, r) = the integral of D V n.l over the light's hemisphere, here by a plain
    sum over light directions (the table sums over half vectors); 0 <= E <= 1; a rougher
    sheen reflects more head-on."""
    from bumpkit.maps.sheen_albedo import charlie_distribution, charlie_visibility, sheen_albedo, sheen_alpha
    from bumpkit.render.environment import sheen_albedo_table

    table = sheen_albedo_table()
    assert table.shape == (16, 16) and table.min() >= 0.0 and table.max() <= 1.0
    assert table[-1, -1] > table[4, -1]
    steps = 400
    ct = (np.arange(steps) + 0.5) / steps
    ph = (np.arange(steps) + 0.5) / steps * 2 * np.pi
    c, p = np.meshgrid(ct, ph, indexing="ij")
    s = np.sqrt(1 - c * c)
    l = np.stack([s * np.cos(p), s * np.sin(p), c], -1)
    for nv, r in ((0.9, 0.5), (0.5, 0.8), (0.3, 0.3)):
        v = np.array([np.sqrt(1 - nv * nv), 0.0, nv])
        h = l + v
        h /= np.linalg.norm(h, axis=-1, keepdims=True)
        alpha = float(sheen_alpha(r))
        f = charlie_distribution(h[..., 2], alpha) * charlie_visibility(c, nv, alpha) * c
        direct = f.sum() * (1 / steps) * (2 * np.pi / steps)
        np.testing.assert_allclose(sheen_albedo(nv, r), direct, rtol=0.01, err_msg=f"n.v {nv}, r {r}")


def test_the_sheen_albedo_rides_in_the_split_sum_tables_third_channel():
    """unit 13 went to the scene behind a transmissive surface: the brdf_lut texture holds
    (A, B) as computed and, in B, the sheen's 16 x 16 table at the split sum's 64 x 64
    texel centres, read as the shader reads the small one (bilinear, clamped) within float
    rounding; between centres the two reads differ by far less than a level."""
    from bumpkit.maps.sheen_albedo import resample_table
    from bumpkit.render.environment import LUT_SIZE, brdf_table, sheen_albedo_table

    from .pbr_model import split_sum_lookup

    packed = brdf_table()
    assert packed.shape == (LUT_SIZE, LUT_SIZE, 3) and packed.dtype == np.float32
    np.testing.assert_array_equal(packed[..., :2], environments.split_sum_table())
    centres = (np.arange(LUT_SIZE) + 0.5) / LUT_SIZE
    small = sheen_albedo_table()
    expected = np.array([[table_albedo(nv, r) for nv in centres] for r in centres])
    np.testing.assert_allclose(packed[..., 2], expected, atol=1e-6)
    np.testing.assert_array_equal(resample_table(small, small.shape[0]), small)  # its own size: itself
    for nv, r in ((0.93, 0.41), (0.31, 0.77), (0.05, 0.02), (0.5, 1.0)):
        assert abs(float(split_sum_lookup(packed[..., 2:], nv, r)[0]) - table_albedo(nv, r)) < 2e-3, (nv, r)


def assembled_files(material) -> list[str]:
    from bumpkit.gl.shader_source import assemble

    recipe = material_technique(material).recipe(None, {"lighting": "pbr"})
    return assemble(recipe.fragment, defines=dict(recipe.defines), chunks=recipe.chunks).files


def test_a_material_without_layers_assembles_no_layer_file_and_each_layer_its_own_define():
    """The programs of materials without the extensions are the ones they were: neither
    layer file is pasted and no layer define is set."""
    plain = assembled_files(gltf())
    assert not any("pbr_layer" in f for f in plain), plain
    assert not any(d.startswith("MATERIAL_") and d not in ("MATERIAL_COLOR_FACTOR",)
                   for d, _ in material_technique(gltf()).recipe(None, {"lighting": "pbr"}).defines)
    layered = assembled_files(gltf(clearcoat=1.0))
    assert {"common/pbr_layer_inputs.glsl", "common/pbr_layers.glsl"} <= set(layered)
    for layers, define in ((dict(ior=1.2), "MATERIAL_SPECULAR"), (dict(clearcoat=0.5), "MATERIAL_CLEARCOAT"),
                           (dict(sheen_color=(0.1, 0.0, 0.0)), "MATERIAL_SHEEN"),
                           (dict(transmission=0.5), "MATERIAL_TRANSMISSION"),
                           (dict(transmission=0.5, thickness=1.0, attenuation_distance=2.0), "MATERIAL_VOLUME")):
        assert define in dict(material_technique(gltf(**layers)).recipe(None, {"lighting": "pbr"}).defines)


def test_a_file_with_a_coat_draws_it_and_a_zero_coat_draws_the_plain_material(renderer, tmp_path):
    """Through the model path (bumpkit.scenes.model_scene, as `bumpkit render --mesh`): the
    file's clearcoat reaches the picture, and --set clearcoat_factor=0 gives the picture
    of the same material without the extension, bit for bit."""
    from bumpkit.scenes.model_scene import model_scene

    from ..mesh.test_gltf_material_extensions import one_material

    def picture(extensions, settings=()):
        folder = tmp_path / str(len(list(tmp_path.iterdir())))
        folder.mkdir()
        path = folder / "m.glb"
        model = one_material(folder, extensions=extensions,
                             pbrMetallicRoughness={"baseColorFactor": [0.6, 0.2, 0.1, 1], "roughnessFactor": 0.7,
                                                   "metallicFactor": 0.0})
        scene, technique, params = model_scene(path, aspect=1.0, given_settings=settings, model=model)
        renderer.resize(SIZE)
        return technique, params, np.asarray(renderer.render(scene, technique, 0.0, params))

    coat = {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.1}}
    technique, params, coated = picture(coat)
    assert "MATERIAL_CLEARCOAT" in technique.features and params["clearcoat_factor"] == 1.0
    _, _, plain = picture({})
    _, _, uncoated = picture(coat, settings=(("clearcoat_factor", 0.0),))
    assert np.abs(coated.astype(int) - plain.astype(int)).max() > 3
    np.testing.assert_array_equal(uncoated, plain)


def test_the_coat_keeps_the_surfaces_own_normal_over_a_normal_map(renderer):
    """A tilted normal map bends the base's lobes; the coat's Fresnel and lobe follow the
    quad's own normal (KHR_materials_clearcoat without a clearcoat normal texture)."""
    from bumpkit.mesh.model import TextureRef

    from .pbr_model import unit

    tilted = unit((0.4, -0.3, 1.0))
    texel = np.broadcast_to(np.float32([*(tilted * 0.5 + 0.5), 1.0]), (4, 4, 4)).copy()
    material = MaterialDesc(name="bumpy", lighting="pbr", base_color=(0.5, 0.3, 0.2, 1.0), roughness=0.8,
                            normal_texture=TextureRef(image=texel, source="tilted"),
                            layers=MaterialLayers(clearcoat=1.0, clearcoat_roughness=0.2))
    got, v = draw(renderer, material, light=HEAD_ON)
    below = layers_model.punctual(tilted, HEAD_ON, v, (0.5, 0.3, 0.2), 0.0, 0.8, LIGHT)
    assert_radiance(got, layers_model.clearcoat_over(below, HEAD_ON, HEAD_ON, v, 1.0, 0.2, LIGHT))
    bent = layers_model.clearcoat_over(below, tilted, HEAD_ON, v, 1.0, 0.2, LIGHT)
    assert np.abs(srgb_encode(got) - srgb_encode(bent)).max() > 5 / 255  # the coat on the map would differ


def test_the_layers_values_are_the_uniforms_in_their_ranges():
    from bumpkit.techniques.material_layers import LAYER_PARAMETERS, layer_values

    layers = MaterialLayers(ior=20.0, transmission=0.5, thickness=2.0, attenuation_color=(0.5, 0.25, 1.0))
    values = layer_values(layers)  # the file's ior: scenes.file_values moves it into range, with a note
    assert values == {"ior": 20.0, "specular_weight": 1.0, "specular_color_factor": (1.0, 1.0, 1.0),
                      "transmission_factor": 0.5, "thickness_factor": 2.0, "attenuation_distance": 65504.0,
                      "attenuation_color": (0.5, 0.25, 1.0)}
    from bumpkit.gl.shader_source import package_shader_text

    text = package_shader_text("common/pbr_layer_inputs.glsl")
    for feature, parameters in LAYER_PARAMETERS.items():  # each a uniform of its define's block
        block = text.split(f"#ifdef {feature}\n", 1)[1].split("#endif", 1)[0]
        assert all(f" {p.name};" in block for p in parameters), feature


@pytest.mark.parametrize("light, roughness", [((0.1, -0.1, -1.0), 0.4), ((0.3, 0.2, -1.0), 0.6)])
def test_a_light_behind_thin_glass_shines_through_by_its_mirrored_lobe(renderer, light, roughness):
    """No environment: all that shows is the light from behind, through the wall (a
    dielectric's diffuse lobe is all passed through at transmission 1)."""
    base = (0.9, 0.7, 0.5)
    got, v = draw(renderer, gltf(base=base, roughness=roughness, transmission=1.0), light=light)
    expected = layers_model.transmitted_light(HEAD_ON, light, v, base, roughness, LIGHT)
    assert expected.max() > 0.05  # a lobe in view
    assert_radiance(got, expected)
    opaque, _ = draw(renderer, gltf(base=base, roughness=roughness), light=light)
    np.testing.assert_array_equal(opaque, 0.0)  # the check above can fail: an opaque wall is dark
