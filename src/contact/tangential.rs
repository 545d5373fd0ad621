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
        let magnitude = force.norm();
        if magnitude > limit {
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
