"""A live view of a run, following the bus: the world, the robot's true pose and trail, the
explorer's state and the landmark it currently recognises.

    python -m explore_tools.live --world FILE [--lcm-url URL] [--frames-dir DIR]
                                 [--max-seconds S] [--interval S]

Listens to EXPLORE_TRUTH (truth_t: the pose, drawn as a triangle, and its trail), EXPLORE_CMD
(motion_cmd_t: the state number → name, in the title) and EXPLORE_SENSOR (sensor_frame_t: the
landmarks recognised in the latest frame, drawn highlighted with their frame's facing axis).
Watch a run with ``python -m explore_tools.launch --realtime ...`` on the same LCM URL.

Interactive when a display exists; with --frames-dir it renders headless (Agg): one PNG per
update (every --interval s) and a JSON sidecar with what was drawn (pose, state, landmarks,
message counts), and ends after --max-seconds.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

import lcm

from explore_tools import lcmtypes
from explore_tools import plot
from explore_tools import world as worldmod

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


def state_names() -> Dict[int, str]:
    """motion_cmd_t.STATE_* value → lower-case name ("travel", "circumnavigate"...)."""
    return {getattr(lcmtypes.motion_cmd_t, a): a[len("STATE_"):].lower()
            for a in dir(lcmtypes.motion_cmd_t) if a.startswith("STATE_")}


#: This module's constants taken from the generated types (TRUTH_CHANNEL, CMD_CHANNEL,
#: SENSOR_CHANNEL: the channel names; STATE_NAMES: state_names()), made on first use by the
#: PEP 562 __getattr__ below, so that importing the module and ``--help`` need no build.
_LAZY: Dict[str, Callable[[], object]] = {
    "TRUTH_CHANNEL": lambda: lcmtypes.channels.TRUTH,
    "CMD_CHANNEL": lambda: lcmtypes.channels.CMD,
    "SENSOR_CHANNEL": lambda: lcmtypes.channels.SENSOR,
    "STATE_NAMES": state_names,
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        value = globals()[name] = _LAZY[name]()
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class LiveState:
    """What the view knows from the bus so far."""

    def __init__(self, trail_max: int = 20000):
        ch = lcmtypes.channels
        self.truth_channel, self.cmd_channel, self.sensor_channel = ch.TRUTH, ch.CMD, ch.SENSOR
        self.state_names = state_names()
        self.pose: Optional[Tuple[float, float, float]] = None
        self.trail: List[Tuple[float, float]] = []
        self.trail_max = trail_max
        self.state: Optional[int] = None
        self.landmarks: List[int] = []      # ids recognised in the latest sensor frame
        self.sim_time_s: Optional[float] = None
        self.counts = {self.truth_channel: 0, self.cmd_channel: 0, self.sensor_channel: 0}

    def on_truth(self, channel: str, data: bytes) -> None:
        try:
            t = lcmtypes.truth_t.decode(data)
        except Exception:
            return
        self.counts[self.truth_channel] += 1
        self.pose = (t.x_m, t.y_m, t.theta_rad)
        self.sim_time_s = t.utime * 1e-6
        if not self.trail or (self.trail[-1][0] - t.x_m) ** 2 + (self.trail[-1][1] - t.y_m) ** 2 > 1e-6:
            self.trail.append((t.x_m, t.y_m))
            del self.trail[:-self.trail_max]

    def on_cmd(self, channel: str, data: bytes) -> None:
        try:
            c = lcmtypes.motion_cmd_t.decode(data)
        except Exception:
            return
        self.counts[self.cmd_channel] += 1
        self.state = c.state

    def on_sensor(self, channel: str, data: bytes) -> None:
        try:
            f = lcmtypes.sensor_frame_t.decode(data)
        except Exception:
            return
        self.counts[self.sensor_channel] += 1
        n = max(0, min(f.obs_count, len(f.obs)))
        self.landmarks = [f.obs[i].id for i in range(n)]

    @property
    def state_name(self) -> Optional[str]:
        if self.state is None:
            return None
        return self.state_names.get(self.state, f"state {self.state}")

    def snapshot(self) -> dict:
        return {"pose": list(self.pose) if self.pose else None, "state": self.state,
                "state_name": self.state_name, "landmarks": list(self.landmarks),
                "sim_time_s": self.sim_time_s, "trail_points": len(self.trail),
                "counts": dict(self.counts)}


class LiveView:
    """The figure: the world drawn once, the moving parts updated in place."""

    def __init__(self, w: worldmod.World, plt):
        import matplotlib.patches as mp
        self.w, self.plt = w, plt
        self.fig, self.ax = plt.subplots(figsize=(9, 7.5))
        plot.draw_world(self.ax, w)
        self.ax.set_aspect("equal")
        self.ax.autoscale_view()
        self.ax.set_xlabel("x (m)")
        self.ax.set_ylabel("y (m)")
        (self.trail_line,) = self.ax.plot([], [], color="tab:blue", lw=1.2, label="true path")
        self.robot = mp.Polygon([[0, 0], [0, 0], [0, 0]], closed=True, facecolor="tab:red",
                                edgecolor="k", lw=1.0, zorder=5, visible=False, label="robot")
        self.ax.add_patch(self.robot)
        (self.lm_marks,) = self.ax.plot([], [], "o", ms=16, mfc="none", mec="gold", mew=3,
                                        zorder=4, label="recognised landmark")
        (self.lm_rays,) = self.ax.plot([], [], "--", color="gold", lw=1.2, zorder=3)
        (self.lm_axes,) = self.ax.plot([], [], "-", color="darkorange", lw=2.5, zorder=4)
        robot_proxy = mp.Patch(facecolor="tab:red", edgecolor="k", label="robot (true pose)")
        self.ax.legend(handles=[self.trail_line, robot_proxy, self.lm_marks],
                       loc="upper right", fontsize=8)
        self.fig.tight_layout()

    def update(self, s: LiveState) -> None:
        if s.trail:
            self.trail_line.set_data([p[0] for p in s.trail], [p[1] for p in s.trail])
        if s.pose:
            x, y, th = s.pose
            r = max(self.w.radius, 0.15) * 1.5
            pts = [(x + r * math.cos(th), y + r * math.sin(th)),
                   (x + 0.6 * r * math.cos(th + 2.5), y + 0.6 * r * math.sin(th + 2.5)),
                   (x + 0.6 * r * math.cos(th - 2.5), y + 0.6 * r * math.sin(th - 2.5))]
            self.robot.set_xy(pts)
            self.robot.set_visible(True)
        mx, my, rx, ry, ax_x, ax_y = [], [], [], [], [], []
        for lid in s.landmarks:
            lm = self.w.landmark(lid)
            if lm is None:
                continue
            px, py = lm.position
            mx.append(px); my.append(py)
            # the landmark's frame: its facing axis
            ax_x += [px, px + 0.8 * math.cos(lm.facing_rad), math.nan]
            ax_y += [py, py + 0.8 * math.sin(lm.facing_rad), math.nan]
            if s.pose:
                rx += [px, s.pose[0], math.nan]
                ry += [py, s.pose[1], math.nan]
        self.lm_marks.set_data(mx, my)
        self.lm_rays.set_data(rx, ry)
        self.lm_axes.set_data(ax_x, ax_y)
        state = s.state_name or "no command yet"
        t = f"t = {s.sim_time_s:.1f} s" if s.sim_time_s is not None else f"waiting for {s.truth_channel}"
        lms = ", ".join(str(i) for i in s.landmarks) if s.landmarks else "none"
        self.ax.set_title(f"{self.w.name} — state: {state.upper()} — {t} — landmark: {lms}")


def run(world_file: Path, url: str, frames_dir: Optional[Path], max_seconds: Optional[float],
        interval_s: float) -> int:
    import matplotlib
    headless = frames_dir is not None
    if headless or not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
                        or sys.platform in ("darwin", "win32")):
        if not headless:
            print("explore-live: no display; use --frames-dir DIR to render PNG frames",
                  file=sys.stderr)
            return 2
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = worldmod.load(world_file)
    state = LiveState()
    lc = lcm.LCM(url)
    lc.subscribe(state.truth_channel, state.on_truth)
    lc.subscribe(state.cmd_channel, state.on_cmd)
    lc.subscribe(state.sensor_channel, state.on_sensor)
    view = LiveView(w, plt)
    if headless:
        frames_dir.mkdir(parents=True, exist_ok=True)
    else:
        plt.ion()
        plt.show(block=False)

    start = time.monotonic()
    next_draw = start
    n = 0
    try:
        while True:
            now = time.monotonic()
            if max_seconds is not None and now - start >= max_seconds:
                break
            if now >= next_draw:
                view.update(state)
                if headless:
                    png = frames_dir / f"frame_{n:04d}.png"
                    view.fig.savefig(png, dpi=80)
                    snap = state.snapshot()
                    snap.update(frame=n, wall_s=round(now - start, 3), png=png.name)
                    (frames_dir / f"frame_{n:04d}.json").write_text(json.dumps(snap) + "\n")
                else:
                    if not plt.fignum_exists(view.fig.number):
                        break
                    view.fig.canvas.draw_idle()
                    plt.pause(0.001)
                n += 1
                next_draw += interval_s
                if next_draw < time.monotonic():
                    next_draw = time.monotonic() + interval_s
            wait = max(0.0, next_draw - time.monotonic())
            if max_seconds is not None:
                wait = min(wait, max(0.0, start + max_seconds - time.monotonic()))
            if headless:
                lc.handle_timeout(max(1, int(wait * 1000)))
            else:
                # keep the GUI responsive while draining the bus
                lc.handle_timeout(min(50, max(1, int(wait * 1000))))
                if not plt.fignum_exists(view.fig.number):
                    break
                plt.pause(0.001)
    except KeyboardInterrupt:
        pass
    finally:
        plt.close("all")
    if headless:
        print(f"explore-live: {n} frames in {frames_dir} "
              f"({state.counts[state.truth_channel]} truth, {state.counts[state.cmd_channel]} cmd, "
              f"{state.counts[state.sensor_channel]} sensor messages)")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m explore_tools.live",
        description="Live view of a run on the LCM bus: world, true pose and trail "
                    "(the truth channel, lcm_types/channels.json's TRUTH), explorer state (the "
                    "command channel, CMD), recognised landmark (the sensor channel, SENSOR). "
                    "Interactive, or headless PNG frames with --frames-dir.")
    ap.add_argument("--world", type=Path, required=True, help="the run's world file (explore-world/1)")
    ap.add_argument("--lcm-url", default=os.environ.get("EXPLORE_LCM_URL", DEFAULT_URL),
                    help=f"LCM URL (default $EXPLORE_LCM_URL or {DEFAULT_URL})")
    ap.add_argument("--frames-dir", type=Path, metavar="DIR",
                    help="render headless: one PNG (+ JSON of what was drawn) per update into DIR")
    ap.add_argument("--max-seconds", type=float, metavar="S",
                    help="end after S wall-clock seconds (default: run until closed / Ctrl-C)")
    ap.add_argument("--interval", type=float, default=0.5, metavar="S",
                    help="seconds between updates (default 0.5)")
    args = ap.parse_args(argv)
    if args.interval <= 0:
        ap.error("--interval must be > 0")
    if not args.world.is_file():
        ap.error(f"no world file {args.world}")
    try:
        return run(args.world, args.lcm_url, args.frames_dir, args.max_seconds, args.interval)
    except lcmtypes.LcmTypesNotBuilt as e:  # its message says how to build them
        print(f"explore-live: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
