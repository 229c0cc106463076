"""The generated Python LCM types: every type round-trips, fixed arrays have their capacity,
and the schema's constants agree with the core's headers."""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any, Dict

import pytest

from explore_tools import lcmtypes

REPO = Path(__file__).resolve().parents[2]
CORE_INCLUDE = REPO / "firmware" / "core" / "include" / "explore"


def _type_of(name: str):
    return getattr(lcmtypes.explore, name.split(".")[-1])


def _scalar(typename: str, n: int) -> Any:
    """A deterministic value of LCM type `typename` that survives the wire exactly."""
    if typename == "boolean":
        return n % 2 == 1
    if typename in ("int8_t", "byte"):
        return (n * 7) % 100 - (0 if typename == "byte" else 50)
    if typename in ("int16_t", "int32_t", "int64_t"):
        if typename == "int16_t":
            return 1000 + n % 30000  # within the type however deep the nesting made n
        return {"int32_t": 100000, "int64_t": 10**12}[typename] + n
    if typename == "float":
        return n + 0.25  # exact in binary32
    if typename == "double":
        return n * 0.1 + 1e-9
    if typename == "string":
        return f"s{n}"
    raise AssertionError(f"unexpected LCM type {typename}")


def filled(cls, seed: int = 1, var_len: int = 3):
    """An instance of `cls` with every field set: scalars to distinct values, count fields of
    variable arrays to `var_len`, arrays filled to their length, nested types recursively."""
    msg = cls()
    counts = {d[0] for d in cls.__dimensions__ if d and isinstance(d[0], str)}
    for i, (name, typename, dims) in enumerate(
            zip(cls.__slots__, cls.__typenames__, cls.__dimensions__)):
        n = seed * 100 + i
        if dims is None:
            if name in counts:
                setattr(msg, name, var_len)
            elif typename.startswith("explore."):
                setattr(msg, name, filled(_type_of(typename), n))
            else:
                setattr(msg, name, _scalar(typename, n))
    for i, (name, typename, dims) in enumerate(
            zip(cls.__slots__, cls.__typenames__, cls.__dimensions__)):
        if dims is None:
            continue
        assert len(dims) == 1, "the schema uses one-dimensional arrays only"
        length = dims[0] if isinstance(dims[0], int) else getattr(msg, dims[0])
        if typename.startswith("explore."):
            value = [filled(_type_of(typename), seed * 100 + i * 10 + k) for k in range(length)]
        else:
            value = [_scalar(typename, seed * 100 + i * 10 + k) for k in range(length)]
        setattr(msg, name, value)
    return msg


def as_plain(msg) -> Any:
    if hasattr(msg, "__slots__") and hasattr(msg, "__typenames__"):
        return {name: as_plain(getattr(msg, name)) for name in msg.__slots__}
    if isinstance(msg, (list, tuple)):
        return [as_plain(v) for v in msg]
    if isinstance(msg, bytes):
        return list(msg)
    return msg


def test_every_type_is_exported():
    assert set(lcmtypes.ALL_TYPES) == set(lcmtypes.TYPE_NAMES)
    lcm_files = sorted(p.stem for p in (REPO / "lcm_types" / "explore").glob("*.lcm"))
    assert sorted(lcmtypes.TYPE_NAMES) == lcm_files
    for name in lcmtypes.TYPE_NAMES:
        assert getattr(lcmtypes, name) is getattr(lcmtypes.explore, name)
        assert name.endswith("_t")


@pytest.mark.parametrize("name", lcmtypes.TYPE_NAMES)
def test_round_trip(name):
    cls = lcmtypes.ALL_TYPES[name]
    msg = filled(cls)
    data = msg.encode()
    back = cls.decode(data)
    assert as_plain(back) == as_plain(msg)
    assert back.encode() == data


@pytest.mark.parametrize("name", lcmtypes.TYPE_NAMES)
def test_default_instance_round_trips(name):
    cls = lcmtypes.ALL_TYPES[name]
    data = cls().encode()
    assert as_plain(cls.decode(data)) == as_plain(cls())


@pytest.mark.parametrize("name", lcmtypes.TYPE_NAMES)
def test_decode_refuses_other_types(name):
    cls = lcmtypes.ALL_TYPES[name]
    other = (lcmtypes.truth_t if cls is not lcmtypes.truth_t else lcmtypes.motion_cmd_t)()
    with pytest.raises(ValueError):
        cls.decode(other.encode())


def test_fixed_arrays_have_their_capacity():
    f = lcmtypes.sensor_frame_t()
    assert len(f.range_m) == f.MAX_RANGE_BEAMS == 32
    assert len(f.obs) == f.MAX_OBSERVATIONS == 16
    assert all(isinstance(o, lcmtypes.landmark_observation_t) for o in f.obs)
    s = lcmtypes.explorer_status_t()
    assert len(s.landmarks) == s.MAX_LANDMARKS == 32
    assert len(s.packets_rejected_by_reason) == s.REJECT_REASONS == 16
    assert len(s.plan_landmarks) == s.MAX_PLAN_STEPS == 32
    # Fixed arrays keep their length whatever the count says.
    f.range_count = 3
    f.obs_count = 1
    assert len(lcmtypes.sensor_frame_t.decode(f.encode()).range_m) == 32


def test_the_decoded_types_have_no_strings_or_variable_arrays():
    for name in ("sensor_frame_t", "landmark_observation_t"):
        cls = lcmtypes.ALL_TYPES[name]
        assert "string" not in cls.__typenames__
        for dims in cls.__dimensions__:
            assert dims is None or all(isinstance(d, int) for d in dims)


def test_nan_survives_the_wire():
    f = lcmtypes.sensor_frame_t()
    f.range_m = [math.nan] + [0.0] * 31
    assert math.isnan(lcmtypes.sensor_frame_t.decode(f.encode()).range_m[0])


def _c_defines(path: Path) -> Dict[str, int]:
    text = path.read_text()
    return {m.group(1): int(m.group(2))
            for m in re.finditer(r"#define\s+(EXPLORE_\w+)\s+(\d+)\s*$", text, re.M)}


def _c_enum(path: Path, prefix: str) -> Dict[str, int]:
    text = path.read_text()
    return {m.group(1): int(m.group(2))
            for m in re.finditer(rf"\b{prefix}(\w+)\s*=\s*(-?\d+)", text)}


def test_capacities_match_the_core_config():
    cfg = _c_defines(CORE_INCLUDE / "config.h")
    assert lcmtypes.sensor_frame_t.MAX_RANGE_BEAMS == cfg["EXPLORE_MAX_RANGE_BEAMS"]
    assert lcmtypes.sensor_frame_t.MAX_OBSERVATIONS == cfg["EXPLORE_MAX_OBSERVATIONS"]
    assert lcmtypes.explorer_status_t.MAX_LANDMARKS >= cfg["EXPLORE_MAX_LANDMARKS"]
    assert lcmtypes.explorer_status_t.MAX_PLAN_STEPS == cfg["EXPLORE_MAX_PLAN_STEPS"]


def test_state_mode_and_travel_constants_match_the_core():
    states = _c_enum(CORE_INCLUDE / "frame.h", "EXPLORER_STATE_")
    assert states, "no explorer_state_t found in frame.h"
    for name, value in states.items():
        assert getattr(lcmtypes.motion_cmd_t, f"STATE_{name}") == value
    modes = _c_enum(CORE_INCLUDE / "explorer.h", "EXPLORER_MODE_")
    assert modes
    for name, value in modes.items():
        assert getattr(lcmtypes.explorer_status_t, f"MODE_{name}") == value
    travel = _c_enum(CORE_INCLUDE / "explorer.h", "EXPLORER_TRAVEL_")
    assert set(travel) == {"NONE", "PLANNED", "DIRECT", "REACTIVE", "FRONTIER", "HOME"}
    for name, value in travel.items():
        assert getattr(lcmtypes.explorer_status_t, f"TRAVEL_{name}") == value


def test_control_constants_match_the_core():
    cmds = _c_enum(CORE_INCLUDE / "explorer.h", "EXPLORER_CTL_")
    results = {k: v for k, v in cmds.items() if k in ("NONE", "ACCEPTED") or k.startswith("REFUSED_")}
    commands = {k: v for k, v in cmds.items() if k not in results}
    assert set(commands) == {"EXPLORE", "SEARCH", "PAUSE", "RESUME", "STOP", "RETURN_HOME", "ESTOP", "RESET"}
    for name, value in commands.items():
        assert getattr(lcmtypes.explore.control_t, f"CMD_{name}") == value
    for name, value in results.items():
        assert getattr(lcmtypes.explorer_status_t, f"CTL_{name}") == value
    for name, value in _c_enum(CORE_INCLUDE / "explorer.h", "EXPLORER_HOME_").items():
        assert getattr(lcmtypes.explorer_status_t, f"HOME_{name}") == value
    reasons = _c_enum(CORE_INCLUDE / "explorer.h", "EXPLORER_REASON_")
    assert reasons["STOPPED"] == lcmtypes.landmark_report_t.REASON_STOPPED


def test_reject_reasons_match_the_codec():
    codec = _c_enum(REPO / "firmware" / "platform" / "host" / "frame_codec.h", "FRAME_CODEC_")
    codec.pop("RESULT_COUNT")
    codec["NONE"] = codec.pop("OK")
    assert {f"REJECT_{k}": v for k, v in codec.items()} == {
        f"REJECT_{name.upper()}": code for code, name in lcmtypes.REJECT_NAMES.items()}
    assert max(lcmtypes.REJECT_NAMES) < lcmtypes.explorer_status_t.REJECT_REASONS
