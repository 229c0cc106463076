"""explore-ctl: an operator's commands to a running explore-firmware, and its status.

    explore-ctl pause | resume | stop | explore | return_home | estop | reset
    explore-ctl search ID
    explore-ctl status [--follow] [--json]

A command goes out on the control channel (control_t) with the next sequence number after the
last one the firmware answered (read from its status first), and the firmware's answer comes
back in its status (explorer_status_t: control_seq, control_result): explore-ctl prints it and
exits 0 when the command was accepted, 1 when it was refused (with the reason), 2 on bad usage or
when no firmware answers on the LCM URL. The firmware takes commands from one source only
(explore-firmware --control-source, default explore-ctl): --source names this one.
"""
from __future__ import annotations

import argparse
import json
import os
import select
import sys
import time
from typing import Callable, Dict, List, Optional

COMMANDS = ("explore", "search", "pause", "resume", "stop", "return_home", "estop", "reset")
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"

RESULTS = {
    0: "no command yet",
    1: "accepted",
    2: "refused: not a command",
    3: "refused: estop is latched (only reset is taken)",
    4: "refused: not in this state (resume when not paused, reset without an estop, before the first frame)",
    5: "refused: the landmark id is out of range",
    6: "refused: its sequence number is not after the last command's",
    7: "refused: no home yet (the start is placed once a landmark has been seen)",
    8: "refused: malformed",
}


def _types():
    from explore_tools import lcmtypes
    return lcmtypes


def status_dict(s) -> Dict[str, object]:
    """The fields of an explorer_status_t an operator reads."""
    L = _types()
    states = {v: k[len("STATE_"):].lower() for k, v in vars(L.motion_cmd_t).items() if k.startswith("STATE_")}
    home = {v: k[len("HOME_"):].lower() for k, v in vars(L.explorer_status_t).items() if k.startswith("HOME_")}
    lms = s.landmarks[:s.landmark_count]
    return {
        "seq": s.seq, "state": states.get(s.state, s.state), "mode": {0: "explore", 1: "search", 2: "hold"}.get(s.mode),
        "search_target": s.search_target, "landmarks": s.landmark_count,
        "visited": sum(1 for l in lms if l.state == L.landmark_report_t.STATE_VISITED),
        "paused": bool(s.paused), "estop": bool(s.estop), "stopped": bool(s.stopped),
        "home": home.get(s.home_state, s.home_state), "home_landmark": s.home_id,
        "home_dist_m": None if s.home_dist_m < 0 else round(s.home_dist_m, 3),
        "home_bound_m": None if s.home_dist_m < 0 else round(s.home_bound_m, 3),
        "control_seq": s.control_seq, "control_result": RESULTS.get(s.control_result, s.control_result),
        "control_accepted": s.control_accepted, "control_refused": s.control_refused,
        "control_foreign": s.control_foreign, "control_malformed": s.control_malformed,
    }


def status_line(d: Dict[str, object]) -> str:
    hold = ", ".join(k for k in ("paused", "estop", "stopped") if d[k]) or "running"
    home = d["home"]
    if d["home_dist_m"] is not None:
        home = f"{home}, {d['home_dist_m']:.2f} m ± {d['home_bound_m']:.2f} m from the start"
    return (f"frame {d['seq']}: {d['state']} ({d['mode']}), {hold}; landmarks {d['visited']}/{d['landmarks']} "
            f"visited; home {home}; last command {d['control_seq']}: {d['control_result']}")


class Link:
    """An LCM handle with the firmware's status as it comes."""

    def __init__(self, url: str):
        import lcm
        L = _types()
        self.L = L
        self.lc = lcm.LCM(url)
        self.status = None
        self.count = 0
        self.lc.subscribe(L.channels.STATUS, self._on_status)

    def _on_status(self, channel: str, data: bytes) -> None:
        try:
            self.status = self.L.explorer_status_t.decode(data)
            self.count += 1
        except (ValueError, IOError):
            pass

    def wait(self, until: Callable[[], bool], timeout_s: float) -> bool:
        end = time.monotonic() + timeout_s
        while not until():
            left = end - time.monotonic()
            if left <= 0:
                return False
            r, _, _ = select.select([self.lc.fileno()], [], [], min(left, 0.1))
            if r:
                self.lc.handle()
        return True


def send(link: Link, cmd: str, arg: int, source: str, timeout_s: float) -> int:
    L = link.L
    if not link.wait(lambda: link.status is not None, timeout_s):
        print(f"explore-ctl: no status from explore-firmware on {L.channels.STATUS} within {timeout_s:g} s: "
              "is it running, on this LCM URL?", file=sys.stderr)
        return 2
    before = link.status
    seq = (int(before.control_seq) + 1) & 0xFFFFFFFF
    c = L.explore.control_t()
    c.utime = int(time.time() * 1e6)
    c.seq = seq
    c.source = source
    c.cmd = getattr(L.explore.control_t, "CMD_" + cmd.upper())
    c.arg = arg
    link.lc.publish(L.channels.CONTROL, c.encode())

    def answered() -> bool:
        s = link.status
        return s is not None and (s.control_seq == seq or s.control_foreign > before.control_foreign or
                                  s.control_malformed > before.control_malformed)
    if not link.wait(answered, timeout_s):
        print(f"explore-ctl: {cmd} (seq {seq}): no answer within {timeout_s:g} s", file=sys.stderr)
        return 2
    s = link.status
    if s.control_seq != seq:
        why = ("its source '" + source + "' is not the firmware's control source (explore-firmware "
               "--control-source)") if s.control_foreign > before.control_foreign else "malformed"
        print(f"explore-ctl: {cmd} (seq {seq}) refused: {why}")
        return 1
    text = RESULTS.get(s.control_result, f"result {s.control_result}")
    print(f"explore-ctl: {cmd}{' ' + str(arg) if cmd == 'search' else ''} (seq {seq}): {text}")
    return 0 if s.control_result == 1 else 1


def show_status(link: Link, follow: bool, as_json: bool, timeout_s: float) -> int:
    if not link.wait(lambda: link.status is not None, timeout_s):
        print(f"explore-ctl: no status from explore-firmware within {timeout_s:g} s: is it running, on this "
              "LCM URL?", file=sys.stderr)
        return 2
    last: Optional[Dict[str, object]] = None
    try:
        while True:
            d = status_dict(link.status)
            key = {k: v for k, v in d.items() if k != "seq"}
            if last is None or key != last:
                print(json.dumps(d) if as_json else status_line(d), flush=True)
                last = key
            if not follow:
                return 0
            n = link.count
            link.wait(lambda: link.count != n, 3600.0)
    except KeyboardInterrupt:
        return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="explore-ctl", description=__doc__.split("\n\n")[0],
                                 epilog="Commands: explore, search ID, pause, resume, stop, return_home, estop, "
                                        "reset; status [--follow] [--json]. Exit status: 0 accepted, 1 refused, "
                                        "2 bad usage or no firmware.")
    ap.add_argument("command", choices=[*COMMANDS, "status"])
    ap.add_argument("id", nargs="?", type=int, help="search: the landmark id (1..65535)")
    ap.add_argument("--lcm-url", default=os.environ.get("EXPLORE_LCM_URL", DEFAULT_URL),
                    help=f"LCM URL of the run (default $EXPLORE_LCM_URL or {DEFAULT_URL})")
    ap.add_argument("--source", default="explore-ctl", help="the source the command carries (default explore-ctl)")
    ap.add_argument("--timeout", type=float, default=3.0, help="seconds to wait for the firmware (default 3)")
    ap.add_argument("--follow", action="store_true", help="status: print every change until Ctrl-C")
    ap.add_argument("--json", action="store_true", help="status: one JSON object a line")
    a = ap.parse_args(argv)
    if a.command == "search":
        if a.id is None or not 1 <= a.id <= 65535:
            ap.error("search needs a landmark id in 1..65535")
    elif a.id is not None:
        ap.error(f"{a.command} takes no id")
    if a.command != "status" and (a.follow or a.json):
        ap.error("--follow and --json are for status")
    try:
        link = Link(a.lcm_url)
    except Exception as e:  # LcmTypesNotBuilt (its message says what to build), or LCM itself
        print(f"explore-ctl: {e}", file=sys.stderr)
        return 2
    if a.command == "status":
        return show_status(link, a.follow, a.json, a.timeout)
    return send(link, a.command, a.id or 0, a.source, a.timeout)


if __name__ == "__main__":
    sys.exit(main())
