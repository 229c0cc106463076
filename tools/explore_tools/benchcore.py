"""Instruction counts of the core's costly operations, measured with callgrind.

Runs ``bench_core OP`` (tests/bench) under ``valgrind --tool=callgrind`` with collection
switched on only inside ``bench_measure``, the one call of the operation made after the scene
is built, once per operation, and prints a table.
Instruction counts are repeatable for the same binary and inputs, whatever else the machine
is doing (they are not cycles; on a Cortex-M4 a plain integer instruction takes about one).

    python -m explore_tools.benchcore [--bench PATH] [--json FILE]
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


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", type=Path, default=DEFAULT_BENCH,
                    help=f"the bench_core binary (default {DEFAULT_BENCH.relative_to(REPO)})")
    ap.add_argument("--json", type=Path, help="also write the counts as JSON here")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("benchcore: valgrind is not installed (tools/bootstrap installs it)", file=sys.stderr)
        return 2
    if not args.bench.is_file():
        print(f"benchcore: no bench_core at {args.bench}; build the host-release preset",
              file=sys.stderr)
        return 2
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
