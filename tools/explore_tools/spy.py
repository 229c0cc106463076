"""lcm-spy on the project's channels: the wheel's Java spy with the project's types jar.

    python -m explore_tools.spy [--lcm-url URL] [--jar PATH]

Starts the ``lcm-spy`` of the ``lcm`` wheel (its launcher script in site-packages/bin) with
CLASSPATH = the project's explore_types.jar (build/host/lcm_types, made by the host preset)
and the wheel's lcm.jar, so lcm-spy decodes EXPLORE_SENSOR, EXPLORE_CMD, EXPLORE_TRUTH,
EXPLORE_STATUS... field by field. lcm-spy prints ``Found N LCM types`` when it has loaded
them. Needs a display (DISPLAY) and Java.

Also: :func:`xwd_to_png`, a reader of ``xwd -root`` screenshots (Pillow cannot read XWD).
"""
from __future__ import annotations

import argparse
import os
import shutil
import struct
import sys
from pathlib import Path
from typing import Dict, List, Optional, Tuple

REPO = Path(__file__).resolve().parents[2]
DEFAULT_JAR = REPO / "build" / "host" / "lcm_types" / "explore_types.jar"
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


class SpyError(RuntimeError):
    """lcm-spy cannot be started (types jar, wheel or Java missing)."""


def wheel_dir() -> Path:
    """The site-packages directory the ``lcm`` wheel was installed in."""
    import lcm
    return Path(lcm.__file__).resolve().parent.parent


def spy_launcher() -> Path:
    p = wheel_dir() / "bin" / "lcm-spy"
    if not p.is_file():
        raise SpyError(f"the lcm wheel's lcm-spy launcher is missing ({p}); reinstall the "
                       "'lcm' package (tools/bootstrap)")
    return p


def lcm_jar() -> Path:
    p = wheel_dir() / "share" / "java" / "lcm.jar"
    if not p.is_file():
        raise SpyError(f"the lcm wheel's lcm.jar is missing ({p}); reinstall the 'lcm' package")
    return p


def spy_command(url: str = DEFAULT_URL, jar: Optional[Path] = None,
                env: Optional[Dict[str, str]] = None) -> Tuple[List[str], Dict[str, str]]:
    """(argv, environment) that start lcm-spy on ``url`` with the project's types."""
    jar = Path(jar) if jar else DEFAULT_JAR
    if not jar.is_file():
        raise SpyError(
            f"the project's Java LCM types jar is missing ({jar}). Build the host preset first:\n"
            "    cmake --preset host && cmake --build --preset host\n"
            "(or pass --jar PATH)")
    if shutil.which("java") is None:
        raise SpyError("java is not installed (lcm-spy is a Java program); see tools/bootstrap")
    env = dict(os.environ if env is None else env)
    parts = [str(jar.resolve()), str(lcm_jar())]
    if env.get("CLASSPATH"):
        parts.append(env["CLASSPATH"])
    env["CLASSPATH"] = os.pathsep.join(parts)
    return [str(spy_launcher()), "--lcm-url", url], env


def xwd_to_png(xwd: Path, png: Path) -> Tuple[int, int]:
    """Convert an XWD file (``xwd -root``, TrueColor, 24/32 bits per pixel) to PNG.

    Returns (width, height)."""
    import numpy as np
    from PIL import Image

    data = Path(xwd).read_bytes()
    h = struct.unpack(">25I", data[:100])
    header_size, version, fmt, depth, width, height = h[0], h[1], h[2], h[3], h[4], h[5]
    byte_order, bpp, bpl, ncolors = h[7], h[11], h[12], h[19]
    masks = h[14:17]
    if version != 7 or fmt != 2:
        raise ValueError(f"{xwd}: not a ZPixmap XWD file (version {version}, format {fmt})")
    if bpp not in (24, 32):
        raise ValueError(f"{xwd}: {bpp} bits per pixel not supported (only 24/32)")
    off = header_size + 12 * ncolors
    raw = np.frombuffer(data, dtype=np.uint8, count=bpl * height, offset=off).reshape(height, bpl)
    bypp = bpp // 8
    px = raw[:, : width * bypp].reshape(height, width, bypp).astype(np.uint32)
    if byte_order == 0:  # LSBFirst
        val = sum(px[:, :, i] << (8 * i) for i in range(bypp))
    else:
        val = sum(px[:, :, i] << (8 * (bypp - 1 - i)) for i in range(bypp))
    chans = []
    for m in masks:
        shift = (m & -m).bit_length() - 1
        chans.append(((val & m) >> shift).astype(np.uint8))
    Image.fromarray(np.dstack(chans), "RGB").save(png)
    return width, height


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m explore_tools.spy",
        description="Start lcm-spy (from the lcm wheel) with the project's LCM types on its "
                    "CLASSPATH, so it decodes the EXPLORE_* channels. Needs a display.")
    ap.add_argument("--lcm-url", default=os.environ.get("EXPLORE_LCM_URL", DEFAULT_URL),
                    help=f"LCM URL to listen on (default $EXPLORE_LCM_URL or {DEFAULT_URL})")
    ap.add_argument("--jar", type=Path, default=DEFAULT_JAR,
                    help=f"the project's Java types jar (default {DEFAULT_JAR.relative_to(REPO)})")
    args = ap.parse_args(argv)
    try:
        cmd, env = spy_command(args.lcm_url, args.jar)
    except SpyError as e:
        print(f"explore-spy: {e}", file=sys.stderr)
        return 2
    if not env.get("DISPLAY") and not env.get("WAYLAND_DISPLAY"):
        print("explore-spy: warning: no DISPLAY set; lcm-spy needs a display "
              "(e.g. run it under Xvfb)", file=sys.stderr)
    sys.stdout.flush()
    os.execve(cmd[0], cmd, env)  # the launcher execs java: signals reach lcm-spy directly
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main())
