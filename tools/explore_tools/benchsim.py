"""Simulator benchmark: physics + sensing periods per second, and the real-time factor of the
whole lockstep loop (hostsim ⇄ explore-firmware over LCM) on the Figure 5 world at 10 Hz.

    python -m explore_tools.benchsim [--repeats N] [--sim-time S]

Prints figures; it asserts nothing (speed targets are checked by reading them, not by tests).
The lockstep runs go through tools/netns-run, in a private network namespace.
"""
from __future__ import annotations

import argparse
import json
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import List, Optional

REPO = Path(__file__).resolve().parents[2]
BUILD = REPO / "build" / "host-release"
WORLD = REPO / "hostsim" / "worlds" / "fig5_room.json"


def physics(hostsim: Path, world: Path, periods: int) -> float:
    out = subprocess.run([str(hostsim), "--world", str(world), "--bench-physics", str(periods)],
                         capture_output=True, text=True, check=True).stdout
    return float(re.search(r"periods_per_s=([0-9.]+)", out).group(1))


def lockstep(world: Path, sim_time: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        res = subprocess.run([str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m",
                              "explore_tools.launch", "--world", str(world), "--out", str(out),
                              "--max-sim-time", str(sim_time)], capture_output=True, text=True)
        if res.returncode != 0 or not (out / "summary.json").is_file():
            raise RuntimeError(f"lockstep run failed:\n{res.stdout[-1500:]}\n{res.stderr[-1500:]}")
        return json.loads((out / "summary.json").read_text())


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", type=Path, default=WORLD)
    ap.add_argument("--repeats", type=int, default=3, help="runs of each measurement (default 3)")
    ap.add_argument("--sim-time", type=float, default=600.0,
                    help="simulated seconds of each lockstep run (default 600)")
    ap.add_argument("--periods", type=int, default=100000,
                    help="periods of each physics-only run (default 100000)")
    args = ap.parse_args(argv)
    hostsim = BUILD / "hostsim" / "hostsim"
    if not hostsim.is_file():
        print(f"benchsim: build the host-release preset first ({hostsim} is missing)", file=sys.stderr)
        return 2
    phys = []
    for k in range(args.repeats):
        print(f"[physics {k + 1}/{args.repeats}]", end="\r", file=sys.stderr, flush=True)
        phys.append(physics(hostsim, args.world, args.periods))
    rtf, misses = [], []
    for k in range(args.repeats):
        print(f"[lockstep {k + 1}/{args.repeats}]", end="\r", file=sys.stderr, flush=True)
        s = lockstep(args.world, args.sim_time)
        rtf.append(s["real_time_factor"])
        misses.append(s["lockstep_misses"])
    period_s = 0.1
    print(f"world                      {args.world.name}, control at {1 / period_s:.0f} Hz")
    print(f"physics + sensing          {statistics.median(phys):,.0f} periods/s median of {args.repeats} "
          f"(= {statistics.median(phys) * period_s:,.0f}x real time; min {min(phys):,.0f}, max {max(phys):,.0f})")
    print(f"lockstep with the firmware {statistics.median(rtf):,.0f}x real time median of {args.repeats} "
          f"({statistics.median(rtf) / period_s:,.0f} frames/s; min {min(rtf):,.0f}x, max {max(rtf):,.0f}x), "
          f"lockstep misses {sum(misses)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
