"""The core on the emulated controller (QEMU): the same commands as the host, bit for bit.

One full host run of the Figure 5 world (seed 1) is recorded; its sensor frames are fed by
``explore-link --replay`` over the emulated UART to the Cortex-M4F and the Cortex-M3 images,
and every command that comes back must be byte-identical to the recorded one. The M4F replay
runs under ``-icount shift=0``, so its cost file gives the instructions of every step: no step
may exceed the hard bound of 1e6 instructions, and the median must meet its target of 1e5
(counted instructions, not time: the same image and frames give the same counts on any machine).
Then the whole loop runs with the core on the emulated M4F (``tools/explore --target qemu-m4f``)
and must give the host run's ``commands_sha256``.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from explore_tools import cmdlog, launch, odombounds, stepcost

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("EXPLORE_BUILD", REPO / "build" / "host"))
FIRMWARE = Path(os.environ.get("EXPLORE_FIRMWARE", BUILD / "firmware" / "platform" / "host" / "explore-firmware"))
HOSTSIM = Path(os.environ.get("EXPLORE_HOSTSIM", BUILD / "hostsim" / "hostsim"))
LINK = Path(os.environ.get("EXPLORE_LINK", BUILD / "firmware" / "platform" / "host" / "explore-link"))
WORLD = REPO / "hostsim" / "worlds" / "fig5_room.json"


def _image(target: str) -> Path:
    image = launch.default_image(target)
    assert image.is_file(), f"no controller image for {target} at {image}; set EXPLORE_IMAGE_M4F/_M3"
    return image


def _launch(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--world", str(WORLD), "--seed", "1", "--out", str(out), "--firmware", str(FIRMWARE),
         "--hostsim", str(HOSTSIM), "--link", str(LINK), *extra],
        capture_output=True, text=True, timeout=3000)


@pytest.fixture(scope="module")
def host_run(tmp_path_factory) -> Path:
    """A whole exploration of the Figure 5 world with the core on the host."""
    assert FIRMWARE.is_file() and HOSTSIM.is_file(), "build the ci-host preset first"
    out = tmp_path_factory.mktemp("target") / "host"
    res = _launch(out)
    assert res.returncode == 0, f"the host run failed:\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "complete" and summary["target"] == "host"
    return out


def _replay(run: Path, target: str, costs: Path, icount: bool) -> subprocess.CompletedProcess:
    """Feed ``run``'s frames to ``target``'s image over the emulated UART; compare every command."""
    summary = json.loads((run / "summary.json").read_text())
    with tempfile.TemporaryDirectory(prefix="explore-replay-") as tmp:
        sock = Path(tmp) / "uart0.sock"
        qemu = subprocess.Popen(launch.qemu_command(target, _image(target), sock, Path(tmp) / "console.log",
                                                    icount=icount, time_limit_s=1800),
                                stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 10
            while not sock.exists():
                assert qemu.poll() is None and time.monotonic() < deadline, "QEMU did not open its UART socket"
                time.sleep(0.02)
            return subprocess.run([str(LINK), "--replay", str(run / "log.lcm"), "--socket", f"unix:{sock}",
                                   "--costs", str(costs),
                                   *odombounds.firmware_args(summary["odometry_bounds"])],
                                  capture_output=True, text=True, timeout=1800)
        finally:
            launch._stop(qemu, 15, "qemu-system-arm")


@pytest.mark.parametrize("target", ["qemu-m4f", "qemu-m3"])
def test_target_gives_the_host_commands_bit_for_bit(host_run, target, tmp_path):
    frames = sum(1 for _ in cmdlog_frames(host_run / "log.lcm"))
    res = _replay(host_run, target, tmp_path / "stepcost.csv", icount=(target == "qemu-m4f"))
    print(res.stdout[-1500:], res.stderr[-1500:])
    assert res.returncode == 0, f"{target}: commands differ or the replay failed:\n{res.stdout[-3000:]}\n{res.stderr[-2000:]}"
    assert f"{frames} frames, all commands identical" in res.stdout
    if target == "qemu-m4f":
        figs = stepcost.summarise(tmp_path / "stepcost.csv", None)
        print(f"instructions per step on the emulated M4F: median {figs['median']:,}, p99 {figs['p99']:,}, "
              f"max {figs['max']:,} (worst: {figs['worst_step']})")
        assert figs["steps"] >= frames - 5
        assert figs["median"] <= stepcost.MEDIAN_TARGET, figs
        assert figs["max"] <= stepcost.MAX_TARGET, figs


def cmdlog_frames(log: Path):
    """The sensor frames of a log."""
    import lcm
    from explore_tools import lcmtypes
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel == lcmtypes.channels.SENSOR:
            yield ev


def test_firmware_in_the_loop_explores_with_the_host_command_stream(host_run, tmp_path):
    out = tmp_path / "qemu-m4f"
    res = _launch(out, "--target", "qemu-m4f")
    print(res.stdout[-2500:])
    assert res.returncode == 0, f"the firmware-in-the-loop run failed:\n{res.stdout[-3000:]}\n{res.stderr[-2000:]}"
    host = json.loads((host_run / "summary.json").read_text())
    fil = json.loads((out / "summary.json").read_text())
    assert fil["target"] == "qemu-m4f"
    assert fil["outcome"] == "complete"
    assert fil["commands"] == host["commands"]
    assert fil["commands_sha256"] == host["commands_sha256"]
    assert fil["commands_sha256"] == cmdlog.command_hash(out / "log.lcm")[0]
    assert fil["step_instructions"]["max"] <= stepcost.MAX_TARGET


def test_control_in_the_loop_gives_the_host_command_stream(tmp_path):
    """A run paused, resumed, estopped, reset and sent home, the commands reaching the emulated
    controller as CONTROL packets through explore-link: the same command stream as the host's
    under the same script, and every command answered there as on the host."""
    script = "t=60 pause; t=70 resume; t=90 estop; t=95 pause; t=100 reset; t=105 resume; t=300 return_home"
    runs = {}
    for target in ("host", "qemu-m4f"):
        out = tmp_path / target
        res = _launch(out, "--target", target, "--control", script)
        assert res.returncode == 0, f"{target}:\n{res.stdout[-3000:]}\n{res.stderr[-2000:]}"
        runs[target] = json.loads((out / "summary.json").read_text())
    host, fil = runs["host"], runs["qemu-m4f"]
    assert host["outcome"] == fil["outcome"] == "returned_home"
    for s in (host, fil):
        # the pause during the estop refused, the other six taken
        assert s["control"]["sent"] == 7 and s["control"]["accepted"] == 6 and s["control"]["refused"] == 1, s
    assert fil["commands_sha256"] == host["commands_sha256"]
    assert fil["home"] == host["home"]


def test_reset_controller_resumes_from_its_flash_snapshot(tmp_path):
    """The emulated controller reset mid-run (its reset line, through QEMU's monitor): RAM and the
    core's state gone, the SNAPSHOT flash region kept; explore-link sends the CONFIG again, the
    controller resumes from the snapshot it stored, and the exploration completes."""
    out = tmp_path / "reset"
    res = _launch(out, "--target", "qemu-m4f", "--restart-at", "300")
    assert res.returncode == 0, f"{res.stdout[-3000:]}\n{res.stderr[-2000:]}"
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "complete", s["outcome"]
    assert len(s["restarts"]) == 1 and s["restarts"][0]["snapshot_frames"] >= 3000, s["restarts"]
    log = (out / "link.log").read_text(errors="replace")
    assert "the controller started again: CONFIG sent again" in log
    assert f"resumed from the stored snapshot of frame {s['restarts'][0]['snapshot_frames']}" in log
    assert all(l["state"] == "visited" and l["classification_correct"] for l in s["landmarks"]), s["landmarks"]
