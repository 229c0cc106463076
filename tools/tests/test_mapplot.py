"""Local-map (Figure 4) and place-graph pictures of a real recorded run."""
from __future__ import annotations

import codecs
import json
import subprocess
import sys
from pathlib import Path

import pytest

from explore_tools import lcmtypes, mapplot

PNG = b"\x89PNG\r\n\x1a\n"


def test_maps_and_place_graph_written(recorded_run, tmp_path):
    out = tmp_path / "pics"
    assert mapplot.main([str(recorded_run), "--out", str(out)]) == 0
    maps = sorted(out.glob("map_*.png"))
    assert maps, "no map picture written"
    for p in maps + [out / "place_graph.png"]:
        data = p.read_bytes()
        assert data[:8] == PNG and len(data) > 10_000, p


def test_single_landmark(recorded_run, tmp_path):
    maps, _, _ = mapplot.read_log(recorded_run)
    lid = sorted(maps)[0]
    out = tmp_path / "one"
    assert mapplot.main([str(recorded_run), "--landmark", str(lid), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.glob("map_*.png")) == [f"map_{lid}.png"]


def test_unknown_landmark_is_an_error(recorded_run, tmp_path, capsys):
    assert mapplot.main([str(recorded_run), "--landmark", "999", "--out", str(tmp_path)]) == 2
    assert "999" in capsys.readouterr().err


def test_no_log_gives_clear_error_and_exit_2(tmp_path):
    res = subprocess.run([sys.executable, "-m", "explore_tools.mapplot", str(tmp_path)],
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert "log.lcm is missing" in res.stderr


def test_log_without_maps_is_an_error(tmp_path):
    import lcm
    log = lcm.EventLog(str(tmp_path / "log.lcm"), "w", overwrite=True)
    log.write_event(0, lcmtypes.channels.STATUS, b"")
    log.close()
    with pytest.raises(mapplot.MapPlotError, match=f"no {lcmtypes.channels.MAP}"):
        mapplot.draw(tmp_path)
    assert mapplot.main([str(tmp_path)]) == 2


def test_help():
    res = subprocess.run([sys.executable, "-m", "explore_tools.mapplot", "--help"], capture_output=True, text=True)
    assert res.returncode == 0 and "--landmark" in res.stdout


def test_bom_world_draws_the_place_graph(recorded_run, tmp_path):
    # A world file with a UTF-8 byte order mark is read as hostsim reads it: the mark skipped.
    world = tmp_path / "bom_world.json"
    world.write_bytes(codecs.BOM_UTF8 + Path(json.loads((recorded_run / "summary.json").read_text())["world_file"]).read_bytes())
    out = tmp_path / "pics"
    assert mapplot.main([str(recorded_run), "--world", str(world), "--out", str(out)]) == 0
    assert (out / "place_graph.png").read_bytes()[:8] == PNG


def test_world_that_is_not_one_exits_2(recorded_run, tmp_path, capsys):
    utf16 = tmp_path / "utf16.json"
    utf16.write_bytes(codecs.BOM_UTF16_LE + "{}".encode("utf-16-le"))
    assert mapplot.main([str(recorded_run), "--world", str(utf16), "--out", str(tmp_path / "pics")]) == 2
    assert f"mapplot: {utf16}: file: is UTF-16 (byte order mark FF FE); a world file is UTF-8" in capsys.readouterr().err
