//! Every HDF5 file kind the program writes (run file, profile run file, run file with a
//! `daq/` group, check file, map, shard map, dataset run file) opens with `xarray.open_dataset(path, engine="h5netcdf")` with named
//! dimensions and coordinates, `units` and `long_name` on every variable, and the values
//! h5py reads (docs/schema.md).
//!
//! Needs `python3` with h5py, xarray and h5netcdf (`pip install h5py xarray h5netcdf`).
//! Without them the test prints "skipped" to stderr and passes, unless
//! `TRIBOGEAR_REQUIRE_H5PY=1` (CI sets it), in which case it fails. `TRIBOGEAR_PYTHON`
//! overrides the interpreter.

use crate::common;

use std::path::Path;
use std::process::Command;

use common::python::{modules_available, python};
use common::{run, TINY};

/// Opens `path` as file kind `kind` with xarray + h5netcdf and checks dimensions,
/// coordinates, CF attributes and values against h5py; exits non-zero naming what is wrong.
const CHECK: &str = r#"
import sys, warnings
import numpy as np, h5py, xarray as xr
warnings.simplefilter("ignore")
kind, path = sys.argv[1], sys.argv[2]
f = h5py.File(path, "r")
bad = []

def need(cond, what):
    if not cond:
        bad.append(what)

def cf(ds, where):
    for name, v in ds.variables.items():
        need(bool(v.attrs.get("units")), f"{where}{name}: no units")
        need(bool(v.attrs.get("long_name")), f"{where}{name}: no long_name")
    for d in ds.dims:
        need(not str(d).startswith("phony"), f"{where}: unnamed dimension {d}")

PAIR = ["tooth_force", "mu", "h_c", "s", "pair_stiffness", "ldf"]
SERIES = ["t", "theta_p", "theta_g", "z_p", "z_g", "x_p", "x_g", "dte", "mesh_force",
          "mesh_stiffness"]
DOFS = ["theta_p", "theta_g", "z_p", "z_g", "x_p", "x_g"]
# sensor channels (docs/schema.md): velocities, accelerations, housing accelerations; the
# bearing forces only in run files (a check outcome carries no plant)
SENSORS = (["v_" + d for d in DOFS] + ["a_" + d for d in DOFS]
           + ["housing_acc_" + w for w in ("p_z", "p_x", "g_z", "g_x")])
BEARING = ["bearing_force_" + w for w in ("p_z", "p_x", "g_z", "g_x")]

def record(group, profile):
    g = f[group] if group else f
    ds = xr.open_dataset(path, engine="h5netcdf", group=group or None)
    n = g["t"].shape[0]
    need(dict(ds.sizes) == {"time": n, "pair": 2}, f"{group}: sizes {dict(ds.sizes)}")
    need(list(ds.indexes) == ["time", "pair"] or set(ds.indexes) == {"time", "pair"},
         f"{group}: indexes {list(ds.indexes)}")
    need(np.array_equal(ds["time"].values, g["t"][()]), f"{group}: time != t")
    need(list(ds["pair"].values) == [0, 1], f"{group}: pair {ds['pair'].values}")
    need(ds["time"].attrs.get("units") == "s", f"{group}: time units")
    series = (SERIES + SENSORS + ([] if group else BEARING)
              + (["speed", "torque", "shaft_angle"] if profile else []))
    for name in series:
        need(ds[name].dims == ("time",), f"{group}{name}: dims {ds[name].dims}")
        need(np.array_equal(ds[name].values, g[name][()]), f"{group}{name}: values")
    for name in PAIR:
        need(ds[name].dims == ("time", "pair"), f"{group}{name}: dims {ds[name].dims}")
        need(np.array_equal(ds[name].values, g[name][()], equal_nan=True),
             f"{group}{name}: values")
    need(set(ds.data_vars) == set(series + PAIR),
         f"{group}: variables {sorted(ds.data_vars)}")
    need(ds["dte"].attrs["units"] == "m" and ds["tooth_force"].attrs["units"] == "N",
         f"{group}: units")
    # a label lookup: the pair-1 force at the second sample
    need(ds["tooth_force"].sel(pair=1).isel(time=1).item() == g["tooth_force"][1, 1],
         f"{group}: sel(pair=1)")
    cf(ds, group)

def contact_map():
    root = xr.open_dataset(path, engine="h5netcdf")
    axes = {"speed": "speed_rpm", "load": "load", "position": "position", "crack": "crack"}
    for dim, axis in axes.items():
        need(np.array_equal(root[dim].values, f["axes/" + axis][()]), f"{dim} != axes/{axis}")
    need(set(root.indexes) == set(axes), f"root indexes {list(root.indexes)}")
    need(root["done"].dims == ("speed", "load", "position"), f"done dims {root['done'].dims}")
    need(root["speed"].attrs.get("units") == "rpm" and root["load"].attrs.get("units") == "N",
         "axis units")
    cf(root, "/")
    dims = {
        "tdc": {"k_e": ("speed", "crack", "load", "position"), None: ("speed", "load", "position")},
        "ddc": {"k_e": ("crack", "load", "position"), None: ("load", "position")},
        "structure": {None: ("crack", "position")},
    }
    for group, want in dims.items():
        ds = xr.open_dataset(path, engine="h5netcdf", group=group)
        for name, v in ds.data_vars.items():
            need(v.dims == want.get(name, want[None]), f"{group}/{name}: dims {v.dims}")
            need(np.array_equal(v.values, f[group][name][()], equal_nan=True),
                 f"{group}/{name}: values")
        cf(ds, group + "/")
    tree = xr.open_datatree(path, engine="h5netcdf")
    h0 = tree["tdc"]["h0"]
    need(set(h0.coords) >= {"speed", "load", "position"}, f"tdc/h0 coords {list(h0.coords)}")
    load = f["axes/load"][()][1]
    pos = f["axes/position"][()][2]
    # (NaN at a point another shard solves)
    need(np.array_equal(h0.sel(load=load, position=pos).isel(speed=0).values,
                        f["tdc/h0"][0, 1, 2], equal_nan=True), "tdc/h0.sel(load, position)")
    fail = xr.open_dataset(path, engine="h5netcdf", group="failures")
    need(fail["index"].dims == ("index",), f"failures/index dims {fail['index'].dims}")

def series(group):
    """A group of 1-D channels over its own `time` coordinate (a run file's daq/ group, a
    dataset run file): every variable over `time`, values as h5py reads them."""
    g = f[group] if group else f
    ds = xr.open_dataset(path, engine="h5netcdf", group=group or None)
    n = g["time"].shape[0]
    need(dict(ds.sizes) == {"time": n}, f"{group}: sizes {dict(ds.sizes)}")
    need(list(ds.indexes) == ["time"], f"{group}: indexes {list(ds.indexes)}")
    need(np.array_equal(ds["time"].values, g["time"][()]), f"{group}: time values")
    names = [k for k in g.keys() if k != "time"]
    need(set(ds.data_vars) == set(names), f"{group}: variables {sorted(ds.data_vars)}")
    need(len(names) >= 5, f"{group}: only {names}")
    for name in names:
        need(ds[name].dims == ("time",), f"{group}{name}: dims {ds[name].dims}")
        need(np.array_equal(ds[name].values, g[name][()]), f"{group}{name}: values")
    need(ds["dte"].attrs["units"] == "m", f"{group}: dte units")
    cf(ds, group)

if kind == "run":
    record("", False)
elif kind == "daq":
    record("", False)
    series("daq")
elif kind == "dataset":
    series("")
elif kind == "profile":
    record("", True)
elif kind == "check":
    for group in ("surrogate", "coupled"):
        record(group, False)
elif kind == "map":
    contact_map()
else:
    bad.append("unknown kind " + kind)
if bad:
    print(path, kind, "\n  ".join([""] + bad))
    sys.exit(1)
print(path, kind, "ok")
"#;

fn check_opens(kind: &str, path: &Path) {
    let out = Command::new(python())
        .args(["-c", CHECK, kind, path.to_str().unwrap()])
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "{kind} file {} does not open as expected with xarray + h5netcdf:\n{}{}",
        path.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_file_kind_opens_in_xarray_with_named_dimensions_and_cf_attributes() {
    if !modules_available(
        "every_file_kind_opens_in_xarray",
        "h5py, xarray, h5netcdf, numpy",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let s = |name: &str| p(name).to_str().unwrap().to_string();
    run(&["maps", "build", "--config", TINY, "--out", &s("map.h5")]);
    check_opens("map", &p("map.h5"));
    run(&[
        "maps",
        "build",
        "--config",
        TINY,
        "--shard",
        "1/2",
        "--out",
        &s("shard.h5"),
    ]);
    check_opens("map", &p("shard.h5"));
    let map = s("map.h5");
    let profile = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/profiles/run-up.toml");
    let cases: [(&str, &str, &[&str]); 4] = [
        ("run", "simulate", &["--revolutions", "1"]),
        (
            "profile",
            "simulate",
            &["--model", "ddc", "--profile", profile],
        ),
        ("check", "check", &["--cycles", "1"]),
        (
            "daq",
            "simulate",
            &["--sample-rate", "20000", "--noise-snr-db", "30"],
        ),
    ];
    for (kind, command, extra) in cases {
        let out = s(&format!("{kind}.h5"));
        let mut args = vec![command, "--config", TINY, "--maps", &map, "--out", &out];
        args.extend_from_slice(extra);
        run(&args);
        check_opens(kind, &p(&format!("{kind}.h5")));
    }
    // a dataset run file (tribogear dataset)
    let spec = p("spec.toml");
    std::fs::write(
        &spec,
        format!(
            "config = {TINY:?}\nmaps = {map:?}\n[grid]\nmodels = [\"ddc\"]\ncracks = [0.7]\n\
             noise_seeds = [3]\n[output]\nsample_rate_hz = 20000.0\nnoise_snr_db = 30.0\n"
        ),
    )
    .unwrap();
    run(&[
        "dataset",
        "--spec",
        spec.to_str().unwrap(),
        "--out",
        &s("dataset"),
    ]);
    check_opens("dataset", &p("dataset/runs/run-000000.h5"));
}
