//! Figs 4:5–4:7 and the regime borders of a collected sweep (thesis 4.3–4.5).
//!
//! A *condition* is one (liquid content, impact velocity). Its marker is the mean over the
//! seeds that ran it and its error bar spans the seeds' min–max; the CSV beside each figure
//! holds every plotted number (mean, sample standard deviation, min, max, n).
//!
//! Regime borders (thesis 4.5, "drawn by linear interpolation of total fragmentation
//! results"): where the total fragmentation first reaches 3, 20 and 50 %, found by
//! [`interpolate_crossing`] between the two bracketing samples of the mean curve, over impact
//! velocity and over Δ (eq 67). The uncertainty of a border is the range of the same border
//! found from each seed's own curve.

use super::CollectedRun;
use crate::analysis::Summary;
use crate::analysis::regime::{
    DISINTEGRATION_BORDER, MAJOR_FRAGMENTATION_BORDER, MINOR_DEFORMATION_BORDER,
    interpolate_crossing,
};
use std::fmt::Write as _;

/// The three borders of thesis 4.5 [% of particles fragmented].
pub const BORDER_LEVELS: [f64; 3] = [
    MINOR_DEFORMATION_BORDER,
    MAJOR_FRAGMENTATION_BORDER,
    DISINTEGRATION_BORDER,
];

/// Particles of the thesis's agglomerate (Table 3:4): a Table 4:1 count without a printed
/// percentage is taken as count / 4000.
const THESIS_PARTICLES: f64 = 4000.0;

pub(crate) const ERROR_BAR_NOTE: &str = "marker: mean over seeds; error bar: min–max over seeds";

/// Mean and sample standard deviation (0 for one value).
pub fn mean_and_spread(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = if values.len() > 1 {
        values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

/// One quantity over the seeds of a condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedStats {
    /// Mean over the seeds.
    pub mean: f64,
    /// Sample standard deviation (0 for one seed).
    pub sd: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Number of values (seeds).
    pub n: usize,
}

impl SeedStats {
    /// `None` without values.
    pub fn of(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let (mean, sd) = mean_and_spread(values);
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Some(SeedStats {
            mean,
            sd,
            min,
            max,
            n: values.len(),
        })
    }
}

/// A plotted quantity of the summary.
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    /// Column name in the CSVs.
    pub key: &'static str,
    /// Axis label.
    pub label: &'static str,
    /// Reads the quantity from a run's summary (`None`: not defined for that run).
    pub value: fn(&Summary) -> Option<f64>,
}

pub(crate) fn damage_ratio(s: &Summary) -> Option<f64> {
    s.damage_ratio
}
pub(crate) fn initial_bonds_broken(s: &Summary) -> Option<f64> {
    s.initial_bonds_broken
}
pub(crate) fn capture_ratio(s: &Summary) -> Option<f64> {
    Some(s.capture_ratio)
}
pub(crate) fn adhesive_force(s: &Summary) -> Option<f64> {
    Some(s.adhesive_force_n_per_g)
}
pub(crate) fn fragmented_percent(s: &Summary) -> Option<f64> {
    Some(s.fragmented_percent)
}
pub(crate) fn delta(s: &Summary) -> Option<f64> {
    s.delta
}

/// Fig 4:5: damage ratio (eq 63) and initial bonds broken (eq 64).
pub const FIG_4_5: [Quantity; 2] = [
    Quantity {
        key: "damage_ratio",
        label: "damage ratio (eq 63)",
        value: damage_ratio,
    },
    Quantity {
        key: "initial_bonds_broken",
        label: "initial bonds broken (eq 64)",
        value: initial_bonds_broken,
    },
];

/// Fig 4:6: capture ratio (eq 65) and total adhesive force per gram (eq 66 dry, 59 wet).
pub const FIG_4_6: [Quantity; 2] = [
    Quantity {
        key: "capture_ratio",
        label: "capture ratio (eq 65)",
        value: capture_ratio,
    },
    Quantity {
        key: "adhesive_force_N_per_g",
        label: "total adhesive force [N/g]",
        value: adhesive_force,
    },
];

/// Total fragmentation [%] (Table 4:1) and Δ (eq 67): the quantities of Fig 4:7.
pub const FIG_4_7: [Quantity; 2] = [
    Quantity {
        key: "fragmented_percent",
        label: "total fragmentation [%]",
        value: fragmented_percent,
    },
    Quantity {
        key: "delta",
        label: "Δ (eq 67)",
        value: delta,
    },
];

/// Column of the thesis's Tables 4:1/4:2 (golden/) for a liquid content.
pub fn thesis_column(liquid_content: f64) -> Option<&'static str> {
    [
        (0.0, "dry"),
        (1e-4, "wet_0.01"),
        (1e-3, "wet_0.1"),
        (1e-2, "wet_1"),
    ]
    .iter()
    .find(|(l, _)| (*l - liquid_content).abs() <= 1e-12)
    .map(|(_, c)| *c)
}

/// "dry" or the liquid content in percent, e.g. "0.01 %".
pub fn liquid_label(liquid_content: f64) -> String {
    if liquid_content == 0.0 {
        "dry".into()
    } else {
        // Rounded to 1e-9 % so that 1e-4 prints as 0.01, not 0.010000000000000002.
        format!("{} %", (liquid_content * 100.0 * 1e9).round() / 1e9)
    }
}

/// The runs of one (liquid content, velocity).
#[derive(Debug, Clone)]
pub struct Condition<'a> {
    /// Liquid volume per particle volume (0: dry).
    pub liquid_content: f64,
    /// Impact velocity \[m/s\].
    pub velocity: f64,
    /// The runs of this condition, one per seed.
    pub runs: Vec<&'a CollectedRun>,
}

impl Condition<'_> {
    /// The quantity over this condition's seeds (runs where it is null are left out).
    pub fn stats(&self, q: &Quantity) -> Option<SeedStats> {
        let values: Vec<f64> = self
            .runs
            .iter()
            .filter_map(|r| (q.value)(&r.summary))
            .collect();
        SeedStats::of(&values)
    }
}

pub(crate) fn sorted_dedup(mut values: Vec<f64>) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    values.dedup();
    values
}

/// The liquid contents of the runs, increasing.
pub fn liquid_contents(runs: &[CollectedRun]) -> Vec<f64> {
    sorted_dedup(runs.iter().map(|r| r.case.liquid_content).collect())
}

/// The conditions of one liquid content, by increasing velocity.
pub fn conditions_of(runs: &[CollectedRun], liquid_content: f64) -> Vec<Condition<'_>> {
    let mine: Vec<&CollectedRun> = runs
        .iter()
        .filter(|r| r.case.liquid_content == liquid_content)
        .collect();
    sorted_dedup(mine.iter().map(|r| r.case.velocity).collect())
        .into_iter()
        .map(|velocity| Condition {
            liquid_content,
            velocity,
            runs: mine
                .iter()
                .copied()
                .filter(|r| r.case.velocity == velocity)
                .collect(),
        })
        .collect()
}

/// Every condition, by liquid content, then velocity.
pub fn conditions(runs: &[CollectedRun]) -> Vec<Condition<'_>> {
    liquid_contents(runs)
        .into_iter()
        .flat_map(|l| conditions_of(runs, l))
        .collect()
}

/// Where a curve reaches a border level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Crossing {
    /// Reached at this x, interpolated between the bracketing samples.
    At(f64),
    /// Already at or above the level at the first sample (`percent` at `x`): the border lies
    /// below the sampled range.
    BelowRange {
        /// Total fragmentation at the first sample \[%\].
        percent: f64,
        /// x of the first sample.
        x: f64,
    },
    /// Never reached: the highest value is `max_percent` at `x`.
    NotReached {
        /// The highest total fragmentation \[%\].
        max_percent: f64,
        /// x of its last sample.
        x: f64,
    },
    /// x does not increase (e.g. Δ falling with velocity), so there is no interpolation.
    Unordered,
    /// No samples.
    NoData,
}

impl Crossing {
    /// The border of `y` (sampled at `x`) at `level`.
    pub fn find(x: &[f64], y: &[f64], level: f64) -> Crossing {
        if x.is_empty() || x.len() != y.len() {
            return Crossing::NoData;
        }
        if let Some(at) = interpolate_crossing(x, y, level) {
            return Crossing::At(at);
        }
        if x.windows(2).any(|w| w[1] <= w[0]) || x.iter().chain(y).any(|v| !v.is_finite()) {
            return Crossing::Unordered;
        }
        if y[0] >= level {
            return Crossing::BelowRange {
                percent: y[0],
                x: x[0],
            };
        }
        // The last sample of the maximum: "max 0 % at 3 m/s" reads as "up to 3 m/s".
        let k = (0..y.len()).fold(0, |k, i| if y[i] >= y[k] { i } else { k });
        Crossing::NotReached {
            max_percent: y[k],
            x: x[k],
        }
    }

    /// The border's x, if it was reached within the sampled range.
    pub fn value(self) -> Option<f64> {
        match self {
            Crossing::At(x) => Some(x),
            _ => None,
        }
    }

    pub(crate) fn status(self) -> &'static str {
        match self {
            Crossing::At(_) => "reached",
            Crossing::BelowRange { .. } => "below_range",
            Crossing::NotReached { .. } => "not_reached",
            Crossing::Unordered => "unordered",
            Crossing::NoData => "no_data",
        }
    }

    /// Human text: the value, or why there is none.
    pub fn describe(self, axis: Axis) -> String {
        match self {
            Crossing::At(x) => axis.value(x),
            Crossing::BelowRange { percent, x } => {
                format!("below range ({} % already at {})", sig(percent), axis.at(x))
            }
            Crossing::NotReached { max_percent, x } => {
                format!("not reached (max {} % at {})", sig(max_percent), axis.at(x))
            }
            Crossing::Unordered => format!("{} not increasing: no interpolation", axis.name()),
            Crossing::NoData => "no data".into(),
        }
    }
}

/// The x of a border: impact velocity or Δ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Impact velocity \[m/s\].
    Velocity,
    /// Δ, eq 67 (dimensionless).
    Delta,
}

impl Axis {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Axis::Velocity => "velocity",
            Axis::Delta => "Δ",
        }
    }
    /// "1.5 m/s" or "294.2".
    pub(crate) fn value(self, x: f64) -> String {
        match self {
            Axis::Velocity => format!("{} m/s", sig(x)),
            Axis::Delta => sig(x),
        }
    }
    /// "1.5 m/s" or "Δ = 294.2".
    pub(crate) fn at(self, x: f64) -> String {
        match self {
            Axis::Velocity => self.value(x),
            Axis::Delta => format!("Δ = {}", sig(x)),
        }
    }
}

/// Four significant digits, trailing zeros dropped ("1.5", not "1.500").
pub(crate) fn sig(x: f64) -> String {
    let text = crate::io::format::fmt_sig(x, 4);
    if text.contains('.') && !text.contains('e') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// A border found from each seed's own curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerSeed {
    /// Smallest and largest border over the seeds where it was reached.
    pub range: Option<(f64, f64)>,
    /// Seeds where the border was reached.
    pub reached: usize,
    /// Seeds already above the level at their first velocity (border below the range).
    pub below_range: usize,
    /// Seeds with a curve.
    pub seeds: usize,
}

impl PerSeed {
    pub(crate) fn of(crossings: &[Crossing]) -> Self {
        let at: Vec<f64> = crossings.iter().filter_map(|c| c.value()).collect();
        let range = SeedStats::of(&at).map(|s| (s.min, s.max));
        let below_range = crossings
            .iter()
            .filter(|c| matches!(c, Crossing::BelowRange { .. }))
            .count();
        PerSeed {
            range,
            reached: at.len(),
            below_range,
            seeds: crossings.len(),
        }
    }

    pub(crate) fn describe(self, axis: Axis) -> String {
        let mut counted = format!("{}/{} seeds", self.reached, self.seeds);
        if self.below_range > 0 {
            let _ = write!(counted, "; {} below range", self.below_range);
        }
        match self.range {
            Some((a, b)) if axis == Axis::Velocity => {
                format!("{}–{} m/s ({counted})", sig(a), sig(b))
            }
            Some((a, b)) => format!("{}–{} ({counted})", sig(a), sig(b)),
            None => format!("– ({counted})"),
        }
    }
}

/// One border of one liquid content.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Border {
    /// Liquid volume per particle volume (0: dry).
    pub liquid_content: f64,
    /// Total fragmentation level [%].
    pub level: f64,
    /// Impact velocity at the border, mean curve [m/s].
    pub velocity: Crossing,
    /// Impact velocity at the border, from each seed's own curve.
    pub velocity_per_seed: PerSeed,
    /// Δ at the border, mean curve over mean Δ.
    pub delta: Crossing,
    /// Δ at the border, from each seed's own curve.
    pub delta_per_seed: PerSeed,
    /// The thesis's velocity at the border from the printed Table 4:1; `None` for a liquid
    /// content the thesis did not simulate.
    pub thesis_velocity: Option<Crossing>,
}

/// (x, total fragmentation) curve of the means over seeds, x = velocity or mean Δ.
pub(crate) fn mean_curve(
    conds: &[Condition],
    x_of: impl Fn(&Condition) -> Option<f64>,
) -> (Vec<f64>, Vec<f64>) {
    conds
        .iter()
        .filter_map(|c| Some((x_of(c)?, c.stats(&FIG_4_7[0])?.mean)))
        .unzip()
}

/// Each seed's own (x, total fragmentation) curve by increasing velocity; a seed missing Δ
/// at any velocity has no Δ curve.
pub(crate) fn seed_curves(runs: &[&CollectedRun], use_delta: bool) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut seeds: Vec<u64> = runs.iter().map(|r| r.case.seed).collect();
    seeds.sort();
    seeds.dedup();
    seeds
        .into_iter()
        .filter_map(|seed| {
            let mut mine: Vec<&&CollectedRun> =
                runs.iter().filter(|r| r.case.seed == seed).collect();
            mine.sort_by(|a, b| a.case.velocity.total_cmp(&b.case.velocity));
            let x: Option<Vec<f64>> = mine
                .iter()
                .map(|r| {
                    if use_delta {
                        r.summary.delta
                    } else {
                        Some(r.case.velocity)
                    }
                })
                .collect();
            Some((
                x?,
                mine.iter().map(|r| r.summary.fragmented_percent).collect(),
            ))
        })
        .collect()
}

pub(crate) fn per_seed(curves: &[(Vec<f64>, Vec<f64>)], level: f64) -> PerSeed {
    let crossings: Vec<Crossing> = curves
        .iter()
        .map(|(x, y)| Crossing::find(x, y, level))
        .collect();
    PerSeed::of(&crossings)
}

/// The thesis's (velocity, total fragmentation %) from the printed Table 4:1: "-" (none
/// reported) is 0 %, "*" (not simulated) is no sample, the printed percentage is used where
/// there is one, else count / 4000.
pub fn thesis_fragmentation(liquid_content: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let column = thesis_column(liquid_content)?;
    let table = crate::golden::data::csv_table("table_4_1_fragmented.csv");
    let percent_column = format!("{column}_percent");
    let samples = table.rows.iter().filter_map(|row| {
        let velocity: f64 = row["velocity_m_per_s"].parse().ok()?;
        let (count, percent) = (row[column].trim(), row[&percent_column].trim());
        let value = match (count, percent) {
            ("*", _) => return None,
            ("-", _) => 0.0,
            (_, p) if !p.is_empty() => p.parse().ok()?,
            (c, _) => 100.0 * c.parse::<f64>().ok()? / THESIS_PARTICLES,
        };
        Some((velocity, value))
    });
    Some(samples.unzip())
}

/// The three borders of every liquid content of the runs.
pub fn borders(runs: &[CollectedRun]) -> Vec<Border> {
    let mut out = Vec::new();
    for liquid in liquid_contents(runs) {
        let conds = conditions_of(runs, liquid);
        let mine: Vec<&CollectedRun> = conds.iter().flat_map(|c| c.runs.clone()).collect();
        let by_velocity = mean_curve(&conds, |c| Some(c.velocity));
        let by_delta = mean_curve(&conds, |c| Some(c.stats(&FIG_4_7[1])?.mean));
        let seed_velocity = seed_curves(&mine, false);
        let seed_delta = seed_curves(&mine, true);
        let thesis = thesis_fragmentation(liquid);
        for level in BORDER_LEVELS {
            out.push(Border {
                liquid_content: liquid,
                level,
                velocity: Crossing::find(&by_velocity.0, &by_velocity.1, level),
                velocity_per_seed: per_seed(&seed_velocity, level),
                delta: Crossing::find(&by_delta.0, &by_delta.1, level),
                delta_per_seed: per_seed(&seed_delta, level),
                thesis_velocity: thesis.as_ref().map(|(x, y)| Crossing::find(x, y, level)),
            });
        }
    }
    out
}

/// Hand-made runs for the tests of this module and of `cli::sweep`.
#[cfg(test)]
pub(crate) mod testing {
    use super::CollectedRun;
    use crate::analysis::{BondKind, BondStats, Regime, Summary};
    use crate::sweep::SweepCase;

    /// The numbers a test sets; everything else is a fixed placeholder.
    #[derive(Debug, Clone, Copy)]
    pub struct Numbers {
        pub fragmented_percent: f64,
        pub delta: Option<f64>,
        pub damage_ratio: Option<f64>,
        pub capture_ratio: f64,
    }

    pub fn numbers(fragmented_percent: f64, delta: f64) -> Numbers {
        Numbers {
            fragmented_percent,
            delta: Some(delta),
            damage_ratio: Some(0.1),
            capture_ratio: 0.05,
        }
    }

    /// A run of 1000 particles (so fragmented_particles = 10 × percent).
    pub fn run(liquid_content: f64, velocity: f64, seed: u64, n: Numbers) -> CollectedRun {
        let particles = 1000;
        let fragmented = (n.fragmented_percent * 10.0).round() as usize;
        let summary = Summary {
            damage_ratio: n.damage_ratio,
            initial_bonds_broken: n.damage_ratio.map(|d| d / 2.0),
            capture_ratio: n.capture_ratio,
            adhesive_force_n_per_g: 2.0 * n.capture_ratio,
            fragmented_particles: fragmented,
            fragments: fragmented / 10,
            singles_and_binaries: fragmented / 2,
            detached_particles: None,
            delta: n.delta,
            regime: Regime::from_fragmentation_percent(n.fragmented_percent),
            model: if liquid_content == 0.0 {
                BondKind::Dry
            } else {
                BondKind::Wet
            },
            particles,
            fragmented_percent: n.fragmented_percent,
            residual_particles: particles - fragmented,
            particles_in_fragments: fragmented / 2,
            singles: fragmented / 4,
            captured_particles: (n.capture_ratio * particles as f64) as usize,
            adhesive_force_n: 1e-6,
            mass_kg: 1e-6,
            bond_counts: BondStats {
                bonds: 0,
                initial_bonds: 0,
                initial_bonds_intact: 0,
                damage_ratio: None,
                initial_bonds_broken: None,
            },
            bond_energy_j: 1e-12,
            incident_kinetic_energy_j: None,
            kinetic_energy_j: 0.0,
            neighbour_radius_m: 70e-6,
            min_points: 3,
        };
        let wetness = if liquid_content == 0.0 {
            "dry".to_string()
        } else {
            format!("wet{liquid_content}")
        };
        CollectedRun {
            case: SweepCase {
                id: format!("{wetness}_v{velocity}_seed{seed}"),
                liquid_content,
                velocity,
                seed,
            },
            summary,
        }
    }

    /// Dry, seeds 1 and 2 at 1, 2 and 3 m/s, plan order (liquid → seed → velocity).
    /// Fragmentation [%]: seed 1: 0, 6, 30; seed 2: 2, 4, 50.
    /// Δ: seed 1: 1, 4, 9; seed 2: 3, 6, 11.
    pub(crate) fn two_seeds() -> Vec<CollectedRun> {
        let table = [
            (1, [(1.0, 0.0, 1.0), (2.0, 6.0, 4.0), (3.0, 30.0, 9.0)]),
            (2, [(1.0, 2.0, 3.0), (2.0, 4.0, 6.0), (3.0, 50.0, 11.0)]),
        ];
        table
            .iter()
            .flat_map(|(seed, rows)| {
                rows.iter()
                    .map(move |&(v, pct, delta)| run(0.0, v, *seed, numbers(pct, delta)))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::testing::two_seeds;
    use super::*;

    /// Interpolations below are exact in a few ulps; 1e-12 allows for the rounding of
    /// x0 + t (x1 − x0) with O(1) numbers.
    const TOL: f64 = 1e-12;

    #[test]
    fn seed_stats_are_mean_sample_sd_min_max() {
        let s = SeedStats::of(&[1.0, 2.0, 3.0, 6.0]).unwrap();
        assert_eq!((s.mean, s.min, s.max, s.n), (3.0, 1.0, 6.0, 4));
        // Σ (x − 3)² = 4 + 1 + 0 + 9 = 14, / (n − 1) = 14/3.
        assert!((s.sd - (14.0f64 / 3.0).sqrt()).abs() < TOL);
        assert_eq!(SeedStats::of(&[]), None);
        assert_eq!(SeedStats::of(&[7.0]).unwrap().sd, 0.0);
    }

    #[test]
    fn liquid_labels_are_percentages_without_float_noise() {
        assert_eq!(liquid_label(0.0), "dry");
        assert_eq!(liquid_label(1e-4), "0.01 %");
        assert_eq!(liquid_label(1e-3), "0.1 %");
        assert_eq!(liquid_label(1e-2), "1 %");
    }

    #[test]
    fn conditions_group_the_seeds_of_each_velocity() {
        let runs = two_seeds();
        let conds = conditions(&runs);
        assert_eq!(
            conds.iter().map(|c| c.velocity).collect::<Vec<_>>(),
            [1.0, 2.0, 3.0]
        );
        // 2 m/s: fragmentation 6 and 4 → mean 5, sd √2, min 4, max 6.
        let s = conds[1].stats(&FIG_4_7[0]).unwrap();
        assert_eq!((s.mean, s.min, s.max, s.n), (5.0, 4.0, 6.0, 2));
        assert!((s.sd - 2f64.sqrt()).abs() < TOL);
        // A null damage ratio is left out of n, not counted as 0.
        let mut runs = runs;
        runs[4].summary.damage_ratio = None; // seed 2 at 2 m/s
        let s = conditions(&runs)[1].stats(&FIG_4_5[0]).unwrap();
        assert_eq!(s.n, 1);
    }

    #[test]
    fn borders_are_interpolated_on_the_mean_curve_and_per_seed() {
        let runs = two_seeds();
        let b = borders(&runs);
        assert_eq!(b.len(), 3);
        // Mean curve: 1 m/s 1 %, 2 m/s 5 %, 3 m/s 40 %; mean Δ 2, 5, 10.
        // 3 % border: 1 + (3 − 1)/(5 − 1) = 1.5 m/s; Δ = 2 + 0.5·3 = 3.5.
        let three = &b[0];
        assert_eq!(three.level, 3.0);
        assert!((three.velocity.value().unwrap() - 1.5).abs() < TOL);
        assert!((three.delta.value().unwrap() - 3.5).abs() < TOL);
        // Per seed: seed 1 (0 → 6 %): 1.5 m/s, Δ 1 + 0.5·3 = 2.5; seed 2 (2 → 4 %):
        // 1 + 1/2 = 1.5 m/s, Δ 3 + 0.5·3 = 4.5.
        let (lo, hi) = three.velocity_per_seed.range.unwrap();
        assert!((lo - 1.5).abs() < TOL && (hi - 1.5).abs() < TOL);
        let (lo, hi) = three.delta_per_seed.range.unwrap();
        assert!((lo - 2.5).abs() < TOL && (hi - 4.5).abs() < TOL);
        assert_eq!(
            (
                three.velocity_per_seed.reached,
                three.velocity_per_seed.seeds
            ),
            (2, 2)
        );
        // 20 % border: mean 2 + 15/35 m/s; seed 1 2 + 14/24, seed 2 2 + 16/46.
        let twenty = &b[1];
        assert!((twenty.velocity.value().unwrap() - (2.0 + 15.0 / 35.0)).abs() < TOL);
        let (lo, hi) = twenty.velocity_per_seed.range.unwrap();
        assert!((lo - (2.0 + 16.0 / 46.0)).abs() < TOL);
        assert!((hi - (2.0 + 14.0 / 24.0)).abs() < TOL);
        // 50 %: the mean peaks at 40 %; only seed 2 gets there, exactly at 3 m/s.
        let fifty = &b[2];
        assert_eq!(
            fifty.velocity,
            Crossing::NotReached {
                max_percent: 40.0,
                x: 3.0
            }
        );
        assert_eq!(
            fifty.velocity.describe(Axis::Velocity),
            "not reached (max 40 % at 3 m/s)"
        );
        assert_eq!(fifty.velocity_per_seed.range, Some((3.0, 3.0)));
        assert_eq!(fifty.velocity_per_seed.reached, 1);
    }

    #[test]
    fn a_border_below_the_first_velocity_is_not_called_not_reached() {
        let c = Crossing::find(&[1.0, 2.0], &[4.0, 10.0], 3.0);
        assert_eq!(
            c,
            Crossing::BelowRange {
                percent: 4.0,
                x: 1.0
            }
        );
        assert_eq!(
            Crossing::find(&[2.0, 1.0], &[0.0, 10.0], 3.0),
            Crossing::Unordered
        );
        assert_eq!(Crossing::find(&[], &[], 3.0), Crossing::NoData);
        let seeds = PerSeed::of(&[c, Crossing::At(1.5), Crossing::At(1.25)]);
        assert_eq!((seeds.reached, seeds.below_range, seeds.seeds), (2, 1, 3));
        assert_eq!(
            seeds.describe(Axis::Velocity),
            "1.25–1.5 m/s (2/3 seeds; 1 below range)"
        );
    }

    /// Thesis dry column of Table 4:1 (golden/table_4_1_fragmented.csv): 0.5 m/s "1" with no
    /// percentage → 1/4000 = 0.025 %; 1 m/s 2.6 %; 1.5 m/s 27.3 %; 2 m/s 38.5 %; 2.5 m/s
    /// 65.0 %; 3 m/s 69.5 %; 5.2 m/s "*" (not simulated).
    /// 3 %: 1 + 0.5 (3 − 2.6)/(27.3 − 2.6) = 1 + 0.2/24.7 = 1.008097… m/s.
    /// 20 %: 1 + 0.5 (20 − 2.6)/24.7 = 1 + 8.7/24.7 = 1.352227… m/s.
    /// 50 %: 2 + 0.5 (50 − 38.5)/(65 − 38.5) = 2 + 5.75/26.5 = 2.216981… m/s.
    #[test]
    fn thesis_dry_borders_from_the_printed_table() {
        let (v, pct) = thesis_fragmentation(0.0).unwrap();
        assert_eq!(v, [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
        assert_eq!(pct[0], 0.025);
        let critical = Crossing::find(&v, &pct, 3.0).value().unwrap();
        assert!((critical - (1.0 + 0.2 / 24.7)).abs() < TOL, "{critical}");
        assert!((critical - 1.008097).abs() < 1e-6);
        let twenty = Crossing::find(&v, &pct, 20.0).value().unwrap();
        assert!((twenty - (1.0 + 8.7 / 24.7)).abs() < TOL);
        let fifty = Crossing::find(&v, &pct, 50.0).value().unwrap();
        assert!((fifty - (2.0 + 5.75 / 26.5)).abs() < TOL);
        // The same through the borders of a run set.
        let b = borders(&two_seeds());
        assert_eq!(b[0].thesis_velocity.unwrap().value(), Some(critical));
    }

    /// Thesis 1 % column: "-" up to 2.5 m/s (0 %), 3 m/s 0.05 %, 5.2 m/s 6.475 %:
    /// 3 % at 3 + 2.2 (3 − 0.05)/(6.475 − 0.05) = 3 + 6.49/6.425 = 4.010117… m/s; 20 % never.
    #[test]
    fn thesis_wet_borders_read_dashes_as_zero() {
        let (v, pct) = thesis_fragmentation(1e-2).unwrap();
        assert_eq!(v, [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 5.2]);
        assert_eq!(&pct[..5], &[0.0; 5]);
        let critical = Crossing::find(&v, &pct, 3.0).value().unwrap();
        assert!((critical - (3.0 + 6.49 / 6.425)).abs() < TOL, "{critical}");
        assert_eq!(
            Crossing::find(&v, &pct, 20.0),
            Crossing::NotReached {
                max_percent: 6.475,
                x: 5.2
            }
        );
        assert!(thesis_fragmentation(0.05).is_none());
    }
}
