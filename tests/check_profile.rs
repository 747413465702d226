//! Check mode under an operating profile (`check --profile`, src/dynamics/coupled/window.rs).
//!
//! References: (1) a constant profile is the constant-speed model (tests/profile_run.rs shows
//! the runs agree to rounding), so its check window must be the constant-speed check's window
//! with the same records to rounding; (2) under a run-up the coupled window solves every
//! pair's EHL problem at the step's own entrainment speed, so the surrogate (which follows the
//! map's speed axis) stays as close to it as in the constant-speed check on the same map
//! (tests/check_mode.rs: DTE RMS and peak-to-peak within 10 % on this coarse map), and the
//! central film of the window follows the speed (EHL films grow like u^0.7, Dowson-Higginson /
//! Hamrock-Dowson line-contact scaling) instead of staying at the profile's first speed.

use std::sync::Arc;
use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::coupled::{check, check_profile, CheckDiff, CheckError, CheckSettings};
use tribogear::dynamics::profile::{Profile, ProfilePoint};
use tribogear::maps::store::ContactMap;

fn tiny(model: ContactModel, speeds_rpm: &[f64]) -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.simulation.model = model;
    cfg.maps.position_points = 9;
    cfg.maps.load_points = 9;
    cfg.maps.speeds_rpm = speeds_rpm.to_vec();
    cfg.validate().unwrap();
    cfg
}

fn settings(cycles: f64) -> CheckSettings {
    CheckSettings {
        cycles,
        lead_cycles: 0.5,
        force_tol: 1e-6,
        ..CheckSettings::default()
    }
}

fn point(t_s: f64, speed_rpm: f64, torque_n_m: f64) -> ProfilePoint {
    ProfilePoint {
        t_s,
        speed_rpm,
        torque_n_m,
    }
}

#[test]
fn constant_profile_check_is_the_constant_speed_check() {
    let cfg = tiny(ContactModel::Ddc, &[2400.0]);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let constant = check(&cfg, &map, &settings(1.0), |_, _| {}).unwrap();
    let p = Profile::constant(2400.0, cfg.operating.pinion_torque_n_m, 0.05).unwrap();
    let prof = check_profile(&cfg, &map, &settings(1.0), Arc::new(p), 0.0, |_, _| {}).unwrap();
    assert_eq!(
        prof.warmup_steps, constant.warmup_steps,
        "same window start"
    );
    for (a, b) in [
        (&constant.surrogate.record, &prof.surrogate.record),
        (&constant.coupled.record, &prof.coupled.record),
    ] {
        assert_eq!(a.t.len(), b.t.len());
        let scale = a.dte.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = a
            .dte
            .iter()
            .zip(&b.dte)
            .map(|(x, y)| (x - y).abs() / scale)
            .fold(0.0, f64::max);
        eprintln!("constant profile vs constant check: worst DTE gap {worst:.2e} of max |DTE|");
        assert!(worst < 1e-9, "{worst:e}");
        assert!(b.speed_rpm.iter().all(|&v| (v - 2400.0).abs() < 1e-9));
        assert_eq!(b.torque_n_m.len(), b.t.len());
    }
}

#[test]
fn run_up_check_follows_the_speed_and_meets_the_constant_speed_bounds() {
    let mut cfg = tiny(ContactModel::Tdc, &[1800.0, 2400.0, 3000.0]);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    // the config's own speed is not the window's: only the profile's may reach the films
    cfg.operating.pinion_speed_rpm = 3000.0;
    let tp = cfg.operating.pinion_torque_n_m;
    // 1800 rpm held for 20 ms, then 1800 -> 3000 rpm in 20 ms (J_p alpha = 17 N m): the crack
    // engages first at one revolution, about 33 ms in, at about 2570 rpm
    let p = Profile::new(
        vec![
            point(0.0, 1800.0, tp),
            point(0.02, 1800.0, tp),
            point(0.04, 3000.0, tp),
        ],
        "run-up",
    )
    .unwrap();
    let out = check_profile(&cfg, &map, &settings(1.5), Arc::new(p), 0.0, |_, _| {}).unwrap();
    let (s, c) = (&out.surrogate.record, &out.coupled.record);
    assert_eq!(s.t, c.t, "same window");
    let (v0, v1) = (c.speed_rpm[0], *c.speed_rpm.last().unwrap());
    eprintln!(
        "window {:.5}-{:.5} s, {v0:.1}-{v1:.1} rpm",
        c.t[0],
        c.t.last().unwrap()
    );
    assert!(
        v0 > 2300.0 && v1 > v0 + 10.0,
        "the window lies in the ramp: {v0} -> {v1} rpm"
    );
    let d = CheckDiff::of(s, c);
    eprintln!("{d:#?}");
    assert!(d.dte_rms_rel < 0.1 && d.dte_peak_to_peak_rel < 0.1, "{d:?}");
    // the pointwise film and friction gaps of the constant-speed check near the window's
    // speed on this map (large at the pairs' entry on 9 positions: 0.18 and 0.23 measured)
    let mut cfg_2400 = cfg.clone();
    cfg_2400.operating.pinion_speed_rpm = 2400.0;
    let at_2400 = check(&cfg_2400, &map, &settings(1.5), |_, _| {}).unwrap();
    let d24 = CheckDiff::of(&at_2400.surrogate.record, &at_2400.coupled.record);
    eprintln!("constant 2400 rpm: {d24:#?}");
    assert!(d.h_c_max_rel < 1.5 * d24.h_c_max_rel, "{d:?} vs {d24:?}");
    assert!(d.mu_max_rel < 1.5 * d24.mu_max_rel, "{d:?} vs {d24:?}");
    assert!(d.tooth_force_max_rel < 0.05, "{d:?}");
    // the coupled films against the profile's first speed: (v0 / 1800)^0.7 thicker
    let film_at = |r: &tribogear::dynamics::run::Record| {
        let (sum, n) = r
            .h_c
            .iter()
            .zip(&r.tooth_force)
            .flat_map(|(h, f)| (0..2).filter(move |&j| f[j] > 0.0).map(move |j| h[j]))
            .fold((0.0, 0), |(s, n), h| (s + h, n + 1));
        sum / n as f64
    };
    let ratio_expected = (v0 / 1800.0).powf(0.7);
    let cfg_1800 = {
        let mut c = cfg.clone();
        c.operating.pinion_speed_rpm = 1800.0;
        c
    };
    let at_1800 = check(&cfg_1800, &map, &settings(1.5), |_, _| {}).unwrap();
    let ratio = film_at(c) / film_at(&at_1800.coupled.record);
    eprintln!(
        "mean central film, run-up window / 1800 rpm: {ratio:.3} (u^0.7: {ratio_expected:.3})"
    );
    assert!(
        (ratio / ratio_expected - 1.0).abs() < 0.05,
        "{ratio} vs {ratio_expected}"
    );
}

#[test]
fn a_window_outside_the_profile_is_refused_naming_the_times() {
    let cfg = tiny(ContactModel::Ddc, &[2400.0]);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let p = Arc::new(Profile::constant(2400.0, 500.0, 0.03).unwrap());
    // the first crack engagement after 0.01 s is at one revolution, 25 ms: 1.5 cycles fit
    assert!(check_profile(&cfg, &map, &settings(1.5), p.clone(), 0.01, |_, _| {}).is_ok());
    // after 0.026 s the next is at 50 ms, beyond the profile's 30 ms
    let err = check_profile(&cfg, &map, &settings(1.5), p, 0.026, |_, _| {}).unwrap_err();
    assert!(matches!(err, CheckError::ProfileWindow { .. }), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("0.026") && msg.contains("0.03"), "{msg}");
}
