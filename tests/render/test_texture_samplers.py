"""Every texture of a model's material is read as its own sampler says (glTF ``samplers``:
wrapS, wrapT, magFilter, minFilter): each map kind's texture, probed across
uv -1..2 with a one-line program, shows the texel numpy picks by the wrap mode (repeat,
mirrored repeat, clamp to edge) and the filter (nearest magnification; nearest against the
mip filters when minified); a generated glTF file's emissive and base colour textures,
drawn by the material's own program, show theirs."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit import scenes
from bumpkit.map_kinds import MAP_KINDS, MATERIAL_KINDS, kind_of_sampler
from bumpkit.mesh.model import TextureSampling
from bumpkit.render import SurfaceMaps

from ..mesh.gltf_builder import GltfBuilder

COLUMNS = np.array([30, 100, 170, 240], np.uint8)
"""A 4 x 4 map's texel values by column (row r adds 2 r, so the t wrap shows too)."""
WIDE = 48  # probe pixels across uv -1..2 (four per texel)

FIELDS = {"color": "color", "normal": "normal", "specular_map": "specular", "gloss_map": "gloss",
          "metallic_roughness_map": "metallic_roughness", "occlusion_map": "occlusion", "emissive_map": "emission",
          "layer_map": "layer", "layer_color_map": "layer_color"}
"""The SurfaceMaps field of each sampler a model's material can give its own sampler."""


def pattern(channels: int) -> np.ndarray:
    """The 4 x 4 map: texel (row r, column c) = COLUMNS[c] + 2 r, float32 in [0, 1] or uint8."""
    values = COLUMNS[None, :].astype(np.float32) + 2 * np.arange(4, dtype=np.float32)[:, None]
    if channels == 0:
        return values / 255.0
    return np.repeat((values / 255.0)[..., None], channels, axis=2).astype(np.float32)


def layered(count: int = 2) -> np.ndarray:
    """A 2D array kind's map: layer i the pattern plus i/255 (so the layer read shows too)."""
    return np.stack([pattern(4) + np.float32(i / 255.0) for i in range(count)])


def surface(samplers: dict) -> SurfaceMaps:
    maps = {"color": pattern(4), "normal": np.round(pattern(4) * 255).astype(np.uint8), "specular": pattern(4),
            "gloss": pattern(0), "metallic_roughness": pattern(4), "occlusion": pattern(1), "emission": pattern(4),
            "layer": layered(len(MAP_KINDS["layer"].layers)),
            "layer_color": layered(len(MAP_KINDS["layer_color"].layers))}
    return SurfaceMaps(height=np.zeros((2, 2), np.float32), samplers=samplers, name="samplers", **maps)


def wrapped(u: np.ndarray, mode: str) -> np.ndarray:
    """GL's wrap of a coordinate into 0..1: repeat, mirrored repeat, clamp to edge."""
    if mode == "repeat":
        return u - np.floor(u)
    if mode == "mirror":
        m = np.mod(u, 2.0)
        return np.where(m < 1.0, m, 2.0 - m)
    return np.clip(u, 0.0, 1.0)


class Probe:
    """R of a texture read at the centres of a (w, h) grid spanning uv low..high both ways
    (row 0 = v low), by a one-line program made once per sampler type (a released program's
    name comes back to the next one, which moderngl then thinks is bound already); a 2D
    array read at ``layer``."""

    def __init__(self, ctx):
        self.ctx = ctx
        vertex = ("#version 410 core\nin vec2 p;\nout vec2 uv;\nuniform vec2 span;\n"
                  "void main() { uv = mix(vec2(span.x), vec2(span.y), p * 0.5 + 0.5); gl_Position = vec4(p, 0.0, 1.0); }")
        self.buffer = ctx.buffer(np.float32([-1, -1, 3, -1, -1, 3]).tobytes())
        self.programs, self.vaos = {}, {}
        for glsl, read in (("sampler2D", "texture(t, uv)"), ("sampler2DArray", "texture(t, vec3(uv, layer))")):
            self.programs[glsl] = ctx.program(
                vertex_shader=vertex,
                fragment_shader=f"#version 410 core\nin vec2 uv;\nuniform {glsl} t;\nuniform float layer;\n"
                                f"out vec4 c;\nvoid main() {{ c = vec4({read}.r + 0.0 * layer, 0.0, 0.0, 1.0); }}")
            self.vaos[glsl] = ctx.vertex_array(self.programs[glsl], [(self.buffer, "2f", "p")])
        self.targets = {}

    def __call__(self, texture, size: tuple[int, int], low: float, high: float, layer: int = 0) -> np.ndarray:
        import moderngl

        glsl = "sampler2DArray" if isinstance(texture, moderngl.TextureArray) else "sampler2D"
        target = self.targets.get(size)
        if target is None:
            target = self.targets[size] = self.ctx.simple_framebuffer(size, components=4, dtype="f4")
        target.use()
        target.clear()
        program = self.programs[glsl]
        program["span"].value = (low, high)
        if "layer" in program:
            program["layer"].value = float(layer)
        texture.use(0)
        program["t"].value = 0
        self.vaos[glsl].render()
        return np.frombuffer(target.read(components=4, dtype="f4"), np.float32).reshape(size[1], size[0], 4)[..., 0]

    def release(self):
        for thing in (*self.vaos.values(), self.buffer, *self.programs.values(), *self.targets.values()):
            thing.release()


@pytest.fixture(scope="module")
def probe(gl_context):
    made = Probe(gl_context)
    yield made
    made.release()


def test_the_probe_covers_every_material_kind_but_the_heights():
    from bumpkit.scenes.model_scene import file_sampled

    supplied = {kind.sampler for kind in MATERIAL_KINDS if file_sampled(kind)}
    assert supplied == set(FIELDS)


@pytest.mark.parametrize("wrap_s, wrap_t", [("repeat", "mirror"), ("mirror", "clamp"), ("clamp", "repeat")])
def test_each_maps_texture_wraps_and_magnifies_as_its_sampler_says(renderer, probe, wrap_s, wrap_t):
    sampling = TextureSampling(wrap_s=wrap_s, wrap_t=wrap_t, mag_filter="nearest", min_filter="nearest")
    maps = surface({name: sampling for name in FIELDS})
    textures = renderer.textures_for(maps, nz=10.0, normal_format="rgba8")
    uv = -1.0 + 3.0 * (np.arange(WIDE) + 0.5) / WIDE
    column = np.minimum(np.floor(wrapped(uv, wrap_s) * 4), 3).astype(int)
    row = np.minimum(np.floor(wrapped(uv, wrap_t) * 4), 3).astype(int)
    expected = (COLUMNS[column][None, :] + 2.0 * row[:, None]) / 255.0
    for name in FIELDS:
        for layer in range(len(kind_of_sampler(name).layers) or 1):  # each layer of a 2D array
            got = probe(textures.get(name), (WIDE, WIDE), -1.0, 2.0, layer)
            np.testing.assert_allclose(got, expected + layer / 255.0, atol=0.6 / 255,
                                       err_msg=f"{name} layer {layer} with {wrap_s}, {wrap_t}")
    renderer.release_textures(maps)


@pytest.mark.parametrize("minify, spread", [("nearest", "texels"), ("linear_mipmap_linear", "mean"),
                                            ("nearest_mipmap_nearest", "mean")])
def test_minified_maps_read_one_texel_or_the_mip_levels_average(renderer, probe, minify, spread):
    """A 64 x 64 checker of 0 and 1 seen 16 times smaller, read at texel centres: nearest
    (and plain bilinear there) picks texels (0 or 1), a mipmap filter reads the level of
    16 x 16 blocks, their mean 0.5."""
    checker = (np.indices((64, 64)).sum(axis=0) % 2).astype(np.float32)
    sampling = TextureSampling(mag_filter="nearest", min_filter=minify)
    maps = SurfaceMaps(color=np.repeat(checker[..., None], 4, axis=2), height=np.zeros((2, 2), np.float32),
                       gloss=checker, emission=np.repeat(checker[..., None], 4, axis=2),
                       samplers={"color": sampling, "gloss_map": sampling, "emissive_map": sampling})
    textures = renderer.textures_for(maps, nz=10.0, normal_format="rgba8")
    for name in ("color", "gloss_map", "emissive_map"):
        got = probe(textures.get(name), (4, 4), 0.5 / 64, 1.0 + 0.5 / 64)  # at texel centres: bilinear is one texel
        if spread == "texels":
            assert set(np.round(got, 3).ravel()) <= {0.0, 1.0}, (name, got)
        else:
            np.testing.assert_allclose(got, 0.5, atol=1.5 / 255, err_msg=name)
    renderer.release_textures(maps)


def test_a_files_emissive_and_colour_textures_follow_their_own_samplers(renderer, tmp_path):
    """A quad with uv -1..2 across it: the emissive texture (unlit black surface, emissive
    only) mirrored along s and clamped along t, nearest; then the same image as base colour
    of an unlit material with repeat: each pixel is the texel numpy's wrap picks."""
    image = np.round(pattern(3) * 255).astype(np.uint8)
    positions = np.float32([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]])
    uvs = np.float32([[-1, 2], [2, 2], [2, -1], [-1, -1]])  # glTF: v down the image

    def draw(material, sampler):
        b = GltfBuilder()
        texture = b.texture(b.png_image(image), sampler=sampler)
        index = b.material(**material(texture))
        b.node(mesh=b.mesh({"POSITION": positions, "TEXCOORD_0": uvs, "NORMAL": np.tile(np.float32([0, 0, 1]), (4, 1))},
                           indices=np.uint16([0, 1, 2, 0, 2, 3]), material=index))
        b.json["extensionsUsed"] = ["KHR_materials_unlit"]
        path = b.write_glb(tmp_path / f"quad{len(list(tmp_path.iterdir()))}.glb")
        # the quad fills the picture; no light but the emission (the black dielectric's highlight off)
        built = scenes.build(mesh=str(path), view=(0, 0), distance=1.05 / np.tan(0.25), environment="none",
                             params={"tone_map": "none", "light_intensity": 0.0}, aspect=1.0)
        renderer.resize((96, 96))
        return built.render(renderer), built

    emissive = {"magFilter": 9728, "minFilter": 9728, "wrapS": 33648, "wrapT": 33071}
    glow, built = draw(lambda t: {"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0.0},
                                  "emissiveTexture": {"index": t}, "emissiveFactor": [1, 1, 1]},
                       emissive)
    colour = {"magFilter": 9728, "minFilter": 9986, "wrapS": 10497, "wrapT": 10497}
    flat, _ = draw(lambda t: {"pbrMetallicRoughness": {"baseColorTexture": {"index": t}},
                              "extensions": {"KHR_materials_unlit": {}}}, colour)
    camera = built.scene.camera
    for picture, (wrap_s, wrap_t) in ((glow, ("mirror", "clamp")), (flat, ("repeat", "repeat"))):
        checked = 0
        for y in range(4, 92, 5):
            for x in range(4, 92, 5):
                u, v = quad_uv(camera, x, y, (96, 96))
                near_edge = min(abs(u * 4 - np.round(u * 4)), abs(v * 4 - np.round(v * 4))) < 0.15
                if near_edge or max(abs(u - 0.5), abs(v - 0.5)) > 1.45:
                    continue  # next to a texel edge or off the quad
                column = min(int(np.floor(wrapped(np.array(u), wrap_s) * 4)), 3)
                row = min(int(np.floor(wrapped(np.array(v), wrap_t) * 4)), 3)
                expected = int(COLUMNS[column]) + 2 * row
                assert abs(int(picture[y, x, 0]) - expected) <= 2, (wrap_s, wrap_t, x, y, u, v, picture[y, x])
                checked += 1
        assert checked > 100


def quad_uv(camera, x: int, y: int, size) -> tuple[float, float]:
    """(u, v) of the quad (x -1..1 -> u -1..2, y 1..-1 -> v -1..2) at the centre of pixel (x, y)."""
    inverse = np.linalg.inv(camera.projection(size[0] / size[1]).astype(np.float64) @ camera.view())
    ndc = np.array([(x + 0.5) / size[0] * 2 - 1, 1 - (y + 0.5) / size[1] * 2])
    near, far = (inverse @ np.array([*ndc, z, 1.0]) for z in (-1.0, 1.0))
    near, far = near[:3] / near[3], far[:3] / far[3]
    p = near + (far - near) * (-near[2] / (far[2] - near[2]))
    return (p[0] + 1) / 2 * 3 - 1, (1 - p[1]) / 2 * 3 - 1
