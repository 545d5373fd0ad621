//! Energy checks of every conservative part of every contact law, through the engine's
//! two-body scenes (the force is read from `Simulation::evaluate_forces`, as a run applies it):
//!
//! - **force = −dU/dδ**: the engine's force against a fourth-order central finite difference
//!   of a potential derived here analytically (Hertz, JKR on its stable branch, the Laplace term
//!   of Rabinovich's capillary force, the in-contact capillary force, the Mindlin spring) or,
//!   where no closed form exists (the wetting term of Rabinovich's force), integrated
//!   numerically with Gauss–Legendre quadrature from the printed formula;
//! - **closed loops**: the work of the conservative force along a load and an unload on the
//!   same branch, integrated with two different Gauss–Legendre rules (each exact, or exact to
//!   round-off, for the integrand in the variable used), is zero to round-off, and each leg
//!   equals the potential difference;
//! - **hysteretic JKR**: the work of a full approach–load–unload–break cycle against the
//!   published energy lost per cycle (Thornton & Ning 1998) and the separation energy from
//!   equilibrium (Dominik & Tielens 1997).
//!
//! Restitution e = 1 (β = 0) everywhere, and the bodies are placed at rest: no damping acts, so
//! the engine's force is the conservative part alone. The wall variants run through the same
//! code as pairs except Rabinovich's sphere–plate force (eqs 33–35), which has its own; both
//! are checked. Not conservative, so not here: the restitution and Nase viscous dampers, the
//! Coulomb slider beyond the elastic range and the constant rolling torque (dissipative by
//! design), and the exact Young–Laplace table law (piecewise-cubic interpolation: its force is
//! checked to be a state function of the gap instead).
//!
//! Sign conventions: δ > 0 is overlap, F_n > 0 repulsive, so dU/dδ = F_n for the stored energy
//! U(δ) (equivalently F = −dU/dx along the separation x = −δ); across a gap H the capillary
//! attraction is F_att = dE/dH.

use capdem::contact::LawKind;
use capdem::engine::{ContactId, SimConfig, Simulation, Wall};
use capdem::material::Materials;
use capdem::state::{Particles, Vec3};
use std::f64::consts::PI;

const DENSITY: f64 = 2500.0;
const DT: f64 = 1e-10;
const EPS: f64 = f64::EPSILON;

// ------------------------------------------------------------------ numerical tools

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on the Legendre recurrence), nodes
/// ascending. Exact for polynomials of degree ≤ 2n − 1.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let legendre = |x: f64| {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let k = k as f64;
            let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
            p0 = p1;
            p1 = p2;
        }
        // P_n(x) and P_n'(x) = n (x P_n − P_{n−1}) / (x² − 1).
        (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
    };
    let mut out: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() <= 1e-17 {
                    break;
                }
            }
            let (_, dp) = legendre(x);
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// ∫ f(t) dt from `t0` to `t1` (either order) with `n`-point Gauss–Legendre, the nodes visited
/// in the order of travel from t0 to t1 (so a stateful `f` sees a monotone path). Returns the
/// integral and Σ|terms| (the scale of its round-off).
fn integrate(n: usize, t0: f64, t1: f64, mut f: impl FnMut(f64) -> f64) -> (f64, f64) {
    let (mid, half) = (0.5 * (t0 + t1), 0.5 * (t1 - t0));
    let mut sum = 0.0;
    let mut abs = 0.0;
    for (x, w) in gauss_legendre(n) {
        let term = half * w * f(mid + half * x);
        sum += term;
        abs += term.abs();
    }
    (sum, abs)
}

/// Composite Gauss–Legendre: `panels` equal panels of `n` nodes each, visited in order.
fn integrate_panels(
    panels: usize,
    n: usize,
    t0: f64,
    t1: f64,
    mut f: impl FnMut(f64) -> f64,
) -> (f64, f64) {
    let step = (t1 - t0) / panels as f64;
    let (mut sum, mut abs) = (0.0, 0.0);
    for k in 0..panels {
        let a = t0 + k as f64 * step;
        let (s, m) = integrate(n, a, a + step, &mut f);
        sum += s;
        abs += m;
    }
    (sum, abs)
}

/// Fourth-order central difference of `u` at `x` with step `h`: error h⁴ u⁽⁵⁾/30.
fn derivative(u: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (u(x - 2.0 * h) - 8.0 * u(x - h) + 8.0 * u(x + h) - u(x + 2.0 * h)) / (12.0 * h)
}

/// Asserts `error ≤ bound` and prints both (`--nocapture` shows every margin).
fn within(what: &str, error: f64, bound: f64) {
    eprintln!("{what}: {error:.2e} (bound {bound:.0e})");
    assert!(error <= bound, "{what}: {error:e} exceeds {bound:e}");
}

// ------------------------------------------------------------------ two-body scenes

/// Table 3:1 materials with e = 1 for both interactions: β = 0, no dashpot anywhere.
fn elastic_materials() -> Materials {
    let mut m = Materials::table_3_1();
    m.particle_particle.restitution = 1.0;
    m.particle_wall.restitution = 1.0;
    m
}

/// Particle 0 of radius r0 with particle 1 (radius r1, on +x) or the wall z = 0 (`None`),
/// at rest, placed at a given overlap δ (gap −δ).
struct Scene {
    sim: Simulation,
    r0: f64,
    r1: Option<f64>,
}

impl Scene {
    fn new(law: LawKind, r0: f64, r1: Option<f64>, overlap: f64) -> Scene {
        let mut p = Particles::default();
        let wall = match r1 {
            Some(r1) => {
                p.push(Vec3::zeros(), r0, DENSITY, 0);
                p.push(Vec3::new(r0 + r1 - overlap, 0.0, 0.0), r1, DENSITY, 0);
                None
            }
            None => {
                p.push(Vec3::new(0.0, 0.0, r0 - overlap), r0, DENSITY, 0);
                Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap())
            }
        };
        let config = SimConfig {
            materials: elastic_materials(),
            wall,
            law,
            conventions: law.preset_conventions(),
            time_step: DT,
        };
        let mut sim = Simulation::new(config, p).expect("valid two-body scene");
        sim.evaluate_forces(false);
        Scene { sim, r0, r1 }
    }

    /// The scene of a wet law: the bridge forms at contact (`set_liquid_content` while the
    /// bodies overlap by 1 nm); returns its volume.
    fn wet(law: LawKind, r0: f64, r1: Option<f64>, liquid_content: f64) -> (Scene, f64) {
        let mut s = Scene::new(law, r0, r1, 1e-9);
        s.sim.set_liquid_content(liquid_content).unwrap();
        let volume = s.history().bridge.expect("bridge formed at contact").volume;
        (s, volume)
    }

    fn id(&self) -> ContactId {
        match self.r1 {
            Some(_) => ContactId::Pair(0, 1),
            None => ContactId::Wall(0),
        }
    }

    fn history(&self) -> capdem::contact::ContactHistory {
        match self.r1 {
            Some(_) => self.sim.pair_history(0, 1),
            None => self.sim.wall_history(0),
        }
        .copied()
        .unwrap_or_default()
    }

    /// Unit normal from particle 0 to the other body.
    fn normal(&self) -> Vec3 {
        match self.r1 {
            Some(_) => Vec3::x(),
            None => -Vec3::z(),
        }
    }

    fn place(&mut self, overlap: f64) {
        let p = &mut self.sim.particles;
        match self.r1 {
            Some(r1) => p.position[1] = Vec3::new(self.r0 + r1 - overlap, 0.0, 0.0),
            None => p.position[0] = Vec3::new(0.0, 0.0, self.r0 - overlap),
        }
    }

    /// Normal force on particle 0, positive repulsive, at `overlap` (history carried on).
    fn normal_force(&mut self, overlap: f64) -> f64 {
        self.place(overlap);
        self.sim.evaluate_forces(false);
        -self.sim.particles.force[0].dot(&self.normal())
    }

    fn reduced_radius(&self) -> f64 {
        self.r1.map_or(self.r0, |r1| self.r0 * r1 / (self.r0 + r1))
    }

    /// Capillary radius of eq 45 (wall: R_i, the radius eqs 33–35 use).
    fn bridge_radius(&self) -> f64 {
        self.r1
            .map_or(self.r0, |r1| 2.0 * self.r0 * r1 / (self.r0 + r1))
    }
}

/// E* of eq 10, W of eq 58 and G* (Mindlin 1949: 1/G* = (2 − ν_i)/G_i + (2 − ν_j)/G_j with
/// G = E/(2(1 + ν)), each per body) from Table 3:1 (wall: the wall's material).
fn moduli(wall: bool) -> (f64, f64, f64) {
    let m = Materials::table_3_1();
    let a = m.particles[0];
    let b = if wall { m.wall } else { a };
    let e_star = 1.0
        / ((1.0 - a.poisson_ratio.powi(2)) / a.young_modulus
            + (1.0 - b.poisson_ratio.powi(2)) / b.young_modulus);
    let shear = |e: f64, nu: f64| e / (2.0 * (1.0 + nu));
    let g_star = 1.0
        / ((2.0 - a.poisson_ratio) / shear(a.young_modulus, a.poisson_ratio)
            + (2.0 - b.poisson_ratio) / shear(b.young_modulus, b.poisson_ratio));
    let w = (a.surface_energy * b.surface_energy).sqrt();
    (e_star, w, g_star)
}

const CASES: [(f64, Option<f64>); 3] = [(11e-6, Some(11e-6)), (11e-6, Some(44e-6)), (11e-6, None)];

// ------------------------------------------------------------------ Hertz

/// Hertz: U(δ) = (8/15) E* √R* δ^{5/2} (eq 4 integrated), for pairs and the wall.
#[test]
fn hertz_force_is_minus_the_gradient_of_its_potential_and_a_loop_does_no_work() {
    for (r0, r1) in CASES {
        let mut s = Scene::new(LawKind::HertzFrictionless, r0, r1, 0.0);
        let (e_star, _, _) = moduli(r1.is_none());
        let r = s.reduced_radius();
        let u = |d: f64| 8.0 / 15.0 * e_star * r.sqrt() * d.max(0.0).powf(2.5);
        for frac in [1e-3, 1e-2, 0.1] {
            let d = frac * r;
            let f = s.normal_force(d);
            // Basis: h = 1e-3 δ: truncation (h/δ)⁴·|U⁽⁵⁾δ⁴/U′|/30 ≈ 1e-14, round-off
            // ε δ/h ≈ 2e-13, the overlap the engine sees from the positions within
            // ε (r_i + r_j) ≈ 1e-20 m, i.e. ≤ 2e-12 of δ at δ = 1e-3 R*: 1e-10 covers all.
            let fd = derivative(u, d, 1e-3 * d);
            let what = format!("Hertz {r1:?} δ = {frac} R*: |F/(dU/dδ) − 1| (F = {f})");
            within(&what, (f / fd - 1.0).abs(), 1e-10);
        }
        // Loop 0 → δ_max → 0 with δ = δ_max τ²: the work integrand F dδ/dτ ∝ τ⁴ is a
        // polynomial, integrated exactly by 7 nodes out and 5 back.
        let d_max = 0.1 * r;
        let mut leg = |n: usize, t0: f64, t1: f64| {
            integrate(n, t0, t1, |t| {
                s.normal_force(d_max * t * t) * 2.0 * d_max * t
            })
        };
        let (out, m_out) = leg(7, 0.0, 1.0);
        let (back, m_back) = leg(5, 1.0, 0.0);
        // Basis: ≤ 12 terms, each a force of ~10 flops and an overlap rounded from positions
        // (above): 1e-12 of Σ|terms|.
        let what = format!("Hertz {r1:?}: |loop work| / Σ|terms|");
        within(&what, (out + back).abs() / (m_out + m_back), 1e-12);
        let what = format!("Hertz {r1:?}: |∫F dδ / U(δ_max) − 1|");
        within(&what, (out / u(d_max) - 1.0).abs(), 1e-12);
    }
}

// ------------------------------------------------------------------ JKR

/// JKR relations written here from Johnson, Kendall & Roberts (1971), independently of
/// `capdem::contact::JkrGeometry`: δ(a) = a²/R* − c√a, F(a) = 4E*a³/(3R*) − 2E*c a^{3/2},
/// c = √(2πW/E*), and the stored energy along the stable branch, from ∫F dδ = ∫F δ′(a) da,
/// U(a) = E*(8a⁵/(15R*²) − (4/3) c a^{7/2}/R* + c²a²/2) (+ a constant).
struct JkrTheory {
    r: f64,
    e: f64,
    w: f64,
    c: f64,
}

impl JkrTheory {
    fn new(r: f64, wall: bool) -> Self {
        let (e, w, _) = moduli(wall);
        JkrTheory {
            r,
            e,
            w,
            c: (2.0 * PI * w / e).sqrt(),
        }
    }
    fn pull_off(&self) -> f64 {
        1.5 * PI * self.w * self.r
    }
    fn a0(&self) -> f64 {
        (9.0 * PI * self.w * self.r * self.r / (2.0 * self.e)).cbrt()
    }
    fn overlap(&self, a: f64) -> f64 {
        a * a / self.r - self.c * a.sqrt()
    }
    fn energy(&self, a: f64) -> f64 {
        self.e
            * (8.0 / 15.0 * a.powi(5) / (self.r * self.r)
                - 4.0 / 3.0 * self.c * a.powf(3.5) / self.r
                + 0.5 * self.c * self.c * a * a)
    }
    /// Stable-branch contact radius of overlap δ (x = √a above x_c = (cR*/4)^{1/3}, where
    /// x⁴/R* − cx increases), by bisection to the last bit.
    fn radius(&self, overlap: f64) -> f64 {
        let g = |x: f64| x.powi(4) / self.r - self.c * x - overlap;
        let mut lo = (self.c * self.r / 4.0).cbrt();
        let mut hi = 2.0 * lo;
        while g(hi) < 0.0 {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let x = 0.5 * (lo + hi);
        x * x
    }
    /// U(δ) on the stable branch.
    fn energy_at(&self, overlap: f64) -> f64 {
        self.energy(self.radius(overlap))
    }
    /// Critical (displacement-controlled) break |δ_c| = a0²/(2·6^{1/3} R*).
    fn critical_depth(&self) -> f64 {
        self.a0().powi(2) / (2.0 * 6f64.cbrt() * self.r)
    }
}

/// The work ∫F dδ through the engine along the stable branch, from contact radius a_from to
/// a_to, in the variable t = √a: the integrand F(t²)·dδ/dt is a polynomial of degree 9, so an
/// n ≥ 5 Gauss–Legendre rule is exact.
fn jkr_branch_work(s: &mut Scene, j: &JkrTheory, n: usize, a_from: f64, a_to: f64) -> (f64, f64) {
    integrate(n, a_from.sqrt(), a_to.sqrt(), |t| {
        let d = j.overlap(t * t);
        s.normal_force(d) * (4.0 * t.powi(3) / j.r - j.c)
    })
}

/// JKR on its stable branch (the one loading and unloading share, down to the critical
/// break): the engine's force is dU/dδ, in compression and in tension, and a load–unload
/// loop on the branch does no work.
#[test]
fn jkr_force_is_minus_the_gradient_of_its_potential_and_a_loop_on_the_branch_does_no_work() {
    for (r0, r1) in CASES {
        let mut s = Scene::new(LawKind::JkrFrictionless, r0, r1, 0.0);
        let j = JkrTheory::new(s.reduced_radius(), r1.is_none());
        let (a0, fc) = (j.a0(), j.pull_off());
        let scale = a0 * a0 / j.r;
        assert!(s.history().attached, "{r1:?}: attached at touching");
        for u in [0.5, 0.8, 1.0, 1.5, 2.5] {
            let d = j.overlap(u * a0);
            let f = s.normal_force(d);
            // Basis: h = 1e-4 a0²/R*. Truncation h⁴U⁽⁵⁾/30 is largest next to the branch end
            // (U ∝ (δ − δ_c)^{3/2} there): ≤ 1e-10 F_c for a ≥ a0/2, 0.05 a0²/R* from δ_c.
            // Round-off: √a from the bisection to its last bit gives U an error
            // |F|·(x dδ/dx)·ε ≈ |F|·4a²/R*·ε, i.e. ≤ 6e-11 |F| after dividing by h for
            // a ≤ 2.5 a0, and the terms of U cancel to ~1e-11 F_c; the engine's Newton solve
            // and the overlap from the positions add ≤ 1e-12 F_c. 1e-9 max(|F|, F_c).
            let fd = derivative(|x| j.energy_at(x), d, 1e-4 * scale);
            let what = format!("JKR {r1:?} a = {u} a0: |F − dU/dδ| / max(|F|, F_c) (F = {f})");
            within(&what, (f - fd).abs() / f.abs().max(fc), 1e-9);
        }
        // Loop from a = a0/2 (in tension) to 3 a0 and back, 12 nodes out and 9 back.
        let (out, m_out) = jkr_branch_work(&mut s, &j, 12, 0.5 * a0, 3.0 * a0);
        let (back, m_back) = jkr_branch_work(&mut s, &j, 9, 3.0 * a0, 0.5 * a0);
        assert!(s.history().attached, "{r1:?}: stayed on the branch");
        // Basis: the overlap the engine sees is rounded to ε(r_i + r_j) ≈ 1e-20 m, 4e-13 F_c
        // through the stiffness 2E*a; 21 terms: 1e-11 of Σ|terms|.
        let what = format!("JKR {r1:?}: |loop work| / Σ|terms|");
        within(&what, (out + back).abs() / (m_out + m_back), 1e-11);
        let du = j.energy(3.0 * a0) - j.energy(0.5 * a0);
        let what = format!("JKR {r1:?}: |∫F dδ − ΔU| / Σ|terms|");
        within(&what, (out - du).abs() / m_out, 1e-11);
    }
}

/// The hysteretic JKR cycle: approach from a gap (no force), touch (the force jumps to
/// −8/9 F_c at δ = 0, no work), load to 3 a0, unload through tension to the critical break
/// (the force jumps from −5/9 F_c to 0 at δ_c, no work), back to the gap (no force). The work
/// done on the contact over the cycle is the energy lost at the break:
/// ∫_{δ=0}^{δ_c} F dδ = U(a_c) − U(a_touch), a_touch = (2/3)^{2/3} a0, a_c = a0/6^{2/3};
/// Thornton & Ning (1998) give it as 7.09 (W⁵R*⁴/E*²)^{1/3}. From equilibrium (a0, F = 0) to
/// the break it is Dominik & Tielens's (1997) E_break = 1.54 F_c |δ_c|.
#[test]
fn jkr_cycle_loses_the_published_energy_at_the_break() {
    for (r0, r1) in CASES {
        let j = JkrTheory::new(reduced_radius_of(r0, r1), r1.is_none());
        let (a0, fc) = (j.a0(), j.pull_off());
        let depth = j.critical_depth();
        let mut s = Scene::new(LawKind::JkrFrictionless, r0, r1, -0.5 * depth);
        // Approach from half the critical depth: no contact, no force, until δ = 0.
        let (approach, _) = integrate(8, -0.5 * depth, -1e-3 * depth, |d| s.normal_force(d));
        assert_eq!(approach, 0.0, "{r1:?}: force before touching");
        assert!(!s.history().attached);
        let touch = s.normal_force(0.0);
        assert!(s.history().attached, "{r1:?}: touching attaches");
        // Basis: the engine's Newton solve at δ = 0 and the JKR relations, round-off.
        within(
            &format!("JKR {r1:?}: |F(0)/F_c + 8/9|"),
            (touch / fc + 8.0 / 9.0).abs(),
            1e-9,
        );
        let (a_touch, a_c) = (
            (2.0f64 / 3.0).powf(2.0 / 3.0) * a0,
            a0 / 6f64.powf(2.0 / 3.0),
        );
        let (load, _) = jkr_branch_work(&mut s, &j, 10, a_touch, 3.0 * a0);
        let (unload, _) = jkr_branch_work(&mut s, &j, 10, 3.0 * a0, a_c);
        assert!(
            s.history().attached,
            "{r1:?}: holds down to the last node above δ_c"
        );
        let last = s.normal_force(-depth * (1.0 + 1e-9));
        assert_eq!(last, 0.0, "{r1:?}: broken just past δ_c");
        assert!(!s.history().attached);
        let (retreat, _) = integrate(8, -depth * (1.0 + 1e-9), -0.5 * depth, |d| {
            s.normal_force(d)
        });
        assert_eq!(retreat, 0.0, "{r1:?}: no force after the break");
        let lost = load + unload;
        // The closed form of the same integral. Basis: Gauss–Legendre exact for the
        // polynomial integrand; forces as in the loop test above: 1e-10.
        let closed = j.energy(a_c) - j.energy(a_touch);
        let what = format!("JKR cycle {r1:?}: |work / closed form − 1| (work {lost} J)");
        within(&what, (lost / closed - 1.0).abs(), 1e-10);
        // Published: 7.09, printed to three digits (±0.005).
        let tn = lost / (j.w.powi(5) * j.r.powi(4) / (j.e * j.e)).cbrt();
        let what = format!("JKR cycle {r1:?}: |work/(W⁵R*⁴/E*²)^(1/3) − 7.09| ({tn})");
        within(&what, (tn - 7.09).abs(), 0.005);
        // Published: E_break = 1.54 F_c δ_c (±0.005, three digits), from a0 to the break.
        let (from_rest, _) = jkr_branch_work(&mut s, &j, 10, a0, a_c);
        let dt = from_rest / (fc * depth);
        let what = format!("JKR {r1:?}: |E_break/(F_c|δ_c|) − 1.54| ({dt})");
        within(&what, (dt - 1.54).abs(), 0.005);
    }
}

fn reduced_radius_of(r0: f64, r1: Option<f64>) -> f64 {
    r1.map_or(r0, |r1| r0 * r1 / (r0 + r1))
}

// ------------------------------------------------------------------ capillary bridge

/// Rabinovich's capillary force across a gap 0 < H < S_c, written here from the thesis's
/// eqs 42–44 (pair, capillary radius R of eq 45) and 33–35 (plate, sphere radius R, eq 35 as
/// printed): F = F_L + F_w with the Laplace term F_L = 2πRγ cos θ · (−2 d′(H)), d of eq 42
/// (q = 2V/(πR)) or eq 34 (q = V/(πR)), d = (√(H² + q) − H)/k (k = 2 pair, 1 plate), and the
/// wetting term F_w = 2πRγ sin α sin(θ + α). F_L has the potential E_L(H) = −4πRγ cos θ d(H)
/// (F_att = dE/dH); F_w has none in closed form.
struct Rabinovich {
    radius: f64,
    volume: f64,
    theta: f64,
    gamma: f64,
    plate: bool,
}

impl Rabinovich {
    fn immersion(&self, h: f64) -> f64 {
        if self.plate {
            -h + (h * h + self.volume / (PI * self.radius)).sqrt()
        } else {
            0.5 * (-h + (h * h + 2.0 * self.volume / (PI * self.radius)).sqrt())
        }
    }
    fn laplace_energy(&self, h: f64) -> f64 {
        -4.0 * PI * self.radius * self.gamma * self.theta.cos() * self.immersion(h)
    }
    fn wetting_force(&self, h: f64) -> f64 {
        let (r, v) = (self.radius, self.volume);
        let alpha = if self.plate {
            // Eq 35 as printed: α² = (2H/R)(−1 + √(1 + 2V/(πRH²))).
            (2.0 * h / r * (-1.0 + (1.0 + 2.0 * v / (PI * r * h * h)).sqrt())).sqrt()
        } else {
            // Eq 44: α² = (H/R)(−1 + √(1 + 2V/(πRH²))).
            (h / r * (-1.0 + (1.0 + 2.0 * v / (PI * r * h * h)).sqrt())).sqrt()
        };
        2.0 * PI * r * self.gamma * alpha.sin() * (self.theta + alpha).sin()
    }
    /// E(x) − E(h0) = E_L(x) − E_L(h0) + ∫_{h0}^{x} F_w, the wetting part by 8-point
    /// Gauss–Legendre (the integrand is analytic on the short interval: exact to round-off).
    fn energy_from(&self, h0: f64, x: f64) -> f64 {
        self.laplace_energy(x) - self.laplace_energy(h0)
            + integrate(8, h0, x, |h| self.wetting_force(h)).0
    }
}

const WET_LAW: LawKind = LawKind::WetHertzBridgeStatic;
const LIQUID: f64 = 1e-3; // 0.1 %, the middle of the thesis's liquid contents

fn rabinovich_of(s: &Scene, volume: f64) -> Rabinovich {
    let m = Materials::table_3_1();
    Rabinovich {
        radius: s.bridge_radius(),
        volume,
        theta: match s.r1 {
            Some(_) => m.particles[0].contact_angle,
            None => 0.5 * (m.particles[0].contact_angle + m.wall.contact_angle),
        },
        gamma: m.liquid.surface_tension,
        plate: s.r1.is_none(),
    }
}

/// The engine's capillary attraction across a gap is dE/dH, and a separation–approach loop
/// at constant volume does no work (pairs of equal and unequal spheres, and the wall).
#[test]
fn capillary_force_is_the_gradient_of_its_potential_and_a_loop_does_no_work() {
    for (r0, r1) in CASES {
        let (mut s, volume) = Scene::wet(WET_LAW, r0, r1, LIQUID);
        // The volume the engine gave the bridge: 16 % of each particle's α_s V_p (thesis
        // 3.3.2.1). Basis: two products and a sum, round-off.
        let share = |r: f64| 0.16 * LIQUID * 4.0 / 3.0 * PI * r.powi(3);
        let expected = share(r0) + r1.map_or(0.0, share);
        assert!(
            (volume / expected - 1.0).abs() < 8.0 * EPS,
            "{r1:?}: V {volume}"
        );
        let rupture = s.history().bridge.unwrap().rupture_distance;
        let law = rabinovich_of(&s, volume);
        let n = s.normal();
        let attraction = |s: &mut Scene, h: f64| {
            s.place(-h);
            s.sim.evaluate_forces(false);
            s.sim.particles.force[0].dot(&n)
        };
        let q = if law.plate { 1.0 } else { 2.0 } * volume / (PI * law.radius);
        for frac in [0.05, 0.25, 0.5, 0.9] {
            let h = frac * rupture;
            let f = attraction(&mut s, h);
            // Basis: h_fd = 1e-4 S_c; the force varies on L = min(H, √q) ≥ 0.05 S_c, so the
            // truncation (h_fd/L)⁴/30 ≤ 1e-11; round-off ε L/h_fd ≈ 1e-13; the gap the engine
            // sees from the positions within ε(r_i + r_j), 1e-13 of L: 1e-9.
            let fd = derivative(|x| law.energy_from(h, x), h, 1e-4 * rupture);
            let what = format!("capillary {r1:?} H = {frac} S_c: |F/(dE/dH) − 1| (F = {f})");
            within(&what, (f / fd - 1.0).abs(), 1e-9);
        }
        // Loop H = 0.02 S_c → 0.95 S_c → 0.02 S_c, bridge intact. The force is analytic in H
        // with its nearest singularity at H = ±i√q (√q ≈ 0.3 S_c): 10 panels of 12 nodes out
        // and 7 of 15 back each converge far below round-off.
        let (h1, h2) = (0.02 * rupture, 0.95 * rupture);
        let (out, m_out) = integrate_panels(10, 12, h1, h2, |h| attraction(&mut s, h));
        let (back, m_back) = integrate_panels(7, 15, h2, h1, |h| attraction(&mut s, h));
        assert!(
            s.history().bridge.is_some_and(|b| b.volume == volume),
            "{r1:?}: the bridge held, its volume unchanged"
        );
        // Basis: ~225 terms, each a force of ~40 flops with sqrt/sin: 1e-12 of Σ|terms|.
        let what = format!("capillary {r1:?}: |loop work| / Σ|terms|");
        within(&what, (out + back).abs() / (m_out + m_back), 1e-12);
        // Each leg is the potential difference: the Laplace part in closed form, the wetting
        // part by composite Gauss–Legendre of the printed formula. Basis: both quadratures
        // converged to round-off (above): 1e-11.
        let de = law.laplace_energy(h2) - law.laplace_energy(h1)
            + integrate_panels(20, 16, h1, h2, |h| law.wetting_force(h)).0;
        let what = format!("capillary {r1:?}: |∫F dH / ΔE − 1| (√q = {:e} m)", q.sqrt());
        within(&what, (out / de - 1.0).abs(), 1e-11);
    }
}

/// In contact (δ ≥ 0) the wet Hertz law adds the constant attraction of eq 60 (pair,
/// 2πRγ cos θ, R of eq 45) or eq 59 (wall, 4πR_iγ cos θ): U(δ) = (8/15)E*√R* δ^{5/2} − F_cap δ.
#[test]
fn wet_contact_force_is_minus_the_gradient_of_its_potential_and_a_loop_does_no_work() {
    for (r0, r1) in CASES {
        let (mut s, _) = Scene::wet(WET_LAW, r0, r1, LIQUID);
        let (e_star, _, _) = moduli(r1.is_none());
        let law = rabinovich_of(&s, 0.0);
        // Eq 60 with eq 45's R; for the wall eq 59 = eq 60 with 2R_i.
        let rc = if law.plate { 2.0 * r0 } else { law.radius };
        let f_cap = 2.0 * PI * rc * law.gamma * law.theta.cos();
        let r = s.reduced_radius();
        let u = |d: f64| 8.0 / 15.0 * e_star * r.sqrt() * d.powf(2.5) - f_cap * d;
        for frac in [1e-3, 1e-2, 0.1] {
            let d = frac * r;
            let f = s.normal_force(d);
            // Basis as for Hertz, relative to the larger of the two terms.
            let fd = derivative(u, d, 1e-3 * d);
            let size = f_cap.max(8.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5));
            let what = format!("wet contact {r1:?} δ = {frac} R*: |F − dU/dδ| / max term");
            within(&what, (f - fd).abs() / size, 1e-10);
        }
        // Loop δ = 0 … 0.1 R* and back with δ = δ_max τ²: the eq 60/59 force acts from δ = 0
        // on, so the integrand (F_Hertz − F_cap)·2δ_max τ is a polynomial of degree 4, exact
        // with 9 nodes out and 6 back.
        let d_max = 0.1 * r;
        let mut leg = |n: usize, t0: f64, t1: f64| {
            integrate(n, t0, t1, |t| {
                s.normal_force(d_max * t * t) * 2.0 * d_max * t
            })
        };
        let (out, m_out) = leg(9, 0.0, 1.0);
        let (back, m_back) = leg(6, 1.0, 0.0);
        assert!(s.history().bridge.is_some(), "{r1:?}: bridge kept");
        // Basis: 15 terms of ~10 flops each: 1e-12 of Σ|terms|.
        let what = format!("wet contact {r1:?}: |loop work| / Σ|terms|");
        within(&what, (out + back).abs() / (m_out + m_back), 1e-12);
        let what = format!("wet contact {r1:?}: |∫F dδ − U(δ_max)| / Σ|terms|");
        within(&what, (out - u(d_max)).abs() / m_out, 1e-12);
    }
}

/// The exact (Young–Laplace table) law is a function of the gap alone: the same bits on the
/// way out and on the way back (its interpolation is only piecewise smooth, so the loop is
/// checked node by node rather than by quadrature).
#[test]
fn exact_capillary_force_is_a_state_function_of_the_gap() {
    for (r0, r1) in CASES {
        let (mut s, _) = Scene::wet(LawKind::WetHertzExactBridge, r0, r1, LIQUID);
        let rupture = s.history().bridge.unwrap().rupture_distance;
        let gaps: Vec<f64> = (1..40).map(|k| rupture * k as f64 / 40.0).collect();
        let n = s.normal();
        let at = |s: &mut Scene, h: f64| {
            s.place(-h);
            s.sim.evaluate_forces(false);
            s.sim.particles.force[0].dot(&n)
        };
        let out: Vec<f64> = gaps.iter().map(|&h| at(&mut s, h)).collect();
        let back: Vec<f64> = gaps.iter().rev().map(|&h| at(&mut s, h)).collect();
        let back: Vec<f64> = back.into_iter().rev().collect();
        assert!(out.iter().all(|&f| f > 0.0), "{r1:?}: attractive");
        assert_eq!(
            out, back,
            "{r1:?}: force depends on the direction of travel"
        );
    }
}

// ------------------------------------------------------------------ tangential spring

/// The Mindlin spring within the elastic range (|F_t| < μ F_lim all along, no dashpot with
/// e = 1): F_t = −∇U(ξ), U = ½ k_t |ξ|², k_t = 8G*a (a = √(R*δ) for Hertz, JKR's a for JKR),
/// and the tangential work along a closed path in the tangent plane (out and back along one
/// direction; a square) is zero.
#[test]
fn tangential_spring_is_minus_the_gradient_of_its_potential_and_a_loop_does_no_work() {
    for (law, (r0, r1)) in [LawKind::Hertz, LawKind::DryJkr]
        .into_iter()
        .flat_map(|l| CASES.map(|c| (l, c)))
    {
        let wall = r1.is_none();
        let (_, w, g_star) = moduli(wall);
        let r = reduced_radius_of(r0, r1);
        // Overlap 0.01 R*: contact radius √(R*δ) (Hertz) or JKR's a(δ).
        let d = 0.01 * r;
        let a = if law == LawKind::DryJkr {
            JkrTheory::new(r, wall).radius(d)
        } else {
            (r * d).sqrt()
        };
        let mut s = Scene::new(law, r0, r1, d);
        let normal = s.normal_force(d);
        let pm = *s.sim.pair_material(s.id());
        let limit = if law == LawKind::DryJkr {
            // Thornton & Yin: μ |F + 2F_c|.
            pm.friction * (normal + 3.0 * PI * w * r).abs()
        } else {
            pm.friction * normal.abs()
        };
        let k_t = 8.0 * g_star * a;
        // Steps of v dt with the largest displacement at half the slip distance μF_lim/k_t.
        let steps = 50usize;
        let speed = 0.5 * limit / k_t / (steps as f64 * DT);
        let n = s.normal();
        let (e1, e2) = if wall {
            (Vec3::x(), Vec3::y())
        } else {
            (Vec3::y(), Vec3::z())
        };
        let tangential = |s: &Scene| {
            let f = s.sim.particles.force[0];
            f - f.dot(&n) * n
        };
        // Walks `steps` steps at velocity `v` (of particle 0, the other body at rest); returns
        // the trapezoid work ∫F_t·ds (exact for a linear spring) and Σ|terms|.
        let walk = |s: &mut Scene, v: Vec3| {
            let (mut work, mut abs) = (0.0, 0.0);
            s.sim.particles.velocity[0] = v;
            for _ in 0..steps {
                let before = tangential(s);
                s.sim.evaluate_forces(true);
                let after = tangential(s);
                let term = 0.5 * (before + after).dot(&(v * DT));
                work += term;
                abs += term.abs();
                assert!(
                    after.norm() < limit,
                    "{law:?} {r1:?}: left the elastic range"
                );
            }
            (work, abs)
        };
        let paths: [&[Vec3]; 2] = [&[e1, -e1], &[e1, e2, -e1, -e2]];
        for path in paths {
            let (mut work, mut abs) = (0.0, 0.0);
            for (k, &dir) in path.iter().enumerate() {
                let (w_leg, m) = walk(&mut s, speed * dir);
                work += w_leg;
                abs += m;
                if k == 0 {
                    // F_t = −∇U at the end of the first leg, U = ½k_t|ξ|² with Mindlin's k_t
                    // and the spring ξ the engine holds. Basis: U is quadratic, so the central
                    // difference is exact but for round-off: 1e-12.
                    let xi = s.history().tangential_spring;
                    let u = |x: Vec3| 0.5 * k_t * x.norm_squared();
                    let h = 1e-3 * xi.norm();
                    let grad = Vec3::new(
                        derivative(|t| u(xi + t * Vec3::x()), 0.0, h),
                        derivative(|t| u(xi + t * Vec3::y()), 0.0, h),
                        derivative(|t| u(xi + t * Vec3::z()), 0.0, h),
                    );
                    let f = tangential(&s);
                    let what = format!("{law:?} {r1:?}: |F_t + ∇U| / |F_t| (F_t = {f:?})");
                    within(&what, (f + grad).norm() / f.norm(), 1e-12);
                }
            }
            // Basis: 100–200 trapezoid terms, each exact for the linear spring but for
            // round-off: 1e-12 of Σ|terms|; the spring itself returns to zero likewise.
            let what = format!("{law:?} {r1:?} {} legs: |loop work| / Σ|terms|", path.len());
            within(&what, work.abs() / abs, 1e-12);
            let xi = s.history().tangential_spring.norm();
            let what = format!("{law:?} {r1:?}: |ξ| after the loop / largest leg");
            within(&what, xi / (speed * DT * steps as f64), 1e-12);
        }
    }
}

/// The quadrature rules themselves: exact for polynomials of degree 2n − 1, not 2n.
#[test]
fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
    for n in [5usize, 7, 9, 12, 15] {
        let exact = |k: i32| (2f64.powi(k + 1) - 1.0) / (k + 1) as f64; // ∫_1^2 t^k dt
        let (top, _) = integrate(n, 1.0, 2.0, |t| t.powi(2 * n as i32 - 1));
        assert!(
            (top / exact(2 * n as i32 - 1) - 1.0).abs() < 1e-13,
            "n = {n}"
        );
        let (back, _) = integrate(n, 2.0, 1.0, |t| t.powi(3));
        assert!((back + exact(3)).abs() < 1e-14, "n = {n}: reversed");
    }
    // Not exact one degree higher: 5 nodes on t¹⁰ miss by the remainder
    // (5!)⁴/(11 (10!)²) ≈ 1.4e-6, 8e-9 of the integral.
    let (over, _) = integrate(5, 1.0, 2.0, |t| t.powi(10));
    assert!((over / (2047.0 / 11.0) - 1.0).abs() > 1e-10);
}
