#!/usr/bin/env python3
"""Scenario tests: whole explorations, the real explore-firmware and hostsim over real LCM in a
private network namespace (run through tools/netns-run).

    scenario_test.py golden  --world W --seed N [--update] [--planner]   pin the run by a hash of its commands
    scenario_test.py explore --world W --seed N              the run explores W completely
    scenario_test.py search  --world W --seed N --search ID --expect found|absent

golden:  the SHA-256 of every EXPLORE_CMD payload of the run, in log order, must equal
         tests/scenario/golden/<world>-seed<N>.sha256 (--update rewrites it after an intended
         change of behaviour). The same world and seed give the same run, bit for bit. --planner:
         the run must also make a place-graph plan, local plans, stages and a graph selection.
explore: the run ends with outcome "complete" (not the time limit), with every landmark of the
         world visited and classified inside its own C-space obstacle (as the launcher grades
         it), and no lockstep miss.
search:  search mode ends with outcome target_found or target_absent, as expected.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import List, NoReturn, Optional

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]


def fail(msg: str) -> NoReturn:
    print(f"scenario_test: FAIL: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def run(args: argparse.Namespace, out: Path) -> dict:
    cmd = [sys.executable, "-m", "explore_tools.launch", "--world", str(args.world), "--seed",
           str(args.seed), "--out", str(out), "--firmware", str(args.firmware), "--hostsim",
           str(args.hostsim), "--max-sim-time", "2400"]
    if args.search is not None:
        cmd += ["--search", str(args.search)]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO / "tools"), os.environ.get("PYTHONPATH", "")]),
               EXPLORE_TYPES_PYTHON=str(args.types_python))
    res = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    if res.returncode != 0 or not (out / "summary.json").is_file():
        fail(f"the run failed (exit {res.returncode}):\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}")
    return json.loads((out / "summary.json").read_text())


def command_hash(args: argparse.Namespace, log: Path) -> tuple:
    """(hex SHA-256, count) of the run's command payloads (explore_tools.cmdlog), with this
    build's generated types."""
    os.environ["EXPLORE_TYPES_PYTHON"] = str(args.types_python)
    sys.path.insert(0, str(REPO / "tools"))
    from explore_tools.cmdlog import command_hash as log_command_hash
    return log_command_hash(log)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", choices=["golden", "explore", "search"])
    ap.add_argument("--search", type=int, help="search: the landmark id to look for")
    ap.add_argument("--expect", choices=["found", "absent"], help="search: the outcome wanted")
    ap.add_argument("--world", type=Path, required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--firmware", type=Path, required=True)
    ap.add_argument("--hostsim", type=Path, required=True)
    ap.add_argument("--types-python", type=Path, required=True)
    ap.add_argument("--update", action="store_true", help="golden: rewrite the pinned hash")
    ap.add_argument("--planner", action="store_true",
                    help="golden: the run must also travel through the planners (a place-graph plan, "
                         "local plans, stages completed, a selection by the graph)")
    args = ap.parse_args(argv)
    if os.environ.get("EXPLORE_IN_NETNS") != "1":
        fail("run me through tools/netns-run (a private network namespace)")
    with tempfile.TemporaryDirectory(prefix="scenario-") as tmp:
        s = run(args, Path(tmp) / "run")
        if args.case == "golden":
            digest, n = command_hash(args, Path(tmp) / "run" / "log.lcm")
            pin = HERE / "golden" / f"{args.world.stem}-seed{args.seed}.sha256"
            if args.update:
                pin.write_text(f"{digest}  {n} commands\n")
                print(f"golden: wrote {pin.name}: {digest} over {n} commands")
                return 0
            if not pin.is_file():
                fail(f"no pinned hash at {pin}; run with --update once")
            want = pin.read_text().split()[0]
            if digest != want:
                fail(f"the command stream of {args.world.stem} seed {args.seed} changed: {digest} "
                     f"over {n} commands, pinned {want} (after an intended change: --update)")
            print(f"golden: {args.world.stem} seed {args.seed}: {n} commands, sha256 {digest[:16]}... as pinned")
            # --planner: the pinned run travels through the planners: a place-graph plan, local
            # plans, and stages completed (the whole stream is pinned; this names what it must
            # contain)
            t = s.get("travel") or {}
            for key in ("global_plans", "local_plans", "stages_done", "selected_by_graph") if args.planner else ():
                if not t.get(key, 0) >= 1:
                    fail(f"the pinned run made no {key.replace('_', ' ')}: travel {t}")
        elif args.case == "search":
            want = "target_" + (args.expect or "found")
            if s["outcome"] != want:
                fail(f"search for {args.search}: outcome {s['outcome']}, wanted {want}")
            print(f"search: {args.world.stem} seed {args.seed}, landmark {args.search}: {s['outcome']} "
                  f"after {s['sim_time_s']} s simulated")
        else:
            # classification_correct is the launcher's grade (explore_tools.grade: the obstacle
            # named is in the landmark's own C-space obstacle), not a verdict of hostsim's
            if any("component" not in l or "classification_correct" not in l for l in s["landmarks"]):
                fail("the launcher left the summary ungraded (no component / classification_correct)")
            wrong = [(l["id"], l["state"], l.get("inside_obstacle"), l.get("reason")) for l in s["landmarks"]
                     if l["state"] != "visited" or not l["classification_correct"]]
            if s["outcome"] != "complete":
                fail(f"outcome {s['outcome']}")
            if wrong:
                fail(f"landmarks not visited and correctly classified: {wrong}")
            if s["lockstep_misses"] != 0:
                fail(f"{s['lockstep_misses']} lockstep misses")
            print(f"explore: {args.world.stem} seed {args.seed}: all {len(s['landmarks'])} landmarks visited "
                  f"and classified, {s['path_length_m']} m, {s['sim_time_s']} s simulated, "
                  f"{s['real_time_factor']}x real time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
