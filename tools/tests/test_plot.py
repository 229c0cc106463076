"""The trajectory picture (Figure 5 style) of a real recorded run, and the world files it reads:
read as hostsim reads them (a byte order mark, a directory, an empty or oversized file, deep
nesting), checked against hostsim itself (``hostsim --world FILE --bench-physics 1`` loads the
world and simulates one period)."""
from __future__ import annotations

import codecs
import json
import math
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from explore_tools import plot
from explore_tools import world as worldmod

REPO = Path(__file__).resolve().parents[2]
FIG5 = REPO / "hostsim" / "worlds" / "fig5_room.json"
BUILD = Path(os.environ.get("EXPLORE_BUILD", REPO / "build" / "host"))
HOSTSIM = Path(os.environ.get("EXPLORE_HOSTSIM", BUILD / "hostsim" / "hostsim"))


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


def _hostsim_verdict(path: Path) -> str:
    """"ok" or hostsim's one-line refusal of the world file at ``path`` (exit status 2)."""
    assert HOSTSIM.is_file(), f"hostsim not built at {HOSTSIM}"
    res = subprocess.run([str(HOSTSIM), "--world", str(path), "--bench-physics", "1"],
                         capture_output=True, text=True, timeout=60)
    if res.returncode == 0:
        return "ok"
    assert res.returncode == 2 and res.stderr.startswith("hostsim: ") and res.stderr.count("\n") == 1, res.stderr
    return res.stderr[len("hostsim: "):].rstrip("\n")


def _python_verdict(path: Path) -> str:
    try:
        worldmod.load(path)
    except worldmod.WorldFileError as e:
        return str(e)
    return "ok"


def _files(tmp_path: Path):
    """(name, path) of files hostsim and the tools must read alike."""
    fig5 = FIG5.read_bytes()
    files = {
        "bom": codecs.BOM_UTF8 + fig5,
        "empty": b"",
        "blank": b" \n\t\n",
        "only_bom": codecs.BOM_UTF8,
        "utf16": codecs.BOM_UTF16_LE + fig5.decode().encode("utf-16-le"),
        "utf32": codecs.BOM_UTF32_BE + fig5.decode().encode("utf-32-be"),
        "deep": b'{"format": "explore-world/1",\n "x": ' + b"[" * 200_000 + b"]" * 200_000 + b"}",
    }
    out = []
    for name, data in files.items():
        f = tmp_path / f"{name}.json"
        f.write_bytes(data)
        out.append((name, f))
    big = tmp_path / "big.json"
    with open(big, "wb") as f:
        f.truncate(worldmod.MAX_FILE_BYTES + 1)  # sparse
    out.append(("big", big))
    (tmp_path / "dir.json").mkdir()
    out.append(("dir", tmp_path / "dir.json"))
    out.append(("missing", tmp_path / "missing.json"))
    return out


def test_world_files_read_as_hostsim_reads_them(tmp_path):
    want = {
        "bom": "ok",
        "empty": "empty.json: file: is empty",
        "blank": "blank.json: file: holds only white space",
        "only_bom": "only_bom.json: file: holds only a UTF-8 byte order mark",
        "utf16": "utf16.json: file: is UTF-16 (byte order mark FF FE); a world file is UTF-8",
        "utf32": "utf32.json: file: is UTF-32 (byte order mark 00 00 FE FF); a world file is UTF-8",
        "deep": "deep.json: line 2, column 70: arrays and objects nested more than 64 deep (the limit)",
        "big": "big.json: file: is 16777217 bytes, more than the limit of 16777216 (16 MiB)",
        "dir": "dir.json: file: is a directory, not a world file",
        "missing": "missing.json: file: cannot open (No such file or directory)",
    }
    files = _files(tmp_path)
    assert sorted(name for name, _ in files) == sorted(want)
    for name, f in files:
        py, cpp = _python_verdict(f), _hostsim_verdict(f)
        assert py == cpp, f"{name}: the tools say {py!r}, hostsim {cpp!r}"
        assert py == want[name] or py.endswith("/" + want[name]), f"{name}: {py!r}"


def test_brackets_in_strings_are_not_nesting(tmp_path):
    f = tmp_path / "w.json"
    doc = json.loads(FIG5.read_text())
    doc["description"] = "[" * 100 + "{" * 100
    f.write_text(json.dumps(doc))
    assert _python_verdict(f) == "ok" and _hostsim_verdict(f) == "ok"


def test_bom_world_is_the_same_world(tmp_path):
    f = tmp_path / "bom.json"
    f.write_bytes(codecs.BOM_UTF8 + FIG5.read_bytes())
    a, b = worldmod.load(FIG5), worldmod.load(f)
    assert (a.start, a.obstacles, a.landmarks) == (b.start, b.obstacles, b.landmarks)
    assert b.name == "fig5_room"


def test_malformed_world_named_with_its_position(tmp_path):
    f = tmp_path / "bad.json"
    f.write_text('{"format": "explore-world/1",\n  "robot": {"start": [1, 1, 0] "radius": 0.2}}')
    with pytest.raises(worldmod.WorldFileError, match=r"bad.json: line 2, column 32: malformed JSON: Expecting ',' delimiter"):
        worldmod.load(f)
    assert _hostsim_verdict(f).startswith(f"{f}: line 2, column 39: malformed JSON")
    f.write_text('{"format": "explore-world/1"}')
    with pytest.raises(worldmod.WorldFileError, match=r"bad.json: not a valid explore-world/1 file \(missing 'robot'\)"):
        worldmod.load(f)


def test_plot_with_a_bom_world(recorded_run, tmp_path):
    world = tmp_path / "bom_world.json"
    world.write_bytes(codecs.BOM_UTF8 + Path(json.loads((recorded_run / "summary.json").read_text())["world_file"]).read_bytes())
    png = tmp_path / "bom.png"
    assert plot.main([str(recorded_run), "--world", str(world), "--png", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_with_a_world_that_is_not_one_exits_2(recorded_run, tmp_path, capsys):
    assert plot.main([str(recorded_run), "--world", str(tmp_path), "--png", str(tmp_path / "x.png")]) == 2
    assert f"plot: {tmp_path}: file: is a directory, not a world file" in capsys.readouterr().err
    empty = tmp_path / "empty.json"
    empty.write_bytes(b"")
    assert plot.main([str(recorded_run), "--world", str(empty), "--png", str(tmp_path / "x.png")]) == 2
    assert f"plot: {empty}: file: is empty" in capsys.readouterr().err
