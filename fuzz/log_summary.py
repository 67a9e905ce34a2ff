#!/usr/bin/env python3
"""Summarise libFuzzer logs: executions, edge coverage and how recently it grew.

libFuzzer's status lines ("#N NEW cov: C ft: F ... exec/s: R ...") carry the execution count N
and the mean rate R since the process started, so N / R is the line's time in seconds. From
them this prints, per log: wall minutes, executions, edges (`cov`) when the corpus had loaded
(INITED) and at the end, when the last edge was gained, and how many edges each of the last
windows gained, which is what "coverage has stopped growing" is read from.

    python3 fuzz/log_summary.py [--window MIN] LOG...
"""
import argparse
import re
import sys

STATUS = re.compile(r"^#(\d+)\s+(\w+)\s+cov: (\d+) ft: (\d+)(?: corp: (\d+))?.*?exec/s: (\d+)")
STAT = re.compile(r"^stat::(\w+):\s+(\d+)")


def read_log(path):
    """Status points as (seconds, executions, edges, features) and the final stat:: lines."""
    points, stats, inited = [], {}, None
    with open(path, errors="replace") as log:
        for line in log:
            m = STATUS.match(line)
            if m:
                execs, kind, cov, ft, rate = int(m[1]), m[2], int(m[3]), int(m[4]), int(m[6])
                # exec/s is 0 in the first second; such lines are at t = 0.
                seconds = execs / rate if rate > 0 else 0.0
                points.append((seconds, execs, cov, ft))
                if kind == "INITED" and inited is None:
                    inited = len(points) - 1
                continue
            m = STAT.match(line)
            if m:
                stats[m[1]] = int(m[2])
    return points, stats, inited


def summarise(path, window_min):
    points, stats, inited = read_log(path)
    if not points:
        return f"{path}: no status lines"
    end_s, end_execs, end_cov, end_ft = points[-1]
    end_execs = max(end_execs, stats.get("number_of_executed_units", 0))
    start_cov = points[inited][2] if inited is not None else points[0][2]
    start_s = points[inited][0] if inited is not None else 0.0
    last_gain_s, best = start_s, start_cov
    for seconds, _, cov, _ in points:
        if cov > best:
            best, last_gain_s = cov, seconds
    windows = []
    w = window_min * 60.0
    edge = end_s
    while edge - w >= start_s and len(windows) < 6:
        before = max((p[2] for p in points if p[0] <= edge - w), default=start_cov)
        upto = max((p[2] for p in points if p[0] <= edge), default=start_cov)
        windows.append(upto - before)
        edge -= w
    lines = [
        f"{path}: {end_s / 60:.1f} min, {end_execs / 1e6:.2f} M executions, "
        f"edges {start_cov} (corpus loaded, {start_s / 60:.1f} min) -> {end_cov}, features {end_ft}",
        f"  last edge gained at {last_gain_s / 60:.1f} min ({end_s / 60 - last_gain_s / 60:.1f} min before the end); "
        f"peak RSS {stats.get('peak_rss_mb', '?')} MB, slowest input {stats.get('slowest_unit_time_sec', '?')} s",
        f"  edges gained per {window_min:g}-minute window, newest first: {windows}",
    ]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--window", type=float, default=15.0, help="window length in minutes")
    parser.add_argument("logs", nargs="+")
    args = parser.parse_args()
    for path in args.logs:
        print(summarise(path, args.window))
    return 0


if __name__ == "__main__":
    sys.exit(main())
