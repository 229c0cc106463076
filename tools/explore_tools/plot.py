"""Pictures of a run: the world and the robot's true path, like the paper's Figure 5.

    python -m explore_tools.plot RUN_DIR [--world FILE] [--png FILE]

Opaque obstacles are drawn solid, transparent ones hatched; landmarks are crosses with their ids,
coloured by their final state from summary.json; the true path comes from EXPLORE_TRUTH in the
run's log, drawn dark and thick while the robot travels between obstacles (commanded state
TRAVEL or APPROACH in EXPLORE_CMD, matched to the truth by seq) and light while it
circumnavigates; red dots are where the robot's landmark observations put it (range and bearing
in the landmark's frame, carried into the world with the landmark's true pose). An SVG of the
same basename is written beside the PNG.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

import lcm

from explore_tools import lcmtypes
from explore_tools import world as worldmod

STATE_COLOURS = {"visited": "tab:green", "unreachable": "tab:orange", "lost": "tab:red",
                 "unseen": "tab:gray", "seen": "tab:blue"}


def true_path(log: Path, channel: Optional[str] = None) -> List[Tuple[float, float, float]]:
    """(x, y, theta) of every truth message in the log, in order (on ``channel``, default the
    project's truth channel)."""
    if channel is None:
        channel = lcmtypes.channels.TRUTH
    truth_t = lcmtypes.explore.truth_t
    out: List[Tuple[float, float, float]] = []
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel == channel:
            try:
                t = truth_t.decode(ev.data)
            except Exception:
                continue
            out.append((t.x_m, t.y_m, t.theta_rad))
    return out


def draw_world(ax, w: worldmod.World, states: Optional[Dict[int, str]] = None) -> None:
    import matplotlib.patches as mp
    for o in w.obstacles:
        opaque = o.kind == "opaque"
        style = dict(facecolor="0.35" if opaque else "none", edgecolor="0.2",
                     hatch=None if opaque else "///", lw=1.0)
        if o.polygon is not None:
            if _inside(o.polygon, w.start[0], w.start[1]):  # the room's outer wall: outline only
                poly = mp.Polygon(o.polygon, closed=True, facecolor="none", edgecolor="0.2", lw=2.0)
            else:
                poly = mp.Polygon(o.polygon, closed=True, **style)
            ax.add_patch(poly)
        else:
            ax.add_patch(mp.Circle(o.center, o.radius, **style))
    for l in w.landmarks:
        colour = STATE_COLOURS.get((states or {}).get(l.id, "unseen"), "tab:gray")
        ax.plot(*l.position, marker="x", color=colour, ms=8, mew=2)
        ax.annotate(str(l.id), l.position, xytext=(4, 4), textcoords="offset points", fontsize=8)


def _inside(poly: List[Tuple[float, float]], x: float, y: float) -> bool:
    inside = False
    n = len(poly)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


STATE_ORDER = ["visited", "seen", "unreachable", "lost", "unseen"]


def travel_states() -> Tuple[int, int]:
    """The motion_cmd_t states of travelling between obstacles (TRAVEL, APPROACH)."""
    return (lcmtypes.motion_cmd_t.STATE_TRAVEL, lcmtypes.motion_cmd_t.STATE_APPROACH)


def circumnavigate_state() -> int:
    """The motion_cmd_t state of following a boundary (CIRCUMNAVIGATE)."""
    return lcmtypes.motion_cmd_t.STATE_CIRCUMNAVIGATE


#: This module's constants taken from the generated types, made on first use by the PEP 562
#: __getattr__ below, so that importing the module and ``--help`` need no build:
#: TRAVEL_STATES = travel_states(), CIRCUMNAVIGATE_STATE = circumnavigate_state().
_LAZY: Dict[str, Callable[[], object]] = {
    "TRAVEL_STATES": travel_states,
    "CIRCUMNAVIGATE_STATE": circumnavigate_state,
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        value = globals()[name] = _LAZY[name]()
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _events(log: Path, channels) -> List[Tuple[str, bytes]]:
    return [(ev.channel, ev.data) for ev in lcm.EventLog(str(log), "r") if ev.channel in channels]


def true_positions(run_dir: Path) -> Dict[int, Tuple[float, float, float]]:
    """seq -> (x, y, theta) of the robot's true pose, from EXPLORE_TRUTH."""
    truth_t = lcmtypes.explore.truth_t
    out: Dict[int, Tuple[float, float, float]] = {}
    for _, data in _events(Path(run_dir) / "log.lcm", {lcmtypes.channels.TRUTH}):
        try:
            t = truth_t.decode(data)
        except Exception:
            continue
        out[int(t.seq)] = (t.x_m, t.y_m, t.theta_rad)
    return out


def believed_positions(run_dir: Path, w: worldmod.World) -> List[Tuple[int, float, float]]:
    """(seq, x, y) of the robot as its observations put it, one per sensor frame with an
    observation: the pose (r, bearing) in the observed landmark's frame, carried into the world
    with that landmark's true pose. With several observations in a frame, the nearest landmark
    (smallest range, so tightest bounds) is used."""
    frame_t = lcmtypes.explore.sensor_frame_t
    out: List[Tuple[int, float, float]] = []
    for _, data in _events(Path(run_dir) / "log.lcm", {lcmtypes.channels.SENSOR}):
        try:
            f = frame_t.decode(data)
        except Exception:
            continue
        best = None
        for o in f.obs[:max(0, min(f.obs_count, len(f.obs)))]:
            lm = w.landmark(o.id)
            if lm is None or not math.isfinite(o.range_m) or not math.isfinite(o.bearing_rad):
                continue
            if best is None or o.range_m < best[0].range_m:
                best = (o, lm)
        if best is None:
            continue
        o, lm = best
        a = lm.facing_rad + o.bearing_rad
        out.append((int(f.seq), lm.position[0] + o.range_m * math.cos(a),
                    lm.position[1] + o.range_m * math.sin(a)))
    return out


def commanded_states(run_dir: Path) -> Dict[int, int]:
    """seq -> the explorer state of the motion command answering that frame (the command channel)."""
    cmd_t = lcmtypes.explore.motion_cmd_t
    out: Dict[int, int] = {}
    for _, data in _events(Path(run_dir) / "log.lcm", {lcmtypes.channels.CMD}):
        try:
            c = cmd_t.decode(data)
        except Exception:
            continue
        out[int(c.seq)] = int(c.state)
    return out


def _segments(seqs: List[int], pos: Dict[int, Tuple[float, float, float]], states: Dict[int, int]):
    """Split the true path into runs of one drawing class: 'travel', 'circ' or 'other'."""
    travel, circumnavigate = travel_states(), circumnavigate_state()

    def cls(seq: int, last: str) -> str:
        s = states.get(seq)
        if s is None:
            return last
        if s in travel:
            return "travel"
        if s == circumnavigate:
            return "circ"
        return "other"
    runs: List[Tuple[str, List[Tuple[float, float]]]] = []
    last = "other"
    for seq in seqs:
        c = cls(seq, last)
        p = pos[seq][:2]
        if runs and runs[-1][0] == c:
            runs[-1][1].append(p)
        else:
            if runs:
                runs[-1][1].append(p)  # join the runs without a gap
            runs.append((c, [p]))
        last = c
    return runs


def control_events(run_dir: Path) -> List[Tuple[float, str]]:
    """(t s, what) of every operator command of the run's log (EXPLORE_CONTROL), in order."""
    control_t = lcmtypes.explore.control_t
    names = {v: k[len("CMD_"):].lower().replace("_", " ") for k, v in vars(control_t).items() if k.startswith("CMD_")}
    out: List[Tuple[float, str]] = []
    for ev in lcm.EventLog(str(Path(run_dir) / "log.lcm"), "r"):
        if ev.channel != lcmtypes.channels.CONTROL:
            continue
        try:
            c = control_t.decode(ev.data)
        except Exception:
            continue
        name = names.get(c.cmd, f"command {c.cmd}")
        out.append((ev.timestamp / 1e6, name + (f" {c.arg}" if c.cmd == 2 else "")))
    return out


def _at_time(pos: Dict[int, Tuple[float, float, float]], t_s: float, period_s: float = 0.1):
    """The true position nearest simulated time t_s (frame k is at (k - 1) periods)."""
    k = int(round(t_s / period_s)) + 1
    if not pos:
        return None
    near = min(pos, key=lambda s: abs(s - k))
    return pos[near]


def draw_run(run_dir: Path, world_file: Optional[Path] = None, png: Optional[Path] = None) -> Path:
    """Draw the run in ``run_dir`` over its world like the paper's Figure 5; writes the PNG and
    an SVG of the same basename, and returns the PNG written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    wf = world_file or Path(summary.get("world_file", ""))
    w = worldmod.load(wf)
    states = {l["id"]: l["state"] for l in summary.get("landmarks", [])}
    pos = true_positions(run_dir)
    cmds = commanded_states(run_dir)
    believed = believed_positions(run_dir, w)
    seqs = sorted(pos)
    if not seqs:  # a log whose truth lacks seq: fall back to message order
        path = true_path(run_dir / "log.lcm")
        pos = {i: p for i, p in enumerate(path)}
        seqs = list(range(len(path)))

    fig, ax = plt.subplots(figsize=(12, 7.5))
    draw_world(ax, w, states)
    style = {"travel": dict(color="#08306b", lw=2.6, alpha=1.0, zorder=4),
             "circ": dict(color="#6baed6", lw=1.4, alpha=0.9, zorder=3),
             "other": dict(color="#9e9ac8", lw=1.0, alpha=0.8, zorder=3)}
    for c, pts in _segments(seqs, pos, cmds):
        if len(pts) >= 2:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], solid_capstyle="round", **style[c])
    if believed:
        ax.scatter([b[1] for b in believed], [b[2] for b in believed], s=3, color="tab:red",
                   alpha=0.5, zorder=5, linewidths=0)
    if seqs:
        ax.plot(*pos[seqs[0]][:2], "o", color="k", ms=7, zorder=6)
        ax.plot(*pos[seqs[-1]][:2], "s", color="k", ms=6, zorder=6)
    # where the operator's commands and the restarts came: a marker and a label at the true position
    marks = list(control_events(run_dir))
    for r in summary.get("restarts") or []:
        marks.append(((r.get("snapshot_frames") or 0) * 0.1, "restart"))
    spots: List[Tuple[float, float, List[str]]] = []  # marks at one place (a pause and its resume) share a label
    for t_s, what in sorted(marks):
        p = _at_time(pos, t_s)
        if p is None:
            continue
        near = next((sp for sp in spots if math.dist(sp[:2], p[:2]) < 0.3), None)
        if near is None:
            spots.append((p[0], p[1], [f"{what} ({t_s:.0f} s)"]))
        else:
            near[2].append(f"{what} ({t_s:.0f} s)")
    for x, y, texts in spots:
        ax.plot(x, y, marker="D", color="darkorange", mec="k", ms=7, zorder=7)
        ax.annotate(", ".join(texts), (x, y), xytext=(6, -12), textcoords="offset points",
                    fontsize=8, color="k", zorder=8,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="darkorange", alpha=0.85))

    handles = [Line2D([], [], label=f"landmark: {s}", marker="x", ls="", color=STATE_COLOURS[s], ms=8, mew=2)
               for s in STATE_ORDER if s in set(states.values()) or s in ("visited", "seen")]
    handles += [Line2D([], [], label="true path: travel/approach", **{k: v for k, v in style["travel"].items() if k != "zorder"}),
                Line2D([], [], label="true path: circumnavigate", **{k: v for k, v in style["circ"].items() if k != "zorder"}),
                Line2D([], [], label="true path: other states", **{k: v for k, v in style["other"].items() if k != "zorder"}),
                Line2D([], [], label="believed position (from landmark)", marker="o", ls="", color="tab:red", ms=3),
                Line2D([], [], label="start", marker="o", ls="", color="k"),
                Line2D([], [], label="end", marker="s", ls="", color="k")]
    if marks:
        handles.append(Line2D([], [], label="operator command / restart", marker="D", ls="", color="darkorange",
                              mec="k", ms=7))
    import matplotlib.patches as mp
    handles += [mp.Patch(facecolor="0.35", edgecolor="0.2", label="opaque obstacle"),
                mp.Patch(facecolor="none", edgecolor="0.2", hatch="///", label="transparent obstacle")]
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{summary.get('world')} seed {summary.get('seed')}: {summary.get('outcome')}, "
                 f"{summary.get('path_length_m', 0):.1f} m in {summary.get('sim_time_s', 0):.0f} s")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    out = Path(png) if png else run_dir / "trajectory.png"
    fig.tight_layout()
    fig.savefig(out, dpi=110, bbox_inches="tight")
    fig.savefig(out.with_suffix(".svg"), bbox_inches="tight")
    plt.close(fig)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--world", type=Path, help="world file (default: the one named in summary.json)")
    ap.add_argument("--png", type=Path, help="picture to write (default RUN_DIR/trajectory.png; "
                    "an .svg of the same basename is written too)")
    args = ap.parse_args(argv)
    for need in ("summary.json", "log.lcm"):
        if not (args.run_dir / need).is_file():
            print(f"plot: {args.run_dir / need} is missing", file=sys.stderr)
            return 2
    try:
        print(draw_run(args.run_dir, args.world, args.png))
    except (OSError, ValueError, lcmtypes.LcmTypesNotBuilt) as e:  # a world file that is not one
        # (world.WorldFileError), a bad summary, the LCM types not built (the message says how)
        print(f"plot: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
