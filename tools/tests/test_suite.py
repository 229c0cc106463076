"""explore_tools.suite's per-world table over hand-made results: the planning columns (summed
over the runs that report them, "-" when none does), next to the columns it always had."""
from __future__ import annotations

from explore_tools import suite


def _run(travel=..., visited=1, outcome="complete") -> dict:
    r = {"outcome": outcome, "path_length_m": 10.0, "sim_time_s": 100.0, "wall_time_s": 1.0,
         "contacts": 1, "lockstep_misses": 0,
         "landmarks": [{"id": k, "state": "visited" if k < visited else "seen",
                        "classification_correct": k < visited} for k in range(2)]}
    if travel is not ...:
        r["travel"] = travel
    return r


def _travel(global_plans, global_replans, local_replans, reactive) -> dict:
    return {"selections": 3, "selected_by_graph": 2, "global_plans": global_plans,
            "global_replans": global_replans, "local_plans": 10, "local_replans": local_replans,
            "stages_done": 4, "reactive_fallbacks": reactive}


def _cells(line: str):
    return [c.strip() for c in line.strip("|").split("|")]


def test_suite_table_planning_columns() -> None:
    results = {
        "room": [_run(_travel(4, 1, 3, 0)), _run(_travel(6, 2, 5, 1), visited=2)],
        "mixed": [_run(_travel(2, 0, 1, 2)), _run(), _run(None),
                  {"error": "no summary (exit 1): boom", "wall_time_s": 0.5}],
        "old": [_run(), _run(None)],
    }
    lines = suite.table(results).splitlines()
    header = _cells(lines[0])
    assert header[11:14] == ["global plans", "replans", "reactive fallbacks"]
    assert header[-1] == "outcomes"
    assert len(_cells(lines[1])) == len(header)
    rows = {(c := _cells(ln))[0]: c for ln in lines[2:]}
    assert all(len(c) == len(header) for c in rows.values())
    assert rows["room"][11:14] == ["10", "11", "1"]   # 4+6; (1+3)+(2+5); 0+1
    assert rows["room"][3] == "3/4" and rows["room"][9] == "2"
    assert rows["mixed"][11:14] == ["2", "1", "2"]    # the one run that reports them
    assert rows["mixed"][1] == "4" and rows["mixed"][-1] == "complete,error"
    assert rows["old"][11:14] == ["-", "-", "-"]


def test_suite_table_tolerates_a_malformed_travel() -> None:
    lines = suite.table({"w": [_run("lots"), _run(_travel(1, 1, 1, 1))]}).splitlines()
    assert _cells(lines[2])[11:14] == ["1", "2", "1"]


def test_suite_refuses_run_directories_left_from_an_earlier_suite(tmp_path, capsys) -> None:
    # a run directory that exists already would be read back as this suite's result
    worlds = tmp_path / "worlds"
    worlds.mkdir()
    (worlds / "tiny.json").write_text("{}")
    out = tmp_path / "out"
    (out / "tiny-seed2").mkdir(parents=True)
    assert suite.main(["--worlds", str(worlds), "--seeds", "1-2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "exist already" in err and "tiny-seed2" in err
    assert not (out / "tiny-seed1").exists() and not (out / "suite.json").exists()


def test_failures_and_family_table() -> None:
    good = _run(visited=2)
    assert suite.failures(good) == []
    bad = _run(visited=1, outcome="time_limit")
    bad["landmarks"][1].update(reason="no way there: the travels to it ran out of tries or time", obstacle="box")
    why = suite.failures(bad)
    assert why[0] == "outcome time_limit" and "landmark 1 on box: seen (no way there" in why[1]
    wrong = _run(visited=2)
    wrong["landmarks"][0].update(classification_correct=False, inside_obstacle="far", component=["a", "b"])
    assert "named far, its C-space obstacle a+b" in suite.failures(wrong)[0]
    assert suite.failures({"error": "no summary"})[0].startswith("crash")
    lines = suite.family_table({"rooms": [good, bad, {"error": "x", "wall_time_s": 1}]}, {"rooms": 2}).splitlines()
    cells = _cells(lines[2])
    assert cells[:7] == ["rooms", "2", "3", "4", "3 (75 %)", "3 (75 %)", "1/3"]
    assert cells[7] == "complete 1, crash 1, time_limit 1"
    assert suite.lcm_url(3) == "udpm://239.255.76.67:7670?ttl=0"
    assert suite.parse_generated("rooms:2,hall") == [("rooms", 2), ("hall", None)]
