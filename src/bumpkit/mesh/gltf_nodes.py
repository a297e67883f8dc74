"""A glTF node's transform: its local matrix (``matrix``, or T · R · S, posed by an
animation where it moves the node) and a mesh moved into world space by it.

World space: positions by the node's world matrix ``M``, normals by ``(M⁻¹)ᵀ``, tangents'
xyz by ``M`` (renormalised). Where ``det M < 0`` (a mirroring node) the triangle winding
is reversed, so that front faces stay counter-clockwise, and the tangents' w is negated,
because ``cross(M n, M t) = det(M) M⁻ᵀ cross(n, t)``: the bitangent ``w · cross(n, t)``
must keep following the texture's up direction.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from bumpkit.i18n import N_, Text
from bumpkit.mesh.mesh import Mesh

if TYPE_CHECKING:
    from bumpkit.mesh.gltf_document import GltfDocument


def node_numbers(doc: GltfDocument, index: int, name: str, value, count: int) -> list[float]:
    """A node's ``matrix``/``translation``/``rotation``/``scale``: ``count`` finite numbers."""
    try:
        numbers = [float(c) for c in value]
    except (TypeError, ValueError):
        raise doc.error(Text(N_("node {index}: {name} must be a list of {count} numbers"),
                             index=index, name=name, count=count)) from None
    if len(numbers) != count:
        raise doc.error(Text(N_("node {index}: {name} has {found} numbers, expected {count}"),
                             index=index, name=name, found=len(numbers), count=count))
    if not all(np.isfinite(numbers)):
        raise doc.error(Text(N_("node {index}: {name} holds NaN or infinite values"), index=index, name=name))
    return numbers


def local_matrix(node, doc: GltfDocument, index: int, posed: dict | None = None) -> np.ndarray:
    """A node's local matrix: ``matrix`` (column-major), or T · R · S, each of T, R, S the
    animation's (``posed``: path -> value) where it moves it, else the node's. T · R · S is
    written out, not multiplied (a pose asks for it every frame): the rotation's columns
    times the scale, the translation as the last column."""
    posed = {path: value for path, value in (posed or {}).items() if path != "weights"}
    if node.matrix is not None and not posed:
        return np.asarray(node_numbers(doc, index, "matrix", node.matrix, 16), dtype=np.float64).reshape(4, 4).T
    scale = posed.get("scale", node.scale)
    rotation = posed.get("rotation", node.rotation)
    translation = posed.get("translation", node.translation)
    out = np.eye(4)
    if rotation is not None:
        out[:3, :3] = rotation_matrix(doc, index, rotation)
    if scale is not None:
        out[:3, :3] *= node_numbers(doc, index, "scale", scale, 3)  # R · S: column j times s_j
    if translation is not None:
        out[:3, 3] = node_numbers(doc, index, "translation", translation, 3)
    return out


def rotation_matrix(doc: GltfDocument, index: int, rotation) -> np.ndarray:
    """Node ``index``'s unit quaternion ``rotation`` (x, y, z, w; normalised here) as a 3×3 matrix."""
    x, y, z, w = node_numbers(doc, index, "rotation", rotation, 4)
    norm = np.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def node_path(doc: GltfDocument, index: int) -> list[int]:
    """Node ``index`` and its ancestors, leaf first, up to its root."""
    parents = {child: parent for parent, node in enumerate(doc.gltf.nodes or []) for child in (node.children or [])}
    path = [index]
    while path[-1] in parents and len(path) <= len(doc.gltf.nodes):  # a cycle is refused before this
        path.append(parents[path[-1]])
    return path


def world_orientation(doc: GltfDocument, index: int, pose: dict | None = None) -> np.ndarray | None:
    """Node ``index``'s orientation in world space without its scales' sizes: the product,
    root first, of each node's ``R · sign(S)`` on its path (``R`` its rotation, posed by
    ``pose``, node -> {path: value}, where a track moves it; ``sign(S)`` the signs of its
    scale, 0 counting as +1, so a mirror stays a mirror). A node given by ``matrix`` adds
    the orthogonal factor ``U Vᵀ`` of its 3×3's polar decomposition (SVD ``U Σ Vᵀ``); where
    that 3×3 is singular the node holds no orientation apart from its scale: None.

    It is what a light needs where the world matrix flattens its axis to nothing (a scale
    of 0, used to hide things): the Khronos Sample Viewer, too, points a light by the node's
    world rotation, not by its scaled matrix."""
    out = np.eye(3)
    for node_index in node_path(doc, index):  # leaf first: each parent multiplies on the left
        node = doc.gltf.nodes[node_index]
        posed = {p: v for p, v in ((pose or {}).get(node_index) or {}).items() if p != "weights"}
        if node.matrix is not None and not posed:
            linear = local_matrix(node, doc, node_index)[:3, :3]
            if abs(np.linalg.det(linear)) < 1e-12:
                return None
            u, _, vt = np.linalg.svd(linear)
            out = u @ vt @ out
            continue
        rotation = posed.get("rotation", node.rotation)
        scale = posed.get("scale", node.scale)
        own = rotation_matrix(doc, node_index, rotation) if rotation is not None else np.eye(3)
        if scale is not None:
            own = own * np.where(np.asarray(node_numbers(doc, node_index, "scale", scale, 3)) < 0, -1.0, 1.0)
        out = own @ out
    return out


def world_matrices(doc: GltfDocument, roots: list[int], local_of) -> list[tuple[int, np.ndarray]]:
    """(node, world matrix) for every node below ``roots``, depth first: each node's world
    matrix is its parent's times ``local_of(index, node)`` (a root's parent: the identity).
    A node that is its own ancestor is a one-line error."""
    found: list[tuple[int, np.ndarray]] = []
    stack = [(r, np.eye(4), ()) for r in reversed(roots)]
    while stack:
        index, parent, path = stack.pop()
        node = doc.item("nodes", index, "the scene")
        if index in path:
            raise doc.error(N_("node {index} is its own ancestor (a cycle in the node hierarchy)"), index=index)
        world = parent @ local_of(index, node)
        found.append((index, world))
        for child in reversed(node.children or []):
            stack.append((child, world, path + (index,)))
    return found


def to_world(mesh: Mesh, world: np.ndarray) -> Mesh:
    """The mesh moved by a node's world matrix (see the module notes)."""
    if np.array_equal(world, np.eye(4)):
        return mesh
    linear = world[:3, :3]
    normal_matrix = np.linalg.inv(linear).T
    positions = mesh.positions.astype(np.float64) @ linear.T + world[:3, 3]
    normals = mesh.normals.astype(np.float64) @ normal_matrix.T
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-30)
    mirrored = np.linalg.det(linear) < 0
    tangents = None
    if mesh.tangents is not None:
        xyz = mesh.tangents[:, :3].astype(np.float64) @ linear.T
        xyz /= np.maximum(np.linalg.norm(xyz, axis=1, keepdims=True), 1e-30)
        w = -mesh.tangents[:, 3:] if mirrored else mesh.tangents[:, 3:]
        tangents = np.hstack([xyz, w]).astype(np.float32)
    indices = mesh.indices[:, [0, 2, 1]] if mirrored else mesh.indices
    return replace(mesh, positions=positions.astype(np.float32), normals=normals.astype(np.float32),
                   tangents=tangents, indices=np.ascontiguousarray(indices))
