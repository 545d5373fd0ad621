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
//! A sub-model's options are run-time fields read from a [`Conventions`] value
//! ([`SubModel::from_conventions`]); [`dispatch`] builds the law of a kind from them. A law's
//! capabilities ([`Capabilities`]: adhesive, wet, viscous, friction, rolling, the conventions
//! it reads) come from its sub-models' associated consts, through the same [`dispatch`].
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
    BridgeForce, BridgeRupture, ContactForceRadius, Conventions, ConventionsPreset, FrictionLimit,
    JkrBreak,
};
pub use liquid::{NaseViscous, NoBridge, NoViscous, PendularBridge};
pub use normal::{Hertz, Jkr, JkrGeometry};
pub use tangential::{ConstantTorque, ConstantTorqueTwisting, Mindlin, NoFriction, NoRolling};

use crate::material::{Liquid, PairMaterial};
use crate::state::Vec3;
use serde::{Deserialize, Serialize};

/// Geometry and kinematics of one pair at the current instant.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics {
    /// Unit normal from body i to body j (for the wall: minus the wall normal).
    pub normal: Vec3,
    /// Overlap δ = r_i + r_j − |x_j − x_i| (wall: r_i − distance to the plane) \[m\].
    pub overlap: f64,
    /// Velocity of i's contact point relative to j's [m/s].
    pub relative_velocity: Vec3,
    /// ω_i − ω_j (wall: ω_i) [rad/s].
    pub relative_angular_velocity: Vec3,
    /// Reduced radius R* \[m\] (wall: R_i; docs/model.md §1).
    pub reduced_radius: f64,
    /// Reduced mass m* \[kg\] (wall: m_i).
    pub reduced_mass: f64,
    /// Radius of body i \[m\].
    pub radius_i: f64,
    /// Radius of body j, `None` for the wall \[m\].
    pub radius_j: Option<f64>,
    /// Time step over which history (tangential spring) advances; 0 while only evaluating \[s\].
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

    /// Gap between the surfaces, H = −δ \[m\].
    pub fn gap(&self) -> f64 {
        -self.overlap
    }
}

/// Liquid held in one bridge, and what each body gave to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bridge {
    /// Bridge volume V = from_i + from_j \[m³\].
    pub volume: f64,
    /// Liquid given by body i \[m³\]; returned to it at rupture.
    pub from_i: f64,
    /// Liquid given by body j (0 for the wall) \[m³\]; returned to it at rupture.
    pub from_j: f64,
    /// Willett rupture separation S_c (eqs 52/53) fixed at formation \[m\].
    pub rupture_distance: f64,
}

/// Per-contact history, kept apart from material parameters. Idle (default) when the
/// bodies neither touch, nor stay attached, nor share a bridge.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Tangential spring displacement ξ, in the tangent plane \[m\].
    pub tangential_spring: Vec3,
    /// The normal model is engaged: touching (Hertz) or attached, possibly necking (JKR).
    pub attached: bool,
    /// Last JKR contact radius, a warm start for the next solve \[m\].
    pub contact_radius: f64,
    /// Liquid bridge, if one exists.
    pub bridge: Option<Bridge>,
}

impl ContactHistory {
    /// Nothing to remember: not attached and no bridge (the pair can be dropped).
    pub fn is_idle(&self) -> bool {
        !self.attached && self.bridge.is_none()
    }
}

/// The normal sub-model's state at this instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalState {
    /// Normal force, elastic plus damping, positive repulsive \[N\].
    pub force: f64,
    /// Elastic part alone \[N\].
    pub elastic_force: f64,
    /// Contact radius a \[m\] (Hertz √(R*δ); JKR from its δ(a)).
    pub contact_radius: f64,
    /// Normal force that the Coulomb and rolling limits scale with \[N\] (≥ 0).
    pub limit_force: f64,
    /// Normal stiffness S_n = 2E*a [N/m] (eq 8 with the contact radius), for dt estimates.
    pub stiffness: f64,
    /// Normal damping coefficient γ_n [kg/s] (eqs 6–9), for dt estimates.
    pub damping: f64,
    /// The contact is in tension: attached at negative overlap (δ < 0, JKR necking). The
    /// tangential and rolling sub-models' `in_tension` options read it.
    pub tension: bool,
}

/// Everything a law needs to move liquid between bodies and bridges.
pub struct LiquidAccount<'a> {
    /// Free liquid of every particle \[m³\].
    pub free: &'a mut [f64],
    /// Liquid each particle gives to one bridge (16 % of its initial surface liquid) \[m³\].
    pub share: &'a [f64],
    /// Index of body i.
    pub i: usize,
    /// `None` for the wall (which holds and gives no liquid).
    pub j: Option<usize>,
}

/// What every sub-model has: the [`Conventions`] it reads, and its construction from them.
pub trait SubModel: Copy + Send + Sync {
    /// The [`Conventions`] fields (their scene names) this sub-model reads; a law reads the
    /// union over its sub-models ([`Capabilities::conventions`]).
    const CONVENTIONS: &'static [&'static str];
    /// The sub-model with its options taken from `conventions`.
    fn from_conventions(conventions: &Conventions) -> Self;
}

/// Normal contact sub-model.
pub trait NormalModel: SubModel {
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
    /// Largest gap at which an engaged contact can still act \[m\].
    fn range(&self, p: &PairMaterial, reduced_radius: f64) -> f64;
}

/// Tangential (sliding) sub-model: force on i \[N\].
pub trait TangentialModel: SubModel {
    /// Whether it exerts a force at all (false: the law is frictionless).
    const ACTIVE: bool;
    /// Tangential force on i \[N\], given the normal state `n`; advances the spring in
    /// `history` by `k.dt`.
    fn tangential(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        n: &NormalState,
        history: &mut ContactHistory,
    ) -> Vec3;
}

/// Rolling resistance sub-model: torque on i [N·m] (its opposite acts on j).
pub trait RollingModel: SubModel {
    /// Whether it exerts a torque at all (false: no rolling resistance).
    const ACTIVE: bool;
    /// Rolling-resistance torque on i [N·m], given the normal state `n`.
    fn rolling(&self, k: &Kinematics, p: &PairMaterial, n: &NormalState) -> Vec3;
}

/// Liquid-bridge (static capillary) sub-model. Its life cycle (formation, rupture: liquid
/// moves between bodies) runs in a sequential pass in (i, j) order before the force pass,
/// so the force pass touches only its own pair and can run in parallel.
pub trait BridgeModel: SubModel {
    /// Whether a bridge acts across a gap (true: the law is wet).
    const BEYOND_CONTACT: bool;
    /// An upper bound of the rupture distance \[m\] of a bridge of at most `volume` \[m³\], contact
    /// angle at most `contact_angle` \[rad\], between bodies of radius at least `min_radius`
    /// (any pair or the wall); 0 without bridges. The neighbour range must cover it.
    fn range(&self, volume: f64, contact_angle: f64, min_radius: f64) -> f64;
    /// Rupture distance \[m\] it gives a bridge of `volume` between bodies of radii `r_i` and
    /// `r_j` (`None`: the wall); `None` without bridges.
    fn rupture(&self, r_i: f64, r_j: Option<f64>, volume: f64, contact_angle: f64) -> Option<f64>;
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
    /// Attractive capillary force magnitude of the current bridge \[N\] (≥ 0; 0 without one).
    fn capillary(
        &self,
        k: &Kinematics,
        p: &PairMaterial,
        liquid: &Liquid,
        history: &ContactHistory,
    ) -> f64;
}

/// Viscous (lubrication) sub-model, acting while a bridge exists.
pub trait ViscousModel: SubModel {
    /// Whether it exerts a force at all (false: no viscous force).
    const ACTIVE: bool;
    /// Returns (normal force, positive repulsive \[N\]; tangential force on i \[N\]).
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
    /// Total force on i \[N\] (−this on j).
    pub force: Vec3,
    /// Tangential part of `force`, applied at the contact point (torque lever arms) \[N\].
    pub tangential: Vec3,
    /// Rolling-resistance torque on i [N·m] (−this on j).
    pub rolling_torque: Vec3,
    /// Normal stiffness active in this pair now [N/m] (dt estimate).
    pub stiffness: f64,
    /// Normal damping active in this pair now, dashpot and viscous [kg/s] (dt estimate).
    pub damping: f64,
    /// Viscous (lubrication) normal damping c_n [kg/s], included in `damping`: the engine's
    /// [`crate::engine::ViscousIntegration`] needs it.
    pub viscous_normal: f64,
    /// Viscous tangential damping c_t [kg/s] (F_t = −c_t v_t).
    pub viscous_tangential: f64,
}

/// A composed contact law: normal, then tangential and rolling (which read the normal
/// state), then the bridge and its viscous force (MercuryDPM's order).
#[derive(Debug, Clone, Copy, Default)]
pub struct Law<N, T, R, B, V> {
    /// Normal force (Hertz or JKR; docs/model.md §2).
    pub normal: N,
    /// Tangential force (Mindlin, or none).
    pub tangential: T,
    /// Rolling resistance (constant torque, or none).
    pub rolling: R,
    /// Liquid bridge (pendular, or none; docs/model.md §3).
    pub bridge: B,
    /// Viscous lubrication (Nase, or none).
    pub viscous: V,
}

/// What the engine's pair loop calls.
pub trait PairLaw: Sync {
    /// Whether any part acts across a gap (the neighbour range must then cover it).
    const BEYOND_CONTACT: bool;
    /// Attached contacts are adhesive bonds (the normal model's [`NormalModel::ADHESIVE`]).
    const ADHESIVE: bool;
    /// It forms liquid bridges ([`BridgeModel::BEYOND_CONTACT`]).
    const WET: bool;
    /// It has a viscous force ([`ViscousModel::ACTIVE`]).
    const VISCOUS: bool;
    /// It has a tangential force ([`TangentialModel::ACTIVE`]).
    const FRICTION: bool;
    /// It has a rolling torque ([`RollingModel::ACTIVE`]).
    const ROLLING: bool;
    /// The [`Conventions`] fields it reads: its sub-models' [`SubModel::CONVENTIONS`], those of
    /// the tangential and rolling models (which concern contacts in tension) only where the
    /// normal model acts beyond contact, so that a tension exists.
    fn conventions() -> Vec<&'static str>;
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
    /// Largest gap of an engaged dry contact (JKR necking) \[m\]; bridges are ranged separately.
    fn dry_range(&self, p: &PairMaterial, reduced_radius: f64) -> f64;
    /// [`BridgeModel::range`] of its bridge model (0 for a dry law) \[m\].
    fn bridge_range(&self, volume: f64, contact_angle: f64, min_radius: f64) -> f64;
    /// Rupture distance its bridge model gives a bridge of `volume` between bodies of radii
    /// `r_i` and `r_j` (`None`: the wall) \[m\]; `None` for a dry law.
    fn rupture_distance(
        &self,
        r_i: f64,
        r_j: Option<f64>,
        volume: f64,
        contact_angle: f64,
    ) -> Option<f64>;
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
    const VISCOUS: bool = V::ACTIVE;
    const FRICTION: bool = T::ACTIVE;
    const ROLLING: bool = R::ACTIVE;

    fn conventions() -> Vec<&'static str> {
        let in_tension: &[&[&'static str]] = if N::BEYOND_CONTACT {
            &[T::CONVENTIONS, R::CONVENTIONS]
        } else {
            &[]
        };
        let mut names: Vec<&'static str> = Vec::new();
        for list in [N::CONVENTIONS, B::CONVENTIONS, V::CONVENTIONS]
            .iter()
            .chain(in_tension)
        {
            for name in *list {
                if !names.contains(name) {
                    names.push(name);
                }
            }
        }
        names
    }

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

    #[inline(always)]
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

    fn bridge_range(&self, volume: f64, contact_angle: f64, min_radius: f64) -> f64 {
        self.bridge.range(volume, contact_angle, min_radius)
    }

    fn rupture_distance(
        &self,
        r_i: f64,
        r_j: Option<f64>,
        volume: f64,
        contact_angle: f64,
    ) -> Option<f64> {
        self.bridge.rupture(r_i, r_j, volume, contact_angle)
    }
}

impl<N, T, R, B, V> Law<N, T, R, B, V>
where
    N: NormalModel,
    T: TangentialModel,
    R: RollingModel,
    B: BridgeModel,
    V: ViscousModel,
{
    /// Each sub-model with its options from `conventions`.
    pub fn from_conventions(conventions: &Conventions) -> Self {
        Law {
            normal: N::from_conventions(conventions),
            tangential: T::from_conventions(conventions),
            rolling: R::from_conventions(conventions),
            bridge: B::from_conventions(conventions),
            viscous: V::from_conventions(conventions),
        }
    }
}

/// Hertz normal with restitution damping, no friction, no rolling resistance.
pub type HertzFrictionlessLaw = Law<Hertz, NoFriction, NoRolling, NoBridge, NoViscous>;
/// Dry Hertz–Mindlin with rolling resistance.
pub type HertzLaw = Law<Hertz, Mindlin, ConstantTorque, NoBridge, NoViscous>;
/// Dry adhesive JKR with Mindlin friction and rolling resistance (the thesis's dry agglomerate;
/// `dry_jkr_net_limit` too, with its preset conventions).
pub type DryJkrLaw = Law<Jkr, Mindlin, ConstantTorque, NoBridge, NoViscous>;
/// [`DryJkrLaw`] whose torque also resists twisting, for forming agglomerates to rest.
pub type DryJkrFormationLaw = Law<Jkr, Mindlin, ConstantTorqueTwisting, NoBridge, NoViscous>;
/// JKR normal alone (load/unload and sticking checks).
pub type JkrFrictionlessLaw = Law<Jkr, NoFriction, NoRolling, NoBridge, NoViscous>;
/// Hertz–Mindlin, rolling, pendular bridges and Nase lubrication (the thesis's wet agglomerate;
/// `wet_hertz_exact_bridge` too, with its preset conventions).
pub type WetHertzBridgeLaw = Law<Hertz, Mindlin, ConstantTorque, PendularBridge, NaseViscous>;
/// As [`WetHertzBridgeLaw`] without the viscous force (static-bridge checks).
pub type WetHertzBridgeStaticLaw = Law<Hertz, Mindlin, ConstantTorque, PendularBridge, NoViscous>;

/// The closed list of contact laws a scene can choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawKind {
    /// Hertz with restitution damping alone ([`HertzFrictionlessLaw`]).
    HertzFrictionless,
    /// Dry Hertz–Mindlin with rolling resistance ([`HertzLaw`]).
    Hertz,
    /// The thesis's dry law: JKR, Mindlin, rolling resistance ([`DryJkrLaw`]).
    DryJkr,
    /// JKR normal force alone ([`JkrFrictionlessLaw`]).
    JkrFrictionless,
    /// The thesis's wet law: Hertz–Mindlin, rolling, pendular bridges, Nase lubrication
    /// ([`WetHertzBridgeLaw`]).
    WetHertzBridge,
    /// [`LawKind::WetHertzBridge`] without the viscous force ([`WetHertzBridgeStaticLaw`]).
    WetHertzBridgeStatic,
    /// [`LawKind::WetHertzBridge`] whose preset conventions take the bridge force and rupture
    /// from the exact Young–Laplace table ([`LawKind::preset_conventions`]).
    WetHertzExactBridge,
    /// [`LawKind::DryJkr`] with the torque also resisting twisting (formation only).
    DryJkrFormation,
    /// [`LawKind::DryJkr`] whose preset conventions put the Coulomb and rolling limits on the
    /// net normal force (sensitivity study; [`LawKind::preset_conventions`]). Last:
    /// checkpoints store a law by its position in this list.
    DryJkrNetLimit,
}

impl LawKind {
    /// Every law kind (the JKR variants beside `DryJkr`; not the checkpoint order).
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

    /// Its scene name (`dry_jkr`, ...), as serde writes it.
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

    /// What this law's sub-models can do, from their associated consts.
    pub fn capabilities(self) -> Capabilities {
        struct Of;
        impl LawVisitor for Of {
            type Output = Capabilities;
            fn visit<L: PairLaw>(self, _law: &L) -> Capabilities {
                Capabilities {
                    adhesive: L::ADHESIVE,
                    wet: L::WET,
                    viscous: L::VISCOUS,
                    friction: L::FRICTION,
                    rolling: L::ROLLING,
                    beyond_contact: L::BEYOND_CONTACT,
                    conventions: L::conventions(),
                }
            }
        }
        // The structure, hence the capabilities, does not depend on the conventions.
        dispatch(self, &Conventions::THESIS, Of)
    }

    /// Whether contacts of this law are adhesive bonds (JKR).
    pub fn adhesive(self) -> bool {
        self.capabilities().adhesive
    }

    /// Whether this law forms liquid bridges.
    pub fn wet(self) -> bool {
        self.capabilities().wet
    }

    /// Whether this law has a viscous (lubrication) force.
    pub fn viscous(self) -> bool {
        self.capabilities().viscous
    }

    /// Whether this law has a tangential (sliding friction) force.
    pub fn has_friction(self) -> bool {
        self.capabilities().friction
    }

    /// Whether this law has rolling resistance.
    pub fn has_rolling(self) -> bool {
        self.capabilities().rolling
    }

    /// Whether this law reads the [`Conventions`] field `name` (its scene name, e.g.
    /// `"jkr_break"`): a scene that sets a convention its law does not read is refused.
    pub fn reads_convention(self, name: &str) -> bool {
        self.capabilities().conventions.contains(&name)
    }

    /// Whether this law reads the JKR options (`friction_limit`, `dashpot_in_tension`,
    /// `jkr_break`; `tangential_in_tension` where it has friction or rolling).
    pub fn uses_jkr(self) -> bool {
        self.reads_convention("jkr_break")
    }

    /// Whether this law reads the bridge options (`contact_force_radius`, `bridge_force`,
    /// `bridge_rupture`).
    pub fn uses_bridge(self) -> bool {
        self.reads_convention("bridge_rupture")
    }
}

/// What a law can do, derived from its sub-models ([`LawKind::capabilities`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Capabilities {
    /// Attached contacts are adhesive bonds (JKR).
    pub adhesive: bool,
    /// It forms liquid bridges.
    pub wet: bool,
    /// It has a viscous force.
    pub viscous: bool,
    /// It has a tangential force.
    pub friction: bool,
    /// It has rolling resistance.
    pub rolling: bool,
    /// Some part acts across a gap (the neighbour range must cover it).
    pub beyond_contact: bool,
    /// The [`Conventions`] fields it reads (scene names), in sub-model order.
    pub conventions: Vec<&'static str>,
}

/// Calls `visitor` with the concrete law of `kind`: the one dispatch point.
pub trait LawVisitor {
    /// What the visit returns.
    type Output;
    /// Called once with the concrete law.
    fn visit<L: PairLaw>(self, law: &L) -> Self::Output;
}

/// The kind gives the structure (which sub-models), `conventions` their options; the preset
/// laws `dry_jkr_net_limit` and `wet_hertz_exact_bridge` share the structure of `dry_jkr` and
/// `wet_hertz_bridge` and differ only by their [`LawKind::preset_conventions`], so with the
/// same conventions they are the same law, bit for bit.
pub fn dispatch<V: LawVisitor>(kind: LawKind, conventions: &Conventions, visitor: V) -> V::Output {
    let c = conventions;
    match kind {
        LawKind::HertzFrictionless => visitor.visit(&HertzFrictionlessLaw::from_conventions(c)),
        LawKind::Hertz => visitor.visit(&HertzLaw::from_conventions(c)),
        LawKind::DryJkr | LawKind::DryJkrNetLimit => visitor.visit(&DryJkrLaw::from_conventions(c)),
        LawKind::DryJkrFormation => visitor.visit(&DryJkrFormationLaw::from_conventions(c)),
        LawKind::JkrFrictionless => visitor.visit(&JkrFrictionlessLaw::from_conventions(c)),
        LawKind::WetHertzBridge | LawKind::WetHertzExactBridge => {
            visitor.visit(&WetHertzBridgeLaw::from_conventions(c))
        }
        LawKind::WetHertzBridgeStatic => {
            visitor.visit(&WetHertzBridgeStaticLaw::from_conventions(c))
        }
    }
}

/// Damping coefficient of eqs 6–9: γ = −2 √(5/6) β √(S m*) ≥ 0 for stiffness S [N/m].
pub fn restitution_damping(beta: f64, stiffness: f64, reduced_mass: f64) -> f64 {
    -2.0 * (5.0f64 / 6.0).sqrt() * beta * (stiffness * reduced_mass).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The capabilities derived from the sub-models, law by law (formerly hand-kept lists).
    #[test]
    fn capabilities_follow_the_sub_models() {
        use LawKind::*;
        // (law, adhesive, wet, viscous, friction, rolling)
        let expected = [
            (HertzFrictionless, false, false, false, false, false),
            (Hertz, false, false, false, true, true),
            (DryJkr, true, false, false, true, true),
            (DryJkrFormation, true, false, false, true, true),
            (DryJkrNetLimit, true, false, false, true, true),
            (JkrFrictionless, true, false, false, false, false),
            (WetHertzBridge, false, true, true, true, true),
            (WetHertzBridgeStatic, false, true, false, true, true),
            (WetHertzExactBridge, false, true, true, true, true),
        ];
        assert_eq!(expected.len(), LawKind::ALL.len());
        for (law, adhesive, wet, viscous, friction, rolling) in expected {
            assert_eq!(law.adhesive(), adhesive, "{law:?}");
            assert_eq!(law.wet(), wet, "{law:?}");
            assert_eq!(law.viscous(), viscous, "{law:?}");
            assert_eq!(law.has_friction(), friction, "{law:?}");
            assert_eq!(law.has_rolling(), rolling, "{law:?}");
            assert_eq!(law.uses_jkr(), adhesive, "{law:?}");
            assert_eq!(law.uses_bridge(), wet, "{law:?}");
            assert_eq!(
                law.capabilities().beyond_contact,
                adhesive || wet,
                "{law:?}"
            );
            let c = law.capabilities().conventions;
            assert_eq!(c.contains(&"tangential_in_tension"), adhesive && friction);
            assert_eq!(c.contains(&"viscous_in_overlap"), viscous);
        }
    }

    /// Every convention a sub-model says it reads is a field of [`Conventions`] (by its scene
    /// name), and every field is read by some law.
    #[test]
    fn convention_names_are_fields() {
        let value = serde_json::to_value(Conventions::THESIS).unwrap();
        let fields: Vec<&str> = value
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        let mut read = Vec::new();
        for law in LawKind::ALL {
            for name in law.capabilities().conventions {
                assert!(fields.contains(&name), "{law:?} reads {name}, not a field");
                read.push(name);
            }
        }
        for field in fields {
            assert!(read.contains(&field), "no law reads {field}");
        }
    }

    /// The preset laws are their base laws: the same structure, built from the conventions.
    #[test]
    fn presets_share_their_base_structure() {
        struct Name;
        impl LawVisitor for Name {
            type Output = &'static str;
            fn visit<L: PairLaw>(self, _law: &L) -> &'static str {
                std::any::type_name::<L>()
            }
        }
        let name = |law| dispatch(law, &Conventions::THESIS, Name);
        assert_eq!(name(LawKind::DryJkrNetLimit), name(LawKind::DryJkr));
        assert_eq!(
            name(LawKind::WetHertzExactBridge),
            name(LawKind::WetHertzBridge)
        );
        assert_ne!(name(LawKind::DryJkr), name(LawKind::DryJkrFormation));
        let net = LawKind::DryJkrNetLimit.preset_conventions();
        assert_eq!(
            DryJkrLaw::from_conventions(&net).normal.friction_limit,
            FrictionLimit::Net
        );
        let exact = LawKind::WetHertzExactBridge.preset_conventions();
        let bridge = WetHertzBridgeLaw::from_conventions(&exact).bridge;
        assert_eq!(
            (bridge.force, bridge.rupture),
            (BridgeForce::Exact, BridgeRupture::Exact)
        );
        assert_eq!(
            WetHertzBridgeLaw::default().bridge,
            PendularBridge::default()
        );
    }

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
