#!/usr/bin/env python3
"""Hostile input against the real programs: each case is one way a run used to fail, or to look
like success when it had failed, and asserts what the programs do about it now (real
explore-firmware and hostsim over real LCM multicast, in a private network namespace: run
through tools/netns-run).

    hostile_test.py CASE --hostsim BIN --firmware BIN --worlds DIR --types-python DIR --tools DIR

Cases:
  deep_nesting    a 400 KB world of arrays nested 200 000 deep: refused in one line, in bounded
                  memory and time
  bad_numbers     k_r 1e308, control_rate_hz 1e-300, 40 landmarks (capacity 32), a directory as
                  the world: each refused before the run with its own line, exit 2, by hostsim
                  and by the launcher alike (no traceback)
  many_obstacles  20 000 obstacles load in seconds
  wedge_seq       frames with seq 2^32-2 and 2^31 injected mid-run: refused (a replay, another
                  sequence) and counted; the run goes on, and hostsim reports the foreign answers
  flood           10 000 frames as fast as they can be sent, then one more: every frame is stepped
                  or counted as missing in a sequence gap, none unaccounted
  frame_rules     over LCM: time going backwards, trailing bytes, one id seen 16 times in a frame
                  (every report dropped), each counted by its own counter; the next frame is stepped
  dropped_frames  frames dropped on the bus (--fault frame_drop): the core counts every one as
                  missing (its odometry's motion widened every pose box), as many as hostsim dropped
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Callable, Dict, List, NoReturn, Optional

from hostsim_test import URL, Firmware  # the firmware in the background (this folder's hostsim tests)


def fail(msg: str) -> NoReturn:
    print(f"hostile_test: FAIL: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def check(cond: bool, msg: str) -> None:
    if not cond:
        fail(msg)


def run_measured(cmd: List[str], timeout: float, env: Optional[Dict[str, str]] = None):
    """Run `cmd`; (exit status, stdout, stderr, wall seconds, peak resident MiB)."""
    t0 = time.monotonic()
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, text=True, env=env)
        deadline = t0 + timeout
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid != 0:
                break
            if time.monotonic() > deadline:
                proc.kill()
                pid, status, usage = os.wait4(proc.pid, 0)
                fail(f"{cmd[0]} did not end within {timeout} s")
            time.sleep(0.01)
        proc.returncode = os.waitstatus_to_exitcode(status)
        took = time.monotonic() - t0
        out.seek(0)
        err.seek(0)
        return proc.returncode, out.read(), err.read(), took, usage.ru_maxrss / 1024.0


def types(args: argparse.Namespace):
    sys.path.insert(0, str(args.types_python))
    import lcm  # noqa: E402
    import explore  # noqa: E402
    import explore_channels  # noqa: E402
    return lcm, explore, explore_channels


def world_doc(args: argparse.Namespace) -> dict:
    return json.loads((args.worlds / "fig5_room.json").read_text(encoding="utf-8-sig"))


def hostsim_cmd(args: argparse.Namespace, world: Path, out: Path, *extra: str) -> List[str]:
    return [str(args.hostsim), "--world", str(world), "--out", str(out), "--lcm-url", URL, "--quiet", *extra]


def one_line(text: str) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    check(len(lines) == 1, f"wanted one line, got {len(lines)}: {text[-1500:]!r}")
    check("Traceback" not in text, f"a traceback: {text[-1500:]}")
    return lines[0]


# ---------------------------------------------------------------------------------------------

def case_deep_nesting(args: argparse.Namespace, work: Path) -> None:
    depth = 200_000
    world = work / "deep.json"
    world.write_text("[" * depth + "]" * depth)
    rc, _, err, took, mib = run_measured(hostsim_cmd(args, world, work / "run"), timeout=60)
    line = one_line(err)
    check(rc == 2, f"exit {rc}, wanted 2: {line}")
    check("nested more than 64 deep" in line and str(world) in line, f"message: {line}")
    check(mib < 256, f"peak memory {mib:.0f} MiB")
    check(took < 5, f"took {took:.1f} s")
    check(not (work / "run").exists(), "a run directory was made for a refused world")
    print(f"deep_nesting: {world.stat().st_size} bytes, depth {depth}: exit 2 in {took:.2f} s, "
          f"peak {mib:.0f} MiB: {line}")


def case_bad_numbers(args: argparse.Namespace, work: Path) -> None:
    cases = []
    w = world_doc(args)
    w.setdefault("noise", {})["k_r"] = 1e308
    cases.append(("k_r 1e308", w, '"k_r" must be in [0, 1] /m, got 1e+308'))
    w = world_doc(args)
    w.setdefault("sensors", {})["control_rate_hz"] = 1e-300
    cases.append(("control_rate_hz 1e-300", w, '"control_rate_hz" must be in'))
    w = world_doc(args)
    base = w["landmarks"][0]
    w["landmarks"] = [dict(base, id=1000 + i) for i in range(40)]
    cases.append(("40 landmarks", w, "40 landmarks"))
    env = dict(os.environ, PYTHONPATH=str(args.tools), EXPLORE_TYPES_PYTHON=str(args.types_python))
    for name, doc, want in cases + [("a directory", None, "is a directory")]:
        if doc is None:
            path = work / "worlds-dir"
            path.mkdir()
        else:
            path = work / (name.replace(" ", "_") + ".json")
            path.write_text(json.dumps(doc))
        rc, _, err, took, _ = run_measured(hostsim_cmd(args, path, work / "run"), timeout=60)
        line = one_line(err)
        check(rc == 2 and want in line and str(path) in line, f"{name}: hostsim exit {rc}: {line!r} (wanted {want!r})")
        # the launcher: the same refusal, exit 2, before it starts anything
        rc2, out2, err2, _, _ = run_measured(
            [sys.executable, "-m", "explore_tools.launch", "--world", str(path), "--out", str(work / "l"),
             "--firmware", str(args.firmware), "--hostsim", str(args.hostsim), "--lcm-url", URL], timeout=60, env=env)
        check(rc2 == 2, f"{name}: launcher exit {rc2}: {out2[-800:]} {err2[-1500:]}")
        check("Traceback" not in err2 and want in err2, f"{name}: launcher said {err2[-1500:]!r}")
        check(not (work / "l").exists() and not (work / "run").exists(), f"{name}: a run directory was made")
        print(f"bad_numbers: {name}: exit 2 ({took:.2f} s): {line}")


def case_many_obstacles(args: argparse.Namespace, work: Path) -> None:
    n = 20_000
    side = 150  # a 150 x 134 grid of 5 cm squares, 10 cm apart, in a 40 m room
    obstacles = [{"id": "walls", "kind": "opaque", "polygon": [[0, 0], [40, 0], [40, 40], [0, 40]]}]
    for i in range(n):
        x, y = 5 + 0.1 * (i % side), 5 + 0.1 * (i // side)
        obstacles.append({"id": f"b{i}", "kind": "opaque",
                          "polygon": [[x, y], [x + 0.05, y], [x + 0.05, y + 0.05], [x, y + 0.05]]})
    w = {"format": "explore-world/1", "name": "many", "robot": {"start": [1, 1, 0], "radius": 0.2},
         "obstacles": obstacles,
         "landmarks": [{"id": 1, "obstacle": "walls", "position": [40, 20], "facing_deg": 180}]}
    path = work / "many.json"
    path.write_text(json.dumps(w))
    # no firmware: hostsim loads the world, builds it, waits 0 s for an answer and gives up
    rc, _, err, took, mib = run_measured(hostsim_cmd(args, path, work / "run", "--wait-firmware", "0"), timeout=120)
    check(rc == 1 and "no answer" in err.lower() or "did not answer" in err, f"exit {rc}: {err[-1500:]}")
    s = json.loads((work / "run" / "summary.json").read_text())
    check(s["outcome"] == "aborted" and s["peer"] == "never", f"outcome {s['outcome']}, peer {s['peer']}")
    check(took < 20, f"{n} obstacles took {took:.1f} s")
    print(f"many_obstacles: {len(obstacles)} obstacles ({path.stat().st_size >> 20} MiB) loaded and built, "
          f"hostsim done in {took:.2f} s, peak {mib:.0f} MiB")


def case_wedge_seq(args: argparse.Namespace, work: Path) -> None:
    lcm, explore, ch = types(args)
    fw = Firmware(args.firmware, work)
    # a copy of frame 200 with seq 2^32-2 (modulo 2^32 within the window behind: a replay), and
    # of frame 400 with seq 2^31 (far from both sides: another sequence)
    plan = {200: 2**32 - 2, 400: 2**31}
    injected: List[int] = []
    listening = threading.Event()

    def inject() -> None:
        lc = lcm.LCM(URL)

        def on_frame(_, data: bytes) -> None:
            f = explore.sensor_frame_t.decode(data)
            if f.seq in plan and plan[f.seq] not in injected:
                f.seq = plan[f.seq]
                lc.publish(ch.SENSOR, f.encode())
                injected.append(f.seq)

        lc.subscribe(ch.SENSOR, on_frame)
        listening.set()
        while len(injected) < len(plan):
            lc.handle_timeout(50)

    t = threading.Thread(target=inject, daemon=True)
    t.start()
    # the run reaches frame 200 within milliseconds: it starts only once the injector listens
    check(listening.wait(30), "the injector did not subscribe within 30 s")
    try:
        rc, _, err, took, _ = run_measured(hostsim_cmd(args, args.worlds / "fig5_room.json", work / "run",
                                                       "--max-sim-time", "600"), timeout=240)
    finally:
        fw.stop()
    check(injected == list(plan.values()), f"the injector sent {injected}")
    s = json.loads((work / "run" / "summary.json").read_text())
    fr = s["frame_rule"]
    check(fr["repeated"] == 1 and fr["out_of_sequence"] == 1 and fr["seq_resyncs"] == 0, f"frame rule {fr}")
    # not one of hostsim's own frames refused after them: nothing wedged
    check(s["refused"]["core"] == 0 and s["refused"]["bridge"] == 0, f"refused {s['refused']}")
    check(s["outcome"] in ("complete", "time_limit"), f"outcome {s['outcome']}")
    check(s["lockstep_misses"] == 0, f"{s['lockstep_misses']} lockstep misses")
    visited = sum(1 for lm in s["landmarks"] if lm["state"] == "visited")
    check(visited >= 3, f"{visited} landmarks visited in 600 s with the injections")
    # the firmware answers the foreign frames too; hostsim counts those answers as not its own
    check(s["command_sources"]["unsent_frames"] == 2, f"command sources {s['command_sources']}")
    check(rc == 3 and any(p["kind"] == "second_publisher" for p in s["problems"]),
          f"hostsim exit {rc}, problems {s['problems']}: {err[-1500:]}")
    print(f"wedge_seq: seq 2^32-2 at frame 200 refused as a replay, seq 2^31 at frame 400 as another "
          f"sequence; {s['frames']} frames stepped on, {visited} landmarks visited in 600 s, outcome "
          f"{s['outcome']}, exit {rc} (problems {[p['kind'] for p in s['problems']]})")


def _frame(explore, seq: int, utime: int):
    f = explore.sensor_frame_t()
    f.seq, f.utime = seq, utime
    f.range_count, f.range_max_m = 8, 5.0
    f.range_m = [5.0] * 8 + [0.0] * 24
    f.obs = [explore.landmark_observation_t() for _ in range(16)]
    return f


class Listener:
    """The firmware's commands and statuses, collected by a thread of its own."""

    def __init__(self, lcm, explore, ch) -> None:
        self.lc = lcm.LCM(URL)
        self.cmds: List[int] = []
        self.statuses: List[object] = []
        self.lc.subscribe(ch.CMD, lambda _, d: self.cmds.append(explore.motion_cmd_t.decode(d).seq))
        self.lc.subscribe(ch.STATUS, lambda _, d: self.statuses.append(explore.explorer_status_t.decode(d)))
        self.stop = False
        self.t = threading.Thread(target=self._run, daemon=True)
        self.t.start()

    def _run(self) -> None:
        while not self.stop:
            self.lc.handle_timeout(20)

    def wait_cmd(self, seq: int, timeout: float = 5.0) -> None:
        deadline = time.monotonic() + timeout
        while seq not in self.cmds:
            check(time.monotonic() < deadline, f"no command for seq {seq}")
            time.sleep(0.002)

    def final_status(self, fw: Firmware):
        n = len(self.statuses)
        check(fw.stop() == 0, "explore-firmware did not exit cleanly")
        deadline = time.monotonic() + 3
        while len(self.statuses) == n and time.monotonic() < deadline:
            time.sleep(0.02)
        self.stop = True
        check(len(self.statuses) > n, "no final status")
        return self.statuses[-1]


def case_flood(args: argparse.Namespace, work: Path) -> None:
    lcm, explore, ch = types(args)
    fw = Firmware(args.firmware, work, "--mode", "hold")
    ls = Listener(lcm, explore, ch)
    pub = lcm.LCM(URL)
    n = 10_000
    frames = [_frame(explore, seq, seq * 100_000).encode() for seq in range(1, n + 2)]
    t0 = time.monotonic()
    for data in frames[:n]:
        pub.publish(ch.SENSOR, data)
    took = time.monotonic() - t0
    time.sleep(1.0)
    pub.publish(ch.SENSOR, frames[n])  # one more, after the flood: its gap counts the lost tail
    ls.wait_cmd(n + 1)
    s = ls.final_status(fw)
    lost = s.frames_missed
    check(s.frames + lost + s.frames_rejected == n + 1,
          f"stepped {s.frames} + missing {lost} + refused {s.frames_rejected} != {n + 1}")
    check(s.frames_rejected == 0, f"{s.frames_rejected} refused")
    print(f"flood: {n} frames in {took:.2f} s ({n / took:.0f}/s), then one: {s.frames} stepped, {lost} counted "
          f"missing in {s.seq_gaps} gaps; all {n + 1} accounted for")


def case_frame_rules(args: argparse.Namespace, work: Path) -> None:
    lcm, explore, ch = types(args)
    fw = Firmware(args.firmware, work, "--mode", "hold")
    ls = Listener(lcm, explore, ch)
    pub = lcm.LCM(URL)
    for seq in (1, 2, 3):
        pub.publish(ch.SENSOR, _frame(explore, seq, seq * 100_000).encode())
        ls.wait_cmd(seq)
    pub.publish(ch.SENSOR, _frame(explore, 4, 250_000).encode())  # time going backwards
    ls.wait_cmd(4)
    pub.publish(ch.SENSOR, _frame(explore, 4, 400_000).encode() + b"\x00garbage")  # trailing bytes
    ls.wait_cmd(4)
    f = _frame(explore, 4, 400_000)  # one id seen 16 times
    f.obs_count = 16
    for o in f.obs:
        o.id, o.range_m, o.range_bound_m, o.bearing_bound_rad, o.heading_bound_rad = 7, 2.0, 0.04, 0.04, 0.04
    pub.publish(ch.SENSOR, f.encode())
    ls.wait_cmd(4)
    pub.publish(ch.SENSOR, _frame(explore, 5, 500_000).encode())
    ls.wait_cmd(5)
    s = ls.final_status(fw)
    trailing = explore.explorer_status_t.REJECT_TRAILING
    check(s.frames_time_backwards == 1, f"time backwards {s.frames_time_backwards}")
    check(s.packets_rejected_by_reason[trailing] == 1, f"trailing {list(s.packets_rejected_by_reason)}")
    check(s.obs_repeated == 16, f"ids repeated {s.obs_repeated}")  # every report of the id
    check(s.frames == 5 and s.seq == 5, f"stepped {s.frames}, last seq {s.seq}")
    print(f"frame_rules: utime backwards refused ({s.frames_time_backwards}), trailing bytes refused "
          f"(reason {trailing}: {s.packets_rejected_by_reason[trailing]}), all 16 sightings of one id dropped "
          f"({s.obs_repeated}); frames 1..5 stepped")


def case_dropped_frames(args: argparse.Namespace, work: Path) -> None:
    fw = Firmware(args.firmware, work)
    try:
        rc, _, err, _, _ = run_measured(hostsim_cmd(args, args.worlds / "fig5_room.json", work / "run",
                                                    "--max-sim-time", "600", "--fault", "frame_drop=0.05"),
                                        timeout=240)
    finally:
        fw.stop()
    check(rc == 0, f"hostsim exit {rc}: {err[-1500:]}")
    s = json.loads((work / "run" / "summary.json").read_text())
    dropped = s["faults"]["injected"]["frames_dropped"]
    fr = s["frame_rule"]
    check(dropped > 50, f"{dropped} dropped")
    # every dropped frame but one at the very end shows as a gap
    check(dropped - 1 <= fr["frames_missed"] <= dropped, f"dropped {dropped}, the core missed {fr['frames_missed']}")
    check(s["outcome"] in ("complete", "time_limit") and s["lockstep_misses"] == 0, f"{s['outcome']}")
    visited = sum(1 for lm in s["landmarks"] if lm["state"] == "visited")
    check(visited >= 3, f"{visited} landmarks visited in 600 s")
    print(f"dropped_frames: {dropped} of {s['frames']} frames dropped, the core counted {fr['frames_missed']} missing "
          f"in {fr['seq_gaps']} gaps; {visited} landmarks visited in 600 s")


CASES: Dict[str, Callable[[argparse.Namespace, Path], None]] = {
    "deep_nesting": case_deep_nesting, "bad_numbers": case_bad_numbers, "many_obstacles": case_many_obstacles,
    "wedge_seq": case_wedge_seq, "flood": case_flood, "frame_rules": case_frame_rules,
    "dropped_frames": case_dropped_frames}


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--hostsim", type=Path, required=True)
    ap.add_argument("--firmware", type=Path, required=True)
    ap.add_argument("--worlds", type=Path, required=True)
    ap.add_argument("--types-python", type=Path, required=True)
    ap.add_argument("--tools", type=Path, required=True)
    args = ap.parse_args(argv)
    if os.environ.get("EXPLORE_IN_NETNS") != "1":
        fail("run me through tools/netns-run (a private network namespace)")
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    with tempfile.TemporaryDirectory(prefix="hostile-test-") as tmp:
        CASES[args.case](args, Path(tmp))
    return 0


if __name__ == "__main__":
    sys.exit(main())
