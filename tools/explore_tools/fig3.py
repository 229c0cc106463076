"""The paper's Figure 3 claim, measured on a recorded run: along a chain of landmarks, the error of
a global frame grows, while the relational map's relations stay bounded.

    python -m explore_tools.fig3 RUN_DIR [--world FILE] [--png FILE] [--json FILE]

Two maps of the same run, against the world's truth:

- the relational map: the explorer's last relation set (EXPLORE_RELATIONS in log.lcm), each
  relation an interval box of the pose of one landmark's frame in another's;
- a global-frame baseline, the global map as the paper describes it: every landmark placed in
  landmark 1's frame by chaining the robot's sightings and its odometry. The robot's pose in
  landmark 1's frame comes from its first sighting of landmark 1, is carried by dead reckoning
  frame by frame, and each other landmark is placed where its first sighting puts it. Its bound
  grows the way the explorer bounds its own pose boxes: per frame the odometry bound the run
  used (summary.json's odometry_bounds, the core's defaults otherwise), the heading's bound
  times the distance moved, and each sighting's bounds.

For each k along the chain (the landmarks in id order): the error and the bound width (largest
of the two position half-widths, doubled) of the relation k → k+1 as each map gives it, and of
1 → k in the global map; and the containment rate of each (how often the bound holds the truth).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from explore_tools import odombounds
from explore_tools import world as worldmod

Pose = Tuple[float, float, float]


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


def compose(a: Pose, b: Pose) -> Pose:
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], _wrap(a[2] + b[2]))


def inverse(a: Pose) -> Pose:
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-(c * a[0] + s * a[1]), -(-s * a[0] + c * a[1]), _wrap(-a[2]))


def truth_relation(w: worldmod.World, a_id: int, b_id: int) -> Pose:
    """The true pose of landmark b's frame in landmark a's."""
    a, b = w.landmark(a_id), w.landmark(b_id)
    return compose(inverse((a.position[0], a.position[1], a.facing_rad)),
                   (b.position[0], b.position[1], b.facing_rad))


@dataclass
class Row:
    k: int                                   #: the pair k → k+1 (and 1 → k+1 for the global map)
    rel_error_m: Optional[float] = None      #: relational map, k → k+1: |centre - truth|
    rel_width_m: Optional[float] = None
    rel_holds: Optional[bool] = None
    glob_error_m: Optional[float] = None     #: global map, k → k+1
    glob_width_m: Optional[float] = None
    glob_holds: Optional[bool] = None
    glob1_error_m: Optional[float] = None    #: global map, 1 → k+1
    glob1_width_m: Optional[float] = None
    glob1_holds: Optional[bool] = None


@dataclass
class Fig3:
    chain: List[int] = field(default_factory=list)
    rows: List[Row] = field(default_factory=list)
    rel_containment: Optional[float] = None
    glob_containment: Optional[float] = None
    glob1_containment: Optional[float] = None
    rel_error_max_m: Optional[float] = None
    glob1_error_last_m: Optional[float] = None


@dataclass
class _Placed:
    pose: Pose
    hw_m: float       #: position half-width
    hw_rad: float     #: heading half-width


def _bounds_of(summary: dict) -> Dict[str, int]:
    b = dict(odombounds.DEFAULTS)
    b.update({k: int(v) for k, v in (summary.get("odometry_bounds") or {}).items() if k in b})
    return b


def global_map(log: Path, bounds: Dict[str, int], first: int) -> Dict[int, _Placed]:
    """Every landmark's pose in landmark ``first``'s frame, by chaining sightings and odometry."""
    import lcm
    from explore_tools import lcmtypes
    bam = 2.0 * math.pi / 65536.0
    robot: Optional[_Placed] = None
    placed: Dict[int, _Placed] = {}
    seen_seq = set()
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel != lcmtypes.channels.SENSOR:
            continue
        f = lcmtypes.sensor_frame_t.decode(ev.data)
        if f.seq in seen_seq:
            continue
        seen_seq.add(f.seq)
        if robot is not None:
            d = math.hypot(f.dx_m, f.dy_m)
            e_t = (d * 1000.0 * bounds["trans_permille"] / 1000.0 + bounds["trans_mm"]) / 1000.0
            e_r = (abs(f.dtheta_rad) / bam * bounds["rot_permille"] / 1000.0
                   + d * bounds["rot_bam_per_m"] + bounds["rot_bam"]) * bam
            robot = _Placed(compose(robot.pose, (f.dx_m, f.dy_m, f.dtheta_rad)),
                            robot.hw_m + math.sqrt(2.0) * e_t + d * robot.hw_rad, min(math.pi, robot.hw_rad + e_r))
        for o in list(f.obs)[:max(0, f.obs_count)]:
            # the robot in the landmark's frame: range and bearing from the landmark, heading
            p = (o.range_m * math.cos(o.bearing_rad), o.range_m * math.sin(o.bearing_rad), o.heading_rad)
            p_hw = o.range_bound_m + o.range_m * o.bearing_bound_rad
            p_hr = o.heading_bound_rad
            if robot is None:
                if o.id != first:
                    continue
                robot = _Placed(p, p_hw, p_hr)
                placed[first] = _Placed((0.0, 0.0, 0.0), 0.0, 0.0)
                continue
            if o.id in placed:
                continue
            lm = compose(robot.pose, inverse(p))
            # the landmark's position, o.range_m from the robot: the robot's bounds, the
            # sighting's, and the robot's heading bound swung over the range
            placed[o.id] = _Placed(lm, robot.hw_m + p_hw + o.range_m * robot.hw_rad,
                                   robot.hw_rad + p_hr + o.bearing_bound_rad)
    return placed


def _err_and_holds(est: Pose, truth: Pose, hw: float) -> Tuple[float, bool]:
    ex, ey = est[0] - truth[0], est[1] - truth[1]
    return math.hypot(ex, ey), abs(ex) <= hw + 1e-6 and abs(ey) <= hw + 1e-6


def measure(run: Path, world: Optional[Path] = None) -> Fig3:
    """The Figure 3 figures of the run in ``run``."""
    from explore_tools import grade
    summary = json.loads((run / "summary.json").read_text())
    wpath = Path(world or summary["world_file"])
    if not wpath.is_absolute() and not wpath.exists():
        wpath = Path(__file__).resolve().parents[2] / wpath  # the summary's, relative to the repo
    w = worldmod.load(wpath)
    chain = sorted(l.id for l in w.landmarks)
    out = Fig3(chain=chain)
    msgs = grade.last_messages(run / "log.lcm")
    rels: Dict[Tuple[int, int], object] = {}
    if "relations" in msgs:
        rs = msgs["relations"]
        for r in list(rs.relations)[:max(0, rs.count)]:
            rels[(r.from_id, r.to_id)] = r
    glob = global_map(run / "log.lcm", _bounds_of(summary), chain[0])
    for i in range(len(chain) - 1):
        a, b = chain[i], chain[i + 1]
        row = Row(k=a)
        t = truth_relation(w, a, b)
        r, forward = rels.get((a, b)), True
        if r is None:
            r, forward = rels.get((b, a)), False
        if r is not None:
            # whether the box holds the truth, in the direction the map keeps it
            tt = t if forward else inverse(t)
            row.rel_holds = (r.tx_lo_m - 1e-6 <= tt[0] <= r.tx_hi_m + 1e-6
                             and r.ty_lo_m - 1e-6 <= tt[1] <= r.ty_hi_m + 1e-6)
            hx, hy = (r.tx_hi_m - r.tx_lo_m) / 2.0, (r.ty_hi_m - r.ty_lo_m) / 2.0
            centre = ((r.tx_lo_m + r.tx_hi_m) / 2.0, (r.ty_lo_m + r.ty_hi_m) / 2.0,
                      _wrap((r.theta_lo_rad + r.theta_hi_rad) / 2.0))
            if not forward:  # b → a kept: its centre inverted, its box turned into a's frame
                ht = (r.theta_hi_rad - r.theta_lo_rad) / 2.0
                c, s_ = abs(math.cos(centre[2])), abs(math.sin(centre[2]))
                dist = math.hypot(centre[0], centre[1])
                hx, hy = c * hx + s_ * hy + dist * ht, s_ * hx + c * hy + dist * ht
                centre = inverse(centre)
            row.rel_error_m = math.hypot(centre[0] - t[0], centre[1] - t[1])
            row.rel_width_m = 2.0 * max(hx, hy)
        if a in glob and b in glob:
            ga, gb = glob[a], glob[b]
            est = compose(inverse(ga.pose), gb.pose)
            # in a's frame: both positions' bounds, and a's heading bound swung over the distance
            hw = ga.hw_m + gb.hw_m + math.hypot(est[0], est[1]) * ga.hw_rad
            row.glob_error_m, row.glob_holds = _err_and_holds(est, t, hw)
            row.glob_width_m = 2.0 * hw
        if b in glob:
            t1 = truth_relation(w, chain[0], b)
            row.glob1_error_m, row.glob1_holds = _err_and_holds(glob[b].pose, t1, glob[b].hw_m)
            row.glob1_width_m = 2.0 * glob[b].hw_m
        out.rows.append(row)

    def rate(vals: List[Optional[bool]]) -> Optional[float]:
        v = [x for x in vals if x is not None]
        return round(sum(v) / len(v), 4) if v else None
    out.rel_containment = rate([r.rel_holds for r in out.rows])
    out.glob_containment = rate([r.glob_holds for r in out.rows])
    out.glob1_containment = rate([r.glob1_holds for r in out.rows])
    errs = [r.rel_error_m for r in out.rows if r.rel_error_m is not None]
    out.rel_error_max_m = round(max(errs), 4) if errs else None
    last = [r.glob1_error_m for r in out.rows if r.glob1_error_m is not None]
    out.glob1_error_last_m = round(last[-1], 4) if last else None
    return out


def table(f: Fig3) -> str:
    def n(v: Optional[float]) -> str:
        return "-" if v is None else f"{v:.3f}"
    lines = ["| k → k+1 | relational error m | relational width m | global error m | global width m "
             "| global 1 → k+1 error m | global 1 → k+1 width m |", "|---:|---:|---:|---:|---:|---:|---:|"]
    for r in f.rows:
        lines.append(f"| {r.k} → {r.k + 1} | {n(r.rel_error_m)} | {n(r.rel_width_m)} | {n(r.glob_error_m)} | "
                     f"{n(r.glob_width_m)} | {n(r.glob1_error_m)} | {n(r.glob1_width_m)} |")
    lines.append("")
    lines.append(f"containment: relational {f.rel_containment}, global k → k+1 {f.glob_containment}, "
                 f"global 1 → k {f.glob1_containment}")
    return "\n".join(lines)


def plot(f: Fig3, png: Path, title: str = "") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ks = [r.k for r in f.rows]
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))

    def series(attr: str) -> List[float]:
        return [getattr(r, attr) if getattr(r, attr) is not None else float("nan") for r in f.rows]
    ax[0].plot(ks, series("rel_error_m"), "o-", label="relational map: error")
    ax[0].plot(ks, series("rel_width_m"), "o--", label="relational map: bound width")
    ax[0].plot(ks, series("glob_error_m"), "s-", label="global map: error")
    ax[0].plot(ks, series("glob_width_m"), "s--", label="global map: bound width")
    ax[0].set_xlabel("k (relation k → k+1)")
    ax[0].set_ylabel("m")
    ax[0].set_yscale("log")
    ax[0].set_title("neighbouring landmarks")
    ax[0].legend(fontsize=8)
    ax[1].plot(ks, series("glob1_error_m"), "s-", label="global map 1 → k+1: error")
    ax[1].plot(ks, series("glob1_width_m"), "s--", label="global map 1 → k+1: bound width")
    ax[1].set_xlabel("k")
    ax[1].set_ylabel("m")
    ax[1].set_yscale("log")
    ax[1].set_title("landmark 1 to landmark k+1")
    ax[1].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="explore-fig3", description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path, help="a run directory (log.lcm, summary.json)")
    ap.add_argument("--world", type=Path, help="the world file (default: the summary's)")
    ap.add_argument("--png", type=Path, help="draw the figure here")
    ap.add_argument("--json", type=Path, help="write the figures here")
    args = ap.parse_args(argv)
    if not (args.run / "summary.json").is_file() or not (args.run / "log.lcm").is_file():
        print(f"explore-fig3: {args.run} is not a run directory (summary.json, log.lcm)", file=sys.stderr)
        return 2
    try:
        from explore_tools import lcmtypes
        lcmtypes.channels  # noqa: B018  (loads the generated types, or raises with a message)
    except Exception as e:  # LcmTypesNotBuilt: its message says how to build them
        print(f"explore-fig3: {e}", file=sys.stderr)
        return 2
    try:
        f = measure(args.run, args.world)
    except (OSError, ValueError, KeyError) as e:
        print(f"explore-fig3: {args.run}: {e}", file=sys.stderr)
        return 2
    print(table(f))
    if args.png:
        plot(f, args.png, args.run.name)
    if args.json:
        args.json.write_text(json.dumps(asdict(f), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
