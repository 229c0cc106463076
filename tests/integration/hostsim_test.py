#!/usr/bin/env python3
"""Integration tests of the simulator: the real hostsim and the real explore-firmware over
real LCM multicast, inside a private network namespace (run through tools/netns-run).

    hostsim_test.py CASE --hostsim BIN --firmware BIN --worlds DIR --types-python DIR

Cases:
  lockstep     60 s of the Figure 5 world: every frame 1..600 logged once and answered, no
               miss, summary.json complete (with the travel object of planning counters) and
               ungraded (raw facts per landmark, inside_of; grading is explore_tools.grade's)
  determinism  the same seed twice gives byte-identical logs; another seed does not
  sigint       a real-time run stopped by SIGINT still writes summary.json (outcome aborted),
               and its log is whole to its last record
  sigterm      the same for SIGTERM
  no_firmware  without a firmware process hostsim gives up after --wait-firmware, exit 1,
               and still leaves a summary (outcome aborted, travel null)
  bad_world    a broken world file: exit 2 and one line naming the file, element and problem
  firmware_killed   kill -9 of the firmware mid-run: hostsim ends within seconds, outcome
               aborted with the reason, exit 1; the log stays readable
  firmware_stopped  the firmware stopped (SIGSTOP): after --peer-timeout the same, peer silent
  simulator_killed  kill -9 of hostsim mid-run: the firmware's watchdog publishes a stop and
               exits 3 after its --peer-timeout-ms
  spoofed_done  a second publisher answers a frame with state DONE: the run does not end on it,
               it goes on to the time limit and its summary names the second publisher (exit 3)
  out_in_use   --out on a directory that holds a run: refused (exit 2), the run left as it was
  full_disk    the log cannot be written (a file-size limit): the errors are counted, exit 1,
               summary problem "log", the log readable to its last whole record
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import List, NoReturn, Optional

URL = "udpm://239.255.76.67:7667?ttl=0"
#: The planning counters of summary.json's "travel" object (explorer_status_t's).
TRAVEL_COUNTERS = ("selections", "selected_by_graph", "global_plans", "global_replans",
                   "local_plans", "local_replans", "stages_done", "reactive_fallbacks",
                   "out_of_view", "out_of_view_planned", "blind_travels", "frontier_trips")


def fail(msg: str) -> NoReturn:
    print(f"hostsim_test: FAIL: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def check(cond: bool, msg: str) -> None:
    if not cond:
        fail(msg)


class Firmware:
    """explore-firmware in the background, ready when constructed."""

    def __init__(self, binary: Path, work: Path, *extra: str) -> None:
        self.log = work / "firmware.out"
        out = open(self.log, "w")
        self.proc = subprocess.Popen([str(binary), "--lcm-url", URL, *extra], stdout=out, stderr=subprocess.STDOUT)
        out.close()
        deadline = time.monotonic() + 10
        while "explore-firmware: ready" not in self.log.read_text():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                fail(f"explore-firmware did not start: {self.log.read_text()}")
            time.sleep(0.02)

    def stop(self) -> int:
        self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=10)


def hostsim(args: argparse.Namespace, world: str, out: Path, *extra: str,
            timeout: float = 120) -> subprocess.CompletedProcess:
    cmd = [str(args.hostsim), "--world", str(args.worlds / world), "--out", str(out),
           "--lcm-url", URL, "--quiet", *extra]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def read_log(args: argparse.Namespace, log: Path):
    sys.path.insert(0, str(args.types_python))
    import lcm
    import explore
    import explore_channels
    frames: List[int] = []
    cmds: List[int] = []
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel == explore_channels.SENSOR:
            frames.append(explore.sensor_frame_t.decode(ev.data).seq)
        elif ev.channel == explore_channels.CMD:
            cmds.append(explore.motion_cmd_t.decode(ev.data).seq)
    return frames, cmds


def case_lockstep(args: argparse.Namespace, work: Path) -> None:
    fw = Firmware(args.firmware, work)
    res = hostsim(args, "fig5_room.json", work / "run", "--max-sim-time", "60")
    check(fw.stop() == 0, "explore-firmware did not exit cleanly")
    check(res.returncode == 0, f"hostsim exit {res.returncode}: {res.stderr}")
    s = json.loads((work / "run" / "summary.json").read_text())
    for key in ("format", "world", "seed", "mode", "search_target", "outcome", "landmarks",
                "path_length_m", "sim_time_s", "wall_time_s", "real_time_factor", "contacts",
                "lockstep_misses"):
        check(key in s, f"summary.json lacks {key}")
    # hostsim records raw facts and judges nothing: grading is the tools' (explore_tools.grade)
    for key in ("relation_containment",):
        check(key not in s, f"hostsim's summary.json judges the run ({key}); the tools grade it")
    for l in s["landmarks"]:
        for key in ("id", "obstacle", "seen", "state", "inside_of", "reason"):
            check(key in l, f"landmark {l.get('id')} lacks {key}")
        check("classification_correct" not in l, f"hostsim graded landmark {l['id']}")
        check(l["inside_of"] is None or isinstance(l["inside_of"], int), f"inside_of {l['inside_of']!r}")
    check(s["format"] == "explore-summary/1", "summary format")
    check(s["outcome"] == "time_limit", f"outcome {s['outcome']}")
    check(abs(s["sim_time_s"] - 60.0) < 1e-6, f"sim time {s['sim_time_s']}")
    check(s["lockstep_misses"] == 0, f"{s['lockstep_misses']} lockstep misses")
    check(len(s["landmarks"]) == 14, "every landmark of the world is in the summary")
    travel = s.get("travel")
    check(isinstance(travel, dict), f"summary.json travel is {travel!r}, wanted an object")
    check(sorted(travel) == sorted(TRAVEL_COUNTERS), f"travel counters {sorted(travel)}")
    for key in TRAVEL_COUNTERS:
        v = travel[key]
        check(isinstance(v, int) and not isinstance(v, bool) and v >= 0, f"travel.{key} = {v!r}")
    check(travel["selected_by_graph"] <= travel["selections"], f"travel {travel}")
    check(travel["global_replans"] <= travel["global_plans"], f"travel {travel}")
    check(travel["local_replans"] <= travel["local_plans"], f"travel {travel}")
    frames, cmds = read_log(args, work / "run" / "log.lcm")
    check(frames == list(range(1, 601)), f"frames logged: {len(frames)}, first {frames[:3]}, last {frames[-3:]}")
    check(sorted(set(cmds)) == list(range(1, 601)), f"commands logged for {len(set(cmds))} of 600 frames")
    print(f"lockstep: 600 frames, 600 answered, 0 misses, {s['real_time_factor']}x real time")


def case_determinism(args: argparse.Namespace, work: Path) -> None:
    digests = []
    for k, seed in enumerate(("7", "7", "8")):
        fw = Firmware(args.firmware, work)
        res = hostsim(args, "cluttered.json", work / f"run{k}", "--seed", seed, "--max-sim-time", "30")
        check(fw.stop() == 0, "explore-firmware did not exit cleanly")
        check(res.returncode == 0, f"hostsim exit {res.returncode}: {res.stderr}")
        digests.append(hashlib.sha256((work / f"run{k}" / "log.lcm").read_bytes()).hexdigest())
    check(digests[0] == digests[1], f"the same seed gave different logs: {digests[0]} {digests[1]}")
    check(digests[0] != digests[2], "another seed gave the same log")
    print(f"determinism: seed 7 twice -> {digests[0][:16]}, seed 8 -> {digests[2][:16]}")


def _stopped_by(args: argparse.Namespace, work: Path, sig: int, name: str) -> None:
    fw = Firmware(args.firmware, work)
    cmd = [str(args.hostsim), "--world", str(args.worlds / "fig5_room.json"), "--out",
           str(work / "run"), "--lcm-url", URL, "--quiet", "--realtime"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    proc.send_signal(sig)
    rc = proc.wait(timeout=20)
    fw.stop()
    check(rc == 0, f"hostsim exit {rc} after {name}: {proc.stderr.read() if proc.stderr else ''}")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(s["outcome"] == "aborted", f"outcome {s['outcome']}")
    check(0.5 < s["sim_time_s"] < 10.0, f"real-time run simulated {s['sim_time_s']} s in about 2 s")
    frames = _check_log_readable(args, work / "run" / "log.lcm")
    print(f"{name.lower()}: stopped after {s['sim_time_s']} s simulated, summary written, {frames} frames logged, "
          f"the log whole")


def case_sigint(args: argparse.Namespace, work: Path) -> None:
    _stopped_by(args, work, signal.SIGINT, "SIGINT")


def case_sigterm(args: argparse.Namespace, work: Path) -> None:
    _stopped_by(args, work, signal.SIGTERM, "SIGTERM")


def case_no_firmware(args: argparse.Namespace, work: Path) -> None:
    res = hostsim(args, "fig5_room.json", work / "run", "--wait-firmware", "1")
    check(res.returncode == 1, f"exit {res.returncode}, wanted 1")
    check("no answer from the firmware" in res.stderr, f"stderr: {res.stderr}")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(s["outcome"] == "aborted", f"outcome {s['outcome']}")
    check("travel" in s and s["travel"] is None, f"no status arrived, travel is {s.get('travel')!r}")
    print("no_firmware: exit 1, summary outcome aborted, travel null")


def case_bad_world(args: argparse.Namespace, work: Path) -> None:
    bad = work / "bad.json"
    bad.write_text(json.dumps({"format": "explore-world/1", "name": "bad",
                               "robot": {"start": [1, 1, 0], "radius": 0.2},
                               "obstacles": [{"id": "walls", "kind": "opaque",
                                              "polygon": [[0, 0], [5, 0], [5, 5], [0, 5]]},
                                             {"id": "desk", "kind": "wooden",
                                              "polygon": [[2, 2], [3, 2], [3, 3]]}],
                               "landmarks": []}))
    res = subprocess.run([str(args.hostsim), "--world", str(bad), "--out", str(work / "run")],
                         capture_output=True, text=True, timeout=30)
    check(res.returncode == 2, f"exit {res.returncode}, wanted 2")
    line = res.stderr.strip()
    check(len(line.splitlines()) == 1, f"one line wanted: {line!r}")
    check(str(bad) in line and "desk" in line and "wooden" in line, f"message {line!r}")
    check(not (work / "run").exists(), "a refused world must not start a run")
    print(f"bad_world: {line}")


def _run_async(args: argparse.Namespace, world: str, out: Path, *extra: str) -> subprocess.Popen:
    cmd = [str(args.hostsim), "--world", str(args.worlds / world), "--out", str(out),
           "--lcm-url", URL, "--quiet", *extra]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _check_log_readable(args: argparse.Namespace, log: Path) -> int:
    frames, _ = read_log(args, log)
    check(len(frames) >= 5, f"the log holds the frames before the end ({len(frames)})")
    check(frames == list(range(1, len(frames) + 1)), "the log's frames are whole and in order")
    return len(frames)


def case_firmware_killed(args: argparse.Namespace, work: Path) -> None:
    fw = Firmware(args.firmware, work)
    proc = _run_async(args, "fig5_room.json", work / "run", "--peer-pid", str(fw.proc.pid), "--realtime")
    time.sleep(2.0)
    fw.proc.kill()  # SIGKILL; left unreaped (a zombie) as a launcher that is waiting for hostsim would
    t0 = time.monotonic()
    rc = proc.wait(timeout=30)
    took = time.monotonic() - t0
    err = proc.stderr.read() if proc.stderr else ""
    fw.proc.wait(timeout=10)
    check(rc == 1, f"hostsim exit {rc} after the firmware died, wanted 1: {err}")
    check(took < 5.0, f"hostsim took {took:.1f} s to notice the dead firmware")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(s["outcome"] == "aborted" and s["peer"] == "died", f"outcome {s['outcome']}, peer {s['peer']}")
    check("died" in (s["aborted_reason"] or "") and str(fw.proc.pid) in s["aborted_reason"], f"reason {s['aborted_reason']!r}")
    check(any(p["kind"] == "firmware" for p in s["problems"]), f"problems {s['problems']}")
    check("died" in err, f"stderr says why: {err!r}")
    n = _check_log_readable(args, work / "run" / "log.lcm")
    print(f"firmware_killed: noticed in {took:.2f} s, aborted: {s['aborted_reason']}; {n} frames logged")


def case_firmware_stopped(args: argparse.Namespace, work: Path) -> None:
    fw = Firmware(args.firmware, work)
    proc = _run_async(args, "fig5_room.json", work / "run", "--peer-timeout", "2", "--realtime")
    time.sleep(1.0)
    fw.proc.send_signal(signal.SIGSTOP)
    t0 = time.monotonic()
    rc = proc.wait(timeout=30)
    took = time.monotonic() - t0
    fw.proc.send_signal(signal.SIGCONT)
    fw.stop()
    check(rc == 1, f"hostsim exit {rc} after the firmware stopped, wanted 1")
    check(1.9 < took < 6.0, f"hostsim ended {took:.1f} s after the firmware stopped (limit 2 s)")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(s["outcome"] == "aborted" and s["peer"] == "silent", f"outcome {s['outcome']}, peer {s['peer']}")
    check("stopped answering" in (s["aborted_reason"] or ""), f"reason {s['aborted_reason']!r}")
    _check_log_readable(args, work / "run" / "log.lcm")
    print(f"firmware_stopped: ended {took:.2f} s after SIGSTOP: {s['aborted_reason']}")


def case_simulator_killed(args: argparse.Namespace, work: Path) -> None:
    sys.path.insert(0, str(args.types_python))
    import lcm
    import explore
    import explore_channels
    cmds: List[object] = []
    lc = lcm.LCM(URL)
    lc.subscribe(explore_channels.CMD, lambda _, d: cmds.append(explore.motion_cmd_t.decode(d)))
    log = work / "firmware.out"
    with open(log, "w") as out:
        fw = subprocess.Popen([str(args.firmware), "--lcm-url", URL, "--peer-timeout-ms", "1000"],
                              stdout=out, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 10
    while "explore-firmware: ready" not in log.read_text():
        check(fw.poll() is None and time.monotonic() < deadline, f"explore-firmware did not start: {log.read_text()}")
        time.sleep(0.02)
    proc = _run_async(args, "fig5_room.json", work / "run", "--realtime")
    t_end = time.monotonic() + 3.0
    while time.monotonic() < t_end:
        lc.handle_timeout(50)
    moving = sum(1 for c in cmds if c.v_m_s != 0.0 or c.omega_rad_s != 0.0)
    proc.kill()  # SIGKILL of the simulator
    proc.wait(timeout=10)
    t0 = time.monotonic()
    while fw.poll() is None and time.monotonic() - t0 < 10:
        lc.handle_timeout(50)
    took = time.monotonic() - t0
    for _ in range(10):
        lc.handle_timeout(20)
    rc = fw.wait(timeout=5)
    text = log.read_text()
    check(moving > 0, "the robot never moved before the simulator was killed")
    check(rc == 3, f"explore-firmware exit {rc} with its simulator dead, wanted 3: {text[-800:]}")
    check(0.9 < took < 3.0, f"explore-firmware ended {took:.2f} s after the simulator died (limit 1 s)")
    check("peer timeout" in text and "reason=peer-timeout" in text, f"firmware said: {text[-800:]}")
    last = cmds[-1]
    check(last.v_m_s == 0.0 and last.omega_rad_s == 0.0, f"the last command is not a stop: {last.v_m_s} {last.omega_rad_s}")
    print(f"simulator_killed: explore-firmware published a stop and exited 3 {took:.2f} s after kill -9 of hostsim")


def case_spoofed_done(args: argparse.Namespace, work: Path) -> None:
    sys.path.insert(0, str(args.types_python))
    import lcm
    import explore
    import explore_channels
    fw = Firmware(args.firmware, work)
    spoof_log = work / "spoofer.out"
    # the second publisher: answers every 50th frame it hears with a DONE command of its own
    spoofer = subprocess.Popen([sys.executable, "-c", f"""
import sys
sys.path.insert(0, {str(args.types_python)!r})
import lcm, explore, explore_channels
lc = lcm.LCM({URL!r})
sent = 0
def on_frame(channel, data):
    global sent
    f = explore.sensor_frame_t.decode(data)
    if f.seq % 50 == 0:
        c = explore.motion_cmd_t()
        c.seq, c.utime, c.state = f.seq, f.utime, explore.motion_cmd_t.STATE_DONE
        lc.publish(explore_channels.CMD, c.encode())
        sent += 1
        print("spoofed", f.seq, flush=True)
lc.subscribe(explore_channels.SENSOR, on_frame)
while True:
    lc.handle_timeout(100)
"""], stdout=open(spoof_log, "w"), stderr=subprocess.STDOUT)
    try:
        time.sleep(1.0)
        res = hostsim(args, "fig5_room.json", work / "run", "--max-sim-time", "60")
    finally:
        spoofer.kill()
        spoofer.wait()
        fw.stop()
    spoofed = spoof_log.read_text().count("spoofed")
    check(spoofed >= 5, f"the spoofer sent {spoofed} commands: {spoof_log.read_text()[-500:]}")
    check(res.returncode == 3, f"hostsim exit {res.returncode}, wanted 3 (problems): {res.stderr}")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(s["outcome"] == "time_limit", f"the run ended {s['outcome']} on a spoofed DONE")
    src = s["command_sources"]
    check(src["second_answers"] + src["unconfirmed_done"] >= 1, f"command sources {src}")
    check(any(p["kind"] == "second_publisher" for p in s["problems"]), f"problems {s['problems']}")
    check("second_publisher" in res.stderr, f"stderr names the problem: {res.stderr!r}")
    print(f"spoofed_done: {spoofed} spoofed DONE commands; the run went on to the time limit; "
          f"command sources {src}")


def case_out_in_use(args: argparse.Namespace, work: Path) -> None:
    fw = Firmware(args.firmware, work)
    res = hostsim(args, "fig5_room.json", work / "run", "--max-sim-time", "5")
    check(res.returncode == 0, f"the first run: exit {res.returncode}: {res.stderr}")
    before = {f.name: f.read_bytes() for f in (work / "run").iterdir()}
    res = hostsim(args, "fig5_room.json", work / "run", "--max-sim-time", "5", "--seed", "2")
    fw.stop()
    check(res.returncode == 2, f"hostsim on a used run directory: exit {res.returncode}, wanted 2")
    check("holds a run already" in res.stderr, f"message: {res.stderr!r}")
    after = {f.name: f.read_bytes() for f in (work / "run").iterdir()}
    check(before == after, "the run directory changed")
    print(f"out_in_use: {res.stderr.strip()}")


def case_full_disk(args: argparse.Namespace, work: Path) -> None:
    import resource
    fw = Firmware(args.firmware, work)
    limit = 256 * 1024  # the log reaches it within seconds of simulated time
    cmd = [str(args.hostsim), "--world", str(args.worlds / "fig5_room.json"), "--out", str(work / "run"),
           "--lcm-url", URL, "--quiet", "--max-sim-time", "60"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120,
                         preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit)))
    fw.stop()
    check(res.returncode == 1, f"hostsim exit {res.returncode} with its log cut off, wanted 1: {res.stderr}")
    check("could not be written" in res.stderr, f"stderr: {res.stderr!r}")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(any(p["kind"] == "log" for p in s["problems"]), f"problems {s['problems']}")
    log = work / "run" / "log.lcm"
    check(log.stat().st_size <= limit, f"log {log.stat().st_size} bytes")
    n = _check_log_readable(args, log)
    print(f"full_disk: log cut at {log.stat().st_size} bytes, {n} frames readable, problem: "
          f"{[p['detail'] for p in s['problems'] if p['kind'] == 'log'][0]}")


CASES = {"lockstep": case_lockstep, "determinism": case_determinism, "sigint": case_sigint, "sigterm": case_sigterm,
         "no_firmware": case_no_firmware, "bad_world": case_bad_world,
         "firmware_killed": case_firmware_killed, "firmware_stopped": case_firmware_stopped,
         "simulator_killed": case_simulator_killed, "spoofed_done": case_spoofed_done,
         "out_in_use": case_out_in_use, "full_disk": case_full_disk}


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--hostsim", type=Path, required=True)
    ap.add_argument("--firmware", type=Path, required=True)
    ap.add_argument("--worlds", type=Path, required=True)
    ap.add_argument("--types-python", type=Path, required=True)
    args = ap.parse_args(argv)
    if args.case != "bad_world" and os.environ.get("EXPLORE_IN_NETNS") != "1":
        fail("run me through tools/netns-run (a private network namespace)")
    with tempfile.TemporaryDirectory(prefix="hostsim-test-") as tmp:
        CASES[args.case](args, Path(tmp))
    return 0


if __name__ == "__main__":
    sys.exit(main())
