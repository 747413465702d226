//! Drawing a [`Figure`] with plotters onto the bitmap (PNG) or SVG backend.

use super::{Figure, LineChart, PlotError, SeriesStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Family name under which the bundled font is registered.
const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Register the bundled font once (every style falls back to it).
fn ensure_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Portable network graphics (bitmap).
    Png,
    /// Scalable vector graphics.
    Svg,
}

impl Format {
    /// Extension without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// The files and formats `path` stands for: `.png` or `.svg` (either case) by extension, no
/// extension for both (`path.png`, `path.svg`).
pub fn outputs_for(path: &Path) -> Result<Vec<(PathBuf, Format)>, PlotError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("png") => Ok(vec![(path.to_path_buf(), Format::Png)]),
        Some("svg") => Ok(vec![(path.to_path_buf(), Format::Svg)]),
        None => Ok([Format::Png, Format::Svg]
            .into_iter()
            .map(|f| {
                let mut name = path.as_os_str().to_os_string();
                name.push(".");
                name.push(f.extension());
                (PathBuf::from(name), f)
            })
            .collect()),
        Some(_) => Err(PlotError::Extension {
            path: path.to_path_buf(),
        }),
    }
}

/// Draw `fig` to `path` (format by extension; none = PNG and SVG). Returns the files written.
pub fn figure(fig: &Figure, path: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let outs = outputs_for(path)?;
    for (p, f) in &outs {
        render_as(fig, p, *f)?;
    }
    Ok(outs.into_iter().map(|(p, _)| p).collect())
}

/// Draw one panel as a whole figure (its title is the figure's). Returns the files written.
pub fn line_chart(chart: &LineChart, path: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut panel = chart.clone();
    let title = std::mem::take(&mut panel.title);
    figure(&Figure::grid(title, vec![panel], 1), path)
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> PlotError {
    PlotError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn be(e: impl std::fmt::Display) -> PlotError {
    PlotError::Backend(e.to_string())
}

/// Draw `fig` to `path` in `format`, atomically.
pub fn render_as(fig: &Figure, path: &Path, format: Format) -> Result<(), PlotError> {
    ensure_font()?;
    validate(fig)?;
    let (w, h) = fig.size;
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw_figure(&root, fig)?;
                root.present().map_err(be)?;
            }
            crate::io::write_atomic(path, svg.as_bytes()).map_err(|e| io_err(path, e))
        }
        Format::Png => {
            // the encoder picks the format from the extension: temporary name ending in .png,
            // in the target's directory, renamed into place when complete
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir).map_err(|e| io_err(path, e))?;
            }
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "plot".into());
            let tmp = path.with_file_name(format!(".{name}.{}.tmp.png", std::process::id()));
            let result = (|| {
                {
                    let root = BitMapBackend::new(&tmp, (w, h)).into_drawing_area();
                    draw_figure(&root, fig)?;
                    root.present().map_err(|e| io_err(path, e))?;
                }
                std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))
            })();
            if result.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            result
        }
    }
}

fn validate(fig: &Figure) -> Result<(), PlotError> {
    if fig.panels.is_empty() {
        return Err(PlotError::Data("a figure needs at least one panel".into()));
    }
    for p in &fig.panels {
        for s in &p.series {
            if s.x.len() != s.y.len() {
                return Err(PlotError::Data(format!(
                    "panel '{}', series '{}': {} x values but {} y values",
                    p.title,
                    s.label,
                    s.x.len(),
                    s.y.len()
                )));
            }
        }
        let any = p
            .series
            .iter()
            .any(|s| s.x.iter().zip(&s.y).any(|(x, y)| usable(*x, *y, p.log_y)));
        if !any {
            return Err(PlotError::Data(format!(
                "panel '{}' has no finite data to plot",
                if p.title.is_empty() {
                    &p.y_label
                } else {
                    &p.title
                }
            )));
        }
    }
    Ok(())
}

fn usable(x: f64, y: f64, log_y: bool) -> bool {
    x.is_finite() && y.is_finite() && (!log_y || y > 0.0)
}

/// Colour cycle (matplotlib's tab10).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(be)?;
    let area = if fig.title.is_empty() {
        root.clone()
    } else {
        root.titled(&fig.title, (FONT, 26).into_font())
            .map_err(be)?
    };
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols);
    let cells = area.split_evenly((rows, cols));
    for (p, cell) in fig.panels.iter().zip(cells.iter()) {
        draw_panel(cell, p)?;
    }
    Ok(())
}

/// Finite (and positive, for a log axis) data range of a panel, with margins.
fn ranges(p: &LineChart) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in &p.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if !usable(x, y, p.log_y) {
                continue;
            }
            if let Some((a, b)) = p.x_range {
                if x < a || x > b {
                    continue;
                }
            }
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        // nothing inside a fixed x range: fall back to a unit box
        (x0, x1, y0, y1) = (0.0, 1.0, if p.log_y { 1.0 } else { 0.0 }, 10.0);
    }
    let points = p
        .series
        .iter()
        .any(|s| matches!(s.style, SeriesStyle::Points | SeriesStyle::LinePoints));
    let xr = p
        .x_range
        .unwrap_or_else(|| widen(x0, x1, if points { 0.03 } else { 0.0 }));
    let yr = p.y_range.unwrap_or_else(|| {
        if p.log_y {
            let (a, b) = if y1 > y0 {
                (y0, y1)
            } else {
                (y0 * 0.5, y0 * 2.0)
            };
            (a / 1.5, b * 1.5)
        } else {
            widen(y0, y1, 0.05)
        }
    });
    (xr, yr)
}

fn widen(a: f64, b: f64, frac: f64) -> (f64, f64) {
    if b > a {
        let m = frac * (b - a);
        (a - m, b + m)
    } else {
        let d = if a == 0.0 { 1.0 } else { 0.1 * a.abs() };
        (a - d, b + d)
    }
}

/// At most about `4 * buckets` points: per bucket of x the first, min, max and last points
/// (keeps every peak of a long monotone-x signal). Non-monotone or short data pass unchanged.
fn decimate(x: &[f64], y: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let monotone = x.windows(2).all(|w| w[1] >= w[0]);
    if n <= 4 * buckets || !monotone {
        return (x.to_vec(), y.to_vec());
    }
    let per = n.div_ceil(buckets);
    let (mut ox, mut oy) = (
        Vec::with_capacity(4 * buckets),
        Vec::with_capacity(4 * buckets),
    );
    for start in (0..n).step_by(per) {
        let end = (start + per).min(n);
        let mut idx = vec![start, end - 1];
        let finite: Vec<usize> = (start..end).filter(|&i| y[i].is_finite()).collect();
        if finite.len() < end - start {
            // keep gaps: do not decimate a bucket holding NaN
            idx = (start..end).collect();
        } else {
            let lo = *finite
                .iter()
                .min_by(|&&i, &&j| y[i].total_cmp(&y[j]))
                .unwrap();
            let hi = *finite
                .iter()
                .max_by(|&&i, &&j| y[i].total_cmp(&y[j]))
                .unwrap();
            idx.push(lo);
            idx.push(hi);
            idx.sort_unstable();
            idx.dedup();
        }
        for i in idx {
            ox.push(x[i]);
            oy.push(y[i]);
        }
    }
    (ox, oy)
}

/// Contiguous runs of usable points.
fn segments(x: &[f64], y: &[f64], log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if usable(a, b, log_y) {
            cur.push((a, b));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &LineChart,
) -> Result<(), PlotError> {
    let ((x0, x1), (y0, y1)) = ranges(p);
    let mut b = ChartBuilder::on(area);
    b.margin(12).x_label_area_size(48).y_label_area_size(78);
    if !p.title.is_empty() {
        b.caption(&p.title, (FONT, 20).into_font());
    }
    if p.log_y {
        let chart = b
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(be)?;
        draw_contents(chart, p, (y0, y1))
    } else {
        let chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(be)?;
        draw_contents(chart, p, (y0, y1))
    }
}

fn draw_contents<'a, DB: DrawingBackend + 'a, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    p: &LineChart,
    (y0, y1): (f64, f64),
) -> Result<(), PlotError>
where
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let xspan = chart.x_range().end - chart.x_range().start;
    let yspan = if p.log_y { 0.0 } else { y1 - y0 };
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style((FONT, 15).into_font())
        .axis_desc_style((FONT, 17).into_font())
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v, xspan))
        .y_label_formatter(&|v| tick(*v, yspan))
        .draw()
        .map_err(be)?;

    // markers first, under the data
    let (xa, xb) = (chart.x_range().start, chart.x_range().end);
    let marker_style = ShapeStyle::from(RGBColor(150, 150, 150)).stroke_width(1);
    let mut markers: Vec<_> = p
        .markers
        .iter()
        .filter(|m| m.x >= xa && m.x <= xb)
        .collect();
    markers.sort_by(|a, b| a.x.total_cmp(&b.x));
    for (row, m) in markers.into_iter().enumerate() {
        // labels staggered over three rows so that close markers stay readable
        let row = (row % 3) as f64;
        chart
            .draw_series(DashedLineSeries::new(
                [(m.x, y0), (m.x, y1)],
                6,
                4,
                marker_style,
            ))
            .map_err(be)?;
        if !m.label.is_empty() {
            // just below the top edge (a log axis: a fraction of a decade down)
            let ytext = if p.log_y {
                y1 / 1.3f64.powf(1.0 + row)
            } else {
                y1 - (0.02 + 0.045 * row) * (y1 - y0)
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    m.label.clone(),
                    (m.x, ytext),
                    (FONT, 13).into_font().color(&RGBColor(90, 90, 90)),
                )))
                .map_err(be)?;
        }
    }

    let mut legend = false;
    for (i, s) in p.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let (x, y) = decimate(&s.x, &s.y, 1500);
        // thick lines render dense zigzags with gaps: thin lines for long series
        let width = if x.len() > 800 { 1 } else { 2 };
        let style = ShapeStyle::from(color).stroke_width(width);
        let segs = segments(&x, &y, p.log_y);
        for (k, seg) in segs.iter().enumerate() {
            let first = k == 0 && !s.label.is_empty();
            let line = matches!(
                s.style,
                SeriesStyle::Line | SeriesStyle::LinePoints | SeriesStyle::Dashed
            );
            if line {
                let anno = if s.style == SeriesStyle::Dashed {
                    chart
                        .draw_series(DashedLineSeries::new(seg.iter().copied(), 8, 5, style))
                        .map_err(be)?
                } else {
                    chart
                        .draw_series(LineSeries::new(seg.iter().copied(), style))
                        .map_err(be)?
                };
                if first {
                    legend = true;
                    anno.label(s.label.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
                }
            }
            if matches!(s.style, SeriesStyle::Points | SeriesStyle::LinePoints) {
                let anno = chart
                    .draw_series(
                        seg.iter()
                            .map(|&(a, b)| Circle::new((a, b), 4, color.filled())),
                    )
                    .map_err(be)?;
                if first && !line {
                    legend = true;
                    anno.label(s.label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 11, y), 4, color.filled()));
                }
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT, 14).into_font())
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(be)?;
    }
    Ok(())
}

/// Tick label: plain for moderate magnitudes, exponent form otherwise; rounding noise
/// (below 1e-9 of the axis span) is zero.
fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * span.abs() {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        // the shortest of a few fixed precisions that still shows the value
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_follow_the_extension() {
        let o = outputs_for(Path::new("a/b.PNG")).unwrap();
        assert_eq!(o, vec![(PathBuf::from("a/b.PNG"), Format::Png)]);
        let o = outputs_for(Path::new("a/fig6")).unwrap();
        assert_eq!(o[0].0, PathBuf::from("a/fig6.png"));
        assert_eq!(o[1], (PathBuf::from("a/fig6.svg"), Format::Svg));
        assert!(outputs_for(Path::new("x.pdf")).is_err());
    }

    #[test]
    fn decimation_keeps_extremes_and_gaps() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|v| (v * 0.01).sin()).collect();
        y[5000] = 9.0;
        y[7000] = f64::NAN;
        let (dx, dy) = decimate(&x, &y, 100);
        assert!(dx.len() < 3000);
        assert!(dy.contains(&9.0));
        assert!(dy.iter().any(|v| v.is_nan()));
        assert_eq!(segments(&dx, &dy, false).len(), 2);
    }

    #[test]
    fn ticks() {
        assert_eq!(tick(0.0, 1.0), "0");
        assert_eq!(tick(-5.6e-17, 0.8), "0");
        assert_eq!(tick(2.5, 1.0), "2.5");
        assert_eq!(tick(1500.0, 1.0), "1500");
        assert_eq!(tick(1.5e8, 1.0), "1.5e8");
    }
}
