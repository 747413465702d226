//! The EHL solver's work on its reference cases, pinned exactly (diffsol-style): Newton and
//! GMRES iterations of steady and transient solves of the paper pair and CG iterations of the
//! dry solve. A change in solver effort (preconditioner, tolerances, continuation) fails
//! here with both counts, even when every accuracy test still passes.

use crate::common;
use common::ehl::{assert_work, steady, transient, Work};
use tribogear::ehl::samples::{gear_contact, pitch_contact};
use tribogear::ehl::*;

/// Nominal single-pair tooth force of the paper case: 500 N m / r_bp 49.334 mm (N).
const NOMINAL_N: f64 = 10135.0;

/// Paper pitch point at the nominal force and 2400 rpm, the default (paper) lubricant model
/// and settings; the solution is the one tests/ehl_steady.rs checks against the fits.
#[test]
fn steady_pitch_point_work() {
    let (sol, work) = steady(
        &pitch_contact(NOMINAL_N, 2400.0, 1.0),
        &Lubricant::m1(5e6),
        &SolverSettings::default(),
    );
    assert!(sol.residual_p <= SolverSettings::default().tol_p);
    assert_work(
        "steady pitch point",
        work,
        Work {
            newton: 23,
            gmres: 30,
        },
    );
}

/// docs/physics.md's worked example (pitch point, 200 N m, 1000 rpm, Newtonian Barus
/// incompressible).
#[test]
fn steady_physics_md_example_work() {
    let (_, work) = steady(
        &pitch_contact(200.0 / 49.334e-3, 1000.0, 1.0),
        &Lubricant::m1_newtonian_barus_incompressible(),
        &SolverSettings::default(),
    );
    assert_work(
        "steady physics.md example",
        work,
        Work {
            newton: 47,
            gmres: 83,
        },
    );
}

/// Ten backward-Euler steps of 1e-5 s from the steady film at 80 % load to 100 % load at
/// s = 15 mm, 2400 rpm (the start of tests/ehl_transient.rs's convergence case).
#[test]
fn transient_load_step_work() {
    let (_, work) = transient(
        &gear_contact(15e-3, 0.8 * NOMINAL_N, 2400.0),
        &gear_contact(15e-3, NOMINAL_N, 2400.0),
        &Lubricant::m1(5e6),
        &SolverSettings::default(),
        1e-5,
        10,
    );
    assert_work(
        "transient load step",
        work,
        Work {
            newton: 83,
            gmres: 786,
        },
    );
}

/// Dry contact at the pitch point: conjugate-gradient iterations of the main and the
/// compliance solve.
#[test]
fn dry_pitch_point_work() {
    let mut ws = EhlWorkspace::new(&SolverSettings::default()).unwrap();
    let d = ws
        .solve_dry(&pitch_contact(NOMINAL_N, 2400.0, 1.0))
        .unwrap();
    assert!((d.p_max_pa / d.hertz_p_pa - 1.0).abs() < 0.01);
    assert_eq!(
        (d.iterations, d.compliance_iterations),
        (77, 117),
        "dry pitch point: CG work changed; update the pin if intended"
    );
}
