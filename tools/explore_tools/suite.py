"""Run the world suite: every world × seeds through the launcher, then one table per world.

    python -m explore_tools.suite [--worlds DIR] [--seeds 1-5] [--out DIR] [--only NAME ...]
    python -m explore_tools.suite --generated rooms:20,hall:20,clutter:20,concave:20,mixed:20 \
        --gen-seeds 1000-1019 --seeds 1-2 --out DIR [--jobs 2]

With ``--generated`` the worlds are drawn by explore_tools.worldgen (each family's first K gen
seeds) into OUT/worlds/ and the table is one row per family: worlds, runs, landmarks, visited,
correctly classified, runs with every landmark so, outcomes, mean path and simulated time.
``--jobs N`` runs N runs at a time, each on its own LCM URL (multicast port 7667 + slot).
Every failing run (a crash, an outcome other than complete, a landmark not visited and
correctly classified) is listed with its run directory, its picture and why; OUT/report.md holds
the tables and the failing runs' pictures. One progress line per finished run goes to stderr.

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
from typing import Dict, List, Optional, Tuple, Sequence

from explore_tools.report import MalformedSummary, travel_figures, tried_text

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


BASE_PORT = 7667


def lcm_url(slot: int) -> str:
    """The LCM URL of parallel slot ``slot``: a multicast port of its own."""
    return f"udpm://239.255.76.67:{BASE_PORT + slot}?ttl=0"


def run_one(world: Path, seed: int, out: Path, max_sim_time: Optional[float], url: Optional[str] = None,
            firmware: Optional[Path] = None, hostsim: Optional[Path] = None,
            extra: Sequence[str] = ()) -> dict:
    cmd = [sys.executable, "-m", "explore_tools.launch", "--world", str(world), "--seed", str(seed),
           "--out", str(out), *extra]
    if max_sim_time is not None:
        cmd += ["--max-sim-time", str(max_sim_time)]
    if url is not None:
        cmd += ["--lcm-url", url]
    if firmware is not None:
        cmd += ["--firmware", str(firmware)]
    if hostsim is not None:
        cmd += ["--hostsim", str(hostsim)]
    t0 = time.monotonic()
    res = subprocess.run(cmd, capture_output=True, text=True)
    summary_path = out / "summary.json"
    if not summary_path.is_file():
        return {"error": f"no summary (exit {res.returncode}): {res.stderr.strip()[-300:]}",
                "wall_time_s": time.monotonic() - t0, "run_dir": str(out), "launch_exit_status": res.returncode}
    try:
        s = json.loads(summary_path.read_text())
    except (OSError, ValueError) as e:  # one unreadable summary must not cost the whole suite
        return {"error": f"unreadable summary.json (exit {res.returncode}): {e}",
                "wall_time_s": time.monotonic() - t0, "run_dir": str(out), "launch_exit_status": res.returncode}
    s["run_dir"] = str(out)
    s["launch_exit_status"] = res.returncode
    return s


def failures(r: dict) -> List[str]:
    """Why a run failed (empty: it did not): a crash, an outcome other than complete, or a
    landmark not visited and correctly classified."""
    if "error" in r:
        return [f"crash: {r['error']}"]
    why = []
    if r.get("launch_exit_status", 0) != 0 or r.get("firmware_exit_status", 0) not in (0, None):
        why.append(f"crash: launcher exit {r.get('launch_exit_status')}, firmware exit "
                   f"{r.get('firmware_exit_status')} ({r.get('firmware_last_line', '')})")
    if r.get("grading_error"):
        why.append(f"not graded: {r['grading_error']}")
    want = "complete" if r.get("mode", "explore") == "explore" else None
    if want and r.get("outcome") != want:
        why.append(f"outcome {r.get('outcome')}")
    for l in r.get("landmarks", []):
        if l.get("state") != "visited" or not l.get("classification_correct"):
            what = l.get("state", "?")
            if l.get("state") == "visited":
                what += f", named {l.get('inside_obstacle')}, its C-space obstacle {'+'.join(l.get('component') or [])}"
            if l.get("reason"):
                what += f" ({l['reason']}{tried_text(l.get('tried'))})"
            why.append(f"landmark {l.get('id')} on {l.get('obstacle')}: {what}")
    return why


def run_all(jobs: List[Tuple[str, Path, int, Path]], n_jobs: int, max_sim_time: Optional[float],
            firmware: Optional[Path], hostsim: Optional[Path],
            extra: Sequence[str] = ()) -> Dict[Tuple[str, int], dict]:
    """Run every (name, world, seed, out) with ``n_jobs`` runs at a time, each on its own LCM
    port; one progress line per finished run."""
    import concurrent.futures as cf
    import queue
    slots: "queue.Queue[int]" = queue.Queue()
    for k in range(max(1, n_jobs)):
        slots.put(k)

    def one(job):
        name, world, seed, out = job
        slot = slots.get()
        try:
            return run_one(world, seed, out, max_sim_time, lcm_url(slot), firmware, hostsim, extra)
        finally:
            slots.put(slot)

    results: Dict[Tuple[str, int], dict] = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, n_jobs)) as ex:
        futs = {ex.submit(one, j): j for j in jobs}
        for done, fut in enumerate(cf.as_completed(futs), 1):
            name, world, seed, out = futs[fut]
            r = fut.result()
            results[(name, seed)] = r
            lms = r.get("landmarks", [])
            vis = sum(1 for l in lms if l.get("state") == "visited")
            cor = sum(1 for l in lms if l.get("classification_correct"))
            state = r["error"][:80] if "error" in r else (
                f"{r.get('outcome')}, {vis}/{len(lms)} visited, {cor}/{len(lms)} correct, "
                f"{r.get('sim_time_s', 0):.0f} s sim, {r.get('wall_time_s', 0):.1f} s wall")
            print(f"[{done}/{len(jobs)}] {name} seed {seed}: {state}", file=sys.stderr, flush=True)
    return results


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


def family_table(results: Dict[str, List[dict]], worlds: Dict[str, int]) -> str:
    """One row per family of generated worlds: worlds, runs, landmarks, visited, correctly
    classified, runs with every landmark so, outcomes counted, mean path and simulated time."""
    lines = ["| family | worlds | runs | landmarks | visited | correct | runs all correct | "
             "outcomes | path m (mean) | sim s (mean) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for fam, runs in results.items():
        ok = [r for r in runs if "error" not in r]
        n = sum(len(r["landmarks"]) for r in ok)
        vis = sum(sum(1 for l in r["landmarks"] if l["state"] == "visited") for r in ok)
        cor = sum(sum(1 for l in r["landmarks"] if l.get("classification_correct")) for r in ok)
        allc = sum(1 for r in ok if all(l["state"] == "visited" and l.get("classification_correct")
                                        for l in r["landmarks"]))
        counts: Dict[str, int] = {}
        for r in runs:
            k = r.get("outcome", "crash") if "error" not in r else "crash"
            counts[k] = counts.get(k, 0) + 1
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        mean = lambda k: statistics.mean(r[k] for r in ok) if ok else 0.0
        pct = lambda a: f" ({100.0 * a / n:.0f} %)" if n else ""
        lines.append(f"| {fam} | {worlds.get(fam, 0)} | {len(runs)} | {n} | {vis}{pct(vis)} | {cor}{pct(cor)} | "
                     f"{allc}/{len(runs)} | {outcomes} | {mean('path_length_m'):.1f} | {mean('sim_time_s'):.0f} |")
    return "\n".join(lines)


def endings_table(results: Dict[str, List[dict]], label: str = "family") -> str:
    """One row per group of runs: travels begun with the target out of view and the share of
    them along a place-graph plan, blind travels (the target known by its point estimate
    alone), frontier trips, and the landmarks that ended lost or unreachable, by reason."""
    lines = [f"| {label} | travels out of view | of those planned | blind travels | frontier trips | "
             "lost | unreachable | reasons |",
             "|---|---|---|---|---|---|---|---|"]
    for group, runs in results.items():
        ok = [r for r in runs if "error" not in r]
        tr = [r["travel"] for r in ok if isinstance(r.get("travel"), dict)]
        get = lambda k: sum(int(t.get(k, 0) or 0) for t in tr)
        oov, planned = get("out_of_view"), get("out_of_view_planned")
        share = f"{planned} ({100.0 * planned / oov:.0f} %)" if oov else "0"
        ends = [l for r in ok for l in r["landmarks"] if l.get("state") in ("lost", "unreachable")]
        reasons: Dict[str, int] = {}
        for l in ends:
            key = f"{l['state']}: {l.get('reason') or '?'}"
            reasons[key] = reasons.get(key, 0) + 1
        why = "; ".join(f"{k} ×{v}" for k, v in sorted(reasons.items())) or "-"
        lines.append(f"| {group} | {oov} | {share} | {get('blind_travels')} | {get('frontier_trips')} | "
                     f"{sum(1 for l in ends if l['state'] == 'lost')} | "
                     f"{sum(1 for l in ends if l['state'] == 'unreachable')} | {why} |")
    return "\n".join(lines)


def failing_runs(runs: List[Tuple[str, int, dict]]) -> List[Tuple[str, int, dict, List[str]]]:
    return [(name, seed, r, why) for name, seed, r in runs if (why := failures(r))]


def failing_text(fails, markdown: bool = False, base: Optional[Path] = None) -> str:
    if not fails:
        return "No failing runs." if markdown else "failing runs: none"
    out = [f"## Failing runs ({len(fails)})" if markdown else f"failing runs ({len(fails)}):"]
    for name, seed, r, why in fails:
        run_dir = Path(r.get("run_dir", ""))
        pic = run_dir / "trajectory.png"
        if markdown:
            rel = pic.relative_to(base) if base is not None and pic.is_relative_to(base) else pic
            out += ["", f"### {name} seed {seed}", "", f"run directory `{run_dir}`", ""]
            out += [f"- {w}" for w in why]
            if pic.is_file():
                out += ["", f"![{name} seed {seed}]({rel})"]
        else:
            out.append(f"  {name} seed {seed}: {run_dir}  picture {pic if pic.is_file() else '(none)'}")
            out += [f"      {w}" for w in why]
    return "\n".join(out)


def parse_generated(text: str) -> List[Tuple[str, Optional[int]]]:
    """``rooms:20,hall`` -> [("rooms", 20), ("hall", None)] (None: every gen seed)."""
    from explore_tools import worldgen
    out = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        fam, _, k = part.partition(":")
        if fam not in worldgen.FAMILIES:
            raise ValueError(f"unknown family {fam!r}; one of {', '.join(worldgen.FAMILIES)}")
        out.append((fam, int(k) if k else None))
    return out


def generate_worlds(spec: List[Tuple[str, Optional[int]]], gen_seeds: List[int], where: Path,
                    validator: Optional[Path] = None) -> Dict[str, List[Path]]:
    """Each family's worlds, the first K of ``gen_seeds``, written to ``where``."""
    from explore_tools import worldgen
    out: Dict[str, List[Path]] = {}
    for fam, k in spec:
        seeds = gen_seeds if k is None else gen_seeds[:k]
        if k is not None and k > len(gen_seeds):
            raise ValueError(f"{fam}:{k} wants {k} worlds but --gen-seeds gives {len(gen_seeds)}")
        for gs in seeds:
            f = where / f"{fam}-{gs}.json"
            worldgen.write_world(fam, gs, f, validator)
            out.setdefault(fam, []).append(f)
        print(f"suite: {len(seeds)} {fam} world(s) in {where}", file=sys.stderr, flush=True)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--worlds", type=Path, default=REPO / "hostsim" / "worlds")
    ap.add_argument("--seeds", default="1-5", help="seeds, e.g. 1-5 or 1,3,7 (default 1-5)")
    ap.add_argument("--out", type=Path, default=REPO / "runs" / time.strftime("suite-%Y%m%d-%H%M%S"))
    ap.add_argument("--only", nargs="*", help="world names (file stems) to run")
    ap.add_argument("--max-sim-time", type=float, help="per-run simulated time limit")
    ap.add_argument("--markdown", type=Path, help="also write the table here")
    ap.add_argument("--generated", metavar="SPEC",
                    help="generated worlds instead of the hand-made suite: FAMILY[:K],... e.g. "
                         "rooms:20,hall:20,clutter:20,concave:20,mixed:20 (K: the first K gen seeds)")
    ap.add_argument("--gen-seeds", default="1000-1019", help="seeds of the generated worlds (default 1000-1019)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time, each on its own LCM port (default 1)")
    ap.add_argument("--firmware", type=Path, help="explore-firmware binary (default: the launcher's)")
    ap.add_argument("--hostsim", type=Path, help="hostsim binary (default: the launcher's)")
    ap.add_argument("--validator", type=Path, help="with --generated: the hostsim loader's test_world")
    ap.add_argument("--target", choices=["host", "qemu-m4f", "qemu-m3"], default="host",
                    help="where the core runs (see tools/explore --help); on a target the report also "
                         "gives the instructions per step of every run (explore-stepcost)")
    ap.add_argument("--image", type=Path, help="with --target qemu-*: the controller image")
    ap.add_argument("--link", type=Path, help="with --target qemu-*: the explore-link binary")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be at least 1")
    seeds = parse_seeds(args.seeds)
    families: Dict[str, str] = {}   # world name -> family (generated mode)
    if args.generated:
        try:
            spec = parse_generated(args.generated)
            gen_seeds = parse_seeds(args.gen_seeds)
        except ValueError as e:
            ap.error(str(e))
        names = [f"{fam}-{gs}" for fam, k in spec for gs in (gen_seeds if k is None else gen_seeds[:k])]
    else:
        worlds = sorted(p for p in args.worlds.glob("*.json") if not args.only or p.stem in args.only)
        if not worlds:
            print(f"suite: no worlds in {args.worlds}", file=sys.stderr)
            return 2
        names = [w.stem for w in worlds]
    taken = [args.out / f"{n}-seed{seed}" for n in names for seed in seeds
             if (args.out / f"{n}-seed{seed}").exists()]
    if taken:
        # a run directory left from an earlier suite would be read as this suite's result
        print(f"suite: {len(taken)} run directories exist already in {args.out} "
              f"(first {taken[0]}); give another --out", file=sys.stderr)
        return 2
    if args.generated:
        try:
            by_family = generate_worlds(spec, gen_seeds, args.out / "worlds", args.validator)
        except (RuntimeError, ValueError) as e:
            print(f"suite: {e}", file=sys.stderr)
            return 2
        worlds = [w for ws in by_family.values() for w in ws]
        families = {w.stem: fam for fam, ws in by_family.items() for w in ws}
    jobs = [(w.stem, w, seed, args.out / f"{w.stem}-seed{seed}") for w in worlds for seed in seeds]
    extra = ["--target", args.target]
    if args.image is not None:
        extra += ["--image", str(args.image)]
    if args.link is not None:
        extra += ["--link", str(args.link)]
    done = run_all(jobs, args.jobs, args.max_sim_time, args.firmware, args.hostsim, extra)
    ordered = [(name, seed, done[(name, seed)]) for name, _, seed, _ in jobs]
    results: Dict[str, List[dict]] = {}
    for name, seed, r in ordered:
        results.setdefault(name, []).append(r)
    fails = failing_runs(ordered)
    if args.generated:
        by_fam: Dict[str, List[dict]] = {}
        for name, seed, r in ordered:
            by_fam.setdefault(families[name], []).append(r)
        counts = {fam: len(ws) for fam, ws in by_family.items()}
        text = family_table(by_fam, counts) + "\n\n" + endings_table(by_fam)
        md = ["# Generated worlds", "", f"gen seeds {args.gen_seeds}, run seeds {args.seeds}, "
              f"{len(jobs)} runs", "", text, "", "## Per world", "", table(results), "",
              failing_text(fails, True, args.out)]
    else:
        text = table(results) + "\n\n" + endings_table(results, "world")
        md = ["# World suite", "", text, "", failing_text(fails, True, args.out)]
    if args.target != "host":
        from explore_tools import stepcost
        runs = []
        for name, seed, r in ordered:
            try:
                run = stepcost.load(Path(r["run_dir"]), None)
                run.name = f"{name} seed {seed}"
                runs.append(run)
            except (stepcost.UsageError, OSError, KeyError) as e:
                print(f"suite: {name} seed {seed}: no step costs ({e})", file=sys.stderr)
        if runs:
            cost_lines, _ = stepcost.report(runs, 10)
            text += f"\n\nInstructions per explorer_step on {args.target} (QEMU -icount):\n\n" + "\n".join(cost_lines)
            md += ["## Instructions per step", "", "\n".join(cost_lines), ""]
            try:
                stepcost.draw(runs, args.out / "stepcost.png")
                md += ["![instructions per step](stepcost.png)", ""]
            except Exception as e:  # the table stands without its picture
                print(f"suite: could not draw the step costs: {e}", file=sys.stderr)
    print(text)
    print(failing_text(fails))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "report.md").write_text("\n".join(md) + "\n")
    if args.markdown:
        args.markdown.write_text(text + "\n")
    (args.out / "suite.json").write_text(json.dumps(results, indent=2) + "\n")
    print(f"report: {args.out / 'report.md'}")
    crashed = [f"{name} seed {seed}" for name, seed, r in ordered if "error" in r]
    if crashed:
        print(f"suite: {len(crashed)} run(s) left no usable summary: {', '.join(crashed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
