//! `tribogear sensitivity` on the tiny configuration: the JSON layout the issue asks for
//! (`{"assumptions": [{"name", "values", "findings": {finding: [bool per value]}}]}`), a finding
//! that must move with the assumption, and the written files.

use crate::common;
use common::{run, TINY};

#[test]
fn sensitivity_json_has_one_verdict_per_value_and_finding() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&run(&[
        "sensitivity",
        "--config",
        TINY,
        "--only",
        "mesh_damping,bearing_stiffness",
        "--json",
        "--out",
        out,
    ]))
    .unwrap();
    let a = v["assumptions"].as_array().unwrap();
    let names: Vec<&str> = a.iter().map(|x| x["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["bearing_stiffness", "mesh_damping"]);
    let finding_names = tribogear::study::FINDINGS.map(|f| f.0);
    for x in a {
        let n = x["values"].as_array().unwrap().len();
        assert_eq!(n, 3);
        let f = x["findings"].as_object().unwrap();
        assert_eq!(f.len(), finding_names.len());
        for name in finding_names {
            assert_eq!(f[name].as_array().unwrap().len(), n, "{name}");
        }
        // the indicators behind the verdicts move with the assumption (a study that ignored
        // the value would repeat one number)
        let rms = x["tdc_dte_rms_70_m"].as_array().unwrap();
        assert!(rms[0] != rms[2], "{rms:?}");
    }
    // more mesh damping, less vibration (tiny case: 12.3 -> 9.4 um from zeta 0.03 to 0.10)
    let md = &a[1]["tdc_dte_rms_70_m"];
    assert!(md[0].as_f64().unwrap() > md[2].as_f64().unwrap());
    assert_eq!(
        v["base"]["holds"].as_array().unwrap().len(),
        finding_names.len()
    );
    assert!(v["provenance"]["config_hash"].is_string());
    for f in ["sensitivity.json", "sensitivity.md"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
}
