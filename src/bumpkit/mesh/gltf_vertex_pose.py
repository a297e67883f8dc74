"""A glTF file posed in the vertex stage: its meshes read once at rest, with what deforms
them (:class:`~bumpkit.mesh.deformation.Deformation`), and per time only a
:class:`~bumpkit.mesh.deformation.Pose` each (joint matrices, morph weights; a mesh without
a skin has one joint, its node's world matrix).

A mesh is posed this way when its node has a skin, its mesh has morph targets, or the
animation moves the node or one of its ancestors; the others stay as
:class:`~bumpkit.mesh.gltf.GltfPoser` places them (in world space, once). The CPU path
(:mod:`bumpkit.mesh.gltf_deform`) stays the reference; a file the vertex stage cannot
pose (:func:`~bumpkit.mesh.deformation.fits_the_gpu`; a mesh without a skin whose node
mirrors at rest, whose triangles the CPU path turns round) gives :attr:`why_not`.

Where a normal-mapped mesh brings no tangents, MikkTSpace makes them on the rest mesh and
the skin turns them; the CPU path makes them on the posed mesh (the two frames differ where
the pose stretches the surface).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bumpkit.i18n import N_, Text
from bumpkit.mesh.deformation import Pose, build_deformation, fits_the_gpu
from bumpkit.mesh.gltf_deform import inverse_binds, joint_matrices, morph_weights
from bumpkit.mesh.gltf_nodes import local_matrix, world_matrices
from bumpkit.mesh.gltf_primitive import check_mode, primitive_triangles, primitive_where
from bumpkit.mesh.model import Model

_MOVES = ("translation", "rotation", "scale")


class VertexStagePoser:
    """``poser`` (a :class:`~bumpkit.mesh.gltf.GltfPoser`) posed in the vertex stage:
    :meth:`rest_model` once, then :meth:`frame` per time (the poses, one per mesh of the
    model in its order, None for a mesh that does not move; and the file's lights). What
    no time changes (which nodes deform, their skins' inverse bind matrices, their morph
    target counts, the scene's roots, the local matrices of the nodes no track moves) is
    read once, with the rest model."""

    def __init__(self, poser):
        self.clip = poser.clip
        self._loader = poser._loader
        self._doc = self._loader.doc
        self._drawn: list[tuple[int, int]] = []
        self._posed: list[tuple[int, int, tuple | None] | None] = []  # per drawn mesh: (node, targets, binds)
        self._moved = frozenset(t.node for t in (self.clip.tracks if self.clip is not None else ()) if t.path in _MOVES)
        self._still: dict[int, np.ndarray] = {}  # the local matrices of the nodes no track moves
        self._roots: list[int] = []
        self._deformed = self._deformed_nodes()
        self._model: Model | None = None
        self.why_not: str | None = None

    def rest_model(self) -> Model:
        """The model with its deformed meshes at rest (vertices as the file stores them,
        each with its :class:`~bumpkit.mesh.deformation.Deformation`); read once. Sets
        :attr:`why_not` where a mesh cannot be posed in the vertex stage."""
        if self._model is not None:
            return self._model
        loader = self._loader
        saved = loader.pose, loader.rest_nodes, loader.notes
        loader.pose, loader.rest_nodes, loader.notes = {}, self._deformed, []
        try:
            model = loader.load()
            self._drawn = list(loader.drawn)
            self._roots = loader.scene_roots()
        finally:
            loader.pose, loader.rest_nodes, loader.notes = saved
        meshes = []
        for (mesh, material), (node_index, k) in zip(model.meshes, self._drawn):
            if node_index in self._deformed:
                deformation = self._deformation(node_index, k)
                rows = {len(array) for _, array in deformation.attributes()}
                if rows - {len(mesh.positions)}:  # the loader split its vertices for MikkTSpace tangents
                    self.why_not = self.why_not or f"{mesh.name}: its tangents are made after posing"
                    meshes.append((mesh, material))
                    continue
                self.why_not = self.why_not or _named(fits_the_gpu(deformation), mesh.name)
                mesh = replace(mesh, deformation=deformation)
            meshes.append((mesh, material))
        self._model = replace(model, meshes=meshes)
        self.why_not = self.why_not or self._scaled_volume(model)
        self._posed = [self._pose_plan(node_index) if node_index in self._deformed else None
                       for node_index, _ in self._drawn]
        rest = self.poses(None)
        for pose, (mesh, _) in zip(rest, meshes):
            rigid = mesh.deformation is not None and mesh.deformation.rigid
            if rigid and np.linalg.det(pose.joint_matrices[0, :3, :3]) < 0:
                self.why_not = self.why_not or f"{mesh.name}: its node mirrors (the CPU path turns its triangles round)"
        return self._model

    def _scaled_volume(self, model: Model) -> str | None:
        """Why not, where a track scales a volume's node or a parent: the thickness follows
        the node's scale (:mod:`bumpkit.mesh.gltf_volume_scale`), and the vertex stage keeps
        the materials of the rest model."""
        from bumpkit.mesh.gltf_nodes import node_path

        scaled = {t.node for t in (self.clip.tracks if self.clip is not None else ()) if t.path == "scale"}
        for (mesh, material), (node_index, _) in zip(model.meshes, self._drawn):
            if model.materials[material].layers.thickness > 0.0 and self._doc.gltf.nodes[node_index].skin is None \
                    and scaled.intersection(node_path(self._doc, node_index)):
                return str(Text(N_("{name}: an animated scale changes its volume's thickness"), name=mesh.name))
        return None

    def _worlds(self, seconds: float | None) -> tuple[dict, dict]:
        """The clip's pose at ``seconds`` (None: none) and each scene node's world matrix in
        it, as the loader places them (:func:`~bumpkit.mesh.gltf_nodes.world_matrices`)."""
        pose = self.clip.pose(seconds) if self.clip is not None and seconds is not None else {}
        doc, still = self._doc, self._still

        def local_of(index: int, node) -> np.ndarray:
            if index in self._moved:
                return local_matrix(node, doc, index, pose.get(index))
            if index not in still:
                still[index] = local_matrix(node, doc, index)
                still[index].flags.writeable = False
            return still[index]

        return pose, dict(world_matrices(doc, self._roots, local_of))

    def frame(self, seconds: float | None) -> tuple[list[Pose | None], list]:
        """At ``seconds`` of the clip (None: the nodes as stored): each mesh's pose and the
        file's lights (:func:`bumpkit.mesh.gltf_lights.scene_lights`), both placed by one
        sampling of the clip and one set of node matrices."""
        from bumpkit.mesh.gltf_lights import scene_lights

        self.rest_model()
        pose, worlds = self._worlds(seconds)
        return self._poses(pose, worlds), scene_lights(self._doc, worlds.items(), pose)

    def poses(self, seconds: float | None) -> list[Pose | None]:
        """Each mesh's pose at ``seconds`` of the clip (None: the nodes as stored)."""
        self.rest_model()
        return self._poses(*self._worlds(seconds))

    def _poses(self, pose: dict, worlds: dict) -> list[Pose | None]:
        doc = self._doc
        out = []
        for plan in self._posed:
            if plan is None:
                out.append(None)
                continue
            node_index, count, binds = plan
            weights = morph_weights(doc, node_index, doc.gltf.nodes[node_index].mesh,
                                    pose.get(node_index, {}).get("weights"), count) if count else None
            if binds is not None:
                skin = doc.gltf.nodes[node_index].skin
                out.append(Pose(joint_matrices=joint_matrices(doc, skin, worlds.get, binds), morph_weights=weights))
            else:  # a skin of one joint: the node's world matrix
                out.append(Pose(joint_matrices=worlds[node_index][None], morph_weights=weights))
        return out

    def _pose_plan(self, node_index: int) -> tuple[int, int, tuple | None]:
        """What posing the node reads that no time changes: (node, its mesh's morph target
        count, its skin's :func:`~bumpkit.mesh.gltf_deform.inverse_binds` or None)."""
        node = self._doc.gltf.nodes[node_index]
        binds = inverse_binds(self._doc, node.skin) if node.skin is not None else None
        return node_index, _target_count(self._doc, node.mesh), binds

    # -- which nodes, what they upload ----------------------------------------------------
    def _deformed_nodes(self) -> frozenset[int]:
        """Nodes with a mesh that a skin, morph targets or the clip moves."""
        nodes = self._doc.gltf.nodes or []
        parent = {child: index for index, node in enumerate(nodes) for child in (node.children or [])}
        moved = self._moved
        out = set()
        for index, node in enumerate(nodes):
            if node.mesh is None:
                continue
            chain, at = set(), index
            while at is not None and at not in chain:
                chain.add(at)
                at = parent.get(at)
            if node.skin is not None or _target_count(self._doc, node.mesh) or chain & moved:
                out.add(index)
        return frozenset(out)

    def _deformation(self, node_index: int, k: int):
        doc = self._doc
        node = doc.gltf.nodes[node_index]
        mesh_def = doc.gltf.meshes[node.mesh]
        primitive = mesh_def.primitives[k]
        where = primitive_where(mesh_def.name, node.mesh, k)
        attributes = primitive.attributes
        positions = doc.read_accessor(attributes.POSITION)
        count = len(positions)
        joints = weights = None
        joint_count = 0
        if node.skin is not None:
            if attributes.JOINTS_0 is None or attributes.WEIGHTS_0 is None:
                raise doc.error(Text(N_("{where}: its node has a skin, but it has no JOINTS_0 and WEIGHTS_0"),
                                     where=where))
            joints = doc.read_accessor(attributes.JOINTS_0, as_float=False).astype(np.int64)
            weights = doc.read_accessor(attributes.WEIGHTS_0).astype(np.float64)
            joint_count = len(doc.item("skins", node.skin, f"node {node_index}").joints or [])
            if joints.shape != (count, 4) or weights.shape != (count, 4):
                raise doc.error(Text(N_("{where}: JOINTS_0 and WEIGHTS_0 must be 4 values per vertex"), where=where))
            if joints.max() >= joint_count or joints.min() < 0:
                raise doc.error(Text(N_("{where}: JOINTS_0 names joint {joint}, the skin has {count}"),
                                     where=where, joint=int(joints.max()), count=joint_count))
        targets = [_target_deltas(doc, target, where, n, count) for n, target in enumerate(primitive.targets or [])]
        flat = attributes.NORMAL is None
        corners = None
        if flat:
            mode = check_mode(doc, primitive.mode, where)
            corners = primitive_triangles(doc, primitive.indices, mode, count, where).reshape(-1)
        return build_deformation(
            count, joints=joints, weights=weights, joint_count=joint_count, targets=targets,
            normals=any("NORMAL" in t for t in targets),
            tangents=attributes.TANGENT is not None and any("TANGENT" in t for t in targets),
            corners=corners, rest_positions=positions, rigid=node.skin is None)


def _target_count(doc, mesh_index: int) -> int:
    mesh = doc.item("meshes", mesh_index, "a node")
    return max((len(p.targets or []) for p in mesh.primitives or []), default=0)


def _target_deltas(doc, target, where: str, n: int, count: int) -> dict[str, np.ndarray]:
    out = {}
    for semantic in ("POSITION", "NORMAL", "TANGENT"):
        accessor = target.get(semantic) if isinstance(target, dict) else getattr(target, semantic, None)
        if accessor is None:
            continue
        delta = doc.read_accessor(accessor)
        if delta.shape != (count, 3):
            raise doc.error(Text(N_("{where} target {target} {semantic} (accessor {accessor}) has {rows} x {columns} "
                                    "values, the primitive {positions} x 3"),
                                 where=where, target=n, semantic=semantic, accessor=accessor, rows=delta.shape[0],
                                 columns=delta.shape[1], positions=count))
        out[semantic] = delta
    return out


def _named(reason: str | None, name: str) -> str | None:
    return None if reason is None else f"{name}: {reason}"
