//! `simulate --sample-rate` and `--noise-snr-db` end to end (src/cli/simulate.rs, src/output.rs,
//! src/analysis/resample.rs): the `daq/` group holds the channels on the grid k / fs, the
//! noiseless DAQ displacement follows the full-rate record (a band-limited resampling of a
//! signal the step oversamples), the noise has the requested SNR, the seed reproduces it, and
//! bad values are refused naming the option.

use crate::common;

use assert_cmd::Command;
use tribogear::io::h5::H5Reader;

fn simulate(dir: &std::path::Path, name: &str, extra: &[&str]) -> H5Reader {
    let out = dir.join(name);
    let mut args = vec![
        "simulate",
        "--config",
        common::TINY,
        "--model",
        "hertz",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    common::run(&args);
    H5Reader::open(&out).unwrap()
}

/// Linear interpolation of (t, x) at `at`.
fn interp(t: &[f64], x: &[f64], at: f64) -> f64 {
    let i = t.partition_point(|&v| v <= at).clamp(1, t.len() - 1);
    let w = (at - t[i - 1]) / (t[i] - t[i - 1]);
    x[i - 1] + w * (x[i] - x[i - 1])
}

#[test]
fn daq_group_resamples_and_adds_seeded_noise_at_the_snr() {
    let dir = tempfile::tempdir().unwrap();
    let fs = 20_000.0;
    let clean = simulate(dir.path(), "clean.h5", &["--sample-rate", "20000"]);
    let (t, _) = clean.dataset_f64("daq/time").unwrap();
    assert!(t.len() > 100);
    for w in t.windows(2) {
        assert!(((w[1] - w[0]) * fs - 1.0).abs() < 1e-9, "grid k / fs");
    }
    assert!((t[0] * fs - (t[0] * fs).round()).abs() < 1e-6, "on k / fs");
    assert_eq!(clean.attr_f64("daq", "sample_rate_hz").unwrap(), fs);
    // the DAQ's z_p against the full-rate record: the step rate (215 kHz) oversamples it, so
    // the band-limited resampling differs from the record by what lies above 0.4 fs
    let (tr, _) = clean.dataset_f64("t").unwrap();
    let (zr, _) = clean.dataset_f64("z_p").unwrap();
    let (zd, _) = clean.dataset_f64("daq/z_p").unwrap();
    let range = zr.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
        - zr.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    let mean_gap = t
        .iter()
        .zip(&zd)
        .map(|(&at, &z)| (z - interp(&tr, &zr, at)).abs())
        .sum::<f64>()
        / t.len() as f64;
    eprintln!(
        "daq z_p vs record: mean gap {:.2e} of the range",
        mean_gap / range
    );
    assert!(mean_gap < 0.05 * range, "{mean_gap:e} of {range:e}");

    let noisy = |name: &str, seed: &str| {
        let r = simulate(
            dir.path(),
            name,
            &[
                "--sample-rate",
                "20000",
                "--noise-snr-db",
                "20",
                "--noise-seed",
                seed,
            ],
        );
        r.dataset_f64("daq/z_p").unwrap().0
    };
    let (a, b, c) = (noisy("a.h5", "7"), noisy("b.h5", "7"), noisy("c.h5", "8"));
    assert_eq!(a, b, "the same seed gives the same file");
    assert_ne!(a, c, "another seed other noise");
    let var = |x: &[f64]| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64
    };
    let noise: Vec<f64> = a.iter().zip(&zd).map(|(n, s)| n - s).collect();
    let snr_db = 10.0 * (var(&zd) / var(&noise)).log10();
    eprintln!(
        "measured SNR {snr_db:.2} dB for 20 dB over {} samples",
        zd.len()
    );
    // the variance of a noise estimate over n samples has a relative spread sqrt(2 / n)
    let tol_db = 10.0 * (1.0 + 4.0 * (2.0 / zd.len() as f64).sqrt()).log10();
    assert!(
        (snr_db - 20.0).abs() < tol_db,
        "{snr_db} dB (tolerance {tol_db} dB)"
    );
}

#[test]
fn bad_daq_values_are_refused_naming_the_option() {
    for (args, want) in [
        (vec!["--sample-rate", "0"], "--sample-rate"),
        (vec!["--sample-rate", "1e9"], "--sample-rate"),
        (
            vec!["--sample-rate", "20000", "--noise-snr-db", "nan"],
            "--noise-snr-db",
        ),
    ] {
        let mut all = vec!["simulate", "--config", common::TINY, "--model", "hertz"];
        all.extend_from_slice(&args);
        let out = Command::cargo_bin("tribogear")
            .unwrap()
            .args(&all)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} accepted");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}
