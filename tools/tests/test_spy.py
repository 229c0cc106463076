"""explore_tools.spy: lcm-spy, headless under Xvfb in a private network namespace, loads the
project's types and lists every channel of a run, decoded, while messages are on the bus.

Signals checked: lcm-spy's own "Found N LCM types" line (N >= the project's type count, and
every type's class in the jar); lcm-spy's channel table as its window shows it, read inside
lcm-spy's JVM by a small Java agent (SpyTableProbe.java beside this file, loaded through the
launcher's LCM_JVM_OPT): each of the eight channels of a run is listed with the short name of
its decoded type (an undecoded channel shows "?? <fingerprint>"); no decode exception printed;
and a non-blank screenshot (xwd -root → PNG, kept in the test's tmp dir and copied to
/tmp/explore-test-spy.png).
"""
from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path
from typing import Dict, Tuple

import pytest

from explore_tools import lcmtypes, spy

REPO = Path(__file__).resolve().parents[2]
URL = "udpm://239.255.76.67:7667?ttl=0"
STABLE_SHOT = Path("/tmp/explore-test-spy.png")
PROBE_SRC = Path(__file__).resolve().with_name("SpyTableProbe.java")

#: Every channel a run carries and the type on it: hostsim publishes the frames and the truth,
#: explore-firmware the commands and its telemetry (the defaults of hostsim's run options and
#: of explore-firmware's --*-channel options).
RUN_CHANNELS = dict(lcmtypes.channels.CHANNEL_TYPES)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=5)


def _start_xvfb(log: Path, display_number: int):
    """Xvfb on display :display_number; returns (proc, ':N') once it accepts connections."""
    import socket
    proc = subprocess.Popen(["Xvfb", f":{display_number}", "-ac", "-screen", "0", "1280x800x24",
                             "-nolisten", "tcp"], stdout=open(log, "w"), stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and proc.poll() is None:
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sk:
            try:
                sk.connect(f"/tmp/.X11-unix/X{display_number}")
                return proc, f":{display_number}"
            except OSError:
                pass
        time.sleep(0.1)
    _stop(proc)
    raise AssertionError(f"Xvfb on :{display_number} accepts no connection; see {log}: "
                         f"{log.read_text()[-1000:]}")


def _wait_for(path: Path, pattern: str, timeout_s: float, proc: subprocess.Popen):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        m = re.search(pattern, path.read_text(errors="replace"))
        if m:
            return m
        if proc.poll() is not None:
            break
        time.sleep(0.1)
    return None


def _messages(i: int):
    """One message for every channel of RUN_CHANNELS, for frame i: (channel, message)."""
    from explore_tools import lcmtypes as t
    utime = i * 100000
    f = t.sensor_frame_t(); f.seq = i; f.utime = utime; f.range_count = 8
    f.range_max_m = 5.0; f.range_m = [5.0] * 32; f.obs_count = 1
    f.obs = [t.landmark_observation_t() for _ in range(16)]; f.obs[0].id = 3
    f.obs[0].range_m = 1.5
    c = t.motion_cmd_t(); c.seq = i; c.utime = utime; c.v_m_s = 0.3
    c.state = t.motion_cmd_t.STATE_TRAVEL
    s = t.explorer_status_t(); s.utime = utime
    rel = t.relation_t(); rel.from_id = 3; rel.to_id = 4; rel.tx_lo_m = 1.0; rel.tx_hi_m = 1.2
    rel.fused_count = 1
    rs = t.relation_set_t(); rs.utime = utime; rs.count = 1; rs.relations = [rel]
    m = t.local_map_t(); m.utime = utime; m.landmark_id = 3; m.rings = 2; m.sectors = 2
    m.ring_edge_count = 3; m.ring_edge_m = [0.0, 0.5, 1.0]; m.cell_count = 4
    m.log_odds_scale = 0.1; m.occupied = [0, 10, -10, 0]; m.visible = [5, 5, 0, 0]
    m.place_of_cell = [0, -1, -1, -1]; m.place_count = 1
    g = t.place_graph_t(); g.utime = utime; g.node_count = 2; g.node_landmark_id = [3, 4]
    g.node_place = [0, 0]; g.node_centroid_x_m = [1.0, 2.0]; g.node_centroid_y_m = [0.0, 0.0]
    g.edge_count = 1; g.edge_from = [0]; g.edge_to = [1]; g.edge_cost_m = [1.0]
    g.edge_region_cells = [3]; g.plan_count = 2; g.plan_nodes = [0, 1]
    tr = t.truth_t(); tr.seq = i; tr.utime = utime; tr.x_m = 0.05 * i; tr.y_m = 1.0
    tr.visible_count = 1; tr.visible_ids = [3]
    k = t.control_t(); k.utime = utime; k.seq = i; k.source = "explore-ctl"; k.cmd = t.control_t.CMD_PAUSE
    ch = lcmtypes.channels
    return [(ch.SENSOR, f), (ch.CMD, c), (ch.STATUS, s), (ch.RELATIONS, rs), (ch.MAP, m),
            (ch.GRAPH, g), (ch.TRUTH, tr), (ch.CONTROL, k)]


def _publish(seconds: float) -> None:
    import lcm
    lc = lcm.LCM(URL)
    end = time.monotonic() + seconds
    i = 0
    while time.monotonic() < end:
        for channel, msg in _messages(i):
            lc.publish(channel, msg.encode())
        i += 1
        time.sleep(0.1)


def _probe_jar(tmp_path: Path) -> Path:
    """SpyTableProbe compiled into a Java agent jar (Premain-Class in its manifest)."""
    classes = tmp_path / "probe-classes"
    classes.mkdir()
    subprocess.run(["javac", "-d", str(classes), str(PROBE_SRC)], check=True, timeout=120)
    jar = tmp_path / "spy-table-probe.jar"
    with zipfile.ZipFile(jar, "w") as z:
        z.writestr("META-INF/MANIFEST.MF",
                   "Manifest-Version: 1.0\r\nPremain-Class: SpyTableProbe\r\n\r\n")
        for cls in classes.glob("*.class"):
            z.write(cls, cls.name)
    return jar


def _spy_table(log_text: str) -> Dict[str, Tuple[str, int]]:
    """The last channel table the probe printed: channel → (type shown, messages received)."""
    blocks = re.findall(r"((?:^spy-table: .*\n)+)^spy-table-end: \d+$", log_text, re.M)
    table: Dict[str, Tuple[str, int]] = {}
    if blocks:
        for line in blocks[-1].splitlines():
            channel, shown, count = line[len("spy-table: "):].split("\t")
            table[channel] = (shown, int(count))
    return table


def _table_complete(log_text: str) -> bool:
    table = _spy_table(log_text)
    return all(ch in table and table[ch][0] == tn for ch, tn in RUN_CHANNELS.items())


def _inside(tmp_path: Path, shot: Path) -> None:
    from PIL import Image
    import numpy as np
    from explore_tools import lcmtypes

    for tool in ("Xvfb", "xwd", "java", "javac"):
        assert shutil.which(tool), f"{tool} is not installed (tools/bootstrap)"
    # the jar of the build under test (EXPLORE_BUILD), else the default one
    build = os.environ.get("EXPLORE_BUILD")
    jar = Path(build) / "lcm_types" / "explore_types.jar" if build else spy.DEFAULT_JAR
    assert jar.is_file(), f"{jar} missing: build the host preset"
    names = set(zipfile.ZipFile(jar).namelist())
    for tn in lcmtypes.TYPE_NAMES:
        assert f"explore/{tn}.class" in names, f"{tn} not in {jar}"

    probe = _probe_jar(tmp_path)
    spy_log = tmp_path / "spy.log"
    proc = None
    # The JVM of lcm-spy now and then fails to open a display that Xvfb has just reported
    # ready ("Can't connect to X11 window server"), although plain X clients connect: then a
    # fresh server is started and the spy tried again, at most three times.
    for attempt in range(3):
        # a display of its own, away from :0 and from other runs of this test
        xvfb, display = _start_xvfb(tmp_path / f"xvfb{attempt}.log", 100 + (os.getpid() % 400) + attempt)
        env = dict(os.environ, DISPLAY=display)
        env.pop("WAYLAND_DISPLAY", None)
        # the launcher's own JVM options (lcm-spy's defaults) plus the table probe
        env["LCM_JVM_OPT"] = f"-Xmx128m -Xms64m -javaagent:{probe}"
        proc = subprocess.Popen([sys.executable, "-m", "explore_tools.spy", "--lcm-url", URL, "--jar", str(jar)],
                                cwd=REPO / "tools", env=env, stdout=open(spy_log, "w"),
                                stderr=subprocess.STDOUT, start_new_session=True)
        m = _wait_for(spy_log, r"Found (\d+) LCM types", 40, proc)
        if m or "Can't connect to X11" not in spy_log.read_text(errors="replace"):
            break
        proc.wait(timeout=10)
        _stop(xvfb)
    try:
        assert m, f"lcm-spy did not report its types within 40 s:\n{spy_log.read_text()[-3000:]}"
        assert int(m.group(1)) >= len(lcmtypes.TYPE_NAMES), m.group(0)
        assert _wait_for(spy_log, r"Found \d+ plugins", 30, proc), spy_log.read_text()[-3000:]
        _publish(3.0)
        time.sleep(1.0)  # a repaint, and the probe's next look at the table
        deadline = time.monotonic() + 10
        while not _table_complete(spy_log.read_text(errors="replace")) and \
                time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.2)
        assert proc.poll() is None, f"lcm-spy ended early:\n{spy_log.read_text()[-3000:]}"
        xwd = tmp_path / "screen.xwd"
        subprocess.run(["xwd", "-root", "-silent", "-display", display, "-out", str(xwd)],
                       check=True, timeout=20)
        w, h = spy.xwd_to_png(xwd, shot)
        assert (w, h) == (1280, 800)
    finally:
        if proc is not None and proc.poll() is None:
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=5)
        _stop(xvfb)

    log = spy_log.read_text(errors="replace")
    assert "spy-table-error" not in log, log[-3000:]
    table = _spy_table(log)
    assert table, f"the probe never saw lcm-spy's channel table:\n{log[-3000:]}"
    shown = "\n".join(f"  {ch}: {tn} ({n} messages)" for ch, (tn, n) in sorted(table.items()))
    for channel, type_name in RUN_CHANNELS.items():
        assert channel in table, f"lcm-spy does not list {channel}; it lists:\n{shown}"
        assert table[channel][0] == type_name, (
            f"lcm-spy shows {channel} as {table[channel][0]!r}, not decoded as {type_name}:\n{shown}")
        assert table[channel][1] > 0, f"lcm-spy counted no message on {channel}:\n{shown}"
    assert "Spy.messageReceived ex" not in log, log[-3000:]
    assert "WARNING: Class changed" not in log, log[-3000:]
    img = np.asarray(Image.open(shot).convert("RGB"))
    lit = (img.sum(axis=2) > 30).mean()          # the root window of Xvfb is black
    colours = len(np.unique(img.reshape(-1, 3), axis=0))
    assert lit > 0.05, f"screenshot nearly blank ({lit:.1%} lit): {shot}"
    assert colours > 8, f"screenshot has only {colours} colours: {shot}"


def test_spy_decodes_explore_types_headless(tmp_path):
    shot = Path(os.environ.get("EXPLORE_SPY_SHOT", tmp_path / "spy.png"))
    if os.environ.get("EXPLORE_IN_NETNS") == "1":
        _inside(tmp_path, shot)
        return
    from explore_tools import lcmtypes
    env = dict(os.environ, EXPLORE_SPY_SHOT=str(shot),
               **{lcmtypes.ENV_VAR: str(lcmtypes.types_dir())})  # absolute: cwd changes
    res = subprocess.run(
        [str(REPO / "tools" / "netns-run"), "--", sys.executable, "-m", "pytest", "-q", "-x",
         "-p", "no:cacheprovider", "--basetemp", str(tmp_path / "inner"),
         f"{Path(__file__).resolve()}::test_spy_decodes_explore_types_headless"],
        cwd=REPO / "tools", env=env, capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, f"inner test failed:\n{res.stdout[-4000:]}\n{res.stderr[-2000:]}"
    assert shot.is_file()
    shutil.copyfile(shot, STABLE_SHOT)
    print(f"lcm-spy screenshot: {shot} (copy: {STABLE_SHOT})")


def test_spy_missing_jar_is_a_clear_error(tmp_path):
    res = subprocess.run([sys.executable, "-m", "explore_tools.spy", "--jar",
                          str(tmp_path / "nope.jar")], cwd=REPO / "tools",
                         capture_output=True, text=True, timeout=30)
    assert res.returncode == 2
    assert "cmake --preset host" in res.stderr and "nope.jar" in res.stderr


def test_spy_help():
    res = subprocess.run([sys.executable, "-m", "explore_tools.spy", "--help"],
                         cwd=REPO / "tools", capture_output=True, text=True, timeout=30)
    assert res.returncode == 0 and "--lcm-url" in res.stdout and "--jar" in res.stdout
