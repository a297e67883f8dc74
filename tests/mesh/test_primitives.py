"""Built-in shapes: counts, counter-clockwise winding, unit normals and upright UVs."""

import numpy as np
import pytest

from bumpkit.mesh import ggsample09_sphere as exported_sphere
from bumpkit.mesh.primitives import cube, cylinder, ggsample09_sphere, plane, torus
from bumpkit.mesh.sphere import ggsample09_sphere as original_sphere


def face_normals(mesh):
    p = mesh.positions[mesh.indices.astype(int)].astype(np.float64)
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def assert_ccw_and_unit(mesh):
    geometric = face_normals(mesh)
    area = np.linalg.norm(geometric, axis=1)
    vertex = mesh.normals[mesh.indices.astype(int)].mean(axis=1)
    # the sphere's pole triangles are degenerate: zero area at the north pole, slivers at
    # the south pole (ggsample09's 3.141593 > π leaves a ring of radius ~3e-7 there)
    solid = area > 1e-5 * np.median(area)
    assert solid.sum() > 0.8 * len(area)
    # every non-degenerate triangle faces the way its vertex normals point
    assert np.all(np.einsum("ij,ij->i", geometric[solid], vertex[solid]) > 0)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-6)


def test_sphere_is_the_foundation_one():
    assert ggsample09_sphere is original_sphere is exported_sphere
    a, b = ggsample09_sphere(), original_sphere()
    assert np.array_equal(a.indices, b.indices) and np.array_equal(a.positions, b.positions)


@pytest.mark.parametrize("mesh", [plane(), plane(segments=(5, 3)), cube(), cube(segments=3), torus(), torus(12, 6),
                                  cylinder(), cylinder(segments=7, stacks=4), cylinder(caps=False),
                                  ggsample09_sphere(16, 8)], ids=lambda m: m.name)
def test_winding_and_normals(mesh):
    assert_ccw_and_unit(mesh)


def test_plane_layout():
    m = plane(size=(4.0, 2.0), segments=(4, 2))
    assert m.vertex_count == 5 * 3 and m.triangle_count == 4 * 2 * 2
    # vertex (s, t): x = (s - 1/2) w, y = (1/2 - t) h; t = 0 is the top edge
    for (x, y, z), (s, t) in zip(m.positions, m.uvs):
        assert x == pytest.approx((s - 0.5) * 4.0) and y == pytest.approx((0.5 - t) * 2.0) and z == 0
    top = m.positions[:, 1] == 1.0
    np.testing.assert_allclose(m.uvs[top, 1], 0.0)
    np.testing.assert_allclose(m.normals, np.broadcast_to([0, 0, 1], m.normals.shape))
    # the sphere's quad order: (a, d, b), (a, c, d) with a top-left, d bottom-right
    assert m.indices[:2].tolist() == [[0, 6, 1], [0, 5, 6]]


def face_axes(mesh, triangle):
    """dP/ds and dP/dt of one triangle."""
    i = mesh.indices[triangle].astype(int)
    p, uv = mesh.positions[i].astype(np.float64), mesh.uvs[i].astype(np.float64)
    dp = np.stack([p[1] - p[0], p[2] - p[0]])
    duv = np.stack([uv[1] - uv[0], uv[2] - uv[0]])
    d_s, d_t = np.linalg.solve(duv, dp)
    return d_s / np.linalg.norm(d_s), d_t / np.linalg.norm(d_t)


def test_cube_faces_have_full_upright_uvs():
    m = cube(size=2.0, segments=2)
    assert m.vertex_count == 6 * 9 and m.triangle_count == 6 * 8
    expected_up = [(0, 1, 0)] * 4 + [(0, 0, -1), (0, 0, 1)]
    per_face = 8
    for face in range(6):
        uv = m.uvs[face * 9:(face + 1) * 9]
        assert uv.min() == 0.0 and uv.max() == 1.0
        n = m.normals[face * 9]
        d_s, d_t = face_axes(m, face * per_face)
        # s runs to the right (right x up = n) and t runs down the image
        np.testing.assert_allclose(-d_t, expected_up[face], atol=1e-6)
        np.testing.assert_allclose(np.cross(d_s, -d_t), n, atol=1e-6)
    np.testing.assert_allclose(np.abs(m.positions).max(axis=1), 1.0)


def test_torus_formula():
    m = torus(major_radius=2.0, minor_radius=0.5, segments=8, tube_segments=4)
    assert m.vertex_count == 9 * 5 and m.triangle_count == 8 * 4 * 2
    k = 1 * 9 + 3  # row j = 1 (t = 1/4, the outer equator), column i = 3
    s, t = m.uvs[k]
    assert (s, t) == (pytest.approx(3 / 8), pytest.approx(1 / 4))
    theta, phi = -2 * np.pi * s, np.pi / 2 - 2 * np.pi * t
    n = [np.cos(phi) * np.cos(theta), np.sin(phi), np.cos(phi) * np.sin(theta)]
    np.testing.assert_allclose(m.normals[k], n, atol=1e-6)
    np.testing.assert_allclose(m.positions[k], 2.0 * np.array([np.cos(theta), 0, np.sin(theta)]) + 0.5 * np.array(n),
                               atol=1e-6)
    # t = 0 is the top of the tube
    np.testing.assert_allclose(m.normals[m.uvs[:, 1] == 0], np.broadcast_to([0, 1, 0], (9, 3)), atol=1e-6)


def test_cylinder_caps_and_side():
    m = cylinder(radius=1.0, height=2.0, segments=6, stacks=2, caps=True)
    side = 7 * 3
    assert m.vertex_count == side + 2 * 7 and m.triangle_count == 6 * 2 * 2 + 2 * 6
    np.testing.assert_allclose(np.linalg.norm(m.positions[:side, [0, 2]], axis=1), 1.0, atol=1e-6)
    top = m.normals[:, 1] > 0.5
    assert top.sum() == 7 and np.allclose(m.positions[top, 1], 1.0)
    # the top cap reads upright seen from above: image up is -z
    cap_triangle = np.nonzero(m.normals[m.indices[:, 0].astype(int), 1] > 0.5)[0][0]
    d_s, d_t = face_axes(m, cap_triangle)
    np.testing.assert_allclose(-d_t, [0, 0, -1], atol=1e-6)
    np.testing.assert_allclose(d_s, [1, 0, 0], atol=1e-6)


@pytest.mark.parametrize("call", [lambda: plane(segments=(0, 1)), lambda: cube(segments=0),
                                  lambda: torus(segments=2), lambda: torus(minor_radius=2.0),
                                  lambda: cylinder(segments=2), lambda: plane(segments=(1.5, 1))])
def test_bad_resolution(call):
    with pytest.raises(ValueError):
        call()
