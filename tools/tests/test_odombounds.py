"""The odometry contract between the world, the core and the simulator: the launcher hands
explore-firmware bounds that cover the world's odometry noise (and tells hostsim), hostsim
refuses a world whose noise the bounds it was told do not cover."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

from conftest import FIRMWARE, HOSTSIM, REPO, WORLD

from explore_tools import lcmtypes, odombounds


def _noisy_world(tmp_path: Path, **noise) -> Path:
    w = json.loads(WORLD.read_text())
    w["name"] = "noisy"
    w.setdefault("noise", {}).update(noise)
    path = tmp_path / "noisy.json"
    path.write_text(json.dumps(w))
    return path


def test_default_noise_keeps_the_core_defaults():
    for world in sorted((REPO / "hostsim" / "worlds").glob("*.json")):
        assert odombounds.load_bounds(world) == odombounds.DEFAULTS, world


def test_bounds_cover_larger_noise():
    w = json.loads(WORLD.read_text())
    w["noise"] = {"odom_trans_frac": 0.05, "odom_rot_frac": 0.041, "odom_rot_per_m_deg": 5.0}
    b = odombounds.bounds_for(w)
    assert b["trans_permille"] == 50 and b["rot_permille"] == 41
    assert b["rot_bam_per_m"] >= math.radians(5.0) * odombounds.BAM_PER_RAD
    assert odombounds.covered(odombounds.world_noise(w), b) is None
    assert odombounds.covered(odombounds.world_noise(w), odombounds.DEFAULTS) == "odom_trans_frac"


def test_hostsim_refuses_noise_beyond_the_bounds(tmp_path):
    world = _noisy_world(tmp_path, odom_trans_frac=0.05)
    res = subprocess.run([str(HOSTSIM), "--world", str(world), "--out", str(tmp_path / "run"), "--quiet"],
                         capture_output=True, text=True, timeout=30)
    assert res.returncode == 2, res.stderr
    assert "noise.odom_trans_frac 0.05 exceeds the explorer's odometry bound 0.03" in res.stderr
    assert "--odom-bound-trans-permille 30" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "run" / "log.lcm").exists()
    # told bounds that are still too tight: refused all the same
    res = subprocess.run([str(HOSTSIM), "--world", str(world), "--out", str(tmp_path / "run"), "--quiet",
                          "--odom-bound-trans-permille", "49"], capture_output=True, text=True, timeout=30)
    assert res.returncode == 2 and "bound 0.049" in res.stderr, res.stderr


def test_launcher_runs_larger_noise_with_matching_bounds(tmp_path):
    world = _noisy_world(tmp_path, odom_trans_frac=0.05, odom_rot_frac=0.04)
    out = tmp_path / "run"
    res = subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--world", str(world), "--seed", "1", "--max-sim-time", "30", "--out", str(out),
         "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM)],
        capture_output=True, text=True, timeout=300)
    info = f"stdout:\n{res.stdout[-2000:]}\nstderr:\n{res.stderr[-2000:]}"
    assert res.returncode == 0, info
    summary = json.loads((out / "summary.json").read_text())
    assert summary["odometry_bounds"]["trans_permille"] == 50, summary.get("odometry_bounds")
    assert summary["odometry_bounds"]["rot_permille"] == 40
    assert summary["sim_time_s"] >= 29.0, summary.get("sim_time_s")
    assert "odom=50pm+5mm,40pm+100bam/m+20bam" in (out / "firmware.log").read_text()
    # the run was stepped: commands for its frames
    from explore_tools import cmdlog
    _, n = cmdlog.command_hash(out / "log.lcm")
    assert n > 200, n
    assert lcmtypes.channels.CMD
