"""KHR_materials_transmission shows the model's own opaque parts behind a transmissive
surface, as the Khronos sample viewer's screen-space approximation does
(bumpkit.render.scene_behind, shaders/common/pbr_layers.glsl): a glTF file with a clear
plane in front of an unlit red quad that covers the upper left quarter behind it. Through
the plane the quad's colour is the formula's (1 - (f0 A + B)) c T behind, the rest shows
the environment as before; a rougher plane reads a blurrier level of the picture behind."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bumpkit.maps.color_space import srgb_decode, srgb_encode
from bumpkit.scenes.model_scene import model_scene

from ..mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder

SIZE = (96, 72)
RED = np.array([0.8, 0.2, 0.1])
CAMERA_Z = 4.0
FOVY = 0.8
GLASS_HALF = 0.6  # the plane at z = 0; the red quad spans x in [-1.9, 0.1], y in [0, 2] at z = -1
RED_EDGE = 0.1


def transmissive_file(tmp_path, *, roughness=0.0, ior=1.0, volume=None, name="glass.glb",
                      glass_scale=(GLASS_HALF, GLASS_HALF, 1.0)):
    """The clear plane (white, metallic 0, transmission 1, KHR_materials_ior; its node
    scaled by ``glass_scale``) first, the unlit red quad behind it second, and a camera on
    +z looking down -z."""
    b = GltfBuilder()
    quad = {"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS}
    extensions = {"KHR_materials_transmission": {"transmissionFactor": 1.0}, "KHR_materials_ior": {"ior": ior}}
    if volume is not None:
        extensions["KHR_materials_volume"] = volume
    glass = b.material(name="glass", pbrMetallicRoughness={"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0,
                                                            "roughnessFactor": roughness}, extensions=extensions)
    red = b.material(name="red", pbrMetallicRoughness={"baseColorFactor": [*RED, 1.0]},
                     extensions={"KHR_materials_unlit": {}})
    b.node(mesh=b.mesh(quad, indices=QUAD_INDICES, material=glass), scale=list(glass_scale))
    b.node(mesh=b.mesh(quad, indices=QUAD_INDICES, material=red), translation=[RED_EDGE - 1.0, 1.0, -1.0])
    b.json["cameras"] = [{"type": "perspective", "perspective": {"yfov": FOVY, "znear": 0.1, "zfar": 50.0}}]
    b.node(camera=0, translation=[0.0, 0.0, CAMERA_Z])
    b.json["extensionsUsed"] = [*extensions, "KHR_materials_unlit"]
    return b.write_glb(tmp_path / name)


def render(renderer, path, environment=None, **scene_fields):
    """The picture (straight alpha), tone mapping off and bumpkit's light off: the red
    quad's own radiance is its colour (unlit)."""
    settings = (("tone_map", "none"), ("light_intensity", 0.0))
    scene, technique, params = model_scene(path, aspect=SIZE[0] / SIZE[1], given_settings=settings)
    renderer.resize(SIZE)
    return renderer.render(replace(scene, environment=environment, **scene_fields), technique, 0.0, params)


def pixel_of(x, y, z=0.0):
    """(column, row) of the world point (x, y, z) seen by the file's camera."""
    f = 1.0 / np.tan(FOVY / 2)
    depth = CAMERA_Z - z
    ndc = np.array([x * f / depth / (SIZE[0] / SIZE[1]), y * f / depth])
    return int((ndc[0] + 1) / 2 * SIZE[0]), int((1 - ndc[1]) / 2 * SIZE[1])


UPPER_LEFT, LOWER_LEFT, UPPER_RIGHT = pixel_of(-0.3, 0.3), pixel_of(-0.3, -0.3), pixel_of(0.3, 0.3)


def colour(image, pixel) -> np.ndarray:
    return image[pixel[1], pixel[0], :3].astype(np.float64) / 255.0


@pytest.fixture(scope="module")
def clear_plane(tmp_path_factory):
    return transmissive_file(tmp_path_factory.mktemp("transmission"))


@pytest.mark.parametrize("environment", [None, "default"])
def test_clear_thin_glass_shows_the_red_quad_behind_it_as_it_is(renderer, clear_plane, environment):
    """ior 1 (F0 = 0), roughness 0, white, transmission 1: (1 - B) c_red, B ~ 0 head-on,
    is the red quad's colour within 3 levels, where the quad is behind the plane (its upper
    left quarter), and the quad seen beside the plane is the same; the rest of the plane
    shows what it showed before: nothing without an environment, else not the red."""
    image = render(renderer, clear_plane, environment)
    expected = srgb_encode(RED)
    np.testing.assert_allclose(colour(image, UPPER_LEFT), expected, atol=3 / 255)
    np.testing.assert_allclose(colour(image, pixel_of(-1.5, 1.5, -1.0)), expected, atol=1 / 255)  # beside the plane
    for elsewhere in (LOWER_LEFT, UPPER_RIGHT):
        seen = colour(image, elsewhere)
        if environment is None:
            np.testing.assert_allclose(seen, 0.0, atol=2 / 255)
        else:
            assert np.abs(seen - expected).max() > 0.1, seen


def test_the_files_own_lights_shade_it_through_the_same_layers(renderer, clear_plane):
    """Lit by a file's light (KHR_lights_punctual: common/punctual_lights.glsl's loop, a
    dark one here, so the picture is the red quad's) the plane shows the quad as under
    bumpkit's directional light."""
    from bumpkit.mesh.gltf_lights import PunctualLight

    dark = PunctualLight(name="dark", kind="directional", position=(0.0, 0.0, 5.0), direction=(0.0, 0.0, -1.0),
                         intensity=0.0)
    image = render(renderer, clear_plane, lights=(dark,), default_light=False)
    np.testing.assert_allclose(colour(image, UPPER_LEFT), srgb_encode(RED), atol=3 / 255)
    np.testing.assert_allclose(colour(image, LOWER_LEFT), 0.0, atol=2 / 255)


def test_an_environment_background_is_behind_in_linear_light(renderer, clear_plane):
    """--background env: the environment drawn first into the texture behind (alpha 1, not
    encoded) is what the plane shows where the quad is not behind it, the environment it
    showed there without the background (within 2 levels: the same radiance, read from the
    picture behind rather than the chain)."""
    on_env = render(renderer, clear_plane, "default", background="environment")
    on_colour = render(renderer, clear_plane, "default")
    np.testing.assert_allclose(colour(on_env, LOWER_LEFT), colour(on_colour, LOWER_LEFT), atol=2 / 255)
    np.testing.assert_allclose(colour(on_env, UPPER_LEFT), srgb_encode(RED), atol=3 / 255)


def test_without_the_pass_behind_the_plane_shows_the_environment_only(renderer, clear_plane):
    """The stand-in (nothing behind) is today's picture: the plane drawn alone (its own
    file, the red quad left out) gives the same pixels where the quad is not behind it."""
    image = render(renderer, clear_plane, "default")
    alone, technique, params = model_scene(clear_plane, aspect=SIZE[0] / SIZE[1],
                                           given_settings=(("tone_map", "none"), ("light_intensity", 0.0)))
    renderer.resize(SIZE)
    plane_only = renderer.render(replace(alone, extras=()), technique, 0.0, params)
    np.testing.assert_array_equal(image[LOWER_LEFT[1], LOWER_LEFT[0]], plane_only[LOWER_LEFT[1], LOWER_LEFT[0]])
    assert np.abs(colour(plane_only, UPPER_LEFT) - colour(image, UPPER_LEFT)).max() > 0.2


def test_a_rougher_plane_reads_a_blurrier_level(renderer, tmp_path):
    """lod = log2(width) r clamp(2 ior - 2, 0, 1): at ior 1.5 the red quad's edge, seen
    through the plane, spreads over more pixels the rougher it is, about 2^lod to 2^(lod + 1)
    of them (a trilinear read between levels of texels 2^lod pixels wide); at ior 1 roughness
    does not blur."""
    def spread(image) -> int:
        """The pixels of the plane's row through the quad that are neither red nor dark."""
        row = srgb_decode(image[UPPER_LEFT[1], :, 0].astype(np.float64) / 255.0)
        inside = row[pixel_of(-GLASS_HALF, 0)[0] + 1:pixel_of(GLASS_HALF, 0)[0] - 1]
        return int(np.count_nonzero((inside > 0.03) & (inside < 0.74)))

    widths = {}
    for roughness in (0.0, 0.15, 0.3, 0.6):
        widths[roughness] = spread(render(renderer, transmissive_file(tmp_path, roughness=roughness, ior=1.5,
                                                                      name=f"r{roughness}.glb")))
    assert widths[0.0] == 0 < widths[0.15] < widths[0.3] < widths[0.6], widths
    for roughness in (0.15, 0.3):
        lod = np.log2(SIZE[0]) * roughness
        assert 2 ** lod - 1 <= widths[roughness] <= 2 ** (lod + 2), (roughness, widths)
    assert spread(render(renderer, transmissive_file(tmp_path, roughness=0.6, ior=1.0, name="ior1.glb"))) == 0


@pytest.mark.parametrize("z_scale, thickness", [(1.8, 0.01), (4.8, 0.005)], ids=["scale-1", "scale-2"])
def test_a_volume_attenuates_what_it_shows_by_beer_lambert(renderer, tmp_path, z_scale, thickness):
    """T = attenuation_color ^ (thickness s / distance) = (0.25, 1, 1) over the red quad, at
    the pixel where the (here unbent, ior 1) ray leaves the thin volume: (0.2, 0.2, 0.1).
    s is the node's scale (mean column length, bumpkit.mesh.gltf_volume_scale): the flat
    plane scaled (0.6, 0.6, 1.8) has s = 1, scaled (0.6, 0.6, 4.8) s = 2, so half the
    thickness there attenuates as the whole here; z scales nothing else of a flat plane."""
    volume = {"thicknessFactor": thickness, "attenuationDistance": 0.01, "attenuationColor": [0.25, 1.0, 1.0]}
    image = render(renderer, transmissive_file(tmp_path, volume=volume, glass_scale=(GLASS_HALF, GLASS_HALF, z_scale)))
    s = (2 * GLASS_HALF + z_scale) / 3
    expected = RED * np.array([0.25, 1.0, 1.0]) ** (thickness * s / 0.01 / 1.0)
    np.testing.assert_allclose(colour(image, UPPER_LEFT), srgb_encode(expected), atol=3 / 255)
    np.testing.assert_allclose(colour(image, UPPER_LEFT), srgb_encode(RED * [0.25, 1.0, 1.0]), atol=3 / 255)
    np.testing.assert_allclose(colour(image, LOWER_LEFT), 0.0, atol=2 / 255)
