//! The scene reference: every field's unit, meaning and source, in one table that both
//! `capdem scene thesis` (a comment on every line) and `capdem scene reference` (Markdown,
//! checked into docs/scene_reference.md) are generated from, so neither can drift from the code.

use super::Scene;

/// One documented field.
#[derive(Debug, Clone, Copy)]
pub struct FieldDoc {
    /// Dotted path as the TOML writes it (`formation.rest.window`; an array of tables by its
    /// name, `particle_materials.density`).
    pub path: &'static str,
    /// SI unit, or `-` for a number without one, or the kind of value.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Where the thesis's value comes from.
    pub source: &'static str,
}

const CHOICE: &str = "not printed: capdem's choice";

const fn f(
    path: &'static str,
    unit: &'static str,
    doc: &'static str,
    source: &'static str,
) -> FieldDoc {
    FieldDoc {
        path,
        unit,
        doc,
        source,
    }
}

/// Section headings, in file order.
pub const SECTIONS: &[(&str, &str)] = &[
    (
        "laws",
        "Contact-law presets of each stage (law names: README, 'Contact laws')",
    ),
    (
        "conventions",
        "Conventions the thesis does not print (docs/model.md); unset ones take the preset's",
    ),
    ("particle_materials", "Particle material (Table 3:1)"),
    ("wall_material", "Wall material, glass (Table 3:1)"),
    ("particle_particle", "Particle-particle interaction"),
    ("particle_wall", "Particle-wall interaction"),
    ("liquid", "Interstitial liquid (wet agglomerates)"),
    ("size_distribution", "Particle size distribution"),
    (
        "size_distribution.classes",
        "One radius class, radii uniform on [r_min, r_max] (Table 3:3)",
    ),
    (
        "formation",
        "Formation of the dry agglomerate (thesis 3.3.3)",
    ),
    ("formation.rest", "When a formation stage is at rest"),
    ("wetting", "Wetting a dry agglomerate (thesis 3.3.3)"),
    ("wetting.rest", "When the wetting is at rest"),
    ("impact", "One wall-normal impact (thesis 3.4)"),
    (
        "impact.stopping",
        "Stopping rule, in units of t = (gap + R)/V (R: equivalent radius, V: impact speed)",
    ),
    ("wall", "Explicit-particle scenes: a plane wall"),
    ("particles", "Explicit-particle scenes: one particle"),
];

/// Every field of a scene.
pub const FIELDS: &[FieldDoc] = &[
    f(
        "law",
        "law name",
        "explicit-particle scenes: the contact law",
        "the scene's own",
    ),
    f(
        "time_step",
        "s",
        "explicit-particle scenes: the fixed time step",
        "the scene's own",
    ),
    f(
        "liquid_content",
        "-",
        "explicit-particle scenes: surface liquid per particle volume",
        "the scene's own",
    ),
    f(
        "laws.formation",
        "law name",
        "law while forming (twisting resisted so that branches come to rest)",
        CHOICE,
    ),
    f(
        "laws.dry",
        "law name",
        "law of the dry agglomerate and its impacts",
        "thesis 3.3.1: JKR",
    ),
    f(
        "laws.wet",
        "law name",
        "law of wet agglomerates",
        "thesis 3.3.2: Hertz-Mindlin, Rabinovich, Willett, Nase",
    ),
    f(
        "conventions.preset",
        "as_stated | lammps_matched",
        "named conventions in place of the law preset's: lammps_matched sets jkr_break = max_tension and friction_limit = elastic_plus_pull_off (LAMMPS granular jkr); a key set beside it must agree",
        "unset: the law preset's (the thesis as stated)",
    ),
    f(
        "conventions.friction_limit",
        "total_plus_pull_off | net | elastic_hertz | elastic_plus_pull_off",
        "JKR: normal force of the sliding and rolling limits",
        "not printed: Thornton & Yin 1991, |F + 2F_c|",
    ),
    f(
        "conventions.dashpot_in_tension",
        "bool",
        "JKR: normal dashpot active at negative overlap",
        CHOICE,
    ),
    f(
        "conventions.tangential_in_tension",
        "bool",
        "JKR: tangential spring and rolling torque active at negative overlap",
        CHOICE,
    ),
    f(
        "conventions.jkr_break",
        "critical_overlap | zero_overlap | max_tension",
        "JKR: where a bond breaks",
        "thesis 2.1.2: JKR theory, the critical overlap",
    ),
    f(
        "conventions.viscous_in_overlap",
        "bool",
        "wet: viscous force while the solids overlap, at H_min",
        "thesis 3.3.2.2: H = H_min in contact",
    ),
    f(
        "conventions.contact_force_radius",
        "capillary | reduced",
        "wet: radius of the in-contact force 2πRγ cos θ, eq 45's 2R* or R*",
        "eq 60 prints R_eff; eq 45's radius taken",
    ),
    f(
        "conventions.bridge_force",
        "rabinovich | exact",
        "wet: capillary force across a gap",
        "thesis 3.3.2: Rabinovich (eqs 33, 43)",
    ),
    f(
        "conventions.bridge_rupture",
        "willett | lian | exact",
        "wet: rupture distance",
        "thesis 3.3.2: Willett (eqs 52, 53)",
    ),
    f(
        "particle_materials.young_modulus",
        "Pa",
        "Young's modulus E",
        "Table 3:1 (0.3 GPa)",
    ),
    f(
        "particle_materials.poisson_ratio",
        "-",
        "Poisson's ratio ν",
        "Table 3:1",
    ),
    f(
        "particle_materials.density",
        "kg/m^3",
        "density",
        "Table 3:1",
    ),
    f(
        "particle_materials.work_of_adhesion",
        "J/m^2",
        "work of adhesion W (JKR, eqs 13-15); a pair takes √(W_i W_j), eq 58",
        "Table 3:1 (interface energy)",
    ),
    f(
        "particle_materials.contact_angle_deg",
        "degree",
        "contact angle θ of the liquid",
        "Table 3:1",
    ),
    f(
        "wall_material.young_modulus",
        "Pa",
        "Young's modulus E",
        "Table 3:1 (70 GPa)",
    ),
    f(
        "wall_material.poisson_ratio",
        "-",
        "Poisson's ratio ν",
        "Table 3:1",
    ),
    f(
        "wall_material.density",
        "kg/m^3",
        "density (unused: the wall does not move)",
        CHOICE,
    ),
    f(
        "wall_material.work_of_adhesion",
        "J/m^2",
        "work of adhesion W; the particle-wall pair takes √(W_p W_w), eq 58",
        "Table 3:1 (interface energy)",
    ),
    f(
        "wall_material.contact_angle_deg",
        "degree",
        "contact angle θ of the liquid",
        "Table 3:1",
    ),
    f(
        "particle_particle.restitution",
        "-",
        "coefficient of restitution e (eqs 6-9)",
        "Table 3:1",
    ),
    f(
        "particle_particle.friction",
        "-",
        "sliding friction coefficient μ",
        "Table 3:1",
    ),
    f(
        "particle_particle.rolling_friction",
        "-",
        "rolling friction coefficient μ_r",
        "Table 3:1 prints only the wall's 0.02: used here too, capdem's choice",
    ),
    f(
        "particle_wall.restitution",
        "-",
        "coefficient of restitution e (eqs 6-9)",
        "Table 3:1",
    ),
    f(
        "particle_wall.friction",
        "-",
        "sliding friction coefficient μ",
        "Table 3:1",
    ),
    f(
        "particle_wall.rolling_friction",
        "-",
        "rolling friction coefficient μ_r",
        "Table 3:1",
    ),
    f(
        "liquid.surface_tension",
        "N/m",
        "surface tension γ",
        "Table 3:1",
    ),
    f(
        "liquid.viscosity",
        "Pa s",
        "dynamic viscosity μ",
        "Table 3:1 prints 100 mPa s ('water at 20º' is 1 mPa s)",
    ),
    f(
        "liquid.bridge_share",
        "-",
        "share of a particle's initial surface liquid each bridge takes",
        "thesis 3.3.2.1 (16 %)",
    ),
    f(
        "liquid.min_separation_ratio",
        "-",
        "minimum lubrication gap H_min over R*",
        "thesis 3.3.2.2 (10^-3)",
    ),
    f(
        "size_distribution.radii",
        "m",
        "explicit radii, one per particle (instead of classes)",
        "the scene's own",
    ),
    f(
        "size_distribution.classes.r_min",
        "m",
        "smallest radius of the class",
        "Table 3:3",
    ),
    f(
        "size_distribution.classes.r_max",
        "m",
        "largest radius of the class",
        "Table 3:3",
    ),
    f(
        "size_distribution.classes.mass_share",
        "-",
        "share of the total mass (normalised)",
        "Table 3:3",
    ),
    f(
        "size_distribution.classes.count",
        "-",
        "particles in the class (instead of mass_share)",
        "the scene's own",
    ),
    f(
        "formation.particles",
        "-",
        "number of particles",
        "Table 3:4 (4000)",
    ),
    f(
        "formation.seed",
        "-",
        "seed of the radii and the insertion",
        CHOICE,
    ),
    f(
        "formation.insertion_packing",
        "-",
        "solid fraction of the insertion sphere",
        CHOICE,
    ),
    f(
        "formation.force_factor",
        "-",
        "centripetal force over the class-averaged weight",
        "thesis 3.3.3 (10)",
    ),
    f(
        "formation.steps_per_contact",
        "-",
        "time-step rule: steps per eq-61 contact time of the two smallest particles",
        "not printed: capdem's choice (the thesis's step is 0.1 ns)",
    ),
    f(
        "formation.reference_speed",
        "m/s",
        "speed of that contact time; a run faster than it is refused",
        CHOICE,
    ),
    f(
        "formation.time_step",
        "s",
        "fixed time step instead of the rule",
        "the scene's own",
    ),
    f(
        "formation.max_stage_time",
        "s",
        "cap on each stage's simulated time",
        CHOICE,
    ),
    f(
        "formation.rest.max_speed",
        "m/s",
        "largest speed, relative to the rigid motion, at rest",
        "not printed ('until at rest'): capdem's choice",
    ),
    f(
        "formation.rest.window",
        "s",
        "trailing time over which every check must pass",
        CHOICE,
    ),
    f(
        "formation.rest.check_every",
        "steps",
        "steps between checks",
        CHOICE,
    ),
    f(
        "wetting.liquid_content",
        "-",
        "liquid volume per particle volume (or --liquid-content)",
        "thesis 3.3.3: 0.0001, 0.001, 0.01",
    ),
    f(
        "wetting.step_fraction",
        "-",
        "time-step rule: this fraction of the engine's stable-step estimate",
        CHOICE,
    ),
    f(
        "wetting.time_step",
        "s",
        "fixed time step instead of the rule",
        "the scene's own",
    ),
    f(
        "wetting.viscous_integration",
        "explicit | exponential_per_contact | implicit_global | implicit_global_iterative",
        "time integration of the viscous damping",
        CHOICE,
    ),
    f(
        "wetting.cg_tolerance",
        "-",
        "relative residual of the conjugate gradients (unset: the engine's 1e-10)",
        CHOICE,
    ),
    f("wetting.max_time", "s", "cap on simulated time", CHOICE),
    f(
        "wetting.rest.max_speed",
        "m/s",
        "largest speed, relative to the rigid motion, at rest",
        CHOICE,
    ),
    f(
        "wetting.rest.window",
        "s",
        "trailing time over which every check must pass",
        CHOICE,
    ),
    f(
        "wetting.rest.check_every",
        "steps",
        "steps between checks",
        CHOICE,
    ),
    f(
        "impact.velocity",
        "m/s",
        "impact speed (or --velocity)",
        "Table 4:1: 0.5-5.2",
    ),
    f(
        "impact.gap",
        "m",
        "initial gap between the wall and the lowest sphere surface",
        "not printed (a 10^5-step approach): capdem's choice",
    ),
    f(
        "impact.steps_per_contact",
        "-",
        "dry time-step rule: steps per eq-61 contact time of the stiffest likely contact",
        "not printed: capdem's choice (the thesis's step is 0.1 ns)",
    ),
    f(
        "impact.wet_step_fraction",
        "-",
        "wet time-step rule: at most this fraction of the stable-step estimate",
        CHOICE,
    ),
    f(
        "impact.time_step",
        "s",
        "fixed time step instead of the rule",
        "the scene's own",
    ),
    f(
        "impact.viscous_integration",
        "explicit | exponential_per_contact | implicit_global | implicit_global_iterative",
        "time integration of the viscous damping (wet)",
        CHOICE,
    ),
    f(
        "impact.cg_tolerance",
        "-",
        "relative residual of the conjugate gradients",
        CHOICE,
    ),
    f(
        "impact.sample_interval",
        "s",
        "output cadence: simulated time between analysis samples",
        CHOICE,
    ),
    f(
        "impact.dump_every",
        "samples",
        "output cadence: samples between dumps (0: first and last)",
        CHOICE,
    ),
    f(
        "impact.checkpoint_every",
        "samples",
        "samples between checkpoints (0: none)",
        CHOICE,
    ),
    f(
        "impact.max_time",
        "s",
        "fixed time cap instead of the stopping rule's",
        "the scene's own",
    ),
    f(
        "impact.stopping.min_time_factor",
        "-",
        "simulated time before the plateau test, over t",
        "thesis 3.4 ('until capture and damage ratio reach asymptotic values'); value capdem's",
    ),
    f(
        "impact.stopping.window_min",
        "s",
        "shortest plateau window",
        CHOICE,
    ),
    f(
        "impact.stopping.window_factor",
        "-",
        "plateau window over R/V, when longer",
        CHOICE,
    ),
    f(
        "impact.stopping.ratio_tolerance",
        "-",
        "largest change of capture and damage ratio over the window",
        CHOICE,
    ),
    f(
        "impact.stopping.kinetic_fraction",
        "-",
        "kinetic-energy threshold and drift, over the incident energy",
        CHOICE,
    ),
    f(
        "impact.stopping.fragment_tolerance",
        "-",
        "largest change of the fragmented share of the particles over the window",
        "not printed (the thesis ran 'until asymptotic values'): capdem's choice, the ratio tolerance",
    ),
    f(
        "impact.stopping.max_time_factor",
        "-",
        "time cap over t",
        CHOICE,
    ),
    f("wall.point", "m", "a point of the plane", "the scene's own"),
    f(
        "wall.normal",
        "-",
        "normal towards the particles",
        "the scene's own",
    ),
    f("particles.position", "m", "centre", "the scene's own"),
    f("particles.velocity", "m/s", "velocity", "the scene's own"),
    f(
        "particles.angular_velocity",
        "rad/s",
        "angular velocity",
        "the scene's own",
    ),
    f("particles.radius", "m", "radius", "the scene's own"),
    f(
        "particles.material",
        "-",
        "index into particle_materials",
        "the scene's own",
    ),
];

/// The documentation of `path`, if any.
pub fn field(path: &str) -> Option<&'static FieldDoc> {
    FIELDS.iter().find(|d| d.path == path)
}

/// Walks a TOML text as the writer lays it out, giving each line's dotted path: a table
/// header gives its table's path, a `key = value` line its field's path.
pub fn paths(text: &str) -> Vec<(usize, Line)> {
    let mut out = Vec::new();
    let mut header = String::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let name = line
            .strip_prefix("[[")
            .and_then(|l| l.strip_suffix("]]"))
            .or_else(|| line.strip_prefix('[').and_then(|l| l.strip_suffix(']')));
        if let Some(name) = name {
            header = name.trim().to_string();
            out.push((n, Line::Table(header.clone())));
        } else if let Some((key, _)) = line.split_once('=') {
            let key = key.trim();
            let path = if header.is_empty() {
                key.to_string()
            } else {
                format!("{header}.{key}")
            };
            out.push((n, Line::Field(path)));
        }
    }
    out
}

/// What one line of a scene file is.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    /// A table header, by its dotted path (`formation.rest`).
    Table(String),
    /// A key, by its dotted path (`formation.rest.window`).
    Field(String),
}

/// The scene as TOML with a comment on every field (unit, meaning, source) and above every
/// table (what it is): what `capdem scene thesis` writes.
pub fn annotated(scene: &Scene) -> String {
    let text = scene.to_toml();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut notes: Vec<(usize, String)> = Vec::new();
    for (n, line) in paths(&text) {
        match line {
            Line::Table(t) => {
                if let Some((_, doc)) = SECTIONS.iter().find(|(s, _)| *s == t) {
                    notes.push((n, format!("# {doc}")));
                }
            }
            Line::Field(p) => {
                if let Some(d) = field(&p) {
                    lines[n] = format!(
                        "{}  # [{}] {}. Source: {}",
                        lines[n], d.unit, d.doc, d.source
                    );
                }
            }
        }
    }
    for (n, note) in notes.into_iter().rev() {
        lines.insert(n, note);
    }
    let mut out = String::from(
        "# capdem scene: the thesis's model (all SI units). Every key is optional; a key left\n\
         # out takes the value written here. Reference: docs/scene_reference.md.\n",
    );
    for l in lines {
        out.push_str(&l);
        out.push('\n');
    }
    out
}

/// The Markdown reference of every field (`capdem scene reference`).
pub fn markdown() -> String {
    let thesis = Scene::thesis().to_toml();
    let defaults: Vec<(String, String)> = paths(&thesis)
        .into_iter()
        .filter_map(|(n, l)| match l {
            Line::Field(p) => {
                let value = thesis.lines().nth(n)?.split_once('=')?.1.trim().to_string();
                Some((p, value))
            }
            Line::Table(_) => None,
        })
        .collect();
    let mut out = String::from(
        "# Scene reference\n\n\
         Generated by `capdem scene reference` from the code (src/scene/reference.rs); a test \
         keeps this file equal to its output. Every key is optional; the thesis's value is the \
         default (`capdem scene thesis --output FILE` writes them all). SI units throughout.\n\n\
         | field | unit | default (thesis) | meaning | source |\n| --- | --- | --- | --- | --- |\n",
    );
    for d in FIELDS {
        let value: Vec<&str> = defaults
            .iter()
            .filter(|(p, _)| p == d.path)
            .map(|(_, v)| v.as_str())
            .collect();
        let value = if value.is_empty() {
            "unset".to_string()
        } else {
            value.join(", ")
        };
        out.push_str(&format!(
            "| `{}` | {} | `{}` | {} | {} |\n",
            d.path,
            d.unit.replace('|', "\\|"),
            value.replace('|', "\\|"),
            d.doc,
            d.source
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{ParticleSpec, WallSpec};

    /// A scene with every optional key set too.
    fn everything() -> Scene {
        let mut s = Scene::thesis();
        s.law = Some(crate::contact::LawKind::Hertz);
        s.time_step = Some(1e-10);
        s.liquid_content = Some(0.0);
        s.formation.time_step = Some(1e-9);
        s.wetting.liquid_content = Some(1e-3);
        s.wetting.time_step = Some(1e-9);
        s.wetting.cg_tolerance = 1e-4;
        s.impact.velocity = Some(2.0);
        s.impact.time_step = Some(1e-9);
        s.impact.max_time = Some(1e-4);
        s.conventions.preset = Some(crate::contact::ConventionsPreset::LammpsMatched);
        s.size_distribution.radii = Some(vec![1e-5]);
        if let Some(c) = s.size_distribution.classes.as_mut() {
            c[0].count = Some(1);
        }
        s.wall = Some(WallSpec {
            point: vec![0.0; 3],
            normal: vec![0.0, 0.0, 1.0],
        });
        s.particles = vec![ParticleSpec {
            position: vec![0.0; 3],
            velocity: Some(vec![0.0; 3]),
            angular_velocity: Some(vec![0.0; 3]),
            radius: 1e-5,
            material: 0,
        }];
        s
    }

    /// Every field the writer can emit is documented, and every documented field exists.
    #[test]
    fn every_field_is_documented_and_every_doc_is_a_field() {
        let text = everything().to_toml();
        let written: Vec<String> = paths(&text)
            .into_iter()
            .filter_map(|(_, l)| match l {
                Line::Field(p) => Some(p),
                Line::Table(_) => None,
            })
            .collect();
        for p in &written {
            assert!(field(p).is_some(), "{p} has no FieldDoc");
        }
        for d in FIELDS {
            assert!(
                written.iter().any(|p| p == d.path),
                "{} is not a field",
                d.path
            );
        }
    }

    #[test]
    fn thesis_scene_has_a_source_on_every_line() {
        let text = annotated(&Scene::thesis());
        for (n, l) in paths(&text) {
            if let Line::Field(p) = l {
                assert!(
                    text.lines().nth(n).unwrap().contains("Source: "),
                    "{p}: no source"
                );
            }
        }
    }

    /// docs/scene_reference.md is what `capdem scene reference` prints.
    #[test]
    fn committed_reference_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scene_reference.md");
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == markdown(),
            "docs/scene_reference.md is stale: run `capdem scene reference --output docs/scene_reference.md`"
        );
    }
}
