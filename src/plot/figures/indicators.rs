//! The sweep's fault indicators over crack severity (figure 9).

use super::*;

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
