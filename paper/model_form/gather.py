#!/usr/bin/env python3
"""Gathers the model-form runs (runs/<variant>/<case>/summary.json, written by run.sh) into
results.csv (one row per run), effects.md (every variant beside the as-stated model and the
thesis, per condition, mean ± sample sd over the seeds that ran) and scores.md (the score of
score.md, fixed before the runs).

Usage: python3 paper/model_form/gather.py   (standard library only)
"""
import csv
import json
import math
import os
import re
import statistics

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")

# What each variant changes (README.md, "Factors").
FACTORS = {
    "as_stated": ("-", "Table 3:1 and capdem's conventions as stated"),
    "f1_net": ("F1", "friction limit on the net JKR force"),
    "f1_elastic_hertz": ("F1", "friction limit on the elastic Hertz part only"),
    "f2_no_dashpot_in_tension": ("F2", "no normal dashpot at negative overlap"),
    "f3_no_tangential_in_tension": ("F3", "no tangential spring / rolling torque at negative overlap"),
    "f4_zero_overlap": ("F4", "JKR bond breaks at zero overlap"),
    "f4_max_tension": ("F4", "JKR bond breaks at maximum tension"),
    "f5_pp_rolling_0": ("F5", "particle-particle rolling friction 0"),
    "f6_water_viscosity": ("F6", "viscosity 1 mPa s (water)"),
    "f7_no_viscous_in_overlap": ("F7", "no viscous force in overlap"),
    "f8_reduced_radius": ("F8", "eq 60 with R* instead of 2R*"),
    "c_f1_f4": ("F1+F4", "friction limit on the net force, JKR break at zero overlap"),
    "c_f1_f4_cap24": ("F1+F4", "c_f1_f4 with twice the time cap (max_time_factor 24): how far its capped runs are from settled"),
    "f11_hmin_0.01": ("F11", "lubrication cut-off H_min = 1e-2 R*"),
    "c_f6_f11": ("F6+F11", "water viscosity and H_min = 1e-2 R*"),
    "c_f6_f7": ("F6+F7", "water viscosity, no viscous force in overlap"),
    "c_f6_f7_f11": ("F6+F7+F11", "water viscosity, no viscous force in overlap, H_min = 1e-2 R*"),
    "f10_w0.5": ("F10", "work of adhesion x 0.5"),
    "f10_w0.25": ("F10", "work of adhesion x 0.25"),
    "f10_w0.1": ("F10", "work of adhesion x 0.1"),
    "check_f10pp_f6_f7_f11": ("check", "F10pp with F6, F7, F11: its runs equal f10pp_w0.25's and c_f6_f7_f11's"),
    "f10pp_w0.25": ("F10pp", "particle-particle work of adhesion x 0.25, particle-wall as stated"),
    "f9_packing0.2": ("F9", "agglomerates formed at insertion packing 0.2 (form.sh), as-stated impacts"),
    "f9_packing0.3": ("F9", "agglomerates formed again at the default 0.3 by today's build: F9's reference, and the spread of a last-bit change in the formation"),
    "f9_packing0.35": ("F9", "agglomerates formed at insertion packing 0.35 (form.sh), as-stated impacts"),
    "thesis_like": ("F1+F4+F6+F7+F11", "thesis_like.toml, the closest combination (its full map; at the scored conditions its parts' runs)"),
    "thesis_like_formed": ("F1+F4+F6+F7+F11", "thesis_like.toml striking agglomerates formed with it (form.sh): the map's common-geometry check"),
}

# Table 4:1 / 4:2 (fragmented, fragments, singles + binaries), and the 3 m/s text values
# (score.md).
THESIS = {
    "dry 1": (103, 4, 23),
    "dry 1.5": (1092, 27, 124),
    "dry 2": (1541, 62, 203),
    "dry 3": (2780, 123, 431),
    "wet 0.1% 3": (56, 2, 13),
    "wet 0.1% 5.2": (679, 29, 63),
    "wet 1% 3": (2, 0, 2),
    "wet 1% 5.2": (259, 17, 44),
}
THESIS_3MS = {
    "dry": {"capture_ratio": 0.49, "adhesion": 45.0, "damage_ratio": -0.40},
    "wet": {"capture_ratio": 0.105, "adhesion": 23.0, "damage_ratio": -0.13},
}
DRY = ["dry 1", "dry 1.5", "dry 2", "dry 3"]
WET = ["wet 0.1% 3", "wet 0.1% 5.2", "wet 1% 3", "wet 1% 5.2"]

CASE = re.compile(r"^(dry|wet([0-9.e-]+))_v([0-9.]+)_seed([0-9]+)$")


def condition(kind, content, velocity):
    if kind == "dry":
        return f"dry {velocity:g}"
    return f"wet {100 * content:g}% {velocity:g}"


def mean_size(fragmented, singles_and_binaries, fragments):
    return (fragmented - singles_and_binaries) / fragments if fragments > 0 else None


# The as-stated model's seeds 2 and 3 are paper/sweep's committed runs: the same agglomerates,
# scene and flags as run.sh's as_stated runs (whose seed-1 dry run reproduces thesis_dry's bit
# for bit), run by `sweep run` (README.md, "What ran").
SWEEP = os.path.join(HERE, "..", "sweep")
SWEEP_CASES = [("thesis_dry", s) for s in (2, 3)] + [(f"thesis_wet_seed{s}", s) for s in (2, 3)]


def sources():
    for variant in sorted(os.listdir(RUNS)):
        for case in sorted(os.listdir(os.path.join(RUNS, variant))):
            yield variant, case, os.path.join(RUNS, variant, case), "paper/model_form/runs"
    for folder, seed in SWEEP_CASES:
        cases = os.path.join(SWEEP, folder, "cases")
        for case in sorted(os.listdir(cases)):
            m = CASE.match(case)
            if not m or int(m.group(4)) != seed:
                continue
            kind = "dry" if m.group(1) == "dry" else "wet"
            cond = condition(kind, float(m.group(2)) if m.group(2) else 0.0, float(m.group(3)))
            if cond in THESIS:
                yield "as_stated", case, os.path.join(cases, case), f"paper/sweep/{folder}"


def load():
    rows = []
    for variant, case, folder, source in sources():
        path = os.path.join(folder, "summary.json")
        m = CASE.match(case)
        if not m or not os.path.exists(path):
            continue
        s = json.load(open(path))
        kind = "dry" if m.group(1) == "dry" else "wet"
        content = float(m.group(2)) if m.group(2) else 0.0
        velocity = float(m.group(3))
        stop = s.get("stopping", {})
        crit = {c["name"]: c for c in stop.get("criteria", [])}
        rows.append({
            "variant": variant,
            "factor": FACTORS.get(variant, ("?", ""))[0],
            "condition": condition(kind, content, velocity),
            "model": kind,
            "liquid_content": content,
            "velocity_m_per_s": velocity,
            "seed": int(m.group(4)),
            "fragmented_particles": s["fragmented_particles"],
            "fragmented_percent": s["fragmented_percent"],
            "fragments": s["fragments"],
            "singles_and_binaries": s["singles_and_binaries"],
            "mean_fragment_size": mean_size(
                s["fragmented_particles"], s["singles_and_binaries"], s["fragments"]),
            "detached_particles": s.get("detached_particles"),
            "capture_ratio": s["capture_ratio"],
            "damage_ratio": s["damage_ratio"],
            "initial_bonds_broken": s["initial_bonds_broken"],
            "adhesion_N_per_g": s["adhesive_force_N_per_g"],
            "delta": s["delta"],
            "regime": s["regime"],
            "verdict": stop.get("verdict", "not recorded"),
            "still_moving": " ".join(n for n, c in crit.items() if not c["met"]),
            "end_time_us": crit["min_time"]["value"] * 1e6 if "min_time" in crit else None,
            "source": source,
        })
    return rows


def stats(values):
    values = [v for v in values if v is not None]
    if not values:
        return None, None, 0
    sd = statistics.stdev(values) if len(values) > 1 else None
    return statistics.fmean(values), sd, len(values)


def fmt(values, digits=1, scale=1.0):
    m, sd, n = stats(values)
    if m is None:
        return "–"
    text = f"{m * scale:.{digits}f}"
    if sd is not None:
        text += f" ± {sd * scale:.{digits}f}"
    return text + ("" if n == 3 else f" (n={n})")


def count_term(c, t):
    return abs(math.log10((c + 1) / (t + 1)))


def fragmentation_terms(runs, cond):
    """The three fragmentation terms of score.md for one condition, from the seed means."""
    if not runs:
        return None
    t_frag, t_fragments, t_sb = THESIS[cond]
    frag = statistics.fmean(r["fragmented_particles"] for r in runs)
    fragments = statistics.fmean(r["fragments"] for r in runs)
    sb = statistics.fmean(r["singles_and_binaries"] for r in runs)
    terms = [count_term(frag, t_frag), count_term(fragments, t_fragments)]
    t_size = mean_size(t_frag, t_sb, t_fragments)
    if t_size is not None:
        size = mean_size(frag, sb, fragments) if fragments > 0 else 3.0
        terms.append(abs(math.log10(size / t_size)))
    return terms


def other_terms(runs, kind):
    if not runs:
        return None
    t = THESIS_3MS[kind]
    mean = lambda key: statistics.fmean(r[key] for r in runs)
    return [
        abs(mean("capture_ratio") - t["capture_ratio"]) / 0.1,
        abs(math.log10(mean("adhesion_N_per_g") / t["adhesion"])),
        abs(mean("damage_ratio") - t["damage_ratio"]) / 0.1,
    ]


def score(by, variant, conds):
    terms, missing = [], []
    for cond in conds:
        t = fragmentation_terms(by.get((variant, cond), []), cond)
        if t is None:
            missing.append(cond)
        else:
            terms.extend(t)
    return (statistics.fmean(terms) if terms else None), missing


def main():
    rows = load()
    with open(os.path.join(HERE, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in sorted(rows, key=lambda r: (r["variant"], r["model"], r["liquid_content"],
                                             r["velocity_m_per_s"], r["seed"])):
            w.writerow(r)
    by = {}
    for r in rows:
        by.setdefault((r["variant"], r["condition"]), []).append(r)
    variants = [v for v in FACTORS if any(k[0] == v for k in by)]

    out = ["# Effects of each factor (generated by gather.py; do not edit)", "",
           "Mean ± sample sd over the seeds that ran (n = 3 unless shown). Counts are particles "
           "of 4000; size = (fragmented − singles and binaries) / fragments; capture, damage "
           "ratio in %; adhesion in N/g; detached: particles outside the largest bond "
           "component at the stop.", ""]
    for cond in DRY + WET:
        present = [v for v in variants if (v, cond) in by]
        if not present:
            continue
        t = THESIS[cond]
        out += [f"## {cond} m/s", "",
                "| variant | factor | fragmented | fragments | singles + binaries | size | "
                "detached | capture % | damage % | adhesion N/g | stop |",
                "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        size_t = mean_size(*t[:1], t[2], t[1])
        extra = THESIS_3MS["dry" if cond.startswith("dry") else "wet"] if cond.endswith(" 3") else None
        out.append("| **thesis** | | {} | {} | {} | {} | | {} | {} | {} | |".format(
            t[0], t[1], t[2], f"{size_t:.1f}" if size_t else "–",
            f"{100 * extra['capture_ratio']:.0f}" if extra else "",
            f"{100 * extra['damage_ratio']:.0f}" if extra else "",
            f"{extra['adhesion']:.0f}" if extra else ""))
        for v in present:
            rs = by[(v, cond)]
            stops = {}
            for r in rs:
                key = r["verdict"] + (f" ({r['still_moving']})" if r["still_moving"] else "")
                stops[key] = stops.get(key, 0) + 1
            out.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                v, FACTORS[v][0],
                fmt([r["fragmented_particles"] for r in rs]),
                fmt([r["fragments"] for r in rs]),
                fmt([r["singles_and_binaries"] for r in rs]),
                fmt([r["mean_fragment_size"] for r in rs]),
                fmt([r["detached_particles"] for r in rs]),
                fmt([r["capture_ratio"] for r in rs], 1, 100),
                fmt([r["damage_ratio"] for r in rs], 1, 100),
                fmt([r["adhesion_N_per_g"] for r in rs]),
                ", ".join(f"{k} ×{n}" for k, n in sorted(stops.items()))))
        out.append("")
    with open(os.path.join(HERE, "effects.md"), "w") as f:
        f.write("\n".join(out))

    out = ["# Scores (score.md's definition; generated by gather.py)", "",
           "Lower is closer to the thesis. S_dry over dry 1–3 m/s, S_wet over wet 0.1 % and "
           "1 % at 3 and 5.2 m/s; S_other from the 3 m/s capture, adhesion and damage ratio "
           "(dry, wet). Seeds: the number of runs behind the score.", "",
           "S_dry 1.5–3: the same mean over 1.5, 2 and 3 m/s only (9 terms), for comparing the "
           "variants that did not run 1 m/s; not part of score.md's definition.", "",
           "| variant | factor | what | S_dry | S_dry 1.5–3 | S_other dry | S_wet | S_other wet | runs | missing |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for v in variants:
        s_dry, miss_dry = score(by, v, DRY)
        s_dry3, miss_dry3 = score(by, v, DRY[1:])
        if miss_dry3:
            s_dry3 = None
        s_wet, miss_wet = score(by, v, WET)
        o_dry = other_terms(by.get((v, "dry 3"), []), "dry")
        wet3 = by.get((v, "wet 0.1% 3"), []) + by.get((v, "wet 1% 3"), [])
        o_wet = other_terms(wet3, "wet")
        n = sum(len(by.get((v, c), [])) for c in DRY + WET)
        f = lambda x: "–" if x is None else f"{x:.3f}"
        fo = lambda x: "–" if x is None else f"{statistics.fmean(x):.3f}"
        ran_dry = len(miss_dry) < len(DRY)
        ran_wet = len(miss_wet) < len(WET)
        missing = [c for c in (miss_dry if ran_dry else []) + (miss_wet if ran_wet else [])]
        out.append(f"| {v} | {FACTORS[v][0]} | {FACTORS[v][1]} | {f(s_dry)} | {f(s_dry3)} | {fo(o_dry)} | "
                   f"{f(s_wet)} | {fo(o_wet)} | {n} | {', '.join(missing) or '–'} |")
    out += ["", "## Fragmented particles at a glance (seed mean; n = runs)", "",
            "| variant | " + " | ".join(DRY + WET) + " |",
            "| --- | " + " | ".join("---" for _ in DRY + WET) + " |",
            "| **thesis** | " + " | ".join(str(THESIS[c][0]) for c in DRY + WET) + " |"]
    for v in variants:
        cells = []
        for c in DRY + WET:
            rs = by.get((v, c), [])
            cells.append("" if not rs else
                         f"{statistics.fmean(r['fragmented_particles'] for r in rs):.0f} (n={len(rs)})")
        out.append(f"| {v} | " + " | ".join(cells) + " |")
    with open(os.path.join(HERE, "scores.md"), "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"{len(rows)} runs gathered into results.csv, effects.md, scores.md")


if __name__ == "__main__":
    main()
