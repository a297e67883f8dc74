r"""The normalisation cube map of Dot3 bump mapping (``docs/lecture/05-bump-mapping.md#56-dot3-bump-mapping``).

Fixed-function Dot3 hardware interpolates the tangent-space light vector per pixel, which
shortens it; looking it up in a cube map whose texels hold the unit vector pointing at
them renormalises it for free. Each texel stores
:math:`\operatorname{normalize}(\mathbf{r})` for the direction :math:`\mathbf{r}` through
its centre, encoded like a normal map, :math:`0.5\,\hat{\mathbf{r}} + 0.5`.

Faces come in the OpenGL order (``GL_TEXTURE_CUBE_MAP_POSITIVE_X + i``): +X, -X, +Y, -Y,
+Z, -Z. Within a face, row :math:`j` and column :math:`i` of an :math:`N \times N` face
are the texture coordinates :math:`s_c = 2 (i + 0.5)/N - 1` and
:math:`t_c = 2 (j + 0.5)/N - 1`, and the direction is the one the OpenGL specification's
cube-map selection (table "Selection of cube map images") sends to that point:

======  ====================  ======================
face    direction at (s, t)   (s, t) from r
======  ====================  ======================
 +X     ( 1, -t, -s)          (-r_z, -r_y) / |r_x|
 -X     (-1, -t,  s)          ( r_z, -r_y) / |r_x|
 +Y     ( s,  1,  t)          ( r_x,  r_z) / |r_y|
 -Y     ( s, -1, -t)          ( r_x, -r_z) / |r_y|
 +Z     ( s, -t,  1)          ( r_x, -r_y) / |r_z|
 -Z     (-s, -t, -1)          (-r_x, -r_y) / |r_z|
======  ====================  ======================

Row 0 is the first row uploaded (:math:`t_c = -1`), as for every map in bumpkit, so the
arrays go to ``glTexImage2D`` (or moderngl's ``texture_cube``, faces concatenated) as
they are.

The horizontal cross lays the faces out unrotated, each as uploaded; their shared edges
then meet across the layout's seams::

            +Y
        -X  +Z  +X  -Z
            -Y
"""

from __future__ import annotations

import numpy as np

from bumpkit.maps.unorm import encode_map

__all__ = [
    "CROSS_LAYOUT",
    "FACE_NAMES",
    "MAX_CUBE_SIZE",
    "cross_image",
    "cube_face_directions",
    "normalization_cube_map",
]

#: Face names in the OpenGL order, as used in file names.
FACE_NAMES = ("posx", "negx", "posy", "negy", "posz", "negz")

#: (row, column) of each face, in face order, on a 3 x 4 grid of face-sized cells.
CROSS_LAYOUT = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))

#: Largest face size accepted (the usual GL_MAX_CUBE_MAP_TEXTURE_SIZE).
MAX_CUBE_SIZE = 16384


def _face_direction(face: int, s: np.ndarray, t: np.ndarray) -> tuple:
    one = np.ones_like(s)
    return (
        (one, -t, -s),
        (-one, -t, s),
        (s, one, t),
        (s, -one, -t),
        (s, -t, one),
        (-s, -t, -one),
    )[face]


def cube_face_directions(size: int) -> np.ndarray:
    r"""Unit directions through every texel centre, ``(6, N, N, 3)`` float32, GL face order.

    ``[f, j, i]`` is face ``f``, row ``j`` (:math:`t_c`), column ``i`` (:math:`s_c`), as
    in the module table.
    """
    if not isinstance(size, (int, np.integer)) or not 1 <= size <= MAX_CUBE_SIZE:
        raise ValueError(f"cube map size must be an integer in 1..{MAX_CUBE_SIZE}, got {size!r}")
    centres = (2.0 * (np.arange(size, dtype=np.float64) + 0.5) / size - 1.0)
    s = np.broadcast_to(centres[np.newaxis, :], (size, size))
    t = np.broadcast_to(centres[:, np.newaxis], (size, size))
    out = np.empty((6, size, size, 3), dtype=np.float32)
    for face in range(6):
        x, y, z = _face_direction(face, s, t)
        length = np.sqrt(x * x + y * y + z * z)
        out[face, ..., 0] = x / length
        out[face, ..., 1] = y / length
        out[face, ..., 2] = z / length
    return out


def normalization_cube_map(size: int, *, bits: int | None = 8) -> np.ndarray:
    r"""The normalisation cube map, ready for upload.

    Parameters
    ----------
    size : int
        Face size :math:`N` in texels (1..16384).
    bits : {8, 16, None}, keyword-only
        8 or 16: unsigned samples :math:`\operatorname{round}((0.5\,\hat r + 0.5)(2^b - 1))`
        (uint8 / uint16, for ``RGB8`` / ``RGB16``); None: the signed float32 unit
        vectors themselves (for ``RGB16F`` / ``RGB32F``).

    Returns
    -------
    (6, N, N, 3) ndarray
        Faces in the OpenGL order, row 0 first; ``faces.tobytes()`` is what moderngl's
        ``ctx.texture_cube((N, N), 3, data)`` expects.
    """
    directions = cube_face_directions(size)
    if bits is None:
        return directions
    return encode_map(directions.reshape(6 * size, size, 3), bits=bits, signed=3).reshape(directions.shape)


def cross_image(faces: np.ndarray) -> np.ndarray:
    """Lay six faces out as a horizontal cross (see module), ``(3 N, 4 N, C + 1)``.

    The added last channel is opaque (the dtype's maximum, or 1.0) on faces and 0 in the
    empty cells, so a viewer shows the cross alone.
    """
    faces = np.asarray(faces)
    if faces.ndim != 4 or faces.shape[0] != 6 or faces.shape[1] != faces.shape[2]:
        raise ValueError(f"faces must have shape (6, N, N, C), got {faces.shape}")
    size, channels = faces.shape[1], faces.shape[3]
    opaque = np.iinfo(faces.dtype).max if faces.dtype.kind == "u" else 1.0
    out = np.zeros((3 * size, 4 * size, channels + 1), dtype=faces.dtype)
    for face, (row, col) in enumerate(CROSS_LAYOUT):
        cell = out[row * size : (row + 1) * size, col * size : (col + 1) * size]
        cell[..., :channels] = faces[face]
        cell[..., channels] = opaque
    return out
