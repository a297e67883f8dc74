"""Morph targets and skins: a glTF primitive's vertices as its node poses them.

**Morph targets.** A primitive may carry targets, each displacements of POSITION, NORMAL
and TANGENT (xyz); with weights ``w_i`` (the animation's, else the node's ``weights``,
else the mesh's, else 0) a vertex is ``p + Σ w_i Δp_i``, its normal ``normalize(n + Σ
w_i Δn_i)`` and its tangent ``normalize(t + Σ w_i Δt_i)`` (w kept).

**Skins.** A skinned vertex (JOINTS_0, WEIGHTS_0) is placed by its joints alone (the
node's own transform is ignored, as glTF says): with the joint matrices ``J_j = G_j ·
IBM_j`` (``G_j`` the joint node's world matrix, ``IBM_j`` its inverse bind matrix,
identity when the skin gives none), ``M = Σ_i w_i J_{j_i}`` (weights summing to 1) and
``p' = M p``, ``n' = normalize(sign(det M₃) cof(M₃) n)`` (the cofactor matrix is
``det(M₃) M₃⁻ᵀ``: the normal matrix without an inverse per vertex), ``t' = normalize(M₃ t)``.
A skin that mirrors keeps the triangles' winding (the node transform's rule,
:func:`bumpkit.mesh.gltf_nodes.to_world`, is not applied per vertex).
"""

from __future__ import annotations

import numpy as np

from bumpkit.i18n import N_, Text


def morph_weights(doc, node_index: int, mesh_index: int, animated: np.ndarray | None, count: int) -> np.ndarray:
    """The ``count`` target weights the node draws its mesh with: the animation's, the
    node's ``weights``, the mesh's ``weights``, else zeros."""
    node = (doc.json.get("nodes") or [])[node_index]
    mesh = (doc.json.get("meshes") or [])[mesh_index]
    for source, what in ((animated, "the animation"), (node.get("weights"), f"node {node_index} weights"),
                         (mesh.get("weights"), f"mesh {mesh_index} weights")):
        if source is None:
            continue
        weights = np.asarray(source, dtype=np.float64).reshape(-1)
        if len(weights) != count or not np.all(np.isfinite(weights)):
            raise doc.error(Text(N_("{what}: {count} weights for {targets} morph targets"),
                                 what=what, count=len(weights), targets=count))
        return weights
    return np.zeros(count)


def morphed(doc, primitive, where: str, weights: np.ndarray, positions, normals, tangents):
    """(positions, normals, tangents) with the primitive's targets added by ``weights``."""
    targets = primitive.targets or []
    if not targets or not np.any(weights):
        return positions, normals, tangents
    positions = positions.astype(np.float64)
    normals = None if normals is None else normals.astype(np.float64)
    tangents = None if tangents is None else tangents.astype(np.float64)
    for k, (target, weight) in enumerate(zip(targets, weights)):
        if weight == 0:
            continue
        for semantic, base in (("POSITION", positions), ("NORMAL", normals), ("TANGENT", tangents)):
            accessor = target.get(semantic) if isinstance(target, dict) else getattr(target, semantic, None)
            if accessor is None or base is None:
                continue
            delta = doc.read_accessor(accessor)
            if delta.shape != (len(base), 3):
                raise doc.error(Text(N_("{where} target {target} {semantic} (accessor {accessor}) has {rows} x {columns} "
                                        "values, the primitive {positions} x 3"),
                                     where=where, target=k, semantic=semantic, accessor=accessor, rows=delta.shape[0],
                                     columns=delta.shape[1], positions=len(base)))
            base[:, :3] += weight * delta
    if normals is not None:
        normals = _normalised(normals)
    if tangents is not None:
        tangents[:, :3] = _normalised(tangents[:, :3])
    return positions.astype(np.float32), _f32(normals), _f32(tangents)


def inverse_binds(doc, skin_index: int) -> tuple[list[int], np.ndarray]:
    """The skin's joint nodes and ``(J, 4, 4)`` inverse bind matrices (identity where the
    skin gives none), checked: the part of :func:`joint_matrices` that no pose changes."""
    skin = doc.item("skins", skin_index, f"skin {skin_index}")
    joints = list(skin.joints or [])
    if not joints:
        raise doc.error(Text(N_("skin {skin}: has no joints"), skin=skin_index))
    if skin.inverseBindMatrices is None:
        return joints, np.broadcast_to(np.eye(4), (len(joints), 4, 4))
    matrices = doc.read_accessor(skin.inverseBindMatrices).astype(np.float64)
    if matrices.shape != (len(joints), 16):
        raise doc.error(Text(N_("skin {skin}: {count} inverse bind matrices for {joints} joints"),
                             skin=skin_index, count=len(matrices), joints=len(joints)))
    return joints, matrices.reshape(-1, 4, 4).transpose(0, 2, 1)  # column-major


def joint_matrices(doc, skin_index: int, world_of, binds: tuple[list[int], np.ndarray] | None = None) -> np.ndarray:
    """``(J, 4, 4)``: each joint's world matrix times its inverse bind matrix, ``G_j · IBM_j``
    (``binds``: :func:`inverse_binds` of the skin, read beforehand where it is drawn often)."""
    joints, matrices = binds if binds is not None else inverse_binds(doc, skin_index)
    out = []
    for node, inverse_bind in zip(joints, matrices):
        world = world_of(node)
        if world is None:
            raise doc.error(Text(N_("skin {skin}: joint {node} is not in the scene"), skin=skin_index, node=node))
        out.append(world @ inverse_bind)
    return np.stack(out)


def skinned(doc, primitive, where: str, joints: np.ndarray, positions, normals, tangents):
    """(positions, normals, tangents) placed by the skin's ``joints`` (see the module notes)."""
    attributes = primitive.attributes
    if attributes.JOINTS_0 is None or attributes.WEIGHTS_0 is None:
        raise doc.error(Text(N_("{where}: its node has a skin, but it has no JOINTS_0 and WEIGHTS_0"), where=where))
    which = doc.read_accessor(attributes.JOINTS_0, as_float=False).astype(np.int64)
    weights = doc.read_accessor(attributes.WEIGHTS_0).astype(np.float64)
    if which.shape != (len(positions), 4) or weights.shape != (len(positions), 4):
        raise doc.error(Text(N_("{where}: JOINTS_0 and WEIGHTS_0 must be 4 values per vertex"), where=where))
    if which.max() >= len(joints) or which.min() < 0:
        raise doc.error(Text(N_("{where}: JOINTS_0 names joint {joint}, the skin has {count}"),
                             where=where, joint=int(which.max()), count=len(joints)))
    total = weights.sum(axis=1, keepdims=True)
    weights = np.where(total > 0, weights / np.where(total > 0, total, 1), [[1.0, 0.0, 0.0, 0.0]])
    blended = np.einsum("vi,vijk->vjk", weights, joints[which])  # (V, 4, 4)
    linear = blended[:, :3, :3]
    placed = np.einsum("vjk,vk->vj", linear, positions.astype(np.float64)) + blended[:, :3, 3]
    if normals is not None:
        # cof(M) = det(M) M^-T: the columns' cross products, no inverse per vertex
        c0, c1, c2 = linear[:, :, 0], linear[:, :, 1], linear[:, :, 2]
        cofactor = np.stack([np.cross(c1, c2), np.cross(c2, c0), np.cross(c0, c1)], axis=2)
        sign = np.sign(np.linalg.det(linear))[:, None]
        normals = _normalised(sign * np.einsum("vjk,vk->vj", cofactor, normals.astype(np.float64)))
    if tangents is not None:
        xyz = _normalised(np.einsum("vjk,vk->vj", linear, tangents[:, :3].astype(np.float64)))
        tangents = np.hstack([xyz, tangents[:, 3:]])
    return placed.astype(np.float32), _f32(normals), _f32(tangents)


def _normalised(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-30)


def _f32(v):
    return None if v is None else np.ascontiguousarray(v, dtype=np.float32)
