"""Launcher of a run: the exploration core (explore-firmware) and the simulator in lockstep.

The main job (``tools/explore``; docs/DESIGN.md#data-flow-of-one-frame): starts ``explore-firmware``, waits until it listens, runs ``hostsim``
on the world until the run ends, stops the firmware, and leaves in the run directory:

    log.lcm          every LCM message of the run, written by hostsim (simulated time stamps)
    summary.json     the run's summary (format explore-summary/1), graded against the world
                     by explore_tools.grade once hostsim has exited (classification_correct
                     in configuration space, component, inside_obstacle, relation_containment)
    firmware.log     the firmware process' output, with its closing statistics line
    trajectory.png   the world and the robot's path (explore_tools.plot)

With ``--target qemu-m4f`` (or ``qemu-m3``) the core runs on the emulated controller instead,
firmware in the loop: hostsim ⇄ LCM ⇄ ``explore-link`` ⇄ the emulated UART ⇄ the controller
firmware (explore-controller.elf) under QEMU, in lockstep (docs/LINK.md). QEMU counts
instructions (``-icount shift=0``), so the controller's clock around each step gives its
instruction count; the run directory then also holds

    controller.log   the controller's own output (semihosting: fault reports)
    link.log         explore-link's output, with its closing statistics line
    stepcost.csv     seq, state, result, work and clock ticks of every step (explore-stepcost)

summary.json gains ``target`` (host, qemu-m4f or qemu-m3), ``commands_sha256`` (the command
stream, explore_tools.cmdlog) and, on a target, ``step_instructions`` (median, p99, maximum).

With ``--frame-source N`` it runs the bring-up loop instead: ``lcm-logger``, the firmware and
the synthetic frame source (explore_tools.framesource) for N frames, leaving log.lcm,
framesource.json, summary.json (format explore-loop/1) and loop.png (round-trip times).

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
from typing import Dict, List, Optional, Tuple

from explore_tools import cmdlog, grade, odombounds, stepcost
from explore_tools import world as worldmod
from explore_tools.report import tried_text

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


DEFAULT_WORLD = REPO / "hostsim" / "worlds" / "fig5_room.json"
DEFAULT_HOSTSIM = REPO / "build" / "host-release" / "hostsim" / "hostsim"


#: Emulated controllers: QEMU machine, CPU, and the cross-build preset that makes the image.
TARGETS = {
    "qemu-m4f": ("mps2-an386", "cortex-m4", "cortex-m4f"),
    "qemu-m3": ("mps2-an385", "cortex-m3", "cortex-m3"),
}
IMAGE_NAME = "explore-controller.elf"
DEFAULT_LINK = REPO / "build" / "host-release" / "firmware" / "platform" / "host" / "explore-link"
QEMU_TIME_LIMIT_S = 4 * 3600   #: every emulator run is bounded (timeout), whatever happens


def default_image(target: str) -> Path:
    """The controller image of ``target``: $EXPLORE_IMAGE_M4F / $EXPLORE_IMAGE_M3, else the
    plain cross preset's build."""
    env = os.environ.get("EXPLORE_IMAGE_" + target.split("-")[1].upper())
    if env:
        return Path(env)
    return REPO / "build" / TARGETS[target][2] / "firmware" / "platform" / "cortex_m" / IMAGE_NAME


def qemu_command(target: str, image: Path, socket_path: Path, console: Path, icount: bool = True,
                 time_limit_s: int = QEMU_TIME_LIMIT_S, monitor: Optional[Path] = None) -> List[str]:
    """The emulator's command line: UART0 on a unix socket QEMU listens on (explore-link
    connects), semihosting output into ``console``, bounded by ``timeout``; with ``monitor``, its
    monitor on that unix socket (for a reset of the controller)."""
    machine, cpu, _ = TARGETS[target]
    mon = f"unix:{monitor},server=on,wait=off" if monitor is not None else "none"
    cmd = ["timeout", "--kill-after=5", str(time_limit_s), "qemu-system-arm", "-M", machine, "-cpu", cpu,
           "-display", "none", "-monitor", mon, "-nodefaults",
           "-chardev", f"socket,id=link,path={socket_path},server=on,wait=off", "-serial", "chardev:link",
           "-chardev", f"file,id=console,path={console}",
           "-semihosting-config", "enable=on,target=native,chardev=console"]
    if icount:
        cmd += ["-icount", "shift=0"]
    return cmd + ["-kernel", str(image)]


def _wait_line(proc: subprocess.Popen, log_path: Path, what: str, line: str, wait_s: float) -> None:
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"{what} exited at start (status {proc.returncode}); see {log_path}")
        if line in log_path.read_text(errors="replace"):
            return
        time.sleep(0.02)
    _stop(proc, signal.SIGTERM, what)
    raise RuntimeError(f"{what} did not get ready within {wait_s} s; see {log_path}")


class Controller:
    """The emulated controller and its bridge: QEMU running the image, explore-link between its
    UART and LCM."""

    def __init__(self, target: str, image: Path, link: Path, url: str, out: Path, fw_args: List[str],
                 icount: bool = True) -> None:
        import tempfile
        if not image.is_file():
            raise RuntimeError(f"no controller image at {image}; build it with "
                               f"'cmake --preset {TARGETS[target][2]} && cmake --build --preset {TARGETS[target][2]}'")
        if not link.is_file():
            raise RuntimeError(f"no explore-link at {link}; build the host-release preset")
        self.target = target
        self._dir = tempfile.TemporaryDirectory(prefix="explore-link-")
        sock = Path(self._dir.name) / "uart0.sock"   # short: unix socket paths are limited
        self.monitor = Path(self._dir.name) / "monitor.sock"
        self.qemu_log = out / "qemu.log"
        with open(self.qemu_log, "w") as log:
            self.qemu = subprocess.Popen(qemu_command(target, image, sock, out / "controller.log", icount,
                                                      monitor=self.monitor),
                                         stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        deadline = time.monotonic() + 10
        while not sock.exists():
            if self.qemu.poll() is not None or time.monotonic() > deadline:
                self.close()
                raise RuntimeError(f"QEMU did not start its UART socket; see {self.qemu_log}")
            time.sleep(0.02)
        self.link_log = out / "link.log"
        with open(self.link_log, "w") as log:
            self.link = subprocess.Popen([str(link), "--socket", f"unix:{sock}", "--lcm-url", url,
                                          "--costs", str(out / "stepcost.csv"), *fw_args],
                                         stdout=log, stderr=subprocess.STDOUT)
        try:
            _wait_line(self.link, self.link_log, "explore-link", "explore-link: ready", 30.0)
        except RuntimeError:
            self.close()
            raise

    def reset(self) -> None:
        """A reset of the emulated controller (its reset line, through QEMU's monitor): RAM and the
        core's state gone, the flash kept, the firmware starting again from the reset vector."""
        import socket
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
            s.connect(str(self.monitor))
            s.sendall(b"system_reset\n")
            time.sleep(0.1)

    def clock_hz(self) -> Optional[int]:
        """The controller's clock rate, as its HELLO told explore-link."""
        import re
        m = re.search(r"clock_hz[= ](\d+)", self.link_log.read_text(errors="replace"))
        return int(m.group(1)) if m else None

    def close(self) -> Dict[str, Optional[int]]:
        """Stop the bridge, then the emulator; their exit statuses."""
        rc: Dict[str, Optional[int]] = {"link": None, "qemu": None}
        if getattr(self, "link", None) is not None:
            rc["link"] = _stop(self.link, signal.SIGTERM, "explore-link")
        if self.qemu is not None:
            rc["qemu"] = _stop(self.qemu, signal.SIGTERM, "qemu-system-arm")
        self._dir.cleanup()
        return rc


def _default_out(tag: str, seed: int) -> Path:
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    return REPO / "runs" / f"{stamp}-{tag}-seed{seed}"


def pinned(cpu: Optional[int]):
    """A preexec_fn that keeps the child on CPU ``cpu`` (None: wherever the system puts it)."""
    if cpu is None:
        return None
    return lambda: os.sched_setaffinity(0, {cpu})


def parse_cpus(text: str) -> Tuple[int, int]:
    """--cpus: "H,F" (hostsim on CPU H, the core on CPU F) or "C" (both on C); each CPU one this
    process may run on."""
    try:
        cpus = [int(x) for x in text.split(",")]
    except ValueError:
        raise ValueError(f"--cpus wants CPU numbers, e.g. 0,1 or 0, not '{text}'") from None
    if len(cpus) not in (1, 2):
        raise ValueError(f"--cpus wants one or two CPU numbers, not '{text}'")
    allowed = os.sched_getaffinity(0)
    for c in cpus:
        if c not in allowed:
            raise ValueError(f"--cpus: CPU {c} is not one of this machine's ({', '.join(map(str, sorted(allowed)))})")
    return (cpus[0], cpus[-1])


def start_firmware(firmware: Path, url: str, log_path: Path, extra: List[str],
                   wait_s: float = 10.0, cpu: Optional[int] = None) -> subprocess.Popen:
    """Start explore-firmware with its output into ``log_path`` (on CPU ``cpu`` when given);
    return once it listens."""
    log = open(log_path, "w")
    proc = subprocess.Popen([str(firmware), "--lcm-url", url, *extra], stdout=log,
                            stderr=subprocess.STDOUT, preexec_fn=pinned(cpu))
    log.close()
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"explore-firmware exited at start (status {proc.returncode}); "
                               f"see {log_path}")
        if "explore-firmware: ready" in log_path.read_text():
            return proc
        time.sleep(0.02)
    _stop(proc, signal.SIGTERM, "explore-firmware")
    raise RuntimeError(f"explore-firmware did not get ready within {wait_s} s; see {log_path}")


def snapshot_frames(path: Path) -> int:
    """Frames stepped by the core when the snapshot at ``path`` was made (its header), 0 when
    there is none yet."""
    try:
        with open(path, "rb") as f:
            head = f.read(24)
    except OSError:
        return 0
    return int.from_bytes(head[16:20], "little") if len(head) == 24 and head[:4] == b"EXSN" else 0


def restart_firmware_at(fw: subprocess.Popen, sim: subprocess.Popen, firmware: Path, url: str, out: Path,
                        fw_args: List[str], snapshot: Path, at_s: float, restarts: List[dict],
                        period_s: float = 0.1, cpu: Optional[int] = None) -> subprocess.Popen:
    """A restart of the controller mid-run: once the core's snapshot holds ``at_s`` simulated
    seconds, kill explore-firmware (SIGKILL: nothing is saved at the end) and start a new one from
    the snapshot (--resume), which goes on from there; the frames since the snapshot are lost to
    it, and its frame rule counts them. Returns the process now running."""
    while sim.poll() is None and snapshot_frames(snapshot) * period_s < at_s:
        time.sleep(0.005)
    if sim.poll() is not None:
        return fw
    fw.kill()
    fw.wait()
    frames = snapshot_frames(snapshot)
    print(f"explore: restart: explore-firmware killed; resuming from its snapshot of frame {frames}",
          file=sys.stderr)
    new = start_firmware(firmware, url, out / "firmware-resumed.log", [*fw_args, "--resume", str(snapshot)],
                         cpu=cpu)
    restarts.append({"snapshot_frames": frames, "log": "firmware-resumed.log"})
    return new


def reset_controller_at(controller: "Controller", sim: subprocess.Popen, at_s: float, restarts: List[dict],
                        period_s: float = 0.1) -> None:
    """A reset of the emulated controller mid-run: once it has told (a TEXT, in link.log) of a
    snapshot of at least ``at_s`` simulated seconds in its flash, reset it; it starts again, gets
    its CONFIG again from explore-link (--reconfigure) and resumes from the snapshot."""
    import re
    pattern = re.compile(r"controller: snapshot at frame (\d+)")
    frames = 0
    while sim.poll() is None and frames * period_s < at_s:
        found = pattern.findall(controller.link_log.read_text(errors="replace"))
        frames = int(found[-1]) if found else 0
        time.sleep(0.01)
    if sim.poll() is not None:
        return
    controller.reset()
    print(f"explore: restart: the emulated controller reset; its flash holds the snapshot of frame {frames}",
          file=sys.stderr)
    restarts.append({"snapshot_frames": frames, "log": "link.log"})


def _wait_quiet(path: Path, quiet_s: float = 0.5, limit_s: float = 5.0) -> None:
    """Wait until the file at ``path`` has not grown for ``quiet_s`` (at most ``limit_s``)."""
    deadline = time.monotonic() + limit_s
    size, since = -1, time.monotonic()
    while time.monotonic() < deadline:
        now_size = path.stat().st_size if path.exists() else 0
        if now_size != size:
            size, since = now_size, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return
        time.sleep(0.05)


def _last_line(path: Path) -> str:
    lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    return lines[-1] if lines else ""


def _planning_line(travel: Optional[dict]) -> str:
    """The planning counters of summary.json's ``travel`` (None: no status arrived) in words."""
    if not isinstance(travel, dict):
        return "- (no status from the firmware)"
    n = lambda k: travel.get(k, "-")
    g, l = travel.get("global_replans"), travel.get("local_replans")
    replans = g + l if isinstance(g, int) and isinstance(l, int) else "-"
    return (f"{n('global_plans')} global plans, {replans} replans ({n('global_replans')} global, "
            f"{n('local_replans')} local), {n('reactive_fallbacks')} reactive fallbacks; "
            f"{n('selections')} targets selected ({n('selected_by_graph')} by place-graph cost), "
            f"{n('stages_done')} plan stages done")


def print_summary(out: Path, summary: dict, picture: Optional[Path]) -> None:
    """The run's summary as a person reads it."""
    lms = summary.get("landmarks", [])
    visited = sum(1 for l in lms if l.get("state") == "visited")
    correct = sum(1 for l in lms if l.get("classification_correct"))
    print()
    print(f"run directory      {out}")
    print(f"world              {summary.get('world')}  seed {summary.get('seed')}  mode {summary.get('mode')}"
          + (f" (target {summary['search_target']})" if summary.get("search_target") is not None else ""))
    print(f"outcome            {summary.get('outcome')}"
          + (f" ({summary['aborted_reason']})" if summary.get("aborted_reason") else ""))
    for pr in summary.get("problems") or []:
        print(f"problem            {pr.get('kind')}: {pr.get('detail')}")
    faults = summary.get("faults")
    if isinstance(faults, dict):
        injected = ", ".join(f"{k} {v}" for k, v in (faults.get("injected") or {}).items() if v)
        print(f"faults             injected: {injected or 'none yet'}; the relational map's inconsistencies: "
              f"{faults.get('inconsistencies')}")
    print(f"landmarks          {len(lms)} in the world, {sum(1 for l in lms if l.get('seen'))} seen, "
          f"{visited} visited, {correct} classified correctly")
    for l in lms:
        extra = f" inside {l['inside_obstacle']}" if l.get("inside_obstacle") else ""
        if l.get("state") == "visited" and not l.get("classification_correct"):
            extra += f" (wrong: its C-space obstacle is {', '.join(l.get('component') or [l['obstacle']])})"
        why = f" ({l['reason']}{tried_text(l.get('tried'))})" if l.get("reason") else ""
        print(f"  landmark {l['id']:>3} on {l['obstacle']:<14} {l.get('state', '?'):<11}{extra}{why}")
    print(f"path               {summary.get('path_length_m', 0):.1f} m, {summary.get('contacts', 0)} contacts")
    print(f"time               {summary.get('sim_time_s', 0):.1f} s simulated in {summary.get('wall_time_s', 0):.2f} s "
          f"({summary.get('real_time_factor', 0):.0f}x real time), {summary.get('lockstep_misses', 0)} lockstep misses")
    print(f"planning           {_planning_line(summary.get('travel'))}")
    for r in summary.get("restarts") or []:
        who = "explore-firmware killed" if summary.get("target", "host") == "host" else "the controller reset"
        print(f"restart            {who} and resumed from its snapshot of frame {r['snapshot_frames']} ({r['log']})")
    ctl, home = summary.get("control") or {}, summary.get("home") or {}
    if ctl.get("sent") or ctl.get("accepted") or ctl.get("refused"):
        print(f"control            {ctl.get('sent', 0)} scripted commands sent, {ctl.get('accepted', 0)} accepted, "
              f"{ctl.get('refused', 0)} refused; paused {ctl.get('paused')}, estop {ctl.get('estop')}")
    if home.get("state") not in (None, "none"):
        dist = "unknown" if home.get("dist_m") is None else f"{home['dist_m']:.2f} m ± {home['bound_m']:.2f} m"
        print(f"home               {home['state']}: by the relational map {dist} from the start "
              f"(landmark {home.get('landmark')}'s frame); truly {home.get('true_dist_m', float('nan')):.2f} m")
    target = summary.get("target", "host")
    print(f"core               on {target}, command stream sha256 {str(summary.get('commands_sha256'))[:16]}... "
          f"({summary.get('commands', 0)} commands)")
    si = summary.get("step_instructions")
    if si:
        print(f"step cost          median {si['median']:,}, p99 {si['p99']:,}, max {si['max']:,} instructions "
              f"per explorer_step ({'within' if si['within_targets'] else 'OUTSIDE'} the 1e5 / 1e6 targets)")
    if picture is not None:
        print(f"picture            {picture}")


def aborted_summary(world: Path, seed: int, url: str, why: str) -> dict:
    """The summary of a run whose hostsim left none: outcome aborted, the reason, every landmark
    of the world with nothing known of it (the log, read to its last whole record, still has the
    commands)."""
    try:
        w = worldmod.load(world)
        lms = [{"id": l.id, "obstacle": l.obstacle, "seen": None, "state": "unknown", "inside_of": None,
                "reason": "the run was aborted"} for l in w.landmarks]
        name = w.name
    except Exception:  # the world is unreadable too: the summary says what it can
        lms, name = [], world.stem
    return {"format": "explore-summary/1", "world": name, "world_file": str(world), "seed": seed,
            "outcome": "aborted", "aborted_reason": why, "landmarks": lms, "lcm_url": url,
            "problems": [{"kind": "simulator", "detail": why}]}


def run_sim(firmware: Path, hostsim: Path, world: Path, out: Path, seed: int, url: str,
            search: Optional[int], max_sim_time: Optional[float], realtime: bool,
            target: str = "host", image: Optional[Path] = None, link: Path = DEFAULT_LINK,
            faults: Optional[List[str]] = None, control: Optional[str] = None,
            restart_at: Optional[float] = None, cpus: Optional[Tuple[int, int]] = None) -> int:
    """One exploration run of ``world``, the core on ``target``; returns 0 when it ended
    normally. ``cpus``: (hostsim's CPU, explore-firmware's), or None for the system's choice."""
    cpu_sim, cpu_fw = cpus if cpus is not None else (None, None)
    fw_args = ["--mode", "search", "--search", str(search)] if search is not None else ["--mode", "explore"]
    # odometry bounds that cover the world's noise, for the core and (so that it checks them) hostsim
    try:
        bounds = odombounds.load_bounds(world)
    except (OSError, ValueError) as e:
        print(f"explore: {world}: cannot read its noise block ({e})", file=sys.stderr)
        return 2
    fw_args += odombounds.firmware_args(bounds)
    ctl_args = ["--control", control] if control else []
    if control:
        fw_args += ["--control-source", "hostsim"]  # the scripted commands' source, and only it
    # the world, the faults and the bounds checked before anything starts: a bad world is
    # refused with hostsim's one line and leaves no run directory
    check = subprocess.run([str(hostsim), "--check", "--world", str(world), *odombounds.hostsim_args(bounds),
                            *[a for f in (faults or []) for a in ("--fault", f)], *ctl_args],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if check.returncode != 0:
        sys.stderr.write(check.stderr)
        return 2 if check.returncode == 2 else 1
    out.mkdir(parents=True, exist_ok=False)
    controller: Optional[Controller] = None
    snapshot = out / "snapshot.bin"
    if restart_at is not None and target == "host":  # the core's state kept on disk, for the restart
        fw_args += ["--snapshot", str(snapshot), "--snapshot-every", "20"]
    if restart_at is not None and target != "host":  # the controller keeps its own, in flash
        fw_args += ["--reconfigure"]
    if target == "host":
        fw = start_firmware(firmware, url, out / "firmware.log", fw_args, cpu=cpu_fw)
    else:
        controller = Controller(target, image or default_image(target), link, url, out, fw_args)
    peer = fw if controller is None else controller.link  # the process whose answers hostsim awaits
    cmd = [str(hostsim), "--world", str(world), "--seed", str(seed), "--out", str(out), "--lcm-url", url,
           *odombounds.hostsim_args(bounds)]
    if restart_at is None:  # (a restart replaces the process: hostsim then goes by its peer timeout)
        cmd += ["--peer-pid", str(peer.pid)]
    if search is not None:
        cmd += ["--search", str(search)]
    if max_sim_time is not None:
        cmd += ["--max-sim-time", str(max_sim_time)]
    if realtime:
        cmd += ["--realtime"]
    for f in faults or []:
        cmd += ["--fault", f]
    cmd += ctl_args
    restarts: List[dict] = []
    try:
        if restart_at is None:
            sim = subprocess.run(cmd, preexec_fn=pinned(cpu_sim))
        else:
            proc = subprocess.Popen(cmd, preexec_fn=pinned(cpu_sim))
            if controller is None:
                fw = restart_firmware_at(fw, proc, firmware, url, out, fw_args, snapshot, restart_at, restarts,
                                         cpu=cpu_fw)
            else:
                reset_controller_at(controller, proc, restart_at, restarts)
            proc.wait()
            sim = subprocess.CompletedProcess(cmd, proc.returncode)
    except KeyboardInterrupt:  # hostsim got the SIGINT too and wrote its summary
        sim = subprocess.CompletedProcess(cmd, 130)
    finally:
        if controller is None:
            fw_rc = _stop(fw, signal.SIGTERM, "explore-firmware")
        else:
            clock_hz = controller.clock_hz()
            rcs = controller.close()
            fw_rc = rcs["link"]
            # QEMU ends on the signal (its status then says so); anything else is a controller fault
            qemu_rc = rcs["qemu"]
    summary_path = out / "summary.json"
    if not summary_path.is_file():
        # hostsim died without its word (killed, crashed): the run is aborted, and says so
        why = (f"hostsim was killed by signal {-sim.returncode}" if sim.returncode < 0
               else f"hostsim ended with status {sim.returncode} and no summary")
        print(f"explore: {why}; writing an aborted summary", file=sys.stderr)
        summary = aborted_summary(world, seed, url, why)
        if sim.returncode == 2:  # a usage or world error: hostsim said why; there is no run
            return 2
    else:
        summary = json.loads(summary_path.read_text())
    summary["target"] = target
    if restart_at is not None:
        summary["restarts"] = restarts
    try:
        summary["commands_sha256"], summary["commands"] = cmdlog.command_hash(out / "log.lcm")
    except Exception as e:  # no log, or unreadable: the run says so
        summary["commands_sha256"] = None
        print(f"explore: could not hash the command stream: {e}", file=sys.stderr)
    summary["firmware_exit_status"] = fw_rc
    if fw_rc == 3:  # explore-firmware's own watchdog: the simulator fell silent (--peer-timeout-ms)
        summary["firmware_exit_reason"] = "the simulator fell silent (explore-firmware's peer timeout)"
    summary["odometry_bounds"] = bounds
    if controller is None:
        summary["firmware_last_line"] = _last_line(out / (restarts[-1]["log"] if restarts else "firmware.log"))
    else:
        summary["firmware_last_line"] = _last_line(out / "link.log")
        summary["controller_clock_hz"] = clock_hz
        summary["qemu_exit_status"] = qemu_rc
        summary["controller_last_line"] = _last_line(out / "controller.log") if (out / "controller.log").exists() else ""
        try:
            summary["step_instructions"] = stepcost.summarise(out / "stepcost.csv", clock_hz)
        except (stepcost.UsageError, OSError) as e:
            summary["step_instructions"] = None
            print(f"explore: no step costs: {e}", file=sys.stderr)
    try:  # the judgement against the truth: C-space classification, relation containment
        summary = grade.grade_summary(summary, worldmod.load(world), out / "log.lcm")
    except Exception as e:  # the run stands ungraded; say so rather than guess
        print(f"explore: could not grade the run: {e}", file=sys.stderr)
        summary["grading_error"] = str(e)
    summary_path.write_text(json.dumps(summary, indent=2) + "\n")
    picture = None
    try:
        from explore_tools import plot
        picture = plot.draw_run(out, world)
    except Exception as e:  # the run stands without its picture
        print(f"explore: could not draw the trajectory: {e}", file=sys.stderr)
    print_summary(out, summary, picture)
    if controller is not None and qemu_rc != 0:
        # QEMU ends with 0 on the launcher's signal; anything else is the controller's fault
        # status (port.h's PORT_FAULT_*) or the time limit (124)
        print(f"explore: the emulated controller ended with status {qemu_rc}: "
              f"{summary.get('controller_last_line') or 'no report'} (see {out / 'controller.log'})",
              file=sys.stderr)
        return 1
    return 0 if sim.returncode == 0 and fw_rc == 0 else 1


def run_loop(firmware: Path, out: Path, frames: int, seed: int, url: str, bad_packets: int) -> int:
    """Run one lockstep loop into ``out``; return 0 when every frame was answered."""
    out.mkdir(parents=True, exist_ok=False)
    env = dict(os.environ, LCM_DEFAULT_URL=url)
    # The wheel's real lcm-logger binary: its Python wrapper in the venv's bin does not pass
    # SIGINT on, so the log would be cut short.
    import lcm as _lcm
    logger_bin = Path(_lcm.__file__).resolve().parent.parent / "bin" / "lcm-logger"
    logger = subprocess.Popen([str(logger_bin), "--quiet", "--lcm-url", url,
                               str(out / "log.lcm")], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    # lcm-logger says nothing when it listens: wait for its file, then a little more.
    deadline = time.monotonic() + 5.0
    while not (out / "log.lcm").exists() and time.monotonic() < deadline and logger.poll() is None:
        time.sleep(0.02)
    time.sleep(0.3)
    fw = start_firmware(firmware, url, out / "firmware.log", ["--mode", "hold"])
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
        _wait_quiet(out / "log.lcm")  # let the logger write the last messages
        _stop(logger, signal.SIGINT, "lcm-logger")
    # Imported here: it needs the generated LCM types, which --help must not.
    from explore_tools import loopreport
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
    # The verdict is the frame source's own count (it saw every answer, or not); the log is
    # lcm-logger's recording, which can miss datagrams on a loaded machine (UDP): that is said,
    # not taken for a lost answer.
    answered_all = (src.get("misses") == 0 and src.get("frames_sent") is not None
                    and src.get("answered") == src.get("frames_sent"))
    ok = source.returncode == 0 and fw_rc == 0 and answered_all
    print()
    print(f"run directory     {out}")
    print(f"frames            {src.get('frames_sent')} sent, {src.get('answered')} answered, {src.get('misses')} missed "
          f"(the frame source's count)")
    print(f"log               {rep.frames} frames and {rep.answered} answers recorded by lcm-logger"
          + (f" ({len(rep.unanswered)} answers it did not record: datagrams it missed)" if rep.unanswered else ""))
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
        description="Explore a world: the exploration core (explore-firmware) and the simulator "
                    "(hostsim) in lockstep over LCM; leaves log, summary and picture in a run "
                    "directory and prints the summary.")
    ap.add_argument("--world", type=Path, default=DEFAULT_WORLD,
                    help=f"world file (default {DEFAULT_WORLD.relative_to(REPO)})")
    ap.add_argument("--seed", type=int, default=1, help="seed of all noise (default 1)")
    ap.add_argument("--out", type=Path, help="run directory to create (default: a new one under runs/)")
    ap.add_argument("--search", type=int, metavar="ID", help="search mode: look for landmark ID")
    ap.add_argument("--max-sim-time", type=float, metavar="S", help="end the run after S simulated seconds")
    ap.add_argument("--realtime", action="store_true", help="run at wall-clock speed, for watching live")
    ap.add_argument("--lcm-url", default=os.environ.get("EXPLORE_LCM_URL", DEFAULT_URL),
                    help=f"LCM URL (default {DEFAULT_URL})")
    ap.add_argument("--firmware", type=Path,
                    default=REPO / "build/host-release/firmware/platform/host/explore-firmware",
                    help="the explore-firmware binary (default: the host-release build)")
    ap.add_argument("--hostsim", type=Path, default=DEFAULT_HOSTSIM,
                    help="the hostsim binary (default: the host-release build)")
    ap.add_argument("--target", choices=["host", *TARGETS], default="host",
                    help="where the core runs: host (explore-firmware, the default), or the emulated "
                         "controller: qemu-m4f (Cortex-M4F, mps2-an386) or qemu-m3 (Cortex-M3, mps2-an385), "
                         "through explore-link")
    ap.add_argument("--image", type=Path, help="the controller image for --target qemu-* "
                    "(default: build/cortex-m4f or build/cortex-m3)")
    ap.add_argument("--link", type=Path, default=DEFAULT_LINK,
                    help="the explore-link binary (default: the host-release build)")
    ap.add_argument("--fault", action="append", metavar="NAME=VALUE", default=[],
                    help="inject a fault into the simulation, seeded (repeatable): hostsim's --fault, "
                         "e.g. frame_drop=0.05, vision_misrecognition=0.01, kidnap_at_s=300 (see hostsim --help)")
    ap.add_argument("--control", metavar="SCRIPT",
                    help="operator commands in simulated time, e.g. \"t=120 pause; t=150 resume; "
                         "t=400 return_home\" (explore, search ID, pause, resume, stop, return_home, estop, "
                         "reset; hostsim's --control)")
    ap.add_argument("--restart-at", type=float, metavar="S",
                    help="restart the controller mid-run: kill explore-firmware once its snapshot holds S "
                         "simulated seconds and start it again from the snapshot (--resume)")
    ap.add_argument("--cpus", metavar="H,F",
                    help="keep hostsim on CPU H and explore-firmware on CPU F (or both on one: --cpus C); "
                         "the default leaves them to the system (tools/bench measures the placements)")
    ap.add_argument("--frame-source", type=int, metavar="N",
                    help="bring-up: N synthetic frames from explore_tools.framesource instead of the simulator")
    ap.add_argument("--bad-packets", type=int, default=4,
                    help="with --frame-source: malformed packets to inject (default 4)")
    args = ap.parse_args(argv)
    if args.target != "host" and args.frame_source is not None:
        ap.error("--frame-source runs on the host firmware only")
    if args.restart_at is not None and args.restart_at <= 0:
        ap.error("--restart-at must be positive")
    cpus = None
    if args.cpus is not None:
        if args.target != "host":
            ap.error("--cpus places the host firmware; the emulated controller runs in QEMU")
        try:
            cpus = parse_cpus(args.cpus)
        except ValueError as e:
            ap.error(str(e))
    if args.target == "host" and not args.firmware.is_file():
        ap.error(f"no firmware binary at {args.firmware}; build it with "
                 "'cmake --preset host-release && cmake --build --preset host-release'")
    if args.frame_source is not None:
        if args.frame_source < 1:
            ap.error("--frame-source must be at least 1")
        out = args.out or _default_out("loop", args.seed)
        if out.exists():
            ap.error(f"run directory {out} exists already; give another --out")
        return run_loop(args.firmware, out, args.frame_source, args.seed, args.lcm_url, args.bad_packets)
    if not args.hostsim.is_file():
        ap.error(f"no hostsim binary at {args.hostsim}; build the host-release preset")
    if not args.world.exists():
        ap.error(f"no world file at {args.world}")
    out = args.out or _default_out(args.world.stem, args.seed)
    if out.exists():
        ap.error(f"run directory {out} exists already; give another --out")
    try:
        return run_sim(args.firmware, args.hostsim, args.world, out, args.seed, args.lcm_url,
                       args.search, args.max_sim_time, args.realtime, args.target, args.image, args.link,
                       args.fault, args.control, args.restart_at, cpus)
    except RuntimeError as e:
        print(f"explore: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
