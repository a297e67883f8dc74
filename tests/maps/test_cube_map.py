"""The normalisation cube map: every texel points at itself under OpenGL's face selection."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps import FACE_NAMES, cross_image, cube_face_directions, decode_map, normalization_cube_map


def gl_lookup(r: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face index, column and row OpenGL samples for directions r (the specification's
    table "Selection of cube map images", then s = (sc / |ma| + 1) / 2, t likewise)."""
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    face = np.where((ax >= ay) & (ax >= az), np.where(x > 0, 0, 1), np.where(ay >= az, np.where(y > 0, 2, 3), np.where(z > 0, 4, 5)))
    sc = np.choose(face, [-z, z, x, x, x, -x])
    tc = np.choose(face, [-y, -y, z, -z, -y, -y])
    ma = np.choose(face, [ax, ax, ay, ay, az, az])
    s = (sc / ma + 1) / 2
    t = (tc / ma + 1) / 2
    return face, np.floor(s * size).astype(int), np.floor(t * size).astype(int)


@pytest.mark.parametrize("size", [1, 2, 5, 16])
def test_every_texel_holds_the_unit_vector_pointing_at_it(size):
    directions = cube_face_directions(size)
    assert directions.shape == (6, size, size, 3) and directions.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(directions, axis=-1), 1.0, atol=1e-6)
    face, col, row = gl_lookup(directions.astype(np.float64), size)
    f, j, i = np.meshgrid(np.arange(6), np.arange(size), np.arange(size), indexing="ij")
    assert np.array_equal(face, f) and np.array_equal(row, j) and np.array_equal(col, i)


def test_face_centres_and_corners_by_hand():
    d = cube_face_directions(2)
    # Face +X = (1, -t, -s): row 0 has t = -0.5, so y = +0.5; column 0 has s = -0.5, so z = +0.5.
    np.testing.assert_allclose(d[0, 0, 0], np.array([1, 0.5, 0.5]) / np.sqrt(1.5), atol=1e-7)
    centres = cube_face_directions(1)[:, 0, 0]
    np.testing.assert_allclose(centres, [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], atol=1e-7)
    assert FACE_NAMES == ("posx", "negx", "posy", "negy", "posz", "negz")


def test_encoded_faces_are_ready_for_upload():
    faces = normalization_cube_map(8)
    assert faces.dtype == np.uint8 and faces.shape == (6, 8, 8, 3)
    np.testing.assert_allclose(decode_map(faces.reshape(48, 8, 3)).reshape(faces.shape), cube_face_directions(8), atol=1 / 255)
    faces16 = normalization_cube_map(8, bits=16)
    assert faces16.dtype == np.uint16
    np.testing.assert_allclose(decode_map(faces16.reshape(48, 8, 3)).reshape(faces.shape), cube_face_directions(8), atol=1 / 65535)
    assert np.array_equal(normalization_cube_map(4, bits=None), cube_face_directions(4))


def test_cross_layout_joins_neighbouring_faces():
    size = 16
    cross = cross_image(cube_face_directions(size))
    assert cross.shape == (3 * size, 4 * size, 4)
    assert cross[..., 3].sum() == 6 * size * size
    # Across every seam inside the cross, neighbouring texels point almost the same way.
    inside = cross[..., 3] > 0
    for axis in (0, 1):
        a = cross[..., :3]
        b = np.roll(a, -1, axis=axis)
        both = inside & np.roll(inside, -1, axis=axis)
        if axis == 0:
            both[-1] = False
        else:
            both[:, -1] = False
        step = np.linalg.norm(a - b, axis=-1)[both]
        assert step.max() < 2.5 * (2.0 / size)
    encoded = cross_image(normalization_cube_map(4))
    assert encoded.dtype == np.uint8 and set(np.unique(encoded[..., 3])) == {0, 255}


@pytest.mark.parametrize("size", [0, -3, 2.5, 20000])
def test_bad_size(size):
    with pytest.raises(ValueError, match="size"):
        normalization_cube_map(size)
