"""Grading a run against the truth: the simulator records what happened, the tools judge it.

    python -m explore_tools.grade RUN_DIR [--world FILE] [--dry-run]

hostsim's summary.json gives per landmark the raw facts (``id``, ``obstacle``, ``seen``,
``state``, ``reason`` and ``inside_of``: the id of the landmark whose obstacle the explorer
circled when it decided this landmark lay inside it, null when undecided). Grading adds:

    obstacle                the landmark's own obstacle (from the world file)
    component               the obstacles of its C-space obstacle (explore_tools.cspace)
    inside_obstacle         the obstacle named: the obstacle of the landmark ``inside_of``
    classification_correct  visited, and the obstacle named is in the landmark's own C-space
                            component (obstacles closer than the robot's diameter are one
                            obstacle to the robot: naming the neighbour is right)

and the run's ``relation_containment``: the fraction of the relations of the explorer's last
relational map (EXPLORE_RELATIONS in log.lcm) whose interval box holds the true transform
between the two landmarks' frames (null when no relation was reported).

A summary without ``inside_of`` (from an older hostsim) is graded from its ``inside_obstacle``,
or from the explorer's last status in the log. The launcher grades every run after hostsim
exits and rewrites summary.json (format explore-summary/1) with these fields.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Dict, List, Optional

from explore_tools import cspace
from explore_tools import world as worldmod

REPO = Path(__file__).resolve().parents[2]


def _lcmtypes():
    from explore_tools import lcmtypes
    return lcmtypes


def _types():
    return _lcmtypes().explore


def last_messages(log: Path) -> Dict[str, object]:
    """The last decodable explorer status and relation set of a log (keys ``status``,
    ``relations``; absent when the log has none)."""
    import lcm
    ex = _types()
    channels = _lcmtypes().channels
    out: Dict[str, object] = {}
    for ev in lcm.EventLog(str(log), "r"):
        try:
            if ev.channel == channels.STATUS:
                out["status"] = ex.explorer_status_t.decode(ev.data)
            elif ev.channel.startswith(channels.RELATIONS):
                out["relations"] = ex.relation_set_t.decode(ev.data)
        except Exception:  # an undecodable message is no fact
            continue
    return out


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


def relation_containment(w: worldmod.World, relations) -> Optional[float]:
    """Fraction of ``relations`` (relation_t objects) whose box holds the true pose of the
    to-landmark's frame in the from-landmark's frame; None when none can be judged."""
    if relations is None:
        return None
    by_id = {l.id: l for l in w.landmarks}
    held = total = 0
    for r in list(relations)[:]:
        a, b = by_id.get(r.from_id), by_id.get(r.to_id)
        if a is None or b is None:
            continue
        dx, dy = b.position[0] - a.position[0], b.position[1] - a.position[1]
        c, s = math.cos(a.facing_rad), math.sin(a.facing_rad)
        tx, ty = c * dx + s * dy, -s * dx + c * dy
        th = _wrap(b.facing_rad - a.facing_rad)
        d = _wrap(th - r.theta_lo_rad)
        if d < 0:
            d += 2.0 * math.pi
        in_angle = d <= (r.theta_hi_rad - r.theta_lo_rad) + 1e-9
        total += 1
        if (r.tx_lo_m - 1e-6 <= tx <= r.tx_hi_m + 1e-6 and r.ty_lo_m - 1e-6 <= ty <= r.ty_hi_m + 1e-6
                and in_angle):
            held += 1
    return held / total if total else None


def grade_landmarks(w: worldmod.World, landmarks: List[dict],
                    inside_of: Optional[Dict[int, int]] = None) -> List[dict]:
    """The summary's landmark entries with the graded fields set (new dicts, same order).
    ``inside_of`` (landmark id -> id of the landmark whose obstacle was circled) overrides and
    completes the entries' own ``inside_of``."""
    comps = cspace.components(w)
    obstacle_of = {l.id: l.obstacle for l in w.landmarks}
    known_obstacles = {o.id for o in w.obstacles}
    out = []
    for entry in landmarks:
        e = dict(entry)
        lid = e.get("id")
        own = obstacle_of.get(lid, e.get("obstacle"))
        e["obstacle"] = own
        e["component"] = list(comps.get(own, (own,) if own is not None else ()))
        via = (inside_of or {}).get(lid, e.get("inside_of"))
        if isinstance(via, bool) or not isinstance(via, int) or via < 0:
            via = None
        if via is not None or "inside_of" in e:
            e["inside_of"] = via
        if via is not None:
            named = obstacle_of.get(via)
        elif "inside_of" in e:   # the simulator said: undecided
            named = None
        else:                    # an older summary: the obstacle it named
            named = e.get("inside_obstacle") if e.get("inside_obstacle") in known_obstacles else None
        e["inside_obstacle"] = named
        e["classification_correct"] = bool(
            e.get("state") == "visited" and named is not None and own is not None
            and cspace.same_component(comps, own, named))
        out.append(e)
    return out


def grade_summary(summary: dict, w: worldmod.World, log: Optional[Path] = None) -> dict:
    """The summary with every landmark graded and the relation containment judged from the
    log (when it is given and readable). Returns a new dict."""
    s = dict(summary)
    msgs: Dict[str, object] = {}
    if log is not None and Path(log).is_file():
        try:
            msgs = last_messages(Path(log))
        except Exception as e:  # a damaged log: grade from the summary alone
            print(f"grade: cannot read {log}: {e}", file=sys.stderr)
    inside_of: Dict[int, int] = {}
    lms = s.get("landmarks") or []
    if not any("inside_of" in l for l in lms) and "status" in msgs:
        st = msgs["status"]
        for r in list(st.landmarks)[:max(0, st.landmark_count)]:
            if r.inside_obstacle_landmark >= 0:
                inside_of[int(r.id)] = int(r.inside_obstacle_landmark)
    s["landmarks"] = grade_landmarks(w, lms, inside_of)
    if "relations" in msgs:
        rel = msgs["relations"]
        s["relation_containment"] = relation_containment(w, list(rel.relations)[:max(0, rel.count)])
    else:
        s.setdefault("relation_containment", None)
    s["cspace_gap_m"] = round(2.0 * w.radius, 6)
    return s


def is_graded(summary: dict) -> bool:
    """Whether every landmark of the summary carries the graded fields."""
    lms = summary.get("landmarks")
    return isinstance(lms, list) and all(isinstance(l, dict) and "component" in l
                                          and "classification_correct" in l for l in lms)


def ensure_graded(summary: dict, run_dir: Optional[Path] = None) -> dict:
    """The summary as graded: itself when it is, else graded against its ``world_file`` (and
    the run's log when ``run_dir`` is given). When the world file cannot be read the summary
    comes back ungraded, with ``grading_error`` saying why (never silently)."""
    if is_graded(summary):
        return summary
    wf = summary.get("world_file")
    candidates = [Path(wf)] if wf else []
    if wf and not Path(wf).is_absolute():
        candidates.append(REPO / wf)
    if run_dir is not None:
        candidates.append(Path(run_dir) / "world.json")  # a sweep keeps each run's world there
    for c in candidates:
        if c.is_file():
            try:
                w = worldmod.load(c)
            except (OSError, ValueError, KeyError) as e:
                return dict(summary, grading_error=f"world file {c}: {e}")
            log = Path(run_dir) / "log.lcm" if run_dir is not None else None
            return grade_summary(summary, w, log)
    return dict(summary, grading_error=f"no world file found (world_file {wf!r})")


def grade_run(run_dir: Path, world_file: Optional[Path] = None, write: bool = True) -> dict:
    """Grade the run in ``run_dir`` (summary.json, log.lcm) against ``world_file`` (default:
    the summary's ``world_file``); rewrite summary.json unless ``write`` is false."""
    run_dir = Path(run_dir)
    path = run_dir / "summary.json"
    summary = json.loads(path.read_text())
    wf = Path(world_file) if world_file is not None else Path(summary["world_file"])
    graded = grade_summary(summary, worldmod.load(wf), run_dir / "log.lcm")
    if write:
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(graded, indent=2) + "\n")
        tmp.replace(path)
    return graded


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m explore_tools.grade",
                                 description="Grade a run directory against its world (C-space "
                                             "classification, relation containment).")
    ap.add_argument("run", type=Path)
    ap.add_argument("--world", type=Path, help="the world file (default: the summary's world_file)")
    ap.add_argument("--dry-run", action="store_true", help="print, do not rewrite summary.json")
    args = ap.parse_args(argv)
    s = grade_run(args.run, args.world, write=not args.dry_run)
    for l in s["landmarks"]:
        print(f"landmark {l['id']:>5} on {l['obstacle']:<14} {l.get('state', '?'):<11} "
              f"inside {l['inside_obstacle'] or '-':<14} component {','.join(l['component'])}: "
              f"{'correct' if l['classification_correct'] else 'not correct'}")
    print(f"relation containment {s.get('relation_containment')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
