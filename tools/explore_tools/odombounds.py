"""The odometry bounds of a run: what explore-firmware is told its odometry may be off by,
derived from the world's ``noise`` block so that they cover every draw of the simulator.

hostsim draws one frame's odometry error uniformly within ±odom_trans_frac of each of dx, dy
and within ±(odom_rot_frac·|dθ| + odom_rot_per_m·d) of dθ; a systematic error on top, when the
world has one (each wheel's radius off by up to odom_wheel_radius_frac, the wheelbase b, twice
the robot's radius, by up to odom_wheelbase_frac), adds at its worst w·(1 + t) to the
translation's fraction, w·|dθ|·b/2·(1 + t) to it absolutely, (w + e)/(1 - e) to the rotation's
fraction and 2w/(b·(1 - e)) rad to its error per metre. The core bounds it by (per frame, d in
mm, angles in BAM, 65536 to the turn)

    dx, dy:  d·trans_permille/1000 + trans_mm
    dθ:      |dθ|·rot_permille/1000 + d·rot_bam_per_m/1000 + rot_bam

and hostsim refuses a world its bounds do not cover (``check_odometry_bounds`` in
hostsim/src/world.cpp; :func:`covered` is the same rule). The launcher hands both programs the
same bounds: each term the core's default where that covers the world (so a world with the
default noise runs exactly as before), else the smallest per-mille or BAM/m value at or above
the noise.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Dict, List, Optional

#: The core's defaults (explorer_default_def): 3 % + 5 mm; 3 % + 100 BAM/m + 20 BAM.
DEFAULTS: Dict[str, int] = {"trans_permille": 30, "trans_mm": 5, "rot_permille": 30,
                            "rot_bam_per_m": 100, "rot_bam": 20}
BAM_PER_RAD = 65536.0 / (2.0 * math.pi)

# hostsim's defaults for what the rule reads (hostsim/src/world.hpp)
_NOISE_DEFAULTS = {"odom_trans_frac": 0.02, "odom_rot_frac": 0.02, "odom_rot_per_m_deg": 0.01 * 180.0 / math.pi,
                   "control_v_frac": 0.05, "control_omega_frac": 0.05, "odom_wheel_radius_frac": 0.0,
                   "odom_wheelbase_frac": 0.0}


def world_noise(world: dict) -> Dict[str, float]:
    """The most a parsed world's odometry is off by in one frame, in the core's terms (the
    module's docstring; hostsim's odometry_error_terms), and the most one frame travels, m."""
    noise = dict(_NOISE_DEFAULTS)
    noise.update({k: float(v) for k, v in (world.get("noise") or {}).items() if k in _NOISE_DEFAULTS})
    robot = world.get("robot") or {}
    max_speed = float(robot.get("max_speed", 0.5))
    max_turn = math.radians(float(robot.get("max_turn_deg_s", math.degrees(1.5))))
    b = 2.0 * float(robot.get("radius", 0.2))
    rate = float((world.get("sensors") or {}).get("control_rate_hz", 10.0))
    t, w, e = noise["odom_trans_frac"], noise["odom_wheel_radius_frac"], noise["odom_wheelbase_frac"]
    return {"trans_frac": t + w * (1.0 + t),
            "trans_abs_m": w * max_turn * (1.0 + noise["control_omega_frac"]) / rate * b / 2.0 * (1.0 + t),
            "rot_frac": noise["odom_rot_frac"] + (w + e) / (1.0 - e),
            "rot_per_m_rad": math.radians(noise["odom_rot_per_m_deg"]) + 2.0 * w / (b * (1.0 - e)),
            "frame_m": max_speed * (1.0 + noise["control_v_frac"]) / rate}


def covered(noise: Dict[str, float], b: Dict[str, int]) -> Optional[str]:
    """None when bounds ``b`` cover ``noise`` (world_noise), else which term they do not."""
    if noise["trans_frac"] > b["trans_permille"] / 1000.0:
        return "odom_trans_frac"
    if noise["trans_abs_m"] * 1000.0 > b["trans_mm"] - 1:
        return "odom_wheel_radius_frac"
    if noise["rot_frac"] > b["rot_permille"] / 1000.0:
        return "odom_rot_frac"
    slack = (b["rot_bam"] - 1) / BAM_PER_RAD / noise["frame_m"] if noise["frame_m"] > 0 else 0.0
    if noise["rot_per_m_rad"] > b["rot_bam_per_m"] / BAM_PER_RAD + slack:
        return "odom_rot_per_m_deg"
    return None


def _ceil(x: float) -> int:
    return int(math.ceil(x - 1e-9))


def _permille(frac: float) -> int:
    """The smallest per-mille p with frac <= p / 1000 as hostsim compares them (in doubles)."""
    p = _ceil(frac * 1000.0)
    return p + 1 if frac > p / 1000.0 else p


def bounds_for(world: dict) -> Dict[str, int]:
    """Bounds that cover the world's odometry noise: each term the default where that covers it."""
    noise = world_noise(world)
    b = dict(DEFAULTS)
    b["trans_permille"] = max(b["trans_permille"], _permille(noise["trans_frac"]))
    b["trans_mm"] = max(b["trans_mm"], _ceil(noise["trans_abs_m"] * 1000.0) + 1)
    b["rot_permille"] = max(b["rot_permille"], _permille(noise["rot_frac"]))
    if covered(noise, b) is not None:  # the per-metre term: beyond what the default and rot_bam cover
        b["rot_bam_per_m"] = max(b["rot_bam_per_m"], _ceil(noise["rot_per_m_rad"] * BAM_PER_RAD))
    assert covered(noise, b) is None
    return b


def load_bounds(world_path: Path) -> Dict[str, int]:
    from explore_tools import world as worldmod  # read as hostsim reads it (a byte order mark skipped)
    return bounds_for(worldmod.read_json(Path(world_path)))


def firmware_args(b: Dict[str, int]) -> List[str]:
    """explore-firmware's options for bounds ``b``."""
    return ["--odom-trans-permille", str(b["trans_permille"]), "--odom-trans-mm", str(b["trans_mm"]),
            "--odom-rot-permille", str(b["rot_permille"]), "--odom-rot-bam-per-m", str(b["rot_bam_per_m"]),
            "--odom-rot-bam", str(b["rot_bam"])]


def hostsim_args(b: Dict[str, int]) -> List[str]:
    """hostsim's options telling it the bounds the firmware was given."""
    return ["--odom-bound-trans-permille", str(b["trans_permille"]), "--odom-bound-trans-mm", str(b["trans_mm"]),
            "--odom-bound-rot-permille", str(b["rot_permille"]),
            "--odom-bound-rot-bam-per-m", str(b["rot_bam_per_m"]), "--odom-bound-rot-bam", str(b["rot_bam"])]
