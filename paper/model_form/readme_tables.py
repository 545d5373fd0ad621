#!/usr/bin/env python3
"""Regenerates README.md's two tables from the gathered runs (run after gather.py):
the fragmented counts at a glance (copied from scores.md) and the 3 m/s capture, adhesion and
damage ratio (seed means from results.csv, every variant with a 3 m/s run, in gather.py's
order). The prose around them is written by hand from these numbers.

Usage: python3 paper/model_form/readme_tables.py   (standard library only)
"""
import csv
import importlib.util
import os
import statistics

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("gather", os.path.join(HERE, "gather.py"))
gather = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gather)


def replace_table(text, header, table):
    """Replaces the Markdown table starting with `header` (up to the blank line) by `table`."""
    a = text.index(header)
    b = text.index("\n\n", a)
    return text[:a] + table.rstrip("\n") + text[b:]


def main():
    readme_path = os.path.join(HERE, "README.md")
    readme = open(readme_path).read()
    scores = open(os.path.join(HERE, "scores.md")).read()
    glance = "| variant | dry 1 | dry 1.5"
    a = scores.index(glance)
    b = scores.find("\n\n", a)
    readme = replace_table(readme, glance, scores[a:] if b < 0 else scores[a:b])

    rows = list(csv.DictReader(open(os.path.join(HERE, "results.csv"))))
    columns = [("dry", 0.0, "capture_ratio", 100), ("dry", 0.0, "adhesion_N_per_g", 1),
               ("dry", 0.0, "damage_ratio", 100), ("wet", 0.001, "capture_ratio", 100),
               ("wet", 0.001, "adhesion_N_per_g", 1), ("wet", 0.001, "damage_ratio", 100)]

    def mean(variant, model, content, key):
        v = [float(r[key]) for r in rows
             if r["variant"] == variant and r["model"] == model
             and float(r["velocity_m_per_s"]) == 3.0
             and (model == "dry" or abs(float(r["liquid_content"]) - content) < 1e-12)]
        return (statistics.fmean(v), len(v)) if v else (None, 0)

    header = "| variant | dry capture % |"
    a = readme.index(header)
    old = readme[a:readme.index("\n\n", a)].split("\n")
    out = old[:3]  # header, rule, the thesis's row
    for variant in gather.FACTORS:
        cells = []
        for model, content, key, scale in columns:
            m, n = mean(variant, model, content, key)
            cells.append("" if m is None else f"{m * scale:.1f}" + (f" (n={n})" if n != 1 else ""))
        if any(cells):
            out.append(f"| {variant} | " + " | ".join(cells) + " |")
    readme = replace_table(readme, header, "\n".join(out))
    with open(readme_path + ".tmp", "w") as f:
        f.write(readme)
    os.replace(readme_path + ".tmp", readme_path)
    print("README.md tables regenerated")


if __name__ == "__main__":
    main()
