//! Newmark integration against closed forms: single-DOF step response, two-DOF free
//! vibration by modal superposition, exact energy conservation of the average-acceleration
//! rule on an undamped linear system, and second-order convergence in dt.

use tribogear::dynamics::samples::{integrate, linear_energy, LinearMesh, SdofStep, TwoDof};
use tribogear::dynamics::{Newmark, Plant, State, NDOF};

fn run(plant: &Plant, mesh: &mut LinearMesh, q0: [f64; NDOF], dt: f64, t_end: f64) -> State {
    integrate(plant, mesh, q0, dt, t_end).unwrap()
}

#[test]
fn single_dof_step_response_and_second_order_convergence() {
    // m z'' + k z = F0 from rest: z = F0/k (1 - cos(w t)), w = sqrt(k/m) (closed form).
    let case = SdofStep::PAPER;
    let (k, f0) = (case.k, case.f0);
    let period = case.period();
    let t_end = 3.3 * period;
    let mut errs = Vec::new();
    for steps_per_period in [64.0, 128.0, 256.0] {
        let dt = period / steps_per_period;
        let t_end_grid = (t_end / dt).round() * dt;
        let exact_grid = case.exact(t_end_grid);
        let st = run(
            &case.plant(),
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
    let case = TwoDof::PAPER;
    let (plant, k) = (case.plant(), case.k);
    // initial z_p = d0, z_g = 0, at rest: modal superposition of the closed-form modes
    let d0 = 1e-5;
    let t_end = 1.37e-3;
    let (exact_zp, exact_zg) = case.free_vibration(d0, t_end);
    let t_fast = case.fastest_period();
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
    let energy = |s: &State| linear_energy(&plant, km, s);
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
