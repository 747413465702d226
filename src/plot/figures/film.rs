//! Central film along the path of contact (figure 5), from a map or from runs.

use super::*;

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
