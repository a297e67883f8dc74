"""Animation files: what their names say, timed as the cycle, every frame there, failures reported.

GIF timing is read back frame by frame with Pillow (``info["duration"]``, milliseconds
from the file's centisecond delays) and MP4 frames are counted by ffmpeg in the file.
"""

from __future__ import annotations

import stat
import sys

import numpy as np
import pytest
from PIL import Image

from bumpkit import animation
from bumpkit.animation import animation_format, frame_count, gif_timeline, write_animation_file, write_gif, write_mp4
from bumpkit.errors import OutputError

CYCLE = 5.0  # ggsample09's cycle, seconds
FPS = [1, 7, 12, 24, 25, 30, 60]


def numbered_frames(count: int, size=(16, 12), channels: int = 3) -> list[np.ndarray]:
    """Frames whose flat colour encodes their number (no two alike, so no encoder merges them)."""
    width, height = size
    frames = []
    for k in range(count):
        colour = [k % 256, (k // 256) * 64, 255 - k % 256, 255][:channels]
        frames.append(np.broadcast_to(np.array(colour, np.uint8), (height, width, channels)).copy())
    return frames


def frame_number(pixel) -> int:
    return int(pixel[0]) + 256 * (int(pixel[1]) // 64)


def read_gif(path) -> list[tuple[int, int]]:
    """(frame number shown, duration in ms) per GIF frame, as Pillow reads the file."""
    shown = []
    with Image.open(path) as gif:
        for index in range(gif.n_frames):
            gif.seek(index)
            shown.append((frame_number(np.asarray(gif.convert("RGB"))[0, 0]), gif.info["duration"]))
    return shown


@pytest.mark.parametrize("fps", FPS)
def test_gif_durations_add_up_to_the_cycle(tmp_path, fps):
    count = frame_count(fps, CYCLE)
    path = write_gif(tmp_path / "a.gif", numbered_frames(count), fps=fps, seconds=CYCLE)
    assert path.read_bytes()[:6] == b"GIF89a"
    shown = read_gif(path)
    durations = [ms for _, ms in shown]
    assert sum(durations) == 1000 * CYCLE
    assert min(durations) >= 20  # browsers show delays under 2 cs as 10 cs
    starts = np.cumsum([0] + durations[:-1]) / 1000.0
    if fps <= 50:
        assert [k for k, _ in shown] == list(range(count))  # every frame, in order
        # each frame starts within half a centisecond of its time k / fps
        assert np.abs(starts - np.arange(count) / fps).max() <= 0.005 + 1e-9
    else:
        # faster than GIF can show: every frame on screen is the one nearest in time
        assert len(shown) == 50 * CYCLE and set(durations) == {20}
        times = np.array([k for k, _ in shown]) / fps
        assert np.abs(times - starts).max() <= 0.5 / fps + 1e-9


@pytest.mark.parametrize("fps", [7.3, 29.97, 48, 100, 144])
def test_gif_timeline_sums_to_the_length_for_odd_rates(fps):
    for seconds in (0.5, 1.0, 2.37, 5.0):
        count = frame_count(fps, seconds)
        timeline = gif_timeline(count, fps, seconds)
        delays = [d for _, d in timeline]
        assert sum(delays) == round(100 * seconds)
        assert min(delays) >= 2
        frames = [k for k, _ in timeline]
        assert frames == sorted(set(frames)) and frames[0] == 0 and frames[-1] < count


def test_gif_of_a_still_picture_still_lasts_the_cycle(tmp_path):
    still = numbered_frames(1) * frame_count(30, CYCLE)  # Pillow merges identical frames
    path = write_gif(tmp_path / "still.gif", still, fps=30, seconds=CYCLE)
    assert sum(ms for _, ms in read_gif(path)) == 5000


def test_gif_composites_alpha_over_the_background(tmp_path):
    frames = numbered_frames(2, channels=4)
    for frame in frames:
        frame[..., 3] = 0
    path = write_gif(tmp_path / "a.gif", frames, fps=2, background=(0.0, 1.0, 0.0))
    with Image.open(path) as gif:
        assert tuple(np.asarray(gif.convert("RGB"))[0, 0]) == (0, 255, 0)


def _count_frames(path) -> tuple[int, float]:
    import imageio_ffmpeg

    return imageio_ffmpeg.count_frames_and_secs(str(path))


@pytest.mark.parametrize("fps, seconds", [(7, 1.0), (24, 1.0), (25, 0.4), (30, 1.0), (60, 0.5), (29.97, 1.0)])
def test_mp4_holds_exactly_fps_times_seconds_frames(tmp_path, fps, seconds):
    count = frame_count(fps, seconds)
    # grey level 4 k: far enough apart to tell the frames apart after H.264
    frames = [np.full((48, 64, 3), 4 * k, np.uint8) for k in range(count)]
    path = write_mp4(tmp_path / "a.mp4", frames, fps=fps)
    assert path.read_bytes()[4:8] == b"ftyp"
    found, length = _count_frames(path)
    assert found == count
    assert abs(length - count / fps) < 0.5 / fps  # played at fps
    import imageio.v3 as iio

    decoded = iio.imread(path, plugin="FFMPEG")
    assert decoded.shape == (count, 48, 64, 3)
    numbers = np.rint(decoded[:, 24, 32].mean(axis=1) / 4.0)
    assert np.array_equal(numbers, np.arange(count))  # in order, none lost or doubled


def test_mp4_of_odd_size_is_refused_before_encoding(tmp_path):
    with pytest.raises(OutputError) as caught:
        write_mp4(tmp_path / "odd.mp4", numbered_frames(3, size=(15, 12)), fps=30)
    assert "even width and height" in str(caught.value) and "15x12" in str(caught.value)
    assert list(tmp_path.iterdir()) == []


def _fake_ffmpeg(folder, body: str):
    script = folder / "fake-ffmpeg"
    script.write_text(f"#!/bin/sh\ncat > /dev/null\n{body}\n")
    script.chmod(script.stat().st_mode | stat.S_IEXEC)
    return str(script)


@pytest.mark.skipif(sys.platform == "win32", reason="a shell script stands in for ffmpeg")
def test_a_failing_encoder_is_an_error_not_a_file(tmp_path, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    fake = _fake_ffmpeg(tmp_path, 'echo "[libx264] Error: something broke" >&2\nexit 1')
    monkeypatch.setattr(animation, "ffmpeg_executable", lambda: fake)
    with pytest.raises(OutputError) as caught:
        write_mp4(out / "a.mp4", numbered_frames(4, size=(64, 48)), fps=4)
    message = str(caught.value)
    assert message.startswith(str(out / "a.mp4")) and "\n" not in message
    assert "something broke" in message
    assert list(out.iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="a shell script stands in for ffmpeg")
def test_an_encoder_that_loses_frames_is_an_error(tmp_path, monkeypatch):
    import imageio_ffmpeg

    real = imageio_ffmpeg.get_ffmpeg_exe()
    out = tmp_path / "out"
    out.mkdir()
    # exits 0 with a valid one-frame MP4 at the output path (the last argument)
    body = ('for last; do :; done\n'
            f'exec "{real}" -loglevel error -y -f lavfi -i color=c=red:s=64x48:d=0.04 -frames:v 1 '
            '-c:v libx264 -pix_fmt yuv420p -f mp4 "$last"')
    monkeypatch.setattr(animation, "ffmpeg_executable", lambda: _fake_ffmpeg(tmp_path, body))
    with pytest.raises(OutputError, match="1 of 4 frames"):
        write_mp4(out / "a.mp4", numbered_frames(4, size=(64, 48)), fps=4)
    assert list(out.iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="a shell script stands in for ffmpeg")
@pytest.mark.parametrize("frames", [2, 200])  # within the pipe's buffer, and beyond it
def test_an_encoder_that_quits_with_success_unread_is_an_error(tmp_path, monkeypatch, frames):
    out = tmp_path / "out"
    out.mkdir()
    script = tmp_path / "quitter"
    script.write_text("#!/bin/sh\nexit 0\n")
    script.chmod(script.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setattr(animation, "ffmpeg_executable", lambda: str(script))
    with pytest.raises(OutputError, match="stopped reading|unreadable file"):
        write_mp4(out / "a.mp4", numbered_frames(frames, size=(64, 48)), fps=30)
    assert list(out.iterdir()) == []


def test_a_vanished_encoder_is_an_error(tmp_path, monkeypatch):
    monkeypatch.setattr(animation, "ffmpeg_executable", lambda: str(tmp_path / "no-such-ffmpeg"))
    with pytest.raises(OutputError, match="cannot start the MP4 encoder"):
        write_mp4(tmp_path / "a.mp4", numbered_frames(2, size=(64, 48)), fps=2)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix, magic", [(".gif", lambda b: b[:6] == b"GIF89a"), (".GIF", lambda b: b[:6] == b"GIF89a"),
                                           (".mp4", lambda b: b[4:8] == b"ftyp"), (".MP4", lambda b: b[4:8] == b"ftyp")])
def test_animation_files_are_what_their_names_say(tmp_path, suffix, magic):
    path = write_animation_file(tmp_path / f"a{suffix}", numbered_frames(3, size=(32, 24)), fps=3, seconds=1.0)
    assert magic(path.read_bytes()[:16])
    assert animation_format(path) in ("GIF", "MP4")


@pytest.mark.parametrize("name", ["a.avi", "a.webm", "a.png", "a.gif.tmp", "a"])
def test_other_animation_names_are_refused_and_nothing_is_written(tmp_path, name):
    path = tmp_path / name
    with pytest.raises(OutputError) as caught:
        animation_format(path)
    message = str(caught.value)
    assert message.startswith(str(path)) and "\n" not in message and ".mp4" in message and ".gif" in message
    with pytest.raises(OutputError):
        write_animation_file(path, numbered_frames(2), fps=2, seconds=1.0)
    assert list(tmp_path.iterdir()) == []


def test_mp4_size_is_checked_by_name_before_any_frame(tmp_path):
    with pytest.raises(OutputError, match="even width and height"):
        animation_format(tmp_path / "a.mp4", size=(65, 48))
    assert animation_format(tmp_path / "a.gif", size=(65, 47)) == "GIF"


def test_frame_count_is_fps_times_seconds():
    assert [frame_count(fps, CYCLE) for fps in FPS] == [5 * fps for fps in FPS]
    assert frame_count(30, 0.001) == 1
