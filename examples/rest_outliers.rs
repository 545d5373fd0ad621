//! Which bodies keep a wetting from rest: the simulation `capdem wet` runs (the dry
//! agglomerate's own scene at the given liquid content), stepped to `t_end`, and every `every`
//! the three fastest bonded particles by the rest criterion's speed (relative to the rigid-body
//! motion, `agglomerate::formation::max_speed_of`), each with its bond count and the size of its
//! bonded component against the largest one's.
//! Run: `cargo run --release --example rest_outliers -- DRY.agg LIQUID_CONTENT T_END_US EVERY_US
//! [VISCOUS_INTEGRATION [CG_TOLERANCE [TIME_STEP]]]` (paper/performance.md §9: the wetting of
//! seed 2; §14: the implicit wetting, e.g. `implicit_global_iterative 1e-4 1e-8`).

use capdem::agglomerate::formation::{bonded, rigid_motion};
use capdem::agglomerate::wet::wet_simulation_of;
use capdem::analysis::{BondKind, bonded_component_sizes};
use capdem::engine::{ContactId, ViscousIntegration};
use capdem::impact::run::{load_agglomerate_of, scene_of};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: rest_outliers DRY.agg LIQUID_CONTENT T_END_US EVERY_US \
                 [VISCOUS_INTEGRATION [CG_TOLERANCE [TIME_STEP]]]";
    let (Some([_, path, liquid, t_end, every]), integration, tolerance, step) = (
        args.get(..5).and_then(|a| <&[String; 5]>::try_from(a).ok()),
        args.get(5),
        args.get(6),
        args.get(7),
    ) else {
        return Err(usage.into());
    };
    let dry = load_agglomerate_of(std::path::Path::new(path), BondKind::Dry)?;
    let mut scene = scene_of(&dry)?;
    scene.wetting.liquid_content = Some(liquid.parse()?);
    if let Some(name) = integration {
        scene.wetting.viscous_integration = ViscousIntegration::from_name(name)?;
    }
    if let Some(t) = tolerance {
        scene.wetting.cg_tolerance = t.parse()?;
    }
    if let Some(dt) = step {
        scene.wetting.time_step = Some(dt.parse()?);
    }
    let scene = scene.with_geometry_of(&dry.scene()?);
    let mut sim = wet_simulation_of(&dry, &scene)?;
    let (t_end, every): (f64, f64) = (t_end.parse::<f64>()? * 1e-6, every.parse::<f64>()? * 1e-6);
    let steps = (every / sim.time_step()).round().max(1.0) as u64;
    println!("t_us,rank,particle,speed_m_per_s,bonds,component,largest_component");
    while sim.time() < t_end {
        sim.run(steps)?;
        let p = &sim.particles;
        let (centre, v, omega) = rigid_motion(p);
        let counted = bonded(&sim);
        // A wetting has no wall: every bond is a pair's.
        let bonds = sim.coordination_numbers();
        let pairs: Vec<(u32, u32)> = sim
            .bonds()
            .iter()
            .filter_map(|b| match b.contact {
                ContactId::Pair(i, j) => Some((i, j)),
                ContactId::Wall(_) => None,
            })
            .collect();
        let sizes = bonded_component_sizes(p.len(), &pairs);
        let largest = sizes.iter().copied().max().unwrap_or(0);
        let mut speeds: Vec<(f64, usize)> = (0..p.len())
            .filter(|&i| counted[i])
            .map(|i| {
                let relative = p.velocity[i] - v - omega.cross(&(p.position[i] - centre));
                (relative.norm(), i)
            })
            .collect();
        speeds.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (rank, &(speed, i)) in speeds.iter().take(3).enumerate() {
            println!(
                "{:.2},{rank},{i},{speed:.4e},{},{},{largest}",
                sim.time() * 1e6,
                bonds[i],
                sizes[i]
            );
        }
    }
    Ok(())
}
