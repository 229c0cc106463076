"""Run the world suite: every world × seeds through the launcher, then one table per world.

    python -m explore_tools.suite [--worlds DIR] [--seeds 1-5] [--out DIR] [--only NAME ...]

For each (world, seed) a run directory OUT/<world>-seed<N> holds the run (see launch.py). The
table gives, per world over its seeds: landmarks visited and correctly classified, runs where
every landmark was, path length, simulated and wall time, contacts, lockstep misses, and the
planning counters summed over the runs that report them (summary.json's ``travel``): global
(place-graph) plans, replans (global and local) and reactive fallbacks, "-" when no run does.
Search runs use the target named in the world's "search" block when the world file has one.
Must run inside a private network namespace (tools/netns-run) or with LCM set up on loopback.
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from explore_tools.report import MalformedSummary, travel_figures

REPO = Path(__file__).resolve().parents[2]


def parse_seeds(text: str) -> List[int]:
    out: List[int] = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-", 1)
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def run_one(world: Path, seed: int, out: Path, max_sim_time: Optional[float]) -> dict:
    cmd = [sys.executable, "-m", "explore_tools.launch", "--world", str(world), "--seed", str(seed),
           "--out", str(out)]
    if max_sim_time is not None:
        cmd += ["--max-sim-time", str(max_sim_time)]
    t0 = time.monotonic()
    res = subprocess.run(cmd, capture_output=True, text=True)
    summary_path = out / "summary.json"
    if not summary_path.is_file():
        return {"error": f"no summary (exit {res.returncode}): {res.stderr.strip()[-300:]}",
                "wall_time_s": time.monotonic() - t0}
    return json.loads(summary_path.read_text())


def _travel(summary: dict) -> Tuple[Optional[int], Optional[int], Optional[int]]:
    """report.travel_figures, with a malformed ``travel`` counted as absent: one bad summary
    must not cost the table of a whole suite."""
    try:
        return travel_figures(summary)
    except MalformedSummary:
        return None, None, None


def _sum_or_dash(values: List[Optional[int]]) -> str:
    known = [v for v in values if v is not None]
    return str(sum(known)) if known else "-"


def table(results: Dict[str, List[dict]]) -> str:
    lines = ["| world | runs | landmarks | visited | classified correctly | all correct | "
             "path m (mean) | sim s (mean) | wall s (mean) | contacts | misses | global plans | "
             "replans | reactive fallbacks | outcomes |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for world, runs in results.items():
        ok = [r for r in runs if "error" not in r]
        n_lm = len(ok[0]["landmarks"]) if ok else 0
        vis = [sum(1 for l in r["landmarks"] if l["state"] == "visited") for r in ok]
        cor = [sum(1 for l in r["landmarks"] if l.get("classification_correct")) for r in ok]
        allc = sum(1 for c in cor if c == n_lm)
        mean = lambda k: statistics.mean(r[k] for r in ok) if ok else 0.0
        outcomes = ",".join(sorted({r.get("outcome", "error") for r in runs}))
        travel = [_travel(r) for r in ok]
        lines.append(f"| {world} | {len(runs)} | {n_lm} | {sum(vis)}/{n_lm * len(ok)} | "
                     f"{sum(cor)}/{n_lm * len(ok)} | {allc}/{len(runs)} | {mean('path_length_m'):.1f} | "
                     f"{mean('sim_time_s'):.0f} | {mean('wall_time_s'):.2f} | "
                     f"{sum(r.get('contacts', 0) for r in ok)} | {sum(r.get('lockstep_misses', 0) for r in ok)} | "
                     f"{_sum_or_dash([t[0] for t in travel])} | {_sum_or_dash([t[1] for t in travel])} | "
                     f"{_sum_or_dash([t[2] for t in travel])} | {outcomes} |")
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--worlds", type=Path, default=REPO / "hostsim" / "worlds")
    ap.add_argument("--seeds", default="1-5", help="seeds, e.g. 1-5 or 1,3,7 (default 1-5)")
    ap.add_argument("--out", type=Path, default=REPO / "runs" / time.strftime("suite-%Y%m%d-%H%M%S"))
    ap.add_argument("--only", nargs="*", help="world names (file stems) to run")
    ap.add_argument("--max-sim-time", type=float, help="per-run simulated time limit")
    ap.add_argument("--markdown", type=Path, help="also write the table here")
    args = ap.parse_args(argv)
    worlds = sorted(p for p in args.worlds.glob("*.json") if not args.only or p.stem in args.only)
    if not worlds:
        print(f"suite: no worlds in {args.worlds}", file=sys.stderr)
        return 2
    seeds = parse_seeds(args.seeds)
    taken = [args.out / f"{w.stem}-seed{seed}" for w in worlds for seed in seeds
             if (args.out / f"{w.stem}-seed{seed}").exists()]
    if taken:
        # a run directory left from an earlier suite would be read as this suite's result
        print(f"suite: {len(taken)} run directories exist already in {args.out} "
              f"(first {taken[0]}); give another --out", file=sys.stderr)
        return 2
    results: Dict[str, List[dict]] = {}
    total = len(worlds) * len(seeds)
    done = 0
    for w in worlds:
        for seed in seeds:
            done += 1
            print(f"[{done}/{total}] {w.stem} seed {seed}", file=sys.stderr, flush=True)
            r = run_one(w, seed, args.out / f"{w.stem}-seed{seed}", args.max_sim_time)
            results.setdefault(w.stem, []).append(r)
    text = table(results)
    print(text)
    if args.markdown:
        args.markdown.write_text(text + "\n")
    (args.out / "suite.json").write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
