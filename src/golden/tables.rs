//! Builds every golden table: printed values against capdem's counterparts, each with the
//! convention search that explains the print where it differs.

use super::compute::{self, BRIDGE_SHARE, DT_FRACTION, MAX_IMPACT_SPEED, Pair, RuptureLaw};
use super::conventions::{self, SearchResult, product};
use super::data::{self, Materials, Printed, PrintedEntry};
use super::table::{Row, Table};
use crate::size_distribution::{SizeClass, SizeDistribution};
use crate::timestep;

const UM: f64 = 1e-6;
const SMALL: f64 = 11e-6;
const LARGE: f64 = 44e-6;

/// Every table, in the order of the thesis.
pub fn all_tables() -> Vec<Table> {
    let m = data::materials();
    vec![
        materials_table(),
        size_distribution_table(&m),
        agglomerate_table(&m),
        tabor_table(&m),
        timestep_table(&m),
        formation_table(),
        rupture_wall_table(&m),
        rupture_pair_table(&m),
        bond_energy_table(&m),
        fragmented_table(),
        fragments_table(),
    ]
}

fn pair_of(e: &PrintedEntry) -> Pair {
    let r = e.radii_um.as_ref().expect("radii_um");
    match r.as_slice() {
        [a] => Pair::wall(a * UM),
        [a, b] => Pair::particles(a * UM, b * UM),
        _ => panic!("{}: one or two radii", e.key),
    }
}

fn label_of(e: &PrintedEntry) -> String {
    e.label.clone().unwrap_or_else(|| e.key.clone())
}

fn printed_row(e: &PrintedEntry) -> Row {
    Row::new(&e.key, label_of(e), &e.unit).printed(e.number())
}

/// Puts the first best reading's values into the rows' reading column.
fn fill_reading(rows: &mut [Row], result: &SearchResult) {
    for (row, v) in rows.iter_mut().zip(&result.first().values) {
        row.thesis_reading = Some(*v);
    }
}

fn printed_of(rows: &[Row]) -> Vec<Printed> {
    rows.iter()
        .map(|r| r.printed.clone().expect("printed row"))
        .collect()
}

fn keys_of(rows: &[Row]) -> Vec<String> {
    rows.iter().map(|r| r.key.clone()).collect()
}

// ---------------------------------------------------------------- conventions of a pair

const RADIUS_RULES: [&str; 3] = [
    "R* (reduced radius)",
    "R of eq 45 (2R1R2/(R1+R2))",
    "radius of the particle",
];
fn radius_rule(i: usize, p: &Pair) -> f64 {
    [p.reduced_radius(), p.capillary_radius(), p.r1][i]
}

const MODULUS_RULES: [&str; 4] = [
    "E* of eq 10",
    "E of the particle (0.3 GPa)",
    "E/(1-nu^2) of the particle",
    "eq 10 without the (1-nu^2) factors",
];
fn modulus_rule(i: usize, p: &Pair, m: &Materials) -> f64 {
    let other = if p.is_wall() {
        m.wall_modulus
    } else {
        m.particle_modulus
    };
    [
        p.effective_modulus(m),
        m.particle_modulus,
        m.particle_modulus / (1.0 - m.particle_poisson.powi(2)),
        1.0 / (1.0 / m.particle_modulus + 1.0 / other),
    ][i]
}

const MASS_RULES: [&str; 3] = ["m* (reduced mass)", "mass of one particle", "m_i + m_j"];
fn mass_rule(i: usize, p: &Pair, m: &Materials) -> f64 {
    let (m1, m2) = p.masses(m);
    [p.reduced_mass(m), m1, m1 + m2.unwrap_or(0.0)][i]
}

/// "1 % of what": the step as a share of the time scale (3.3.2.3 says 1 %; for eq 62 it
/// also says "one order of magnitude smaller").
const FRACTIONS: [f64; 2] = [0.01, 0.1];
const FRACTION_RULES: [&str; 2] = ["dt = 1 % of the time scale", "dt = 10 % of the time scale"];

const SPEEDS: [f64; 7] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 5.2];
const SPEED_RULES: [&str; 7] = [
    "v = 0.5 m/s",
    "v = 1 m/s",
    "v = 1.5 m/s",
    "v = 2 m/s",
    "v = 2.5 m/s",
    "v = 3 m/s",
    "v = 5.2 m/s",
];

// ---------------------------------------------------------------- Table 3:1

fn materials_table() -> Table {
    let f = data::load("table_3_1_materials.toml");
    let rows = f
        .values
        .iter()
        .map(|e| {
            let mut r = printed_row(e);
            r.extras = vec![Some(e.number().value * e.si.unwrap_or(1.0))];
            r
        })
        .collect();
    Table {
        id: "table_3_1_materials".into(),
        title: f.title,
        source: f.source,
        reading_column: None,
        extra_columns: vec!["SI value used by capdem".into()],
        rows,
        notes: vec![
            "Inputs, not results: nothing to recompute. capdem's golden tables read these constants from \
             golden/table_3_1_materials.toml."
                .into(),
            "Rolling friction 0.02 is printed for particle-wall; capdem uses it for particle-particle too (docs/model.md §8).".into(),
            "Viscosity is used as printed, 100 mPa s, though the text calls it water's (1 mPa s).".into(),
        ],
    }
}

// ---------------------------------------------------------------- Table 3:3

fn table_distribution(t: &data::SizeTable) -> SizeDistribution {
    SizeDistribution::new(
        t.classes
            .iter()
            .map(|c| SizeClass {
                r_min: c.r_min_um * UM,
                r_max: c.r_max_um * UM,
                mass_share: Printed::parse(&c.range_percent).unwrap().value,
            })
            .collect(),
    )
    .expect("Table 3:3 classes")
}

/// ATD shares of Table 3:2 (66 % for 11–22 µm, 33 % for 22–44 µm) split over the five
/// classes in the proportions of the shifted shares within each ATD range.
fn unshifted_distribution(t: &data::SizeTable) -> SizeDistribution {
    let shifted = table_distribution(t);
    let classes = shifted
        .classes()
        .iter()
        .map(|c| {
            let range = t
                .atd_ranges
                .iter()
                .find(|r| {
                    c.r_min >= r.r_min_um * UM * (1.0 - 1e-12)
                        && c.r_max <= r.r_max_um * UM * (1.0 + 1e-12)
                })
                .expect("class inside an ATD range");
            let in_range: f64 = shifted
                .classes()
                .iter()
                .filter(|d| {
                    d.r_min >= range.r_min_um * UM * (1.0 - 1e-12)
                        && d.r_max <= range.r_max_um * UM * (1.0 + 1e-12)
                })
                .map(|d| d.mass_share)
                .sum();
            let atd = Printed::parse(&range.relative_mass_percent).unwrap().value;
            SizeClass {
                mass_share: atd * c.mass_share / in_range,
                ..*c
            }
        })
        .collect();
    SizeDistribution::new(classes).expect("ATD classes")
}

fn size_distribution_table(m: &Materials) -> Table {
    let t = data::size_table();
    let d = table_distribution(&t);
    let n = t.total_particles;
    let expected = d.expected_counts(n);
    let counts = d.particle_counts(n);
    let printed_counts: Vec<f64> = t
        .classes
        .iter()
        .map(|c| Printed::parse(&c.particles).unwrap().value)
        .collect();
    let implied: Vec<f64> = d
        .classes()
        .iter()
        .zip(&printed_counts)
        .map(|(c, n)| n * c.radius_moment(3))
        .collect();
    let implied_total: f64 = implied.iter().sum();

    // Unshifted column: ATD shares at the same agglomerate mass as the shifted one.
    let unshifted = unshifted_distribution(&t);
    let (mass, _) = d.mass_of_counts(&counts, m.density);
    let mean_particle_mass: f64 = unshifted
        .number_fractions()
        .iter()
        .zip(unshifted.classes())
        .map(|(f, c)| f * m.density * 4.0 / 3.0 * std::f64::consts::PI * c.radius_moment(3))
        .sum();
    let n_same_mass = mass / mean_particle_mass;
    let unshifted_same_mass: Vec<f64> = unshifted
        .number_fractions()
        .iter()
        .map(|f| f * n_same_mass)
        .collect();
    let unshifted_same_n = unshifted.expected_counts(n);

    let mut rows = Vec::new();
    let mut cumulative = 0.0;
    for (i, c) in t.classes.iter().enumerate() {
        let name = format!("{}-{} um", c.r_min_um, c.r_max_um);
        let mut r = Row::new(
            format!("particles/{name}"),
            format!("particles, {name}"),
            "-",
        )
        .printed(Printed::parse(&c.particles).unwrap())
        .capdem(counts[i] as f64);
        r.extras = vec![Some(expected[i]), None, None];
        rows.push(r);
        let share = 100.0 * implied[i] / implied_total;
        cumulative += share;
        let mut r = Row::new(
            format!("range_percent/{name}"),
            format!("mass share of the printed counts, {name}"),
            "%",
        )
        .printed(Printed::parse(&c.range_percent).unwrap())
        .capdem(share);
        r.extras = vec![None, None, None];
        rows.push(r);
        let mut r = Row::new(
            format!("cumulative_percent/{name}"),
            format!("cumulative mass share of the printed counts, {name}"),
            "%",
        )
        .printed(Printed::parse(&c.cumulative_percent).unwrap())
        .capdem(cumulative);
        r.extras = vec![None, None, None];
        rows.push(r);
        let mut r = Row::new(
            format!("particles_unshifted/{name}"),
            format!("particles with ATD shares (same mass), {name}"),
            "-",
        )
        .printed(Printed::parse(&c.particles_unshifted).unwrap())
        .capdem(unshifted_same_mass[i]);
        r.extras = vec![
            None,
            Some(unshifted_same_mass[i]),
            Some(unshifted_same_n[i]),
        ];
        rows.push(r);
    }
    // Table 3:2: relative shares from the printed mass probabilities, and the 22-44 µm mass
    // probability as the difference of the cumulative ones.
    let atd_total: f64 = t
        .atd_ranges
        .iter()
        .map(|r| Printed::parse(&r.mass_percent).unwrap().value)
        .sum();
    for (k, r) in t.atd_ranges.iter().enumerate() {
        let name = format!("{}-{} um", r.r_min_um, r.r_max_um);
        let mass_percent = Printed::parse(&r.mass_percent).unwrap().value;
        let mut row = Row::new(
            format!("atd_relative_percent/{name}"),
            format!("Table 3:2 relative mass probability, {name} (mass probability / sum)"),
            "%",
        )
        .printed(Printed::parse(&r.relative_mass_percent).unwrap())
        .capdem(100.0 * mass_percent / atd_total);
        row.extras = vec![None, None, None];
        rows.push(row);
        if k > 0 {
            let below = Printed::parse(&t.atd_ranges[k - 1].cumulative_percent)
                .unwrap()
                .value;
            let mut row = Row::new(
                format!("atd_mass_percent/{name}"),
                format!("Table 3:2 mass probability, {name} (difference of the cumulative ones)"),
                "%",
            )
            .printed(Printed::parse(&r.mass_percent).unwrap())
            .capdem(Printed::parse(&r.cumulative_percent).unwrap().value - below);
            row.extras = vec![None, None, None];
            rows.push(row);
        }
    }
    // Number share above 35 µm (text, 3.5 'Fragmentation').
    let above = t.share_above.radius_um * UM;
    let share_above = 100.0 * d.number_fraction_above(above);
    let share_above_printed_counts = 100.0
        * d.classes()
            .iter()
            .zip(&printed_counts)
            .map(|(c, n)| n * c.fraction_above(above))
            .sum::<f64>()
        / n as f64;
    let mut row = Row::new(
        "share_above_35um",
        "number share of particles with r > 35 um (text, lines 2404-2406)",
        "%",
    )
    .printed(Printed::parse(&t.share_above.printed_percent).unwrap())
    .capdem(share_above);
    row.extras = vec![None, None, None];
    rows.push(row);
    let printed_unshifted_total: f64 = t
        .classes
        .iter()
        .map(|c| Printed::parse(&c.particles_unshifted).unwrap().value)
        .sum();
    Table {
        id: "table_3_3_size_distribution".into(),
        title: t.title,
        source: t.source,
        reading_column: None,
        extra_columns: vec![
            "expected count (real)".into(),
            "ATD shares, same agglomerate mass".into(),
            "ATD shares, 4000 particles".into(),
        ],
        rows,
        notes: vec![
            format!(
                "Counts: classes uniform in radius, number fraction ∝ mass share/⟨r³⟩, ⟨r³⟩ = (b⁴−a⁴)/(4(b−a)); \
                 expected {} and largest-remainder counts {:?} for {n} particles. The thesis prints 2566 and 346 \
                 where capdem has 2565 and 347: one particle moved from 22-33 µm to 11-16.5 µm, which no \
                 rounding of the expected counts gives (their printed mass shares still round to 24/24/26/13/13 %, \
                 rows 'mass share of the printed counts'). Likely the thesis rounded per class and adjusted the \
                 total by hand; the difference is 1 particle in 4000.",
                expected
                    .iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join("/"),
                counts
            ),
            format!(
                "Unshifted column (ATD shares 66/33 % of Table 3:2, split over the classes like the shifted \
                 shares 24:24 and 26:13:13): it sums to {printed_unshifted_total}, not 4000, so it is not the \
                 same particle number. Read as the same agglomerate mass ({:.4} mg), capdem gets {} (sum {:.0}); \
                 the print is 0.3-3.5 % off per class. No reading tried (same mass, same number) reproduces it \
                 to the printed precision; the thesis's finer ATD data (Figure 3:1) are not printed.",
                mass * 1e6,
                unshifted_same_mass.iter().map(|x| format!("{x:.1}")).collect::<Vec<_>>().join("/"),
                n_same_mass
            ),
            "Table 3:2: 15.75/(15.75 + 7.9) = 66.6 % is printed 66 (truncated; rounding gives 67); 33.4 % is \
             printed 33; 98.4 − 90.5 = 7.9 % matches.".into(),
            format!(
                "Particles above 35 µm: the text says 2.3 % of the total; the distribution gives {share_above:.2} % \
                 (expected), {share_above_printed_counts:.2} % with the printed counts (82 × 3.5/5.5 + 53 = 105 of \
                 4000). A random draw scatters by about ±0.11 % (binomial, 1σ), so 2.3 % is not sampling noise; \
                 the thesis's sample or its count (92 particles) is not reproduced."
            ),
        ],
    }
}

// ---------------------------------------------------------------- Table 3:4

fn agglomerate_table(m: &Materials) -> Table {
    let f = data::load("table_3_4_agglomerate.toml");
    let d = SizeDistribution::thesis_table_3_3();
    let counts = d.particle_counts(4000);
    let (mass, sigma) = d.mass_of_counts(&counts, m.density);
    let t = data::size_table();
    let printed_counts: Vec<usize> = t
        .classes
        .iter()
        .map(|c| Printed::parse(&c.particles).unwrap().value as usize)
        .collect();
    let (mass_printed_counts, _) = d.mass_of_counts(&printed_counts, m.density);
    let sample = d.sample_radii(4000, 1);
    let sample_mass: f64 = sample
        .iter()
        .map(|&r| compute::sphere_mass(r, m.density))
        .sum();
    let last = d.classes().last().unwrap();
    let n_last = *counts.last().unwrap() as f64;
    let expected_max = last.r_max - (last.r_max - last.r_min) / (n_last + 1.0);
    let first = d.classes()[0];
    let expected_min = first.r_min + (first.r_max - first.r_min) / (counts[0] as f64 + 1.0);
    let p_max_below = ((43.94e-6 - last.r_min) / (last.r_max - last.r_min)).powf(n_last);
    let mut rows = Vec::new();
    for e in &f.values {
        let mut r = printed_row(e);
        r.extras = vec![None, None];
        match e.key.as_str() {
            "porosity" => {}
            "mass" => {
                r = r.capdem(mass * 1e6);
                r.extras = vec![Some(sigma * 1e6), Some(sample_mass * 1e6)];
            }
            "particles" => r = r.capdem(counts.iter().sum::<usize>() as f64),
            "radius_min" => {
                r = r.capdem(expected_min / UM);
                r.extras = vec![
                    None,
                    Some(sample.iter().cloned().fold(f64::MAX, f64::min) / UM),
                ];
            }
            "radius_max" => {
                r = r.capdem(expected_max / UM);
                r.extras = vec![None, Some(sample.iter().cloned().fold(0.0, f64::max) / UM)];
            }
            k => panic!("unexpected Table 3:4 key {k}"),
        }
        rows.push(r);
    }
    Table {
        id: "table_3_4_agglomerate".into(),
        title: f.title,
        source: f.source,
        reading_column: None,
        extra_columns: vec!["1 sigma over radius draws".into(), "seed-1 sample".into()],
        rows,
        notes: vec![
            format!(
                "Mass: the expectation over radius draws for capdem's counts is {:.4} mg ± {:.4} mg (1σ); with \
                 the thesis's counts {:.4} mg. The printed 0.302 mg is one draw and lies {:.1}σ below the \
                 expectation: consistent, the difference in the 4th digit is sampling, not physics.",
                mass * 1e6,
                sigma * 1e6,
                mass_printed_counts * 1e6,
                (mass - 0.302e-6) / sigma
            ),
            format!(
                "Radii: capdem's column is the expected extreme of the draws (uniform order statistics, \
                 a + (b−a)/(n+1) and b − (b−a)/(n+1)). The printed largest radius 43.94 µm is one draw: \
                 P(max ≤ 43.94 µm) = {:.2} for {} particles in 38.5-44 µm, so it is typical.",
                p_max_below, n_last
            ),
            "Porosity needs the formed agglomerate (formation code, later): pending.".into(),
        ],
    }
}

// ---------------------------------------------------------------- Tabor numbers

fn tabor_table(m: &Materials) -> Table {
    let f = data::load("tabor.toml");
    let pairs_small = [Pair::particles(SMALL, SMALL), Pair::wall(SMALL)];
    let pairs_large = [Pair::particles(LARGE, LARGE), Pair::wall(LARGE)];
    let entries = [
        f.get("tabor/particle-particle"),
        f.get("tabor/particle-wall"),
    ];
    let mut rows: Vec<Row> = entries
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let mut r = printed_row(e).capdem(compute::tabor_of_pair(&pairs_small[i], m));
            r.label = format!("Tabor number, {} (11 um)", e.pair.as_deref().unwrap_or(""));
            r.extras = vec![Some(compute::tabor_of_pair(&pairs_large[i], m))];
            r
        })
        .collect();
    const SIZE: [&str; 2] = ["11 um particles", "44 um particles"];
    const ENERGY: [&str; 2] = ["W of the pair (eq 58)", "W of the particle"];
    let readings = product(&[&SIZE, &RADIUS_RULES, &MODULUS_RULES, &ENERGY], |i| {
        let r = [SMALL, LARGE][i[0]];
        [Pair::particles(r, r), Pair::wall(r)]
            .iter()
            .map(|p| {
                let w = if i[3] == 0 {
                    p.interface_energy(m)
                } else {
                    m.particle_energy
                };
                compute::tabor_number(radius_rule(i[1], p), w, modulus_rule(i[2], p, m), m.d0)
            })
            .collect()
    });
    let result = conventions::search(readings, &printed_of(&rows));
    fill_reading(&mut rows, &result);
    let names = keys_of(&rows);
    Table {
        id: "tabor".into(),
        title: f.title,
        source: f.source,
        reading_column: Some("thesis reading".into()),
        extra_columns: vec!["capdem, 44 um".into()],
        rows,
        notes: vec![
            "capdem: μ_T = (R* W² / (E*² D0³))^{1/3} with R* the reduced radius, E* of eq 10 and W of the pair \
             (eq 58 at the wall), D0 = 1.65 Å. The smallest particles give the smallest (critical) Tabor number."
                .into(),
            conventions::summary(&result, "the Tabor numbers", &names),
            "Explanation: the thesis put the radius of the 11 µm particle (not R* = 5.5 µm) and the particle's \
             Young's modulus 0.3 GPa (not E* of eq 10) into the formula, with the pair's interface energy. \
             capdem's values are larger for particle-particle (R* halves R, E* ≈ E/1.82) and smaller for \
             particle-wall; every value stays far above 3, so the thesis's conclusion (JKR applies) holds."
                .into(),
        ],
    }
}

// ---------------------------------------------------------------- time step

fn timestep_table(m: &Materials) -> Table {
    let f = data::load("timestep.toml");
    let pw = Pair::wall(SMALL);
    let pp = Pair::particles(SMALL, SMALL);
    let ns = 1e9;
    let v = MAX_IMPACT_SPEED;
    let t61 = |p: &Pair| compute::contact_time_eq61(p, m, v);
    let t62 = |p: &Pair| compute::oscillator_period_eq62(p, m, v);
    let t62_printed = |p: &Pair| {
        timestep::eq62_as_printed(
            p.reduced_mass(m),
            p.reduced_radius(),
            p.effective_modulus(m),
            m.particle_poisson,
        )
    };
    let mut r61: Vec<Row> = [
        ("dt_eq61/particle-wall", &pw),
        ("dt_eq61/particle-particle", &pp),
    ]
    .iter()
    .map(|(k, p)| {
        let mut r = printed_row(f.get(k)).capdem(DT_FRACTION * t61(p) * ns);
        r.label = format!("1 % of eq 61, {}", f.get(k).pair.as_deref().unwrap());
        r.extras = vec![Some(t61(p) * ns), None];
        r
    })
    .collect();
    let res61 = conventions::search(
        product(
            &[
                &MODULUS_RULES,
                &RADIUS_RULES,
                &MASS_RULES,
                &SPEED_RULES,
                &FRACTION_RULES,
            ],
            |i| {
                [&pw, &pp]
                    .iter()
                    .map(|p| {
                        FRACTIONS[i[4]]
                            * timestep::hertz_contact_time(
                                mass_rule(i[2], p, m),
                                modulus_rule(i[0], p, m),
                                radius_rule(i[1], p),
                                SPEEDS[i[3]],
                            )
                            * ns
                    })
                    .collect()
            },
        ),
        &printed_of(&r61),
    );
    fill_reading(&mut r61, &res61);

    let mut r62: Vec<Row> = [
        ("dt_eq62/particle-wall", &pw),
        ("dt_eq62/particle-particle", &pp),
    ]
    .iter()
    .map(|(k, p)| {
        let mut r = printed_row(f.get(k)).capdem(DT_FRACTION * t62(p) * ns);
        r.label = format!("1 % of eq 62, {}", f.get(k).pair.as_deref().unwrap());
        r.extras = vec![Some(t62(p) * ns), Some(DT_FRACTION * t62_printed(p) * ns)];
        r
    })
    .collect();
    const FORMULA: [&str; 4] = [
        "eq 62 as printed, SI",
        "eq 62 without the 1/(1-nu^2)",
        "2 pi sqrt(m/K) with K = (4/3) E sqrt(R)",
        "2 pi sqrt(m/S_n) at the Hertz max overlap, v = 5.2 m/s",
    ];
    let res62 = conventions::search(
        product(
            &[
                &FORMULA,
                &MODULUS_RULES,
                &RADIUS_RULES,
                &MASS_RULES,
                &FRACTION_RULES,
            ],
            |i| {
                [&pw, &pp]
                    .iter()
                    .map(|p| {
                        let (mass, e, r) = (
                            mass_rule(i[3], p, m),
                            modulus_rule(i[1], p, m),
                            radius_rule(i[2], p),
                        );
                        let nu = m.particle_poisson;
                        let t = match i[0] {
                            0 => timestep::eq62_as_printed(mass, r, e, nu),
                            1 => timestep::oscillator_period(mass, (2.0 * r).sqrt() * e / 3.0),
                            2 => timestep::oscillator_period(mass, 4.0 / 3.0 * e * r.sqrt()),
                            _ => {
                                let d = timestep::hertz_max_overlap(mass, e, r, v);
                                timestep::oscillator_period(
                                    mass,
                                    timestep::hertz_normal_stiffness(e, r, d),
                                )
                            }
                        };
                        FRACTIONS[i[4]] * t * ns
                    })
                    .collect()
            },
        ),
        &printed_of(&r62),
    );
    fill_reading(&mut r62, &res62);

    let mut used = printed_row(f.get("dt_used"));
    used.label = "time step used (a choice: no counterpart)".into();
    used.no_counterpart = true;
    used.extras = vec![None, None];
    let (c61_pw, c61_pp) = (r61[0].capdem.unwrap(), r61[1].capdem.unwrap());
    let visc = |p: &Pair| {
        timestep::viscous_relaxation_time(p.reduced_mass(m), p.reduced_radius(), m.viscosity, 1e-3)
    };
    let (c62_pw, c62_pp) = (r62[0].capdem.unwrap(), r62[1].capdem.unwrap());
    let mut rows = Vec::new();
    rows.extend(r61);
    rows.extend(r62);
    rows.push(used);
    for (name, p) in [("particle-wall", &pw), ("particle-particle", &pp)] {
        let mut r = Row::new(
            format!("viscous_relaxation/{name}"),
            format!("viscous relaxation m*/c at H_min, {name} (not printed)"),
            "ns",
        )
        .capdem(visc(p) * ns);
        r.extras = vec![None, None];
        rows.push(r);
    }
    let printed_names = keys_of(&rows[..2]);
    let printed_names62 = keys_of(&rows[2..4]);
    Table {
        id: "timestep".into(),
        title: f.title,
        source: f.source,
        reading_column: Some("thesis reading".into()),
        extra_columns: vec!["time scale itself (100 %)".into(), "eq 62 as printed, capdem's m*, R*, E*, SI (1 %)".into()],
        rows,
        notes: vec![
            "capdem: 11 µm particles (the smallest), m* = m/2, R* = r/2, E* of eq 10 (particle-particle); m, r, E* \
             with the wall (particle-wall); v = 5.2 m/s, the largest impact speed; Δt = 1 % of the time scale. \
             Eq 61's 2.868 is the exact Hertz constant (unit test timestep::eq61_matches_integrated_hertz_impact)."
                .into(),
            conventions::summary(&res61, "eq 61", &printed_names),
            format!(
                "Explanation (eq 61): the thesis used the mass of one particle instead of the reduced mass, and eq 10 \
                 without its (1−ν²) factors (E = 0.15 GPa for two particles, 0.2987 GPa for particle and wall), with \
                 R* and v = 5.2 m/s. With capdem's m*, E*, R* the candidates are {c61_pw:.3} ns (particle-wall) and \
                 {c61_pp:.3} ns (particle-particle): the printed values are {:.0} % and {:.0} % larger.",
                100.0 * (3.75 / c61_pw - 1.0),
                100.0 * (5.67 / c61_pp - 1.0)
            ),
            "Eq 62 as printed is dimensionally inconsistent: √(2R) E/(3(1−ν²)) is the Hertz prefactor (4/3)E*√R* of \
             two equal spheres, in N/m^{3/2}, not a stiffness in N/m; 2π√(m/·) then has the unit s·m^{1/4}, and its \
             value depends on the unit system. capdem's eq-62 column is the oscillator period with the Hertz \
             tangent stiffness S_n = 2E*√(R*δ_max) (eq 8) at the maximum overlap of a 5.2 m/s impact; the printed \
             formula evaluated in SI with capdem's m*, R*, E* is the last column."
                .into(),
            conventions::summary(&res62, "eq 62", &printed_names62),
            format!("The physical oscillator period at the Hertz maximum overlap is {:.2} times the Hertz contact time, so \
             capdem's eq-62 candidates ({c62_pw:.2} ns, {c62_pp:.2} ns) lie above its eq-61 ones; the printed eq-62 \
             values (0.34, 0.57 ns) are 10-20 times smaller only because the printed formula is not a time.", c62_pw / c61_pw),
            "The thesis's Δt = 0.1 ns is a choice below every candidate (no counterpart to compute). The wet viscous term (eq 55 at H_min = 10⁻³ R*) relaxes \
             in m*/c ≈ 0.7 ns for 11 µm pairs (rows 'viscous relaxation'): an explicit step must stay below about \
             2 m*/c ≈ 1.3 ns there, so with 100 mPa s this term, not the Hertz time, limits the step; 0.1 ns is \
             safe for both (the dt-by-simulation study of issue 4 measures it)."
                .into(),
        ],
    }
}

// ---------------------------------------------------------------- Appendix A.1

fn formation_table() -> Table {
    let f = data::load("appendix_a1_formation.toml");
    let linear = |p: &Pair, a: f64| a / 3.0 * (p.r1 + p.r2.unwrap_or(0.0));
    let value = |e: &PrintedEntry, d: f64, p: &Pair| match e.quantity.as_deref() {
        Some("delta_f") => d * 1e9,
        Some("delta_f_over_r") => 100.0 * d / p.smaller_radius(),
        q => panic!("A.1 quantity {q:?}"),
    };
    let mut rows: Vec<Row> = f
        .values
        .iter()
        .map(|e| {
            let p = pair_of(e);
            let a = e.liquid_content_percent.unwrap() / 100.0;
            let mut r = printed_row(e).capdem(value(e, compute::formation_distance(&p, a), &p));
            r.label = format!(
                "{} {}, {} um, {} %",
                if e.quantity.as_deref() == Some("delta_f") {
                    "delta_f"
                } else {
                    "delta_f/R"
                },
                if p.is_wall() {
                    "single particle"
                } else {
                    "pair"
                },
                e.radii_um
                    .as_ref()
                    .unwrap()
                    .iter()
                    .map(|r| r.to_string())
                    .collect::<Vec<_>>()
                    .join("-"),
                e.liquid_content_percent.unwrap()
            );
            if let Some(t) = &e.as_printed {
                r.label += &format!(" (printed \"{t}\")");
            }
            r.extras = vec![Some(value(e, linear(&p, a), &p))];
            r
        })
        .collect();
    // Readings: exact or linearised film; pair value from exact singles or from the printed singles.
    const FILM: [&str; 2] = ["exact eq 50", "linearised delta_f = alpha r/3"];
    const PAIR: [&str; 2] = [
        "pair = sum of computed singles",
        "pair = sum of the printed single values",
    ];
    let single_printed = |lc: f64, r: f64| -> f64 {
        let key = format!("delta_f/{}%/{}", fmt_lc(lc), r as i64);
        f.get(&key).number().value * 1e-9
    };
    let readings = product(&[&FILM, &PAIR], |i| {
        f.values
            .iter()
            .map(|e| {
                let p = pair_of(e);
                let lc = e.liquid_content_percent.unwrap();
                let a = lc / 100.0;
                let film = |r: f64| {
                    if i[0] == 0 {
                        compute::formation_distance(&Pair::wall(r), a)
                    } else {
                        a * r / 3.0
                    }
                };
                let d = match (p.r2, i[1]) {
                    (Some(r2), 1) => single_printed(lc, p.r1 / UM) + single_printed(lc, r2 / UM),
                    (Some(r2), _) => film(p.r1) + film(r2),
                    (None, _) => film(p.r1),
                };
                value(e, d, &p)
            })
            .collect()
    });
    let result = conventions::search(readings, &printed_of(&rows));
    fill_reading(&mut rows, &result);
    let names = keys_of(&rows);
    let v = |k: &str| {
        rows.iter()
            .find(|r| r.key == k)
            .and_then(|r| r.capdem)
            .unwrap()
    };
    let explanation = format!(
        "Explanation: the pair rows are the sums of the already rounded single values (0.366 + 1.47 = \
                 1.836, 3.66 + 14.7 = 18.36, 36.5 + 146 = 182.5), where the exact sums are {:.4}, {:.3}, {:.1} nm. \
                 The 11 µm values 0.366 and 3.66 nm are truncated (exact {:.5}, {:.4}). The 1 % ratio 0.333 % is \
                 the linearised α/3; the exact ratio is {:.4} %. Typos: unit \"nn\" for nm, \"146e\" for 146.",
        v("delta_f/0.01%/11-44"),
        v("delta_f/0.1%/11-44"),
        v("delta_f/1%/11-44"),
        v("delta_f/0.01%/11"),
        v("delta_f/0.1%/11"),
        v("delta_f_over_r/1%/11")
    );
    Table {
        id: "appendix_a1_formation".into(),
        title: f.title,
        source: f.source,
        reading_column: Some("thesis reading".into()),
        extra_columns: vec!["linearised alpha r/3".into()],
        rows,
        notes: vec![
            "capdem: δ_f = r((1+α)^{1/3} − 1) per particle (eq 50 solved exactly), the pair's δ_f the sum; \
             δ_f/R in % of the smaller particle's radius."
                .into(),
            conventions::summary(&result, "Appendix A.1", &names),
            explanation,
        ],
    }
}

fn fmt_lc(lc: f64) -> String {
    // Keys use the printed liquid content: 0.01, 0.1, 1.
    if lc == lc.round() {
        format!("{}", lc as i64)
    } else {
        format!("{lc}")
    }
}

// ---------------------------------------------------------------- Appendix A.2 / A.3

/// π rounded to 3.14: one reading of a hand calculation behind the print, not a constant of capdem.
#[allow(clippy::approx_constant)]
const PI_ROUNDED: f64 = 3.14;

const SHARE_RULES: [&str; 2] = [
    "16 % of each particle's liquid",
    "1/6 of each particle's liquid",
];
const SHARES: [f64; 2] = [BRIDGE_SHARE, 1.0 / 6.0];

fn rupture_wall_table(m: &Materials) -> Table {
    let f = data::load("appendix_a2_rupture_wall.toml");
    let mut rows: Vec<Row> = f
        .values
        .iter()
        .map(|e| {
            let p = pair_of(e);
            let a = e.liquid_content_percent.unwrap() / 100.0;
            let scale = 100.0 / compute::printed_rupture_scale(&p);
            let mut r = printed_row(e)
                .capdem(compute::rupture_distance(&p, a, RuptureLaw::WillettUnequal, m) * scale);
            r.label = format!(
                "S_c/R, {} um - wall, {} %",
                p.r1 / UM,
                e.liquid_content_percent.unwrap()
            );
            r.extras = vec![
                Some(compute::rupture_distance(&p, a, RuptureLaw::Lian, m) * scale),
                compute::exact_rupture_distance(&p, a, m).map(|s| s * scale),
            ];
            r
        })
        .collect();
    const LAW: [&str; 3] = ["Willett eq 52 (rho = 0)", "Willett eq 53", "Lian eq 51"];
    const RADIUS: [&str; 2] = ["R = 2r (eq 45 for the wall)", "R = r"];
    const NORM: [&str; 2] = ["divided by the R of the law", "divided by r"];
    let readings = product(&[&LAW, &RADIUS, &NORM, &SHARE_RULES], |i| {
        f.values
            .iter()
            .map(|e| {
                let p = pair_of(e);
                let a = e.liquid_content_percent.unwrap() / 100.0;
                let radius = [2.0 * p.r1, p.r1][i[1]];
                let v = SHARES[i[3]] * a * compute::sphere_volume(p.r1);
                let s = match i[0] {
                    0 => crate::capillary::closed_form::willett_rupture_unequal(
                        radius,
                        v,
                        m.contact_angle,
                        0.0,
                    ),
                    1 => crate::capillary::closed_form::willett_rupture_equal(
                        radius,
                        v,
                        m.contact_angle,
                    ),
                    _ => crate::capillary::closed_form::lian_rupture(radius, v, m.contact_angle),
                };
                100.0 * s / [radius, p.r1][i[2]]
            })
            .collect()
    });
    let result = conventions::search(readings, &printed_of(&rows));
    fill_reading(&mut rows, &result);
    let names = keys_of(&rows);
    let value = |k: &str| {
        rows.iter()
            .find(|r| r.key == k)
            .and_then(|r| r.capdem)
            .unwrap()
    };
    let (low, high) = (
        value("rupture_over_r/0.01%/11-wall"),
        value("rupture_over_r/1%/11-wall"),
    );
    Table {
        id: "appendix_a2_rupture_wall".into(),
        title: f.title,
        source: f.source,
        reading_column: Some("thesis reading".into()),
        extra_columns: vec!["Lian eq 51".into(), "exact (Young-Laplace)".into()],
        rows,
        notes: vec![
            "capdem: Willett eq 52 with ρ = 0, R = 2r (eq 45 for the wall), V = 16 % of the particle's liquid \
             α V_p, θ = 5°; printed as S_c/R in % (the \"Reff\" of the appendix is the eq-45 radius 2r). \
             S_c/R does not depend on r, hence equal rows for 11 and 44 µm."
                .into(),
            conventions::summary(&result, "Appendix A.2", &names),
            format!(
                "The 1 % value: capdem {high:.4} %, printed 9.26 ({:+.2} %, one unit in the last digit): truncation \
                 would give 9.26, but the 0.01 % value {low:.4} is printed rounded (2.06), so no single display rule \
                 fits; the two other rows agree. No tried reading (law, radius, normalisation, 16 % or 1/6) gives \
                 9.26 with the other rows.",
                100.0 * (9.26 / high - 1.0)
            ),
            "Column \"exact (Young-Laplace)\": the fold of the constant-volume Young-Laplace family \
             (capdem::capillary::young_laplace::rupture, GSL rk8pd, tolerance 1e-10), same volume and angle; \
             see paper/young_laplace/ for how far the closed forms are from it."
                .into(),
        ],
    }
}

fn rupture_pair_table(m: &Materials) -> Table {
    let f = data::load("appendix_a3_rupture_pair.toml");
    let mut rows: Vec<Row> = f
        .values
        .iter()
        .map(|e| {
            let p = pair_of(e);
            let a = e.liquid_content_percent.unwrap() / 100.0;
            let scale = 100.0 / compute::printed_rupture_scale(&p);
            let law = compute::thesis_rupture_law(&p);
            let mut r = printed_row(e).capdem(compute::rupture_distance(&p, a, law, m) * scale);
            r.label = format!(
                "S_c/{}, {}-{} um, {} %",
                if law == RuptureLaw::WillettEqual {
                    "R"
                } else {
                    "r_small"
                },
                p.r1 / UM,
                p.r2.unwrap() / UM,
                e.liquid_content_percent.unwrap()
            );
            r.extras = vec![
                Some(compute::rupture_distance(&p, a, RuptureLaw::WillettEqual, m) * scale),
                Some(compute::rupture_distance(&p, a, RuptureLaw::Lian, m) * scale),
                compute::exact_rupture_distance(&p, a, m).map(|s| s * scale),
            ];
            r
        })
        .collect();
    const LAW: [&str; 4] = [
        "eq 53 equal / eq 52 unequal",
        "eq 53 for every pair",
        "eq 52 for every pair",
        "Lian eq 51",
    ];
    const VOLUME: [&str; 3] = [
        "V from both particles",
        "V = 2 x the smaller particle's share",
        "V = 2 x the larger particle's share",
    ];
    const RADIUS: [&str; 2] = ["R of eq 45", "R = R*"];
    const NORM: [&str; 2] = [
        "printed normalisation (R; r_small for unequal)",
        "divided by the R of the law",
    ];
    const PI: [&str; 2] = ["pi", "pi = 3.14 in the volume"];
    let readings = product(&[&LAW, &SHARE_RULES, &VOLUME, &RADIUS, &NORM, &PI], |i| {
        f.values
            .iter()
            .map(|e| {
                let p = pair_of(e);
                let (r1, r2) = (p.r1, p.r2.unwrap());
                let a = e.liquid_content_percent.unwrap() / 100.0;
                let share = |r: f64| SHARES[i[1]] * a * compute::sphere_volume(r);
                let pi_scale = [1.0, PI_ROUNDED / std::f64::consts::PI][i[5]];
                let v = pi_scale
                    * [
                        share(r1) + share(r2),
                        2.0 * share(r1.min(r2)),
                        2.0 * share(r1.max(r2)),
                    ][i[2]];
                let radius = [p.capillary_radius(), p.reduced_radius()][i[3]];
                let theta = m.contact_angle;
                use crate::capillary::closed_form as cf;
                let s = match (i[0], r1 == r2) {
                    (0, true) | (1, _) => cf::willett_rupture_equal(radius, v, theta),
                    (0, false) | (2, _) => {
                        cf::willett_rupture_unequal(radius, v, theta, p.size_ratio())
                    }
                    _ => cf::lian_rupture(radius, v, theta),
                };
                let norm = if i[4] == 0 {
                    if r1 == r2 { radius } else { r1.min(r2) }
                } else {
                    radius
                };
                100.0 * s / norm
            })
            .collect()
    });
    let result = conventions::search(readings, &printed_of(&rows));
    fill_reading(&mut rows, &result);
    let names = keys_of(&rows);
    let row = |k: &str| rows.iter().find(|r| r.key == k).unwrap();
    let big = row("rupture_over_r/1%/44-11");
    let (big52, big53, big_lian) = (
        big.capdem.unwrap(),
        big.extras[0].unwrap(),
        big.extras[1].unwrap(),
    );
    let small = row("rupture_over_r/0.01%/44-11").capdem.unwrap();
    Table {
        id: "appendix_a3_rupture_pair".into(),
        title: f.title,
        source: f.source,
        reading_column: Some("thesis reading".into()),
        extra_columns: vec!["Willett eq 53 for every pair (thesis text)".into(), "Lian eq 51".into(), "exact (Young-Laplace)".into()],
        rows,
        notes: vec![
            "capdem: bridge volume = 16 % of each particle's liquid α V_p (both particles), R of eq 45, θ = 5°; \
             Willett eq 53 for equal spheres (S_c/R), eq 52 with ρ = R_small/R_large for unequal ones, divided \
             by the smaller radius as the appendix says \"(of smaller particle)\"."
                .into(),
            conventions::summary(&result, "Appendix A.3", &names),
            format!(
                "The 1 % 44-11 µm value: printed 88, capdem {big52:.2} (eq 52). Every other row is reproduced, the \
                 0.01 % 44-11 row to {small:.4} against 16.304 printed ({:+.3} %, a few units in the last printed \
                 digit; π = 3.14 in the volume gives 16.304 but then 5.367 and 33.95, see the search). No reading tried \
                 gives 88 together with the other rows; eq 53 for this pair gives \
                 {big53:.1}, Lian {big_lian:.1}. capdem's {big52:.2} rounds to {:.0}: the printed 88 is most likely a \
                 typo for 68.",
                100.0 * (16.304 / small - 1.0),
                big52
            ),
            "The thesis text (3.3.2.1) says eq 53 for every particle pair; its appendix used eq 52 for the unequal \
             pair. capdem follows the appendix (docs/model.md §3.5); the eq-53 column shows the text's reading."
                .into(),
            "Column \"exact (Young-Laplace)\": the fold of the constant-volume Young-Laplace family \
             (capdem::capillary::young_laplace::rupture, GSL rk8pd, tolerance 1e-10), same volume and angle; \
             see paper/young_laplace/ for how far the closed forms are from it."
                .into(),
        ],
    }
}

// ---------------------------------------------------------------- Δ-number ingredients

fn bond_energy_table(m: &Materials) -> Table {
    let mut rows = Vec::new();
    let pairs = [
        ("11-11", Pair::particles(SMALL, SMALL)),
        ("11-44", Pair::particles(SMALL, LARGE)),
        ("44-44", Pair::particles(LARGE, LARGE)),
    ];
    for (name, p) in &pairs {
        let entries: [(&str, &str, &str, f64); 6] = [
            (
                "a0",
                "JKR equilibrium contact radius a0, eq 15",
                "nm",
                compute::jkr_equilibrium_radius(p, m) * 1e9,
            ),
            (
                "e_bond_dry",
                "dry bond energy 0.6 pi a0^2 W, eq 68",
                "J",
                compute::dry_bond_energy(p, m),
            ),
            (
                "f_cap",
                "capillary force in contact 2 pi R gamma cos(theta), eq 60",
                "N",
                compute::wet_contact_force(p, m),
            ),
            (
                "delta_eq",
                "wet equilibrium overlap (Hertz = eq 60)",
                "nm",
                compute::wet_equilibrium_overlap(p, m) * 1e9,
            ),
            (
                "e_bond_wet",
                "wet bond energy F_cap delta_eq, eq 69",
                "J",
                compute::wet_bond_energy(p, m),
            ),
            (
                "wet_over_dry",
                "wet/dry bond energy",
                "-",
                compute::wet_bond_energy(p, m) / compute::dry_bond_energy(p, m),
            ),
        ];
        for (k, label, unit, v) in entries {
            rows.push(
                Row::new(format!("{k}/{name}"), format!("{label}, {name} um"), unit).capdem(v),
            );
        }
    }
    let ratio = rows
        .iter()
        .find(|r| r.key == "wet_over_dry/11-11")
        .and_then(|r| r.capdem)
        .unwrap();
    let d = SizeDistribution::thesis_table_3_3();
    let (mass, _) = d.mass_of_counts(&d.particle_counts(4000), m.density);
    rows.push(
        Row::new(
            "kinetic_energy/1m_per_s",
            "incident kinetic energy of the agglomerate at 1 m/s, eq 67 numerator",
            "J",
        )
        .capdem(0.5 * mass),
    );
    Table {
        id: "delta_bond_energies".into(),
        title: "Δ-number ingredients (eqs 67-69)".into(),
        source: "thesis section 3.5 'Regime map'; no values printed".into(),
        reading_column: None,
        extra_columns: vec![],
        rows,
        notes: vec![
            "Nothing is printed here: the thesis gives only Figure 4:7. The values pin capdem's ingredients.".into(),
            "Eq 68: a0 from eq 15 with the cube root restored (docs/model.md §2.3), R* and E* of the pair.".into(),
            "Eq 69, δ_eq: the thesis integrates the constant in-contact capillary force (eq 60, R of eq 45 — \
             \"the effective radius defined as the harmonic mean according to equation 45\") \"over the \
             equilibrium overlap\" of the wet contact. With Hertz contacts and no van der Waals force the only \
             equilibrium overlap of a pair is where the Hertz repulsion (eq 4) balances eq 60: \
             δ_eq = (3F_cap/(4E*√R*))^{2/3}, the wet analogue of eq 68's a0. capdem uses that. In a formed \
             agglomerate each contact's overlap also carries its neighbours' loads; the per-contact overlaps of \
             the formed wet agglomerate are the other reading (later, with the formation code). Eq 69 as printed \
             omits the elastic energy stored at δ_eq ((2/5)F_cap δ_eq for Hertz), which eq 68's 0.6 includes for \
             JKR; capdem follows the print."
                .into(),
            format!(
                "With these readings the wet bond energy of eq 69 is {ratio:.3} times the dry one of eq 68 for every \
                 pair: both scale as R*^{{4/3}} at fixed materials (a0² ∝ R*^{{4/3}}; F_cap ∝ R, δ_eq ∝ R^{{1/3}}), so \
                 the ratio is a materials constant. Eq 69 ignores the ranged capillary force beyond contact (up to \
                 the rupture distance), which is what the wet agglomerates' strength in chapter 4 comes from."
            ),
        ],
    }
}

// ---------------------------------------------------------------- Tables 4:1 / 4:2

const LIQUID: [(&str, &str); 4] = [
    ("dry", "dry"),
    ("wet_0.01", "0.01 %"),
    ("wet_0.1", "0.1 %"),
    ("wet_1", "1 %"),
];

fn fragmented_table() -> Table {
    let t = data::csv_table("table_4_1_fragmented.csv");
    let mut rows = Vec::new();
    for row in &t.rows {
        let v = &row["velocity_m_per_s"];
        for (col, name) in LIQUID {
            let count = &row[col];
            let Some(c) = Printed::parse(count) else {
                continue;
            };
            let r = Row::new(
                format!("fragmented/{name}/{v}"),
                format!("fragmented particles, {name}, {v} m/s"),
                "-",
            )
            .printed(c.clone());
            rows.push(r);
            if let Some(pc) = Printed::parse(&row[&format!("{col}_percent")]) {
                let r = Row::new(
                    format!("fragmented_percent/{name}/{v}"),
                    format!("  as % of 4000, {name}, {v} m/s"),
                    "%",
                )
                .printed(pc)
                .capdem(100.0 * c.value / 4000.0);
                rows.push(r);
            }
        }
    }
    Table {
        id: "table_4_1_fragmented".into(),
        title: "Table 4:1 — total number of fragmented particles".into(),
        source: t.header_comment,
        reading_column: None,
        extra_columns: vec![],
        rows,
        notes: vec![
            "Counts need the impact runs (later): pending. The percentages are checked against count/4000.".into(),
            "The thesis truncates: 2603 → 65.075 % printed 65.0, 986 → 24.65 % printed 24.6, 679 → 16.975 % \
             printed 16.9 (rounding gives 65.1, 24.7 (or 24.6 at the exact half), 17.0)."
                .into(),
        ],
    }
}

fn fragments_table() -> Table {
    let t = data::csv_table("table_4_2_fragments.csv");
    let mut rows = Vec::new();
    for row in &t.rows {
        let v = &row["velocity_m_per_s"];
        for (col, name) in LIQUID {
            for (suffix, what) in [
                ("", "fragments"),
                ("_singles_binaries", "singles + binaries"),
            ] {
                if let Some(p) = Printed::parse(&row[&format!("{col}{suffix}")]) {
                    let r = Row::new(
                        format!("{what}/{name}/{v}"),
                        format!("{what}, {name}, {v} m/s"),
                        "-",
                    )
                    .printed(p);
                    rows.push(r);
                }
            }
        }
    }
    Table {
        id: "table_4_2_fragments".into(),
        title: "Table 4:2 — number of fragments (singles + binaries)".into(),
        source: t.header_comment,
        reading_column: None,
        extra_columns: vec![],
        rows,
        notes: vec!["Needs the impact runs (later): pending.".into()],
    }
}

/// paper/tables/README.md: every disagreement, table by table, with the notes that explain it.
pub fn readme(tables: &[Table]) -> String {
    let mut s = String::from(
        "# Golden numbers: the thesis's printed values against capdem\n\n\
         Written by `capdem tables` (default output: paper/tables). Printed values: golden/*.toml, golden/*.csv \
         (each names its table, equation and lines of the thesis text). Computation: src/golden/. Pinned by \
         `cargo test --release --test golden` (snapshots in verification/snapshots/).\n\n\
         A value disagrees when capdem's number does not round to the printed one (half a unit in the last \
         printed digit); \"trunc\" marks values that only truncation reproduces. capdem's physics is never \
         changed to match a print: where the thesis used another convention the search in \
         src/golden/conventions.rs finds it and the table names it.\n\n## Tables\n\n",
    );
    for t in tables {
        s += &format!("- [{}]({}.md) ([csv]({}.csv))\n", t.title, t.id, t.id);
    }
    s += "\n## Disagreements and their explanation\n";
    for t in tables {
        let d = t.disagreements();
        if d.is_empty() {
            continue;
        }
        s += &format!("\n### {}\n\n", t.title);
        for r in d {
            s += &format!(
                "- {}: printed {}{}, capdem {} ({}; {:+.2} %)\n",
                r.label,
                r.printed.as_ref().unwrap().text,
                if r.unit == "-" {
                    String::new()
                } else {
                    format!(" {}", r.unit)
                },
                crate::io::format::fmt_sig(r.capdem.unwrap(), 6),
                r.mark().csv(),
                100.0 * r.relative_difference().unwrap_or(0.0)
            );
        }
        s += "\nExplanation:\n\n";
        for n in &t.notes {
            s += &format!("- {n}\n");
        }
    }
    s
}
