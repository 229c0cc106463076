"""Launcher of a run: the firmware host process and a frame source in lockstep over LCM.

Starts, in this order, ``lcm-logger`` (the run's log of every channel), ``explore-firmware``
(the core on LCM) and the frame source, waits for the source to finish, then stops the
firmware and the logger, reads the log back and leaves in the run directory:

    log.lcm          every LCM message of the run (lcm-logplayer, lcm-spy, lcm.EventLog)
    firmware.log     the firmware process' output, with its closing statistics line
    framesource.json what the frame source sent and got back
    summary.json     the run's summary (format explore-loop/1)
    loop.png         round-trip time of every frame

``tools/explore`` runs this inside a private network namespace (``tools/netns-run``).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import List, Optional

from explore_tools import loopreport

REPO = Path(__file__).resolve().parents[2]
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


def _stop(proc: subprocess.Popen, sig: int, what: str, timeout_s: float = 5.0) -> int:
    """Send ``sig`` to ``proc`` and wait; kill it if it does not end within ``timeout_s``."""
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            print(f"explore: {what} did not stop on signal {sig}; killing it", file=sys.stderr)
            proc.kill()
            proc.wait()
    return proc.returncode


def _default_out(seed: int) -> Path:
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    return REPO / "runs" / f"{stamp}-loop-seed{seed}"


def run(firmware: Path, out: Path, frames: int, seed: int, url: str, bad_packets: int) -> int:
    """Run one lockstep loop into ``out``; return 0 when every frame was answered."""
    out.mkdir(parents=True, exist_ok=False)
    env = dict(os.environ, LCM_DEFAULT_URL=url)
    venv_bin = Path(sys.executable).parent
    logger = subprocess.Popen([str(venv_bin / "lcm-logger"), "--quiet", "--lcm-url", url,
                               str(out / "log.lcm")], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    fw_log = open(out / "firmware.log", "w")
    fw = subprocess.Popen([str(firmware), "--lcm-url", url, "--mode", "hold"], env=env,
                          stdout=fw_log, stderr=subprocess.STDOUT)
    t0 = time.monotonic()
    try:
        source = subprocess.run(
            [sys.executable, "-m", "explore_tools.framesource", "--lcm-url", url,
             "--frames", str(frames), "--seed", str(seed), "--bad-packets", str(bad_packets),
             "--wait-firmware", "5", "--expect-stop", "--json", str(out / "framesource.json")],
            env=env, timeout=max(60.0, frames * 0.05))
    finally:
        wall_s = time.monotonic() - t0
        fw_rc = _stop(fw, signal.SIGTERM, "explore-firmware")
        time.sleep(0.2)  # let the logger write the last messages
        _stop(logger, signal.SIGINT, "lcm-logger")
        fw_log.close()
    rep = loopreport.read_loop(out / "log.lcm")
    loopreport.draw(rep, out / "loop.png")
    fw_stats = [ln for ln in (out / "firmware.log").read_text().splitlines() if ln.strip()]
    try:
        src = json.loads((out / "framesource.json").read_text())
    except (OSError, ValueError):
        src = {}
    summary = {
        "format": "explore-loop/1",
        "seed": seed,
        "frames_requested": frames,
        "bad_packets_injected": bad_packets,
        "source": src,
        "log": rep.to_json(),
        "firmware_exit_status": fw_rc,
        "firmware_last_line": fw_stats[-1] if fw_stats else "",
        "wall_time_s": round(wall_s, 3),
        "lcm_url": url,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    ok = source.returncode == 0 and fw_rc == 0 and not rep.unanswered
    print()
    print(f"run directory     {out}")
    print(f"frames            {rep.frames} sent, {rep.answered} answered in the log, "
          f"{len(rep.unanswered)} unanswered")
    if rep.rtt_us:
        print(f"round trip        p50 {rep.rtt_us_p50:.0f} µs, p99 {rep.rtt_us_p99:.0f} µs, "
              f"max {rep.rtt_us_max:.0f} µs")
    print(f"rate              {rep.frames_per_s:.0f} frames/s in lockstep "
          f"({rep.frames_per_s / 10.0:.0f}× real time at 10 Hz)")
    print(f"bad packets       {bad_packets} injected; firmware: {summary['firmware_last_line']}")
    print(f"outcome           {'every frame answered' if ok else 'FAILED'}")
    print(f"picture           {out / 'loop.png'}")
    return 0 if ok else 1


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="tools/explore",
        description="Run the exploration core in lockstep with a frame source over LCM and "
                    "leave log, summary and picture in a run directory.")
    ap.add_argument("--firmware", type=Path,
                    default=REPO / "build/host-release/firmware/platform/host/explore-firmware",
                    help="the explore-firmware binary (default: the host-release build)")
    ap.add_argument("--out", type=Path, help="run directory to create (default: a new one under runs/)")
    ap.add_argument("--frames", type=int, default=3000, help="frames to send (default 3000)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the frame source (default 1)")
    ap.add_argument("--bad-packets", type=int, default=4,
                    help="malformed packets to inject among the frames (default 4)")
    ap.add_argument("--lcm-url", default=os.environ.get("EXPLORE_LCM_URL", DEFAULT_URL),
                    help=f"LCM URL (default {DEFAULT_URL})")
    args = ap.parse_args(argv)
    if args.frames < 1:
        ap.error("--frames must be at least 1")
    if not args.firmware.is_file():
        ap.error(f"no firmware binary at {args.firmware}; build it with "
                 "'cmake --preset host-release && cmake --build --preset host-release'")
    out = args.out or _default_out(args.seed)
    if out.exists():
        ap.error(f"run directory {out} exists already; give another --out")
    return run(args.firmware, out, args.frames, args.seed, args.lcm_url, args.bad_packets)


if __name__ == "__main__":
    sys.exit(main())
