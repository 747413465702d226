//! `modes` at the simulated system's linearisation (issue 12): the mean mesh stiffness of a
//! contact model at the static load (eqs. 10-13), the modes at it and the resonance margins of
//! the mesh harmonics.
//!
//! References: the constant-Hertz mean of `MeshStiffness::revolution` (the stiffness `modes`
//! used before); eq. 10 evaluated directly from the map lookup (k_li from the structural model,
//! 1/k_c = dh0/dF from `MapLookup::sample`) at the single-contact load T_p / r_bp; f_m =
//! Z_p n_p / 60 = 42 x 2400 / 60 = 1680 Hz (paper section 4).

use crate::common;
use common::{run, TINY};
use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::static_mesh_stiffness;
use tribogear::dynamics::modes::{
    linearisation, mean_mesh_stiffness, natural_modes_from_config, RESONANCE_MIN_MESH_ENERGY,
};
use tribogear::maps::store::ContactMap;
use tribogear::maps::MapLookup;
use tribogear::stiffness::mesh::MeshStiffness;

fn tiny() -> Config {
    Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap()
}

/// The tiny pair with a load axis that has the static tooth force T_p / r_bp as a node
/// (fractions 0.25, 0.5, 1, 2, 4) and 17 positions: the map law's inverse F(delta) and the
/// lookup's h0(F) then interpolate the same node data at the reference load, and differ only
/// by the position interpolation.
fn node_cfg() -> Config {
    let mut cfg = tiny();
    let f_nom = cfg.operating.pinion_torque_n_m
        / tribogear::geometry::GearPair::from_config(&cfg)
            .unwrap()
            .pinion
            .base_m;
    cfg.maps.load_min_n = 0.25 * f_nom;
    cfg.maps.load_max_n = 4.0 * f_nom;
    cfg.maps.load_points = 5;
    cfg.maps.position_points = 17;
    cfg.maps.crack_severities = vec![0.0];
    cfg
}

#[test]
fn hertz_model_stiffness_is_the_constant_hertz_mean() {
    let cfg = Config::paper();
    let k = static_mesh_stiffness(&cfg, ContactModel::Hertz, None).unwrap();
    let before = mean_mesh_stiffness(&cfg).unwrap();
    println!(
        "hertz: relative gap {:.2e}",
        (k.mean_n_per_m / before - 1.0).abs()
    );
    // the HertzLaw interpolates k_li linearly on 2049 points (dynamics::case::TABLE_POINTS,
    // h = 6 um): measured 4.2e-8 on the mean
    assert!(
        (k.mean_n_per_m - before).abs() < 1e-7 * before,
        "{} vs {before}",
        k.mean_n_per_m
    );
    let rev = MeshStiffness::from_config(&cfg, 0.0)
        .unwrap()
        .revolution(cfg.stiffness.samples_per_mesh)
        .unwrap()
        .stats();
    assert!((k.min_n_per_m - rev.min).abs() < 1e-7 * rev.min);
    assert!((k.max_n_per_m - rev.max).abs() < 1e-7 * rev.max);
    assert_eq!(k.theta_rad.len(), cfg.stiffness.samples_per_mesh);
    // single contact at the minimum, double at the maximum
    let at = |v: f64| k.k_mesh_n_per_m.iter().position(|&x| x == v).unwrap();
    assert_eq!(k.pairs_in_contact[at(k.min_n_per_m)], 1);
    assert_eq!(k.pairs_in_contact[at(k.max_n_per_m)], 2);
    // the modes at it are the old ones (to the table's round-off)
    let lin = linearisation(&cfg, &k).unwrap();
    let old = natural_modes_from_config(&cfg).unwrap();
    for (a, b) in lin.modes.frequencies_hz.iter().zip(&old.frequencies_hz) {
        assert!((a - b).abs() <= 1e-7 * b.max(1.0), "{a} vs {b}");
    }
}

#[test]
fn map_model_stiffness_is_eq_10_from_the_map_in_single_contact() {
    let cfg = node_cfg();
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let structure = MeshStiffness::from_config(&cfg, 0.0).unwrap();
    let hertz = static_mesh_stiffness(&cfg, ContactModel::Hertz, None).unwrap();
    let f_static = cfg.operating.pinion_torque_n_m / structure.pair.pinion.base_m;
    for (model, lubricated) in [(ContactModel::Ddc, false), (ContactModel::Tdc, true)] {
        let k = static_mesh_stiffness(&cfg, model, Some(&map)).unwrap();
        println!(
            "{model:?}: mean {:.4e} min {:.4e} max {:.4e} N/m (hertz mean {:.4e})",
            k.mean_n_per_m, k.min_n_per_m, k.max_n_per_m, hertz.mean_n_per_m
        );
        // softer than the constant Hertz contact: the contact compliance measured from the
        // kernel datum x0 (configs/paper.toml) exceeds 1/k_h (issue 12: about 11 % on a pair)
        assert!(k.mean_n_per_m < 0.97 * hertz.mean_n_per_m);
        assert!(k.min_n_per_m < hertz.min_n_per_m && k.max_n_per_m < hertz.max_n_per_m);
        let lookup =
            MapLookup::new(&map, cfg.operating.pinion_speed_rpm, lubricated, true).unwrap();
        let mut single = 0;
        let mut worst: f64 = 0.0;
        for i in 0..k.theta_rad.len() {
            let f = k.pair_force_n[i];
            // load balance of eq. 13 in every sample
            assert!((f[0] + f[1] - f_static).abs() < 1e-6 * f_static, "{f:?}");
            if k.pairs_in_contact[i] != 1 {
                continue;
            }
            single += 1;
            let s = structure.pair.pairs_in_contact(k.theta_rad[i])[0]
                .unwrap()
                .s_m;
            let c = lookup.sample(f_static, s).unwrap().compliance_m_per_n;
            let k_li = structure.k_li_n_per_m(s, false).unwrap();
            let k_e = 1.0 / (1.0 / k_li + c); // eq. 10
            worst = worst.max((k.k_mesh_n_per_m[i] - k_e).abs() / k_e);
            // the same node data interpolated along different paths between position nodes
            // (at equal deflection vs at equal load): second order in the cell, measured
            // 4.2e-4 on this 17-position map (both models)
            assert!(
                (k.k_mesh_n_per_m[i] - k_e).abs() < 1e-3 * k_e,
                "{model:?} s {s}: {} vs {k_e}",
                k.k_mesh_n_per_m[i]
            );
        }
        assert!(single > 4, "{single} single-contact samples");
        println!("{model:?}: largest relative gap to eq. 10 in single contact {worst:.2e}");
    }
    // the film adds compliance: TDC is softer than DDC
    let ddc = static_mesh_stiffness(&cfg, ContactModel::Ddc, Some(&map)).unwrap();
    let tdc = static_mesh_stiffness(&cfg, ContactModel::Tdc, Some(&map)).unwrap();
    assert!(tdc.mean_n_per_m < ddc.mean_n_per_m);
    // traditional: DDC's stiffness frozen at the static load, so the same at the static load
    let trad = static_mesh_stiffness(&cfg, ContactModel::Traditional, Some(&map)).unwrap();
    println!(
        "traditional vs ddc: relative gap {:.2e}",
        (trad.mean_n_per_m / ddc.mean_n_per_m - 1.0).abs()
    );
    assert!((trad.mean_n_per_m - ddc.mean_n_per_m).abs() < 2e-3 * ddc.mean_n_per_m);
    // no map, no map model
    assert!(static_mesh_stiffness(&cfg, ContactModel::Ddc, None).is_err());
}

/// With rigid bearings the only mesh mode is the 1-DOF torsional one,
/// omega^2 = k_m / m_e with m_e = J_p J_g / (J_p r_bg^2 + J_g r_bp^2): its frequency returns
/// the stiffness the linearisation was given.
#[test]
fn torsional_mode_returns_the_model_stiffness() {
    let mut cfg = Config::paper();
    cfg.dynamics.bearing_stiffness_loa_n_per_m = 1e15;
    cfg.dynamics.bearing_stiffness_oloa_n_per_m = 1e15;
    let k = static_mesh_stiffness(&cfg, ContactModel::Hertz, None).unwrap();
    let lin = linearisation(&cfg, &k).unwrap();
    let tors = lin.modes.mesh_modes(0.99).collect::<Vec<_>>();
    assert_eq!(tors.len(), 1, "{tors:?}");
    let pair = tribogear::geometry::GearPair::from_config(&cfg).unwrap();
    let m_e = tribogear::dynamics::laws::mesh_equivalent_mass_kg(&cfg, &pair);
    let w = 2.0 * std::f64::consts::PI * tors[0].frequency_hz;
    // bearings 1e15 N/m against k_m ~ 6e8: the torsional mode is lowered by ~k_m / k_b
    assert!((w * w * m_e / k.mean_n_per_m - 1.0).abs() < 1e-5);
    let b = &lin.mesh_mode_bands[0];
    let f = |k: f64| (k / m_e).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((b.frequency_at_min_stiffness_hz / f(k.min_n_per_m) - 1.0).abs() < 1e-5);
    assert!((b.frequency_at_max_stiffness_hz / f(k.max_n_per_m) - 1.0).abs() < 1e-5);
}

#[test]
fn resonance_margins_follow_the_listed_modes() {
    let cfg = Config::paper();
    let k = static_mesh_stiffness(&cfg, ContactModel::Hertz, None).unwrap();
    let lin = linearisation(&cfg, &k).unwrap();
    assert_eq!(lin.mesh_frequency_hz, 1680.0);
    check_margins(&serde_json::to_value(&lin).unwrap());
}

/// `resonance_margin` of a `modes --json` object against its own mode list: harmonics 1..4 of
/// f_m, each with the mode of the listed ones (mesh energy >= 10 %) nearest in
/// |k f_m - f| / f, its band between the stiffness extremes containing it.
fn check_margins(v: &serde_json::Value) {
    let f_m = v["mesh_frequency_hz"].as_f64().unwrap();
    let modes: Vec<(f64, f64)> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| !m["rigid_body"].as_bool().unwrap())
        .map(|m| {
            (
                m["frequency_hz"].as_f64().unwrap(),
                m["mesh_energy_fraction"].as_f64().unwrap(),
            )
        })
        .collect();
    let margins = v["resonance_margin"].as_array().unwrap();
    assert_eq!(margins.len(), 4);
    for (i, r) in margins.iter().enumerate() {
        let h = (i + 1) as f64;
        assert_eq!(r["harmonic"].as_f64().unwrap(), h);
        let f = r["frequency_hz"].as_f64().unwrap();
        assert!((f - h * f_m).abs() < 1e-9 * f);
        let near = r["nearest_mode_hz"].as_f64().unwrap();
        let sep = r["separation_rel"].as_f64().unwrap();
        assert!((sep - (f - near).abs() / near).abs() < 1e-12);
        let listed = modes.iter().find(|m| m.0 == near).unwrap();
        assert!(listed.1 >= RESONANCE_MIN_MESH_ENERGY, "{listed:?}");
        for m in modes.iter().filter(|m| m.1 >= RESONANCE_MIN_MESH_ENERGY) {
            // (the nearest mode itself ties with sep up to rounding)
            assert!(
                (f - m.0).abs() / m.0 >= sep * (1.0 - 1e-12),
                "{m:?} nearer than {near}"
            );
        }
        let band = r["nearest_mode_band_hz"].as_array().unwrap();
        let (lo, hi) = (band[0].as_f64().unwrap(), band[1].as_f64().unwrap());
        assert!(lo <= near && near <= hi, "{lo} {near} {hi}");
        let inside = lo <= f && f <= hi;
        assert_eq!(r["band_separation_rel"].as_f64().unwrap() == 0.0, inside);
    }
}

#[test]
fn cli_modes_json_with_a_map_model() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("tiny.h5");
    run(&[
        "maps",
        "build",
        "--config",
        TINY,
        "--out",
        map.to_str().unwrap(),
    ]);
    let json = |model: &str| -> serde_json::Value {
        let out = run(&[
            "modes",
            "--config",
            TINY,
            "--maps",
            map.to_str().unwrap(),
            "--model",
            model,
            "--json",
        ]);
        serde_json::from_slice(&out).unwrap()
    };
    let ddc = json("ddc");
    for key in [
        "stiffness_n_per_m",
        "resonance_margin",
        "mesh_mode_bands",
        "frequencies_hz",
        "modes",
    ] {
        assert!(ddc.get(key).is_some(), "no {key}");
    }
    assert_eq!(ddc["model"], "ddc");
    check_margins(&ddc);
    // the stiffness used is the library's for that model and map
    let cfg = tiny();
    let m = ContactMap::read(&map).unwrap();
    let k = static_mesh_stiffness(&cfg, ContactModel::Ddc, Some(&m)).unwrap();
    assert_eq!(ddc["stiffness_n_per_m"].as_f64().unwrap(), k.mean_n_per_m);
    assert_eq!(ddc["k_mean_n_per_m"], ddc["stiffness_n_per_m"]);
    // the default model is the config's (tdc), softer than ddc; hertz needs no map
    let tdc = json("tdc");
    assert_eq!(tdc["model"], "tdc");
    assert!(tdc["stiffness_n_per_m"].as_f64().unwrap() < k.mean_n_per_m);
    let text = String::from_utf8(run(&[
        "modes",
        "--config",
        TINY,
        "--maps",
        map.to_str().unwrap(),
    ]))
    .unwrap();
    assert!(
        text.contains("contact model tdc") && text.contains("2 f_m"),
        "{text}"
    );
    let hertz = String::from_utf8(run(&["modes", "--config", TINY, "--model", "hertz"])).unwrap();
    assert!(hertz.contains("resonance margins"), "{hertz}");
}
