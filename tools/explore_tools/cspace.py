"""The truth in configuration space: which obstacles of a world are one C-space obstacle.

The robot is a disc of radius r. Two obstacles whose contours are closer than its diameter
(2 r) leave no gap it can pass: their configuration-space obstacles (each grown by r) overlap,
and to the robot they are one obstacle, circumnavigated as one. The room wall (the obstacle
whose contour encloses the start) is one of them: an obstacle that close to it is part of the
wall's component. Components are the classes of a union-find over every pair of contours.

    components(world) -> {obstacle id: (sorted ids of the obstacles of its C-space obstacle)}

Contour distances are exact for circles and polygons (shapely for polygon-polygon, closed
forms where a circle is involved). ``world`` is an :class:`explore_tools.world.World` or a
path to a world file.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

from shapely.geometry import LinearRing, Point, Polygon

from explore_tools import world as worldmod

WorldLike = Union[worldmod.World, str, Path]


def _as_world(w: WorldLike) -> worldmod.World:
    return w if isinstance(w, worldmod.World) else worldmod.load(Path(w))


def region(o: worldmod.Obstacle, quad_segs: int = 64):
    """The obstacle's closed region as a shapely geometry (a circle as a fine polygon)."""
    if o.polygon is not None:
        return Polygon(o.polygon)
    return Point(o.center).buffer(o.radius, quad_segs=quad_segs)


def _contains(outer: worldmod.Obstacle, inner: worldmod.Obstacle) -> bool:
    """Whether ``inner`` lies inside ``outer``'s region (the room wall around the others)."""
    if outer.polygon is None and inner.polygon is None:
        return math.dist(outer.center, inner.center) + inner.radius <= outer.radius
    if outer.polygon is None:
        return all(math.dist(outer.center, v) <= outer.radius for v in inner.polygon)
    return Polygon(outer.polygon).contains(region(inner))


def contour_distance(a: worldmod.Obstacle, b: worldmod.Obstacle) -> float:
    """Least distance between the two contours (0 when they touch or cross)."""
    if a.polygon is not None and b.polygon is not None:
        return LinearRing(a.polygon).distance(LinearRing(b.polygon))
    if a.polygon is not None:  # make a the circle
        a, b = b, a
    if b.polygon is None:  # two circles
        d = math.dist(a.center, b.center)
        big, small = (a, b) if a.radius >= b.radius else (b, a)
        if d + small.radius <= big.radius:  # nested
            return big.radius - d - small.radius
        return max(0.0, d - a.radius - b.radius)
    # a circle, b polygon
    if _contains(a, b):  # a circular room wall around a polygon: its farthest vertex
        return a.radius - max(math.dist(a.center, v) for v in b.polygon)
    return max(0.0, Point(a.center).distance(LinearRing(b.polygon)) - a.radius)


def wall_id(w: WorldLike) -> Optional[str]:
    """The id of the room wall: the obstacle whose contour encloses the start (None: open)."""
    w = _as_world(w)
    start = Point(w.start[0], w.start[1])
    best: Optional[Tuple[float, str]] = None
    for o in w.obstacles:
        g = region(o)
        if g.contains(start):
            if best is None or g.area < best[0]:
                best = (g.area, o.id)
    return best[1] if best else None


def pair_distances(w: WorldLike) -> Dict[Tuple[str, str], float]:
    """Contour distance of every pair of obstacles, keyed (id_a, id_b) in world order."""
    w = _as_world(w)
    obs = w.obstacles
    return {(obs[i].id, obs[j].id): contour_distance(obs[i], obs[j])
            for i in range(len(obs)) for j in range(i + 1, len(obs))}


def components(w: WorldLike, gap: Optional[float] = None) -> Dict[str, Tuple[str, ...]]:
    """Every obstacle's C-space component: the sorted ids of the obstacles joined to it by a
    chain of contours closer than ``gap`` (default: the robot's diameter)."""
    w = _as_world(w)
    limit = 2.0 * w.radius if gap is None else gap
    parent = {o.id: o.id for o in w.obstacles}

    def find(x: str) -> str:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for (a, b), d in pair_distances(w).items():
        if d < limit:
            ra, rb = find(a), find(b)
            if ra != rb:
                parent[max(ra, rb)] = min(ra, rb)
    groups: Dict[str, List[str]] = {}
    for o in w.obstacles:
        groups.setdefault(find(o.id), []).append(o.id)
    out: Dict[str, Tuple[str, ...]] = {}
    for members in groups.values():
        t = tuple(sorted(members))
        for m in members:
            out[m] = t
    return out


def component_list(w: WorldLike, gap: Optional[float] = None) -> List[Tuple[str, ...]]:
    """The distinct components, the wall's first, then by their first id."""
    w = _as_world(w)
    comps = sorted(set(components(w, gap).values()))
    wid = wall_id(w)
    return sorted(comps, key=lambda c: (wid not in c, c))


def same_component(comps: Dict[str, Sequence[str]], a: str, b: str) -> bool:
    """Whether obstacles ``a`` and ``b`` are one C-space obstacle."""
    return a in comps and b in comps.get(a, ())


# ---------------------------------------------------------------------------------------------
# Free space and what can be seen from it.

#: Extra clearance of the robot's disc in the free space a world check uses, m.
FREE_MARGIN = 0.05
#: A landmark counts as recognisable from points at most this far (a margin inside the range).
SIGHT_RANGE_FRACTION = 0.92
#: ... and at most this much nearer the facing than the half angle, degrees.
SIGHT_ANGLE_MARGIN_DEG = 5.0
#: Sight lines stop this short of the landmark (its own contour does not hide it), m.
SIGHT_END_GAP = 0.01


def free_space(w: WorldLike, margin: float = FREE_MARGIN):
    """The robot centre's free space that the start reaches: inside the room wall, at least
    radius + ``margin`` from every contour, the connected part holding the start (a shapely
    Polygon; empty when the start is not in free space)."""
    from shapely.geometry import MultiPolygon
    from shapely.ops import unary_union
    w = _as_world(w)
    grow = w.radius + margin
    wid = wall_id(w)
    others = [region(o).buffer(grow, quad_segs=16) for o in w.obstacles if o.id != wid]
    if wid is not None:
        room = region(next(o for o in w.obstacles if o.id == wid)).buffer(-grow, quad_segs=16)
    else:
        xs = [p for o in w.obstacles for p in (region(o).bounds[0::2])] + [w.start[0]]
        ys = [p for o in w.obstacles for p in (region(o).bounds[1::2])] + [w.start[1]]
        room = Polygon([(min(xs) - 10, min(ys) - 10), (max(xs) + 10, min(ys) - 10),
                        (max(xs) + 10, max(ys) + 10), (min(xs) - 10, max(ys) + 10)])
    free = room.difference(unary_union(others)) if others else room
    start = Point(w.start[0], w.start[1])
    parts = list(free.geoms) if isinstance(free, MultiPolygon) else [free]
    for p in parts:
        if not p.is_empty and p.covers(start):
            return p
    return Polygon()


def occluders(w: WorldLike):
    """Everything that hides a landmark: the opaque obstacles' regions and, for the room
    wall, everything outside it (a prepared shapely geometry)."""
    import shapely
    from shapely.ops import unary_union
    w = _as_world(w)
    wid = wall_id(w)
    parts = []
    for o in w.obstacles:
        if o.kind != "opaque":
            continue
        g = region(o, quad_segs=32)
        if o.id == wid:
            minx, miny, maxx, maxy = g.bounds
            frame = Polygon([(minx - 50, miny - 50), (maxx + 50, miny - 50), (maxx + 50, maxy + 50),
                             (minx - 50, maxy + 50)])
            parts.append(frame.difference(g))
        else:
            parts.append(g)
    occ = unary_union(parts) if parts else Polygon()
    shapely.prepare(occ)
    return occ


def _sight_lines(points, lm: worldmod.Landmark):
    """Segments from each point to just short of the landmark (a shapely array)."""
    import numpy as np
    import shapely
    px, py = lm.position
    d = np.hypot(points[:, 0] - px, points[:, 1] - py)
    f = np.clip((d - SIGHT_END_GAP) / np.maximum(d, 1e-9), 0.0, 1.0)
    ends = np.column_stack([points[:, 0] + f * (px - points[:, 0]), points[:, 1] + f * (py - points[:, 1])])
    coords = np.stack([points, ends], axis=1)
    return shapely.linestrings(coords)


def _grid(geom, step: float):
    import numpy as np
    import shapely
    if geom.is_empty:
        return np.zeros((0, 2))
    minx, miny, maxx, maxy = geom.bounds
    xs = np.arange(minx + step / 2, maxx, step)
    ys = np.arange(miny + step / 2, maxy, step)
    if len(xs) == 0 or len(ys) == 0:
        p = geom.representative_point()
        return np.array([[p.x, p.y]])
    gx, gy = np.meshgrid(xs, ys)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    inside = shapely.contains_xy(geom, pts[:, 0], pts[:, 1])
    pts = pts[inside]
    if len(pts) == 0:
        p = geom.representative_point()
        pts = np.array([[p.x, p.y]])
    return pts


def sighting_points(w: WorldLike, lm: worldmod.Landmark, free=None, occ=None, step: float = 0.15,
                    strict: bool = True):
    """Points of the reachable free space from which ``lm`` is recognised with a clear opaque
    line of sight (strict: within a margin of the vision range and half angle). An (N, 2)
    array, empty when there is none."""
    import numpy as np
    import shapely
    w = _as_world(w)
    free = free_space(w) if free is None else free
    occ = occluders(w) if occ is None else occ
    rng = w.vision_range * (SIGHT_RANGE_FRACTION if strict else 1.0)
    half = w.vision_half_angle_rad - (math.radians(SIGHT_ANGLE_MARGIN_DEG) if strict else 0.0)
    px, py = lm.position
    arc = [(px, py)] + [(px + rng * math.cos(lm.facing_rad + a), py + rng * math.sin(lm.facing_rad + a))
                        for a in np.linspace(-half, half, 33)]
    region_ = free.intersection(Polygon(arc))
    pts = _grid(region_, step) if not region_.is_empty else np.zeros((0, 2))
    if len(pts) == 0:
        return pts
    clear = ~shapely.intersects(_sight_lines(pts, lm), occ)
    return pts[clear]


def visible_from(w: WorldLike, points, occ=None):
    """For each point (an (N, 2) array), how many landmarks it recognises (full range and half
    angle, a hair wider: counts err high). An int array."""
    import numpy as np
    import shapely
    w = _as_world(w)
    occ = occluders(w) if occ is None else occ
    counts = np.zeros(len(points), dtype=int)
    if len(points) == 0:
        return counts
    for lm in w.landmarks:
        dx, dy = points[:, 0] - lm.position[0], points[:, 1] - lm.position[1]
        r = np.hypot(dx, dy)
        bearing = np.abs(np.remainder(np.arctan2(dy, dx) - lm.facing_rad + math.pi, 2 * math.pi) - math.pi)
        cand = (r <= w.vision_range + 0.1) & (bearing <= w.vision_half_angle_rad + math.radians(1.0))
        idx = np.nonzero(cand)[0]
        if len(idx):
            clear = ~shapely.intersects(_sight_lines(points[idx], lm), occ)
            counts[idx[clear]] += 1
    return counts


def reachability(w: WorldLike) -> Dict[int, int]:
    """Per landmark id: how many sample points of the reachable free space recognise it with
    margin (0: not recognisable from anywhere the robot can get)."""
    w = _as_world(w)
    free, occ = free_space(w), occluders(w)
    return {lm.id: int(len(sighting_points(w, lm, free, occ))) for lm in w.landmarks}


def start_clearance(w: WorldLike) -> float:
    """Distance from the start to the nearest contour, less the robot's radius."""
    w = _as_world(w)
    p = Point(w.start[0], w.start[1])
    d = min((region(o).exterior.distance(p) for o in w.obstacles), default=math.inf)
    return d - w.radius
