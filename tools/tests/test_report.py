"""explore_tools.report over a real recorded run, an empty directory, a malformed summary and
summaries with and without the planning counters (``travel``)."""
from __future__ import annotations

import csv
import io
import json
import shutil
import subprocess
import sys
from pathlib import Path

from explore_tools import report


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "explore_tools.report", *map(str, args)],
                          capture_output=True, text=True, timeout=60)


def test_report_on_recorded_run(recorded_run: Path, tmp_path: Path) -> None:
    summary = json.loads((recorded_run / "summary.json").read_text())
    md, cs = tmp_path / "t.md", tmp_path / "t.csv"
    res = _run(recorded_run, "--markdown", md, "--csv", cs)
    assert res.returncode == 0, res.stderr
    text = res.stdout
    assert summary["world"] in text
    lines = text.splitlines()
    assert lines[0].split()[0] == "world"
    row = next(ln for ln in lines if ln.startswith(summary["world"]))
    lms = summary["landmarks"]
    visited = sum(1 for l in lms if l["state"] == "visited")
    correct = sum(1 for l in lms if l["classification_correct"])
    cells = row.split()
    assert cells[:4] == [summary["world"], str(summary["seed"]), summary["mode"], summary["outcome"]]
    assert cells[4] == f"{visited}/{len(lms)}" and cells[5] == f"{correct}/{len(lms)}"
    assert cells[6] == f"{summary['path_length_m']:.1f}"
    assert cells[7] == f"{summary['sim_time_s']:.1f}"
    assert cells[8] == f"{summary['wall_time_s']:.2f}"
    assert cells[9] == f"{summary['real_time_factor']:.0f}"
    assert cells[10] == str(summary["lockstep_misses"]) and cells[11] == str(summary["contacts"])
    assert cells[12] == f"{summary['relation_containment']:.3f}"
    travel = summary["travel"]
    replans = travel["global_replans"] + travel["local_replans"]
    assert cells[13:] == [str(travel["global_plans"]), str(replans), str(travel["reactive_fallbacks"])]
    assert any(ln.startswith("total (1 run)") for ln in lines)
    assert lines[0].split()[-4:] == ["global", "plans", "replans", "reactive"]

    mdl = md.read_text().splitlines()
    assert mdl[0].startswith("| world | seed | mode | outcome |")
    assert set(mdl[1].replace("|", "").replace(":", "")) == {"-"}
    assert summary["world"] in mdl[2]

    rows = list(csv.DictReader(io.StringIO(cs.read_text())))
    assert tuple(rows[0].keys()) == report.CSV_COLUMNS
    assert len(rows) == 2  # the run and the totals
    r = rows[0]
    assert r["world"] == summary["world"] and r["seed"] == str(summary["seed"])
    assert int(r["landmarks_visited"]) == visited and int(r["landmarks_total"]) == len(lms)
    assert int(r["classified_correct"]) == correct
    assert float(r["path_length_m"]) == summary["path_length_m"]
    assert float(r["sim_time_s"]) == summary["sim_time_s"]
    assert int(r["contacts"]) == summary["contacts"]
    assert int(r["lockstep_misses"]) == summary["lockstep_misses"]
    assert int(r["global_plans"]) == travel["global_plans"]
    assert int(r["replans"]) == replans
    assert int(r["reactive_fallbacks"]) == travel["reactive_fallbacks"]


def test_report_parent_dir_and_malformed(recorded_run: Path, tmp_path: Path) -> None:
    for name in ("a", "b"):
        (tmp_path / "suite" / name).mkdir(parents=True)
        shutil.copy(recorded_run / "summary.json", tmp_path / "suite" / name / "summary.json")
    bad = tmp_path / "suite" / "deep" / "broken"
    bad.mkdir(parents=True)
    (bad / "summary.json").write_text("{not json")
    res = _run(tmp_path / "suite")
    assert res.returncode == 1
    assert str(bad / "summary.json") in res.stderr and "1 malformed summary skipped" in res.stderr
    assert "total (2 runs)" in res.stdout


def test_report_empty_dir(tmp_path: Path) -> None:
    res = _run(tmp_path)
    assert res.returncode == 2
    assert "no runs" in res.stderr


def _summary(**extra) -> dict:
    """A small explore-summary/1 by hand: two landmarks, one visited."""
    s = {"format": report.FORMAT, "world": "w", "seed": 1, "mode": "explore", "outcome": "complete",
         "landmarks": [{"id": 1, "state": "visited", "classification_correct": True},
                       {"id": 2, "state": "seen", "classification_correct": False}],
         "path_length_m": 12.5, "sim_time_s": 100.0, "wall_time_s": 2.0, "real_time_factor": 50.0,
         "lockstep_misses": 0, "contacts": 1, "relation_containment": 1.0}
    s.update(extra)
    return s


TRAVEL = {"selections": 6, "selected_by_graph": 4, "global_plans": 5, "global_replans": 2,
          "local_plans": 14, "local_replans": 7, "stages_done": 9, "reactive_fallbacks": 1}


def test_travel_figures() -> None:
    assert report.travel_figures(_summary(travel=TRAVEL)) == (5, 9, 1)
    assert report.travel_figures(_summary()) == (None, None, None)            # older summary
    assert report.travel_figures(_summary(travel=None)) == (None, None, None)  # no status arrived
    assert report.travel_figures(_summary(travel={"global_plans": 3})) == (3, None, None)
    for bad in ("many", [1], {"global_plans": 1.5}, {"reactive_fallbacks": True}):
        try:
            report.travel_figures(_summary(travel=bad))
        except report.MalformedSummary:
            continue
        raise AssertionError(f"travel {bad!r} accepted")


def test_report_with_and_without_travel(tmp_path: Path) -> None:
    for name, s in (("new", _summary(travel=TRAVEL)), ("old", _summary()),
                    ("nostatus", _summary(travel=None))):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps(s))
    cs = tmp_path / "t.csv"
    res = _run(tmp_path / "new", tmp_path / "old", tmp_path / "nostatus", "--csv", cs)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    rows = [ln.split() for ln in lines if ln.startswith("w ")]
    assert [r[-3:] for r in rows] == [["5", "9", "1"], ["-", "-", "-"], ["-", "-", "-"]]
    total = next(ln for ln in lines if ln.startswith("total (3 runs)"))
    assert total.split()[-3:] == ["5", "9", "1"]  # summed over the runs that give them
    csv_rows = list(csv.DictReader(io.StringIO(cs.read_text())))
    assert [(r["global_plans"], r["replans"], r["reactive_fallbacks"]) for r in csv_rows] == [
        ("5", "9", "1"), ("", "", ""), ("", "", ""), ("5", "9", "1")]

    only_old = report.totals([report.row_from_summary(_summary())])
    assert report.cells(only_old)[-3:] == ["-", "-", "-"]


def test_report_skips_a_malformed_travel(tmp_path: Path) -> None:
    (tmp_path / "summary.json").write_text(json.dumps(_summary(travel="lots")))
    res = _run(tmp_path)
    assert res.returncode == 2
    assert "travel is not an object" in res.stderr
