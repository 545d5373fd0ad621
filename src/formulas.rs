//! One function per published pair formula used in more than one place: the engine's
//! contact laws, the analysis (bond energies, Δ), the golden tables and the verification kit
//! all call these, so the golden numbers test the engine's own arithmetic. SI units
//! throughout; equation numbers are the thesis's (docs/model.md §1–§2).

use std::f64::consts::PI;

/// Effective modulus of two solids (E_i, ν_i) and (E_j, ν_j), eq 10:
/// 1/E* = (1 − ν_i²)/E_i + (1 − ν_j²)/E_j \[Pa\].
#[inline]
pub fn effective_modulus(e_i: f64, nu_i: f64, e_j: f64, nu_j: f64) -> f64 {
    1.0 / ((1.0 - nu_i.powi(2)) / e_i + (1.0 - nu_j.powi(2)) / e_j)
}

/// Effective shear modulus, eq 11 as corrected (docs/model.md §1):
/// 1/G* = 2(2 − ν_i)(1 + ν_i)/E_i + 2(2 − ν_j)(1 + ν_j)/E_j \[Pa\].
#[inline]
pub fn effective_shear_modulus(e_i: f64, nu_i: f64, e_j: f64, nu_j: f64) -> f64 {
    1.0 / (2.0 * (2.0 - nu_i) * (1.0 + nu_i) / e_i + 2.0 * (2.0 - nu_j) * (1.0 + nu_j) / e_j)
}

/// JKR pull-off force F_c = (3/2) π W R* \[N\] (eq 14), for interface energy W \[J/m²\] and
/// reduced radius R* \[m\] (a wall: R* = R_i, eq 66).
#[inline]
pub fn jkr_pull_off_force(surface_energy: f64, reduced_radius: f64) -> f64 {
    1.5 * PI * surface_energy * reduced_radius
}

/// JKR equilibrium contact radius a0 = (9πWR*²/(2E*))^{1/3} \[m\] (eq 15, its cube root
/// restored, docs/model.md §2.3).
#[inline]
pub fn jkr_equilibrium_radius(surface_energy: f64, reduced_radius: f64, e_star: f64) -> f64 {
    (9.0 * PI * surface_energy * reduced_radius.powi(2) / (2.0 * e_star)).cbrt()
}
