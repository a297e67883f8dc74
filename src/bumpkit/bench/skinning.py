"""The skinning entry of ``bumpkit bench``'s model part: what a frame of ``render --mesh M
--animate`` costs when the model's skin is posed in the vertex stage, against the turntable
of the same mesh standing still, and against posing it on the CPU each frame.

The model is made in code on every run: a cylinder of ``rings x segments`` vertices
(``101 x 100 = 10 100``) along +y, skinned to a chain of :data:`JOINTS` joints (each vertex
to the two joints nearest its height, linearly), the joints bending about z over a
two-second clip, written as a ``.glb`` into a temporary folder and loaded as
``render --mesh`` loads it (:func:`bumpkit.scenes.build`). Five jobs, one frame each in
turn (round-robin, so the machine's load falls on all of them alike), each frame at the
clip's next time (1/30 s apart), which job goes first turning round each round:

* ``turntable``: the model as built (posed at rest, one mesh), drawn at the next phase;
* ``rest_skinned``: the rest mesh posed in the vertex stage by the skin's joints as the
  file stores them (at their bind pose: identity matrices), made once: the turntable's
  picture (within one 8-bit level) with the skin's vertex work, so its ratio is what the
  vertex stage itself costs;
* ``animate``: :meth:`~bumpkit.scenes.Built.scene_at` (the pose: joint matrices only) and
  the draw, as ``--animate`` does;
* ``preposed``: the mesh posed on the CPU at every frame's time and uploaded before the
  timing, then only drawn: what drawing the moving shape costs by itself, the floor of
  any way of posing it;
* ``cpu``: :meth:`~bumpkit.scenes.Built.cpu_scene_at` (new meshes, posed in numpy and
  uploaded) and the draw: the path before the vertex stage posed skins.

Each frame is timed on the wall clock from the pose to ``glFinish`` (no read-back: it is
the same for all), and the pose alone (``pose_ms``: the median of the step before the
draw). ``ratios``: each job's median over the turntable's (``min_ratios``: the fastest
frames', steadier on a loaded machine), and ``animate_vs_preposed``: what posing in the
vertex stage adds to drawing the moving shape. So ``animate / turntable`` is roughly the
product of three factors: the moving shape's own cost to draw (``preposed``), the vertex
stage's (``rest_skinned``) and the pose (``pose_ms``); printed, not asserted.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

RINGS, SEGMENTS = 101, 100
"""The cylinder's vertex rings along its height and vertices around each: 10 100 vertices."""
JOINTS = 3
CLIP_SECONDS = 2.0
FRAME_SECONDS = 1.0 / 30.0
JOBS = ("turntable", "rest_skinned", "animate", "preposed", "cpu")
SIZE = (640, 480)


def skinned_cylinder_document(rings: int = RINGS, segments: int = SEGMENTS, joints: int = JOINTS) -> tuple[dict, bytes]:
    """(glTF JSON, its buffer): the cylinder (radius 0.25, height 2, y from 0), its skin
    (joint j at height ``2j / joints``, inverse bind ``T(0, -y_j, 0)``), and a clip turning
    each joint but the root by up to 0.6 rad about z and back."""
    height = 2.0
    angle = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    y = np.linspace(0.0, height, rings)
    positions = np.stack([np.tile(0.25 * np.cos(angle), rings), np.repeat(y, segments),
                          np.tile(0.25 * np.sin(angle), rings)], axis=1).astype(np.float32)
    normals = np.stack([np.cos(np.tile(angle, rings)), np.zeros(rings * segments), np.sin(np.tile(angle, rings))],
                       axis=1).astype(np.float32)
    ring, around = np.meshgrid(np.arange(rings - 1), np.arange(segments), indexing="ij")
    a = (ring * segments + around).ravel()
    b = (ring * segments + (around + 1) % segments).ravel()
    c, d = a + segments, b + segments
    indices = np.stack([a, c, b, b, c, d], axis=1).reshape(-1).astype(np.uint32)  # counter-clockwise from outside
    spacing = height / joints
    place = np.clip(positions[:, 1] / spacing, 0.0, joints - 1.0)
    lower = np.minimum(np.floor(place), joints - 2).astype(np.uint16)
    upper_weight = (place - lower).astype(np.float32)
    joint_rows = np.stack([lower, lower + 1, np.zeros_like(lower), np.zeros_like(lower)], axis=1).astype(np.uint16)
    weight_rows = np.stack([1.0 - upper_weight, upper_weight, np.zeros_like(upper_weight),
                            np.zeros_like(upper_weight)], axis=1).astype(np.float32)
    inverse_binds = np.stack([np.eye(4) for _ in range(joints)])
    inverse_binds[:, 1, 3] = -spacing * np.arange(joints)
    times = np.array([0.0, CLIP_SECONDS / 2, CLIP_SECONDS], np.float32)
    bend = 0.6 * np.array([0.0, 1.0, 0.0])
    rotations = np.stack([np.zeros(3), np.zeros(3), np.sin(bend / 2), np.cos(bend / 2)], axis=1).astype(np.float32)

    blob, views, accessors = bytearray(), [], []

    def add(array: np.ndarray, kind: str, component: int, target: int | None = None, **extra) -> int:
        data = np.ascontiguousarray(array).tobytes()
        blob.extend(b"\0" * (-len(blob) % 4))
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data),
                      **({"target": target} if target else {})})
        blob.extend(data)
        count = len(array) if kind != "SCALAR" else array.size
        accessors.append({"bufferView": len(views) - 1, "componentType": component, "count": count, "type": kind,
                          **extra})
        return len(accessors) - 1

    attributes = {"POSITION": add(positions, "VEC3", 5126, 34962, min=positions.min(axis=0).tolist(),
                                  max=positions.max(axis=0).tolist()),
                  "NORMAL": add(normals, "VEC3", 5126, 34962),
                  "JOINTS_0": add(joint_rows, "VEC4", 5123, 34962),
                  "WEIGHTS_0": add(weight_rows, "VEC4", 5126, 34962)}
    index_accessor = add(indices, "SCALAR", 5125, 34963)
    binds = add(inverse_binds.transpose(0, 2, 1).reshape(joints, 16).astype(np.float32), "MAT4", 5126)
    key_times = add(times, "SCALAR", 5126, min=[0.0], max=[CLIP_SECONDS])
    key_values = add(rotations, "VEC4", 5126)
    joint_nodes = [{"name": f"joint {j}", "translation": [0.0, spacing if j else 0.0, 0.0],
                    **({"children": [2 + j]} if j + 1 < joints else {})} for j in range(joints)]
    document = {
        "asset": {"version": "2.0", "generator": "bumpkit bench (skinning)"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0, "skin": 0, "name": "cylinder"}, *joint_nodes],
        "skins": [{"joints": list(range(1, joints + 1)), "inverseBindMatrices": binds}],
        "meshes": [{"name": "cylinder", "primitives": [{"attributes": attributes, "indices": index_accessor,
                                                        "material": 0}]}],
        "materials": [{"name": "grey", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0],
                                                                "metallicFactor": 0.0, "roughnessFactor": 0.5}}],
        "animations": [{"name": "bend", "samplers": [{"input": key_times, "output": key_values}],
                        "channels": [{"sampler": 0, "target": {"node": 1 + j, "path": "rotation"}}
                                     for j in range(1, joints)]}],
        "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(blob)}],
    }
    return document, bytes(blob)


def time_skinned_animation(renderer, *, frames: int = 30, warmup: int = 3, rings: int = RINGS,
                           segments: int = SEGMENTS, progress: Callable[..., None] | None = None) -> dict:
    """The entry, JSON-ready: ``model``, ``vertices``, ``joints``, ``size``, ``clock``,
    ``posed_on`` (where ``animate`` posed the skin: ``vertex stage``, or why not),
    ``timings`` ({job: median/min/max ms}), ``pose_ms`` ({job: the median of its pose
    step}), ``ratios`` ({job: its median over the turntable's}), ``min_ratios`` (the
    fastest frames', steadier on a loaded machine) and ``animate_vs_preposed`` (animate's
    median over preposed's)."""
    from bumpkit import scenes
    from bumpkit.bench.stats import summarise
    from bumpkit.mesh.gltf_write import write_gltf

    note = progress or (lambda _msg, steps=1: None)
    width, height = renderer.size
    with tempfile.TemporaryDirectory(prefix="bumpkit-bench-skin-") as folder:
        note(f"skinning: writing a {rings * segments:,}-vertex skinned cylinder")
        path = Path(folder) / "cylinder.glb"
        document, blob = skinned_cylinder_document(rings, segments)
        write_gltf(path, document, [blob], source=path)
        built = scenes.build(mesh=path, aspect=width / height)
    binding = built.binding
    why_not = built.vertex_posed.why_not
    times = [(k * FRAME_SECONDS) % CLIP_SECONDS for k in range(warmup + frames)]
    preposed = {seconds: built.cpu_scene_at(seconds) for seconds in times}
    for scene in preposed.values():  # uploaded now, outside the timing
        renderer.draw_technique(scene, binding, 0.0)
    rest_skinned = rest_skinned_scene(built)
    pose = {"turntable": lambda seconds: built.scene, "rest_skinned": lambda seconds: rest_skinned,
            "animate": built.scene_at, "preposed": preposed.__getitem__, "cpu": built.cpu_scene_at}
    samples: dict[str, list[float]] = {job: [] for job in JOBS}
    posing: dict[str, list[float]] = {job: [] for job in JOBS}
    note(f"skinning: {', '.join(JOBS)} frames, round-robin")
    for k, seconds in enumerate(times):
        for job in JOBS[k % len(JOBS):] + JOBS[:k % len(JOBS)]:  # each job first in turn
            start = time.perf_counter()
            scene = pose[job](seconds)
            posed = time.perf_counter()
            renderer.draw_technique(scene, binding, scene.phase_at(seconds))
            renderer.ctx.finish()
            if k >= warmup:
                samples[job].append(time.perf_counter() - start)
                posing[job].append(posed - start)
    timings = {job: summarise(samples[job], "wall").as_dict() for job in JOBS}
    base, fastest = timings["turntable"]["median_ms"], timings["turntable"]["min_ms"]
    return {"model": f"cylinder {rings} x {segments} vertices, {JOINTS} joints bending over {CLIP_SECONDS:g} s",
            "vertices": int(built.scene.mesh.vertex_count), "joints": JOINTS, "size": f"{width}x{height}",
            "clock": "wall, pose + draw + glFinish", "posed_on": "vertex stage" if why_not is None else why_not,
            "timings": timings, "pose_ms": {job: 1000.0 * statistics.median(posing[job]) for job in JOBS},
            "ratios": {job: timings[job]["median_ms"] / base for job in JOBS},
            "min_ratios": {job: timings[job]["min_ms"] / fastest for job in JOBS},
            "animate_vs_preposed": timings["animate"]["median_ms"] / timings["preposed"]["median_ms"]}


def rest_skinned_scene(built):
    """``built``'s model at rest posed in the vertex stage (its nodes as the file stores
    them: the cylinder's joints at their bind pose, identity matrices), or its turntable
    scene where the vertex stage cannot pose it."""
    posed = built.vertex_posed.at(None) if built.vertex_posed.why_not is None else None
    return built.scene if posed is None else posed


def format_lines(entry: dict) -> list[str]:
    """The entry as plain-text lines (below the model part's table)."""
    where = "in the vertex stage" if entry["posed_on"] == "vertex stage" else f"on the CPU: {entry['posed_on']}"
    lines = [(f"skinned animation at {entry['size']}: {entry['vertices']:,} vertices, {entry['joints']} joints "
              f"(--animate posed {where})"),
             f"  {'job':<28} {'ms (wall)':>10} {'min':>8} {'max':>8} {'pose':>6} {'/ turntable':>12} {'(min)':>7}"]
    for job, label in zip(JOBS, ("turntable (static mesh)", "rest skinned (vertex stage)", "--animate (vertex stage)",
                                 "posed shapes, pre-uploaded", "posed on the CPU")):
        t = entry["timings"][job]
        lines.append(f"  {label:<28} {t['median_ms']:10.2f} {t['min_ms']:8.2f} {t['max_ms']:8.2f} "
                     f"{entry['pose_ms'][job]:6.2f} {entry['ratios'][job]:11.2f}x {entry['min_ratios'][job]:6.2f}x")
    lines.append(f"  --animate / the posed shapes drawn alone: {entry['animate_vs_preposed']:.2f}x "
                 "(what posing in the vertex stage adds)")
    lines.append(f"  rest skinned / turntable: {entry['ratios']['rest_skinned']:.2f}x "
                 "(the same picture: the vertex stage's own cost)")
    return lines


__all__ = ["JOBS", "format_lines", "rest_skinned_scene", "skinned_cylinder_document", "time_skinned_animation"]
