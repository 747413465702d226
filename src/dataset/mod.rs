//! Labelled datasets for fault-diagnosis research (`tribogear dataset`): a grid of runs
//! over crack severity, operating point or profile, contact model, repeat and noise seed,
//! each written as one HDF5 file of sensor channels (`runs/run-NNNNNN.h5`, the layout of a
//! run file's `daq/` group: a `time` coordinate and one 1-D variable per channel), an index
//! table with the labels and the file of every run (`index.csv`) and a manifest
//! (`manifest.json`: the spec, the resolved configuration, the map's hash, the program).
//!
//! Why one file per run: runs finish in any order on any number of threads or cluster
//! tasks, a finished run is never redone (a file exists only when complete: temporary
//! name, then rename), a shard needs no coordination with the others, and a reader opens
//! any run alone (`xarray.open_dataset(file, engine="h5netcdf")`). docs/dataset.md has the
//! layout and the measured sizes.
//!
//! Order of the grid (the run number): models, then cracks, then operating points (the
//! constant speeds x torques, speed varying slower, then the profiles), then repeats, then
//! noise seeds (fastest). One simulation serves all repeats and seeds of an operating
//! point: its record is cut into `grid.repeats` consecutive windows and each window gets
//! its noise. Shards (`--shard I/N`) take every N-th simulation.

pub mod index;
mod run;
pub mod spec;

pub use index::{merge, read_index, write_index, IndexRow, MergeSummary};
pub use run::{run_dataset, RunStats};
pub use spec::{Spec, SpecError};

use crate::config::{Config, ContactModel};
use crate::dynamics::case::CaseError;
use crate::dynamics::profile::{Profile, ProfileError};
use crate::error::ConfigError;
use crate::maps::ContactMap;
use crate::provenance::{GIT_COMMIT, VERSION};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Errors of a dataset: its spec, a case, a file.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// The spec.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// Reading an input named by the spec.
    #[error("reading {path}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The base configuration.
    #[error("configuration of the dataset")]
    Config(#[from] ConfigError),
    /// A profile of the grid.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// A simulation's configuration is out of range.
    #[error("simulation {sim} ({label})")]
    CaseConfig {
        /// Simulation index.
        sim: usize,
        /// Its labels.
        label: String,
        /// Why.
        #[source]
        source: ConfigError,
    },
    /// A simulation does not fit the map, the sample rate or the channels.
    #[error("simulation {sim} ({label}): {message}")]
    Case {
        /// Simulation index.
        sim: usize,
        /// Its labels.
        label: String,
        /// Why.
        message: String,
    },
    /// A simulation failed.
    #[error("simulation {sim} ({label})")]
    Simulate {
        /// Simulation index.
        sim: usize,
        /// Its labels.
        label: String,
        /// Why.
        #[source]
        source: Box<CaseError>,
    },
    /// Writing or reading a file.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The output folder holds another dataset.
    #[error("{dir} holds another dataset (manifest hash {found}, this spec's {expected}): the runs there belong to another spec, configuration, map or program; choose another --out")]
    Foreign {
        /// The folder.
        dir: PathBuf,
        /// Its manifest's dataset hash.
        found: String,
        /// Ours.
        expected: String,
    },
    /// Shard indexes that do not join.
    #[error("dataset merge {dir}: {message}")]
    Merge {
        /// The folder.
        dir: PathBuf,
        /// Why.
        message: String,
    },
}

/// How a simulation is driven: a constant operating point or a profile.
#[derive(Debug, Clone)]
pub enum Drive {
    /// Constant pinion speed (rpm) and torque (N m).
    Constant {
        /// Pinion speed (rpm).
        speed_rpm: f64,
        /// Pinion torque (N m).
        torque_n_m: f64,
    },
    /// An operating profile, recorded whole.
    Profile {
        /// The path as the spec gives it (the index table's `profile` label).
        label: String,
        /// The profile.
        profile: Arc<Profile>,
    },
}

/// One simulation of the grid: the repeats and noise seeds of one operating point.
#[derive(Debug, Clone)]
pub struct SimCase {
    /// Index in the whole grid.
    pub index: usize,
    /// Contact model.
    pub model: ContactModel,
    /// Crack severity.
    pub crack: f64,
    /// Operating point or profile.
    pub drive: Drive,
}

impl SimCase {
    /// "tdc, crack 0.7, 2400 rpm, 500 N m" or "..., profile P".
    pub fn label(&self) -> String {
        match &self.drive {
            Drive::Constant {
                speed_rpm,
                torque_n_m,
            } => format!(
                "{}, crack {}, {speed_rpm} rpm, {torque_n_m} N m",
                self.model, self.crack
            ),
            Drive::Profile { label, .. } => {
                format!("{}, crack {}, profile {label}", self.model, self.crack)
            }
        }
    }

    /// (min, max) speed (rpm) and torque (N m) of the drive.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        match &self.drive {
            Drive::Constant {
                speed_rpm,
                torque_n_m,
            } => ((*speed_rpm, *speed_rpm), (*torque_n_m, *torque_n_m)),
            Drive::Profile { profile, .. } => {
                (profile.speed_range_rpm(), profile.torque_range_n_m())
            }
        }
    }

    /// The configuration of this simulation: `base` with its model, crack and operating
    /// point (a profile: its first speed and torque) and the recorded `revolutions`.
    pub fn config(&self, base: &Config, revolutions: f64) -> Config {
        let mut c = base.clone();
        c.simulation.model = self.model;
        c.crack.severity = self.crack;
        let (speed, torque) = match &self.drive {
            Drive::Constant {
                speed_rpm,
                torque_n_m,
            } => (*speed_rpm, *torque_n_m),
            Drive::Profile { profile, .. } => {
                let p = profile.points()[0];
                (p.speed_rpm, p.torque_n_m)
            }
        };
        c.operating.pinion_speed_rpm = speed;
        c.operating.pinion_torque_n_m = torque;
        c.simulation.revolutions = revolutions;
        c
    }
}

/// A spec with everything it names read: the base configuration and the profiles.
#[derive(Debug, Clone)]
pub struct LoadedSpec {
    /// The spec.
    pub spec: Spec,
    /// Its text (hashed into the dataset's identity and kept in the manifest).
    pub text: String,
    /// Where it was read from.
    pub path: PathBuf,
    /// The base configuration.
    pub config: Config,
    /// The configuration file (resolved against the spec's folder), if any.
    pub config_path: Option<PathBuf>,
    /// The map file the spec names (resolved), if any.
    pub maps_path: Option<PathBuf>,
    /// The profiles, in the grid's order.
    pub profiles: Vec<Arc<Profile>>,
}

/// Read the spec at `path` and the files it names (relative to its folder).
pub fn load_spec(path: &Path) -> Result<LoadedSpec, DatasetError> {
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|source| DatasetError::Read {
            path: p.to_path_buf(),
            source,
        })
    };
    let text = read(path)?;
    let spec = Spec::from_toml_str(&text, &path.display().to_string())?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let resolve = |p: &Path| {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            dir.join(p)
        }
    };
    let config_path = spec.config.as_deref().map(resolve);
    let config = match &config_path {
        None => Config::paper(),
        Some(p) => Config::from_toml_str(&read(p)?, &p.display().to_string())?,
    };
    let mut profiles = Vec::new();
    for p in &spec.grid.profiles {
        let p = resolve(p);
        let name = p.display().to_string();
        let t = read(&p)?;
        let prof = if p.extension().is_some_and(|e| e == "csv") {
            Profile::from_csv_str(&t, &name)?
        } else {
            Profile::from_toml_str(&t, &name)?
        };
        profiles.push(Arc::new(prof));
    }
    Ok(LoadedSpec {
        maps_path: spec.maps.as_deref().map(resolve),
        spec,
        text,
        path: path.to_path_buf(),
        config,
        config_path,
        profiles,
    })
}

/// The channel written to every run file: name, unit and long name (from
/// `output::daq_channels`).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ChannelInfo {
    /// Dataset name.
    pub name: String,
    /// UDUNITS unit.
    pub units: String,
    /// CF long name.
    pub long_name: String,
    /// A sensor reading (noise applies) or a noise-free reference.
    pub measured: bool,
}

/// The channels `output::daq_channels` offers, with or without a profile's references.
fn offered_channels(cfg: &Config, profile: bool) -> Result<Vec<ChannelInfo>, DatasetError> {
    let pair = crate::geometry::GearPair::from_config(cfg).map_err(|e| DatasetError::Case {
        sim: 0,
        label: "base configuration".into(),
        message: e.to_string(),
    })?;
    let plant = crate::dynamics::laws::plant_from_config(cfg, &pair, 1.0);
    let mut r = crate::dynamics::run::Record::default();
    if profile {
        r.speed_rpm.push(0.0);
    }
    Ok(crate::output::daq_channels(&r, &plant)
        .into_iter()
        .map(|c| ChannelInfo {
            name: c.name,
            units: c.units.to_string(),
            long_name: c.long_name,
            measured: c.measured,
        })
        .collect())
}

/// A dataset ready to run: its simulations checked against the configuration, the map, the
/// sample rate and the channels.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// The spec and its inputs.
    pub loaded: LoadedSpec,
    /// The map's path as given (`"none"` without one) and physics hash.
    pub map_path: String,
    /// Physics hash of the map (`"none"`).
    pub map_hash: String,
    /// The simulations, in grid order.
    pub sims: Vec<SimCase>,
    /// Noise seeds per window (`None`: no noise).
    pub seeds: Vec<Option<u64>>,
    /// Channels of constant-speed runs, and of profile runs.
    pub channels: Vec<ChannelInfo>,
    /// Channels of profile runs (the constant ones plus the references asked for).
    pub profile_channels: Vec<ChannelInfo>,
    /// Identity: blake3 of the spec, the profiles, the configuration, the map and the
    /// program (hex).
    pub hash: String,
    /// Warnings (a profile's torque clamped at the map's edge).
    pub warnings: Vec<String>,
}

impl Dataset {
    /// Plan the dataset of `loaded` on `map` (needed unless every model is `hertz`) stored
    /// at `map_path`; every simulation is checked here, before anything runs.
    pub fn new(
        loaded: LoadedSpec,
        map: Option<&ContactMap>,
        map_path: &str,
    ) -> Result<Self, DatasetError> {
        let spec = &loaded.spec;
        let g = &spec.grid;
        let cfg = &loaded.config;
        let mut drives = Vec::new();
        let has_constant =
            !g.speeds_rpm.is_empty() || !g.torques_n_m.is_empty() || g.profiles.is_empty();
        if has_constant {
            let speeds = if g.speeds_rpm.is_empty() {
                vec![cfg.operating.pinion_speed_rpm]
            } else {
                g.speeds_rpm.clone()
            };
            let torques = if g.torques_n_m.is_empty() {
                vec![cfg.operating.pinion_torque_n_m]
            } else {
                g.torques_n_m.clone()
            };
            for &speed_rpm in &speeds {
                for &torque_n_m in &torques {
                    drives.push(Drive::Constant {
                        speed_rpm,
                        torque_n_m,
                    });
                }
            }
        }
        for (p, prof) in g.profiles.iter().zip(&loaded.profiles) {
            drives.push(Drive::Profile {
                label: p.display().to_string(),
                profile: prof.clone(),
            });
        }
        let mut sims = Vec::new();
        for &model in &g.models {
            for &crack in &g.cracks {
                for drive in &drives {
                    sims.push(SimCase {
                        index: sims.len(),
                        model,
                        crack,
                        drive: drive.clone(),
                    });
                }
            }
        }
        // channels: the spec's (checked against what the runs offer) or all
        let constant_offer = offered_channels(cfg, false)?;
        let profile_offer = offered_channels(cfg, true)?;
        let pick = |offer: &[ChannelInfo],
                    profile: bool|
         -> Result<Vec<ChannelInfo>, DatasetError> {
            match &spec.output.channels {
                None => Ok(offer.to_vec()),
                Some(names) => names
                    .iter()
                    .enumerate()
                    .map(|(i, n)| {
                        offer.iter().find(|c| &c.name == n).cloned().ok_or_else(|| {
                            let valid: Vec<&str> = offer.iter().map(|c| c.name.as_str()).collect();
                            SpecError::Range {
                                source_name: loaded.path.display().to_string(),
                                key: format!("output.channels[{i}]"),
                                value: format!("{n:?}"),
                                range: format!(
                                    "a channel of {} runs: {}",
                                    if profile { "profile" } else { "constant-speed" },
                                    valid.join(", ")
                                ),
                            }
                            .into()
                        })
                    })
                    .collect(),
            }
        };
        let channels = if has_constant {
            pick(&constant_offer, false)?
        } else {
            Vec::new()
        };
        let profile_channels = if g.profiles.is_empty() {
            Vec::new()
        } else {
            pick(&profile_offer, true)?
        };
        let mut warnings = Vec::new();
        let needs_map = g.models.iter().any(|m| *m != ContactModel::Hertz);
        if needs_map && map.is_none() {
            return Err(DatasetError::Case {
                sim: 0,
                label: "the grid".into(),
                message: "its models need a contact map".into(),
            });
        }
        let base_radius_m = crate::geometry::GearPair::from_config(cfg)
            .map_err(|e| DatasetError::Case {
                sim: 0,
                label: "base configuration".into(),
                message: e.to_string(),
            })?
            .pinion
            .base_m;
        for s in &sims {
            let c = s.config(cfg, cfg.simulation.revolutions);
            let bad = |message: String| DatasetError::Case {
                sim: s.index,
                label: s.label(),
                message,
            };
            c.validate().map_err(|source| DatasetError::CaseConfig {
                sim: s.index,
                label: s.label(),
                source,
            })?;
            if let (Some(m), true) = (map, s.model != ContactModel::Hertz) {
                let cracks = &m.grid.cracks;
                let top = *cracks.last().expect("a map has a crack axis");
                if s.crack > top {
                    return Err(bad(format!(
                        "crack severity {} is beyond the map's crack axis [0, {top}]",
                        s.crack
                    )));
                }
                let speeds = if s.model == ContactModel::Tdc {
                    (
                        m.grid.speeds_rpm[0],
                        *m.grid.speeds_rpm.last().expect("speed axis"),
                    )
                } else {
                    (0.0, f64::INFINITY)
                };
                let load_max_n = *m.grid.loads_n.last().expect("load axis");
                let probe = match &s.drive {
                    Drive::Constant {
                        speed_rpm,
                        torque_n_m,
                    } => Profile::constant(*speed_rpm, *torque_n_m, 1.0)?,
                    Drive::Profile { profile, .. } => (**profile).clone(),
                };
                let clamp = cfg.maps.clamp;
                for w in probe
                    .fit_map(speeds, load_max_n, base_radius_m, clamp)
                    .map_err(|e| bad(e.to_string()))?
                {
                    warnings.push(format!("simulation {} ({}): {w}", s.index, s.label()));
                }
            }
            if let Some(fs) = spec.output.sample_rate_hz {
                let dt = window_plan(&loaded, s, cfg).dt_s;
                if fs > 1.0 / dt {
                    return Err(bad(format!(
                        "output.sample_rate_hz = {fs} is above the simulation's step rate {:.6} Hz (raise simulation.steps_per_mesh)",
                        1.0 / dt
                    )));
                }
            }
        }
        let seeds = spec.seeds();
        let map_hash = map
            .map(|m| m.provenance.physics_hash.clone())
            .unwrap_or_else(|| "none".into());
        let mut h = blake3::Hasher::new();
        for part in [
            loaded.text.as_str(),
            &cfg.canonical_toml(),
            &map_hash,
            VERSION,
            GIT_COMMIT,
        ] {
            h.update(part.as_bytes());
            h.update(&[0]);
        }
        for p in &loaded.profiles {
            h.update(
                serde_json::to_string(p.points())
                    .expect("points serialise")
                    .as_bytes(),
            );
        }
        Ok(Self {
            map_path: if map.is_some() {
                map_path.to_string()
            } else {
                "none".into()
            },
            map_hash,
            sims,
            seeds,
            channels,
            profile_channels,
            hash: h.finalize().to_hex().to_string(),
            warnings,
            loaded,
        })
    }

    /// Windows (repeats) per simulation.
    pub fn repeats(&self) -> usize {
        self.loaded.spec.grid.repeats
    }

    /// Runs per simulation (repeats x seeds).
    pub fn runs_per_sim(&self) -> usize {
        self.repeats() * self.seeds.len()
    }

    /// Runs of the whole grid.
    pub fn total_runs(&self) -> usize {
        self.sims.len() * self.runs_per_sim()
    }

    /// The simulations of shard `index` (0-based) of `parts`: every `parts`-th.
    pub fn shard(&self, index: usize, parts: usize) -> Vec<&SimCase> {
        self.sims
            .iter()
            .filter(|s| s.index % parts == index)
            .collect()
    }

    /// How simulation `s` is integrated and cut into windows.
    pub fn plan(&self, s: &SimCase) -> WindowPlan {
        window_plan(&self.loaded, s, &self.loaded.config)
    }

    /// Recorded steps of the longest simulation (for a memory budget).
    pub fn max_recorded_steps(&self) -> usize {
        self.sims
            .iter()
            .map(|s| self.plan(s).recorded_steps)
            .max()
            .unwrap_or(0)
    }

    /// The manifest (`manifest.json`).
    pub fn manifest(&self) -> Manifest {
        Manifest {
            format: "tribogear dataset manifest".into(),
            program: format!("tribogear {VERSION}"),
            git_commit: GIT_COMMIT.into(),
            dataset_hash: self.hash.clone(),
            spec_path: self.loaded.path.display().to_string(),
            spec_toml: self.loaded.text.clone(),
            config_hash: self.loaded.config.hash_hex(),
            config_toml: self.loaded.config.canonical_toml(),
            map_path: self.map_path.clone(),
            map_physics_hash: self.map_hash.clone(),
            simulations: self.sims.len(),
            runs: self.total_runs(),
            repeats: self.repeats(),
            noise_seeds: self.seeds.iter().flatten().copied().collect(),
            noise_snr_db: self.loaded.spec.output.noise_snr_db,
            sample_rate_hz: self.loaded.spec.output.sample_rate_hz,
            channels: self.channels.clone(),
            profile_channels: self.profile_channels.clone(),
            layout: "one HDF5 file per run, runs/run-NNNNNN.h5 (NNNNNN = the run number); index.csv: one row per run with its labels and file (docs/dataset.md)".into(),
            grid_order: "run = ((simulation * repeats) + repeat) * seeds + seed; simulation = (model * cracks + crack) * operating points + point; points: speeds x torques (torque fastest), then profiles".into(),
        }
    }
}

/// How one simulation runs and is cut into windows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowPlan {
    /// Time step (s).
    pub dt_s: f64,
    /// Revolutions the simulation records (constant speed; a profile: its whole length).
    pub revolutions: f64,
    /// Steps recorded.
    pub recorded_steps: usize,
    /// Samples per window (`None` for a profile: all the record gives).
    pub window_samples: Option<usize>,
}

fn window_plan(loaded: &LoadedSpec, s: &SimCase, cfg: &Config) -> WindowPlan {
    let spec = &loaded.spec;
    let per_rev = cfg.gear.teeth_pinion as f64 * cfg.simulation.steps_per_mesh as f64;
    match &s.drive {
        Drive::Profile { profile, .. } => {
            let st = crate::dynamics::case::profile_settings(cfg, profile);
            WindowPlan {
                dt_s: st.dt_s(),
                revolutions: st.revolutions,
                recorded_steps: (profile.duration_s() / st.dt_s()).round() as usize,
                window_samples: None,
            }
        }
        Drive::Constant { speed_rpm, .. } => {
            // the step of the simulation (`CaseSetup`'s settings at this speed)
            let dt_s = crate::dynamics::run::RunSettings {
                omega_pinion_rad_s: crate::geometry::rpm_to_rad_s(*speed_rpm),
                teeth_pinion: cfg.gear.teeth_pinion,
                steps_per_mesh: cfg.simulation.steps_per_mesh,
                transient_revolutions: 0.0,
                revolutions: 0.0,
            }
            .dt_s();
            let window_s = match (spec.window.duration_s, spec.window.revolutions) {
                (Some(d), _) => d,
                (None, Some(r)) => r * 60.0 / speed_rpm,
                (None, None) => cfg.simulation.revolutions * 60.0 / speed_rpm,
            };
            let repeats = spec.grid.repeats as f64;
            let (samples, steps) = match spec.output.sample_rate_hz {
                None => {
                    let m = (window_s / dt_s).round().max(1.0) as usize;
                    (m, m * spec.grid.repeats)
                }
                Some(fs) => {
                    let m = (window_s * fs).round().max(1.0) as usize;
                    // the filter loses its half span at each end; one DAQ period and two
                    // steps of slack for the rounding of the first DAQ sample time
                    let span = repeats * m as f64 / fs
                        + 2.0 * crate::analysis::resample::half_span_s(fs)
                        + 2.0 / fs;
                    (m, (span / dt_s).ceil() as usize + 2)
                }
            };
            WindowPlan {
                dt_s,
                revolutions: steps as f64 / per_rev,
                recorded_steps: steps,
                window_samples: Some(samples),
            }
        }
    }
}

/// `manifest.json` of a dataset folder.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Manifest {
    /// "tribogear dataset manifest".
    pub format: String,
    /// Program and version.
    pub program: String,
    /// Git commit of the program.
    pub git_commit: String,
    /// The dataset's identity ([`Dataset::hash`]).
    pub dataset_hash: String,
    /// The spec file as given.
    pub spec_path: String,
    /// The spec's text.
    pub spec_toml: String,
    /// Hash of the base configuration.
    pub config_hash: String,
    /// The base configuration (canonical TOML).
    pub config_toml: String,
    /// The map file.
    pub map_path: String,
    /// The map's physics hash.
    pub map_physics_hash: String,
    /// Simulations of the grid.
    pub simulations: usize,
    /// Runs of the grid.
    pub runs: usize,
    /// Windows per simulation.
    pub repeats: usize,
    /// Noise seeds (empty: no noise).
    pub noise_seeds: Vec<u64>,
    /// Noise level (dB).
    pub noise_snr_db: Option<f64>,
    /// DAQ rate (Hz; `None`: the step rate).
    pub sample_rate_hz: Option<f64>,
    /// Channels of constant-speed runs.
    pub channels: Vec<ChannelInfo>,
    /// Channels of profile runs.
    pub profile_channels: Vec<ChannelInfo>,
    /// How the folder is laid out.
    pub layout: String,
    /// How run numbers follow the grid.
    pub grid_order: String,
}
