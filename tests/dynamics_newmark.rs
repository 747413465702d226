//! Newmark integration against closed forms: single-DOF step response, two-DOF free
//! vibration by modal superposition, exact energy conservation of the average-acceleration
//! rule on an undamped linear system, and second-order convergence in dt.

use tribogear::dynamics::{MeshEvaluation, MeshLaw, Newmark, Plant, State, NDOF};

/// Linear spring-damper mesh along `a`: F = k eps + c eps_dot, no friction, no backlash.
struct LinearMesh {
    k: f64,
    c: f64,
}

impl MeshLaw for LinearMesh {
    fn prepare(&mut self, _t: f64) -> Result<(), tribogear::dynamics::ContactError> {
        Ok(())
    }
    fn arms(&self) -> [(f64, f64); 2] {
        [(0.0, 0.0); 2]
    }
    fn evaluate(
        &mut self,
        eps: f64,
        eps_dot: f64,
    ) -> Result<MeshEvaluation, tribogear::dynamics::ContactError> {
        let mut ev = MeshEvaluation::NONE;
        ev.mesh_force_n = self.k * eps + self.c * eps_dot;
        ev.d_force_d_eps = self.k;
        ev.d_force_d_epsdot = self.c;
        Ok(ev)
    }
}

fn run(plant: &Plant, mesh: &mut LinearMesh, q0: [f64; NDOF], dt: f64, t_end: f64) -> State {
    let nm = Newmark::new(plant, dt);
    let mut st = State {
        t: 0.0,
        q: q0,
        v: [0.0; NDOF],
        a: [0.0; NDOF],
    };
    nm.initial_acceleration(plant, mesh, &mut st).unwrap();
    let n = (t_end / dt).round() as usize;
    for _ in 0..n {
        nm.step(plant, mesh, &mut st).unwrap();
    }
    st
}

fn sdof(m: f64, f0: f64) -> Plant {
    Plant {
        m: [1.0, 1.0, m, 1.0, 1.0, 1.0],
        c: [0.0; NDOF],
        k: [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        f_ext: [0.0, 0.0, f0, 0.0, 0.0, 0.0],
        a: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
    }
}

#[test]
fn single_dof_step_response_and_second_order_convergence() {
    // m z'' + k z = F0 from rest: z = F0/k (1 - cos(w t)), w = sqrt(k/m) (closed form).
    let (m, k, f0): (f64, f64, f64) = (1.7, 5.7e8, 1.0e4);
    let w = (k / m).sqrt();
    let period = 2.0 * std::f64::consts::PI / w;
    let t_end = 3.3 * period;
    let mut errs = Vec::new();
    for steps_per_period in [64.0, 128.0, 256.0] {
        let dt = period / steps_per_period;
        let t_end_grid = (t_end / dt).round() * dt;
        let exact_grid = f0 / k * (1.0 - (w * t_end_grid).cos());
        let st = run(
            &sdof(m, f0),
            &mut LinearMesh { k, c: 0.0 },
            [0.0; NDOF],
            dt,
            t_end,
        );
        errs.push((st.q[2] - exact_grid).abs() / (f0 / k));
    }
    // average acceleration: period error (w dt)^2/12 -> phase error ~ 2e-3 rad at 64/period
    assert!(errs[0] < 2e-2, "{errs:?}");
    let p1 = (errs[0] / errs[1]).log2();
    let p2 = (errs[1] / errs[2]).log2();
    assert!(
        (p1 - 2.0).abs() < 0.15 && (p2 - 2.0).abs() < 0.15,
        "orders {p1} {p2} from {errs:?}"
    );
}

#[test]
fn two_dof_free_vibration_matches_modal_solution() {
    // z_p, z_g on bearings k1, k2 coupled by the mesh spring k: K = [[k1+k, -k], [-k, k2+k]].
    let (m1, m2, k1, k2, k): (f64, f64, f64, f64, f64) = (1.7, 7.2, 1.5e9, 1.5e9, 5.7e8);
    let plant = Plant {
        m: [1.0, 1.0, m1, m2, 1.0, 1.0],
        c: [0.0; NDOF],
        k: [0.0, 0.0, k1, k2, 1.0, 1.0],
        f_ext: [0.0; NDOF],
        a: [0.0, 0.0, 1.0, -1.0, 0.0, 0.0],
    };
    // closed-form 2x2 generalized eigenproblem det(K - w^2 M) = 0
    let (a11, a12, a22) = (k1 + k, -k, k2 + k);
    let tr = a11 / m1 + a22 / m2;
    let det = (a11 * a22 - a12 * a12) / (m1 * m2);
    let disc = (tr * tr / 4.0 - det).sqrt();
    let w2 = [tr / 2.0 - disc, tr / 2.0 + disc];
    // mode shapes phi = [1, r], r = (a11 - w^2 m1)/k
    let r: Vec<f64> = w2.iter().map(|w2| (a11 - w2 * m1) / k).collect();
    // initial z_p = d0, z_g = 0, at rest: coefficients c1 + c2 = d0, c1 r1 + c2 r2 = 0
    let d0 = 1e-5;
    let c2 = -d0 * r[0] / (r[1] - r[0]);
    let c1 = d0 - c2;
    let t_end = 1.37e-3;
    let exact_zp = c1 * (w2[0].sqrt() * t_end).cos() + c2 * (w2[1].sqrt() * t_end).cos();
    let exact_zg =
        c1 * r[0] * (w2[0].sqrt() * t_end).cos() + c2 * r[1] * (w2[1].sqrt() * t_end).cos();
    let t_fast = 2.0 * std::f64::consts::PI / w2[1].sqrt();
    let dt = t_fast / 2000.0;
    let n = (t_end / dt).round();
    let dt = t_end / n;
    let mut q0 = [0.0; NDOF];
    q0[2] = d0;
    let st = run(&plant, &mut LinearMesh { k, c: 0.0 }, q0, dt, t_end);
    assert!(
        (st.q[2] - exact_zp).abs() < 2e-3 * d0,
        "{} vs {exact_zp}",
        st.q[2]
    );
    assert!(
        (st.q[3] - exact_zg).abs() < 2e-3 * d0,
        "{} vs {exact_zg}",
        st.q[3]
    );
}

#[test]
fn undamped_linear_energy_is_conserved() {
    // The average-acceleration rule conserves the energy of an undamped linear system
    // exactly (a known property of the trapezoidal rule), so only round-off remains.
    let rbp = 0.049334;
    let rbg = rbp * 86.0 / 42.0;
    let plant = Plant {
        m: [2.69e-3, 4.77e-2, 1.7, 7.2, 1.7, 7.2],
        c: [0.0; NDOF],
        k: [0.0, 0.0, 1.5e9, 1.5e9, 1.5e9, 1.5e9],
        f_ext: [0.0; NDOF],
        a: [rbp, -rbg, 1.0, -1.0, 0.0, 0.0],
    };
    let km = 5.7e8;
    let mut mesh = LinearMesh { k: km, c: 0.0 };
    let nm = Newmark::new(&plant, 1e-6);
    let mut st = State {
        t: 0.0,
        q: [1e-4, -2e-5, 3e-6, -1e-6, 2e-6, 0.0],
        v: [0.1, 0.0, 0.0, 1e-3, 0.0, -1e-3],
        a: [0.0; NDOF],
    };
    nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
    let energy = |s: &State| {
        let eps: f64 = (0..NDOF).map(|i| plant.a[i] * s.q[i]).sum();
        (0..NDOF)
            .map(|i| 0.5 * plant.m[i] * s.v[i].powi(2) + 0.5 * plant.k[i] * s.q[i].powi(2))
            .sum::<f64>()
            + 0.5 * km * eps * eps
    };
    let e0 = energy(&st);
    let mut worst: f64 = 0.0;
    for _ in 0..20000 {
        nm.step(&plant, &mut mesh, &mut st).unwrap();
        worst = worst.max((energy(&st) - e0).abs() / e0);
    }
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    // and with damping energy decreases monotonically
    let damped = Plant {
        c: [1e-3, 1e-2, 50.0, 50.0, 50.0, 50.0],
        ..plant.clone()
    };
    let nm = Newmark::new(&damped, 1e-6);
    let mut mesh = LinearMesh { k: km, c: 100.0 };
    let mut prev = f64::INFINITY;
    for _ in 0..2000 {
        nm.step(&damped, &mut mesh, &mut st).unwrap();
        let e = energy(&st);
        assert!(e <= prev * (1.0 + 1e-12));
        prev = e;
    }
}
