//! Shared by the command-line tests (each test module of tests/suite.rs uses part of it).
#![allow(dead_code)]

pub mod ehl;
pub mod python;

use assert_cmd::Command;

/// The tiny configuration of the test suite.
pub const TINY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/tiny.toml");

/// Run `tribogear` with `args`, assert success (showing stderr otherwise), return stdout.
pub fn run(args: &[&str]) -> Vec<u8> {
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The peak with the largest `amplitude` of a `spectrum --json` peak list.
pub fn largest_peak(peaks: &[serde_json::Value]) -> &serde_json::Value {
    peaks
        .iter()
        .max_by(|a, b| {
            a["amplitude"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["amplitude"].as_f64().unwrap())
        })
        .expect("at least one peak")
}
