"""MikkTSpace-compatible tangents: hand-computed cases, the reference's results, degenerate input."""

from pathlib import Path

import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.mesh import Mesh, ensure_tangents, generate_tangents
from bumpkit.mesh.primitives import ggsample09_sphere, plane, torus
from bumpkit.mesh.tangents import corner_tangents, fallback_tangents, split_vertices

DATA = Path(__file__).parent / "data"


def angle_deg(a, b):
    a = np.asarray(a, np.float64)[..., :3]
    b = np.asarray(b, np.float64)[..., :3]
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...k,...k->...", a, b)))


def quad(uvs):
    """The quad (0,0)-(2,0)-(2,1)-(0,1) in z = 0, facing +z, with the given UVs."""
    positions = np.array([[0, 0, 0], [2, 0, 0], [2, 1, 0], [0, 1, 0]], np.float32)
    normals = np.tile(np.array([0, 0, 1], np.float32), (4, 1))
    return Mesh(positions, normals, np.asarray(uvs, np.float32), np.array([[0, 1, 2], [0, 2, 3]], np.uint32))


def test_single_quad_by_hand():
    # s = x / 2 and t = 1 - y (t grows down the image): dP/ds = (2, 0, 0), so t = (1, 0, 0);
    # the image's up (towards t = 0) is +y = cross(n, t), so w = +1
    m = generate_tangents(quad([[0, 1], [1, 1], [1, 0], [0, 0]]))
    assert m.vertex_count == 4
    np.testing.assert_allclose(m.tangents, np.tile([1, 0, 0, 1], (4, 1)), atol=1e-7)


def test_rotated_uvs_follow_ds():
    # s = y, t = x / 2: dP/ds = +y; the image's up (-dP/dt) is -x = cross(z, y), w = +1
    m = generate_tangents(quad([[0, 0], [0, 1], [1, 1], [1, 0]]))
    np.testing.assert_allclose(m.tangents, np.tile([0, 1, 0, 1], (4, 1)), atol=1e-7)


def test_mirrored_quad_gets_negative_w():
    # s = 1 - x / 2: dP/ds = -x; w = -1 keeps the bitangent w cross(n, t) = +y pointing up the image
    m = generate_tangents(quad([[1, 1], [0, 1], [0, 0], [1, 0]]))
    np.testing.assert_allclose(m.tangents, np.tile([-1, 0, 0, -1], (4, 1)), atol=1e-7)
    bitangent = m.tangents[:, 3:] * np.cross(m.normals, m.tangents[:, :3])
    np.testing.assert_allclose(bitangent, np.tile([0, 1, 0], (4, 1)), atol=1e-7)


def test_mirror_seam_splits_shared_vertices():
    # two quads side by side sharing the edge x = 1, the right one's UVs mirrored, so the
    # shared vertices (same position, normal and uv) need two tangents each
    positions = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], np.float32)
    uvs = np.array([[0, 1], [1, 1], [0, 1], [0, 0], [1, 0], [0, 0]], np.float32)
    normals = np.tile(np.array([0, 0, 1], np.float32), (6, 1))
    indices = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]], np.uint32)
    m = generate_tangents(Mesh(positions, normals, uvs, indices))
    assert m.vertex_count == 8  # vertices 1 and 4 split
    np.testing.assert_array_equal(m.positions[6:], positions[[1, 4]])
    left = m.indices[:2].reshape(-1)
    right = m.indices[2:].reshape(-1)
    np.testing.assert_allclose(m.tangents[left], np.tile([1, 0, 0, 1], (6, 1)), atol=1e-7)
    np.testing.assert_allclose(m.tangents[right], np.tile([-1, 0, 0, -1], (6, 1)), atol=1e-7)
    # the original vertices keep their index and order; the left side keeps 1 and 4
    assert set(left.tolist()) == {0, 1, 3, 4} and set(right.tolist()) == {2, 5, 6, 7}


def test_uv_sphere_tangents_follow_ds_and_the_lecture_frame():
    m = ggsample09_sphere()
    g = generate_tangents(m)
    assert g.vertex_count == m.vertex_count  # no mirroring, no split
    theta = -2 * np.pi * g.uvs[:, 0].astype(np.float64)
    ds = np.stack([np.sin(theta), np.zeros_like(theta), -np.cos(theta)], axis=1)  # dP/ds / |dP/ds|
    lecture = np.stack([g.normals[:, 2], np.zeros(len(g.normals)), -g.normals[:, 0]], axis=1)  # (n.z, 0, -n.x)
    body = np.abs(g.normals[:, 1]) < 0.999  # the frame is undefined at the poles
    seam = (g.uvs[:, 0] == 0) | (g.uvs[:, 0] == 1)
    inside = body & ~seam
    assert angle_deg(g.tangents[inside], ds[inside]).max() < 0.05
    assert angle_deg(g.tangents[inside], lecture[inside]).max() < 0.05
    # on the seam only one side's triangles meet at a vertex: their tangents are chords,
    # half a slice (360° / 64 / 2) off dP/ds
    assert angle_deg(g.tangents[body & seam], ds[body & seam]).max() < 360 / 64 / 2 + 0.01
    assert np.all(g.tangents[body, 3] == 1.0)


@pytest.mark.parametrize("case", ["mirrored", "uv_degenerate", "position_degenerate"])
def test_matches_the_reference_implementation(case):
    """Fixture: corner tangents from the ``mikktspace`` npm package 1.1.1 (the Rust port of
    Mikkelsen's reference code, as WebAssembly), fed these glTF-orientation UVs, with w
    negated as glTF pipelines store it: a jittered 8 x 6 grid with noisy normals whose
    right half has mirrored UVs, plus collapsed UVs or positions."""
    data = np.load(DATA / "mikktspace_reference.npz")
    positions, uvs, reference = (data[f"{case}_{k}"] for k in ("positions", "uvs", "reference"))
    result = corner_tangents(positions, data["normals"], uvs, data["indices"]).tangents
    assert angle_deg(result, reference).max() < 1e-3
    np.testing.assert_array_equal(result[..., 3], reference[..., 3])
    assert (reference[..., 3] < 0).any() and (reference[..., 3] > 0).any()


def test_reference_fixture_has_degenerate_triangles():
    data = np.load(DATA / "mikktspace_reference.npz")
    tri = data["indices"]
    uv = data["uv_degenerate_uvs"][tri].astype(np.float64)
    d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    uv_area = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    assert np.sum(uv_area == 0) >= 2
    p = data["position_degenerate_positions"][tri]
    assert np.sum(np.all(p[:, 0] == p[:, 1], axis=1) | np.all(p[:, 1] == p[:, 2], axis=1)
                  | np.all(p[:, 0] == p[:, 2], axis=1)) >= 2


def test_welding_makes_unindexed_input_equal_to_indexed():
    m = torus(10, 6)
    flat = m.indices.reshape(-1).astype(int)
    indexed = corner_tangents(m.positions, m.normals, m.uvs, m.indices).tangents
    unindexed = corner_tangents(m.positions[flat], m.normals[flat], m.uvs[flat],
                                np.arange(len(flat)).reshape(-1, 3)).tangents
    assert angle_deg(indexed, unindexed).max() < 1e-4
    np.testing.assert_array_equal(indexed[..., 3], unindexed[..., 3])


def check_frames(tangents, normals):
    assert np.all(np.isfinite(tangents))
    np.testing.assert_allclose(np.linalg.norm(tangents[:, :3], axis=1), 1.0, atol=1e-5)
    assert np.abs(np.einsum("ij,ij->i", tangents[:, :3], normals)).max() < 1e-4
    assert set(np.unique(tangents[:, 3]).tolist()) <= {-1.0, 1.0}


@pytest.mark.parametrize("damage", ["zero_uv", "collapsed_triangle", "all_one_point", "uv_line", "zero_normal"])
def test_degenerate_input_gives_unit_orthogonal_frames(damage):
    m = plane(segments=(4, 4))
    positions, uvs, normals = m.positions.copy(), m.uvs.copy(), m.normals.copy()
    if damage == "zero_uv":
        uvs[:] = 0
    elif damage == "collapsed_triangle":
        positions[6] = positions[7]
    elif damage == "all_one_point":
        positions[:] = 0.25
    elif damage == "uv_line":
        uvs[:, 1] = uvs[:, 0]
    elif damage == "zero_normal":
        normals[12] = 0
    g = generate_tangents(Mesh(positions, normals, uvs, m.indices))
    good = np.linalg.norm(g.normals, axis=1) > 0
    check_frames(g.tangents[good], g.normals[good])
    assert np.all(np.isfinite(g.tangents))


def test_fallback_tangents():
    n = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0], [0.6, 0, 0.8], [0, 0, 0]], np.float32)
    t = fallback_tangents(n)
    np.testing.assert_allclose(t[0], [1, 0, 0])
    np.testing.assert_allclose(t[2], [1, 0, 0])
    np.testing.assert_allclose(t[3], [0.8, 0, -0.6], atol=1e-6)
    np.testing.assert_allclose(t[4], [1, 0, 0])
    assert abs(np.dot(t[1], n[1])) < 1e-6 and np.linalg.norm(t[1]) == pytest.approx(1.0)


def test_split_keeps_unused_vertices_and_order():
    m = plane(segments=(2, 1))
    extra = Mesh(np.vstack([m.positions, [[9, 9, 9]]]), np.vstack([m.normals, [[0, 1, 0]]]),
                 np.vstack([m.uvs, [[0, 0]]]), m.indices)
    corners = corner_tangents(extra.positions, extra.normals, extra.uvs, extra.indices)
    split = split_vertices(extra.indices, corners, extra.vertex_count, extra.normals)
    assert split.added == 0
    np.testing.assert_array_equal(split.source, np.arange(extra.vertex_count))
    np.testing.assert_array_equal(split.indices, extra.indices)
    np.testing.assert_allclose(split.tangents[-1], [1, 0, 0, 1])  # the unused vertex: orthogonal to (0, 1, 0)


def test_ensure_tangents_keeps_supplied_ones():
    m = quad([[0, 1], [1, 1], [1, 0], [0, 0]])
    supplied = np.tile(np.array([0, 1, 0, -1], np.float32), (4, 1))
    with_supplied = Mesh(m.positions, m.normals, m.uvs, m.indices, tangents=supplied)
    assert ensure_tangents(with_supplied) is with_supplied
    generated = ensure_tangents(m)
    np.testing.assert_allclose(generated.tangents, np.tile([1, 0, 0, 1], (4, 1)), atol=1e-7)


def test_ensure_tangents_without_uvs_says_which_mesh():
    m = quad(np.zeros((4, 2)))
    bare = Mesh(m.positions, m.normals, m.uvs, m.indices, name="BackPlane", has_uvs=False)
    with pytest.raises(InputError, match=r"^scene\.glb: mesh 'BackPlane' has no TEXCOORD_0"):
        ensure_tangents(bare, source="scene.glb")
    with pytest.raises(InputError, match=r"^model\.obj: mesh 'BackPlane' has no texture coordinates \(no vt"):
        ensure_tangents(bare, source="model.obj")
