"""Reading explore-world/1 files in Python (the simulator's C++ loader validates them; this
reader only takes what the pictures need).

The file itself is read as hostsim reads it (hostsim/src/world.cpp), so that a file one accepts
the other reads too and a file one refuses the other refuses with the same words: at most
16 MiB, UTF-8 with an optional byte order mark at the start (skipped), arrays and objects nested
at most 64 deep; a directory, an empty file, another encoding each have their own message,
``FILE: file: PROBLEM`` or ``FILE: line L, column C: PROBLEM``."""
from __future__ import annotations

import codecs
import json
import math
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional, Tuple

#: hostsim's limits (hostsim/src/world.hpp): file size, bytes, and nesting depth
MAX_FILE_BYTES = 16 << 20
MAX_DEPTH = 64

#: byte order marks that say a file is not UTF-8 (UTF-32 LE starts like UTF-16 LE: first)
_OTHER_BOMS = ((codecs.BOM_UTF32_LE, "UTF-32 (byte order mark FF FE 00 00)"),
               (codecs.BOM_UTF32_BE, "UTF-32 (byte order mark 00 00 FE FF)"),
               (codecs.BOM_UTF16_LE, "UTF-16 (byte order mark FF FE)"),
               (codecs.BOM_UTF16_BE, "UTF-16 (byte order mark FE FF)"))

#: a JSON string, or one bracket outside strings
_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"?|[\[\]{}]')


class WorldFileError(ValueError):
    """A file that is not a readable explore-world/1 file; the message is one line."""


@dataclass
class Obstacle:
    id: str
    kind: str                                   #: "opaque" or "transparent"
    polygon: Optional[List[Tuple[float, float]]] = None
    center: Optional[Tuple[float, float]] = None
    radius: float = 0.0


@dataclass
class Landmark:
    id: int
    obstacle: str
    position: Tuple[float, float]
    facing_rad: float


@dataclass
class World:
    name: str
    start: Tuple[float, float, float]
    radius: float
    obstacles: List[Obstacle] = field(default_factory=list)
    landmarks: List[Landmark] = field(default_factory=list)
    vision_range: float = 6.0                   #: m (sensors.vision_range)
    vision_half_angle_rad: float = math.radians(80.0)  #: sensors.vision_half_angle_deg

    def landmark(self, lid: int) -> Optional[Landmark]:
        return next((l for l in self.landmarks if l.id == lid), None)


def _position(text: str, offset: int) -> str:
    """"line L, column C" of the character at ``offset`` (both from 1, as hostsim gives them)."""
    line = text.count("\n", 0, offset) + 1
    line_start = text.rfind("\n", 0, offset) + 1
    return f"line {line}, column {offset - line_start + 1}"


def read_json(path: Path) -> Any:
    """The JSON document in ``path``, read and checked as hostsim reads it (the module's
    docstring); raises WorldFileError."""
    path = Path(path)
    if path.is_dir():
        raise WorldFileError(f"{path}: file: is a directory, not a world file")
    try:
        f = open(path, "rb")
    except OSError as e:
        raise WorldFileError(f"{path}: file: cannot open ({e.strerror or e})") from e
    with f:
        size = os.fstat(f.fileno())
        if stat.S_ISREG(size.st_mode) and size.st_size > MAX_FILE_BYTES:
            raise WorldFileError(f"{path}: file: is {size.st_size} bytes, "
                                 f"more than the limit of {MAX_FILE_BYTES} (16 MiB)")
        try:
            data = f.read(MAX_FILE_BYTES + 1)  # a stream has no size: one byte past the limit at most
        except OSError as e:
            raise WorldFileError(f"{path}: file: cannot read ({e.strerror or e})") from e
    if len(data) > MAX_FILE_BYTES:
        raise WorldFileError(f"{path}: file: is more than {MAX_FILE_BYTES} bytes, the limit (16 MiB)")
    if not data:
        raise WorldFileError(f"{path}: file: is empty")
    if data.startswith(codecs.BOM_UTF8):
        data = data[len(codecs.BOM_UTF8):]
        if not data:
            raise WorldFileError(f"{path}: file: holds only a UTF-8 byte order mark")
    else:
        for bom, name in _OTHER_BOMS:
            if data.startswith(bom):
                raise WorldFileError(f"{path}: file: is {name}; a world file is UTF-8")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise WorldFileError(f"{path}: file: is not UTF-8 (byte {e.start})") from e
    if not text.strip(" \t\r\n"):
        raise WorldFileError(f"{path}: file: holds only white space")
    depth = 0
    for m in _TOKENS.finditer(text):
        c = m.group()
        if c in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                raise WorldFileError(f"{path}: {_position(text, m.start())}: arrays and objects nested more than "
                                     f"{MAX_DEPTH} deep (the limit)")
        elif c in "]}":
            depth -= 1
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise WorldFileError(f"{path}: {_position(text, e.pos)}: malformed JSON: {e.msg}") from e


def load(path: Path) -> World:
    """The world in ``path`` (metres; angles converted to radians); raises WorldFileError (a
    ValueError) for a file that is not an explore-world/1 file."""
    d = read_json(path)
    if not isinstance(d, dict) or d.get("format") != "explore-world/1":
        raise WorldFileError(f"{path}: not an explore-world/1 file")
    try:
        return from_dict(d, Path(path).stem)
    except (KeyError, IndexError, TypeError, ValueError) as e:
        what = f"missing {e}" if isinstance(e, KeyError) else str(e)
        raise WorldFileError(f"{path}: not a valid explore-world/1 file ({what})") from e


def from_dict(d: dict, default_name: str = "world") -> World:
    """The world of an explore-world/1 document already parsed (``default_name`` when it names
    none)."""
    start = d["robot"]["start"]
    w = World(name=d.get("name", default_name),
              start=(float(start[0]), float(start[1]), math.radians(float(start[2]) if len(start) > 2 else 0.0)),
              radius=float(d["robot"].get("radius", 0.2)))
    sensors = d.get("sensors") or {}
    w.vision_range = float(sensors.get("vision_range", 6.0))
    w.vision_half_angle_rad = math.radians(float(sensors.get("vision_half_angle_deg", 80.0)))
    for o in d["obstacles"]:
        if "polygon" in o:
            w.obstacles.append(Obstacle(o["id"], o["kind"], polygon=[(float(x), float(y)) for x, y in o["polygon"]]))
        else:
            c = o["circle"]
            w.obstacles.append(Obstacle(o["id"], o["kind"], center=(float(c["center"][0]), float(c["center"][1])),
                                        radius=float(c["radius"])))
    for l in d["landmarks"]:
        w.landmarks.append(Landmark(int(l["id"]), l["obstacle"], (float(l["position"][0]), float(l["position"][1])),
                                    math.radians(float(l.get("facing_deg", 0.0)))))
    return w
