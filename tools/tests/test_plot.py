"""The trajectory picture (Figure 5 style) of a real recorded run."""
from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

from explore_tools import plot
from explore_tools import world as worldmod


def _world(run: Path) -> worldmod.World:
    return worldmod.load(Path(json.loads((run / "summary.json").read_text())["world_file"]))


def test_trajectory_png_and_svg_written(recorded_run, tmp_path):
    png = plot.draw_run(recorded_run, png=tmp_path / "traj.png")
    assert png == tmp_path / "traj.png"
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 10_000
    svg = tmp_path / "traj.svg"
    assert svg.is_file() and svg.stat().st_size > 10_000
    root = ET.parse(svg).getroot()
    assert root.tag.endswith("svg")


def test_believed_path_follows_true_path(recorded_run):
    w = _world(recorded_run)
    believed = plot.believed_positions(recorded_run, w)
    truth = plot.true_positions(recorded_run)
    matched = [(x, y, truth[seq]) for seq, x, y in believed if seq in truth]
    assert len(matched) >= 100, f"only {len(matched)} frames with an observation matched the truth"
    close = sum(1 for x, y, t in matched if math.hypot(x - t[0], y - t[1]) <= 1.5)
    assert close >= 0.9 * len(matched), f"{close}/{len(matched)} believed positions within 1.5 m"


def test_commanded_states_cover_travel_and_circumnavigation(recorded_run):
    states = set(plot.commanded_states(recorded_run).values())
    assert states & set(plot.TRAVEL_STATES)
    assert plot.CIRCUMNAVIGATE_STATE in states


def test_cli_missing_log_exits_2(tmp_path, capsys):
    (tmp_path / "summary.json").write_text("{}")
    assert plot.main([str(tmp_path)]) == 2
    assert "log.lcm" in capsys.readouterr().err
