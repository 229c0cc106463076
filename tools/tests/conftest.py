"""Shared fixtures of the tools' tests: one real recorded run, made once per test session.

The run is real: explore-firmware and hostsim in lockstep over LCM in a private network
namespace (tools/netns-run), 200 simulated seconds of the Figure 5 world, seed 1.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("EXPLORE_BUILD", REPO / "build" / "host"))
FIRMWARE = Path(os.environ.get("EXPLORE_FIRMWARE", BUILD / "firmware" / "platform" / "host" / "explore-firmware"))
HOSTSIM = Path(os.environ.get("EXPLORE_HOSTSIM", BUILD / "hostsim" / "hostsim"))
WORLD = REPO / "hostsim" / "worlds" / "fig5_room.json"


@pytest.fixture(scope="session")
def recorded_run(tmp_path_factory) -> Path:
    """A run directory (log.lcm, summary.json, trajectory.png, firmware.log) of a real run."""
    assert FIRMWARE.is_file(), f"explore-firmware not built at {FIRMWARE}"
    assert HOSTSIM.is_file(), f"hostsim not built at {HOSTSIM}"
    out = tmp_path_factory.mktemp("recorded") / "run"
    res = subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--world", str(WORLD), "--seed", "1", "--max-sim-time", "200", "--out", str(out),
         "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM)],
        capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, f"the recorded run failed:\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}"
    return out
