"""explore_tools.live: headless frames (--frames-dir) of a real --realtime run of the Figure 5
world (explore-firmware + hostsim over LCM), in a private network namespace (tools/netns-run).
The frames land in the test's tmp dir; the last one is copied to /tmp/explore-test-live.png.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from explore_tools import lcmtypes

from conftest import FIRMWARE, HOSTSIM, WORLD

REPO = Path(__file__).resolve().parents[2]
URL = "udpm://239.255.76.67:7667?ttl=0"
STABLE_FRAME = Path("/tmp/explore-test-live.png")


def _inside(frames: Path, run_out: Path) -> None:
    from explore_tools import live
    assert FIRMWARE.is_file(), f"explore-firmware not built at {FIRMWARE}"
    assert HOSTSIM.is_file(), f"hostsim not built at {HOSTSIM}"
    viewer = subprocess.Popen(
        [sys.executable, "-m", "explore_tools.live", "--world", str(WORLD), "--lcm-url", URL,
         "--frames-dir", str(frames), "--max-seconds", "14", "--interval", "0.5"],
        cwd=REPO / "tools", stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        time.sleep(1.5)  # let it subscribe before the run starts
        assert viewer.poll() is None, viewer.communicate()[0]
        sim = subprocess.run(
            [sys.executable, "-m", "explore_tools.launch", "--world", str(WORLD), "--out",
             str(run_out), "--realtime", "--max-sim-time", "6", "--lcm-url", URL,
             "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM)],
            cwd=REPO / "tools", capture_output=True, text=True, timeout=60)
        assert sim.returncode == 0, f"the realtime run failed:\n{sim.stdout[-2000:]}\n{sim.stderr[-2000:]}"
        out, _ = viewer.communicate(timeout=30)
    finally:
        if viewer.poll() is None:
            viewer.kill()
            viewer.wait(timeout=5)
    assert viewer.returncode == 0, out

    pngs = sorted(frames.glob("frame_*.png"))
    assert len(pngs) >= 3, f"only {len(pngs)} frames: {out}"
    assert all(p.stat().st_size > 10_000 for p in pngs), [p.stat().st_size for p in pngs]
    snaps = [json.loads(p.with_suffix(".json").read_text()) for p in pngs]
    posed = [s for s in snaps if s["pose"] is not None]
    assert len(posed) >= 3, f"the pose was drawn in only {len(posed)} frames: {out}"
    (x0, y0, _), (x1, y1, _) = posed[0]["pose"], posed[-1]["pose"]
    moved = ((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5
    assert moved > 0.05, f"the robot did not move in the frames ({moved:.3f} m)"
    states = {s["state_name"] for s in snaps if s["state_name"] is not None}
    assert states, "no explorer state was ever shown"
    assert states <= set(live.STATE_NAMES.values()), states
    assert snaps[-1]["counts"][live.TRUTH_CHANNEL] > 10 and snaps[-1]["counts"][live.CMD_CHANNEL] > 10


def test_live_frames_of_a_realtime_run(tmp_path):
    frames = Path(os.environ.get("EXPLORE_LIVE_FRAMES", tmp_path / "frames"))
    run_out = Path(os.environ.get("EXPLORE_LIVE_RUN", tmp_path / "run"))
    if os.environ.get("EXPLORE_IN_NETNS") == "1":
        _inside(frames, run_out)
        return
    env = dict(os.environ, EXPLORE_LIVE_FRAMES=str(frames), EXPLORE_LIVE_RUN=str(run_out),
               **{lcmtypes.ENV_VAR: str(lcmtypes.types_dir())})  # absolute: cwd changes
    res = subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "pytest", "-q", "-x",
         "-p", "no:cacheprovider", "--basetemp", str(tmp_path / "inner"),
         f"{Path(__file__).resolve()}::test_live_frames_of_a_realtime_run"],
        cwd=REPO / "tools", env=env, capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, f"inner test failed:\n{res.stdout[-4000:]}\n{res.stderr[-2000:]}"
    pngs = sorted(frames.glob("frame_*.png"))
    shutil.copyfile(pngs[-1], STABLE_FRAME)
    print(f"live frames: {frames} (last copied to {STABLE_FRAME})")


def test_live_help():
    env = dict(os.environ, **{lcmtypes.ENV_VAR: str(lcmtypes.types_dir())})
    res = subprocess.run([sys.executable, "-m", "explore_tools.live", "--help"],
                         cwd=REPO / "tools", env=env, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and "--frames-dir" in res.stdout and "--max-seconds" in res.stdout
