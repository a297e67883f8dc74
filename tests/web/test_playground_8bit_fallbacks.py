"""The playground's glTF drawing in a WebGL2 without EXT_color_buffer_float (float textures
filterable, not colour-renderable, so no mipmaps made of them): the layer texture arrays
(gltf_layers.js) and the specular-glossiness base colour (gltf_specgloss.js) fall back to
8-bit texels where they need mipmaps and stay half floats where they do not, and the frame
still matches ``bumpkit render``'s (half floats) within :data:`MIN_PSNR`.

Why the same bar: each fallback holds what 8-bit texels hold of the texture's values (linear
data as ``round(255 v)``, colour sRGB-encoded as a file's 8-bit colour texels are; the layers'
are their textures' own bytes), at most half a step of 1/255 off per texel in the space it is
stored in, the step the frame itself is written in (measured: 45 dB); a texture read
wrongly (unconverted, undecoded, a missing layer) costs 10 dB and more (the tests beside
these in test_playground_gltf.py).

The browser is told it lacks the extension by a script run before the page's own
(``Page.addScriptToEvaluateOnNewDocument``: ``getExtension`` answers null for it, as a
browser without it does), which also records each texture upload's internal format."""

from __future__ import annotations

import contextlib
import json

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from tests.web.frames import page_frame
from tests.web.test_playground_gltf import (
    MIN_PSNR,
    _specular_glossy,
    _textured_layers,
    native,
)

SIZE = (256, 192)  # 4:3 as bumpkit render's default, each sphere ~60 pixels across
GL = {"RGBA8": 0x8058, "SRGB8_ALPHA8": 0x8C43, "RGBA16F": 0x881A, "TEXTURE_2D": 0x0DE1, "TEXTURE_2D_ARRAY": 0x8C1A}

WITHOUT_FLOAT_TARGETS = """(() => {
  const proto = WebGL2RenderingContext.prototype, ask = proto.getExtension;
  proto.getExtension = function (name) { return name === 'EXT_color_buffer_float' ? null : ask.call(this, name); };
  window.bumpkitUploads = [];
  for (const upload of ['texImage2D', 'texImage3D']) {
    const own = proto[upload];
    proto[upload] = function (...args) { window.bumpkitUploads.push([args[0], args[2], args[3]]); return own.apply(this, args); };
  }
})();"""
"""A WebGL2 without EXT_color_buffer_float; ``window.bumpkitUploads`` the (target, internal
format, width) of each upload."""


@contextlib.contextmanager
def without_float_targets(page):
    """The pages visited inside see a WebGL2 without EXT_color_buffer_float."""
    added = page.call("Page.addScriptToEvaluateOnNewDocument", session=True, source=WITHOUT_FLOAT_TARGETS)
    try:
        yield
    finally:
        page.call("Page.removeScriptToEvaluateOnNewDocument", session=True, identifier=added["identifier"])


def _frame(page, name: str):
    """(picture, the internal formats uploaded by target) of the playground on ``name``,
    nothing logged; the stand-ins (one texel wide, no mipmaps) left out."""
    picture, data, problems = page_frame(page, f"model={name}&size={SIZE[0]}x{SIZE[1]}")
    assert "bumpkitError" not in data, data["bumpkitError"]
    assert problems == []
    uploads = page.evaluate("window.bumpkitUploads || null")
    assert uploads is not None, "the page saw the extension"
    formats: dict[int, set[int]] = {}
    for target, internal, width in uploads:
        if width > 1:
            formats.setdefault(target, set()).add(internal)
    return picture, formats


def test_the_layer_arrays_fall_back_to_8_bit_texels_and_draw_as_bumpkit_render_does(own_page, module_renderer, own_site):
    """The coat (its normal too), sheen and specular textures, trilinear (mipmaps): packed
    into 8-bit arrays, the frame within MIN_PSNR of native's; the same factors without the
    textures would not pass (the layers' texels do show)."""
    path = _textured_layers(own_site, only=("coat", "sheen", "specular"))
    with without_float_targets(own_page):
        picture, formats = _frame(own_page, path.name)
    arrays = formats[GL["TEXTURE_2D_ARRAY"]]
    assert GL["RGBA16F"] not in arrays and arrays <= {GL["RGBA8"], GL["SRGB8_ALPHA8"]}, arrays
    want = native(module_renderer, path)[0]
    score = psnr(picture, want)
    print(f"{path.name} in 8 bits: {score:.2f} dB")
    assert score >= MIN_PSNR
    plain = native(module_renderer, _textured_layers(own_site, textures=False, only=("coat", "sheen", "specular")))[0]
    assert psnr(plain, want) < MIN_PSNR - 5


TRILINEAR, LINEAR = None, {"magFilter": 9729, "minFilter": 9729}
"""The specular-glossiness textures' samplers: the default (mipmaps), and linear without."""


@pytest.mark.parametrize("sampler", (TRILINEAR, LINEAR), ids=("mipmaps", "no-mipmaps"))
def test_the_specular_glossiness_base_colour_falls_back_where_it_needs_mipmaps(own_page, module_renderer, own_site, sampler):
    """The converted base colour (float texels): with mipmaps 8-bit sRGB texels, without them
    half floats still (filterable in every WebGL2); the frame within MIN_PSNR of native's
    either way, the specular layer (its texture) drawn as native draws it."""
    name = f"glossy_{'linear' if sampler else 'trilinear'}.glb"
    path = _specular_glossy(own_site, sampler=sampler, file_name=name)
    with without_float_targets(own_page):
        picture, formats = _frame(own_page, name)
    flat = formats[GL["TEXTURE_2D"]]
    assert (GL["RGBA16F"] in flat) == (sampler is LINEAR), flat
    want, defines = native(module_renderer, path)
    assert any("MATERIAL_SPECULAR_MAP" in d for d in defines)
    score = psnr(picture, want)
    print(f"{name} without float targets: {score:.2f} dB")
    assert score >= MIN_PSNR


def test_the_8_bit_layers_hold_their_textures_own_bytes(own_page):
    """eightBitLayers (gltf_layers.js) of packLayers of random 8-bit images (of one size, so
    no texel is resampled): each channel a texture gives is that texture's byte exactly (the
    colour kind sRGB-encoded, SRGB8_ALPHA8, the other RGBA8), each other channel its layer's
    fill, encoded alike and rounded."""
    from bumpkit.maps.color_space import srgb_encode
    from bumpkit.web.gltf_layer_data import packed_layout

    rng, kinds = np.random.default_rng(7), packed_layout()
    images = {f: rng.integers(0, 256, (3, 5, 4), dtype=np.uint8) for kind in kinds for f in kind["fields"]}
    asked = {f: {"width": 5, "height": 3, "texels": im.ravel().tolist()} for f, im in images.items()}
    own_page.visit(own_page.base + "index.html")
    made = own_page.evaluate("Promise.all([import('./gltf_layers.js'), import('./gltf_draw.js')]).then(async ([l, d]) => { "
                         "const data = await d.gltfData(), images = " + json.dumps(asked) + "; "
                         "return data.layers.packed.map(k => { const e = l.eightBitLayers(k, l.packLayers(k, images)); "
                         "return [k.sampler, e.format, Array.from(e.bytes)]; }); })")
    assert [sampler for sampler, _, _ in made] == [kind["sampler"] for kind in kinds]
    for kind, (sampler, format_, values) in zip(kinds, made):
        colour = bool(kind["colour_fields"])
        assert format_ == ("SRGB8_ALPHA8" if colour else "RGBA8"), sampler
        got = np.uint8(values).reshape(len(kind["layers"]), 3, 5, 4)
        for index, layer in enumerate(kind["layers"]):
            fill = np.float32(layer["fill"])
            if colour:
                fill[:3] = srgb_encode(fill[:3])
            want = np.broadcast_to(np.round(fill * 255).astype(np.uint8), (3, 5, 4)).copy()
            for field, read, into in layer["sources"]:
                for r, i in zip(read, into):
                    want[..., "rgba".index(i)] = images[field][..., "rgba".index(r)]
            np.testing.assert_array_equal(got[index], want, err_msg=f"{sampler} {layer['name']}")
