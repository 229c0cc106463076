"""A lockstep source of synthetic sensor frames, for bring-up, tests and benchmarks.

Publishes ``explore.sensor_frame_t`` frames on the sensor channel and, for each, waits for the
``explore.motion_cmd_t`` with the same ``seq`` on the command channel (lockstep, as hostsim does:
docs/DESIGN.md#lockstep-and-its-timeout; a timeout is a counted miss). The frames come from a small synthetic world — a 10 m × 8 m room
with a pillar, five landmarks and a robot driving a circle — and are deterministic for a seed:
a plausible range ring and landmark observations whose errors lie within the paper's vision
bounds (|e_r| <= k_r·r², |e_β|, |e_φ| <= k_a·r; the simulator's defaults). Optionally injects malformed packets among them, to show that the firmware counts
them and carries on::

    python -m explore_tools.framesource --frames 2000 --bad-packets 4
    explore-framesource --help

Exit status: 0 when every frame (and every bad packet whose seq is readable) was answered
(with a stop, when ``--expect-stop``), 1 otherwise, 2 on bad usage.
"""
from __future__ import annotations

import argparse
import json
import math
import random
import sys
import time
from dataclasses import asdict, dataclass, field
from typing import Dict, Iterator, List, Optional, Sequence, Tuple

import lcm

from explore_tools import lcmtypes

#: The channel constants of this module (SENSOR_CHANNEL...) → their lcmtypes.channels names:
#: read from the generated types on first use (PEP 562 __getattr__ below), so that importing
#: the module and ``--help`` need no build.
_CHANNEL_CONSTANTS: Dict[str, str] = {
    "SENSOR_CHANNEL": "SENSOR", "CMD_CHANNEL": "CMD", "STATUS_CHANNEL": "STATUS"}


def __getattr__(name: str) -> str:
    if name in _CHANNEL_CONSTANTS:
        value = globals()[name] = getattr(lcmtypes.channels, _CHANNEL_CONSTANTS[name])
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

PERIOD_US = 100_000                   #: control period, µs (10 Hz, the simulator's default)
RANGE_BEAMS = 16                      #: beams of the synthetic ring (capacity: 32)
RANGE_MAX_M = 5.0                     #: the ring's maximum range, m
RANGE_NOISE_M = 0.01                  #: range beam noise, ±m
VISION_RANGE_M = 6.0                  #: landmarks recognised up to this distance, m
VISION_HALF_ANGLE_RAD = math.radians(80.0)
K_R_PER_M = 0.01                      #: range bound k_r·r², 1/m (±25 cm at 5 m, paper §5)
K_A_RAD_PER_M = math.radians(2.0)     #: angle bounds k_a·r, rad/m (±10° at 5 m, paper §5)
ODOM_NOISE_M = 0.002                  #: odometry noise per period, ±m
ODOM_NOISE_RAD = math.radians(0.2)    #: odometry heading noise per period, ±rad

#: Kinds of malformed packet, injected in this order, cyclically.
BAD_KINDS: Tuple[str, ...] = ("garbage", "nan_range", "truncated", "over_capacity")
#: Bad kinds whose seq the firmware can read, and which it therefore answers with a stop.
BAD_KINDS_ANSWERED = frozenset({"nan_range", "truncated", "over_capacity"})
#: The firmware's reject reason (explorer_status_t.REJECT_* name) for each bad kind.
BAD_KIND_REASON: Dict[str, str] = {
    "garbage": "decode", "truncated": "decode", "nan_range": "not_finite",
    "over_capacity": "obs_count",
}


def wrap_angle(a: float) -> float:
    """``a`` in radians, wrapped into [-π, π)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Landmark:
    """A landmark on an obstacle boundary: id, position (m) and facing (rad), world frame."""

    id: int
    x_m: float
    y_m: float
    facing_rad: float


@dataclass
class SyntheticWorld:
    """A fixed little world: a room (axis-aligned walls), one round pillar, five landmarks.

    The robot drives a circle of ``path_radius_m`` about ``path_center`` at ``speed_m_s``.
    Vision ignores occlusion (the frames only need to be plausible, not a simulation).
    """

    room: Tuple[float, float, float, float] = (0.0, 0.0, 10.0, 8.0)  # x0, y0, x1, y1, m
    pillar: Tuple[float, float, float] = (6.5, 4.0, 0.5)             # x, y, radius, m
    landmarks: Tuple[Landmark, ...] = (
        Landmark(1, 5.0, 0.0, math.pi / 2),        # south wall, facing north
        Landmark(2, 10.0, 4.0, math.pi),           # east wall, facing west
        Landmark(3, 5.0, 8.0, -math.pi / 2),       # north wall, facing south
        Landmark(4, 0.0, 4.0, 0.0),                # west wall, facing east
        Landmark(5, 6.0, 4.0, math.pi),            # pillar's west side, facing west
    )
    path_center: Tuple[float, float] = (3.5, 4.0)
    path_radius_m: float = 2.0
    speed_m_s: float = 0.3

    def pose(self, k: int) -> Tuple[float, float, float]:
        """True pose (x_m, y_m, theta_rad) at the end of period ``k``."""
        omega = self.speed_m_s / self.path_radius_m
        phi = omega * k * PERIOD_US * 1e-6
        x = self.path_center[0] + self.path_radius_m * math.cos(phi)
        y = self.path_center[1] + self.path_radius_m * math.sin(phi)
        return x, y, wrap_angle(phi + math.pi / 2)

    def ray_m(self, x: float, y: float, angle: float) -> float:
        """Distance from (x, y) along ``angle`` to the first wall or the pillar, m."""
        dx, dy = math.cos(angle), math.sin(angle)
        x0, y0, x1, y1 = self.room
        best = math.inf
        for wall, d, p in ((x0, dx, x), (x1, dx, x), (y0, dy, y), (y1, dy, y)):
            if d != 0.0:
                t = (wall - p) / d
                if t > 0.0:
                    best = min(best, t)
        cx, cy, r = self.pillar
        fx, fy = x - cx, y - cy
        b = fx * dx + fy * dy
        c = fx * fx + fy * fy - r * r
        disc = b * b - c
        if disc >= 0.0:
            t = -b - math.sqrt(disc)
            if t > 0.0:
                best = min(best, t)
        return best


def _bounded(rng: random.Random, value: float, bound: float) -> float:
    return value + rng.uniform(-bound, bound)


def synthetic_frame(world: SyntheticWorld, rng: random.Random, k: int, seq: int):
    """Frame ``k`` of ``world`` as an ``explore.sensor_frame_t`` with sequence number ``seq``.

    Draws from ``rng`` in a fixed order, so the same seed gives the same frames.
    """
    t = lcmtypes.sensor_frame_t
    msg = t()
    msg.seq = seq
    msg.utime = (k + 1) * PERIOD_US
    x, y, th = world.pose(k)
    px, py, pth = world.pose(k - 1)
    # Odometry: the true increment in the robot frame at the period's start, plus noise.
    c, s = math.cos(pth), math.sin(pth)
    gx, gy = x - px, y - py
    msg.dx_m = _bounded(rng, c * gx + s * gy, ODOM_NOISE_M)
    msg.dy_m = _bounded(rng, -s * gx + c * gy, ODOM_NOISE_M)
    msg.dtheta_rad = wrap_angle(_bounded(rng, wrap_angle(th - pth), ODOM_NOISE_RAD))

    msg.range_count = RANGE_BEAMS
    msg.range_max_m = RANGE_MAX_M
    ranges = [0.0] * t.MAX_RANGE_BEAMS
    for i in range(RANGE_BEAMS):
        true_r = world.ray_m(x, y, th + 2.0 * math.pi * i / RANGE_BEAMS)
        noisy = _bounded(rng, true_r, RANGE_NOISE_M)
        ranges[i] = RANGE_MAX_M if true_r >= RANGE_MAX_M else min(max(noisy, 0.0), RANGE_MAX_M)
    msg.range_m = ranges
    msg.bumper = False

    obs: List[object] = []
    for lm in world.landmarks:
        vx, vy = x - lm.x_m, y - lm.y_m
        r = math.hypot(vx, vy)
        bearing = wrap_angle(math.atan2(vy, vx) - lm.facing_rad)
        if r > VISION_RANGE_M or abs(bearing) > VISION_HALF_ANGLE_RAD:
            continue
        if len(obs) == t.MAX_OBSERVATIONS:
            break
        o = lcmtypes.landmark_observation_t()
        o.id = lm.id
        o.range_bound_m = K_R_PER_M * r * r
        o.bearing_bound_rad = K_A_RAD_PER_M * r
        o.heading_bound_rad = K_A_RAD_PER_M * r
        o.range_m = max(0.0, _bounded(rng, r, o.range_bound_m))
        o.bearing_rad = wrap_angle(_bounded(rng, bearing, o.bearing_bound_rad))
        o.heading_rad = wrap_angle(_bounded(rng, wrap_angle(th - lm.facing_rad),
                                            o.heading_bound_rad))
        obs.append(o)
    msg.obs_count = len(obs)
    msg.obs = obs + [lcmtypes.landmark_observation_t()
                     for _ in range(t.MAX_OBSERVATIONS - len(obs))]
    return msg


def synthetic_frames(seed: int, count: int, first_seq: int = 0,
                     world: Optional[SyntheticWorld] = None) -> Iterator[object]:
    """``count`` frames of the synthetic world, deterministic for ``seed``."""
    world = world or SyntheticWorld()
    rng = random.Random(seed)
    for k in range(count):
        yield synthetic_frame(world, rng, k, first_seq + k)


def bad_packet(kind: str, rng: random.Random, seq: int, template) -> bytes:
    """One malformed packet of ``kind`` (see BAD_KINDS); ``template`` is a good frame to spoil,
    re-numbered to ``seq`` (unused for garbage)."""
    t = lcmtypes.sensor_frame_t
    if kind == "garbage":
        data = bytes(rng.getrandbits(8) for _ in range(rng.randint(8, 300)))
        fingerprint = t._get_packed_fingerprint()
        if data[:8] == fingerprint:  # astronomically unlikely, but be exact
            data = bytes([data[0] ^ 0xFF]) + data[1:]
        return data
    msg = t.decode(template.encode())
    msg.seq = seq
    if kind == "nan_range":
        msg.range_m = list(msg.range_m)
        msg.range_m[0] = math.nan
        return msg.encode()
    if kind == "truncated":
        data = msg.encode()
        return data[:max(24, len(data) // 2)]
    if kind == "over_capacity":
        msg.obs_count = t.MAX_OBSERVATIONS + 1
        return msg.encode()
    raise ValueError(f"unknown bad packet kind {kind!r}")


@dataclass
class Item:
    """One packet of a run: a good frame, or a bad packet (kind set)."""

    data: bytes
    seq: Optional[int]          # the seq the firmware should answer, None if none
    kind: Optional[str] = None  # None for a good frame


def build_schedule(frames: int, seed: int, bad_packets: int = 0) -> List[Item]:
    """The packets of a run, in order: ``frames`` good frames with ``bad_packets`` malformed
    ones spread evenly among them. Sequence numbers count every packet that carries one."""
    world = SyntheticWorld()
    rng = random.Random(seed)
    bad_rng = random.Random(seed ^ 0x5EED_BAD)
    bad_at: Dict[int, int] = {}  # frame index → bad packets sent just before it
    for i in range(bad_packets):
        pos = ((i + 1) * frames) // (bad_packets + 1)
        bad_at[pos] = bad_at.get(pos, 0) + 1
    items: List[Item] = []
    seq = 0
    bad_index = 0
    last_frame = None
    for k in range(frames + 1):
        for _ in range(bad_at.get(k, 0)):
            kind = BAD_KINDS[bad_index % len(BAD_KINDS)]
            bad_index += 1
            template = last_frame or synthetic_frame(world, random.Random(seed), 0, 0)
            answered = kind in BAD_KINDS_ANSWERED
            items.append(Item(bad_packet(kind, bad_rng, seq, template),
                              seq if answered else None, kind))
            if answered:
                seq += 1
        if k == frames:
            break
        frame = synthetic_frame(world, rng, k, seq)
        last_frame = frame
        items.append(Item(frame.encode(), seq))
        seq += 1
    return items


@dataclass
class Report:
    """What one lockstep run did."""

    frames_sent: int = 0
    answered: int = 0
    misses: int = 0
    missed_seqs: List[int] = field(default_factory=list)
    bad_packets_sent: int = 0
    bad_by_kind: Dict[str, int] = field(default_factory=dict)
    bad_answered: int = 0
    bad_misses: int = 0
    bad_not_rejected: int = 0       # answers to bad frames that did not say FRAME_REJECTED_BRIDGE
    non_stop: int = 0               # answers with v or ω non-zero (counted, fatal with expect_stop)
    late_or_unexpected: int = 0     # answers for a seq not being waited for
    elapsed_s: float = 0.0
    frames_per_s: float = 0.0
    rtt_us_p50: Optional[float] = None
    rtt_us_p99: Optional[float] = None
    rtt_us_max: Optional[float] = None

    def ok(self, expect_stop: bool = False) -> bool:
        """Every frame and every readable bad packet answered (with stops, if asked)."""
        return (self.misses == 0 and self.bad_misses == 0 and self.bad_not_rejected == 0
                and (not expect_stop or self.non_stop == 0))

    def line(self) -> str:
        kinds = " ".join(f"{k}={v}" for k, v in sorted(self.bad_by_kind.items()))
        rtt = (f" rtt_p50={self.rtt_us_p50:.0f}us rtt_p99={self.rtt_us_p99:.0f}us"
               if self.rtt_us_p50 is not None else "")
        return (f"framesource: frames={self.frames_sent} answered={self.answered} "
                f"misses={self.misses} bad_packets={self.bad_packets_sent}"
                f"{' (' + kinds + ')' if kinds else ''} bad_answered={self.bad_answered} "
                f"bad_misses={self.bad_misses} non_stop={self.non_stop} "
                f"elapsed={self.elapsed_s:.3f}s rate={self.frames_per_s:.0f} frames/s{rtt}")


def _percentile(sorted_values: Sequence[float], q: float) -> float:
    i = min(len(sorted_values) - 1, max(0, int(math.ceil(q * len(sorted_values))) - 1))
    return float(sorted_values[i])


class LockstepRunner:
    """Publishes a schedule and waits for each answer, on one LCM connection."""

    def __init__(self, lcm_url: Optional[str] = None, sensor_channel: Optional[str] = None,
                 cmd_channel: Optional[str] = None, status_channel: Optional[str] = None):
        """The channels default to the project's (lcmtypes.channels SENSOR, CMD, STATUS)."""
        ch = lcmtypes.channels
        sensor_channel = ch.SENSOR if sensor_channel is None else sensor_channel
        cmd_channel = ch.CMD if cmd_channel is None else cmd_channel
        status_channel = ch.STATUS if status_channel is None else status_channel
        self.lc = lcm.LCM(lcm_url) if lcm_url else lcm.LCM()
        self.sensor_channel = sensor_channel
        self.status_channel = status_channel
        self._answers: Dict[int, object] = {}
        self._waiting: Optional[int] = None
        self._unexpected = 0
        self._status_seen = 0
        self.lc.subscribe(cmd_channel, self._on_cmd)
        self.lc.subscribe(status_channel, self._on_status)

    def _on_cmd(self, channel: str, data: bytes) -> None:
        try:
            msg = lcmtypes.motion_cmd_t.decode(data)
        except Exception:  # not a motion_cmd_t (wrong fingerprint, truncated): not ours
            self._unexpected += 1
            return
        if msg.seq != self._waiting or msg.seq in self._answers:
            self._unexpected += 1
            return
        self._answers[msg.seq] = msg

    def _on_status(self, channel: str, data: bytes) -> None:
        self._status_seen += 1

    def wait_for_firmware(self, timeout_s: float) -> bool:
        """Wait until a status message arrives (the firmware publishes one a second)."""
        deadline = time.monotonic() + timeout_s
        while self._status_seen == 0:
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self.lc.handle_timeout(max(1, int(left * 1000)))
        return True

    def _wait(self, seq: int, timeout_s: float):
        deadline = time.monotonic() + timeout_s
        while seq not in self._answers:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self.lc.handle_timeout(max(1, int(math.ceil(left * 1000))))
        return self._answers[seq]

    def run(self, schedule: Sequence[Item], timeout_ms: int) -> Report:
        rep = Report()
        rtts: List[float] = []
        timeout_s = timeout_ms / 1000.0
        start = time.perf_counter()
        for item in schedule:
            self._waiting = item.seq
            t0 = time.perf_counter()
            self.lc.publish(self.sensor_channel, item.data)
            if item.kind is not None:
                rep.bad_packets_sent += 1
                rep.bad_by_kind[item.kind] = rep.bad_by_kind.get(item.kind, 0) + 1
            else:
                rep.frames_sent += 1
            if item.seq is None:
                continue
            ans = self._wait(item.seq, timeout_s)
            if ans is None:
                if item.kind is None:
                    rep.misses += 1
                    if len(rep.missed_seqs) < 100:
                        rep.missed_seqs.append(item.seq)
                else:
                    rep.bad_misses += 1
                continue
            if ans.v_m_s != 0.0 or ans.omega_rad_s != 0.0:
                rep.non_stop += 1
            if item.kind is None:
                rep.answered += 1
                rtts.append((time.perf_counter() - t0) * 1e6)
            else:
                rep.bad_answered += 1
                if ans.frame_status != lcmtypes.motion_cmd_t.FRAME_REJECTED_BRIDGE:
                    rep.bad_not_rejected += 1
            del self._answers[item.seq]
        self._waiting = None
        rep.elapsed_s = time.perf_counter() - start
        rep.frames_per_s = rep.frames_sent / rep.elapsed_s if rep.elapsed_s > 0 else 0.0
        rep.late_or_unexpected = self._unexpected
        if rtts:
            rtts.sort()
            rep.rtt_us_p50 = _percentile(rtts, 0.50)
            rep.rtt_us_p99 = _percentile(rtts, 0.99)
            rep.rtt_us_max = rtts[-1]
        return rep


def run(frames: int = 100, seed: int = 1, timeout_ms: int = 200, bad_packets: int = 0,
        lcm_url: Optional[str] = None, sensor_channel: Optional[str] = None,
        cmd_channel: Optional[str] = None, status_channel: Optional[str] = None,
        wait_firmware_s: float = 0.0) -> Report:
    """Build the schedule and run it in lockstep against whatever answers on the bus (on the
    project's channels unless others are given)."""
    schedule = build_schedule(frames, seed, bad_packets)
    runner = LockstepRunner(lcm_url, sensor_channel, cmd_channel, status_channel)
    if wait_firmware_s > 0 and not runner.wait_for_firmware(wait_firmware_s):
        raise TimeoutError(f"no status message on {runner.status_channel} within {wait_firmware_s} s: "
                           "is explore-firmware running on this LCM URL?")
    return runner.run(schedule, timeout_ms)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m explore_tools.framesource",
        description="Publish synthetic sensor frames in lockstep with explore-firmware and "
                    "report how many were answered, and how fast.",
        epilog="Exit status: 0 if every frame (and every bad packet with a readable seq) was "
               "answered, 1 otherwise, 2 on bad usage. Multi-process LCM belongs in a private "
               "network namespace (tools/netns-run) or on a loopback multicast route.")
    p.add_argument("--lcm-url", default=None,
                   help="LCM provider URL (default: LCM's default, $LCM_DEFAULT_URL or "
                        "udpm://239.255.76.67:7667?ttl=0)")
    p.add_argument("--frames", type=int, default=100, help="good frames to send (default 100)")
    p.add_argument("--seed", type=int, default=1, help="seed of the synthetic frames (default 1)")
    p.add_argument("--timeout-ms", type=int, default=200,
                   help="wait this long for each answer before counting a miss (default 200)")
    p.add_argument("--bad-packets", type=int, default=0, metavar="K",
                   help="also inject K malformed packets, cycling through "
                        f"{', '.join(BAD_KINDS)} (default 0)")
    # None: the project's channels, read from the generated types only when running
    p.add_argument("--sensor-channel", default=None, metavar="NAME",
                   help="publish the frames here (default: the project's sensor channel, "
                        "lcm_types/channels.json's SENSOR)")
    p.add_argument("--cmd-channel", default=None, metavar="NAME",
                   help="read the answers here (default: the project's command channel, CMD)")
    p.add_argument("--status-channel", default=None, metavar="NAME",
                   help="wait for the firmware's status here (default: the project's status "
                        "channel, STATUS)")
    p.add_argument("--wait-firmware", type=float, default=0.0, metavar="S",
                   help="first wait up to S seconds for the firmware's status message "
                        "(default 0: start at once)")
    p.add_argument("--expect-stop", action="store_true",
                   help="fail if any answer is not a stop (v = ω = 0)")
    p.add_argument("--json", metavar="FILE", help="also write the report as JSON to FILE")
    p.add_argument("--quiet", action="store_true", help="no summary line")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    if args.frames < 0 or args.bad_packets < 0 or args.timeout_ms <= 0:
        print("framesource: --frames and --bad-packets must be >= 0, --timeout-ms > 0",
              file=sys.stderr)
        return 2
    try:
        rep = run(args.frames, args.seed, args.timeout_ms, args.bad_packets, args.lcm_url,
                  args.sensor_channel, args.cmd_channel, args.status_channel, args.wait_firmware)
    except TimeoutError as e:
        print(f"framesource: {e}", file=sys.stderr)
        return 1
    except lcmtypes.LcmTypesNotBuilt as e:  # its message says how to build them
        print(f"framesource: {e}", file=sys.stderr)
        return 2
    if not args.quiet:
        print(rep.line(), flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(asdict(rep), f, indent=2)
            f.write("\n")
    ok = rep.ok(args.expect_stop)
    if not ok and not args.quiet:
        print(f"framesource: FAILED (misses={rep.misses} bad_misses={rep.bad_misses} "
              f"bad_not_rejected={rep.bad_not_rejected} non_stop={rep.non_stop}; "
              f"first missed seqs {rep.missed_seqs[:10]})", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
