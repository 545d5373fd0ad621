//! Pendular liquid bridge at constant volume (thesis 2.2, 3.3.2) and Nase viscous lubrication.

use super::{
    Bridge, BridgeForce, BridgeModel, BridgeRupture, ContactForceRadius, ContactHistory,
    Conventions, Kinematics, LiquidAccount, SubModel, ViscousModel,
};
use crate::capillary::closed_form as cf;
use crate::capillary::table::CapillaryTable;
use crate::material::{Liquid, PairMaterial};
use crate::state::Vec3;
use std::f64::consts::PI;

/// No liquid bridge.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoBridge;

impl SubModel for NoBridge {
    const CONVENTIONS: &'static [&'static str] = &[];
    fn from_conventions(_c: &Conventions) -> Self {
        NoBridge
    }
}

impl BridgeModel for NoBridge {
    const BEYOND_CONTACT: bool = false;
    fn range(&self, _volume: f64, _contact_angle: f64, _min_radius: f64) -> f64 {
        0.0
    }
    fn rupture(
        &self,
        _r_i: f64,
        _r_j: Option<f64>,
        _volume: f64,
        _contact_angle: f64,
    ) -> Option<f64> {
        None
    }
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

pub use crate::capillary::closed_form::EQUAL_RADII_TOLERANCE;

/// Constant-volume pendular bridge, particle–particle and particle–wall.
///
/// - Formation at first contact (δ ≥ 0; the nanometre formation distances of eqs 47–50 are
///   neglected, thesis 3.3.2.1). Each particle gives its share (the scene's `bridge_share`,
///   16 %, of its initial surface liquid α_s V_p), capped by the free liquid it still holds:
///   a particle with more than six bridges gives 16 % to each of its first six (in the
///   engine's fixed (i, j) order), the remaining 4 % to the seventh and nothing to later
///   ones. The wall gives nothing. A pair that gives no liquid forms no bridge.
/// - Rupture when H > S_c, the distance fixed at formation. Each body takes back what it
///   gave, so liquid is conserved exactly.
///
/// Its options (one [`Conventions`] each):
///
/// - `bridge_force` ([`BridgeForce`]):
///   - `Rabinovich`: in contact (δ ≥ 0) 2πRγ cos θ (eq 60, R from `contact_force_radius`), or
///     4πR_iγ cos θ for the wall (eq 59), attractive; across a gap 0 < H ≤ S_c Rabinovich et
///     al. 2005, eq 43 (pair, R of eq 45) or eq 33 (wall, R_i);
///   - `Exact`: the exact Young–Laplace solution, through the shipped table
///     ([`CapillaryTable::builtin`], interpolated in V*, S/S_c, θ and size ratio; built once
///     with GSL), in contact too (the exact force at touching, not eq 59/60), so
///     `contact_force_radius` does not apply; paper/young_laplace/ says how they differ;
/// - `contact_force_radius` ([`ContactForceRadius`]), R of eq 60 for a pair: eq 45's capillary
///   radius 2R_iR_j/(R_i + R_j) = 2R*, or R* ("R_eff" as printed); the wall keeps eq 59,
///   printed with R_i explicitly;
/// - `bridge_rupture` ([`BridgeRupture`]): Willett et al. 2000, eq 53 for equal spheres,
///   eq 52 with ρ = R_small/R_large for unequal ones and with ρ = 0 and R = 2R_i for the wall;
///   Lian et al. 1993, eq 51, S_c = (1 + θ/2)V*^{1/3}R with R of eq 45 (wall: 2R_i); or the
///   exact fold from the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PendularBridge {
    /// R of eq 60 for a pair in contact (the `contact_force_radius` convention).
    pub contact_force_radius: ContactForceRadius,
    /// Static bridge force law (the `bridge_force` convention).
    pub force: BridgeForce,
    /// Rupture distance law (the `bridge_rupture` convention).
    pub rupture: BridgeRupture,
}

impl Default for PendularBridge {
    fn default() -> Self {
        PendularBridge::from_conventions(&Conventions::THESIS)
    }
}

impl SubModel for PendularBridge {
    const CONVENTIONS: &'static [&'static str] =
        &["contact_force_radius", "bridge_force", "bridge_rupture"];

    fn from_conventions(c: &Conventions) -> Self {
        PendularBridge {
            contact_force_radius: c.contact_force_radius,
            force: c.bridge_force,
            rupture: c.bridge_rupture,
        }
    }
}

impl PendularBridge {
    /// Capillary radius of eq 45 (wall: 2R_i) \[m\].
    pub fn capillary_radius(k: &Kinematics) -> f64 {
        cf::capillary_radius(k.radius_i, k.radius_j)
    }

    /// Willett rupture distance of a bridge of `volume` between these bodies (eqs 52/53) \[m\].
    pub fn willett_rupture_distance(
        r_i: f64,
        r_j: Option<f64>,
        volume: f64,
        contact_angle: f64,
    ) -> f64 {
        cf::willett_rupture(r_i, r_j, volume, contact_angle)
    }

    /// This model's rupture distance of a bridge of `volume` between these bodies \[m\].
    pub fn rupture_distance(
        &self,
        r_i: f64,
        r_j: Option<f64>,
        volume: f64,
        contact_angle: f64,
    ) -> f64 {
        match self.rupture {
            BridgeRupture::Willett => {
                Self::willett_rupture_distance(r_i, r_j, volume, contact_angle)
            }
            BridgeRupture::Lian => {
                cf::lian_rupture(cf::capillary_radius(r_i, r_j), volume, contact_angle)
            }
            BridgeRupture::Exact => {
                CapillaryTable::builtin().rupture_distance(r_i, r_j, volume, contact_angle)
            }
        }
    }

    /// Attractive static force \[N\] of a bridge of `volume` at `gap` (≤ 0: in contact).
    pub fn static_force(
        &self,
        k: &Kinematics,
        volume: f64,
        gap: f64,
        theta: f64,
        gamma: f64,
    ) -> f64 {
        self.static_force_cos(k, volume, gap, theta, theta.cos(), gamma)
    }

    /// [`Self::static_force`] given cos θ too: the pair loop's form, cos θ from the pair's
    /// material; it enters the in-contact force (eq 60), the common case (the same bits).
    #[inline(always)]
    pub fn static_force_cos(
        &self,
        k: &Kinematics,
        volume: f64,
        gap: f64,
        theta: f64,
        cos_theta: f64,
        gamma: f64,
    ) -> f64 {
        match self.force {
            BridgeForce::Exact => {
                CapillaryTable::builtin().force(k.radius_i, k.radius_j, volume, gap, theta, gamma)
            }
            BridgeForce::Rabinovich if gap <= 0.0 => {
                let radius = match (self.contact_force_radius, k.radius_j) {
                    (ContactForceRadius::Reduced, Some(_)) => k.reduced_radius,
                    _ => Self::capillary_radius(k),
                };
                cf::contact_force_cos(radius, cos_theta, gamma)
            }
            BridgeForce::Rabinovich => match k.radius_j {
                Some(_) => cf::rabinovich_sphere_sphere(
                    Self::capillary_radius(k),
                    volume,
                    gap,
                    theta,
                    gamma,
                ),
                None => cf::rabinovich_sphere_plate(k.radius_i, volume, gap, theta, gamma),
            },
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
            self.rupture_distance(k.radius_i, k.radius_j, volume, p.contact_angle)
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
            Some(b) => self.static_force_cos(
                k,
                b.volume,
                k.gap(),
                p.contact_angle,
                p.cos_contact_angle,
                liquid.surface_tension,
            ),
            None => 0.0,
        }
    }

    /// Willett's eqs 52/53 are ≤ (1 + θ/2)(V^{1/3} + 0.1 V^{2/3}/R) with R ≥ `min_radius` for
    /// any pair or the wall, and Lian's eq 51 is below it; the exact fold differs from
    /// Willett's fit by −9 … +4 % over θ ≤ 40°, size ratios 1–4 and the plate
    /// (paper/young_laplace/rupture_map.md): 25 % margin.
    fn rupture(&self, r_i: f64, r_j: Option<f64>, volume: f64, contact_angle: f64) -> Option<f64> {
        Some(self.rupture_distance(r_i, r_j, volume, contact_angle))
    }

    fn range(&self, volume: f64, contact_angle: f64, min_radius: f64) -> f64 {
        let margin = match self.rupture {
            BridgeRupture::Exact => 1.25,
            BridgeRupture::Willett | BridgeRupture::Lian => 1.0,
        };
        margin
            * (1.0 + 0.5 * contact_angle)
            * (volume.cbrt() + 0.1 * volume.powf(2.0 / 3.0) / min_radius)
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

/// No viscous force.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoViscous;

impl SubModel for NoViscous {
    const CONVENTIONS: &'static [&'static str] = &[];
    fn from_conventions(_c: &Conventions) -> Self {
        NoViscous
    }
}

impl ViscousModel for NoViscous {
    const ACTIVE: bool = false;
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
/// with H = max(gap, H_min), H_min = 10⁻³ R* (3.3.2.2). The radius is the reduced radius R*
/// of the contact mechanics (Reynolds lubrication: 6πμR*²v/h for two spheres; LIGGGHTS's
/// viscous term uses R* too), not the capillary radius of eq 45. `in_overlap` (the
/// `viscous_in_overlap` convention): whether it acts while the solids overlap (δ > 0), with
/// H = H_min there (the thesis, 3.3.2.2), or only across a gap (the lubrication film is
/// squeezed out at contact, as in codes that switch it off with the Hertz force on).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NaseViscous {
    /// Whether the force acts while the solids overlap, with H = H_min (the
    /// `viscous_in_overlap` convention).
    pub in_overlap: bool,
}

impl Default for NaseViscous {
    fn default() -> Self {
        NaseViscous::from_conventions(&Conventions::THESIS)
    }
}

impl SubModel for NaseViscous {
    const CONVENTIONS: &'static [&'static str] = &["viscous_in_overlap"];
    fn from_conventions(c: &Conventions) -> Self {
        NaseViscous {
            in_overlap: c.viscous_in_overlap,
        }
    }
}

impl NaseViscous {
    /// Nase's tangential coefficient of eq 56, 8/15 ln(R*/H) + 0.9588 (dimensionless), at
    /// `r_over_h` = R*/H: the one definition, for the force, its damping and the engine's
    /// stable-step bound.
    #[inline]
    pub fn tangential_coefficient(r_over_h: f64) -> f64 {
        8.0 / 15.0 * r_over_h.ln() + 0.9588
    }

    /// Lubrication gap H = max(gap, H_min) \[m\].
    pub fn clamped_gap(k: &Kinematics, liquid: &Liquid) -> f64 {
        k.gap().max(liquid.min_separation_ratio * k.reduced_radius)
    }

    /// Whether the force acts at this overlap.
    fn acts(&self, k: &Kinematics) -> bool {
        self.in_overlap || k.overlap <= 0.0
    }
}

impl ViscousModel for NaseViscous {
    const ACTIVE: bool = true;

    fn viscous(&self, k: &Kinematics, liquid: &Liquid) -> (f64, Vec3) {
        if !self.acts(k) {
            return (0.0, Vec3::zeros());
        }
        let r = k.reduced_radius;
        let h = Self::clamped_gap(k, liquid);
        let base = 6.0 * PI * liquid.viscosity * r;
        let normal = base * k.normal_velocity() * r / h;
        let tangential = -Self::tangential_coefficient(r / h) * base * k.tangential_velocity();
        (normal, tangential)
    }

    fn normal_damping(&self, k: &Kinematics, liquid: &Liquid) -> f64 {
        if !self.acts(k) {
            return 0.0;
        }
        let r = k.reduced_radius;
        6.0 * PI * liquid.viscosity * r * r / Self::clamped_gap(k, liquid)
    }

    fn tangential_damping(&self, k: &Kinematics, liquid: &Liquid) -> f64 {
        if !self.acts(k) {
            return 0.0;
        }
        let r = k.reduced_radius;
        let h = Self::clamped_gap(k, liquid);
        Self::tangential_coefficient(r / h) * 6.0 * PI * liquid.viscosity * r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const GAMMA: f64 = 0.073;
    const THETA: f64 = 5.0 * PI / 180.0;

    fn kinematics(r_i: f64, r_j: Option<f64>, overlap: f64) -> Kinematics {
        Kinematics {
            normal: Vec3::z(),
            overlap,
            relative_velocity: Vec3::new(0.05, 0.0, 0.1),
            relative_angular_velocity: Vec3::zeros(),
            reduced_radius: crate::material::reduced_radius(r_i, r_j),
            reduced_mass: 1e-12,
            radius_i: r_i,
            radius_j: r_j,
            dt: 0.0,
        }
    }

    fn bridge(conventions: Conventions) -> PendularBridge {
        PendularBridge::from_conventions(&conventions)
    }

    /// A bridge of the thesis: each 11 µm particle gives 16 % of α_s = 0.1 % of its volume.
    fn thesis_volume(r: f64) -> f64 {
        2.0 * 0.16 * 1e-3 * 4.0 / 3.0 * PI * r.powi(3)
    }

    /// Eq 60 with R* halves the in-contact force of equal spheres against eq 45's R = 2R*;
    /// the wall keeps eq 59 (4πR_iγ cos θ) and the force across a gap (eq 43) is unchanged.
    #[test]
    fn contact_force_radius_convention() {
        let r = 11e-6;
        let v = thesis_volume(r);
        let capillary = PendularBridge::default();
        let reduced = bridge(Conventions {
            contact_force_radius: ContactForceRadius::Reduced,
            ..Conventions::THESIS
        });
        let k = kinematics(r, Some(r), 1e-9);
        let f_capillary = capillary.static_force(&k, v, k.gap(), THETA, GAMMA);
        let f_reduced = reduced.static_force(&k, v, k.gap(), THETA, GAMMA);
        assert_relative_eq!(
            f_capillary,
            2.0 * PI * r * GAMMA * THETA.cos(),
            max_relative = 1e-15
        );
        assert_relative_eq!(f_reduced, 0.5 * f_capillary, max_relative = 1e-15);
        let wall = kinematics(r, None, 1e-9);
        let f_wall = reduced.static_force(&wall, 0.5 * v, wall.gap(), THETA, GAMMA);
        assert_relative_eq!(
            f_wall,
            4.0 * PI * r * GAMMA * THETA.cos(),
            max_relative = 1e-15
        );
        let apart = kinematics(r, Some(r), -100e-9);
        assert_eq!(
            reduced.static_force(&apart, v, apart.gap(), THETA, GAMMA),
            capillary.static_force(&apart, v, apart.gap(), THETA, GAMMA)
        );
    }

    /// Willett and Lian rupture as closed_form's eqs 51–53 (eq 45's R; the wall 2R_i, ρ = 0),
    /// the exact one as the table's; against the exact fold of 11–11 µm at α_s = 0.1 %, θ = 5°
    /// (paper/young_laplace/thesis_conditions.md: S_c = 1243.1 nm, Willett +2.95 %, Lian
    /// +1.82 %), within the table's interpolation.
    #[test]
    fn rupture_conventions() {
        let (r, big) = (11e-6, 22e-6);
        let v = thesis_volume(r);
        let of = |bridge_rupture| {
            bridge(Conventions {
                bridge_rupture,
                ..Conventions::THESIS
            })
        };
        let (willett, lian, exact) = (
            of(BridgeRupture::Willett),
            of(BridgeRupture::Lian),
            of(BridgeRupture::Exact),
        );
        for r_j in [Some(r), Some(big), None] {
            let rc = cf::capillary_radius(r, r_j);
            let expected_willett = match r_j {
                Some(rj) if rj == r => cf::willett_rupture_equal(rc, v, THETA),
                Some(rj) => cf::willett_rupture_unequal(rc, v, THETA, r / rj),
                None => cf::willett_rupture_unequal(2.0 * r, v, THETA, 0.0),
            };
            assert_eq!(willett.rupture_distance(r, r_j, v, THETA), expected_willett);
            assert_eq!(
                lian.rupture_distance(r, r_j, v, THETA),
                cf::lian_rupture(rc, v, THETA)
            );
            assert_eq!(
                exact.rupture_distance(r, r_j, v, THETA),
                CapillaryTable::builtin().rupture_distance(r, r_j, v, THETA)
            );
            // The neighbour-range bound covers every model.
            for model in [willett, lian, exact] {
                assert!(model.rupture_distance(r, r_j, v, THETA) <= model.range(v, THETA, r));
            }
        }
        let s_exact = exact.rupture_distance(r, Some(r), v, THETA);
        assert_relative_eq!(s_exact, 1243.1e-9, max_relative = 5e-3);
        let err =
            |model: PendularBridge| model.rupture_distance(r, Some(r), v, THETA) / s_exact - 1.0;
        assert!((err(willett) - 0.0295).abs() < 3e-3, "{}", err(willett));
        assert!((err(lian) - 0.0182).abs() < 3e-3, "{}", err(lian));
    }

    /// Rabinovich against the exact force of the same bridge (11–11 µm, α_s = 0.1 %, θ = 5°):
    /// paper/young_laplace/thesis_conditions.md states eq 60 at +7.45 % of the exact force at
    /// touching and eq 43 within 12.7 % over S/S_c ∈ [0⁺, 0.99]; the exact model gives the
    /// table's force, in contact its value at touching.
    #[test]
    fn force_conventions() {
        let r = 11e-6;
        let v = thesis_volume(r);
        let rabinovich = PendularBridge::default();
        let exact = bridge(Conventions {
            bridge_force: BridgeForce::Exact,
            ..Conventions::THESIS
        });
        let table = CapillaryTable::builtin();
        let s_c = table.rupture_distance(r, Some(r), v, THETA);
        let touching = kinematics(r, Some(r), 1e-9);
        let f_exact = exact.static_force(&touching, v, touching.gap(), THETA, GAMMA);
        assert_eq!(f_exact, table.force(r, Some(r), v, 0.0, THETA, GAMMA));
        let f_eq60 = rabinovich.static_force(&touching, v, touching.gap(), THETA, GAMMA);
        assert!(
            (f_eq60 / f_exact - 1.0 - 0.0745).abs() < 5e-3,
            "{}",
            f_eq60 / f_exact
        );
        for frac in [0.001, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99] {
            let k = kinematics(r, Some(r), -frac * s_c);
            let a = rabinovich.static_force(&k, v, k.gap(), THETA, GAMMA);
            let b = exact.static_force(&k, v, k.gap(), THETA, GAMMA);
            assert_eq!(b, table.force(r, Some(r), v, k.gap(), THETA, GAMMA));
            assert!(
                (a / b - 1.0).abs() < 0.127 + 5e-3,
                "S/S_c {frac}: {}",
                a / b - 1.0
            );
        }
    }

    /// `viscous_in_overlap` off: no force and no damping while the solids overlap; across a
    /// gap the same as on. On, in overlap, eqs 55/56 at H = H_min.
    #[test]
    fn viscous_in_overlap_convention() {
        let liquid = Liquid::table_3_1();
        let on = NaseViscous::default();
        let off = NaseViscous::from_conventions(&Conventions {
            viscous_in_overlap: false,
            ..Conventions::THESIS
        });
        let r = 11e-6;
        let overlap = kinematics(r, Some(r), 1e-9);
        assert_eq!(off.viscous(&overlap, &liquid), (0.0, Vec3::zeros()));
        assert_eq!(off.normal_damping(&overlap, &liquid), 0.0);
        assert_eq!(off.tangential_damping(&overlap, &liquid), 0.0);
        let (f_n, f_t) = on.viscous(&overlap, &liquid);
        let rs = overlap.reduced_radius;
        let h_min = liquid.min_separation_ratio * rs;
        let base = 6.0 * PI * liquid.viscosity * rs;
        assert_relative_eq!(f_n, base * 0.1 * rs / h_min, max_relative = 1e-12);
        assert_relative_eq!(
            f_t.x,
            -(8.0 / 15.0 * (rs / h_min).ln() + 0.9588) * base * 0.05,
            max_relative = 1e-12
        );
        for gap in [0.0, 1e-9, 100e-9] {
            let k = kinematics(r, Some(r), -gap);
            assert_eq!(off.viscous(&k, &liquid), on.viscous(&k, &liquid));
            assert_eq!(
                off.normal_damping(&k, &liquid),
                on.normal_damping(&k, &liquid)
            );
            assert!(on.normal_damping(&k, &liquid) > 0.0);
        }
    }
}

/// Tests against theory and published numbers: the thesis's printed rupture distances, the
/// limits and symmetries of the bridge laws, the liquid bookkeeping of the life cycle and the
/// Nase coefficients (the module above checks the conventions). Each tolerance states its basis.
#[cfg(test)]
mod theory_tests {
    use super::*;
    use crate::golden::data;
    use approx::assert_relative_eq;

    const GAMMA: f64 = 0.073;
    const THETA: f64 = 5.0 * PI / 180.0;
    const EPS: f64 = f64::EPSILON;

    fn kinematics(r_i: f64, r_j: Option<f64>, overlap: f64, v: Vec3) -> Kinematics {
        Kinematics {
            normal: Vec3::z(),
            overlap,
            relative_velocity: v,
            relative_angular_velocity: Vec3::zeros(),
            reduced_radius: crate::material::reduced_radius(r_i, r_j),
            reduced_mass: 1e-12,
            radius_i: r_i,
            radius_j: r_j,
            dt: 0.0,
        }
    }

    /// What one particle gives a bridge in the thesis: 16 % of its liquid α_s (4/3)πr³.
    fn share(r: f64, liquid_content: f64) -> f64 {
        0.16 * liquid_content * 4.0 / 3.0 * PI * r.powi(3)
    }

    /// The engine's Willett rupture (its equal-radii rule included) against the thesis's
    /// Appendix A.3 (pairs) and A.2 (wall), "Rupture distance / Reff [%]", Reff the eq-45
    /// radius (2r for the wall) and the smaller radius for the unequal pair. Basis: the
    /// printed precision, half a unit in the last digit. Not compared: the 44–11 µm row at
    /// 0.01 % (16.304 printed, 16.3065 by eq 52: the print used π = 3.14, see
    /// paper/tables/appendix_a3_rupture_pair.md) and at 1 % (88 printed, 67.7: a typo for 68);
    /// the wall at 1 % is printed truncated (9.26 for 9.269).
    #[test]
    fn willett_rupture_reproduces_the_thesis_appendices() {
        let mut compared = 0;
        for (file, plate) in [
            ("appendix_a3_rupture_pair.toml", false),
            ("appendix_a2_rupture_wall.toml", true),
        ] {
            for e in data::load(file).values {
                let percent_liquid = e.liquid_content_percent.unwrap();
                let alpha = percent_liquid / 100.0;
                let radii: Vec<f64> = e
                    .radii_um
                    .clone()
                    .unwrap()
                    .iter()
                    .map(|r| r * 1e-6)
                    .collect();
                let (r_i, r_j) = (radii[0], radii.get(1).copied());
                assert_eq!(r_j.is_none(), plate, "{}", e.key);
                let volume = share(r_i, alpha) + r_j.map_or(0.0, |r| share(r, alpha));
                let s = PendularBridge::willett_rupture_distance(r_i, r_j, volume, THETA);
                let scale = match r_j {
                    None => 2.0 * r_i,
                    Some(r_j) if r_j == r_i => r_i,
                    Some(r_j) => r_i.min(r_j),
                };
                let percent = 100.0 * s / scale;
                let printed = e.number();
                let unequal = r_j.is_some_and(|r| r != r_i);
                if unequal && percent_liquid != 0.1 {
                    continue;
                }
                if plate && percent_liquid == 1.0 {
                    assert!(printed.agrees_truncated(percent), "{}: {percent}", e.key);
                } else {
                    assert!(printed.agrees_rounded(percent), "{}: {percent}", e.key);
                }
                compared += 1;
            }
        }
        assert_eq!(compared, 13, "rows compared");
    }

    /// The equal-radii switch (eq 53 below [`EQUAL_RADII_TOLERANCE`], eq 52 above) is
    /// continuous, and the rupture distance is symmetric in the two radii (bit for bit).
    #[test]
    fn willett_equal_radii_switch_is_continuous_and_symmetric() {
        let r = 11e-6;
        let v = share(r, 1e-3) * 2.0;
        let exact_equal = PendularBridge::willett_rupture_distance(r, Some(r), v, THETA);
        assert_eq!(exact_equal, cf::willett_rupture_equal(r, v, THETA));
        for rel in [1e-10, 1e-8, 1e-6] {
            let rj = r * (1.0 + rel);
            let s = PendularBridge::willett_rupture_distance(r, Some(rj), v, THETA);
            assert_eq!(
                s,
                PendularBridge::willett_rupture_distance(rj, Some(r), v, THETA)
            );
            // Basis: eq 52 at ρ = 1 is eq 53 identically (Willett et al. 2000), and dS/dρ and
            // dS/dR are O(S): a radius change of `rel` moves S by a few `rel`.
            assert!(
                (s / exact_equal - 1.0).abs() < 4.0 * rel,
                "Δr/r = {rel}: {s} vs {exact_equal}"
            );
        }
    }

    /// A sphere facing a sphere a million times larger sees nearly a wall: its rupture
    /// distance (eq 52, ρ → 0, R of eq 45 → 2R_i) and its in-contact force (eq 60 with
    /// R → 2R_i, i.e. eq 59) approach the wall's. Basis: both differ from the limit by O(ρ)
    /// with ρ = 1e-6: 1e-5.
    #[test]
    fn a_huge_sphere_is_the_wall_limit() {
        let r = 11e-6;
        let v = share(r, 1e-3);
        let big = Some(1e6 * r);
        let wall = PendularBridge::willett_rupture_distance(r, None, v, THETA);
        let pair = PendularBridge::willett_rupture_distance(r, big, v, THETA);
        assert_relative_eq!(pair, wall, max_relative = 1e-5);
        let law = PendularBridge::default();
        let f_wall = law.static_force(
            &kinematics(r, None, 1e-9, Vec3::zeros()),
            v,
            0.0,
            THETA,
            GAMMA,
        );
        let f_pair = law.static_force(
            &kinematics(r, big, 1e-9, Vec3::zeros()),
            v,
            0.0,
            THETA,
            GAMMA,
        );
        assert_relative_eq!(
            f_wall,
            4.0 * PI * r * GAMMA * THETA.cos(),
            max_relative = 4.0 * EPS
        );
        assert_relative_eq!(f_pair, f_wall, max_relative = 1e-5);
    }

    /// Hand evaluations of the rupture fits at V* = V/R³ = 1e-3 (V*^{1/3} = 0.1, V*^{2/3} =
    /// 0.01) for equal spheres of radius r (capillary radius R = r): Lian et al. (1993)
    /// S_c = (1 + θ/2) · 0.1 r, Willett et al. (2000) S_c = (1 + θ/2)(0.1 + 0.001) r; at θ = 0
    /// and θ = 0.2 rad (factor 1.1). Basis: two cube roots and a few products, 8ε.
    #[test]
    fn rupture_fits_by_hand() {
        let r = 20e-6;
        let v = 1e-3 * r * r * r;
        let of = |rupture: BridgeRupture| PendularBridge {
            rupture,
            ..PendularBridge::default()
        };
        for (theta, factor) in [(0.0, 1.0), (0.2, 1.1)] {
            let lian = of(BridgeRupture::Lian).rupture_distance(r, Some(r), v, theta);
            let willett = of(BridgeRupture::Willett).rupture_distance(r, Some(r), v, theta);
            assert_relative_eq!(lian, factor * 0.1 * r, max_relative = 8.0 * EPS);
            assert_relative_eq!(willett, factor * 0.101 * r, max_relative = 8.0 * EPS);
        }
    }

    /// A bridge forms at touching (gap ≤ 0) and not across a gap; it holds at exactly S_c and
    /// ruptures beyond it ("H > S_c").
    #[test]
    fn formation_at_contact_rupture_strictly_beyond_s_c() {
        let none = ContactHistory::default();
        assert!(life_cycle_pending(0.0, &none));
        assert!(life_cycle_pending(-1e-9, &none));
        assert!(!life_cycle_pending(1e-15, &none));
        let s_c = 1.2e-6;
        let with = ContactHistory {
            bridge: Some(Bridge {
                volume: 1e-18,
                from_i: 5e-19,
                from_j: 5e-19,
                rupture_distance: s_c,
            }),
            ..ContactHistory::default()
        };
        assert!(!life_cycle_pending(s_c, &with));
        assert!(!life_cycle_pending(-1e-9, &with));
        assert!(life_cycle_pending(s_c * (1.0 + 1e-12), &with));
    }

    /// One particle touching eight others, bridges formed in order: each takes the share
    /// (16 % of the particle's liquid) while it lasts, so six get 16 %, the seventh the
    /// remaining 4 % and the eighth nothing from it (the neighbour still gives its share, so
    /// the bridge forms). Rupture gives each body back exactly what it gave. A pair that gives
    /// nothing forms no bridge.
    #[test]
    fn shares_are_capped_by_the_free_liquid_and_returned_at_rupture() {
        let held = 1.0e-15;
        let mut free = vec![held; 9];
        let share_of = vec![0.16 * held; 9];
        let k = kinematics(22e-6, Some(11e-6), 1e-9, Vec3::zeros());
        let mut histories = vec![ContactHistory::default(); 8];
        for (n, h) in histories.iter_mut().enumerate() {
            let mut account = LiquidAccount {
                free: &mut free,
                share: &share_of,
                i: 0,
                j: Some(n + 1),
            };
            form_or_rupture(&k, h, &mut account, |_| 1e-6);
        }
        let given: Vec<f64> = histories.iter().map(|h| h.bridge.unwrap().from_i).collect();
        // Basis: the seventh is held − 6 × 16 % after six subtractions, 8ε of what is held.
        for (n, g) in given.iter().enumerate() {
            let expected = match n {
                0..6 => 0.16,
                6 => 0.04,
                _ => 0.0,
            } * held;
            assert!((g - expected).abs() <= 8.0 * EPS * held, "bridge {n}: {g}");
        }
        assert_eq!(given[7], 0.0);
        assert!(free[0].abs() <= 8.0 * EPS * held, "left {}", free[0]);
        for h in &histories {
            let b = h.bridge.unwrap();
            assert_eq!(b.from_j, 0.16 * held);
            assert_eq!(b.volume, b.from_i + b.from_j);
        }
        // Rupture, in reverse order: every body gets back what it gave.
        let apart = kinematics(22e-6, Some(11e-6), -2e-6, Vec3::zeros());
        for (n, h) in histories.iter_mut().enumerate().rev() {
            let mut account = LiquidAccount {
                free: &mut free,
                share: &share_of,
                i: 0,
                j: Some(n + 1),
            };
            form_or_rupture(&apart, h, &mut account, |_| 1e-6);
            assert!(h.bridge.is_none());
        }
        // Basis: one subtraction and one addition per bridge, 16ε for the eight.
        for (n, f) in free.iter().enumerate() {
            assert!((f - held).abs() <= 16.0 * EPS * held, "body {n}: {f}");
        }
        // Nothing to give: no bridge.
        let mut dry = vec![0.0; 2];
        let mut h = ContactHistory::default();
        let mut account = LiquidAccount {
            free: &mut dry,
            share: &[0.0, 0.0],
            i: 0,
            j: Some(1),
        };
        form_or_rupture(&k, &mut h, &mut account, |_| 1e-6);
        assert!(h.bridge.is_none());
    }

    /// Nase et al. (2001), eqs 55/56, against hand evaluations: the normal (Reynolds)
    /// coefficient 6πμR*²/H and the tangential 6πμR*[(8/15) ln(R*/H) + 0.9588] (Goldman, Cox
    /// & Brenner 1967), at ln(R*/H) = 15/8 (so the bracket is 1.9588) and at H_min = 1e-3 R*
    /// (bracket (8/15)·3 ln 10 + 0.9588 = 4.642936148790473); below H_min the gap is clamped.
    /// The force is c·v with these coefficients, odd in the velocity, and its normal and
    /// tangential parts depend only on v_n and v_t. Basis: a handful of products, ln and exp:
    /// 1e-14.
    #[test]
    fn nase_coefficients_by_hand() {
        let liquid = Liquid::table_3_1();
        let law = NaseViscous::default();
        let r = 20e-6; // equal spheres: R* = 10 µm
        let unit = 6.0 * PI * liquid.viscosity * 10e-6;
        let apart = |gap: f64, v: Vec3| kinematics(r, Some(r), -gap, v);
        let h = 10e-6 * (-15.0f64 / 8.0).exp();
        let k = apart(h, Vec3::new(0.3, 0.0, 0.2));
        assert_relative_eq!(
            law.tangential_damping(&k, &liquid),
            1.9588 * unit,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            law.normal_damping(&k, &liquid),
            unit * 10e-6 / h,
            max_relative = 1e-14
        );
        let at_min = apart(5e-9, Vec3::new(0.3, 0.0, 0.2)); // clamped to H_min = 10 nm
        assert_relative_eq!(
            law.tangential_damping(&at_min, &liquid),
            4.642936148790473 * unit,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            law.normal_damping(&at_min, &liquid),
            unit * 1e3,
            max_relative = 1e-14
        );
        let closer = apart(1e-12, Vec3::new(0.3, 0.0, 0.2));
        assert_eq!(
            law.normal_damping(&closer, &liquid),
            law.normal_damping(&at_min, &liquid)
        );
        assert_eq!(law.viscous(&closer, &liquid), law.viscous(&at_min, &liquid));
        // F = c v, odd in v; normal from v_n only, tangential from v_t only.
        let (f_n, f_t) = law.viscous(&k, &liquid);
        assert_relative_eq!(
            f_n,
            law.normal_damping(&k, &liquid) * 0.2,
            max_relative = 4.0 * EPS
        );
        assert_relative_eq!(
            f_t.x,
            -law.tangential_damping(&k, &liquid) * 0.3,
            max_relative = 4.0 * EPS
        );
        let (g_n, g_t) = law.viscous(&apart(h, Vec3::new(-0.3, 0.0, -0.2)), &liquid);
        assert_eq!((g_n, g_t), (-f_n, -f_t));
        let (n_only, zero_t) = law.viscous(&apart(h, Vec3::new(0.0, 0.0, 0.2)), &liquid);
        let (zero_n, t_only) = law.viscous(&apart(h, Vec3::new(0.3, 0.0, 0.0)), &liquid);
        assert_eq!((n_only, t_only), (f_n, f_t));
        assert_eq!((zero_n, zero_t), (0.0, Vec3::zeros()));
    }

    /// The static force of a pair does not depend on which body is i (bit for bit), and it
    /// falls monotonically from touching to the rupture distance (Rabinovich eq 43, the
    /// wall's eq 33 likewise).
    #[test]
    fn bridge_force_is_symmetric_and_falls_with_the_gap() {
        let law = PendularBridge::default();
        let (a, b) = (11e-6, 44e-6);
        let v = share(a, 1e-2) + share(b, 1e-2);
        for gap in [0.0, 1e-8, 1e-7, 1e-6] {
            let ab = law.static_force(
                &kinematics(a, Some(b), -gap, Vec3::zeros()),
                v,
                gap,
                THETA,
                GAMMA,
            );
            let ba = law.static_force(
                &kinematics(b, Some(a), -gap, Vec3::zeros()),
                v,
                gap,
                THETA,
                GAMMA,
            );
            assert_eq!(ab, ba, "gap {gap}");
        }
        for r_j in [Some(b), None] {
            let vol = share(a, 1e-2) + r_j.map_or(0.0, |r| share(r, 1e-2));
            let s_c = law.rupture_distance(a, r_j, vol, THETA);
            let mut last = f64::INFINITY;
            for k in 1..=100 {
                let gap = s_c * k as f64 / 100.0;
                let f = law.static_force(
                    &kinematics(a, r_j, -gap, Vec3::zeros()),
                    vol,
                    gap,
                    THETA,
                    GAMMA,
                );
                assert!(f > 0.0 && f < last, "{r_j:?} gap {gap}: {f} after {last}");
                last = f;
            }
        }
    }
}
