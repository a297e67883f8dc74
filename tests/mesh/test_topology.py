"""Welding, edge neighbours and connected components on small graphs with known answers."""

import numpy as np

from bumpkit.mesh.topology import connected_components, pair_edges, sort_with_order, weld


def test_weld_merges_exact_duplicates_only():
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, -0.0, 0], [0, 0, 1e-7]], np.float32)
    uvs = np.array([[0, 0], [1, 0], [0, 0], [0, 0], [0, 0]], np.float32)
    ids, count = weld(positions, uvs)
    assert count == 3
    assert ids[0] == ids[2] == ids[3]  # -0.0 equals 0.0
    assert len({ids[0], ids[1], ids[4]}) == 3


def test_weld_with_an_attribute_that_differs():
    positions = np.zeros((3, 3), np.float32)
    normals = np.array([[0, 0, 1], [0, 0, 1], [0, 1, 0]], np.float32)
    ids, count = weld(positions, normals)
    assert count == 2 and ids[0] == ids[1] != ids[2]


def test_pair_edges_two_triangles():
    tri = np.array([[0, 1, 2], [2, 1, 3]])
    partner = pair_edges(tri)
    # edge 0 -> 1 -> ... : triangle 0's edge 1 (1 -> 2) meets triangle 1's edge 0 (2 -> 1)
    assert partner.tolist() == [[-1, 3, -1], [1, -1, -1]]


def test_pair_edges_ignores_inconsistent_winding_and_inactive():
    tri = np.array([[0, 1, 2], [1, 2, 3]])  # both walk 1 -> 2
    assert (pair_edges(tri) == -1).all()
    tri = np.array([[0, 1, 2], [2, 1, 3]])
    assert (pair_edges(tri, active=np.array([True, False])) == -1).all()


def test_pair_edges_non_manifold_pairs_kth_with_kth():
    # four triangles on the edge (0, 1): two walk 0 -> 1, two walk 1 -> 0, in this order
    tri = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [1, 0, 5]])
    partner = pair_edges(tri)
    assert partner[0, 0] == 3 * 1 + 0 and partner[1, 0] == 0
    assert partner[2, 0] == 3 * 3 + 0 and partner[3, 0] == 3 * 2 + 0


def test_connected_components():
    labels = connected_components(7, np.array([0, 1, 5, 3]), np.array([1, 2, 4, 5]))
    assert labels.tolist() == [0, 0, 0, 3, 3, 3, 6]


def test_connected_components_long_chain_reversed():
    n = 1000
    a = np.arange(n - 1)[::-1]
    labels = connected_components(n, a + 1, a)
    assert (labels == 0).all()


def test_sort_with_order_is_stable_on_both_paths():
    keys = np.array([5, 1, 5, 0, 1], np.int64)
    for k in (keys, keys << 58):  # the second leaves no room for packing
        sorted_keys, order = sort_with_order(k)
        assert order.tolist() == [3, 1, 4, 0, 2]
        np.testing.assert_array_equal(sorted_keys, k[order])
