//! Contact time scales and stable time-step candidates (thesis section 3.3.2.3).
//!
//! Effective quantities are those of the contact mechanics (docs/model.md §1.2): reduced radius
//! R* (wall: R_i), eq-10 modulus E*, reduced mass m* (wall: m_i). Equation numbers are the
//! thesis's. All SI.

use std::f64::consts::PI;

/// Hertz contact time of Marshall & Li (2014), eq 61:
/// t_c = 2.868 (m*² / (E*² R* v))^{1/5} \[s\], for an impact at normal speed `speed` [m/s].
///
/// 2.868 is the exact Hertz value: the duration of an elastic Hertz impact is
/// 2.94 δ_max/v (Johnson 1985, §11.4) with δ_max from [`hertz_max_overlap`], and
/// 2.94 (15/16)^{2/5} = 2.868.
pub fn hertz_contact_time(reduced_mass: f64, modulus: f64, reduced_radius: f64, speed: f64) -> f64 {
    2.868 * (reduced_mass.powi(2) / (modulus.powi(2) * reduced_radius * speed)).powf(0.2)
}

/// Largest overlap of an elastic Hertz impact at normal speed v \[m\]: energy balance
/// ½ m* v² = (8/15) E* √R* δ^{5/2} with eq 4, δ_max = (15 m* v² / (16 E* √R*))^{2/5}.
pub fn hertz_max_overlap(reduced_mass: f64, modulus: f64, reduced_radius: f64, speed: f64) -> f64 {
    (15.0 * reduced_mass * speed * speed / (16.0 * modulus * reduced_radius.sqrt())).powf(0.4)
}

/// Normal stiffness of a Hertz contact at overlap δ, eq 8: S_n = 2 E* √(R* δ) [N/m]
/// (the tangent dF/dδ of eq 4).
pub fn hertz_normal_stiffness(modulus: f64, reduced_radius: f64, overlap: f64) -> f64 {
    2.0 * modulus * (reduced_radius * overlap).sqrt()
}

/// Period of a linear mass–spring oscillator, 2π √(m/k) \[s\]: the physical reading of
/// eq 62 (Crowe 2011), with k a stiffness in N/m.
pub fn oscillator_period(mass: f64, stiffness: f64) -> f64 {
    2.0 * PI * (mass / stiffness).sqrt()
}

/// Eq 62 exactly as printed: 2π √( m / (√(2R) E / (3(1−ν²))) ), evaluated in SI.
///
/// The "stiffness" √(2R) E/(3(1−ν²)) is the Hertz prefactor (4/3) E* √R* of two equal
/// spheres of radius R (E* = E/(2(1−ν²)), R* = R/2), in N/m^{3/2}, not N/m: the printed
/// expression is not a time (its unit is s·m^{1/4}) and its value depends on the unit
/// system. It is kept only to compare with the printed numbers; use
/// [`oscillator_period`] with [`hertz_normal_stiffness`] for a physical period.
pub fn eq62_as_printed(mass: f64, radius: f64, modulus: f64, poisson: f64) -> f64 {
    let prefactor = (2.0 * radius).sqrt() * modulus / (3.0 * (1.0 - poisson * poisson));
    2.0 * PI * (mass / prefactor).sqrt()
}

/// Relaxation time m*/c of the viscous bridge force (eq 55) at its cutoff gap:
/// c = 6πμR*²/H_min with H_min = `min_gap_ratio` · R* (thesis 3.3.2.2: 10⁻³) \[s\].
/// An explicit integrator needs dt well below this where the bridge is in contact.
pub fn viscous_relaxation_time(
    reduced_mass: f64,
    reduced_radius: f64,
    viscosity: f64,
    min_gap_ratio: f64,
) -> f64 {
    let damping = 6.0 * PI * viscosity * reduced_radius.powi(2) / (min_gap_ratio * reduced_radius);
    reduced_mass / damping
}

/// Time scales of one contact, each a candidate bound on a stable, accurate time step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TimeScales {
    /// Hertz contact time, eq 61 \[s\].
    pub hertz_contact_time: f64,
    /// Oscillator period 2π√(m*/S_n) with S_n (eq 8) at the Hertz maximum overlap \[s\].
    pub oscillator_period: f64,
    /// Viscous relaxation time m*/c of eq 55 at H_min (`None` for dry contacts) \[s\].
    pub viscous_relaxation: Option<f64>,
}

impl TimeScales {
    /// Time scales of a Hertz contact of reduced mass, modulus and radius at normal speed
    /// `speed`; `viscous` = Some((μ, H_min/R*)) adds the wet viscous term.
    pub fn of_contact(
        reduced_mass: f64,
        modulus: f64,
        reduced_radius: f64,
        speed: f64,
        viscous: Option<(f64, f64)>,
    ) -> Self {
        let overlap = hertz_max_overlap(reduced_mass, modulus, reduced_radius, speed);
        let stiffness = hertz_normal_stiffness(modulus, reduced_radius, overlap);
        TimeScales {
            hertz_contact_time: hertz_contact_time(reduced_mass, modulus, reduced_radius, speed),
            oscillator_period: oscillator_period(reduced_mass, stiffness),
            viscous_relaxation: viscous.map(|(mu, ratio)| {
                viscous_relaxation_time(reduced_mass, reduced_radius, mu, ratio)
            }),
        }
    }

    /// The smallest time scale: the one that limits the step.
    pub fn limiting(&self) -> f64 {
        let elastic = self.hertz_contact_time.min(self.oscillator_period);
        self.viscous_relaxation.map_or(elastic, |t| elastic.min(t))
    }

    /// Time-step candidate: `fraction` of the limiting time scale (the thesis: 1 %).
    pub fn dt_candidate(&self, fraction: f64) -> f64 {
        fraction * self.limiting()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Integrates an elastic Hertz impact (eq 4) with velocity Verlet and returns its
    /// duration; checks that eq 61's 2.868 is the exact constant, to the discretisation error.
    #[test]
    fn eq61_matches_integrated_hertz_impact() {
        let (m, e, r, v0) = (1.4e-11, 1.6e8, 5.5e-6, 2.0);
        let tc = hertz_contact_time(m, e, r, v0);
        let dt = tc / 20_000.0;
        let force = |d: f64| {
            if d > 0.0 {
                4.0 / 3.0 * e * (r * d).sqrt() * d
            } else {
                0.0
            }
        };
        let (mut x, mut v, mut t, mut dmax) = (0.0f64, v0, 0.0, 0.0f64);
        let mut a = 0.0;
        loop {
            x += v * dt + 0.5 * a * dt * dt;
            let a_new = -force(x) / m;
            v += 0.5 * (a + a_new) * dt;
            a = a_new;
            t += dt;
            dmax = dmax.max(x);
            if x < 0.0 {
                break;
            }
        }
        // Basis: the end of contact is resolved to one step (5e-5 t_c); 2.868 has 4 digits.
        assert_relative_eq!(t, tc, max_relative = 5e-4);
        assert_relative_eq!(dmax, hertz_max_overlap(m, e, r, v0), max_relative = 1e-4);
        // Elastic: the rebound speed equals the impact speed (Verlet is symplectic).
        assert_relative_eq!(-v, v0, max_relative = 1e-4);
    }

    #[test]
    fn eq62_as_printed_equals_period_with_hertz_prefactor_as_stiffness() {
        // For equal spheres, √(2R)E/(3(1−ν²)) = (4/3) E* √R*: check the algebra.
        let (m, r, e, nu): (f64, f64, f64, f64) = (1.4e-11, 11e-6, 3e8, 0.3);
        let e_star = e / (2.0 * (1.0 - nu * nu));
        let k = 4.0 / 3.0 * e_star * (r / 2.0).sqrt();
        assert_relative_eq!(
            eq62_as_printed(m, r, e, nu),
            oscillator_period(m, k),
            max_relative = 1e-12
        );
    }

    #[test]
    fn limiting_scale_is_the_viscous_one_for_wet_small_particles() {
        let m = 2500.0 * 4.0 / 3.0 * PI * (11e-6f64).powi(3) / 2.0;
        let e_star = 3e8 / (2.0 * 0.91);
        let s = TimeScales::of_contact(m, e_star, 5.5e-6, 5.2, Some((0.1, 1e-3)));
        let t_visc = s.viscous_relaxation.unwrap();
        assert_eq!(s.limiting(), t_visc);
        // docs/model.md §3.6: about 0.7 ns for 11 µm particles at the default viscosity.
        assert!((0.5e-9..1.0e-9).contains(&t_visc), "{t_visc}");
    }
}
