"""explore_tools.fig3: the Figure 3 claim measured on a real run of the corridor world (real
firmware and hostsim over LCM in a private network namespace), and its pose algebra."""
from __future__ import annotations

import json
import math
import subprocess
import sys

from conftest import FIRMWARE, HOSTSIM, REPO

from explore_tools import fig3
from explore_tools import world as worldmod


def test_pose_algebra_and_truth():
    a = (1.0, -2.0, 0.7)
    ident = fig3.compose(a, fig3.inverse(a))
    assert all(abs(v) < 1e-12 for v in ident)
    w = worldmod.load(REPO / "hostsim" / "worlds" / "fig3_corridor.json")
    # landmark 2's frame in landmark 1's, and back: inverses of each other
    t12, t21 = fig3.truth_relation(w, 1, 2), fig3.truth_relation(w, 2, 1)
    back = fig3.compose(t12, t21)
    assert all(abs(v) < 1e-9 for v in back)
    assert math.isclose(math.hypot(t12[0], t12[1]), math.hypot(4.1 - 1.5, 3.0), rel_tol=1e-9)


def test_corridor_relations_stay_bounded_while_the_global_frame_grows(tmp_path):
    out = tmp_path / "run"
    res = subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "explore_tools.launch",
         "--world", str(REPO / "hostsim" / "worlds" / "fig3_corridor.json"), "--seed", "1", "--out", str(out),
         "--firmware", str(FIRMWARE), "--hostsim", str(HOSTSIM)],
        capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, f"stdout:\n{res.stdout[-2000:]}\nstderr:\n{res.stderr[-2000:]}"
    f = fig3.measure(out)
    assert f.chain == list(range(1, 16))
    rel = [r for r in f.rows if r.rel_error_m is not None]
    glob1 = [r for r in f.rows if r.glob1_width_m is not None]
    assert len(rel) >= 12 and len(glob1) == 14, (len(rel), len(glob1))
    # every relation of the relational map holds the truth, and stays narrow along the chain
    assert f.rel_containment == 1.0
    assert max(r.rel_width_m for r in rel) < 1.0 and f.rel_error_max_m < 0.25
    # the global frame's bound grows with k, to far beyond any relation's at the end
    widths = [r.glob1_width_m for r in glob1]
    assert all(b >= a for a, b in zip(widths, widths[1:])), widths
    assert widths[-1] > 50 * max(r.rel_width_m for r in rel)
    assert f.glob1_containment == 1.0
    # the CLI: the table, the picture and the figures
    res = subprocess.run([sys.executable, "-m", "explore_tools.fig3", str(out), "--png", str(tmp_path / "f.png"),
                          "--json", str(tmp_path / "f.json")], capture_output=True, text=True, timeout=120,
                         cwd=REPO / "tools")
    assert res.returncode == 0, res.stderr
    assert "| 14 → 15 |" in res.stdout and "containment: relational 1.0" in res.stdout
    assert (tmp_path / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((tmp_path / "f.json").read_text())["rel_containment"] == 1.0
    res = subprocess.run([sys.executable, "-m", "explore_tools.fig3", str(tmp_path)], capture_output=True,
                         text=True, timeout=60, cwd=REPO / "tools")
    assert res.returncode == 2 and "is not a run directory" in res.stderr
