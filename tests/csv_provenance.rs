//! Every CSV kind the program writes starts with the same provenance header
//! (`tribogear::provenance::CSV_KEYS`, docs/schema.md "CSV files"), and
//! `pandas.read_csv(path, comment="#")` reads each with the program's columns and values.
//!
//! The pandas half needs `python3` with pandas (`pip install pandas`). Without it that half
//! prints "skipped" to stderr, unless `TRIBOGEAR_REQUIRE_H5PY=1` (CI sets it), in which case
//! it fails. `TRIBOGEAR_PYTHON` overrides the interpreter. `reproduce`'s `data/sweep.csv` is
//! checked in tests/cli_reproduce_check.rs (the same writer as `sweep --out`); the dataset
//! index here, its merge of shards in tests/dataset.rs.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::python::{modules_available, python};
use common::{run, TINY};
use tribogear::provenance::{parse_csv_header, CSV_KEYS};

/// Reads `path` with `pd.read_csv(path, comment="#")`; prints the column names, then the
/// value of `column` in row `row`, as JSON.
const READ: &str = r##"
import sys, json
import pandas as pd
path, column, row = sys.argv[1], sys.argv[2], int(sys.argv[3])
df = pd.read_csv(path, comment="#")
print(json.dumps({"columns": list(df.columns), "value": float(df[column].iloc[row]), "rows": len(df)}))
"##;

/// Every CSV kind: (name, path) after running the commands that write them on the tiny case.
fn write_every_kind(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let p = |n: &str| dir.join(n);
    let s = |p: &PathBuf| p.to_str().unwrap().to_string();
    let (h5, run_csv) = (p("run.h5"), p("run.csv"));
    run(&[
        "simulate",
        "--config",
        TINY,
        "--model",
        "hertz",
        "--revolutions",
        "2",
        "--out",
        &s(&h5),
        "--csv",
        &s(&run_csv),
    ]);
    let (spec, order) = (p("spectrum.csv"), p("order.csv"));
    run(&["spectrum", &s(&h5), "--out", &s(&spec)]);
    run(&["spectrum", &s(&h5), "--order", "--out", &s(&order)]);
    let sweep = p("sweep.csv");
    let sweep_args = [
        "sweep", "--config", TINY, "--models", "hertz", "--cracks", "0,0.7",
    ];
    run(&[&sweep_args[..], &["--out", &s(&sweep)]].concat());
    let mut shards = Vec::new();
    for i in 1..=2 {
        let sh = p(&format!("shard{i}.csv"));
        run(&[
            &sweep_args[..],
            &["--shard", &format!("{i}/2"), "--out", &s(&sh)],
        ]
        .concat());
        shards.push(s(&sh));
    }
    let merged = p("merged.csv");
    let mut merge = vec!["sweep", "--out"];
    let m = s(&merged);
    merge.push(&m);
    merge.push("--merge");
    merge.extend(shards.iter().map(String::as_str));
    run(&merge);
    let (stiff, ehl, dry) = (p("stiffness.csv"), p("ehl.csv"), p("dry.csv"));
    run(&["stiffness", "--config", TINY, "--out", &s(&stiff)]);
    run(&["ehl", "--config", TINY, "--out", &s(&ehl)]);
    run(&["ehl", "--config", TINY, "--dry", "--out", &s(&dry)]);
    let ds_spec = p("spec.toml");
    std::fs::write(
        &ds_spec,
        format!(
            "config = {TINY:?}\n[grid]\nmodels = [\"hertz\"]\ncracks = [0.0, 0.7]\nrepeats = 2\n\
             [output]\nsample_rate_hz = 20000.0\n"
        ),
    )
    .unwrap();
    run(&["dataset", "--spec", &s(&ds_spec), "--out", &s(&p("ds"))]);
    vec![
        ("run", run_csv),
        ("spectrum", spec),
        ("order spectrum", order),
        ("sweep", sweep),
        ("merged sweep", merged),
        ("stiffness", stiff),
        ("ehl", ehl),
        ("dry", dry),
        ("dataset index", p("ds/index.csv")),
    ]
}

fn header_of(path: &Path) -> Vec<(String, String)> {
    parse_csv_header(&std::fs::read_to_string(path).unwrap())
}

#[test]
fn every_csv_starts_with_the_same_provenance_keys_and_pandas_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let files = write_every_kind(dir.path());
    let tiny_hash =
        tribogear::config::Config::from_toml_str(&std::fs::read_to_string(TINY).unwrap(), "tiny")
            .unwrap()
            .hash_hex();
    for (kind, path) in &files {
        let h = header_of(path);
        let keys: Vec<&str> = h.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, CSV_KEYS, "{kind}: header keys");
        let get = |k: &str| &h.iter().find(|(key, _)| key == k).unwrap().1;
        assert!(get("format").starts_with("tribogear "), "{kind}");
        assert_eq!(
            get("program"),
            &format!("tribogear {}", tribogear::provenance::VERSION)
        );
        assert_eq!(
            get("git_commit"),
            tribogear::provenance::GIT_COMMIT,
            "{kind}"
        );
        assert!(
            get("command").contains("tribogear"),
            "{kind}: {}",
            get("command")
        );
        // the header's configuration is the run's: it parses back to the hash it states
        let cfg = tribogear::config::Config::from_toml_str(get("config_toml"), kind).unwrap();
        assert_eq!(&cfg.hash_hex(), get("config_hash"), "{kind}");
        // (the run and its spectra ran a changed model and length, a config of their own)
        if [
            "sweep",
            "merged sweep",
            "stiffness",
            "ehl",
            "dry",
            "dataset index",
        ]
        .contains(kind)
        {
            assert_eq!(get("config_hash"), &tiny_hash, "{kind}: the tiny config");
        }
        // the units line names every column of the header row, in order
        let text = std::fs::read_to_string(path).unwrap();
        let columns = text.lines().find(|l| !l.starts_with('#')).unwrap();
        let named: Vec<&str> = get("units")
            .split(", ")
            .map(|u| u.split(" [").next().unwrap())
            .collect();
        assert_eq!(named.join(","), columns, "{kind}: units line");
    }
    // the merged table keeps the shards' provenance, with the command that merged them
    let merged = header_of(&files[4].1);
    assert!(merged
        .iter()
        .any(|(k, v)| k == "command" && v.contains("--merge")));
    let (sweep, merged) = (header_of(&files[3].1), merged);
    assert_eq!(sweep[4], merged[4], "config_hash kept from the shards");

    if !modules_available("csv_provenance", "pandas") {
        return;
    }
    // pandas with the one documented argument: the program's columns and a value the
    // program printed elsewhere (its own JSON or the HDF5 file)
    let read = |path: &Path, column: &str, row: usize| -> serde_json::Value {
        let out = Command::new(python())
            .args(["-c", READ, path.to_str().unwrap(), column, &row.to_string()])
            .output()
            .expect("run python");
        assert!(
            out.status.success(),
            "pandas on {}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let cols = |v: &serde_json::Value| -> Vec<String> {
        v["columns"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap().to_string())
            .collect()
    };
    let h5 = tribogear::io::h5::H5Reader::open(&dir.path().join("run.h5")).unwrap();
    let (dte, _) = h5.dataset_f64("dte").unwrap();
    let v = read(&files[0].1, "dte_m", 7);
    // the record's 21 series, then 6 velocities, 6 accelerations, 4 housing accelerations
    // and 4 bearing forces
    assert_eq!(cols(&v).len(), 41);
    assert_eq!(cols(&v)[0], "t_s");
    let (acc, _) = h5.dataset_f64("housing_acc_p_z").unwrap();
    let a = read(&files[0].1, "housing_acc_p_z_m_per_s2", 7);
    assert!((a["value"].as_f64().unwrap() - acc[7]).abs() <= 1e-8 * acc[7].abs());
    let (fb, _) = h5.dataset_f64("bearing_force_g_x").unwrap();
    let b = read(&files[0].1, "bearing_force_g_x_n", 7);
    assert!((b["value"].as_f64().unwrap() - fb[7]).abs() <= 1e-8 * fb[7].abs());
    assert_eq!(v["rows"].as_u64().unwrap() as usize, dte.len());
    assert!((v["value"].as_f64().unwrap() - dte[7]).abs() <= 1e-8 * dte[7].abs());

    for (i, axis) in [(1, "freq_hz"), (2, "order")] {
        let v = read(&files[i].1, "amplitude_m", 1);
        assert_eq!(cols(&v), [axis, "amplitude_m"], "{}", files[i].0);
        assert!(v["value"].as_f64().unwrap() > 0.0);
    }
    let sweep: serde_json::Value = serde_json::from_slice(&run(&[
        "sweep", "--config", TINY, "--models", "hertz", "--cracks", "0,0.7", "--json",
    ]))
    .unwrap();
    for i in [3, 4] {
        let v = read(&files[i].1, "dte_rms_m", 1);
        assert_eq!(
            cols(&v)[..5],
            ["case", "model", "crack", "speed_rpm", "dte_rms_m"]
        );
        let want = sweep["rows"][1]["dte_rms_m"].as_f64().unwrap();
        // 13 significant digits in the table
        assert!(
            (v["value"].as_f64().unwrap() - want).abs() <= 1e-12 * want,
            "{}",
            files[i].0
        );
    }
    let stiff: serde_json::Value =
        serde_json::from_slice(&run(&["stiffness", "--config", TINY, "--json"])).unwrap();
    let v = read(&files[5].1, "k_mesh_hertz_n_per_m", 0);
    assert_eq!(cols(&v).len(), 9);
    let (lo, hi) = (
        stiff["cracked"]["min_n_per_m"].as_f64().unwrap(),
        stiff["cracked"]["max_n_per_m"].as_f64().unwrap(),
    );
    let k = v["value"].as_f64().unwrap();
    assert!(lo <= k && k <= hi, "{lo} <= {k} <= {hi}");
    let ehl: serde_json::Value =
        serde_json::from_slice(&run(&["ehl", "--config", TINY, "--json"])).unwrap();
    let v = read(&files[6].1, "p_pa", 0);
    assert_eq!(cols(&v), ["x_m", "p_pa", "h_m", "viscosity_pa_s"]);
    assert_eq!(v["rows"].as_u64(), ehl["nodes"].as_u64());
    let v = read(&files[7].1, "gap_m", 0);
    assert_eq!(cols(&v), ["x_m", "p_pa", "gap_m"]);
    // the dataset index: its columns, and run 3's start time is its file's first sample
    let v = read(&files[8].1, "t_start_s", 3);
    let names: Vec<&str> = tribogear::dataset::index::COLUMNS
        .iter()
        .map(|c| c.0)
        .collect();
    assert_eq!(cols(&v), names);
    assert_eq!(v["rows"], 4);
    let run3 =
        tribogear::io::h5::H5Reader::open(&dir.path().join("ds/runs/run-000003.h5")).unwrap();
    assert_eq!(
        v["value"].as_f64().unwrap(),
        run3.dataset_f64("time").unwrap().0[0]
    );
}
