#!/usr/bin/env python3
"""Generate the channel constants from lcm_types/channels.json, the one registry of LCM channels.

    gen_channels.py REGISTRY --c OUT.h --cpp OUT.hpp --python OUT.py

writes a C header (#define EXPLORE_CHANNEL_<C> "<name>", EXPLORE_CHANNEL_<C>_TYPE "<type>"), a
C++ header (explore::channels::<C>, <C>_TYPE, constexpr) and a Python module (the constants,
CHANNELS: name -> Channel, CHANNEL_TYPES: name -> type name). The build runs it; the outputs are
never committed. Exit 1 with one message on a registry that breaks its format.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

FORMAT = "explore-channels/1"
FIELDS = ("constant", "name", "type", "from", "to", "meaning")


def load(path: Path) -> list:
    doc = json.loads(path.read_text(encoding="utf-8"))
    if doc.get("format") != FORMAT:
        raise ValueError(f"format must be {FORMAT!r}")
    seen_c, seen_n = set(), set()
    out = []
    for i, ch in enumerate(doc["channels"]):
        if sorted(ch) != sorted(FIELDS):
            raise ValueError(f"channel {i}: fields must be {', '.join(FIELDS)}")
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", ch["constant"]):
            raise ValueError(f"channel {i}: constant {ch['constant']!r} is not UPPER_CASE")
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", ch["name"]):
            raise ValueError(f"channel {i}: name {ch['name']!r} is not UPPER_CASE")
        if not re.fullmatch(r"[a-z][a-z0-9_]*_t", ch["type"]):
            raise ValueError(f"channel {i}: type {ch['type']!r} is not an LCM type name")
        if ch["constant"] in seen_c or ch["name"] in seen_n:
            raise ValueError(f"channel {i}: {ch['constant']} / {ch['name']} given twice")
        seen_c.add(ch["constant"])
        seen_n.add(ch["name"])
        out.append(ch)
    return out


HEAD = "generated from lcm_types/channels.json by lcm_types/gen_channels.py; do not edit"


def c_header(chs: list) -> str:
    lines = [f"/* explore_channels.h: the LCM channels of the explorer ({HEAD}). */",
             "#ifndef EXPLORE_CHANNELS_H", "#define EXPLORE_CHANNELS_H", ""]
    for ch in chs:
        lines += [f"/* {ch['meaning']} ({ch['from']} -> {ch['to']}) */",
                  f"#define EXPLORE_CHANNEL_{ch['constant']} \"{ch['name']}\"",
                  f"#define EXPLORE_CHANNEL_{ch['constant']}_TYPE \"{ch['type']}\"", ""]
    lines += [f"#define EXPLORE_CHANNEL_COUNT {len(chs)}", "", "#endif"]
    return "\n".join(lines) + "\n"


def cpp_header(chs: list) -> str:
    lines = [f"// explore/channels.hpp: the LCM channels of the explorer ({HEAD}).",
             "#pragma once", "", "namespace explore {", "namespace channels {", ""]
    for ch in chs:
        lines += [f"/// {ch['meaning']} ({ch['from']} -> {ch['to']})",
                  f"inline constexpr const char *{ch['constant']} = \"{ch['name']}\";",
                  f"inline constexpr const char *{ch['constant']}_TYPE = \"{ch['type']}\";", ""]
    lines += [f"inline constexpr int COUNT = {len(chs)};", "", "} // namespace channels",
              "} // namespace explore"]
    return "\n".join(lines) + "\n"


def python_module(chs: list) -> str:
    lines = [f'"""The LCM channels of the explorer ({HEAD})."""',
             "from collections import namedtuple", "",
             'Channel = namedtuple("Channel", "constant name type source sink meaning")', ""]
    for ch in chs:
        lines.append(f"{ch['constant']} = {ch['name']!r}")
    lines += ["", "#: Channel name -> Channel, in registry order.", "CHANNELS = {"]
    for ch in chs:
        lines.append(f"    {ch['name']!r}: Channel({ch['constant']!r}, {ch['name']!r}, {ch['type']!r}, "
                     f"{ch['from']!r}, {ch['to']!r}, {ch['meaning']!r}),")
    lines += ["}", "", "#: Channel name -> LCM type name.",
              "CHANNEL_TYPES = {c.name: c.type for c in CHANNELS.values()}"]
    return "\n".join(lines) + "\n"


def write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("registry", type=Path)
    ap.add_argument("--c", type=Path)
    ap.add_argument("--cpp", type=Path)
    ap.add_argument("--python", type=Path)
    a = ap.parse_args(argv)
    try:
        chs = load(a.registry)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"gen_channels: {a.registry}: {e}", file=sys.stderr)
        return 1
    for path, fn in ((a.c, c_header), (a.cpp, cpp_header), (a.python, python_module)):
        if path is not None:
            write(path, fn(chs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
