"""Animations to files: MP4 through imageio-ffmpeg (which ships its own ffmpeg) and GIF
through Pillow's fast octree quantiser (imageio's default GIF quantiser is ~100x slower).

Both are written atomically: to a temporary file in the target folder, renamed at the end.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from bumpkit.errors import OutputError
from bumpkit.io import atomic_output


def _rgb(frame: np.ndarray) -> np.ndarray:
    """Frames are (H, W, 3|4) uint8; alpha is dropped (composited on nothing: the renders are opaque)."""
    if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] not in (3, 4):
        raise ValueError(f"animation frames must be (H, W, 3|4) uint8, got {frame.shape} {frame.dtype}")
    return np.ascontiguousarray(frame[..., :3])


def write_mp4(path, frames: Iterable[np.ndarray], *, fps: float = 30.0, protect: Sequence = ()) -> Path:
    """H.264 MP4 (yuv420p, so players everywhere open it); frame sides must be even."""
    import imageio.v2 as imageio

    path = Path(path)
    with atomic_output(path, protect=protect) as tmp:
        try:
            writer = imageio.get_writer(str(tmp), format="FFMPEG", fps=fps, codec="libx264",
                                        pixelformat="yuv420p", macro_block_size=2, quality=8)
        except Exception as exc:
            raise OutputError(f"{path}: cannot start the MP4 encoder: {' '.join(str(exc).split())}") from exc
        try:
            for frame in frames:
                writer.append_data(_rgb(frame))
        finally:
            writer.close()
    return path


def write_gif(path, frames: Iterable[np.ndarray], *, fps: float = 30.0, protect: Sequence = ()) -> Path:
    """Looping GIF; each frame quantised to 256 colours with Pillow's FASTOCTREE."""
    from PIL import Image

    path = Path(path)
    images = [Image.fromarray(_rgb(f)).quantize(colors=256, method=Image.Quantize.FASTOCTREE) for f in frames]
    if not images:
        raise ValueError("an animation needs at least one frame")
    # GIF delays are in hundredths of a second; Pillow takes milliseconds and rounds.
    duration = int(round(1000.0 / fps))
    with atomic_output(path, protect=protect) as tmp:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:], duration=duration, loop=0, optimize=False)
    return path
