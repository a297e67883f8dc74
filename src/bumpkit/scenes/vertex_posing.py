"""A model's animation drawn with its meshes posed in the vertex stage: the scene's meshes
are uploaded once, at rest with their skins and morph targets, and each frame changes only
their poses (:mod:`bumpkit.mesh.gltf_vertex_pose`, ``shaders/common/deformation.glsl``).
:meth:`bumpkit.scenes.Built.scene_at` draws this way where the file allows, else it poses
the model on the CPU each frame (:meth:`~bumpkit.scenes.Built.cpu_scene_at`, the reference)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path


class VertexPosedScenes:
    """``scene`` (made by :func:`~bumpkit.scenes.model_scene.model_scene` from the file
    ``path`` that ``poser`` read; ``chosen`` the catalogue technique asked for) at any
    time, its meshes posed in the vertex stage. The rest meshes are made on first use."""

    def __init__(self, scene, poser, path: Path, chosen=None):
        self.scene, self.poser, self.path, self.chosen = scene, poser, path, chosen
        self._stage = None
        self._rest = None

    @property
    def why_not(self) -> str | None:
        """Why the file's meshes cannot be posed in the vertex stage (None: they can)."""
        self._prepare()
        return self._stage.why_not

    def at(self, seconds: float | None):
        """The scene at ``seconds`` of the clip (None: the nodes as stored), or None where
        :attr:`why_not` says the vertex stage cannot pose it."""
        self._prepare()
        if self._stage.why_not is not None:
            return None
        poses, lights = self._stage.frame(seconds)
        rest = self._rest
        # the lights the scene shines from the file move with their nodes, as the meshes do;
        # only the pose fields change, so the frame is not checked again (Scene.posed)
        return rest.posed(pose=poses[0], lights=tuple(lights) if rest.lights else (),
                          extras=tuple(replace(obj, pose=pose) for obj, pose in zip(rest.extras, poses[1:])))

    def _prepare(self) -> None:
        if self._stage is not None:
            return
        from bumpkit.mesh.gltf_vertex_pose import VertexStagePoser
        from bumpkit.scenes.model_scene import posed_scene

        stage = VertexStagePoser(self.poser)
        model = stage.rest_model()
        if stage.why_not is None:
            # tangents and vertex alpha as the scene draws them, once, on the rest meshes
            self._rest = posed_scene(self.scene, model, self.path, self.chosen)
        self._stage = stage
