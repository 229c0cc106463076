"""Instructions per explorer_step on the emulated controller, from explore-link's cost files.

    explore-stepcost RUN_DIR|COSTS.csv [...] [--out DIR] [--top N] [--clock-hz HZ]

Each input is a run directory (its ``stepcost.csv``, written by ``explore-link --costs``, and
its ``summary.json`` for the world's name and the controller's clock) or a cost file itself.
The controller times every explorer_step with its clock (port_clock_ticks); under QEMU's
``-icount shift=0`` one instruction is one nanosecond of virtual time, so

    instructions = ticks x 1e9 / clock_hz          (resolution: 1e9 / clock_hz instructions)

Prints, per input and over all of them, the median, p99 and maximum instructions per step
against the targets (median <= 100 000, maximum <= 1 000 000), and the costliest steps with the
explorer's state and the work the step did (explorer_step_work), naming first the operation
that costs the most on average (its mean excess over a step that did none of the costly work).
With ``--out DIR`` it also writes DIR/stepcost.md and DIR/stepcost.png (the distribution).
Exit status: 0 all within the targets, 1 a target missed, 2 bad usage or unreadable input.
"""
from __future__ import annotations

import argparse
import csv
import json
import statistics
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

MEDIAN_TARGET = 100_000
MAX_TARGET = 1_000_000
DEFAULT_CLOCK_HZ = 25_000_000      #: the MPS2 boards' system clock, the SysTick's rate
COSTS_NAME = "stepcost.csv"

STATES = ["idle", "stopped", "select", "travel", "approach", "circumnavigate", "done", "fault"]
#: explorer_work_t bits (firmware/core/include/explore/explorer.h), in bit order.
WORK = ["grid", "relations", "places", "pairs", "carry", "select", "graph_plan", "grid_plan", "frontier"]
#: Work every moving step does; the "operation that cost the most" is looked for among the rest
#: first.
ROUTINE = {"grid", "relations"}


class UsageError(Exception):
    """Bad usage or unreadable input: exit 2."""


@dataclass
class Step:
    seq: int
    state: int
    work: int
    instructions: int


@dataclass
class Run:
    name: str
    steps: List[Step] = field(default_factory=list)


def work_names(bits: int) -> List[str]:
    return [n for i, n in enumerate(WORK) if bits & (1 << i)] + (
        [f"bit{i}" for i in range(len(WORK), 32) if bits & (1 << i)])


def percentile(values: Sequence[int], q: float) -> int:
    """The q-quantile (0..1) by the nearest-rank rule."""
    if not values:
        return 0
    s = sorted(values)
    k = max(0, min(len(s) - 1, int(-(-q * len(s) // 1)) - 1))
    return s[k]


def load(path: Path, clock_hz: Optional[float]) -> Run:
    """One input: a run directory or a cost file."""
    name = path.stem
    csv_path = path
    if path.is_dir():
        csv_path = path / COSTS_NAME
        name = path.name
        summary = path / "summary.json"
        if summary.is_file():
            try:
                s = json.loads(summary.read_text(encoding="utf-8-sig"))
                name = f"{Path(str(s.get('world', name))).stem} seed {s.get('seed')} ({s.get('target', '?')})"
                if clock_hz is None and s.get("controller_clock_hz"):
                    clock_hz = float(s["controller_clock_hz"])
            except (OSError, ValueError):
                pass
    if not csv_path.is_file():
        raise UsageError(f"{path}: no cost file ({COSTS_NAME}; written by explore-link --costs)")
    hz = clock_hz or DEFAULT_CLOCK_HZ
    per_tick = 1e9 / hz
    run = Run(name)
    with csv_path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        need = {"seq", "state", "result", "work", "step_ticks"}
        if reader.fieldnames is None or not need <= set(reader.fieldnames):
            raise UsageError(f"{csv_path}: not a cost file (its header needs {', '.join(sorted(need))})")
        for row in reader:
            try:
                if int(row["result"]) != 0:   # only frames explorer_step took
                    continue
                run.steps.append(Step(int(row["seq"]), int(row["state"]), int(row["work"]),
                                      int(round(int(row["step_ticks"]) * per_tick))))
            except (TypeError, ValueError) as e:
                raise UsageError(f"{csv_path}: line {reader.line_num}: {e}") from None
    if not run.steps:
        raise UsageError(f"{csv_path}: no stepped frames")
    return run


def operation_costs(steps: Sequence[Step]) -> Dict[str, float]:
    """Mean instructions each kind of work adds over a step that did no costly work."""
    base_steps = [s.instructions for s in steps if not (set(work_names(s.work)) - ROUTINE)]
    base = statistics.median(base_steps) if base_steps else 0.0
    out: Dict[str, float] = {}
    for i, name in enumerate(WORK):
        with_it = [s.instructions for s in steps if s.work & (1 << i)]
        if with_it:
            out[name] = max(0.0, statistics.fmean(with_it) - base)
    return out


def costliest_operation(step: Step, costs: Dict[str, float]) -> str:
    names = work_names(step.work)
    rare = [n for n in names if n not in ROUTINE] or names
    return max(rare, key=lambda n: costs.get(n, 0.0)) if rare else "-"


def figures(steps: Sequence[Step]) -> Dict[str, int]:
    v = [s.instructions for s in steps]
    return {"steps": len(v), "median": int(statistics.median(v)), "p99": percentile(v, 0.99),
            "max": max(v), "mean": int(statistics.fmean(v))}


def summarise(costs_csv: Path, clock_hz: Optional[float]) -> Dict[str, object]:
    """The figures of one cost file, for a run's summary.json."""
    run = load(costs_csv, clock_hz)
    f = figures(run.steps)
    worst = max(run.steps, key=lambda s: s.instructions)
    ops = operation_costs(run.steps)
    return {**f, "clock_hz": clock_hz or DEFAULT_CLOCK_HZ,
            "within_targets": f["median"] <= MEDIAN_TARGET and f["max"] <= MAX_TARGET,
            "worst_step": {"seq": worst.seq, "state": STATES[worst.state] if worst.state < len(STATES) else worst.state,
                           "work": work_names(worst.work), "costliest_operation": costliest_operation(worst, ops)}}


def report(runs: Sequence[Run], top: int) -> Tuple[List[str], bool]:
    """(Markdown lines, all within the targets)."""
    lines = ["| run | steps | median | p99 | max | mean | within targets |", "|---|---:|---:|---:|---:|---:|---|"]
    ok = True
    every: List[Step] = []
    for r in runs:
        f = figures(r.steps)
        good = f["median"] <= MEDIAN_TARGET and f["max"] <= MAX_TARGET
        ok &= good
        every += r.steps
        lines.append(f"| {r.name} | {f['steps']} | {f['median']:,} | {f['p99']:,} | {f['max']:,} | {f['mean']:,} | "
                     f"{'yes' if good else '**no**'} |")
    if len(runs) > 1:
        f = figures(every)
        lines.append(f"| **all** | {f['steps']} | {f['median']:,} | {f['p99']:,} | {f['max']:,} | {f['mean']:,} | "
                     f"{'yes' if ok else '**no**'} |")
    lines += ["", f"Targets: median <= {MEDIAN_TARGET:,}, maximum <= {MAX_TARGET:,} instructions per step.", ""]
    ops = operation_costs(every)
    lines += ["Mean instructions each operation adds to a step (over a step with none of them):", "",
              "| operation | steps with it | mean added |", "|---|---:|---:|"]
    for i, name in enumerate(WORK):
        n = sum(1 for s in every if s.work & (1 << i))
        if n:
            lines.append(f"| {name} | {n} | {ops.get(name, 0):,.0f} |")
    lines += ["", f"The {top} costliest steps:", "", "| run | seq | instructions | state | costliest operation | work |",
              "|---|---:|---:|---|---|---|"]
    tagged = [(s, r.name) for r in runs for s in r.steps]
    for s, name in sorted(tagged, key=lambda t: -t[0].instructions)[:top]:
        state = STATES[s.state] if s.state < len(STATES) else str(s.state)
        lines.append(f"| {name} | {s.seq} | {s.instructions:,} | {state} | {costliest_operation(s, ops)} | "
                     f"{', '.join(work_names(s.work)) or '-'} |")
    return lines, ok


def draw(runs: Sequence[Run], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(figsize=(8, 4.5))
    every = [s.instructions for r in runs for s in r.steps]
    bins = np.logspace(np.log10(max(1, min(every))), np.log10(max(every) * 1.1), 60)
    for r in runs[:8]:
        ax.hist([s.instructions for s in r.steps], bins=bins, histtype="step", label=r.name)
    if len(runs) > 8:
        ax.hist(every, bins=bins, histtype="step", color="k", label=f"all {len(runs)} runs")
    ax.axvline(MEDIAN_TARGET, color="tab:green", ls="--", label="median target 1e5")
    ax.axvline(MAX_TARGET, color="tab:red", ls="--", label="maximum target 1e6")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("instructions per explorer_step (emulated Cortex-M, QEMU -icount)")
    ax.set_ylabel("steps")
    ax.legend(fontsize=7)
    ax.set_title("Cost of one control step")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="explore-stepcost", description=__doc__.split("\n\n")[0],
                                 epilog="See the module documentation for the method.")
    ap.add_argument("inputs", nargs="+", type=Path, help="run directories or cost files")
    ap.add_argument("--out", type=Path, help="write stepcost.md and stepcost.png here")
    ap.add_argument("--top", type=int, default=10, help="costliest steps listed (default 10)")
    ap.add_argument("--clock-hz", type=float,
                    help=f"the controller's clock (default: the run's summary, else {DEFAULT_CLOCK_HZ})")
    args = ap.parse_args(argv)
    try:
        runs = [load(p, args.clock_hz) for p in args.inputs]
    except (UsageError, OSError) as e:
        print(f"explore-stepcost: {e}", file=sys.stderr)
        return 2
    lines, ok = report(runs, args.top)
    print("\n".join(lines))
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "stepcost.md").write_text("# Instructions per control step\n\n" + "\n".join(lines) + "\n")
        draw(runs, args.out / "stepcost.png")
        print(f"\nreport: {args.out / 'stepcost.md'}, picture: {args.out / 'stepcost.png'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
