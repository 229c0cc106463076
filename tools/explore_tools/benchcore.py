"""Instruction counts of the core's costly operations, measured with callgrind.

Runs ``bench_core OP`` (tests/bench) under ``valgrind --tool=callgrind`` with collection
switched on only inside ``bench_measure``, the one call of the operation made after the scene
is built, once per operation, and prints a table.
Instruction counts are repeatable for the same binary and inputs, whatever else the machine
is doing (they are not cycles; on a Cortex-M4 a plain integer instruction takes about one).

    python -m explore_tools.benchcore [--bench PATH] [--json FILE]
    python -m explore_tools.benchcore --run [--world FILE] [--sim-time S]

With --run it measures explorer_step in a real run instead: explore-firmware under callgrind
(collecting inside explorer_step only) in lockstep with hostsim, in a private network
namespace, and prints the mean instructions per step over the run's frames.
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Dict, List, Optional, Tuple

REPO = Path(__file__).resolve().parents[2]
DEFAULT_BENCH = REPO / "build" / "host-release" / "tests" / "bench" / "bench_core"

#: (op, function whose inclusive cost is counted, what it is)
OPS: List[Tuple[str, str, str]] = [
    ("beam", "polar_grid_update_beam", "one 4 m range beam into a local map"),
    ("places", "places_recompute", "the places of one landmark, recomputed"),
    ("overlap", "place_graph_overlap", "one overlap test, place p into place q"),
    ("pair", "place_graph_update_pair", "every overlap between two landmarks, both ways"),
    ("relation", "relmap_observe_pair", "one joint sighting fused into a relation"),
    ("dijkstra", "graph_plan_shortest", "Dijkstra over 64 places, 160 edges"),
    ("gridplan", "grid_plan_shortest", "local plan across one grid (1024 cells)"),
    ("step", "explorer_step", "one explorer_step"),
]


def count(bench: Path, op: str, function: str) -> int:
    """Instructions of the one measured call of ``bench op`` (which calls ``function``)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        res = subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
             "--toggle-collect=bench_measure", str(bench), op],
            capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"bench_core {op} failed under callgrind:\n{res.stderr[-2000:]}")
        m = re.search(r"Collected\s*:\s*(\d+)", res.stderr)
        if not m:
            raise RuntimeError(f"no 'Collected' line from callgrind for {op}")
        return int(m.group(1))


def per_step(world: Path, sim_time: float) -> Tuple[int, int]:
    """(instructions inside explorer_step, frames) of a real lockstep run of ``world``."""
    firmware = REPO / "build" / "host-release" / "firmware" / "platform" / "host" / "explore-firmware"
    hostsim = REPO / "build" / "host-release" / "hostsim" / "hostsim"
    url = "udpm://239.255.76.67:7667?ttl=0"
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "run.sh"
        script.write_text(f"""set -e
valgrind --tool=callgrind --toggle-collect=explorer_step --callgrind-out-file={tmp}/cg.out \\
  {firmware} --lcm-url '{url}' > {tmp}/fw.log 2> {tmp}/vg.err &
fw=$!
for i in $(seq 200); do grep -q ready {tmp}/fw.log 2>/dev/null && break; sleep 0.1; done
{hostsim} --world {world} --out {tmp}/run --lcm-url '{url}' --max-sim-time {sim_time} --timeout-ms 5000 --quiet
kill -TERM $fw; wait $fw || true
""")
        res = subprocess.run([str(REPO / "tools" / "netns-run"), "--", "bash", str(script)],
                             capture_output=True, text=True)
        err = (Path(tmp) / "vg.err").read_text() if (Path(tmp) / "vg.err").exists() else ""
        m = re.search(r"Collected\s*:\s*(\d+)", err)
        summary = Path(tmp) / "run" / "summary.json"
        if res.returncode != 0 or not m or not summary.is_file():
            raise RuntimeError(f"the measured run failed:\n{res.stdout[-1000:]}\n{res.stderr[-1000:]}\n{err[-1000:]}")
        return int(m.group(1)), int(json.loads(summary.read_text())["frames"])


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", type=Path, default=DEFAULT_BENCH,
                    help=f"the bench_core binary (default {DEFAULT_BENCH.relative_to(REPO)})")
    ap.add_argument("--json", type=Path, help="also write the counts as JSON here")
    ap.add_argument("--run", action="store_true", help="measure explorer_step over a real run")
    ap.add_argument("--world", type=Path, default=REPO / "hostsim" / "worlds" / "fig5_room.json")
    ap.add_argument("--sim-time", type=float, default=300.0, help="with --run: simulated seconds (default 300)")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("benchcore: valgrind is not installed (tools/bootstrap installs it)", file=sys.stderr)
        return 2
    if not args.bench.is_file():
        print(f"benchcore: no bench_core at {args.bench}; build the host-release preset",
              file=sys.stderr)
        return 2
    if args.run:
        print(f"measuring explorer_step over {args.sim_time:.0f} s of {args.world.name} (slow: callgrind)...",
              file=sys.stderr)
        total, frames = per_step(args.world, args.sim_time)
        print(f"explorer_step in a real run of {args.world.name}: {total:,} instructions over {frames} "
              f"steps = {total // max(frames, 1):,} per step (mean)")
        return 0
    results: Dict[str, int] = {}
    print(f"{'operation':<10} {'function':<26} {'instructions':>12}  what")
    for i, (op, fn, what) in enumerate(OPS, 1):
        print(f"[{i}/{len(OPS)}] {op}...", end="\r", file=sys.stderr, flush=True)
        results[op] = count(args.bench, op, fn)
        print(" " * 30, end="\r", file=sys.stderr, flush=True)
        print(f"{op:<10} {fn:<26} {results[op]:>12,}  {what}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
