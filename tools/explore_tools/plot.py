"""Pictures of a run: the world and the robot's true path, like the paper's Figure 5.

    python -m explore_tools.plot RUN_DIR [--world FILE] [--png FILE]

Opaque obstacles are drawn solid, transparent ones hatched; landmarks are crosses with their ids,
coloured by their final state from summary.json; the true path comes from EXPLORE_TRUTH in the
run's log.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import lcm

from explore_tools import lcmtypes
from explore_tools import world as worldmod

STATE_COLOURS = {"visited": "tab:green", "unreachable": "tab:orange", "lost": "tab:red",
                 "unseen": "tab:gray", "seen": "tab:blue"}


def true_path(log: Path, channel: str = "EXPLORE_TRUTH") -> List[Tuple[float, float, float]]:
    """(x, y, theta) of every truth message in the log, in order."""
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


def draw_run(run_dir: Path, world_file: Optional[Path] = None, png: Optional[Path] = None) -> Path:
    """Draw the run in ``run_dir`` over its world; returns the PNG written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = json.loads((run_dir / "summary.json").read_text())
    wf = world_file or Path(summary.get("world_file", ""))
    w = worldmod.load(wf)
    states = {l["id"]: l["state"] for l in summary.get("landmarks", [])}
    path = true_path(run_dir / "log.lcm")
    fig, ax = plt.subplots(figsize=(10, 8))
    draw_world(ax, w, states)
    if path:
        ax.plot([p[0] for p in path], [p[1] for p in path], color="tab:blue", lw=1.2, label="true path")
        ax.plot(*path[0][:2], "o", color="tab:blue", label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{summary.get('world')} seed {summary.get('seed')}: {summary.get('outcome')}, "
                 f"{summary.get('path_length_m', 0):.1f} m in {summary.get('sim_time_s', 0):.0f} s")
    ax.legend(loc="upper right", fontsize=8)
    out = png or run_dir / "trajectory.png"
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--world", type=Path, help="world file (default: the one named in summary.json)")
    ap.add_argument("--png", type=Path, help="picture to write (default RUN_DIR/trajectory.png)")
    args = ap.parse_args(argv)
    for need in ("summary.json", "log.lcm"):
        if not (args.run_dir / need).is_file():
            print(f"plot: {args.run_dir / need} is missing", file=sys.stderr)
            return 2
    print(draw_run(args.run_dir, args.world, args.png))
    return 0


if __name__ == "__main__":
    sys.exit(main())
