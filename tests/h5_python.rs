//! Interop with h5py: files written by `tribogear::io::h5` read back by
//! `maps/read_map.py --check` (names, shapes, dtypes, exact values, units, string attributes
//! as `str`), and a file written by h5py read by `H5Reader`.
//!
//! Needs `python3` with h5py (`pip install h5py`). Without it the tests print
//! "skipped: `import h5py, numpy` fails" to stderr and pass, unless `TRIBOGEAR_REQUIRE_H5PY=1`, in
//! which case they fail (CI sets it). `TRIBOGEAR_PYTHON` overrides the interpreter.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::json;
use tribogear::io::h5::{H5Reader, H5Writer};

use crate::common;
use common::python::{modules_available, python};

/// True if python3 + h5py can be used; otherwise skip (or fail when required).
fn h5py_available(test: &str) -> bool {
    modules_available(test, "h5py, numpy")
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/read_map.py")
}

fn run(cmd: &mut Command) -> (bool, String, String) {
    let o = cmd.output().expect("run python");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A long multi-line string attribute (like an embedded config file).
fn long_text() -> String {
    (0..3000)
        .map(|i| format!("[section_{i}]\nkey = \"value {i}\" # µ\n"))
        .collect()
}

/// Writes a file and the JSON description `read_map.py --expect` compares it with.
fn write_sample(dir: &Path) -> (PathBuf, PathBuf) {
    let f64s = |n: usize, s: f64| -> Vec<f64> {
        (0..n)
            .map(|i| ((i as f64 + s) * 0.913).cos() * 10f64.powi(i as i32 % 9 - 4) + 1e-16 * s)
            .collect()
    };
    let a1 = f64s(9, 0.5);
    let a2 = f64s(6, 1.5);
    let a4 = f64s(2 * 3 * 2 * 4, 2.5);
    let flags: Vec<u8> = vec![0, 1, 3, 255, 0, 2];
    let counts: Vec<i64> = vec![i64::MIN + 1, -7, 0, 42, i64::MAX];

    let mut w = H5Writer::new();
    w.dataset_f64("grid/s_m", &a1, &[9], "m").unwrap();
    w.dataset_f64("maps/k_li", &a2, &[2, 3], "N/m").unwrap();
    w.dataset_f64("maps/ehl/h_c", &a4, &[2, 3, 2, 4], "m")
        .unwrap();
    w.dataset_u8("maps/ehl/status", &flags, &[2, 3], "")
        .unwrap();
    w.dataset_i64("maps/ehl/iterations", &counts, &[5], "1")
        .unwrap();
    w.attr_str("", "description", "tribogear map — µm, ünïcode")
        .unwrap();
    w.attr_str("", "config_hash", "0123abcd").unwrap();
    w.attr_f64("", "k_mean_n_per_m", 5.8712345678901e8).unwrap();
    w.attr_i64("", "schema_version", 1).unwrap();
    w.attr_f64_array("", "speeds_rpm", &[600.0, 2400.0, 4800.5])
        .unwrap();
    w.attr_str("maps/ehl", "solver", "DC-FFT Reynolds").unwrap();
    w.dataset_i64("failures/index", &[], &[0], "1").unwrap();
    w.attr_str("failures/index", "messages", &long_text())
        .unwrap();
    w.attr_str("maps/ehl/h_c", "long_name", "central film thickness")
        .unwrap();
    let h5 = dir.join("sample.h5");
    w.write_atomic(&h5).unwrap();

    let expect = json!({
        "datasets": {
            "grid/s_m": {"shape": [9], "dtype": "f64", "units": "m", "values": a1},
            "maps/k_li": {"shape": [2, 3], "dtype": "f64", "units": "N/m", "values": a2},
            "maps/ehl/h_c": {"shape": [2, 3, 2, 4], "dtype": "f64", "units": "m", "values": a4},
            "maps/ehl/status": {"shape": [2, 3], "dtype": "u8", "units": "", "values": flags},
            "maps/ehl/iterations": {"shape": [5], "dtype": "i64", "units": "1", "values": counts},
            "failures/index": {"shape": [0], "dtype": "i64", "units": "1", "values": []},
        },
        "attrs": {
            "": {
                "description": "tribogear map — µm, ünïcode",
                "config_hash": "0123abcd",
                "k_mean_n_per_m": 5.8712345678901e8,
                "schema_version": 1,
                "speeds_rpm": [600.0, 2400.0, 4800.5],
            },
            "maps/ehl": {"solver": "DC-FFT Reynolds"},
            "failures/index": {"messages": long_text()},
            "maps/ehl/h_c": {"long_name": "central film thickness", "units": "m"},
        }
    });
    let json_path = dir.join("sample.expect.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&expect).unwrap()).unwrap();
    (h5, json_path)
}

#[test]
fn h5py_reads_rust_files_exactly() {
    if !h5py_available("h5py_reads_rust_files_exactly") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (h5, expect) = write_sample(dir.path());

    let (ok, out, err) = run(Command::new(python())
        .arg(script())
        .arg("--check")
        .arg(&h5)
        .arg("--expect")
        .arg(&expect));
    assert!(ok, "read_map.py --check failed:\n{out}\n{err}");
    assert!(out.contains("ok (6 datasets, 4 groups)"), "{out}");

    // The plain listing (the user-facing mode) works and shows shapes and units.
    let (ok, out, err) = run(Command::new(python()).arg(script()).arg(&h5));
    assert!(ok, "read_map.py failed:\n{err}");
    assert!(
        out.contains("/maps/ehl/h_c  shape (2, 3, 2, 4)  float64  [m]"),
        "{out}"
    );
    assert!(
        out.contains("description = 'tribogear map — µm, ünïcode'"),
        "{out}"
    );

    // Independent of read_map.py: the types h5py hands back.
    let snippet = r#"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    assert type(f.attrs["description"]) is str, type(f.attrs["description"])
    assert type(f["maps/k_li"].attrs["units"]) is str
    assert f["maps/ehl/status"].dtype == np.uint8
    assert f["maps/ehl/iterations"].dtype == np.int64
    assert f["maps/ehl/h_c"].dtype == np.float64 and f["maps/ehl/h_c"].shape == (2, 3, 2, 4)
    assert isinstance(f.attrs["schema_version"], np.integer)
print("types ok")
"#;
    let (ok, out, err) = run(Command::new(python()).args(["-c", snippet]).arg(&h5));
    assert!(ok && out.contains("types ok"), "{out}\n{err}");
}

#[test]
fn read_map_check_detects_a_wrong_expectation() {
    if !h5py_available("read_map_check_detects_a_wrong_expectation") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (h5, expect) = write_sample(dir.path());
    // Flip one value by one ulp: the check must notice.
    let mut e: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&expect).unwrap()).unwrap();
    let v = e["datasets"]["maps/k_li"]["values"][4].as_f64().unwrap();
    e["datasets"]["maps/k_li"]["values"][4] = json!(f64::from_bits(v.to_bits() + 1));
    std::fs::write(&expect, e.to_string()).unwrap();
    let (ok, _, err) = run(Command::new(python())
        .arg(script())
        .arg("--check")
        .arg(&h5)
        .arg("--expect")
        .arg(&expect));
    assert!(!ok, "the check should fail");
    assert!(err.contains("/maps/k_li: values differ"), "{err}");
}

#[test]
fn rust_reads_h5py_files() {
    if !h5py_available("rust_reads_h5py_files") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("from_h5py.h5");
    let snippet = r#"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "w") as f:
    f.attrs["title"] = "written by h5py"
    f.attrs["n"] = np.int64(-5)
    f.attrs["x"] = 0.1
    d = f.create_dataset("g/sub/a", data=np.arange(24, dtype="f8").reshape(2, 3, 4) / 7.0)
    d.attrs["units"] = "Pa"
    f.create_dataset("flags", data=np.array([[1, 0], [2, 9]], dtype="u1"))
    f.create_dataset("count", data=np.array([3, -4], dtype="i8"))
"#;
    let (ok, out, err) = run(Command::new(python()).args(["-c", snippet]).arg(&path));
    assert!(ok, "{out}\n{err}");
    let r = H5Reader::open(&path).unwrap();
    assert_eq!(r.dataset_names(), vec!["count", "flags", "g/sub/a"]);
    let (a, shape) = r.dataset_f64("g/sub/a").unwrap();
    assert_eq!(shape, vec![2, 3, 4]);
    let want: Vec<f64> = (0..24).map(|i| i as f64 / 7.0).collect();
    assert_eq!(a, want);
    assert_eq!(r.units("g/sub/a").unwrap(), "Pa");
    assert_eq!(
        r.dataset_u8("flags").unwrap(),
        (vec![1, 0, 2, 9], vec![2, 2])
    );
    assert_eq!(r.dataset_i64("count").unwrap(), (vec![3, -4], vec![2]));
    assert_eq!(r.attr_str("", "title").unwrap(), "written by h5py");
    assert_eq!(r.attr_i64("", "n").unwrap(), -5);
    assert_eq!(r.attr_f64("", "x").unwrap(), 0.1);
}
