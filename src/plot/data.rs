//! Inputs of the figures: simulation records (a `simulate` output, or one group of a
//! check-mode file). The condition-indicator table of `sweep` is
//! [`crate::study::sweep::SweepRow`].

use super::PlotError;
use crate::config::Config;
use crate::io::h5::H5Reader;
use std::collections::BTreeMap;
use std::path::Path;

/// One stored signal: row-major values, shape and SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Values (SI), row-major.
    pub data: Vec<f64>,
    /// Shape: `[n]` or `[n, 2]` (per tooth-pair slot).
    pub shape: Vec<usize>,
    /// Units attribute ("m", "N", "s", "rad", "1").
    pub units: String,
}

impl Signal {
    /// Columns of the signal (1 for `[n]`, k for `[n, k]`).
    pub fn columns(&self) -> usize {
        self.shape.get(1).copied().unwrap_or(1).max(1)
    }

    /// Column `c` (all rows).
    pub fn column(&self, c: usize) -> Vec<f64> {
        let k = self.columns();
        self.data.iter().skip(c).step_by(k).copied().collect()
    }
}

/// A recorded simulation window, read whole.
#[derive(Debug, Clone)]
pub struct SimRecord {
    /// Where it came from, e.g. `run.h5` or `check.h5:coupled`.
    pub source: String,
    /// Contact model attribute ("tdc", ...), "" if absent.
    pub model: String,
    /// Crack severity attribute (NaN if absent).
    pub crack: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// The configuration the run used (from its `config_toml` attribute), if stored.
    pub config: Option<Config>,
    /// Time (s).
    pub t: Vec<f64>,
    /// Every f64 dataset of the group except `t`, by name.
    pub signals: BTreeMap<String, Signal>,
}

impl SimRecord {
    /// Read the simulate-style datasets under `group` (`""` = the root) of `path`.
    /// Attributes are taken from the group, else from the root.
    pub fn read(path: &Path, group: &str) -> Result<Self, PlotError> {
        let r = H5Reader::open(path)?;
        Self::from_reader(&r, group)
    }

    /// As [`SimRecord::read`], from an open file.
    pub fn from_reader(r: &H5Reader, group: &str) -> Result<Self, PlotError> {
        let g = group.trim_matches('/');
        let prefix = if g.is_empty() {
            String::new()
        } else {
            format!("{g}/")
        };
        let source = if g.is_empty() {
            r.path().display().to_string()
        } else {
            format!("{}:{g}", r.path().display())
        };
        let t_name = format!("{prefix}t");
        if !r.has(&t_name) {
            return Err(PlotError::Data(format!(
                "{source}: no dataset `t` (not a simulation record)"
            )));
        }
        let (t, _) = r.dataset_f64(&t_name)?;
        if t.is_empty() {
            return Err(PlotError::Data(format!(
                "{source}: the record holds no samples (`t` is empty)"
            )));
        }
        let mut signals = BTreeMap::new();
        for name in r.dataset_names() {
            let Some(short) = name.strip_prefix(&prefix) else {
                continue;
            };
            if short.contains('/') || short == "t" {
                continue;
            }
            let Ok((data, shape)) = r.dataset_f64(&name) else {
                continue; // flags and counters
            };
            if shape.first() != Some(&t.len()) {
                continue;
            }
            let units = r.units(&name).unwrap_or_default();
            signals.insert(short.to_string(), Signal { data, shape, units });
        }
        let obj = if g.is_empty() { "/" } else { g };
        let attr_f = |name: &str| r.attr_f64(obj, name).or_else(|_| r.attr_f64("/", name));
        let attr_s = |name: &str| r.attr_str(obj, name).or_else(|_| r.attr_str("/", name));
        let config = attr_s("config_toml")
            .ok()
            .and_then(|s| Config::from_toml_str(&s, &source).ok());
        let dt_s = attr_f("dt_s").ok().unwrap_or_else(|| {
            if t.len() > 1 {
                (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64
            } else {
                f64::NAN
            }
        });
        let speed_rpm = attr_f("speed_rpm")
            .ok()
            .or_else(|| config.as_ref().map(|c| c.operating.pinion_speed_rpm))
            .unwrap_or(f64::NAN);
        Ok(Self {
            source,
            model: attr_s("model").unwrap_or_default(),
            crack: attr_f("crack").unwrap_or(f64::NAN),
            speed_rpm,
            dt_s,
            config,
            t,
            signals,
        })
    }

    /// The signal `name`, or an error listing the available ones.
    pub fn signal(&self, name: &str) -> Result<&Signal, PlotError> {
        self.signals.get(name).ok_or_else(|| {
            PlotError::Data(format!(
                "{}: no signal `{name}` (available: {})",
                self.source,
                self.signals.keys().cloned().collect::<Vec<_>>().join(", ")
            ))
        })
    }

    /// Column `c` of `name` with the samples of an empty tooth-pair slot (mesh position `s`
    /// not finite) set to NaN, so that they leave gaps instead of drawing zeros; scalar
    /// signals unchanged.
    pub fn column_masked(&self, name: &str, c: usize) -> Result<Vec<f64>, PlotError> {
        let sig = self.signal(name)?;
        let mut v = sig.column(c);
        if sig.columns() > 1 && name != "s" {
            if let Some(s) = self
                .signals
                .get("s")
                .filter(|s| s.columns() == sig.columns())
            {
                for (x, p) in v.iter_mut().zip(s.column(c)) {
                    if !p.is_finite() {
                        *x = f64::NAN;
                    }
                }
            }
        }
        Ok(v)
    }

    /// The gear pair of the stored configuration (an error if the file stores none).
    pub fn gear_pair(&self) -> Result<crate::geometry::GearPair, PlotError> {
        let cfg = self.config.as_ref().ok_or_else(|| {
            PlotError::Data(format!(
                "{}: no stored configuration (config_toml)",
                self.source
            ))
        })?;
        Ok(crate::geometry::GearPair::from_config(cfg).map_err(crate::Error::from)?)
    }

    /// Pinion teeth (from the stored configuration; the paper's 42 if none is stored).
    pub fn teeth_pinion(&self) -> u32 {
        self.config
            .as_ref()
            .map(|c| c.gear.teeth_pinion)
            .unwrap_or_else(|| Config::paper().gear.teeth_pinion)
    }

    /// Pinion rotation frequency (Hz).
    pub fn f_pinion_hz(&self) -> f64 {
        self.speed_rpm / 60.0
    }

    /// Samples per pinion revolution (0 if the speed or step is unknown).
    pub fn samples_per_revolution(&self) -> usize {
        let n = 1.0 / (self.f_pinion_hz() * self.dt_s);
        if n.is_finite() && n > 0.0 {
            n.round() as usize
        } else {
            0
        }
    }

    /// Default legend text: "TDC, crack 70 %" from the attributes, else the source.
    pub fn default_label(&self) -> String {
        match (self.model.is_empty(), self.crack.is_finite()) {
            (false, true) => format!(
                "{}, crack {:.0} %",
                self.model.to_uppercase(),
                100.0 * self.crack
            ),
            (false, false) => self.model.to_uppercase(),
            (true, true) => format!("crack {:.0} %", 100.0 * self.crack),
            (true, false) => self.source.clone(),
        }
    }
}
