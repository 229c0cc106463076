"""The channel registry: lcm_types/channels.json is the one place a channel name is written.

The build generates explore_channels.h (C), explore/channels.hpp (C++) and explore_channels.py
(Python, re-exported as lcmtypes.CHANNELS) from it. Checked: the three agree with the registry,
every channel's type is one of the project's LCM types, and no source outside the registry
spells a channel name in a string literal (code takes it from the generated constants).
"""
from __future__ import annotations

import json
import re
from pathlib import Path

from explore_tools import lcmtypes

REPO = Path(__file__).resolve().parents[2]
REGISTRY = REPO / "lcm_types" / "channels.json"
#: Where sources live that must take channel names from the generated constants.
SCANNED = ("firmware", "hostsim", "tools/explore_tools", "tools/tests", "tests")
SUFFIXES = {".c", ".h", ".cpp", ".hpp", ".py", ".txt", ".cmake", ".sh"}


def registry():
    doc = json.loads(REGISTRY.read_text())
    assert doc["format"] == "explore-channels/1"
    return doc["channels"]


def test_registry_is_well_formed():
    chs = registry()
    names = [c["name"] for c in chs]
    consts = [c["constant"] for c in chs]
    assert len(set(names)) == len(names) and len(set(consts)) == len(consts)
    for c in chs:
        assert c["type"] in lcmtypes.TYPE_NAMES, c
        assert (REPO / "lcm_types" / "explore" / f"{c['type']}.lcm").is_file(), c
        assert c["meaning"].strip(), c


def test_generated_python_matches_registry():
    chs = registry()
    assert list(lcmtypes.CHANNELS) == [c["name"] for c in chs]
    for c in chs:
        assert getattr(lcmtypes.channels, c["constant"]) == c["name"]
        got = lcmtypes.CHANNELS[c["name"]]
        assert (got.constant, got.type, got.source, got.sink, got.meaning) == \
            (c["constant"], c["type"], c["from"], c["to"], c["meaning"])
        assert lcmtypes.channels.CHANNEL_TYPES[c["name"]] == c["type"]


def test_generated_c_and_cpp_headers_match_registry():
    include = lcmtypes.types_dir().parent / "include"
    c_text = (include / "explore_channels.h").read_text()
    cpp_text = (include / "explore" / "channels.hpp").read_text()
    defines = dict(re.findall(r'^#define (EXPLORE_CHANNEL_[A-Z0-9_]+) "([^"]*)"$', c_text, re.M))
    constexprs = dict(re.findall(r'constexpr const char \*([A-Z0-9_]+) = "([^"]*)";', cpp_text))
    chs = registry()
    want_c, want_cpp = {}, {}
    for c in chs:
        want_c[f"EXPLORE_CHANNEL_{c['constant']}"] = c["name"]
        want_c[f"EXPLORE_CHANNEL_{c['constant']}_TYPE"] = c["type"]
        want_cpp[c["constant"]] = c["name"]
        want_cpp[f"{c['constant']}_TYPE"] = c["type"]
    assert defines == want_c
    assert constexprs == want_cpp
    assert re.search(rf"^#define EXPLORE_CHANNEL_COUNT {len(chs)}$", c_text, re.M)


def test_no_channel_name_spelled_outside_the_registry():
    names = "|".join(re.escape(c["name"]) for c in registry())
    # a channel name inside a string literal on one line ("...NAME...", '...NAME...'), or the
    # start of a pattern over channel names
    literal = re.compile(rf"""(["'])[^"'\n]*\b({names})\b[^"'\n]*\1""")
    prefix = re.compile(r"""["']EXPLORE_\(""")
    offenders = []
    for top in SCANNED:
        for path in sorted((REPO / top).rglob("*")):
            if not path.is_file() or (path.suffix not in SUFFIXES and path.name != "CMakeLists.txt"):
                continue
            if "__pycache__" in path.parts:
                continue
            for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                if literal.search(line) or prefix.search(line):
                    offenders.append(f"{path.relative_to(REPO)}:{n}: {line.strip()}")
    assert not offenders, "channel names spelled outside lcm_types/channels.json:\n" + "\n".join(offenders)
