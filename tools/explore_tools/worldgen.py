"""Generated worlds: families of explore-world/1 files drawn from a seed, each checked.

    explore-worldgen --family F --seed N --out FILE
    explore-worldgen --family F --seed N --count K --out-dir DIR     (seeds N .. N+K-1)
    explore-worldcheck FILE...

Families (robot radius 0.2 m, vision 6 m and ±80°, as the suite's worlds):

    rooms    2-6 rooms split from a rectangle by interior walls: thin slabs (0.1-0.2 m) ending
             0.05-0.25 m from the wall or slab they meet (one C-space obstacle with the room
             wall), each with a doorway 0.9-2.0 m wide; furniture in the rooms
    hall     a hall 25-40 m long and 6-10 m wide, pillars (circles, boxes) in one or two rows,
             alcoves (notches of the outer wall) with landmarks at their backs
    clutter  dense furniture, a third of it transparent, passages down to 1.0 m (2.5 robot
             diameters), and near-touching pairs (0.05-0.25 m apart: one C-space obstacle)
    concave  U, L and comb shapes (simple polygons) with landmarks in their mouths
    mixed    a rooms layout whose rooms hold concave pieces and clutter with near-touching pairs

Every world is drawn with ``random.Random`` seeded from the family and the seed (and the draw
number), so the same family and seed give the same bytes. A candidate is kept only when it
passes the check, else the next draw is made:

  - the hostsim loader accepts it (``test_world --validate``, found next to the hostsim build
    or given with ``--validator``);
  - every two contours are either closer than 0.3 m (one C-space obstacle) or at least 0.9 m
    apart (the robot passes), and the start has 0.6 m of clearance;
  - every landmark can be recognised from the free space the start reaches (the robot's disc
    + 5 cm, inside 92 % of the vision range and 5° inside the half angle, with a clear opaque
    line of sight); at most 32 landmarks, at most 16 recognisable from any one place.

``explore-worldcheck`` runs the same check on any world file and prints its C-space
components and how well each landmark can be recognised.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from shapely.geometry import LinearRing, Point, Polygon

from explore_tools import cspace
from explore_tools import world as worldmod

REPO = Path(__file__).resolve().parents[2]
FAMILIES = ("rooms", "hall", "clutter", "concave", "mixed")
ROBOT_RADIUS = 0.2
VISION_RANGE = 6.0
HALF_ANGLE_DEG = 80.0
MAX_LANDMARKS = 32          #: EXPLORE_MAX_LANDMARKS
MAX_VISIBLE = 16            #: sensor_frame_t.MAX_OBSERVATIONS
JOIN_MAX = 0.3              #: contours closer than this are meant to be one C-space obstacle
PASS_MIN = 0.9              #: any other two contours are at least this far apart
PASSAGE = 1.0               #: gap kept around furniture (2.5 robot diameters)
START_CLEARANCE = 0.6
MAX_DRAWS = 400


class Redraw(Exception):
    """This draw cannot make a good world: make the next one."""


def _r(x: float, nd: int = 3) -> float:
    v = round(float(x), nd)
    return 0.0 if v == 0 else v


def _rot(pts, ang: float, cx: float, cy: float):
    c, s = math.cos(ang), math.sin(ang)
    return [(_r(cx + c * x - s * y), _r(cy + s * x + c * y)) for x, y in pts]


def rect(x0, y0, x1, y1):
    return [(_r(x0), _r(y0)), (_r(x1), _r(y0)), (_r(x1), _r(y1)), (_r(x0), _r(y1))]


def box(cx, cy, w, h, ang=0.0):
    return _rot([(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)], ang, cx, cy)


@dataclass
class Ob:
    id: str
    kind: str
    poly: Optional[List[Tuple[float, float]]] = None
    center: Optional[Tuple[float, float]] = None
    radius: float = 0.0
    mouth_edges: Tuple[int, ...] = ()     #: edges inside a concave shape's mouth
    shape: str = ""                        #: box, circle, slab, U, L, comb, wall

    @property
    def geom(self):
        if self.poly is not None:
            return Polygon(self.poly)
        return Point(self.center).buffer(self.radius, quad_segs=32)

    def json(self) -> dict:
        d = {"id": self.id, "kind": self.kind}
        if self.poly is not None:
            d["polygon"] = [[x, y] for x, y in self.poly]
        else:
            d["circle"] = {"center": [self.center[0], self.center[1]], "radius": self.radius}
        return d


@dataclass
class Draft:
    """A world being drawn: the wall, obstacles, landmarks and what the family promised."""
    rng: random.Random
    wall: Optional[Ob] = None
    obs: List[Ob] = field(default_factory=list)
    landmarks: List[dict] = field(default_factory=list)
    start: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    meta: Dict[str, object] = field(default_factory=dict)
    counter: Dict[str, int] = field(default_factory=dict)

    def new_id(self, stem: str) -> str:
        self.counter[stem] = self.counter.get(stem, 0) + 1
        return f"{stem}{self.counter[stem]}"

    def gap(self, geom, skip: Sequence[str] = ()) -> float:
        """Least distance from ``geom`` to every contour (negative: outside the wall)."""
        d = math.inf
        if self.wall is not None:
            wg = self.wall.geom
            if not wg.contains(geom):
                return -1.0
            d = LinearRing(self.wall.poly).distance(geom)
        for o in self.obs:
            if o.id not in skip:
                d = min(d, o.geom.distance(geom))
        return d

    def try_add(self, ob: Ob, min_gap: float = PASSAGE) -> bool:
        if self.gap(ob.geom) >= min_gap:
            self.obs.append(ob)
            return True
        return False

    def furniture(self, stem: str, cx: float, cy: float, transparent_p: float,
                  size: Tuple[float, float] = (0.5, 1.6)) -> Ob:
        rng = self.rng
        kind = "transparent" if rng.random() < transparent_p else "opaque"
        if rng.random() < 0.35:
            r = _r(rng.uniform(0.2, 0.5), 2)
            return Ob(self.new_id(stem), kind, center=(_r(cx), _r(cy)), radius=r, shape="circle")
        w, h = rng.uniform(*size), rng.uniform(0.4, min(1.0, size[1]))
        ang = rng.choice([0.0, math.pi / 2, rng.uniform(0, math.pi)])
        return Ob(self.new_id(stem), kind, poly=box(cx, cy, w, h, ang), shape="box")


# ---------------------------------------------------------------------------------------------
# Landmarks

def _edges(poly):
    n = len(poly)
    return [(poly[i], poly[(i + 1) % n]) for i in range(n)]


def _ccw(poly) -> bool:
    return sum(x1 * y2 - x2 * y1 for (x1, y1), (x2, y2) in _edges(poly)) > 0


def _candidate_on(d: Draft, o: Ob, edge: Optional[int] = None, inward: bool = False,
                  span: Optional[Tuple[float, float, float, float]] = None):
    """(position, facing_deg) of a landmark on ``o``'s contour, facing out of it (into the room
    for the wall: ``inward``); on ``edge`` when given, within the box ``span`` when given."""
    rng = d.rng
    skew = rng.uniform(-25.0, 25.0)
    if o.poly is None:
        a = rng.uniform(0, 2 * math.pi)
        p = (o.center[0] + o.radius * math.cos(a), o.center[1] + o.radius * math.sin(a))
        return (_r(p[0]), _r(p[1])), _r(math.degrees(a) + skew, 1)
    edges = _edges(o.poly)
    if edge is None:
        choices = [i for i, (a, b) in enumerate(edges) if math.dist(a, b) >= 0.35]
        if span is not None:
            x0, y0, x1, y1 = span
            choices = [i for i in choices
                       if min(edges[i][0][0], edges[i][1][0]) <= x1 and max(edges[i][0][0], edges[i][1][0]) >= x0
                       and min(edges[i][0][1], edges[i][1][1]) <= y1 and max(edges[i][0][1], edges[i][1][1]) >= y0]
        if not choices:
            return None
        weights = [math.dist(*edges[i]) for i in choices]
        edge = rng.choices(choices, weights)[0]
    (ax, ay), (bx, by) = edges[edge]
    length = math.dist((ax, ay), (bx, by))
    if length < 0.2:
        return None
    lo, hi = 0.12 / length, 1 - 0.12 / length
    if span is not None:  # keep the point inside the span
        x0, y0, x1, y1 = span
        ts = []
        for t in [lo + k * (hi - lo) / 40 for k in range(41)]:
            px, py = ax + t * (bx - ax), ay + t * (by - ay)
            if x0 + 0.1 <= px <= x1 - 0.1 and y0 + 0.1 <= py <= y1 - 0.1:
                ts.append(t)
        if not ts:
            return None
        t = rng.choice(ts)
    else:
        t = rng.uniform(lo, hi) if hi > lo else 0.5
    px, py = ax + t * (bx - ax), ay + t * (by - ay)
    nx, ny = (by - ay) / length, -(bx - ax) / length   # outward for a counter-clockwise contour
    if not _ccw(o.poly):
        nx, ny = -nx, -ny
    if inward:
        nx, ny = -nx, -ny
    return (_r(px), _r(py)), _r(math.degrees(math.atan2(ny, nx)) + skew, 1)


def _world_doc(d: Draft, landmarks: Optional[List[dict]] = None, description: str = "") -> dict:
    obstacles = ([d.wall] if d.wall else []) + d.obs
    return {
        "format": "explore-world/1",
        "description": description,
        "robot": {"start": [_r(d.start[0]), _r(d.start[1]), _r(d.start[2], 1)], "radius": ROBOT_RADIUS},
        "sensors": {"vision_range": VISION_RANGE, "vision_half_angle_deg": HALF_ANGLE_DEG},
        "obstacles": [o.json() for o in obstacles],
        "landmarks": list(d.landmarks if landmarks is None else landmarks),
    }


class _Sight:
    """Free space and occluders of a draft's obstacles (landmarks do not change them)."""

    def __init__(self, d: Draft):
        w = worldmod.from_dict(_world_doc(d, []))
        self.world = w
        self.free = cspace.free_space(w)
        self.occ = cspace.occluders(w)

    def ok(self, lm: dict) -> bool:
        l = worldmod.Landmark(lm["id"], lm["obstacle"], tuple(lm["position"]), math.radians(lm["facing_deg"]))
        return len(cspace.sighting_points(self.world, l, self.free, self.occ, step=0.2)) >= 3


def add_landmark(d: Draft, sight: _Sight, o: Ob, tries: int = 8, **where) -> bool:
    """Put a landmark on ``o`` where the robot can recognise it (up to ``tries`` draws)."""
    if len(d.landmarks) >= MAX_LANDMARKS:
        return False
    for _ in range(tries):
        c = _candidate_on(d, o, **where)
        if c is None:
            continue
        lm = {"id": 0, "obstacle": o.id, "position": [c[0][0], c[0][1]], "facing_deg": c[1]}
        if sight.ok(lm):
            d.landmarks.append(lm)
            return True
    return False


def _number_landmarks(d: Draft) -> None:
    base = d.rng.choice([1, 1, 10, 100, 1000])
    for k, lm in enumerate(d.landmarks):
        lm["id"] = base + k


def _renumber_obstacles(d: Draft) -> None:
    """Obstacle ids numbered 1, 2, ... per stem in world order (draws that failed used some)."""
    import re
    count: Dict[str, int] = {}
    names: Dict[str, str] = {}
    for o in d.obs:
        stem = re.sub(r"\d+$", "", o.id)
        count[stem] = count.get(stem, 0) + 1
        names[o.id] = f"{stem}{count[stem]}"
    for o in d.obs:
        o.id = names[o.id]
    for lm in d.landmarks:
        lm["obstacle"] = names.get(lm["obstacle"], lm["obstacle"])
    for door in d.meta.get("doors", []):
        door["between"] = [names[i] for i in door["between"]]
    for pair in d.meta.get("near_pairs", []):
        pair[0], pair[1] = names[pair[0]], names[pair[1]]


def place_start(d: Draft, region: Optional[Tuple[float, float, float, float]] = None) -> None:
    rng = d.rng
    x0, y0, x1, y1 = region or d.wall.geom.bounds
    for _ in range(300):
        p = Point(rng.uniform(x0, x1), rng.uniform(y0, y1))
        if d.gap(p) >= ROBOT_RADIUS + START_CLEARANCE:
            d.start = (_r(p.x), _r(p.y), _r(rng.uniform(-180, 180), 1))
            return
    raise Redraw("no start with clearance")


def scatter(d: Draft, region, count: int, stem: str, transparent_p: float, tries: int = 60,
            size=(0.5, 1.6)) -> List[Ob]:
    """Up to ``count`` furniture pieces in the box ``region``, 1.0 m from everything."""
    x0, y0, x1, y1 = region
    placed = []
    for _ in range(count):
        for _ in range(tries):
            if x1 - x0 < 0.4 or y1 - y0 < 0.4:
                break
            ob = d.furniture(stem, d.rng.uniform(x0, x1), d.rng.uniform(y0, y1), transparent_p, size)
            if d.try_add(ob):
                placed.append(ob)
                break
    return placed


def near_pair(d: Draft, region, stem: str, transparent_p: float) -> Optional[Tuple[Ob, Ob]]:
    """Two pieces 0.05-0.25 m apart (one C-space obstacle), the pair 1.0 m from everything."""
    rng = d.rng
    x0, y0, x1, y1 = region
    for _ in range(60):
        a = d.furniture(stem, rng.uniform(x0, x1), rng.uniform(y0, y1), transparent_p)
        if d.gap(a.geom) < PASSAGE:
            continue
        want = rng.uniform(0.05, 0.25)
        ang = rng.uniform(0, 2 * math.pi)
        b0 = d.furniture(stem, 0.0, 0.0, transparent_p)
        ca = a.geom.centroid
        lo, hi = 0.0, 6.0   # distance of b's centre along the direction: bisect on the gap
        place = None
        for _ in range(40):
            mid = (lo + hi) / 2
            b = _moved(b0, ca.x + mid * math.cos(ang), ca.y + mid * math.sin(ang))
            g = a.geom.distance(b.geom)
            if g < want:
                lo = mid
            else:
                hi = mid
                place = b
        if place is None:
            continue
        g = a.geom.distance(place.geom)
        if not (0.04 <= g <= 0.27):
            continue
        d.obs.append(a)
        if d.gap(place.geom, skip=(a.id,)) >= PASSAGE:
            d.obs.append(place)
            return a, place
        d.obs.pop()
    return None


def _moved(o: Ob, cx: float, cy: float) -> Ob:
    if o.poly is None:
        return Ob(o.id, o.kind, center=(_r(cx), _r(cy)), radius=o.radius, shape=o.shape)
    c = Polygon(o.poly).centroid
    return Ob(o.id, o.kind, poly=[(_r(x - c.x + cx), _r(y - c.y + cy)) for x, y in o.poly], shape=o.shape)


# ---------------------------------------------------------------------------------------------
# Concave shapes, in local coordinates, counter-clockwise; mouth edges by index.

def shape_u(rng) -> Tuple[list, Tuple[int, ...]]:
    a = rng.uniform(0.3, 0.55)
    mouth = rng.uniform(1.5, 2.6)
    wu, du = mouth + 2 * a, rng.uniform(2.0, 3.8)
    pts = [(0, 0), (wu, 0), (wu, du), (wu - a, du), (wu - a, a), (a, a), (a, du), (0, du)]
    return pts, (3, 4, 5)


def shape_l(rng) -> Tuple[list, Tuple[int, ...]]:
    a = rng.uniform(0.3, 0.6)
    lx, ly = rng.uniform(2.0, 4.0), rng.uniform(2.0, 4.0)
    return [(0, 0), (lx, 0), (lx, a), (a, a), (a, ly), (0, ly)], (2, 3)


def shape_comb(rng) -> Tuple[list, Tuple[int, ...]]:
    a = rng.uniform(0.3, 0.5)
    k = rng.randint(3, 4)
    tw, g, tl = rng.uniform(0.3, 0.45), rng.uniform(1.5, 1.9), rng.uniform(1.3, 2.2)
    wc = k * tw + (k - 1) * g
    pts = [(0, 0), (wc, 0), (wc, a + tl)]
    mouth = []
    x = wc
    for t in range(k - 1):
        pts += [(x - tw, a + tl), (x - tw, a)]
        mouth += [len(pts) - 1]           # the tooth's inner side (down), then the gap's floor
        pts += [(x - tw - g, a)]
        mouth += [len(pts) - 1]
        pts += [(x - tw - g, a + tl)]
        x -= tw + g
    pts += [(0, a + tl)]
    # edge i runs from pts[i] to pts[i+1]: the edges ending at the gap floor and along it
    mouth_edges = tuple(sorted({i - 1 for i in mouth} | set(mouth)))
    return pts, mouth_edges


SHAPES = {"U": shape_u, "L": shape_l, "comb": shape_comb}


def place_concave(d: Draft, region, kind: str, tries: int = 80) -> Optional[Ob]:
    rng = d.rng
    x0, y0, x1, y1 = region
    for _ in range(tries):
        pts, mouth = SHAPES[kind](rng)
        c = Polygon(pts).centroid
        pts = [(x - c.x, y - c.y) for x, y in pts]
        ang = rng.choice([0, 90, 180, 270]) + rng.uniform(-20, 20)
        poly = _rot(pts, math.radians(ang), rng.uniform(x0, x1), rng.uniform(y0, y1))
        if not Polygon(poly).is_valid or min(math.dist(*e) for e in _edges(poly)) < 0.05:
            continue
        ob = Ob(d.new_id(kind.lower()), "opaque" if rng.random() < 0.8 else "transparent",
                poly=poly, mouth_edges=mouth, shape=kind)
        if d.try_add(ob, PASSAGE + 0.1):
            return ob
    return None


# ---------------------------------------------------------------------------------------------
# Families

def _rooms_layout(d: Draft, n: int, area: Tuple[float, float]) -> List[Tuple[float, float, float, float]]:
    """The outer wall and the interior slabs of ``n`` rooms; returns the rooms' boxes."""
    rng = d.rng
    total = n * rng.uniform(*area)
    aspect = rng.uniform(1.0, 1.7)
    W = _r(math.sqrt(total * aspect), 1)
    H = _r(total / W, 1)
    d.wall = Ob("walls", "opaque", poly=rect(0, 0, W, H), shape="wall")
    rooms = [(0.0, 0.0, W, H)]
    doors: List[dict] = []
    door_regions: List[Polygon] = []
    while len(rooms) < n:
        rooms.sort(key=lambda r: -((r[2] - r[0]) * (r[3] - r[1])))
        x0, y0, x1, y1 = rooms.pop(0)
        vertical = (x1 - x0) >= (y1 - y0)
        a0, a1 = (x0, x1) if vertical else (y0, y1)       # across the split
        b0, b1 = (y0, y1) if vertical else (x0, x1)       # along the new wall
        done = False
        for _ in range(30):
            t = _r(rng.uniform(0.1, 0.2), 2)
            c = _r(a0 + rng.uniform(0.36, 0.64) * (a1 - a0), 2)
            if c - t / 2 - a0 < 2.8 or a1 - (c + t / 2) < 2.8:
                continue
            g1, g2 = _r(rng.uniform(0.05, 0.25), 2), _r(rng.uniform(0.05, 0.25), 2)
            s0, s1 = b0 + g1, b1 - g2
            wd = _r(rng.uniform(0.9, 2.0), 2)
            if s1 - s0 < wd + 1.4:
                continue
            d0 = _r(rng.uniform(s0 + 0.7, s1 - 0.7 - wd), 2)
            pieces = [(s0, d0), (d0 + wd, s1)]
            mk = (lambda p, q: rect(c - t / 2, p, c + t / 2, q)) if vertical else \
                 (lambda p, q: rect(p, c - t / 2, q, c + t / 2))
            slabs = [Ob(d.new_id("slab"), "opaque", poly=mk(p, q), shape="slab") for p, q in pieces]
            door = Polygon(mk(d0, d0 + wd))
            # the new wall must keep clear of every earlier doorway, and earlier slabs of it
            if any(s.geom.distance(r) < PASS_MIN for s in slabs for r in door_regions):
                continue
            if any(o.geom.distance(door) < PASS_MIN - 1e-9 for o in d.obs):
                continue
            d.obs.extend(slabs)
            door_regions.append(door)
            doors.append({"between": [slabs[0].id, slabs[1].id], "width": wd})
            if vertical:
                rooms += [(x0, y0, c - t / 2, y1), (c + t / 2, y0, x1, y1)]
            else:
                rooms += [(x0, y0, x1, c - t / 2), (x0, c + t / 2, x1, y1)]
            done = True
            break
        if not done:
            raise Redraw("cannot split a room")
    rooms.sort()
    d.meta.update(rooms=len(rooms), doors=doors, size=[W, H])
    return [tuple(_r(v) for v in r) for r in rooms]


def _wall_landmarks(d: Draft, sight: _Sight, room, k: int) -> None:
    """``k`` landmarks on the boundary of ``room`` (the outer wall or a slab), facing in."""
    rng = d.rng
    x0, y0, x1, y1 = room
    for _ in range(k):
        for _ in range(12):
            side = rng.randrange(4)
            u = rng.uniform(0.25, 0.75)
            p = [(x0 + u * (x1 - x0), y0), (x1, y0 + u * (y1 - y0)), (x0 + u * (x1 - x0), y1),
                 (x0, y0 + u * (y1 - y0))][side]
            facing = [90.0, 180.0, -90.0, 0.0][side]
            owner = None
            for o in [d.wall] + d.obs:
                ring = LinearRing(o.poly) if o.poly is not None else None
                if ring is not None and ring.distance(Point(p)) < 1e-6:
                    owner = o
                    break
            if owner is None:   # a doorway or a slab's end gap
                continue
            lm = {"id": 0, "obstacle": owner.id, "position": [_r(p[0]), _r(p[1])],
                  "facing_deg": _r(facing + rng.uniform(-25, 25), 1)}
            if len(d.landmarks) < MAX_LANDMARKS and sight.ok(lm):
                d.landmarks.append(lm)
                break


def gen_rooms(d: Draft) -> str:
    rng = d.rng
    n = rng.randint(2, 6)
    rooms = _rooms_layout(d, n, (18.0, 32.0))
    for r in rooms:
        x0, y0, x1, y1 = r
        k = rng.randint(1, 2) if (x1 - x0) * (y1 - y0) > 14 else rng.randint(0, 1)
        scatter(d, (x0 + 1.3, y0 + 1.3, x1 - 1.3, y1 - 1.3), k, "furn", 0.3)
    room0 = rooms[rng.randrange(len(rooms))]
    place_start(d, (room0[0] + 0.8, room0[1] + 0.8, room0[2] - 0.8, room0[3] - 0.8))
    sight = _Sight(d)
    for r in rooms:
        _wall_landmarks(d, sight, r, rng.randint(1, 2))
    for o in d.obs:
        if o.shape != "slab":
            add_landmark(d, sight, o)
    return (f"{d.meta['rooms']} rooms, doorways "
            + ", ".join(f"{dd['width']:.2f}" for dd in d.meta["doors"]) + " m wide")


def gen_hall(d: Draft) -> str:
    rng = d.rng
    L, W = _r(rng.uniform(25.0, 40.0), 1), _r(rng.uniform(6.0, 10.0), 1)
    alcoves = []
    outline = []
    for side in ("bottom", "top"):
        xs = []
        x = rng.uniform(1.5, 4.0)
        while True:
            w = rng.uniform(1.5, 3.0)
            if x + w > L - 1.5:
                break
            if rng.random() < 0.45:
                xs.append((_r(x, 2), _r(x + w, 2), _r(rng.uniform(1.0, 2.5), 2)))
            x += w + rng.uniform(2.0, 6.0)
        alcoves += [(side, *a) for a in xs]
        if side == "bottom":
            outline.append((0.0, 0.0))
            for a, b, dep in xs:
                outline += [(a, 0.0), (a, -dep), (b, -dep), (b, 0.0)]
            outline.append((L, 0.0))
        else:
            outline.append((L, W))
            for a, b, dep in reversed(xs):
                outline += [(b, W), (b, W + dep), (a, W + dep), (a, W)]
            outline.append((0.0, W))
    if not alcoves:
        raise Redraw("a hall wants an alcove")
    d.wall = Ob("walls", "opaque", poly=[(_r(x), _r(y)) for x, y in outline], shape="wall")
    rows = [W / 2] if W < 8 else [W / 3, 2 * W / 3]
    for y in rows:
        x = rng.uniform(2.5, 4.5)
        spacing = rng.uniform(3.5, 6.0)
        while x < L - 2.5:
            cx, cy = x + rng.uniform(-0.3, 0.3), y + rng.uniform(-0.3, 0.3)
            kind = "transparent" if rng.random() < 0.2 else "opaque"
            if rng.random() < 0.5:
                ob = Ob(d.new_id("pillar"), kind, center=(_r(cx), _r(cy)), radius=_r(rng.uniform(0.2, 0.45), 2),
                        shape="circle")
            else:
                s = rng.uniform(0.4, 0.8)
                ob = Ob(d.new_id("pillar"), kind, poly=box(cx, cy, s, s, rng.choice([0.0, math.pi / 4])), shape="box")
            d.try_add(ob)
            x += spacing
    place_start(d, (0.8, 0.8, min(4.0, L / 4), W - 0.8))
    sight = _Sight(d)
    for side, a, b, dep in alcoves:   # at the back of each alcove: seen only from near it
        y = -dep if side == "bottom" else W + dep
        lm = {"id": 0, "obstacle": "walls", "position": [_r(rng.uniform(a + 0.3, b - 0.3)), _r(y)],
              "facing_deg": _r((90.0 if side == "bottom" else -90.0) + rng.uniform(-20, 20), 1)}
        if len(d.landmarks) < MAX_LANDMARKS and sight.ok(lm):
            d.landmarks.append(lm)
    for _ in range(max(2, int(L // 8))):
        add_landmark(d, sight, d.wall, inward=True)
    pillars = list(d.obs)
    rng.shuffle(pillars)
    for o in pillars:
        add_landmark(d, sight, o)
    d.meta.update(length=L, width=W, alcoves=len(alcoves), pillars=len(d.obs))
    return f"hall {L:.1f} m x {W:.1f} m, {len(d.obs)} pillars, {len(alcoves)} alcoves"


def gen_clutter(d: Draft) -> str:
    rng = d.rng
    W, H = _r(rng.uniform(12.0, 18.0), 1), _r(rng.uniform(9.0, 13.0), 1)
    d.wall = Ob("walls", "opaque", poly=rect(0, 0, W, H), shape="wall")
    inner = (1.5, 1.5, W - 1.5, H - 1.5)
    pairs = []
    for _ in range(rng.randint(2, 4)):
        p = near_pair(d, inner, "piece", 0.35)
        if p:
            pairs.append([p[0].id, p[1].id, _r(p[0].geom.distance(p[1].geom))])
    if not pairs:
        raise Redraw("no near-touching pair")
    scatter(d, inner, rng.randint(12, 20), "piece", 0.35, tries=80, size=(0.5, 1.4))
    place_start(d, (0.8, 0.8, W - 0.8, H - 0.8))
    sight = _Sight(d)
    pieces = list(d.obs)
    rng.shuffle(pieces)
    for o in pieces:
        if rng.random() < 0.8:
            add_landmark(d, sight, o)
    for _ in range(rng.randint(2, 3)):
        add_landmark(d, sight, d.wall, inward=True)
    d.meta.update(near_pairs=pairs, pieces=len(d.obs),
                  transparent=sum(1 for o in d.obs if o.kind == "transparent"))
    return (f"clutter {W:.1f} m x {H:.1f} m, {len(d.obs)} pieces "
            f"({d.meta['transparent']} transparent), {len(pairs)} near-touching pairs")


def _concave_landmarks(d: Draft, sight: _Sight, o: Ob) -> None:
    for _ in range(d.rng.randint(1, 2)):
        edge = d.rng.choice(o.mouth_edges)
        add_landmark(d, sight, o, edge=edge)
    if d.rng.random() < 0.6:
        add_landmark(d, sight, o)


def gen_concave(d: Draft) -> str:
    rng = d.rng
    W, H = _r(rng.uniform(15.0, 20.0), 1), _r(rng.uniform(11.0, 14.0), 1)
    d.wall = Ob("walls", "opaque", poly=rect(0, 0, W, H), shape="wall")
    inner = (2.5, 2.5, W - 2.5, H - 2.5)
    kinds = ["U", "L", "comb"] + rng.sample(["U", "L", "comb"], rng.randint(0, 1))
    rng.shuffle(kinds)
    shapes = []
    for k in kinds:
        o = place_concave(d, inner, k)
        if o is None:
            raise Redraw(f"no room for a {k}")
        shapes.append(o)
    scatter(d, (1.5, 1.5, W - 1.5, H - 1.5), rng.randint(0, 2), "box", 0.3)
    place_start(d, (0.8, 0.8, W - 0.8, H - 0.8))
    sight = _Sight(d)
    for o in shapes:
        _concave_landmarks(d, sight, o)
    for o in d.obs:
        if o.shape in ("box", "circle"):
            add_landmark(d, sight, o)
    for _ in range(rng.randint(2, 3)):
        add_landmark(d, sight, d.wall, inward=True)
    d.meta.update(shapes=[o.shape for o in shapes])
    return f"concave {W:.1f} m x {H:.1f} m: " + ", ".join(o.shape for o in shapes)


def gen_mixed(d: Draft) -> str:
    rng = d.rng
    n = rng.randint(2, 4)
    rooms = _rooms_layout(d, n, (40.0, 60.0))
    contents = []
    for r in rooms:
        x0, y0, x1, y1 = r
        inner = (x0 + 2.3, y0 + 2.3, x1 - 2.3, y1 - 2.3)
        what = rng.choice(["concave", "clutter", "furniture"])
        if what == "concave" and inner[2] > inner[0] and inner[3] > inner[1]:
            o = place_concave(d, inner, rng.choice(["U", "L", "comb"]))
            if o is not None:
                contents.append(o.shape)
        elif what == "clutter":
            if near_pair(d, (x0 + 1.3, y0 + 1.3, x1 - 1.3, y1 - 1.3), "piece", 0.35):
                contents.append("near pair")
        scatter(d, (x0 + 1.3, y0 + 1.3, x1 - 1.3, y1 - 1.3), rng.randint(1, 3), "piece", 0.35)
    shapes = [o.shape for o in d.obs if o.shape in SHAPES]
    if not shapes or "near pair" not in contents:
        raise Redraw("mixed wants a concave piece and a near-touching pair")
    room0 = rooms[rng.randrange(len(rooms))]
    place_start(d, (room0[0] + 0.8, room0[1] + 0.8, room0[2] - 0.8, room0[3] - 0.8))
    sight = _Sight(d)
    for r in rooms:
        _wall_landmarks(d, sight, r, 1)
    others = [o for o in d.obs if o.shape != "slab"]
    rng.shuffle(others)
    for o in others:
        if o.shape in SHAPES:
            _concave_landmarks(d, sight, o)
        else:
            add_landmark(d, sight, o)
    d.meta.update(shapes=shapes, contents=contents)
    return (f"mixed: {d.meta['rooms']} rooms (doorways "
            + ", ".join(f"{dd['width']:.2f}" for dd in d.meta["doors"]) + " m) with "
            + ", ".join(contents))


GENERATORS: Dict[str, Callable[[Draft], str]] = {
    "rooms": gen_rooms, "hall": gen_hall, "clutter": gen_clutter, "concave": gen_concave,
    "mixed": gen_mixed}


# ---------------------------------------------------------------------------------------------
# Checking

def find_validator(explicit: Optional[Path] = None) -> Optional[Path]:
    """The hostsim loader's command-line validator (test_world --validate)."""
    cands: List[Path] = []
    if explicit is not None:
        return Path(explicit)
    if os.environ.get("EXPLORE_TEST_WORLD"):
        cands.append(Path(os.environ["EXPLORE_TEST_WORLD"]))
    if os.environ.get("EXPLORE_HOSTSIM"):
        cands.append(Path(os.environ["EXPLORE_HOSTSIM"]).resolve().parents[1] / "tests" / "hostsim" / "test_world")
    for preset in ("host-release", "host", "gen"):
        cands.append(REPO / "build" / preset / "tests" / "hostsim" / "test_world")
    cands += sorted((REPO / "build").glob("*/tests/hostsim/test_world"))
    return next((c for c in cands if c.is_file()), None)


def validate_files(paths: Sequence[Path], validator: Path) -> Dict[str, str]:
    """The loader's verdict per file: "ok" or its error line."""
    res = subprocess.run([str(validator), "--validate", *map(str, paths)], capture_output=True,
                         text=True, timeout=120)
    out: Dict[str, str] = {}
    for line in res.stdout.splitlines():
        if line.startswith("ok  "):
            out[line[4:].split(":")[0]] = "ok"
        elif line.startswith("BAD "):
            msg = line[4:]
            for p in paths:
                if msg.startswith(str(p)):
                    out[str(p)] = msg
    for p in paths:
        out.setdefault(str(p), f"no verdict from {validator}: {res.stdout[-300:]} {res.stderr[-300:]}")
    return out


def check_world(w: worldmod.World, want_band: bool = True) -> List[str]:
    """Problems of a world (empty: good): gaps, start clearance, reachability, counts."""
    problems = []
    if len(w.landmarks) > MAX_LANDMARKS:
        problems.append(f"{len(w.landmarks)} landmarks, at most {MAX_LANDMARKS}")
    if len({l.id for l in w.landmarks}) != len(w.landmarks):
        problems.append("landmark ids repeat")
    if want_band:
        for (a, b), g in cspace.pair_distances(w).items():
            if JOIN_MAX <= g < PASS_MIN:
                problems.append(f"contours of {a} and {b} are {g:.3f} m apart "
                                f"(neither joined below {JOIN_MAX} nor passable from {PASS_MIN})")
    if cspace.start_clearance(w) < START_CLEARANCE - 1e-6:
        problems.append(f"start has {cspace.start_clearance(w):.2f} m of clearance")
    free, occ = cspace.free_space(w), cspace.occluders(w)
    if free.is_empty:
        problems.append("the start is not in free space")
        return problems
    for lm in w.landmarks:
        if len(cspace.sighting_points(w, lm, free, occ, step=0.2)) == 0:
            problems.append(f"landmark {lm.id} on {lm.obstacle} cannot be recognised from anywhere "
                            "the robot reaches")
    if len(w.landmarks) > MAX_VISIBLE:
        most = int(cspace.visible_from(w, cspace._grid(free, 0.5), occ).max(initial=0))
        if most > MAX_VISIBLE:
            problems.append(f"{most} landmarks recognisable from one place, at most {MAX_VISIBLE}")
    return problems


def dumps(doc: dict) -> str:
    """The world as text: one obstacle or landmark a line, keys in a fixed order."""
    one = lambda v: json.dumps(v, separators=(", ", ": "))
    lines = ["{"]
    keys = list(doc)
    for i, k in enumerate(keys):
        comma = "," if i < len(keys) - 1 else ""
        v = doc[k]
        if isinstance(v, list):
            lines.append(f"  {json.dumps(k)}: [")
            lines += [f"    {one(x)}{',' if j < len(v) - 1 else ''}" for j, x in enumerate(v)]
            lines.append(f"  ]{comma}")
        else:
            lines.append(f"  {json.dumps(k)}: {one(v)}{comma}")
    lines.append("}")
    return "\n".join(lines) + "\n"


@dataclass
class Generated:
    text: str           #: the file's content
    doc: dict
    meta: dict          #: what the family promised (rooms, doors, length, near pairs, shapes)
    draws: int          #: draws made until one passed


def generate(family: str, seed: int, validator: Optional[Path] = None, validate: bool = True) -> Generated:
    """The world of ``family`` and ``seed`` (the first draw that passes the check)."""
    if family not in GENERATORS:
        raise ValueError(f"unknown family {family!r}; one of {', '.join(FAMILIES)}")
    vbin = find_validator(validator) if validate else None
    if validate and vbin is None:
        raise RuntimeError("no hostsim world validator (build/<preset>/tests/hostsim/test_world): "
                           "build a preset with tests, or pass --validator, or --no-validate")
    last = ""
    for draw in range(MAX_DRAWS):
        rng = random.Random(f"explore-worldgen/{family}/{seed}/{draw}")
        d = Draft(rng)
        try:
            desc = GENERATORS[family](d)
        except Redraw as e:
            last = str(e)
            continue
        if len(d.landmarks) < 3:
            last = "fewer than 3 landmarks"
            continue
        _number_landmarks(d)
        _renumber_obstacles(d)
        doc = _world_doc(d, description=f"generated: family {family}, seed {seed}: {desc}")
        problems = check_world(worldmod.from_dict(doc, f"{family}-{seed}"))
        if problems:
            last = problems[0]
            continue
        text = dumps(doc)
        if vbin is not None:
            with tempfile.TemporaryDirectory(prefix="worldgen-") as tmp:
                f = Path(tmp) / f"{family}-{seed}.json"
                f.write_text(text)
                verdict = validate_files([f], vbin)[str(f)]
            if verdict != "ok":
                last = verdict
                continue
        meta = dict(d.meta, family=family, seed=seed, draw=draw)
        return Generated(text, doc, meta, draw + 1)
    raise RuntimeError(f"no good {family} world for seed {seed} in {MAX_DRAWS} draws (last: {last})")


def write_world(family: str, seed: int, out: Path, validator: Optional[Path] = None,
                validate: bool = True) -> Generated:
    g = generate(family, seed, validator, validate)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(g.text)
    return g


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="explore-worldgen",
        description="Generate explore-world/1 files of a family from a seed (deterministic), each "
                    "checked: the hostsim loader accepts it, every landmark can be recognised from "
                    "where the robot can go.")
    ap.add_argument("--family", required=True, choices=FAMILIES)
    ap.add_argument("--seed", type=int, required=True, help="the seed (the first with --count)")
    ap.add_argument("--out", type=Path, help="the world file to write")
    ap.add_argument("--count", type=int, help="a batch: this many worlds, seeds SEED..SEED+COUNT-1")
    ap.add_argument("--out-dir", type=Path, help="with --count: the folder (files FAMILY-SEED.json)")
    ap.add_argument("--validator", type=Path, help="test_world binary of the hostsim loader "
                                                   "(default: found in build/)")
    ap.add_argument("--no-validate", action="store_true", help="skip the hostsim loader's check")
    args = ap.parse_args(argv)
    if args.count is None and args.out is None:
        ap.error("give --out FILE (or --count K --out-dir DIR)")
    if args.count is not None and args.out_dir is None:
        ap.error("--count needs --out-dir")
    jobs = ([(args.seed, args.out)] if args.count is None else
            [(args.seed + k, args.out_dir / f"{args.family}-{args.seed + k}.json") for k in range(args.count)])
    try:
        for seed, out in jobs:
            g = write_world(args.family, seed, out, args.validator, not args.no_validate)
            print(f"{out}: {g.doc['description']} ({len(g.doc['landmarks'])} landmarks, "
                  f"{len(g.doc['obstacles'])} obstacles, draw {g.draws})", flush=True)
    except (RuntimeError, ValueError) as e:
        print(f"explore-worldgen: {e}", file=sys.stderr)
        return 1
    return 0


def check_main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="explore-worldcheck",
        description="Check world files: the hostsim loader accepts them; print the C-space "
                    "components and how each landmark can be recognised from free space.")
    ap.add_argument("files", nargs="+", type=Path)
    ap.add_argument("--validator", type=Path, help="test_world binary (default: found in build/)")
    ap.add_argument("--no-validate", action="store_true", help="skip the hostsim loader")
    ap.add_argument("--no-band", action="store_true",
                    help=f"do not ask contours to be < {JOIN_MAX} m or >= {PASS_MIN} m apart")
    args = ap.parse_args(argv)
    vbin = None if args.no_validate else find_validator(args.validator)
    if not args.no_validate and vbin is None:
        print("explore-worldcheck: no hostsim world validator found (build a preset with tests "
              "or give --validator; --no-validate to skip)", file=sys.stderr)
        return 2
    verdicts = validate_files(args.files, vbin) if vbin else {}
    bad = 0
    for f in args.files:
        print(f"== {f}")
        v = verdicts.get(str(f), "not validated")
        print(f"hostsim loader: {v}")
        if v not in ("ok", "not validated"):
            bad += 1
            continue
        w = worldmod.load(f)
        comps = cspace.component_list(w)
        wid = cspace.wall_id(w)
        print(f"C-space obstacles: {len(comps)} from {len(w.obstacles)} obstacles "
              f"(joined below {2 * w.radius:.2f} m)")
        for c in comps:
            tag = " (the room wall's)" if wid in c else ""
            if len(c) > 1 or tag:
                print(f"  {' + '.join(c)}{tag}")
        singles = [c[0] for c in comps if len(c) == 1 and wid not in c]
        if singles:
            print(f"  alone: {', '.join(singles)}")
        reach = cspace.reachability(w)
        for lm in w.landmarks:
            n = reach[lm.id]
            print(f"  landmark {lm.id:>5} on {lm.obstacle:<10} "
                  f"{'recognisable from ' + str(n) + ' sample points' if n else 'NOT RECOGNISABLE from free space'}")
        problems = check_world(w, want_band=not args.no_band)
        for p in problems:
            print(f"  problem: {p}")
        bad += bool(problems)
    print(f"{len(args.files) - bad} of {len(args.files)} world(s) good")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
