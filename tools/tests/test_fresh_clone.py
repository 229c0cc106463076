"""The README's main command on a fresh clone: ``tools/explore`` with nothing built.

A newcomer runs ``tools/explore`` first. This test clones the repository's committed HEAD into
an empty folder (sharing only the Python venv, which the bootstrap would make the same), runs the
main command there with none of the test build's variables set, and checks that it built what it
needs itself, explored, and left a summary and a picture. It fails when the launcher leans on
anything that only the test command (``tools/test``, the ``host`` preset) makes.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

#: Variables through which the test build could leak into the run.
LEAKS = ("EXPLORE_TYPES_PYTHON", "EXPLORE_FIRMWARE", "EXPLORE_HOSTSIM", "EXPLORE_BUILD", "PYTHONPATH")


def test_main_command_on_a_fresh_clone(tmp_path: Path) -> None:
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "--quiet", str(REPO), str(clone)], check=True, timeout=120)
    assert not (clone / "build").exists()
    # The clone shares this checkout's venv; its bootstrap would rebuild that venv for the clone
    # (and leave it pointing there) if the clone's requirements differed from what it was made for.
    wanted = hashlib.sha256(b"".join((clone / "tools" / f).read_bytes()
                                     for f in ("requirements.txt", "pyproject.toml"))).hexdigest()
    stamp = (REPO / ".venv" / ".bootstrap-stamp").read_text().strip()
    assert stamp == wanted, ("the venv was made for other requirements than the committed ones; "
                             "commit tools/requirements.txt and tools/pyproject.toml, then run tools/bootstrap")
    (clone / ".venv").symlink_to(REPO / ".venv", target_is_directory=True)
    env = {k: v for k, v in os.environ.items() if k not in LEAKS}
    out = tmp_path / "run"
    res = subprocess.run([str(clone / "tools" / "explore"), "--max-sim-time", "60", "--out", str(out)],
                         cwd=clone, env=env, capture_output=True, text=True, timeout=1200)
    assert res.returncode == 0, f"tools/explore failed on a fresh clone:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}"
    assert not (clone / "build" / "host").exists(), "the main command built the test preset"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["format"] == "explore-summary/1"
    assert summary["world"] == "fig5_room"
    assert summary["sim_time_s"] > 0
    assert any(l.get("seen") for l in summary["landmarks"]), "nothing was seen in 60 s"
    assert (out / "trajectory.png").stat().st_size > 10_000
    assert "outcome" in res.stdout and "picture" in res.stdout
