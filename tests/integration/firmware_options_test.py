#!/usr/bin/env python3
"""explore-firmware's command line: every bad option is a usage error, exit status 2, with one
message on stderr that names the option and what is wrong, and nothing on stdout (the process
never got as far as joining LCM, so no "ready" line).

Cases: an unknown option, an option missing its value (for each option that takes one, the
value left off the end of the line), numbers out of range (the explorer settings and the
watchdog, just outside their limits, as --help states them), values that are not numbers, an
unknown mode, and the two --mode/--search conflicts. A control case (--help) must exit 0, so a
binary that refuses everything cannot pass.

    firmware_options_test.py --firmware BIN

Exit status 0 when every case holds; 1, listing every case that did not, otherwise.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
from typing import List, Sequence, Tuple

#: Options that take a value (from explore-firmware --help).
VALUE_OPTIONS = (
    "--lcm-url", "--sensor-channel", "--cmd-channel", "--status-channel", "--relations-channel",
    "--map-channel", "--graph-channel", "--mode", "--search", "--robot-radius-mm",
    "--standoff-mm", "--cruise-mm-s", "--status-every", "--map-every", "--watchdog-ms",
    "--max-frames", "--exit-after-idle", "--odom-trans-permille", "--odom-trans-mm",
    "--odom-rot-permille", "--odom-rot-bam-per-m", "--odom-rot-bam",
)


def _cases() -> List[Tuple[str, Sequence[str], str]]:
    """(what, argv, regular expression the stderr must match)."""
    cases: List[Tuple[str, Sequence[str], str]] = [
        ("unknown option", ["--no-such-option"], r"unknown argument '--no-such-option'"),
        ("unknown option after a good one", ["--quiet", "--frobnicate=3"],
         r"unknown argument '--frobnicate=3'"),
        ("stray argument", ["explore"], r"unknown argument 'explore'"),
    ]
    for opt in VALUE_OPTIONS:
        cases.append((f"{opt} without its value", [opt], re.escape(opt) + r" needs a value"))
    out_of_range = [
        ("--robot-radius-mm", "49", r"50\.\.2000 mm"), ("--robot-radius-mm", "2001", r"50\.\.2000 mm"),
        ("--standoff-mm", "49", r"50\.\.2000 mm"), ("--standoff-mm", "2001", r"50\.\.2000 mm"),
        ("--cruise-mm-s", "49", r"50\.\.3000 mm/s"), ("--cruise-mm-s", "3001", r"50\.\.3000 mm/s"),
        ("--watchdog-ms", "-1", r"0\.\.600000 ms"), ("--watchdog-ms", "600001", r"0\.\.600000 ms"),
        ("--odom-trans-permille", "-1", r"0\.\.990 per mille"),
        ("--odom-trans-permille", "991", r"0\.\.990 per mille"),
        ("--odom-trans-mm", "0", r"1\.\.1000 mm"), ("--odom-trans-mm", "1001", r"1\.\.1000 mm"),
        ("--odom-rot-permille", "-1", r"0\.\.990 per mille"),
        ("--odom-rot-permille", "991", r"0\.\.990 per mille"),
        ("--odom-rot-bam-per-m", "-1", r"0\.\.65536 BAM/m"),
        ("--odom-rot-bam-per-m", "65537", r"0\.\.65536 BAM/m"),
        ("--odom-rot-bam", "0", r"1\.\.16384 BAM"), ("--odom-rot-bam", "16385", r"1\.\.16384 BAM"),
    ]
    for opt, value, limits in out_of_range:
        cases.append((f"{opt} {value} out of range", [opt, value],
                      re.escape(f"{opt} {value} is out of range: want ") + limits))
        cases.append((f"{opt}={value} out of range", [f"{opt}={value}"],
                      re.escape(f"{opt} {value} is out of range")))
    not_numbers = [("--robot-radius-mm", "0.3"), ("--standoff-mm", "abc"),
                   ("--cruise-mm-s", ""), ("--watchdog-ms", "5s"),
                   ("--odom-trans-permille", "3%"), ("--odom-rot-bam-per-m", "0.5")]
    for opt, value in not_numbers:
        cases.append((f"{opt} {value!r} not a whole number", [f"{opt}={value}"],
                      re.escape(f"bad value '{value}' for {opt}: want a whole number")))
    bad_values = [("--search", "-1"), ("--search", "x"), ("--search", "99999999999"),
                  ("--status-every", "-2"), ("--map-every", "1.5"), ("--max-frames", "-1"),
                  ("--exit-after-idle", "-1"), ("--exit-after-idle", "nan"),
                  ("--exit-after-idle", "1e10"), ("--mode", "fly"), ("--sensor-channel", ""),
                  ("--cmd-channel", "")]
    for opt, value in bad_values:
        cases.append((f"{opt} {value!r}", [f"{opt}={value}"],
                      re.escape(f"bad value '{value}' for {opt}")))
    cases += [
        ("--mode search without --search", ["--mode", "search"], r"--mode search needs --search ID"),
        ("--search with another mode", ["--search", "3", "--mode", "hold"],
         r"--search needs --mode search"),
    ]
    return cases


def _run(firmware: str, argv: Sequence[str]) -> subprocess.CompletedProcess:
    # The timeout bounds a binary that wrongly accepts the line and starts running.
    return subprocess.run([firmware, *argv], capture_output=True, text=True, timeout=30,
                          stdin=subprocess.DEVNULL)


def main(argv: Sequence[str] = tuple(sys.argv[1:])) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--firmware", required=True, help="the explore-firmware binary")
    args = ap.parse_args(argv)

    failures: List[str] = []
    res = _run(args.firmware, ["--help"])
    if res.returncode != 0 or "--robot-radius-mm" not in res.stdout:
        failures.append(f"control: --help exited {res.returncode} (want 0 and the option list)")

    cases = _cases()
    for what, case_argv, pattern in cases:
        try:
            res = _run(args.firmware, case_argv)
        except subprocess.TimeoutExpired:
            failures.append(f"{what}: {case_argv} was accepted (still running after 30 s)")
            continue
        problems = []
        if res.returncode != 2:
            problems.append(f"exit status {res.returncode}, want 2")
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        if len(lines) != 1 or not lines[0].startswith("explore-firmware: "):
            problems.append(f"want one 'explore-firmware: ...' line on stderr, got {lines!r}")
        if not re.search(pattern, res.stderr):
            problems.append(f"stderr does not match /{pattern}/")
        if res.stdout.strip():
            problems.append(f"stdout not empty: {res.stdout.strip()[:200]!r}")
        if problems:
            failures.append(f"{what}: {case_argv}: " + "; ".join(problems)
                            + f"\n    stderr: {res.stderr.strip()[:300]!r}")

    if failures:
        print(f"firmware_options_test: FAIL: {len(failures)} of {len(cases) + 1} cases:",
              file=sys.stderr)
        for f in failures:
            print(f"  {f}", file=sys.stderr)
        return 1
    print(f"firmware_options_test: {len(cases)} bad command lines, each exit 2 with its "
          "message; --help exits 0")
    return 0


if __name__ == "__main__":
    sys.exit(main())
