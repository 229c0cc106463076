"""explore-sweep: a Dask LocalCluster of 2 workers gives exactly the results of a serial run of
the same grid (2 generated worlds × 1 parameter of 2 values × 2 seeds = 8 runs of the real
firmware and hostsim, 300 simulated seconds each, in a private network namespace), every run
on its own LCM port; a bad --param and an --out that holds results are refused."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Dict, List

import pytest

from conftest import FIRMWARE, HOSTSIM, REPO
from explore_tools import sweep
from explore_tools.cmdlog import command_hash

VALIDATOR = HOSTSIM.resolve().parents[1] / "tests" / "hostsim" / "test_world"
GRID = ["--worlds", "rooms:2", "--gen-seeds", "1000-1001", "--seeds", "1-2",
        "--param", "noise.k_r=0.005,0.02", "--max-sim-time", "300"]
RUNS = 2 * 2 * 2
#: what may differ between two sweeps of the same grid: how long it took and where it lies
NOT_COMPARED = {"wall_time_s", "real_time_factor", "run_dir"}


def _sweep(out: Path, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    assert FIRMWARE.is_file(), f"explore-firmware not built at {FIRMWARE}"
    assert HOSTSIM.is_file(), f"hostsim not built at {HOSTSIM}"
    return subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.sweep",
         "--out", str(out), "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM),
         "--validator", str(VALIDATOR), *args], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def two_sweeps(tmp_path_factory) -> Dict[str, Path]:
    """The same grid swept serially and on a LocalCluster of 2 workers."""
    base = tmp_path_factory.mktemp("sweeps")
    outs = {"serial": base / "serial", "cluster": base / "cluster"}
    for how, extra in (("serial", ["--serial"]), ("cluster", ["--workers", "2"])):
        res = _sweep(outs[how], *GRID, *extra)
        assert res.returncode == 0, f"{how} sweep failed:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}"
        assert res.stderr.count(f"/{RUNS}] run ") == RUNS, res.stderr    # one progress line per run
    return outs


def _rows(out: Path) -> List[dict]:
    return json.loads((out / "results.json").read_text())


def test_local_cluster_equals_serial(two_sweeps: Dict[str, Path]) -> None:
    serial, cluster = _rows(two_sweeps["serial"]), _rows(two_sweeps["cluster"])
    assert len(serial) == len(cluster) == RUNS
    fields = [k for k in serial[0] if k not in NOT_COMPARED]
    for k in ("world", "family", "gen_seed", "seed", "noise.k_r", "outcome", "landmarks", "visited",
              "correct", "path_length_m", "sim_time_s", "contacts", "lockstep_misses", "commands_sha256"):
        assert k in fields
    for a, b in zip(serial, cluster):
        assert a["error"] is None, a
        for k in fields:
            assert a[k] == b[k], f"run {a['index']} ({a['world']} seed {a['seed']}): {k} {a[k]!r} != {b[k]!r}"
    # the command streams, recomputed from each run directory's log, are the same bit for bit
    for a, b in zip(serial, cluster):
        ha, hb = (command_hash(Path(r["run_dir"]) / "log.lcm") for r in (a, b))
        assert ha == hb and ha[1] > 0, f"run {a['index']}: {ha} != {hb}"
        assert ha == (a["commands_sha256"], a["commands"])
        sa, sb = (json.loads((Path(r["run_dir"]) / "summary.json").read_text()) for r in (a, b))
        assert sa["landmarks"] == sb["landmarks"] and sa["path_length_m"] == sb["path_length_m"]
    # the grid is what was asked: both noise values on both worlds and both seeds
    assert sorted({(r["world"], r["noise.k_r"], r["seed"]) for r in serial}) == sorted(
        (w, k, s) for w in ("rooms-1000", "rooms-1001") for k in (0.005, 0.02) for s in (1, 2))
    for r in serial:       # the run used the world with the swept value written in
        assert json.loads((Path(r["run_dir"]) / "world.json").read_text())["noise"]["k_r"] == r["noise.k_r"]
    meta = {how: json.loads((out / "sweep.json").read_text()) for how, out in two_sweeps.items()}
    print(f"\nLocalCluster vs serial: {len(serial)} runs, {len(fields)} fields of each equal "
          f"({', '.join(fields)}), command streams equal; wall time serial {meta['serial']['wall_time_s']:.1f} s, "
          f"2 workers {meta['cluster']['wall_time_s']:.1f} s")
    for how, out in two_sweeps.items():
        assert (out / "results.csv").read_text().count("\n") == RUNS + 1
        assert (out / "success_rate.png").stat().st_size > 0 and (out / "path_length.png").stat().st_size > 0


def test_each_run_has_its_own_lcm_port(two_sweeps: Dict[str, Path], tmp_path: Path) -> None:
    worlds = [(f"w{i}", tmp_path / f"w{i}.json", "", None) for i in range(3)]
    grid = sweep.plan_grid(worlds, [1, 2], [("noise.k_r", [0.01, 0.02])], None, tmp_path, base_port=9000)
    ports = [int(g["lcm_url"].split(":")[2].split("?")[0]) for g in grid]
    assert ports == list(range(9000, 9000 + 12))
    assert all(g["lcm_url"].endswith("?ttl=0") for g in grid)
    with pytest.raises(sweep.SweepError, match="65535"):
        sweep.plan_grid(worlds, [1, 2], [], None, tmp_path, base_port=65533)
    # in the real sweep, each run's firmware listened on the URL of its row, all of them distinct
    rows = _rows(two_sweeps["cluster"])
    assert len({r["lcm_url"] for r in rows}) == RUNS
    for r in rows:
        ready = next(ln for ln in (Path(r["run_dir"]) / "firmware.log").read_text().splitlines()
                     if ln.startswith("explore-firmware: ready"))
        assert f"url={r['lcm_url']} " in ready


@pytest.mark.parametrize("param, says", [
    ("noise.k_q=0.01", "unknown parameter 'noise.k_q'"),
    ("noise.k_r", "want KEY=V1,V2"),
    ("noise.k_r=0.01,abc", "'abc' is not a number"),
    ("noise.k_r=-0.01", "outside noise.k_r's limits"),
    ("noise.odom_trans_frac=1", "outside noise.odom_trans_frac's limits"),
])
def test_bad_param_is_refused(tmp_path: Path, param: str, says: str) -> None:
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "explore_tools.sweep", "--worlds", "fig5_room",
                          "--param", param, "--out", str(out)], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2, res.stderr
    assert says in res.stderr and "--param" in res.stderr
    assert not out.exists()


def test_existing_out_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").write_text("earlier results\n")
    res = _sweep(out, "--worlds", "fig5_room", "--seeds", "1", "--max-sim-time", "20", "--serial", timeout=120)
    assert res.returncode == 2, res.stdout + res.stderr
    assert f"{out} exists and is not empty" in res.stderr and "another --out" in res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["results.csv"]
    assert (out / "results.csv").read_text() == "earlier results\n"
