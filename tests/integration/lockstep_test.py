#!/usr/bin/env python3
"""Integration test: the real explore-firmware and the real Python frame source, two
processes talking over real LCM multicast, in lockstep (docs/DESIGN.md#lockstep-and-its-timeout).

The test first moves itself into a private network namespace (``unshare -n``; ``lo`` up, the
route 224.0.0.0/4 via ``lo``) so that no packet can leave the machine, and checks that
nothing but ``lo`` exists there before it sends anything. If the namespace cannot be made the
test FAILS — it never falls back to the host's network.

Then it starts ``explore-firmware``, waits for its ready line, runs
``python -m explore_tools.framesource`` with good frames and a few malformed packets, and
asserts that:
  - every frame, and every bad packet whose seq is readable, was answered with a stop;
  - the firmware counted every bad packet, by reason, in its exit line AND in the
    explorer_status_t it publishes at exit;
  - both processes exit 0 (the firmware on SIGTERM).

    lockstep_test.py --firmware BIN --types-python DIR --tools DIR [--frames N] [--bad-packets K]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, NoReturn

URL = "udpm://239.255.76.67:7667?ttl=0"
NETNS_FLAG = "EXPLORE_LOCKSTEP_IN_NETNS"


def fail(msg: str) -> NoReturn:
    print(f"lockstep_test: FAIL: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def enter_private_netns() -> None:
    """Re-run this script inside a fresh network namespace, or fail."""
    if os.environ.get(NETNS_FLAG) == "1":
        return
    unshare = shutil.which("unshare")
    ip = shutil.which("ip")
    if unshare is None or ip is None:
        fail("needs 'unshare' (util-linux) and 'ip' (iproute2) to make a private network "
             "namespace; install them (tools/bootstrap does)")
    probe = subprocess.run([unshare, "-n", "true"], capture_output=True, text=True)
    if probe.returncode != 0:
        fail("cannot create a private network namespace with 'unshare -n' "
             f"({probe.stderr.strip() or 'exit ' + str(probe.returncode)}). This test must run "
             "as root (or with CAP_SYS_ADMIN, e.g. a container started with --privileged); it "
             "refuses to send multicast on the host's network.")
    env = dict(os.environ, **{NETNS_FLAG: "1"})
    setup = 'set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; exec "$@"'
    cmd = [unshare, "-n", "--", "bash", "-c", setup, "netns", sys.executable,
           os.path.abspath(__file__), *sys.argv[1:]]
    sys.stdout.flush()
    os.execvpe(unshare, cmd, env)


def check_isolated() -> None:
    """Only loopback may exist, and it must carry the multicast route."""
    # Ask netlink (ip), not /sys/class/net: sysfs shows the namespace it was mounted in.
    out = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True).stdout
    links = sorted(line.split(":")[1].strip().split("@")[0] for line in out.splitlines()
                   if line.strip())
    if links != ["lo"]:
        fail(f"not in a private network namespace (interfaces: {links}); refusing to send")
    routes = subprocess.run(["ip", "route", "show", "table", "all"], capture_output=True,
                            text=True).stdout
    if "224.0.0.0/4 dev lo" not in routes:
        fail(f"no multicast route via lo in the namespace:\n{routes}")


def wait_for_line(proc: subprocess.Popen, pattern: str, timeout_s: float) -> str:
    """Read proc's stdout until a line matches (the line), or fail."""
    deadline = time.monotonic() + timeout_s
    assert proc.stdout is not None
    buf = ""
    while time.monotonic() < deadline:
        r, _, _ = select.select([proc.stdout], [], [], 0.05)
        if r:
            chunk = os.read(proc.stdout.fileno(), 4096).decode("utf-8", "replace")
            if chunk == "":
                break
            buf += chunk
            for line in buf.splitlines():
                if re.search(pattern, line):
                    return line
        elif proc.poll() is not None:
            break
    fail(f"explore-firmware printed no line matching {pattern!r} within {timeout_s} s "
         f"(exit code {proc.poll()}); output so far:\n{buf}")


def parse_stats(line: str) -> Dict[str, str]:
    return dict(kv.split("=", 1) for kv in line.split() if "=" in kv)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--firmware", required=True, type=Path)
    ap.add_argument("--types-python", required=True, type=Path,
                    help="the generated Python LCM types (build/<preset>/lcm_types/python)")
    ap.add_argument("--tools", required=True, type=Path, help="the repo's tools/ directory")
    ap.add_argument("--frames", type=int, default=2000)
    ap.add_argument("--bad-packets", type=int, default=6)
    ap.add_argument("--timeout-ms", type=int, default=1000)
    args = ap.parse_args()

    if not args.firmware.is_file():
        fail(f"no firmware binary at {args.firmware}")
    if not (args.types_python / "explore" / "__init__.py").is_file():
        fail(f"no generated Python LCM types in {args.types_python}; build first")

    enter_private_netns()
    check_isolated()

    env = dict(os.environ)
    env["EXPLORE_TYPES_PYTHON"] = str(args.types_python)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(args.tools), env["PYTHONPATH"]] if env.get("PYTHONPATH") else [str(args.tools)])
    env.pop("LCM_DEFAULT_URL", None)
    sys.path.insert(0, str(args.tools))
    os.environ["EXPLORE_TYPES_PYTHON"] = str(args.types_python)
    import lcm  # noqa: E402  (the venv's lcm wheel)
    from explore_tools import lcmtypes  # noqa: E402

    work = Path(tempfile.mkdtemp(prefix="explore-lockstep-"))
    fw_err = open(work / "firmware.stderr", "w+")
    fw = subprocess.Popen([str(args.firmware), "--lcm-url", URL, "--mode", "hold", "--status-every", "100"],
                          stdout=subprocess.PIPE, stderr=fw_err, env=env)
    try:
        ready = wait_for_line(fw, r"^explore-firmware: ready ", 10.0)
        print(ready, flush=True)

        # Our own listener for the firmware's final status message.
        lc = lcm.LCM(URL)
        statuses: List[object] = []
        lc.subscribe(lcmtypes.channels.STATUS,
                     lambda ch, data: statuses.append(lcmtypes.explorer_status_t.decode(data)))

        report_path = work / "framesource.json"
        fs = subprocess.run(
            [sys.executable, "-m", "explore_tools.framesource", "--lcm-url", URL,
             "--frames", str(args.frames), "--bad-packets", str(args.bad_packets),
             "--timeout-ms", str(args.timeout_ms), "--expect-stop", "--json", str(report_path)],
            env=env, capture_output=True, text=True, timeout=300)
        sys.stdout.write(fs.stdout)
        sys.stderr.write(fs.stderr)

        fw.send_signal(signal.SIGTERM)
        exit_line = wait_for_line(fw, r"^explore-firmware: exit ", 10.0)
        fw_rc = fw.wait(timeout=10)
        print(exit_line, flush=True)
        deadline = time.monotonic() + 2.0
        while time.monotonic() < deadline:
            lc.handle_timeout(100)
            # The firmware publishes one last status at exit, with the final counters.
            if statuses and statuses[-1].frames == args.frames and \
                    statuses[-1].packets_rejected == args.bad_packets:
                break
    finally:
        if fw.poll() is None:
            fw.kill()
            fw.wait()
        fw_err.seek(0)
        err_text = fw_err.read()
        fw_err.close()
    if err_text:
        sys.stderr.write(err_text)

    problems: List[str] = []
    if fs.returncode != 0:
        problems.append(f"framesource exited {fs.returncode}")
    if fw_rc != 0:
        problems.append(f"explore-firmware exited {fw_rc} on SIGTERM")
    rep = json.loads(report_path.read_text()) if report_path.is_file() else {}
    if not rep:
        problems.append("framesource wrote no report")
    else:
        if rep["frames_sent"] != args.frames or rep["answered"] != args.frames:
            problems.append(f"{rep['answered']} of {rep['frames_sent']} frames answered "
                            f"(wanted {args.frames}); missed {rep['missed_seqs'][:10]}")
        if rep["non_stop"] != 0:
            problems.append(f"{rep['non_stop']} answers were not a stop")
        if rep["bad_packets_sent"] != args.bad_packets:
            problems.append(f"framesource sent {rep['bad_packets_sent']} bad packets")

    stats = parse_stats(exit_line)
    if stats.get("reason") != "signal":
        problems.append(f"firmware exit reason {stats.get('reason')!r}, wanted 'signal'")
    # What the firmware must have counted, from what the frame source sent.
    from explore_tools.framesource import BAD_KIND_REASON, BAD_KINDS_ANSWERED  # noqa: E402
    want: Dict[str, int] = {}
    answered_bad = 0
    for kind, n in rep.get("bad_by_kind", {}).items():
        want[BAD_KIND_REASON[kind]] = want.get(BAD_KIND_REASON[kind], 0) + n
        answered_bad += n if kind in BAD_KINDS_ANSWERED else 0
    expect = {"frames": args.frames, "rejected": args.bad_packets, "core_rejected": 0,
              "packets": args.frames + args.bad_packets,
              "commands": args.frames + answered_bad, "publish_errors": 0}
    for name in lcmtypes.REJECT_NAMES.values():
        if name != "none":
            expect[f"rejected_{name}"] = want.get(name, 0)
    for key, value in expect.items():
        if stats.get(key) != str(value):
            problems.append(f"firmware exit line {key}={stats.get(key)}, wanted {value}")
    if rep and rep.get("bad_answered") != answered_bad:
        problems.append(f"{rep.get('bad_answered')} bad packets answered, wanted {answered_bad}")

    if not statuses:
        problems.append("no explorer_status_t received from the firmware")
    else:
        s = statuses[-1]
        if s.packets_rejected != args.bad_packets or s.frames != args.frames:
            problems.append(f"last status: packets_rejected={s.packets_rejected} "
                            f"frames={s.frames}, wanted {args.bad_packets} and {args.frames}")
        for code, name in lcmtypes.REJECT_NAMES.items():
            if name != "none" and s.packets_rejected_by_reason[code] != want.get(name, 0):
                problems.append(f"status packets_rejected_by_reason[{name}]="
                                f"{s.packets_rejected_by_reason[code]}, wanted {want.get(name, 0)}")

    if problems:
        for p in problems:
            print(f"lockstep_test: FAIL: {p}", file=sys.stderr)
        return 1
    shutil.rmtree(work, ignore_errors=True)
    print(f"lockstep_test: PASS ({args.frames} frames + {args.bad_packets} bad packets, "
          f"{rep['frames_per_s']:.0f} frames/s in lockstep over udpm)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
