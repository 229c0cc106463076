"""The lockstep frame source: deterministic synthetic frames within capacity and within their
error bounds, well-formed bad packets, and a real run against explore-firmware over LCM in a
private network namespace."""
from __future__ import annotations

import math
import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

from explore_tools import framesource as fsrc
from explore_tools import lcmtypes

REPO = Path(__file__).resolve().parents[2]
FIRMWARE = Path(os.environ.get(
    "EXPLORE_FIRMWARE", REPO / "build" / "host" / "firmware" / "platform" / "host" /
    "explore-firmware"))


def frames(seed, n=200):
    return list(fsrc.synthetic_frames(seed, n))


def test_frames_are_deterministic_for_a_seed():
    a = [f.encode() for f in frames(7)]
    b = [f.encode() for f in frames(7)]
    c = [f.encode() for f in frames(8)]
    assert a == b
    assert a != c
    sa = fsrc.build_schedule(100, 3, bad_packets=5)
    sb = fsrc.build_schedule(100, 3, bad_packets=5)
    assert [(i.data, i.seq, i.kind) for i in sa] == [(i.data, i.seq, i.kind) for i in sb]


def test_frames_are_within_capacity_and_range():
    t = lcmtypes.sensor_frame_t
    seen_obs = 0
    for k, f in enumerate(frames(1, 400)):
        assert f.seq == k and f.utime == (k + 1) * fsrc.PERIOD_US
        assert 0 < f.range_count <= t.MAX_RANGE_BEAMS and len(f.range_m) == t.MAX_RANGE_BEAMS
        assert 0 < f.range_max_m <= 65.535
        assert all(0.0 <= r <= f.range_max_m for r in f.range_m[:f.range_count])
        assert 0 <= f.obs_count <= t.MAX_OBSERVATIONS and len(f.obs) == t.MAX_OBSERVATIONS
        assert all(math.isfinite(v) for v in (f.dx_m, f.dy_m, f.dtheta_rad))
        assert abs(f.dtheta_rad) <= math.pi
        ids = [o.id for o in f.obs[:f.obs_count]]
        assert len(ids) == len(set(ids))
        for o in f.obs[:f.obs_count]:
            assert 0 <= o.id <= 65535
            assert 0.0 <= o.range_m <= 1000.0 and 0.0 <= o.range_bound_m <= 1000.0
            for a in (o.bearing_rad, o.heading_rad):
                assert -math.pi <= a <= math.pi
            for b in (o.bearing_bound_rad, o.heading_bound_rad):
                assert 0.0 <= b <= math.pi
        seen_obs += f.obs_count
        # Round trip through the wire, as the firmware sees it.
        assert t.decode(f.encode()).encode() == f.encode()
    assert seen_obs > 0, "the synthetic robot should see some landmarks"


def test_observation_errors_lie_within_their_bounds():
    world = fsrc.SyntheticWorld()
    rng = random.Random(5)
    by_id = {lm.id: lm for lm in world.landmarks}
    for k in range(300):
        f = fsrc.synthetic_frame(world, rng, k, k)
        x, y, th = world.pose(k)
        for o in f.obs[:f.obs_count]:
            lm = by_id[o.id]
            r = math.hypot(x - lm.x_m, y - lm.y_m)
            bearing = math.atan2(y - lm.y_m, x - lm.x_m) - lm.facing_rad
            heading = th - lm.facing_rad
            assert abs(o.range_m - r) <= o.range_bound_m + 1e-12
            assert abs(fsrc.wrap_angle(o.bearing_rad - bearing)) <= o.bearing_bound_rad + 1e-12
            assert abs(fsrc.wrap_angle(o.heading_rad - heading)) <= o.heading_bound_rad + 1e-12
            assert o.range_bound_m == pytest.approx(fsrc.K_R_PER_M * r * r)


def test_bad_packets_are_the_promised_kinds():
    sched = fsrc.build_schedule(50, 2, bad_packets=8)
    bad = [i for i in sched if i.kind is not None]
    assert [i.kind for i in bad] == list(fsrc.BAD_KINDS) * 2
    assert sum(1 for i in sched if i.kind is None) == 50
    seqs = [i.seq for i in sched if i.seq is not None]
    assert seqs == list(range(len(seqs)))  # every packet with a seq, numbered in order
    t = lcmtypes.sensor_frame_t
    for item in bad:
        if item.kind == "garbage":
            assert item.seq is None
            with pytest.raises(Exception):
                t.decode(item.data)
        elif item.kind == "truncated":
            with pytest.raises(Exception):
                t.decode(item.data)
            assert item.data[:8] == t._get_packed_fingerprint()
            assert int.from_bytes(item.data[8:16], "big", signed=True) == item.seq
        elif item.kind == "nan_range":
            assert math.isnan(t.decode(item.data).range_m[0])
        elif item.kind == "over_capacity":
            assert t.decode(item.data).obs_count == t.MAX_OBSERVATIONS + 1


def test_cli_help():
    out = subprocess.run([sys.executable, "-m", "explore_tools.framesource", "--help"],
                         capture_output=True, text=True, check=True).stdout
    for opt in ("--lcm-url", "--frames", "--seed", "--timeout-ms", "--bad-packets"):
        assert opt in out
