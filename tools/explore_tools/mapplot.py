"""Pictures of what the robot built: landmark polar grids (the paper's Figure 4) and the place graph.

    python -m explore_tools.mapplot RUN_DIR [--landmark ID] [--out DIR] [--world FILE]

For every landmark with a local map in the run's log (or only --landmark ID), the LAST
local_map_t of that landmark is drawn as two polar panels in the landmark's frame (0° = the
landmark's facing): occupancy and visibility probability from the cells' log-odds, with the
places (place_of_cell) outlined in their own colours and labelled -> OUT/map_<id>.png.
The last place_graph_t is drawn over the world: nodes at their centroids carried into the world
with their landmark's true pose, edges coloured by the interval width (tx_hi-tx_lo)+(ty_hi-ty_lo)
of the last relation_set_t's relation between the two nodes' landmarks -> OUT/place_graph.png.
OUT defaults to RUN_DIR. Exit status 2 when the run has no log or no maps.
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
from explore_tools import plot as plotmod
from explore_tools import world as worldmod


class MapPlotError(Exception):
    """The run cannot be drawn (no log, no maps, unknown landmark); the message says why."""


def read_log(run_dir: Path):
    """(last local_map_t per landmark id, last place_graph_t or None, last relation_set_t or None)."""
    log = Path(run_dir) / "log.lcm"
    if not log.is_file():
        raise MapPlotError(f"{log} is missing: not a run directory?")
    e = lcmtypes.explore
    maps: Dict[int, object] = {}
    graph = rels = None
    for ev in lcm.EventLog(str(log), "r"):
        try:
            if ev.channel == lcmtypes.channels.MAP:
                m = e.local_map_t.decode(ev.data)
                maps[int(m.landmark_id)] = m
            elif ev.channel == lcmtypes.channels.GRAPH:
                graph = e.place_graph_t.decode(ev.data)
            elif ev.channel == lcmtypes.channels.RELATIONS:
                rels = e.relation_set_t.decode(ev.data)
        except Exception:
            continue
    return maps, graph, rels


def _prob(v: int, scale: float) -> float:
    return 1.0 / (1.0 + math.exp(-v * scale))


def _place_colour(p: int):
    import matplotlib
    return matplotlib.colormaps["tab10"](p % 10)


def draw_map(m, png: Path, title: str = "") -> Path:
    """Draw one local_map_t as occupancy and visibility polar panels with places outlined."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rings, sectors = int(m.rings), int(m.sectors)
    edges = np.asarray(m.ring_edge_m[:rings + 1], dtype=float)
    if len(edges) != rings + 1 or rings * sectors > len(m.occupied):
        raise MapPlotError(f"landmark {m.landmark_id}: malformed map ({rings}x{sectors}, "
                           f"{len(m.ring_edge_m)} ring edges, {len(m.occupied)} cells)")
    theta = np.linspace(0.0, 2 * math.pi, sectors + 1)
    scale = float(m.log_odds_scale) or 1.0
    occ = np.array([[_prob(m.occupied[r * sectors + s], scale) for s in range(sectors)] for r in range(rings)])
    vis = np.array([[_prob(m.visible[r * sectors + s], scale) for s in range(sectors)] for r in range(rings)])
    place = np.array([[m.place_of_cell[r * sectors + s] for s in range(sectors)] for r in range(rings)])

    fig, axes = plt.subplots(1, 2, subplot_kw={"projection": "polar"}, figsize=(13, 6.4))
    for ax, data, name, cmap in ((axes[0], occ, "occupancy P(occupied)", "Greys"),
                                 (axes[1], vis, "visibility P(landmark visible)", "PiYG")):
        mesh = ax.pcolormesh(theta, edges, data, cmap=cmap, vmin=0.0, vmax=1.0, shading="flat")
        fig.colorbar(mesh, ax=ax, shrink=0.7, pad=0.08)
        _outline_places(ax, place, theta, edges)
        ax.plot([0], [0], marker="x", color="tab:red", ms=10, mew=2)
        ax.set_title(name, pad=14)
        ax.set_ylim(0, edges[-1])
        ax.set_rlabel_position(100)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.3)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=_place_colour(p), lw=2.5, label=f"place {p}")
               for p in range(int(m.place_count))]
    if handles:
        fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 8), fontsize=9, frameon=False)
    fig.suptitle(title or f"landmark {m.landmark_id}: local map ({rings} rings x {sectors} sectors, "
                 f"landmark frame, 0\N{DEGREE SIGN} = facing)")
    fig.savefig(png, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return png


def _outline_places(ax, place, theta, edges) -> None:
    """Draw each place's boundary in its colour and its index at its biggest cell's centre."""
    import numpy as np
    rings, sectors = place.shape
    for r in range(rings):
        for s in range(sectors):
            p = int(place[r, s])
            if p < 0:
                continue
            c = _place_colour(p)
            # inner / outer arc
            arc = np.linspace(theta[s], theta[s + 1], 6)
            if r == 0 or place[r - 1, s] != p:
                ax.plot(arc, [edges[r]] * len(arc), color=c, lw=1.8)
            if r == rings - 1 or place[r + 1, s] != p:
                ax.plot(arc, [edges[r + 1]] * len(arc), color=c, lw=1.8)
            # radial sides (sectors wrap around)
            if place[r, (s - 1) % sectors] != p:
                ax.plot([theta[s]] * 2, [edges[r], edges[r + 1]], color=c, lw=1.8)
            if place[r, (s + 1) % sectors] != p:
                ax.plot([theta[s + 1]] * 2, [edges[r], edges[r + 1]], color=c, lw=1.8)
    for p in sorted(set(int(v) for v in place.flat) - {-1}):
        rr, ss = np.nonzero(place == p)
        # label at the cell of the place nearest its mean position
        xs = [(edges[r] + edges[r + 1]) / 2 * math.cos((theta[s] + theta[s + 1]) / 2) for r, s in zip(rr, ss)]
        ys = [(edges[r] + edges[r + 1]) / 2 * math.sin((theta[s] + theta[s + 1]) / 2) for r, s in zip(rr, ss)]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        k = min(range(len(xs)), key=lambda i: (xs[i] - mx) ** 2 + (ys[i] - my) ** 2)
        ax.text(math.atan2(ys[k], xs[k]), math.hypot(xs[k], ys[k]), str(p), color="white", fontsize=9,
                ha="center", va="center", fontweight="bold",
                bbox=dict(boxstyle="round,pad=0.15", fc=_place_colour(p), ec="none"))


def to_world(lm: worldmod.Landmark, x: float, y: float) -> Tuple[float, float]:
    """A point in the landmark's frame carried into the world with the landmark's true pose."""
    c, s = math.cos(lm.facing_rad), math.sin(lm.facing_rad)
    return lm.position[0] + c * x - s * y, lm.position[1] + s * x + c * y


def relation_width(rels, a: int, b: int) -> Optional[float]:
    """(tx_hi-tx_lo)+(ty_hi-ty_lo) of the relation between landmarks a and b (either direction)."""
    if a == b:
        return 0.0
    if rels is None:
        return None
    for r in rels.relations[:rels.count]:
        if {int(r.from_id), int(r.to_id)} == {a, b}:
            return (r.tx_hi_m - r.tx_lo_m) + (r.ty_hi_m - r.ty_lo_m)
    return None


def draw_place_graph(graph, rels, w: worldmod.World, png: Path, states=None, title: str = "") -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    fig, ax = plt.subplots(figsize=(12, 7.5))
    plotmod.draw_world(ax, w, states)
    pts: List[Optional[Tuple[float, float]]] = []
    for i in range(graph.node_count):
        lm = w.landmark(int(graph.node_landmark_id[i]))
        pts.append(to_world(lm, graph.node_centroid_x_m[i], graph.node_centroid_y_m[i]) if lm else None)
    widths = [relation_width(rels, int(graph.node_landmark_id[graph.edge_from[k]]),
                             int(graph.node_landmark_id[graph.edge_to[k]])) for k in range(graph.edge_count)]
    known = [x for x in widths if x is not None]
    cmap = matplotlib.colormaps["plasma"]
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=max(known + [0.5]))
    for k in range(graph.edge_count):
        a, b = pts[graph.edge_from[k]], pts[graph.edge_to[k]]
        if a is None or b is None:
            continue
        if widths[k] is None:
            ax.plot([a[0], b[0]], [a[1], b[1]], color="0.5", ls="--", lw=1.5, zorder=4)
        else:
            ax.plot([a[0], b[0]], [a[1], b[1]], color=cmap(norm(widths[k])), lw=3, zorder=4)
    plan = set(int(n) for n in graph.plan_nodes[:graph.plan_count])
    for i, p in enumerate(pts):
        if p is None:
            continue
        lid = int(graph.node_landmark_id[i])
        ax.plot(*p, "o", ms=7, color=matplotlib.colormaps["tab20"](lid % 20), mec="k", mew=1.5 if i in plan else 0.5, zorder=5)
        ax.annotate(f"{lid}.{graph.node_place[i]}", p, xytext=(3, -9), textcoords="offset points",
                    fontsize=7, color="0.15", zorder=6)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, shrink=0.7, label="relation interval width (tx + ty), m")
    handles = [Line2D([], [], marker="o", ls="", color="0.6", mec="k", label="place node (landmark.place)"),
               Line2D([], [], color="0.5", ls="--", label="edge, no relation known")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.0, -0.08), ncol=2, fontsize=8, frameon=False)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or f"place graph: {graph.node_count} nodes, {graph.edge_count} edges; "
                 f"{rels.count if rels else 0} relations")
    fig.savefig(png, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return png


def draw(run_dir: Path, landmark: Optional[int] = None, out: Optional[Path] = None,
         world_file: Optional[Path] = None) -> List[Path]:
    """Write the map pictures (and the place graph) of ``run_dir`` into ``out``; returns them."""
    run_dir = Path(run_dir)
    out = Path(out) if out else run_dir
    maps, graph, rels = read_log(run_dir)
    if not maps:
        raise MapPlotError(f"{run_dir / 'log.lcm'} has no {lcmtypes.channels.MAP} messages: the robot built no maps")
    if landmark is not None and landmark not in maps:
        raise MapPlotError(f"landmark {landmark} has no map in this run (maps: {sorted(maps)})")
    out.mkdir(parents=True, exist_ok=True)
    written = [draw_map(maps[lid], out / f"map_{lid}.png")
               for lid in ([landmark] if landmark is not None else sorted(maps))]
    if graph is not None and graph.node_count > 0:
        summary = {}
        if (run_dir / "summary.json").is_file():
            summary = json.loads((run_dir / "summary.json").read_text())
        wf = world_file or (Path(summary["world_file"]) if summary.get("world_file") else None)
        if wf is None:
            raise MapPlotError("no world file: give --world (summary.json names none)")
        w = worldmod.load(wf)
        states = {l["id"]: l["state"] for l in summary.get("landmarks", [])}
        written.append(draw_place_graph(graph, rels, w, out / "place_graph.png", states))
    return written


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m explore_tools.mapplot", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--landmark", type=int, help="draw only this landmark's map (default: every one with a map)")
    ap.add_argument("--out", type=Path, help="directory for the pictures (default RUN_DIR)")
    ap.add_argument("--world", type=Path, help="world file (default: the one named in summary.json)")
    args = ap.parse_args(argv)
    try:
        for p in draw(args.run_dir, args.landmark, args.out, args.world):
            print(p)
    except (MapPlotError, OSError, ValueError, lcmtypes.LcmTypesNotBuilt) as e:
        print(f"mapplot: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
