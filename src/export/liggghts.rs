//! A capdem scene as a LIGGGHTS (3.8, LIGGGHTS-PUBLIC) data file and input script.
//!
//! Translations (capdem → LIGGGHTS):
//! - radius r → the data file's *diameter* column 2r (`atom_style granular`: id type
//!   diameter density x y z); velocities with angular velocity (id vx vy vz wx wy wz).
//! - materials (Table 3:1): `youngsModulus`, `poissonsRatio` per atom type (1 particle,
//!   2 wall), restitution, friction and rolling friction per type pair; both codes use the
//!   same E*, G* and restitution damping (LIGGGHTS `model hertz tangential history
//!   rolling_friction cdt`), so the dry scene is the same model.
//! - wet: `cohesion easo/capillary/viscous` is LIGGGHTS's constant-volume bridge and not
//!   capdem's law: its bridge takes 5 % of the two particles' surface liquid (capdem: 16 %
//!   of each), so the initial content is scaled by 0.16/0.05 to give the same bridge volume;
//!   its capillary force is Soulié's fit with √(r_i r_j) and the larger radius (capdem:
//!   Rabinovich with the eq 45 radius 2r_ir_j/(r_i+r_j)); rupture is Lian's
//!   (1 + θ/2)V^{1/3} (capdem: Willett). Its lubrication is the same Nase term with
//!   R* = r_ir_j/(r_i+r_j); the minimum gap is a ratio of centre distance to r_i + r_j,
//!   so capdem's H_min = 10⁻³R* becomes 1 + 10⁻³R*/(r_i+r_j) = 1 + 2.5·10⁻⁴ for equal
//!   spheres. Contact angles in degrees. The wall stays dry (the model does not act on walls). Liquid content is in %
//!   of solid volume.
//! - the wall z = 0 with normal +z → `fix wall/gran ... primitive type 2 zplane 0.0`.

use crate::material::Materials;
use crate::state::Particles;

/// What to write.
#[derive(Debug, Clone)]
pub struct LiggghtsScene<'a> {
    /// The particles (positions, velocities, radii, masses).
    pub particles: &'a Particles,
    /// Their materials (one particle material).
    pub materials: &'a Materials,
    /// Liquid content α_s (fraction of particle volume); 0: dry.
    pub liquid_content: f64,
    /// Time step \[s\].
    pub time_step: f64,
    /// Steps to run.
    pub steps: u64,
}

/// The data file (`read_data`).
pub fn data_file(scene: &LiggghtsScene) -> String {
    let p = scene.particles;
    let (mut lo, mut hi) = (p.position[0], p.position[0]);
    let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
    for x in &p.position {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    // Room for the cluster to spread; the wall plane z = 0 bounds the box from below.
    let margin = 20.0 * r_max + 0.5 * (hi - lo).max();
    let mut s = format!(
        "LIGGGHTS data file written by capdem export liggghts\n\n{} atoms\n2 atom types\n\n\
         {:e} {:e} xlo xhi\n{:e} {:e} ylo yhi\n{:e} {:e} zlo zhi\n\nAtoms\n\n",
        p.len(),
        lo.x - margin,
        hi.x + margin,
        lo.y - margin,
        hi.y + margin,
        -r_max,
        hi.z + margin
    );
    for i in 0..p.len() {
        let volume = 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3);
        let x = p.position[i];
        s += &format!(
            "{} 1 {:e} {:e} {:e} {:e} {:e}\n",
            i + 1,
            2.0 * p.radius[i],
            p.mass[i] / volume,
            x.x,
            x.y,
            x.z
        );
    }
    s += "\nVelocities\n\n";
    for i in 0..p.len() {
        let (v, w) = (p.velocity[i], p.angular_velocity[i]);
        s += &format!(
            "{} {:e} {:e} {:e} {:e} {:e} {:e}\n",
            i + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        );
    }
    s
}

/// The input script, reading `data_name`.
pub fn input_script(scene: &LiggghtsScene, data_name: &str) -> String {
    let m = scene.materials;
    let (pt, wl) = (&m.particles[0], &m.wall);
    let (pp, pw) = (&m.particle_particle, &m.particle_wall);
    let r_min = scene
        .particles
        .radius
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let wet = scene.liquid_content > 0.0;
    let liq = &m.liquid;
    let mut s = format!(
        "# capdem scene for LIGGGHTS 3.8 (written by `capdem export liggghts`)\n\
         atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
         communicate single vel yes\nunits si\nprocessors 1 1 1\n\
         hard_particles yes\nread_data {data_name}\n\
         neighbor {skin:e} bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype {:e} {:e}\n\
         fix m2 all property/global poissonsRatio peratomtype {} {}\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 {} {} {} {}\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 {} {} {} {}\n\
         fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {} {} {} {}\n",
        pt.young_modulus,
        wl.young_modulus,
        pt.poisson_ratio,
        wl.poisson_ratio,
        pp.restitution,
        pw.restitution,
        pw.restitution,
        pw.restitution,
        pp.friction,
        pw.friction,
        pw.friction,
        pw.friction,
        pp.rolling_friction,
        pw.rolling_friction,
        pw.rolling_friction,
        pw.rolling_friction,
        skin = 0.1 * r_min,
    );
    let mut pair = "model hertz tangential history rolling_friction cdt".to_string();
    if wet {
        s += &format!(
            "fix m6 all property/global surfaceTension scalar {}\n\
             fix m7 all property/global fluidViscosity scalar {}\n\
             fix m8 all property/global contactAngle peratomtype {:.6} {:.6}\n\
             fix m9 all property/global minSeparationDistanceRatio scalar {}\n\
             fix m10 all property/global maxSeparationDistanceRatio scalar 1.2\n\
             fix m11 all property/global surfaceLiquidContentInitial scalar {:.6}\n",
            liq.surface_tension,
            liq.viscosity,
            pt.contact_angle.to_degrees(),
            wl.contact_angle.to_degrees(),
            1.0 + 0.5 * liq.min_separation_ratio * 0.5,
            100.0 * scene.liquid_content * liq.bridge_share / 0.05,
        );
        pair =
            "model hertz tangential history cohesion easo/capillary/viscous rolling_friction cdt"
                .to_string();
    }
    s += &format!(
        "pair_style gran {pair}\npair_coeff * *\ntimestep {:e}\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0.0\n\
         fix integr all nve/sphere\nthermo_style custom step atoms ke\nthermo {}\nrun {}\n",
        scene.time_step,
        scene.steps.max(1),
        scene.steps
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::Vec3;

    #[test]
    fn diameters_and_wet_parameters() {
        let mut p = Particles::default();
        p.push(Vec3::new(0.0, 0.0, 12e-6), 12e-6, 2500.0, 0);
        let m = Materials::table_3_1();
        let scene = LiggghtsScene {
            particles: &p,
            materials: &m,
            liquid_content: 0.01,
            time_step: 1e-10,
            steps: 10,
        };
        let data = data_file(&scene);
        // Radius 12 µm → diameter 24 µm; density recovered from mass.
        assert!(
            data.contains("\n1 1 2.4e-5 2.5e3 0e0 0e0 1.2e-5\n"),
            "{data}"
        );
        let input = input_script(&scene, "data.capdem");
        assert!(input.contains("cohesion easo/capillary/viscous"));
        // 1 % × 0.16/0.05 = 3.2 % of solid volume.
        assert!(
            input.contains("surfaceLiquidContentInitial scalar 3.200000"),
            "{input}"
        );
        assert!(
            input.contains("minSeparationDistanceRatio scalar 1.00025"),
            "{input}"
        );
    }
}
