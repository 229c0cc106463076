"""Reading explore-world/1 files in Python (the simulator's C++ loader validates them; this
reader only takes what the pictures need)."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Tuple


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


def load(path: Path) -> World:
    """The world in ``path`` (metres; angles converted to radians)."""
    d = json.loads(Path(path).read_text())
    if d.get("format") != "explore-world/1":
        raise ValueError(f"{path}: not an explore-world/1 file")
    return from_dict(d, Path(path).stem)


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
