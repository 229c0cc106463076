"""Sweeps: a grid of runs (worlds × parameter values × seeds) run by Dask, one table and plots.

    explore-sweep --worlds rooms:2,hall:2 --gen-seeds 5000-5001 --seeds 1-3 \\
        --param noise.k_r=0.005,0.01,0.02 --max-sim-time 1800 --out runs/sweep-kr
    explore-sweep --worlds fig5_room office hostsim/worlds/concave.json --seeds 1-5 --workers 2
    explore-sweep ... --scheduler tcp://HOST:8786      # an existing Dask cluster
    explore-sweep ... --serial                          # the same grid in this process, no Dask
    explore-sweep ... --dry-run                         # print the grid, run nothing

The grid. ``--worlds`` takes world files, folders (every ``*.json`` in them), names of the
hand-made suite (``hostsim/worlds/NAME.json``) and generated specs ``FAMILY[:K]`` (the first K of
``--gen-seeds``, drawn by explore_tools.worldgen into OUT/worlds/ as explore-suite does).
``--seeds`` are the run seeds. Each ``--param KEY=V1,V2,...`` adds a dimension: the world
file's value at KEY (``noise.k_r``, ``noise.odom_trans_frac``, ``sensors.vision_range``, ...;
``--list-params`` names them all with their limits) is replaced in a copy of the world that the
run uses (kept as RUN/world.json); ``max_sim_time`` is the launcher's time limit instead
(default ``--max-sim-time``). Runs are numbered in the order world, parameters, seed.

A run is one launcher invocation (``python -m explore_tools.launch --world W --seed N --out
RUN --lcm-url URL``) in OUT/runs/<index>-<world>[-<params>]-seed<N>. Run i gets the LCM URL
``udpm://239.255.76.67:<base + i>?ttl=0`` (``--base-port``, default 7667): a multicast port
of its own, so concurrent runs never see each other's traffic, and a run needs no private
network namespace and no root (on a cluster node, only the usual multicast route on the
loopback: README "LCM on your own machine"). Where a namespace can be made (root and
``unshare``), a sweep with the embedded cluster or ``--serial`` runs inside one
(tools/netns-run), as the suite does; ``--no-netns`` runs on this machine's network instead.

The engine. By default an embedded ``distributed.LocalCluster`` with one single-threaded
worker process per core (``--workers N`` to set how many). ``--scheduler tcp://HOST:8786``
submits to an existing cluster instead; its workers need this package installed (the same
venv), the firmware and hostsim binaries at the paths given, and OUT on a shared filesystem.
On Slurm, start the cluster with dask-jobqueue (not a dependency of this package)::

    from dask_jobqueue import SLURMCluster
    cluster = SLURMCluster(cores=1, processes=1, memory="2GB", walltime="02:00:00",
                           python="/path/to/repo/.venv/bin/python",
                           scheduler_options={"port": 8786})
    cluster.scale(jobs=32)          # 32 single-core workers
    print(cluster.scheduler_address)    # then: explore-sweep ... --scheduler tcp://HOST:8786

``--serial`` runs the same grid one run after another in this process, without Dask: the
reference a cluster's results must equal (runs are deterministic). One progress line per
finished run goes to stderr; a run that fails (no summary, a launcher error, a lost worker) is
a row with its ``error``, never dropped (the exit status is then 1; 2 for a sweep refused
before it starts: a bad option, world or parameter, or an --out that holds results).

Results in OUT (which must not exist or be empty): results.csv (and results.parquet when
pyarrow is installed), one row per run: index, world, family, gen_seed, seed, every parameter,
max_sim_time, lcm_url, outcome, landmarks, visited, correct (visited and correctly
classified), path_length_m, sim_time_s, wall_time_s, real_time_factor, contacts,
lockstep_misses, commands (EXPLORE_CMD messages) and commands_sha256, run_dir, error;
results.json (the same rows), sweep.json (the grid and the engine), success_rate.png (share of
landmarks visited and correct per parameter value) and path_length.png (per parameter value;
per world when the sweep has no parameter).
"""
from __future__ import annotations

import argparse
import csv
import itertools
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from explore_tools import suite
from explore_tools.cmdlog import command_hash

REPO = Path(__file__).resolve().parents[2]
SUITE_WORLDS = REPO / "hostsim" / "worlds"
MCAST_GROUP = "239.255.76.67"
BASE_PORT = suite.BASE_PORT
LAUNCH_PARAM = "max_sim_time"

#: world keys a sweep may set: (lower bound, lower inclusive, upper bound, upper inclusive)
#: as hostsim/worlds/README.md gives them
WORLD_PARAMS: Dict[str, Tuple[float, bool, Optional[float], bool]] = {
    "noise.k_r": (0.0, True, 1.0, True),
    "noise.k_a_deg": (0.0, True, 5.0, True),
    "noise.range_noise": (0.0, True, 1.0, True),
    "noise.odom_trans_frac": (0.0, True, 1.0, False),
    "noise.odom_rot_frac": (0.0, True, 1.0, False),
    "noise.odom_rot_per_m_deg": (0.0, True, 10.0, True),
    "noise.control_v_frac": (0.0, True, 1.0, False),
    "noise.control_omega_frac": (0.0, True, 1.0, False),
    "noise.odom_wheel_radius_frac": (0.0, True, 0.05, True),
    "noise.odom_wheelbase_frac": (0.0, True, 0.1, True),
    "robot.max_speed": (0.01, True, 5.0, True),
    "robot.max_turn_deg_s": (1.0, True, 720.0, True),
    "sensors.vision_range": (0.1, True, 30.0, True),
    "sensors.vision_half_angle_deg": (0.0, False, 180.0, True),
    "sensors.range_max": (0.1, True, 65.535, True),
}
PARAMS = dict(WORLD_PARAMS, **{LAUNCH_PARAM: (0.0, False, None, False)})

COLUMNS_HEAD = ["index", "world", "family", "gen_seed", "seed"]
COLUMNS_TAIL = ["max_sim_time", "lcm_url", "outcome", "landmarks", "visited", "correct",
                "path_length_m", "sim_time_s", "wall_time_s", "real_time_factor", "contacts",
                "lockstep_misses", "commands", "commands_sha256", "run_dir", "error"]


class SweepError(ValueError):
    """A sweep that cannot be made as asked (a command-line error: exit status 2)."""


# ---------------------------------------------------------------------------------------------
# The grid

def lcm_url(port: int) -> str:
    return f"udpm://{MCAST_GROUP}:{port}?ttl=0"


def _limits_text(key: str) -> str:
    lo, lo_in, hi, hi_in = PARAMS[key]
    left = f"{'[' if lo_in else '('}{lo:g}"
    right = f"{hi:g}{']' if hi_in else ')'}" if hi is not None else "inf)"
    return f"{left}, {right}"


def parse_param(text: str) -> Tuple[str, List[float]]:
    """``noise.k_r=0.005,0.01`` -> ("noise.k_r", [0.005, 0.01]); SweepError when it is not a
    known key with numbers inside its limits."""
    key, eq, values = text.partition("=")
    key = key.strip()
    if not eq or not key:
        raise SweepError(f"--param {text!r}: want KEY=V1,V2,... (e.g. noise.k_r=0.005,0.01,0.02)")
    if key not in PARAMS:
        raise SweepError(f"--param {text!r}: unknown parameter {key!r}; one of {', '.join(PARAMS)}")
    out: List[float] = []
    for v in values.split(","):
        v = v.strip()
        try:
            x = float(v)
        except ValueError:
            raise SweepError(f"--param {text!r}: {v!r} is not a number") from None
        lo, lo_in, hi, hi_in = PARAMS[key]
        if x != x or (x < lo or (x == lo and not lo_in)) or (hi is not None and (x > hi or (x == hi and not hi_in))):
            raise SweepError(f"--param {text!r}: {v} is outside {key}'s limits {_limits_text(key)}")
        if x in out:
            raise SweepError(f"--param {text!r}: {v} is given twice")
        out.append(x)
    return key, out


def _is_generated(item: str) -> bool:
    from explore_tools import worldgen
    return item.partition(":")[0] in worldgen.FAMILIES and not Path(item).exists()


def _generated(item: str, gen_seeds: List[int], out: Path, validator: Optional[Path],
               generate: bool) -> List[Tuple[str, Path, str, Optional[int]]]:
    """The worlds of one generated spec FAMILY[:K], drawn into OUT/worlds/ when ``generate``."""
    [(fam, k)] = suite.parse_generated(item)
    if k is not None and k > len(gen_seeds):
        raise SweepError(f"{fam}:{k} wants {k} worlds but --gen-seeds gives {len(gen_seeds)}")
    if generate:
        files = suite.generate_worlds([(fam, k)], gen_seeds, out / "worlds", validator)[fam]
    else:
        files = [out / "worlds" / f"{fam}-{gs}.json" for gs in (gen_seeds if k is None else gen_seeds[:k])]
    return [(f.stem, f, fam, int(f.stem.rsplit("-", 1)[1])) for f in files]


def resolve_worlds(items: Sequence[str], gen_seeds: List[int], out: Path,
                   validator: Optional[Path], generate: bool = True) -> List[Tuple[str, Path, str, Optional[int]]]:
    """(name, file, family, gen seed) of every world named: files, folders, suite names and
    generated specs (drawn into OUT/worlds/ with explore_tools.suite when ``generate``)."""
    found: List[Tuple[str, Path, str, Optional[int]]] = []
    for raw in items:
        for item in (p.strip() for p in raw.split(",")):
            if not item:
                continue
            p = Path(item)
            if p.is_dir():
                files = sorted(p.glob("*.json"))
                if not files:
                    raise SweepError(f"--worlds {item}: no *.json world files in that folder")
                found += [(f.stem, f, "", None) for f in files]
            elif p.is_file():
                found.append((p.stem, p, "", None))
            elif _is_generated(item):
                found += _generated(item, gen_seeds, out, validator, generate)
            elif (SUITE_WORLDS / f"{item}.json").is_file():
                found.append((item, SUITE_WORLDS / f"{item}.json", "", None))
            else:
                raise SweepError(f"--worlds {item}: no such file or folder, suite world "
                                 f"({', '.join(sorted(f.stem for f in SUITE_WORLDS.glob('*.json')))}) "
                                 f"or generated family spec FAMILY[:K]")
    names = [n for n, *_ in found]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise SweepError(f"--worlds names {', '.join(dup)} more than once (worlds are told apart by file stem)")
    if not found:
        raise SweepError("--worlds names no world")
    return found


def _fmt(x: float) -> str:
    return f"{x:g}"


def plan_grid(worlds: Sequence[Tuple[str, Path, str, Optional[int]]], seeds: Sequence[int],
              params: Sequence[Tuple[str, List[float]]], max_sim_time: Optional[float], out: Path,
              base_port: int = BASE_PORT) -> List[Dict[str, Any]]:
    """One spec per run, numbered world-major, then parameter values, then seed; run i listens
    and publishes on multicast port ``base_port + i``."""
    keys = [k for k, _ in params]
    combos = list(itertools.product(*[vals for _, vals in params])) if params else [()]
    grid: List[Dict[str, Any]] = []
    for name, path, fam, gs in worlds:
        for combo in combos:
            values = dict(zip(keys, combo))
            for seed in seeds:
                i = len(grid)
                slug = "".join(f"-{k}={_fmt(v)}" for k, v in values.items())
                grid.append({
                    "index": i, "world": name, "world_file": str(path), "family": fam, "gen_seed": gs,
                    "seed": seed, "params": values,
                    "max_sim_time": values.get(LAUNCH_PARAM, max_sim_time),
                    "lcm_url": lcm_url(base_port + i),
                    "run_dir": str(out / "runs" / f"{i:04d}-{name}{slug}-seed{seed}"),
                })
    if grid and base_port + len(grid) - 1 > 65535:
        raise SweepError(f"{len(grid)} runs from --base-port {base_port} need ports past 65535; "
                         "give a lower --base-port")
    return grid


def world_text(world_file: Path, values: Dict[str, float]) -> str:
    """The world file, or a copy with each world parameter in ``values`` set."""
    text = Path(world_file).read_text(encoding="utf-8")
    world_values = {k: v for k, v in values.items() if k in WORLD_PARAMS}
    if not world_values:
        return text[1:] if text.startswith("\ufeff") else text  # a byte order mark is skipped, as hostsim does
    from explore_tools import world as worldmod
    doc = worldmod.read_json(Path(world_file))
    for key, v in world_values.items():
        section, field = key.split(".", 1)
        doc.setdefault(section, {})[field] = v
    return json.dumps(doc, indent=2) + "\n"


# ---------------------------------------------------------------------------------------------
# One run (on a worker, or in this process with --serial)

def _row(spec: Dict[str, Any]) -> Dict[str, Any]:
    row: Dict[str, Any] = {k: spec.get(k) for k in COLUMNS_HEAD}
    row.update(spec["params"])
    row.update({k: None for k in COLUMNS_TAIL})
    row.update(max_sim_time=spec["max_sim_time"], lcm_url=spec["lcm_url"], run_dir=spec["run_dir"])
    return row


def _fill(row: Dict[str, Any], s: dict) -> None:
    lms = s.get("landmarks") or []
    row["outcome"] = s.get("outcome")
    row["landmarks"] = len(lms)
    row["visited"] = sum(1 for l in lms if l.get("state") == "visited")
    row["correct"] = sum(1 for l in lms if l.get("state") == "visited" and l.get("classification_correct"))
    for k in ("path_length_m", "sim_time_s", "wall_time_s", "real_time_factor", "contacts", "lockstep_misses"):
        row[k] = s.get(k)


def run_task(spec: Dict[str, Any]) -> Dict[str, Any]:
    """Run one spec of the grid through the launcher; its result row (never raises: a failure
    is the row's ``error``)."""
    row = _row(spec)
    t0 = time.monotonic()
    run_dir = Path(spec["run_dir"])
    tmp = Path(tempfile.mkdtemp(prefix="explore-sweep-"))
    try:
        world = tmp / f"{spec['world']}.json"   # the stem names the world in the summary
        world.write_text(spec["world_text"])
        run_dir.parent.mkdir(parents=True, exist_ok=True)
        s = suite.run_one(world, spec["seed"], run_dir, spec["max_sim_time"], spec["lcm_url"],
                          Path(spec["firmware"]) if spec.get("firmware") else None,
                          Path(spec["hostsim"]) if spec.get("hostsim") else None)
        if run_dir.is_dir():
            shutil.copyfile(world, run_dir / "world.json")
        if "error" in s:
            row["error"] = s["error"]
            row["wall_time_s"] = round(s.get("wall_time_s", time.monotonic() - t0), 3)
            return row
        _fill(row, s)
        errors = []
        if s.get("launch_exit_status", 0) != 0:
            errors.append(f"launcher exit {s['launch_exit_status']}, firmware exit "
                          f"{s.get('firmware_exit_status')} ({s.get('firmware_last_line', '')})")
        if s.get("grading_error"):
            errors.append(f"not graded: {s['grading_error']}")
        if (run_dir / "log.lcm").is_file():
            row["commands_sha256"], row["commands"] = command_hash(run_dir / "log.lcm")
        else:
            errors.append("no log.lcm")
        row["error"] = "; ".join(errors) or None
    except Exception as e:  # recorded, never dropped
        row["error"] = f"{type(e).__name__}: {e}"
        if row["wall_time_s"] is None:
            row["wall_time_s"] = round(time.monotonic() - t0, 3)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return row


def _progress(done: int, total: int, row: Dict[str, Any], params: Sequence[str]) -> None:
    vals = "".join(f" {k}={_fmt(row[k])}" for k in params)
    if row.get("outcome") is None:
        state = f"FAILED: {str(row.get('error'))[:120]}"
    else:
        state = (f"{row['outcome']}, {row['visited']}/{row['landmarks']} visited, "
                 f"{row['correct']}/{row['landmarks']} correct, {row['path_length_m']:.1f} m, "
                 f"{row['sim_time_s']:.0f} s sim, {row['wall_time_s']:.1f} s wall")
        if row.get("error"):
            state += f" (error: {str(row['error'])[:80]})"
    print(f"[{done}/{total}] run {row['index']} {row['world']}{vals} seed {row['seed']}: {state}",
          file=sys.stderr, flush=True)


def run_serial(specs: List[Dict[str, Any]], params: Sequence[str]) -> List[Dict[str, Any]]:
    rows = []
    for done, spec in enumerate(specs, 1):
        rows.append(run_task(spec))
        _progress(done, len(specs), rows[-1], params)
    return rows


def run_dask(specs: List[Dict[str, Any]], params: Sequence[str], workers: Optional[int],
             scheduler: Optional[str]) -> Tuple[List[Dict[str, Any]], str, float]:
    """Every spec as one Dask task, on an embedded LocalCluster or the cluster at ``scheduler``;
    the rows in grid order, a description of the engine and the seconds it took to start."""
    import logging
    from distributed import Client, LocalCluster, as_completed
    cluster = None
    t0 = time.monotonic()
    if scheduler:
        client = Client(scheduler)
        n = len(client.scheduler_info().get("workers", {}))
        engine = f"Dask cluster at {scheduler} ({n} workers when submitted)"
    else:
        n = workers or os.cpu_count() or 1
        # A run's failure comes back through its future; a worker's heartbeat lost on a busy
        # machine (or at shutdown) is no news, so the workers' own logs are kept quiet.
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
        client = Client(cluster)
        engine = f"Dask LocalCluster, {n} worker processes × 1 thread"
    started = time.monotonic() - t0
    print(f"sweep: {len(specs)} runs on {engine} (started in {started:.1f} s)", file=sys.stderr, flush=True)
    rows: Dict[int, Dict[str, Any]] = {}
    try:
        futs = {client.submit(run_task, spec, key=f"explore-run-{spec['index']:04d}-{spec['world']}",
                              pure=False): spec for spec in specs}
        for done, fut in enumerate(as_completed(futs), 1):
            spec = futs[fut]
            try:
                row = fut.result()
            except Exception as e:  # a lost worker, a task Dask could not run: still a row
                row = _row(spec)
                row["error"] = f"dask: {type(e).__name__}: {e}"
            rows[spec["index"]] = row
            _progress(done, len(specs), row, params)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return [rows[s["index"]] for s in specs], engine, started


# ---------------------------------------------------------------------------------------------
# Results

def columns(params: Sequence[str]) -> List[str]:
    return COLUMNS_HEAD + [k for k in params if k != LAUNCH_PARAM] + COLUMNS_TAIL


def write_table(rows: List[Dict[str, Any]], cols: List[str], out: Path) -> List[Path]:
    written = [out / "results.csv", out / "results.json"]
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: "" if r.get(k) is None else r.get(k) for k in cols})
    (out / "results.json").write_text(json.dumps([{k: r.get(k) for k in cols} for r in rows], indent=2) + "\n")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return written
    pq.write_table(pa.Table.from_pylist([{k: r.get(k) for k in cols} for r in rows]), out / "results.parquet")
    return written + [out / "results.parquet"]


def _groups(rows: List[Dict[str, Any]], key: str) -> List[Tuple[Any, List[Dict[str, Any]]]]:
    by: Dict[Any, List[Dict[str, Any]]] = {}
    for r in rows:
        by.setdefault(r.get(key), []).append(r)
    return sorted(by.items(), key=lambda kv: (kv[0] is None, kv[0]))


def plot(rows: List[Dict[str, Any]], params: Sequence[str], out: Path) -> List[Path]:
    """success_rate.png and path_length.png: one panel per parameter (per world without one)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = list(params) or ["world"]
    ok = [r for r in rows if r.get("outcome") is not None and r.get("landmarks")]
    files = []
    for what, ylabel, fname in (("success", "landmarks visited and correct (share)", "success_rate.png"),
                                ("path", "path length (m)", "path_length.png")):
        fig, axes = plt.subplots(1, len(keys), figsize=(5.0 * len(keys), 4.0), squeeze=False)
        for ax, key in zip(axes[0], keys):
            groups = _groups(ok, key)
            xs = list(range(len(groups)))
            for x, (_, rs) in zip(xs, groups):
                ys = [r["correct"] / r["landmarks"] if what == "success" else r["path_length_m"] for r in rs]
                ax.scatter([x] * len(ys), ys, s=14, alpha=0.5, color="tab:blue")
                if what == "success":
                    mean = sum(r["correct"] for r in rs) / sum(r["landmarks"] for r in rs)
                else:
                    mean = sum(ys) / len(ys)
                ax.plot([x - 0.3, x + 0.3], [mean, mean], color="tab:red", lw=2)
                ax.annotate(f"{mean:.2f}" if what == "success" else f"{mean:.1f}", (x + 0.32, mean),
                            fontsize=8, va="center")
            ax.set_xticks(xs)
            ax.set_xticklabels([_fmt(v) if isinstance(v, float) else str(v) for v, _ in groups],
                               rotation=30 if key == "world" else 0, ha="right" if key == "world" else "center")
            ax.set_xlabel(key)
            ax.set_ylabel(ylabel)
            if what == "success":
                ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
            ax.set_title(f"{len(ok)} runs (dots), mean (bar)" + (f"; {len(rows) - len(ok)} failed" if len(ok) < len(rows) else ""),
                         fontsize=9)
        fig.tight_layout()
        fig.savefig(out / fname, dpi=110)
        plt.close(fig)
        files.append(out / fname)
    return files


# ---------------------------------------------------------------------------------------------
# The command

def _in_namespace(argv: List[str], args: argparse.Namespace) -> None:
    """Run this sweep again inside a private network namespace when one can be made and the
    sweep runs on this machine (the embedded cluster or --serial); warn when none can."""
    if args.scheduler or args.no_netns or args.dry_run or os.environ.get("EXPLORE_IN_NETNS") == "1":
        return
    try:
        ok = subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode == 0
    except OSError:
        ok = False
    if ok:
        netns = REPO / "tools" / "netns-run"
        sys.stdout.flush()
        sys.stderr.flush()
        os.execv(str(netns), [str(netns), "--", sys.executable, "-m", "explore_tools.sweep", *argv])
    print("sweep: cannot create a private network namespace (needs root and unshare); the runs use "
          "this machine's network, each on its own multicast port (README 'LCM on your own machine')",
          file=sys.stderr, flush=True)


def main(argv: Optional[List[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(
        prog="explore-sweep",
        description="A grid of exploration runs (worlds × parameter values × seeds) on Dask: an "
                    "embedded LocalCluster, an existing cluster (--scheduler) or in this process "
                    "(--serial); one table (CSV, Parquet with pyarrow) and plots in --out.",
        epilog="See the module's docstring (python -c 'import explore_tools.sweep as s; help(s)') "
               "for the results' columns and a dask-jobqueue Slurm example.")
    ap.add_argument("--worlds", nargs="+", default=[str(SUITE_WORLDS)], metavar="WORLD",
                    help="world files, folders, suite names (fig5_room, office, ...) and generated "
                         "specs FAMILY[:K] (rooms, hall, clutter, concave, mixed); default: the suite folder")
    ap.add_argument("--gen-seeds", default="1000-1019", help="seeds of generated worlds (default 1000-1019)")
    ap.add_argument("--seeds", default="1", help="run seeds, e.g. 1-5 or 1,3,7 (default 1)")
    ap.add_argument("--param", action="append", default=[], metavar="KEY=V1,V2,...",
                    help="a swept parameter: a world key (noise.k_r=0.005,0.01,0.02) or max_sim_time; repeatable")
    ap.add_argument("--list-params", action="store_true", help="list the parameters a sweep may set and exit")
    ap.add_argument("--max-sim-time", type=float, metavar="S", help="per-run simulated time limit")
    ap.add_argument("--out", type=Path, help="results folder to create (default: runs/sweep-<time>)")
    engine = ap.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=int, metavar="N",
                        help=f"workers of the embedded LocalCluster (default: one per core, {os.cpu_count()})")
    engine.add_argument("--scheduler", metavar="tcp://HOST:8786", help="an existing Dask cluster's scheduler")
    engine.add_argument("--serial", action="store_true", help="run in this process, one after another, without Dask")
    ap.add_argument("--base-port", type=int, default=BASE_PORT,
                    help=f"run i uses multicast port BASE + i (default {BASE_PORT})")
    ap.add_argument("--no-netns", action="store_true",
                    help="do not enter a private network namespace even where one can be made")
    ap.add_argument("--dry-run", action="store_true", help="print the grid (run, world, parameters, seed, LCM URL) and exit")
    ap.add_argument("--firmware", type=Path, help="explore-firmware binary (default: the launcher's)")
    ap.add_argument("--hostsim", type=Path, help="hostsim binary (default: the launcher's)")
    ap.add_argument("--validator", type=Path, help="for generated worlds: the hostsim loader's test_world")
    args = ap.parse_args(argv)
    if args.list_params:
        for k in PARAMS:
            print(f"{k:<30} {_limits_text(k)}" + ("   (the launcher's --max-sim-time)" if k == LAUNCH_PARAM else ""))
        return 0
    if args.workers is not None and args.workers < 1:
        ap.error("--workers must be at least 1")
    if not 1024 <= args.base_port <= 65535:
        ap.error("--base-port must be within 1024..65535")
    if args.max_sim_time is not None and args.max_sim_time <= 0:
        ap.error("--max-sim-time must be positive")
    for exe, what in ((args.firmware, "--firmware"), (args.hostsim, "--hostsim")):
        if exe is not None and not exe.is_file():
            ap.error(f"{what} {exe}: no such file")
    out: Path = args.out or REPO / "runs" / time.strftime("sweep-%Y%m%d-%H%M%S")
    try:
        seeds = suite.parse_seeds(args.seeds)
        gen_seeds = suite.parse_seeds(args.gen_seeds)
    except ValueError as e:
        ap.error(f"bad seeds: {e}")
    try:
        params = [parse_param(p) for p in args.param]
        keys = [k for k, _ in params]
        if len(set(keys)) != len(keys):
            raise SweepError(f"--param {sorted(k for k in keys if keys.count(k) > 1)[0]} is given twice")
        worlds = resolve_worlds(args.worlds, gen_seeds, out, args.validator, generate=False)
        grid = plan_grid(worlds, seeds, params, args.max_sim_time, out, args.base_port)
    except (SweepError, ValueError) as e:
        ap.error(str(e))
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        print(f"sweep: {out} exists and is not empty (it may hold an earlier sweep's results); "
              "give another --out", file=sys.stderr)
        return 2
    if args.dry_run:
        for g in grid:
            vals = " ".join(f"{k}={_fmt(v)}" for k, v in g["params"].items())
            print(f"{g['index']:>5}  {g['world']:<20} {vals} seed {g['seed']}  {g['lcm_url']}  {g['run_dir']}")
        print(f"{len(grid)} runs")
        return 0
    _in_namespace(argv, args)

    out.mkdir(parents=True, exist_ok=True)
    try:
        worlds = resolve_worlds(args.worlds, gen_seeds, out, args.validator, generate=True)
    except (SweepError, RuntimeError, ValueError) as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2
    grid = plan_grid(worlds, seeds, params, args.max_sim_time, out, args.base_port)
    for g in grid:
        g["world_text"] = world_text(Path(g["world_file"]), g["params"])
        g["firmware"] = str(args.firmware.resolve()) if args.firmware else None
        g["hostsim"] = str(args.hostsim.resolve()) if args.hostsim else None
    t0 = time.monotonic()
    started = 0.0
    if args.serial:
        engine_text = "serial, in this process"
        print(f"sweep: {len(grid)} runs, serial", file=sys.stderr, flush=True)
        rows = run_serial(grid, keys)
    else:
        rows, engine_text, started = run_dask(grid, keys, args.workers, args.scheduler)
    wall = time.monotonic() - t0
    cols = columns(keys)
    files = write_table(rows, cols, out)
    try:
        files += plot(rows, [k for k in keys], out)
    except Exception as e:  # the table stands without its plots
        print(f"sweep: could not draw the plots: {e}", file=sys.stderr)
    failed = [r for r in rows if r.get("error")]
    (out / "sweep.json").write_text(json.dumps({
        "format": "explore-sweep/1", "engine": engine_text, "runs": len(rows), "failed": len(failed),
        "wall_time_s": round(wall, 3), "engine_start_s": round(started, 3), "worlds": [w[0] for w in worlds], "seeds": seeds,
        "params": {k: v for k, v in params}, "max_sim_time": args.max_sim_time,
        "base_port": args.base_port, "argv": argv}, indent=2) + "\n")
    total = sum(r["landmarks"] or 0 for r in rows)
    good = sum(r["correct"] or 0 for r in rows)
    print(f"sweep: {len(rows)} runs in {wall:.1f} s ({engine_text}), {len(failed)} with an error; "
          f"{good}/{total} landmarks visited and correct")
    for r in failed:
        print(f"  run {r['index']} {r['world']} seed {r['seed']}: {r['error']}  ({r['run_dir']})")
    for f in files:
        print(f"wrote {f}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
