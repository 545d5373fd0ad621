#!/usr/bin/env python3
"""The timed 3-seed grid against the committed thesis grid, case by case (paper/performance.md §8).

For every case id in both results.csv files: each observable's committed and timed value, and
whether the timed value lies within the committed seed-to-seed standard deviation of that
condition (liquid content x velocity, 3 seeds). Cases whose every observable is equal to the
last printed digit are counted as identical.
Usage: python3 paper/sweep/compare_timed_grid.py TIMED_DIR [COMMITTED_DIR]   (writes TIMED_DIR/comparison.md)"""
import csv, statistics, sys
from collections import defaultdict
from pathlib import Path

OBSERVABLES = [
    ("fragmented_particles", "fragmented", "{:.0f}"),
    ("fragments", "fragments", "{:.0f}"),
    ("capture_ratio", "capture", "{:.4f}"),
    ("adhesive_force_N_per_g", "adhesion [N/g]", "{:.3f}"),
    ("initial_bonds_broken", "bonds broken", "{:.4f}"),
    ("damage_ratio", "damage ratio", "{:.4f}"),
]


def load(path):
    with open(path) as f:
        return {row["id"]: row for row in csv.DictReader(f)}


def main():
    timed_dir = Path(sys.argv[1])
    committed_dir = Path(sys.argv[2] if len(sys.argv) > 2 else "paper/sweep/thesis")
    timed = load(timed_dir / "results.csv")
    committed = load(committed_dir / "results.csv")
    by_condition = defaultdict(list)
    for row in committed.values():
        by_condition[(row["liquid_content"], row["velocity_m_per_s"])].append(row)
    spread = {}
    for key, rows in by_condition.items():
        for name, _, _ in OBSERVABLES:
            values = [float(r[name]) for r in rows]
            spread[key, name] = statistics.stdev(values) if len(values) > 1 else 0.0

    lines = [
        f"# The timed grid ({timed_dir.name}) against the committed grid ({committed_dir})",
        "",
        "Each cell: committed → timed. **bold**: the difference exceeds the committed seed-to-seed",
        "standard deviation of that condition (3 seeds); `=`: the same to every printed digit.",
        "",
        "| case | " + " | ".join(label for _, label, _ in OBSERVABLES) + " |",
        "| --- | " + " | ".join("---" for _ in OBSERVABLES) + " |",
    ]
    identical = within = within_two = outside = 0
    outside_cells = []
    cases = [c for c in committed if c in timed]  # in the committed file's order
    for case in cases:
        a, b = committed[case], timed[case]
        key = (a["liquid_content"], a["velocity_m_per_s"])
        cells, all_same = [], True
        for name, label, fmt in OBSERVABLES:
            x, y = float(a[name]), float(b[name])
            same = fmt.format(x) == fmt.format(y)
            all_same &= same
            if same:
                cells.append("=")
                continue
            text = f"{fmt.format(x)} → {fmt.format(y)}"
            if abs(y - x) > spread[key, name]:
                outside += 1
                within_two += abs(y - x) <= 2 * spread[key, name]
                outside_cells.append(f"{case} {label}: {text} (sd {fmt.format(spread[key, name])})")
                text = f"**{text}**"
            else:
                within += 1
            cells.append(text)
        identical += all_same
        lines.append(f"| {case} | " + " | ".join(cells) + " |")
    missing = [c for c in committed if c not in timed]
    summary = (
        f"{len(cases)} cases compared: {identical} identical in every observable; "
        f"of the differing values, {within} within the committed seed-to-seed spread and "
        f"{outside} outside it ({within_two} of them within twice the spread; two draws of one "
        f"distribution differ by more than one standard deviation about half the time)."
        + (f" Missing from the timed grid: {', '.join(missing)}." if missing else "")
    )
    tail = [summary] + (["", "Outside the spread:", ""] + [f"- {c}" for c in outside_cells] if outside_cells else [])
    (timed_dir / "comparison.md").write_text("\n".join(lines + [""] + tail) + "\n")
    print("\n".join(tail))


if __name__ == "__main__":
    main()
