"""Replay a recorded run's sensor frames into the firmware and compare its commands.

    python -m explore_tools.replay RUN_DIR [--firmware BIN] [--lcm-url URL] [--timeout S]

Reads RUN_DIR/log.lcm: the EXPLORE_SENSOR frames (in log order) and the EXPLORE_CMD commands
(for each seq, the first one recorded). Starts explore-firmware in the run's mode (summary.json's
mode / search_target), waits for its ready line, then publishes each frame in lockstep and waits
for the command with its seq. The exploration core is deterministic, so each answer must equal
the recorded one exactly in seq, v_m_s, omega_rad_s and state. Prints the first difference
(seq, field, recorded vs replayed) and how many frames differed, or
"N frames replayed, all commands identical".

Runs inside a private network namespace: unless EXPLORE_IN_NETNS=1 it re-executes itself through
tools/netns-run. Exit status: 0 all identical, 1 a difference, a missing answer or a firmware
failure, 2 bad usage (no such run, no frames in the log).
"""
from __future__ import annotations

import argparse
import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

REPO = Path(__file__).resolve().parents[2]
NETNS_RUN = REPO / "tools" / "netns-run"
DEFAULT_FIRMWARE = Path(os.environ.get(
    "EXPLORE_FIRMWARE", REPO / "build" / "host" / "firmware" / "platform" / "host" / "explore-firmware"))
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
FIELDS = ("seq", "v_m_s", "omega_rad_s", "state")   #: compared, exactly, in this order
READY_LINE = "explore-firmware: ready"


class UsageError(Exception):
    """Bad usage: exit 2."""


@dataclass
class Recording:
    frames: List[Tuple[int, bytes]]            # (seq, encoded frame), log order
    commands: Dict[int, object]                # seq → first recorded motion_cmd_t
    mode: str = "explore"
    search_target: Optional[int] = None
    odometry_bounds: Optional[Dict[str, int]] = None   # what the run's firmware was given


@dataclass
class Difference:
    index: int        # frame index in log order (0-based)
    seq: int
    field: str        # a FIELDS name, or "missing" (no answer) / "unrecorded" (none recorded)
    recorded: object
    replayed: object


@dataclass
class Result:
    replayed: int = 0
    differences: List[Difference] = field(default_factory=list)
    unrecorded: int = 0        # frames with no recorded command to compare with


def load_recording(run_dir: Path) -> Recording:
    """The frames and commands of RUN_DIR/log.lcm and the mode of RUN_DIR/summary.json."""
    import lcm
    from explore_tools import lcmtypes

    log_path = run_dir / "log.lcm"
    if not log_path.is_file():
        raise UsageError(f"no log.lcm in {run_dir}")
    mode, target, bounds = "explore", None, None
    summary_path = run_dir / "summary.json"
    if summary_path.is_file():
        try:
            summary = json.loads(summary_path.read_text())
        except (OSError, ValueError) as e:
            raise UsageError(f"{summary_path}: not readable JSON ({e})") from e
        mode = summary.get("mode") or "explore"
        target = summary.get("search_target")
        bounds = summary.get("odometry_bounds")
    frames: List[Tuple[int, bytes]] = []
    commands: Dict[int, object] = {}
    sensor_channel, cmd_channel = lcmtypes.channels.SENSOR, lcmtypes.channels.CMD
    for ev in lcm.EventLog(str(log_path), "r"):
        if ev.channel == sensor_channel:
            try:
                frames.append((lcmtypes.sensor_frame_t.decode(ev.data).seq, bytes(ev.data)))
            except Exception:   # a bad packet recorded on the channel: replay it anyway
                frames.append((-1, bytes(ev.data)))
        elif ev.channel == cmd_channel:
            try:
                cmd = lcmtypes.motion_cmd_t.decode(ev.data)
            except Exception:
                continue
            commands.setdefault(cmd.seq, cmd)
    if not frames:
        raise UsageError(f"{log_path}: no {sensor_channel} frames recorded")
    return Recording(frames, commands, mode, target, bounds)


def firmware_args(rec: Recording) -> List[str]:
    from explore_tools import odombounds
    extra = odombounds.firmware_args(rec.odometry_bounds) if rec.odometry_bounds else []
    if rec.search_target is not None:
        return ["--mode", "search", "--search", str(rec.search_target), *extra]
    return ["--mode", rec.mode, *extra]


class Firmware:
    """explore-firmware as a child process, its output collected by a thread."""

    def __init__(self, binary: Path, url: str, extra: List[str]):
        self.proc = subprocess.Popen([str(binary), "--lcm-url", url, *extra],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.lines: "queue.Queue[Optional[str]]" = queue.Queue()
        self.output: List[str] = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.output.append(line.rstrip("\n"))
            self.lines.put(line)
        self.lines.put(None)

    def wait_ready(self, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise RuntimeError(f"explore-firmware did not print {READY_LINE!r} within {timeout_s} s")
            try:
                line = self.lines.get(timeout=left)
            except queue.Empty:
                continue
            if line is None:
                raise RuntimeError(f"explore-firmware exited at start (status {self.proc.wait()}): "
                                   + " | ".join(self.output[-5:]))
            if READY_LINE in line:
                return

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def replay(rec: Recording, firmware: Path, url: str, timeout_s: float,
           ready_timeout_s: float = 10.0, progress=None) -> Result:
    """Publish every recorded frame in lockstep and compare each answer with the recording."""
    import lcm
    from explore_tools import lcmtypes

    lc = lcm.LCM(url)
    answers: Dict[int, object] = {}
    waiting: List[Optional[int]] = [None]

    def on_cmd(channel: str, data: bytes) -> None:
        try:
            msg = lcmtypes.motion_cmd_t.decode(data)
        except Exception:
            return
        if msg.seq == waiting[0] and msg.seq not in answers:
            answers[msg.seq] = msg

    sub = lc.subscribe(lcmtypes.channels.CMD, on_cmd)
    fw = Firmware(firmware, url, firmware_args(rec))
    result = Result()
    try:
        fw.wait_ready(ready_timeout_s)
        for i, (seq, data) in enumerate(rec.frames):
            answers.clear()
            waiting[0] = seq
            lc.publish(lcmtypes.channels.SENSOR, data)
            deadline = time.monotonic() + timeout_s
            while seq not in answers:
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                lc.handle_timeout(max(1, int(left * 1000)))
            result.replayed += 1
            got = answers.get(seq)
            want = rec.commands.get(seq)
            if got is None:
                result.differences.append(Difference(i, seq, "missing", want, None))
            elif want is None:
                result.unrecorded += 1
            else:
                for name in FIELDS:
                    a, b = getattr(want, name), getattr(got, name)
                    if a != b:
                        result.differences.append(Difference(i, seq, name, a, b))
                        break
            if progress and (i + 1) % 500 == 0:
                progress(f"replay: [{i + 1}/{len(rec.frames)}] frames")
    finally:
        fw.stop()
        lc.unsubscribe(sub)
    return result


def describe(d: Difference) -> str:
    if d.field == "missing":
        return f"seq {d.seq} (frame {d.index + 1}): no command replayed within the timeout"
    return (f"seq {d.seq} (frame {d.index + 1}): {d.field} recorded {d.recorded!r} "
            f"vs replayed {d.replayed!r}")


def _reexec_in_netns(argv: List[str]) -> int:
    env = dict(os.environ)
    tools = str(REPO / "tools")
    env["PYTHONPATH"] = tools + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    cmd = [str(NETNS_RUN), "--", sys.executable, "-m", "explore_tools.replay", *argv]
    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(cmd[0], cmd, env)
    return 1  # not reached


def main(argv: Optional[List[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(
        prog="python -m explore_tools.replay", description=__doc__.split("\n\n")[0],
        epilog="Exit status: 0 all commands identical, 1 a difference (or no answer), 2 bad usage.")
    ap.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run directory (log.lcm, summary.json)")
    ap.add_argument("--firmware", type=Path, default=DEFAULT_FIRMWARE,
                    help=f"the explore-firmware binary (default {DEFAULT_FIRMWARE})")
    ap.add_argument("--lcm-url", default=DEFAULT_URL, help=f"LCM provider (default {DEFAULT_URL})")
    ap.add_argument("--timeout", type=float, default=2.0, metavar="S",
                    help="seconds to wait for each command (default 2)")
    args = ap.parse_args(argv)
    if not (args.run_dir / "log.lcm").is_file():
        print(f"replay: no log.lcm in {args.run_dir}", file=sys.stderr)
        return 2
    if not args.firmware.is_file():
        print(f"replay: no firmware binary at {args.firmware}", file=sys.stderr)
        return 2
    if os.environ.get("EXPLORE_IN_NETNS") != "1":
        return _reexec_in_netns(argv)
    try:
        rec = load_recording(args.run_dir)
    except UsageError as e:
        print(f"replay: {e}", file=sys.stderr)
        return 2
    print(f"replay: {len(rec.frames)} frames, {len(rec.commands)} recorded commands, "
          f"firmware {' '.join(firmware_args(rec))}", file=sys.stderr)
    try:
        result = replay(rec, args.firmware, args.lcm_url, args.timeout,
                        progress=lambda s: print(s, file=sys.stderr, flush=True))
    except RuntimeError as e:
        print(f"replay: {e}", file=sys.stderr)
        return 1
    if result.differences:
        first = result.differences[0]
        missing = sum(1 for d in result.differences if d.field == "missing")
        print(f"replay: first difference at {describe(first)}")
        print(f"replay: {result.replayed} frames replayed, {len(result.differences)} differed"
              + (f" ({missing} without an answer)" if missing else ""))
        return 1
    extra = f" ({result.unrecorded} had no recorded command)" if result.unrecorded else ""
    print(f"{result.replayed} frames replayed, all commands identical{extra}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
