"""The glTF material extensions' textures packed into the two 2D texture arrays they have
(:data:`bumpkit.map_kinds.TEXTURE_UNITS`): each texture's channels, as its extension puts
them, into the layer and channels of the ``layer`` or ``layer_color`` array that the kind's
record declares (:attr:`bumpkit.map_kinds.MapKind.layers`, the one statement of the layout;
the shaders' layer indices and channels are generated from it too), every layer at the
largest of the kind's textures' sizes (nearest texel), the channels no texture gives the
layer's fill (white: the factors unchanged, each layer reads factor x texel; the coat
normal's flat (0.5, 0.5, 1)). The layout, as the records have it, is the table in
docs/reference/lighting.md#material-extensions (generated from them); colour channels
(the kind's ``colour_fields``, sRGB images) are decoded to linear as they are packed.

float32 in [0, 1], (layers, H, W, 4). The packed array is read with the sampler and texture
coordinates of the kind's first texture the material has (:func:`first_texture`).
"""

from __future__ import annotations

import numpy as np

from bumpkit.gl.textures import as_rgba
from bumpkit.map_kinds import CHANNELS, MATERIAL_KINDS
from bumpkit.mesh.model import unit_floats
from bumpkit.i18n import N_, Text

PACKED_KINDS = {kind.name: kind for kind in MATERIAL_KINDS if kind.layers}
"""The 2D-array kinds, by name: what the material extensions' textures are packed into."""


def first_texture(material, kind):
    """The kind's first texture the material has (whose sampler and coordinates the packed
    map is read with), or None."""
    return next((getattr(material, f) for f in kind.material_fields if getattr(material, f, None) is not None), None)


def packed_textures(kind_name: str) -> tuple[str, ...]:
    """The material fields packed into kind ``kind_name``, layer by layer."""
    return tuple(dict.fromkeys(f for layer in PACKED_KINDS[kind_name].layers for f, _, _ in layer.sources))


def layer_maps(material) -> dict[str, np.ndarray]:
    """The packed arrays (kind name -> (layers, H, W, 4) float32) of the layers' textures
    the material has; a kind without any is left out (its stand-in: the layers' fills)."""
    from bumpkit.maps.color_space import srgb_decode

    out = {}
    for name, kind in PACKED_KINDS.items():
        present = [getattr(material, f) for f in kind.material_fields if getattr(material, f) is not None]
        if not present:
            continue
        shape = (max(ref.image.shape[0] for ref in present), max(ref.image.shape[1] for ref in present))
        packed = np.empty((len(kind.layers), *shape, 4), np.float32)
        for index, layer in enumerate(kind.layers):
            packed[index] = layer.fill
            for field, read, into in layer.sources:
                ref = getattr(material, field)
                if ref is None:
                    continue
                image = as_rgba(unit_floats(ref.image))
                rows = np.arange(shape[0]) * image.shape[0] // shape[0]
                cols = np.arange(shape[1]) * image.shape[1] // shape[1]
                for source, target in zip(read, into):
                    channel = CHANNELS.index(source)
                    values = image[rows[:, None], cols[None, :], channel]
                    packed[index, ..., CHANNELS.index(target)] = (srgb_decode(values) if ref.srgb and channel < 3
                                                                  else values)
        out[name] = packed
    return out


def stacked_layers(pixels: np.ndarray, count: int, path) -> np.ndarray:
    """A 2D-array kind's map given as one image (``--map layer=FILE``): its ``count`` layers
    stacked top to bottom, layer 0 at the top, as (count, H / count, W, C); an image whose
    height is not a multiple of ``count`` is a one-line InputError naming the file."""
    from bumpkit.errors import InputError

    height = pixels.shape[0]
    if height % count:
        raise InputError(Text(N_("{path}: a map of {count} layers stacked top to bottom needs a height that is "
                                   "a multiple of {count}, not {height}"), path=path, count=count, height=height))
    return pixels.reshape(count, height // count, *pixels.shape[1:])
