//! `tribogear dataset` end to end (src/dataset/, src/cli/dataset.rs) on the tiny
//! configuration: each run's channels are the simulation's DAQ signal (the same numbers as
//! `simulate --sample-rate` of that case, read from both files), consecutive windows tile
//! the record, the noise has the requested SNR and differs per seed and window, the index
//! lists every run of the grid with its labels, a killed run resumes to the same files and
//! index, shards merge to the single-machine dataset, and bad specs are refused naming the
//! key before anything runs.

use crate::common;

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use tribogear::dataset::{read_index, IndexRow};
use tribogear::io::h5::H5Reader;

/// The tiny map, built once for this file.
fn tiny_map() -> &'static str {
    static M: OnceLock<(tempfile::TempDir, String)> = OnceLock::new();
    &M.get_or_init(|| {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("tiny.h5").to_str().unwrap().to_string();
        common::run(&["maps", "build", "--config", common::TINY, "--out", &p]);
        (d, p)
    })
    .1
}

/// A spec file in `dir` on the tiny configuration and map with `body` (its [grid] etc.).
fn spec(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    let text = format!(
        "config = {:?}\nmaps = {:?}\n{body}",
        common::TINY,
        tiny_map()
    );
    std::fs::write(&p, text).unwrap();
    p
}

fn dataset(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["dataset"];
    a.extend_from_slice(args);
    a.push("--json");
    serde_json::from_slice(&common::run(&a)).unwrap()
}

/// Run `tribogear` with `args`, assert failure, return stderr.
fn refused(args: &[&str]) -> String {
    let o = Command::cargo_bin("tribogear")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{args:?} accepted");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn index(dir: &Path) -> Vec<IndexRow> {
    let p = dir.join("index.csv");
    read_index(&std::fs::read_to_string(&p).unwrap(), &p).unwrap()
}

fn column(r: &H5Reader, name: &str) -> Vec<f64> {
    r.dataset_f64(name).unwrap().0
}

/// Power about the mean.
fn power(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64
}

const CLEAN: &str = r#"
[grid]
models = ["ddc"]
cracks = [0.7]
torques_n_m = [400.0]
repeats = 3
[window]
revolutions = 0.75
[output]
sample_rate_hz = 20000.0
channels = ["dte", "z_p", "housing_acc_p_z", "mesh_force"]
"#;

/// A run's channels are `simulate --sample-rate`'s DAQ channels of the same case at the
/// same times, bit for bit (the prefix of a longer simulation is the same simulation), and
/// the windows of one simulation tile its DAQ record end to end.
#[test]
fn windows_are_the_simulations_daq_record() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(dir.path(), "clean.toml", CLEAN);
    let out = dir.path().join("clean");
    let rep = dataset(&[
        "--spec",
        s.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(rep["runs_written"], 3);
    let rows = index(&out);
    assert_eq!(rows.len(), 3);
    let fs = 20_000.0;
    // 0.75 rev at 2400 rpm = 18.75 ms = 375 samples at 20 kHz
    for (r, row) in rows.iter().enumerate() {
        assert_eq!((row.run, row.repeat, row.simulation), (r, r, 0));
        assert_eq!(row.samples, 375);
        assert_eq!(row.sample_rate_hz, fs);
        assert_eq!((row.torque_min_n_m, row.torque_max_n_m), (400.0, 400.0));
        assert_eq!(row.noise_seed, None);
    }
    // a longer simulate run of the same case: its DAQ samples at the dataset's times
    let long = dir.path().join("long.h5");
    common::run(&[
        "simulate",
        "--config",
        common::TINY,
        "--maps",
        tiny_map(),
        "--model",
        "ddc",
        "--crack",
        "0.7",
        "--torque",
        "400",
        "--revolutions",
        "3",
        "--sample-rate",
        "20000",
        "--out",
        long.to_str().unwrap(),
    ]);
    let long = H5Reader::open(&long).unwrap();
    let t_long = column(&long, "daq/time");
    let mut previous_end: Option<f64> = None;
    for row in &rows {
        let f = H5Reader::open(&out.join(&row.file)).unwrap();
        let t = column(&f, "time");
        assert_eq!(t.len(), row.samples);
        assert_eq!(t[0], row.t_start_s);
        if let Some(end) = previous_end {
            // the next window starts one DAQ period after the last sample of the previous
            assert!(
                ((t[0] - end) * fs - 1.0).abs() < 1e-6,
                "windows tile the record"
            );
        }
        previous_end = Some(*t.last().unwrap());
        let k0 = t_long
            .iter()
            .position(|&x| (x - t[0]).abs() < 0.5 / fs)
            .expect("same grid");
        for name in ["dte", "z_p", "housing_acc_p_z", "mesh_force"] {
            let a = column(&f, name);
            let b = &column(&long, &format!("daq/{name}"))[k0..k0 + a.len()];
            assert_eq!(a, b, "{name} of run {} is simulate's DAQ {name}", row.run);
            assert_eq!(
                f.units(name).unwrap(),
                long.units(&format!("daq/{name}")).unwrap()
            );
        }
        assert_eq!(f.attr_str("/", "model").unwrap(), "ddc");
        assert_eq!(f.attr_f64("/", "crack").unwrap(), 0.7);
        assert_eq!(f.attr_f64("/", "torque_n_m").unwrap(), 400.0);
    }
}

/// Noise at the spec's SNR on the measured channels (the noisy run less the clean one, over
/// the clean one's power about its mean), none on references, another seed or window
/// another draw, the same seed the same numbers.
#[test]
fn noise_has_the_snr_and_differs_per_seed_and_window() {
    let dir = tempfile::tempdir().unwrap();
    let body = |noise: &str| {
        format!(
            "[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\nrepeats = 2\n{noise}\n[window]\nrevolutions = 4\n[output]\nsample_rate_hz = 20000.0\nchannels = [\"dte\", \"housing_acc_p_z\", \"mesh_force\"]\n{}",
            if noise.is_empty() { "" } else { "noise_snr_db = 20.0\n" }
        )
    };
    let clean = spec(dir.path(), "clean.toml", &body(""));
    let noisy = spec(dir.path(), "noisy.toml", &body("noise_seeds = [5, 6]"));
    let (c, n) = (dir.path().join("c"), dir.path().join("n"));
    dataset(&[
        "--spec",
        clean.to_str().unwrap(),
        "--out",
        c.to_str().unwrap(),
    ]);
    dataset(&[
        "--spec",
        noisy.to_str().unwrap(),
        "--out",
        n.to_str().unwrap(),
    ]);
    let (ci, ni) = (index(&c), index(&n));
    assert_eq!((ci.len(), ni.len()), (2, 4));
    // run = repeat * seeds + seed
    assert_eq!(
        ni.iter()
            .map(|r| (r.repeat, r.noise_seed))
            .collect::<Vec<_>>(),
        [(0, Some(5)), (0, Some(6)), (1, Some(5)), (1, Some(6))]
    );
    let open = |d: &Path, row: &IndexRow| H5Reader::open(&d.join(&row.file)).unwrap();
    let noise = |row: &IndexRow, name: &str| {
        let x = column(&open(&n, row), name);
        let y = column(&open(&c, &ci[row.repeat]), name);
        x.iter().zip(&y).map(|(a, b)| a - b).collect::<Vec<f64>>()
    };
    for row in &ni {
        let f = open(&n, row);
        for name in ["dte", "housing_acc_p_z"] {
            let e = noise(row, name);
            let clean_p = power(&column(&open(&c, &ci[row.repeat]), name));
            let snr = 10.0 * (clean_p / power(&e)).log10();
            // 1600 samples: the power estimate's relative spread is sqrt(2/1600) = 3.5 %, 0.15 dB
            eprintln!("run {} {name}: SNR {snr:.3} dB", row.run);
            assert!(
                (snr - 20.0).abs() < 0.6,
                "run {} {name}: SNR {snr} dB",
                row.run
            );
            let sigma = f.attr_f64(name, "noise_std").unwrap();
            assert!(
                (sigma * sigma / (clean_p / 100.0) - 1.0).abs() < 1e-9,
                "noise_std"
            );
        }
        assert!(
            noise(row, "mesh_force").iter().all(|v| *v == 0.0),
            "references stay clean"
        );
    }
    // the draws: seeds and windows independent (correlation of the noise ~ 1/sqrt(1600))
    let corr = |a: &[f64], b: &[f64]| {
        let d = (power(a) * power(b)).sqrt();
        a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() / a.len() as f64 / d
    };
    let e = |i: usize| noise(&ni[i], "dte");
    assert!(
        corr(&e(0), &e(1)).abs() < 0.15,
        "seeds 5 and 6 draw differently"
    );
    assert!(
        corr(&e(0), &e(2)).abs() < 0.15,
        "windows 0 and 1 of seed 5 draw differently"
    );
    // the same seed again: the same file, byte for byte
    let again = dir.path().join("again");
    dataset(&[
        "--spec",
        noisy.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    for row in &ni {
        assert_eq!(
            std::fs::read(n.join(&row.file)).unwrap(),
            std::fs::read(again.join(&row.file)).unwrap()
        );
    }
}

const GRID: &str = r#"
[grid]
models = ["ddc", "hertz"]
cracks = [0.0, 0.7]
torques_n_m = [300.0, 500.0]
noise_seeds = [1, 2]
repeats = 2
[window]
revolutions = 1.0
[output]
sample_rate_hz = 20000.0
noise_snr_db = 30.0
"#;

fn files_of(dir: &Path, rows: &[IndexRow]) -> Vec<Vec<u8>> {
    rows.iter()
        .map(|r| std::fs::read(dir.join(&r.file)).unwrap())
        .collect()
}

/// The index lists every run of the grid once in grid order with its labels; a run killed
/// mid-way (SIGKILL) and started again keeps what it wrote and ends with the same index and
/// the same files, byte for byte, as a run never interrupted; shards into one folder merged
/// give that index and those files too.
#[test]
fn index_resume_after_kill_and_shard_merge() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(dir.path(), "grid.toml", GRID);
    let s = s.to_str().unwrap();
    let whole = dir.path().join("whole");
    dataset(&[
        "--spec",
        s,
        "--out",
        whole.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    let rows = index(&whole);
    assert_eq!(rows.len(), 2 * 2 * 2 * 2 * 2);
    for (i, r) in rows.iter().enumerate() {
        // run = ((simulation * repeats) + repeat) * seeds + seed
        assert_eq!(r.run, i);
        assert_eq!(r.simulation, i / 4);
        assert_eq!(r.repeat, (i / 2) % 2);
        assert_eq!(r.noise_seed, Some([1, 2][i % 2]));
        // simulation = (model * cracks + crack) * torques + torque
        let sim = r.simulation;
        assert_eq!(r.model.name(), ["ddc", "hertz"][sim / 4]);
        assert_eq!(r.crack, [0.0, 0.7][(sim / 2) % 2]);
        assert_eq!(r.torque_min_n_m, [300.0, 500.0][sim % 2]);
        assert_eq!(r.file, format!("runs/run-{i:06}.h5"));
        assert!(whole.join(&r.file).is_file());
    }
    let reference = files_of(&whole, &rows);
    // the manifest lists every DAQ channel (the default), as the memory budget counts them
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(
        manifest["channels"].as_array().unwrap().len(),
        tribogear::output::DAQ_CHANNELS
    );
    assert_eq!(manifest["runs"], 32);

    // killed mid-way, then resumed
    let killed = dir.path().join("killed");
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("tribogear"))
        .args([
            "dataset",
            "--spec",
            s,
            "--out",
            killed.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let runs = killed.join("runs");
    let count = || {
        std::fs::read_dir(&runs)
            .map(|d| {
                d.filter(|e| {
                    e.as_ref()
                        .unwrap()
                        .path()
                        .extension()
                        .is_some_and(|x| x == "h5")
                })
                .count()
            })
            .unwrap_or(0)
    };
    let t0 = std::time::Instant::now();
    while count() < 4 && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = count();
    eprintln!("killed after {kept} of {} run files", rows.len());
    assert!(
        (4..rows.len()).contains(&kept),
        "killed mid-way: {kept} files"
    );
    assert!(
        !killed.join("index.csv").exists(),
        "no index from a killed run"
    );
    let before: Vec<(PathBuf, std::time::SystemTime)> = std::fs::read_dir(&runs)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "h5"))
        .map(|p| {
            (
                p.clone(),
                std::fs::metadata(&p).unwrap().modified().unwrap(),
            )
        })
        .collect();
    let rep = dataset(&["--spec", s, "--out", killed.to_str().unwrap()]);
    assert_eq!(rep["runs_kept"].as_u64().unwrap() as usize, kept, "{rep}");
    assert_eq!(
        rep["runs_written"].as_u64().unwrap() as usize,
        rows.len() - kept
    );
    for (p, t) in &before {
        assert_eq!(
            std::fs::metadata(p).unwrap().modified().unwrap(),
            *t,
            "{} redone",
            p.display()
        );
    }
    assert_eq!(index(&killed), rows);
    assert_eq!(files_of(&killed, &rows), reference);
    // SIGINT: the simulations running finish, exit 130 naming how to resume, no index
    let stopped = dir.path().join("stopped");
    let child = std::process::Command::new(assert_cmd::cargo::cargo_bin("tribogear"))
        .args([
            "dataset",
            "--spec",
            s,
            "--out",
            stopped.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let n = || {
        std::fs::read_dir(stopped.join("runs"))
            .map(|d| d.count())
            .unwrap_or(0)
    };
    while n() < 4 && t0.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let pid = child.id().to_string();
    assert!(std::process::Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted") && err.contains("resume"),
        "{err}"
    );
    assert!(!stopped.join("index.csv").exists());
    assert!(n() % 4 == 0, "whole simulations written: {}", n());
    dataset(&["--spec", s, "--out", stopped.to_str().unwrap()]);
    assert_eq!(index(&stopped), rows);
    // a third call redoes nothing
    let rep = dataset(&["--spec", s, "--out", killed.to_str().unwrap()]);
    assert_eq!(rep["runs_written"], 0);

    // three shards into one folder, merged
    let sharded = dir.path().join("sharded");
    let o = sharded.to_str().unwrap();
    for i in 1..=3 {
        dataset(&["--spec", s, "--out", o, "--shard", &format!("{i}/3")]);
        if i == 2 {
            let err = refused(&["dataset", "merge", o]);
            assert!(err.contains("shards 3 of 3"), "{err}");
        }
    }
    assert!(!sharded.join("index.csv").exists());
    common::run(&["dataset", "merge", o]);
    assert_eq!(index(&sharded), rows);
    assert_eq!(files_of(&sharded, &rows), reference);
}

/// Bad specs and options are refused before anything runs, naming the key, the value and
/// the valid range; a folder of another dataset is not written into.
#[test]
fn bad_specs_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 7] = [
        ("[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\nspeed = 3\n", "unknown", &["speed"]),
        ("[grid]\nmodels = [\"ddc\"]\ncracks = [1.5]\n", "grid.cracks[0] = 1.5", &["[0, 1]"]),
        ("[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\nrepeats = 0\n", "grid.repeats = 0", &["[1, 100000]"]),
        ("[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\nnoise_seeds = [1]\n", "grid.noise_seeds", &["output.noise_snr_db"]),
        (
            "[grid]\nmodels = [\"tdc\"]\ncracks = [0.7]\nspeeds_rpm = [1800.0]\n",
            "pinion speed (rpm)",
            &["1800", "2400"],
        ),
        (
            "[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\n[output]\nchannels = [\"dte\", \"accel\"]\n",
            "output.channels[1] = \"accel\"",
            &["housing_acc_p_z"],
        ),
        (
            "[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\n[output]\nsample_rate_hz = 500000.0\n",
            "sample_rate_hz = 500000",
            &["step rate"],
        ),
    ];
    for (i, (body, key, more)) in cases.iter().enumerate() {
        let s = spec(dir.path(), &format!("bad{i}.toml"), body);
        let out = dir.path().join(format!("out{i}"));
        let err = refused(&[
            "dataset",
            "--spec",
            s.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(err.contains(key), "case {i}: {err}");
        for m in *more {
            assert!(err.contains(m), "case {i}: {m} not in {err}");
        }
        assert!(!out.join("runs").exists(), "case {i}: nothing runs");
    }
    // bad options, a missing spec
    let ok = spec(dir.path(), "ok.toml", CLEAN);
    let o = ok.to_str().unwrap();
    for (args, want) in [
        (vec!["dataset"], "--spec FILE is needed"),
        (
            vec!["dataset", "--spec", o, "--shard", "0/3"],
            "--shard 0/3",
        ),
        (
            vec!["dataset", "--spec", o, "--shard", "4/3"],
            "--shard 4/3",
        ),
        (
            vec!["dataset", "--spec", o, "--threads", "0"],
            "--threads 0",
        ),
        (
            vec!["dataset", "--spec", "/nonexistent/spec.toml"],
            "reading /nonexistent/spec.toml",
        ),
        (
            vec!["dataset", "merge", "/nonexistent/dir"],
            "manifest.json",
        ),
    ] {
        let err = refused(&args);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // more than the memory budget: refused before anything runs
    let out = dir.path().join("budget");
    let err = refused(&[
        "--memory-budget-gib",
        "0.0001",
        "dataset",
        "--spec",
        ok.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        err.contains("memory budget") && err.contains("--threads"),
        "{err}"
    );
    assert!(!out.exists());
    // a folder that holds another dataset
    let a = spec(dir.path(), "a.toml", CLEAN);
    let b = spec(
        dir.path(),
        "b.toml",
        &CLEAN.replace("repeats = 3", "repeats = 2"),
    );
    let out = dir.path().join("shared");
    dataset(&[
        "--spec",
        a.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = refused(&[
        "dataset",
        "--spec",
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("holds another dataset"), "{err}");
}
