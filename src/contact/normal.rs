//! Normal contact sub-models: Hertz with restitution damping, and JKR.

use super::{ContactHistory, Kinematics, NormalModel, NormalState, restitution_damping};
use crate::material::PairMaterial;
use std::f64::consts::PI;

/// Hertz normal force with restitution damping (thesis eqs 4, 6, 8; LIGGGHTS `hertz`):
/// F = (4/3) E* √(R* δ) δ − γ_n·(−v_n), with S_n = 2E*√(R*δ) and
/// γ_n = −2√(5/6) β √(S_n m*). Acts only at δ > 0. The total force is not clipped at
/// zero (LIGGGHTS's default), so a fast unload can end with a small tension.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hertz;

impl NormalModel for Hertz {
    const BEYOND_CONTACT: bool = false;
    const ADHESIVE: bool = false;

    fn normal(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
    ) -> Option<NormalState> {
        if k.overlap <= 0.0 {
            history.attached = false;
            return None;
        }
        history.attached = true;
        let a = (k.reduced_radius * k.overlap).sqrt();
        let elastic = 4.0 / 3.0 * p.e_star * a * k.overlap;
        let stiffness = 2.0 * p.e_star * a;
        let damping = restitution_damping(p.beta, stiffness, k.reduced_mass);
        let force = elastic + damping * k.normal_velocity();
        Some(NormalState {
            force,
            elastic_force: elastic,
            contact_radius: a,
            limit_force: force.abs(),
            stiffness,
            damping,
        })
    }

    fn range(&self, _p: &PairMaterial, _reduced_radius: f64) -> f64 {
        0.0
    }
}

/// The closed-form quantities of a JKR contact (Johnson, Kendall & Roberts 1971; the
/// normalised form of Chokshi et al. 1993, thesis eqs 13–15 with the cube root of eq 15):
///
/// - pull-off force F_c = (3/2) π W R*                         (eq 14)
/// - equilibrium contact radius a0 = (9 π W R*² / (2E*))^{1/3}   (eq 15)
/// - overlap of contact radius a: δ(a) = a²/R* − √(2πWa/E*)
/// - force F(a) = 4E*a³/(3R*) − √(8πWE*a³) = 4F_c[(a/a0)³ − (a/a0)^{3/2}]   (eq 13)
/// - at touching (δ = 0): a = (2/3)^{2/3} a0, F = −(8/9) F_c
/// - critical (displacement-controlled) break: dδ/da = 0 at a_c = a0/6^{2/3}, where
///   δ_c = −(3/4)(π²W²R*/E*²)^{1/3} and F = −(5/9) F_c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JkrGeometry {
    pub reduced_radius: f64,
    pub e_star: f64,
    pub surface_energy: f64,
}

impl JkrGeometry {
    pub fn new(p: &PairMaterial, reduced_radius: f64) -> Self {
        JkrGeometry {
            reduced_radius,
            e_star: p.e_star,
            surface_energy: p.surface_energy,
        }
    }

    /// F_c = (3/2) π W R* [N] (eq 14).
    pub fn pull_off_force(&self) -> f64 {
        1.5 * PI * self.surface_energy * self.reduced_radius
    }

    /// a0 = (9πWR*²/(2E*))^{1/3} [m] (eq 15).
    pub fn equilibrium_radius(&self) -> f64 {
        (9.0 * PI * self.surface_energy * self.reduced_radius.powi(2) / (2.0 * self.e_star)).cbrt()
    }

    /// δ_c = −(3/4)(π²W²R*/E*²)^{1/3} [m] (≤ 0).
    pub fn critical_overlap(&self) -> f64 {
        -0.75
            * (PI * PI * self.surface_energy.powi(2) * self.reduced_radius / self.e_star.powi(2))
                .cbrt()
    }

    /// c = √(2πW/E*) in δ(a) = a²/R* − c√a [m^{1/2}].
    fn adhesion_coefficient(&self) -> f64 {
        (2.0 * PI * self.surface_energy / self.e_star).sqrt()
    }

    /// δ(a) = a²/R* − √(2πWa/E*) [m].
    pub fn overlap(&self, a: f64) -> f64 {
        a * a / self.reduced_radius - self.adhesion_coefficient() * a.sqrt()
    }

    /// F(a) = 4E*a³/(3R*) − √(8πWE*a³) [N], positive repulsive.
    pub fn force(&self, a: f64) -> f64 {
        4.0 * self.e_star * a.powi(3) / (3.0 * self.reduced_radius)
            - (8.0 * PI * self.surface_energy * self.e_star * a.powi(3)).sqrt()
    }

    /// Contact radius at the critical break, a_c = (c R*/4)^{2/3} = a0/6^{2/3} [m].
    pub fn critical_radius(&self) -> f64 {
        (self.adhesion_coefficient() * self.reduced_radius / 4.0).powf(2.0 / 3.0)
    }

    /// x_c = √a_c = (c R*/4)^{1/3} and δ_c = δ(a_c) = x_c⁴/R* − c x_c, from one cube root
    /// (the hot path's form of [`Self::critical_radius`] and [`Self::critical_overlap`]).
    fn critical_root_and_overlap(&self, c: f64) -> (f64, f64) {
        let xc = (c * self.reduced_radius / 4.0).cbrt();
        (xc, xc.powi(4) / self.reduced_radius - c * xc)
    }

    /// Stable-branch contact radius of overlap δ ≥ δ_c: solves x⁴/R* − c x − δ = 0 for
    /// x = √a ≥ √a_c by Newton from the right (the function is convex and increasing
    /// there, so the iteration decreases monotonically); `guess` is a warm start [m].
    pub fn contact_radius(&self, overlap: f64, guess: f64) -> f64 {
        let c = self.adhesion_coefficient();
        self.contact_radius_from(overlap, guess, c, None)
    }

    /// [`Self::contact_radius`] with c given, and x_c when the caller has it. In compression
    /// (δ ≥ 0) with a warm start on the stable branch x_c is not needed (the root lies above
    /// (cR*)^{1/3} > x_c, and slope > 0 ⟺ x > x_c), which saves a cube root per contact.
    fn contact_radius_from(&self, overlap: f64, guess: f64, c: f64, xc: Option<f64>) -> f64 {
        let r = self.reduced_radius;
        let critical = || xc.unwrap_or_else(|| self.critical_root_and_overlap(c).0);
        let g = |x: f64| x.powi(4) / r - c * x - overlap;
        // g is convex and increasing for x > x_c, so a Newton step from any x > x_c lands
        // right of the root, and from there the iteration decreases monotonically.
        let mut x = guess.max(0.0).sqrt();
        if x == 0.0 {
            x = critical() * (1.0 + 1e-6);
            if x == 0.0 {
                // W = 0 (Hertz): the root is (R*δ)^{1/4}.
                return (r * overlap.max(0.0)).sqrt();
            }
        }
        // In tension the root can come within round-off of x_c: keep the iteration above it.
        let floor = if overlap < 0.0 { critical() } else { 0.0 };
        for _ in 0..200 {
            let slope = 4.0 * x.powi(3) / r - c;
            if slope <= 0.0 {
                x = critical() * (1.0 + 1e-6);
                continue;
            }
            let step = g(x) / slope;
            let next = (x - step).max(floor);
            // Quadratic convergence: after a step of 1e-9 x the error is ≈ (g''/2g′)·step²,
            // ≤ 1e-17 x unless x is within 10 % of x_c, i.e. round-off; no confirming step.
            if (x - next).abs() <= 1e-9 * x {
                x = next;
                break;
            }
            x = next;
        }
        x * x
    }
}

/// JKR adhesive elastic normal contact (relations in [`JkrGeometry`]), with the restitution
/// damping of eqs 6–9 on S_n = 2E*a. A contact forms when the surfaces touch (δ ≥ 0), then
/// follows F(a(δ)) in compression and in tension (necking) down to δ_c, where it breaks.
/// The Coulomb and rolling limits use F + 2F_c (Thornton & Yin 1991: sliding starts at
/// |F_t| = μ(F_n + 2F_c)), which stays ≥ 4/9 F_c > 0 on the whole stable branch.
/// With W = 0 it is Hertz. `NET_FORCE_LIMIT` = true is the sensitivity variant
/// [`JkrNetLimit`].
#[derive(Debug, Clone, Copy, Default)]
pub struct JkrWith<const NET_FORCE_LIMIT: bool>;

/// JKR with the Thornton & Yin limits (capdem's dry law).
pub type Jkr = JkrWith<false>;
/// JKR whose Coulomb and rolling limits use the net normal force |F| (the Hertz law's μ|F_n|
/// applied to the adhesive force, as a code that adds cohesion to the normal force before the
/// friction limit would do): near zero around F = 0, so bonds slide and roll far more easily.
/// Only for the dry-strength sensitivity study (the thesis's JKR code is not public).
pub type JkrNetLimit = JkrWith<true>;

impl<const NET_FORCE_LIMIT: bool> NormalModel for JkrWith<NET_FORCE_LIMIT> {
    const BEYOND_CONTACT: bool = true;
    const ADHESIVE: bool = true;

    fn normal(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
    ) -> Option<NormalState> {
        let jkr = JkrGeometry::new(p, k.reduced_radius);
        if !history.attached {
            if k.overlap < 0.0 {
                return None;
            }
            history.attached = true;
        }
        let c = jkr.adhesion_coefficient();
        // δ_c < 0: only a contact in tension can break (and needs x_c).
        let mut xc = None;
        if k.overlap < 0.0 {
            let (x, critical_overlap) = jkr.critical_root_and_overlap(c);
            if k.overlap < critical_overlap {
                history.attached = false;
                history.contact_radius = 0.0;
                return None;
            }
            xc = Some(x);
        }
        let a = jkr.contact_radius_from(k.overlap, history.contact_radius, c, xc);
        history.contact_radius = a;
        let elastic = jkr.force(a);
        let stiffness = 2.0 * p.e_star * a;
        let damping = restitution_damping(p.beta, stiffness, k.reduced_mass);
        let force = elastic + damping * k.normal_velocity();
        Some(NormalState {
            force,
            elastic_force: elastic,
            contact_radius: a,
            limit_force: if NET_FORCE_LIMIT {
                force.abs()
            } else {
                (force + 2.0 * jkr.pull_off_force()).abs()
            },
            stiffness,
            damping,
        })
    }

    fn range(&self, p: &PairMaterial, reduced_radius: f64) -> f64 {
        -JkrGeometry::new(p, reduced_radius).critical_overlap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Interaction, Material};
    use approx::assert_relative_eq;

    fn geometry() -> JkrGeometry {
        let m = Material::table_3_1_particle();
        let p = PairMaterial::new(&m, &m, &Interaction::table_3_1_particle_particle());
        JkrGeometry::new(&p, 10e-6)
    }

    #[test]
    fn normalised_forms_agree() {
        let j = geometry();
        let a0 = j.equilibrium_radius();
        assert!(j.force(a0).abs() < 1e-12 * j.pull_off_force());
        assert_relative_eq!(
            j.overlap(a0),
            a0 * a0 / (3.0 * j.reduced_radius),
            max_relative = 1e-12
        );
        let ac = j.critical_radius();
        assert_relative_eq!(ac, a0 / 6f64.powf(2.0 / 3.0), max_relative = 1e-12);
        assert_relative_eq!(j.overlap(ac), j.critical_overlap(), max_relative = 1e-12);
        let (xc, dc) = j.critical_root_and_overlap(j.adhesion_coefficient());
        assert_relative_eq!(xc * xc, ac, max_relative = 1e-12);
        assert_relative_eq!(dc, j.critical_overlap(), max_relative = 1e-12);
        assert_relative_eq!(
            j.force(ac),
            -5.0 / 9.0 * j.pull_off_force(),
            max_relative = 1e-12
        );
    }

    /// The two limit conventions on one contact in compression, at zero net force and in
    /// tension: Thornton & Yin |F + 2F_c|, the net variant |F|.
    #[test]
    fn friction_limit_conventions() {
        let m = Material::table_3_1_particle();
        let p = PairMaterial::new(&m, &m, &Interaction::table_3_1_particle_particle());
        let j = geometry();
        let fc = j.pull_off_force();
        let a0 = j.equilibrium_radius();
        for &u in &[2.0, 1.0, 0.5] {
            let k = Kinematics {
                normal: crate::state::Vec3::z(),
                overlap: j.overlap(u * a0),
                relative_velocity: crate::state::Vec3::zeros(),
                relative_angular_velocity: crate::state::Vec3::zeros(),
                reduced_radius: j.reduced_radius,
                reduced_mass: 1e-12,
                radius_i: 2.0 * j.reduced_radius,
                radius_j: Some(2.0 * j.reduced_radius),
                dt: 0.0,
            };
            let mut h = ContactHistory {
                attached: true,
                ..ContactHistory::default()
            };
            let thornton = JkrWith::<false>.normal(&k, &p, &mut h.clone()).unwrap();
            let net = JkrWith::<true>.normal(&k, &p, &mut h).unwrap();
            assert_eq!(thornton.force, net.force);
            assert_relative_eq!(thornton.limit_force, (net.force + 2.0 * fc).abs());
            assert_relative_eq!(net.limit_force, net.force.abs());
        }
    }

    #[test]
    fn contact_radius_inverts_overlap() {
        let j = geometry();
        let a0 = j.equilibrium_radius();
        for &u in &[0.31, 0.5, 0.76, 1.0, 2.0, 5.0] {
            let a = u * a0;
            let d = j.overlap(a);
            assert_relative_eq!(j.contact_radius(d, 0.0), a, max_relative = 1e-10);
            assert_relative_eq!(j.contact_radius(d, 3.0 * a), a, max_relative = 1e-10);
        }
    }
}
