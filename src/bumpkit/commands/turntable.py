"""A scene's turntable: the frames of one animation cycle, and the animation file made of
them (``bumpkit render --animate`` and ``bumpkit demo``)."""

from __future__ import annotations

from pathlib import Path

from bumpkit.commands.progress import progress_bar
from bumpkit.i18n import tr


def turntable_frames(renderer, scene, technique: str, *, fps: float, seconds: float, params=None, progress=None,
                     scene_at=None):
    """Frames at k / fps seconds for k = 0 .. round(seconds * fps) - 1 (a whole cycle loops);
    ``scene_at(seconds)``, where given, is the scene at each frame's time (a model posed by
    its animation), else ``scene`` throughout."""
    from bumpkit import validation
    from bumpkit.animation import frame_count

    count = frame_count(validation.fps(fps), validation.positive(seconds, "seconds"))
    frames = []
    for k in range(count):
        drawn = scene if scene_at is None else scene_at(k / fps)
        frames.append(renderer.render(drawn, technique, drawn.phase_at(k / fps), params))
        if progress is not None:
            progress()
    return frames


def write_animation(renderer, scene, technique, path: Path, *, fps: float, params=None, protect=(),
                    scene_at=None, seconds: float | None = None) -> Path:
    """One animation cycle of ``technique`` (a name, a Technique with ``params``, or a
    :class:`~bumpkit.techniques.model.Binding`) to ``path`` (.mp4 or .gif by its name),
    with a progress bar; or, with ``scene_at`` and ``seconds``, a model's own animation
    for its length (:meth:`bumpkit.scenes.Built.scene_at`)."""
    from bumpkit import validation
    from bumpkit.animation import frame_count, write_animation_file

    fps = validation.fps(fps)
    seconds = scene.cycle_seconds if seconds is None else seconds
    with progress_bar() as progress:
        task = progress.add_task(tr("rendering {name}", name=path.name), total=frame_count(fps, seconds))
        frames = turntable_frames(renderer, scene, technique, fps=fps, seconds=seconds, params=params,
                                  progress=lambda: progress.advance(task), scene_at=scene_at)
        progress.update(task, description=tr("encoding {name}", name=path.name))
        return write_animation_file(path, frames, fps=fps, seconds=seconds, background=scene.clear_color, protect=protect)
