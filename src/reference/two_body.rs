//! `capdem crosscheck lammps two-body`: the same two-body contacts in capdem and in LAMMPS.
//!
//! capdem's side is the verification kit's scenes ([`crate::engine::scenes`]: `pair`,
//! `on_wall`, `place`, `collide`); LAMMPS's side is the same scene built from
//! [`super::mapping::Mapping`]. Each row gives both values, the ratio LAMMPS/capdem that the
//! equations predict (1 where the conventions match), and a tolerance on
//! |LAMMPS/(capdem·expected) − 1| with its basis.
//!
//! capdem runs each law with its preset's conventions (the thesis as stated); the rows whose
//! conventions differ from LAMMPS's (the JKR break, the loop energy and sticking velocity that
//! follow from it, the friction limit of a damped contact) are run again with the
//! `lammps_matched` preset ([`ConventionsPreset::LammpsMatched`]) on capdem's side, where they
//! must agree to integration or round-off error.

use super::lammps::{Lammps, LammpsError};
use super::mapping::{LAMMPS_BREAK_RATIO, Mapping, RadiusClasses, lammps_break_separation};
use crate::contact::{Conventions, ConventionsPreset, JkrGeometry, LawKind};
use crate::engine::Simulation;
use crate::engine::scenes::{collide, normal_force, on_wall, pair, place};
use crate::material::{Materials, PairMaterial, PairTable, reduced_mass, reduced_radius};
use crate::state::Vec3;
use crate::timestep::hertz_contact_time;
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Radius of the two-body checks \[m\] (the verification kit's 11 µm).
pub const RADIUS: f64 = 11e-6;
const DENSITY: f64 = 2500.0;

/// Whether both codes run the same equations for this row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Convention {
    /// Same equations: the tolerance is integration or round-off error.
    Matched,
    /// Different equations: the expected ratio comes from them.
    Differs,
}

/// One row of the cross-check table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossRow {
    /// What is compared (law, geometry and quantity).
    pub check: String,
    /// Unit of both values.
    pub unit: &'static str,
    /// capdem's value.
    pub capdem: f64,
    /// LAMMPS's value.
    pub lammps: f64,
    /// LAMMPS/capdem that the equations predict.
    pub expected_ratio: f64,
    /// Bound on |LAMMPS/(capdem · expected_ratio) − 1|.
    pub tolerance: f64,
    /// Whether both codes run the same equations here.
    pub convention: Convention,
    /// Why the expected ratio and the tolerance are what they are.
    pub basis: String,
    /// The conventions capdem ran with: its law preset's (`as_stated`) or `lammps_matched`.
    pub capdem_conventions: ConventionsPreset,
}

impl CrossRow {
    /// LAMMPS/(capdem · expected) − 1.
    pub fn relative_difference(&self) -> f64 {
        self.lammps / (self.capdem * self.expected_ratio) - 1.0
    }

    /// The difference is finite and within the tolerance.
    pub fn passed(&self) -> bool {
        let d = self.relative_difference();
        d.is_finite() && d.abs() <= self.tolerance
    }
}

#[allow(clippy::too_many_arguments)]
fn row(
    rows: &mut Vec<CrossRow>,
    check: impl Into<String>,
    unit: &'static str,
    capdem: f64,
    lammps: f64,
    expected_ratio: f64,
    tolerance: f64,
    convention: Convention,
    basis: impl Into<String>,
) {
    rows.push(CrossRow {
        check: check.into(),
        unit,
        capdem,
        lammps,
        expected_ratio,
        tolerance,
        convention,
        basis: basis.into(),
        capdem_conventions: ConventionsPreset::AsStated,
    });
}

/// Marks the rows from `start` on as run with `preset` on capdem's side.
fn tag(rows: &mut [CrossRow], start: usize, preset: ConventionsPreset) {
    for r in &mut rows[start..] {
        r.capdem_conventions = preset;
    }
}

/// The conventions capdem runs `law` with under `preset`.
fn conventions(law: LawKind, preset: ConventionsPreset) -> Conventions {
    preset.over(law.preset_conventions())
}

/// Table 3:1 with restitution `e` on both interactions and friction `mu` (None: Table 3:1).
fn materials(e: f64, mu: Option<f64>) -> Materials {
    let mut m = Materials::table_3_1();
    m.particle_particle.restitution = e;
    m.particle_wall.restitution = e;
    if let Some(mu) = mu {
        m.particle_particle.friction = mu;
        m.particle_wall.friction = mu;
    }
    m
}

fn pair_material(m: &Materials, wall: bool) -> PairMaterial {
    let t = PairTable::new(m);
    if wall {
        *t.particle_wall(0)
    } else {
        *t.particle_particle(0, 0)
    }
}

fn mass(r: f64) -> f64 {
    DENSITY * 4.0 / 3.0 * PI * r.powi(3)
}

/// (R*, m*) of the two-body scene.
fn reduced(wall: bool) -> (f64, f64) {
    if wall {
        (RADIUS, mass(RADIUS))
    } else {
        (
            reduced_radius(RADIUS, Some(RADIUS)),
            reduced_mass(mass(RADIUS), Some(mass(RADIUS))),
        )
    }
}

/// The LAMMPS side of a two-body scene: body 1 at the origin and body 2 on +x (pair), or body
/// 1 above the wall z = 0 (wall); bodies at rest, surface gap `gap`.
pub struct LammpsTwoBody {
    /// The LAMMPS instance holding the scene.
    pub lmp: Lammps,
    /// Body 1 against the wall (else two bodies).
    pub wall: bool,
}

impl LammpsTwoBody {
    /// Sets up the scene for `law` and materials `m` at surface gap `gap` \[m\] and time
    /// step `dt` \[s\]; `integrate` adds `fix nve/sphere`.
    pub fn new(
        law: LawKind,
        m: &Materials,
        wall: bool,
        gap: f64,
        dt: f64,
        integrate: bool,
    ) -> Result<Self, LammpsError> {
        let map = Mapping::new(law, m.clone(), RadiusClasses::log_spaced(&[RADIUS], 1))?;
        let mut lmp = Lammps::open()?;
        let l = 20.0 * RADIUS;
        let mut s = String::new();
        let _ = writeln!(s, "units si\natom_style sphere\natom_modify map array");
        let _ = writeln!(
            s,
            "boundary f f f\nregion box block {} {l} {} {l} {} {l}",
            -l, -l, -l
        );
        let _ = writeln!(s, "create_box 1 box");
        if wall {
            let _ = writeln!(s, "create_atoms 1 single 0 0 {:.17e}", RADIUS + gap);
        } else {
            let _ = writeln!(s, "create_atoms 1 single 0 0 0");
            let _ = writeln!(s, "create_atoms 1 single {:.17e} 0 0", 2.0 * RADIUS + gap);
        }
        let _ = writeln!(
            s,
            "set type 1 diameter {:.17e} density {DENSITY}",
            2.0 * RADIUS
        );
        let _ = writeln!(s, "velocity all set 0 0 0\ncomm_modify vel yes");
        let _ = writeln!(
            s,
            "neighbor {:.17e} nsq\nneigh_modify delay 0 every 1 check yes",
            0.2 * RADIUS
        );
        s.push_str(&map.pair_commands());
        if wall {
            s.push_str(&map.group_commands());
            s.push_str(&map.wall_commands(0.0));
        }
        if integrate {
            s.push_str("fix integrate all nve/sphere\n");
        }
        let _ = writeln!(s, "timestep {dt:.17e}");
        lmp.commands(&s)?;
        Ok(LammpsTwoBody { lmp, wall })
    }

    /// Sets the overlap of body 1 with body 2 or the wall, bodies at rest.
    pub fn place(&mut self, overlap: f64) -> Result<(), LammpsError> {
        if self.wall {
            self.lmp
                .command(&format!("set atom 1 z {:.17e}", RADIUS - overlap))?;
        } else {
            self.lmp
                .command(&format!("set atom 2 x {:.17e}", 2.0 * RADIUS - overlap))?;
        }
        self.lmp.command("set group all vx 0 vy 0 vz 0 omega 0 0 0")
    }

    /// One step without integration (no integrator fix): the force pass that also updates
    /// the contact history (a `run 0` setup pass does not).
    pub fn evaluate(&mut self) -> Result<(), LammpsError> {
        self.lmp.command("run 1 post no")
    }

    /// Normal force on body 1, positive repulsive \[N\].
    pub fn normal_force(&mut self) -> Result<f64, LammpsError> {
        let f = self.lmp.forces()?;
        Ok(if self.wall { f[0][2] } else { -f[0][0] })
    }

    /// Normal approach speed (positive approaching) and surface gap of body 1.
    pub fn normal_state(&mut self) -> Result<(f64, f64), LammpsError> {
        let x = self.lmp.positions()?;
        let v = self.lmp.velocities()?;
        Ok(if self.wall {
            (-v[0][2], x[0][2] - RADIUS)
        } else {
            (v[0][0] - v[1][0], x[1][0] - x[0][0] - 2.0 * RADIUS)
        })
    }

    /// Gives body 1 (and body 2, opposite, mass-weighted) the approach speed `speed`.
    pub fn launch(&mut self, speed: f64) -> Result<(), LammpsError> {
        if self.wall {
            self.lmp.command(&format!("set atom 1 vz {:.17e}", -speed))
        } else {
            self.lmp
                .command(&format!("set atom 1 vx {:.17e}", 0.5 * speed))?;
            self.lmp
                .command(&format!("set atom 2 vx {:.17e}", -0.5 * speed))
        }
    }
}

/// Head-on collision in LAMMPS from a gap of half a step's travel: runs in blocks of one
/// contact time until the bodies are apart by more than `range` and receding (or `max_steps`);
/// returns (rebound/impact speed ratio, separated).
fn lammps_collide(
    law: LawKind,
    m: &Materials,
    wall: bool,
    speed: f64,
    dt: f64,
    block: u64,
    max_steps: u64,
    range: f64,
) -> Result<(f64, bool), LammpsError> {
    let mut s = LammpsTwoBody::new(law, m, wall, 0.5 * speed * dt, dt, true)?;
    s.launch(speed)?;
    let mut steps = 0;
    while steps < max_steps {
        s.lmp.command(&format!("run {block} post no"))?;
        steps += block;
        let (vn, gap) = s.normal_state()?;
        if gap > range && vn < 0.0 {
            return Ok((-vn / speed, true));
        }
    }
    let (vn, _) = s.normal_state()?;
    Ok((-vn / speed, false))
}

/// capdem's collision (the verification kit's) at the same step and start.
#[allow(clippy::too_many_arguments)]
fn capdem_collide(
    law: LawKind,
    preset: ConventionsPreset,
    m: &Materials,
    wall: bool,
    speed: f64,
    dt: f64,
    max_steps: u64,
) -> (f64, bool) {
    let mut sim = scene(law, preset, m, wall, 0.5 * speed * dt, speed, dt);
    let (e, _, separated) = collide(&mut sim, max_steps);
    (e, separated)
}

/// The verification kit's two-body scene, `law` run with `preset`'s conventions.
fn scene(
    law: LawKind,
    preset: ConventionsPreset,
    m: &Materials,
    wall: bool,
    gap: f64,
    speed: f64,
    dt: f64,
) -> Simulation {
    let sim = if wall {
        on_wall(law, m.clone(), RADIUS, gap, speed, dt)
    } else {
        pair(law, m.clone(), (RADIUS, RADIUS), gap, speed, dt)
    };
    let mut config = sim.config().clone();
    config.conventions = conventions(law, preset);
    Simulation::new(config, sim.particles.clone()).expect("valid verification scene")
}

fn kind(wall: bool) -> &'static str {
    if wall { "pw" } else { "pp" }
}

/// Hertz restitution against impact speed (Hertz + restitution damping, no friction).
fn restitution(rows: &mut Vec<CrossRow>) -> Result<(), LammpsError> {
    let n = 200.0;
    for wall in [false, true] {
        let m = Materials::table_3_1();
        let p = pair_material(&m, wall);
        let (r, ms) = reduced(wall);
        for v in [0.5, 2.0, 5.0] {
            let tc = hertz_contact_time(ms, p.e_star, r, v);
            let dt = tc / n;
            let max = (20.0 * n) as u64;
            let (ec, _) = capdem_collide(
                LawKind::HertzFrictionless,
                ConventionsPreset::AsStated,
                &m,
                wall,
                v,
                dt,
                max,
            );
            let (el, _) = lammps_collide(
                LawKind::HertzFrictionless,
                &m,
                wall,
                v,
                dt,
                n as u64,
                max,
                0.0,
            )?;
            row(
                rows,
                format!(
                    "hertz {} restitution e={} at v={v} m/s (dt = t_c/{n})",
                    kind(wall),
                    p.restitution
                ),
                "",
                ec,
                el,
                1.0,
                4.0 / n,
                Convention::Matched,
                "same damping law (LAMMPS coeff_restitution = eqs 6-8); each code's contact onset/release inside a step, 2e dt/t_c each (capdem verify contacts): 4 dt/t_c",
            );
        }
    }
    Ok(())
}

/// G(u) of the JKR loop energy: −∫F dδ = 4F_c a0²/R* [G(u0) − G(u_break)] (capdem verify).
fn loop_g(u: f64) -> f64 {
    0.4 * u.powi(5) - 2.0 / 3.0 * u.powf(3.5) + u * u / 6.0
}

/// Work −∫F dδ over δ < 0 and the break of an unloading in tension: `samples` are (δ, F,
/// attached) from δ = 0 down in steps `h`; returns (min F, break δ, work).
fn tension_summary(samples: &[(f64, f64, bool)], h: f64) -> (f64, f64, f64) {
    let mut f_min = f64::INFINITY;
    let mut work = 0.0;
    let mut brk = f64::NAN;
    let mut prev: Option<(f64, f64)> = None;
    for &(d, f, attached) in samples {
        if !attached {
            brk = d + 0.5 * h;
            if let Some((d0, f0)) = prev {
                work += f0 * (d0 - brk);
            }
            break;
        }
        f_min = f_min.min(f);
        if let Some((d0, f0)) = prev {
            work += 0.5 * (f0 + f) * (d0 - d);
        }
        prev = Some((d, f));
    }
    (f_min, brk, -work)
}

/// JKR force–overlap loop (no damping, no friction): loading, unloading, pull-off, break.
/// Returns the tension part of the loop, (δ, F capdem, F LAMMPS). With `lammps_matched` on
/// capdem's side, only the rows the preset changes (break separation, loop energy).
fn jkr_loop(
    rows: &mut Vec<CrossRow>,
    preset: ConventionsPreset,
) -> Result<Vec<(f64, f64, f64)>, LammpsError> {
    let start = rows.len();
    let matched = preset == ConventionsPreset::LammpsMatched;
    let mut curve = Vec::new();
    for wall in [false, true] {
        let k = kind(wall);
        let m = materials(1.0, None);
        let p = pair_material(&m, wall);
        let (r, _) = reduced(wall);
        let jkr = JkrGeometry::new(&p, r);
        let (fc, a0, dc) = (
            jkr.pull_off_force(),
            jkr.equilibrium_radius(),
            jkr.critical_overlap(),
        );
        let law = LawKind::JkrFrictionless;
        let mut sim = scene(law, preset, &m, wall, -dc, 0.0, 1e-10);
        let mut lmp = LammpsTwoBody::new(law, &m, wall, -dc, 1e-10, false)?;
        let mut eval = |d: f64| -> Result<(f64, f64, bool, bool), LammpsError> {
            place(&mut sim, d);
            sim.evaluate_forces(true);
            let c_att = sim.contacts().next().is_some();
            lmp.place(d)?;
            lmp.evaluate()?;
            let fl = lmp.normal_force()?;
            let fcap = if c_att { normal_force(&sim) } else { 0.0 };
            Ok((fcap, fl, c_att, fl != 0.0))
        };
        let top = jkr.overlap(3.3 * a0);
        let h = -dc / 2000.0;
        // Just past touching: LAMMPS forms a contact at δ > 0, capdem at δ ≥ 0.
        let touch = eval(1e-6 * h)?;
        let mut max_load_diff = 0.0f64;
        for i in 1..=200 {
            let (a, b, _, _) = eval(top * i as f64 / 200.0)?;
            max_load_diff = max_load_diff.max((a - b).abs() / fc);
        }
        let at_2a0 = eval(jkr.overlap(2.0 * a0))?;
        for i in (0..200).rev() {
            eval(top * i as f64 / 200.0)?;
        }
        let (mut cs, mut ls) = (vec![(0.0, 0.0, true)], vec![(0.0, 0.0, true)]);
        let start = eval(0.0)?;
        cs[0].1 = start.0;
        ls[0].1 = start.1;
        for i in 1.. {
            let d = -(i as f64) * h;
            if d < 2.0 * dc {
                break;
            }
            let (a, b, ca, la) = eval(d)?;
            cs.push((d, a, ca));
            ls.push((d, b, la));
            if !matched {
                curve.push((d, a, b));
            }
        }
        let (c_min, c_break, c_work) = tension_summary(&cs, h);
        let (l_min, l_break, l_work) = tension_summary(&ls, h);
        let (u0, uc, ub) = (
            (2.0f64 / 3.0).powf(2.0 / 3.0),
            6f64.powf(-2.0 / 3.0),
            2f64.powf(-2.0 / 3.0),
        );
        if matched {
            row(
                rows,
                format!("jkr {k} break separation (−δ at break)"),
                "m",
                -c_break,
                -l_break,
                1.0,
                h / (LAMMPS_BREAK_RATIO * -dc),
                Convention::Matched,
                "both break at the force minimum F = −F_c (capdem jkr_break = max_tension): the same overlap (a0²/R*)(4^{-2/3} − (2/3)4^{-1/6}); each located within h/2 of it: h",
            );
            row(
                rows,
                format!("jkr {k} loop energy −∫F dδ over δ < 0"),
                "J",
                c_work,
                l_work,
                1.0,
                4.0 * fc * h / l_work,
                Convention::Matched,
                "the same JKR F(δ) down to the same break: 4F_c a0²/R*[G(u0) − G(2^(-2/3))] in both; trapezoid and break within h: 2F_c h each",
            );
            continue;
        }
        let round = "same closed-form JKR F(δ) (γ = W/2, E* exact); capdem's a(δ) by Newton, LAMMPS's closed-form quartic root: round-off, 1e-7";
        row(
            rows,
            format!("jkr {k} F just past touching / F_c (−8/9)"),
            "",
            touch.0 / fc,
            touch.1 / fc,
            1.0,
            1e-7,
            Convention::Matched,
            round,
        );
        row(
            rows,
            format!("jkr {k} F at δ(2a0) / F_c (loading)"),
            "",
            at_2a0.0 / fc,
            at_2a0.1 / fc,
            1.0,
            1e-7,
            Convention::Matched,
            round,
        );
        row(
            rows,
            format!("jkr {k} loading branch (201 points): 1 + max |F_LAMMPS − F_capdem|/F_c"),
            "",
            1.0,
            1.0 + max_load_diff,
            1.0,
            1e-7,
            Convention::Matched,
            round,
        );
        row(
            rows,
            format!("jkr {k} pull-off force: −min F / F_c"),
            "",
            -c_min / fc,
            -l_min / fc,
            1.0,
            1e-5,
            Convention::Matched,
            "both pass the force minimum −F_c = −3/2 πWR* (LAMMPS breaks there); sampled at h = |δ_c|/2000: O(h²) ≪ 1e-5",
        );
        row(
            rows,
            format!("jkr {k} break separation (−δ at break)"),
            "m",
            -c_break,
            -l_break,
            LAMMPS_BREAK_RATIO,
            2.0 * h / (LAMMPS_BREAK_RATIO * -dc),
            Convention::Differs,
            "capdem breaks at δ_c (dδ/da = 0, F = −5/9 F_c), LAMMPS at the force minimum: ratio (3/16)^{1/3}/((3/4)4^{1/3}) = 0.4807; each located within h/2",
        );
        let loop_ratio = (loop_g(u0) - loop_g(ub)) / (loop_g(u0) - loop_g(uc));
        row(
            rows,
            format!("jkr {k} loop energy −∫F dδ over δ < 0"),
            "J",
            c_work,
            l_work,
            loop_ratio,
            4.0 * fc * h / c_work,
            Convention::Differs,
            format!(
                "4F_c a0²/R*[G(u0) − G(u_b)] with u_b = 2^(-2/3) (LAMMPS) or 6^(-2/3) (capdem): ratio {loop_ratio:.5}; trapezoid and break within h: 2F_c h each"
            ),
        );
    }
    tag(rows, start, preset);
    Ok(curve)
}

/// Sticking velocity of a pair (elastic JKR) by bisection in each code.
fn sticking(rows: &mut Vec<CrossRow>, preset: ConventionsPreset) -> Result<(), LammpsError> {
    let start = rows.len();
    let m = materials(1.0, None);
    let p = pair_material(&m, false);
    let (r, ms) = reduced(false);
    let jkr = JkrGeometry::new(&p, r);
    let w_s = 7.09 * (p.surface_energy.powi(5) * r.powi(4) / p.e_star.powi(2)).cbrt();
    let guess = (2.0 * w_s / ms).sqrt();
    let n = 1000.0;
    let dt = hertz_contact_time(ms, p.e_star, r, guess) / n;
    let max = (30.0 * n) as u64;
    let law = LawKind::JkrFrictionless;
    let range = lammps_break_separation(&p, r) * 1.01;
    let bisect = |sticks: &mut dyn FnMut(f64) -> Result<bool, LammpsError>| -> Result<(f64, f64), LammpsError> {
        let (mut lo, mut hi) = (0.3 * guess, 2.0 * guess);
        for _ in 0..16 {
            let mid = 0.5 * (lo + hi);
            if sticks(mid)? { lo = mid } else { hi = mid }
        }
        Ok((0.5 * (lo + hi), hi - lo))
    };
    let (vc, wc) = bisect(&mut |v| Ok(!capdem_collide(law, preset, &m, false, v, dt, max).1))?;
    let (vl, wl) =
        bisect(&mut |v| Ok(!lammps_collide(law, &m, false, v, dt, n as u64, max, range)?.1))?;
    let (u0, uc, ub) = (
        (2.0f64 / 3.0).powf(2.0 / 3.0),
        6f64.powf(-2.0 / 3.0),
        2f64.powf(-2.0 / 3.0),
    );
    let ratio = ((loop_g(u0) - loop_g(ub)) / (loop_g(u0) - loop_g(uc))).sqrt();
    let _ = jkr;
    let tolerance = 2.0 * 4.0 / n + (wc / vc + wl / vl);
    if preset == ConventionsPreset::LammpsMatched {
        row(
            rows,
            "jkr pp sticking velocity (elastic, e = 1)",
            "m/s",
            vc,
            vl,
            1.0,
            tolerance,
            Convention::Matched,
            format!(
                "both break at the force minimum (capdem jkr_break = max_tension): the same loop energy W_s, v_s = √(2W_s/m*); break inside a step (4 dt/t_c each at t_c/{n}) + bisection widths"
            ),
        );
    } else {
        row(
            rows,
            "jkr pp sticking velocity (elastic, e = 1)",
            "m/s",
            vc,
            vl,
            ratio,
            tolerance,
            Convention::Differs,
            format!(
                "v_s = √(2W_s/m*) with W_s each code's loop energy: ratio √(loop ratio) = {ratio:.5}; break inside a step (4 dt/t_c each at t_c/{n}) + bisection widths"
            ),
        );
    }
    tag(rows, start, preset);
    Ok(())
}

/// JKR–Mindlin sliding on the wall while the particle approaches it: the Coulomb limit of a
/// damped contact. LAMMPS's limit is μ|F_ne + 2F_pulloff| without the dashpot; capdem's as
/// stated μ|F + 2F_c| with it, so LAMMPS/capdem = 1 − μγw/|F_t| (γ capdem's normal damping at
/// its contact radius, w the approach speed); under `lammps_matched` the same limit.
fn damped_sliding(rows: &mut Vec<CrossRow>, preset: ConventionsPreset) -> Result<(), LammpsError> {
    let start = rows.len();
    let law = LawKind::DryJkr;
    let m = Materials::table_3_1();
    let p = pair_material(&m, true);
    let (_, ms) = reduced(true);
    let dt = 1e-11;
    let overlap = 30e-9;
    // At v = 0.5 m/s the tangential dashpot alone exceeds either limit: both codes slide from
    // the first steps on, whatever the spring.
    let (v, w) = (0.5, 0.15);
    let steps = 4000;
    let mut sim = scene(law, preset, &m, true, 0.0, 0.0, dt);
    place(&mut sim, 0.0);
    sim.evaluate_forces(false);
    place(&mut sim, overlap);
    sim.particles.velocity[0] = Vec3::new(v, 0.0, -w);
    for _ in 0..steps {
        sim.particles.position[0].x += v * dt;
        sim.particles.position[0].z -= w * dt;
        sim.evaluate_forces(true);
    }
    let c_force = sim.particles.force[0].x.abs();
    let a = sim
        .contacts()
        .next()
        .map(|(_, h)| h.contact_radius)
        .unwrap_or(f64::NAN);
    let gamma = crate::contact::restitution_damping(p.beta, 2.0 * p.e_star * a, ms);
    let mut l = LammpsTwoBody::new(law, &m, true, 0.0, dt, false)?;
    l.place(0.0)?;
    l.evaluate()?;
    l.place(overlap)?;
    l.lmp
        .command(&format!("fix slide all move linear {v:.17e} 0 {:.17e}", -w))?;
    l.lmp.command(&format!("run {steps} post no"))?;
    let l_force = l.lmp.forces()?[0][0].abs();
    let name = format!(
        "jkr-mindlin pw sliding force |F_t| approaching at {w} m/s (e = {}, Coulomb limit of a damped contact)",
        p.restitution
    );
    if preset == ConventionsPreset::LammpsMatched {
        row(
            rows,
            name,
            "N",
            c_force,
            l_force,
            1.0,
            1e-6,
            Convention::Matched,
            "μ|F_ne + 2F_c| in both (capdem friction_limit = elastic_plus_pull_off): the damping part is left out of the limit; same kinematics, round-off of the a(δ) solvers",
        );
    } else {
        let expected = 1.0 - p.friction * gamma * w / c_force;
        row(
            rows,
            name,
            "N",
            c_force,
            l_force,
            expected,
            1e-6,
            Convention::Differs,
            format!(
                "capdem μ|F_el + γw + 2F_c|, LAMMPS μ|F_ne + 2F_pulloff|: ratio 1 − μγw/|F_t| = {expected:.5} (γ capdem's damping at its contact radius); round-off"
            ),
        );
    }
    tag(rows, start, preset);
    Ok(())
}

/// Mindlin tangential loading up to sliding on the wall (Hertz and JKR), and the reversal.
fn tangential(rows: &mut Vec<CrossRow>) -> Result<(), LammpsError> {
    for law in [LawKind::Hertz, LawKind::DryJkr] {
        let name = if law == LawKind::Hertz {
            "hertz-mindlin"
        } else {
            "jkr-mindlin"
        };
        let m = materials(1.0, None);
        let dt = 1e-10;
        let overlap = 30e-9;
        let v = 0.1;
        let mut sim = on_wall(law, m.clone(), RADIUS, 0.0, 0.0, dt);
        place(&mut sim, 0.0);
        sim.evaluate_forces(false);
        place(&mut sim, overlap);
        sim.particles.velocity[0] = Vec3::new(v, 0.0, 0.0);
        let mut c_first = f64::NAN;
        let mut c_last = 0.0;
        for k in 0..4000 {
            sim.particles.position[0].x += v * dt;
            sim.evaluate_forces(true);
            if k == 0 {
                c_first = -sim.particles.force[0].x / (v * dt);
            }
            c_last = sim.particles.force[0].x;
        }
        let mut l = LammpsTwoBody::new(law, &m, true, 0.0, dt, false)?;
        l.place(0.0)?;
        l.evaluate()?;
        l.place(overlap)?;
        l.lmp
            .command(&format!("fix slide all move linear {v:.17e} 0 0"))?;
        l.lmp.command("run 1 post no")?;
        let l_first = -l.lmp.forces()?[0][0] / (v * dt);
        l.lmp.command("run 3999 post no")?;
        let l_last = l.lmp.forces()?[0][0];
        row(
            rows,
            format!("{name} pw tangential stiffness dF_t/ds at s = v dt"),
            "N/m",
            c_first,
            l_first,
            1.0,
            1e-6,
            Convention::Matched,
            "k_t = 8G*a in both (G* exact, ν equal); the first increment: round-off of the a(δ) solvers",
        );
        row(
            rows,
            format!("{name} pw sliding force |F_t| (Coulomb limit)"),
            "N",
            c_last.abs(),
            l_last.abs(),
            1.0,
            1e-6,
            Convention::Matched,
            "μ|F| (Hertz), μ|F_ne + 2F_c| (JKR, no damping): same limit; round-off",
        );
        // Reverse: unloads with k_t, then slides the other way.
        sim.particles.velocity[0] = Vec3::new(-v, 0.0, 0.0);
        for _ in 0..8000 {
            sim.particles.position[0].x -= v * dt;
            sim.evaluate_forces(true);
        }
        l.lmp.command("unfix slide")?;
        l.lmp
            .command(&format!("fix slide all move linear {:.17e} 0 0", -v))?;
        l.lmp.command("run 8000 post no")?;
        row(
            rows,
            format!("{name} pw reversed sliding force F_t"),
            "N",
            sim.particles.force[0].x,
            l.lmp.forces()?[0][0],
            1.0,
            1e-6,
            Convention::Matched,
            "as above, after the spring unloaded and reloaded the other way",
        );
    }
    Ok(())
}

/// Rolling torque up to its limit (no friction: only the rolling model acts on a spinning
/// particle pressed on the wall).
fn rolling(rows: &mut Vec<CrossRow>) -> Result<Vec<(f64, f64)>, LammpsError> {
    let mut rise = Vec::new();
    for law in [LawKind::Hertz, LawKind::DryJkr] {
        let name = if law == LawKind::Hertz {
            "hertz-rolling"
        } else {
            "jkr-rolling"
        };
        let m = materials(1.0, Some(0.0));
        let dt = 1e-9;
        let overlap = 30e-9;
        // Fast spin: the SDS spring reaches its limit after a rolling angle F_n/(2.25 k_n μ_r R*)
        // ≈ 0.06 rad here, i.e. within 10⁴ steps.
        let w = 1e4;
        let mut sim = on_wall(law, m.clone(), RADIUS, 0.0, 0.0, dt);
        place(&mut sim, 0.0);
        sim.evaluate_forces(false);
        place(&mut sim, overlap);
        sim.particles.angular_velocity[0] = Vec3::new(0.0, w, 0.0);
        sim.evaluate_forces(true);
        let c_torque = sim.particles.torque[0].norm();
        let mut l = LammpsTwoBody::new(law, &m, true, 0.0, dt, false)?;
        l.place(0.0)?;
        l.evaluate()?;
        l.place(overlap)?;
        l.lmp.command(&format!("set atom 1 omega 0 {w:.17e} 0"))?;
        let mut l_torque = 0.0;
        let mut steps_to_limit = None;
        for k in 0..400 {
            l.lmp.command("run 50 post no")?;
            l_torque = l.lmp.torques()?[0][1].abs();
            rise.push(((k + 1) as f64 * 50.0 * dt, l_torque));
            if steps_to_limit.is_none() && (l_torque / c_torque - 1.0).abs() < 1e-9 {
                steps_to_limit = Some((k + 1) * 50);
            }
        }
        let rise_text = match steps_to_limit {
            Some(s) => format!(
                "LAMMPS's SDS spring reached it after a rolling angle ≤ {:.3} rad ({s} steps at {w} rad/s); capdem's constant torque acts in full from the first step",
                s as f64 * dt * w
            ),
            None => "LAMMPS's SDS spring did not reach it within 20000 steps".to_string(),
        };
        row(
            rows,
            format!("{name} pw rolling torque at its limit μ_r R* F_crit"),
            "N m",
            c_torque,
            l_torque,
            1.0,
            1e-6,
            Convention::Matched,
            format!("limit μ_roll = μ_r, same F_crit; round-off. {rise_text}"),
        );
    }
    Ok(rise)
}

/// JKR collisions with Table 3:1 restitution damping: capdem's γ on S_n = 2E*a against
/// LAMMPS's viscoelastic damping matched at a = a0 only ([`super::mapping::viscoelastic_eta0`]).
/// No closed form predicts the difference: measured only, for reading the impact cross-check.
fn jkr_damped(rows: &mut Vec<CrossRow>, preset: ConventionsPreset) -> Result<(), LammpsError> {
    let start = rows.len();
    let m = Materials::table_3_1();
    let law = LawKind::JkrFrictionless;
    for wall in [false, true] {
        let p = pair_material(&m, wall);
        let (r, ms) = reduced(wall);
        let range = lammps_break_separation(&p, r) * 1.01;
        for v in [0.5, 1.5, 3.0] {
            let n = 400.0;
            let dt = hertz_contact_time(ms, p.e_star, r, v) / n;
            let max = (30.0 * n) as u64;
            let (ec, sc) = capdem_collide(law, preset, &m, wall, v, dt, max);
            let (el, sl) = lammps_collide(law, &m, wall, v, dt, n as u64, max, range)?;
            row(
                rows,
                format!(
                    "jkr {} rebound ratio, e = {} damping, v = {v} m/s{}",
                    kind(wall),
                    p.restitution,
                    match (sc, sl) {
                        (true, true) => "",
                        (false, false) => " (sticks in both)",
                        (false, true) => " (sticks in capdem)",
                        (true, false) => " (sticks in LAMMPS)",
                    }
                ),
                "",
                ec,
                el,
                f64::NAN,
                f64::NAN,
                Convention::Differs,
                if preset == ConventionsPreset::LammpsMatched {
                    "measured only: damping γ ∝ √a (capdem) vs η₀ a m* matched at a0 (LAMMPS); the same break (capdem lammps_matched), so the damping alone"
                } else {
                    "measured only: damping γ ∝ √a (capdem) vs η₀ a m* matched at a0 (LAMMPS), and LAMMPS's shorter necking"
                },
            );
        }
    }
    tag(rows, start, preset);
    Ok(())
}

/// Hertz static force on the wall: the wall-modulus mapping alone.
fn hertz_static(rows: &mut Vec<CrossRow>) -> Result<(), LammpsError> {
    for wall in [false, true] {
        let m = materials(1.0, None);
        let law = LawKind::HertzFrictionless;
        let overlap = 30e-9;
        let mut sim = scene(law, ConventionsPreset::AsStated, &m, wall, 0.0, 0.0, 1e-10);
        place(&mut sim, overlap);
        sim.evaluate_forces(false);
        let mut l = LammpsTwoBody::new(law, &m, wall, 0.0, 1e-10, false)?;
        l.place(overlap)?;
        l.evaluate()?;
        row(
            rows,
            format!("hertz {} F at δ = 30 nm (E* mapping)", kind(wall)),
            "N",
            normal_force(&sim),
            l.normal_force()?,
            1.0,
            1e-12,
            Convention::Matched,
            "4/3 E*√R* δ^{3/2} in both, E* mapped exactly (wall: E = 2(1−ν²)E*): round-off",
        );
    }
    Ok(())
}

/// Everything the two-body cross-check measured.
#[derive(Debug, Clone, Serialize)]
pub struct TwoBodyReport {
    /// LAMMPS's version number (e.g. 20250722).
    pub lammps_version: i32,
    /// The library file that was loaded.
    pub lammps_library: String,
    /// Rows with a predicted ratio and a tolerance.
    pub rows: Vec<CrossRow>,
    /// Approximate mappings without a predicted difference: both values, no tolerance.
    pub measured_only: Vec<CrossRow>,
}

/// Runs every two-body cross-check.
pub fn run() -> Result<TwoBodyReport, LammpsError> {
    let probe = Lammps::open()?;
    let (version, path) = (probe.version(), probe.path().display().to_string());
    drop(probe);
    let mut rows = Vec::new();
    hertz_static(&mut rows)?;
    restitution(&mut rows)?;
    jkr_loop(&mut rows, ConventionsPreset::AsStated)?;
    sticking(&mut rows, ConventionsPreset::AsStated)?;
    tangential(&mut rows)?;
    damped_sliding(&mut rows, ConventionsPreset::AsStated)?;
    rolling(&mut rows)?;
    // The rows whose conventions differ, with LAMMPS's conventions on capdem's side.
    let matched = ConventionsPreset::LammpsMatched;
    jkr_loop(&mut rows, matched)?;
    sticking(&mut rows, matched)?;
    damped_sliding(&mut rows, matched)?;
    let mut measured_only = Vec::new();
    jkr_damped(&mut measured_only, ConventionsPreset::AsStated)?;
    jkr_damped(&mut measured_only, matched)?;
    Ok(TwoBodyReport {
        lammps_version: version,
        lammps_library: path,
        rows,
        measured_only,
    })
}

/// A Markdown table cell: `|` escaped.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The table as Markdown.
pub fn render_markdown(report: &TwoBodyReport) -> String {
    let mut out = format!(
        "LAMMPS {} ({})\n\ncapdem conventions: `as_stated` (each law's preset, the thesis as stated) or `lammps_matched` (the preset of LAMMPS's JKR break and friction limit).\n\n| check | capdem conventions | capdem | LAMMPS | LAMMPS/capdem | expected | rel. diff | tolerance | convention | | basis |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        report.lammps_version, report.lammps_library
    );
    for r in &report.rows {
        let _ = writeln!(
            out,
            "| {} | {} | {:.9e} {} | {:.9e} | {:.9} | {:.6} | {:.2e} | {:.1e} | {:?} | {} | {} |",
            cell(&r.check),
            r.capdem_conventions,
            r.capdem,
            r.unit,
            r.lammps,
            r.lammps / r.capdem,
            r.expected_ratio,
            r.relative_difference(),
            r.tolerance,
            r.convention,
            if r.passed() { "ok" } else { "FAIL" },
            cell(&r.basis)
        );
    }
    out.push_str("\nApproximate mapping, measured only (no closed form for the difference):\n\n| check | capdem conventions | capdem | LAMMPS | LAMMPS/capdem | basis |\n| --- | --- | --- | --- | --- | --- |\n");
    for r in &report.measured_only {
        let _ = writeln!(
            out,
            "| {} | {} | {:.6} | {:.6} | {:.4} | {} |",
            cell(&r.check),
            r.capdem_conventions,
            r.capdem,
            r.lammps,
            r.lammps / r.capdem,
            r.basis
        );
    }
    out
}
