"""Animations to files: MP4 (H.264) through the ffmpeg that imageio-ffmpeg ships, and GIF
through Pillow's fast octree quantiser (imageio's default GIF quantiser is ~100x slower).

The extension decides the format (:func:`animation_format`, the one place that decides
it): ``.mp4`` or ``.gif``, any case; other names are refused before any frame is drawn.
Both are written atomically (a temporary file in the target folder, renamed at the end)
and never over an input. Neither format keeps alpha: frames are composited over a
background, the scene's clear colour, as :func:`bumpkit.io.pictures.over_background`.

Timing. An animation ``seconds`` long at ``fps`` has :func:`frame_count` frames, frame k
showing time ``k / fps``. MP4 stores exactly those frames at a constant rate (checked by
counting them in the written file). GIF stores delays in centiseconds: frame k starts at
``round(100 k / fps)`` cs and the last one ends at ``round(100 seconds)``, so the delays
add up to the length exactly whatever the rate (30 fps gives 3, 3, 4, 3, 3, 4, ... cs).
Browsers show delays under 2 cs as 10 cs, so above 50 fps a GIF shows 50 frames a second,
each the frame nearest its time (:func:`gif_timeline`).
"""

from __future__ import annotations

import errno
import math
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from bumpkit.errors import OutputError
from bumpkit.i18n import N_, Text
from bumpkit.io import atomic_output
from bumpkit.io._text import describe, show_path
from bumpkit.io.atomic import cannot_write
from bumpkit.io.pictures import over_background, save_with_pillow

from bumpkit.io.output_names import ANIMATION_FORMATS  # noqa: E402  (one table of output kinds)

GIF_MIN_DELAY_CS = 2
"""Shortest GIF delay browsers honour (shorter ones are shown as 10 cs)."""

GIF_MAX_FPS = 100 / GIF_MIN_DELAY_CS

_MP4_CRF = 18  # x264 constant quality: visually lossless for renders, a few MB for the demo


def animation_format(path, *, size: tuple[int, int] | None = None) -> str:
    """``"MP4"`` or ``"GIF"``, from ``path``'s extension; with ``size`` (W, H), also check
    that the format can hold frames of that size (H.264 in yuv420p needs even sides).

    Raises
    ------
    OutputError
        Another extension, naming the file and the choices; an odd size for MP4.
    MissingExtraError
        MP4 without the ``video`` extra (imageio-ffmpeg, which ships ffmpeg).
    """
    suffix = Path(path).suffix
    kind = ANIMATION_FORMATS.get(suffix.lower())
    if kind is None:
        what = Text(N_("as {suffix}"), suffix=repr(suffix)) if suffix else Text(N_("without an extension"))
        choices = ", ".join(ANIMATION_FORMATS)
        raise OutputError(Text(N_("{path}: cannot write an animation {what} (choose {choices})"),
                               path=show_path(path), what=what, choices=choices))
    if kind == "MP4":
        from bumpkit.errors import require_extra

        require_extra("imageio_ffmpeg", "video", Text(N_("{path}: writing MP4"), path=show_path(path)))
    if kind == "MP4" and size is not None and (size[0] % 2 or size[1] % 2):
        raise OutputError(Text(N_("{path}: an MP4 (H.264, yuv420p) needs an even width and height, not "
                                  "{width}x{height}"),
                               path=show_path(path), width=size[0], height=size[1]))
    return kind


def frame_count(fps: float, seconds: float) -> int:
    """Frames of an animation ``seconds`` long at ``fps``: ``max(1, round(fps * seconds))``."""
    return max(1, int(round(fps * seconds)))


def write_animation_file(path, frames: Iterable[np.ndarray], *, fps: float, seconds: float | None = None,
                         background: Sequence[float] = (1.0, 1.0, 1.0), protect: Sequence = ()) -> Path:
    """Write ``frames`` as the animation ``path`` names (:func:`animation_format`)."""
    if animation_format(path) == "GIF":
        return write_gif(path, frames, fps=fps, seconds=seconds, background=background, protect=protect)
    return write_mp4(path, frames, fps=fps, background=background, protect=protect)


def _rgb(frame: np.ndarray, background: Sequence[float]) -> np.ndarray:
    """An (H, W, 3|4) uint8 frame as RGB; alpha is composited over ``background``."""
    if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] not in (3, 4):
        raise ValueError(f"animation frames must be (H, W, 3|4) uint8, got {frame.shape} {frame.dtype}")
    if frame.shape[2] == 4:
        return over_background(frame, background)
    return np.ascontiguousarray(frame)


# --- GIF ------------------------------------------------------------------------------------


def gif_timeline(count: int, fps: float, seconds: float | None = None) -> list[tuple[int, int]]:
    """The GIF's frames as (index into the ``count`` frames, delay in centiseconds).

    GIF frame j shows frame ``round(j fps / r)`` from ``round(100 j / r)`` cs, with
    ``r = min(fps, 50)``; the last one lasts until ``round(100 seconds)`` cs (default
    ``seconds = count / fps``), so the delays sum to that exactly. A frame that would
    last under 2 cs (possible only at the very end) is left out, its time given to the
    one before.
    """
    if count < 1:
        raise ValueError("an animation needs at least one frame")
    seconds = count / fps if seconds is None else float(seconds)
    end = round(100 * seconds)
    rate = min(fps, GIF_MAX_FPS)
    starts: list[tuple[int, int]] = []
    for j in range(math.ceil(seconds * rate) + 1):
        index, start = round(j * fps / rate), round(100 * j / rate)
        if index >= count or (starts and start >= end):
            break
        if starts and start - starts[-1][1] < GIF_MIN_DELAY_CS:
            continue
        starts.append((index, start))
    while len(starts) > 1 and end - starts[-1][1] < GIF_MIN_DELAY_CS:
        starts.pop()
    ends = [start for _, start in starts[1:]] + [end]
    return [(index, stop - start) for (index, start), stop in zip(starts, ends)]


def write_gif(path, frames: Iterable[np.ndarray], *, fps: float = 30.0, seconds: float | None = None,
              background: Sequence[float] = (1.0, 1.0, 1.0), protect: Sequence = ()) -> Path:
    """Looping GIF timed by :func:`gif_timeline`; each frame quantised to 256 colours
    (Pillow's FASTOCTREE). ``seconds``: the animation's length (default: frames / fps)."""
    from PIL import Image

    path = Path(path)
    animation_format(path)
    frames = list(frames)
    timeline = gif_timeline(len(frames), fps, seconds)
    images = [Image.fromarray(_rgb(frames[index], background)).quantize(colors=256, method=Image.Quantize.FASTOCTREE)
              for index, _ in timeline]
    # Pillow takes milliseconds and stores int(ms / 10) cs: whole centiseconds go through exactly.
    durations = [10 * delay for _, delay in timeline]
    with atomic_output(path, protect=protect) as tmp:
        save_with_pillow(images[0], tmp, path, format="GIF", save_all=True, append_images=images[1:],
                         duration=durations, loop=0, optimize=False)
    return path


# --- MP4 ------------------------------------------------------------------------------------


def ffmpeg_executable() -> str:
    """The ffmpeg binary imageio-ffmpeg ships (or ``IMAGEIO_FFMPEG_EXE``)."""
    import imageio_ffmpeg

    return imageio_ffmpeg.get_ffmpeg_exe()


def _encoder_command(exe: str, size: tuple[int, int], fps: float, target: Path) -> list[str]:
    width, height = size
    return [exe, "-hide_banner", "-nostdin", "-loglevel", "error", "-y",
            "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{width}x{height}", "-r", f"{fps:.17g}", "-i", "pipe:0",
            "-an", "-c:v", "libx264", "-crf", str(_MP4_CRF), "-pix_fmt", "yuv420p", "-movflags", "+faststart",
            "-f", "mp4", str(target)]


_WRITE_ERRNOS = tuple(getattr(errno, name) for name in ("ENOSPC", "EDQUOT", "EFBIG", "EROFS", "EIO")
                      if hasattr(errno, name))


def _os_cause(message: str) -> str | None:
    """The operating system's reason a write failed when ``message`` quotes it
    (``"Error closing file: No space left on device"``), in lower case; else None."""
    text = message.lower()
    return next((os.strerror(code).lower() for code in _WRITE_ERRNOS if os.strerror(code).lower() in text), None)


def _last_line(stream) -> str:
    stream.seek(0)
    lines = [line.strip() for line in stream.read().decode(errors="replace").splitlines() if line.strip()]
    return lines[-1] if lines else "no message"


def write_mp4(path, frames: Iterable[np.ndarray], *, fps: float = 30.0,
              background: Sequence[float] = (1.0, 1.0, 1.0), protect: Sequence = ()) -> Path:
    """H.264 MP4 (yuv420p, so players everywhere open it) holding exactly the given frames.

    Raises
    ------
    OutputError
        Frame sides not even; ffmpeg missing, failing (its last message is quoted) or
        writing another number of frames than given. No file is left behind then.
    """
    path = Path(path)
    animation_format(path)
    stream = iter(frames)
    first = next(stream, None)
    if first is None:
        raise ValueError("an animation needs at least one frame")
    first = _rgb(first, background)
    size = (first.shape[1], first.shape[0])
    animation_format(path, size=size)
    with atomic_output(path, protect=protect) as tmp, tempfile.TemporaryFile() as messages:
        written = _encode(path, tmp, first, stream, size, fps, background, messages)
        _check_frame_count(path, tmp, written)
    return path


def _encode(path: Path, tmp: Path, first: np.ndarray, rest, size, fps: float, background, messages) -> int:
    """Pipe the frames into ffmpeg; the number of frames written. ffmpeg's messages go to a
    file, not a pipe, so a chatty encoder can never block the writer."""
    command = _encoder_command(ffmpeg_executable(), size, fps, tmp)
    try:
        process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=messages)
    except OSError as exc:
        raise OutputError(Text(N_("{path}: cannot start the MP4 encoder: {problem}"),
                               path=show_path(path), problem=describe(exc))) from exc
    written, stopped = 0, False
    try:
        frame = first
        while frame is not None:
            if frame.shape[:2] != first.shape[:2]:
                raise ValueError(f"animation frames must all be {size[0]}x{size[1]}, frame {written} is "
                                 f"{frame.shape[1]}x{frame.shape[0]}")
            try:
                process.stdin.write(frame.tobytes())
            except BrokenPipeError:
                stopped = True  # ffmpeg quit: its exit status and message tell why
                break
            written += 1
            following = next(rest, None)
            frame = None if following is None else _rgb(following, background)
        try:
            process.stdin.close()
        except BrokenPipeError:
            pass
        status = process.wait()
    except BaseException:
        process.kill()
        process.wait()
        raise
    if status != 0:
        said = _last_line(messages)
        cause = _os_cause(said)
        if cause is not None:  # ffmpeg's own words for a full disk, a quota, ...
            raise cannot_write(path, cause)
        raise OutputError(Text(N_("{path}: the MP4 encoder failed (ffmpeg exit status {status}): {said}"),
                               path=show_path(path), status=status, said=said))
    if stopped:
        raise OutputError(Text(N_("{path}: the MP4 encoder stopped reading after {written} frames"),
                               path=show_path(path), written=written))
    return written


def _check_frame_count(path: Path, tmp: Path, written: int) -> None:
    import imageio_ffmpeg

    try:
        found = imageio_ffmpeg.count_frames_and_secs(str(tmp))[0]
    except (RuntimeError, OSError, ValueError) as exc:
        raise OutputError(Text(N_("{path}: the MP4 encoder wrote an unreadable file: {problem}"),
                               path=show_path(path), problem=describe(exc))) from exc
    if found != written:
        raise OutputError(Text(N_("{path}: the MP4 encoder wrote {found} of {written} frames"),
                               path=show_path(path), found=found, written=written))
