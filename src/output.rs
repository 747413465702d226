//! Simulation outputs: the recorded window as HDF5 (root datasets, SI units, provenance
//! attributes) and as CSV, and the condition-indicator summary of eqs. 3-4.

use crate::analysis::indicators::Indicators;
use crate::config::Config;
use crate::dynamics::case::Simulation;
use crate::dynamics::coupled::CheckOutcome;
use crate::dynamics::run::Record;
use crate::io::h5::{H5Error, H5Writer};
use crate::provenance::{CsvHeader, Provenance};
use serde::Serialize;
use std::path::Path;

/// Indicators of the signals users track, on exactly the stored samples.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Summary {
    /// Dynamic transmission error eps_d (m).
    #[serde(serialize_with = "crate::analysis::indicators::serialize_m")]
    pub dte: Indicators,
    /// Pinion line-of-action displacement (m).
    #[serde(serialize_with = "crate::analysis::indicators::serialize_m")]
    pub z_p: Indicators,
    /// Pinion off-line-of-action displacement (m).
    #[serde(serialize_with = "crate::analysis::indicators::serialize_m")]
    pub x_p: Indicators,
}

impl Summary {
    /// Indicators of a simulation's record.
    pub fn of(sim: &Simulation) -> Self {
        Self::of_record(&sim.record)
    }

    /// Indicators of a recorded window.
    pub fn of_record(r: &Record) -> Self {
        Self {
            dte: Indicators::of(&r.dte),
            z_p: Indicators::of(&r.coordinate(2)),
            x_p: Indicators::of(&r.coordinate(4)),
        }
    }
}

/// Root attribute of a simulation file: the natural frequencies (Hz) of the mesh modes of the
/// simulated model's linearisation (modes with at least
/// [`crate::dynamics::modes::LABEL_MIN_MESH_ENERGY`] of their strain energy in the mesh).
pub const MESH_MODES_ATTR: &str = "mesh_mode_frequencies_hz";

/// The mesh-mode frequencies (Hz) a spectrum of a simulation file labels: those the file
/// stores ([`MESH_MODES_ATTR`], the simulated model's linearisation), or, for a file written
/// before they were stored, the modes at the constant-Hertz mesh stiffness of `cfg`. The flag
/// says whether the stored ones were found.
pub fn mesh_modes_of_run(
    r: &crate::io::h5::H5Reader,
    obj: &str,
    cfg: &Config,
) -> crate::Result<(Vec<f64>, bool)> {
    match r.attr_f64_array(obj, MESH_MODES_ATTR) {
        Ok(v) => Ok((v, true)),
        Err(_) => Ok((
            crate::dynamics::modes::natural_modes_from_config(cfg)?
                .mesh_frequencies_hz(crate::dynamics::modes::LABEL_MIN_MESH_ENERGY),
            false,
        )),
    }
}

fn pairs(v: &[[f64; 2]]) -> Vec<f64> {
    v.iter().flat_map(|x| x.iter().copied()).collect()
}

/// Root attributes every output file carries: program, commit, the full config and its
/// hash, the map used (`map_hash`: physics hash or "none") and the case.
pub fn put_provenance(w: &mut H5Writer, cfg: &Config, map_hash: &str) -> Result<(), H5Error> {
    let prov = Provenance::new(cfg);
    w.attr_str("/", "program", &prov.program)?;
    w.attr_str("/", "git_commit", &prov.git_commit)?;
    w.attr_str("/", "config_toml", &prov.config_toml)?;
    w.attr_str("/", "config_hash", &prov.config_hash)?;
    w.attr_str("/", "map_physics_hash", map_hash)?;
    w.attr_str("/", "model", cfg.simulation.model.name())?;
    w.attr_f64("/", "crack", cfg.crack.severity)?;
    w.attr_f64("/", "speed_rpm", cfg.operating.pinion_speed_rpm)?;
    w.attr_f64("/", "torque_n_m", cfg.operating.pinion_torque_n_m)?;
    w.attr_str("/", "integrator", "Newmark average acceleration (gamma 1/2, beta 1/4), Newton on the mesh deflection, tolerance 1e-13 m")?;
    Ok(())
}

/// The datasets of a recorded window under `prefix` ("" for the root, or a group such as
/// "surrogate/"): the coordinates `time` (s) and `pair` (tooth-pair slot 0, 1), t, the six
/// coordinates, dte, mesh_force and the per-pair (n x 2) arrays, each with `units`,
/// `long_name` and its named dimensions (docs/schema.md, "Run file").
pub fn put_record(w: &mut H5Writer, prefix: &str, r: &Record) -> Result<(), H5Error> {
    let n = r.t.len();
    let at = |name: &str| format!("{prefix}{name}");
    let (time, pair) = (at("time"), at("pair"));
    w.dataset_f64(&time, &r.t, &[n], "s")?;
    w.coordinate(&time, "time")?;
    w.dataset_i64(&pair, &[0, 1], &[2], "1")?;
    w.coordinate(
        &pair,
        "tooth-pair slot: 0 the pair nearer the start of the path of contact, 1 the pair \
         further along (empty in single contact)",
    )?;
    let mut series = |name: &str, v: &[f64], units: &str, long_name: &str| {
        w.dataset_f64(&at(name), v, &[n], units)?;
        w.dims(&at(name), &[&time], long_name)
    };
    series(
        "t",
        &r.t,
        "s",
        "time (the same values as the coordinate time)",
    )?;
    let names = [
        (
            "theta_p",
            "rad",
            "pinion torsional vibration angle (about the nominal rotation)",
        ),
        (
            "theta_g",
            "rad",
            "gear torsional vibration angle (about the nominal rotation)",
        ),
        ("z_p", "m", "pinion displacement along the line of action"),
        ("z_g", "m", "gear displacement along the line of action"),
        ("x_p", "m", "pinion displacement off the line of action"),
        ("x_g", "m", "gear displacement off the line of action"),
    ];
    for (i, (name, units, long_name)) in names.iter().enumerate() {
        series(name, &r.coordinate(i), units, long_name)?;
    }
    series(
        "dte",
        &r.dte,
        "m",
        "dynamic transmission error eps_d = r_bp theta_p - r_bg theta_g + z_p - z_g (includes the backlash)",
    )?;
    series("mesh_force", &r.mesh_force, "N", "total mesh force")?;
    series(
        "mesh_stiffness",
        &r.mesh_stiffness(),
        "N/m",
        "mesh stiffness (sum of the pairs' tangent stiffnesses)",
    )?;
    if !r.speed_rpm.is_empty() {
        // profile runs: the operating state the run followed
        series(
            "speed",
            &r.speed_rpm,
            "rpm",
            "pinion speed of the operating profile",
        )?;
        series(
            "torque",
            &r.torque_n_m,
            "N m",
            "pinion torque of the operating profile",
        )?;
        series(
            "shaft_angle",
            &r.shaft_angle_rad,
            "rad",
            "prescribed pinion rotation that times the mesh",
        )?;
    }
    let per_pair = [
        (
            "tooth_force",
            &r.tooth_force,
            "N",
            "tooth-pair normal force",
        ),
        ("mu", &r.mu, "1", "signed friction coefficient of the pair"),
        ("h_c", &r.h_c, "m", "central film thickness of the pair"),
        (
            "s",
            &r.s,
            "m",
            "mesh position of the pair from N1 along the line of action (NaN out of contact)",
        ),
        (
            "pair_stiffness",
            &r.pair_stiffness,
            "N/m",
            "tangent stiffness of the pair under its dynamic force (0 unloaded)",
        ),
        (
            "ldf",
            &r.ldf,
            "1",
            "load-distribution factor F_j / F_m of eq. 13",
        ),
    ];
    for (name, v, units, long_name) in per_pair {
        w.dataset_f64(&at(name), &pairs(v), &[n, 2], units)?;
        w.dims(&at(name), &[&time, &pair], long_name)?;
    }
    Ok(())
}

/// Write the recorded window of `sim` to `path` (atomically). `map_hash` names the map used
/// (physics hash), or "none".
pub fn write_simulation_h5(
    path: &Path,
    cfg: &Config,
    sim: &Simulation,
    map_hash: &str,
) -> Result<(), H5Error> {
    let mut w = H5Writer::new();
    w.attr_str("/", "format", "tribogear simulation")?;
    put_provenance(&mut w, cfg, map_hash)?;
    w.attr_f64("/", "dt_s", sim.settings.dt_s())?;
    w.attr_i64("/", "steps_per_mesh", sim.settings.steps_per_mesh as i64)?;
    w.attr_f64(
        "/",
        "transient_revolutions",
        sim.settings.transient_revolutions,
    )?;
    w.attr_f64("/", "k_mean_n_per_m", sim.k_mean_n_per_m)?;
    // the modes of the system this run simulated (its contact model's static mesh stiffness),
    // so that spectra label resonances without the map
    w.attr_f64("/", "k_model_mean_n_per_m", sim.k_model_mean_n_per_m)?;
    w.attr_f64_array(
        "/",
        MESH_MODES_ATTR,
        &crate::dynamics::modes::natural_modes(&sim.plant, sim.k_model_mean_n_per_m)
            .mesh_frequencies_hz(crate::dynamics::modes::LABEL_MIN_MESH_ENERGY),
    )?;
    put_record(&mut w, "", &sim.record)?;
    w.write_atomic(path)
}

/// Write a check run: the surrogate and the coupled window under the groups `surrogate/`
/// and `coupled/` (same datasets as a simulation file), atomically.
pub fn write_check_h5(
    path: &Path,
    cfg: &Config,
    check: &CheckOutcome,
    map_hash: &str,
) -> Result<(), H5Error> {
    let mut w = H5Writer::new();
    w.attr_str("/", "format", "tribogear check")?;
    put_provenance(&mut w, cfg, map_hash)?;
    w.attr_f64("/", "dt_s", check.settings.dt_s())?;
    w.attr_i64("/", "steps_per_mesh", check.settings.steps_per_mesh as i64)?;
    w.attr_i64("/", "warmup_steps", check.warmup_steps as i64)?;
    w.attr_f64("/", "k_mean_n_per_m", check.k_mean_n_per_m)?;
    for (name, run) in [("surrogate", &check.surrogate), ("coupled", &check.coupled)] {
        put_record(&mut w, &format!("{name}/"), &run.record)?;
        w.attr_f64(name, "wall_s", run.wall_s)?;
        w.attr_i64(name, "contact_solves", run.contact_solves as i64)?;
        w.attr_i64(name, "passes", run.passes as i64)?;
    }
    w.write_atomic(path)
}

/// Columns of the run CSV with their units (docs/schema.md, "Run CSV").
pub const SIMULATION_CSV_COLUMNS: [(&str, &str); 21] = [
    ("t_s", "s"),
    ("theta_p_rad", "rad"),
    ("theta_g_rad", "rad"),
    ("z_p_m", "m"),
    ("z_g_m", "m"),
    ("x_p_m", "m"),
    ("x_g_m", "m"),
    ("dte_m", "m"),
    ("mesh_force_n", "N"),
    ("tooth_force1_n", "N"),
    ("tooth_force2_n", "N"),
    ("mu1", "1"),
    ("mu2", "1"),
    ("h_c1_m", "m"),
    ("h_c2_m", "m"),
    ("s1_m", "m"),
    ("s2_m", "m"),
    ("k1_n_per_m", "N/m"),
    ("k2_n_per_m", "N/m"),
    ("ldf1", "1"),
    ("ldf2", "1"),
];

/// CSV of the recorded window (one row per step) after the provenance `header`.
pub fn simulation_csv(header: &CsvHeader, sim: &Simulation) -> String {
    use std::fmt::Write as _;
    let r = &sim.record;
    let mut out = header.render(&SIMULATION_CSV_COLUMNS);
    for i in 0..r.t.len() {
        let q = r.q[i];
        let _ = write!(out, "{:.9e}", r.t[i]);
        for v in q
            .iter()
            .chain([r.dte[i], r.mesh_force[i]].iter())
            .chain(r.tooth_force[i].iter())
            .chain(r.mu[i].iter())
            .chain(r.h_c[i].iter())
            .chain(r.s[i].iter())
            .chain(r.pair_stiffness[i].iter())
            .chain(r.ldf[i].iter())
        {
            let _ = write!(out, ",{v:.9e}");
        }
        out.push('\n');
    }
    out
}
