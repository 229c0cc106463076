"""explore_tools.replay: the regression test on a recorded log, and a tampered log."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import lcm

from conftest import FIRMWARE
from explore_tools import lcmtypes

TAMPERED_SEQ = 321


def _replay(run_dir: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "explore_tools.replay", str(run_dir),
                           "--firmware", str(FIRMWARE)],
                          capture_output=True, text=True, timeout=300)


def test_replay_recorded_run_identical(recorded_run: Path) -> None:
    res = _replay(recorded_run)
    assert res.returncode == 0, res.stdout + res.stderr
    m = re.search(r"^(\d+) frames replayed, all commands identical", res.stdout, re.M)
    assert m, res.stdout
    assert int(m.group(1)) > 1000


def test_replay_tampered_log_reports_seq(recorded_run: Path, tmp_path: Path) -> None:
    run = tmp_path / "tampered"
    run.mkdir()
    shutil.copy(recorded_run / "summary.json", run / "summary.json")
    src = lcm.EventLog(str(recorded_run / "log.lcm"), "r")
    dst = lcm.EventLog(str(run / "log.lcm"), "w", overwrite=True)
    changed = 0
    for ev in src:
        data = ev.data
        if ev.channel == lcmtypes.channels.CMD:
            cmd = lcmtypes.motion_cmd_t.decode(data)
            if cmd.seq == TAMPERED_SEQ and not changed:
                cmd.v_m_s = cmd.v_m_s + 0.125
                data = cmd.encode()
                changed += 1
        dst.write_event(ev.timestamp, ev.channel, data)
    dst.close()
    src.close()
    assert changed == 1
    res = _replay(run)
    assert res.returncode == 1, res.stdout + res.stderr
    first = next(ln for ln in res.stdout.splitlines() if "first difference" in ln)
    assert f"seq {TAMPERED_SEQ} " in first and "v_m_s" in first, first
    assert "1 differed" in res.stdout
