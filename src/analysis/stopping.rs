//! When an impact run is over (thesis 3.4: "run until capture ratio and damage ratio reach
//! asymptotic values").
//!
//! The rule, checked at every sample of the observables:
//! 1. at least `min_time` \[s\] of simulated time has passed (the agglomerate must have
//!    reached the wall and rebounded or settled), and
//! 2. over the trailing `window` \[s\], the capture ratio and the damage ratio each moved by
//!    at most `ratio_tolerance` (absolute), and
//! 3. the kinetic energy is below `kinetic_fraction` of the initial kinetic energy
//!    (what still moves is drifting fragments, not a collision in progress) *or* it changed
//!    by less than that fraction of the initial energy over the window (free flight of
//!    fragments that will never come back: no gravity, no drag), and
//! 4. over the same window the fragmented share of the particles (DBSCAN, Table 4:1's
//!    measure) moved by at most `fragment_tolerance`: fragments that broke off have drifted
//!    the neighbour radius away and are counted, rather than stopping while they still
//!    separate (paper/model_form/README.md, "stopping rule", has the data behind it).
//!
//! Or: the time cap `max_time` is reached, which is reported as such and never silently
//! taken for convergence.

use serde::{Deserialize, Serialize};

/// The stopping rule's parameters (the module doc gives the rule).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StoppingRule {
    /// Simulated time before the plateau test applies \[s\].
    pub min_time: f64,
    /// Trailing window over which observables must not move \[s\].
    pub window: f64,
    /// Largest absolute change of capture and damage ratio allowed over the window.
    pub ratio_tolerance: f64,
    /// Kinetic-energy threshold and drift allowance, as a fraction of the initial one.
    pub kinetic_fraction: f64,
    /// Largest change of the fragmented share of the particles over the window.
    pub fragment_tolerance: f64,
    /// Hard cap on simulated time \[s\].
    pub max_time: f64,
}

/// One sample of the observables the rule watches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Simulated time \[s\].
    pub time: f64,
    /// Capture ratio (eq 65).
    pub capture_ratio: f64,
    /// Damage ratio (eq 63).
    pub damage_ratio: f64,
    /// Σ½mv² of the particles \[J\].
    pub kinetic_energy: f64,
    /// Fragmented particles (DBSCAN) over all particles.
    pub fragmented_fraction: f64,
}

/// One test of the rule at the last sample: the measured value against its limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criterion {
    /// `min_time`, `capture_ratio`, `damage_ratio`, `kinetic_energy` or `fragmented`.
    pub name: String,
    /// Elapsed time \[s\] (`min_time`), the spread over the window (ratios, `fragmented`), or
    /// the smaller of the last kinetic energy and its spread \[J\] (`kinetic_energy`, against
    /// `kinetic_fraction` of the incident energy).
    pub value: f64,
    /// The limit the value must not exceed (`min_time`: must reach).
    pub limit: f64,
    /// Whether the criterion holds.
    pub met: bool,
}

/// How the rule judged the last sample, and why: what summary.json reports as `stopping`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// The rule's decision.
    pub verdict: Verdict,
    /// Every criterion (empty before the first window has passed).
    pub criteria: Vec<Criterion>,
}

impl Assessment {
    /// Names of the criteria not met (at a time cap: what was still moving).
    pub fn unmet(&self) -> Vec<&str> {
        self.criteria
            .iter()
            .filter(|c| !c.met)
            .map(|c| c.name.as_str())
            .collect()
    }
}

/// What the rule decides at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Verdict {
    /// Not yet at the plateau: run on.
    Continue,
    /// The observables have reached their plateau.
    Converged,
    /// `max_time` reached before the plateau.
    TimeCap,
}

impl StoppingRule {
    /// Judges the run from its samples so far (in time order). `initial_kinetic_energy` is
    /// that of the rigid approach \[J\].
    pub fn verdict(&self, samples: &[Sample], initial_kinetic_energy: f64) -> Verdict {
        self.assess(samples, initial_kinetic_energy).verdict
    }

    /// [`Self::verdict`] with every criterion's value and limit.
    pub fn assess(&self, samples: &[Sample], initial_kinetic_energy: f64) -> Assessment {
        let Some(last) = samples.last() else {
            return Assessment {
                verdict: Verdict::Continue,
                criteria: Vec::new(),
            };
        };
        let mut criteria = Vec::new();
        if last.time - samples[0].time >= self.window {
            criteria.push(Criterion {
                name: "min_time".into(),
                value: last.time,
                limit: self.min_time,
                met: last.time >= self.min_time,
            });
            let start = last.time - self.window;
            let recent: Vec<&Sample> = samples.iter().filter(|s| s.time >= start).collect();
            let spread = |f: fn(&Sample) -> f64| {
                let (lo, hi) = recent
                    .iter()
                    .map(|s| f(s))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                        (lo.min(x), hi.max(x))
                    });
                hi - lo
            };
            let mut test = |name: &str, value: f64, limit: f64| {
                criteria.push(Criterion {
                    name: name.into(),
                    value,
                    limit,
                    met: value <= limit,
                })
            };
            let e0 = initial_kinetic_energy;
            test(
                "capture_ratio",
                spread(|s| s.capture_ratio),
                self.ratio_tolerance,
            );
            test(
                "damage_ratio",
                spread(|s| s.damage_ratio),
                self.ratio_tolerance,
            );
            // Below the threshold, or drifting by less than it (the same comparison in J).
            let energy = last.kinetic_energy.min(spread(|s| s.kinetic_energy));
            test("kinetic_energy", energy, self.kinetic_fraction * e0);
            test(
                "fragmented",
                spread(|s| s.fragmented_fraction),
                self.fragment_tolerance,
            );
        }
        let verdict = if !criteria.is_empty() && criteria.iter().all(|c| c.met) {
            Verdict::Converged
        } else if last.time >= self.max_time {
            Verdict::TimeCap
        } else {
            Verdict::Continue
        };
        Assessment { verdict, criteria }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RULE: StoppingRule = StoppingRule {
        min_time: 10e-6,
        window: 5e-6,
        ratio_tolerance: 1e-3,
        kinetic_fraction: 0.01,
        fragment_tolerance: 2e-3,
        max_time: 100e-6,
    };

    fn series(f: impl Fn(f64) -> (f64, f64, f64), until: f64) -> Vec<Sample> {
        series_with_fragments(|t| (f(t), 0.0), until)
    }

    fn series_with_fragments(f: impl Fn(f64) -> ((f64, f64, f64), f64), until: f64) -> Vec<Sample> {
        (0..=(until / 1e-7).round() as usize)
            .map(|k| {
                let t = k as f64 * 1e-7;
                let ((c, d, e), fragmented) = f(t);
                Sample {
                    time: t,
                    capture_ratio: c,
                    damage_ratio: d,
                    kinetic_energy: e,
                    fragmented_fraction: fragmented,
                }
            })
            .collect()
    }

    #[test]
    fn waits_for_min_time_even_when_flat() {
        let s = series(|_| (0.0, 0.0, 0.0), 8e-6);
        assert_eq!(RULE.verdict(&s, 1.0), Verdict::Continue);
    }

    #[test]
    fn converges_once_ratios_and_energy_plateau() {
        // Exponential approach: changes over 5 µs drop below 1e-3 after t ≈ 36 µs.
        let f = |t: f64| {
            let x = 1.0 - (-t / 5e-6).exp();
            (0.3 * x, 0.5 * x, 0.005)
        };
        assert_eq!(RULE.verdict(&series(f, 20e-6), 1.0), Verdict::Continue);
        assert_eq!(RULE.verdict(&series(f, 45e-6), 1.0), Verdict::Converged);
    }

    #[test]
    fn moving_energy_blocks_convergence_and_the_cap_is_reported() {
        // Ratios flat but kinetic energy oscillating at 50 % of the initial: a collision is on.
        let f = |t: f64| (0.1, 0.2, 0.5 + 0.4 * (t / 1e-6).sin());
        assert_eq!(RULE.verdict(&series(f, 50e-6), 1.0), Verdict::Continue);
        assert_eq!(RULE.verdict(&series(f, 101e-6), 1.0), Verdict::TimeCap);
    }

    #[test]
    fn fragments_in_free_flight_count_as_settled() {
        // Energy stays at 30 % (fragments flying off, constant), ratios flat.
        let f = |_t: f64| (0.05, 0.4, 0.3);
        assert_eq!(RULE.verdict(&series(f, 20e-6), 1.0), Verdict::Converged);
    }

    #[test]
    fn rising_fragment_count_blocks_convergence() {
        // Ratios and energy flat from the start, but fragments still separating: the share
        // rises by 1e-3 per µs (4 particles of 4000), 5e-3 over the window, until t = 30 µs.
        let f = |t: f64| ((0.1, 0.2, 0.001), 1e-3 * (t.min(30e-6) / 1e-6));
        assert_eq!(
            RULE.verdict(&series_with_fragments(f, 20e-6), 1.0),
            Verdict::Continue
        );
        let a = RULE.assess(&series_with_fragments(f, 20e-6), 1.0);
        assert_eq!(a.unmet(), vec!["fragmented"]);
        let spread = a
            .criteria
            .iter()
            .find(|c| c.name == "fragmented")
            .unwrap()
            .value;
        assert!((spread - 5e-3).abs() < 1e-12, "{spread}");
        // Flat after 30 µs: the window's rise drops to the tolerance 2e-3 once the window
        // starts after 28 µs, i.e. at t = 33 µs.
        assert_eq!(
            RULE.verdict(&series_with_fragments(f, 32.5e-6), 1.0),
            Verdict::Continue
        );
        assert_eq!(
            RULE.verdict(&series_with_fragments(f, 33.5e-6), 1.0),
            Verdict::Converged
        );
    }

    #[test]
    fn the_assessment_names_what_was_still_moving_at_the_cap() {
        let f = |t: f64| ((0.1, 0.2 + 0.01 * (t / 1e-6).sin(), 0.001), 0.0);
        let a = RULE.assess(&series_with_fragments(f, 101e-6), 1.0);
        assert_eq!(a.verdict, Verdict::TimeCap);
        assert_eq!(a.unmet(), vec!["damage_ratio"]);
        assert_eq!(
            a.criteria
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>(),
            [
                "min_time",
                "capture_ratio",
                "damage_ratio",
                "kinetic_energy",
                "fragmented"
            ]
        );
    }
}
