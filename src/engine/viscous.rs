//! Time integration of the stiff viscous (lubrication) damping.
//!
//! The Nase normal term has c = 6πμR*²/H, at H_min = 10⁻³R* a relaxation time m*/c of
//! ~0.7 ns for an 11 µm pair at 0.1 Pa·s, so the explicit half-step kicks of velocity Verlet
//! (explicit Euler for a damper) need dt < 2m*/c (1.344 ns), far below the Hertz limit.
//! Two treatments lift that limit; all leave the elastic, capillary and friction forces
//! explicit, so the step is then bounded by the Hertz stiffness.
//!
//! Let v be the half-step velocity v(t+dt/2) the forces are computed with. The two
//! half-kicks around a force evaluation change v by dt·F/m in all, so replacing the
//! viscous force by an *effective* one fixes the velocity change over a full step.
//!
//! - [`ViscousIntegration::ExponentialPerContact`]: each damper acting alone on its
//!   relative velocity decays it exactly, v → v e^{−c dt/m}, which the explicit update
//!   reproduces with the effective coefficient c_eff = (m/dt)(1 − e^{−c dt/m}) ≤ m/dt
//!   (impulse-limited: it can at most stop the relative motion, never reverse it). The
//!   mass m is the contact's effective mass, m* for the normal and (2/7) m* for the
//!   tangential velocity of solid spheres (1/m_t = 1/m* + r_i²/I_i + r_j²/I_j; there with
//!   m* at most m_i/z_i for a particle with z_i lubricated contacts). A network of dampers
//!   could still overshoot, so each particle's Gershgorin load ℓ_i = Σ_k (c_eff,k dt/2)
//!   (1/m_i + 1/√(m_i m_j)) (the wall: 1/m_i twice) is formed and a contact's normal c_eff
//!   divided by max(1, ℓ_i, ℓ_j): then every eigenvalue of M⁻¹C_eff dt is ≤ 2 and the
//!   velocity update cannot reverse a relative motion. An isolated pair or wall contact
//!   has ℓ ≤ 1, so its decay stays exact. c_eff → c as dt → 0. Its known bias: under a steady load F the relative velocity tends to F/c_eff
//!   instead of F/c, i.e. too fast by c dt/(m(1 − e^{−c dt/m})) once c dt/m ≫ 1.
//! - [`ViscousIntegration::ImplicitGlobal`]: backward Euler for all normal dampers at
//!   once, (M + dt C) Δv = dt F, with M the particle masses, C = Σ c n nᵀ ⊗ (e_i − e_j)(e_i
//!   − e_j)ᵀ over the lubricated contacts (the wall: e_i alone) and F every explicit force
//!   including −Cv. It is unconditionally stable for the dampers and keeps the steady drift
//!   F/c exact. Solved by faer's sparse Cholesky (AMD ordering, symbolic factorisation reused
//!   while the set of lubricated contacts does not change, sequential for thread-count
//!   independent results). The tangential viscous term (≈ 200× smaller coefficient at
//!   H_min, explicit limit ≈ 57× the normal one) stays explicit.
//! - [`ViscousIntegration::ImplicitGlobalIterative`]: the same backward-Euler system solved
//!   matrix-free by conjugate gradients with a 3×3 block-Jacobi preconditioner (each body's
//!   m I + dt Σ c n nᵀ), from the best combination of the last two solves' velocity
//!   changes (the explicit update dt F/m at first), to a relative residual of 10⁻¹⁰.
//!   The system is SPD; its condition number grows with c dt/m, not with the network's
//!   fill-in, so at 4000 particles it costs a few dozen contact sweeps a step where the
//!   Cholesky factorisation costs ~30 explicit steps (paper/performance.md). Loops run in
//!   a fixed order on one thread: the result is independent of the thread count.

use crate::state::Vec3;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};
use serde::{Deserialize, Serialize};

/// How the viscous lubrication damping is integrated in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscousIntegration {
    /// Explicit like every other force: stable for dt < 2m*/c.
    #[default]
    Explicit,
    /// Exact decay of each contact's relative velocity under its damper, as an
    /// impulse-limited effective coefficient.
    ExponentialPerContact,
    /// Backward Euler on the global mass-plus-damping system (faer sparse Cholesky).
    ImplicitGlobal,
    /// The same system by block-Jacobi preconditioned conjugate gradients (matrix-free).
    /// Last: settings store the variant by position.
    ImplicitGlobalIterative,
}

impl ViscousIntegration {
    /// Every treatment, in declaration order.
    pub const ALL: [ViscousIntegration; 4] = [
        ViscousIntegration::Explicit,
        ViscousIntegration::ExponentialPerContact,
        ViscousIntegration::ImplicitGlobal,
        ViscousIntegration::ImplicitGlobalIterative,
    ];
    /// Its scene and command-line name (`explicit`, `implicit_global_iterative`, ...).
    pub fn name(self) -> &'static str {
        match self {
            ViscousIntegration::Explicit => "explicit",
            ViscousIntegration::ExponentialPerContact => "exponential_per_contact",
            ViscousIntegration::ImplicitGlobal => "implicit_global",
            ViscousIntegration::ImplicitGlobalIterative => "implicit_global_iterative",
        }
    }

    /// The treatment named `name` (as [`Self::name`] writes it).
    pub fn from_name(name: &str) -> Result<Self, crate::error::InputError> {
        Self::ALL
            .into_iter()
            .find(|v| v.name() == name)
            .ok_or_else(|| crate::error::InputError::Malformed {
                field: "--viscous-integration".into(),
                message: format!(
                    "`{name}`; expected one of {}",
                    Self::ALL.map(|v| v.name()).join(", ")
                ),
            })
    }

    /// Whether the normal dampers go through the global backward-Euler system.
    pub fn is_implicit(self) -> bool {
        matches!(
            self,
            ViscousIntegration::ImplicitGlobal | ViscousIntegration::ImplicitGlobalIterative
        )
    }
}

/// Effective coefficient c_eff = (m/dt)(1 − e^{−c dt/m}) of a damper c on mass m over dt
/// [kg/s]; c itself when dt = 0.
pub fn exponential_damping(c: f64, mass: f64, dt: f64) -> f64 {
    if dt <= 0.0 || c <= 0.0 {
        return c;
    }
    -(mass / dt) * (-c * dt / mass).exp_m1()
}

/// One lubricated contact for the implicit solve: particles i and j (`None`: the wall),
/// normal damping c [kg/s] along the unit normal.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Damper {
    pub i: u32,
    pub j: Option<u32>,
    pub c: f64,
    pub normal: Vec3,
}

/// Sparse Cholesky of M + dt C, with the symbolic factorisation cached.
#[derive(Debug, Clone, Default)]
pub(crate) struct ImplicitSolver {
    /// Damper pattern (i, j or u32::MAX) of the cached symbolic factorisation.
    pattern: Vec<(u32, u32)>,
    symbolic: Option<std::sync::Arc<SymbolicCholesky<usize>>>,
    /// Sparsity structure of M + dt C and the order of its entries, for that pattern.
    structure: Option<std::sync::Arc<(SymbolicSparseColMat<usize>, Argsort<usize>)>>,
    /// Local index of each particle in the system (u32::MAX: not in any damper).
    local: Vec<u32>,
    members: Vec<u32>,
    entries: Vec<Pair<usize, usize>>,
    entry_values: Vec<f64>,
    values: Vec<f64>,
    rhs: Vec<f64>,
    /// Factorisations so far (symbolic, numeric), for tests and reports.
    pub symbolic_builds: u64,
    pub solves: u64,
    /// Conjugate-gradient iterations so far (iterative solve).
    pub iterations: u64,
    cg: CgBuffers,
}

impl ImplicitSolver {
    /// Replaces `force` of every particle touched by a damper by m Δv/dt, Δv solving
    /// (M + dt C) Δv = dt F. Returns false (forces untouched) if the factorisation fails.
    pub fn apply(&mut self, force: &mut [Vec3], mass: &[f64], dampers: &[Damper], dt: f64) -> bool {
        if dampers.is_empty() || dt <= 0.0 {
            return true;
        }
        self.index_members(force.len(), dampers);
        let dim = 3 * self.members.len();
        // Lower triangle (row ≥ col) of M + dt C, as (row, col) entries and values.
        self.entries.clear();
        self.entry_values.clear();
        let (entries, values) = (&mut self.entries, &mut self.entry_values);
        let mut push = |row: usize, col: usize, v: f64| {
            entries.push(Pair::new(row, col));
            values.push(v);
        };
        for (l, &p) in self.members.iter().enumerate() {
            for a in 0..3 {
                push(3 * l + a, 3 * l + a, mass[p as usize]);
            }
        }
        for d in dampers {
            let li = 3 * self.local[d.i as usize] as usize;
            let lj = d.j.map(|j| 3 * self.local[j as usize] as usize);
            let s = dt * d.c;
            for a in 0..3 {
                for b in 0..=a {
                    let v = s * d.normal[a] * d.normal[b];
                    push(li + a, li + b, v);
                    if let Some(lj) = lj {
                        push(lj + a, lj + b, v);
                    }
                }
            }
            if let Some(lj) = lj {
                // Off-diagonal block −s n nᵀ at (row of the later-listed body, column of the other).
                let (hi, lo) = if lj > li { (lj, li) } else { (li, lj) };
                for a in 0..3 {
                    for b in 0..3 {
                        push(hi + a, lo + b, -s * d.normal[a] * d.normal[b]);
                    }
                }
            }
        }
        let pattern_same = self.pattern.len() == dampers.len()
            && self
                .pattern
                .iter()
                .zip(dampers)
                .all(|(&(i, j), d)| i == d.i && j == d.j.unwrap_or(u32::MAX));
        if !pattern_same || self.symbolic.is_none() || self.structure.is_none() {
            // Duplicates (shared diagonal blocks) are summed by faer.
            let Ok(structure) = SymbolicSparseColMat::try_new_from_indices(dim, dim, &self.entries)
            else {
                return false;
            };
            let Ok(symbolic) = factorize_symbolic_cholesky(
                structure.0.as_ref(),
                Side::Lower,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams {
                    // Contacts give dense 3×3 blocks and 3D fill-in: supernodal wins.
                    supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                    ..Default::default()
                },
            ) else {
                return false;
            };
            self.structure = Some(std::sync::Arc::new(structure));
            self.symbolic = Some(std::sync::Arc::new(symbolic));
            self.symbolic_builds += 1;
            self.pattern.clear();
            self.pattern
                .extend(dampers.iter().map(|d| (d.i, d.j.unwrap_or(u32::MAX))));
        }
        let structure = self.structure.as_ref().unwrap();
        let Ok(matrix) = SparseColMat::<usize, f64>::new_from_argsort(
            structure.0.clone(),
            &structure.1,
            &self.entry_values,
        ) else {
            return false;
        };
        let symbolic = self.symbolic.as_ref().unwrap();
        self.values.clear();
        self.values.resize(symbolic.len_val(), 0.0);
        let req = symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let mut mem = MemBuffer::new(req);
        let stack = MemStack::new(&mut mem);
        let Ok(llt) = symbolic.factorize_numeric_llt::<f64>(
            &mut self.values,
            matrix.as_ref(),
            Side::Lower,
            Default::default(),
            Par::Seq,
            stack,
            Default::default(),
        ) else {
            return false;
        };
        self.rhs.clear();
        for &p in &self.members {
            let f = force[p as usize];
            self.rhs.extend([dt * f.x, dt * f.y, dt * f.z]);
        }
        let rhs = MatMut::from_column_major_slice_mut(&mut self.rhs, dim, 1);
        llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, stack);
        self.solves += 1;
        for (l, &p) in self.members.iter().enumerate() {
            let dv = Vec3::new(self.rhs[3 * l], self.rhs[3 * l + 1], self.rhs[3 * l + 2]);
            force[p as usize] = dv * (mass[p as usize] / dt);
        }
        true
    }

    /// The conjugate gradients' memory between steps: g₁ of the last solve by particle
    /// (empty before the first), which the next solve's start combines. A checkpoint keeps
    /// it, so that a resumed run takes the same steps.
    pub fn memory(&self) -> &[Vec3] {
        &self.cg.older
    }

    /// Restores [`Self::memory`].
    pub fn set_memory(&mut self, memory: &[Vec3]) {
        self.cg.older.clear();
        self.cg.older.extend_from_slice(memory);
    }

    /// Numbers the particles touched by a damper, in first-touch order.
    fn index_members(&mut self, n: usize, dampers: &[Damper]) {
        self.local.clear();
        self.local.resize(n, u32::MAX);
        self.members.clear();
        for d in dampers {
            for p in std::iter::once(d.i).chain(d.j) {
                if self.local[p as usize] == u32::MAX {
                    self.local[p as usize] = self.members.len() as u32;
                    self.members.push(p);
                }
            }
        }
    }

    /// As [`Self::apply`], solved by block-Jacobi preconditioned conjugate gradients to
    /// ‖r‖ ≤ `tolerance` ‖dt F‖ ([`CG_TOLERANCE`] by default), starting from the best
    /// combination (least error in the A-norm) of g₁ = dt G/m, G = `guess` (the previous
    /// step's forces, whose members hold m Δv/dt of the last solve; dt F/m where it is
    /// empty), and g₂, the g₁ of the solve before. Returns false (forces untouched) without
    /// convergence in [`CG_MAX_ITERATIONS`] or on a non-SPD block.
    pub fn apply_iterative(
        &mut self,
        force: &mut [Vec3],
        mass: &[f64],
        dampers: &[Damper],
        dt: f64,
        guess: &[Vec3],
        tolerance: f64,
    ) -> bool {
        if dampers.is_empty() || dt <= 0.0 {
            return true;
        }
        self.index_members(force.len(), dampers);
        // The vectors are reused from step to step (this runs every step).
        let mut cg = std::mem::take(&mut self.cg);
        let outcome = self.conjugate_gradients(&mut cg, force, mass, dampers, dt, guess, tolerance);
        self.cg = cg;
        match outcome {
            Some(iterations) => {
                self.iterations += iterations;
                self.solves += 1;
                true
            }
            None => false,
        }
    }

    /// The iteration of [`Self::apply_iterative`] over the indexed members; the number of
    /// iterations, `None` on failure. Each iteration is three sweeps: over the members (the
    /// new direction and its mass term), over the dampers (the rest of the product and of
    /// pᵀA p), and over the members again (update, preconditioner, both dot products).
    #[allow(clippy::too_many_arguments)]
    fn conjugate_gradients(
        &self,
        cg: &mut CgBuffers,
        force: &mut [Vec3],
        mass: &[f64],
        dampers: &[Damper],
        dt: f64,
        guess: &[Vec3],
        tolerance: f64,
    ) -> Option<u64> {
        let n = self.members.len();
        let CgBuffers {
            links,
            member_mass,
            inverse,
            b,
            x,
            ax,
            r,
            z,
            p,
            older,
            older_local,
            a_older,
        } = cg;
        // The dampers by local index, with s = dt c: the product streams through this.
        links.clear();
        links.extend(dampers.iter().map(|d| Link {
            i: self.local[d.i as usize],
            j: d.j.map_or(u32::MAX, |j| self.local[j as usize]),
            s: dt * d.c,
            normal: d.normal,
        }));
        member_mass.clear();
        member_mass.extend(self.members.iter().map(|&q| mass[q as usize]));
        // Block-Jacobi preconditioner: each body's 3×3 diagonal block, then inverted.
        inverse.clear();
        inverse.extend(member_mass.iter().map(|&m| Symmetric3::scalar(m)));
        for d in links.iter() {
            let block = Symmetric3::outer(d.s, &d.normal);
            inverse[d.i as usize].add(&block);
            if d.j != u32::MAX {
                inverse[d.j as usize].add(&block);
            }
        }
        for block in inverse.iter_mut() {
            *block = block.inverse()?;
        }
        b.clear();
        b.extend(self.members.iter().map(|&q| dt * force[q as usize]));
        let b_norm = b.iter().map(|v| v.norm_squared()).sum::<f64>().sqrt();
        if b_norm == 0.0 {
            return Some(0);
        }
        x.clear();
        x.extend((0..n).map(|l| {
            let q = self.members[l] as usize;
            match guess.get(q) {
                Some(g) => dt * g / mass[q],
                None => b[l] / mass[q],
            }
        }));
        ax.resize(n, Vec3::zeros());
        let g1_a_g1 = multiply_links(member_mass, links, x, ax);
        // The start x = α g₁ + β g₂ that minimises the A-norm error over span{g₁, g₂}
        // (Galerkin: the 2×2 system of the Gram matrix gᵢᵀA gⱼ against gᵢᵀb), so it is never
        // worse than g₁ alone or than zero. Late in an impact, near rest, Δv alternates from
        // step to step and g₁ alone left ‖r₀‖ ≈ 2‖b‖: 18 iterations a solve against 12–13
        // from this start (paper/performance.md §14). It costs one product more.
        older.resize(force.len(), Vec3::zeros());
        older_local.clear();
        older_local.extend(self.members.iter().map(|&q| older[q as usize]));
        older.iter_mut().for_each(|g| *g = Vec3::zeros());
        for (l, &q) in self.members.iter().enumerate() {
            older[q as usize] = x[l];
        }
        a_older.resize(n, Vec3::zeros());
        let g2_a_g2 = multiply_links(member_mass, links, older_local, a_older);
        let g1_a_g2: f64 = x.iter().zip(&*a_older).map(|(g, a)| g.dot(a)).sum();
        let g1_b: f64 = x.iter().zip(&*b).map(|(g, b)| g.dot(b)).sum();
        let g2_b: f64 = older_local.iter().zip(&*b).map(|(g, b)| g.dot(b)).sum();
        let det = g1_a_g1 * g2_a_g2 - g1_a_g2 * g1_a_g2;
        // One vector when g₂ is (nearly) zero or parallel to g₁.
        let (alpha, beta) = if det > 1e-12 * g1_a_g1 * g2_a_g2 {
            (
                (g1_b * g2_a_g2 - g2_b * g1_a_g2) / det,
                (g1_a_g1 * g2_b - g1_a_g2 * g1_b) / det,
            )
        } else if g1_a_g1 > 0.0 {
            (g1_b / g1_a_g1, 0.0)
        } else {
            (0.0, 0.0)
        };
        for ((x, ax), (g2, a_g2)) in x
            .iter_mut()
            .zip(ax.iter_mut())
            .zip(older_local.iter().zip(&*a_older))
        {
            *x = alpha * *x + beta * g2;
            *ax = alpha * *ax + beta * a_g2;
        }
        r.clear();
        r.extend((0..n).map(|l| b[l] - ax[l]));
        z.clear();
        z.extend((0..n).map(|l| inverse[l].times(&r[l])));
        p.clear();
        p.extend_from_slice(z);
        let mut rz: f64 = (0..n).map(|l| r[l].dot(&z[l])).sum();
        let mut rr: f64 = r.iter().map(|v| v.norm_squared()).sum();
        let threshold = tolerance * b_norm;
        let mut iterations = 0;
        // β of the last iteration: the next direction p = z + βp is formed in the pass that
        // multiplies it (None: p is the first direction, z itself).
        let mut beta = None;
        loop {
            if rr.sqrt() <= threshold {
                break;
            }
            if iterations == CG_MAX_ITERATIONS as u64 {
                return None;
            }
            // A p and pᵀA p = Σ m|p|² + Σ s (n·Δp)²: one pass over the members, one over
            // the links (a sum of positive terms, where p·(A p) would cancel).
            let pap = match beta {
                None => multiply_links(member_mass, links, p, ax),
                Some(beta) => {
                    let mut mass_part = 0.0;
                    let members = p.iter_mut().zip(&*z).zip(ax.iter_mut().zip(&*member_mass));
                    for ((p, z), (ax, &m)) in members {
                        // From a local, not reloaded: a load across the two stores of a Vec3
                        // (16 + 8 bytes) cannot be forwarded and stalls.
                        let next = z + beta * *p;
                        *p = next;
                        *ax = m * next;
                        mass_part += m * next.norm_squared();
                    }
                    mass_part + scatter_links(links, p, ax)
                }
            };
            if !(pap > 0.0) {
                return None;
            }
            let alpha = rz / pap;
            let (mut rz_next, mut rr_next) = (0.0, 0.0);
            // Zipped slices, not indices: no bounds checks, and the compiler keeps the
            // pointers in registers.
            let members = x.iter_mut().zip(r.iter_mut()).zip(z.iter_mut());
            for (((x, r), z), ((p, ax), inverse)) in members.zip(p.iter().zip(&*ax).zip(&*inverse))
            {
                *x += alpha * p;
                let residual = *r - alpha * ax;
                let preconditioned = inverse.times(&residual);
                *r = residual;
                *z = preconditioned;
                rz_next += residual.dot(&preconditioned);
                rr_next += residual.norm_squared();
            }
            beta = Some(rz_next / rz);
            rz = rz_next;
            rr = rr_next;
            iterations += 1;
        }
        for (l, &q) in self.members.iter().enumerate() {
            force[q as usize] = x[l] * (mass[q as usize] / dt);
        }
        Some(iterations)
    }
}

/// y = (M + dt C) x over the members, C given as links (local indices, s = dt c); returns
/// xᵀ(M + dt C)x.
fn multiply_links(member_mass: &[f64], links: &[Link], x: &[Vec3], y: &mut [Vec3]) -> f64 {
    let mut mass_part = 0.0;
    for ((y, x), &m) in y.iter_mut().zip(x).zip(member_mass) {
        *y = m * x;
        mass_part += m * x.norm_squared();
    }
    mass_part + scatter_links(links, x, y)
}

/// y += dt C x over the links; returns xᵀ dt C x = Σ s (n·Δx)². The links come grouped by
/// their first body (the pair list's order), so that body's x and y stay in registers over
/// its group; y's sums run in link order as one add per link would.
fn scatter_links(links: &[Link], x: &[Vec3], y: &mut [Vec3]) -> f64 {
    let mut quadratic = 0.0;
    let (mut held, mut x_held, mut y_held) = (u32::MAX, Vec3::zeros(), Vec3::zeros());
    for d in links {
        if d.i != held {
            if held != u32::MAX {
                y[held as usize] = y_held;
            }
            held = d.i;
            x_held = x[held as usize];
            y_held = y[held as usize];
        }
        let relative = if d.j == u32::MAX {
            x_held
        } else {
            x_held - x[d.j as usize]
        };
        let stretch = d.normal.dot(&relative);
        let push = (d.s * stretch) * d.normal;
        quadratic += d.s * stretch * stretch;
        y_held += push;
        if d.j != u32::MAX {
            y[d.j as usize] -= push;
        }
    }
    if held != u32::MAX {
        y[held as usize] = y_held;
    }
    quadratic
}

/// A symmetric 3×3 matrix by its six entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Symmetric3 {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

impl Symmetric3 {
    /// m I.
    fn scalar(m: f64) -> Self {
        Symmetric3 {
            xx: m,
            yy: m,
            zz: m,
            ..Default::default()
        }
    }

    /// s n nᵀ.
    fn outer(s: f64, n: &Vec3) -> Self {
        let sn = s * n;
        Symmetric3 {
            xx: sn.x * n.x,
            yy: sn.y * n.y,
            zz: sn.z * n.z,
            xy: sn.x * n.y,
            xz: sn.x * n.z,
            yz: sn.y * n.z,
        }
    }

    /// Adds `other`, entry by entry.
    fn add(&mut self, other: &Self) {
        self.xx += other.xx;
        self.yy += other.yy;
        self.zz += other.zz;
        self.xy += other.xy;
        self.xz += other.xz;
        self.yz += other.yz;
    }

    /// The inverse by the adjugate over the determinant (one division); `None` unless
    /// positive definite (Sylvester's criterion: the leading minors xx, xx yy − xy² and
    /// the determinant all positive).
    fn inverse(&self) -> Option<Self> {
        let Symmetric3 {
            xx,
            yy,
            zz,
            xy,
            xz,
            yz,
        } = *self;
        let cofactor = Symmetric3 {
            xx: yy * zz - yz * yz,
            yy: xx * zz - xz * xz,
            zz: xx * yy - xy * xy,
            xy: xz * yz - xy * zz,
            xz: xy * yz - xz * yy,
            yz: xy * xz - xx * yz,
        };
        let det = xx * cofactor.xx + xy * cofactor.xy + xz * cofactor.xz;
        if !(xx > 0.0 && cofactor.zz > 0.0 && det > 0.0) {
            return None;
        }
        let k = 1.0 / det;
        Some(Symmetric3 {
            xx: k * cofactor.xx,
            yy: k * cofactor.yy,
            zz: k * cofactor.zz,
            xy: k * cofactor.xy,
            xz: k * cofactor.xz,
            yz: k * cofactor.yz,
        })
    }

    /// The product with v.
    fn times(&self, v: &Vec3) -> Vec3 {
        Vec3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }
}

/// A damper by local member indices (`j` = u32::MAX: the wall), s = dt c [kg].
#[derive(Debug, Clone, Copy)]
struct Link {
    i: u32,
    j: u32,
    s: f64,
    normal: Vec3,
}

/// Vectors of the conjugate-gradient solve, by member (kept between steps).
#[derive(Debug, Clone, Default)]
struct CgBuffers {
    links: Vec<Link>,
    member_mass: Vec<f64>,
    /// Inverse of each member's 3×3 diagonal block of M + dt C.
    inverse: Vec<Symmetric3>,
    b: Vec<Vec3>,
    x: Vec<Vec3>,
    ax: Vec<Vec3>,
    r: Vec<Vec3>,
    z: Vec<Vec3>,
    p: Vec<Vec3>,
    /// g₁ of the last solve, by particle (zero where it had none): the next solve's g₂.
    older: Vec<Vec3>,
    /// `older` by member, and its product with the matrix.
    older_local: Vec<Vec3>,
    a_older: Vec<Vec3>,
}

/// Checks a conjugate-gradient tolerance given as `field`: (0, 1e-2].
pub fn check_cg_tolerance(field: &str, tolerance: f64) -> Result<f64, crate::error::InputError> {
    crate::error::check(field, tolerance, "(0, 1e-2]", |t| t > 0.0 && t <= 1e-2)
}

/// Relative residual at which the conjugate gradients of the implicit solver
/// (`ImplicitSolver::apply_iterative`) stop: the velocity change is then exact to ~κ·10⁻¹⁰,
/// far below the step's first-order time error.
pub const CG_TOLERANCE: f64 = 1e-10;
/// Iteration cap of the conjugate gradients (the preconditioned system of a 4000-particle
/// wet impact at 8.7 ns needs a few dozen).
pub const CG_MAX_ITERATIONS: usize = 2000;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_damping_limits() {
        let (m, dt) = (2.0, 0.1);
        // c dt/m ≪ 1: c_eff = c (1 − c dt/(2m) + …), second-order close.
        let c = 1e-3;
        assert!((exponential_damping(c, m, dt) - c).abs() <= c * c * dt / m);
        // c dt/m ≫ 1: at most m/dt (the relative velocity is stopped, not reversed).
        assert!((exponential_damping(1e6, m, dt) - m / dt).abs() <= 1e-12 * m / dt);
        assert_eq!(exponential_damping(c, m, 0.0), c);
    }

    /// A chain wall–0–1–2 with oblique normals: masses, dampers, forces and dt.
    fn chain() -> ([f64; 3], [Damper; 3], [Vec3; 3], f64) {
        let n01 = Vec3::new(1.0, 0.2, 0.1).normalize();
        let n12 = Vec3::new(0.3, 1.0, -0.2).normalize();
        let dampers = [
            Damper {
                i: 0,
                j: Some(1),
                c: 30.0,
                normal: n01,
            },
            Damper {
                i: 1,
                j: Some(2),
                c: 7.0,
                normal: n12,
            },
            Damper {
                i: 0,
                j: None,
                c: 11.0,
                normal: -Vec3::z(),
            },
        ];
        let force = [
            Vec3::new(1.0, -2.0, 0.5),
            Vec3::new(0.0, 1.0, 3.0),
            Vec3::new(-1.0, 0.5, 0.2),
        ];
        ([1.0, 2.0, 0.5], dampers, force, 0.3)
    }

    /// The preconditioner's closed-form block inverse against nalgebra's Cholesky inverse,
    /// on blocks m I + Σ s n nᵀ like a lubricated body's (s/m up to 10³); and the quadratic
    /// form the product returns against x·(A x).
    #[test]
    fn block_inverse_and_quadratic_form() {
        let normals = [
            Vec3::new(1.0, 0.2, 0.1).normalize(),
            Vec3::new(0.3, 1.0, -0.2).normalize(),
            Vec3::new(-0.4, 0.1, 1.0).normalize(),
        ];
        for (m, s) in [(1.0, 0.0), (2.0, 5.0), (0.5, 300.0), (1.0, 1e3)] {
            let mut block = Symmetric3::scalar(m);
            let mut dense = nalgebra::Matrix3::identity() * m;
            for (k, n) in normals.iter().enumerate() {
                block.add(&Symmetric3::outer(s * (k + 1) as f64, n));
                dense += s * (k + 1) as f64 * n * n.transpose();
            }
            let expect = dense.cholesky().unwrap().inverse();
            let inverse = block.inverse().unwrap();
            let v = Vec3::new(0.7, -1.3, 0.4);
            // Adjugate over determinant: cancellation of order κ ε (κ ≤ ~10⁴ here).
            let tolerance = 1e-11 * (expect * v).norm();
            assert!(
                (inverse.times(&v) - expect * v).norm() <= tolerance,
                "m {m} s {s}"
            );
        }
        // Not positive definite: refused (a zero mass; a negative eigenvalue).
        assert!(Symmetric3::scalar(0.0).inverse().is_none());
        let mut indefinite = Symmetric3::scalar(1.0);
        indefinite.add(&Symmetric3::outer(-2.0, &normals[0]));
        assert!(indefinite.inverse().is_none());

        // The chain of `implicit_solve_matches_dense` as links (its members are numbered as its
        // bodies); body 0's links are not adjacent (0–1, 1–2, 0–wall), which the product's
        // per-body run must handle.
        let (member_mass, dampers, x, dt) = chain();
        let links = dampers.map(|d| Link {
            i: d.i,
            j: d.j.unwrap_or(u32::MAX),
            s: dt * d.c,
            normal: d.normal,
        });
        let mut y = [Vec3::zeros(); 3];
        let quadratic = multiply_links(&member_mass, &links, &x, &mut y);
        let direct: f64 = x.iter().zip(&y).map(|(x, y)| x.dot(y)).sum();
        assert!(
            (quadratic - direct).abs() <= 1e-12 * direct,
            "{quadratic} vs {direct}"
        );
        // y against the links summed one by one.
        let mut expect: Vec<Vec3> = x.iter().zip(member_mass).map(|(x, m)| m * x).collect();
        for d in &links {
            let (i, j) = (d.i as usize, d.j as usize);
            let relative = if d.j == u32::MAX { x[i] } else { x[i] - x[j] };
            let push = d.s * d.normal.dot(&relative) * d.normal;
            expect[i] += push;
            if d.j != u32::MAX {
                expect[j] -= push;
            }
        }
        for (y, e) in y.iter().zip(&expect) {
            assert!((y - e).norm() <= 1e-12 * e.norm(), "{y} vs {e}");
        }
    }

    /// The sparse solve against a dense Gaussian elimination of the same 3-body system
    /// (a chain wall–0–1–2 with oblique normals), to round-off.
    #[test]
    fn implicit_solve_matches_dense() {
        let (mass, dampers, force0, dt) = chain();
        let mut a = nalgebra::DMatrix::<f64>::zeros(9, 9);
        for (p, m) in mass.iter().enumerate() {
            for k in 0..3 {
                a[(3 * p + k, 3 * p + k)] = *m;
            }
        }
        for d in &dampers {
            let b = dt * d.c * d.normal * d.normal.transpose();
            let i = 3 * d.i as usize;
            for r in 0..3 {
                for s in 0..3 {
                    a[(i + r, i + s)] += b[(r, s)];
                    if let Some(j) = d.j {
                        let j = 3 * j as usize;
                        a[(j + r, j + s)] += b[(r, s)];
                        a[(i + r, j + s)] -= b[(r, s)];
                        a[(j + r, i + s)] -= b[(r, s)];
                    }
                }
            }
        }
        let rhs = nalgebra::DVector::from_iterator(
            9,
            force0
                .iter()
                .flat_map(|f| (dt * f).iter().copied().collect::<Vec<_>>()),
        );
        let dv = a.lu().solve(&rhs).unwrap();
        let mut force = force0;
        let mut solver = ImplicitSolver::default();
        assert!(solver.apply(&mut force, &mass, &dampers, dt));
        for p in 0..3 {
            for k in 0..3 {
                let expect = dv[3 * p + k] * mass[p] / dt;
                // Round-off of a 9×9 SPD solve with condition number ~1e2.
                assert!(
                    (force[p][k] - expect).abs() <= 1e-12,
                    "{p} {k}: {} vs {expect}",
                    force[p][k]
                );
            }
        }
        // Same pattern: the symbolic factorisation is reused.
        let mut again = force0;
        assert!(solver.apply(&mut again, &mass, &dampers, dt));
        assert_eq!(solver.symbolic_builds, 1);
        assert_eq!(again, force);
        // Conjugate gradients reach the same solution to the residual tolerance (κ ~1e2:
        // 1e-10 relative residual ⇒ ≤ 1e-8 relative error; forces here are O(1)).
        let mut iterative = force0;
        let mut cg = ImplicitSolver::default();
        assert!(cg.apply_iterative(&mut iterative, &mass, &dampers, dt, &[], CG_TOLERANCE));
        for p in 0..3 {
            for k in 0..3 {
                assert!(
                    (iterative[p][k] - force[p][k]).abs() <= 1e-8,
                    "{p} {k}: {} vs {}",
                    iterative[p][k],
                    force[p][k]
                );
            }
        }
        // 9 unknowns: CG is exact in at most 9 iterations (3 blocks: fewer).
        assert!(cg.iterations <= 9, "{}", cg.iterations);
    }

    /// The start combines the last two solves: for forces F_n = cos(nθ) F_a + sin(nθ) F_b
    /// the solutions obey Δv_n = 2 cos θ Δv_{n−1} − Δv_{n−2}, so from the third solve on the
    /// start is the solution (to rounding) and no iteration is needed, where the last
    /// solve's Δv alone (the start before §14 of paper/performance.md) needs some. Each
    /// solve still matches the Cholesky one.
    #[test]
    fn start_from_the_last_two_solves() {
        let (mass, dampers, force_a, dt) = chain();
        let force_b = [
            Vec3::new(0.4, -1.0, 0.3),
            Vec3::new(-0.2, 0.5, 1.1),
            Vec3::new(0.9, 0.1, -0.6),
        ];
        let theta: f64 = 0.7;
        let mut cg = ImplicitSolver::default();
        let mut exact = ImplicitSolver::default();
        let mut previous: Vec<Vec3> = Vec::new();
        for n in 0..8 {
            let (c, s) = ((n as f64 * theta).cos(), (n as f64 * theta).sin());
            let forces: Vec<Vec3> = (0..3).map(|p| c * force_a[p] + s * force_b[p]).collect();
            let mut force = forces.clone();
            let before = cg.iterations;
            assert!(cg.apply_iterative(&mut force, &mass, &dampers, dt, &previous, 1e-10));
            let iterations = cg.iterations - before;
            if n >= 2 {
                assert_eq!(iterations, 0, "solve {n}");
            }
            let mut reference = forces;
            assert!(exact.apply(&mut reference, &mass, &dampers, dt));
            for p in 0..3 {
                // κ ~1e2 and a 1e-10 residual: within 1e-8 of O(1) forces.
                assert!((force[p] - reference[p]).norm() <= 1e-8, "{n} {p}");
            }
            previous = force.to_vec();
        }
        assert_eq!(cg.memory().len(), 3);
    }
}
