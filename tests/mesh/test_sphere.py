"""The ggsample09 sphere against the formulas of techniques.md §10."""

import numpy as np

from bumpkit.mesh import ggsample09_sphere


def test_counts_and_index_order():
    m = ggsample09_sphere()
    assert m.vertex_count == 65 * 33
    assert m.triangle_count == 64 * 32 * 2
    # quad (j, i) = (0, 0): k = 0 -> (0, 66, 1), (0, 65, 66); quad (1, 3): k = 68
    assert m.indices[:2].tolist() == [[0, 66, 1], [0, 65, 66]]
    q = (1 * 64 + 3) * 2
    assert m.indices[q:q + 2].tolist() == [[68, 134, 69], [68, 133, 134]]


def test_vertex_formula():
    m = ggsample09_sphere()
    j, i = 7, 13
    k = 65 * j + i
    t, s = j / 32, i / 64
    phi, theta = np.pi * t, -2 * np.pi * s
    expected = [np.sin(phi) * np.cos(theta), np.cos(phi), np.sin(phi) * np.sin(theta)]
    np.testing.assert_allclose(m.positions[k], expected, atol=1e-6)
    np.testing.assert_allclose(m.normals[k], expected, atol=1e-6)
    np.testing.assert_allclose(m.uvs[k], [s, t], atol=1e-7)
    # t = 0 is the north pole
    np.testing.assert_allclose(m.positions[:65, 1], 1.0)


def test_unit_normals_and_counter_clockwise_from_outside():
    m = ggsample09_sphere()
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-6)
    p = m.positions.astype(np.float64)[m.indices]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    area2 = np.linalg.norm(cross, axis=1)
    live = area2 > 1e-9  # the pole quads have one degenerate triangle each
    assert live.sum() == 64 * 32 * 2 - 2 * 64
    outward = np.einsum("ij,ij->i", cross[live], p[live].mean(axis=1))
    assert (outward > 0).all()
