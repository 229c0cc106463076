#!/usr/bin/env python3
"""Instructions of every explorer_step of recorded runs, measured with callgrind, or on the
emulated controller.

    python3 tests/bench/step_cost.py RUN_DIR... [--step-cost BIN] [--top N] [--json FILE]
    python3 tests/bench/step_cost.py RUN_DIR... --target ELF [--machine M --cpu C] ...

For each run directory (a log.lcm recorded by explore-firmware of the same build, and its
summary.json for the mode and the odometry bounds) it runs ``step_cost`` (tests/bench) under
``valgrind --tool=callgrind``: explorer_step frame by frame over the recorded frames, one dump per
step, the commands checked against the recorded ones (a run recorded by another build is
refused: its steps would not be the run's). It prints, per run and over all runs, the median,
99th percentile and largest instruction count of one step, the largest count of each costly
operation within one step (the inclusive count of its function), the steps over 1 000 000, and
the costliest steps with their explorer_step_work bits. Instruction counts are those of this
machine's build (x86-64); they do not depend on the machine's load.

With --target ELF (step_cost_target.elf, built by tests/bench/target for a Cortex-M) the same
frames are stepped on the emulated controller instead: step_cost writes them in core units with
its answers (--frames-out), and qemu-system-arm (default -M mps2-an386 -cpu cortex-m4, under
-icount shift=0 and `timeout`) runs the image, which checks every answer against the host's and
times every step in instructions of the target (Thumb-2), to within 40. The figures are per step
and per explorer_step_work combination (no per-function counts on the target).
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
from typing import Dict, List, Optional

REPO = Path(__file__).resolve().parents[2]
DEFAULT_BIN = REPO / "build" / "host-release" / "tests" / "bench" / "step_cost"

#: explorer_work_t bits (firmware/core/include/explore/explorer.h), by bit.
WORK = ["grid", "relations", "places", "pairs", "carry", "select", "graph_plan", "grid_plan", "frontier"]

#: The costly operations reported one by one: the function whose inclusive count is taken.
OPERATIONS = [
    "polar_grid_update_ring", "polar_grid_update_beam", "polar_grid_mark_sightline",
    "relmap_observe_frame", "relmap_observe_pair", "nav_track_odometry", "nav_track_odometry_by",
    "places_recompute", "place_graph_prune", "place_graph_update_pair", "place_graph_pair_step",
    "explorer_select_target", "place_graph_costs", "place_graph_view_costs", "explorer_plan_route",
    "place_graph_plan", "graph_plan_shortest", "graph_plan_all_costs", "explorer_follow_route",
    "grid_plan_shortest", "explorer_frontier_begin", "explorer_frontier_step", "ex_carry_track",
    "relmap_carry_pose", "relmap_best_chain", "relmap_chains_from", "relmap_find_from",
]

LIMIT = 1_000_000


def work_names(bits: int) -> str:
    return "+".join(n for i, n in enumerate(WORK) if bits & (1 << i)) or "-"


def step_args(run: Path) -> List[str]:
    """step_cost's options for the run: its mode and the odometry bounds its firmware had."""
    summary = json.loads((run / "summary.json").read_text())
    args: List[str] = []
    if summary.get("search_target") is not None:
        args += ["--search", str(summary["search_target"])]
    elif summary.get("mode") == "search":
        args += ["--mode", "search"]
    for key, value in (summary.get("odometry_bounds") or {}).items():
        args += [f"--odom-{key.replace('_', '-')}", str(value)]
    return args


def parse_dumps(path: Path) -> List[dict]:
    """The steps of a combined callgrind dump: seq, work, state, instructions (explorer_step's
    inclusive count) and the inclusive count of every function called in the step."""
    names: Dict[str, str] = {}
    steps: List[dict] = []
    cur: Optional[dict] = None
    callee: Optional[str] = None
    want_cost = False
    label = re.compile(r"step seq=(\d+) work=(\d+) state=(\d+)")
    name_re = re.compile(r"\((\d+)\)(?: (.*))?")

    def resolve(text: str) -> str:
        m = name_re.match(text)
        if not m:
            return text
        if m.group(2) is not None:
            names[m.group(1)] = m.group(2)
        return names.get(m.group(1), text)

    with path.open() as f:
        for line in f:
            if want_cost:
                want_cost = False
                parts = line.split()
                if cur is not None and callee is not None and len(parts) >= 2:
                    cur["fn"][callee] = cur["fn"].get(callee, 0) + int(parts[1])
                continue
            if line.startswith("desc: Trigger: Client Request: step"):
                m = label.search(line)
                cur = {"seq": int(m.group(1)), "work": int(m.group(2)), "state": int(m.group(3)), "fn": {}}
                steps.append(cur)
            elif line.startswith("fn="):
                resolve(line[3:].strip())
            elif line.startswith("cfn="):
                callee = resolve(line[4:].strip())
            elif line.startswith("calls="):
                want_cost = True
    for s in steps:
        s["instr"] = s["fn"].get("explorer_step", 0)
    return steps


def measure(run: Path, binary: Path) -> List[dict]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cg.out"
        res = subprocess.run(["valgrind", "--tool=callgrind", "--collect-atstart=no", "--combine-dumps=yes",
                              f"--callgrind-out-file={out}", str(binary), str(run / "log.lcm"), *step_args(run)],
                             capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"{run}: step_cost failed (was the run recorded by this build?):\n"
                               f"{res.stdout[-800:]}{res.stderr[-800:]}")
        return parse_dumps(out)


def measure_target(run: Path, binary: Path, elf: Path, machine: str, cpu: str) -> List[dict]:
    """The steps of ``run`` on the emulated controller: seq, work and instructions (Thumb-2)."""
    with tempfile.TemporaryDirectory() as tmp:
        frames, out = Path(tmp) / "frames", Path(tmp) / "steps"
        res = subprocess.run([str(binary), str(run / "log.lcm"), *step_args(run), "--frames-out", str(frames),
                              "--quiet"], capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"{run}: step_cost failed (was the run recorded by this build?):\n"
                               f"{res.stdout[-800:]}{res.stderr[-800:]}")
        res = subprocess.run(["timeout", "1800", "qemu-system-arm", "-M", machine, "-cpu", cpu, "-display", "none",
                              "-monitor", "none", "-nodefaults", "-chardev", "stdio,id=semihost",
                              "-semihosting-config", "enable=on,target=native,chardev=semihost",
                              "-icount", "shift=0", "-kernel", str(elf), "-append", f"{frames} {out}"],
                             capture_output=True, text=True, stdin=subprocess.DEVNULL)
        if res.returncode != 0 or not out.is_file():
            raise RuntimeError(f"{run}: step_cost_target failed (status {res.returncode}):\n"
                               f"{res.stdout[-800:]}{res.stderr[-800:]}")
        steps = []
        for line in out.read_text().splitlines():
            seq, instr, work = (int(x) for x in line.split())
            steps.append({"seq": seq, "work": work, "state": 0, "instr": instr, "fn": {}})
        return steps


def work_figures(steps: List[dict]) -> Dict[str, dict]:
    """Per explorer_step_work combination: steps, median and largest instructions."""
    by: Dict[str, List[int]] = {}
    for s in steps:
        by.setdefault(work_names(s["work"]), []).append(s["instr"])
    return {k: {"steps": len(v), "median": int(statistics.median(v)), "max": max(v)} for k, v in by.items()}


def percentile(sorted_values: List[int], p: float) -> int:
    if not sorted_values:
        return 0
    k = min(len(sorted_values) - 1, max(0, int(round(p / 100.0 * len(sorted_values) + 0.5)) - 1))
    return sorted_values[k]


def figures(steps: List[dict]) -> dict:
    v = sorted(s["instr"] for s in steps)
    ops = {}
    for name in OPERATIONS:
        m = max((s["fn"].get(name, 0) for s in steps), default=0)
        if m:
            ops[name] = m
    return {"steps": len(v), "median": int(statistics.median(v)) if v else 0, "p99": percentile(v, 99.0),
            "max": v[-1] if v else 0, "mean": int(sum(v) / len(v)) if v else 0,
            "over_limit": sum(1 for x in v if x > LIMIT), "ops_max": ops}


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run directories (log.lcm + summary.json)")
    ap.add_argument("--step-cost", type=Path, default=DEFAULT_BIN, help="the step_cost binary")
    ap.add_argument("--top", type=int, default=5, help="costliest steps listed per run (default 5)")
    ap.add_argument("--json", type=Path, help="also write the figures as JSON here")
    ap.add_argument("--target", type=Path, metavar="ELF", help="step on the emulated controller: step_cost_target.elf")
    ap.add_argument("--machine", default="mps2-an386", help="with --target: QEMU machine (default mps2-an386)")
    ap.add_argument("--cpu", default="cortex-m4", help="with --target: QEMU cpu (default cortex-m4)")
    args = ap.parse_args(argv)
    if not args.step_cost.is_file():
        print(f"step_cost.py: no step_cost binary at {args.step_cost}", file=sys.stderr)
        return 2
    every: List[dict] = []
    report = {"runs": {}}
    if args.target is not None and not args.target.is_file():
        print(f"step_cost.py: no image at {args.target}", file=sys.stderr)
        return 2
    for run in args.runs:
        if args.target is not None:
            steps = measure_target(run, args.step_cost, args.target, args.machine, args.cpu)
        else:
            steps = measure(run, args.step_cost)
        every.extend(steps)
        fig = figures(steps)
        report["runs"][str(run)] = fig
        print(f"{run.name}: {fig['steps']} steps, median {fig['median']:,}, p99 {fig['p99']:,}, "
              f"max {fig['max']:,}, mean {fig['mean']:,}, over {LIMIT:,}: {fig['over_limit']}")
        for s in sorted(steps, key=lambda s: -s["instr"])[: args.top]:
            top = sorted(((c, n) for n, c in s["fn"].items() if n in OPERATIONS), reverse=True)[:3]
            print(f"    seq {s['seq']:>6} {s['instr']:>11,}  {work_names(s['work']):<40} "
                  + ", ".join(f"{n} {c:,}" for c, n in top))
    fig = figures(every)
    fig["by_work"] = work_figures(every)
    report["all"] = fig
    print(f"all: {fig['steps']} steps, median {fig['median']:,}, p99 {fig['p99']:,}, max {fig['max']:,}, "
          f"mean {fig['mean']:,}, over {LIMIT:,}: {fig['over_limit']}")
    if fig["ops_max"]:
        print("largest count of each operation within one step:")
        for name, m in sorted(fig["ops_max"].items(), key=lambda kv: -kv[1]):
            print(f"    {name:<28} {m:>11,}")
    print("by the work of the step (explorer_step_work): steps, median, largest")
    for name, w in sorted(fig["by_work"].items(), key=lambda kv: -kv[1]["max"]):
        print(f"    {name:<52} {w['steps']:>7} {w['median']:>11,} {w['max']:>11,}")
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
