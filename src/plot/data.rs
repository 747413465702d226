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
    /// Pinion speed (rpm; a profile run's configured speed, see the `speed` signal).
    pub speed_rpm: f64,
    /// Pinion torque (N m; NaN if absent).
    pub torque_n_m: f64,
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
            // `t` and its coordinate copy `time` (docs/schema.md) are the time axis, not signals
            if short.contains('/') || short == "t" || short == "time" {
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
            torque_n_m: attr_f("torque_n_m")
                .ok()
                .or_else(|| config.as_ref().map(|c| c.operating.pinion_torque_n_m))
                .unwrap_or(f64::NAN),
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

    /// The operating point: "2400 rpm, 500 N m" (a profile run: its speed range), "" if unknown.
    pub fn operating_label(&self) -> String {
        let speed = match self.signals.get("speed").map(|s| &s.data) {
            Some(v) if !v.is_empty() => {
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                if hi - lo > 0.5 {
                    format!("{:.0} → {:.0} rpm", v[0], v[v.len() - 1])
                } else {
                    format!("{lo:.0} rpm")
                }
            }
            _ if self.speed_rpm.is_finite() => format!("{:.0} rpm", self.speed_rpm),
            _ => String::new(),
        };
        let torque = self
            .torque_n_m
            .is_finite()
            .then(|| format!("{:.0} N m", self.torque_n_m));
        [Some(speed).filter(|s| !s.is_empty()), torque]
            .into_iter()
            .flatten()
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The case for a title: "TDC, crack 70 %, 2400 rpm, 500 N m".
    pub fn case_label(&self) -> String {
        let op = self.operating_label();
        if op.is_empty() {
            self.default_label()
        } else {
            format!("{}, {op}", self.default_label())
        }
    }

    /// Shaft angle of the pinion's rigid rotation at every sample (rad): the run's
    /// `shaft_angle` (profile runs), else the constant-speed rotation omega t.
    pub fn shaft_angle(&self) -> Vec<f64> {
        match self.signals.get("shaft_angle") {
            Some(a) if a.columns() == 1 => a.data.clone(),
            _ => {
                let w = std::f64::consts::TAU * self.f_pinion_hz();
                self.t.iter().map(|t| w * t).collect()
            }
        }
    }

    /// Times (s) at which the cracked tooth (pinion tooth 0) enters the mesh: the samples where
    /// one of the recorded pair slots starts to carry tooth 0's mesh position (`s`).
    pub fn crack_entries_s(&self) -> Result<Vec<f64>, PlotError> {
        let pair = self.gear_pair()?;
        let s = self.signal("s")?;
        let k = s.columns();
        let tol = 1e-9 * pair.n1n2_m.max(1e-3);
        let angle = self.shaft_angle();
        let mut out = Vec::new();
        // a pass under way at the start is an entry only if it began within a step and a half
        let step_travel = pair.pinion.base_m * angle.get(1).map_or(0.0, |a| a - angle[0]);
        let mut was_in = false;
        for (i, (&t, &th)) in self.t.iter().zip(&angle).enumerate() {
            let s0 = pair.tooth_position_m(0, th);
            let now_in = (0..k).any(|c| (s.data[i * k + c] - s0).abs() <= tol);
            let entered = if i == 0 {
                s0 <= pair.s_start_m + 1.5 * step_travel
            } else {
                !was_in
            };
            if now_in && entered {
                out.push(t);
            }
            was_in = now_in;
        }
        Ok(out)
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

/// Short-time amplitude spectrum: frames of `window` samples every `hop` samples, each with
/// its mean removed, a periodic Hann window and zero padding to `nfft`; amplitude
/// 2 |X_k| / sum w, so that a stationary tone on a bin keeps its amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct Stft {
    /// Centre of each frame (s from the first sample).
    pub t_s: Vec<f64>,
    /// Bin frequencies (Hz), 0 to Nyquist.
    pub freq_hz: Vec<f64>,
    /// Amplitudes (signal units), row-major by frame: `amplitude[frame * bins + k]`.
    pub amplitude: Vec<f64>,
}

impl Stft {
    /// Bins per frame.
    pub fn bins(&self) -> usize {
        self.freq_hz.len()
    }

    /// Amplitudes of frame `i`.
    pub fn frame(&self, i: usize) -> &[f64] {
        let b = self.bins();
        &self.amplitude[i * b..(i + 1) * b]
    }
}

/// Short-time Fourier transform of `x` sampled at `fs_hz` (see [`Stft`]). Refused (with the
/// numbers): `window` < 4 or longer than `x`, `hop` 0, `nfft` < `window`, `fs_hz` not > 0.
pub fn stft(
    x: &[f64],
    fs_hz: f64,
    window: usize,
    hop: usize,
    nfft: usize,
) -> Result<Stft, PlotError> {
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(PlotError::Data(format!(
            "sampling rate {fs_hz} Hz: must be > 0"
        )));
    }
    if window < 4 || window > x.len() {
        return Err(PlotError::Data(format!(
            "STFT window of {window} samples: need 4 to {} (the record's length)",
            x.len()
        )));
    }
    if hop == 0 || nfft < window {
        return Err(PlotError::Data(format!(
            "STFT hop {hop} and FFT length {nfft}: need hop >= 1 and FFT length >= the window \
             ({window})"
        )));
    }
    let tau = std::f64::consts::TAU;
    let hann: Vec<f64> = (0..window)
        .map(|i| (0.5 * tau * i as f64 / window as f64).sin().powi(2))
        .collect();
    let gain: f64 = hann.iter().sum();
    let plan = realfft::RealFftPlanner::<f64>::new().plan_fft_forward(nfft);
    let mut buf = plan.make_input_vec();
    let mut spec = plan.make_output_vec();
    let bins = spec.len();
    let frames = (x.len() - window) / hop + 1;
    let mut amplitude = Vec::with_capacity(frames * bins);
    let mut t_s = Vec::with_capacity(frames);
    for f in 0..frames {
        let seg = &x[f * hop..f * hop + window];
        let mean = seg.iter().sum::<f64>() / window as f64;
        buf.iter_mut().for_each(|b| *b = 0.0);
        for ((b, v), w) in buf.iter_mut().zip(seg).zip(&hann) {
            *b = (v - mean) * w;
        }
        plan.process(&mut buf, &mut spec)
            .map_err(|e| PlotError::Data(format!("FFT: {e}")))?;
        amplitude.extend(spec.iter().enumerate().map(|(k, c)| {
            let one_sided = if k == 0 { 1.0 } else { 2.0 };
            one_sided * c.norm() / gain
        }));
        t_s.push((f * hop) as f64 / fs_hz + 0.5 * window as f64 / fs_hz);
    }
    let freq_hz = (0..bins).map(|k| k as f64 * fs_hz / nfft as f64).collect();
    Ok(Stft {
        t_s,
        freq_hz,
        amplitude,
    })
}
