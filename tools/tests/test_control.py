"""The control channel over real LCM, between real processes in a private network namespace:
scripted runs (pause, resume, stop, estop, reset, return home), a restart of explore-firmware
mid-run that resumes from its snapshot and completes, snapshots refused whole, and explore-ctl
against a running explore-firmware.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import FIRMWARE, HOSTSIM, REPO, WORLD

NETNS = str(REPO / "tools" / "netns-run")


def _launch(out: Path, *extra: str, world: Path = WORLD, port: int = 7720) -> subprocess.CompletedProcess:
    assert FIRMWARE.is_file() and HOSTSIM.is_file(), "the host build is missing"
    cmd = [NETNS, "--", sys.executable, "-m", "explore_tools.launch", "--world", str(world), "--seed", "1",
           "--out", str(out), "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM),
           "--lcm-url", f"udpm://239.255.76.67:{port}?ttl=0", *extra]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def _truth(run: Path):
    """(t s, x, y) of every truth message of the run's log."""
    import lcm
    from explore_tools import lcmtypes as L
    rows = []
    for ev in lcm.EventLog(str(run / "log.lcm"), "r"):
        if ev.channel == L.channels.TRUTH:
            t = L.truth_t.decode(ev.data)
            rows.append((t.utime / 1e6, t.x_m, t.y_m))
    return rows


def _info(res: subprocess.CompletedProcess) -> str:
    return f"stdout:\n{res.stdout[-3000:]}\nstderr:\n{res.stderr[-3000:]}"


def test_paused_resumed_restarted_and_sent_home(tmp_path):
    out = tmp_path / "run"
    res = _launch(out, "--control", "t=120 pause; t=150 resume; t=700 return_home", "--restart-at", "500")
    info = _info(res)
    assert res.returncode == 0, info
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "returned_home", info
    assert s["control"]["sent"] == 3 and s["control"]["accepted"] == 3 and s["control"]["refused"] == 0, s["control"]
    # the restart: killed, resumed from a snapshot of about 500 s, and the exploration completed
    assert len(s["restarts"]) == 1 and 4900 <= s["restarts"][0]["snapshot_frames"] <= 5100, s["restarts"]
    resumed = (out / "firmware-resumed.log").read_text()
    assert "resumed from" in resumed and " seq_gaps=" in resumed, resumed[-800:]
    assert all(l["state"] == "visited" and l["classification_correct"] for l in s["landmarks"]), s["landmarks"]
    # home: within the lookout reach by the relational map, and truly so within its bound
    h = s["home"]
    assert h["state"] == "arrived" and h["dist_m"] <= 0.6, h
    assert h["true_dist_m"] <= h["dist_m"] + h["bound_m"], h
    # still from the pause to the resume
    still = [(x, y) for t, x, y in _truth(out) if 120.5 <= t <= 149.5]
    assert len(still) > 250
    assert max(math.dist(still[0], p) for p in still) < 0.01, "the robot moved while paused"


def test_stop_ends_stopped_with_the_reason(tmp_path):
    out = tmp_path / "run"
    res = _launch(out, "--control", "t=100 stop", port=7722)
    info = _info(res)
    assert res.returncode == 0, info
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "stopped", info
    assert s["control"]["stopped"] is True
    assert s["sim_time_s"] < 101, s["sim_time_s"]
    left = [l for l in s["landmarks"] if l["state"] != "visited"]
    assert left, "a stop at 100 s leaves landmarks to visit"
    for l in left:
        assert l["reason"], l  # every one says why
    assert any(l["reason"] == "still to visit when the operator stopped the run" for l in left), left


def test_estop_latched_until_reset(tmp_path):
    out = tmp_path / "run"
    res = _launch(out, "--control", "t=50 estop; t=60 resume; t=70 pause; t=80 reset; t=90 resume; t=200 stop",
                  port=7724)
    info = _info(res)
    assert res.returncode == 0, info
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "stopped", info
    # resume and pause during the estop refused; estop, reset, resume and stop taken
    assert s["control"]["accepted"] == 4 and s["control"]["refused"] == 2, s["control"]
    tr = _truth(out)
    held = [(x, y) for t, x, y in tr if 50.5 <= t <= 89.5]
    assert max(math.dist(held[0], p) for p in held) < 0.01, "the robot moved during the estop"
    after = [(x, y) for t, x, y in tr if 90.5 <= t <= 199]
    assert max(math.dist(after[0], p) for p in after) > 1.0, "the robot did not go on after reset and resume"


def test_bad_control_script_leaves_no_run(tmp_path):
    for script, words in (("t=10 fly", "unknown command"), ("t=20 pause; t=10 resume", "earlier"),
                          ("pause", "t=SECONDS"), ("t=5 search", "landmark id"), ("t=5 search 70000", "landmark id")):
        out = tmp_path / f"run{abs(hash(script))}"
        res = _launch(out, "--control", script, port=7726)
        assert res.returncode == 2, (script, _info(res))
        assert words in res.stderr, (script, res.stderr)
        assert not out.exists(), script


def _firmware_script(body: str, tmp_path: Path, port: int) -> subprocess.CompletedProcess:
    """Run `body` (Python, with FW, URL and TMP defined) inside a private network namespace."""
    prelude = (f"import subprocess, sys, time, pathlib\nFW = {str(FIRMWARE)!r}\n"
               f"URL = 'udpm://239.255.76.67:{port}?ttl=0'\nTMP = pathlib.Path({str(tmp_path)!r})\n")
    return subprocess.run([NETNS, "--", sys.executable, "-c", prelude + body], capture_output=True, text=True,
                          timeout=120, cwd=str(REPO / "tools"))


def test_snapshots_refused_whole(tmp_path):
    # a real snapshot: explore-firmware's own, written at its exit
    body = r'''
good = TMP / "good.bin"
p = subprocess.Popen([FW, "--lcm-url", URL, "--snapshot", str(good), "--quiet"])
time.sleep(0.5)
p.terminate(); p.wait()
data = good.read_bytes()
cases = {"truncated": data[:-1], "corrupt": data[:1000] + bytes([data[1000] ^ 1]) + data[1001:],
         "version": data[:4] + bytes([9]) + data[5:], "magic": b"XXXX" + data[4:]}
for name, blob in cases.items():
    f = TMP / (name + ".bin"); f.write_bytes(blob)
    r = subprocess.run([FW, "--lcm-url", URL, "--resume", str(f), "--max-frames", "1"], capture_output=True,
                       text=True, timeout=20)
    print("CASE", name, r.returncode, r.stderr.strip().replace("\n", " | "))
r = subprocess.run([FW, "--lcm-url", URL, "--resume", str(good), "--exit-after-idle", "0.3"], capture_output=True,
                   text=True, timeout=20)
print("CASE good", r.returncode, r.stdout.strip().splitlines()[0])
r = subprocess.run([FW, "--lcm-url", URL, "--resume", str(good), "--robot-radius-mm", "250", "--max-frames", "1"],
                   capture_output=True, text=True, timeout=20)
print("CASE settings", r.returncode, r.stderr.strip())
r = subprocess.run([FW, "--lcm-url", URL, "--resume", str(TMP / "none.bin")], capture_output=True, text=True,
                   timeout=20)
print("CASE missing", r.returncode, r.stderr.strip())
'''
    res = _firmware_script(body, tmp_path, 7728)
    assert res.returncode == 0, _info(res)
    cases = {line.split()[1]: line for line in res.stdout.splitlines() if line.startswith("CASE ")}
    want = {"truncated": "truncated", "corrupt": "corrupt (CRC mismatch)", "version": "another format version",
            "magic": "not a snapshot", "settings": "made with other settings", "missing": "cannot open"}
    for name, words in want.items():
        line = cases[name]
        assert line.split()[2] == "2", line
        assert words in line, line
        if name != "missing":
            assert "nothing was loaded" in line, line
    assert cases["good"].split()[2] == "0" and "resumed from" in cases["good"], cases["good"]


def test_explore_ctl_against_explore_firmware(tmp_path):
    body = r'''
fw = subprocess.Popen([FW, "--lcm-url", URL, "--quiet"])
time.sleep(0.4)
def ctl(*args):
    r = subprocess.run([sys.executable, "-m", "explore_tools.ctl", "--lcm-url", URL, *args], capture_output=True,
                       text=True, timeout=30)
    print("CTL", " ".join(args), "->", r.returncode, (r.stdout + r.stderr).strip().replace("\n", " | "))
ctl("pause")                      # before the first frame: refused
ctl("estop")
ctl("resume")                     # latched
ctl("status", "--json")
ctl("reset", "--source", "someone-else")
ctl("reset")
ctl("search", "0")
ctl("status")
fw.terminate(); fw.wait()
ctl("status", "--timeout", "0.5") # nobody there
'''
    res = _firmware_script(body, tmp_path, 7730)
    assert res.returncode == 0, _info(res)
    lines = [l for l in res.stdout.splitlines() if l.startswith("CTL ")]
    assert len(lines) == 9, res.stdout
    assert "-> 1" in lines[0] and "not in this state" in lines[0], lines[0]
    assert "-> 0" in lines[1] and "accepted" in lines[1], lines[1]
    assert "-> 1" in lines[2] and "estop is latched" in lines[2], lines[2]
    st = json.loads(lines[3].split("-> 0 ", 1)[1])
    assert st["estop"] is True and st["control_accepted"] == 1 and st["control_refused"] == 2, st
    assert "-> 1" in lines[4] and "not the firmware's control source" in lines[4], lines[4]
    assert "-> 0" in lines[5] and "accepted" in lines[5], lines[5]
    assert "-> 2" in lines[6] and "landmark id" in lines[6], lines[6]  # bad usage: never sent
    assert "-> 0" in lines[7] and "paused" in lines[7] and "estop" not in lines[7].split(";")[0], lines[7]
    assert "-> 2" in lines[8] and "no status" in lines[8], lines[8]


@pytest.mark.parametrize("family,gen_seed,at_s", [("rooms", 1002, 500), ("mixed", 1005, 750)])
def test_return_home_from_the_far_room(tmp_path, family, gen_seed, at_s):
    from explore_tools import worldgen
    world = tmp_path / f"{family}-{gen_seed}.json"
    res = subprocess.run([sys.executable, "-m", "explore_tools.worldgen", "--family", family, "--seed",
                          str(gen_seed), "--out", str(world), "--no-validate"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    out = tmp_path / "run"
    res = _launch(out, "--control", f"t={at_s} return_home", world=world, port=7732 + (gen_seed % 2) * 2)
    info = _info(res)
    assert res.returncode == 0, info
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "returned_home", info
    h = s["home"]
    assert h["state"] == "arrived" and h["true_dist_m"] <= 1.0, h
    assert h["true_dist_m"] <= h["dist_m"] + h["bound_m"], h
    # it was far from the start when sent home
    at = [math.dist((x, y), tuple(json.loads(world.read_text())["robot"]["start"][:2]))
          for t, x, y in _truth(out) if at_s - 0.5 <= t <= at_s + 0.5]
    assert at and at[0] > 4.0, at
    assert worldgen  # the generator the test used is the project's


def _states(run: Path):
    """(t s, state name) of every command of the run's log."""
    import lcm
    from explore_tools import lcmtypes as L
    names = {v: k for k, v in vars(L.motion_cmd_t).items() if k.startswith("STATE_")}
    out = []
    for ev in lcm.EventLog(str(run / "log.lcm"), "r"):
        if ev.channel == L.channels.CMD:
            m = L.motion_cmd_t.decode(ev.data)
            out.append((m.utime / 1e6, names.get(m.state)))
    return out


def test_estop_during_a_circuit(tmp_path):
    """The Figure 5 world's first circuit (round the room's walls) runs from about 9 s to 178 s:
    an estop at 100 s halts it where it is, the robot held through a reset until resume, and
    the circuit goes on from there."""
    out = tmp_path / "run"
    res = _launch(out, "--control", "t=100 estop; t=130 reset; t=140 resume; t=180 stop", port=7738)
    info = _info(res)
    assert res.returncode == 0, info
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "stopped" and s["control"]["accepted"] == 4, s["control"]
    st = dict(_states(out))
    assert st[99.9] == "STATE_CIRCUMNAVIGATE", st[99.9]
    assert all(st[round(100.0 + 0.1 * k, 1)] == "STATE_STOPPED" for k in range(400)), "not held until resume"
    assert st[140.1] == "STATE_CIRCUMNAVIGATE", st[140.1]  # the same circuit, on
    tr = _truth(out)
    held = [(x, y) for t, x, y in tr if 100.5 <= t <= 139.5]
    assert max(math.dist(held[0], p) for p in held) < 0.01, "the robot moved during the estop"
    moved = [(x, y) for t, x, y in tr if 140.5 <= t <= 179.5]
    assert math.dist(moved[0], moved[-1]) > 1.0, "the circuit did not go on"
