"""The cost of an exploration against a lower bound from the ground truth.

    python -m explore_tools.efficiency RUN_DIR... [--standoff M] [--json FILE]

To classify every landmark the explorer must go round every C-space obstacle that bears one
(Taylor & Kriegman's circuit), and get from one to the next. The bound is

    the sum of the perimeters of the landmark-bearing C-space obstacles, each offset by the
    boundary-following distance (robot radius + standoff, the core's default standoff 0.15 m),
  + the shortest path from the start through all of those offset contours, with the straight-line
    distance between two contours (never more than the robot's way round whatever is between)

(shapely for the geometry, networkx for the tour: exact for up to 12 contours, else the minimum
spanning tree's weight, itself a lower bound of any path through them). The room wall, when it
bears landmarks, counts with the contour of the free space inside it. The ratio is the run's
path length (summary.json's path_length_m) over the bound: 1 would be a perfect exploration.
"""
from __future__ import annotations

import argparse
import itertools
import json
import math
import statistics
import sys
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from explore_tools import cspace
from explore_tools import world as worldmod

#: the core's default standoff (explorer_def_t.standoff_mm, 150 mm)
DEFAULT_STANDOFF_M = 0.15


def contours(w: worldmod.World, standoff: float = DEFAULT_STANDOFF_M):
    """The offset contours the explorer must follow: one shapely LineString per landmark-bearing
    C-space obstacle, keyed by the component's obstacle ids."""
    from shapely.geometry import Polygon
    from shapely.ops import unary_union
    follow = w.radius + standoff
    bearing = {l.obstacle for l in w.landmarks}
    wid = cspace.wall_id(w)
    comps = cspace.component_list(w)
    by_id = {o.id: o for o in w.obstacles}
    out: Dict[Tuple[str, ...], object] = {}
    for comp in comps:
        if not bearing.intersection(comp):
            continue
        if wid is not None and wid in comp:
            free = cspace.free_space(w, margin=standoff)
            if free.is_empty:
                continue
            out[comp] = free.exterior
        else:
            shape = unary_union([cspace.region(by_id[o]).buffer(follow, quad_segs=32) for o in comp])
            if isinstance(shape, Polygon):
                out[comp] = shape.exterior
            else:  # pieces apart at this offset: each is gone round
                out[comp] = unary_union([g.exterior for g in shape.geoms])
    return out


def _shortest_path_through(dist: List[List[float]]) -> float:
    """Shortest path from node 0 through every other node (Held-Karp), or the minimum spanning
    tree's weight when there are too many nodes."""
    n = len(dist)
    if n <= 1:
        return 0.0
    if n > 13:
        import networkx as nx
        g = nx.Graph()
        for i, j in itertools.combinations(range(n), 2):
            g.add_edge(i, j, weight=dist[i][j])
        return sum(d["weight"] for _, _, d in nx.minimum_spanning_tree(g).edges(data=True))
    m = n - 1
    best: Dict[Tuple[int, int], float] = {}
    for j in range(m):
        best[(1 << j, j)] = dist[0][j + 1]
    for size in range(2, m + 1):
        for subset in itertools.combinations(range(m), size):
            mask = sum(1 << j for j in subset)
            for j in subset:
                prev = mask & ~(1 << j)
                best[(mask, j)] = min(best[(prev, k)] + dist[k + 1][j + 1] for k in subset if k != j)
    full = (1 << m) - 1
    return min(best[(full, j)] for j in range(m))


def lower_bound(w: worldmod.World, standoff: float = DEFAULT_STANDOFF_M) -> Dict[str, object]:
    """The bound of the module's docstring: perimeters, tour, their sum (m), and the contours."""
    from shapely.geometry import Point
    cs = contours(w, standoff)
    perims = {"+".join(k): round(g.length, 4) for k, g in cs.items()}
    geoms = [Point(w.start[0], w.start[1])] + list(cs.values())
    dist = [[a.distance(b) for b in geoms] for a in geoms]
    tour = _shortest_path_through(dist)
    total = sum(g.length for g in cs.values()) + tour
    return {"perimeters_m": perims, "perimeter_sum_m": round(sum(perims.values()), 4),
            "tour_m": round(tour, 4), "bound_m": round(total, 4), "standoff_m": standoff,
            "tour_exact": len(geoms) <= 13}


def final_search(run: Path) -> Dict[str, float]:
    """Where a run's path went last: its true path length (the truth in log.lcm) and the part of
    it after the last status that changed what the explorer knew (landmarks known or visited), the
    final search that found nothing (its frontier trips until frontier_max_trips came up dry)."""
    import lcm
    from explore_tools import lcmtypes
    visited = lcmtypes.explore.landmark_report_t.STATE_VISITED
    path = mark = 0.0
    last = known = None
    for ev in lcm.EventLog(str(run / "log.lcm"), "r"):
        if ev.channel == lcmtypes.channels.TRUTH:
            try:
                t = lcmtypes.truth_t.decode(ev.data)
            except Exception:
                continue
            if last is not None:
                path += math.dist(last, (t.x_m, t.y_m))
            last = (t.x_m, t.y_m)
        elif ev.channel == lcmtypes.channels.STATUS:
            try:
                st = lcmtypes.explorer_status_t.decode(ev.data)
            except Exception:
                continue
            lms = list(st.landmarks)[:max(0, st.landmark_count)]
            k = (st.landmark_count, sum(1 for l in lms if l.state == visited))
            if k != known:
                known, mark = k, path
    return {"path_m": path, "final_search_m": path - mark}


def run_ratio(run: Path, standoff: float = DEFAULT_STANDOFF_M) -> Dict[str, object]:
    """The run's path length over its world's bound."""
    s = json.loads((run / "summary.json").read_text())
    wpath = Path(s["world_file"])
    if not wpath.is_absolute() and not wpath.exists():
        wpath = Path(__file__).resolve().parents[2] / wpath
    b = lower_bound(worldmod.load(wpath), standoff)
    path = float(s.get("path_length_m") or 0.0)
    return {"run": str(run), "world": s.get("world"), "outcome": s.get("outcome"), "path_m": path,
            "bound_m": b["bound_m"], "ratio": round(path / b["bound_m"], 4) if b["bound_m"] > 0 else None,
            "bound": b}


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="explore-efficiency", description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run directories (summary.json)")
    ap.add_argument("--standoff", type=float, default=DEFAULT_STANDOFF_M,
                    help=f"the boundary-following clearance, m (default {DEFAULT_STANDOFF_M}, the core's)")
    ap.add_argument("--json", type=Path, help="write the rows here too")
    args = ap.parse_args(argv)
    rows = []
    for run in args.runs:
        if not (run / "summary.json").is_file():
            print(f"explore-efficiency: {run}: no summary.json", file=sys.stderr)
            return 2
        try:
            rows.append(run_ratio(run, args.standoff))
        except (OSError, ValueError, KeyError) as e:
            print(f"explore-efficiency: {run}: {e}", file=sys.stderr)
            return 2
    print("| run | world | outcome | path m | bound m | ratio |")
    print("|---|---|---|---:|---:|---:|")
    for r in rows:
        print(f"| {Path(r['run']).name} | {r['world']} | {r['outcome']} | {r['path_m']:.1f} | "
              f"{r['bound_m']:.1f} | {r['ratio']} |")
    ratios = [r["ratio"] for r in rows if r["ratio"] is not None]
    if ratios:
        print(f"\nmedian ratio {statistics.median(ratios):.3f} over {len(ratios)} run(s)")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
