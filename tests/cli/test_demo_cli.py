"""``bumpkit demo``: the comparison and the turntable animation, with values checked."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpkit.cli import main


@pytest.mark.gl
def test_demo_writes_comparison_mp4_and_gif(tmp_path, capsys):
    out_dir = tmp_path / "demo"
    code = main(["demo", "--output-dir", str(out_dir), "--size", "128x96", "--fps", "6"])
    out, err = capsys.readouterr()
    assert code == 0, err
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == ["compare.png", "turntable.gif", "turntable.mp4"]
    for name in names:
        assert str(out_dir / name) in out
    sheet = np.asarray(Image.open(out_dir / "compare.png"))
    assert sheet.shape[1] > 2 * 128 and sheet.shape[0] > 96
    gif = Image.open(out_dir / "turntable.gif")
    assert gif.n_frames == 30  # 5 s at 6 fps
    assert gif.size == (64, 48)
    import imageio.v3 as iio

    frames = iio.imread(out_dir / "turntable.mp4", plugin="FFMPEG")
    assert frames.shape[0] == 30 and frames.shape[1:3] == (96, 128)
    # frames differ: the planet turns
    assert np.abs(frames[0].astype(int) - frames[3].astype(int)).mean() > 1
