"""The video job: a side-by-side GIF of two policies, one palette for every frame; bad options named."""

import numpy as np
import pytest
from PIL import Image, ImageSequence

from biped_slope_env.errors import UsageError
from biped_slope_env.experiments.video import record_video, write_gif


def test_gif_frames_share_one_palette(tmp_path):
    rng = np.random.default_rng(0)
    frames = [rng.integers(0, 255, (20, 30, 3), dtype=np.uint8) for _ in range(4)]
    out = tmp_path / "a.gif"
    write_gif(out, frames, fps=10.0, colors=16)
    im = Image.open(out)
    assert im.n_frames == 4 and im.size == (30, 20)
    for f in ImageSequence.Iterator(im):
        assert len(f.convert("RGB").getcolors(256)) <= 16


def test_side_by_side_clip(tmp_path):
    r = record_video(
        tmp_path / "v.gif", policy="cop", versus="hold", slope_deg=2.0, seconds=0.3, fps=10.0,
        width=64, height=64, colors=8,
    )  # fmt: skip
    im = Image.open(r["out"])
    assert im.size == (128, 64) and im.n_frames == r["frames"] >= 3
    assert r["end_reason"] == "time_limit" and r["versus_end_reason"] == "time_limit"


@pytest.mark.parametrize(
    "kw, match", [({"colors": 1}, "colors"), ({"fps": 0.0}, "fps"), ({"width": 10}, "width")]
)
def test_bad_options_are_named(tmp_path, kw, match):
    with pytest.raises(UsageError, match=match):
        record_video(tmp_path / "v.gif", seconds=0.1, **kw)
