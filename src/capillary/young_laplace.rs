//! Exact constant-volume pendular liquid bridge: the axisymmetric Young–Laplace equation
//! without gravity, integrated with GSL (gsl_odeiv2) and closed with GSL root finders.
//! This is the reference against which the closed forms of [`super::closed_form`] and the
//! tabulated law of [`super::table`] are judged (issue 3; docs/model.md §3.7).
//!
//! # Formulation (signs checked here, not taken from the notes)
//! Axis x, radius y, arc length s, tangent angle φ of the meridian measured from +x.
//! Laplace: Δp = p_in − p_out = γ(κ_azimuthal + κ_meridian) with κ_azimuthal = cos φ / y and
//! κ_meridian = −dφ/ds (a neck bends away from the axis, dφ/ds > 0, and lowers Δp). Hence
//!
//!   x' = cos φ,  y' = sin φ,  φ' = cos φ / y − P,  V' = π y² cos φ,   P = Δp L/γ,
//!
//! with lengths in units L. The notes' u is −P. The axial force transmitted through any
//! cross-section, attraction counted positive, is surface tension minus pressure:
//!   F/(2πγL) = y cos φ − (P/2) y²,
//! a first integral of the system (its s-derivative vanishes identically). At the neck (φ = 0)
//! it is the gorge-method force; at a three-phase line the contact-line force.
//!
//! # Shooting from the neck
//! A meridian with φ = 0 at (0, y0) is mirror-symmetric about the plane x = 0, so one
//! integration from the neck, s ≥ 0, serves both solids. In neck units (L = y0) the meridian
//! depends on the single number p = P y0; its curvature at the neck is q = 1 − p > 0.
//!
//! Contact conditions for a solid on the +x side of the integration (the other solid is the
//! mirror image):
//! - sphere of radius ρ, contact angle θ: the contact line sits at filling angle δ with
//!   y = ρ sin δ, and the meridian meets the sphere at θ measured through the liquid, which
//!   gives φ = π/2 − δ − θ (θ = 0: the meridian is tangent to the sphere). Eliminating δ,
//!   the contact is the first zero of g = y − ρ cos(θ + φ) (g < 0 at a neck);
//! - plate normal to the axis: φ = π/2 − θ, the first zero of g = φ − (π/2 − θ).
//!
//! gsl_odeiv2 has no event location: the sign of each g is checked after every accepted
//! step, and a sign change is refined by a GSL Brent root finder in s, re-integrating from
//! the last accepted step. The sphere's pole then lies at x − ρ(1 − cos δ); the gap is the
//! sum of the two pole offsets, and the liquid volume is the integrated volume minus the two
//! immersed caps (plus their lens of overlap when the solids overlap).
//!
//! # Constant volume
//! For a neck radius y0 (units of R1), Brent on ln q matches the enclosed volume to V; the
//! separation S(y0) along this constant-volume family rises as the neck thins, reaches a
//! maximum (the fold: the rupture distance) and falls again on the unstable branch. The force
//! at separation S is the root of S(y0) = S on the stable branch, the larger neck. The fold is
//! located with GSL's Brent minimiser.
//!
//! Bridges whose meridian has no neck between the two solids (a meniscus bulging at every
//! section, θ + δ ≥ 90°) are outside this family and are reported as [`BridgeError::NoBridge`].

use std::cell::{Cell, RefCell};
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;

use rgsl::{
    ODEiv2Control, ODEiv2Driver, ODEiv2Evolve, ODEiv2Step, ODEiv2StepType, ODEiv2System, Value,
};
use serde::Serialize;
use thiserror::Error;

use crate::error::{InputError, check};

mod gsl_brent;
use gsl_brent::IterError;

/// GSL stepper for the meridian ODE.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Stepper {
    /// Explicit embedded Runge–Kutta Prince–Dormand (8,9).
    Rk8pd,
    /// Explicit embedded Runge–Kutta–Fehlberg (4,5).
    Rkf45,
    /// Implicit Gaussian 4th-order Runge–Kutta (uses the Jacobian).
    Rk4imp,
    /// Implicit Bulirsch–Stoer of Bader and Deuflhard (uses the Jacobian).
    ///
    /// (GSL's msbdf is not offered: multistep steppers read the failed-step counters of the
    /// driver's own evolve object, which step-by-step event detection cannot use.)
    Bsimp,
}

impl Stepper {
    fn gsl(self) -> ODEiv2StepType {
        match self {
            Stepper::Rk8pd => ODEiv2StepType::rk8pd(),
            Stepper::Rkf45 => ODEiv2StepType::rkf45(),
            Stepper::Rk4imp => ODEiv2StepType::rk4imp(),
            Stepper::Bsimp => ODEiv2StepType::bsimp(),
        }
    }

    /// Short lower-case name (as in bench names).
    pub fn name(self) -> &'static str {
        match self {
            Stepper::Rk8pd => "rk8pd",
            Stepper::Rkf45 => "rkf45",
            Stepper::Rk4imp => "rk4imp",
            Stepper::Bsimp => "bsimp",
        }
    }
}

/// Numerical settings of the exact solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverOptions {
    /// GSL ODE stepper.
    pub stepper: Stepper,
    /// Relative (and, in neck units, absolute) local error of the ODE steps; the root finders
    /// are driven to 1 % of it, so results carry errors of a few times `tolerance`.
    pub tolerance: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            stepper: Stepper::Rk8pd,
            tolerance: 1e-10,
        }
    }
}

/// The solids and the liquid of one bridge (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BridgeSpec {
    /// Radius of sphere 1 \[m\].
    pub r1: f64,
    /// Radius of sphere 2 \[m\], or `None` for a flat plate.
    pub r2: Option<f64>,
    /// Liquid volume \[m³\].
    pub volume: f64,
    /// Gap between the solid surfaces \[m\]; small negative values are an overlap.
    pub separation: f64,
    /// Contact angle on sphere 1 \[rad\].
    pub contact_angle_1: f64,
    /// Contact angle on sphere 2 or the plate \[rad\].
    pub contact_angle_2: f64,
    /// Surface tension γ [N/m].
    pub surface_tension: f64,
}

impl BridgeSpec {
    /// Same contact angle on both solids.
    pub fn new(
        r1: f64,
        r2: Option<f64>,
        volume: f64,
        separation: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Self {
        BridgeSpec {
            r1,
            r2,
            volume,
            separation,
            contact_angle_1: contact_angle,
            contact_angle_2: contact_angle,
            surface_tension,
        }
    }

    /// Checks every field; the error names the field, its value and the valid range.
    pub fn validate(&self) -> Result<(), InputError> {
        check("r1", self.r1, "(0, inf) m", |v| v > 0.0)?;
        if let Some(r2) = self.r2 {
            check("r2", r2, "(0, inf) m", |v| v > 0.0)?;
        }
        check("volume", self.volume, "(0, inf) m^3", |v| v > 0.0)?;
        let r_min = self.r2.map_or(self.r1, |r2| r2.min(self.r1));
        let s_min = -0.05 * r_min;
        check(
            "separation",
            self.separation,
            &format!("[{s_min:e}, inf) m (overlap at most 5 % of the smaller radius)"),
            |v| v >= s_min,
        )?;
        let theta_range = "[0, pi/2) rad";
        check("contact_angle_1", self.contact_angle_1, theta_range, |v| {
            (0.0..FRAC_PI_2).contains(&v)
        })?;
        check("contact_angle_2", self.contact_angle_2, theta_range, |v| {
            (0.0..FRAC_PI_2).contains(&v)
        })?;
        check(
            "surface_tension",
            self.surface_tension,
            "(0, inf) N/m",
            |v| v > 0.0,
        )?;
        Ok(())
    }
}

impl fmt::Display for BridgeSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "r1 = {:e} m, r2 = {}, V = {:e} m^3, S = {:e} m, theta = ({:.4}, {:.4}) rad",
            self.r1,
            self.r2.map_or("plate".to_string(), |r| format!("{r:e} m")),
            self.volume,
            self.separation,
            self.contact_angle_1,
            self.contact_angle_2
        )
    }
}

/// Why an exact bridge could not be returned.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BridgeError {
    /// An input out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The separation is beyond the fold of the constant-volume family: no bridge exists
    /// (equivalently, the volume is too small for this separation).
    #[error(
        "no stable bridge: separation {separation:e} m exceeds the rupture distance {rupture_distance:e} m ({inputs})"
    )]
    BeyondRupture {
        /// The separation asked for \[m\].
        separation: f64,
        /// The fold of this volume and these angles \[m\].
        rupture_distance: f64,
        /// The inputs.
        inputs: BridgeSpec,
    },
    /// No meridian with a neck between the solids fits these inputs.
    #[error("no bridge with a neck between the solids: {reason} ({inputs})")]
    NoBridge {
        /// Why none fits.
        reason: String,
        /// The inputs.
        inputs: BridgeSpec,
    },
    /// A GSL routine returned an error status.
    #[error("GSL returned {status:?} in {stage} ({inputs})")]
    SolverFailed {
        /// GSL's status.
        status: Value,
        /// Which step of the solution failed.
        stage: &'static str,
        /// The inputs.
        inputs: BridgeSpec,
    },
    /// An iteration did not converge within its budget.
    #[error("{stage} did not converge in {iterations} iterations ({inputs})")]
    NotConverged {
        /// Which iteration.
        stage: &'static str,
        /// Its budget.
        iterations: usize,
        /// The inputs.
        inputs: BridgeSpec,
    },
}

/// An exact bridge (SI units, forces attractive-positive).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactBridge {
    /// Gorge-method force 2πγ y0 − π y0² Δp \[N\].
    pub force: f64,
    /// Contact-line force on sphere 1 \[N\]; equal to `force` up to the integration error.
    pub force_contact_line: f64,
    /// Contact-line force on the second solid \[N\].
    pub force_contact_line_2: f64,
    /// Pressure difference p_in − p_out \[Pa\] (negative: suction).
    pub pressure: f64,
    /// Neck radius \[m\].
    pub neck_radius: f64,
    /// Half-filling angle on sphere 1 \[rad\].
    pub filling_angle_1: f64,
    /// Half-filling angle on sphere 2 \[rad\] (`None` for a plate).
    pub filling_angle_2: Option<f64>,
    /// Wetted radius on the plate \[m\] (`None` for a sphere).
    pub plate_contact_radius: Option<f64>,
    /// Volume enclosed by the computed meniscus \[m³\].
    pub volume_enclosed: f64,
    /// Separation of the computed bridge \[m\].
    pub separation: f64,
    /// Axial distance from the neck plane to the contact line on sphere 1 and on solid 2 \[m\].
    pub contact_offsets: [f64; 2],
    /// Number of ODE shots the solve took.
    pub shots: usize,
    #[serde(skip)]
    neck_pressure: f64,
    #[serde(skip)]
    sheets: [usize; 2],
}

/// The fold of the constant-volume family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rupture {
    /// Rupture distance \[m\]: the largest separation with a bridge.
    pub distance: f64,
    /// Neck radius at the fold \[m\].
    pub neck_radius: f64,
    /// Gorge force at the fold \[N\].
    pub force: f64,
    /// Number of ODE shots the fold search took.
    pub shots: usize,
}

/// A solid in neck units.
#[derive(Debug, Clone, Copy)]
enum Solid {
    Sphere { rho: f64, theta: f64 },
    Plate { theta: f64 },
}

impl Solid {
    fn residual(self, y: &[f64; 4]) -> f64 {
        match self {
            Solid::Sphere { rho, theta } => y[1] - rho * (theta + y[2]).cos(),
            Solid::Plate { theta } => y[2] - (FRAC_PI_2 - theta),
        }
    }

    /// d(residual)/ds along the meridian with neck-unit pressure p.
    fn residual_rate(self, y: &[f64; 4], p: f64) -> f64 {
        let dphi = y[2].cos() / y[1] - p;
        match self {
            Solid::Sphere { rho, theta } => y[2].sin() + rho * (theta + y[2]).sin() * dphi,
            Solid::Plate { .. } => dphi,
        }
    }
}

/// Where the meridian meets one solid, neck units.
#[derive(Debug, Clone, Copy)]
struct Contact {
    state: [f64; 4],
}

#[derive(Debug)]
enum ShotError {
    /// The meridian turned back before meeting this solid (index) on the asked sheet.
    NoContact(usize),
    Gsl(Value, &'static str),
}

/// One integration from the neck, in neck units, for curvature q = 1 − p.
fn shoot(
    p: f64,
    solids: [Solid; 2],
    sheets: [usize; 2],
    opts: SolverOptions,
    samples: Option<&mut Vec<[f64; 4]>>,
) -> Result<[Contact; 2], ShotError> {
    let tol = opts.tolerance;
    let mut rhs = |_s: f64, y: &[f64], dy: &mut [f64]| {
        if y[1].is_nan() || y[1] <= 1e-12 || !y[2].is_finite() {
            // The meridian reached the axis: no bridge along this shot.
            return Value::BadFunction;
        }
        let (sin_phi, cos_phi) = y[2].sin_cos();
        dy[0] = cos_phi;
        dy[1] = sin_phi;
        dy[2] = cos_phi / y[1] - p;
        dy[3] = PI * y[1] * y[1] * cos_phi;
        Value::Success
    };
    let mut jac = |_s: f64, y: &[f64], dfdy: &mut [f64], dfdt: &mut [f64]| {
        let (sin_phi, cos_phi) = y[2].sin_cos();
        dfdy.fill(0.0);
        dfdy[2] = -sin_phi; // ∂x'/∂φ
        dfdy[4 + 2] = cos_phi; // ∂y'/∂φ
        dfdy[8 + 1] = -cos_phi / (y[1] * y[1]); // ∂φ'/∂y
        dfdy[8 + 2] = -sin_phi / y[1]; // ∂φ'/∂φ
        dfdy[12 + 1] = 2.0 * PI * y[1] * cos_phi; // ∂V'/∂y
        dfdy[12 + 2] = -PI * y[1] * y[1] * sin_phi; // ∂V'/∂φ
        dfdt.fill(0.0);
        Value::Success
    };
    let sys = RefCell::new(ODEiv2System::with_jacobian(4, &mut rhs, &mut jac));
    let alloc = "gsl_odeiv2 allocation";
    let mut step =
        ODEiv2Step::new(opts.stepper.gsl(), 4).ok_or(ShotError::Gsl(Value::NoMemory, alloc))?;
    let mut control =
        ODEiv2Control::y_new(tol, tol).ok_or(ShotError::Gsl(Value::NoMemory, alloc))?;
    let mut evolve = ODEiv2Evolve::new(4).ok_or(ShotError::Gsl(Value::NoMemory, alloc))?;
    // GSL's implicit steppers read the error control through a driver object
    // (gsl_odeiv2_step_set_driver). A driver with the same tolerances on an inert system
    // provides it; its own stepper and evolve are never used.
    let mut inert = |_s: f64, _y: &[f64], dy: &mut [f64]| {
        dy.fill(0.0);
        Value::Success
    };
    let mut inert_sys = ODEiv2System::new(4, &mut inert);
    let implicit = matches!(opts.stepper, Stepper::Rk4imp | Stepper::Bsimp);
    let driver = if implicit {
        let d = ODEiv2Driver::alloc_y_new(&mut inert_sys, &opts.stepper.gsl(), 1e-3, tol, tol)
            .ok_or(ShotError::Gsl(Value::NoMemory, alloc))?;
        step.set_driver(&d)
            .map_err(|v| ShotError::Gsl(v, "gsl_odeiv2_step_set_driver"))?;
        Some(d)
    } else {
        None
    };
    // A second set of GSL objects re-integrates from the last accepted step during refinement.
    let mut refine_step =
        ODEiv2Step::new(opts.stepper.gsl(), 4).ok_or(ShotError::Gsl(Value::NoMemory, alloc))?;
    if let Some(d) = &driver {
        refine_step
            .set_driver(d)
            .map_err(|v| ShotError::Gsl(v, "gsl_odeiv2_step_set_driver"))?;
    }
    let refine = RefCell::new((
        refine_step,
        ODEiv2Control::y_new(tol, tol).ok_or(ShotError::Gsl(Value::NoMemory, alloc))?,
        ODEiv2Evolve::new(4).ok_or(ShotError::Gsl(Value::NoMemory, alloc))?,
    ));
    let advance = |s0: f64, y0: [f64; 4], s1: f64| -> Result<[f64; 4], Value> {
        let mut guard = refine.borrow_mut();
        let (st, co, ev) = &mut *guard;
        ev.reset()?;
        st.reset()?;
        let (mut s, mut y, mut h) = (s0, y0, s1 - s0);
        let mut sys = sys.borrow_mut();
        while s < s1 {
            ev.apply(co, st, &mut sys, &mut s, s1, &mut h, &mut y)?;
        }
        Ok(y)
    };

    let q = 1.0 - p;
    let s_max = 1e4;
    let mut h = (1e-2 / q.max(1e-6)).min(1e-2);
    let mut s = 0.0;
    let mut y = [0.0, 1.0, 0.0, 0.0];
    let mut found: [Option<Contact>; 2] = [None, None];
    let mut samples = samples;
    if let Some(out) = samples.as_deref_mut() {
        out.push(y);
    }
    let mut phi_max = 0.0f64;
    let mut crossings = [0usize; 2];
    loop {
        let (s_prev, y_prev) = (s, y);
        {
            let mut sys = sys.borrow_mut();
            match evolve.apply(
                &mut control,
                &mut step,
                &mut sys,
                &mut s,
                s_max,
                &mut h,
                &mut y,
            ) {
                Ok(()) => {}
                Err(Value::BadFunction) => {
                    return Err(ShotError::NoContact(if found[0].is_none() { 0 } else { 1 }));
                }
                Err(v) => return Err(ShotError::Gsl(v, "gsl_odeiv2_evolve_apply")),
            }
        }
        if let Some(out) = samples.as_deref_mut() {
            out.push(y);
        }
        for k in 0..2 {
            if found[k].is_some() {
                continue;
            }
            let solid = solids[k];
            let (g0, g1) = (solid.residual(&y_prev), solid.residual(&y));
            // Two crossings inside one step (near a tangency): g has an extremum of the
            // other sign in the step. Locate it by Brent on dg/ds and split the step there.
            let (r0, r1) = (solid.residual_rate(&y_prev, p), solid.residual_rate(&y, p));
            let mut pieces = vec![(s_prev, y_prev, s, y)];
            if g0 * g1 > 0.0 && r0 * g0 < 0.0 && r1 * g0 > 0.0 {
                let rate = |st: f64| match advance(s_prev, y_prev, st) {
                    Ok(ys) => solid.residual_rate(&ys, p),
                    Err(_) => 0.0,
                };
                let sm = gsl_brent::root(rate, s_prev, s, 1e-3 * tol * (1.0 + s), 0.0, 100)
                    .map_err(|_| {
                        ShotError::Gsl(Value::Failure, "gsl_root_fsolver_brent (extremum)")
                    })?;
                let ym = advance(s_prev, y_prev, sm)
                    .map_err(|v| ShotError::Gsl(v, "gsl_odeiv2 (extremum)"))?;
                if solid.residual(&ym) * g0 < 0.0 {
                    pieces = vec![(s_prev, y_prev, sm, ym), (sm, ym, s, y)];
                }
            }
            for (sa, ya, sb, yb) in pieces {
                let (ga, gb) = (solid.residual(&ya), solid.residual(&yb));
                if ga != 0.0 && ga.signum() != gb.signum() || gb == 0.0 {
                    // The sheet picks the first crossing or, past a tangency, the second.
                    if crossings[k] == sheets[k] && found[k].is_none() {
                        found[k] = Some(refine_contact(solid, sa, ya, sb, yb, tol, &advance)?);
                    }
                    crossings[k] += 1;
                }
            }
        }
        if found.iter().all(Option::is_some) {
            break;
        }
        phi_max = phi_max.max(y[2]);
        // A neck meridian that turns back (belly) or reaches the axis never wets the solid.
        if y[2] <= 0.0 && phi_max > 0.0 || y[1] <= 0.0 || s >= s_max || y[2] >= PI {
            return Err(ShotError::NoContact(if found[0].is_none() { 0 } else { 1 }));
        }
    }
    Ok([found[0].unwrap(), found[1].unwrap()])
}

/// Brent in arc length for the zero of a contact residual between two accepted steps.
fn refine_contact(
    solid: Solid,
    s0: f64,
    y0: [f64; 4],
    s1: f64,
    y1: [f64; 4],
    tol: f64,
    advance: &dyn Fn(f64, [f64; 4], f64) -> Result<[f64; 4], Value>,
) -> Result<Contact, ShotError> {
    if !(solid.residual(&y0).is_finite() && solid.residual(&y1).is_finite()) {
        return Err(ShotError::NoContact(0));
    }
    let failure: Cell<Option<Value>> = Cell::new(None);
    let last = Cell::new((s1, y1));
    let f = |s: f64| -> f64 {
        if s <= s0 {
            return solid.residual(&y0);
        }
        if s >= s1 {
            return solid.residual(&y1);
        }
        match advance(s0, y0, s) {
            Ok(y) => {
                last.set((s, y));
                solid.residual(&y)
            }
            Err(v) => {
                failure.set(Some(v));
                0.0
            }
        }
    };
    // Residuals are O(1) in neck units; 1e-3·tol in s keeps the contact error far below tol.
    let eps = 1e-3 * tol * (1.0 + s1);
    let root = gsl_brent::root(f, s0, s1, eps, 0.0, 100).map_err(|e| match e {
        IterError::Gsl(v) => ShotError::Gsl(v, "gsl_root_fsolver_brent (contact)"),
        IterError::MaxIterations(_) => {
            ShotError::Gsl(Value::MaxIteration, "gsl_root_fsolver_brent (contact)")
        }
    })?;
    match failure.get() {
        Some(Value::BadFunction) => return Err(ShotError::NoContact(0)),
        Some(v) => return Err(ShotError::Gsl(v, "gsl_odeiv2 (contact refinement)")),
        None => {}
    }
    let (s_last, y_last) = last.get();
    let state = if s_last == root {
        y_last
    } else if root >= s1 {
        y1
    } else {
        advance(s0, y0, root).map_err(|v| ShotError::Gsl(v, "gsl_odeiv2 (contact state)"))?
    };
    Ok(Contact { state })
}

/// Geometry of one shot in units of R1, for neck radius `neck` and neck-unit pressure `p`.
#[derive(Debug, Clone, Copy)]
struct Shape {
    neck: f64,
    p: f64,
    sheets: [usize; 2],
    gap: f64,
    volume: f64,
    /// Filling angle on each solid (NaN-free: plate gets 0).
    delta: [f64; 2],
    contacts: [Contact; 2],
}

/// Bodies in units of R1: sphere 1 of radius 1 and either sphere 2 (radius `r2`) or a plate.
#[derive(Debug, Clone, Copy)]
struct Pair {
    r2: Option<f64>,
    theta: [f64; 2],
}

impl Pair {
    /// Two equal spheres with equal angles: the bridge is mirror-symmetric, so both contacts
    /// always sit on the same sheet.
    fn symmetric(&self) -> bool {
        self.r2 == Some(1.0) && self.theta[0] == self.theta[1]
    }

    fn solids(&self, neck: f64) -> [Solid; 2] {
        let s1 = Solid::Sphere {
            rho: 1.0 / neck,
            theta: self.theta[0],
        };
        let s2 = match self.r2 {
            Some(r2) => Solid::Sphere {
                rho: r2 / neck,
                theta: self.theta[1],
            },
            None => Solid::Plate {
                theta: self.theta[1],
            },
        };
        [s1, s2]
    }

    fn shape(
        &self,
        neck: f64,
        p: f64,
        sheets: [usize; 2],
        opts: SolverOptions,
    ) -> Result<Shape, ShotError> {
        let solids = self.solids(neck);
        let contacts = shoot(p, solids, sheets, opts, None)?;
        let mut gap = 0.0;
        let mut volume = 0.0;
        let mut delta = [0.0; 2];
        for k in 0..2 {
            let st = contacts[k].state;
            volume += st[3];
            match solids[k] {
                Solid::Sphere { rho, theta } => {
                    let d = FRAC_PI_2 - theta - st[2];
                    if d <= 0.0 {
                        return Err(ShotError::NoContact(k));
                    }
                    let h = 2.0 * rho * (0.5 * d).sin().powi(2); // ρ(1 − cos δ)
                    gap += st[0] - h;
                    volume -= PI * h * h * (3.0 * rho - h) / 3.0;
                    delta[k] = d;
                }
                Solid::Plate { .. } => gap += st[0],
            }
        }
        if gap < 0.0 {
            // Solids overlap: both caps removed their common lens; add it back once.
            volume += match (solids[0], solids[1]) {
                (Solid::Sphere { rho: a, .. }, Solid::Sphere { rho: b, .. }) => {
                    lens_volume(a, b, a + b + gap)
                }
                (Solid::Sphere { rho, .. }, Solid::Plate { .. }) => {
                    let h = -gap;
                    PI * h * h * (3.0 * rho - h) / 3.0
                }
                _ => 0.0,
            };
        }
        Ok(Shape {
            neck,
            p,
            sheets,
            gap: gap * neck,
            volume: volume * neck.powi(3),
            delta,
            contacts,
        })
    }
}

/// Volume of the intersection of two spheres of radii a, b whose centres are d apart.
fn lens_volume(a: f64, b: f64, d: f64) -> f64 {
    let e = a + b - d;
    if e <= 0.0 {
        return 0.0;
    }
    PI * e * e * (d * d + 2.0 * d * a - 3.0 * a * a + 2.0 * d * b + 6.0 * a * b - 3.0 * b * b)
        / (12.0 * d)
}

/// State of a solve: inputs in R1 units and counters.
struct Solver {
    pair: Pair,
    /// Target volume in units of R1³.
    volume: f64,
    opts: SolverOptions,
    spec: BridgeSpec,
    shots: Cell<usize>,
    /// Warm start of ln q from the last constant-volume solve.
    last_t: Cell<Option<f64>>,
    /// Neck radius of the last fold found (units of R1).
    last_fold: Cell<f64>,
}

impl Solver {
    fn new(spec: &BridgeSpec, opts: SolverOptions) -> Result<Self, BridgeError> {
        spec.validate()?;
        check("tolerance", opts.tolerance, "[1e-14, 1e-3]", |v| {
            (1e-14..=1e-3).contains(&v)
        })?;
        rgsl::error::set_error_handler_off();
        Ok(Solver {
            pair: Pair {
                r2: spec.r2.map(|r| r / spec.r1),
                theta: [spec.contact_angle_1, spec.contact_angle_2],
            },
            volume: spec.volume / spec.r1.powi(3),
            opts,
            spec: *spec,
            shots: Cell::new(0),
            last_t: Cell::new(None),
            last_fold: Cell::new(f64::NAN),
        })
    }

    fn gsl_error(&self, e: ShotError) -> BridgeError {
        match e {
            ShotError::Gsl(status, stage) => BridgeError::SolverFailed {
                status,
                stage,
                inputs: self.spec,
            },
            ShotError::NoContact(_) => BridgeError::NoBridge {
                reason: "the meridian turns back before it meets a solid".into(),
                inputs: self.spec,
            },
        }
    }

    /// ln(V(neck, t)/V_target) with t = ln q, or None where the meridian meets no solid
    /// (q too small: the bridge would be longer than any solid allows).
    fn volume_misfit(&self, neck: f64, t: f64) -> Result<Option<(f64, Shape)>, BridgeError> {
        self.misfit_on(neck, t, [0, 0]).map(|r| r.ok())
    }

    /// As [`Self::volume_misfit`] on the given sheets; Err(body) names the solid not met.
    fn misfit_on(
        &self,
        neck: f64,
        t: f64,
        sheets: [usize; 2],
    ) -> Result<Result<(f64, Shape), usize>, BridgeError> {
        self.shots.set(self.shots.get() + 1);
        match self.pair.shape(neck, 1.0 - t.exp(), sheets, self.opts) {
            Ok(shape) if shape.volume > 0.0 => Ok(Ok(((shape.volume / self.volume).ln(), shape))),
            Ok(_) => Ok(Err(0)),
            Err(ShotError::NoContact(k)) => Ok(Err(k)),
            Err(e) => Err(self.gsl_error(e)),
        }
    }

    /// The bridge of the constant-volume family with this neck radius (units of R1).
    ///
    /// The misfit ln(V/V_target) falls as the neck curvature t = ln q rises (a more curved
    /// meniscus is shorter). Lowering t lengthens the meniscus until, for a convex meridian,
    /// its crossing with a solid turns tangent and vanishes. If the volume is still short
    /// there, the family continues on the second crossing of that solid ("sheet 2"), which
    /// exists for t above the tangency and holds more liquid as t rises again.
    fn at_neck(&self, neck: f64) -> Result<Shape, BridgeError> {
        let theta = self.pair.theta[0];
        let mut t = self
            .last_t
            .get()
            .unwrap_or_else(|| (2.0 * theta.cos().max(0.2) / neck).max(0.5).ln());
        let no_bridge = |reason: String| BridgeError::NoBridge {
            reason,
            inputs: self.spec,
        };
        // A finite starting misfit: raise the curvature until the meridian meets both solids.
        let mut step = 0.25;
        let f = loop {
            match self.volume_misfit(neck, t)? {
                Some((f, _)) => break f,
                None => {
                    t += step;
                    step *= 2.0;
                    if step > 256.0 {
                        return Err(no_bridge(
                            "no curvature gives a meniscus meeting both solids".into(),
                        ));
                    }
                }
            }
        };
        step = 0.25;
        let (t_lo, t_hi, sheets);
        if f >= 0.0 {
            // Too much liquid: raise the curvature.
            let mut lo = t;
            loop {
                let t_try = lo + step;
                step *= 2.0;
                match self.volume_misfit(neck, t_try)? {
                    Some((g, _)) if g < 0.0 => {
                        (t_lo, t_hi, sheets) = (lo, t_try, [0, 0]);
                        break;
                    }
                    Some(_) => lo = t_try,
                    None => {
                        return Err(no_bridge(
                            "meniscus volume does not fall with curvature".into(),
                        ));
                    }
                }
                if step > 256.0 {
                    return Err(BridgeError::NotConverged {
                        stage: "volume bracket (high curvature)",
                        iterations: 10,
                        inputs: self.spec,
                    });
                }
            }
        } else {
            // Too little liquid: lower the curvature, watching for the tangency.
            let mut hi = t;
            let mut none_at: Option<(f64, usize)> = None;
            let mut bracket = None;
            for _ in 0..200 {
                let t_try = match none_at {
                    None => hi - step,
                    Some((tn, _)) => 0.5 * (tn + hi),
                };
                step *= 2.0;
                match self.misfit_on(neck, t_try, [0, 0])? {
                    Ok((g, _)) if g >= 0.0 => {
                        bracket = Some(t_try);
                        break;
                    }
                    Ok(_) => hi = t_try,
                    Err(k) => none_at = Some((t_try, k)),
                }
                if let Some((tn, _)) = none_at
                    && (hi - tn).abs() < 1e-11 * (1.0 + hi.abs())
                {
                    break;
                }
                if none_at.is_none() && step > 256.0 {
                    return Err(no_bridge(format!(
                        "no meniscus with neck radius {:e} m holds the volume, however flat",
                        neck * self.spec.r1
                    )));
                }
            }
            match (bracket, none_at) {
                (Some(lo), _) => (t_lo, t_hi, sheets) = (lo, hi, [0, 0]),
                (None, Some((_, body))) => {
                    // Sheet 2 of `body`, from the tangency (≈ hi) upwards in t.
                    let mut sh = [0, 0];
                    sh[body] = 1;
                    if self.pair.symmetric() {
                        sh = [1, 1];
                    }
                    let mut prev = hi;
                    let mut dt = 1e-6 * (1.0 + hi.abs());
                    let mut found = None;
                    for _ in 0..60 {
                        let t_try = prev + dt;
                        dt *= 2.0;
                        match self.misfit_on(neck, t_try, sh)? {
                            Ok((g, _)) if g >= 0.0 => {
                                found = Some((prev, t_try));
                                break;
                            }
                            Ok(_) => prev = t_try,
                            // The other solid at its tangency too (equal spheres): flip it.
                            Err(k) if sh[k] == 0 => {
                                sh[k] = 1;
                                dt *= 0.5;
                            }
                            Err(_) => prev = t_try,
                        }
                    }
                    match found {
                        Some((a, b)) => (t_lo, t_hi, sheets) = (b, a, sh),
                        None => {
                            return Err(no_bridge(format!(
                                "no meniscus with neck radius {:e} m holds the volume",
                                neck * self.spec.r1
                            )));
                        }
                    }
                }
                (None, None) => {
                    return Err(BridgeError::NotConverged {
                        stage: "volume bracket (tangency)",
                        iterations: 200,
                        inputs: self.spec,
                    });
                }
            }
        }
        let misfit = |t: f64| {
            self.misfit_on(neck, t, sheets)
                .map(|r| r.ok().map(|(f, _)| f))
        };
        // No meniscus: on sheet 1 the meniscus is too long (too much volume); on sheet 2 the
        // shot sits at the tangency, whose volume is short of the target.
        let none_value = if sheets == [0, 0] { 1.0 } else { -1.0 };
        let root = self.brent(
            "volume (Brent in ln q)",
            none_value,
            misfit,
            t_lo,
            t_hi,
            // Misfit in ln V has unit slope in ln q: 1e-2·tol in t gives the volume to tol.
            1e-2 * self.opts.tolerance,
        )?;
        if sheets == [0, 0] {
            self.last_t.set(Some(root));
        }
        match self.misfit_on(neck, root, sheets)? {
            Ok((_, shape)) => Ok(shape),
            Err(_) => Err(no_bridge("meniscus lost at the volume root".into())),
        }
    }

    /// GSL Brent root finder on a fallible function; None from `f` counts as `none_value`.
    fn brent(
        &self,
        stage: &'static str,
        none_value: f64,
        f: impl Fn(f64) -> Result<Option<f64>, BridgeError>,
        lo: f64,
        hi: f64,
        eps_abs: f64,
    ) -> Result<f64, BridgeError> {
        let failure: RefCell<Option<BridgeError>> = RefCell::new(None);
        let g = |x: f64| -> f64 {
            match f(x) {
                Ok(Some(v)) => v,
                Ok(None) => none_value,
                Err(e) => {
                    failure.borrow_mut().get_or_insert(e);
                    0.0
                }
            }
        };
        let result = gsl_brent::root(g, lo, hi, eps_abs, 0.0, 200);
        if let Some(e) = failure.borrow_mut().take() {
            return Err(e);
        }
        result.map_err(|e| self.iter_error(e, stage))
    }

    fn iter_error(&self, e: IterError, stage: &'static str) -> BridgeError {
        match e {
            IterError::Gsl(status) => BridgeError::SolverFailed {
                status,
                stage,
                inputs: self.spec,
            },
            IterError::MaxIterations(iterations) => BridgeError::NotConverged {
                stage,
                iterations,
                inputs: self.spec,
            },
        }
    }

    /// The widest neck any bridge can have (units of R1): a neck at y ≥ R cos θ of a sphere
    /// already violates that sphere's contact condition.
    fn neck_bound(&self) -> f64 {
        let b1 = self.pair.theta[0].cos();
        match self.pair.r2 {
            Some(r2) => b1.min(r2 * self.pair.theta[1].cos()),
            None => b1,
        }
    }

    /// Initial neck radius (units of R1) at contact, from the toroidal estimate y0 ≈ R sin α
    /// (eq 44 at H = 0); always on the stable branch.
    fn neck_guess(&self) -> f64 {
        let r_cap = super::closed_form::capillary_radius(1.0, self.pair.r2);
        let alpha = super::closed_form::filling_angle_sphere_sphere(r_cap, self.volume, 0.0);
        (0.8 * alpha.min(1.2).sin()).min(0.9 * self.neck_bound())
    }

    /// Brackets the stable root of S(neck) = target: starting at the contact guess, widens
    /// the neck while S is above the target, or thins it (S rising) until S reaches the
    /// target or the fold is passed.
    fn stable_bracket(&self, target: f64) -> Result<(f64, f64), BridgeError> {
        let factor = 1.15;
        let bound = self.neck_bound();
        let mut neck = self.neck_guess();
        let shape = self.at_neck(neck)?;
        if shape.gap > target {
            for _ in 0..200 {
                let wider = (neck * factor).min(0.5 * (neck + bound));
                let s = self.at_neck(wider)?;
                if s.gap <= target {
                    return Ok((neck, wider));
                }
                neck = wider;
            }
            return Err(BridgeError::NoBridge {
                reason: "no neck bridge this short: widening the neck never closes the gap".into(),
                inputs: self.spec,
            });
        }
        // A wider point first, so that the history always brackets a fold from both sides.
        let wider = (neck * factor).min(0.5 * (neck + bound));
        let mut history = vec![(wider, self.at_neck(wider)?.gap), (neck, shape.gap)];
        // Warm start of the next volume solves: this shape's curvature ln q = ln(1 − p).
        self.last_t.set(Some((1.0 - shape.p).ln()));
        for _ in 0..200 {
            let thinner = neck / factor;
            let s = match self.at_neck(thinner) {
                Ok(s) => s,
                Err(BridgeError::NoBridge { .. }) => {
                    return self.fold_or_beyond(&history, Some(thinner), target);
                }
                Err(e) => return Err(e),
            };
            if s.gap >= target {
                return Ok((thinner, neck));
            }
            let (_, last_gap) = *history.last().unwrap();
            history.push((thinner, s.gap));
            if s.gap < last_gap {
                return self.fold_or_beyond(&history, None, target);
            }
            neck = thinner;
        }
        Err(BridgeError::NotConverged {
            stage: "neck bracket (thinning)",
            iterations: 200,
            inputs: self.spec,
        })
    }

    /// Past the fold while looking for `target`: locate the fold; either the target lies
    /// between the fold and the last stable point, or the bridge has ruptured.
    fn fold_or_beyond(
        &self,
        history: &[(f64, f64)],
        failed_at: Option<f64>,
        target: f64,
    ) -> Result<(f64, f64), BridgeError> {
        let (fold_neck, fold_gap) = self.fold(history, failed_at)?;
        self.last_fold.set(fold_neck);
        if fold_gap < target {
            return Err(BridgeError::BeyondRupture {
                separation: target * self.spec.r1,
                rupture_distance: fold_gap * self.spec.r1,
                inputs: self.spec,
            });
        }
        // Stable side of the fold: the last point with a neck wider than the fold's.
        let wide = history
            .iter()
            .filter(|(n, g)| *n > fold_neck && *g < target)
            .map(|(n, _)| *n)
            .fold(f64::INFINITY, f64::min);
        Ok((fold_neck, wide))
    }

    /// Maximum of S(neck) by GSL's Brent minimiser, bracketed by the last three points of
    /// `history` (necks decreasing, gap rising then falling).
    fn fold(
        &self,
        history: &[(f64, f64)],
        failed_at: Option<f64>,
    ) -> Result<(f64, f64), BridgeError> {
        // The last three points (necks decreasing); after a failed thinning the last two
        // suffice, the first thinner neck may be the one that failed (issue 18 fuzzing: a
        // 2-point history was indexed at n − 3).
        let n = history.len();
        let needed = if failed_at.is_some() { 2 } else { 3 };
        if n < needed {
            return Err(BridgeError::NotConverged {
                stage: "fold bracket (too few points)",
                iterations: n,
                inputs: self.spec,
            });
        }
        let (mut lo, mut mid, mut hi) = match failed_at {
            Some(_) => (history[n - 1], history[n - 1], history[n - 2]),
            None => (history[n - 1], history[n - 2], history[n - 3]),
        };
        if let Some(failed) = failed_at {
            // Thinning hit a neck with no meniscus: bisect between it and the last good
            // point until the gap is seen to fall (fold bracketed) or the family is seen to end.
            let mut bad = failed;
            let mut bracketed = false;
            for _ in 0..50 {
                let c = 0.5 * (bad + mid.0);
                match self.at_neck(c) {
                    Ok(sc) if sc.gap < mid.1 => {
                        lo = (c, sc.gap);
                        bracketed = true;
                        break;
                    }
                    Ok(sc) => {
                        hi = mid;
                        mid = (c, sc.gap);
                    }
                    Err(BridgeError::NoBridge { .. }) => bad = c,
                    Err(e) => return Err(e),
                }
            }
            if !bracketed {
                return Err(BridgeError::NoBridge {
                    reason: format!(
                        "the constant-volume family ends (no meniscus) at neck {:e} m before its fold",
                        bad * self.spec.r1
                    ),
                    inputs: self.spec,
                });
            }
        }
        // Wider side not below the middle (start already past the fold): widen the bracket.
        let bound = self.neck_bound();
        for _ in 0..50 {
            if hi.1 < mid.1 {
                break;
            }
            lo = mid;
            mid = hi;
            let wider = (hi.0 * 1.15).min(0.5 * (hi.0 + bound));
            hi = (wider, self.at_neck(wider)?.gap);
        }
        if !(mid.1 > lo.1 && mid.1 > hi.1) {
            return Err(BridgeError::NotConverged {
                stage: "fold bracket",
                iterations: 50,
                inputs: self.spec,
            });
        }
        let failure: RefCell<Option<BridgeError>> = RefCell::new(None);
        let neg_gap = |neck: f64| -> f64 {
            match self.at_neck(neck) {
                Ok(s) => -s.gap,
                Err(e) => {
                    failure.borrow_mut().get_or_insert(e);
                    0.0
                }
            }
        };
        let stage = "fold (GSL Brent minimiser)";
        // S is quadratic at the fold: a relative neck error e gives a gap error ~e², so
        // e = 3√tol resolves the rupture distance to ~10·tol.
        let eps = 3.0 * self.opts.tolerance.sqrt();
        let result = gsl_brent::minimum(
            neg_gap,
            (mid.0, -mid.1),
            (lo.0, -lo.1),
            (hi.0, -hi.1),
            0.0,
            eps,
            200,
        );
        if let Some(e) = failure.borrow_mut().take() {
            return Err(e);
        }
        let (neck, neg) = result.map_err(|e| self.iter_error(e, stage))?;
        Ok((neck, -neg))
    }

    fn bridge(&self, shape: &Shape) -> ExactBridge {
        let r1 = self.spec.r1;
        let gamma = self.spec.surface_tension;
        let (neck, p) = (shape.neck, shape.p);
        let scale = 2.0 * PI * gamma * r1 * neck;
        let line =
            |c: &Contact| scale * (c.state[1] * c.state[2].cos() - 0.5 * p * c.state[1].powi(2));
        let plate_contact_radius = self
            .pair
            .r2
            .is_none()
            .then(|| shape.contacts[1].state[1] * neck * r1);
        ExactBridge {
            force: scale * (1.0 - 0.5 * p),
            force_contact_line: line(&shape.contacts[0]),
            force_contact_line_2: line(&shape.contacts[1]),
            pressure: gamma * p / (neck * r1),
            neck_radius: neck * r1,
            filling_angle_1: shape.delta[0],
            filling_angle_2: self.pair.r2.map(|_| shape.delta[1]),
            plate_contact_radius,
            volume_enclosed: shape.volume * r1.powi(3),
            separation: shape.gap * r1,
            contact_offsets: [
                shape.contacts[0].state[0] * neck * r1,
                shape.contacts[1].state[0] * neck * r1,
            ],
            shots: self.shots.get(),
            neck_pressure: p,
            sheets: shape.sheets,
        }
    }
}

/// Solves the stable bridge of `spec` (its volume at its separation).
pub fn solve(spec: &BridgeSpec, opts: SolverOptions) -> Result<ExactBridge, BridgeError> {
    let solver = Solver::new(spec, opts)?;
    let target = spec.separation / spec.r1;
    let (a, b) = solver.stable_bracket(target)?;
    let neck = solver.brent(
        "separation (Brent in neck radius)",
        1.0,
        |neck| solver.at_neck(neck).map(|s| Some(s.gap - target)),
        a,
        b,
        // dS/dneck is O(1) away from the fold: 1e-2·tol in the neck gives S to ~tol.
        1e-2 * opts.tolerance * b,
    )?;
    let shape = solver.at_neck(neck)?;
    Ok(solver.bridge(&shape))
}

/// The rupture distance (fold of the constant-volume family) for `spec`'s volume and angles;
/// `spec.separation` is ignored.
pub fn rupture(spec: &BridgeSpec, opts: SolverOptions) -> Result<Rupture, BridgeError> {
    let spec = BridgeSpec {
        separation: 0.0,
        ..*spec
    };
    let solver = Solver::new(&spec, opts)?;
    // Any separation beyond the fold forces the search past it; ask for an impossible one.
    match solver.stable_bracket(f64::INFINITY) {
        Err(BridgeError::BeyondRupture {
            rupture_distance, ..
        }) => {
            // Re-solve at the fold for its neck and force.
            let history_neck = solver.last_fold.get();
            let shape = solver.at_neck(history_neck)?;
            Ok(Rupture {
                distance: rupture_distance,
                neck_radius: shape.neck * spec.r1,
                force: solver.bridge(&shape).force,
                shots: solver.shots.get(),
            })
        }
        Err(e) => Err(e),
        Ok(_) => Err(BridgeError::NotConverged {
            stage: "rupture search",
            iterations: 0,
            inputs: spec,
        }),
    }
}

/// Points (x, y) \[m\] of the meniscus meridian of a solved bridge, from the contact line on
/// sphere 1 (x < 0, neck at x = 0) to the contact line on solid 2.
pub fn profile(
    spec: &BridgeSpec,
    bridge: &ExactBridge,
    opts: SolverOptions,
) -> Result<Vec<[f64; 2]>, BridgeError> {
    let solver = Solver::new(spec, opts)?;
    let neck = bridge.neck_radius / spec.r1;
    let solids = solver.pair.solids(neck);
    let mut pts = Vec::new();
    shoot(
        bridge.neck_pressure,
        solids,
        bridge.sheets,
        opts,
        Some(&mut pts),
    )
    .map_err(|e| solver.gsl_error(e))?;
    let scale = bridge.neck_radius;
    let [o1, o2] = bridge.contact_offsets;
    let mut out: Vec<[f64; 2]> = pts
        .iter()
        .rev()
        .map(|y| [-y[0] * scale, y[1] * scale])
        .filter(|p| p[0] >= -o1)
        .collect();
    out.extend(
        pts.iter()
            .skip(1)
            .map(|y| [y[0] * scale, y[1] * scale])
            .filter(|p| p[0] <= o2),
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lens_volume_matches_cap_sum_for_equal_spheres() {
        // Two unit spheres overlapping by e: the lens is two caps of height e/2.
        let e = 0.1;
        let cap = PI * (e / 2.0f64).powi(2) * (3.0 - e / 2.0) / 3.0;
        assert!((lens_volume(1.0, 1.0, 2.0 - e) - 2.0 * cap).abs() < 1e-15);
        assert_eq!(lens_volume(1.0, 2.0, 3.5), 0.0);
    }

    #[test]
    fn first_integral_is_conserved_along_a_shot() {
        // Force integral y cos φ − (p/2) y² at both contact lines equals its neck value.
        let p = -3.0;
        let solids = [
            Solid::Sphere {
                rho: 8.0,
                theta: 0.2,
            },
            Solid::Plate { theta: 0.3 },
        ];
        let c = shoot(p, solids, [0, 0], SolverOptions::default(), None).unwrap();
        for k in 0..2 {
            let y = c[k].state;
            let f = y[1] * y[2].cos() - 0.5 * p * y[1] * y[1];
            assert!((f - (1.0 - 0.5 * p)).abs() < 1e-9, "{f}");
            assert!(solids[k].residual(&y).abs() < 1e-9);
        }
    }

    #[test]
    fn invalid_inputs_name_the_field() {
        let spec = BridgeSpec::new(1e-5, Some(1e-5), -1e-18, 0.0, 0.1, 0.073);
        let err = solve(&spec, SolverOptions::default()).unwrap_err();
        assert!(err.to_string().contains("volume"), "{err}");
        let spec = BridgeSpec::new(1e-5, None, 1e-18, 0.0, 1.6, 0.073);
        let err = rupture(&spec, SolverOptions::default()).unwrap_err();
        assert!(err.to_string().contains("contact_angle_1"), "{err}");
    }
}
