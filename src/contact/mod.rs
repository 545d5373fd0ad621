//! Contact laws, composed from sub-models so that a scene pays only for what it uses.
//!
//! After MercuryDPM (`Interaction<Normal, Friction, Adhesive>`), LIGGGHTS (`GranStyle<...>`)
//! and LAMMPS's granular sub-models: one trait per sub-model ([`NormalModel`],
//! [`TangentialModel`], [`RollingModel`], [`BridgeModel`], [`ViscousModel`]), zero-sized
//! `No*` types for what a scene leaves out, associated consts (`BEYOND_CONTACT`, ...) for what
//! a sub-model can do. [`Law`] composes one of each; [`LawKind`] is the closed list of the
//! combinations that exist, dispatched once per force evaluation, outside the pair loop
//! (`crate::engine::Simulation`), so only these combinations are monomorphised.
//!
//! Sign conventions (all SI): `normal` n points from body i to body j; overlap δ > 0 means
//! the solids interpenetrate, gap H = −δ; the normal approach velocity v_n = v_rel·n is
//! positive when the bodies approach. A scalar normal force is positive when repulsive; the
//! force on i is −F_n n + F_t (and its opposite on j).

pub mod conventions;
pub mod liquid;
pub mod normal;
pub mod tangential;

pub use conventions::{
    BridgeForce, BridgeRupture, ContactForceRadius, Conventions, FrictionLimit, JkrBreak,
};
pub use liquid::{ExactBridge, NaseViscous, NoBridge, NoViscous, PendularBridge};
pub use normal::{Hertz, Jkr, JkrGeometry, JkrNetLimit};
pub use tangential::{ConstantTorque, ConstantTorqueTwisting, Mindlin, NoFriction, NoRolling};

use crate::material::{Liquid, PairMaterial};
use crate::state::Vec3;
use serde::{Deserialize, Serialize};

/// Geometry and kinematics of one pair at the current instant.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics {
    /// Unit normal from body i to body j (for the wall: minus the wall normal).
    pub normal: Vec3,
    /// Overlap δ = r_i + r_j − |x_j − x_i| (wall: r_i − distance to the plane) [m].
    pub overlap: f64,
    /// Velocity of i's contact point relative to j's [m/s].
    pub relative_velocity: Vec3,
    /// ω_i − ω_j (wall: ω_i) [rad/s].
    pub relative_angular_velocity: Vec3,
    /// R* [m] and m* [kg] (wall: R_i, m_i).
    pub reduced_radius: f64,
    pub reduced_mass: f64,
    /// Radii of the two bodies; `radius_j` is `None` for the wall [m].
    pub radius_i: f64,
    pub radius_j: Option<f64>,
    /// Time step over which history (tangential spring) advances; 0 while only evaluating [s].
    pub dt: f64,
}

impl Kinematics {
    /// Normal approach velocity v_n = v_rel·n, positive when approaching [m/s].
    pub fn normal_velocity(&self) -> f64 {
        self.relative_velocity.dot(&self.normal)
    }

    /// Tangential relative velocity v_t = v_rel − v_n n [m/s].
    pub fn tangential_velocity(&self) -> Vec3 {
        self.relative_velocity - self.normal_velocity() * self.normal
    }

    /// Gap between the surfaces, H = −δ [m].
    pub fn gap(&self) -> f64 {
        -self.overlap
    }
}

/// Liquid held in one bridge, and what each body gave to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bridge {
    /// Bridge volume V = from_i + from_j [m³].
    pub volume: f64,
    /// Liquid given by body i and by body j (0 for the wall) [m³]; returned at rupture.
    pub from_i: f64,
    pub from_j: f64,
    /// Willett rupture separation S_c (eqs 52/53) fixed at formation [m].
    pub rupture_distance: f64,
}

/// Per-contact history, kept apart from material parameters. Idle (default) when the
/// bodies neither touch, nor stay attached, nor share a bridge.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Tangential spring displacement ξ, in the tangent plane [m].
    pub tangential_spring: Vec3,
    /// The normal model is engaged: touching (Hertz) or attached, possibly necking (JKR).
    pub attached: bool,
    /// Last JKR contact radius, a warm start for the next solve [m].
    pub contact_radius: f64,
    /// Liquid bridge, if one exists.
    pub bridge: Option<Bridge>,
}

impl ContactHistory {
    pub fn is_idle(&self) -> bool {
        !self.attached && self.bridge.is_none()
    }
}

/// The normal sub-model's state at this instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalState {
    /// Normal force, elastic plus damping, positive repulsive [N].
    pub force: f64,
    /// Elastic part alone [N].
    pub elastic_force: f64,
    /// Contact radius a [m] (Hertz √(R*δ); JKR from its δ(a)).
    pub contact_radius: f64,
    /// Normal force that the Coulomb and rolling limits scale with [N] (≥ 0).
    pub limit_force: f64,
    /// Tangent stiffness dF/dδ [N/m] and damping coefficient γ_n [kg/s], for dt estimates.
    pub stiffness: f64,
    pub damping: f64,
}

/// Everything a law needs to move liquid between bodies and bridges.
pub struct LiquidAccount<'a> {
    /// Free liquid of every particle [m³].
    pub free: &'a mut [f64],
    /// Liquid each particle gives to one bridge (16 % of its initial surface liquid) [m³].
    pub share: &'a [f64],
    pub i: usize,
    /// `None` for the wall (which holds and gives no liquid).
    pub j: Option<usize>,
}

/// Normal contact sub-model.
pub trait NormalModel: Copy + Send + Sync {
    /// Whether it acts at negative overlap (JKR necking).
    const BEYOND_CONTACT: bool;
    /// Whether contacts are adhesive bonds (listed as bonds, e.g. for the damage ratio).
    const ADHESIVE: bool;
    /// Updates `history.attached` and returns the state, `None` when not engaged.
    fn normal(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
    ) -> Option<NormalState>;
    /// Largest gap at which an engaged contact can still act [m].
    fn range(&self, p: &PairMaterial, reduced_radius: f64) -> f64;
}

/// Tangential (sliding) sub-model: force on i [N].
pub trait TangentialModel: Copy + Send + Sync {
    fn tangential(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        n: &NormalState,
        history: &mut ContactHistory,
    ) -> Vec3;
}

/// Rolling resistance sub-model: torque on i [N·m] (its opposite acts on j).
pub trait RollingModel: Copy + Send + Sync {
    fn rolling(&self, k: &Kinematics, p: &PairMaterial, n: &NormalState) -> Vec3;
}

/// Liquid-bridge (static capillary) sub-model. Its life cycle (formation, rupture: liquid
/// moves between bodies) runs in a sequential pass in (i, j) order before the force pass,
/// so the force pass touches only its own pair and can run in parallel.
pub trait BridgeModel: Copy + Send + Sync {
    /// Whether a bridge acts across a gap.
    const BEYOND_CONTACT: bool;
    /// Whether [`BridgeModel::update`] may change `history` or the liquid at surface gap
    /// `gap` (= [`Kinematics::gap`]); where it is false, `update` is a no-op (so the engine
    /// can find the events in parallel and run only those in its sequential pass).
    fn pending(&self, gap: f64, history: &ContactHistory) -> bool;
    /// Forms or ruptures the bridge in `history`, moving liquid through `account`.
    fn update(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
        account: &mut LiquidAccount,
    );
    /// Attractive capillary force magnitude of the current bridge [N] (≥ 0; 0 without one).
    fn capillary(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        liquid: &Liquid,
        history: &ContactHistory,
    ) -> f64;
}

/// Viscous (lubrication) sub-model, acting while a bridge exists.
pub trait ViscousModel: Copy + Send + Sync {
    /// Returns (normal force, positive repulsive [N]; tangential force on i [N]).
    fn viscous(&self, k: &Kinematics, liquid: &Liquid) -> (f64, Vec3);
    /// Damping coefficient c [kg/s] of the normal part at the current gap, for dt estimates.
    fn normal_damping(&self, k: &Kinematics, liquid: &Liquid) -> f64;
    /// Damping coefficient c_t [kg/s] of the tangential part (F_t = −c_t v_t).
    fn tangential_damping(&self, _k: &Kinematics, _liquid: &Liquid) -> f64 {
        0.0
    }
}

/// Force and torques of one pair on body i.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairForce {
    /// Total force on i [N] (−this on j).
    pub force: Vec3,
    /// Tangential part of `force`, applied at the contact point (torque lever arms) [N].
    pub tangential: Vec3,
    /// Rolling-resistance torque on i [N·m] (−this on j).
    pub rolling_torque: Vec3,
    /// Stiffness [N/m] and normal damping [kg/s] active in this pair now (dt estimate).
    pub stiffness: f64,
    pub damping: f64,
    /// Viscous (lubrication) part of the damping, normal c_n (included in `damping`) and
    /// tangential c_t [kg/s]: the engine's [`crate::engine::ViscousIntegration`] needs them.
    pub viscous_normal: f64,
    pub viscous_tangential: f64,
}

/// A composed contact law: normal, then tangential and rolling (which read the normal
/// state), then the bridge and its viscous force (MercuryDPM's order).
#[derive(Debug, Clone, Copy, Default)]
pub struct Law<N, T, R, B, V> {
    pub normal: N,
    pub tangential: T,
    pub rolling: R,
    pub bridge: B,
    pub viscous: V,
}

/// What the engine's pair loop calls.
pub trait PairLaw: Sync {
    /// Whether any part acts across a gap (the neighbour range must then cover it).
    const BEYOND_CONTACT: bool;
    const ADHESIVE: bool;
    const WET: bool;
    /// Whether [`PairLaw::update_bridge`] may do anything at this gap (false: a no-op).
    fn bridge_pending(&self, gap: f64, history: &ContactHistory) -> bool;
    /// Bridge life cycle (sequential pass, fixed (i, j) order); a no-op for dry laws.
    fn update_bridge(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
        account: &mut LiquidAccount,
    );
    /// Force and torques of one pair; touches only this pair's history.
    fn pair(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        liquid: &Liquid,
        history: &mut ContactHistory,
    ) -> PairForce;
    /// Largest gap of an engaged dry contact (JKR necking) [m]; bridges are ranged separately.
    fn dry_range(&self, p: &PairMaterial, reduced_radius: f64) -> f64;
}

impl<N, T, R, B, V> PairLaw for Law<N, T, R, B, V>
where
    N: NormalModel,
    T: TangentialModel,
    R: RollingModel,
    B: BridgeModel,
    V: ViscousModel,
{
    const BEYOND_CONTACT: bool = N::BEYOND_CONTACT || B::BEYOND_CONTACT;
    const ADHESIVE: bool = N::ADHESIVE;
    const WET: bool = B::BEYOND_CONTACT;

    fn bridge_pending(&self, gap: f64, history: &ContactHistory) -> bool {
        self.bridge.pending(gap, history)
    }

    fn update_bridge(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        history: &mut ContactHistory,
        account: &mut LiquidAccount,
    ) {
        self.bridge.update(k, p, history, account);
    }

    fn pair(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        liquid: &Liquid,
        history: &mut ContactHistory,
    ) -> PairForce {
        let mut out = PairForce::default();
        let mut normal_force = 0.0;
        match self.normal.normal(k, p, history) {
            Some(n) => {
                normal_force = n.force;
                out.tangential = self.tangential.tangential(k, p, &n, history);
                out.rolling_torque = self.rolling.rolling(k, p, &n);
                out.stiffness = n.stiffness;
                out.damping = n.damping;
            }
            None => history.tangential_spring = Vec3::zeros(),
        }
        normal_force -= self.bridge.capillary(k, p, liquid, history);
        if history.bridge.is_some() {
            let (f_n, f_t) = self.viscous.viscous(k, liquid);
            normal_force += f_n;
            out.tangential += f_t;
            out.viscous_normal = self.viscous.normal_damping(k, liquid);
            out.viscous_tangential = self.viscous.tangential_damping(k, liquid);
            out.damping += out.viscous_normal;
        }
        out.force = -normal_force * k.normal + out.tangential;
        out
    }

    fn dry_range(&self, p: &PairMaterial, reduced_radius: f64) -> f64 {
        self.normal.range(p, reduced_radius)
    }
}

/// Hertz normal with restitution damping, no friction, no rolling resistance.
pub type HertzFrictionlessLaw = Law<Hertz, NoFriction, NoRolling, NoBridge, NoViscous>;
/// Dry Hertz–Mindlin with rolling resistance.
pub type HertzLaw = Law<Hertz, Mindlin, ConstantTorque, NoBridge, NoViscous>;
/// Dry adhesive JKR with Mindlin friction and rolling resistance (the thesis's dry agglomerate).
pub type DryJkrLaw = Law<Jkr, Mindlin, ConstantTorque, NoBridge, NoViscous>;
/// [`DryJkrLaw`] whose torque also resists twisting, for forming agglomerates to rest.
pub type DryJkrFormationLaw = Law<Jkr, Mindlin, ConstantTorqueTwisting, NoBridge, NoViscous>;
/// [`DryJkrLaw`] with the limits on the net force (sensitivity study only).
pub type DryJkrNetLimitLaw = Law<JkrNetLimit, Mindlin, ConstantTorque, NoBridge, NoViscous>;
/// JKR normal alone (load/unload and sticking checks).
pub type JkrFrictionlessLaw = Law<Jkr, NoFriction, NoRolling, NoBridge, NoViscous>;
/// Hertz–Mindlin, rolling, pendular bridges and Nase lubrication (the thesis's wet agglomerate).
pub type WetHertzBridgeLaw = Law<Hertz, Mindlin, ConstantTorque, PendularBridge, NaseViscous>;
/// As [`WetHertzBridgeLaw`] without the viscous force (static-bridge checks).
pub type WetHertzBridgeStaticLaw = Law<Hertz, Mindlin, ConstantTorque, PendularBridge, NoViscous>;
/// Wet, with the exact (Young–Laplace table) capillary force and rupture distance.
pub type WetHertzExactBridgeLaw = Law<Hertz, Mindlin, ConstantTorque, ExactBridge, NaseViscous>;

/// The closed list of contact laws a scene can choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawKind {
    HertzFrictionless,
    Hertz,
    DryJkr,
    JkrFrictionless,
    WetHertzBridge,
    WetHertzBridgeStatic,
    /// Hertz–Mindlin + exact (Young–Laplace table) bridge + Nase viscous force.
    WetHertzExactBridge,
    /// [`LawKind::DryJkr`] with the torque also resisting twisting (formation only).
    DryJkrFormation,
    /// [`LawKind::DryJkr`] with the Coulomb and rolling limits on the net normal force
    /// (sensitivity study). Last: checkpoints store a law by its position in this list.
    DryJkrNetLimit,
}

impl LawKind {
    pub const ALL: [LawKind; 9] = [
        LawKind::HertzFrictionless,
        LawKind::Hertz,
        LawKind::DryJkr,
        LawKind::DryJkrFormation,
        LawKind::DryJkrNetLimit,
        LawKind::JkrFrictionless,
        LawKind::WetHertzBridge,
        LawKind::WetHertzBridgeStatic,
        LawKind::WetHertzExactBridge,
    ];

    pub fn name(self) -> &'static str {
        match self {
            LawKind::HertzFrictionless => "hertz_frictionless",
            LawKind::Hertz => "hertz",
            LawKind::DryJkr => "dry_jkr",
            LawKind::DryJkrFormation => "dry_jkr_formation",
            LawKind::DryJkrNetLimit => "dry_jkr_net_limit",
            LawKind::JkrFrictionless => "jkr_frictionless",
            LawKind::WetHertzBridge => "wet_hertz_bridge",
            LawKind::WetHertzBridgeStatic => "wet_hertz_bridge_static",
            LawKind::WetHertzExactBridge => "wet_hertz_exact_bridge",
        }
    }

    /// Whether contacts of this law are adhesive bonds (JKR).
    pub fn adhesive(self) -> bool {
        matches!(
            self,
            LawKind::DryJkr
                | LawKind::DryJkrFormation
                | LawKind::DryJkrNetLimit
                | LawKind::JkrFrictionless
        )
    }

    /// Whether this law forms liquid bridges.
    pub fn wet(self) -> bool {
        matches!(
            self,
            LawKind::WetHertzBridge | LawKind::WetHertzBridgeStatic | LawKind::WetHertzExactBridge
        )
    }

    /// Whether this law has the Nase viscous force.
    pub fn viscous(self) -> bool {
        matches!(self, LawKind::WetHertzBridge | LawKind::WetHertzExactBridge)
    }
}

/// Calls `visitor` with the concrete law of `kind`: the one dispatch point.
pub trait LawVisitor {
    type Output;
    fn visit<L: PairLaw>(self, law: &L) -> Self::Output;
}

pub fn dispatch<V: LawVisitor>(kind: LawKind, visitor: V) -> V::Output {
    match kind {
        LawKind::HertzFrictionless => visitor.visit(&HertzFrictionlessLaw::default()),
        LawKind::Hertz => visitor.visit(&HertzLaw::default()),
        LawKind::DryJkr => visitor.visit(&DryJkrLaw::default()),
        LawKind::DryJkrFormation => visitor.visit(&DryJkrFormationLaw::default()),
        LawKind::DryJkrNetLimit => visitor.visit(&DryJkrNetLimitLaw::default()),
        LawKind::JkrFrictionless => visitor.visit(&JkrFrictionlessLaw::default()),
        LawKind::WetHertzBridge => visitor.visit(&WetHertzBridgeLaw::default()),
        LawKind::WetHertzBridgeStatic => visitor.visit(&WetHertzBridgeStaticLaw::default()),
        LawKind::WetHertzExactBridge => visitor.visit(&WetHertzExactBridgeLaw::default()),
    }
}

/// Damping coefficient of eqs 6–9: γ = −2 √(5/6) β √(S m*) ≥ 0 for stiffness S [N/m].
pub fn restitution_damping(beta: f64, stiffness: f64, reduced_mass: f64) -> f64 {
    -2.0 * (5.0f64 / 6.0).sqrt() * beta * (stiffness * reduced_mass).sqrt()
}

#[cfg(test)]
mod tests {
    use super::LawKind;

    /// Checkpoints (bincode, `crate::io::checkpoint`) store a law by its position in the
    /// enum: a reordering would make old files decode as another law (a wet file written while
    /// `DryJkrFormation` sat fourth read back as the law without the viscous force). New laws go
    /// last; this pins every position.
    #[test]
    fn checkpointed_law_indices_never_change() {
        let pinned = [
            (LawKind::HertzFrictionless, 0u8),
            (LawKind::Hertz, 1),
            (LawKind::DryJkr, 2),
            (LawKind::JkrFrictionless, 3),
            (LawKind::WetHertzBridge, 4),
            (LawKind::WetHertzBridgeStatic, 5),
            (LawKind::WetHertzExactBridge, 6),
            (LawKind::DryJkrFormation, 7),
            (LawKind::DryJkrNetLimit, 8),
        ];
        assert_eq!(pinned.len(), LawKind::ALL.len());
        for (law, index) in pinned {
            let bytes = bincode::serde::encode_to_vec(law, bincode::config::standard()).unwrap();
            assert_eq!(bytes, vec![index], "{law:?}");
        }
    }
}
