"""A glTF file's animations, sampled at a time: the pose of every node they move.

An animation is a list of channels; each moves one property of one node (``translation``,
``rotation``, ``scale``, or the morph ``weights``) by a sampler: key times ``t_0 < ... <
t_{K-1}`` (seconds) and values, interpolated as the sampler says. Before ``t_0`` the first
value holds, after ``t_{K-1}`` the last. Between ``t_k`` and ``t_{k+1}``, with
``Δ = t_{k+1} - t_k`` and ``u = (t - t_k) / Δ``:

* ``STEP``: ``v_k``.
* ``LINEAR``: ``(1 - u) v_k + u v_{k+1}``; a rotation by spherical linear interpolation
  of the unit quaternions (the shorter arc: ``q_{k+1}`` negated when ``q_k · q_{k+1} < 0``).
* ``CUBICSPLINE``: each key holds (in-tangent ``a``, value ``v``, out-tangent ``b``) and
  ``p(u) = (2u³ - 3u² + 1) v_k + (u³ - 2u² + u) Δ b_k + (-2u³ + 3u²) v_{k+1} + (u³ - u²) Δ a_{k+1}``
  (the glTF specification's Hermite form); a rotation is normalised after.

A clip's length is its last key time over all channels; its time runs from 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.i18n import N_, Text

PATH_WIDTHS = {"translation": 3, "rotation": 4, "scale": 3, "weights": None}
INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")


@dataclass(frozen=True)
class Track:
    """One channel: ``node``'s ``path`` keyed at ``times`` with ``values`` ``(K, n)``
    (``CUBICSPLINE``: ``(K, 3, n)``, in-tangent, value, out-tangent)."""

    node: int
    path: str
    times: np.ndarray
    values: np.ndarray
    interpolation: str = "LINEAR"

    def at(self, t: float) -> np.ndarray:
        """The value at time ``t`` (see the module notes for the formulas)."""
        times, cubic = self.times, self.interpolation == "CUBICSPLINE"
        keys = self.values[:, 1] if cubic else self.values
        if t <= times[0] or len(times) == 1:
            return keys[0].copy()
        if t >= times[-1]:
            return keys[-1].copy()
        k = int(np.searchsorted(times, t, side="right")) - 1
        delta = float(times[k + 1] - times[k])
        u = (t - float(times[k])) / delta
        if self.interpolation == "STEP":
            return keys[k].copy()
        if cubic:
            v0, b0 = self.values[k, 1], self.values[k, 2]
            v1, a1 = self.values[k + 1, 1], self.values[k + 1, 0]
            value = ((2 * u**3 - 3 * u**2 + 1) * v0 + (u**3 - 2 * u**2 + u) * delta * b0
                     + (-2 * u**3 + 3 * u**2) * v1 + (u**3 - u**2) * delta * a1)
            return _unit(value) if self.path == "rotation" else value
        if self.path == "rotation":
            return slerp(keys[k], keys[k + 1], u)
        return (1 - u) * keys[k] + u * keys[k + 1]


@dataclass(frozen=True)
class Clip:
    """One animation: its ``name`` (the file's, or ``animation N``) and its tracks."""

    name: str
    tracks: tuple[Track, ...]

    @property
    def duration(self) -> float:
        return max((float(track.times[-1]) for track in self.tracks), default=0.0)

    def pose(self, t: float) -> dict[int, dict[str, np.ndarray]]:
        """Node -> {path: value} at time ``t`` (seconds)."""
        out: dict[int, dict[str, np.ndarray]] = {}
        for track in self.tracks:
            out.setdefault(track.node, {})[track.path] = track.at(t)
        return out


def slerp(q0: np.ndarray, q1: np.ndarray, u: float) -> np.ndarray:
    """Spherical linear interpolation of unit quaternions (x, y, z, w), the shorter arc."""
    q0, q1 = _unit(np.asarray(q0, np.float64)), _unit(np.asarray(q1, np.float64))
    dot = float(np.dot(q0, q1))
    if dot < 0:
        q1, dot = -q1, -dot
    if dot > 0.9995:  # nearly the same: the chord is the arc
        return _unit((1 - u) * q0 + u * q1)
    angle = np.arccos(dot)
    return (np.sin((1 - u) * angle) * q0 + np.sin(u * angle) * q1) / np.sin(angle)


def _unit(v: np.ndarray) -> np.ndarray:
    norm = float(np.linalg.norm(v))
    return v / norm if norm > 0 else v


def read_clips(doc) -> list[Clip]:
    """The file's animations, each checked: channels name a node and a known path, key
    times rise, values match the times and the path. Problems are one line naming the file
    and the animation."""
    clips = []
    for a, animation in enumerate(doc.gltf.animations or []):
        name = animation.name or f"animation {a}"
        where = f"animation {a} ({name})" if animation.name else f"animation {a}"
        tracks = []
        for c, channel in enumerate(animation.channels or []):
            target = channel.target
            if target is None or target.node is None:
                continue  # a channel without a node is for an extension: nothing to move
            doc.item("nodes", target.node, f"{where} channel {c}")
            if target.path not in PATH_WIDTHS:
                raise doc.error(Text(N_("{where} channel {channel}: path {path} is none of {paths}"),
                                     where=where, channel=c, path=repr(target.path), paths=', '.join(PATH_WIDTHS)))
            samplers = animation.samplers or []
            if not isinstance(channel.sampler, int) or not 0 <= channel.sampler < len(samplers):
                raise doc.error(Text(N_("{where} channel {channel} refers to sampler {sampler}, but the animation has "
                                        "{count}"),
                                     where=where, channel=c, sampler=repr(channel.sampler), count=len(samplers)))
            sampler = samplers[channel.sampler]
            tracks.append(_track(doc, sampler, target, f"{where} channel {c}"))
        clips.append(Clip(name=name, tracks=tuple(tracks)))
    return clips


def _track(doc, sampler, target, where: str) -> Track:
    interpolation = sampler.interpolation or "LINEAR"
    if interpolation not in INTERPOLATIONS:
        raise doc.error(Text(N_("{where}: interpolation {interpolation} is none of {choices}"),
                             where=where, interpolation=repr(interpolation), choices=', '.join(INTERPOLATIONS)))
    times = doc.read_accessor(sampler.input).reshape(-1).astype(np.float64)
    if not len(times) or not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
        raise doc.error(Text(N_("{where}: key times (accessor {accessor}) must be finite and rise"),
                             where=where, accessor=sampler.input))
    values = doc.read_accessor(sampler.output).astype(np.float64)
    per_key = 3 if interpolation == "CUBICSPLINE" else 1
    width = PATH_WIDTHS[target.path]
    if width is None:  # weights: the output holds every target's weight per key
        if values.size % (len(times) * per_key):
            raise doc.error(Text(N_("{where}: {count} weights do not divide into {keys} keys"),
                                 where=where, count=values.size, keys=len(times)))
        width = values.size // (len(times) * per_key)
    if values.size != len(times) * per_key * width:
        raise doc.error(Text(N_("{where}: {count} values for {keys} keys of {path} ({each} each)"),
                             where=where, count=values.size, keys=len(times), path=target.path, each=per_key * width))
    values = values.reshape(len(times), per_key, width) if per_key == 3 else values.reshape(len(times), width)
    return Track(node=target.node, path=target.path, times=times, values=values, interpolation=interpolation)


def pick_clip(clips: list[Clip], choice: str | int | None, source) -> Clip | None:
    """The clip ``choice`` names (its name, or its index), the first one for None; None
    when the file has none. An unknown choice is a one-line error listing the clips."""
    from bumpkit.errors import InputError

    if not clips:
        if choice is not None:
            raise InputError(Text(N_("{path}: has no animation to pick {choice} from"),
                                  path=source, choice=repr(choice)))
        return None
    if choice is None:
        return clips[0]
    if isinstance(choice, int) or (isinstance(choice, str) and choice.isdigit()):
        index = int(choice)
        if 0 <= index < len(clips):
            return clips[index]
    for clip in clips:
        if clip.name == choice:
            return clip
    listed = ", ".join(f"{k} ({clip.name})" for k, clip in enumerate(clips))
    raise InputError(Text(N_("{path}: no animation {choice}; the file's: {listed}"),
                          path=source, choice=repr(choice), listed=listed))
