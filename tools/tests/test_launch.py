"""The launcher and the loop report: a real run (lcm-logger, explore-firmware, frame source)
in a private network namespace, and the pairing of frames with commands on a hand-made log."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import lcm

from explore_tools import lcmtypes, loopreport

REPO = Path(__file__).resolve().parents[2]
FIRMWARE = Path(os.environ.get(
    "EXPLORE_FIRMWARE", REPO / "build" / "host" / "firmware" / "platform" / "host" /
    "explore-firmware"))
HOSTSIM = Path(os.environ.get("EXPLORE_HOSTSIM", REPO / "build" / "host" / "hostsim" / "hostsim"))


def _write_log(path: Path, frames, commands) -> None:
    """A log with sensor frames and commands at the given (seq, utime) pairs."""
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for seq, t in frames:
        msg = lcmtypes.explore.sensor_frame_t()
        msg.seq = seq
        log.write_event(t, loopreport.SENSOR_CHANNEL, msg.encode())
    for seq, t in commands:
        msg = lcmtypes.explore.motion_cmd_t()
        msg.seq = seq
        log.write_event(t, loopreport.CMD_CHANNEL, msg.encode())
    log.write_event(10**6, loopreport.CMD_CHANNEL, b"not an LCM message")
    log.close()


def test_loop_report_pairs_frames_and_commands(tmp_path):
    _write_log(tmp_path / "log.lcm", frames=[(1, 1000), (2, 2000), (3, 3000)],
               commands=[(1, 1100), (3, 3500)])
    rep = loopreport.read_loop(tmp_path / "log.lcm")
    assert rep.frames == 3 and rep.commands == 2
    assert rep.answered == 2
    assert rep.unanswered == [2]
    assert rep.undecodable == 1
    assert sorted(rep.rtt_us) == [100, 500]
    assert rep.rtt_us_max == 500.0
    loopreport.draw(rep, tmp_path / "loop.png")
    assert (tmp_path / "loop.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_loop_report_cli_fails_on_an_unanswered_frame(tmp_path):
    _write_log(tmp_path / "log.lcm", frames=[(1, 1000), (2, 2000)], commands=[(1, 1100)])
    res = subprocess.run([sys.executable, "-m", "explore_tools.loopreport", str(tmp_path)],
                         capture_output=True, text=True)
    assert res.returncode == 1
    assert "1/2 frames answered" in res.stdout


def test_launcher_runs_the_loop_end_to_end(tmp_path):
    assert FIRMWARE.is_file(), f"explore-firmware not built at {FIRMWARE}; set EXPLORE_FIRMWARE"
    out = tmp_path / "run"
    env = dict(os.environ, EXPLORE_TYPES_PYTHON=str(lcmtypes.types_dir()))
    res = subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--firmware", str(FIRMWARE), "--frame-source", "400", "--bad-packets", "4", "--out", str(out)],
        env=env, capture_output=True, text=True, timeout=180)
    info = f"stdout:\n{res.stdout}\nstderr:\n{res.stderr}"
    assert res.returncode == 0, info
    assert "every frame answered" in res.stdout, info
    summary = json.loads((out / "summary.json").read_text())
    assert summary["format"] == "explore-loop/1"
    assert summary["firmware_exit_status"] == 0
    # the frame source's own count: the 400 good frames all answered, and 3 of the 4 bad packets
    # (the one without a readable seq cannot be)
    src = summary["source"]
    assert src["frames_sent"] == 400 and src["answered"] == 400 and src["misses"] == 0, src
    assert src["bad_answered"] == 3, src
    # the log, lcm-logger's recording: the 400 frames and the 2 bad packets that still decode as
    # frames, less what a loaded machine made it miss (said on the log line when it misses any)
    log = summary["log"]
    assert 300 <= log["frames"] <= 402, info
    assert log["answered"] <= log["frames"]
    if log["unanswered"]:
        assert "answers it did not record" in res.stdout, info
    assert "rejected=4" in summary["firmware_last_line"]
    assert (out / "log.lcm").stat().st_size > 0
    assert (out / "loop.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_print_summary_planning_line(tmp_path, capsys):
    from explore_tools import launch
    travel = {"selections": 6, "selected_by_graph": 4, "global_plans": 5, "global_replans": 2,
              "local_plans": 14, "local_replans": 7, "stages_done": 9, "reactive_fallbacks": 1}
    summary = {"world": "w", "seed": 1, "mode": "explore", "outcome": "complete", "landmarks": [],
               "travel": travel}
    launch.print_summary(tmp_path, summary, None)
    line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("planning"))
    assert line == ("planning           5 global plans, 9 replans (2 global, 7 local), "
                    "1 reactive fallbacks; 6 targets selected (4 by place-graph cost), "
                    "9 plan stages done")
    older = {k: v for k, v in summary.items() if k != "travel"}
    for s in (dict(summary, travel=None), older):  # no status arrived; an older summary
        launch.print_summary(tmp_path, s, None)
        assert "planning           - (no status from the firmware)" in capsys.readouterr().out


def _descendant(root: int, name: str, timeout: float = 20.0) -> int:
    """The pid of the process called ``name`` (its /proc comm) among ``root``'s descendants (not
    the launcher's short ``hostsim --check`` of the world before the run)."""
    import time
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        parent = {}
        comm = {}
        for d in Path("/proc").iterdir():
            if d.name.isdigit():
                try:
                    stat = (d / "stat").read_text()
                except OSError:
                    continue
                r = stat.rfind(")")
                parent[int(d.name)] = int(stat[r + 2:].split()[1])
                comm[int(d.name)] = stat[stat.find("(") + 1:r]
        for pid, c in comm.items():
            p = pid
            while p in parent and p != root and p > 1:
                p = parent[p]
            if p == root and c == name[:15]:
                try:
                    argv = (Path("/proc") / str(pid) / "cmdline").read_bytes().split(b"\0")
                except OSError:
                    continue
                if b"--check" not in argv:
                    return pid
        time.sleep(0.1)
    raise AssertionError(f"no {name} under process {root}")


def _launch_realtime(out: Path) -> subprocess.Popen:
    assert FIRMWARE.is_file() and HOSTSIM.is_file()
    return subprocess.Popen(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--world", str(REPO / "hostsim" / "worlds" / "fig5_room.json"), "--realtime", "--out", str(out),
         "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_a_killed_hostsim_leaves_an_aborted_summary(tmp_path):
    """kill -9 of hostsim: no summary of its own, so the launcher writes one (outcome aborted,
    the signal named), exits non-zero, and the log is read to its last whole record."""
    import signal
    import time
    out = tmp_path / "run"
    proc = _launch_realtime(out)
    sim = _descendant(proc.pid, "hostsim")
    time.sleep(3.0)
    os.kill(sim, signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=60)
    info = f"stdout:\n{stdout}\nstderr:\n{stderr}"
    assert proc.returncode == 1, info
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "aborted", info
    assert "killed by signal 9" in s["aborted_reason"], s
    assert s["problems"] and s["problems"][0]["kind"] == "simulator"
    assert len(s["landmarks"]) == 14 and all(l["state"] == "unknown" for l in s["landmarks"])
    assert s["commands"] >= 10, s  # the commands logged before the kill, hashed from the log
    assert "aborted (hostsim was killed by signal 9)" in stdout, info


def test_a_killed_firmware_ends_the_run_at_once(tmp_path):
    """kill -9 of explore-firmware: hostsim (given its pid) ends the run within seconds, outcome
    aborted with the reason; the launcher exits non-zero instead of waiting for the time limit."""
    import signal
    import time
    out = tmp_path / "run"
    proc = _launch_realtime(out)
    fw = _descendant(proc.pid, "explore-firmware")
    _descendant(proc.pid, "hostsim")
    time.sleep(3.0)
    os.kill(fw, signal.SIGKILL)
    t0 = time.monotonic()
    stdout, stderr = proc.communicate(timeout=60)
    took = time.monotonic() - t0
    info = f"stdout:\n{stdout}\nstderr:\n{stderr}"
    assert proc.returncode == 1, info
    assert took < 10.0, f"{took:.1f} s after the firmware died\n{info}"
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "aborted" and s["peer"] == "died", s
    assert f"process {fw}" in s["aborted_reason"], s
    assert "problem            firmware:" in stdout, info


def _launch(out: Path, *extra: str) -> subprocess.CompletedProcess:
    assert FIRMWARE.is_file() and HOSTSIM.is_file()
    return subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--world", str(REPO / "hostsim" / "worlds" / "fig5_room.json"), "--out", str(out),
         "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM), *extra],
        capture_output=True, text=True, timeout=300)


def test_the_log_is_the_same_bit_for_bit_wherever_the_processes_run(tmp_path):
    """--cpus: the loop on a CPU each, on one CPU, and where the system puts it gives the same
    log.lcm byte for byte (the periodic telemetry comes after the command, the truth is logged
    after the frame is out, and the timing differs in each placement), and the processes run
    where they were put."""
    cpus = sorted(os.sched_getaffinity(0))
    placements = [["--cpus", f"{cpus[0]},{cpus[-1]}"], ["--cpus", str(cpus[-1])], []]
    logs = []
    for i, extra in enumerate(placements):
        out = tmp_path / f"run{i}"
        res = _launch(out, "--max-sim-time", "300", *extra)
        assert res.returncode == 0, res.stdout + res.stderr
        s = json.loads((out / "summary.json").read_text())
        assert s["outcome"] == "time_limit" and s["lockstep_misses"] == 0, s
        logs.append((out / "log.lcm").read_bytes())
    assert len(logs[0]) > 1_000_000
    assert logs[0] == logs[1] == logs[2]


def test_cpus_that_are_not_there_are_refused(tmp_path):
    """A --cpus naming a CPU this machine does not give, or not a number: exit 2, one line that
    says why, and no run directory."""
    for bad, why in (("0,4096", "CPU 4096 is not one of this machine's"), ("one", "wants CPU numbers"),
                     ("0,1,0", "one or two CPU numbers")):
        out = tmp_path / bad.replace(",", "_")
        res = _launch(out, "--cpus", bad)
        assert res.returncode == 2, res.stdout + res.stderr
        assert why in res.stderr, res.stderr
        assert not out.exists()
