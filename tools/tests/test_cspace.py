"""explore_tools.cspace on hand-built worlds: contours closer than the robot's diameter are one
C-space obstacle, the room wall included; free space and sight lines."""
from __future__ import annotations

import math

import pytest

from explore_tools import cspace
from explore_tools import world as worldmod

WALL = [[0, 0], [10, 0], [10, 8], [0, 8]]


def _world(obstacles, radius=0.2, start=(1.0, 1.0, 0.0), landmarks=()):
    return worldmod.from_dict({
        "format": "explore-world/1", "robot": {"start": list(start), "radius": radius},
        "obstacles": [{"id": "walls", "kind": "opaque", "polygon": WALL}, *obstacles],
        "landmarks": list(landmarks)})


def _box(oid, x0, y0, x1, y1, kind="opaque"):
    return {"id": oid, "kind": kind, "polygon": [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]}


def test_two_boxes_closer_than_the_diameter_are_one_obstacle() -> None:
    comps = cspace.components(_world([_box("a", 3, 3, 4, 4), _box("b", 4.3, 3, 5, 4)]))
    assert comps["a"] == comps["b"] == ("a", "b")
    assert comps["walls"] == ("walls",)


def test_two_boxes_farther_than_the_diameter_are_two() -> None:
    comps = cspace.components(_world([_box("a", 3, 3, 4, 4), _box("b", 4.5, 3, 5, 4)], radius=0.2))
    assert comps["a"] == ("a",) and comps["b"] == ("b",)
    # a bigger robot cannot pass the same gap
    comps = cspace.components(_world([_box("a", 3, 3, 4, 4), _box("b", 4.5, 3, 5, 4)], radius=0.3))
    assert comps["a"] == ("a", "b")


def test_a_box_near_the_wall_is_part_of_the_wall() -> None:
    w = _world([_box("desk", 0.3, 3, 2, 4), _box("free", 5, 3, 6, 4)], start=(5, 6, 0))
    assert cspace.wall_id(w) == "walls"
    comps = cspace.components(w)
    assert comps["desk"] == comps["walls"] == ("desk", "walls")
    assert comps["free"] == ("free",)
    assert cspace.component_list(w)[0] == ("desk", "walls")


def test_chains_join_transitively_and_circles_are_exact() -> None:
    w = _world([{"id": "c1", "kind": "opaque", "circle": {"center": [3, 4], "radius": 0.5}},
                {"id": "c2", "kind": "transparent", "circle": {"center": [4.35, 4], "radius": 0.5}},
                _box("b", 4.85 + 0.39, 3.5, 6, 4.5),
                _box("far", 8, 1, 9, 2)])
    assert cspace.contour_distance(w.obstacles[1], w.obstacles[2]) == pytest.approx(0.35)
    assert cspace.contour_distance(w.obstacles[2], w.obstacles[3]) == pytest.approx(0.39)
    comps = cspace.components(w)
    assert comps["c1"] == comps["b"] == ("b", "c1", "c2")
    assert comps["far"] == ("far",)
    assert cspace.same_component(comps, "c1", "b") and not cspace.same_component(comps, "c1", "far")


def test_circular_room_wall_distance() -> None:
    room = worldmod.Obstacle("room", "opaque", center=(0.0, 0.0), radius=5.0)
    box = worldmod.Obstacle("b", "opaque", polygon=[(3, -1), (4.7, -1), (4.7, 1), (3, 1)])
    assert cspace.contour_distance(room, box) == pytest.approx(5.0 - math.hypot(4.7, 1.0))
    inner = worldmod.Obstacle("c", "opaque", center=(4.0, 0.0), radius=0.8)
    assert cspace.contour_distance(room, inner) == pytest.approx(0.2)


def test_free_space_and_sight() -> None:
    lm = {"id": 1, "obstacle": "a", "position": [3.5, 4.0], "facing_deg": 90}
    # faces into a 0.3 m gap 4 m deep: every sight line out of it is more than 80 degrees off
    hidden = {"id": 2, "obstacle": "b", "position": [4.3, 5.0], "facing_deg": 180}
    w = _world([_box("a", 3, 3, 4, 7), _box("b", 4.3, 3, 5, 7)],
               landmarks=[dict(lm, position=[3.0, 5.0], facing_deg=180), hidden])
    free = cspace.free_space(w)
    assert free.contains(cspace.Point(1, 1)) and not free.contains(cspace.Point(4.15, 3.5))
    reach = cspace.reachability(w)
    assert reach[1] > 0
    assert reach[2] == 0  # only visible from inside the 0.3 m gap, where the robot cannot go
    # an opaque screen in front of landmark 1 hides it from everywhere
    screen = _box("screen", 2.0, 4.6, 6.0, 7.9)
    w2 = _world([_box("a", 3, 3, 4, 4), screen], landmarks=[lm])
    assert cspace.reachability(w2)[1] > 0  # still seen from the sides (80 degrees)
    w3 = _world([_box("a", 3, 3, 4, 4), _box("screen", 0.9, 4.4, 9.1, 7.5)], landmarks=[lm])
    assert cspace.reachability(w3)[1] == 0
    w4 = _world([_box("a", 3, 3, 4, 4), dict(_box("screen", 0.9, 4.4, 9.1, 7.5), kind="transparent")],
                landmarks=[lm])
    assert cspace.reachability(w4)[1] > 0  # transparent: seen across it
