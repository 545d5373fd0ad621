//! The engine's value types: the wall, the configuration, contact identifiers, bonds, the
//! checkpointable state and the input checks of particles.

use super::*;

/// A flat wall: the plane through `point` with unit `normal` pointing to the particles' side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// A point of the plane \[m\].
    pub point: Vec3,
    /// Unit normal, towards the particles.
    pub normal: Vec3,
}

impl Wall {
    /// Checks the normal and normalises it.
    pub fn new(point: Vec3, normal: Vec3) -> Result<Self, InputError> {
        let len = normal.norm();
        check("wall.normal.length", len, "(0, inf)", |v| v > 0.0)?;
        for (k, c) in point.iter().enumerate() {
            check(&format!("wall.point[{k}]"), *c, "finite", |_| true)?;
        }
        Ok(Wall {
            point,
            normal: normal / len,
        })
    }

    /// Signed distance of `x` from the plane, positive on the particles' side \[m\].
    pub fn distance(&self, x: &Vec3) -> f64 {
        (x - self.point).dot(&self.normal)
    }
}

/// Everything a simulation needs besides its particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Particle and wall materials.
    pub materials: Materials,
    /// The flat wall, if any.
    pub wall: Option<Wall>,
    /// The contact law.
    pub law: LawKind,
    /// The law's conventions (options of its sub-models; [`LawKind::preset_conventions`]).
    pub conventions: Conventions,
    /// Fixed time step \[s\].
    pub time_step: f64,
}

impl SimConfig {
    /// Table 3:1 materials, no wall.
    pub fn new(law: LawKind, time_step: f64) -> Self {
        SimConfig {
            materials: Materials::table_3_1(),
            wall: None,
            law,
            conventions: law.preset_conventions(),
            time_step,
        }
    }
}

/// Per-particle external force (e.g. the centripetal formation force of thesis 3.3.3).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub enum ExternalForce {
    /// No external force.
    #[default]
    None,
    /// A constant force on each particle \[N\].
    Constant(Vec<Vec3>),
    /// A force of the given magnitude \[N\] on each particle, towards `centre` \[m\].
    TowardPoint {
        /// The point the force pulls towards \[m\].
        centre: Vec3,
        /// Magnitude of the force on each particle \[N\].
        magnitude: Vec<f64>,
    },
}

impl ExternalForce {
    /// The force on particle i at `position` \[N\] (zero where its list has no entry), as
    /// 0 + F: the bits of the force pass's sum started from zero.
    #[inline]
    pub(crate) fn on(&self, i: usize, position: &Vec3) -> Vec3 {
        let mut f = Vec3::zeros();
        match self {
            ExternalForce::None => {}
            ExternalForce::Constant(forces) => {
                if let Some(g) = forces.get(i) {
                    f += g;
                }
            }
            ExternalForce::TowardPoint { centre, magnitude } => {
                if let Some(&m) = magnitude.get(i) {
                    let d = *centre - position;
                    let len = d.norm();
                    if len > 0.0 {
                        f += m * d / len;
                    }
                }
            }
        }
        f
    }
}

/// A contact, between two particles (i < j) or a particle and the wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ContactId {
    /// Particles i and j, i < j (indices into the particles).
    Pair(u32, u32),
    /// Particle i and the wall.
    Wall(u32),
}

impl std::fmt::Display for ContactId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ContactId::Pair(i, j) => write!(f, "particles {i}–{j}"),
            ContactId::Wall(i) => write!(f, "particle {i}–wall"),
        }
    }
}

/// What holds a bond together.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum BondMechanism {
    /// An attached JKR contact (possibly necking).
    Jkr,
    /// A liquid bridge of this volume \[m³\].
    LiquidBridge {
        /// Liquid volume of the bridge \[m³\].
        volume: f64,
    },
}

/// A current bond: an attached JKR contact or a liquid bridge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    /// The contact that is bonded.
    pub contact: ContactId,
    /// What holds it.
    pub kind: BondMechanism,
}

/// A run that stopped.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationError {
    #[error(
        "simulation blew up at step {step} (t = {time:e} s): particle {particle}: {reason}; \
         contact {contact}; stable time step estimate {stable_time_step:e} s (current {time_step:e} s)"
    )]
    /// A particle's position or velocity became non-finite, or its speed exceeded the
    /// blow-up bound ([`Simulation::set_max_speed`]).
    BlowUp {
        /// Step at which it was detected.
        step: u64,
        /// Simulated time then \[s\].
        time: f64,
        /// The first particle (lowest index) that failed.
        particle: usize,
        /// Why: non-finite state or runaway speed.
        reason: String,
        /// The particle's contact with the largest overlap, if any ("none" otherwise).
        contact: ContactLabel,
        /// The engine's stable time step estimate at that state \[s\]
        /// ([`Simulation::stable_time_step_estimate`]).
        stable_time_step: f64,
        /// The time step that was run \[s\].
        time_step: f64,
    },
}

/// A contact named in an error, or none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLabel(pub Option<ContactId>);

impl std::fmt::Display for ContactLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(c) => write!(f, "{c}"),
            None => write!(f, "none"),
        }
    }
}

/// Serialisable dynamic state (for checkpoints): particles, time, contact history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationState {
    /// The particles: positions, velocities, radii, masses, free liquid.
    pub particles: Particles,
    /// Simulated time \[s\].
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Liquid each particle gives to a bridge \[m³\].
    pub bridge_share: Vec<f64>,
    /// Every non-idle contact, sorted by id.
    pub contacts: Vec<(ContactId, ContactHistory)>,
    /// The external force in effect.
    #[serde(default)]
    pub external: ExternalForce,
}

impl SimulationState {
    /// What a decoded state must hold before anything is built on it (issue 18: a file
    /// whose checksum is right but one of whose arrays is one element short): every array
    /// of the particle count, contact ids in range and in order, finite time and shares,
    /// radii and masses positive, materials in the table, vectors finite.
    pub fn validate(&self, materials: &Materials) -> Result<(), InputError> {
        self.check_ids()?;
        check_particles(&self.particles, materials)?;
        Ok(())
    }

    /// The shape part of [`Self::validate`]: array lengths, ids, time and shares.
    pub fn check_ids(&self) -> Result<(), InputError> {
        let n = check_particle_arrays(&self.particles)?;
        if self.bridge_share.len() != n {
            return Err(InputError::Malformed {
                field: "state.bridge_share".into(),
                message: format!("{} entries for {n} particles", self.bridge_share.len()),
            });
        }
        for (i, s) in self.bridge_share.iter().enumerate() {
            check(
                &format!("state.bridge_share[{i}]"),
                *s,
                "[0, inf) m^3",
                |v| v >= 0.0,
            )?;
        }
        check("state.time", self.time, "[0, inf) s", |t| t >= 0.0)?;
        let mut last: Option<ContactId> = None;
        for (id, h) in &self.contacts {
            let in_range = match *id {
                ContactId::Pair(i, j) => i < j && (j as usize) < n,
                ContactId::Wall(i) => (i as usize) < n,
            };
            if !in_range {
                return Err(InputError::Malformed {
                    field: format!("state.contacts[{id}]"),
                    message: format!("particle ids must be below {n} (pairs i < j)"),
                });
            }
            if last.is_some_and(|l| l >= *id) {
                return Err(InputError::Malformed {
                    field: format!("state.contacts[{id}]"),
                    message: "contacts must be sorted by id without repeats".into(),
                });
            }
            last = Some(*id);
            let finite = h.tangential_spring.iter().all(|c| c.is_finite())
                && h.contact_radius.is_finite()
                && h.bridge
                    .is_none_or(|b| b.volume.is_finite() && b.volume >= 0.0);
            if !finite {
                return Err(InputError::Malformed {
                    field: format!("state.contacts[{id}]"),
                    message: "non-finite spring, contact radius or negative bridge volume".into(),
                });
            }
        }
        Ok(())
    }
}

/// Checks decoded or user-built particles: arrays of one length, radii and masses positive
/// and finite, free liquid non-negative, materials in the table, vectors finite. Returns the
/// particle count.
pub fn check_particles(p: &Particles, materials: &Materials) -> Result<usize, InputError> {
    let n = check_particle_arrays(p)?;
    for i in 0..n {
        check(
            &format!("particles[{i}].radius"),
            p.radius[i],
            "(0, inf) m",
            |v| v > 0.0,
        )?;
        check(
            &format!("particles[{i}].mass"),
            p.mass[i],
            "(0, inf) kg",
            |v| v > 0.0,
        )?;
        check(
            &format!("particles[{i}].liquid"),
            p.liquid[i],
            "[0, inf) m^3",
            |v| v >= 0.0,
        )?;
        let m = p.material[i] as usize;
        if m >= materials.particles.len() {
            return Err(InputError::out_of_range(
                format!("particles[{i}].material"),
                m as f64,
                format!("[0, {}]", materials.particles.len() - 1),
            ));
        }
        for (name, v) in [
            ("position", &p.position[i]),
            ("velocity", &p.velocity[i]),
            ("angular_velocity", &p.angular_velocity[i]),
            ("force", &p.force[i]),
            ("torque", &p.torque[i]),
        ] {
            for (k, c) in v.iter().enumerate() {
                check(&format!("particles[{i}].{name}[{k}]"), *c, "finite", |_| {
                    true
                })?;
            }
        }
    }
    Ok(n)
}

/// The particle count, once every per-particle array has it.
fn check_particle_arrays(p: &Particles) -> Result<usize, InputError> {
    let n = p.radius.len();
    for (name, len) in [
        ("position", p.position.len()),
        ("velocity", p.velocity.len()),
        ("angular_velocity", p.angular_velocity.len()),
        ("force", p.force.len()),
        ("torque", p.torque.len()),
        ("mass", p.mass.len()),
        ("material", p.material.len()),
        ("liquid", p.liquid.len()),
    ] {
        if len != n {
            return Err(InputError::Malformed {
                field: format!("particles.{name}"),
                message: format!("{len} entries, but {n} radii: the arrays must agree"),
            });
        }
    }
    Ok(n)
}
