//! capdem's counterparts of the thesis's printed numbers, with the project's conventions
//! (docs/model.md §1.2, §3, §6): reduced radius R*, eq-10 modulus E*, reduced mass m*, eq-45 capillary
//! radius for bridges, 16 % of each particle's liquid to a bridge. SI throughout.

use super::data::Materials;
use crate::capillary::closed_form;
use crate::timestep;
use std::f64::consts::PI;

/// Share of a particle's surface liquid that goes into one bridge (thesis 3.3.2.1: 16 %).
pub const BRIDGE_SHARE: f64 = 0.16;
/// The thesis's largest impact velocity, the v_max of eq 61 [m/s].
pub const MAX_IMPACT_SPEED: f64 = 5.2;
/// The thesis's step as a fraction of the time scale (3.3.2.3: "1 %").
pub const DT_FRACTION: f64 = 0.01;

/// A contact: two particles of radius r1, r2 \[m\], or a particle and the wall (`r2 = None`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// Radius of the first particle \[m\].
    pub r1: f64,
    /// Radius of the second particle \[m\]; `None`: the wall.
    pub r2: Option<f64>,
}

impl Pair {
    /// Two particles of radius `r1`, `r2` \[m\].
    pub fn particles(r1: f64, r2: f64) -> Self {
        Pair { r1, r2: Some(r2) }
    }
    /// A particle of radius `r1` \[m\] and the wall.
    pub fn wall(r1: f64) -> Self {
        Pair { r1, r2: None }
    }
    /// Whether the second body is the wall.
    pub fn is_wall(&self) -> bool {
        self.r2.is_none()
    }
    /// R* = r1 r2/(r1 + r2); wall: r1.
    pub fn reduced_radius(&self) -> f64 {
        self.r2.map_or(self.r1, |r2| self.r1 * r2 / (self.r1 + r2))
    }
    /// Eq 45: 2 r1 r2/(r1 + r2); wall: 2 r1.
    pub fn capillary_radius(&self) -> f64 {
        closed_form::capillary_radius(self.r1, self.r2)
    }
    /// The smaller of the two radii (wall: r1) \[m\].
    pub fn smaller_radius(&self) -> f64 {
        self.r2.map_or(self.r1, |r2| self.r1.min(r2))
    }
    /// R_small/R_large for eq 52 (0 for the wall).
    pub fn size_ratio(&self) -> f64 {
        self.r2.map_or(0.0, |r2| self.r1.min(r2) / self.r1.max(r2))
    }
    /// Masses of the two particles \[kg\] (second `None`: the wall).
    pub fn masses(&self, m: &Materials) -> (f64, Option<f64>) {
        (
            sphere_mass(self.r1, m.density),
            self.r2.map(|r| sphere_mass(r, m.density)),
        )
    }
    /// m* = m1 m2/(m1 + m2); wall: m1.
    pub fn reduced_mass(&self, m: &Materials) -> f64 {
        match self.masses(m) {
            (m1, Some(m2)) => m1 * m2 / (m1 + m2),
            (m1, None) => m1,
        }
    }
    /// Eq 10: 1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j.
    pub fn effective_modulus(&self, m: &Materials) -> f64 {
        let (e, nu) = (m.particle_modulus, m.particle_poisson);
        let (e_other, nu_other) = if self.is_wall() {
            (m.wall_modulus, m.wall_poisson)
        } else {
            (e, nu)
        };
        crate::formulas::effective_modulus(e, nu, e_other, nu_other)
    }
    /// Interface energy of the pair: W_p, or √(W_p W_w) for the wall (eq 58).
    pub fn interface_energy(&self, m: &Materials) -> f64 {
        if self.is_wall() {
            (m.particle_energy * m.wall_energy).sqrt()
        } else {
            m.particle_energy
        }
    }
    /// Liquid volume of the bridge: 16 % of each body's surface liquid α_s V_p.
    pub fn bridge_volume(&self, liquid_content: f64) -> f64 {
        let v = |r: f64| BRIDGE_SHARE * liquid_content * sphere_volume(r);
        v(self.r1) + self.r2.map_or(0.0, v)
    }
}

/// Volume of a sphere of radius `r`: (4/3)πr³ \[m³\].
pub fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * PI * r.powi(3)
}

/// Mass of a sphere of radius `r` \[m\] and `density` \[kg/m³\] \[kg\].
pub fn sphere_mass(r: f64, density: f64) -> f64 {
    density * sphere_volume(r)
}

/// Tabor number μ_T = (R W² / (E² D0³))^{1/3} (Tabor 1977; thesis 3.3.1.1; docs/model.md §2.3).
pub fn tabor_number(radius: f64, energy: f64, modulus: f64, d0: f64) -> f64 {
    (radius * energy * energy / (modulus * modulus * d0.powi(3))).cbrt()
}

/// capdem's Tabor number of a pair: R*, eq-58 W, eq-10 E*.
pub fn tabor_of_pair(pair: &Pair, m: &Materials) -> f64 {
    tabor_number(
        pair.reduced_radius(),
        pair.interface_energy(m),
        pair.effective_modulus(m),
        m.d0,
    )
}

/// Formation distance of a pair \[m\], eqs 47–50: the sum of both particles' film
/// thicknesses (wall: the particle's alone).
pub fn formation_distance(pair: &Pair, liquid_content: f64) -> f64 {
    closed_form::formation_distance(pair.r1, liquid_content)
        + pair
            .r2
            .map_or(0.0, |r| closed_form::formation_distance(r, liquid_content))
}

/// Which closed-form rupture law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RuptureLaw {
    /// Willett eq 52 (unequal spheres, wall with ρ = 0), ρ = R_small/R_large.
    WillettUnequal,
    /// Willett eq 53 (equal spheres).
    WillettEqual,
    /// Lian eq 51.
    Lian,
}

/// Rupture distance S_c \[m\] of the pair's bridge (volume [`Pair::bridge_volume`], eq-45
/// radius, effective angle θ of both surfaces).
pub fn rupture_distance(pair: &Pair, liquid_content: f64, law: RuptureLaw, m: &Materials) -> f64 {
    let (r, v, theta) = (
        pair.capillary_radius(),
        pair.bridge_volume(liquid_content),
        m.contact_angle,
    );
    match law {
        RuptureLaw::WillettUnequal => {
            closed_form::willett_rupture_unequal(r, v, theta, pair.size_ratio())
        }
        RuptureLaw::WillettEqual => closed_form::willett_rupture_equal(r, v, theta),
        RuptureLaw::Lian => closed_form::lian_rupture(r, v, theta),
    }
}

/// The thesis's choice of law (docs/model.md §3.5; thesis Appendix A.2/A.3): eq 53 for equal spheres,
/// eq 52 for unequal spheres and the wall.
pub fn thesis_rupture_law(pair: &Pair) -> RuptureLaw {
    match pair.r2 {
        Some(r2) if closed_form::radii_equal(r2, pair.r1) => RuptureLaw::WillettEqual,
        _ => RuptureLaw::WillettUnequal,
    }
}

/// The exact constant-volume rupture distance S_c \[m\] of the pair: the fold of the
/// Young–Laplace family ([`crate::capillary::young_laplace::rupture`], rk8pd at its default
/// tolerance 1e-10), same bridge volume and contact angle as the closed forms. `None` when
/// the solver refuses the bridge (its typed error is then the explanation).
pub fn exact_rupture_distance(pair: &Pair, liquid_content: f64, m: &Materials) -> Option<f64> {
    use crate::capillary::young_laplace::{BridgeSpec, SolverOptions, rupture};
    let spec = BridgeSpec::new(
        pair.r1,
        pair.r2,
        pair.bridge_volume(liquid_content),
        0.0,
        m.contact_angle,
        m.surface_tension,
    );
    rupture(&spec, SolverOptions::default())
        .ok()
        .map(|r| r.distance)
}

/// Normalisation of the printed "Rupture distance / Reff": the eq-45 radius for equal
/// spheres and the wall, "(of smaller particle)" for unequal spheres (Appendix A.3).
pub fn printed_rupture_scale(pair: &Pair) -> f64 {
    match pair.r2 {
        Some(r2) if r2 != pair.r1 => pair.smaller_radius(),
        _ => pair.capillary_radius(),
    }
}

/// Eq 61 contact time \[s\] of the pair at `speed`, capdem conventions.
pub fn contact_time_eq61(pair: &Pair, m: &Materials, speed: f64) -> f64 {
    timestep::hertz_contact_time(
        pair.reduced_mass(m),
        pair.effective_modulus(m),
        pair.reduced_radius(),
        speed,
    )
}

/// Physical eq 62: oscillator period with the Hertz stiffness S_n (eq 8) at the maximum
/// overlap of an impact at `speed` \[s\].
pub fn oscillator_period_eq62(pair: &Pair, m: &Materials, speed: f64) -> f64 {
    timestep::TimeScales::of_contact(
        pair.reduced_mass(m),
        pair.effective_modulus(m),
        pair.reduced_radius(),
        speed,
        None,
    )
    .oscillator_period
}

/// JKR equilibrium contact radius, eq 15 with its cube root (docs/model.md §2.3):
/// a0 = (9πWR*²/(2E*))^{1/3} \[m\].
pub fn jkr_equilibrium_radius(pair: &Pair, m: &Materials) -> f64 {
    crate::formulas::jkr_equilibrium_radius(
        pair.interface_energy(m),
        pair.reduced_radius(),
        pair.effective_modulus(m),
    )
}

/// Dry bond energy, eq 68: E = 0.6 π a0² W \[J\] (magnitude; the thesis prints −).
pub fn dry_bond_energy(pair: &Pair, m: &Materials) -> f64 {
    0.6 * PI * jkr_equilibrium_radius(pair, m).powi(2) * pair.interface_energy(m)
}

/// Capillary force in contact \[N\]: eq 60 with the eq-45 radius (wall: eq 59).
pub fn wet_contact_force(pair: &Pair, m: &Materials) -> f64 {
    closed_form::contact_force(pair.capillary_radius(), m.contact_angle, m.surface_tension)
}

/// The equilibrium overlap δ_eq of eq 69, read as the Hertz overlap at which the elastic
/// repulsion (eq 4) balances the constant capillary attraction in contact (eq 60):
/// (4/3) E* √R* δ^{3/2} = F_cap → δ_eq = (3 F_cap / (4 E* √R*))^{2/3} \[m\].
/// This is the rest overlap of an isolated wet pair, the analogue of the a0 of eq 68.
pub fn wet_equilibrium_overlap(pair: &Pair, m: &Materials) -> f64 {
    let f = wet_contact_force(pair, m);
    (3.0 * f / (4.0 * pair.effective_modulus(m) * pair.reduced_radius().sqrt())).powf(2.0 / 3.0)
}

/// Wet bond energy, eq 69 as printed: E = 2πRγ cos θ δ_eq \[J\] with R of eq 45 and
/// δ_eq of [`wet_equilibrium_overlap`].
pub fn wet_bond_energy(pair: &Pair, m: &Materials) -> f64 {
    wet_contact_force(pair, m) * wet_equilibrium_overlap(pair, m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::data::materials;
    use approx::assert_relative_eq;

    #[test]
    fn wet_overlap_balances_hertz_and_capillary_force() {
        let m = materials();
        let pair = Pair::particles(11e-6, 44e-6);
        let d = wet_equilibrium_overlap(&pair, &m);
        let hertz = 4.0 / 3.0 * pair.effective_modulus(&m) * (pair.reduced_radius() * d).sqrt() * d;
        assert_relative_eq!(hertz, wet_contact_force(&pair, &m), max_relative = 1e-12);
    }

    #[test]
    fn jkr_radius_is_the_zero_force_radius_of_jkr_theory() {
        // JKR (1971): a contact of radius a carries the load P(a) = 4E*a³/(3R*) − √(8πWE*a³);
        // a0 is the radius at which it carries none. Its zero is found here by bisection, with
        // R*, E* and W evaluated by hand from the Table 3:1 values (not through `Pair`), and
        // compared with eq 15 as capdem evaluates it (the cube root of 9πWR*²/(2E*)).
        let m = materials();
        let particle = (1.0 - m.particle_poisson.powi(2)) / m.particle_modulus;
        let wall = (1.0 - m.wall_poisson.powi(2)) / m.wall_modulus;
        let cases = [
            // 20 and 30 µm: R* = 20·30/(20 + 30) µm = 12 µm; two equal solids, E* = 1/(2·…).
            (
                Pair::particles(20e-6, 30e-6),
                12e-6,
                1.0 / (2.0 * particle),
                m.particle_energy,
            ),
            // 11 µm on the wall: R* = 11 µm, E* of both solids (eq 10), W = √(W_p W_w) (eq 58).
            (
                Pair::wall(11e-6),
                11e-6,
                1.0 / (particle + wall),
                (m.particle_energy * m.wall_energy).sqrt(),
            ),
        ];
        for (pair, r, e, w) in cases {
            let load =
                |a: f64| 4.0 * e * a.powi(3) / (3.0 * r) - (8.0 * PI * w * e * a.powi(3)).sqrt();
            // Tensile below a0, compressive above: bracket and bisect to adjacent floats.
            let (mut lo, mut hi) = (1e-3 * r, r);
            assert!(load(lo) < 0.0 && load(hi) > 0.0, "{pair:?}: bracket");
            loop {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if load(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            // Basis: the bisection stops where the sign of P is round-off (P is a difference
            // of two terms with a·P′ = 1.5 × either at a0, so a few ε in a), and eq 15 is one
            // cube root of four products: 1e-12 leaves a wide margin.
            assert_relative_eq!(
                jkr_equilibrium_radius(&pair, &m),
                0.5 * (lo + hi),
                max_relative = 1e-12
            );
        }
    }
}
