"""explore-suite --generated end to end (the real firmware and hostsim in a private network
namespace), and the CI subset of generated worlds: two worlds of every family, one run each,
which must end without a crash or the time limit and visit and correctly classify at least
90 % of their landmarks."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import FIRMWARE, HOSTSIM, REPO
from explore_tools import suite, worldgen

VALIDATOR = HOSTSIM.resolve().parents[1] / "tests" / "hostsim" / "test_world"
CI_GEN_SEEDS = "1000-1001"
CI_BAR = 0.98
CI_MAX_SIM_TIME = 3600


def _suite(out: Path, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    assert FIRMWARE.is_file(), f"explore-firmware not built at {FIRMWARE}"
    assert HOSTSIM.is_file(), f"hostsim not built at {HOSTSIM}"
    return subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.suite",
         "--out", str(out), "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM),
         "--validator", str(VALIDATOR), *args], capture_output=True, text=True, timeout=timeout)


def test_generated_suite_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "suite"
    res = _suite(out, "--generated", "rooms:1", "--gen-seeds", "1000", "--seeds", "1", "--jobs", "2",
                 "--max-sim-time", "600")
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert (out / "worlds" / "rooms-1000.json").read_text() == worldgen.generate("rooms", 1000, VALIDATOR).text
    run = out / "rooms-1000-seed1"
    s = json.loads((run / "summary.json").read_text())
    assert s["format"] == "explore-summary/1"
    assert all("component" in l and "classification_correct" in l for l in s["landmarks"])
    assert (run / "trajectory.png").is_file()
    assert "[1/1] rooms-1000 seed 1:" in res.stderr          # the progress line
    row = next(ln for ln in res.stdout.splitlines() if ln.startswith("| rooms |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[1:4] == ["1", "1", str(len(s["landmarks"]))]
    md = (out / "report.md").read_text()
    assert "| family | worlds | runs |" in md
    if suite.failures(s | {"run_dir": str(run)}):
        assert "rooms-1000-seed1/trajectory.png" in md and str(run) in res.stdout
    assert json.loads((out / "suite.json").read_text())["rooms-1000"][0]["world"] == "rooms-1000"


def test_ci_subset_of_generated_worlds(tmp_path: Path) -> None:
    out = tmp_path / "ci"
    spec = ",".join(f"{f}:2" for f in worldgen.FAMILIES)
    res = _suite(out, "--generated", spec, "--gen-seeds", CI_GEN_SEEDS, "--seeds", "1", "--jobs", "2",
                 "--max-sim-time", str(CI_MAX_SIM_TIME), timeout=1200)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    results = json.loads((out / "suite.json").read_text())
    runs = [r for rs in results.values() for r in rs]
    assert len(runs) == 2 * len(worldgen.FAMILIES)
    crashed = [r.get("run_dir") for r in runs if "error" in r or r.get("launch_exit_status", 0) != 0]
    assert not crashed, f"runs that crashed: {crashed}"
    timed_out = [r["world"] for r in runs if r["outcome"] == "time_limit"]
    total = sum(len(r["landmarks"]) for r in runs)
    good = sum(1 for r in runs for l in r["landmarks"]
               if l["state"] == "visited" and l["classification_correct"])
    figure = (f"{good}/{total} landmarks visited and correctly classified ({100.0 * good / total:.1f} %) "
              f"over {len(runs)} runs of generated worlds")
    print(figure)
    print(res.stdout)
    assert not timed_out, f"runs that hit the {CI_MAX_SIM_TIME} s limit: {timed_out}; {figure}"
    assert good >= CI_BAR * total, f"{figure}, wanted at least {CI_BAR:.0%}\n{res.stdout[-6000:]}"
