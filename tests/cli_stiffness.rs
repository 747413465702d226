//! The real binary: `tribogear stiffness` on the built-in defaults, CSV and JSON outputs,
//! and a clear error for a broken config.

use crate::common;
use assert_cmd::Command;
use common::run;

fn tribogear() -> Command {
    Command::cargo_bin("tribogear").unwrap()
}

#[test]
fn stiffness_json_and_csv_on_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("k.csv");
    let out = run(&["stiffness", "--json", "--out", csv.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let eps = v["contact_ratio"].as_f64().unwrap();
    assert!((eps - 1.7789).abs() < 1e-4);
    assert_eq!(v["crack"].as_f64().unwrap(), 0.7);
    for key in ["healthy", "cracked"] {
        let (mean, min, max) = (
            v[key]["mean_n_per_m"].as_f64().unwrap(),
            v[key]["min_n_per_m"].as_f64().unwrap(),
            v[key]["max_n_per_m"].as_f64().unwrap(),
        );
        assert!(
            min < mean && mean < max && min > 1e8 && max < 2e9,
            "{key}: {min} {mean} {max}"
        );
    }
    assert!(
        v["cracked"]["min_n_per_m"].as_f64().unwrap()
            < v["healthy"]["min_n_per_m"].as_f64().unwrap()
    );
    assert!(v["single_pair_pitch_n_per_m"].as_f64().unwrap() > 1e8);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(rows[0].starts_with("theta_rad,"));
    assert_eq!(rows.len() - 1, 42 * 256);
    // no temporary file left behind
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn crack_zero_equals_healthy_summary() {
    let out = run(&["stiffness", "--json", "--crack", "0"]);
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    // every mesh cycle of a healthy pair is the same (up to the rounding of the sampled angles)
    for stat in ["min_n_per_m", "max_n_per_m", "mean_n_per_m"] {
        let (c, h) = (
            v["cracked"][stat].as_f64().unwrap(),
            v["healthy"][stat].as_f64().unwrap(),
        );
        assert!((c - h).abs() < 1e-9 * h, "{stat}: {c} vs {h}");
    }
}

#[test]
fn broken_config_and_bad_crack_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.toml");
    let text =
        tribogear::config::PAPER_TOML.replacen("face_width_m = 30e-3", "face_width_m = -1.0", 1);
    std::fs::write(&cfg, text).unwrap();
    let out = tribogear()
        .args(["stiffness", "--config"])
        .arg(&cfg)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("gear.face_width_m") && err.contains("-1") && err.contains("(0, 1] m"),
        "{err}"
    );
    let out = tribogear()
        .args(["stiffness", "--crack", "2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("crack.severity") && err.contains("[0, 1)"),
        "{err}"
    );
}
