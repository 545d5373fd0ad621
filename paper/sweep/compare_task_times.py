#!/usr/bin/env python3
"""Task times of a timed grid against an earlier one, from their run.log files
(performance.md §8-§10): the wall time of each part (formations, wettings, dry and wet
impacts) summed, and the median of the task-by-task ratios new/old.

    python3 paper/sweep/compare_task_times.py NEW_DIR OLD_DIR [--subset]

With --subset, NEW_DIR may hold only some of OLD_DIR's tasks (one seed of a 3-seed grid, say):
those are compared, and the table counts them.
"""
import re
import statistics
import sys

# The run.log lines of `capdem sweep run`: formations and wettings ("made in"), impacts.
MADE = re.compile(r"^(dry agglomerate of seed \d+|agglomerate of seed \d+ wetted at [0-9.e-]+): made in ([0-9.]+) s wall")
IMPACT = re.compile(r"^((dry|wet[0-9.e-]+)_v[0-9.]+_seed\d+): .* ([0-9.]+) s wall;")


def tasks(directory):
    """Task name -> (part, wall seconds)."""
    out = {}
    with open(f"{directory}/run.log") as log:
        for line in log:
            if m := MADE.match(line):
                part = "formations" if m[1].startswith("dry") else "wettings"
                out[m[1]] = (part, float(m[2]))
            elif m := IMPACT.match(line):
                out[m[1]] = ("dry impacts" if m[2] == "dry" else "wet impacts", float(m[3]))
    return out


def main():
    args = [a for a in sys.argv[1:] if a != "--subset"]
    subset = len(args) < len(sys.argv) - 1
    if len(args) != 2:
        sys.exit(__doc__)
    new, old = tasks(args[0]), tasks(args[1])
    if subset:
        extra = sorted(set(new) - set(old))
        if extra:
            sys.exit(f"tasks of {args[0]} missing from {args[1]}: {extra}")
        old = {k: v for k, v in old.items() if k in new}
    missing = sorted(set(old) ^ set(new))
    if missing:
        sys.exit(f"the two grids have different tasks: {missing}")
    print("| part | tasks | old [min] | new [min] | new / old (sums) | median of the task ratios (range) |")
    print("| --- | --- | --- | --- | --- | --- |")
    parts = ["formations", "wettings", "dry impacts", "wet impacts"]
    for part in parts + ["all"]:
        names = [k for k, (p, _) in old.items() if part in (p, "all")]
        a = sum(old[k][1] for k in names) / 60
        b = sum(new[k][1] for k in names) / 60
        ratios = [new[k][1] / old[k][1] for k in names]
        print(f"| {part} | {len(names)} | {a:.1f} | {b:.1f} | {b / a:.3f} | "
              f"{statistics.median(ratios):.3f} ({min(ratios):.3f}-{max(ratios):.3f}) |")


if __name__ == "__main__":
    main()
