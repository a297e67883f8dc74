"""Reading and uploading a map needs at most twice the map's own size (its float32 array).

Measured with tracemalloc, which sees numpy's and Python's allocations (not Pillow's own
decoder buffer, which the budget counts separately). Each case reads a 512 x 512 map
and compares the peak with the result's size; the values are checked against the plain
formula too, so that no conversion got cheaper by getting wrong. 16-bit colour PNGs go
through pypng, whose own buffers can exceed that; for them (and every other decoder)
the memory budget's estimate is checked to cover the measured peak.
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from PIL import Image

from bumpkit.io import read_height, read_image, write_png
from bumpkit.io.float_images import read_float_image, write_exr, write_npy

SIDE = 512
RNG = np.random.default_rng(7)


@pytest.fixture(autouse=True, scope="module")
def decoders_loaded(tmp_path_factory):
    """Import every decoder plugin once first: a first import's own allocations are not
    the conversion's."""
    folder = tmp_path_factory.mktemp("warm")
    for channels in (1, 2, 3, 4):
        read_image(save(folder, np.zeros((2, 2, channels), np.uint8), f"w{channels}.png"))
        read_image(save(folder, np.zeros((2, 2, channels), np.uint16), f"w{channels}-16.png"))
    write_exr(folder / "w.exr", np.zeros((2, 2, 4), np.float32))
    read_float_image(folder / "w.exr")


def peak_of(call):
    """(result, traced peak in bytes above what was held before the call)."""
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        result = call()
        peak = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    return result, peak


def samples(channels: int, bits: int = 8) -> np.ndarray:
    """Random samples; 16-bit colour images (decoded by pypng, slowly under tracemalloc) 128 x 128."""
    top = (1 << bits) - 1
    side = SIDE if bits == 8 or channels == 1 else 128
    return RNG.integers(0, top + 1, (side, side, channels)).astype(np.uint8 if bits == 8 else np.uint16)


MODES = {1: "L", 2: "LA", 3: "RGB", 4: "RGBA"}


def save(tmp_path, pixels, name="map.png"):
    path = tmp_path / name
    if pixels.dtype == np.uint16:
        write_png(path, pixels, bits=16)
    else:
        Image.fromarray(pixels[:, :, 0] if pixels.shape[2] == 1 else pixels, MODES[pixels.shape[2]]).save(path)
    return path


@pytest.mark.parametrize("channels, want", [(4, 4), (3, 4), (1, 4), (2, 2), (3, 3), (4, None)])
def test_read_image_needs_at_most_twice_its_result(tmp_path, channels, want):
    pixels = samples(channels)
    path = save(tmp_path, pixels)
    result, peak = peak_of(lambda: read_image(path, channels=want))
    assert peak <= 2 * result.nbytes, (peak, result.nbytes)
    # and the values are the formula's: grey spread to RGB, alpha 1 where missing
    floats = pixels.astype(np.float32) / np.float32(255)
    expected = {(4, 4): floats, (3, 4): np.dstack([floats, np.ones((SIDE, SIDE, 1), np.float32)]),
                (1, 4): np.dstack([floats.repeat(3, axis=2), np.ones((SIDE, SIDE, 1), np.float32)]),
                (2, 2): floats, (3, 3): floats, (4, None): floats}[channels, want]
    np.testing.assert_array_equal(result, expected)


@pytest.mark.parametrize("channels, bits", [(1, 8), (2, 8), (3, 8), (4, 8), (1, 16), (2, 16), (4, 16)])
def test_read_height_needs_at_most_twice_its_result(tmp_path, channels, bits):
    pixels = samples(channels, bits)
    path = save(tmp_path, pixels)
    result, peak = peak_of(lambda: read_height(path))
    assert result.shape == pixels.shape[:2] and result.dtype == np.float32
    if bits == 8 or channels == 1:  # (16-bit colour: pypng's buffers; see the budget test below)
        assert peak <= 2 * result.nbytes, (peak, result.nbytes)
    top = (1 << bits) - 1
    if channels <= 2:
        expected = pixels[:, :, 0].astype(np.float32) / np.float32(top)
    else:
        r, g, b = (pixels[:, :, k] for k in range(3))
        expected = np.clip((0.2126 * r + 0.7152 * g + 0.0722 * b) / top, 0, 1).astype(np.float32)
    np.testing.assert_array_equal(result, expected)


@pytest.mark.parametrize("suffix", [".exr", ".npy"])
def test_float_images_need_at_most_twice_their_result(tmp_path, suffix):
    values = RNG.standard_normal((SIDE, SIDE, 4)).astype(np.float32)
    path = tmp_path / f"map{suffix}"
    (write_exr if suffix == ".exr" else write_npy)(path, values)
    result, peak = peak_of(lambda: read_float_image(path))
    assert peak <= 2 * result.nbytes, (peak, result.nbytes)
    np.testing.assert_array_equal(result, values)


@pytest.mark.parametrize("channels", [1, 3, 4])
def test_colour_upload_conversion_adds_at_most_half_the_map(channels):
    from bumpkit.gl.textures import rgba_unorm8

    floats = RNG.random((SIDE, SIDE, channels), dtype=np.float32)
    texels, peak = peak_of(lambda: rgba_unorm8(floats))
    # the map is there already; its 8-bit RGBA texels and one block come on top
    assert peak <= floats.nbytes // 2 + texels.nbytes, (peak, floats.nbytes)
    rgba = np.dstack([floats.repeat(3, axis=2) if channels == 1 else floats[:, :, :3],
                      floats[:, :, 3:] if channels == 4 else np.ones((SIDE, SIDE, 1), np.float32)])
    np.testing.assert_array_equal(texels, np.round(np.clip(rgba, 0, 1) * 255).astype(np.uint8))


def test_a_given_normal_map_needs_at_most_twice_its_size(tmp_path):
    from bumpkit.scenes import surface_maps
    from bumpkit.scenes.library import material

    material("bricks")  # the built-in maps are made once and cached: not part of this

    n = RNG.normal(size=(SIDE, SIDE, 3)) * 0.2 + [0, 0, 1]
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    encoded = np.round((n * 0.5 + 0.5) * 255).astype(np.uint8)
    path = save(tmp_path, encoded, "normal.png")
    maps, peak = peak_of(lambda: surface_maps("bricks", normal=path))
    assert peak <= 2 * maps.normal.nbytes, (peak, maps.normal.nbytes)
    np.testing.assert_array_equal(maps.normal[..., :3], encoded.astype(np.float32) / np.float32(255) * 2 - 1)


@pytest.mark.parametrize("channels, bits, want", [(1, 8, 4), (2, 8, None), (3, 8, 4), (4, 8, 4), (1, 16, 1),
                                                  (2, 16, None), (3, 16, 4), (4, 16, 4)])
def test_the_budget_estimate_covers_the_measured_peak(tmp_path, monkeypatch, channels, bits, want):
    import bumpkit.io.images as images

    asked = []
    monkeypatch.setattr(images, "check_memory", lambda path, need, what: asked.append(need))
    path = save(tmp_path, samples(channels, bits))
    result, peak = peak_of(lambda: read_image(path, channels=want))
    assert len(asked) == 1 and peak <= asked[0], (peak, asked)
    # and it is an estimate, not a refusal of everything: within 3x the measured peak
    # (besides the fixed allowance for row blocks)
    assert asked[0] <= 3 * max(peak, result.nbytes) + images.CONVERSION_OVERHEAD, (peak, asked)


def test_a_model_material_becomes_maps_without_float_copies():
    """A glTF/OBJ material's colour and normal maps are filled in place from its textures:
    the textures (the inputs) plus the maps (the results) and nothing beside them. The
    factors stay out of the texels (uniforms: material_params)."""
    from bumpkit.mesh.model import MaterialDesc, TextureRef
    from bumpkit.scenes.model_scene import material_maps, material_params

    def texture(channels):
        image = RNG.random((SIDE, SIDE, channels), dtype=np.float32)
        image.flags.writeable = False
        return TextureRef(image=image, source="t.png")

    base, normal = texture(3), texture(3)
    material = MaterialDesc(base_color=(0.5, 1.0, 0.25, 0.8), base_color_texture=base, normal_texture=normal,
                            alpha_mode="BLEND")
    maps, peak = peak_of(lambda: material_maps(material))
    made = maps.color.nbytes + maps.normal.nbytes
    assert peak <= made + made // 8, (peak, made)
    np.testing.assert_array_equal(maps.color[..., :3], base.image)
    np.testing.assert_array_equal(maps.color[..., 3], np.ones((SIDE, SIDE), np.float32))  # no alpha texture
    assert material_params(material)["base_color_factor"] == pytest.approx((0.5, 1.0, 0.25, 0.8))
    np.testing.assert_array_equal(maps.normal[..., :3], normal.image * np.float32(2) - np.float32(1))
    assert not maps.normal[..., 3].any()
