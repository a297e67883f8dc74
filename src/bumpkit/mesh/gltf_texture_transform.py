"""``KHR_texture_transform`` read from a glTF texture reference: its texture coordinate set
and the 3 x 3 matrix that moves its UVs (:func:`texture_transform`)."""

from __future__ import annotations

import numpy as np

from bumpkit.i18n import N_


def texture_transform(doc, extension: dict, texcoord: int, where: str):
    """KHR_texture_transform: (texCoord, the 3 x 3 matrix T(offset) R(rotation) S(scale))
    with R = [[cos, sin], [-sin, cos]] (row-major): the UVs turn counter-clockwise in the
    image, whose v runs down. This is the Khronos sample viewer's matrix and what the
    TextureTransformTest model checks (its green marker); the extension's README prints
    the transposed GLSL mat3, which the model shows as "rotated the wrong way"."""
    try:
        offset = [float(v) for v in extension.get("offset", (0.0, 0.0))]
        rotation = float(extension.get("rotation", 0.0))
        scale = [float(v) for v in extension.get("scale", (1.0, 1.0))]
        texcoord = int(extension.get("texCoord", texcoord))
    except (TypeError, ValueError):
        raise doc.error(N_("{where}: KHR_texture_transform holds a value that is not a number"), where=where) from None
    if len(offset) != 2 or len(scale) != 2 or not np.all(np.isfinite([*offset, rotation, *scale])):
        raise doc.error(N_("{where}: KHR_texture_transform needs offset and scale of 2 finite numbers"), where=where)
    c, s = np.cos(rotation), np.sin(rotation)
    translation = np.array([[1.0, 0.0, offset[0]], [0.0, 1.0, offset[1]], [0.0, 0.0, 1.0]])
    turn = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    stretch = np.diag([scale[0], scale[1], 1.0])
    return texcoord, tuple(map(float, (translation @ turn @ stretch).ravel()))
