//! Tangential (Mindlin with Coulomb limit) and rolling (constant directional torque) sub-models.

use super::{
    ContactHistory, Kinematics, NormalState, RollingModel, TangentialModel, restitution_damping,
};
use crate::material::PairMaterial;
use crate::state::Vec3;

/// No tangential force.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoFriction;

impl TangentialModel for NoFriction {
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
///   F_t is scaled to μ F_lim and the spring reset to ξ = −(F_t + γ_t v_t)/k_t.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mindlin;

impl TangentialModel for Mindlin {
    fn tangential(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        n: &NormalState,
        history: &mut ContactHistory,
    ) -> Vec3 {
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

impl RollingModel for NoRolling {
    fn rolling(&self, _k: &Kinematics, _p: &PairMaterial, _n: &NormalState) -> Vec3 {
        Vec3::zeros()
    }
}

/// Constant directional torque rolling resistance (LIGGGHTS `rolling_friction cdt`;
/// Ai et al. 2011 model A): M_r = −μ_r R* F_lim ω̂_r on i, with ω_r the tangential part of
/// ω_i − ω_j (twisting is not resisted) and F_lim the normal model's limit force. The
/// model has no stiffness, so the JKR contact radius enters only through F_lim.
#[derive(Debug, Clone, Copy, Default)]
pub struct ConstantTorque;

impl RollingModel for ConstantTorque {
    fn rolling(&self, k: &Kinematics, p: &PairMaterial, n: &NormalState) -> Vec3 {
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
/// torque lets it reach; impacts use [`ConstantTorque`], the thesis's model.
#[derive(Debug, Clone, Copy, Default)]
pub struct ConstantTorqueTwisting;

impl RollingModel for ConstantTorqueTwisting {
    fn rolling(&self, k: &Kinematics, p: &PairMaterial, n: &NormalState) -> Vec3 {
        let w = k.relative_angular_velocity;
        let rate = w.norm();
        if rate <= f64::MIN_POSITIVE {
            return Vec3::zeros();
        }
        -p.rolling_friction * k.reduced_radius * n.limit_force * w / rate
    }
}
