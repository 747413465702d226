//! The dataset specification (`tribogear dataset --spec FILE`): the grid of labelled runs
//! (crack severities x operating points or profiles x models x repeats x noise seeds), the
//! window each run records, and what each run file holds (channels, sample rate, noise).
//! Every key is checked here, before anything runs; an error names the key, the value and
//! the valid range. Paths in a spec are relative to the spec file. Schema and an example:
//! docs/dataset.md, configs/datasets/.

use crate::config::ContactModel;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Most repeats (windows) per simulation.
pub const MAX_REPEATS: usize = 100_000;

/// A dataset spec as parsed from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Base configuration (relative to the spec; default: the built-in paper case).
    #[serde(default)]
    pub config: Option<PathBuf>,
    /// Contact map (relative to the spec; default: the configuration's default map).
    #[serde(default)]
    pub maps: Option<PathBuf>,
    /// The grid of labels.
    pub grid: GridSpec,
    /// What each run records.
    #[serde(default)]
    pub window: WindowSpec,
    /// What each run file holds.
    #[serde(default)]
    pub output: OutputSpec,
}

/// The label grid. Constant operating points are every `speeds_rpm` x `torques_n_m`
/// (either defaults to the configuration's operating point), profiles come after them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Contact models.
    pub models: Vec<ContactModel>,
    /// Crack severities (fraction of the severity reference, `crack.severity`).
    pub cracks: Vec<f64>,
    /// Constant pinion speeds (rpm).
    #[serde(default)]
    pub speeds_rpm: Vec<f64>,
    /// Constant pinion torques (N m).
    #[serde(default)]
    pub torques_n_m: Vec<f64>,
    /// Operating profiles (TOML or CSV, `dynamics::profile`), each recorded whole.
    #[serde(default)]
    pub profiles: Vec<PathBuf>,
    /// Seeds of the measurement noise (needs `output.noise_snr_db`; default `[0]` then).
    #[serde(default)]
    pub noise_seeds: Vec<u64>,
    /// Consecutive windows recorded from each constant-speed simulation (default 1).
    #[serde(default = "one")]
    pub repeats: usize,
}

fn one() -> usize {
    1
}

/// The recorded window of a constant-speed run (a profile run records its whole profile).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowSpec {
    /// Length of each window (s).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Length of each window in pinion revolutions (instead of `duration_s`; default: the
    /// configuration's `simulation.revolutions`).
    #[serde(default)]
    pub revolutions: Option<f64>,
}

/// The channels of each run file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// DAQ sample rate (Hz): channels resampled through the anti-aliasing filter of
    /// `analysis::resample`; default: the simulation's own step rate, not resampled.
    #[serde(default)]
    pub sample_rate_hz: Option<f64>,
    /// Measurement noise on the measured channels at this SNR (dB, power about the mean).
    #[serde(default)]
    pub noise_snr_db: Option<f64>,
    /// Channels written (names of `output::daq_channels`; default: all of them).
    #[serde(default)]
    pub channels: Option<Vec<String>>,
}

/// A spec key out of its range, or a spec that does not parse.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// TOML syntax or an unknown key.
    #[error("dataset spec {source_name}: {message}")]
    Parse {
        /// File name.
        source_name: String,
        /// Parser message.
        message: String,
    },
    /// A value out of range.
    #[error("dataset spec {source_name}: {key} = {value}: {range}")]
    Range {
        /// File name.
        source_name: String,
        /// The key (`grid.cracks[2]`).
        key: String,
        /// The value as given.
        value: String,
        /// The valid range.
        range: String,
    },
}

impl Spec {
    /// Parse and check TOML text (`source_name` names it in errors).
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, SpecError> {
        let spec: Spec = toml::from_str(text).map_err(|e| SpecError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string().lines().take(6).collect::<Vec<_>>().join(" "),
        })?;
        spec.validate(source_name)?;
        Ok(spec)
    }

    /// Check every key against its range (the first error found).
    pub fn validate(&self, source_name: &str) -> Result<(), SpecError> {
        let err = |key: String, value: String, range: &str| SpecError::Range {
            source_name: source_name.to_string(),
            key,
            value,
            range: range.to_string(),
        };
        let g = &self.grid;
        if g.models.is_empty() {
            return Err(err("grid.models".into(), "[]".into(), "at least one model"));
        }
        for (i, m) in g.models.iter().enumerate() {
            if g.models[..i].contains(m) {
                return Err(err(
                    format!("grid.models[{i}]"),
                    m.to_string(),
                    "each model once",
                ));
            }
        }
        let list = |key: &str, v: &[f64], lo: f64, hi: f64, what: &str, may_be_empty: bool| {
            if v.is_empty() && !may_be_empty {
                return Err(err(key.into(), "[]".into(), "at least one value"));
            }
            for (i, x) in v.iter().enumerate() {
                if !(x.is_finite() && *x >= lo && *x <= hi) {
                    return Err(err(format!("{key}[{i}]"), x.to_string(), what));
                }
                if v[..i].contains(x) {
                    return Err(err(format!("{key}[{i}]"), x.to_string(), "each value once"));
                }
            }
            Ok(())
        };
        list(
            "grid.cracks",
            &g.cracks,
            0.0,
            1.0,
            "a finite crack severity in [0, 1] (the configuration checks it against the severity reference)",
            false,
        )?;
        list(
            "grid.speeds_rpm",
            &g.speeds_rpm,
            1e-3,
            1e6,
            "a finite pinion speed in [1e-3, 1e6] rpm",
            true,
        )?;
        list(
            "grid.torques_n_m",
            &g.torques_n_m,
            1e-6,
            1e9,
            "a finite pinion torque in [1e-6, 1e9] N m",
            true,
        )?;
        for (i, p) in g.profiles.iter().enumerate() {
            let s = p.to_string_lossy();
            if s.is_empty() || s.contains([',', '"', '\n']) {
                return Err(err(
                    format!("grid.profiles[{i}]"),
                    format!("{s:?}"),
                    "a non-empty file path without commas, quotes or line breaks (it labels the index table)",
                ));
            }
            if g.profiles[..i].contains(p) {
                return Err(err(
                    format!("grid.profiles[{i}]"),
                    format!("{s:?}"),
                    "each profile once",
                ));
            }
        }
        if !(1..=MAX_REPEATS).contains(&g.repeats) {
            return Err(err(
                "grid.repeats".into(),
                g.repeats.to_string(),
                &format!("an integer in [1, {MAX_REPEATS}]"),
            ));
        }
        if g.repeats > 1 && !g.profiles.is_empty() {
            return Err(err(
                "grid.repeats".into(),
                g.repeats.to_string(),
                "1 when the grid has profiles (a profile is recorded whole, once)",
            ));
        }
        for (i, s) in g.noise_seeds.iter().enumerate() {
            if *s > i64::MAX as u64 {
                return Err(err(
                    format!("grid.noise_seeds[{i}]"),
                    s.to_string(),
                    &format!("[0, {}]", i64::MAX),
                ));
            }
            if g.noise_seeds[..i].contains(s) {
                return Err(err(
                    format!("grid.noise_seeds[{i}]"),
                    s.to_string(),
                    "each seed once",
                ));
            }
        }
        let o = &self.output;
        if !g.noise_seeds.is_empty() && o.noise_snr_db.is_none() {
            return Err(err(
                "grid.noise_seeds".into(),
                format!("{:?}", g.noise_seeds),
                "needs output.noise_snr_db (the noise level the seeds draw)",
            ));
        }
        if let Some(snr) = o.noise_snr_db {
            if !(snr.is_finite() && (-100.0..=300.0).contains(&snr)) {
                return Err(err(
                    "output.noise_snr_db".into(),
                    snr.to_string(),
                    "a finite number in [-100, 300] dB",
                ));
            }
        }
        if let Some(fs) = o.sample_rate_hz {
            if !(fs.is_finite() && (1.0..=1e9).contains(&fs)) {
                return Err(err(
                    "output.sample_rate_hz".into(),
                    fs.to_string(),
                    "a finite rate in [1, 1e9] Hz, at most each simulation's step rate",
                ));
            }
        }
        if let Some(ch) = &o.channels {
            if ch.is_empty() {
                return Err(err(
                    "output.channels".into(),
                    "[]".into(),
                    "at least one channel (or leave the key out: all)",
                ));
            }
            for (i, c) in ch.iter().enumerate() {
                if ch[..i].contains(c) {
                    return Err(err(
                        format!("output.channels[{i}]"),
                        format!("{c:?}"),
                        "each channel once",
                    ));
                }
            }
        }
        let w = &self.window;
        match (w.duration_s, w.revolutions) {
            (Some(d), Some(r)) => {
                return Err(err(
                    "window".into(),
                    format!("duration_s = {d}, revolutions = {r}"),
                    "one of duration_s and revolutions",
                ))
            }
            (Some(x), None) | (None, Some(x)) if !(x.is_finite() && x > 0.0 && x <= 1e6) => {
                let key = if w.duration_s.is_some() {
                    "window.duration_s"
                } else {
                    "window.revolutions"
                };
                return Err(err(
                    key.into(),
                    x.to_string(),
                    "a finite number in (0, 1e6]",
                ));
            }
            _ => {}
        }
        if g.speeds_rpm.is_empty()
            && g.torques_n_m.is_empty()
            && !g.profiles.is_empty()
            && w != &WindowSpec::default()
        {
            return Err(err(
                "window".into(),
                format!("{w:?}"),
                "no window with profiles only (a profile is recorded whole)",
            ));
        }
        Ok(())
    }

    /// The noise seeds of each operating point: the grid's, `[0]` when noise is asked for
    /// without seeds, or one noise-free run (`None`).
    pub fn seeds(&self) -> Vec<Option<u64>> {
        match (self.output.noise_snr_db, self.grid.noise_seeds.is_empty()) {
            (None, _) => vec![None],
            (Some(_), true) => vec![Some(0)],
            (Some(_), false) => self.grid.noise_seeds.iter().map(|s| Some(*s)).collect(),
        }
    }
}
