"""explore_tools.efficiency: the lower bound of an exploration's path, on worlds whose bound is
known in closed form, its tour against brute force, and the ratio of a real run."""
from __future__ import annotations

import itertools
import json
import math
import random
import subprocess
import sys
from pathlib import Path

from conftest import REPO

from explore_tools import efficiency
from explore_tools import world as worldmod


def _world(tmp_path: Path, squares, wall_landmark: bool = False) -> worldmod.World:
    obstacles = [{"id": "walls", "kind": "opaque", "polygon": [[0, 0], [20, 0], [20, 20], [0, 20]]}]
    landmarks = []
    for i, (x, y) in enumerate(squares):
        obstacles.append({"id": f"s{i}", "kind": "opaque",
                          "polygon": [[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]})
        landmarks.append({"id": i + 1, "obstacle": f"s{i}", "position": [x, y + 0.5], "facing_deg": 180})
    if wall_landmark:
        landmarks.append({"id": 99, "obstacle": "walls", "position": [20, 10], "facing_deg": 180})
    doc = {"format": "explore-world/1", "name": "boxes", "robot": {"start": [5, 10.5, 0], "radius": 0.2},
           "obstacles": obstacles, "landmarks": landmarks}
    path = tmp_path / "boxes.json"
    path.write_text(json.dumps(doc))
    return worldmod.load(path)


def test_one_square_in_closed_form(tmp_path):
    w = _world(tmp_path, [(10, 10)])
    b = efficiency.lower_bound(w)
    follow = 0.2 + efficiency.DEFAULT_STANDOFF_M
    assert math.isclose(b["perimeter_sum_m"], 4 + 2 * math.pi * follow, rel_tol=2e-3)  # the rounded corners
    assert math.isclose(b["tour_m"], 10 - follow - 5, rel_tol=1e-6)
    assert "walls" not in b["perimeters_m"]  # the wall bears no landmark: not gone round
    w = _world(tmp_path, [(10, 10)], wall_landmark=True)
    b2 = efficiency.lower_bound(w)
    assert math.isclose(b2["perimeters_m"]["walls"], 4 * (20 - 2 * follow), rel_tol=1e-6)


def test_tour_is_the_shortest_path_through_the_contours(tmp_path):
    rng = random.Random(3)
    squares = [(rng.uniform(2, 17), rng.uniform(2, 17)) for _ in range(6)]
    squares = [s for i, s in enumerate(squares) if all(math.dist(s, t) > 3 for t in squares[:i])]
    w = _world(tmp_path, squares)
    b = efficiency.lower_bound(w)
    from shapely.geometry import Point
    geoms = [Point(5, 10.5)] + list(efficiency.contours(w).values())
    d = [[a.distance(c) for c in geoms] for a in geoms]
    brute = min(d[0][p[0]] + sum(d[p[i]][p[i + 1]] for i in range(len(p) - 1))
                for p in itertools.permutations(range(1, len(geoms))))
    assert b["tour_exact"] and math.isclose(b["tour_m"], brute, abs_tol=1e-4)  # rounded to 0.1 mm
    # the spanning-tree fallback is never above the exact path
    import networkx as nx
    g = nx.Graph()
    for i, j in itertools.combinations(range(len(d)), 2):
        g.add_edge(i, j, weight=d[i][j])
    mst = sum(x["weight"] for _, _, x in nx.minimum_spanning_tree(g).edges(data=True))
    assert mst <= brute + 1e-9


def test_ratio_of_a_real_run(recorded_run, tmp_path):
    res = subprocess.run([sys.executable, "-m", "explore_tools.efficiency", str(recorded_run),
                          "--json", str(tmp_path / "e.json")], capture_output=True, text=True, timeout=120,
                         cwd=REPO / "tools")
    assert res.returncode == 0, res.stderr
    row = json.loads((tmp_path / "e.json").read_text())[0]
    s = json.loads((recorded_run / "summary.json").read_text())
    assert math.isclose(row["ratio"], s["path_length_m"] / row["bound_m"], rel_tol=1e-3)
    assert 80 < row["bound_m"] < 130 and "walls" in row["bound"]["perimeters_m"]  # Figure 5's room
    assert "median ratio" in res.stdout
    res = subprocess.run([sys.executable, "-m", "explore_tools.efficiency", str(tmp_path)],
                         capture_output=True, text=True, timeout=60, cwd=REPO / "tools")
    assert res.returncode == 2 and "no summary.json" in res.stderr


def test_final_search_is_the_path_after_the_last_news(tmp_path):
    """final_search: the true path from the truth messages, and the part of it after the last
    status that changed the landmarks known or visited (a status that repeats them is no news)."""
    import lcm
    from explore_tools import lcmtypes
    log = lcm.EventLog(str(tmp_path / "log.lcm"), "w", overwrite=True)
    rep = lcmtypes.explore.landmark_report_t

    def status(t, known, visited):
        s = lcmtypes.explorer_status_t()
        s.utime = t
        s.landmark_count = known
        for i in range(known):
            s.landmarks[i].state = rep.STATE_VISITED if i < visited else rep.STATE_SEEN
        log.write_event(t, lcmtypes.channels.STATUS, s.encode())

    def truth(t, x, y):
        m = lcmtypes.truth_t()
        m.utime, m.x_m, m.y_m = t, x, y
        log.write_event(t, lcmtypes.channels.TRUTH, m.encode())

    truth(0, 0.0, 0.0)
    status(1, 1, 0)            # a landmark seen: news
    truth(2, 3.0, 4.0)         # 5 m
    status(3, 1, 1)            # it visited: news (the last)
    truth(4, 3.0, 6.0)         # 2 m
    status(5, 1, 1)            # the same again: no news
    truth(6, 3.0, 7.5)         # 1.5 m
    log.close()
    fs = efficiency.final_search(tmp_path)
    assert math.isclose(fs["path_m"], 8.5)
    assert math.isclose(fs["final_search_m"], 3.5)
