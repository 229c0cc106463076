"""Faults injected into whole runs of the world suite, with the sanitized builds.

Every fault class of hostsim's --fault, on every world of the suite, through the launcher (real
LCM, in a private network namespace), with the ASan+UBSan builds of explore-firmware and hostsim
(the ci-host-asan preset, build/host-asan): no crash, no sanitizer report, the fault injected;
either the exploration completes or its report says why not (every landmark not visited has its
reason); and misrecognition sets off the relational map's inconsistency detection.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
ASAN = Path(os.environ.get("EXPLORE_BUILD_ASAN", REPO / "build" / "host-asan"))
FIRMWARE = ASAN / "firmware" / "platform" / "host" / "explore-firmware"
HOSTSIM = ASAN / "hostsim" / "hostsim"
WORLDS = sorted((REPO / "hostsim" / "worlds").glob("*.json"))

#: The fault classes, each as hostsim --fault settings, and the injected count that must be > 0.
FAULTS = {
    "frames_dropped": (["frame_drop=0.05"], "frames_dropped"),
    "frames_duplicated_and_reordered": (["frame_duplicate=0.05", "frame_reorder=0.05"], "frames_reordered"),
    "frames_delayed": (["frame_delay=0.01", "frame_delay_ms=5"], "frames_delayed"),
    "sonar_dropout": (["sonar_dropout=0.1"], "beams_dropped"),
    "sonar_garbage_and_stuck": (["sonar_garbage=0.05", "sonar_stuck=2"], "beams_garbage"),
    "vision_miss": (["vision_miss=0.2"], "sightings_missed"),
    "vision_misrecognition": (["vision_misrecognition=0.02"], "sightings_misrecognised"),
    "odometry_bias": (["odom_bias_scale=0.03", "odom_bias_deg_per_m=2"], None),
    "odometry_slip": (["odom_slip=0.05", "odom_slip_frac=0.5"], "frames_slipped"),
    "kidnap": (["kidnap_at_s=200"], "kidnaps"),
}


def _run(world: Path, settings, out: Path, port: int) -> subprocess.CompletedProcess:
    cmd = [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
           "--world", str(world), "--seed", "1", "--max-sim-time", "2400", "--out", str(out),
           "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM),
           "--lcm-url", f"udpm://239.255.76.67:{port}?ttl=0"]
    for s in settings:
        cmd += ["--fault", s]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=900)


@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_fault_over_the_suite(fault, tmp_path):
    assert FIRMWARE.is_file() and HOSTSIM.is_file(), f"the sanitized builds are missing under {ASAN}"
    settings, counter = FAULTS[fault]
    jobs = [(w, tmp_path / w.stem, 7700 + 2 * i) for i, w in enumerate(WORLDS)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda j: _run(settings=settings, world=j[0], out=j[1], port=j[2]), jobs))
    rows = []
    for (world, out, _), res in zip(jobs, results):
        info = f"{world.stem} with {settings}:\nstdout:\n{res.stdout[-2500:]}\nstderr:\n{res.stderr[-2500:]}"
        assert res.returncode in (0, 1), info  # never a crash of the launcher itself
        logs = res.stderr + (out / "firmware.log").read_text(errors="replace")
        for marker in ("AddressSanitizer", "runtime error:", "LeakSanitizer"):
            assert marker not in logs, info
        s = json.loads((out / "summary.json").read_text())
        assert s["outcome"] in ("complete", "time_limit"), info  # not aborted: both programs lived
        assert s["peer"] == "answering", info
        injected = s["faults"]["injected"]
        if counter is not None:
            assert injected[counter] > 0, (injected, info)
        # complete or not, the report says why: every landmark left over has its reason
        for l in s["landmarks"]:
            if l["state"] != "visited":
                assert l["reason"], (l, info)
        if fault == "vision_misrecognition":
            assert s["faults"]["inconsistencies"] > 0, (s["faults"], info)
        visited = sum(1 for l in s["landmarks"] if l["state"] == "visited")
        correct = sum(1 for l in s["landmarks"] if l.get("classification_correct"))
        rows.append(f"{world.stem:14s} {s['outcome']:10s} visited {visited:2d}/{len(s['landmarks']):2d} "
                    f"correct {correct:2d}  inconsistencies {s['faults']['inconsistencies']}  problems "
                    f"{[p['kind'] for p in s['problems']]}")
    print(f"\n{fault} ({', '.join(settings)}):\n  " + "\n  ".join(rows))


def test_world_faults_block_and_fault_options_over_it(tmp_path):
    """A world's "faults" block injects its faults into every run of it; a --fault setting goes
    over the block's for its name alone, and the summary records what was in force."""
    assert FIRMWARE.is_file() and HOSTSIM.is_file(), f"the sanitized builds are missing under {ASAN}"
    world = json.loads((REPO / "hostsim" / "worlds" / "fig5_room.json").read_text(encoding="utf-8-sig"))
    world["faults"] = {"vision_miss": 0.2, "frame_drop": 0.05, "sonar_stuck": 1}
    path = tmp_path / "faulty.json"
    path.write_text(json.dumps(world))
    cmd_extra = ["frame_drop=0"]
    res = _run(world=path, settings=cmd_extra, out=tmp_path / "run", port=7790)
    info = f"stdout:\n{res.stdout[-2500:]}\nstderr:\n{res.stderr[-2500:]}"
    assert res.returncode in (0, 1), info
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    spec, injected = s["faults"]["spec"], s["faults"]["injected"]
    assert spec["vision_miss"] == 0.2 and spec["sonar_stuck"] == 1, spec
    assert spec["frame_drop"] == 0, spec          # the option over the block
    assert injected["sightings_missed"] > 0 and injected["beams_stuck"] > 0, injected
    assert injected["frames_dropped"] == 0, injected

    # a bad block is refused before the run, in one line naming the file and the block
    world["faults"] = {"frame_drop": 2}
    path.write_text(json.dumps(world))
    res = subprocess.run([str(HOSTSIM), "--world", str(path), "--out", str(tmp_path / "bad")],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2, res
    assert res.stderr.strip().splitlines()[-1].endswith("faulty.json: faults: frame_drop: 2 is not in 0..1"), res.stderr
