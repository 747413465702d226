//! Check mode (surrogate against the fully coupled model) on the tiny configuration.
//!
//! The coupled run is the reference: it solves the contact of every pair in every step. The
//! surrogate differs from it by the map's resolution (interpolation in load and position,
//! including the position blending of the pair law) and, lubricated, by replacing the
//! transient squeeze film with a relaxing film element per pair (or, optionally, the
//! quasi-static squeeze damper, which fits it worse). So: (1) refining the map
//! must bring the surrogate closer to the coupled run; (2) the coupled run's own iteration
//! must converge (a tighter tolerance changes nothing visible); (3) the coupled run, slower
//! per step by orders of magnitude, is what the surrogate saves; (4) the relaxing film is
//! closer to the coupled run than the damper.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::coupled::{check, CheckDiff, CheckSettings};
use tribogear::maps::store::ContactMap;

fn tiny(model: ContactModel, position_points: usize) -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.simulation.model = model;
    cfg.maps.position_points = position_points;
    cfg.maps.load_points = 9;
    cfg.validate().unwrap();
    cfg
}

fn settings(cycles: f64, tol: f64) -> CheckSettings {
    CheckSettings {
        cycles,
        lead_cycles: 0.5,
        force_tol: tol,
        ..CheckSettings::default()
    }
}

#[test]
fn dry_surrogate_converges_to_the_coupled_run_as_the_map_is_refined() {
    // dry contact has no history: the only difference is the map's resolution
    let mut diffs = Vec::new();
    for points in [5, 17] {
        let cfg = tiny(ContactModel::Ddc, points);
        let map = ContactMap::build_in_memory(&cfg, None).unwrap();
        let out = check(&cfg, &map, &settings(1.5, 1e-6), |_, _| {}).unwrap();
        let d = CheckDiff::of(&out.surrogate.record, &out.coupled.record);
        assert_eq!(out.surrogate.record.t, out.coupled.record.t, "same window");
        diffs.push(d);
    }
    eprintln!("{diffs:#?}");
    let (coarse, fine) = (diffs[0], diffs[1]);
    assert!(
        fine.dte_max_abs_over_p2p < 0.5 * coarse.dte_max_abs_over_p2p,
        "refining the map 5 -> 17 positions must at least halve the DTE gap: {coarse:?} {fine:?}"
    );
    assert!(fine.dte_rms_rel < 0.01, "{fine:?}");
    assert!(fine.tooth_force_max_rel < 0.02, "{fine:?}");
}

#[test]
fn lubricated_coupled_run_converges_and_is_what_the_surrogate_saves() {
    let cfg = tiny(ContactModel::Tdc, 9);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let loose = check(&cfg, &map, &settings(1.0, 1e-4), |_, _| {}).unwrap();
    let tight = check(&cfg, &map, &settings(1.0, 1e-7), |_, _| {}).unwrap();
    let (a, b) = (&loose.coupled.record, &tight.coupled.record);
    let p2p = tribogear::analysis::indicators::Indicators::of(&b.dte).peak_to_peak;
    let worst = a
        .dte
        .iter()
        .zip(&b.dte)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    // a pass tolerance of 1e-4 of the pair force moves the DTE by a few 1e-4 of its range at
    // most (the pass tolerance, plus film regrids that slightly different forces may move
    // by a step)
    assert!(
        worst < 1e-3 * p2p,
        "tolerance 1e-4 vs 1e-7: {worst:e} m of p2p {p2p:e} m"
    );
    assert!(
        tight.coupled.passes >= loose.coupled.passes,
        "tighter tolerance needs at least as many passes"
    );
    // the coupled run solves at least one contact per pair and step; films are physical
    let steps = b.t.len() as u64;
    assert!(tight.coupled.contact_solves >= steps);
    for (h, f) in b.h_c.iter().zip(&b.tooth_force) {
        for j in 0..2 {
            if f[j] > 0.0 {
                assert!(h[j] > 1e-8 && h[j] < 1e-5, "h_c {h:?} at F {f:?}");
            }
        }
    }
    let per_step = |r: &tribogear::dynamics::coupled::WindowRun| r.wall_s / r.record.t.len() as f64;
    let speedup = per_step(&tight.coupled) / per_step(&tight.surrogate);
    assert!(speedup > 1000.0, "speedup {speedup}");
    // lubricated surrogate near the coupled run even on this coarse map
    let d = CheckDiff::of(&tight.surrogate.record, b);
    eprintln!("{d:#?}");
    assert!(d.dte_rms_rel < 0.1 && d.dte_peak_to_peak_rel < 0.1, "{d:?}");
}

#[test]
fn check_refuses_models_without_a_coupled_counterpart() {
    let cfg = tiny(ContactModel::Hertz, 5);
    let map = ContactMap::build_in_memory(&tiny(ContactModel::Tdc, 5), Some(&[])).unwrap();
    let err = check(&cfg, &map, &settings(1.0, 1e-5), |_, _| {}).unwrap_err();
    assert!(err.to_string().contains("tdc and ddc"), "{err}");
}

/// The relaxing film (the default surrogate) follows the coupled transient film more closely
/// than the quasi-static squeeze damper, which over-damps it above ~1 kHz. Paper case
/// (`tribogear check`, 10 mesh cycles, this build): DTE RMS gap 0.061 % against 0.61 %, p2p
/// 0.10 % against 0.73 %, largest gap 0.38 % against 1.7 % of p2p. Here on the tiny map (2
/// cycles) the RMS shows it (measured 0.019 % against 1.07 %); the extremes are set by one
/// light-load dip (about 1 kN in all), where the relaxing film is least faithful: p2p 0.93 %
/// against 0.55 %, largest gap 2.3 % against 1.5 % of p2p, so those are bounded, not ranked.
/// (Before the structural stiffness between position nodes was mended, tests/law_structure.rs,
/// the 9-point map's own error ranked them: RMS 0.99 % vs 2.0 %, p2p 0.67 % vs 2.1 %.)
#[test]
fn relaxing_film_surrogate_is_closer_to_the_transient_film_than_the_damper() {
    let cfg = tiny(ContactModel::Tdc, 9);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let relax = check(&cfg, &map, &settings(2.0, 1e-5), |_, _| {}).unwrap();
    let mut qs = cfg.clone();
    qs.dynamics.film_dynamics = tribogear::config::FilmDynamics::QuasiStatic;
    let damper = check(&qs, &map, &settings(2.0, 1e-5), |_, _| {}).unwrap();
    // the coupled runs are the same model from the same kind of start
    let (r, d) = (
        CheckDiff::of(&relax.surrogate.record, &relax.coupled.record),
        CheckDiff::of(&damper.surrogate.record, &damper.coupled.record),
    );
    eprintln!("relaxation {r:#?}\nquasi-static {d:#?}");
    assert!(r.dte_rms_rel < 0.2 * d.dte_rms_rel, "rms {r:?} vs {d:?}");
    assert!(r.dte_peak_to_peak_rel < 0.015, "{r:?}");
    assert!(r.dte_max_abs_over_p2p < 0.035, "{r:?}");
}
