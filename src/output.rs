//! Simulation outputs: the recorded window as HDF5 (root datasets, SI units, provenance
//! attributes) and as CSV, and the condition-indicator summary of eqs. 3-4.

use crate::analysis::indicators::Indicators;
use crate::analysis::resample::{
    add_noise, filter_description, stream_of, ResampleError, Resampler,
};
use crate::config::Config;
use crate::dynamics::case::Simulation;
use crate::dynamics::coupled::CheckOutcome;
use crate::dynamics::model::{Plant, NDOF};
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
    // sensor channels (docs/schema.md, "Sensor channels"): velocities and accelerations from
    // the integrator's state, the housing accelerations of the rigid-housing model
    for c in motion_channels(r) {
        w.dataset_f64(&at(&c.name), &c.values, &[n], c.units)?;
        w.dims(&at(&c.name), &[&time], &c.long_name)?;
    }
    Ok(())
}

/// One time series of a record written as a 1-D dataset over `time`, and a DAQ channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Dataset name.
    pub name: String,
    /// UDUNITS unit.
    pub units: &'static str,
    /// CF long name.
    pub long_name: String,
    /// Values per recorded step.
    pub values: Vec<f64>,
    /// A sensor reading (measurement noise applies) rather than a reference quantity of the
    /// simulation (mesh force, the profile's operating state: noise-free labels).
    pub measured: bool,
}

/// Coordinate names and units, in the order of `Record::q`.
const DOFS: [(&str, &str, &str); NDOF] = [
    ("theta_p", "rad", "pinion torsional vibration angle"),
    ("theta_g", "rad", "gear torsional vibration angle"),
    ("z_p", "m", "pinion centre along the line of action"),
    ("z_g", "m", "gear centre along the line of action"),
    ("x_p", "m", "pinion centre off the line of action"),
    ("x_g", "m", "gear centre off the line of action"),
];

/// The bearing channels: (suffix, coordinate index, long name).
const BEARINGS: [(&str, usize, &str); 4] = [
    ("p_z", 2, "pinion bearing housing, line of action (z)"),
    (
        "p_x",
        4,
        "pinion bearing housing, off the line of action (x)",
    ),
    ("g_z", 3, "gear bearing housing, line of action (z)"),
    ("g_x", 5, "gear bearing housing, off the line of action (x)"),
];

/// Velocities `v_<dof>` and accelerations `a_<dof>` of the six coordinates (the integrator's
/// v and a after each step) and the housing accelerations `housing_acc_<p|g>_<z|x>`.
///
/// Transfer model (first model, rigid housing at the bearing): the plant has no housing
/// degree of freedom; each bearing spring k_b (with its damper c_b) stands for the bearing and
/// its support together, and the accelerometer is taken as rigidly joined to the shaft centre
/// at the bearing, so the housing acceleration along z (LOA) or x (OLOA) is the shaft
/// centre's translational acceleration there (m/s^2). The force that path transmits to the
/// housing is [`bearing_channels`]'s `bearing_force_*` (N), the input of any housing transfer
/// function a user applies afterwards (e.g. a_h = F_b / m_h for an effective housing mass).
pub fn motion_channels(r: &Record) -> Vec<Channel> {
    let mut out = Vec::with_capacity(2 * NDOF + BEARINGS.len());
    // (prefix, what, units of an angle / a length, the record's series)
    type Series = fn(&Record, usize) -> Vec<f64>;
    let kinds: [(&str, &str, [&'static str; 2], Series); 2] = [
        ("v", "velocity", ["rad/s", "m/s"], Record::velocity),
        (
            "a",
            "acceleration",
            ["rad/s^2", "m/s^2"],
            Record::acceleration,
        ),
    ];
    for (prefix, kind, units, series) in kinds {
        for (i, (dof, unit, what)) in DOFS.iter().enumerate() {
            out.push(Channel {
                name: format!("{prefix}_{dof}"),
                units: units[usize::from(*unit != "rad")],
                long_name: format!("{kind} of the {what} (integrator state)"),
                values: series(r, i),
                measured: true,
            });
        }
    }
    for (suffix, i, what) in BEARINGS {
        out.push(Channel {
            name: format!("housing_acc_{suffix}"),
            units: "m/s^2",
            long_name: format!(
                "{what} acceleration (rigid housing: the shaft centre's acceleration)"
            ),
            values: r.acceleration(i),
            measured: true,
        });
    }
    out
}

/// The forces the bearings transmit to the housing, `bearing_force_<p|g>_<z|x>` = k_b q + c_b v
/// (N; the reaction of the bearing spring and damper of eqs. 1c-1f on the housing, positive
/// along +z / +x), from the recorded q and v and the plant's bearing stiffness and damping.
pub fn bearing_channels(r: &Record, plant: &Plant) -> Vec<Channel> {
    BEARINGS
        .iter()
        .map(|&(suffix, i, what)| Channel {
            name: format!("bearing_force_{suffix}"),
            units: "N",
            long_name: format!("force transmitted to the {what}: k_b q + c_b v"),
            values: r
                .q
                .iter()
                .zip(&r.v)
                .map(|(q, v)| plant.k[i] * q[i] + plant.c[i] * v[i])
                .collect(),
            measured: true,
        })
        .collect()
}

/// Channels of [`daq_channels`]: 6 displacements, dte, 6 velocities, 6 accelerations, 4
/// housing accelerations, 4 bearing forces (measured) and the mesh force (reference).
pub const DAQ_CHANNELS: usize = 6 + 1 + 6 + 6 + 4 + 4 + 1;
/// The references [`daq_channels`] adds for a profile run: speed, torque, shaft angle.
pub const DAQ_PROFILE_CHANNELS: usize = 3;

/// The channels a DAQ records (`daq/` group): the six displacements, dte, velocities,
/// accelerations, housing accelerations and bearing forces (measured), and the mesh force and
/// a profile's speed, torque and shaft angle (references, noise-free).
pub fn daq_channels(r: &Record, plant: &Plant) -> Vec<Channel> {
    let mut out: Vec<Channel> = DOFS
        .iter()
        .enumerate()
        .map(|(i, (dof, unit, what))| Channel {
            name: dof.to_string(),
            units: unit,
            long_name: format!("displacement of the {what}"),
            values: r.coordinate(i),
            measured: true,
        })
        .collect();
    out.push(Channel {
        name: "dte".into(),
        units: "m",
        long_name: "dynamic transmission error (includes the backlash)".into(),
        values: r.dte.clone(),
        measured: true,
    });
    out.extend(motion_channels(r));
    out.extend(bearing_channels(r, plant));
    let mut reference = |name: &str, units: &'static str, long_name: &str, v: &[f64]| {
        out.push(Channel {
            name: name.into(),
            units,
            long_name: long_name.into(),
            values: v.to_vec(),
            measured: false,
        })
    };
    reference(
        "mesh_force",
        "N",
        "total mesh force (reference)",
        &r.mesh_force,
    );
    if !r.speed_rpm.is_empty() {
        reference(
            "speed",
            "rpm",
            "pinion speed of the profile (reference)",
            &r.speed_rpm,
        );
        reference(
            "torque",
            "N m",
            "pinion torque of the profile (reference)",
            &r.torque_n_m,
        );
        reference(
            "shaft_angle",
            "rad",
            "prescribed pinion rotation (reference, order tracking)",
            &r.shaft_angle_rad,
        );
    }
    out
}

/// What `simulate --sample-rate` asks of the run file's `daq/` group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DaqOptions {
    /// DAQ sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Measurement noise on the measured channels: (SNR in dB, seed).
    pub noise: Option<(f64, u64)>,
}

/// Errors of the run file with a DAQ group.
#[derive(Debug, thiserror::Error)]
pub enum RunFileError {
    /// Writing the file.
    #[error(transparent)]
    H5(#[from] H5Error),
    /// Resampling or noise.
    #[error("DAQ channels: {0}")]
    Daq(#[from] ResampleError),
}

/// The DAQ channels of `sim` resampled to `opts.sample_rate_hz` (anti-aliasing filter of
/// `analysis::resample`) with noise on the measured ones; the resampler (times, rate) and
/// the noise standard deviation of each channel (0 without noise).
pub fn daq_record(
    sim: &Simulation,
    opts: &DaqOptions,
) -> Result<(Resampler, Vec<(Channel, f64)>), ResampleError> {
    let r = &sim.record;
    let t0 = r.t.first().copied().unwrap_or(0.0);
    let rs = Resampler::new(t0, sim.settings.dt_s(), r.t.len(), opts.sample_rate_hz)?;
    let channels = daq_channels(r, &sim.plant);
    let inputs: Vec<&[f64]> = channels.iter().map(|c| c.values.as_slice()).collect();
    let resampled = rs.apply(&inputs)?;
    let mut out = Vec::with_capacity(channels.len());
    for (c, mut values) in channels.iter().zip(resampled) {
        let sigma = match opts.noise {
            Some((snr_db, seed)) if c.measured => {
                add_noise(&mut values, snr_db, seed, stream_of(&c.name))?
            }
            _ => 0.0,
        };
        out.push((
            Channel {
                name: c.name.clone(),
                units: c.units,
                long_name: c.long_name.clone(),
                values,
                measured: c.measured,
            },
            sigma,
        ));
    }
    Ok((rs, out))
}

/// The `daq/` group of a run file (docs/schema.md, "DAQ group").
fn put_daq(w: &mut H5Writer, sim: &Simulation, opts: &DaqOptions) -> Result<(), RunFileError> {
    let (rs, channels) = daq_record(sim, opts)?;
    let n = rs.len();
    w.group("daq")?;
    w.attr_f64("daq", "sample_rate_hz", rs.rate_hz())?;
    w.attr_str("daq", "filter", &filter_description())?;
    w.attr_f64("daq", "filter_half_span_s", rs.half_span_s())?;
    match opts.noise {
        Some((snr_db, seed)) => {
            w.attr_f64("daq", "noise_snr_db", snr_db)?;
            w.attr_i64("daq", "noise_seed", seed as i64)?;
            w.attr_str(
                "daq",
                "noise",
 "white Gaussian per measured channel, variance = the channel's power about its mean / 10^(SNR/10); xoshiro256** seeded by SplitMix64 from (seed, FNV-1a of the channel name), Box-Muller",
            )?;
        }
        None => w.attr_str("daq", "noise", "none")?,
    }
    w.dataset_f64("daq/time", &rs.times(), &[n], "s")?;
    w.coordinate("daq/time", "DAQ sample time (k / sample_rate_hz)")?;
    for (c, sigma) in channels {
        let path = format!("daq/{}", c.name);
        w.dataset_f64(&path, &c.values, &[n], c.units)?;
        w.dims(&path, &["daq/time"], &c.long_name)?;
        if c.measured {
            w.attr_f64(&path, "noise_std", sigma)?;
        }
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
    simulation_h5(cfg, sim, map_hash)?.write_atomic(path)
}

/// [`write_simulation_h5`] with the `daq/` group of `daq` (resampled channels, noise).
pub fn write_simulation_daq_h5(
    path: &Path,
    cfg: &Config,
    sim: &Simulation,
    map_hash: &str,
    daq: &DaqOptions,
) -> Result<(), RunFileError> {
    let mut w = simulation_h5(cfg, sim, map_hash)?;
    put_daq(&mut w, sim, daq)?;
    Ok(w.write_atomic(path)?)
}

/// The run file of `sim` in memory.
fn simulation_h5(cfg: &Config, sim: &Simulation, map_hash: &str) -> Result<H5Writer, H5Error> {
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
    let n = sim.record.t.len();
    for c in bearing_channels(&sim.record, &sim.plant) {
        w.dataset_f64(&c.name, &c.values, &[n], c.units)?;
        w.dims(&c.name, &["time"], &c.long_name)?;
    }
    Ok(w)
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

/// The first columns of the run CSV with their units (docs/schema.md, "Run CSV"): the
/// record's own series; [`simulation_csv`] appends the sensor channels.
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

/// The CSV column suffix of a UDUNITS unit (`m/s^2` -> `m_per_s2`, `N` -> `n`).
fn unit_suffix(units: &str) -> String {
    units
        .to_lowercase()
        .replace("/", "_per_")
        .replace("^", "")
        .replace(' ', "_")
}

/// CSV of the recorded window (one row per step) after the provenance `header`: the
/// [`SIMULATION_CSV_COLUMNS`], then the sensor channels of the run file (velocities,
/// accelerations, housing accelerations, bearing forces; [`motion_channels`],
/// [`bearing_channels`]) and a profile run's speed, torque and shaft angle, each column
/// name ending in its unit.
pub fn simulation_csv(header: &CsvHeader, sim: &Simulation) -> String {
    use std::fmt::Write as _;
    let r = &sim.record;
    let mut extra: Vec<Channel> = motion_channels(r);
    extra.extend(bearing_channels(r, &sim.plant));
    if !r.speed_rpm.is_empty() {
        for (name, units, v) in [
            ("speed", "rpm", &r.speed_rpm),
            ("torque", "N m", &r.torque_n_m),
            ("shaft_angle", "rad", &r.shaft_angle_rad),
        ] {
            extra.push(Channel {
                name: name.into(),
                units,
                long_name: String::new(),
                values: v.clone(),
                measured: false,
            });
        }
    }
    let names: Vec<String> = extra
        .iter()
        .map(|c| format!("{}_{}", c.name, unit_suffix(c.units)))
        .collect();
    let mut columns: Vec<(&str, &str)> = SIMULATION_CSV_COLUMNS.to_vec();
    columns.extend(
        names
            .iter()
            .map(String::as_str)
            .zip(extra.iter().map(|c| c.units)),
    );
    let mut out = header.render(&columns);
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
            .chain(extra.iter().map(|c| &c.values[i]))
        {
            let _ = write!(out, ",{v:.9e}");
        }
        out.push('\n');
    }
    out
}
