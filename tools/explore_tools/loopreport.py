"""Round-trip report of a lockstep LCM run: pair every sensor frame with its command.

Reads the LCM log of a run directory (written by ``lcm-logger``), matches each
``EXPLORE_SENSOR`` frame with the ``EXPLORE_CMD`` command that echoes its sequence number,
and reports how many were answered and how long the answers took, as the logger saw them.
Draws the round-trip times as a picture.

    python -m explore_tools.loopreport RUN_DIR [--png FILE]
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import lcm

from explore_tools import lcmtypes

#: The channel constants of this module (SENSOR_CHANNEL, CMD_CHANNEL) → their lcmtypes.channels
#: names: read from the generated types on first use (PEP 562 __getattr__ below), so that
#: importing the module and ``--help`` need no build.
_CHANNEL_CONSTANTS: Dict[str, str] = {"SENSOR_CHANNEL": "SENSOR", "CMD_CHANNEL": "CMD"}


def __getattr__(name: str) -> str:
    if name in _CHANNEL_CONSTANTS:
        value = globals()[name] = getattr(lcmtypes.channels, _CHANNEL_CONSTANTS[name])
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass
class LoopReport:
    """What one lockstep run did, from its log."""

    frames: int = 0
    commands: int = 0
    answered: int = 0
    unanswered: List[int] = field(default_factory=list)
    undecodable: int = 0
    rtt_us_p50: Optional[float] = None
    rtt_us_p99: Optional[float] = None
    rtt_us_max: Optional[float] = None
    duration_s: float = 0.0
    frames_per_s: float = 0.0
    rtt_us: List[int] = field(default_factory=list, repr=False)

    def to_json(self) -> Dict[str, object]:
        d = asdict(self)
        d.pop("rtt_us")
        d["unanswered"] = self.unanswered[:100]
        return d


def read_loop(log_path: Path, sensor_channel: Optional[str] = None,
              cmd_channel: Optional[str] = None) -> LoopReport:
    """Pair frames and commands of the LCM log at ``log_path`` by sequence number (on the
    project's sensor and command channels unless others are given)."""
    if sensor_channel is None:
        sensor_channel = lcmtypes.channels.SENSOR
    if cmd_channel is None:
        cmd_channel = lcmtypes.channels.CMD
    frame_t = lcmtypes.explore.sensor_frame_t
    cmd_t = lcmtypes.explore.motion_cmd_t
    sent: Dict[int, int] = {}
    answered: Dict[int, int] = {}
    rep = LoopReport()
    first = last = None
    for ev in lcm.EventLog(str(log_path), "r"):
        if ev.channel not in (sensor_channel, cmd_channel):
            continue
        first = ev.timestamp if first is None else first
        last = ev.timestamp
        try:
            if ev.channel == sensor_channel:
                msg = frame_t.decode(ev.data)
                rep.frames += 1
                sent.setdefault(msg.seq, ev.timestamp)
            else:
                msg = cmd_t.decode(ev.data)
                rep.commands += 1
                answered.setdefault(msg.seq, ev.timestamp)
        except Exception:  # a malformed packet on the bus: count it, keep reading
            rep.undecodable += 1
    for seq, t_sent in sent.items():
        t_ans = answered.get(seq)
        if t_ans is None:
            rep.unanswered.append(seq)
        else:
            rep.rtt_us.append(max(0, t_ans - t_sent))
    rep.unanswered.sort()
    rep.answered = len(rep.rtt_us)
    if rep.rtt_us:
        s = sorted(rep.rtt_us)
        rep.rtt_us_p50 = float(s[len(s) // 2])
        rep.rtt_us_p99 = float(s[min(len(s) - 1, (len(s) * 99) // 100)])
        rep.rtt_us_max = float(s[-1])
    if first is not None and last is not None and last > first:
        rep.duration_s = (last - first) / 1e6
        rep.frames_per_s = rep.frames / rep.duration_s
    return rep


def draw(rep: LoopReport, png: Path) -> None:
    """Round-trip time per frame and its histogram, as a PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    a.plot(range(len(rep.rtt_us)), rep.rtt_us, lw=0.6, color="tab:blue")
    a.set_xlabel("frame")
    a.set_ylabel("frame → command round trip (µs)")
    a.set_title(f"{rep.answered}/{rep.frames} frames answered")
    b.hist(rep.rtt_us, bins=60, color="tab:blue")
    b.set_xlabel("round trip (µs)")
    b.set_ylabel("frames")
    b.set_title(f"p50 {rep.rtt_us_p50:.0f} µs, p99 {rep.rtt_us_p99:.0f} µs, "
                f"{rep.frames_per_s:.0f} frames/s" if rep.rtt_us else "no answers")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path, help="run directory holding log.lcm")
    ap.add_argument("--png", type=Path, help="picture to write (default RUN_DIR/loop.png)")
    ap.add_argument("--json", action="store_true", help="print the report as JSON")
    args = ap.parse_args(argv)
    log = args.run_dir / "log.lcm"
    if not log.is_file():
        print(f"loopreport: no LCM log at {log}", file=sys.stderr)
        return 2
    try:
        rep = read_loop(log)
    except lcmtypes.LcmTypesNotBuilt as e:  # its message says how to build them
        print(f"loopreport: {e}", file=sys.stderr)
        return 2
    png = args.png or args.run_dir / "loop.png"
    draw(rep, png)
    if args.json:
        print(json.dumps(rep.to_json(), indent=2))
    else:
        print(f"{rep.answered}/{rep.frames} frames answered, p50 {rep.rtt_us_p50} µs, picture {png}")
    return 0 if not rep.unanswered else 1


if __name__ == "__main__":
    sys.exit(main())
