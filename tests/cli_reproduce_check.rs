//! `tribogear reproduce` and `tribogear check` end to end on the tiny configuration: the
//! folder holds the report, the data and every figure; the check's JSON and HDF5 carry what
//! the issue names.

use crate::common;
use common::{run, TINY};

fn png_ok(p: &std::path::Path) {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert!(
        b.len() > 2000 && b.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}",
        p.display()
    );
}

#[test]
fn reproduce_writes_report_data_and_figures_and_check_reports_its_diff() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("m.h5");
    let m = map.to_str().unwrap();
    run(&["maps", "build", "--config", TINY, "--out", m]);

    // check: JSON keys of the issue, HDF5 with both windows
    let h5 = dir.path().join("check.h5");
    let v: serde_json::Value = serde_json::from_slice(&run(&[
        "check",
        "--config",
        TINY,
        "--maps",
        m,
        "--cycles",
        "1",
        "--json",
        "--out",
        h5.to_str().unwrap(),
    ]))
    .unwrap();
    for k in [
        "dte_rms_rel",
        "dte_kurtosis_rel",
        "dte_peak_to_peak_rel",
        "dte_max_abs_over_p2p",
        "h_c_max_rel",
        "mu_max_rel",
    ] {
        assert!(v["diff"][k].as_f64().unwrap().is_finite(), "diff.{k}");
    }
    for side in ["surrogate", "coupled"] {
        for k in ["wall_s", "steps"] {
            assert!(v[side][k].as_f64().unwrap() > 0.0, "{side}.{k}");
        }
        for sig in ["dte", "z_p", "x_p"] {
            for k in ["rms_m", "kurtosis", "peak_to_peak_m", "mean_m"] {
                assert!(
                    v[side][sig][k].as_f64().unwrap().is_finite(),
                    "{side}.{sig}.{k}"
                );
            }
        }
    }
    assert!(v["speedup"].as_f64().unwrap() > 1000.0, "{}", v["speedup"]);
    let r = tribogear::io::h5::H5Reader::open(&h5).unwrap();
    let n = v["coupled"]["steps"].as_u64().unwrap() as usize;
    for g in ["surrogate", "coupled"] {
        for d in ["t", "dte", "z_p", "x_p", "mesh_force"] {
            assert_eq!(r.shape(&format!("{g}/{d}")).unwrap(), vec![n], "{g}/{d}");
        }
        for d in ["tooth_force", "mu", "h_c", "s"] {
            assert_eq!(r.shape(&format!("{g}/{d}")).unwrap(), vec![n, 2], "{g}/{d}");
        }
    }
    assert_eq!(r.attr_str("/", "format").unwrap(), "tribogear check");

    // reproduce
    let out = dir.path().join("study");
    run(&[
        "reproduce",
        "--config",
        TINY,
        "--maps",
        m,
        "--out",
        out.to_str().unwrap(),
        "--cracks",
        "0,0.35,0.7",
        "--check-cycles",
        "1",
    ]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in [
        "44.29 um",
        "42.25 um",
        "Off-line-of-action",
        "fully coupled",
        "differ",
    ] {
        assert!(report.contains(needle), "report lacks `{needle}`");
    }
    for f in [
        "fig4b_mesh_stiffness",
        "fig5_film_map",
        "fig5_film_runs",
        "fig6_timeseries_dte",
        "fig7_spectrum_tdc",
        "fig8_cluster_tdc",
        "fig9_indicators",
        "check_overlay_dte",
    ] {
        png_ok(&out.join("figures").join(format!("{f}.png")));
        let svg = std::fs::read_to_string(out.join("figures").join(format!("{f}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{f}.svg");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("data/summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["runs"].as_array().unwrap().len(), 3);
    assert_eq!(
        s["sweep"].as_array().unwrap().len(),
        9,
        "3 models x 3 cracks"
    );
    assert!(s["check"]["speedup"].as_f64().unwrap() > 1000.0);
    let csv = std::fs::read_to_string(out.join("data/sweep.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count(), 10);
    let keys: Vec<String> = tribogear::provenance::parse_csv_header(&csv)
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    assert_eq!(
        keys,
        tribogear::provenance::CSV_KEYS,
        "data/sweep.csv header"
    );
}
