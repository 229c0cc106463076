"""explore_tools.worldgen: determinism, every family's worlds accepted by the hostsim loader and
recognisable from reachable free space, and each family's promises."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import HOSTSIM
from explore_tools import cspace, worldgen
from explore_tools import world as worldmod

VALIDATOR = HOSTSIM.resolve().parents[1] / "tests" / "hostsim" / "test_world"
SEEDS = (1000, 1001, 1002)
WORLDCHECK = Path(sys.executable).parent / "explore-worldcheck"   #: the venv's entry point


@pytest.fixture(scope="module")
def validator() -> Path:
    assert VALIDATOR.is_file(), f"the hostsim loader's validator is not built at {VALIDATOR}"
    return VALIDATOR


@pytest.fixture(scope="module")
def generated(validator):
    return {(f, s): worldgen.generate(f, s, validator) for f in worldgen.FAMILIES for s in SEEDS}


def test_same_seed_same_bytes_other_seed_differs(tmp_path: Path, validator: Path) -> None:
    for fam in worldgen.FAMILIES:
        a, b = tmp_path / f"{fam}-a.json", tmp_path / f"{fam}-b.json"
        res = [subprocess.run([sys.executable, "-m", "explore_tools.worldgen", "--family", fam, "--seed", "7",
                               "--out", str(p), "--validator", str(validator)], capture_output=True, text=True,
                              timeout=120) for p in (a, b)]
        assert all(r.returncode == 0 for r in res), res[0].stderr
        assert a.read_bytes() == b.read_bytes()
        assert worldgen.generate(fam, 8, validator).text != a.read_text()


def test_batch_and_help(tmp_path: Path, validator: Path) -> None:
    res = subprocess.run([sys.executable, "-m", "explore_tools.worldgen", "--family", "hall", "--seed", "5",
                          "--count", "2", "--out-dir", str(tmp_path), "--validator", str(validator)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hall-5.json", "hall-6.json"]
    assert (tmp_path / "hall-5.json").read_text() == worldgen.generate("hall", 5, validator).text
    h = subprocess.run([sys.executable, "-m", "explore_tools.worldgen", "--help"], capture_output=True, text=True)
    assert h.returncode == 0 and "--family" in h.stdout and "--out-dir" in h.stdout


def test_every_family_passes_the_loader_and_reachability(generated, validator, tmp_path: Path) -> None:
    files = []
    for (fam, seed), g in generated.items():
        f = tmp_path / f"{fam}-{seed}.json"
        f.write_text(g.text)
        files.append(f)
        w = worldmod.load(f)
        assert 3 <= len(w.landmarks) <= worldgen.MAX_LANDMARKS
        assert len({l.id for l in w.landmarks}) == len(w.landmarks)
        reach = cspace.reachability(w)
        assert all(n > 0 for n in reach.values()), (fam, seed, reach)
        assert worldgen.check_world(w) == []
        assert cspace.start_clearance(w) >= worldgen.START_CLEARANCE - 1e-6
        d = json.loads(g.text)
        assert d["sensors"] == {"vision_range": 6.0, "vision_half_angle_deg": 80.0}
        assert d["robot"]["radius"] == 0.2
    verdicts = worldgen.validate_files(files, validator)
    assert all(v == "ok" for v in verdicts.values()), verdicts
    # the checker on the command line agrees
    chk = subprocess.run([str(WORLDCHECK), "--validator", str(validator), *map(str, files[:3])],
                         capture_output=True, text=True, timeout=120)
    assert chk.returncode == 0, chk.stdout + chk.stderr
    assert "C-space obstacles" in chk.stdout and "3 of 3 world(s) good" in chk.stdout


def test_worldcheck_refuses_a_bad_world(tmp_path: Path, validator: Path) -> None:
    doc = json.loads(worldgen.generate("concave", 1000, validator).text)
    doc["landmarks"][0]["facing_deg"] += 180.0   # faces into its obstacle: the loader refuses it
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(doc))
    chk = subprocess.run([str(WORLDCHECK), "--validator", str(validator), str(f)],
                         capture_output=True, text=True, timeout=60)
    assert chk.returncode == 1 and "0 of 1 world(s) good" in chk.stdout


def test_rooms_promises(generated) -> None:
    n_rooms = set()
    for s in SEEDS + (1003, 1004, 1005, 1006, 1007):
        g = generated.get(("rooms", s)) or worldgen.generate("rooms", s, VALIDATOR)
        w = worldmod.from_dict(g.doc)
        n_rooms.add(g.meta["rooms"])
        assert 2 <= g.meta["rooms"] <= 6
        assert len(g.meta["doors"]) == g.meta["rooms"] - 1
        obs = {o.id: o for o in w.obstacles}
        for door in g.meta["doors"]:
            a, b = (obs[i] for i in door["between"])
            width = cspace.contour_distance(a, b)
            assert 0.9 - 1e-6 <= width <= 2.0 + 1e-6 and width == pytest.approx(door["width"], abs=2e-3)
        # every slab is thin and one C-space obstacle with the room wall
        comps = cspace.components(w)
        for o in w.obstacles:
            if o.id.startswith("slab"):
                xs, ys = [p[0] for p in o.polygon], [p[1] for p in o.polygon]
                assert 0.1 - 1e-6 <= min(max(xs) - min(xs), max(ys) - min(ys)) <= 0.2 + 1e-6
                assert "walls" in comps[o.id]
    assert len(n_rooms) > 1   # the count of rooms varies


def test_hall_promises(generated) -> None:
    for s in SEEDS:
        g = generated[("hall", s)]
        wall = next(o for o in worldmod.from_dict(g.doc).obstacles if o.id == "walls")
        xs = [p[0] for p in wall.polygon]
        assert 25.0 <= max(xs) - min(xs) <= 40.0
        assert g.meta["alcoves"] >= 1 and len(wall.polygon) > 4     # notches in the outer wall
        assert g.meta["pillars"] >= 3


def test_clutter_has_near_touching_pairs(generated) -> None:
    for s in SEEDS:
        g = generated[("clutter", s)]
        w = worldmod.from_dict(g.doc)
        comps = cspace.components(w)
        assert g.meta["near_pairs"]
        for a, b, gap in g.meta["near_pairs"]:
            assert gap < 2 * w.radius
            assert comps[a] == comps[b] and len(comps[a]) >= 2
        assert any(o.kind == "transparent" for o in w.obstacles)
        gaps = [d for (a, b), d in cspace.pair_distances(w).items() if d >= 2 * w.radius]
        assert min(gaps) >= 2.5 * 2 * w.radius - 0.1   # passages down to 2.5 robot diameters


def test_concave_has_u_l_and_comb_with_landmarks_in_their_mouths(generated) -> None:
    for s in SEEDS:
        g = generated[("concave", s)]
        assert {"U", "L", "comb"} <= set(g.meta["shapes"])
        w = worldmod.from_dict(g.doc)
        for o in w.obstacles:
            if o.id.startswith(("u", "l", "comb")) and o.polygon:
                poly = cspace.Polygon(o.polygon)
                assert poly.is_valid and poly.convex_hull.area > poly.area * 1.2   # concave
        # some landmark sits inside the convex hull of its concave obstacle: in the mouth
        in_mouth = 0
        for l in w.landmarks:
            o = next(o for o in w.obstacles if o.id == l.obstacle)
            if o.polygon and o.id != "walls":
                hull = cspace.Polygon(o.polygon).convex_hull
                p = cspace.Point(l.position[0] + 0.1 * math.cos(l.facing_rad), l.position[1] + 0.1 * math.sin(l.facing_rad))
                in_mouth += hull.contains(p)
        assert in_mouth >= 2


def test_mixed_combines(generated) -> None:
    for s in SEEDS:
        g = generated[("mixed", s)]
        assert g.meta["rooms"] >= 2 and g.meta["shapes"] and "near pair" in g.meta["contents"]
