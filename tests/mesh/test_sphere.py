"""The ggsample09 sphere against the formulas of docs/lecture/10-ggsample09.md, and against the
original's own float32 numbers to the bit."""

import math
from fractions import Fraction

import numpy as np
import pytest

from bumpkit.mesh import ggsample09_sphere
from bumpkit.mesh.sphere import PI

F32 = np.float32


def c_float_literal(text: str) -> np.float32:
    """The float a C compiler makes of the decimal literal ``text`` + ``f``: the nearest
    float32 to the exact decimal value, ties to even (no detour through a double)."""
    exact = Fraction(text)
    guess = F32(float(text))
    candidates = (np.nextafter(guess, F32(-np.inf)), guess, np.nextafter(guess, F32(np.inf)))
    return min(candidates, key=lambda c: (abs(Fraction(float(c)) - exact), int(np.array(c).view(np.uint32)) & 1))


def original_make_sphere(radius: float, slices: int, stacks: int):
    """ggsample09.cpp's makeSphere, statement by statement: float32 where it writes float,
    and for ``cos(ph)`` / ``sin(ph)`` of a float the C library's *double* functions (g++
    with libstdc++ has no float overload of the unqualified call; math.cos is that C
    function), so ``y``, ``r``, ``x``, ``z`` are doubles until stored in the GLfloat arrays."""
    pi = c_float_literal("3.141593")
    pv, nv, tv, faces = [], [], [], []
    for j in range(stacks + 1):
        t = F32(j) / F32(stacks)
        ph = pi * t
        y = math.cos(float(ph))
        r = math.sin(float(ph))
        for i in range(slices + 1):
            s = F32(i) / F32(slices)
            th = F32(-2.0) * pi * s
            x = r * math.cos(float(th))
            z = r * math.sin(float(th))
            radius_d = float(F32(radius))
            pv.append((F32(x * radius_d), F32(y * radius_d), F32(z * radius_d)))
            nv.append((F32(x), F32(y), F32(z)))
            tv.append((s, t))
    for j in range(stacks):
        for i in range(slices):
            count = (slices + 1) * j + i
            faces.append((count, count + slices + 2, count + 1))
            faces.append((count, count + slices + 1, count + slices + 2))
    return (np.array(pv, F32), np.array(nv, F32), np.array(tv, F32), np.array(faces, np.uint32))


def bits(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=F32).view(np.uint32)


def test_pi_is_the_c_literal():
    assert bits(F32(PI)) == bits(c_float_literal("3.141593"))
    assert F32(PI) != F32(np.pi)  # the original's own π, not the true one


@pytest.mark.parametrize("slices, stacks, radius", [(64, 32, 1.0), (16, 8, 1.0), (12, 6, 2.5), (256, 128, 1.0)])
def test_vertex_data_is_the_originals_to_the_bit(slices, stacks, radius):
    mesh = ggsample09_sphere(slices, stacks, radius)
    pv, nv, tv, faces = original_make_sphere(radius, slices, stacks)
    assert np.array_equal(bits(mesh.positions), bits(pv))
    assert np.array_equal(bits(mesh.normals), bits(nv))
    assert np.array_equal(bits(mesh.uvs), bits(tv))
    assert mesh.indices.dtype == np.uint32 and np.array_equal(mesh.indices, faces)


# pv of three vertices as the original program built with g++ 12 (glibc 2.36, x86-64)
# stores them: each differs in two or more components both from a float-only build
# (cosf / sinf) and from a float64 evaluation with the true π.
ORIGINAL_VERTICES = {
    76: (0x3D3D4169, 0x3F7EC46D, 0xBDB1093F),    # j = 1, i = 11
    1177: (0x3F421697, 0xBE47C5D2, 0xBF1F48BC),  # j = 18, i = 7
    2136: (0xB477652A, 0xBF800000, 0xB477651F),  # j = 32, i = 56: the south pole's ring
}


def test_known_vertices_of_the_compiled_original():
    mesh = ggsample09_sphere()
    for k, expected in ORIGINAL_VERTICES.items():
        assert bits(mesh.positions[k]).tolist() == list(expected), k
        assert bits(mesh.normals[k]).tolist() == list(expected), k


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
    # each pole quad has a triangle with two corners on the pole row: zero area at the
    # north pole; a sliver at the south pole, where 3.141593 > π leaves a ring of radius
    # ~3e-7 turned half round (sin φ < 0), so it faces inwards
    row = np.asarray(m.indices, np.int64) // 65
    pole = ((row == 0) | (row == 32)).sum(axis=1) == 2
    assert pole.sum() == 2 * 64
    assert area2[pole].max() < 1e-6 * np.median(area2)
    assert (area2[~pole] > 1e-4 * np.median(area2)).all()
    outward = np.einsum("ij,ij->i", cross[~pole], p[~pole].mean(axis=1))
    assert (outward > 0).all()
