//! A transient film history moved to a grid of another extent (`EhlWorkspace::adopt_state`)
//! continues the same film: at constant load its next step stays at the steady solution of
//! the new grid, and a remap onto the same grid changes nothing.

use tribogear::config::Config;
use tribogear::contact::{lubricant, settings_for, solver_settings, GearContact};
use tribogear::ehl::{EhlWorkspace, SolverSettings};
use tribogear::geometry::GearPair;

#[test]
fn adopted_state_continues_the_film_on_a_wider_grid() {
    let cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    let pair = GearPair::from_config(&cfg).unwrap();
    let gc = GearContact::new(&cfg, &pair);
    let lub = lubricant(&cfg);
    let c = gc.input(2000.0, 14.0e-3, 2400.0);
    let narrow = settings_for(&solver_settings(&cfg), &c, &lub);
    let wide = SolverSettings {
        x_in_over_b: 1.6 * narrow.x_in_over_b,
        ..narrow
    };
    let mut a = EhlWorkspace::new(&narrow).unwrap();
    let steady_a = a.solve_steady(&c, &lub).unwrap();
    let mut b = EhlWorkspace::new(&wide).unwrap();
    let steady_b = b.solve_steady(&c, &lub).unwrap();
    // same grid: the remap is the identity (to interpolation round-off, inside the solver's
    // eq.-19 tolerance 1e-5)
    let same = a
        .adopt_state(&steady_a.transient_state(), &c, &lub)
        .unwrap();
    let (s1, _) = a.solve_transient(&c, &lub, &same, 1e-6).unwrap();
    let (s0, _) = a
        .solve_transient(&c, &lub, &steady_a.transient_state(), 1e-6)
        .unwrap();
    near(s1.h0_m, s0.h0_m, 1e-4 * s0.h_c_m, "same grid: h0");
    near(s1.h_c_m, s0.h_c_m, 1e-4 * s0.h_c_m, "same grid: h_c");
    // wider grid (coarser spacing, so its steady film differs by the discretisation): a short
    // step continues the old film (the history is the same film), and many transit times
    // later the film has settled to the new grid's steady solution
    let moved = b
        .adopt_state(&steady_a.transient_state(), &c, &lub)
        .unwrap();
    let (sb, _) = b.solve_transient(&c, &lub, &moved, 1e-7).unwrap();
    assert!(
        (sb.h_c_m - steady_a.h_c_m).abs() < 1e-2 * steady_a.h_c_m,
        "continuity: h_c {} vs old film {}",
        sb.h_c_m,
        steady_a.h_c_m
    );
    let mut st = moved.clone();
    let mut last = sb;
    for _ in 0..60 {
        let (sol, next) = b.solve_transient(&c, &lub, &st, 2e-5).unwrap();
        (st, last) = (next, sol);
    }
    near(
        last.h_c_m,
        steady_b.h_c_m,
        5e-3 * steady_b.h_c_m,
        "settled: h_c",
    );
    near(
        last.h0_m,
        steady_b.h0_m,
        5e-3 * steady_b.h_c_m,
        "settled: h0",
    );
    // and the state carries the new grid (a mismatched state is refused, not misread)
    let err = a.solve_transient(&c, &lub, &moved, 1e-6).unwrap_err();
    assert!(err.to_string().contains("nodes"), "{err}");
}

/// |value - reference| < tol (m), naming the quantity and both values otherwise.
fn near(value: f64, reference: f64, tol: f64, what: &str) {
    assert!(
        (value - reference).abs() < tol,
        "{what}: {value} vs {reference} (tolerance {tol})"
    );
}
