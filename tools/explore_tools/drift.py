"""Dead reckoning of a recorded run: the odometry of the sensor frames (dx, dy, dθ)
integrated from the true start pose, against the true pose hostsim logged for the same frame
on the truth channel: how far odometry alone would have carried a global-frame estimate off.

    python -m explore_tools.drift RUN_DIR [--json FILE]

prints the path length, the final and the largest position error, the final heading error and
the error per metre travelled. The world's odometry noise is zero-mean and independent per frame
unless it has a systematic part (noise.odom_wheel_radius_frac, noise.odom_wheelbase_frac:
hostsim/worlds/README.md), so this is the figure that shows the difference.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple


@dataclass
class Drift:
    frames: int = 0
    path_m: float = 0.0               #: true distance travelled
    final_error_m: float = 0.0        #: |dead-reckoned - true| position at the last frame
    max_error_m: float = 0.0
    final_heading_error_deg: float = 0.0
    error_per_m: float = 0.0          #: final_error_m / path_m
    #: (path so far, position error) every 100 frames
    samples: List[Tuple[float, float]] = field(default_factory=list)


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def dead_reckoning(log: Path) -> Drift:
    """The dead reckoning of the run logged in ``log`` (log.lcm)."""
    import lcm
    from explore_tools import lcmtypes
    ch = lcmtypes.channels
    odo: Dict[int, Tuple[float, float, float]] = {}
    truth: Dict[int, Tuple[float, float, float]] = {}
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel == ch.SENSOR:
            f = lcmtypes.sensor_frame_t.decode(ev.data)
            odo.setdefault(f.seq, (f.dx_m, f.dy_m, f.dtheta_rad))
        elif ev.channel == ch.TRUTH:
            t = lcmtypes.truth_t.decode(ev.data)
            truth.setdefault(t.seq, (t.x_m, t.y_m, t.theta_rad))
    seqs = sorted(s for s in odo if s in truth)
    d = Drift()
    if not seqs:
        return d
    x, y, th = truth[seqs[0]]
    px, py = x, y
    for k, seq in enumerate(seqs[1:], 1):
        dx, dy, dth = odo[seq]
        c, s = math.cos(th), math.sin(th)
        x, y, th = x + c * dx - s * dy, y + s * dx + c * dy, th + dth
        tx, ty, tth = truth[seq]
        d.path_m += math.hypot(tx - px, ty - py)
        px, py = tx, ty
        err = math.hypot(x - tx, y - ty)
        d.max_error_m = max(d.max_error_m, err)
        d.final_error_m = err
        d.final_heading_error_deg = math.degrees(_wrap(th - tth))
        if k % 100 == 0:
            d.samples.append((round(d.path_m, 3), round(err, 4)))
    d.frames = len(seqs)
    d.error_per_m = d.final_error_m / d.path_m if d.path_m > 0 else 0.0
    return d


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="explore-drift", description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path, help="a run directory (with log.lcm)")
    ap.add_argument("--json", type=Path, help="write the figures and the samples here too")
    args = ap.parse_args(argv)
    log = args.run / "log.lcm" if args.run.is_dir() else args.run
    if not log.is_file():
        print(f"explore-drift: no log at {log}", file=sys.stderr)
        return 2
    try:
        from explore_tools import lcmtypes
        lcmtypes.channels  # noqa: B018  (loads the generated types, or raises with a message)
    except Exception as e:  # LcmTypesNotBuilt: its message says how to build them
        print(f"explore-drift: {e}", file=sys.stderr)
        return 2
    d = dead_reckoning(log)
    if d.frames == 0:
        print(f"explore-drift: {log}: no frame with both odometry and truth", file=sys.stderr)
        return 1
    print(f"dead reckoning over {d.path_m:.1f} m ({d.frames} frames): final error {d.final_error_m:.2f} m "
          f"({100 * d.error_per_m:.2f} % of the path), largest {d.max_error_m:.2f} m, heading "
          f"{d.final_heading_error_deg:+.1f}°")
    if args.json:
        args.json.write_text(json.dumps(asdict(d), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
