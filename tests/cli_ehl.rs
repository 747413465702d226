//! `tribogear ehl` on the paper gear: the JSON fields, the dry mode against Hertz, the CSV
//! profile and the switches to the classical limits.

use assert_cmd::Command;

use crate::common;

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&common::run(args)).unwrap()
}

#[test]
fn pitch_point_at_the_default_load() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let v = json(&[
        "ehl",
        "--position",
        "pitch",
        "--json",
        "--out",
        csv.to_str().unwrap(),
    ]);
    for k in [
        "h_c_m",
        "h_min_m",
        "h0_m",
        "p_max_pa",
        "mu",
        "k_c_n_per_m",
        "r_eq_m",
        "u_entrain_m_s",
        "slide_roll_ratio",
        "hertz_p_pa",
        "hertz_b_m",
        "nodes",
        "iterations",
        "residual_p",
        "residual_w",
        "wall_s",
    ] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "{k}: {}", v[k]);
    }
    // docs/physics.md section 1: R at the pitch point 12.064 mm; pure rolling there
    assert!((v["r_eq_m"].as_f64().unwrap() - 12.064e-3).abs() < 1e-6);
    assert!(v["slide_roll_ratio"].as_f64().unwrap().abs() < 1e-9);
    // film between the Dowson-Higginson minimum-film scale and 3x it, below the Hertz width
    let (hc, hmin) = (v["h_c_m"].as_f64().unwrap(), v["h_min_m"].as_f64().unwrap());
    assert!(hmin < hc && hc > 0.5e-6 && hc < 5e-6, "{hc} {hmin}");
    assert!(v["residual_p"].as_f64().unwrap() <= 1e-5 && v["residual_w"].as_f64().unwrap() <= 1e-5);
    assert!(v["wall_s"].as_f64().unwrap() < 1.0, "well under a second");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows[0], "x_m,p_pa,h_m,viscosity_pa_s");
    assert_eq!(rows.len() - 1, v["nodes"].as_u64().unwrap() as usize);
}

#[test]
fn dry_mode_matches_hertz_and_limits_switch() {
    // Hertz line contact (docs/physics.md section 5): p_max within 1 %
    let d = json(&[
        "ehl",
        "--dry",
        "--position",
        "15",
        "--load",
        "8000",
        "--json",
    ]);
    let (p, ph) = (
        d["p_max_pa"].as_f64().unwrap(),
        d["hertz_p_pa"].as_f64().unwrap(),
    );
    assert!((p / ph - 1.0).abs() < 0.01, "{p} vs {ph}");
    // Newtonian friction is above the Eyring one at high slip (s = 12 mm: SRR ~ -0.5)
    let e = json(&["ehl", "--position", "12", "--json"]);
    let n = json(&["ehl", "--position", "12", "--json", "--newtonian"]);
    assert!(n["mu"].as_f64().unwrap() > e["mu"].as_f64().unwrap());
    let b = json(&[
        "ehl",
        "--position",
        "12",
        "--json",
        "--newtonian",
        "--barus",
        "--incompressible",
    ]);
    assert!(b["h_c_m"].as_f64().unwrap() > 0.0);
    // outside the path: a clear error
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args(["ehl", "--position", "30"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("outside the path of contact"));
}

#[test]
fn modes_json_lists_natural_frequencies() {
    // with the adopted J_g = 4.77e-2 the dominant mesh mode at the mean stiffness lies at
    // ~6.3 kHz (tests/modes_paper.rs has the full study); here: the CLI contract
    // (the hertz model: no contact map needed, so the test does not build the default map)
    let v = json(&["modes", "--json", "--model", "hertz"]);
    let f: Vec<f64> = v["natural_frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 6);
    assert!(f[0].abs() < 1e-6, "rigid-body rotation first");
    assert!(f.windows(2).all(|w| w[0] <= w[1]));
    assert!(f.iter().any(|x| (4800.0..6500.0).contains(x)), "{f:?}");
}
