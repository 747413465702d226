//! Overlay of a check-mode file (groups `surrogate/` and `coupled/` holding the datasets of
//! a simulate output): a synthetic one through the library and the CLI, and a real
//! `tribogear check` output on the tiny configuration.

use crate::common;
use common::{run, TINY};
use tribogear::io::h5::H5Writer;
use tribogear::plot::{self, figures, SimRecord};

/// A synthetic check file: 2 revolutions at 2400 rpm, 42 teeth, 16 steps per mesh.
fn check_file(path: &std::path::Path) {
    let (fp, z, per_mesh) = (40.0, 42usize, 16usize);
    let n = 2 * z * per_mesh;
    let dt = 1.0 / (fp * (z * per_mesh) as f64);
    let t: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * dt).collect();
    let mut w = H5Writer::new();
    w.attr_str("/", "format", "tribogear check").unwrap();
    w.attr_f64("/", "speed_rpm", 60.0 * fp).unwrap();
    w.attr_f64("/", "dt_s", dt).unwrap();
    for (g, scale) in [("surrogate", 1.0), ("coupled", 1.02)] {
        let dte: Vec<f64> = t
            .iter()
            .map(|&t| scale * 20e-6 * (std::f64::consts::TAU * fp * z as f64 * t).sin())
            .collect();
        let tf: Vec<f64> = t.iter().flat_map(|_| [6e3 * scale, f64::NAN]).collect();
        w.dataset_f64(&format!("{g}/t"), &t, &[n], "s").unwrap();
        w.dataset_f64(&format!("{g}/dte"), &dte, &[n], "m").unwrap();
        w.dataset_f64(&format!("{g}/tooth_force"), &tf, &[n, 2], "N")
            .unwrap();
        w.attr_str(g, "model", "tdc").unwrap();
    }
    w.write_atomic(path).unwrap();
}

#[test]
fn overlay_of_a_check_file_library_and_cli() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("check.h5");
    check_file(&file);
    let a = SimRecord::read(&file, "surrogate").unwrap();
    let b = SimRecord::read(&file, "coupled").unwrap();
    assert_eq!(a.model, "tdc");
    assert_eq!(a.samples_per_revolution(), 42 * 16);
    assert_eq!(b.signal("tooth_force").unwrap().columns(), 2);
    let fig = figures::overlay(&a, &b, ["surrogate", "coupled"], "dte", Some(1.0), None).unwrap();
    assert_eq!(fig.panels.len(), 2, "same time grid: difference panel");
    assert_eq!(fig.panels[0].series[0].x.len(), 42 * 16);
    let out = dir.path().join("ov.svg");
    assert_eq!(plot::figure(&fig, &out).unwrap(), vec![out.clone()]);
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("<svg") && svg.contains("DTE: surrogate vs coupled"));

    // the CLI on the same file, a per-slot signal with gaps (NaN in the empty slot)
    let stem = dir.path().join("ov_cli");
    run(&[
        "plot",
        "overlay",
        file.to_str().unwrap(),
        "--signal",
        "tooth_force",
        "--out",
        stem.to_str().unwrap(),
    ]);
    let png = std::fs::read(stem.with_extension("png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(svg.contains("tooth force: surrogate vs coupled") && svg.contains("kN"));
}

#[test]
fn overlay_of_a_real_check_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    run(&["maps", "build", "--config", TINY, "--out", &p("m.h5")]);
    run(&[
        "check",
        "--config",
        TINY,
        "--maps",
        &p("m.h5"),
        "--cycles",
        "1",
        "--lead-cycles",
        "1",
        "--out",
        &p("check.h5"),
    ]);
    for signal in ["dte", "h_c"] {
        let out = dir.path().join(format!("ov_{signal}"));
        run(&[
            "plot",
            "overlay",
            &p("check.h5"),
            "--signal",
            signal,
            "--out",
            out.to_str().unwrap(),
        ]);
        let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
        assert!(svg.contains("surrogate vs coupled"), "{signal}");
        assert!(svg.contains("difference surrogate - coupled"), "{signal}");
        let png = std::fs::read(out.with_extension("png")).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
    // empty tooth-pair slots are gaps, not zeros
    let r = SimRecord::read(&dir.path().join("check.h5"), "coupled").unwrap();
    let h = r.column_masked("h_c", 1).unwrap();
    let s = r.signal("s").unwrap().column(1);
    for (h, s) in h.iter().zip(&s) {
        assert_eq!(h.is_nan(), s.is_nan());
    }
}
