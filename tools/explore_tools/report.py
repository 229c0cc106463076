"""A table of run directories: one row per run from its summary.json, and a totals row.

    python -m explore_tools.report RUN_DIR... [--markdown FILE] [--csv FILE]

Each argument is a run directory (holding summary.json, format explore-summary/1) or a directory
that holds run directories at any depth (every summary.json below it is taken). Columns: world,
seed, mode, outcome, landmarks visited/total, correctly classified/total, path length, simulated
time, wall time, real-time factor, lockstep misses, contacts, relation containment, and from the
planning counters of the summary's ``travel`` object: global (place-graph) plans, replans (global
and local together) and reactive fallbacks ("-" for a summary without them: an older one, or a
run in which no status arrived). The table is printed aligned as text; ``--markdown`` and
``--csv`` also write it in those forms.

"Classified" counts the landmarks graded correct (explore_tools.grade: visited, and the obstacle
the explorer named is in the landmark's own C-space obstacle). The launcher grades every run; a
summary written by hostsim alone is graded here against its world file.

A summary that cannot be read (not JSON, another format, fields missing) is named on stderr,
skipped and counted. Exit status: 0 when every summary found was read, 1 when some were skipped,
2 when no run could be read (none found, or all malformed) or on bad usage.
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

from explore_tools import grade

FORMAT = "explore-summary/1"
#: The summary fields a row needs.
REQUIRED = ("world", "seed", "mode", "outcome", "landmarks", "path_length_m", "sim_time_s",
            "wall_time_s")
#: Column keys of a row, in order (also the CSV header).
CSV_COLUMNS = ("world", "seed", "mode", "outcome", "landmarks_visited", "landmarks_total",
               "classified_correct", "path_length_m", "sim_time_s", "wall_time_s",
               "real_time_factor", "lockstep_misses", "contacts", "relation_containment",
               "global_plans", "replans", "reactive_fallbacks", "run_dir")
#: Headers of the text and Markdown tables.
HEADERS = ("world", "seed", "mode", "outcome", "visited", "classified", "path m", "sim s",
           "wall s", "rt factor", "misses", "contacts", "containment", "global plans", "replans",
           "reactive")
PROGRESS_FROM = 20   #: report progress on stderr when reading at least this many summaries


class MalformedSummary(ValueError):
    """A summary.json that is not a readable explore-summary/1."""


@dataclass
class Row:
    world: str
    seed: object
    mode: str
    outcome: str
    landmarks_visited: int
    landmarks_total: int
    classified_correct: int
    path_length_m: float
    sim_time_s: float
    wall_time_s: float
    real_time_factor: Optional[float]
    lockstep_misses: int
    contacts: int
    relation_containment: Optional[float]
    global_plans: Optional[int] = None        #: place-graph plans made (first plans and replans)
    replans: Optional[int] = None             #: global and local replans together
    reactive_fallbacks: Optional[int] = None  #: travels that fell back to reactive
    run_dir: str = ""


def find_summaries(paths: Sequence[Path]) -> List[Path]:
    """Every summary.json of the given run directories or their parents, each once, in order."""
    out: List[Path] = []
    seen = set()
    for p in paths:
        direct = p / "summary.json"
        found = [direct] if direct.is_file() else sorted(p.rglob("summary.json")) if p.is_dir() else []
        for f in found:
            key = f.resolve()
            if key not in seen:
                seen.add(key)
                out.append(f)
    return out


def _num(d: dict, key: str, kind=float, default=None):
    v = d.get(key, default)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise MalformedSummary(f"field {key!r} is not a number: {v!r}")
    return kind(v)


def travel_figures(summary: dict) -> Tuple[Optional[int], Optional[int], Optional[int]]:
    """(global plans, replans global + local, reactive fallbacks) of a summary's ``travel``
    object; None for each figure the summary does not give (no ``travel``, or it is null: an
    older summary, or no status arrived). MalformedSummary when ``travel`` is not an object of
    integers."""
    travel = summary.get("travel")
    if travel is None:
        return None, None, None
    if not isinstance(travel, dict):
        raise MalformedSummary(f"travel is not an object: {travel!r}")

    def count(key: str) -> Optional[int]:
        v = travel.get(key)
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, int):
            raise MalformedSummary(f"travel.{key} is not an integer: {v!r}")
        return v

    g, l = count("global_replans"), count("local_replans")
    return count("global_plans"), (g + l if g is not None and l is not None else None), \
        count("reactive_fallbacks")


def _sum_known(values: Sequence[Optional[int]]) -> Optional[int]:
    """The sum of the values that are known; None when none is."""
    known = [v for v in values if v is not None]
    return sum(known) if known else None


def row_from_summary(summary: dict, run_dir: str = "") -> Row:
    """The row of one summary (already parsed); MalformedSummary when it is not one."""
    if not isinstance(summary, dict):
        raise MalformedSummary("not a JSON object")
    if summary.get("format") != FORMAT:
        raise MalformedSummary(f"format is {summary.get('format')!r}, not {FORMAT!r}")
    missing = [k for k in REQUIRED if k not in summary]
    if missing:
        raise MalformedSummary("missing " + ", ".join(missing))
    lms = summary["landmarks"]
    if not isinstance(lms, list) or not all(isinstance(l, dict) for l in lms):
        raise MalformedSummary("landmarks is not a list of objects")
    if not grade.is_graded(summary):  # straight from hostsim: judge it here (no log needed)
        summary = grade.ensure_graded(summary)
        lms = summary["landmarks"]
    rtf = _num(summary, "real_time_factor")
    sim, wall = _num(summary, "sim_time_s"), _num(summary, "wall_time_s")
    if rtf is None and wall:
        rtf = sim / wall
    plans, replans, reactive = travel_figures(summary)
    return Row(
        world=str(summary["world"]), seed=summary["seed"], mode=str(summary["mode"]),
        outcome=str(summary["outcome"]),
        landmarks_visited=sum(1 for l in lms if l.get("state") == "visited"),
        landmarks_total=len(lms),
        classified_correct=sum(1 for l in lms if l.get("classification_correct") is True),
        path_length_m=_num(summary, "path_length_m"), sim_time_s=sim, wall_time_s=wall,
        real_time_factor=rtf,
        lockstep_misses=_num(summary, "lockstep_misses", int, 0),
        contacts=_num(summary, "contacts", int, 0),
        relation_containment=_num(summary, "relation_containment"),
        global_plans=plans, replans=replans, reactive_fallbacks=reactive,
        run_dir=run_dir)


def read_rows(summaries: Sequence[Path], err=sys.stderr) -> Tuple[List[Row], List[Tuple[Path, str]]]:
    """Rows of the readable summaries, and (path, reason) of the skipped ones."""
    rows: List[Row] = []
    bad: List[Tuple[Path, str]] = []
    progress = len(summaries) >= PROGRESS_FROM
    for i, path in enumerate(summaries, 1):
        if progress and (i % 10 == 0 or i == len(summaries)):
            print(f"report: [{i}/{len(summaries)}] read", file=err, flush=True)
        try:
            try:
                data = json.loads(path.read_text())
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
                raise MalformedSummary(f"not readable JSON ({e})") from e
            rows.append(row_from_summary(data, str(path.parent)))
        except MalformedSummary as e:
            print(f"report: skipping malformed summary {path}: {e}", file=err)
            bad.append((path, str(e)))
    return rows, bad


def totals(rows: Sequence[Row]) -> Row:
    """The totals row: sums, the overall real-time factor, the mean containment; the planning
    figures summed over the runs that give them."""
    sim = sum(r.sim_time_s for r in rows)
    wall = sum(r.wall_time_s for r in rows)
    cont = [r.relation_containment for r in rows if r.relation_containment is not None]
    outcomes = sorted({r.outcome for r in rows})
    return Row(
        world=f"total ({len(rows)} run{'s' if len(rows) != 1 else ''})", seed="",
        mode=",".join(sorted({r.mode for r in rows})), outcome=",".join(outcomes),
        landmarks_visited=sum(r.landmarks_visited for r in rows),
        landmarks_total=sum(r.landmarks_total for r in rows),
        classified_correct=sum(r.classified_correct for r in rows),
        path_length_m=sum(r.path_length_m for r in rows), sim_time_s=sim, wall_time_s=wall,
        real_time_factor=sim / wall if wall > 0 else None,
        lockstep_misses=sum(r.lockstep_misses for r in rows),
        contacts=sum(r.contacts for r in rows),
        relation_containment=sum(cont) / len(cont) if cont else None,
        global_plans=_sum_known([r.global_plans for r in rows]),
        replans=_sum_known([r.replans for r in rows]),
        reactive_fallbacks=_sum_known([r.reactive_fallbacks for r in rows]))


def _fmt(v: Optional[float], spec: str) -> str:
    return "-" if v is None else format(v, spec)


def _int(v: Optional[int]) -> str:
    return "-" if v is None else str(v)


def cells(r: Row) -> List[str]:
    """A row as the text/Markdown table shows it."""
    return [r.world, str(r.seed), r.mode, r.outcome,
            f"{r.landmarks_visited}/{r.landmarks_total}",
            f"{r.classified_correct}/{r.landmarks_total}",
            _fmt(r.path_length_m, ".1f"), _fmt(r.sim_time_s, ".1f"), _fmt(r.wall_time_s, ".2f"),
            _fmt(r.real_time_factor, ".0f"), str(r.lockstep_misses), str(r.contacts),
            _fmt(r.relation_containment, ".3f"), _int(r.global_plans), _int(r.replans),
            _int(r.reactive_fallbacks)]


_LEFT = {0, 2, 3}  # world, mode, outcome: left-aligned; numbers right-aligned


def text_table(rows: Sequence[Row]) -> str:
    """An aligned text table of ``rows`` and their totals."""
    body = [cells(r) for r in rows]
    tot = cells(totals(rows))
    widths = [max(len(c[i]) for c in [list(HEADERS), *body, tot]) for i in range(len(HEADERS))]

    def line(cs: Sequence[str]) -> str:
        return "  ".join(c.ljust(w) if i in _LEFT else c.rjust(w)
                         for i, (c, w) in enumerate(zip(cs, widths))).rstrip()

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(HEADERS), rule, *(line(c) for c in body), rule, line(tot)])


def markdown_table(rows: Sequence[Row]) -> str:
    """A Markdown table of ``rows`` with a bold totals row."""
    out = ["| " + " | ".join(HEADERS) + " |",
           "|" + "|".join("---" if i in _LEFT else "---:" for i in range(len(HEADERS))) + "|"]
    out += ["| " + " | ".join(cells(r)) + " |" for r in rows]
    out.append("| " + " | ".join(f"**{c}**" if c else "" for c in cells(totals(rows))) + " |")
    return "\n".join(out)


def csv_text(rows: Sequence[Row]) -> str:
    """CSV of ``rows`` (columns CSV_COLUMNS, raw numbers) and a last row for the totals."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in [*rows, totals(rows)]:
        w.writerow(["" if getattr(r, k) is None else getattr(r, k) for k in CSV_COLUMNS])
    return buf.getvalue()


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m explore_tools.report",
        description=__doc__.split("\n\n")[0],
        epilog="Exit status: 0 all summaries read, 1 some malformed (skipped), 2 no runs / bad usage.")
    ap.add_argument("paths", nargs="+", type=Path, metavar="RUN_DIR",
                    help="run directories, or directories holding them (searched recursively)")
    ap.add_argument("--markdown", type=Path, metavar="FILE", help="also write a Markdown table here")
    ap.add_argument("--csv", type=Path, metavar="FILE", help="also write CSV here")
    args = ap.parse_args(argv)
    for p in args.paths:
        if not p.exists():
            print(f"report: {p}: no such file or directory", file=sys.stderr)
            return 2
    summaries = find_summaries(args.paths)
    if not summaries:
        print("report: no runs (no summary.json) in " + ", ".join(map(str, args.paths)),
              file=sys.stderr)
        return 2
    rows, bad = read_rows(summaries)
    if bad:
        print(f"report: {len(bad)} malformed summar{'y' if len(bad) == 1 else 'ies'} skipped "
              f"of {len(summaries)}", file=sys.stderr)
    if not rows:
        print("report: no readable runs", file=sys.stderr)
        return 2
    print(text_table(rows))
    if args.markdown:
        args.markdown.write_text(markdown_table(rows) + "\n")
    if args.csv:
        args.csv.write_text(csv_text(rows))
    return 1 if bad else 0


def tried_text(tried: Optional[dict]) -> str:
    """A landmark's ``tried`` (travels, travel time, lookouts, circuits) as words after its reason."""
    if not isinstance(tried, dict) or not any(tried.get(k) for k in ("travels", "looks", "circuits")):
        return ""
    parts = [f"{tried.get('travels', 0)} travels, {tried.get('travel_s', 0):.0f} s"]
    if tried.get("looks"):
        parts.append(f"{tried['looks']} lookouts")
    if tried.get("circuits"):
        parts.append(f"{tried['circuits']} circuits")
    return "; tried " + ", ".join(parts)


if __name__ == "__main__":
    sys.exit(main())
