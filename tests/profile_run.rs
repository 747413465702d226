//! Runs under an operating profile (src/dynamics/profile.rs). References: a constant profile is
//! the constant-speed model (same equations, the rotation theta = Omega t), so it reproduces
//! the constant-speed run to rounding (the 1e-9); under a speed ramp the rigid rotation's
//! angular acceleration alpha costs the pinion J_p alpha of its torque, so the mean mesh force
//! is (T_p - J_p alpha) / r_bp (eq. 1a with the inertial term of the prescribed rotation).

use crate::common;

use std::sync::Arc;
use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::{simulate, simulate_profile};
use tribogear::dynamics::profile::{Profile, ProfilePoint};

fn tiny(model: ContactModel) -> Config {
    let mut c = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    c.simulation.model = model;
    c.crack.severity = 0.7;
    c
}

#[test]
fn constant_profile_reproduces_the_constant_speed_run() {
    let cfg = tiny(ContactModel::Hertz);
    let constant = simulate(&cfg, None, |_, _| {}).unwrap();
    let revs = cfg.simulation.transient_revolutions + cfg.simulation.revolutions;
    let f_rev = cfg.operating.pinion_speed_rpm / 60.0;
    let p = Profile::constant(
        cfg.operating.pinion_speed_rpm,
        cfg.operating.pinion_torque_n_m,
        revs / f_rev,
    )
    .unwrap();
    let prof = simulate_profile(&cfg, None, Arc::new(p), |_, _| {}).unwrap();
    let (a, b) = (&constant.record, &prof.record);
    assert!(b.t.len() >= a.t.len());
    let off = b.t.len() - a.t.len();
    let scale = a.dte.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut worst = 0.0f64;
    for i in 0..a.t.len() {
        assert!(
            (a.t[i] - b.t[off + i]).abs() < 1e-12,
            "time grids differ at {i}"
        );
        worst = worst.max((a.dte[i] - b.dte[off + i]).abs() / scale);
    }
    eprintln!("constant profile vs constant run: worst DTE difference {worst:.2e} of max |DTE|");
    assert!(worst < 1e-9, "{worst:e}");
    assert!(b.speed_rpm.iter().all(|&v| (v - 2400.0).abs() < 1e-9));
}

#[test]
fn speed_ramp_mean_mesh_force_carries_the_inertial_term() {
    let mut cfg = tiny(ContactModel::Hertz);
    cfg.crack.severity = 0.0;
    // no friction: its moments would shift the torque balance the test reads
    cfg.dynamics.dry_friction_coefficient = 0.0;
    let tp = cfg.operating.pinion_torque_n_m;
    let pts = vec![
        ProfilePoint {
            t_s: 0.0,
            speed_rpm: 600.0,
            torque_n_m: tp,
        },
        ProfilePoint {
            t_s: 0.02,
            speed_rpm: 600.0,
            torque_n_m: tp,
        },
        ProfilePoint {
            t_s: 0.12,
            speed_rpm: 3000.0,
            torque_n_m: tp,
        },
    ];
    let p = Profile::new(pts, "ramp").unwrap();
    let sim = simulate_profile(&cfg, None, Arc::new(p), |_, _| {}).unwrap();
    let r = &sim.record;
    let pair = tribogear::geometry::GearPair::from_config(&cfg).unwrap();
    let alpha = 2400.0 * std::f64::consts::TAU / 60.0 / 0.1;
    let jp = cfg.dynamics.inertia_pinion_kg_m2;
    // the second half of the ramp (start-up transient gone)
    let sel: Vec<f64> =
        r.t.iter()
            .zip(&r.mesh_force)
            .filter(|(t, _)| **t > 0.07 && **t < 0.12)
            .map(|(_, f)| *f)
            .collect();
    let mean = sel.iter().sum::<f64>() / sel.len() as f64;
    let expect = (tp - jp * alpha) / pair.pinion.base_m;
    let without = tp / pair.pinion.base_m;
    eprintln!("ramp: mean mesh force {mean:.2} N, (T_p - J_p alpha)/r_bp {expect:.2} N, T_p/r_bp {without:.2} N");
    assert!((mean - expect).abs() / expect < 2e-3, "{mean} vs {expect}");
    assert!((mean - without).abs() / without > 5e-3);
    // the speed record follows the profile
    let last = *r.speed_rpm.last().unwrap();
    assert!((last - 3000.0).abs() < 1.0, "{last}");
}

/// A profile whose speed leaves what the map holds is refused, naming the speed and the range
/// (the lubricated map of the tiny case holds one speed; the dry law does not depend on it).
#[test]
fn profile_leaving_the_map_speeds_is_refused_with_speed_and_range() {
    let cfg = tiny(ContactModel::Tdc);
    let map = tribogear::maps::store::ContactMap::build_in_memory(&cfg, None).unwrap();
    let tp = cfg.operating.pinion_torque_n_m;
    let p = Profile::new(
        vec![
            ProfilePoint {
                t_s: 0.0,
                speed_rpm: 2400.0,
                torque_n_m: tp,
            },
            ProfilePoint {
                t_s: 0.01,
                speed_rpm: 1200.0,
                torque_n_m: tp,
            },
        ],
        "down",
    )
    .unwrap();
    let e = match simulate_profile(&cfg, Some(&map), Arc::new(p.clone()), |_, _| {}) {
        Ok(_) => panic!("the profile leaves the map"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("outside the map's speeds [2400, 2400] rpm"),
        "{e}"
    );
    let mut dry = cfg.clone();
    dry.simulation.model = ContactModel::Ddc;
    let r = simulate_profile(&dry, Some(&map), Arc::new(p), |_, _| {}).unwrap();
    assert!((r.record.speed_rpm.last().unwrap() - 1200.0).abs() < 1.0);
}

/// TDC through a run-up on a three-speed map: the law follows the speed axis every step. The
/// central film grows with the entrainment speed (EHL line contact, h_c ~ u^0.67-0.73: Dowson-
/// Higginson / Pan-Hamrock, docs/physics.md), so the mean recorded film at the end of a ramp
/// over 1800 -> 3000 rpm exceeds the start's by about (3000/1800)^0.7 = 1.43 at an equal load.
#[test]
fn tdc_run_up_film_follows_the_speed_axis() {
    let mut cfg = tiny(ContactModel::Tdc);
    cfg.crack.severity = 0.0;
    cfg.maps.speeds_rpm = vec![1800.0, 2400.0, 3000.0];
    let map = tribogear::maps::store::ContactMap::build_in_memory(&cfg, None).unwrap();
    let tp = cfg.operating.pinion_torque_n_m;
    let pts = vec![
        ProfilePoint {
            t_s: 0.0,
            speed_rpm: 1800.0,
            torque_n_m: tp,
        },
        ProfilePoint {
            t_s: 0.05,
            speed_rpm: 1800.0,
            torque_n_m: tp,
        },
        ProfilePoint {
            t_s: 0.35,
            speed_rpm: 3000.0,
            torque_n_m: tp,
        },
        ProfilePoint {
            t_s: 0.4,
            speed_rpm: 3000.0,
            torque_n_m: tp,
        },
    ];
    let sim = simulate_profile(
        &cfg,
        Some(&map),
        Arc::new(Profile::new(pts, "up").unwrap()),
        |_, _| {},
    )
    .unwrap();
    let r = &sim.record;
    // mean central film of the loaded pairs over a window
    let film = |lo: f64, hi: f64| {
        let (mut sum, mut n) = (0.0, 0);
        for i in 0..r.t.len() {
            if r.t[i] > lo && r.t[i] < hi {
                for j in 0..2 {
                    if r.tooth_force[i][j] > 1000.0 {
                        sum += r.h_c[i][j];
                        n += 1;
                    }
                }
            }
        }
        sum / n as f64
    };
    let (early, late) = (film(0.02, 0.05), film(0.36, 0.4));
    let ratio = late / early;
    eprintln!("run-up film: {early:.3e} m at 1800 rpm, {late:.3e} m at 3000 rpm, ratio {ratio:.3}");
    assert!(ratio > 1.3 && ratio < 1.56, "{ratio}");
    assert!(r.dte.iter().all(|x| x.is_finite()));
}

/// `simulate --profile` then `spectrum --order` (CLI): through a run-up the mesh excitation
/// stays at order Z_p = 42 and its harmonics in the angle domain; the run file holds the speed,
/// torque and shaft angle it followed.
#[test]
fn cli_run_up_order_spectrum_has_the_mesh_orders() {
    let dir = tempfile::tempdir().unwrap();
    let prof = dir.path().join("up.csv");
    std::fs::write(
        &prof,
        "t_s,speed_rpm,torque_n_m\n0,1200,500\n0.05,1200,500\n0.45,2400,500\n",
    )
    .unwrap();
    let out = dir.path().join("up.h5");
    common::run(&[
        "simulate",
        "--config",
        common::TINY,
        "--model",
        "hertz",
        "--profile",
        prof.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let json = common::run(&["spectrum", out.to_str().unwrap(), "--order", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(v["mesh_order"], 42);
    let peaks = v["peaks"].as_array().unwrap();
    let top = common::largest_peak(peaks);
    let order = top["order"].as_f64().unwrap();
    assert!(
        (order - 42.0).abs() < 1e-9,
        "largest peak at order {order}: {top}"
    );
    let f = tribogear::io::h5::H5Reader::open(&out).unwrap();
    assert_eq!(f.units("speed").unwrap(), "rpm");
    assert_eq!(f.units("shaft_angle").unwrap(), "rad");
    let (sp, _) = f.dataset_f64("speed").unwrap();
    assert!((sp[0] - 1200.0).abs() < 1e-6 && (sp[sp.len() - 1] - 2400.0).abs() < 1e-6);
}
