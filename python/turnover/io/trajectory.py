"""Snapshots of the full state as a GSD trajectory (hoomd schema), readable by OVITO.

Each frame holds the cells present at one time, drawn as their nodes: N = 2 x cells particles,
particle 2i the node P of cell i and 2i + 1 its node N, joined by one bond ("backbone"). The
particle type is the clone (types = clone names), the diameter 2R (1 in node diameters), z = 0
and ``configuration/dimensions = 2``. Positions follow HOOMD's convention of a box centred at
the origin: a periodic box [0, L) is shifted to [-L/2, L/2); the disk is centred at 0 in a box
of side 2 R_c + 4 (1D: a box of height 4). Positions are single precision.

Per-particle ``log/particles/*`` arrays, which OVITO loads as particle properties: ``clone``,
``alive``, ``degradation_scale`` (S), ``growth_progress`` (g), ``cell_id`` and ``orientation``
(the backbone angle phi). The exact cell table, in the engine's coordinates and double
precision, is in ``log/cells/*`` (one row per cell: id, parent, clone, center, angle,
separation, growth_progress, alive, death_time, and nodes as [x_P, y_P, x_N, y_N]) with
``log/time``; `read_frame` builds a `State` from it, so a run can start from any frame.

GSD is append-only: frames are buffered and committed by `TrajectoryWriter.flush`; a killed
writer leaves a file that holds the frames committed so far.
"""

from __future__ import annotations

import os
from pathlib import Path

import gsd.fl
import gsd.hoomd
import gsd.version
import numpy as np

from turnover._atomic import atomic_path
from turnover.config import Config
from turnover.state import State

BOND_TYPE = "backbone"
#: Margin around the disk (and height of the 1D box), in length units.
BOX_MARGIN = 4.0


def box(config: Config) -> tuple[np.ndarray, np.ndarray]:
    """HOOMD box [Lx, Ly, Lz = 0, 0, 0, 0] and its side lengths: a periodic axis is the
    period, an open one (the disk, the ring's height) spans the domain plus `BOX_MARGIN`."""
    domain = config.domain
    open_side = 2.0 * (domain.wall_radius or 0.0) + BOX_MARGIN
    lengths = np.array([p if p > 0 else open_side for p in domain.periods])
    return np.array([lengths[0], lengths[1], 0.0, 0.0, 0.0, 0.0]), lengths


def positions(nodes: np.ndarray, config: Config) -> np.ndarray:
    """Node positions (2n, 3) in the HOOMD box, single precision, z = 0: each periodic axis
    wrapped into [-L/2, L/2), an open axis as it is (the disk is centred at the origin)."""
    flat = nodes.reshape(-1, 2)
    out = np.zeros((flat.shape[0], 3), dtype=np.float32)
    _, lengths = box(config)
    for a, periodic in enumerate(config.domain.periodic):
        if not periodic:
            out[:, a] = flat[:, a]
            continue
        half = np.float32(lengths[a] / 2)
        shifted = (np.mod(flat[:, a], lengths[a]) - lengths[a] / 2).astype(np.float32)
        shifted[shifted >= half] = -half  # rounding to float32 may land on +L/2
        out[:, a] = shifted
    return out


def make_frame(state: State, degradation_scales: np.ndarray, config: Config, step: int):
    """The GSD frame of one state; `degradation_scales` are S_i in the order of the cells."""
    n = len(state)
    names = [c["name"] for c in config.clones]
    node_radius = float(config.model["node_radius"])
    frame = gsd.hoomd.Frame()
    frame.configuration.step = int(step)
    frame.configuration.dimensions = 2
    frame.configuration.box = box(config)[0]
    frame.particles.N = 2 * n
    frame.particles.types = names
    frame.particles.typeid = np.repeat(state.clone, 2).astype(np.uint32)
    frame.particles.position = positions(state.nodes, config)
    frame.particles.diameter = np.full(2 * n, 2.0 * node_radius, dtype=np.float32)
    frame.bonds.N = n
    frame.bonds.types = [BOND_TYPE]
    frame.bonds.typeid = np.zeros(n, dtype=np.uint32)
    frame.bonds.group = np.arange(2 * n, dtype=np.uint32).reshape(n, 2)

    def per_node(values: np.ndarray, dtype: type[np.generic]) -> np.ndarray:
        return np.repeat(np.asarray(values), 2).astype(dtype)

    scales = np.asarray(degradation_scales, dtype=np.float64)
    if scales.shape != (n,):
        raise ValueError(f"degradation_scales has shape {scales.shape}; expected ({n},)")
    frame.log = {
        "time": np.array([state.time], dtype=np.float64),
        "particles/clone": per_node(state.clone, np.int32),
        "particles/alive": per_node(state.alive, np.int32),
        "particles/degradation_scale": per_node(scales, np.float32),
        "particles/growth_progress": per_node(state.growth_progress, np.float32),
        "particles/cell_id": per_node(state.id, np.int64),
        "particles/orientation": per_node(state.angle, np.float32),
        "cells/id": state.id.astype(np.int64),
        "cells/parent": state.parent.astype(np.int64),
        "cells/clone": state.clone.astype(np.int64),
        "cells/center": state.center.astype(np.float64),
        "cells/angle": state.angle.astype(np.float64),
        "cells/separation": state.separation.astype(np.float64),
        "cells/growth_progress": state.growth_progress.astype(np.float64),
        "cells/alive": state.alive.astype(np.uint8),
        "cells/death_time": state.death_time.astype(np.float64),
        "cells/polarity": state.polarity.astype(np.float64),
        "cells/nodes": state.nodes.reshape(n, 4).astype(np.float64),
    }
    return frame


class TrajectoryWriter:
    """Appends frames to a GSD file; `flush` commits the buffered ones to disk.

    ``append=False`` starts a new file (replacing one that exists), ``append=True`` adds to
    an existing one (or creates it).
    """

    def __init__(self, path: str | os.PathLike[str], config: Config, *, append: bool) -> None:
        self.path = Path(path)
        self._config = config
        self._file = gsd.hoomd.open(self.path, mode="a" if append else "w")

    def append(self, state: State, degradation_scales: np.ndarray, step: int) -> None:
        """Buffer one frame of `state` (`make_frame`); it is on disk after the next `flush`."""
        self._file.append(make_frame(state, degradation_scales, self._config, step))

    def flush(self) -> None:
        """Commit the buffered frames: they survive a kill from now on."""
        self._file.flush()

    def __len__(self) -> int:
        return len(self._file)

    def close(self) -> None:
        """Flush and close (safe to call twice)."""
        if self._file is not None:
            self._file.flush()
            self._file.close()
            self._file = None

    def __enter__(self) -> TrajectoryWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def frame_count(path: str | os.PathLike[str]) -> int:
    """Number of committed frames."""
    with gsd.fl.open(str(path), mode="r") as f:
        return int(f.nframes)


def frame_steps(path: str | os.PathLike[str]) -> np.ndarray:
    """``configuration/step`` of every frame (int64); read from the chunk index only."""
    with gsd.fl.open(str(path), mode="r") as f:
        steps = np.zeros(f.nframes, dtype=np.int64)
        for i in range(f.nframes):
            if f.chunk_exists(frame=i, name="configuration/step"):
                steps[i] = int(f.read_chunk(frame=i, name="configuration/step")[0])
            elif i > 0:
                steps[i] = steps[0]  # hoomd schema: a chunk left out repeats frame 0
    return steps


def keep_frames(path: str | os.PathLike[str], count: int) -> None:
    """Drop the frames after the first `count` by rewriting the file atomically (a raw copy
    of the kept frames' chunks); nothing is written if there are no more than `count`."""
    path = Path(path)
    with gsd.fl.open(str(path), mode="r") as src:
        if src.nframes <= count:
            return
        names = src.find_matching_chunk_names("")
        with (
            atomic_path(path) as tmp,
            gsd.fl.open(
                str(tmp),
                mode="w",
                application="gsd.hoomd " + gsd.version.version,
                schema="hoomd",
                schema_version=[2, 0],
            ) as dst,
        ):
            for i in range(count):
                for name in names:
                    if src.chunk_exists(frame=i, name=name):
                        dst.write_chunk(name, src.read_chunk(frame=i, name=name))
                dst.end_frame()


def read_frame(path: str | os.PathLike[str], index: int) -> State:
    """Frame `index` of a trajectory written by turnover, as a `State` (exact: from the
    double-precision cell table). Negative indices count from the end.

    ``Simulation.from_state(cfg, read_frame(path, i))`` starts a run from that frame.
    """
    path = Path(path)
    with gsd.hoomd.open(path, mode="r") as traj:
        count = len(traj)
        if not -count <= index < count:
            raise IndexError(f"{path}: frame {index} does not exist ({count} frames)")
        log = traj[index].log
    if "cells/id" not in log:
        raise ValueError(f"{path}: not a turnover trajectory (no log/cells table)")
    n = log["cells/id"].shape[0]
    return State(
        time=float(log["time"][0]),
        id=log["cells/id"],
        parent=log["cells/parent"],
        clone=log["cells/clone"],
        center=log["cells/center"].reshape(n, 2),
        angle=log["cells/angle"],
        separation=log["cells/separation"],
        growth_progress=log["cells/growth_progress"],
        alive=log["cells/alive"].astype(bool),
        death_time=log["cells/death_time"],
        # frames written before the polarity existed: None, a random one at from_state
        polarity=log.get("cells/polarity"),
        nodes=log["cells/nodes"].reshape(n, 2, 2),
    )
