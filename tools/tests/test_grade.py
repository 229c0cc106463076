"""explore_tools.grade: classification judged in configuration space, from the raw facts of a
summary (inside_of) or an older summary's inside_obstacle; relation containment."""
from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

from explore_tools import grade
from explore_tools import world as worldmod

DOC = {
    "format": "explore-world/1", "robot": {"start": [1.0, 1.0, 0.0], "radius": 0.2},
    "obstacles": [
        {"id": "walls", "kind": "opaque", "polygon": [[0, 0], [12, 0], [12, 8], [0, 8]]},
        {"id": "a", "kind": "opaque", "polygon": [[3, 3], [4, 3], [4, 4], [3, 4]]},
        {"id": "b", "kind": "opaque", "polygon": [[4.3, 3], [5, 3], [5, 4], [4.3, 4]]},  # 0.3 m from a
        {"id": "far", "kind": "opaque", "polygon": [[8, 3], [9, 3], [9, 4], [8, 4]]},
    ],
    "landmarks": [
        {"id": 1, "obstacle": "a", "position": [3.5, 4.0], "facing_deg": 90},
        {"id": 2, "obstacle": "b", "position": [4.6, 4.0], "facing_deg": 90},
        {"id": 3, "obstacle": "far", "position": [8.5, 4.0], "facing_deg": 90},
        {"id": 4, "obstacle": "walls", "position": [6.0, 8.0], "facing_deg": -90},
    ],
}


def _lm(lid, state="visited", inside_of=None, **kw):
    obstacle = next(l["obstacle"] for l in DOC["landmarks"] if l["id"] == lid)
    return {"id": lid, "obstacle": obstacle, "seen": True, "state": state, "inside_of": inside_of,
            "reason": "", **kw}


def _grade(entries):
    return {e["id"]: e for e in grade.grade_landmarks(worldmod.from_dict(DOC), entries)}


def test_inside_a_near_touching_neighbour_counts_correct() -> None:
    g = _grade([_lm(1, inside_of=2), _lm(2, inside_of=2)])
    assert g[1]["inside_obstacle"] == "b" and g[1]["classification_correct"] is True
    assert g[1]["component"] == ["a", "b"]
    assert g[2]["classification_correct"] is True


def test_inside_a_far_obstacle_counts_wrong() -> None:
    g = _grade([_lm(1, inside_of=3), _lm(3, inside_of=4), _lm(4, inside_of=4)])
    assert g[1]["inside_obstacle"] == "far" and g[1]["classification_correct"] is False
    assert g[3]["inside_obstacle"] == "walls" and g[3]["classification_correct"] is False
    assert g[4]["classification_correct"] is True and g[4]["component"] == ["walls"]


def test_unvisited_or_undecided_is_never_correct() -> None:
    g = _grade([_lm(1, state="seen", inside_of=1), _lm(2, state="unreachable"),
                _lm(3, state="visited", inside_of=None), _lm(4, state="lost", inside_of=4)])
    assert all(e["classification_correct"] is False for e in g.values())
    assert g[3]["inside_obstacle"] is None and g[2]["inside_obstacle"] is None
    # an id the world does not know names no obstacle
    assert _grade([_lm(1, inside_of=77)])[1]["classification_correct"] is False


def test_older_summary_graded_from_the_obstacle_it_named() -> None:
    old = [{"id": 1, "obstacle": "a", "seen": True, "state": "visited", "inside_obstacle": "b",
            "classification_correct": False, "reason": ""},
           {"id": 3, "obstacle": "far", "seen": True, "state": "visited", "inside_obstacle": "a",
            "classification_correct": False, "reason": ""}]
    g = _grade(old)
    assert g[1]["classification_correct"] is True   # the C-space judgement, not the old one
    assert g[3]["classification_correct"] is False


def test_summary_and_run_directory(tmp_path: Path) -> None:
    wf = tmp_path / "w.json"
    wf.write_text(json.dumps(DOC))
    run = tmp_path / "run"
    run.mkdir()
    s = {"format": "explore-summary/1", "world": "w", "world_file": str(wf),
         "landmarks": [_lm(1, inside_of=2), _lm(3, inside_of=1)]}
    (run / "summary.json").write_text(json.dumps(s))
    assert not grade.is_graded(s)
    out = grade.grade_run(run)
    assert grade.is_graded(out)
    back = json.loads((run / "summary.json").read_text())
    assert [l["classification_correct"] for l in back["landmarks"]] == [True, False]
    assert back["relation_containment"] is None and back["cspace_gap_m"] == 0.4
    assert grade.ensure_graded(s)["landmarks"][0]["component"] == ["a", "b"]


def test_relation_containment() -> None:
    w = worldmod.from_dict(DOC)
    # true pose of 2's frame in 1's frame: both face +y, 2 is 1.1 m to the right: (0, -1.1, 0)
    def rel(tx, ty, th, to=2):
        return SimpleNamespace(from_id=1, to_id=to, tx_lo_m=tx - 0.05, tx_hi_m=tx + 0.05,
                               ty_lo_m=ty - 0.05, ty_hi_m=ty + 0.05,
                               theta_lo_rad=th - 0.02, theta_hi_rad=th + 0.02)
    assert grade.relation_containment(w, [rel(0.0, -1.1, 0.0)]) == 1.0
    assert grade.relation_containment(w, [rel(0.0, -1.1, 0.0), rel(0.3, -1.1, 0.0)]) == 0.5
    assert grade.relation_containment(w, [rel(0.0, -1.1, math.pi)]) == 0.0
    assert grade.relation_containment(w, [rel(0.0, 0.0, 0.0, to=99)]) is None
    assert grade.relation_containment(w, None) is None
