//! Pendular liquid bridge at constant volume (thesis 2.2, 3.3.2) and Nase viscous lubrication.

use super::Bridge;
use super::{BridgeModel, ContactHistory, Kinematics, LiquidAccount, ViscousModel};
use crate::capillary::closed_form as cf;
use crate::material::{Liquid, PairMaterial};
use crate::state::Vec3;
use std::f64::consts::PI;

/// No liquid bridge.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoBridge;

impl BridgeModel for NoBridge {
    const BEYOND_CONTACT: bool = false;
    fn pending(&self, _gap: f64, _history: &ContactHistory) -> bool {
        false
    }
    fn update(
        &self,
        _k: &Kinematics,
        _p: &PairMaterial,
        _history: &mut ContactHistory,
        _account: &mut LiquidAccount,
    ) {
    }
    fn capillary(
        &self,
        _k: &Kinematics,
        _p: &PairMaterial,
        _liquid: &Liquid,
        _history: &ContactHistory,
    ) -> f64 {
        0.0
    }
}

/// Two radii count as equal (eq 53 instead of eq 52) within this relative difference.
pub const EQUAL_RADII_TOLERANCE: f64 = 1e-9;

/// Constant-volume pendular bridge, particle–particle and particle–wall.
///
/// - Formation at first contact (δ ≥ 0; the nanometre formation distances of eqs 47–50 are
///   neglected, thesis 3.3.2.1). Each particle gives its share (the scene's `bridge_share`,
///   16 %, of its initial surface liquid α_s V_p), capped by the free liquid it still holds:
///   a particle with more than six bridges gives 16 % to each of its first six (in the
///   engine's fixed (i, j) order), the remaining 4 % to the seventh and nothing to later
///   ones. The wall gives nothing. A pair that gives no liquid forms no bridge.
/// - Force in contact (δ ≥ 0): 2πRγ cos θ (eq 60, R the capillary radius of eq 45), or
///   4πR_iγ cos θ for the wall (eq 59), attractive.
/// - Ranged force for 0 < H ≤ S_c: Rabinovich eq 43 (pair, R of eq 45) or eq 33 (wall, R_i).
/// - Rupture when H > S_c, Willett's distance fixed at formation: eq 53 for equal spheres,
///   eq 52 with ρ = R_small/R_large for unequal ones, eq 52 with ρ = 0 and R = 2R_i for the
///   wall. Each body takes back what it gave, so liquid is conserved exactly.
#[derive(Debug, Clone, Copy, Default)]
pub struct PendularBridge;

impl PendularBridge {
    /// Capillary radius of eq 45 (wall: 2R_i) [m].
    pub fn capillary_radius(k: &Kinematics) -> f64 {
        cf::capillary_radius(k.radius_i, k.radius_j)
    }

    /// Willett rupture distance of a bridge of `volume` between these bodies [m].
    pub fn rupture_distance(r_i: f64, r_j: Option<f64>, volume: f64, contact_angle: f64) -> f64 {
        let r = cf::capillary_radius(r_i, r_j);
        match r_j {
            None => cf::willett_rupture_unequal(r, volume, contact_angle, 0.0),
            Some(r_j) => {
                let (small, large) = if r_i < r_j { (r_i, r_j) } else { (r_j, r_i) };
                if large - small <= EQUAL_RADII_TOLERANCE * large {
                    cf::willett_rupture_equal(r, volume, contact_angle)
                } else {
                    cf::willett_rupture_unequal(r, volume, contact_angle, small / large)
                }
            }
        }
    }

    /// Attractive static force [N] of a bridge of `volume` at `gap` (≤ 0: in contact).
    pub fn static_force(k: &Kinematics, volume: f64, gap: f64, theta: f64, gamma: f64) -> f64 {
        if gap <= 0.0 {
            cf::contact_force(Self::capillary_radius(k), theta, gamma)
        } else {
            match k.radius_j {
                Some(_) => cf::rabinovich_sphere_sphere(
                    Self::capillary_radius(k),
                    volume,
                    gap,
                    theta,
                    gamma,
                ),
                None => cf::rabinovich_sphere_plate(k.radius_i, volume, gap, theta, gamma),
            }
        }
    }
}

impl BridgeModel for PendularBridge {
    const BEYOND_CONTACT: bool = true;

    fn pending(&self, gap: f64, history: &ContactHistory) -> bool {
        life_cycle_pending(gap, history)
    }

    fn update(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
        account: &mut LiquidAccount,
    ) {
        form_or_rupture(k, history, account, |volume| {
            Self::rupture_distance(k.radius_i, k.radius_j, volume, p.contact_angle)
        });
    }

    fn capillary(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        liquid: &Liquid,
        history: &ContactHistory,
    ) -> f64 {
        match history.bridge {
            Some(b) => Self::static_force(
                k,
                b.volume,
                k.gap(),
                p.contact_angle,
                liquid.surface_tension,
            ),
            None => 0.0,
        }
    }
}

/// Whether [`form_or_rupture`] has anything to do: no bridge and touching (formation), or a
/// bridge across more than its rupture distance (rupture).
pub(crate) fn life_cycle_pending(gap: f64, history: &ContactHistory) -> bool {
    match history.bridge {
        None => gap <= 0.0,
        Some(bridge) => gap > bridge.rupture_distance,
    }
}

/// The life cycle shared by every constant-volume bridge law: forms at first contact with each
/// body's share (capped by the free liquid it holds), ruptures when the gap exceeds the
/// distance `rupture(volume)` fixed at formation, returning each body's share.
pub(crate) fn form_or_rupture(
    k: &Kinematics,
    history: &mut ContactHistory,
    account: &mut LiquidAccount,
    rupture: impl Fn(f64) -> f64,
) {
    if !life_cycle_pending(k.gap(), history) {
        return;
    }
    match history.bridge {
        None => {
            let from_i = account.share[account.i]
                .min(account.free[account.i])
                .max(0.0);
            let from_j = match account.j {
                Some(j) => account.share[j].min(account.free[j]).max(0.0),
                None => 0.0,
            };
            let volume = from_i + from_j;
            if volume <= 0.0 {
                return;
            }
            account.free[account.i] -= from_i;
            if let Some(j) = account.j {
                account.free[j] -= from_j;
            }
            history.bridge = Some(Bridge {
                volume,
                from_i,
                from_j,
                rupture_distance: rupture(volume),
            });
        }
        Some(bridge) => {
            account.free[account.i] += bridge.from_i;
            if let Some(j) = account.j {
                account.free[j] += bridge.from_j;
            }
            history.bridge = None;
        }
    }
}

/// Constant-volume bridge whose force and rupture distance come from the exact Young–Laplace
/// solution, through the shipped table ([`crate::capillary::table::CapillaryTable::builtin`],
/// interpolated in V*, S/S_c, θ and size ratio; built once with GSL). Life cycle and liquid
/// bookkeeping as [`PendularBridge`]. In contact (gap ≤ 0) the force is the exact one at
/// touching, not eq 59/60; across a gap the table replaces Rabinovich eqs 33/43, and the
/// exact fold replaces Willett's rupture distance (paper/young_laplace/ says how they differ).
#[derive(Debug, Clone, Copy, Default)]
pub struct ExactBridge;

impl BridgeModel for ExactBridge {
    const BEYOND_CONTACT: bool = true;

    fn pending(&self, gap: f64, history: &ContactHistory) -> bool {
        life_cycle_pending(gap, history)
    }

    fn update(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
        account: &mut LiquidAccount,
    ) {
        let table = crate::capillary::table::CapillaryTable::builtin();
        form_or_rupture(k, history, account, |volume| {
            table.rupture_distance(k.radius_i, k.radius_j, volume, p.contact_angle)
        });
    }

    fn capillary(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        liquid: &Liquid,
        history: &ContactHistory,
    ) -> f64 {
        match history.bridge {
            Some(b) => crate::capillary::table::CapillaryTable::builtin().force(
                k.radius_i,
                k.radius_j,
                b.volume,
                k.gap(),
                p.contact_angle,
                liquid.surface_tension,
            ),
            None => 0.0,
        }
    }
}

/// No viscous force.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoViscous;

impl ViscousModel for NoViscous {
    fn viscous(&self, _k: &Kinematics, _liquid: &Liquid) -> (f64, Vec3) {
        (0.0, Vec3::zeros())
    }
    fn normal_damping(&self, _k: &Kinematics, _liquid: &Liquid) -> f64 {
        0.0
    }
}

/// Viscous lubrication of Nase et al. (2001), thesis eqs 55 and 56, while a bridge exists:
/// - normal  F_n = 6πμR* v_n R*/H (repulsive on approach, attractive on separation),
/// - tangential F_t = −(8/15 ln(R*/H) + 0.9588) 6πμR* v_t,
///
/// with H = max(gap, H_min), H_min = 10⁻³ R* (3.3.2.2), and H = H_min in contact. The radius
/// is the reduced radius R* of the contact mechanics (Reynolds lubrication: 6πμR*²v/h for
/// two spheres; LIGGGHTS's viscous term uses R* too), not the capillary radius of eq 45.
#[derive(Debug, Clone, Copy, Default)]
pub struct NaseViscous;

impl NaseViscous {
    /// Lubrication gap H = max(gap, H_min) [m].
    pub fn clamped_gap(k: &Kinematics, liquid: &Liquid) -> f64 {
        k.gap().max(liquid.min_separation_ratio * k.reduced_radius)
    }
}

impl ViscousModel for NaseViscous {
    fn viscous(&self, k: &Kinematics, liquid: &Liquid) -> (f64, Vec3) {
        let r = k.reduced_radius;
        let h = Self::clamped_gap(k, liquid);
        let base = 6.0 * PI * liquid.viscosity * r;
        let normal = base * k.normal_velocity() * r / h;
        let tangential = -(8.0 / 15.0 * (r / h).ln() + 0.9588) * base * k.tangential_velocity();
        (normal, tangential)
    }

    fn normal_damping(&self, k: &Kinematics, liquid: &Liquid) -> f64 {
        let r = k.reduced_radius;
        6.0 * PI * liquid.viscosity * r * r / Self::clamped_gap(k, liquid)
    }

    fn tangential_damping(&self, k: &Kinematics, liquid: &Liquid) -> f64 {
        let r = k.reduced_radius;
        let h = Self::clamped_gap(k, liquid);
        (8.0 / 15.0 * (r / h).ln() + 0.9588) * 6.0 * PI * liquid.viscosity * r
    }
}
