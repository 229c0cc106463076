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


def test_systematic_wheel_error_bounds_agree_with_hostsim(tmp_path):
    """The wheel radius and wheelbase errors at their worst: the bounds the launcher derives
    cover them by hostsim's own rule, and one step tighter in the term they set does not."""
    for w, e in ((0.005, 0.01), (0.0, 0.02), (0.01, 0.01), (0.05, 0.1)):
        world = _noisy_world(tmp_path, odom_wheel_radius_frac=w, odom_wheelbase_frac=e)
        b = odombounds.load_bounds(world)
        noise = odombounds.world_noise(json.loads(world.read_text()))
        assert odombounds.covered(noise, b) is None
        res = subprocess.run([str(HOSTSIM), "--check", "--world", str(world), *odombounds.hostsim_args(b)],
                             capture_output=True, text=True, timeout=30)
        assert res.returncode == 0, (w, e, b, res.stderr)
        assert b["rot_permille"] > odombounds.DEFAULTS["rot_permille"], b  # the rotation term grew
        tight = dict(b, rot_permille=b["rot_permille"] - 1)
        assert odombounds.covered(noise, tight) == "odom_rot_frac"
        res = subprocess.run([str(HOSTSIM), "--check", "--world", str(world), *odombounds.hostsim_args(tight)],
                             capture_output=True, text=True, timeout=30)
        assert res.returncode == 2 and "odom_wheel_radius_frac" in res.stderr, res.stderr
    # out of range: refused by the loader
    world = _noisy_world(tmp_path, odom_wheel_radius_frac=0.06)
    res = subprocess.run([str(HOSTSIM), "--check", "--world", str(world)], capture_output=True, text=True, timeout=30)
    assert res.returncode == 2 and '"odom_wheel_radius_frac" must be in [0, 0.05], got 0.06' in res.stderr, res.stderr


def test_systematic_wheel_error_makes_dead_reckoning_drift(tmp_path, recorded_run):
    """A run with wheel errors: drawn once, seeded, recorded in the summary; the core's bounds
    (derived by the launcher) hold; and dead reckoning drifts far more than with the default,
    zero-mean noise alone (explore_tools.drift), over the same 200 simulated seconds."""
    from explore_tools import drift
    world = _noisy_world(tmp_path, odom_wheel_radius_frac=0.01, odom_wheelbase_frac=0.02)
    runs = []
    for k in (1, 2):
        out = tmp_path / f"run{k}"
        res = subprocess.run(
            [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
             "--world", str(world), "--seed", "1", "--max-sim-time", "200", "--out", str(out),
             "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM)],
            capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, f"stdout:\n{res.stdout[-2000:]}\nstderr:\n{res.stderr[-2000:]}"
        runs.append(json.loads((out / "summary.json").read_text()))
    sys_err = runs[0]["odometry_systematic"]
    assert runs[1]["odometry_systematic"] == sys_err  # the same seed draws the same errors
    assert abs(sys_err["wheel_left_frac"]) <= 0.01 and abs(sys_err["wheel_right_frac"]) <= 0.01
    assert abs(sys_err["wheelbase_frac"]) <= 0.02 and sys_err["wheel_left_frac"] != sys_err["wheel_right_frac"]
    assert runs[0]["relation_containment"] == 1.0, runs[0].get("relation_containment")
    assert "odometry_systematic" not in json.loads((recorded_run / "summary.json").read_text())
    with_wheels = drift.dead_reckoning(tmp_path / "run1" / "log.lcm")
    plain = drift.dead_reckoning(recorded_run / "log.lcm")
    assert with_wheels.path_m > 20 and plain.path_m > 20
    assert with_wheels.error_per_m > 3 * plain.error_per_m, (with_wheels, plain)
