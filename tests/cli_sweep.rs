//! `tribogear sweep`: rows equal separate `simulate` runs, and shards merged equal the
//! single run's table.

use crate::common;
use assert_cmd::Command;
use common::{run, TINY};

#[test]
fn sweep_rows_equal_simulate_and_shards_merge() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("m.h5");
    let m = map.to_str().unwrap();
    run(&["maps", "build", "--config", TINY, "--out", m]);
    let all = dir.path().join("all.csv");
    let v: serde_json::Value = serde_json::from_slice(&run(&[
        "sweep",
        "--config",
        TINY,
        "--maps",
        m,
        "--models",
        "ddc,tdc",
        "--cracks",
        "0,0.7",
        "--json",
        "--out",
        all.to_str().unwrap(),
    ]))
    .unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for k in [
        "model",
        "crack",
        "speed_rpm",
        "dte_rms_m",
        "dte_kurtosis",
        "dte_peak_to_peak_m",
        "z_p_rms_m",
        "z_p_kurtosis",
        "x_p_rms_m",
        "x_p_kurtosis",
    ] {
        assert!(!rows[0][k].is_null(), "{k}");
    }
    // a row equals a separate simulate run of the same case
    let r = &rows[3];
    assert_eq!(r["model"], "tdc");
    let s: serde_json::Value = serde_json::from_slice(&run(&[
        "simulate", "--config", TINY, "--maps", m, "--model", "tdc", "--crack", "0.7", "--json",
    ]))
    .unwrap();
    assert_eq!(r["dte_rms_m"], s["dte"]["rms_m"]);
    assert_eq!(r["x_p_kurtosis"], s["x_p"]["kurtosis"]);
    // shards 1/2 and 2/2 merge into the same table
    let mut parts = Vec::new();
    for i in 1..=2 {
        let p = dir.path().join(format!("part{i}.csv"));
        run(&[
            "sweep",
            "--config",
            TINY,
            "--maps",
            m,
            "--models",
            "ddc,tdc",
            "--cracks",
            "0,0.7",
            "--shard",
            &format!("{i}/2"),
            "--out",
            p.to_str().unwrap(),
        ]);
        parts.push(p);
    }
    let merged = dir.path().join("merged.csv");
    let mut args = vec![
        "sweep".to_string(),
        "--out".into(),
        merged.to_str().unwrap().into(),
        "--merge".into(),
    ];
    args.extend(parts.iter().map(|p| p.to_str().unwrap().to_string()));
    let argv: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    run(&argv);
    // the same text but the provenance header's command line (the merge's)
    let but_command = |p: &std::path::Path| -> String {
        let text = std::fs::read_to_string(p).unwrap();
        let lines: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with("# command: "))
            .collect();
        assert!(lines.len() + 1 == text.lines().count(), "one command line");
        lines.join("\n")
    };
    assert_eq!(but_command(&merged), but_command(&all));
    // spectrum of a simulate output: mesh and pinion rates, labelled peaks
    let h5 = dir.path().join("run.h5");
    run(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        m,
        "--revolutions",
        "2",
        "--out",
        h5.to_str().unwrap(),
    ]);
    let sp: serde_json::Value =
        serde_json::from_slice(&run(&["spectrum", h5.to_str().unwrap(), "--json"])).unwrap();
    assert_eq!(sp["f_mesh_hz"].as_f64().unwrap(), 1680.0);
    assert_eq!(sp["f_pinion_hz"].as_f64().unwrap(), 40.0);
    let peaks = sp["peaks"].as_array().unwrap();
    let top = common::largest_peak(peaks);
    assert!(
        top["label"].as_str().unwrap().contains("*fm"),
        "largest peak {top}"
    );
    assert!(
        peaks
            .iter()
            .any(|p| p["label"].as_str().unwrap().contains("fm+")
                || p["label"].as_str().unwrap().contains("fm-")),
        "sidebands"
    );
    // an incomplete set of parts is refused
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args([
            "sweep",
            "--out",
            merged.to_str().unwrap(),
            "--merge",
            parts[1].to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
}
