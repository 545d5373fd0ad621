//! Closed-form laws of a constant-volume pendular liquid bridge, as used by the thesis
//! (section 2.2.2 and 3.3.2). Equation numbers are the thesis's.
//!
//! Conventions (SI throughout):
//! - `radius` of a sphere–sphere bridge is the capillary radius of eq 45,
//!   R = 2 R1 R2 / (R1 + R2) (not the reduced radius R*). See [`capillary_radius`].
//! - `radius` of a sphere–plate bridge is the sphere's own radius R_i; eq 59
//!   (4π R_i γ cos θ) is then the limit of eq 60 with the wall's capillary radius 2 R_i.
//! - `separation` H is the gap between the two solid surfaces \[m\], `volume` V \[m³\],
//!   `contact_angle` θ the effective angle (θ_i + θ_j)/2 \[rad\], `surface_tension` γ [N/m].
//! - Forces are returned as the magnitude of the attraction \[N\] (≥ 0); the thesis prints
//!   them with a minus sign.

use crate::error::InputError;
use std::f64::consts::PI;

/// Capillary radius of a pair, eq 45: R = 2 R1 R2/(R1+R2); for a wall (`r2 = None`) 2 R1.
pub fn capillary_radius(r1: f64, r2: Option<f64>) -> f64 {
    match r2 {
        Some(r2) => 2.0 * r1 * r2 / (r1 + r2),
        None => 2.0 * r1,
    }
}

/// Immersion height of a sphere–sphere bridge, eq 42:
/// d = (H/2)(−1 + √(1 + 2V/(πRH²))), written as V / (πR (H + √(H² + 2V/(πR))))
/// so that it stays finite and exact at H = 0.
pub fn immersion_height_sphere_sphere(radius: f64, volume: f64, separation: f64) -> f64 {
    let h = separation.max(0.0);
    volume / (PI * radius * (h + (h * h + 2.0 * volume / (PI * radius)).sqrt()))
}

/// Half-filling angle of a sphere–sphere bridge \[rad\], eq 44:
/// α² = (H/R)(−1 + √(1 + 2V/(πRH²))) = 2d/R. At H = 0 this is (2V*/π)^{1/4}.
pub fn filling_angle_sphere_sphere(radius: f64, volume: f64, separation: f64) -> f64 {
    (2.0 * immersion_height_sphere_sphere(radius, volume, separation) / radius).sqrt()
}

/// Ranged capillary force between two spheres, Rabinovich (2005), eq 43 [N, attractive]:
/// F = 2πRγ cos θ / (1 + H/(2d)) + 2πRγ sin α sin(θ + α), with d from eq 42, α from eq 44.
///
/// Note: at H → 0⁺ this exceeds the in-contact force of eq 60 by the wetting term
/// 2πRγ sin α sin(θ+α); the thesis uses eq 60 in contact, so the law jumps at touching.
pub fn rabinovich_sphere_sphere(
    radius: f64,
    volume: f64,
    separation: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    let h = separation.max(0.0);
    let d = immersion_height_sphere_sphere(radius, volume, h);
    let alpha = (2.0 * d / radius).sqrt();
    let laplace = 2.0 * PI * radius * surface_tension * contact_angle.cos() / (1.0 + h / (2.0 * d));
    let wetting = 2.0 * PI * radius * surface_tension * alpha.sin() * (contact_angle + alpha).sin();
    laplace + wetting
}

/// Immersion height of a sphere–plate bridge, eq 34: d = −H + √(H² + V/(πR)),
/// written as (V/(πR)) / (H + √(H² + V/(πR))) to avoid cancellation at large H.
pub fn immersion_height_sphere_plate(radius: f64, volume: f64, separation: f64) -> f64 {
    let h = separation.max(0.0);
    let q = volume / (PI * radius);
    q / (h + (h * h + q).sqrt())
}

/// Half-filling angle of a sphere–plate bridge \[rad\], eq 35 as printed:
/// α² = (2H/R)(−1 + √(1 + 2V/(πRH²))) = 4V / (πR² (H + √(H² + 2V/(πR)))).
///
/// As printed, eq 35 is not the geometric companion of eq 34 (that would be α² = 2d/R,
/// i.e. V instead of 2V under the root); capdem follows the thesis's printed form and
/// the Young–Laplace reference measures the consequence.
pub fn filling_angle_sphere_plate(radius: f64, volume: f64, separation: f64) -> f64 {
    let h = separation.max(0.0);
    (4.0 * volume / (PI * radius * radius * (h + (h * h + 2.0 * volume / (PI * radius)).sqrt())))
        .sqrt()
}

/// Ranged capillary force between a sphere and a plate, Rabinovich (2005), eq 33 [N, attractive]:
/// F = 4πRγ cos θ / (1 + H/d) + 2πRγ sin α sin(θ + α), with d from eq 34, α from eq 35.
pub fn rabinovich_sphere_plate(
    radius: f64,
    volume: f64,
    separation: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    let h = separation.max(0.0);
    let d = immersion_height_sphere_plate(radius, volume, h);
    let alpha = filling_angle_sphere_plate(radius, volume, h);
    let laplace = 4.0 * PI * radius * surface_tension * contact_angle.cos() / (1.0 + h / d);
    let wetting = 2.0 * PI * radius * surface_tension * alpha.sin() * (contact_angle + alpha).sin();
    laplace + wetting
}

/// Capillary force in contact (overlap ≥ 0), eq 60 (sphere–sphere, `capillary_radius` R)
/// or eq 59 (sphere–plate, pass R = 2 R_i): F = 2πRγ cos θ [N, attractive].
pub fn contact_force(capillary_radius: f64, contact_angle: f64, surface_tension: f64) -> f64 {
    contact_force_cos(capillary_radius, contact_angle.cos(), surface_tension)
}

/// [`contact_force`] from cos θ: the pair loop takes cos θ once per material pair, with the
/// same bits.
pub fn contact_force_cos(
    capillary_radius: f64,
    cos_contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    2.0 * PI * capillary_radius * surface_tension * cos_contact_angle
}

/// Rupture distance of Willett et al. (2000) for unequal spheres or a sphere and a plate,
/// eq 52: S_c/R = (1 + θ/4 (ρ + 1)) (V*^{1/3} + (ρ/2 − 2/5) V*^{2/3}),
/// with R the capillary radius (eq 45; 2 R_i for the wall), V* = V/R³ and
/// ρ = R2/R1 = R_small/R_large (0 for the wall), as in the thesis's Appendix A.2/A.3.
/// Returns the full surface separation S_c \[m\] (the printed "2H*" times R).
pub fn willett_rupture_unequal(
    capillary_radius: f64,
    volume: f64,
    contact_angle: f64,
    size_ratio: f64,
) -> f64 {
    let v = volume / capillary_radius.powi(3);
    let s = (1.0 + contact_angle / 4.0 * (size_ratio + 1.0))
        * (v.cbrt() + (size_ratio / 2.0 - 0.4) * v.powf(2.0 / 3.0));
    s * capillary_radius
}

/// Rupture distance of Willett et al. (2000) for equal spheres, eq 53:
/// S_c/R = (1 + θ/2)(V*^{1/3} + 0.1 V*^{2/3}) \[m\], conventions as [`willett_rupture_unequal`].
pub fn willett_rupture_equal(capillary_radius: f64, volume: f64, contact_angle: f64) -> f64 {
    let v = volume / capillary_radius.powi(3);
    (1.0 + 0.5 * contact_angle) * (v.cbrt() + 0.1 * v.powf(2.0 / 3.0)) * capillary_radius
}

/// Two radii count as equal (eq 53 instead of eq 52) within this relative difference: the
/// one equal-radii rule of Willett's choice (docs/model.md §3.5), for the engine, the
/// golden tables, the accuracy maps and `capdem bridge rupture`.
pub const EQUAL_RADII_TOLERANCE: f64 = 1e-9;

/// Whether radii `r_i` and `r_j` count as equal for Willett's choice ([`EQUAL_RADII_TOLERANCE`]).
pub fn radii_equal(r_i: f64, r_j: f64) -> bool {
    let (small, large) = if r_i < r_j { (r_i, r_j) } else { (r_j, r_i) };
    large - small <= EQUAL_RADII_TOLERANCE * large
}

/// Willett's rupture distance as the thesis applies it (eqs 52/53, Appendix A.2/A.3) \[m\]:
/// eq 53 for equal spheres ([`radii_equal`]), eq 52 with ρ = R_small/R_large for unequal
/// ones, and eq 52 with ρ = 0 and R = 2R_i for the wall (`r_j = None`); R of eq 45.
pub fn willett_rupture(r_i: f64, r_j: Option<f64>, volume: f64, contact_angle: f64) -> f64 {
    let r = capillary_radius(r_i, r_j);
    match r_j {
        None => willett_rupture_unequal(r, volume, contact_angle, 0.0),
        Some(r_j) => {
            let (small, large) = if r_i < r_j { (r_i, r_j) } else { (r_j, r_i) };
            if radii_equal(r_i, r_j) {
                willett_rupture_equal(r, volume, contact_angle)
            } else {
                willett_rupture_unequal(r, volume, contact_angle, small / large)
            }
        }
    }
}

/// Rupture distance of Lian et al. (1993), eq 51: S_c/R = (1 + θ/2) V*^{1/3} \[m\].
pub fn lian_rupture(capillary_radius: f64, volume: f64, contact_angle: f64) -> f64 {
    let v = volume / capillary_radius.powi(3);
    (1.0 + 0.5 * contact_angle) * v.cbrt() * capillary_radius
}

/// Liquid-film thickness at which a particle's surface liquid first touches another
/// surface, eqs 47–50: δ_f = r((1 + α_s)^{1/3} − 1) \[m\], with α_s the surface liquid
/// content as a fraction of particle volume. A pair's formation distance is the sum.
pub fn formation_distance(radius: f64, liquid_content: f64) -> f64 {
    radius * ((1.0 + liquid_content).cbrt() - 1.0)
}

/// Largest dimensionless volume V* = V/R³ of a pendular bridge: at V* = (π/2)⁵ ≈ 9.56 the
/// half-filling angle at contact, (2V*/π)^{1/4} (eq 44 at H = 0), reaches 90°: the liquid
/// would wet a whole hemisphere of each sphere, where the toroidal geometry of eqs 42–44 and
/// the rupture fits (eqs 51–53) no longer describe a bridge.
pub const PENDULAR_VOLUME_LIMIT: f64 = 9.563115149540044;

/// Checks a closed form's inputs and result: the half-filling angle in (0, π/2) and the
/// value finite. `law` names the law in the message.
fn checked(law: &str, quantity: &str, value: f64, range: &str) -> Result<f64, InputError> {
    crate::error::check(&format!("{law}: {quantity}"), value, range, |_| true)
}

/// Rabinovich's force (eq 43 between spheres with capillary radius R = `radius` of eq 45,
/// eq 33 on a plate with `radius` the sphere's) with its validity checked: separation
/// finite and ≥ 0, half-filling angle α in (0, π/2). Returns (force \[N\], α \[rad\]).
pub fn rabinovich_checked(
    radius: f64,
    plate: bool,
    volume: f64,
    separation: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> Result<(f64, f64), InputError> {
    let law = "rabinovich";
    crate::error::check(
        &format!("{law}: separation"),
        separation,
        "[0, inf) m",
        |h| h >= 0.0,
    )?;
    let alpha = if plate {
        filling_angle_sphere_plate(radius, volume, separation)
    } else {
        filling_angle_sphere_sphere(radius, volume, separation)
    };
    crate::error::check(
        &format!("{law}: half-filling angle"),
        alpha,
        "(0, 1.5708) rad: a pendular bridge wets less than a hemisphere (eqs 42-44; \
         smaller --volume)",
        |a| a > 0.0 && a < 0.5 * PI,
    )?;
    let force = if plate {
        rabinovich_sphere_plate(radius, volume, separation, contact_angle, surface_tension)
    } else {
        rabinovich_sphere_sphere(radius, volume, separation, contact_angle, surface_tension)
    };
    Ok((checked(law, "force", force, "finite N")?, alpha))
}

/// A rupture fit (eqs 51–53) with its validity checked: V* = V/R³ in
/// (0, [`PENDULAR_VOLUME_LIMIT`]], the distance finite and > 0.
pub fn rupture_checked(
    law: &str,
    capillary_radius: f64,
    volume: f64,
    rupture: impl FnOnce() -> f64,
) -> Result<f64, InputError> {
    let v_star = volume / capillary_radius.powi(3);
    crate::error::check(
        &format!("{law}: volume/R^3"),
        v_star,
        &format!(
            "(0, {PENDULAR_VOLUME_LIMIT}]: beyond it the bridge is not pendular (half-filling \
             angle at contact above 90°, eq 44; R the capillary radius of eq 45)"
        ),
        |v| v > 0.0 && v <= PENDULAR_VOLUME_LIMIT,
    )?;
    let s = rupture();
    crate::error::check(&format!("{law}: rupture distance"), s, "(0, inf) m", |s| {
        s > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const GAMMA: f64 = 0.073;

    #[test]
    fn sphere_sphere_force_at_contact_is_eq60_plus_wetting_term() {
        let (r, v, theta): (f64, f64, f64) = (20e-6, 1e-3 * (20e-6f64).powi(3), 5f64.to_radians());
        let alpha = (2.0 * v / (PI * r.powi(3))).powf(0.25);
        let expected = contact_force(r, theta, GAMMA)
            + 2.0 * PI * r * GAMMA * alpha.sin() * (theta + alpha).sin();
        assert_relative_eq!(
            rabinovich_sphere_sphere(r, v, 0.0, theta, GAMMA),
            expected,
            max_relative = 1e-12
        );
    }

    #[test]
    fn cancellation_free_forms_match_printed_forms() {
        // eq 42 and eq 34 as printed, at a separation where no cancellation occurs.
        let (r, v, h) = (20e-6, 1e-17, 1e-6);
        let printed_42 = h / 2.0 * (-1.0 + (1.0 + 2.0 * v / (PI * r * h * h)).sqrt());
        let printed_34 = -h + (h * h + v / (PI * r)).sqrt();
        let printed_35 = 2.0 * h / r * (-1.0 + (1.0 + 2.0 * v / (PI * r * h * h)).sqrt());
        assert_relative_eq!(
            immersion_height_sphere_sphere(r, v, h),
            printed_42,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            immersion_height_sphere_plate(r, v, h),
            printed_34,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            filling_angle_sphere_plate(r, v, h).powi(2),
            printed_35,
            max_relative = 1e-12
        );
    }

    #[test]
    fn forces_decay_with_separation() {
        let (r, v, theta) = (20e-6, 1e-17, 0.1);
        let mut last_ss = f64::INFINITY;
        let mut last_sp = f64::INFINITY;
        for k in 1..50 {
            let h = k as f64 * 1e-7;
            let ss = rabinovich_sphere_sphere(r, v, h, theta, GAMMA);
            let sp = rabinovich_sphere_plate(r, v, h, theta, GAMMA);
            assert!(ss < last_ss && sp < last_sp);
            last_ss = ss;
            last_sp = sp;
        }
    }

    #[test]
    fn willett_unequal_at_size_ratio_one_coincides_with_equal_fit() {
        // eq 52 at ρ = 1 is (1+θ/2)(V^{1/3} + 0.1 V^{2/3}) too: the two fits coincide there.
        let (r, v, theta) = (20e-6, 1e-3 * (20e-6f64).powi(3), 0.2);
        assert_relative_eq!(
            willett_rupture_unequal(r, v, theta, 1.0),
            willett_rupture_equal(r, v, theta),
            max_relative = 1e-12
        );
        assert!(lian_rupture(r, v, theta) < willett_rupture_equal(r, v, theta));
    }

    #[test]
    fn formation_distance_solves_eq50() {
        let (r, a) = (11e-6, 0.01);
        let d = formation_distance(r, a);
        let residual = a * r.powi(3) - 3.0 * r * r * d - 3.0 * r * d * d - d.powi(3);
        assert!(residual.abs() < 1e-12 * r.powi(3));
    }

    #[test]
    fn checked_forms_refuse_outside_the_pendular_range() {
        let (r, theta) = (1e-5, 5f64.to_radians());
        // Inside: the same numbers as the unchecked laws.
        let (f, a) = rabinovich_checked(r, false, 1e-18, 1e-7, theta, 0.073).unwrap();
        assert_eq!(f, rabinovich_sphere_sphere(r, 1e-18, 1e-7, theta, 0.073));
        assert!(a > 0.0 && a < 0.5 * PI);
        let s = rupture_checked("willett", r, 1e-18, || {
            willett_rupture_equal(r, 1e-18, theta)
        });
        assert_eq!(s.unwrap(), willett_rupture_equal(r, 1e-18, theta));
        // Outside: an error naming the range, never NaN or an angle of 5e78 rad.
        let e = rabinovich_checked(r, false, 1e300, 0.0, theta, 0.073).unwrap_err();
        assert!(e.to_string().contains("half-filling angle"), "{e}");
        let e = rupture_checked("willett", r, 1e300, || {
            willett_rupture_unequal(r, 1e300, theta, 0.5)
        })
        .unwrap_err();
        assert!(e.to_string().contains("(0, 9.563115149540044]"), "{e}");
        assert!(rabinovich_checked(r, true, 1e-18, f64::NAN, theta, 0.073).is_err());
        // The limit is where the contact filling angle reaches 90°.
        let v = PENDULAR_VOLUME_LIMIT * r.powi(3);
        assert!((filling_angle_sphere_sphere(r, v, 0.0) - 0.5 * PI).abs() < 1e-9);
    }
}
