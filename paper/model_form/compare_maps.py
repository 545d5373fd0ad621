#!/usr/bin/env python3
"""The thesis's regime map beside two of capdem's: the as-stated one (paper/sweep/thesis) and a
variant's (map_<variant>/, made by map.sh), condition by condition, from their results.csv and
regime_borders.csv. Writes map_<variant>/comparison.md.

Usage: python3 paper/model_form/compare_maps.py [VARIANT]   (default thesis_like; standard library only)
"""
import csv
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
AS_STATED = os.path.join(HERE, "..", "sweep", "thesis")
GOLDEN = os.path.join(HERE, "..", "..", "golden")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def by_condition(results):
    out = {}
    for r in results:
        key = (float(r["liquid_content"]), float(r["velocity_m_per_s"]))
        out.setdefault(key, []).append(r)
    return out


def cell(runs, field, scale=1.0, digits=0):
    if not runs:
        return "–"
    v = [float(r[field]) * scale for r in runs]
    m = statistics.fmean(v)
    sd = statistics.stdev(v) if len(v) > 1 else 0.0
    return f"{m:.{digits}f} ± {sd:.{digits}f} ({len(v)})"


def thesis_table():
    """Table 4:1 as printed (golden/table_4_1_fragmented.csv): (content, velocity) -> text."""
    out = {}
    columns = {0.0: "dry", 1e-4: "wet_0.01", 1e-3: "wet_0.1", 1e-2: "wet_1"}
    for r in rows(os.path.join(GOLDEN, "table_4_1_fragmented.csv")):
        for c, name in columns.items():
            count, percent = r[name], r[name + "_percent"]
            text = count if percent in ("", "-", "*") else f"{count} ({percent} %)"
            out[(c, float(r["velocity_m_per_s"]))] = text
    return out


def content_name(c):
    return "dry" if c == 0 else f"{c * 100:g} %"


def main():
    variant = sys.argv[1] if len(sys.argv) > 1 else "thesis_like"
    mine = os.path.join(HERE, f"map_{variant}")
    a = by_condition(rows(os.path.join(AS_STATED, "results.csv")))
    b = by_condition(rows(os.path.join(mine, "results.csv")))
    thesis = thesis_table()
    lines = [
        f"# The regime map: thesis, as stated, {variant}",
        "",
        "Fragmented particles of 4000 (Table 4:1's measure), mean ± sample sd (seeds). As stated: "
        "paper/sweep/thesis/results.csv; "
        f"{variant}: map_{variant}/results.csv (map.sh); thesis: golden/table_4_1_fragmented.csv "
        "('-': none reported, '*': not simulated). Made by `python3 paper/model_form/compare_maps.py "
        f"{variant}`.",
        "",
        f"| liquid content | velocity [m/s] | thesis | as stated | {variant} | as stated capture % | {variant} capture % | as stated damage % | {variant} damage % |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for key in sorted(set(a) | set(b)):
        ttext = thesis.get(key, "–")
        lines.append(
            f"| {content_name(key[0])} | {key[1]:g} | {ttext} | {cell(a.get(key), 'fragmented_particles')} | "
            f"{cell(b.get(key), 'fragmented_particles')} | {cell(a.get(key), 'capture_ratio', 100, 1)} | "
            f"{cell(b.get(key), 'capture_ratio', 100, 1)} | {cell(a.get(key), 'damage_ratio', 100, 1)} | "
            f"{cell(b.get(key), 'damage_ratio', 100, 1)} |"
        )
    ba = {(r["liquid_content"], r["border_percent"]): r for r in rows(os.path.join(AS_STATED, "regime_borders.csv"))}
    bb = {(r["liquid_content"], r["border_percent"]): r for r in rows(os.path.join(mine, "regime_borders.csv"))}
    lines += [
        "",
        "Regime borders: the velocity at which the total fragmentation first reaches 3 / 20 / 50 % "
        "(linear interpolation on the mean-over-seeds curve, as regime_borders.md; the per-seed range "
        "and seeds reached in brackets).",
        "",
        f"| liquid content | border | thesis | as stated | {variant} |",
        "| --- | --- | --- | --- | --- |",
    ]

    def border(r):
        if r is None:
            return "–"
        if r["velocity_status"] != "reached":
            return r["velocity_note"]
        return (f"{float(r['velocity_m_per_s']):.2f} m/s ({float(r['velocity_seed_min']):.2f}–"
                f"{float(r['velocity_seed_max']):.2f}, {r['velocity_seeds_reached']}/{r['seeds']})")

    for key in sorted(set(ba) | set(bb), key=lambda k: (float(k[0]), float(k[1]))):
        r = ba.get(key) or bb.get(key)
        lines.append(
            f"| {content_name(float(key[0]))} | {float(key[1]):g} % | {r['thesis_note']} | {border(ba.get(key))} | {border(bb.get(key))} |"
        )
    text = "\n".join(lines) + "\n"
    out = os.path.join(mine, "comparison.md")
    with open(out + ".tmp", "w") as f:
        f.write(text)
    os.replace(out + ".tmp", out)
    print(text)


if __name__ == "__main__":
    main()
