//! Tangential (Mindlin with Coulomb limit) and rolling (constant directional torque) sub-models.

use super::{
    ContactHistory, Conventions, Kinematics, NormalState, RollingModel, SubModel, TangentialModel,
    restitution_damping,
};
use crate::material::PairMaterial;
use crate::state::Vec3;

/// No tangential force.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoFriction;

impl SubModel for NoFriction {
    const CONVENTIONS: &'static [&'static str] = &[];
    fn from_conventions(_c: &Conventions) -> Self {
        NoFriction
    }
}

impl TangentialModel for NoFriction {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn tangential(
        &self,
        _k: &Kinematics,
        _p: &PairMaterial,
        _n: &NormalState,
        _history: &mut ContactHistory,
    ) -> Vec3 {
        Vec3::zeros()
    }
}

/// Mindlin tangential spring with history, damping and Coulomb sliding (eqs 5, 7, 9, 11;
/// LIGGGHTS `tangential history`):
/// - stiffness k_t = 8 G* a, with a the normal model's contact radius (Hertz √(R*δ), JKR a);
/// - the spring ξ is carried into the current tangent plane each step (projected, its
///   length kept), then grows by v_t dt;
/// - F_t = −k_t ξ − γ_t v_t, γ_t = −2√(5/6) β √(k_t m*);
/// - if |F_t| > μ F_lim (F_lim from the normal model: |F_n| for Hertz, F_n + 2F_c for JKR),
///   F_t is scaled to μ F_lim and the spring reset to ξ = −(F_t + γ_t v_t)/k_t;
/// - `in_tension` (the `tangential_in_tension` convention): whether all this acts while an
///   adhesive contact necks ([`NormalState::tension`], δ < 0). Off, F_t = 0 there and the
///   spring is released (ξ = 0), as for a contact that carries no tangential load: the
///   reading of codes that apply the Mindlin spring only to a compressed Hertz area.
///   Hertz contacts are never in tension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mindlin {
    /// Whether it acts while an adhesive contact necks (`tangential_in_tension`).
    pub in_tension: bool,
}

impl Default for Mindlin {
    fn default() -> Self {
        Mindlin::from_conventions(&Conventions::THESIS)
    }
}

impl SubModel for Mindlin {
    const CONVENTIONS: &'static [&'static str] = &["tangential_in_tension"];
    fn from_conventions(c: &Conventions) -> Self {
        Mindlin {
            in_tension: c.tangential_in_tension,
        }
    }
}

impl TangentialModel for Mindlin {
    const ACTIVE: bool = true;

    #[inline(always)]
    fn tangential(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        n: &NormalState,
        history: &mut ContactHistory,
    ) -> Vec3 {
        if n.tension && !self.in_tension {
            history.tangential_spring = Vec3::zeros();
            return Vec3::zeros();
        }
        let normal = k.normal;
        let old = history.tangential_spring;
        let mut spring = old - old.dot(&normal) * normal;
        let projected = spring.norm();
        if projected > 0.0 {
            spring *= old.norm() / projected;
        }
        let v_t = k.tangential_velocity();
        spring += v_t * k.dt;
        let stiffness = 8.0 * p.g_star * n.contact_radius;
        let damping = restitution_damping(p.beta, stiffness, k.reduced_mass);
        let mut force = -stiffness * spring - damping * v_t;
        let limit = p.friction * n.limit_force;
        // |F| > limit tested on the squares: the root is needed only when sliding.
        if force.norm_squared() > limit * limit {
            let magnitude = force.norm();
            force *= if magnitude > 0.0 {
                limit / magnitude
            } else {
                0.0
            };
            spring = if stiffness > 0.0 {
                -(force + damping * v_t) / stiffness
            } else {
                Vec3::zeros()
            };
        }
        history.tangential_spring = spring;
        force
    }
}

/// No rolling resistance.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoRolling;

impl SubModel for NoRolling {
    const CONVENTIONS: &'static [&'static str] = &[];
    fn from_conventions(_c: &Conventions) -> Self {
        NoRolling
    }
}

impl RollingModel for NoRolling {
    const ACTIVE: bool = false;
    fn rolling(&self, _k: &Kinematics, _p: &PairMaterial, _n: &NormalState) -> Vec3 {
        Vec3::zeros()
    }
}

/// Constant directional torque rolling resistance (LIGGGHTS `rolling_friction cdt`;
/// Ai et al. 2011 model A): M_r = −μ_r R* F_lim ω̂_r on i, with ω_r the tangential part of
/// ω_i − ω_j (twisting is not resisted) and F_lim the normal model's limit force. The
/// model has no stiffness, so the JKR contact radius enters only through F_lim.
/// `in_tension` (the `tangential_in_tension` convention): whether the torque acts while an
/// adhesive contact necks ([`NormalState::tension`]); off, M_r = 0 there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConstantTorque {
    /// Whether it acts while an adhesive contact necks (`tangential_in_tension`).
    pub in_tension: bool,
}

impl Default for ConstantTorque {
    fn default() -> Self {
        ConstantTorque::from_conventions(&Conventions::THESIS)
    }
}

impl SubModel for ConstantTorque {
    const CONVENTIONS: &'static [&'static str] = &["tangential_in_tension"];
    fn from_conventions(c: &Conventions) -> Self {
        ConstantTorque {
            in_tension: c.tangential_in_tension,
        }
    }
}

impl RollingModel for ConstantTorque {
    const ACTIVE: bool = true;

    #[inline(always)]
    fn rolling(&self, k: &Kinematics, p: &PairMaterial, n: &NormalState) -> Vec3 {
        if n.tension && !self.in_tension {
            return Vec3::zeros();
        }
        let w = k.relative_angular_velocity;
        let rolling = w - w.dot(&k.normal) * k.normal;
        let rate = rolling.norm();
        if rate <= f64::MIN_POSITIVE {
            return Vec3::zeros();
        }
        -p.rolling_friction * k.reduced_radius * n.limit_force * rolling / rate
    }
}

/// [`ConstantTorque`] acting on the whole relative rotation, twisting included:
/// M = −μ_r R* F_lim ω̂ with ω = ω_i − ω_j. For agglomerate formation only
/// ([`crate::contact::LawKind::DryJkrFormation`]). Neither a point contact's tangential force
/// nor the rolling torque resists a twist about the contact normal, so a branch hanging on one
/// bond can spin about it for ever (found in capdem's formation runs: a steady internal speed
/// of 5.7 mm/s, 300 particles, after 4 ms). Formation aims at a static packing, which this
/// torque lets it reach; impacts use [`ConstantTorque`], the thesis's model. `in_tension` as
/// [`ConstantTorque`]'s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConstantTorqueTwisting {
    /// Whether it acts while an adhesive contact necks (`tangential_in_tension`).
    pub in_tension: bool,
}

impl Default for ConstantTorqueTwisting {
    fn default() -> Self {
        ConstantTorqueTwisting::from_conventions(&Conventions::THESIS)
    }
}

impl SubModel for ConstantTorqueTwisting {
    const CONVENTIONS: &'static [&'static str] = &["tangential_in_tension"];
    fn from_conventions(c: &Conventions) -> Self {
        ConstantTorqueTwisting {
            in_tension: c.tangential_in_tension,
        }
    }
}

impl RollingModel for ConstantTorqueTwisting {
    const ACTIVE: bool = true;

    #[inline(always)]
    fn rolling(&self, k: &Kinematics, p: &PairMaterial, n: &NormalState) -> Vec3 {
        if n.tension && !self.in_tension {
            return Vec3::zeros();
        }
        let w = k.relative_angular_velocity;
        let rate = w.norm();
        if rate <= f64::MIN_POSITIVE {
            return Vec3::zeros();
        }
        -p.rolling_friction * k.reduced_radius * n.limit_force * w / rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Interaction, Material};

    fn pair_material() -> PairMaterial {
        let m = Material::table_3_1_particle();
        PairMaterial::new(&m, &m, &Interaction::table_3_1_particle_particle())
    }

    /// A sliding, rolling contact (v_t, ω_r ≠ 0) with a stretched spring.
    fn kinematics() -> Kinematics {
        Kinematics {
            normal: Vec3::z(),
            overlap: 0.0,
            relative_velocity: Vec3::new(0.2, 0.0, 0.0),
            relative_angular_velocity: Vec3::new(0.0, 3e3, 0.0),
            reduced_radius: 5e-6,
            reduced_mass: 1e-12,
            radius_i: 10e-6,
            radius_j: Some(10e-6),
            dt: 1e-10,
        }
    }

    fn state(tension: bool) -> NormalState {
        NormalState {
            force: -1e-6,
            elastic_force: -1e-6,
            contact_radius: 1e-7,
            limit_force: 2e-6,
            stiffness: 1.0,
            damping: 0.0,
            tension,
        }
    }

    fn conventions(tangential_in_tension: bool) -> Conventions {
        Conventions {
            tangential_in_tension,
            ..Conventions::THESIS
        }
    }

    /// `tangential_in_tension` off: in tension F_t = 0 with the spring released, M_r = 0 (both
    /// rolling models); on, and in compression either way, the spring and the torque act as
    /// the thesis's (the same bits).
    #[test]
    fn tangential_and_rolling_in_tension() {
        let p = pair_material();
        let k = kinematics();
        let stretched = ContactHistory {
            tangential_spring: Vec3::new(1e-9, 0.0, 0.0),
            attached: true,
            ..ContactHistory::default()
        };
        for tension in [true, false] {
            let n = state(tension);
            let mut h_on = stretched;
            let mut h_off = stretched;
            let on =
                Mindlin::from_conventions(&conventions(true)).tangential(&k, &p, &n, &mut h_on);
            let off =
                Mindlin::from_conventions(&conventions(false)).tangential(&k, &p, &n, &mut h_off);
            let m_on = ConstantTorque::from_conventions(&conventions(true)).rolling(&k, &p, &n);
            let m_off = ConstantTorque::from_conventions(&conventions(false)).rolling(&k, &p, &n);
            let t_on =
                ConstantTorqueTwisting::from_conventions(&conventions(true)).rolling(&k, &p, &n);
            let t_off =
                ConstantTorqueTwisting::from_conventions(&conventions(false)).rolling(&k, &p, &n);
            assert!(on.norm() > 0.0 && m_on.norm() > 0.0 && t_on.norm() > 0.0);
            if tension {
                assert_eq!(off, Vec3::zeros());
                assert_eq!(h_off.tangential_spring, Vec3::zeros());
                assert_eq!(m_off, Vec3::zeros());
                assert_eq!(t_off, Vec3::zeros());
            } else {
                assert_eq!(off, on);
                assert_eq!(h_off, h_on);
                assert_eq!(m_off, m_on);
                assert_eq!(t_off, t_on);
            }
            // The torque is μ_r R* F_lim against ω_r.
            let expected = p.rolling_friction * k.reduced_radius * n.limit_force;
            approx::assert_relative_eq!(m_on.norm(), expected, max_relative = 1e-12);
        }
    }
}

/// Tests against theory and published numbers: Mindlin's stiffness, the restitution dashpot,
/// the Coulomb limit and its hysteresis loop, the rotation of the spring with the contact,
/// and the constant rolling torque (the module above checks the conventions). Each tolerance
/// states its basis.
#[cfg(test)]
mod theory_tests {
    use super::*;
    use crate::material::{Interaction, Material};
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    const EPS: f64 = f64::EPSILON;

    /// Table 3:1 particle–particle (or particle–wall) with restitution `e`.
    fn pair_material(wall: bool, e: f64) -> PairMaterial {
        let p = Material::table_3_1_particle();
        let (other, interaction) = if wall {
            (
                Material::table_3_1_wall(),
                Interaction::table_3_1_particle_wall(),
            )
        } else {
            (p, Interaction::table_3_1_particle_particle())
        };
        PairMaterial::new(
            &p,
            &other,
            &Interaction {
                restitution: e,
                ..interaction
            },
        )
    }

    fn kinematics(normal: Vec3, v: Vec3, dt: f64) -> Kinematics {
        Kinematics {
            normal,
            overlap: 1e-8,
            relative_velocity: v,
            relative_angular_velocity: Vec3::zeros(),
            reduced_radius: 5e-6,
            reduced_mass: 2e-12,
            radius_i: 10e-6,
            radius_j: Some(10e-6),
            dt,
        }
    }

    /// A compressed contact of radius `a` whose friction limit is F_lim = `limit`.
    fn state(a: f64, limit: f64) -> NormalState {
        NormalState {
            force: limit,
            elastic_force: limit,
            contact_radius: a,
            limit_force: limit,
            stiffness: 0.0,
            damping: 0.0,
            tension: false,
        }
    }

    fn spring(xi: Vec3) -> ContactHistory {
        ContactHistory {
            tangential_spring: xi,
            attached: true,
            ..ContactHistory::default()
        }
    }

    /// Mindlin (1949): k_t = 8G*a, G* from 1/G* = (2 − ν_i)/G_i + (2 − ν_j)/G_j with
    /// G = E/(2(1 + ν)), here by hand for Table 3:1: particles E = 0.3 GPa, ν = 0.3, so
    /// G = 0.3e9/2.6 and, two equal solids, G* = G/3.4; the wall E = 70 GPa, ν = 0.3. One step
    /// of displacement s = v dt from a relaxed spring gives F_t = −8G*a s (e = 1: no dashpot).
    /// Basis: a few products and one division, 8ε.
    #[test]
    fn mindlin_stiffness_is_8_g_star_a() {
        let (a, v, dt) = (2e-7, 0.1, 1e-10);
        let g_p = 0.3e9 / 2.6;
        let g_w = 70e9 / 2.6;
        for (wall, g_star) in [(false, g_p / 3.4), (true, 1.0 / (1.7 / g_p + 1.7 / g_w))] {
            let p = pair_material(wall, 1.0);
            let mut h = spring(Vec3::zeros());
            let k = kinematics(Vec3::z(), Vec3::new(v, 0.0, 0.0), dt);
            let f = Mindlin::default().tangential(&k, &p, &state(a, 1.0), &mut h);
            assert_relative_eq!(f.x, -8.0 * g_star * a * v * dt, max_relative = 8.0 * EPS);
            assert_eq!((f.y, f.z), (0.0, 0.0));
            assert_eq!(h.tangential_spring, Vec3::new(v * dt, 0.0, 0.0));
        }
    }

    /// The dashpot of eqs 7/9: F_t = −k_t ξ − γ_t v_t with γ_t = 2√(5/6)|β|√(k_t m*),
    /// β = ln e/√(ln²e + π²) (e = 0.5: β = −0.2154...). Basis: as above plus a square root, 16ε.
    #[test]
    fn tangential_dashpot_is_the_restitution_damping() {
        let (a, v, dt, e) = (2e-7, 0.1, 1e-10, 0.5f64);
        let p = pair_material(false, e);
        let k = kinematics(Vec3::z(), Vec3::new(v, 0.0, 0.0), dt);
        let f = Mindlin::default().tangential(&k, &p, &state(a, 1.0), &mut spring(Vec3::zeros()));
        let stiffness = 8.0 * p.g_star * a;
        let beta = e.ln() / (e.ln().powi(2) + PI * PI).sqrt();
        let gamma = 2.0 * (5.0f64 / 6.0).sqrt() * beta.abs() * (stiffness * k.reduced_mass).sqrt();
        assert_relative_eq!(
            f.x,
            -stiffness * v * dt - gamma * v,
            max_relative = 16.0 * EPS
        );
    }

    /// Coulomb: beyond μF_lim the force is μF_lim against the spring and the spring is reset
    /// to the length that force corresponds to (ξ = μF_lim/k_t); held there (v = 0), the
    /// contact sticks at the limit; reversed, it unloads elastically by k_t v dt at once.
    /// Basis: one scaling by limit/|F|, 8ε.
    #[test]
    fn sliding_limit_caps_the_force_and_resets_the_spring() {
        let (a, limit, dt) = (2e-7, 1e-6, 1e-10);
        let p = pair_material(false, 1.0);
        let law = Mindlin::default();
        let n = state(a, limit);
        let k_t = 8.0 * p.g_star * a;
        let slip = p.friction * limit / k_t;
        let mut h = spring(Vec3::new(3.0 * slip, 4.0 * slip, 0.0)); // |ξ| = 5 × slip
        let f = law.tangential(&kinematics(Vec3::z(), Vec3::zeros(), dt), &p, &n, &mut h);
        assert_relative_eq!(f.norm(), p.friction * limit, max_relative = 8.0 * EPS);
        assert_relative_eq!(f.x / f.norm(), -0.6, max_relative = 8.0 * EPS);
        assert_relative_eq!(f.y / f.norm(), -0.8, max_relative = 8.0 * EPS);
        assert_relative_eq!(h.tangential_spring.norm(), slip, max_relative = 8.0 * EPS);
        let again = law.tangential(&kinematics(Vec3::z(), Vec3::zeros(), dt), &p, &n, &mut h);
        assert_relative_eq!(again.norm(), p.friction * limit, max_relative = 8.0 * EPS);
        let v = -0.01 * slip / dt; // back along x by 1 % of the slip distance
        let back = law.tangential(
            &kinematics(Vec3::z(), Vec3::new(v, 0.0, 0.0), dt),
            &p,
            &n,
            &mut h,
        );
        assert_relative_eq!(back.x, f.x + k_t * 0.01 * slip, max_relative = 1e-12);
        assert!(back.norm() < p.friction * limit);
    }

    /// The elastic spring with a Coulomb slider driven through a displacement cycle ±A
    /// dissipates the area of its parallelogram hysteresis loop, 4F_s(A − F_s/k_t) with
    /// F_s = μF_lim (Den Hartog; the Iwan/Jenkins element). Basis: the trapezoid rule is exact
    /// on the linear stick and slide pieces; each of the four switches inside a step of
    /// length Δs costs it at most ½k_tΔs²: 2k_tΔs².
    #[test]
    fn coulomb_cycle_dissipates_the_hysteresis_loop() {
        let (a, limit, dt) = (2e-7, 1e-6, 1e-10);
        let p = pair_material(false, 1.0);
        let law = Mindlin::default();
        let n = state(a, limit);
        let k_t = 8.0 * p.g_star * a;
        let f_s = p.friction * limit;
        let amplitude = 3.0 * f_s / k_t;
        let steps = 2000; // per leg of 2A
        let ds = 2.0 * amplitude / steps as f64;
        let mut h = spring(Vec3::zeros());
        let mut force = Vec3::zeros();
        let walk = |h: &mut ContactHistory, force: &mut Vec3, steps: usize, dir: f64| {
            let k = kinematics(Vec3::z(), Vec3::new(dir * ds / dt, 0.0, 0.0), dt);
            let mut work = 0.0;
            for _ in 0..steps {
                let next = law.tangential(&k, &p, &n, h);
                work -= 0.5 * (force.x + next.x) * dir * ds; // done on the contact
                *force = next;
            }
            work
        };
        walk(&mut h, &mut force, steps / 2, 1.0); // 0 → A
        let cycle = walk(&mut h, &mut force, steps, -1.0) + walk(&mut h, &mut force, steps, 1.0);
        let area = 4.0 * f_s * (amplitude - f_s / k_t);
        assert!(
            (cycle - area).abs() <= 2.0 * k_t * ds * ds,
            "dissipated {cycle}, loop area {area}, bound {}",
            2.0 * k_t * ds * ds
        );
    }

    /// The spring follows the contact: when the normal turns (a rigid rotation by φ about x),
    /// the spring is carried into the new tangent plane with its length kept, as a rotation
    /// by φ would carry it; a spring along the new normal is released rather than made NaN.
    /// Basis: a projection and one rescaling, 8ε of |ξ|.
    #[test]
    fn spring_history_rotates_with_the_normal() {
        let p = pair_material(false, 1.0);
        let law = Mindlin::default();
        let s = 1e-9;
        for phi in [1e-3, 0.3, 1.2] {
            let turned = Vec3::new(0.0, -f64::sin(phi), f64::cos(phi));
            let mut h = spring(Vec3::new(0.0, s, 0.0));
            let f = law.tangential(
                &kinematics(turned, Vec3::zeros(), 0.0),
                &p,
                &state(2e-7, 1.0),
                &mut h,
            );
            let expected = s * Vec3::new(0.0, f64::cos(phi), f64::sin(phi));
            let xi = h.tangential_spring;
            assert!((xi - expected).norm() <= 8.0 * EPS * s, "φ = {phi}: {xi:?}");
            assert!(xi.dot(&turned).abs() <= 8.0 * EPS * s);
            assert_relative_eq!(
                f.norm(),
                8.0 * p.g_star * 2e-7 * s,
                max_relative = 8.0 * EPS
            );
        }
        let mut h = spring(Vec3::new(0.0, 0.0, s));
        let f = law.tangential(
            &kinematics(Vec3::z(), Vec3::zeros(), 0.0),
            &p,
            &state(2e-7, 1.0),
            &mut h,
        );
        assert_eq!((f, h.tangential_spring), (Vec3::zeros(), Vec3::zeros()));
    }

    /// The constant directional torque (Ai et al. 2011, model A): |M_r| = μ_r R* F_lim
    /// whatever the rolling speed, against the rolling part of ω_i − ω_j; twisting (ω along
    /// the normal) is not resisted, except by the formation variant, which resists the whole
    /// rotation with the same magnitude. Basis: a normalisation, 8ε.
    #[test]
    fn rolling_torque_is_constant_and_opposes_rolling() {
        let p = pair_material(false, 1.0);
        let n = state(2e-7, 3e-6);
        let with = |w: Vec3| Kinematics {
            relative_angular_velocity: w,
            ..kinematics(Vec3::z(), Vec3::zeros(), 0.0)
        };
        let size = p.rolling_friction * 5e-6 * 3e-6;
        let rolling = ConstantTorque::default();
        let twisting = ConstantTorqueTwisting::default();
        let w = Vec3::new(2e3, -1e3, 7e3); // rolling (x, y) and twisting (z)
        let m = rolling.rolling(&with(w), &p, &n);
        assert_relative_eq!(m.norm(), size, max_relative = 8.0 * EPS);
        assert_eq!(m.z, 0.0);
        let roll = Vec3::new(w.x, w.y, 0.0);
        assert_relative_eq!(m.dot(&roll), -size * roll.norm(), max_relative = 8.0 * EPS);
        for scale in [1e-6, 10.0] {
            let scaled = rolling.rolling(&with(scale * w), &p, &n);
            assert!((scaled - m).norm() <= 8.0 * EPS * size, "ω × {scale}");
        }
        assert_eq!(rolling.rolling(&with(-w), &p, &n), -m);
        let twist = Vec3::new(0.0, 0.0, 7e3);
        assert_eq!(rolling.rolling(&with(twist), &p, &n), Vec3::zeros());
        let t = twisting.rolling(&with(twist), &p, &n);
        assert_relative_eq!(t.z, -size, max_relative = 8.0 * EPS);
        assert_relative_eq!(
            twisting.rolling(&with(w), &p, &n).norm(),
            size,
            max_relative = 8.0 * EPS
        );
        assert_eq!(NoRolling.rolling(&with(w), &p, &n), Vec3::zeros());
    }
}
