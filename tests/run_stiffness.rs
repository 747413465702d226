//! Figure 4(b)'s data: each run records the tangent stiffness of every tooth pair under its
//! dynamic force and the load-distribution factors of eq. 13, as the integrator used them
//! (`MeshEvaluation::pair_stiffness_n_per_m`, `Record::ldf`), and the run file stores the mesh
//! modes of the simulated model's own linearisation.
//!
//! References: for the constant-Hertz model each loaded pair is the series spring of the
//! structural k_li (eq. 10) and the Hertz contact, which `stiffness::mesh` computes directly from
//! the potential-energy model (`MeshStiffness::k_pair_hertz_n_per_m`), independently of the
//! tabulated law the time loop interpolates. Linear springs deflected alike share the load in
//! proportion to their stiffness (eq. 12), so gamma_j = k_j / (k_1 + k_2) (eq. 13). For the
//! load-dependent dry model the paper states (section 4, figure 4b) that the mesh stiffness under
//! the dynamic mesh force "is similar to the static result".

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::{simulate, static_mesh_stiffness};
use tribogear::geometry::{rpm_to_rad_s, GearPair};
use tribogear::io::h5::H5Reader;
use tribogear::maps::store::ContactMap;
use tribogear::stiffness::mesh::MeshStiffness;

fn tiny(model: ContactModel, crack: f64) -> Config {
    let mut c = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    c.simulation.model = model;
    c.crack.severity = crack;
    c
}

#[test]
fn hertz_run_records_the_series_pair_stiffness_and_eq13_shares() {
    let cfg = tiny(ContactModel::Hertz, 0.7);
    let sim = simulate(&cfg, None, |_, _| {}).unwrap();
    let r = &sim.record;
    let ms = MeshStiffness::from_config(&cfg, 0.7).unwrap();
    let pair = GearPair::from_config(&cfg).unwrap();
    let omega = rpm_to_rad_s(cfg.operating.pinion_speed_rpm);
    let (mut checked, mut double, mut worst) = (0, 0, 0.0f64);
    for i in 0..r.t.len() {
        let s0 = pair.tooth_position_m(0, omega * r.t[i]);
        let f = r.tooth_force[i];
        let loaded: Vec<usize> = (0..2).filter(|&j| f[j] > 0.0).collect();
        if loaded.is_empty() {
            assert_eq!(r.ldf[i], [0.0; 2], "step {i}: no load, no shares");
            continue;
        }
        let sum = r.ldf[i][0] + r.ldf[i][1];
        assert!((sum - 1.0).abs() < 1e-12, "step {i}: shares sum to {sum}");
        for &j in &loaded {
            // above the onset ramp (30 N) the law is the linear pair spring
            if f[j] < 200.0 {
                continue;
            }
            let s = r.s[i][j];
            let cracked = (s - s0).abs() < 1e-9;
            let k_ref = ms.k_pair_hertz_n_per_m(s, cracked).unwrap();
            let rel = (r.pair_stiffness[i][j] - k_ref).abs() / k_ref;
            worst = worst.max(rel);
            checked += 1;
        }
        if loaded.len() == 2 && f[0] > 200.0 && f[1] > 200.0 {
            let k = r.pair_stiffness[i];
            for j in 0..2 {
                let expect = k[j] / (k[0] + k[1]);
                assert!(
                    (r.ldf[i][j] - expect).abs() < 1e-9,
                    "step {i} slot {j}: gamma {} vs k_j / sum k {expect}",
                    r.ldf[i][j]
                );
            }
            double += 1;
        } else if loaded.len() == 1 {
            assert_eq!(r.ldf[i][loaded[0]], 1.0, "single contact carries all");
        }
    }
    assert!(
        checked > r.t.len() / 2 && double > r.t.len() / 10,
        "{checked} {double}"
    );
    eprintln!("hertz: {checked} pair samples, worst k_j deviation {worst:.2e}, {double} double-contact steps");
    // the time loop interpolates a stiffness table in position (stiffness.samples_per_mesh);
    // measured 1.9e-7
    assert!(
        worst < 1e-5,
        "pair stiffness off the direct eq. 10 value by {worst:e}"
    );
    let k_m = r.mesh_stiffness();
    assert!(k_m
        .iter()
        .zip(&r.pair_stiffness)
        .all(|(m, p)| *m == p[0] + p[1]));
}

#[test]
fn ddc_dynamic_mesh_stiffness_is_near_the_static_one_and_the_file_keeps_its_modes() {
    let cfg = tiny(ContactModel::Ddc, 0.0);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let sim = simulate(&cfg, Some(&map), |_, _| {}).unwrap();
    let k_m = sim.record.mesh_stiffness();
    let dynamic = k_m.iter().sum::<f64>() / k_m.len() as f64;
    let stat = static_mesh_stiffness(&cfg, ContactModel::Ddc, Some(&map)).unwrap();
    let rel = (dynamic - stat.mean_n_per_m).abs() / stat.mean_n_per_m;
    eprintln!(
        "ddc: dynamic mean k_m {dynamic:.5e}, static {:.5e} N/m ({:.3} %)",
        stat.mean_n_per_m,
        100.0 * rel
    );
    // "similar to the static result" (paper, section 4): within 2 % here
    assert!(
        rel < 0.02,
        "dynamic mean k_m {dynamic:.4e} vs static {:.4e} N/m",
        stat.mean_n_per_m
    );
    // the dry contact's k_c is load dependent: the record is not the constant-Hertz spring
    let hertz = static_mesh_stiffness(&cfg, ContactModel::Hertz, None)
        .unwrap()
        .mean_n_per_m;
    assert!(
        (dynamic - hertz).abs() / hertz > 0.03,
        "DDC {dynamic:.4e} vs Hertz {hertz:.4e}"
    );

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ddc.h5");
    tribogear::output::write_simulation_h5(&path, &cfg, &sim, "test").unwrap();
    let f = H5Reader::open(&path).unwrap();
    let (ks, shape) = f.dataset_f64("pair_stiffness").unwrap();
    assert_eq!(shape, vec![k_m.len(), 2]);
    assert_eq!(f.units("pair_stiffness").unwrap(), "N/m");
    assert_eq!(f.units("ldf").unwrap(), "1");
    let (km_file, _) = f.dataset_f64("mesh_stiffness").unwrap();
    assert!(km_file
        .iter()
        .enumerate()
        .all(|(i, &v)| v == ks[2 * i] + ks[2 * i + 1]));
    // the stored mesh modes are those of `modes --model ddc`, not the constant-Hertz ones
    let stored = f
        .attr_f64_array("/", tribogear::output::MESH_MODES_ATTR)
        .unwrap();
    let lin = tribogear::dynamics::modes::linearisation(&cfg, &stat).unwrap();
    let expect = lin
        .modes
        .mesh_frequencies_hz(tribogear::dynamics::modes::LABEL_MIN_MESH_ENERGY);
    assert_eq!(stored, expect);
    let at_hertz = tribogear::dynamics::modes::natural_modes_from_config(&cfg)
        .unwrap()
        .mesh_frequencies_hz(tribogear::dynamics::modes::LABEL_MIN_MESH_ENERGY);
    let top = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    assert!(
        (top(&stored) - top(&at_hertz)).abs() / top(&at_hertz) > 0.01,
        "{stored:?} vs {at_hertz:?}"
    );
}
