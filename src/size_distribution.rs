//! Particle size distribution of the polydisperse agglomerate (thesis 3.1, Table 3:3).
//!
//! Radius classes, each uniform in radius (thesis 3.1, "Particle size distribution"), weighted
//! by mass share. The number fraction of a class follows from its mass share divided by the mean
//! particle mass of the class, ∝ ⟨r³⟩ = (b⁴ − a⁴)/(4(b − a)) for r uniform on [a, b].

use crate::error::{InputError, check};
use std::f64::consts::PI;

/// One radius class: radii uniform on [r_min, r_max] \[m\], carrying `mass_share` of the mass.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SizeClass {
    /// Smallest radius \[m\].
    pub r_min: f64,
    /// Largest radius \[m\].
    pub r_max: f64,
    /// Share of the total mass (normalised over the classes).
    pub mass_share: f64,
}

impl SizeClass {
    /// ⟨r^k⟩ of a radius uniform on [r_min, r_max] [m^k].
    pub fn radius_moment(&self, k: i32) -> f64 {
        let (a, b) = (self.r_min, self.r_max);
        if b == a {
            return a.powi(k);
        }
        (b.powi(k + 1) - a.powi(k + 1)) / (f64::from(k + 1) * (b - a))
    }

    /// Fraction of the class's particles with radius above `r` (uniform in radius).
    pub fn fraction_above(&self, r: f64) -> f64 {
        if self.r_max == self.r_min {
            return if self.r_min > r { 1.0 } else { 0.0 };
        }
        ((self.r_max - r) / (self.r_max - self.r_min)).clamp(0.0, 1.0)
    }
}

/// A mass-weighted mixture of radius classes.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SizeDistribution {
    classes: Vec<SizeClass>,
}

impl SizeDistribution {
    /// Builds a distribution; mass shares are normalised to sum to one.
    /// Errors name the offending class field.
    pub fn new(classes: Vec<SizeClass>) -> Result<Self, InputError> {
        if classes.is_empty() {
            return Err(InputError::Malformed {
                field: "size_distribution.classes".into(),
                message: "at least one radius class is needed".into(),
            });
        }
        for (i, c) in classes.iter().enumerate() {
            check(
                &format!("size_distribution.classes[{i}].r_min"),
                c.r_min,
                "(0, ∞) m",
                |r| r > 0.0,
            )?;
            check(
                &format!("size_distribution.classes[{i}].r_max"),
                c.r_max,
                &format!("[r_min = {}, ∞) m", c.r_min),
                |r| r >= c.r_min,
            )?;
            check(
                &format!("size_distribution.classes[{i}].mass_share"),
                c.mass_share,
                "(0, ∞)",
                |w| w > 0.0,
            )?;
        }
        let total: f64 = classes.iter().map(|c| c.mass_share).sum();
        let classes = classes
            .into_iter()
            .map(|c| SizeClass {
                mass_share: c.mass_share / total,
                ..c
            })
            .collect();
        Ok(SizeDistribution { classes })
    }

    /// Thesis Table 3:3: 11–16.5, 16.5–22, 22–33, 33–38.5, 38.5–44 µm with mass shares
    /// 24 / 24 / 26 / 13 / 13 %.
    pub fn thesis_table_3_3() -> Self {
        let bounds = [11.0, 16.5, 22.0, 33.0, 38.5, 44.0];
        let shares = [0.24, 0.24, 0.26, 0.13, 0.13];
        let classes = shares
            .iter()
            .enumerate()
            .map(|(i, &w)| SizeClass {
                r_min: bounds[i] * 1e-6,
                r_max: bounds[i + 1] * 1e-6,
                mass_share: w,
            })
            .collect();
        Self::new(classes).expect("Table 3:3 is valid")
    }

    /// The classes, in order.
    pub fn classes(&self) -> &[SizeClass] {
        &self.classes
    }

    /// Number fraction of each class (sums to one).
    pub fn number_fractions(&self) -> Vec<f64> {
        let raw: Vec<f64> = self
            .classes
            .iter()
            .map(|c| c.mass_share / c.radius_moment(3))
            .collect();
        let total: f64 = raw.iter().sum();
        raw.into_iter().map(|x| x / total).collect()
    }

    /// Expected number share of particles with radius above `r`.
    pub fn number_fraction_above(&self, r: f64) -> f64 {
        self.number_fractions()
            .iter()
            .zip(&self.classes)
            .map(|(f, c)| f * c.fraction_above(r))
            .sum()
    }

    /// Expected (real-valued) number of particles per class for `n` particles.
    pub fn expected_counts(&self, n: usize) -> Vec<f64> {
        self.number_fractions()
            .into_iter()
            .map(|f| f * n as f64)
            .collect()
    }

    /// Integer particle counts per class summing to `n`: largest-remainder rounding of
    /// [`Self::expected_counts`] (ties to the smaller class index).
    pub fn particle_counts(&self, n: usize) -> Vec<usize> {
        let expected = self.expected_counts(n);
        let mut counts: Vec<usize> = expected.iter().map(|x| x.floor() as usize).collect();
        let mut left = n - counts.iter().sum::<usize>();
        let mut order: Vec<usize> = (0..counts.len()).collect();
        order.sort_by(|&i, &j| {
            let (fi, fj) = (
                expected[i] - expected[i].floor(),
                expected[j] - expected[j].floor(),
            );
            fj.partial_cmp(&fi).unwrap().then(i.cmp(&j))
        });
        for &i in order.iter().cycle() {
            if left == 0 {
                break;
            }
            counts[i] += 1;
            left -= 1;
        }
        counts
    }

    /// Expected total mass of particles with the given class counts \[kg\], radii uniform in
    /// each class, and its standard deviation over random draws of the radii \[kg\].
    pub fn mass_of_counts(&self, counts: &[usize], density: f64) -> (f64, f64) {
        let volume = 4.0 / 3.0 * PI;
        let (mut mean, mut var) = (0.0, 0.0);
        for (c, &n) in self.classes.iter().zip(counts) {
            let (m3, m6) = (c.radius_moment(3), c.radius_moment(6));
            mean += n as f64 * density * volume * m3;
            var += n as f64 * (density * volume).powi(2) * (m6 - m3 * m3);
        }
        (mean, var.sqrt())
    }

    /// Seeded sample of `n` radii \[m\]: [`Self::particle_counts`] per class, each radius
    /// uniform in its class; ordered by class. The same seed gives the same radii.
    pub fn sample_radii(&self, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64(seed);
        let mut radii = Vec::with_capacity(n);
        for (c, count) in self.classes.iter().zip(self.particle_counts(n)) {
            for _ in 0..count {
                radii.push(c.r_min + (c.r_max - c.r_min) * rng.next_f64());
            }
        }
        radii
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small, well-mixed seeded generator, enough for
/// drawing radii; not for cryptography.
#[derive(Debug, Clone)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn counts_sum_to_n_and_reproduce_mass_shares() {
        let d = SizeDistribution::thesis_table_3_3();
        let expected = d.expected_counts(4000);
        let mass: Vec<f64> = d
            .classes()
            .iter()
            .zip(&expected)
            .map(|(c, n)| n * c.radius_moment(3))
            .collect();
        let total: f64 = mass.iter().sum();
        for (m, c) in mass.iter().zip(d.classes()) {
            assert_relative_eq!(m / total, c.mass_share, max_relative = 1e-12);
        }
        assert_eq!(d.particle_counts(4000).iter().sum::<usize>(), 4000);
        assert_eq!(d.particle_counts(7).iter().sum::<usize>(), 7);
    }

    #[test]
    fn sampled_radii_stay_in_class_and_sample_mean_matches_moment() {
        let d = SizeDistribution::thesis_table_3_3();
        let radii = d.sample_radii(4000, 42);
        assert_eq!(radii, d.sample_radii(4000, 42));
        assert_ne!(radii, d.sample_radii(4000, 43));
        let counts = d.particle_counts(4000);
        let first: &[f64] = &radii[..counts[0]];
        assert!(first.iter().all(|&r| (11e-6..16.5e-6).contains(&r)));
        let mean = first.iter().sum::<f64>() / first.len() as f64;
        // Basis: standard error of a uniform mean, (5.5 µm/√12)/√2565 ≈ 0.03 µm; allow 4σ.
        assert!(
            (mean - 13.75e-6).abs() < 4.0 * 5.5e-6 / 12f64.sqrt() / (first.len() as f64).sqrt()
        );
    }

    #[test]
    fn share_above_a_radius_counts_the_uniform_part_of_a_class() {
        let d = SizeDistribution::thesis_table_3_3();
        assert_eq!(d.number_fraction_above(44e-6), 0.0);
        assert_relative_eq!(d.number_fraction_above(11e-6), 1.0, max_relative = 1e-12);
        let c = d.classes()[3]; // 33-38.5 µm
        assert_relative_eq!(c.fraction_above(35e-6), 3.5 / 5.5, max_relative = 1e-12);
    }

    #[test]
    fn bad_class_is_refused_with_its_field() {
        let err = SizeDistribution::new(vec![SizeClass {
            r_min: 2e-6,
            r_max: 1e-6,
            mass_share: 1.0,
        }])
        .unwrap_err();
        assert!(err.to_string().contains("classes[0].r_max"), "{err}");
    }
}
