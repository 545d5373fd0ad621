//! Normal contact sub-models: Hertz with restitution damping, and JKR.

use super::{
    ContactHistory, Conventions, FrictionLimit, JkrBreak, Kinematics, NormalModel, NormalState,
    SubModel, restitution_damping,
};
use crate::material::PairMaterial;
use std::f64::consts::PI;

/// Hertz normal force with restitution damping (thesis eqs 4, 6, 8; LIGGGHTS `hertz`):
/// F = (4/3) E* √(R* δ) δ − γ_n·(−v_n), with S_n = 2E*√(R*δ) and
/// γ_n = −2√(5/6) β √(S_n m*). Acts only at δ > 0. The total force is not clipped at
/// zero (LIGGGHTS's default), so a fast unload can end with a small tension.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hertz;

impl SubModel for Hertz {
    const CONVENTIONS: &'static [&'static str] = &[];
    fn from_conventions(_c: &Conventions) -> Self {
        Hertz
    }
}

impl NormalModel for Hertz {
    const BEYOND_CONTACT: bool = false;
    const ADHESIVE: bool = false;

    #[inline(always)]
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
            tension: false,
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
    /// Reduced radius R* \[m\] (wall: R_i).
    pub reduced_radius: f64,
    /// Effective modulus E* (eq 10) \[Pa\].
    pub e_star: f64,
    /// Work of adhesion W of the pair (eq 58) [J/m²].
    pub surface_energy: f64,
}

impl JkrGeometry {
    /// The JKR relations of a pair of material `p` and reduced radius R* \[m\].
    pub fn new(p: &PairMaterial, reduced_radius: f64) -> Self {
        JkrGeometry {
            reduced_radius,
            e_star: p.e_star,
            surface_energy: p.surface_energy,
        }
    }

    /// F_c = (3/2) π W R* \[N\] (eq 14).
    pub fn pull_off_force(&self) -> f64 {
        crate::formulas::jkr_pull_off_force(self.surface_energy, self.reduced_radius)
    }

    /// a0 = (9πWR*²/(2E*))^{1/3} \[m\] (eq 15).
    pub fn equilibrium_radius(&self) -> f64 {
        crate::formulas::jkr_equilibrium_radius(
            self.surface_energy,
            self.reduced_radius,
            self.e_star,
        )
    }

    /// δ_c = −(3/4)(π²W²R*/E*²)^{1/3} \[m\] (≤ 0).
    pub fn critical_overlap(&self) -> f64 {
        -0.75
            * (PI * PI * self.surface_energy.powi(2) * self.reduced_radius / self.e_star.powi(2))
                .cbrt()
    }

    /// c = √(2πW/E*) in δ(a) = a²/R* − c√a [m^{1/2}].
    fn adhesion_coefficient(&self) -> f64 {
        (2.0 * PI * self.surface_energy / self.e_star).sqrt()
    }

    /// δ(a) = a²/R* − √(2πWa/E*) \[m\].
    pub fn overlap(&self, a: f64) -> f64 {
        a * a / self.reduced_radius - self.adhesion_coefficient() * a.sqrt()
    }

    /// F(a) = 4E*a³/(3R*) − √(8πWE*a³) \[N\], positive repulsive.
    pub fn force(&self, a: f64) -> f64 {
        4.0 * self.e_star * a.powi(3) / (3.0 * self.reduced_radius)
            - (8.0 * PI * self.surface_energy * self.e_star * a.powi(3)).sqrt()
    }

    /// Contact radius at the critical break, a_c = (c R*/4)^{2/3} = a0/6^{2/3} \[m\].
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
    /// there, so the iteration decreases monotonically); `guess` is a warm start \[m\].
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
/// follows F(a(δ)) in compression and in tension (necking, δ < 0) down to its break point.
/// With W = 0 it is Hertz. Its options (one [`Conventions`] each, read at run time):
///
/// - `friction_limit`, the normal force F_lim behind the Coulomb and rolling limits
///   ([`FrictionLimit`]): |F + 2F_c| (Thornton & Yin 1991: sliding starts at
///   |F_t| = μ(F_n + 2F_c); ≥ F_c > 0 at rest on the whole branch, where F ≥ −F_c), the net
///   |F|, the Hertz part (4/3)E*√(R*δ)δ of the overlap (0 in tension), or |F_el + 2F_c|
///   without the dashpot (LAMMPS granular `jkr`, whose `F_pulloff` enters the tangential
///   limit of the elastic force);
/// - `dashpot_in_tension`: whether the eqs 6–9 damping acts while necking (δ < 0); off, the
///   force in tension is the elastic F(a) exactly;
/// - `jkr_break`, where the contact breaks ([`JkrBreak`]): JKR's critical overlap δ_c (eq 13
///   with dδ/da = 0, a_c = a0/6^{2/3}, F = −(5/9)F_c), zero overlap, or the overlap of
///   maximum tension, δ(a0/4^{1/3}) where F = −F_c (LAMMPS granular `jkr`, which breaks the
///   bond at the pull-off force).
///
/// Whether the tangential spring and the rolling torque act in tension is theirs to know
/// ([`NormalState::tension`], [`crate::contact::Mindlin`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Jkr {
    /// The normal force of the Coulomb and rolling limits (`friction_limit`).
    pub friction_limit: FrictionLimit,
    /// Whether the dashpot acts at δ < 0 (`dashpot_in_tension`).
    pub dashpot_in_tension: bool,
    /// Where an attached contact breaks (`jkr_break`).
    pub jkr_break: JkrBreak,
}

impl Default for Jkr {
    fn default() -> Self {
        Jkr::from_conventions(&Conventions::THESIS)
    }
}

impl JkrGeometry {
    /// Contact radius of maximum tension, a = a0/4^{1/3}, where F(a) = −F_c (dF/da = 0) \[m\].
    pub fn max_tension_radius(&self) -> f64 {
        self.equilibrium_radius() / 4f64.cbrt()
    }

    /// Overlap of maximum tension δ(a0/4^{1/3}) = (a0²/R*)(4^{-2/3} − (2/3)4^{-1/6})
    /// ≈ −0.132 a0²/R* \[m\], between δ_c ≈ −0.275 a0²/R* and 0.
    pub fn max_tension_overlap(&self) -> f64 {
        self.overlap(self.max_tension_radius())
    }
}

impl Jkr {
    /// The overlap below which an attached contact breaks (≤ 0) \[m\].
    pub fn break_overlap(&self, jkr: &JkrGeometry) -> f64 {
        match self.jkr_break {
            JkrBreak::CriticalOverlap => jkr.critical_overlap(),
            JkrBreak::ZeroOverlap => 0.0,
            JkrBreak::MaxTension => jkr.max_tension_overlap(),
        }
    }
}

impl SubModel for Jkr {
    const CONVENTIONS: &'static [&'static str] =
        &["friction_limit", "dashpot_in_tension", "jkr_break"];

    fn from_conventions(c: &Conventions) -> Self {
        Jkr {
            friction_limit: c.friction_limit,
            dashpot_in_tension: c.dashpot_in_tension,
            jkr_break: c.jkr_break,
        }
    }
}

impl NormalModel for Jkr {
    const BEYOND_CONTACT: bool = true;
    const ADHESIVE: bool = true;

    #[inline(always)]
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
        let c = p.jkr_adhesion; // = jkr.adhesion_coefficient(), once per material pair
        // Every break point is ≤ 0: only a contact in tension can break (and needs x_c).
        let tension = k.overlap < 0.0;
        let mut xc = None;
        if tension {
            let (x, critical_overlap) = jkr.critical_root_and_overlap(c);
            let break_overlap = match self.jkr_break {
                JkrBreak::CriticalOverlap => critical_overlap,
                JkrBreak::ZeroOverlap => 0.0,
                JkrBreak::MaxTension => jkr.max_tension_overlap(),
            };
            if k.overlap < break_overlap {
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
        let damping = if tension && !self.dashpot_in_tension {
            0.0
        } else {
            restitution_damping(p.beta, stiffness, k.reduced_mass)
        };
        let force = elastic + damping * k.normal_velocity();
        let limit_force = match self.friction_limit {
            FrictionLimit::TotalPlusPullOff => (force + 2.0 * jkr.pull_off_force()).abs(),
            FrictionLimit::Net => force.abs(),
            FrictionLimit::ElasticHertz => {
                if tension {
                    0.0
                } else {
                    4.0 / 3.0 * p.e_star * (k.reduced_radius * k.overlap).sqrt() * k.overlap
                }
            }
            FrictionLimit::ElasticPlusPullOff => (elastic + 2.0 * jkr.pull_off_force()).abs(),
        };
        Some(NormalState {
            force,
            elastic_force: elastic,
            contact_radius: a,
            limit_force,
            stiffness,
            damping,
            tension,
        })
    }

    fn range(&self, p: &PairMaterial, reduced_radius: f64) -> f64 {
        -self.break_overlap(&JkrGeometry::new(p, reduced_radius))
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

    /// The pair loop's c (precomputed per material pair) is JKR's c, bit for bit, and the
    /// bridge's cos θ is cos of the pair's contact angle.
    #[test]
    fn precomputed_pair_constants_are_their_formulas() {
        let p = pair_material();
        let c = geometry().adhesion_coefficient();
        assert_eq!(p.jkr_adhesion.to_bits(), c.to_bits());
        assert_eq!(
            p.cos_contact_angle.to_bits(),
            p.contact_angle.cos().to_bits()
        );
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

    fn pair_material() -> PairMaterial {
        let m = Material::table_3_1_particle();
        PairMaterial::new(&m, &m, &Interaction::table_3_1_particle_particle())
    }

    /// One pair of the geometry's R* at `overlap`, approaching at `v_n`.
    fn kinematics(j: &JkrGeometry, overlap: f64, v_n: f64) -> Kinematics {
        Kinematics {
            normal: crate::state::Vec3::z(),
            overlap,
            relative_velocity: v_n * crate::state::Vec3::z(),
            relative_angular_velocity: crate::state::Vec3::zeros(),
            reduced_radius: j.reduced_radius,
            reduced_mass: 1e-12,
            radius_i: 2.0 * j.reduced_radius,
            radius_j: Some(2.0 * j.reduced_radius),
            dt: 0.0,
        }
    }

    fn attached() -> ContactHistory {
        ContactHistory {
            attached: true,
            ..ContactHistory::default()
        }
    }

    fn jkr(conventions: Conventions) -> Jkr {
        Jkr::from_conventions(&conventions)
    }

    fn with_limit(friction_limit: FrictionLimit) -> Jkr {
        jkr(Conventions {
            friction_limit,
            ..Conventions::THESIS
        })
    }

    fn with_break(jkr_break: JkrBreak) -> Jkr {
        jkr(Conventions {
            jkr_break,
            ..Conventions::THESIS
        })
    }

    /// Every limit basis on one contact in compression (a = 2a0), at zero elastic force (a0)
    /// and in tension (a = a0/2, δ < 0), moving (so the dashpot acts) and at rest:
    /// Thornton & Yin |F + 2F_c|, the net |F|, the Hertz part (4/3)E*√(R*δ)δ (0 in tension)
    /// and |F_el + 2F_c|. The force itself does not depend on the basis.
    #[test]
    fn friction_limit_conventions() {
        let p = pair_material();
        let j = geometry();
        let fc = j.pull_off_force();
        let a0 = j.equilibrium_radius();
        for &u in &[2.0, 1.0, 0.5] {
            for &v_n in &[0.0, 0.3] {
                let delta = j.overlap(u * a0);
                let k = kinematics(&j, delta, v_n);
                let state = |limit| with_limit(limit).normal(&k, &p, &mut attached()).unwrap();
                let thornton = state(FrictionLimit::TotalPlusPullOff);
                let net = state(FrictionLimit::Net);
                let hertz = state(FrictionLimit::ElasticHertz);
                let elastic = state(FrictionLimit::ElasticPlusPullOff);
                assert_eq!(thornton.force, net.force);
                assert_eq!(thornton.force, hertz.force);
                assert_eq!(thornton.force, elastic.force);
                assert_eq!(thornton.tension, delta < 0.0);
                let f = net.force;
                if v_n == 0.0 {
                    assert_eq!(f, net.elastic_force);
                } else {
                    assert!((f - net.elastic_force).abs() > 1e-6 * fc, "dashpot acts");
                }
                assert_relative_eq!(thornton.limit_force, (f + 2.0 * fc).abs());
                assert_relative_eq!(net.limit_force, f.abs());
                let hertz_part = if delta > 0.0 {
                    4.0 / 3.0 * p.e_star * (j.reduced_radius * delta).sqrt() * delta
                } else {
                    0.0
                };
                assert_relative_eq!(hertz.limit_force, hertz_part, max_relative = 1e-12);
                assert_relative_eq!(
                    elastic.limit_force,
                    (j.force(u * a0) + 2.0 * fc).abs(),
                    max_relative = 1e-9
                );
                if u == 1.0 && v_n == 0.0 {
                    // Zero net force: the net limit vanishes, Thornton & Yin's is 2F_c.
                    assert!(net.limit_force < 1e-9 * fc);
                    assert_relative_eq!(thornton.limit_force, 2.0 * fc, max_relative = 1e-9);
                }
            }
        }
    }

    /// The three break points: JKR's δ_c, zero overlap, and the overlap of maximum tension,
    /// where F = −F_c at a = a0·4^{-1/3}. Just above the break the contact holds (with the
    /// force of the theory there), just below it lets go; each law's range is that overlap.
    #[test]
    fn break_conventions() {
        let p = pair_material();
        let j = geometry();
        let fc = j.pull_off_force();
        let a0 = j.equilibrium_radius();
        let critical = j.critical_overlap();
        let max_tension = j.max_tension_overlap();
        assert_relative_eq!(j.force(a0 / 4f64.cbrt()), -fc, max_relative = 1e-12);
        assert_relative_eq!(
            max_tension,
            a0 * a0 / j.reduced_radius
                * (4f64.powf(-2.0 / 3.0) - 2.0 / 3.0 * 4f64.powf(-1.0 / 6.0)),
            max_relative = 1e-12
        );
        assert!(critical < max_tension && max_tension < 0.0);
        let cases = [
            (JkrBreak::CriticalOverlap, critical, -5.0 / 9.0),
            (JkrBreak::MaxTension, max_tension, -1.0),
        ];
        for (rule, at, force_in_fc) in cases {
            let law = with_break(rule);
            assert_eq!(law.range(&p, j.reduced_radius), -at);
            let mut h = attached();
            let before = law
                .normal(&kinematics(&j, at * (1.0 - 1e-9), 0.0), &p, &mut h)
                .expect("holds just above its break");
            assert!(h.attached && before.tension);
            assert_relative_eq!(before.force, force_in_fc * fc, max_relative = 1e-3);
            assert!(
                law.normal(&kinematics(&j, at * (1.0 + 1e-9), 0.0), &p, &mut h)
                    .is_none()
            );
            assert!(!h.attached);
            // Detached, it does not re-form in tension.
            assert!(
                law.normal(&kinematics(&j, 0.5 * at, 0.0), &p, &mut h)
                    .is_none()
            );
        }
        // Maximum tension is a force extremum: the force just above it is closer to −F_c than
        // anywhere else on the branch, and the critical rule still holds there.
        let mut h = attached();
        let beyond = with_break(JkrBreak::CriticalOverlap)
            .normal(
                &kinematics(&j, 0.5 * (critical + max_tension), 0.0),
                &p,
                &mut h,
            )
            .unwrap();
        assert!(beyond.force > -fc && beyond.force < -5.0 / 9.0 * fc);
        // Zero overlap: the slightest tension breaks it, touching holds (F = −8/9 F_c).
        let law = with_break(JkrBreak::ZeroOverlap);
        assert_eq!(law.range(&p, j.reduced_radius), 0.0);
        let mut h = attached();
        let touching = law.normal(&kinematics(&j, 0.0, 0.0), &p, &mut h).unwrap();
        assert!(!touching.tension);
        assert_relative_eq!(touching.force, -8.0 / 9.0 * fc, max_relative = 1e-6);
        assert!(
            law.normal(&kinematics(&j, -1e-15, 0.0), &p, &mut h)
                .is_none()
        );
        assert!(!h.attached);
    }

    /// Dashpot off in tension: the force there is the elastic F(a) exactly, with no damping;
    /// in compression the dashpot still acts.
    #[test]
    fn dashpot_in_tension_convention() {
        let p = pair_material();
        let j = geometry();
        let a0 = j.equilibrium_radius();
        let off = jkr(Conventions {
            dashpot_in_tension: false,
            ..Conventions::THESIS
        });
        let on = Jkr::default();
        let tension = kinematics(&j, j.overlap(0.5 * a0), -0.3);
        let n = off.normal(&tension, &p, &mut attached()).unwrap();
        assert!(n.tension);
        assert_eq!(n.force, n.elastic_force);
        assert_eq!(n.damping, 0.0);
        let damped = on.normal(&tension, &p, &mut attached()).unwrap();
        assert_eq!(damped.elastic_force, n.elastic_force);
        assert!(damped.damping > 0.0);
        assert!((damped.force - n.force).abs() > 1e-6 * j.pull_off_force());
        let compression = kinematics(&j, j.overlap(2.0 * a0), -0.3);
        let a = off.normal(&compression, &p, &mut attached()).unwrap();
        let b = on.normal(&compression, &p, &mut attached()).unwrap();
        assert!(!a.tension);
        assert_eq!(a.force, b.force);
        assert_ne!(a.force, a.elastic_force);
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
