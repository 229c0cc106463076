"""The step-cost report: ticks to instructions, the figures, the costliest operation."""
from __future__ import annotations

from explore_tools import stepcost


def _csv(path, rows):
    path.write_text("seq,state,result,work,step_ticks\n" + "".join(f"{a},{b},{c},{d},{e}\n" for a, b, c, d, e in rows))
    return path


def test_figures_from_ticks_at_the_clock_rate(tmp_path):
    # 25 MHz under -icount shift=0: one tick is 40 instructions
    rows = [(i, 3, 0, 1, 1000) for i in range(98)] + [(98, 3, 0, 1 | 8, 20000), (99, 5, 0, 1 | 256, 30000),
                                                      (100, 3, 1, 0, 0)]   # a refused frame: left out
    run = stepcost.load(_csv(tmp_path / "c.csv", rows), 25e6)
    f = stepcost.figures(run.steps)
    assert f["steps"] == 100
    assert f["median"] == 40_000
    assert f["max"] == 1_200_000
    assert f["p99"] == 800_000
    s = stepcost.summarise(tmp_path / "c.csv", 25e6)
    assert s["within_targets"] is False
    assert s["worst_step"]["seq"] == 99 and s["worst_step"]["state"] == "circumnavigate"
    assert s["worst_step"]["costliest_operation"] == "frontier"


def test_report_names_the_costliest_operation_and_fails_over_target(tmp_path, capsys):
    _csv(tmp_path / "stepcost.csv", [(1, 3, 0, 1, 100), (2, 3, 0, 1 | 4, 900), (3, 3, 0, 1 | 4 | 32, 30000)])
    rc = stepcost.main([str(tmp_path / "stepcost.csv"), "--clock-hz", "25e6", "--out", str(tmp_path / "rep")])
    out = capsys.readouterr().out
    assert rc == 1
    assert "| places |" in out and "| select |" in out
    assert (tmp_path / "rep" / "stepcost.png").read_bytes()[:4] == b"\x89PNG"


def test_bad_input_is_refused(tmp_path):
    (tmp_path / "x.csv").write_text("a,b\n1,2\n")
    assert stepcost.main([str(tmp_path / "x.csv")]) == 2
    assert stepcost.main([str(tmp_path / "nothing")]) == 2
