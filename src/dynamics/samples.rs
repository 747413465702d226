//! Reference cases of the time integration and the linear modes with exact answers
//! (russell-style samples): a linear mesh spring, a single-DOF step response and a two-DOF
//! system on bearings coupled by the mesh spring. Tests and benchmarks take the cases and
//! their closed forms from here instead of copying them.

use super::{ContactError, DynamicsError, MeshEvaluation, MeshLaw, Newmark, Plant, State, NDOF};
use std::f64::consts::PI;

/// Linear spring-damper mesh along the plant's `a`: F = k eps + c eps_dot, no friction, no
/// backlash (the mesh law whose solutions are closed forms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMesh {
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N s/m).
    pub c: f64,
}

impl MeshLaw for LinearMesh {
    fn prepare(&mut self, _t: f64) -> Result<(), ContactError> {
        Ok(())
    }
    fn arms(&self) -> [(f64, f64); 2] {
        [(0.0, 0.0); 2]
    }
    fn evaluate(&mut self, eps: f64, eps_dot: f64) -> Result<MeshEvaluation, ContactError> {
        let mut ev = MeshEvaluation::NONE;
        ev.mesh_force_n = self.k * eps + self.c * eps_dot;
        ev.d_force_d_eps = self.k;
        ev.d_force_d_epsdot = self.c;
        Ok(ev)
    }
}

/// Integrate `plant` with `mesh` from `q0` at rest by Newmark steps of `dt` up to the step
/// nearest `t_end`.
pub fn integrate<L: MeshLaw>(
    plant: &Plant,
    mesh: &mut L,
    q0: [f64; NDOF],
    dt: f64,
    t_end: f64,
) -> Result<State, DynamicsError> {
    let nm = Newmark::new(plant, dt);
    let mut st = State {
        t: 0.0,
        q: q0,
        v: [0.0; NDOF],
        a: [0.0; NDOF],
    };
    nm.initial_acceleration(plant, mesh, &mut st)?;
    for _ in 0..(t_end / dt).round() as usize {
        nm.step(plant, mesh, &mut st)?;
    }
    Ok(st)
}

/// Mass `m` on the mesh spring `k` (coordinate z_p, the others pinned by unit springs)
/// under the force `f0` applied at rest: z = f0/k (1 - cos w t), w = sqrt(k/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdofStep {
    /// Mass (kg).
    pub m: f64,
    /// Mesh stiffness (N/m).
    pub k: f64,
    /// Step force (N).
    pub f0: f64,
}

impl SdofStep {
    /// The paper pinion's mass on its mean mesh stiffness under the nominal tooth force.
    pub const PAPER: SdofStep = SdofStep {
        m: 1.7,
        k: 5.7e8,
        f0: 1.0e4,
    };

    /// The plant (z_p is coordinate 2); the mesh is [`LinearMesh`] `{ k, c: 0 }`.
    pub fn plant(&self) -> Plant {
        Plant {
            m: [1.0, 1.0, self.m, 1.0, 1.0, 1.0],
            c: [0.0; NDOF],
            k: [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            f_ext: [0.0, 0.0, self.f0, 0.0, 0.0, 0.0],
            a: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        }
    }

    /// Natural angular frequency (rad/s).
    pub fn omega(&self) -> f64 {
        (self.k / self.m).sqrt()
    }

    /// Period (s).
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega()
    }

    /// Exact z_p(t) (m).
    pub fn exact(&self, t: f64) -> f64 {
        self.f0 / self.k * (1.0 - (self.omega() * t).cos())
    }
}

/// z_p and z_g (masses `m1`, `m2`) on bearings `k1`, `k2`, coupled by the mesh spring `k`
/// along `a = [0, 0, 1, -1, 0, 0]`: K = [[k1 + k, -k], [-k, k2 + k]], the generalised
/// eigenproblem det(K - w^2 M) = 0 in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoDof {
    /// Pinion mass (kg).
    pub m1: f64,
    /// Gear mass (kg).
    pub m2: f64,
    /// Pinion bearing stiffness (N/m).
    pub k1: f64,
    /// Gear bearing stiffness (N/m).
    pub k2: f64,
    /// Mesh stiffness (N/m).
    pub k: f64,
}

impl TwoDof {
    /// The paper pair's masses and bearings on its mean mesh stiffness.
    pub const PAPER: TwoDof = TwoDof {
        m1: 1.7,
        m2: 7.2,
        k1: 1.5e9,
        k2: 1.5e9,
        k: 5.7e8,
    };

    /// The plant (rotations and x pinned by unit springs and masses); the mesh is
    /// [`LinearMesh`] `{ k, c: 0 }`.
    pub fn plant(&self) -> Plant {
        Plant {
            m: [1.0, 1.0, self.m1, self.m2, 1.0, 1.0],
            c: [0.0; NDOF],
            k: [0.0, 0.0, self.k1, self.k2, 1.0, 1.0],
            f_ext: [0.0; NDOF],
            a: [0.0, 0.0, 1.0, -1.0, 0.0, 0.0],
        }
    }

    /// The two eigenvalues w^2 ((rad/s)^2), ascending.
    pub fn omega_squared(&self) -> [f64; 2] {
        let (a11, a12, a22) = (self.k1 + self.k, -self.k, self.k2 + self.k);
        let tr = a11 / self.m1 + a22 / self.m2;
        let det = (a11 * a22 - a12 * a12) / (self.m1 * self.m2);
        let disc = (tr * tr / 4.0 - det).sqrt();
        [tr / 2.0 - disc, tr / 2.0 + disc]
    }

    /// Exact (z_p, z_g)(t) (m) of the free vibration from z_p = `d0`, z_g = 0 at rest, by
    /// modal superposition (shapes [1, r], r = (k1 + k - w^2 m1) / k).
    pub fn free_vibration(&self, d0: f64, t: f64) -> (f64, f64) {
        let w2 = self.omega_squared();
        let r = w2.map(|w2| (self.k1 + self.k - w2 * self.m1) / self.k);
        let c2 = -d0 * r[0] / (r[1] - r[0]);
        let c1 = d0 - c2;
        let (cos1, cos2) = ((w2[0].sqrt() * t).cos(), (w2[1].sqrt() * t).cos());
        (c1 * cos1 + c2 * cos2, c1 * r[0] * cos1 + c2 * r[1] * cos2)
    }

    /// Period of the faster mode (s).
    pub fn fastest_period(&self) -> f64 {
        2.0 * PI / self.omega_squared()[1].sqrt()
    }
}

/// Energy of a linear plant with the mesh spring `k_mesh` (J): kinetic + bearing springs +
/// mesh spring; the undamped average-acceleration rule keeps it exactly.
pub fn linear_energy(plant: &Plant, k_mesh: f64, s: &State) -> f64 {
    let eps: f64 = (0..NDOF).map(|i| plant.a[i] * s.q[i]).sum();
    (0..NDOF)
        .map(|i| 0.5 * plant.m[i] * s.v[i].powi(2) + 0.5 * plant.k[i] * s.q[i].powi(2))
        .sum::<f64>()
        + 0.5 * k_mesh * eps * eps
}
