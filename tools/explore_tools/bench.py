"""The benchmark report: speed against LCM's own ceiling, the paper's Figure 3 claim, the cost of
an exploration against a lower bound, and where the method breaks as the noise grows.

    tools/bench [--quick] [--out DIR]        (python -m explore_tools.bench, inside tools/netns-run)

Writes DIR/report.md (tables, each figure with its baseline) and the PNG plots beside it, and
prints the tables. Every run is a real one (explore-firmware and hostsim of the host-release
build over LCM, one after another, so that the timings do not share the machine); figures that
depend on the machine's speed are set against a baseline measured in the same report (the raw
LCM round trip). ``--quick`` (the CI mode, about a minute): the Figure 5 and corridor worlds,
fewer round trips, the noise sweep at two levels on one world. The full report: every world of
the suite and the noise sweep over 0.5x..3x the paper's vision error and growing odometry drift
(runs by explore-sweep on a Dask LocalCluster).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("EXPLORE_BENCH_BUILD", REPO / "build" / "host-release"))
WORLDS = REPO / "hostsim" / "worlds"
URL_PORT = 7900


def _url(k: int) -> str:
    return f"udpm://239.255.76.67:{URL_PORT + k}?ttl=0"


def _bin(*parts: str) -> Path:
    return BUILD.joinpath(*parts)


FIRMWARE = ("firmware", "platform", "host", "explore-firmware")
HOSTSIM = ("hostsim", "hostsim")
LCM_RTT = ("tests", "bench", "lcm_rtt")
VALIDATOR = ("tests", "hostsim", "test_world")  # the world loader's check of generated worlds


def say(msg: str) -> None:
    print(f"bench: {msg}", file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------------------------
# Runs

def run(world: Path, out: Path, k: int, seed: int = 1, extra: Sequence[str] = ()) -> dict:
    """One exploration through the launcher; its summary (with ``run_dir``)."""
    from explore_tools import suite
    s = suite.run_one(world, seed, out, None, url=_url(k), firmware=_bin(*FIRMWARE), hostsim=_bin(*HOSTSIM),
                      extra=list(extra))
    if "error" in s:
        raise RuntimeError(f"{world.name}: {s['error']}")
    return s


def placements() -> List[Tuple[str, Optional[Tuple[int, int]]]]:
    """Where the two processes of a lockstep loop run: (name, (hostsim's CPU, the core's) or None
    for the system's choice). Each is measured with the round trip between two processes placed
    the same way: the ceiling of a placement is its own."""
    cpus = sorted(os.sched_getaffinity(0))
    out: List[Tuple[str, Optional[Tuple[int, int]]]] = []
    if len(cpus) >= 2:
        out.append(("a CPU each", (cpus[0], cpus[1])))
    out.append(("one CPU for both", (cpus[0], cpus[0])))
    out.append(("the system's choice", None))
    return out


def _cpus_args(cpus: Optional[Tuple[int, int]]) -> List[str]:
    return [] if cpus is None else ["--cpus", f"{cpus[0]},{cpus[1]}"]


def lcm_round_trip(count: int, cpus: Optional[Tuple[int, int]] = None) -> Dict[str, float]:
    """The raw LCM round trip of a sensor-frame-sized message between two processes (lcm_rtt),
    ping on ``cpus[0]`` and pong on ``cpus[1]`` when given (as hostsim and the core)."""
    from explore_tools.launch import pinned
    rtt = _bin(*LCM_RTT)
    pong = subprocess.Popen([str(rtt), "pong", "--lcm-url", _url(99)], stdout=subprocess.PIPE, text=True,
                            preexec_fn=pinned(cpus[1] if cpus else None))
    try:
        pong.stdout.readline()  # "pong ready"
        res = subprocess.run([str(rtt), "ping", "--lcm-url", _url(99), "--count", str(count)],
                             capture_output=True, text=True, timeout=300,
                             preexec_fn=pinned(cpus[0] if cpus else None))
    finally:
        pong.send_signal(signal.SIGTERM)
        try:
            pong.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pong.kill()
    if res.returncode != 0:
        raise RuntimeError(f"lcm_rtt: {res.stderr.strip()}")
    return {k: float(v) for k, v in re.findall(r"(\w+)=([0-9.]+)", res.stdout)}


def physics_us(world: Path, periods: int) -> float:
    """hostsim's physics and sensing alone, µs per control period (--bench-physics)."""
    out = subprocess.run([str(_bin(*HOSTSIM)), "--world", str(world), "--bench-physics", str(periods)],
                         capture_output=True, text=True, check=True).stdout
    return 1e6 / float(re.search(r"periods_per_s=([0-9.]+)", out).group(1))


def firmware_costs(summary: dict) -> Dict[str, float]:
    """explore-firmware's own wall-clock costs per stepped frame, µs, from its exit line in the
    run's summary: the core up to the command (step_ns), the core after it (finish_ns), and the
    whole handling of a sensor packet (handler_ns), which includes both."""
    line = summary.get("firmware_last_line") or ""
    fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
    frames = int(fields.get("frames", 0) or 0)
    if frames <= 0 or "step_ns" not in fields or "handler_ns" not in fields:
        return {"core_us": float("nan"), "finish_us": float("nan"), "handler_us": float("nan")}
    # an explore-firmware without finish_ns steps whole before its command: nothing after it
    return {"core_us": int(fields["step_ns"]) / frames / 1000.0,
            "finish_us": int(fields.get("finish_ns", 0)) / frames / 1000.0,
            "handler_us": int(fields["handler_ns"]) / frames / 1000.0}


def loop_latency(out: Path, frames: int) -> Dict[str, float]:
    """Frame → command round trips of the firmware alone (the launcher's bring-up loop)."""
    res = subprocess.run([sys.executable, "-m", "explore_tools.launch", "--firmware", str(_bin(*FIRMWARE)),
                          "--frame-source", str(frames), "--bad-packets", "0", "--out", str(out),
                          "--lcm-url", _url(98)], capture_output=True, text=True, timeout=600)
    src = json.loads((out / "framesource.json").read_text()) if (out / "framesource.json").is_file() else {}
    if not src or src.get("misses", 1) != 0:  # (the loop's own log may miss a packet on a busy machine)
        raise RuntimeError(f"the frame loop failed: {res.stdout[-800:]} {res.stderr[-800:]}")
    return src


def loss_at_rate(rate_hz: float, seconds: float) -> Dict[str, float]:
    """Frames published at ``rate_hz`` without waiting for answers, to explore-firmware (hold):
    the share answered and the share the firmware counted missing."""
    from explore_tools import framesource, lcmtypes
    import lcm
    url = _url(97)
    fw = subprocess.Popen([str(_bin(*FIRMWARE)), "--lcm-url", url, "--mode", "hold", "--quiet"],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    lc = lcm.LCM(url)
    answers = set()
    statuses: List[object] = []
    lc.subscribe(lcmtypes.channels.CMD, lambda _, d: answers.add(lcmtypes.motion_cmd_t.decode(d).seq))
    lc.subscribe(lcmtypes.channels.STATUS, lambda _, d: statuses.append(lcmtypes.explorer_status_t.decode(d)))
    frames = [f.encode() for f in framesource.synthetic_frames(1, int(rate_hz * seconds), first_seq=1)]
    time.sleep(0.5)
    t0 = time.monotonic()
    for i, data in enumerate(frames):
        lc.publish(lcmtypes.channels.SENSOR, data)
        while True:  # pace to the rate, handling answers meanwhile
            left = t0 + (i + 1) / rate_hz - time.monotonic()
            if left <= 0:
                break
            lc.handle_timeout(max(1, int(left * 1000)))
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        lc.handle_timeout(50)
    fw.send_signal(signal.SIGTERM)
    fw.wait(timeout=10)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        lc.handle_timeout(50)
    sent = len(frames)
    last = statuses[-1] if statuses else None
    return {"rate_hz": rate_hz, "sent": sent, "answered": len(answers),
            "loss": round(1.0 - len(answers) / sent, 5),
            "stepped": last.frames if last else None, "counted_missing": last.frames_missed if last else None}


# ---------------------------------------------------------------------------------------------
# Report pieces

def table(head: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    def cell(v: object) -> str:
        if isinstance(v, float):
            return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"
        return "-" if v is None else str(v)
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" if i == 0 else "---:" for i in range(len(head))) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(cell(v) for v in r) + " |")
    return "\n".join(lines)


def visited_over_time(run_dir: Path) -> List[Tuple[float, int]]:
    """(simulated s, landmarks visited) at every explorer status of the run's log."""
    import lcm
    from explore_tools import lcmtypes
    out: List[Tuple[float, int]] = []
    visited_state = lcmtypes.explore.landmark_report_t.STATE_VISITED
    for ev in lcm.EventLog(str(run_dir / "log.lcm"), "r"):
        if ev.channel != lcmtypes.channels.STATUS:
            continue
        try:
            st = lcmtypes.explorer_status_t.decode(ev.data)
        except Exception:
            continue
        lms = list(st.landmarks)[:max(0, st.landmark_count)]
        n = sum(1 for l in lms if l.state == visited_state)
        out.append((st.utime / 1e6, n))
    return out


def plot_visited(series: Dict[str, List[Tuple[float, int]]], png: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, pts in series.items():
        if pts:
            ax.step([p[0] for p in pts], [p[1] for p in pts], where="post", label=name)
    ax.set_xlabel("simulated time, s")
    ax.set_ylabel("landmarks visited")
    ax.set_title("Landmarks visited against simulated time")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def plot_sweep(rows: List[dict], key: str, scale: float, xlabel: str, png: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    xs = sorted({float(r[key]) for r in rows})
    succ, ratio = [], []
    for x in xs:
        g = [r for r in rows if float(r[key]) == x]
        succ.append(statistics.mean(r["success"] for r in g))
        rs = [r["path_ratio"] for r in g if r["path_ratio"] is not None]
        ratio.append(statistics.median(rs) if rs else float("nan"))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot([x / scale for x in xs], succ, "o-", label="success rate (every landmark visited, correct)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.05, 1.05)
    ax2 = ax.twinx()
    ax2.plot([x / scale for x in xs], ratio, "s--", color="tab:red", label="path / lower bound (median)")
    ax2.set_ylabel("path / lower bound")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def sweep(out: Path, worlds: Sequence[str], seeds: str, param: str, workers: int) -> List[dict]:
    """explore-sweep over one parameter; rows with success and path ratio."""
    from explore_tools import efficiency
    cmd = [sys.executable, "-m", "explore_tools.sweep", "--worlds", *worlds, "--seeds", seeds, "--param", param,
           "--out", str(out), "--no-netns", "--workers", str(workers), "--base-port", str(URL_PORT + 200),
           "--firmware", str(_bin(*FIRMWARE)), "--hostsim", str(_bin(*HOSTSIM)), "--validator", str(_bin(*VALIDATOR))]
    res = subprocess.run(cmd, capture_output=True, text=True)
    path = out / "results.csv"
    if not path.is_file():
        raise RuntimeError(f"explore-sweep failed (exit {res.returncode}): {res.stderr[-1500:]}")
    rows = list(csv.DictReader(path.open()))
    bounds: Dict[str, float] = {}
    for r in rows:
        r["success"] = 1.0 if (r.get("outcome") == "complete" and r.get("correct") == r.get("landmarks")) else 0.0
        wf = Path(r["run_dir"]) / "world.json"
        key = r["world"]
        if key not in bounds:
            from explore_tools import world as worldmod
            bounds[key] = float(efficiency.lower_bound(worldmod.load(wf))["bound_m"]) if wf.is_file() else float("nan")
        pl = float(r["path_length_m"]) if r.get("path_length_m") not in (None, "") else None
        r["path_ratio"] = pl / bounds[key] if pl is not None and bounds[key] > 0 else None
    return rows


# ---------------------------------------------------------------------------------------------

def main(argv: Optional[Sequence[str]] = None) -> int:
    try:
        return _main(argv)
    except RuntimeError as e:  # a stage that could not run: its reason, not a traceback
        print(f"tools/bench: {e}", file=sys.stderr)
        return 1


def _main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="tools/bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the CI mode: fewer worlds and round trips (about a minute)")
    ap.add_argument("--out", type=Path, default=REPO / "runs" / "bench", help="report directory (default runs/bench)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="Dask workers of the noise sweep")
    ap.add_argument("--build", type=Path, help="the build whose programs to run (default build/host-release)")
    args = ap.parse_args(argv)
    global BUILD
    if args.build is not None:
        BUILD = args.build.resolve()
    for part in (FIRMWARE, HOSTSIM, LCM_RTT):
        if not _bin(*part).is_file():
            print(f"tools/bench: {_bin(*part)} is not built (cmake --preset host-release && cmake --build "
                  f"--preset host-release)", file=sys.stderr)
            return 2
    out = args.out
    if out.exists() and any(out.iterdir()):
        print(f"tools/bench: {out} holds a report already; give another --out", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    (out / "runs").mkdir()
    from explore_tools import drift, efficiency, fig3
    t_start = time.monotonic()
    md: List[str] = [f"# Benchmark report{' (quick)' if args.quick else ''}", "",
                     f"Machine: {os.cpu_count()} cores; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; "
                     f"build {BUILD.relative_to(REPO) if BUILD.is_relative_to(REPO) else BUILD}.", ""]
    k = 0

    # --- 1. speed ---------------------------------------------------------------------------
    # The suite's worlds with the loop's two processes placed as the first placement (a CPU each
    # where there are two), then the Figure 5 world in every placement; each run just after the
    # round trip between two processes placed the same way (its batch), and its ratio to that.
    worlds = ["fig5_room", "fig3_corridor"] if args.quick else sorted(p.stem for p in WORLDS.glob("*.json"))
    places = placements()
    main_place, main_cpus = places[0]
    runs: Dict[str, dict] = {}
    batches: Dict[str, Dict[str, float]] = {}
    for name in worlds:
        say(f"LCM round trip (lcm_rtt, {main_place}), then exploring {name}")
        batches[name] = lcm_round_trip(1000 if args.quick else 4000, main_cpus)
        runs[name] = run(WORLDS / f"{name}.json", out / "runs" / name, k, extra=_cpus_args(main_cpus))
        k += 1
    place_rows = []
    for pname, pcpus in places:
        if pcpus == main_cpus:  # the suite's run of it, just made
            b, s = batches["fig5_room"], runs["fig5_room"]
        else:
            say(f"LCM round trip and the Figure 5 world, {pname}")
            b = lcm_round_trip(1000 if args.quick else 4000, pcpus)
            s = run(WORLDS / "fig5_room.json", out / "runs" / f"fig5_room-{k}", k, extra=_cpus_args(pcpus))
            k += 1
        rtf = float(s.get("real_time_factor") or 0.0)
        place_rows.append([pname, "-" if pcpus is None else f"{pcpus[0]}, {pcpus[1]}", round(b["p50_us"], 1),
                           round(b["p99_us"], 1), round(100_000.0 / b["p50_us"]), rtf,
                           round(1e5 / rtf, 1) if rtf > 0 else None,
                           round(rtf / (100_000.0 / b["p50_us"]), 3)])
    rtt = {key: statistics.median(b[key] for b in batches.values()) for key in ("p50_us", "p99_us", "p999_us")}
    rtt["bytes"] = next(iter(batches.values()))["bytes"]
    rtt["count"] = sum(b["count"] for b in batches.values())
    p50s = [b["p50_us"] for b in batches.values()]
    ceiling = 100_000.0 / rtt["p50_us"]  # real-time factor if a 100 ms period cost one round trip
    phys = physics_us(WORLDS / "fig5_room.json", 2000 if args.quick else 20000)
    speed_rows = []
    for name, s in runs.items():
        rtf = float(s.get("real_time_factor") or 0.0)
        step_us = 1e5 / rtf if rtf > 0 else float("nan")
        ceil_here = 100_000.0 / batches[name]["p50_us"]  # the ceiling of the moment, as the machine was then
        speed_rows.append([name, s.get("outcome"), rtf, round(step_us, 1), round(batches[name]["p50_us"], 1),
                           round(ceil_here, 0), round(rtf / ceil_here, 3)])
    ratios_main = [r[6] for r in speed_rows]
    fig5_rtf = float(runs["fig5_room"].get("real_time_factor") or 0.0)
    step_us = 1e5 / fig5_rtf
    fw = firmware_costs(runs["fig5_room"])
    core_us, finish_us = fw["core_us"], fw["finish_us"]
    fw_io_us = fw["handler_us"] - core_us - finish_us
    rt5 = batches["fig5_room"]["p50_us"]  # the round trip of the moment of the Figure 5 run
    md += ["## 1. Speed against the ceiling of LCM", "",
           f"Baseline: the raw LCM round trip of a sensor-frame-sized message ({int(rtt['bytes'])} bytes) between "
           f"two processes over udpm (tests/bench/lcm_rtt.c), placed on the CPUs as the loop's two processes "
           f"are and measured just before each world's run. With {main_place} "
           f"({'hostsim and the ping on CPU %d, the core and the pong on CPU %d' % main_cpus if main_cpus else 'unpinned'}), "
           f"{int(rtt['count'])} round trips in {len(batches)} batches: p50 {rtt['p50_us']:.1f} µs (the median of "
           f"the batches; {min(p50s):.1f} to {max(p50s):.1f}), p99 {rtt['p99_us']:.1f} µs, p99.9 "
           f"{rtt['p999_us']:.1f} µs. A lockstep period costs at least one round trip, so the ceiling is "
           f"100 ms / p50 = **{ceiling:.0f}× real time**; each world's ratio is to the ceiling of its own batch.", "",
           table(["world", "outcome", "real-time factor", "µs per period", "round trip p50 µs", "ceiling",
                  "ratio (goal ≥ 0.8)"], speed_rows), "",
           f"Ratio over the suite: median **{statistics.median(ratios_main):.3f}**, lowest {min(ratios_main):.3f}.", "",
           "The placement of the two processes moves the round trip more than anything the loop does (on a "
           "virtual machine, waking a process on another, idle CPU costs more than the switch to it on the same "
           "one). The Figure 5 world in each placement, against the round trip placed the same way:", "",
           table(["placement", "CPUs (hostsim, core)", "round trip p50 µs", "p99 µs", "ceiling", "real-time factor",
                  "µs per period", "ratio"], place_rows), "",
           "On one CPU the loop is fastest but its work cannot overlap the other process's: every µs of physics, "
           "core and logging adds to the round trip, so its ratio is the lowest. With a CPU each, the simulator "
           "logs the frame and its truth while the core steps, and the core finishes its step (the range ring "
           "into its local map, the place-graph upkeep) and publishes its periodic telemetry while the "
           "simulator steps the physics: only the physics, the sensing, the core's step up to the command and "
           "the two encodings are on the loop's critical path.", "",
           f"Where a period's {step_us:.0f} µs go (Figure 5 world, {main_place}; hostsim --bench-physics for physics "
           f"and sensing alone; explore-firmware's own clock, in the same run, for the core before and after the "
           f"command and for the rest of its handling of a frame; the round trip just before the run for the "
           f"transport; what is left is hostsim's encoding, decoding and log and the lockstep's bookkeeping, less "
           f"what overlaps):", "",
           table(["part", "µs", "share"],
                 [["physics + sensing (hostsim)", round(phys, 1), f"{100 * phys / step_us:.0f} %"],
                  ["core up to the command (explorer_step_command)", round(core_us, 1),
                   f"{100 * core_us / step_us:.0f} %"],
                  ["core after the command (explorer_step_finish: the range ring into its map, the "
                   "place-graph upkeep)", round(finish_us, 1), f"{100 * finish_us / step_us:.0f} %"],
                  ["firmware decode + encode + publish + telemetry", round(fw_io_us, 1),
                   f"{100 * fw_io_us / step_us:.0f} %"],
                  ["transport (LCM round trip, p50, its batch)", round(rt5, 1), f"{100 * rt5 / step_us:.0f} %"],
                  ["the rest", round(step_us - phys - rt5 - fw["handler_us"], 1),
                   f"{100 * (step_us - phys - rt5 - fw['handler_us']) / step_us:.0f} %"]]), "",
           "(The core's work after the command and the firmware's telemetry are off the critical path but in its "
           "handling time, so the rest can be negative: that is the overlap.)", ""]
    floor_us = rt5 + phys + core_us
    md += [f"A lockstep period cannot cost less than the round trip, the physics and the core's step up to the "
           f"command one after another: {floor_us:.1f} µs, at best {1e5 / floor_us:.0f}× real time, a ratio of "
           f"{rt5 / floor_us:.2f} to the ceiling, with every encoding, decoding and log for free. "
           f"This run's period is {step_us / floor_us:.2f}× that floor.", ""]
    say("frame → command latency (the firmware alone)")
    lat = loop_latency(out / "runs" / "loop", 2000 if args.quick else 10000)
    say("loss at 10x the design rate")
    loss = loss_at_rate(100.0, 3.0 if args.quick else 20.0)
    md += [f"Frame → command round trip of explore-firmware alone (framesource in lockstep, "
           f"{lat.get('frames_sent')} frames): p50 {lat.get('rtt_us_p50', float('nan')):.0f} µs, p99 "
           f"{lat.get('rtt_us_p99', float('nan')):.0f} µs; {lat.get('frames_per_s', 0):.0f} frames/s.", "",
           f"At 10× the design rate (100 Hz, frames sent without waiting): {loss['sent']} sent, {loss['answered']} "
           f"answered, loss {100 * loss['loss']:.2f} %; the firmware stepped {loss['stepped']} and counted "
           f"{loss['counted_missing']} missing.", ""]

    # --- 2. Figure 3 ------------------------------------------------------------------------
    say("Figure 3: the corridor with systematic odometry error")
    wdoc = json.loads((WORLDS / "fig3_corridor.json").read_text(encoding="utf-8-sig"))
    wdoc.setdefault("noise", {}).update(odom_wheel_radius_frac=0.005, odom_wheelbase_frac=0.01)
    wsys = out / "runs" / "fig3_corridor_systematic.json"
    wsys.write_text(json.dumps(wdoc))
    runs_sys = run(wsys, out / "runs" / "fig3_corridor_systematic", k)
    k += 1
    md += ["## 2. The Figure 3 claim", "",
           "Along the corridor's chain of 15 landmarks: the error (|centre − truth|) and bound width of the relation "
           "k → k+1 as the relational map holds it, against the global-frame baseline (every landmark chained into "
           "landmark 1's frame by the robot's sightings and odometry, bounded as the core bounds its pose boxes), "
           "and the global frame's 1 → k+1 (explore_tools.fig3).", ""]
    for label, rdir in (("today's noise", Path(runs["fig3_corridor"]["run_dir"])),
                        ("with systematic odometry error (wheel radius ±0.5 %, wheelbase ±1 %)",
                         Path(runs_sys["run_dir"]))):
        f = fig3.measure(rdir)
        png = out / f"fig3_{'systematic' if 'systematic' in label else 'default'}.png"
        fig3.plot(f, png, f"fig3_corridor, {label}")
        d = drift.dead_reckoning(rdir / "log.lcm")
        md += [f"### {label.capitalize()}", "", fig3.table(f), "",
               f"Dead reckoning over the run: {d.final_error_m:.2f} m off after {d.path_m:.0f} m "
               f"({100 * d.error_per_m:.2f} %).", "", f"![Figure 3, {label}]({png.name})", ""]

    # --- 3. efficiency ----------------------------------------------------------------------
    say("efficiency")
    eff_rows = []
    for name, s in runs.items():
        e = efficiency.run_ratio(Path(s["run_dir"]))
        fs = efficiency.final_search(Path(s["run_dir"]))
        eff_rows.append([name, s.get("outcome"), e["path_m"], e["bound_m"], e["ratio"], round(fs["final_search_m"], 1),
                         round((e["path_m"] - fs["final_search_m"]) / e["bound_m"], 2) if e["bound_m"] else None])
    ratios = [r[4] for r in eff_rows if r[4] is not None]
    ratios_before = [r[6] for r in eff_rows if r[6] is not None]
    plot_visited({n: visited_over_time(Path(s["run_dir"])) for n, s in runs.items()}, out / "visited.png")
    md += ["## 3. Exploration efficiency", "",
           "Baseline: a lower bound from the truth, the perimeters of the landmark-bearing C-space obstacles "
           "offset by the following distance plus the shortest path through them (explore_tools.efficiency).", "",
           table(["world", "outcome", "path m", "lower bound m", "path / bound", "final search m",
                  "path / bound before it"], eff_rows), "",
           f"Median ratio **{statistics.median(ratios):.2f}** (target ≤ 1.5). The final search is the path after "
           f"the last status that changed what the explorer knew (a landmark found or visited): the frontier trips "
           f"that ended the run by finding nothing (explore_tools.efficiency.final_search); before it, the median "
           f"is {statistics.median(ratios_before):.2f}.", "",
           "![Landmarks visited against simulated time](visited.png)", ""]

    # --- 4. noise sweep ---------------------------------------------------------------------
    say("noise sweep")
    base_kr, base_ka = 0.01, 2.0
    vis = [0.5, 3.0] if args.quick else [0.5, 1.0, 1.5, 2.0, 3.0]
    # the full sweep: two suite worlds and 4 generated worlds of each family (explore-worldgen,
    # the sweep's generator seeds 1000-1003): worlds nobody tuned for, of every kind
    families = ("rooms", "hall", "clutter", "concave", "mixed")
    sweep_worlds = ["fig5_room"] if args.quick else ["fig5_room", "office", *(f"{f}:4" for f in families)]
    seeds = "1" if args.quick else "1-2"
    rows_v = sweep(out / "sweep-vision", sweep_worlds, seeds, "noise.k_r=" + ",".join(f"{base_kr * m:g}" for m in vis),
                   args.workers)
    drifts = [0.0, 0.005] if args.quick else [0.0, 0.0025, 0.005, 0.01]
    rows_d = sweep(out / "sweep-drift", sweep_worlds, seeds, "noise.odom_wheel_radius_frac=" +
                   ",".join(f"{x:g}" for x in drifts), args.workers)
    plot_sweep(rows_v, "noise.k_r", base_kr, "vision range error k_r, times the paper's (0.01 /m)",
               out / "sweep_vision.png")
    plot_sweep(rows_d, "noise.odom_wheel_radius_frac", 1.0, "wheel radius error (fraction, drawn per run)",
               out / "sweep_drift.png")

    def agg(rows: List[dict], key: str, scale: float) -> List[List[object]]:
        res = []
        for x in sorted({float(r[key]) for r in rows}):
            g = [r for r in rows if float(r[key]) == x]
            rs = [r["path_ratio"] for r in g if r["path_ratio"] is not None]
            res.append([f"{x / scale:g}", len(g), round(statistics.mean(r["success"] for r in g), 3),
                        round(statistics.median(rs), 3) if rs else None])
        return res
    md += ["## 4. Where the method breaks", "",
           f"explore-sweep on a Dask LocalCluster ({args.workers} workers) over {', '.join(sweep_worlds)} "
           f"(FAMILY:K: the first K generated worlds of the family, explore-worldgen seeds 1000 on), seeds "
           f"{seeds}. Success: complete, every landmark visited and correctly classified.", "",
           "Vision error (k_r, times the paper's 0.01 /m; k_a stays 2°/m):", "",
           table(["k_r ×", "runs", "success rate", "path / bound (median)"], agg(rows_v, "noise.k_r", base_kr)), "",
           "![vision sweep](sweep_vision.png)", "",
           "Odometry drift (wheel radius error, each wheel drawn per run within ±this; the launcher widens the "
           "core's odometry bounds to cover it):", "",
           table(["wheel radius ±", "runs", "success rate", "path / bound (median)"],
                 agg(rows_d, "noise.odom_wheel_radius_frac", 1.0)), "",
           "![drift sweep](sweep_drift.png)", ""]
    # success and efficiency by kind of world, at today's noise (the drift sweep's wheel error 0)
    base = [r for r in rows_d if float(r["noise.odom_wheel_radius_frac"]) == 0.0]
    kinds: Dict[str, List[dict]] = {}
    for r in base:
        kind = r["world"].split("-")[0] if r["world"].split("-")[0] in families else r["world"]
        kinds.setdefault(kind, []).append(r)
    kind_rows = []
    for kind, g in kinds.items():
        rs = [r["path_ratio"] for r in g if r["path_ratio"] is not None]
        kind_rows.append([kind, len(g), round(statistics.mean(r["success"] for r in g), 3),
                          round(statistics.median(rs), 2) if rs else None])
    all_rs = [r["path_ratio"] for r in base if r["path_ratio"] is not None]
    before_rs, searches = [], []
    for r in base:
        if r["path_ratio"] is None or not (Path(r["run_dir"]) / "log.lcm").is_file():
            continue
        fs = efficiency.final_search(Path(r["run_dir"]))
        searches.append(fs["final_search_m"])
        if fs["path_m"] > 0:
            before_rs.append(r["path_ratio"] * (fs["path_m"] - fs["final_search_m"]) / fs["path_m"])
    md += ["By kind of world, at today's noise (the drift sweep's runs without wheel error; generated "
           "families by name):", "",
           table(["world or family", "runs", "success rate", "path / bound (median)"], kind_rows), "",
           f"Median path / bound over these {len(all_rs)} runs: "
           f"**{statistics.median(all_rs) if all_rs else float('nan'):.2f}** (target ≤ 1.5); the final search "
           f"that found nothing took a median {statistics.median(searches) if searches else float('nan'):.0f} m "
           f"of each, and before it the median is "
           f"{statistics.median(before_rs) if before_rs else float('nan'):.2f}.", ""]
    md += [f"Report made in {time.monotonic() - t_start:.0f} s.", ""]
    (out / "report.md").write_text("\n".join(md))
    print("\n".join(md))
    say(f"report in {out / 'report.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
