#!/usr/bin/env python3
"""Integration tests of the serial link on the host: explore-controller (the controller
firmware, firmware/app, on this host) ⇄ explore-link ⇄ LCM, as real processes (docs/LINK.md).

    link_test.py CASE --link BIN --controller BIN --firmware BIN --hostsim BIN --worlds DIR
                 --types-python DIR --tools DIR

Cases:
  options   explore-link takes the explorer's options exactly as explore-firmware does (the
            same spellings, ranges and messages: every case of firmware_options_test.py that
            is an explorer option, with explore-link's prefix; the same --help lines for
            them); its own bad options (no link or two, a TCP address off the loopback, a bad
            speed, --baud with a socket, ...) exit 2 with one line; explore-controller's too
  lockstep  30 s of the Figure 5 world with explore-firmware, then the same with
            explore-controller ⇄ explore-link (a unix socket): the same EXPLORE_CMD payloads
            (explore_tools.cmdlog.command_hash) and the same EXPLORE_STATUS payloads; SIGTERM
            ends explore-link with status 0 and its --costs file complete (a line per frame);
            then explore-link --replay of the first run's log into a new explore-controller
            reports every command identical
  pty       the replay over a pty (explore-controller --pty, explore-link --device PTY)
  faults    against a scripted controller on a unix socket: another protocol version (exit 1,
            named), a refused CONFIG (its TEXT printed, exit 2), frames never answered (a
            FRAME_LINK_FAILED stop each after --reply-timeout-ms, the replay names the field,
            exit 1), a link that closes (exit 1; also over loopback TCP), a controller that starts again (exit 1), no
            HELLO (exit 1), nothing to connect to (exit 1)

lockstep needs a private network namespace (run it through tools/netns-run); the others use
no network.
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib
from pathlib import Path
from typing import Callable, List, NoReturn, Optional, Sequence, Tuple

URL = "udpm://239.255.76.67:7667?ttl=0"
#: The protocol version, as link.h defines it (the one place it is written).
LINK_VERSION = int(re.search(r"#define LINK_VERSION (\d+)u",
                             (Path(__file__).resolve().parents[2] / "firmware" / "link" / "include" / "explore" /
                              "link.h").read_text()).group(1))
FRAME, CMD, STATUS, HELLO, TEXT, CONFIG, CONTROL = 1, 2, 3, 4, 5, 6, 7
#: The explorer's options, shared by explore-firmware and explore-link (options.c).
EXPLORER_OPTIONS = ("--mode", "--search", "--robot-radius-mm", "--standoff-mm", "--cruise-mm-s",
                    "--odom-trans-permille", "--odom-trans-mm", "--odom-rot-permille",
                    "--odom-rot-bam-per-m", "--odom-rot-bam")


def fail(msg: str) -> NoReturn:
    print(f"link_test: FAIL: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def check(cond: bool, msg: str) -> None:
    if not cond:
        fail(msg)


# ---- processes ---------------------------------------------------------------------------

class Proc:
    """A program in the background, its stdout and stderr into one file."""

    def __init__(self, argv: Sequence[str], log: Path) -> None:
        self.log = log
        with open(log, "w") as out:
            self.proc = subprocess.Popen([str(a) for a in argv], stdout=out,
                                         stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)

    def text(self) -> str:
        return self.log.read_text(errors="replace")

    def wait_for(self, pattern: str, timeout_s: float = 15.0) -> re.Match:
        deadline = time.monotonic() + timeout_s
        while True:
            m = re.search(pattern, self.text())
            if m:
                return m
            if self.proc.poll() is not None or time.monotonic() > deadline:
                fail(f"{self.proc.args[0]} did not print /{pattern}/ "
                     f"(status {self.proc.poll()}):\n{self.text()[-2000:]}")
            time.sleep(0.02)

    def stop(self, sig: int = signal.SIGTERM, timeout_s: float = 10.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            fail(f"{self.proc.args[0]} did not stop on signal {sig}:\n{self.text()[-2000:]}")

    def wait(self, timeout_s: float = 60.0) -> int:
        try:
            return self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            fail(f"{self.proc.args[0]} still running after {timeout_s} s:\n{self.text()[-2000:]}")


def run(argv: Sequence[str], timeout_s: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in argv], capture_output=True, text=True,
                          timeout=timeout_s, stdin=subprocess.DEVNULL)


def controller_on_socket(args: argparse.Namespace, work: Path, name: str) -> Tuple[Proc, Path]:
    sock = work / f"{name}.sock"
    ctl = Proc([args.controller, "--listen", f"unix:{sock}"], work / f"{name}.log")
    ctl.wait_for(r"listening on unix:")
    return ctl, sock


def hostsim_run(args: argparse.Namespace, out: Path) -> None:
    res = run([args.hostsim, "--world", args.worlds / "fig5_room.json", "--out", out,
               "--lcm-url", URL, "--quiet", "--max-sim-time", "30"], timeout_s=120)
    check(res.returncode == 0, f"hostsim exit {res.returncode}: {res.stderr}")


def exit_line(text: str, program: str) -> dict:
    lines = [ln for ln in text.splitlines() if ln.startswith(f"{program}: exit ")]
    check(len(lines) == 1, f"{program} printed {len(lines)} exit lines:\n{text[-2000:]}")
    return dict(kv.split("=", 1) for kv in lines[0].split()[2:] if "=" in kv)


def record_run(args: argparse.Namespace, work: Path) -> Path:
    """30 s of the Figure 5 world with explore-firmware; its log."""
    fw = Proc([args.firmware, "--lcm-url", URL], work / "firmware.log")
    fw.wait_for("explore-firmware: ready")
    hostsim_run(args, work / "host")
    check(fw.stop() == 0, f"explore-firmware did not exit cleanly:\n{fw.text()[-1000:]}")
    return work / "host" / "log.lcm"


def record_in_netns(args: argparse.Namespace, work: Path) -> Path:
    """record_run, in a private network namespace of its own when not in one already."""
    if os.environ.get("EXPLORE_IN_NETNS") == "1":
        return record_run(args, work)
    res = run([args.tools / "netns-run", "--", sys.executable, __file__, "record", *sys.argv[2:],
               "--work", work], timeout_s=180)
    check(res.returncode == 0, f"recording a run failed:\n{res.stdout}\n{res.stderr}")
    return work / "host" / "log.lcm"


def check_replay(res_text: str, returncode: int, frames: int, what: str) -> None:
    check(returncode == 0, f"{what}: explore-link --replay exit {returncode}:\n{res_text[-3000:]}")
    check(f"explore-link: replay: {frames} frames, all commands identical" in res_text,
          f"{what}: no 'all commands identical' for {frames} frames:\n{res_text[-3000:]}")


def log_frames(log: Path, channel: str) -> int:
    import lcm
    return sum(1 for ev in lcm.EventLog(str(log), "r") if ev.channel == channel)


def costs_lines(path: Path) -> List[List[int]]:
    lines = path.read_text().splitlines()
    check(lines and lines[0] == "seq,state,result,work,step_ticks", f"{path}: header {lines[:1]}")
    rows = [[int(x) for x in ln.split(",")] for ln in lines[1:]]
    check(all(len(r) == 5 for r in rows), f"{path}: a line without 5 fields")
    return rows


# ---- cases -------------------------------------------------------------------------------

def case_options(args: argparse.Namespace, work: Path) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import firmware_options_test as fot
    failures: List[str] = []

    def expect_usage_error(binary: Path, program: str, argv: Sequence[str], pattern: str) -> None:
        res = run([binary, *argv], timeout_s=30)
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        if (res.returncode != 2 or len(lines) != 1 or not lines[0].startswith(f"{program}: ")
                or not re.search(pattern, res.stderr) or res.stdout.strip()):
            failures.append(f"{program} {list(argv)}: exit {res.returncode}, stderr "
                            f"{res.stderr.strip()[:300]!r}, stdout {res.stdout.strip()[:100]!r}; "
                            f"want exit 2 and one line matching /{pattern}/")

    shared = 0
    for what, argv, pattern in fot._cases():
        opt = argv[0].split("=", 1)[0]
        if opt in EXPLORER_OPTIONS:
            expect_usage_error(args.link, "explore-link", argv, pattern)
            shared += 1
    check(shared >= 40, f"only {shared} explorer-option cases found in firmware_options_test.py")
    own = [
        (["--mode", "explore"], r"want exactly one link"),
        (["--device", "/dev/null", "--socket", "unix:/tmp/x.sock"], r"want exactly one link"),
        (["--socket", "tcp:10.1.2.3:4000"], r"not a loopback address"),
        (["--socket", "tcp:example.com:4000"], r"not a loopback address"),
        (["--socket", "tcp:[2001:db8::1]:4000"], r"not a loopback address"),
        (["--socket", "tcp:127.0.0.1:0"], r"PORT 1\.\.65535"),
        (["--socket", "serial0"], r"want unix:PATH or tcp:HOST:PORT"),
        (["--socket", "unix:/tmp/x.sock", "--baud", "9600"], r"--baud applies to --device only"),
        (["--device", "/dev/ttyS0", "--baud", "12345"], r"--baud 12345 is not a speed"),
        (["--socket", "unix:/tmp/x.sock", "--reply-timeout-ms", "0"], r"1\.\.600000 ms"),
        (["--socket", "unix:/tmp/x.sock", "--connect-timeout", "-1"], r"bad value '-1' for --connect-timeout"),
        (["--socket", "unix:/tmp/x.sock", "--costs="], r"bad value '' for --costs"),
        (["--socket", "unix:/tmp/x.sock", "--frobnicate"], r"unknown argument '--frobnicate'"),
        (["--socket"], r"--socket needs a value"),
    ]
    for argv, pattern in own:
        expect_usage_error(args.link, "explore-link", argv, pattern)
    for argv, pattern in [
        (["--listen", "tcp:127.0.0.1:4000"], r"--listen takes unix:PATH only"),
        (["--listen", "unix:/tmp/x.sock", "--pty"], r"exclude each other"),
        (["--watchdog-ms", "3600001"], r"0\.\.3600000 ms"),
        (["--status-every", "x"], r"bad value 'x' for --status-every"),
        (["--pty", "--baud", "9600"], r"--baud applies to --device only"),
        (["stray"], r"unknown argument 'stray'"),
    ]:
        expect_usage_error(args.controller, "explore-controller", argv, pattern)

    helps = {}
    for binary in (args.link, args.firmware, args.controller):
        res = run([binary, "--help"])
        if res.returncode != 0 or "Usage:" not in res.stdout:
            failures.append(f"{binary} --help: exit {res.returncode}")
        helps[binary] = res.stdout
    # The explorer's options are described by the same lines in both programs.
    block = lambda text: text[text.index("  --mode MODE"):text.index("world's noise block.")]
    if block(helps[args.link]) != block(helps[args.firmware]):
        failures.append("the explorer options' --help lines differ between explore-link and "
                        "explore-firmware")
    if failures:
        fail(f"{len(failures)} option cases:\n  " + "\n  ".join(failures))
    print(f"options: {shared} explorer-option cases as explore-firmware's, {len(own)} of "
          "explore-link's own, 6 of explore-controller's, --help of all three")


def case_lockstep(args: argparse.Namespace, work: Path) -> None:
    if os.environ.get("EXPLORE_IN_NETNS") != "1":
        fail("run me through tools/netns-run (a private network namespace)")
    sys.path[:0] = [str(args.tools), str(args.types_python)]
    os.environ["EXPLORE_TYPES_PYTHON"] = str(args.types_python)
    from explore_tools import cmdlog
    import explore_channels as channels

    host_log = record_run(args, work)

    ctl, sock = controller_on_socket(args, work, "controller")
    costs = work / "stepcost.csv"
    link = Proc([args.link, "--socket", f"unix:{sock}", "--lcm-url", URL, "--costs", costs],
                work / "link.log")
    m = link.wait_for(r"explore-link: ready .*clock_hz=(\d+)")
    check(int(m.group(1)) == 1000000, f"explore-controller's clock: {m.group(0)}")
    hostsim_run(args, work / "link")
    check(link.stop(signal.SIGTERM) == 0, f"explore-link did not exit 0 on SIGTERM:\n{link.text()[-2000:]}")
    rc = ctl.wait(10)
    check(rc == 0, f"explore-controller exit {rc} when the link closed:\n{ctl.text()}")
    check("explore-controller: stopped: link closed" in ctl.text(), ctl.text())

    want, n_want = cmdlog.command_hash(host_log, channels.CMD)
    got, n_got = cmdlog.command_hash(work / "link" / "log.lcm", channels.CMD)
    check(n_want == 300, f"explore-firmware answered {n_want} frames of 300")
    check((got, n_got) == (want, n_want),
          f"the command streams differ: explore-firmware {want[:16]} ({n_want}), "
          f"explore-link {got[:16]} ({n_got})")
    swant, sn_want = cmdlog.command_hash(host_log, channels.STATUS)
    sgot, sn_got = cmdlog.command_hash(work / "link" / "log.lcm", channels.STATUS)
    check(sn_want > 20 and (sgot, sn_got) == (swant, sn_want),
          f"the status streams differ: explore-firmware {swant[:16]} ({sn_want}), "
          f"explore-link {sgot[:16]} ({sn_got})")

    stats = exit_line(link.text(), "explore-link")
    for key, value in (("reason", "signal"), ("frames", "300"), ("commands", "300"),
                       ("no_answer", "0"), ("rejected", "0"), ("link_refused", "0"),
                       ("link_lost", "0"), ("late", "0"), ("costs_lines", "300")):
        check(stats.get(key) == value, f"explore-link's exit line: {key}={stats.get(key)}, want {value}")
    rows = costs_lines(costs)
    check([r[0] for r in rows] == list(range(1, 301)), "the costs file lacks lines (SIGTERM must flush it)")
    check(all(r[2] == 0 for r in rows), "a frame not stepped in the costs file")

    # The recorded run, replayed into a fresh controller.
    ctl, sock = controller_on_socket(args, work, "replay-controller")
    res = run([args.link, "--socket", f"unix:{sock}", "--replay", host_log, "--costs",
               work / "replay.csv"], timeout_s=120)
    check_replay(res.stdout + res.stderr, res.returncode, 300, "replay")
    check(len(costs_lines(work / "replay.csv")) == 300, "the replay's costs file")
    ctl.wait(10)
    print(f"lockstep: 300 frames, commands {got[:16]} and {sn_got} statuses identical to "
          "explore-firmware's; SIGTERM flushed 300 cost lines; replay: all 300 identical")


def case_pty(args: argparse.Namespace, work: Path) -> None:
    log = record_in_netns(args, work)
    sys.path.insert(0, str(args.types_python))
    import explore_channels as channels
    frames = log_frames(log, channels.SENSOR)
    ctl = Proc([args.controller, "--pty"], work / "pty-controller.log")
    pty = ctl.wait_for(r"explore-controller: pty (\S+)").group(1)
    res = run([args.link, "--device", pty, "--replay", log], timeout_s=120)
    check_replay(res.stdout + res.stderr, res.returncode, frames, "pty")
    check(f"ready link={pty} cpu=host" in res.stdout, res.stdout)
    check(ctl.stop() == 0, f"explore-controller did not stop cleanly:\n{ctl.text()}")
    print(f"pty: {frames} frames over {pty}, all commands identical")


# ---- a scripted controller ---------------------------------------------------------------

def cobs_encode(data: bytes) -> bytes:
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += bytes([255]) + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out) + b"\x00"


def cobs_decode(data: bytes) -> bytes:
    out, i = bytearray(), 0
    while i < len(data):
        code = data[i]
        out += data[i + 1:i + code]
        i += code
        if code < 255 and i < len(data):
            out.append(0)
    return bytes(out)


class Scripted:
    """A controller that says what a test tells it to, on a unix socket explore-link connects to."""

    def __init__(self, path: Optional[Path], script: Callable[["Scripted"], None]) -> None:
        """On the unix socket `path`, or (None) on a free TCP port of 127.0.0.1 (self.port)."""
        if path is None:
            self.srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            self.srv.bind(("127.0.0.1", 0))
            self.port = self.srv.getsockname()[1]
        else:
            self.srv = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            self.srv.bind(str(path))
        self.srv.listen(1)
        self.seq = 0
        self.received: List[Tuple[int, bytes]] = []
        self.error: Optional[str] = None
        self.conn: Optional[socket.socket] = None
        self.buf = b""
        self.thread = threading.Thread(target=self._serve, args=(script,), daemon=True)
        self.thread.start()

    def _serve(self, script: Callable[["Scripted"], None]) -> None:
        try:
            self.srv.settimeout(20)
            self.conn, _ = self.srv.accept()
            self.conn.settimeout(20)
            script(self)
        except Exception as e:  # reported by the test, never silently
            self.error = repr(e)
        finally:
            if self.conn is not None:
                self.conn.close()
            self.srv.close()

    def send(self, ptype: int, payload: bytes, version: int = LINK_VERSION) -> None:
        body = struct.pack("<BBIH", version, ptype, self.seq, len(payload)) + payload
        self.seq += 1
        assert self.conn is not None
        self.conn.sendall(cobs_encode(body + struct.pack("<I", zlib.crc32(body))))

    def hello(self, version: int = LINK_VERSION) -> None:
        self.send(HELLO, struct.pack("<BBIII", version, 0, 1000000, 131072, 2000), version)

    def status(self) -> None:
        st = bytearray(233)  # the fixed part of a STATUS (docs/LINK.md), no plan, no landmarks
        struct.pack_into("<qq", st, 0, 0, -1)
        struct.pack_into("<i", st, 20, -1)
        struct.pack_into("<i", st, 171, -1)
        struct.pack_into("<i", st, 225, -1)  # control.home_dist_mm: not known
        self.send(STATUS, bytes(st))

    def expect(self, ptype: int) -> bytes:
        """The next packet from explore-link, which must be of `ptype`."""
        assert self.conn is not None
        while b"\x00" not in self.buf:
            chunk = self.conn.recv(4096)
            if not chunk:
                raise EOFError("explore-link closed the link")
            self.buf += chunk
        raw, self.buf = self.buf.split(b"\x00", 1)
        pkt = cobs_decode(raw)
        version, got, _seq, length = struct.unpack_from("<BBIH", pkt)
        if zlib.crc32(pkt[:-4]) != struct.unpack_from("<I", pkt, len(pkt) - 4)[0]:
            raise ValueError("a packet from explore-link with a bad CRC")
        if version != LINK_VERSION or got != ptype or length != len(pkt) - 12:
            raise ValueError(f"wanted type {ptype}, got version {version} type {got}")
        self.received.append((got, pkt[8:-4]))
        return pkt[8:-4]

    def finish(self) -> None:
        self.thread.join(timeout=30)


def case_faults(args: argparse.Namespace, work: Path) -> None:
    log = record_in_netns(args, work)

    def link_against(name: str, script: Callable[[Scripted], None], *extra: str,
                     timeout_s: float = 60) -> Tuple[subprocess.CompletedProcess, Scripted]:
        sock = work / f"{name}.sock"
        fake = Scripted(sock, script)
        res = run([args.link, "--socket", f"unix:{sock}", *extra], timeout_s=timeout_s)
        fake.finish()
        return res, fake

    def configured(s: Scripted) -> None:
        s.hello()
        s.expect(CONFIG)
        s.status()

    # Another protocol version: named, exit 1.
    res, _ = link_against("version", lambda s: (s.hello(version=LINK_VERSION + 1), time.sleep(1.0)),
                          "--replay", log, "--hello-timeout", "3")
    check(res.returncode == 1 and f"speaks link protocol version {LINK_VERSION + 1}" in res.stderr,
          f"version: exit {res.returncode}: {res.stderr}")

    # A refused CONFIG: its TEXT printed, exit 2.
    def refuse(s: Scripted) -> None:
        s.hello()
        s.expect(CONFIG)
        s.send(TEXT, b"CONFIG refused: explorer_init answered arg")
        time.sleep(1.0)
    res, fake = link_against("refused", refuse, "--replay", log, "--robot-radius-mm", "321")
    check(res.returncode == 2 and "refused its CONFIG: CONFIG refused: explorer_init answered arg"
          in res.stderr, f"refused: exit {res.returncode}: {res.stderr}")
    check(fake.error is None, f"refused: the scripted controller: {fake.error}")
    config = fake.received[0][1]
    check(struct.unpack_from("<i", config, 0)[0] == 0, "CONFIG's first field is the mode")
    check(struct.pack("<i", 321) in config, "CONFIG carries --robot-radius-mm")

    # Frames never answered: a stop each, FRAME_LINK_FAILED, after the reply timeout.
    def silent(s: Scripted) -> None:
        configured(s)
        for _ in range(3):
            s.expect(FRAME)
        time.sleep(0.5)
    t0 = time.monotonic()
    res, fake = link_against("silent", silent, "--replay", log, "--reply-timeout-ms", "200",
                             "--max-frames", "3")
    took = time.monotonic() - t0
    out = res.stdout + res.stderr
    check(res.returncode == 1, f"silent: exit {res.returncode}:\n{out}")
    check("did not answer frame 1 within 200 ms" in res.stderr, f"silent: {res.stderr}")
    # The stop differs from the recorded command (in its state or, failing that, frame_status 3).
    check(re.search(r"first difference at frame 1 \(seq 1\): (state|v_m_s|omega_rad_s|"
                    r"frame_status recorded 0, replayed 3)", res.stdout) is not None,
          f"silent: {res.stdout}")
    check("3 frames, 3 commands differ" in res.stdout, f"silent: {res.stdout}")
    check(0.55 < took < 10, f"silent: 3 frames of 200 ms took {took:.2f} s")
    check(exit_line(res.stdout, "explore-link").get("no_answer") == "3", res.stdout)
    check(fake.error is None, f"silent: the scripted controller: {fake.error}")

    # The link closes after the first frame.
    def close_early(s: Scripted) -> None:
        configured(s)
        s.expect(FRAME)
    res, _ = link_against("closed", close_early, "--replay", log)
    check(res.returncode == 1 and "the link closed" in res.stderr,
          f"closed: exit {res.returncode}: {res.stderr}")
    check(exit_line(res.stdout, "explore-link").get("no_answer") == "1", res.stdout)

    # A HELLO once configured: the controller started again.
    def restart(s: Scripted) -> None:
        configured(s)
        s.expect(FRAME)
        s.hello()
        time.sleep(1.0)
    res, _ = link_against("restart", restart, "--replay", log)
    check(res.returncode == 1 and "the controller started again" in res.stderr,
          f"restart: exit {res.returncode}: {res.stderr}")

    # No HELLO at all.
    res, _ = link_against("mute", lambda s: time.sleep(1.5), "--replay", log, "--hello-timeout", "0.5")
    check(res.returncode == 1 and "no HELLO from the controller within 0.5 s" in res.stderr,
          f"mute: exit {res.returncode}: {res.stderr}")

    # The same session over loopback TCP (QEMU's -chardev socket,host=127.0.0.1,port=N).
    tcp = Scripted(None, close_early)
    res = run([args.link, "--socket", f"tcp:127.0.0.1:{tcp.port}", "--replay", log])
    tcp.finish()
    check(tcp.error is None and len(tcp.received) == 2, f"tcp: {tcp.error}, {tcp.received[:2]}")
    check(res.returncode == 1 and "the link closed" in res.stderr and
          f"ready link=tcp:127.0.0.1:{tcp.port}" in res.stdout,
          f"tcp: exit {res.returncode}: {res.stdout}{res.stderr}")

    # Nothing to connect to.
    res = run([args.link, "--socket", f"unix:{work}/nobody.sock", "--replay", log,
               "--connect-timeout", "0.3"])
    check(res.returncode == 1 and "cannot connect to unix:" in res.stderr,
          f"nobody: exit {res.returncode}: {res.stderr}")
    print("faults: foreign version, refused CONFIG, unanswered frames, closed link (unix and "
          "tcp), restarted controller, no HELLO, no socket: each a clear message and its exit "
          "status")


def case_record(args: argparse.Namespace, work: Path) -> None:
    record_run(args, work)


CASES = {"options": case_options, "lockstep": case_lockstep, "pty": case_pty,
         "faults": case_faults, "record": case_record}


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", choices=sorted(CASES))
    for opt in ("--link", "--controller", "--firmware", "--hostsim", "--worlds", "--types-python",
                "--tools"):
        ap.add_argument(opt, type=Path, required=True)
    ap.add_argument("--work", type=Path, help=argparse.SUPPRESS)   # case record: where
    args = ap.parse_args(argv)
    if args.work is not None:
        CASES[args.case](args, args.work)
        return 0
    with tempfile.TemporaryDirectory(prefix="link-test-") as tmp:
        CASES[args.case](args, Path(tmp))
    return 0


if __name__ == "__main__":
    sys.exit(main())
