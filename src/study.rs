//! The paper's findings as tests on simulations, and their sensitivity to the values the
//! paper does not give (tracker issue 12). Pure study logic: the caller supplies the contact
//! maps (built or cached, with progress, by the CLI), this module runs the cases and judges.
//!
//! A finding is evaluated on DDC and TDC runs of the configured case at crack severities
//! 0, 0.35 and 0.7 (the paper's 0-70 %): see [`FINDINGS`] for each one's test.

pub mod report;
pub mod sweep;

use crate::analysis::spectrum::{amplitude_spectrum, Spectrum};
use crate::config::{Config, ContactModel, LimitLineShape, SeverityReference};
use crate::dynamics::case::{simulate_in, static_mesh_stiffness, CaseCache, CaseError};
use crate::dynamics::modes::{linearisation, RESONANCE_MIN_MESH_ENERGY};
use crate::dynamics::run::Record;
use crate::geometry::GearPair;
use crate::maps::ContactMap;
use crate::output::Summary;
use serde::Serialize;

/// Crack severities a finding is judged on.
pub const CRACKS: [f64; 3] = [0.0, 0.35, 0.7];

/// The paper's findings (section 4), by name, with the test applied.
pub const FINDINGS: [(&str, &str); 9] = [
    ("tdc_p2p_below_ddc_at_70", "DTE peak-to-peak at 70 %: TDC < DDC (paper 42.25 < 44.29 um)"),
    ("dte_rms_rises_with_crack_tdc", "TDC DTE RMS strictly rises over 0, 35, 70 %"),
    ("dte_rms_rises_with_crack_ddc", "DDC DTE RMS strictly rises over 0, 35, 70 %"),
    ("dte_kurtosis_rises_with_crack_tdc", "TDC DTE kurtosis strictly rises over 0, 35, 70 %"),
    ("dte_kurtosis_rises_with_crack_ddc", "DDC DTE kurtosis strictly rises over 0, 35, 70 %"),
    ("x_p_rms_higher_with_lubrication", "x_p RMS at 70 %: TDC > DDC"),
    ("x_p_kurtosis_higher_with_lubrication", "x_p kurtosis at 70 %: TDC > DDC"),
    (
        "clusters_near_resonance",
        "TDC DTE at 70 %: >= 5 non-harmonic peaks spaced by the pinion rate (+-2 Hz) within 15 % of a mesh mode",
    ),
    (
        "film_thicker_friction_lower_second_dtc",
        "TDC, cracked tooth in its second double-contact zone: mean film higher and mean friction coefficient magnitude lower at 70 % than at 0 %",
    ),
];

/// A frequency cluster: local spectral maxima in a band, mesh harmonics left out.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cluster {
    /// Band searched (Hz).
    pub band_hz: (f64, f64),
    /// Peaks (Hz).
    pub peaks_hz: Vec<f64>,
    /// Median spacing of neighbouring peaks (Hz): the sideband spacing.
    pub median_spacing_hz: f64,
    /// The strongest peak, the cluster's centre (Hz).
    pub strongest_hz: f64,
}

/// Amplitude at the bin nearest `f_hz`.
pub fn amplitude_at(s: &Spectrum, f_hz: f64) -> f64 {
    let df = s.freq_hz.get(1).copied().unwrap_or(1.0);
    let k = (f_hz / df).round() as usize;
    s.amplitude.get(k).copied().unwrap_or(f64::NAN)
}

/// Spectrum of the last whole revolutions of `x` sampled at `dt_s`.
pub fn revolution_spectrum(x: &[f64], dt_s: f64, f_pinion_hz: f64) -> Spectrum {
    let per_rev = (1.0 / (f_pinion_hz * dt_s)).round() as usize;
    let revs = (x.len() / per_rev.max(1)).max(1);
    let n = (revs * per_rev).min(x.len());
    amplitude_spectrum(&x[x.len() - n..], 1.0 / dt_s)
}

/// Local maxima of the spectrum inside `band`, mesh harmonics (k f_mesh, +-1.5 bins) left
/// out, above 5 % of the largest of them, and the median spacing of neighbouring ones (the
/// sideband spacing of a cluster); the strongest is the cluster's centre.
pub fn cluster(s: &Spectrum, band: (f64, f64), f_mesh_hz: f64) -> Option<Cluster> {
    let a = &s.amplitude;
    let df = s.freq_hz.get(1).copied().unwrap_or(1.0);
    let harmonic = |f: f64| {
        let k = (f / f_mesh_hz).round();
        k >= 1.0 && (f - k * f_mesh_hz).abs() <= 1.5 * df
    };
    let idx: Vec<usize> = (1..a.len().saturating_sub(1))
        .filter(|&k| s.freq_hz[k] >= band.0 && s.freq_hz[k] <= band.1 && !harmonic(s.freq_hz[k]))
        .collect();
    let top = idx.iter().map(|&k| a[k]).fold(0.0, f64::max);
    if top <= 0.0 {
        return None;
    }
    let peaks: Vec<usize> = idx
        .iter()
        .copied()
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= 0.05 * top)
        .collect();
    let strongest = *peaks.iter().max_by(|&&i, &&j| a[i].total_cmp(&a[j]))?;
    let mut gaps: Vec<f64> = peaks
        .windows(2)
        .map(|w| s.freq_hz[w[1]] - s.freq_hz[w[0]])
        .collect();
    gaps.sort_by(f64::total_cmp);
    Some(Cluster {
        band_hz: band,
        peaks_hz: peaks.iter().map(|&k| s.freq_hz[k]).collect(),
        median_spacing_hz: gaps.get(gaps.len() / 2).copied().unwrap_or(f64::NAN),
        strongest_hz: s.freq_hz[strongest],
    })
}

/// Indicators of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunIndicators {
    /// Contact model.
    pub model: ContactModel,
    /// Crack severity.
    pub crack: f64,
    /// DTE, z_p and x_p indicators (m; JSON keys `dte`, `z_p`, `x_p` as before).
    #[serde(flatten)]
    pub summary: Summary,
    /// Cracked tooth in its second double-contact zone: mean central film (m) and mean |mu|.
    pub second_dtc_film_m: f64,
    /// See `second_dtc_film_m`.
    pub second_dtc_mu: f64,
}

/// The findings of one configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Findings {
    /// Whether each of [`FINDINGS`] holds, in that order.
    pub holds: Vec<bool>,
    /// The runs they were judged on.
    pub runs: Vec<RunIndicators>,
    /// The TDC cluster at 70 % nearest a mesh mode, if any.
    pub cluster: Option<Cluster>,
}

/// Mean film and |mu| of the cracked tooth (pinion tooth 0, which enters at s_A at t = 0,
/// `GearMesh::theta0_rad` = 0) while it lies in its second double-contact zone
/// [s_A + p_b, s_E].
fn second_dtc(rec: &Record, pair: &GearPair, omega: f64) -> (f64, f64) {
    let (sa, se) = (pair.s_start_m, pair.s_end_m);
    let pb = pair.base_pitch_m;
    let (mut h, mut mu, mut n) = (0.0, 0.0, 0usize);
    for (i, &t) in rec.t.iter().enumerate() {
        let theta = (omega * t).rem_euclid(std::f64::consts::TAU);
        let s0 = sa + pair.pinion.base_m * theta;
        if s0 < sa + pb || s0 > se {
            continue;
        }
        for j in 0..2 {
            if (rec.s[i][j] - s0).abs() < 1e-9 {
                h += rec.h_c[i][j];
                mu += rec.mu[i][j].abs();
                n += 1;
            }
        }
    }
    if n == 0 {
        (f64::NAN, f64::NAN)
    } else {
        (h / n as f64, mu / n as f64)
    }
}

/// Run DDC and TDC at [`CRACKS`] on `map` and judge [`FINDINGS`].
pub fn findings(cfg: &Config, map: &ContactMap) -> Result<Findings, CaseError> {
    let pair = GearPair::from_config(cfg).map_err(crate::Error::from)?;
    let omega = crate::geometry::rpm_to_rad_s(cfg.operating.pinion_speed_rpm);
    let f_pinion = cfg.operating.pinion_speed_rpm / 60.0;
    let f_mesh = f_pinion * cfg.gear.teeth_pinion as f64;
    let mut runs = Vec::new();
    let mut tdc70 = None;
    let cache = CaseCache::new(Some(map));
    for model in [ContactModel::Ddc, ContactModel::Tdc] {
        for &crack in &CRACKS {
            let mut c = cfg.clone();
            c.simulation.model = model;
            c.crack.severity = crack;
            let sim = simulate_in(&cache, &c, None, |_, _| {})?;
            let r = &sim.record;
            let (film, mu) = second_dtc(r, &pair, omega);
            runs.push(RunIndicators {
                model,
                crack,
                summary: Summary::of_record(r),
                second_dtc_film_m: film,
                second_dtc_mu: mu,
            });
            if model == ContactModel::Tdc && crack == 0.7 {
                tdc70 = Some(revolution_spectrum(&r.dte, sim.settings.dt_s(), f_pinion));
            }
        }
    }
    let get = |m: ContactModel, c: f64| {
        runs.iter()
            .find(|r| r.model == m && r.crack == c)
            .copied()
            .expect("every case ran")
    };
    let rises = |m: ContactModel, f: &dyn Fn(&RunIndicators) -> f64| {
        CRACKS
            .windows(2)
            .all(|w| f(&get(m, w[1])) > f(&get(m, w[0])))
    };
    let (t7, d7, t0) = (
        get(ContactModel::Tdc, 0.7),
        get(ContactModel::Ddc, 0.7),
        get(ContactModel::Tdc, 0.0),
    );
    // clusters: around each elastic mode that carries >= 10 % of the mesh strain energy, at
    // the TDC model's own linearisation (`tribogear modes --model tdc`)
    let k = static_mesh_stiffness(cfg, ContactModel::Tdc, Some(map))?;
    let lin = linearisation(cfg, &k)?;
    let spectrum = tdc70.expect("tdc 0.7 ran");
    let mut best: Option<Cluster> = None;
    for m in lin.modes.mesh_modes(RESONANCE_MIN_MESH_ENERGY) {
        let band = (0.85 * m.frequency_hz, 1.15 * m.frequency_hz);
        if let Some(c) = cluster(&spectrum, band, f_mesh) {
            let ok = c.peaks_hz.len() >= 5 && (c.median_spacing_hz - f_pinion).abs() <= 2.0;
            let better = best
                .as_ref()
                .is_none_or(|b| c.peaks_hz.len() > b.peaks_hz.len());
            if ok && better {
                best = Some(c);
            }
        }
    }
    let holds = vec![
        t7.summary.dte.peak_to_peak < d7.summary.dte.peak_to_peak,
        rises(ContactModel::Tdc, &|r| r.summary.dte.rms),
        rises(ContactModel::Ddc, &|r| r.summary.dte.rms),
        rises(ContactModel::Tdc, &|r| r.summary.dte.kurtosis),
        rises(ContactModel::Ddc, &|r| r.summary.dte.kurtosis),
        t7.summary.x_p.rms > d7.summary.x_p.rms,
        t7.summary.x_p.kurtosis > d7.summary.x_p.kurtosis,
        best.is_some(),
        t7.second_dtc_film_m > t0.second_dtc_film_m && t7.second_dtc_mu < t0.second_dtc_mu,
    ];
    Ok(Findings {
        holds,
        runs,
        cluster: best,
    })
}

/// One unstated assumption and the values it is varied over.
#[derive(Debug, Clone, PartialEq)]
pub struct Assumption {
    /// Name (JSON key): bearing_stiffness, kernel_reference_length, eyring_stress, torque,
    /// mesh_damping, crack_reading, limit_line.
    pub name: &'static str,
    /// The configuration key(s) it sets.
    pub key: &'static str,
    /// Values, in the key's unit (for the two categorical ones, 0 and 1 index the readings).
    pub values: Vec<f64>,
}

/// Set `a` to `v` in `cfg`.
pub fn apply(cfg: &mut Config, a: &Assumption, v: f64) {
    let d = &mut cfg.dynamics;
    match a.name {
        "bearing_stiffness" => {
            d.bearing_stiffness_loa_n_per_m = v;
            d.bearing_stiffness_oloa_n_per_m = v;
        }
        "kernel_reference_length" => cfg.ehl.kernel_reference_length_m = v,
        "eyring_stress" => cfg.lubricant.eyring_stress_pa = v,
        "torque" => cfg.operating.pinion_torque_n_m = v,
        "mesh_damping" => d.mesh_damping_ratio = v,
        "crack_reading" => {
            cfg.crack.severity_reference = if v == 0.0 {
                SeverityReference::ThroughThickness
            } else {
                SeverityReference::CentreLine
            }
        }
        "limit_line" => {
            cfg.crack.limit_line = if v == 0.0 {
                LimitLineShape::Parabolic
            } else {
                LimitLineShape::Straight
            }
        }
        other => unreachable!("unknown assumption {other}"),
    }
}

/// The default ranges around `cfg` (issue 12): bearing stiffness 2-3 x the mean mesh stiffness
/// `k_mesh`, x0 0.5-2 x, Eyring stress 2-20 MPa, torque 200-800 N m, mesh damping 0.03-0.10,
/// the two crack-severity readings and the two limit-line shapes.
pub fn default_assumptions(cfg: &Config, k_mesh_n_per_m: f64) -> Vec<Assumption> {
    let x0 = cfg.ehl.kernel_reference_length_m;
    vec![
        Assumption {
            name: "bearing_stiffness",
            key: "dynamics.bearing_stiffness_{loa,oloa}_n_per_m",
            values: vec![
                2.0 * k_mesh_n_per_m,
                2.5 * k_mesh_n_per_m,
                3.0 * k_mesh_n_per_m,
            ],
        },
        Assumption {
            name: "kernel_reference_length",
            key: "ehl.kernel_reference_length_m",
            values: vec![0.5 * x0, x0, 2.0 * x0],
        },
        Assumption {
            name: "eyring_stress",
            key: "lubricant.eyring_stress_pa",
            values: vec![2e6, 5e6, 20e6],
        },
        Assumption {
            name: "torque",
            key: "operating.pinion_torque_n_m",
            values: vec![200.0, 500.0, 800.0],
        },
        Assumption {
            name: "mesh_damping",
            key: "dynamics.mesh_damping_ratio",
            values: vec![0.03, 0.07, 0.10],
        },
        Assumption {
            name: "crack_reading",
            key: "crack.severity_reference (0 through_thickness, 1 centre_line)",
            values: vec![0.0, 1.0],
        },
        Assumption {
            name: "limit_line",
            key: "crack.limit_line (0 parabolic, 1 straight)",
            values: vec![0.0, 1.0],
        },
    ]
}

/// One assumption's row of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssumptionResult {
    /// Name.
    pub name: String,
    /// Configuration key.
    pub key: String,
    /// Values tried.
    pub values: Vec<f64>,
    /// Per finding name, whether it holds at each value.
    pub findings: std::collections::BTreeMap<String, Vec<bool>>,
    /// DTE RMS (m) of TDC and DDC at 70 % for each value.
    pub tdc_dte_rms_70_m: Vec<f64>,
    /// See `tdc_dte_rms_70_m`.
    pub ddc_dte_rms_70_m: Vec<f64>,
}

/// The whole study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The findings at the configured case.
    pub base: Findings,
    /// One-at-a-time variations around it.
    pub assumptions: Vec<AssumptionResult>,
}

/// Vary each of `assumptions` one at a time around `cfg` and judge [`FINDINGS`] at every
/// value. `map_for(cfg)` supplies the contact map of a configuration (the CLI builds and
/// caches them; only x0, the Eyring stress, the torque and the crack keys change the map's
/// physics). `progress(done, total)` after every configuration.
pub fn sensitivity<E: From<CaseError>>(
    cfg: &Config,
    assumptions: &[Assumption],
    mut map_for: impl FnMut(&Config) -> Result<ContactMap, E>,
    mut progress: impl FnMut(usize, usize),
) -> Result<Sensitivity, E> {
    let total = 1 + assumptions.iter().map(|a| a.values.len()).sum::<usize>();
    let base_map = map_for(cfg)?;
    let base = findings(cfg, &base_map)?;
    progress(1, total);
    let mut done = 1;
    let mut out = Vec::new();
    for a in assumptions {
        let mut res = AssumptionResult {
            name: a.name.to_string(),
            key: a.key.to_string(),
            values: a.values.clone(),
            findings: FINDINGS
                .iter()
                .map(|f| (f.0.to_string(), Vec::new()))
                .collect(),
            tdc_dte_rms_70_m: Vec::new(),
            ddc_dte_rms_70_m: Vec::new(),
        };
        for &v in &a.values {
            let mut c = cfg.clone();
            apply(&mut c, a, v);
            let same_map =
                crate::maps::store::physics_hash(&c) == crate::maps::store::physics_hash(cfg);
            let f = if same_map {
                findings(&c, &base_map)?
            } else {
                findings(&c, &map_for(&c)?)?
            };
            for (i, (name, _)) in FINDINGS.iter().enumerate() {
                res.findings
                    .get_mut(*name)
                    .expect("every finding")
                    .push(f.holds[i]);
            }
            let rms = |m: ContactModel| {
                f.runs
                    .iter()
                    .find(|r| r.model == m && r.crack == 0.7)
                    .map_or(f64::NAN, |r| r.summary.dte.rms)
            };
            res.tdc_dte_rms_70_m.push(rms(ContactModel::Tdc));
            res.ddc_dte_rms_70_m.push(rms(ContactModel::Ddc));
            done += 1;
            progress(done, total);
        }
        out.push(res);
    }
    Ok(Sensitivity {
        base,
        assumptions: out,
    })
}
