//! The real binary on the tiny configuration: an interrupted map build resumes, info and
//! verify report, simulate writes its outputs and JSON, and the models are ordered as in the
//! paper (TDC's film lowers the DTE against DDC).

use crate::common;
use assert_cmd::Command;
use common::{run, TINY};
use std::path::Path;
use tribogear::maps::store::ContactMap;

fn tribogear() -> Command {
    Command::cargo_bin("tribogear").unwrap()
}

fn ok_json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&run(args)).unwrap()
}

#[test]
fn interrupted_build_resumes_and_equals_a_single_build() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.h5");
    let ckpt = dir.path().join("a.h5.ckpt");
    run(&[
        "maps",
        "build",
        "--config",
        TINY,
        "--stop-after",
        "12",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert!(
        ckpt.exists() && !a.exists(),
        "stopped build keeps only the checkpoint"
    );
    let partial = ContactMap::read(&ckpt).unwrap();
    assert_eq!(partial.done.iter().filter(|d| **d == 1).count(), 12);
    let out = tribogear()
        .args(["maps", "build", "--config", TINY, "--out"])
        .arg(&a)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("resuming"));
    assert!(a.exists() && !ckpt.exists());
    let b = dir.path().join("b.h5");
    assert!(tribogear()
        .args(["maps", "build", "--config", TINY, "--threads", "1", "--out"])
        .arg(&b)
        .output()
        .unwrap()
        .status
        .success());
    let (ma, mb) = (ContactMap::read(&a).unwrap(), ContactMap::read(&b).unwrap());
    assert_eq!(ma.tdc, mb.tdc);
    assert_eq!(ma.ddc, mb.ddc);
    // info and verify
    let info = ok_json(&["maps", "info", a.to_str().unwrap(), "--json"]);
    assert_eq!(info["points"], info["done"]);
    assert!(info["datasets"]
        .as_array()
        .unwrap()
        .iter()
        .any(|d| d == "tdc/k_c"));
    let v = ok_json(&[
        "maps",
        "verify",
        "--config",
        TINY,
        "--maps",
        a.to_str().unwrap(),
        "--samples",
        "6",
        "--json",
    ]);
    assert!(v["samples"].as_u64().unwrap() >= 6);
    for q in ["h0", "k_c", "h_c", "mu"] {
        assert!(
            v["quantities"][q]["max_rel_err"]
                .as_f64()
                .unwrap()
                .is_finite(),
            "{q}"
        );
        assert!(
            v["quantities"][q]["rms_rel_err"].as_f64().unwrap()
                <= v["quantities"][q]["max_rel_err"].as_f64().unwrap()
        );
        // where the largest error is: a (speed, load, position) inside the map's axes
        let at: Vec<f64> = v["quantities"][q]["worst_at"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let axis = |k: &str| -> (f64, f64) {
            let a = info["axes"][k].as_array().unwrap();
            (a[0].as_f64().unwrap(), a[a.len() - 1].as_f64().unwrap())
        };
        let inside = |x: f64, (lo, hi): (f64, f64)| lo <= x && x <= hi;
        assert!(
            inside(at[0], axis("speed_rpm"))
                && inside(at[1], axis("load_n"))
                && inside(at[2], axis("position_m")),
            "{q}: worst_at {at:?}"
        );
    }
    simulate_checks(&a, dir.path());
}

fn simulate_checks(map: &Path, dir: &Path) {
    let m = map.to_str().unwrap();
    let h5 = dir.join("run.h5");
    let csv = dir.join("run.csv");
    let tdc = ok_json(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        m,
        "--json",
        "--out",
        h5.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    for k in [
        "model",
        "crack",
        "speed_rpm",
        "steps",
        "dt_s",
        "duration_s",
        "wall_s",
        "steps_per_s",
    ] {
        assert!(!tdc[k].is_null(), "missing {k}");
    }
    for sig in ["dte", "z_p", "x_p"] {
        for k in ["rms_m", "kurtosis", "peak_to_peak_m", "mean_m"] {
            assert!(tdc[sig][k].as_f64().unwrap().is_finite(), "{sig}.{k}");
        }
    }
    assert_eq!(tdc["model"], "tdc");
    let steps = tdc["steps"].as_u64().unwrap() as usize;
    // the HDF5 output holds exactly the recorded window, and the JSON indicators are eqs. 3-4
    // on exactly those samples
    let r = tribogear::io::h5::H5Reader::open(&h5).unwrap();
    let (dte, shape) = r.dataset_f64("dte").unwrap();
    assert_eq!(shape, vec![steps]);
    let ind = tribogear::analysis::indicators::Indicators::of(&dte);
    assert!((ind.rms - tdc["dte"]["rms_m"].as_f64().unwrap()).abs() <= 1e-12 * ind.rms);
    assert_eq!(r.dataset_f64("tooth_force").unwrap().1, vec![steps, 2]);
    assert_eq!(r.units("h_c").unwrap(), "m");
    assert!(r
        .attr_str("/", "config_toml")
        .unwrap()
        .contains("[lubricant]"));
    assert_eq!(
        std::fs::read_to_string(&csv)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .count(),
        steps + 1
    );
    // DDC on the same map: eq. 2 sign check, the film lowers the mean DTE (paper section 4,
    // figure 6's downward shift; a check of eq. 2's sign, not of a finding)
    let ddc = ok_json(&[
        "simulate", "--config", TINY, "--maps", m, "--json", "--model", "ddc",
    ]);
    let (t, d) = (
        tdc["dte"]["mean_m"].as_f64().unwrap(),
        ddc["dte"]["mean_m"].as_f64().unwrap(),
    );
    assert!(t < d, "TDC mean DTE {t} not below DDC {d}");
    // a mismatched config is refused with the differing key named
    let other = dir.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(TINY)
            .unwrap()
            .replace("viscosity_pa_s = 0.1135", "viscosity_pa_s = 0.2"),
    )
    .unwrap();
    let out = tribogear()
        .args(["simulate", "--config", other.to_str().unwrap(), "--maps", m])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("lubricant.viscosity_pa_s"));
}
