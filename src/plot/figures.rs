//! The paper's figures built from the project's data: each function returns a [`Figure`]
//! (draw it with [`super::figure`]) and, where the numbers are of interest on their own,
//! a `*_curves` companion returns them as plain data.

use super::data::SimRecord;
use super::{Figure, LineChart, Marker, PlotError, Series, SeriesStyle};
use crate::analysis::spectrum::amplitude_spectrum;
use crate::config::Config;
use crate::dynamics::laws::{LightLoad, MapLaw, StiffnessTable};
use crate::geometry::{rpm_to_rad_s, GearPair};
use crate::maps::{ContactMap, MapLookup};
use crate::stiffness::mesh::MeshStiffness;
use crate::study::sweep::SweepRow;

/// Display factor and unit of a stored quantity: metres as µm (mesh position `s` as mm),
/// newtons as kN, seconds as ms; others unchanged.
pub fn display_units(name: &str, si_units: &str) -> (f64, String) {
    match si_units {
        "m" if name == "s" || name.ends_with("/s") => (1e3, "mm".into()),
        "m" => (1e6, "µm".into()),
        "N" => (1e-3, "kN".into()),
        "s" => (1e3, "ms".into()),
        "1" | "" => (1.0, String::new()),
        u => (1.0, u.to_string()),
    }
}

/// Human name of a stored signal.
pub fn signal_name(name: &str) -> String {
    match name {
        "dte" => "DTE".into(),
        "z_p" => "pinion z_p (LOA)".into(),
        "x_p" => "pinion x_p (OLOA)".into(),
        "z_g" => "gear z_g (LOA)".into(),
        "x_g" => "gear x_g (OLOA)".into(),
        "theta_p" => "pinion angle θ_p".into(),
        "theta_g" => "gear angle θ_g".into(),
        "mesh_force" => "mesh force".into(),
        "tooth_force" => "tooth force".into(),
        "mu" => "friction coefficient µ".into(),
        "h_c" => "central film h_c".into(),
        "s" => "mesh position s".into(),
        other => other.to_string(),
    }
}

/// Axis label "name (unit)" (no parentheses when dimensionless).
fn axis(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} ({unit})")
    }
}

/// The first `revolutions` pinion revolutions of the record (all of it if `None`).
fn window(rec: &SimRecord, revolutions: Option<f64>) -> usize {
    let n = rec.t.len();
    match revolutions {
        Some(r) if rec.samples_per_revolution() > 0 => {
            ((r * rec.samples_per_revolution() as f64).round() as usize).clamp(1, n)
        }
        _ => n,
    }
}

/// What the records share, for a title: "crack 70 %, 2400 rpm, 500 N m" when crack and
/// operating point agree ("" when they differ).
fn shared_case(records: &[&SimRecord]) -> String {
    let first = records[0];
    let same = records.iter().all(|r| {
        (r.crack == first.crack || (r.crack.is_nan() && first.crack.is_nan()))
            && r.operating_label() == first.operating_label()
    });
    if !same {
        return String::new();
    }
    let crack = first
        .crack
        .is_finite()
        .then(|| format!("crack {:.0} %", 100.0 * first.crack));
    let op = Some(first.operating_label()).filter(|o| !o.is_empty());
    [crack, op]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(", ")
}

/// Line widths of `n` curves over each other: the first widest and drawn first, the last
/// thinnest on top, so that none hides another.
fn layered_width(i: usize, n: usize) -> f64 {
    if n < 2 {
        1.0
    } else {
        2.2 - 1.2 * i as f64 / (n - 1) as f64
    }
}

/// Vertical markers where the cracked tooth enters the mesh in `rec` (time axis in ms from
/// `t0`, up to `t_end`); none when the record cannot say (no stored configuration or `s`).
fn crack_markers(rec: &SimRecord, t0: f64, t_end: f64) -> Vec<Marker> {
    rec.crack_entries_s()
        .unwrap_or_default()
        .into_iter()
        .filter(|&t| t <= t_end)
        .map(|t| Marker::line((t - t0) * 1e3, "crack enters"))
        .collect()
}

/// Time series of `signal` for one or more records over each other (figure 6): time in ms
/// from the start of the record, `revolutions` first revolutions (all if `None`), the entries
/// of the cracked tooth into the mesh marked. `labels[i]` names record i (its model and crack
/// if missing or empty). Signals stored per tooth-pair slot (`[n, 2]`, e.g. h_c) give one
/// curve per slot. Two records on one time grid: [`overlay`] (both curves and their
/// difference).
pub fn timeseries(
    records: &[SimRecord],
    labels: &[String],
    signal: &str,
    revolutions: Option<f64>,
    title: Option<&str>,
) -> Result<Figure, PlotError> {
    if records.is_empty() {
        return Err(PlotError::Data("no records to plot".into()));
    }
    // the default legend names what differs: the model alone when crack and operating point
    // are shared (the title names those)
    let shared = shared_case(&records.iter().collect::<Vec<_>>());
    let label_of = |i: usize| {
        labels
            .get(i)
            .filter(|l| !l.is_empty())
            .cloned()
            .unwrap_or_else(|| {
                let r = &records[i];
                if shared.is_empty() || r.model.is_empty() {
                    r.default_label()
                } else {
                    r.model.to_uppercase()
                }
            })
    };
    if records.len() == 2 {
        let (la, lb) = (label_of(0), label_of(1));
        return overlay(
            &records[0],
            &records[1],
            [&la, &lb],
            signal,
            revolutions,
            title,
        );
    }
    let mut series = Vec::new();
    let mut unit = String::new();
    let mut markers = Vec::new();
    for (i, rec) in records.iter().enumerate() {
        let sig = rec.signal(signal)?;
        let (f, u) = display_units(signal, &sig.units);
        unit = u;
        let n = window(rec, revolutions);
        let t0 = rec.t[0];
        let t: Vec<f64> = rec.t[..n].iter().map(|v| (v - t0) * 1e3).collect();
        if i == 0 {
            markers = crack_markers(rec, t0, rec.t[n - 1]);
        }
        let label = label_of(i);
        for c in 0..sig.columns() {
            let y: Vec<f64> = rec.column_masked(signal, c)?[..n]
                .iter()
                .map(|v| v * f)
                .collect();
            let l = if sig.columns() > 1 {
                format!("{label}, pair slot {}", c + 1)
            } else {
                label.clone()
            };
            let l = if records.len() == 1 && sig.columns() == 1 {
                String::new()
            } else {
                l
            };
            series.push(Series::line(l, t.clone(), y).with_width(layered_width(i, records.len())));
        }
    }
    let name = signal_name(signal);
    let title = title.map(str::to_string).unwrap_or_else(|| {
        if records.len() == 1 {
            format!("{name}: {}", records[0].case_label())
        } else {
            if shared.is_empty() {
                format!("{name} in the time domain")
            } else {
                format!("{name} in the time domain, {shared}")
            }
        }
    });
    let chart = LineChart {
        x_label: "time (ms)".into(),
        y_label: axis(&name, &unit),
        series,
        markers,
        ..Default::default()
    };
    Ok(Figure::grid(title, vec![chart], 1))
}

/// Options of [`spectrum`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumOptions {
    /// Lowest frequency shown (Hz).
    pub fmin_hz: f64,
    /// Highest frequency shown (Hz); `None` = 6 mesh frequencies (or Nyquist).
    pub fmax_hz: Option<f64>,
    /// Logarithmic amplitude axis.
    pub log: bool,
    /// Natural frequencies marked (Hz), e.g. from `dynamics::modes`.
    pub natural_hz: Vec<f64>,
    /// Figure title (default: signal and record).
    pub title: Option<String>,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            fmin_hz: 0.0,
            fmax_hz: None,
            log: false,
            natural_hz: Vec::new(),
            title: None,
        }
    }
}

/// Amplitude spectrum data of a record's signal over its last whole pinion revolutions
/// (Hann window, [`amplitude_spectrum`]): (frequencies Hz, amplitudes in SI units,
/// revolutions used).
pub fn spectrum_data(
    rec: &SimRecord,
    signal: &str,
) -> Result<(Vec<f64>, Vec<f64>, usize), PlotError> {
    let sig = rec.signal(signal)?;
    if sig.columns() != 1 {
        return Err(PlotError::Data(format!(
            "signal `{signal}` has {} columns; the spectrum needs a scalar signal",
            sig.columns()
        )));
    }
    let per_rev = rec.samples_per_revolution();
    if per_rev == 0 {
        return Err(PlotError::Data(format!(
            "{}: unknown speed or time step",
            rec.source
        )));
    }
    let x = &sig.data;
    let revs = x.len() / per_rev;
    if revs == 0 {
        return Err(PlotError::Data(format!(
            "{}: the record holds less than one pinion revolution",
            rec.source
        )));
    }
    let s = amplitude_spectrum(&x[x.len() - revs * per_rev..], 1.0 / rec.dt_s);
    Ok((s.freq_hz, s.amplitude, revs))
}

/// Amplitude spectrum of `signal` (figures 7-8) with the mesh harmonics k f_m (and any
/// natural frequencies of `opts`) marked.
pub fn spectrum(
    rec: &SimRecord,
    signal: &str,
    opts: &SpectrumOptions,
) -> Result<Figure, PlotError> {
    let (freq, amp, revs) = spectrum_data(rec, signal)?;
    let (f, unit) = display_units(signal, &rec.signal(signal)?.units);
    let f_mesh = rec.f_pinion_hz() * rec.teeth_pinion() as f64;
    let nyquist = 0.5 / rec.dt_s;
    let fmax = opts.fmax_hz.unwrap_or(6.0 * f_mesh).min(nyquist);
    let fmin = opts.fmin_hz.max(0.0);
    if fmax <= fmin {
        return Err(PlotError::Data(format!(
            "empty frequency range [{fmin}, {fmax}] Hz"
        )));
    }
    let (mut x, mut y): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    for (fr, a) in freq.iter().zip(&amp) {
        if *fr >= fmin && *fr <= fmax && *fr > 0.0 {
            x.push(*fr);
            y.push(a * f);
        }
    }
    let mut markers: Vec<Marker> = (1..)
        .map(|k| k as f64 * f_mesh)
        .take_while(|&v| v <= fmax)
        .filter(|&v| v >= fmin)
        .map(|v| Marker::line(v, format!("{:.0}fm", v / f_mesh)))
        .collect();
    markers.extend(
        opts.natural_hz
            .iter()
            .filter(|&&v| v >= fmin && v <= fmax)
            .map(|&v| Marker::line(v, format!("mode {v:.0} Hz"))),
    );
    let name = signal_name(signal);
    let title = opts.title.clone().unwrap_or_else(|| {
        format!(
            "Spectrum of {name}: {} ({revs} rev., f_m = {f_mesh:.0} Hz)",
            rec.case_label()
        )
    });
    let chart = amplitude_chart(
        "frequency (Hz)",
        axis(&format!("{name} amplitude"), &unit),
        (x, y),
        markers,
        opts.log,
        (fmin, fmax),
    );
    Ok(Figure::grid(title, vec![chart], 1))
}

/// One panel of a spectrum: amplitudes from zero on a linear axis with room for the marker
/// labels on top (or a log axis), over the fixed `x_range`.
fn amplitude_chart(
    x_label: &str,
    y_label: String,
    (x, y): (Vec<f64>, Vec<f64>),
    markers: Vec<Marker>,
    log: bool,
    x_range: (f64, f64),
) -> LineChart {
    let ymax = y.iter().cloned().fold(0.0, f64::max).max(1e-30);
    LineChart {
        x_label: x_label.into(),
        y_label,
        series: vec![Series::line("", x, y)],
        markers,
        log_y: log,
        x_range: Some(x_range),
        y_range: (!log).then_some((0.0, 1.2 * ymax)),
        ..Default::default()
    }
}

/// Mesh stiffness of one crack severity against mesh cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessCurve {
    /// Crack severity.
    pub crack: f64,
    /// Mesh cycles (pinion angle over the angular pitch).
    pub cycles: Vec<f64>,
    /// Total mesh stiffness (N/m).
    pub k_n_per_m: Vec<f64>,
}

/// Mesh stiffness over the revolution for each crack severity: (mesh cycles, N/m) per
/// severity, the cracked tooth entering at cycle 0. With `cycles = Some(n)` only the window
/// [-1, n - 1] cycles (the end of the revolution wrapped before 0), otherwise the whole
/// revolution [0, Z_p).
pub fn mesh_stiffness_curves(
    cfg: &Config,
    cracks: &[f64],
    cycles: Option<f64>,
    samples_per_mesh: usize,
) -> Result<Vec<StiffnessCurve>, PlotError> {
    let mut out = Vec::new();
    for &c in cracks {
        let m = MeshStiffness::from_config(cfg, c)?;
        let rev = m
            .revolution(samples_per_mesh.max(2))
            .map_err(crate::Error::from)?;
        let z = m.pair.pinion.teeth as f64;
        let mut pts: Vec<(f64, f64)> = rev
            .theta_rad
            .iter()
            .zip(&rev.k_mesh_hertz_n_per_m)
            .map(|(th, k)| (th * z / std::f64::consts::TAU, *k))
            .collect();
        if let Some(n) = cycles.filter(|&n| n < z) {
            for p in pts.iter_mut() {
                if p.0 > z - 1.0 {
                    p.0 -= z;
                }
            }
            pts.retain(|p| p.0 >= -1.0 && p.0 <= n - 1.0);
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        out.push(StiffnessCurve {
            crack: c,
            cycles: pts.iter().map(|p| p.0).collect(),
            k_n_per_m: pts.iter().map(|p| p.1).collect(),
        });
    }
    Ok(out)
}

/// Mesh stiffness (structural pairs with the constant Hertz contact, eq. 11) for several crack
/// severities over mesh cycles (figure 4b). See [`mesh_stiffness_curves`] for `cycles`.
pub fn mesh_stiffness(
    cfg: &Config,
    cracks: &[f64],
    cycles: Option<f64>,
    samples_per_mesh: usize,
    title: Option<&str>,
) -> Result<Figure, PlotError> {
    if cracks.is_empty() {
        return Err(PlotError::Data("no crack severities given".into()));
    }
    let curves = mesh_stiffness_curves(cfg, cracks, cycles, samples_per_mesh)?;
    let n = curves.len();
    let series = curves
        .into_iter()
        .enumerate()
        .map(|(i, c)| {
            Series::line(
                format!("crack {:.0} %", 100.0 * c.crack),
                c.cycles,
                c.k_n_per_m.iter().map(|v| v * 1e-8).collect(),
            )
            .with_width(layered_width(i, n))
        })
        .collect();
    let chart = LineChart {
        title: String::new(),
        x_label: "mesh cycles (cracked tooth enters at 0)".into(),
        y_label: "mesh stiffness (10⁸ N/m)".into(),
        series,
        markers: vec![Marker::line(0.0, "cracked tooth")],
        ..Default::default()
    };
    Ok(Figure::grid(
        title.unwrap_or("Mesh stiffness for several crack severities"),
        vec![chart],
        1,
    ))
}

/// A run's total mesh stiffness under its dynamic tooth force and the load share of pinion
/// tooth 0 (the cracked tooth) over a window of mesh cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStiffness {
    /// Mesh cycles from the entry of tooth 0 into contact (from -1).
    pub cycles: Vec<f64>,
    /// Total mesh stiffness k_m = sum of the recorded pair stiffnesses (N/m).
    pub k_mesh_n_per_m: Vec<f64>,
    /// Load-distribution factor gamma (eq. 13) of tooth 0's pair, 0 out of contact.
    pub ldf_tooth0: Vec<f64>,
}

/// The window [-1, `cycles` - 1] mesh cycles around an entry of pinion tooth 0 into contact
/// (see the body for which), read from the recorded `pair_stiffness` and `ldf`
/// (the values the integrator used, not recomputed).
pub fn run_stiffness(rec: &SimRecord, cycles: f64) -> Result<RunStiffness, PlotError> {
    let pair = rec.gear_pair()?;
    let (k, ldf, s) = (
        rec.signal("pair_stiffness")?,
        rec.signal("ldf")?,
        rec.signal("s")?,
    );
    let omega = rpm_to_rad_s(rec.speed_rpm);
    let z = pair.pinion.teeth as f64;
    let (t_rev, t_mesh) = (
        std::f64::consts::TAU / omega,
        std::f64::consts::TAU / omega / z,
    );
    // tooth 0 enters at theta = omega t = 0 mod 2 pi. The window: the first entry the record
    // holds with a cycle before it; else (a record of about one revolution) the last whole
    // revolution, its last cycle wrapped before the entry, as the quasi-static figure does (the
    // same samples in a periodic steady state)
    let (t0, t_last) = (rec.t[0], rec.t[rec.t.len() - 1]);
    let half = 0.5 * rec.dt_s;
    let entry = ((t0 + t_mesh) / t_rev - 1e-9).ceil() * t_rev;
    let direct = entry + (cycles - 1.0) * t_mesh <= t_last + half;
    // the last revolution's samples: t in (t_last - t_rev, t_last]
    let rev_from = t_last - t_rev + half;
    if !direct && (t0 > rev_from + rec.dt_s || cycles > z) {
        return Err(PlotError::Data(format!(
            "{}: the record ({t0:.4} - {t_last:.4} s) does not hold {cycles} mesh cycles around \
             an entry of the cracked tooth, nor a whole revolution ({t_rev:.4} s) with that many \
             cycles; record more revolutions or ask for fewer cycles",
            rec.source
        )));
    }
    let tol = 1e-9 * pair.n1n2_m.max(1e-3);
    let nc = k.columns();
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    for (i, &t) in rec.t.iter().enumerate() {
        let x = if direct {
            (t - entry) / t_mesh
        } else {
            if t < rev_from {
                continue;
            }
            let c = (t.rem_euclid(t_rev) / t_mesh).min(z);
            if c > z - 1.0 {
                c - z
            } else {
                c
            }
        };
        if x < -1.0 - 1e-9 || x > cycles - 1.0 + 1e-9 {
            continue;
        }
        let s0 = pair.tooth_position_m(0, omega * t);
        let slot = (0..nc).find(|&c| (s.data[i * nc + c] - s0).abs() <= tol);
        pts.push((
            x,
            (0..nc).map(|c| k.data[i * nc + c]).sum(),
            slot.map_or(0.0, |c| ldf.data[i * nc + c]),
        ));
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let out = RunStiffness {
        cycles: pts.iter().map(|p| p.0).collect(),
        k_mesh_n_per_m: pts.iter().map(|p| p.1).collect(),
        ldf_tooth0: pts.iter().map(|p| p.2).collect(),
    };
    Ok(out)
}

/// Figure 4(b) from runs: the total mesh stiffness each run's integrator used under its dynamic
/// tooth force, and the load share (eq. 13) of the cracked tooth's pair, over `cycles` mesh
/// cycles from one cycle before the cracked tooth enters.
pub fn mesh_stiffness_from_runs(
    recs: &[SimRecord],
    labels: &[String],
    cycles: f64,
    title: Option<&str>,
) -> Result<Figure, PlotError> {
    if recs.is_empty() {
        return Err(PlotError::Data("no runs given".into()));
    }
    let mut k_series = Vec::new();
    let mut ldf_series = Vec::new();
    for (i, (rec, label)) in recs.iter().zip(labels).enumerate() {
        let w = run_stiffness(rec, cycles)?;
        let width = layered_width(i, recs.len());
        k_series.push(
            Series::line(
                label.clone(),
                w.cycles.clone(),
                w.k_mesh_n_per_m.iter().map(|v| v * 1e-8).collect(),
            )
            .with_width(width),
        );
        ldf_series.push(Series::line(label.clone(), w.cycles, w.ldf_tooth0).with_width(width));
    }
    let marker = vec![Marker::line(0.0, "cracked tooth enters")];
    let panels = vec![
        LineChart {
            letter: "(b)".into(),
            title: "total mesh stiffness under the dynamic tooth force".into(),
            x_label: "mesh cycles".into(),
            y_label: "k_m (10⁸ N/m)".into(),
            series: k_series,
            markers: marker.clone(),
            ..Default::default()
        },
        LineChart {
            title: "load-distribution factor of the cracked tooth pair (eq. 13)".into(),
            x_label: "mesh cycles".into(),
            y_label: "γ".into(),
            series: ldf_series,
            markers: marker,
            ..Default::default()
        },
    ];
    let case = &recs[0];
    let default_title = format!(
        "Mesh stiffness from the dynamic runs, {:.0} rpm",
        case.speed_rpm
    );
    let mut fig = Figure::grid(title.unwrap_or(&default_title), panels, 1);
    fig.size = (1000, 900);
    Ok(fig)
}

/// The cracked tooth pair along the path of contact at one crack severity.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmCurve {
    /// Crack severity.
    pub crack: f64,
    /// Mesh position (m).
    pub s_m: Vec<f64>,
    /// Load of the cracked tooth pair (N).
    pub force_n: Vec<f64>,
    /// Film thickness (m): minimum film (from a map) or central film (from a run).
    pub film_m: Vec<f64>,
    /// Friction coefficient |mu|.
    pub mu: Vec<f64>,
}

/// (pinion tooth, mesh position m, force N) of a pair in contact.
type Share = Option<(u32, f64, f64)>;

/// Static load sharing (eqs. 12-13) of `law` at pinion angle `theta`: forces per slot
/// (the case's deformation coordination, with each pair's tooth and position).
fn static_sharing(
    pair: &GearPair,
    law: &MapLaw,
    cracked: bool,
    theta: f64,
    force_n: f64,
) -> Result<[Share; 2], PlotError> {
    let forces =
        crate::dynamics::case::static_sharing(pair, law, cracked.then_some(0), theta, force_n)
            .map_err(|e| PlotError::Data(e.to_string()))?;
    let pairs = pair.pairs_in_contact(theta);
    Ok([0, 1].map(|j| pairs[j].map(|p| (p.pinion_tooth, p.s_m, forces[j].0))))
}

/// Minimum film thickness and friction of the cracked tooth pair along the path of contact
/// from the lubricated contact map, under the quasi-static load sharing of the pairs in
/// contact (deformation coordination, eqs. 12-13) at `load_fraction` of the nominal mesh
/// force T_p / r_bp, for each crack severity; `points` positions along the path.
pub fn film_curves_from_map(
    cfg: &Config,
    map: &ContactMap,
    cracks: &[f64],
    load_fraction: f64,
    points: usize,
) -> Result<Vec<FilmCurve>, PlotError> {
    let pair = GearPair::from_config(cfg).map_err(crate::Error::from)?;
    let speed = cfg.operating.pinion_speed_rpm;
    let force = load_fraction * cfg.operating.pinion_torque_n_m / pair.pinion.base_m;
    let points = points.max(2);
    let mut out = Vec::new();
    for &c in cracks {
        let structure = MeshStiffness::from_config(cfg, c)?;
        let table = StiffnessTable::new(&structure, 513).map_err(crate::Error::from)?;
        let law = MapLaw::new(
            MapLookup::new(map, speed, true, cfg.maps.clamp)?,
            table,
            None,
            &LightLoad::from_config(cfg, &pair),
        )
        .map_err(|e| PlotError::Data(e.to_string()))?;
        let f_min = law.lookup.load_range_n().0;
        let mut curve = FilmCurve {
            crack: c,
            s_m: Vec::new(),
            force_n: Vec::new(),
            film_m: Vec::new(),
            mu: Vec::new(),
        };
        let (sa, se) = (pair.s_start_m, pair.s_end_m);
        for i in 0..points {
            // cell mid-points: never exactly on the ends of the path
            let s = sa + (se - sa) * (i as f64 + 0.5) / points as f64;
            let theta = (s - sa) / pair.pinion.base_m; // tooth 0 sits at s
            let shares = static_sharing(&pair, &law, structure.crack.is_some(), theta, force)?;
            let Some((_, s0, f0)) = shares.iter().flatten().find(|p| p.0 == 0).copied() else {
                continue;
            };
            let smp = law.lookup.sample(f0.max(f_min), s0)?;
            curve.s_m.push(s0);
            curve.force_n.push(f0);
            curve.film_m.push(smp.h_min_m);
            curve.mu.push(smp.mu.abs());
        }
        out.push(curve);
    }
    Ok(out)
}

/// The cracked tooth pair (pinion tooth 0) in a simulated record: its first complete pass
/// along the path of contact, with the central film h_c and |mu| of its slot.
pub fn film_curve_from_run(rec: &SimRecord) -> Result<FilmCurve, PlotError> {
    let pair = rec.gear_pair()?;
    let omega = rpm_to_rad_s(rec.speed_rpm);
    let (s, h, mu, f) = (
        rec.signal("s")?,
        rec.signal("h_c")?,
        rec.signal("mu")?,
        rec.signal("tooth_force")?,
    );
    let k = s.columns();
    let tol = 1e-9 * pair.n1n2_m.max(1e-3);
    let mut curve = FilmCurve {
        crack: rec.crack,
        s_m: Vec::new(),
        force_n: Vec::new(),
        film_m: Vec::new(),
        mu: Vec::new(),
    };
    // a pass already under way at the start of the record is incomplete: skip it (a pass
    // that starts within a step and a half of the path start is whole)
    let step_travel = pair.pinion.base_m * omega * rec.dt_s;
    let mut skipping = rec
        .t
        .first()
        .is_some_and(|&t| pair.tooth_position_m(0, omega * t) > pair.s_start_m + 1.5 * step_travel);
    let mut started = false;
    for (i, &t) in rec.t.iter().enumerate() {
        let s0 = pair.tooth_position_m(0, omega * t);
        match (0..k).find(|&c| (s.data[i * k + c] - s0).abs() <= tol) {
            Some(c) if !skipping => {
                started = true;
                curve.s_m.push(s0);
                curve.film_m.push(h.data[i * k + c]);
                curve.mu.push(mu.data[i * k + c].abs());
                curve.force_n.push(f.data[i * k + c]);
            }
            Some(_) => {}
            None if started => break,
            None => skipping = false,
        }
    }
    if curve.s_m.is_empty() {
        return Err(PlotError::Data(format!(
            "{}: the cracked tooth makes no complete pass in the record",
            rec.source
        )));
    }
    Ok(curve)
}

/// Markers of the double/single contact zones of a tooth pair along the path (mm).
fn zone_markers(pair: &GearPair) -> Vec<Marker> {
    let (sa, se, pb) = (pair.s_start_m, pair.s_end_m, pair.base_pitch_m);
    let mut m = vec![
        Marker::line((se - pb) * 1e3, "DTC | STC"),
        Marker::line((sa + pb) * 1e3, "STC | DTC"),
        Marker::line(pair.s_pitch_m * 1e3, "pitch"),
    ];
    m.retain(|v| v.x > sa * 1e3 && v.x < se * 1e3);
    m
}

/// Film, friction and load of the cracked tooth pair along the path of contact, one curve per
/// crack severity (figure 5). `film_label` names the film ("minimum film h_min" for a map,
/// "central film h_c" for runs).
pub fn film_figure(
    curves: &[FilmCurve],
    pair: &GearPair,
    film_label: &str,
    labels: &[String],
    title: &str,
) -> Result<Figure, PlotError> {
    if curves.is_empty() {
        return Err(PlotError::Data("no film curves".into()));
    }
    let label = |i: usize, c: &FilmCurve| {
        labels
            .get(i)
            .filter(|l| !l.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("crack {:.0} %", 100.0 * c.crack))
    };
    let s_mm = |c: &FilmCurve| c.s_m.iter().map(|v| v * 1e3).collect::<Vec<_>>();
    let mk = |y_label: &str, f: &dyn Fn(&FilmCurve) -> Vec<f64>| LineChart {
        title: String::new(),
        x_label: "mesh position s along the line of action (mm)".into(),
        y_label: y_label.into(),
        series: curves
            .iter()
            .enumerate()
            .map(|(i, c)| {
                Series::line(label(i, c), s_mm(c), f(c)).with_width(layered_width(i, curves.len()))
            })
            .collect(),
        markers: zone_markers(pair),
        ..Default::default()
    };
    let panels = vec![
        mk(&format!("{film_label} (µm)"), &|c| {
            c.film_m.iter().map(|v| v * 1e6).collect()
        }),
        mk("friction coefficient |µ|", &|c| c.mu.clone()),
        mk("cracked pair load (kN)", &|c| {
            c.force_n.iter().map(|v| v * 1e-3).collect()
        }),
    ];
    let mut fig = Figure::grid(title, panels, 1).lettered(&["(a)", "(b)", "(c)"]);
    fig.size = (1000, 1250);
    Ok(fig)
}

/// Figure 5 from a contact map: see [`film_curves_from_map`].
pub fn film_from_map(
    cfg: &Config,
    map: &ContactMap,
    cracks: &[f64],
    load_fraction: f64,
    title: Option<&str>,
) -> Result<Figure, PlotError> {
    let curves = film_curves_from_map(cfg, map, cracks, load_fraction, 241)?;
    let pair = GearPair::from_config(cfg).map_err(crate::Error::from)?;
    let default_title = format!(
        "Cracked tooth pair along the path of contact (map, static load sharing), {:.0} rpm, \
         {:.0} N m",
        cfg.operating.pinion_speed_rpm,
        load_fraction * cfg.operating.pinion_torque_n_m
    );
    film_figure(
        &curves,
        &pair,
        "minimum film h_min",
        &[],
        title.unwrap_or(&default_title),
    )
}

/// Figure 5 from simulated runs (one per crack severity): see [`film_curve_from_run`].
pub fn film_from_runs(
    records: &[SimRecord],
    labels: &[String],
    title: Option<&str>,
) -> Result<Figure, PlotError> {
    let curves = records
        .iter()
        .map(film_curve_from_run)
        .collect::<Result<Vec<_>, _>>()?;
    let cfg = records[0]
        .config
        .as_ref()
        .ok_or_else(|| PlotError::Data("no stored configuration".into()))?;
    let pair = GearPair::from_config(cfg).map_err(crate::Error::from)?;
    let r0 = &records[0];
    let default_title = format!(
        "Cracked tooth pair along the path of contact (dynamic runs), {}, {}",
        r0.model.to_uppercase(),
        r0.operating_label()
    );
    film_figure(
        &curves,
        &pair,
        "central film h_c",
        labels,
        title.unwrap_or(&default_title),
    )
}

/// RMS and kurtosis of dte, z_p and x_p against crack severity, one line per model (and speed
/// when there are several), figure 9.
pub fn indicators(rows: &[SweepRow], title: Option<&str>) -> Result<Figure, PlotError> {
    if rows.is_empty() {
        return Err(PlotError::Data("no indicator rows".into()));
    }
    let mut groups: Vec<(crate::config::ContactModel, f64)> = Vec::new();
    for r in rows {
        if !groups.iter().any(|g| g.0 == r.model && g.1 == r.speed_rpm) {
            groups.push((r.model, r.speed_rpm));
        }
    }
    let speeds_differ = groups.iter().any(|g| g.1 != groups[0].1);
    type Get = fn(&SweepRow) -> f64;
    let quantities: [(&str, &str, Get); 6] = [
        ("DTE RMS", "µm", |r| r.dte_rms_m * 1e6),
        ("z_p RMS (LOA)", "µm", |r| r.z_p_rms_m * 1e6),
        ("x_p RMS (OLOA)", "µm", |r| r.x_p_rms_m * 1e6),
        ("DTE kurtosis", "", |r| r.dte_kurtosis),
        ("z_p kurtosis (LOA)", "", |r| r.z_p_kurtosis),
        ("x_p kurtosis (OLOA)", "", |r| r.x_p_kurtosis),
    ];
    let panels = quantities
        .iter()
        .map(|(name, unit, get)| {
            let series = groups
                .iter()
                .enumerate()
                .map(|(gi, (model, speed))| {
                    let mut pts: Vec<(f64, f64)> = rows
                        .iter()
                        .filter(|r| &r.model == model && r.speed_rpm == *speed)
                        .map(|r| (100.0 * r.crack, get(r)))
                        .collect();
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let label = if speeds_differ {
                        format!("{} {speed:.0} rpm", model.name().to_uppercase())
                    } else {
                        model.name().to_uppercase()
                    };
                    Series::line(
                        label,
                        pts.iter().map(|p| p.0).collect(),
                        pts.iter().map(|p| p.1).collect(),
                    )
                    .with_style(SeriesStyle::LinePoints)
                    .with_width(layered_width(gi, groups.len()))
                })
                .collect();
            LineChart {
                title: name.to_string(),
                x_label: "crack severity (%)".into(),
                y_label: axis(name, unit),
                series,
                ..Default::default()
            }
        })
        .collect();
    let default_title = if speeds_differ {
        "Condition indicators against crack severity".to_string()
    } else {
        format!(
            "Condition indicators against crack severity, {:.0} rpm",
            groups[0].1
        )
    };
    Ok(Figure::grid(title.unwrap_or(&default_title), panels, 3)
        .lettered(&["(a)", "(b)", "(c)", "(d)", "(e)", "(f)"]))
}

/// Two runs of `signal` over each other (e.g. the check mode's surrogate and coupled runs),
/// with their difference a - b in a second panel when both share the time grid.
pub fn overlay(
    a: &SimRecord,
    b: &SimRecord,
    labels: [&str; 2],
    signal: &str,
    revolutions: Option<f64>,
    title: Option<&str>,
) -> Result<Figure, PlotError> {
    let (sa, sb) = (a.signal(signal)?, b.signal(signal)?);
    let (f, unit) = display_units(signal, &sa.units);
    let t0 = a.t[0].min(b.t[0]);
    let name = signal_name(signal);
    let mut series = Vec::new();
    let mut cols = Vec::new();
    for (k, (rec, sig)) in [(a, sa), (b, sb)].into_iter().enumerate() {
        let n = window(rec, revolutions);
        let t: Vec<f64> = rec.t[..n].iter().map(|v| (v - t0) * 1e3).collect();
        let ys: Vec<Vec<f64>> = (0..sig.columns())
            .map(|c| {
                rec.column_masked(signal, c)
                    .map(|y| y[..n].iter().map(|v| v * f).collect())
            })
            .collect::<Result<_, _>>()?;
        for (c, y) in ys.iter().enumerate() {
            let l = if sig.columns() > 1 {
                format!("{}, pair slot {}", labels[k], c + 1)
            } else {
                labels[k].to_string()
            };
            series.push(Series::line(l, t.clone(), y.clone()).with_width(layered_width(k, 2)));
        }
        cols.push((t, ys));
    }
    let n = window(a, revolutions);
    let mut panels = vec![LineChart {
        title: String::new(),
        x_label: "time (ms)".into(),
        y_label: axis(&name, &unit),
        series,
        markers: crack_markers(a, t0, a.t[n - 1]),
        ..Default::default()
    }];
    let same_grid = cols[0].0.len() == cols[1].0.len()
        && cols[0].1.len() == cols[1].1.len()
        && cols[0]
            .0
            .iter()
            .zip(&cols[1].0)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(1.0));
    if same_grid {
        let diff = cols[0]
            .1
            .iter()
            .zip(&cols[1].1)
            .enumerate()
            .map(|(c, (ya, yb))| {
                Series::line(
                    if cols[0].1.len() > 1 {
                        format!("pair slot {}", c + 1)
                    } else {
                        String::new()
                    },
                    cols[0].0.clone(),
                    ya.iter().zip(yb).map(|(p, q)| p - q).collect(),
                )
            })
            .collect();
        panels.push(LineChart {
            title: format!("difference {} - {}", labels[0], labels[1]),
            x_label: "time (ms)".into(),
            y_label: axis(&format!("Δ {name}"), &unit),
            series: diff,
            markers: panels[0].markers.clone(),
            ..Default::default()
        });
    }
    let shared = shared_case(&[a, b]);
    let title = title.map(str::to_string).unwrap_or_else(|| {
        if shared.is_empty() {
            format!("{name}: {} vs {}", labels[0], labels[1])
        } else {
            format!("{name}: {} vs {}, {shared}", labels[0], labels[1])
        }
    });
    let mut fig = Figure::grid(title, panels, 1);
    if fig.panels.len() == 2 {
        fig.size = (1000, 900);
    }
    Ok(fig)
}

/// The scalar signal `name` of `rec` (an error for a per-pair signal).
fn scalar_signal<'a>(rec: &'a SimRecord, name: &str) -> Result<&'a super::Signal, PlotError> {
    let sig = rec.signal(name)?;
    if sig.columns() != 1 {
        return Err(PlotError::Data(format!(
            "signal `{name}` has {} columns; a spectrum needs a scalar signal",
            sig.columns()
        )));
    }
    Ok(sig)
}

/// Sidebands k Z_p +- n labelled by [`order_spectrum`] lie within this many orders of a mesh
/// order (a cracked tooth's modulation; farther lines are shaft harmonics).
pub const SIDEBAND_MAX_N: f64 = 6.0;

/// Options of [`order_spectrum`].
#[derive(Debug, Clone, PartialEq)]
pub struct OrderOptions {
    /// Samples per revolution of the angle resampling.
    pub samples_per_rev: usize,
    /// Lowest order shown.
    pub min_order: f64,
    /// Highest order shown; `None` = 4.5 mesh orders (or the resampling's Nyquist order).
    pub max_order: Option<f64>,
    /// Logarithmic amplitude axis.
    pub log: bool,
    /// Largest sideband peaks (k Z_p +- n) labelled.
    pub sidebands: usize,
    /// Figure title (default: signal and case).
    pub title: Option<String>,
}

impl Default for OrderOptions {
    fn default() -> Self {
        Self {
            samples_per_rev: 4096,
            min_order: 0.0,
            max_order: None,
            log: false,
            sidebands: 8,
            title: None,
        }
    }
}

/// Order spectrum of a record's signal (order tracking, [`order_spectrum`](crate::analysis::spectrum::order_spectrum)
/// on the record's shaft angle, [`SimRecord::shaft_angle`]): the x axis in orders, the mesh
/// orders k Z_p marked and the largest sidebands k Z_p +- n labelled at their peaks.
pub fn order_spectrum(
    rec: &SimRecord,
    signal: &str,
    opts: &OrderOptions,
) -> Result<Figure, PlotError> {
    let sig = scalar_signal(rec, signal)?;
    let (f, unit) = display_units(signal, &sig.units);
    let min_spr = 8 * rec.teeth_pinion() as usize;
    if opts.samples_per_rev < min_spr {
        return Err(PlotError::Data(format!(
            "{} samples per revolution: need at least {min_spr} (8 per mesh order period)",
            opts.samples_per_rev
        )));
    }
    let (s, revs) = crate::analysis::spectrum::order_spectrum(
        &rec.shaft_angle(),
        &sig.data,
        opts.samples_per_rev,
    )
    .map_err(|e| PlotError::Data(format!("{}: {e}", rec.source)))?;
    let z = rec.teeth_pinion() as f64;
    let nyquist = opts.samples_per_rev as f64 / 2.0;
    let omax = opts.max_order.unwrap_or(4.5 * z).min(nyquist);
    let omin = opts.min_order.max(0.0);
    if omax <= omin {
        return Err(PlotError::Data(format!(
            "empty order range [{omin}, {omax}]"
        )));
    }
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (o, a) in s.freq_hz.iter().zip(&s.amplitude) {
        if *o >= omin && *o <= omax && *o > 0.0 {
            x.push(*o);
            y.push(a * f);
        }
    }
    let mut markers: Vec<Marker> = (1..)
        .map(|k| k as f64 * z)
        .take_while(|&o| o <= omax)
        .filter(|&o| o >= omin)
        .map(|o| Marker::line(o, format!("{o:.0}")))
        .collect();
    // sidebands: the largest peaks within a quarter order of k Z_p + n, n != 0
    let mut side: Vec<(f64, f64, String)> =
        crate::analysis::spectrum::peaks(&s, 1.0, z as u32, &[], 200, 1e-3, 0.0)
            .into_iter()
            .filter(|p| p.freq_hz >= omin && p.freq_hz <= omax)
            .filter_map(|p| {
                let total = p.freq_hz.round();
                let k = (total / z).round();
                let n = total - k * z;
                let near = (p.freq_hz - total).abs() <= 0.25 && n.abs() <= SIDEBAND_MAX_N;
                (near && k >= 1.0 && n != 0.0).then(|| {
                    let sign = if n > 0.0 { '+' } else { '-' };
                    (
                        p.freq_hz,
                        p.amplitude * f,
                        format!("{:.0}{sign}{:.0}", k * z, n.abs()),
                    )
                })
            })
            .collect();
    side.sort_by(|a, b| b.1.total_cmp(&a.1));
    side.truncate(opts.sidebands);
    markers.extend(side.into_iter().map(|(o, a, l)| Marker {
        x: o,
        label: l,
        at_y: Some(a),
    }));
    let name = signal_name(signal);
    let title = opts.title.clone().unwrap_or_else(|| {
        format!(
            "Order spectrum of {name}: {} ({revs} rev., mesh order {z:.0})",
            rec.case_label()
        )
    });
    let chart = amplitude_chart(
        "order (events per pinion revolution)",
        axis(&format!("{name} amplitude"), &unit),
        (x, y),
        markers,
        opts.log,
        (omin, omax),
    );
    Ok(Figure::grid(title, vec![chart], 1))
}

/// Options of [`spectrogram`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrogramOptions {
    /// Window length (s).
    pub window_s: f64,
    /// Overlap of consecutive windows, in [0, 1).
    pub overlap: f64,
    /// Highest frequency shown (Hz); `None` = 4.5 times the highest mesh frequency.
    pub fmax_hz: Option<f64>,
    /// Colour range below the largest amplitude (dB).
    pub range_db: f64,
    /// Figure title (default: signal and case).
    pub title: Option<String>,
}

impl Default for SpectrogramOptions {
    fn default() -> Self {
        Self {
            window_s: 0.025,
            overlap: 0.5,
            fmax_hz: None,
            range_db: 60.0,
            title: None,
        }
    }
}

/// Short-time spectrum of a record's signal (time against frequency, colour = amplitude in dB
/// re 1 display unit, [`stft`](super::stft)) with the instantaneous mesh frequency
/// Z_p n(t) / 60 from the run's `speed` (constant-speed runs: its speed) and its 2nd and 3rd
/// harmonics drawn over it (dashed, so that the ridge under them stays visible).
pub fn spectrogram(
    rec: &SimRecord,
    signal: &str,
    opts: &SpectrogramOptions,
) -> Result<Figure, PlotError> {
    let sig = scalar_signal(rec, signal)?;
    let (f, unit) = display_units(signal, &sig.units);
    let fs = 1.0 / rec.dt_s;
    if !(opts.window_s > 0.0 && opts.overlap >= 0.0 && opts.overlap < 1.0) {
        return Err(PlotError::Data(format!(
            "window {} s, overlap {}: need a window > 0 and an overlap in [0, 1)",
            opts.window_s, opts.overlap
        )));
    }
    let n_win = (opts.window_s * fs).round() as usize;
    let hop = ((n_win as f64 * (1.0 - opts.overlap)).round() as usize).max(1);
    let st = super::stft(&sig.data, fs, n_win, hop, n_win.next_power_of_two())?;
    let z = rec.teeth_pinion() as f64;
    let speed: Vec<f64> = match rec.signals.get("speed") {
        Some(v) if v.columns() == 1 => v.data.clone(),
        _ => vec![rec.speed_rpm; rec.t.len()],
    };
    let f_mesh: Vec<f64> = speed.iter().map(|n| z * n / 60.0).collect();
    let top_mesh = f_mesh.iter().cloned().fold(0.0, f64::max);
    let fmax = opts.fmax_hz.unwrap_or(4.5 * top_mesh).min(0.5 * fs);
    let df = fs / (2 * (st.bins() - 1)) as f64;
    let shown = ((fmax / df).floor() as usize + 1).min(st.bins());
    // at most ~240 rows: the largest amplitude of each group of bins
    let pool = shown.div_ceil(240).max(1);
    let rows = shown.div_ceil(pool);
    let db = |a: f64| 20.0 * (a * f).max(1e-300).log10();
    let mut values = Vec::with_capacity(st.t_s.len() * rows);
    for i in 0..st.t_s.len() {
        let fr = st.frame(i);
        for j in 0..rows {
            let (a, b) = (j * pool, ((j + 1) * pool).min(shown));
            values.push(db(fr[a..b].iter().cloned().fold(0.0, f64::max)));
        }
    }
    let top = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let t0 = rec.t[0];
    let half = 0.5 * hop as f64 / fs;
    let mut x_edges: Vec<f64> = st.t_s.iter().map(|t| t0 + t - half).collect();
    x_edges.push(t0 + st.t_s[st.t_s.len() - 1] + half);
    let y_edges: Vec<f64> = (0..=rows)
        .map(|j| ((j * pool) as f64 - 0.5).max(0.0) * df)
        .collect();
    let (xa, xb) = (x_edges[0], x_edges[x_edges.len() - 1]);
    let series = (1..=3)
        .filter(|&k| k == 1 || k as f64 * top_mesh <= fmax)
        .map(|k| {
            let label = if k == 1 {
                format!("mesh frequency f_m = {z:.0} n(t) / 60")
            } else {
                format!("{k} f_m")
            };
            let (t, y): (Vec<f64>, Vec<f64>) = rec
                .t
                .iter()
                .zip(&f_mesh)
                .filter(|(t, _)| **t >= xa && **t <= xb)
                .map(|(t, fm)| (*t, k as f64 * fm))
                .unzip();
            Series::line(label, t, y)
                .with_style(SeriesStyle::Dashed)
                .with_color(if k == 1 {
                    (255, 40, 40)
                } else {
                    (255, 150, 150)
                })
                .with_width(1.5)
        })
        .collect();
    let name = signal_name(signal);
    let title = opts.title.clone().unwrap_or_else(|| {
        format!(
            "Spectrogram of {name}: {} (window {:.0} ms, {:.0} % overlap)",
            rec.case_label(),
            1e3 * n_win as f64 / fs,
            100.0 * opts.overlap
        )
    });
    let chart = LineChart {
        x_label: "time (s)".into(),
        y_label: "frequency (Hz)".into(),
        series,
        x_range: Some((xa, xb)),
        y_range: Some((0.0, fmax)),
        heatmap: Some(super::Heatmap {
            x_edges,
            y_edges,
            values,
            range: (top - opts.range_db, top),
            label: format!(
                "{name} amplitude (dB re 1 {})",
                if unit.is_empty() { "unit" } else { &unit }
            ),
        }),
        ..Default::default()
    };
    Ok(Figure::grid(title, vec![chart], 1))
}
