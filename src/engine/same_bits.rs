//! Same bits: the conventions change nothing they do not name. A short run of a small
//! cluster striking the wall (pair and wall contacts, compression, necking, breaks, sliding,
//! rolling, bridges) is digested bit for bit (positions, velocities, spins, `to_bits`).
//! The digests below were recorded before the laws read [`Conventions`] (each law with its
//! preset, which is the thesis's except for the two variant laws), and a preset law must give
//! the bits of its base law run with the preset's conventions.

use super::scenes::{LatticeCluster, SplitMix64, onto_wall};
use super::{SimConfig, Simulation, Wall};
use crate::contact::{Conventions, LawKind};
use crate::state::{Particles, Vec3};

const STEPS: u64 = 600;

/// 40 particles touching the wall, falling at 1 m/s, with a seeded spread of velocities and
/// spins of 0.5 m/s and 2·10⁴ rad/s (so that pairs separate, slide and roll).
fn cluster() -> Particles {
    let mut p = LatticeCluster::new(40).build();
    onto_wall(&mut p, -2e-9, 1.0);
    let mut rng = SplitMix64(7);
    let mut u = || 2.0 * rng.next_f64() - 1.0;
    for i in 0..p.len() {
        p.velocity[i] += 0.5 * Vec3::new(u(), u(), u());
        p.angular_velocity[i] = 2e4 * Vec3::new(u(), u(), u());
    }
    p
}

fn run(law: LawKind, conventions: Conventions) -> Simulation {
    let mut config = SimConfig::new(law, 1e-10);
    config.conventions = conventions;
    config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
    let mut sim = Simulation::new(config, cluster()).unwrap();
    if law.wet() {
        sim.set_liquid_content(0.01).unwrap();
    }
    sim.run(STEPS).unwrap();
    sim
}

/// The state's bits, in particle order.
fn bits(sim: &Simulation) -> Vec<u64> {
    let p = &sim.particles;
    (0..p.len())
        .flat_map(|i| {
            [p.position[i], p.velocity[i], p.angular_velocity[i]]
                .into_iter()
                .flat_map(|v| [v.x, v.y, v.z])
        })
        .map(f64::to_bits)
        .collect()
}

/// The state's bits and those of every contact's history (attached, contact radius, spring,
/// bridge volume and rupture distance).
fn full_bits(sim: &Simulation) -> Vec<u64> {
    let mut out = bits(sim);
    for (_, h) in sim.contacts() {
        out.push(h.attached as u64);
        out.push(h.contact_radius.to_bits());
        out.extend(h.tangential_spring.iter().map(|x| x.to_bits()));
        if let Some(b) = h.bridge {
            out.push(b.volume.to_bits());
            out.push(b.rupture_distance.to_bits());
        }
    }
    out
}

/// FNV-1a (64 bit) of the state's bits.
fn digest(sim: &Simulation) -> u64 {
    bits(sim).iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        b.to_le_bytes().iter().fold(h, |h, &byte| {
            (h ^ byte as u64).wrapping_mul(0x0100_0000_01b3)
        })
    })
}

/// Digests recorded before the laws read their conventions (commit 8d41302, where
/// `dry_jkr_net_limit` and `wet_hertz_exact_bridge` were laws of their own), each law with its
/// preset conventions.
const RECORDED: [(LawKind, u64); 9] = [
    (LawKind::HertzFrictionless, 0xd634a093cc6e3d30),
    (LawKind::Hertz, 0x0d8a0330dd171262),
    (LawKind::DryJkr, 0x33ba2c666d4f2de6),
    (LawKind::DryJkrFormation, 0xbc14c822f8b5f370),
    (LawKind::DryJkrNetLimit, 0x86c49468c59af23d),
    (LawKind::JkrFrictionless, 0x9656424e79a3c28c),
    (LawKind::WetHertzBridge, 0xe3388202ac52b2a0),
    (LawKind::WetHertzBridgeStatic, 0xbe7cb19d74184180),
    (LawKind::WetHertzExactBridge, 0xbcb5dd589612384c),
];

#[test]
fn preset_laws_keep_their_recorded_bits() {
    assert_eq!(RECORDED.len(), LawKind::ALL.len());
    for (law, recorded) in RECORDED {
        let sim = run(law, law.preset_conventions());
        assert_eq!(digest(&sim), recorded, "{law:?}");
    }
}

/// `dry_jkr` run with the conventions of `dry_jkr_net_limit` is `dry_jkr_net_limit`, bit for
/// bit (and `wet_hertz_bridge` with those of `wet_hertz_exact_bridge` is that law); with its
/// own conventions it is not (so the conventions reach the pair loop).
#[test]
fn a_preset_is_its_base_law_with_its_conventions() {
    for (base, preset) in [
        (LawKind::DryJkr, LawKind::DryJkrNetLimit),
        (LawKind::WetHertzBridge, LawKind::WetHertzExactBridge),
    ] {
        let with_preset = run(base, preset.preset_conventions());
        let reference = run(preset, preset.preset_conventions());
        assert_eq!(
            bits(&with_preset),
            bits(&reference),
            "{base:?} as {preset:?}"
        );
        assert_eq!(with_preset.bonds(), reference.bonds());
        assert_ne!(
            bits(&run(base, base.preset_conventions())),
            bits(&reference),
            "{base:?}"
        );
    }
}

/// Each non-thesis convention changes the run of a law that reads it, and leaves the bits of
/// a law that does not read it.
#[test]
fn each_convention_reaches_the_run() {
    use crate::contact::{BridgeRupture, ContactForceRadius, FrictionLimit, JkrBreak};
    let t = Conventions::THESIS;
    let options = [
        Conventions {
            friction_limit: FrictionLimit::ElasticHertz,
            ..t
        },
        Conventions {
            friction_limit: FrictionLimit::ElasticPlusPullOff,
            ..t
        },
        Conventions {
            dashpot_in_tension: false,
            ..t
        },
        Conventions {
            tangential_in_tension: false,
            ..t
        },
        Conventions {
            jkr_break: JkrBreak::ZeroOverlap,
            ..t
        },
        Conventions {
            jkr_break: JkrBreak::MaxTension,
            ..t
        },
        Conventions {
            viscous_in_overlap: false,
            ..t
        },
        Conventions {
            contact_force_radius: ContactForceRadius::Reduced,
            ..t
        },
        Conventions {
            bridge_rupture: BridgeRupture::Lian,
            ..t
        },
    ];
    let dry = full_bits(&run(LawKind::DryJkr, t));
    let wet = full_bits(&run(LawKind::WetHertzBridge, t));
    for c in options {
        for (law, thesis) in [(LawKind::DryJkr, &dry), (LawKind::WetHertzBridge, &wet)] {
            let changed = run(law, c);
            let reads = Conventions::THESIS != c
                && law.capabilities().conventions.iter().any(|name| {
                    let a = serde_json::to_value(c).unwrap();
                    let b = serde_json::to_value(t).unwrap();
                    a[name] != b[name]
                });
            assert_eq!(&full_bits(&changed) != thesis, reads, "{law:?} with {c:?}");
        }
    }
}
