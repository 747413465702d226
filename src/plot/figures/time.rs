//! Time series of one or more records (figure 6) and two records over each other with
//! their difference (the check mode's surrogate and coupled runs).

use super::*;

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
