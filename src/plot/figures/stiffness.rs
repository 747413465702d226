//! Mesh stiffness over the mesh cycle (figure 4b), from the models or from runs.

use super::*;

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
