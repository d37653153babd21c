"""A movie of a run from its GSD frames: MP4 where ffmpeg is installed, GIF otherwise."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from matplotlib.animation import FFMpegWriter, PillowWriter
from matplotlib.figure import Figure

from turnover.config import Config
from turnover.io.trajectory import frame_count, read_frame

__all__ = ["movie"]


def movie(
    trajectory: str | os.PathLike[str],
    config: Config,
    out: str | os.PathLike[str],
    *,
    fps: int = 8,
    color_by: str = "clone",
    max_frames: int = 400,
    dpi: int = 100,
) -> Path:
    """Render the frames of `trajectory` (a run's trajectory.gsd) as cells coloured by clone
    (dead ones shaded by S) or by orientation, one frame per snapshot.

    `out` without a suffix gets ``.mp4`` when ffmpeg is on the PATH and ``.gif`` otherwise;
    with a suffix that format is used (``.mp4`` needs ffmpeg). At most `max_frames` frames,
    evenly spaced. Returns the path written (atomically).
    """
    from turnover.plot import draw_cells

    out = Path(out)
    if out.suffix == "":
        out = out.with_suffix(".mp4" if shutil.which("ffmpeg") else ".gif")
    if out.suffix not in (".mp4", ".gif"):
        raise ValueError(f"{out}: a movie is .mp4 or .gif")
    if out.suffix == ".mp4" and not shutil.which("ffmpeg"):
        raise ValueError(f"{out}: MP4 needs ffmpeg on the PATH; write a .gif instead")
    n = frame_count(trajectory)
    if n == 0:
        raise ValueError(f"{trajectory}: no frames")
    step = max(1, -(-n // max_frames))
    writer = FFMpegWriter(fps=fps) if out.suffix == ".mp4" else PillowWriter(fps=fps)
    fig = Figure(figsize=(6.0, 6.0) if config.domain.dimension == 2 else (12, 2))
    ax = fig.add_subplot()
    # the writers pick the format from the file name, so the partial file keeps the suffix
    partial = out.with_name(f".{out.stem}.partial{out.suffix}")
    try:
        with writer.saving(fig, str(partial), dpi):
            for i in range(0, n, step):
                state = read_frame(trajectory, i)
                ax.clear()
                draw_cells(ax, state, config, color_by=color_by, ticks=False)
                alive = int(state.alive.sum())
                ax.set_title(f"t = {state.time:.0f}, {alive} alive cells", fontsize=9)
                writer.grab_frame()
        os.replace(partial, out)
    finally:
        partial.unlink(missing_ok=True)
    return out
