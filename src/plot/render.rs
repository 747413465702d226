//! Drawing a [`Figure`] with plotters onto the bitmap (PNG) or SVG backend.

use super::{Figure, LineChart, PlotError, SeriesStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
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
        if let Some(h) = &p.heatmap {
            let (nx, ny) = (
                h.x_edges.len().saturating_sub(1),
                h.y_edges.len().saturating_sub(1),
            );
            if nx == 0 || ny == 0 || h.values.len() != nx * ny {
                return Err(PlotError::Data(format!(
                    "panel '{}': colour map of {} values for {nx} x {ny} cells",
                    p.title,
                    h.values.len()
                )));
            }
        }
        let any = p.heatmap.is_some()
            || p.series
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
    let sc = fig.scale;
    let area = if fig.title.is_empty() {
        root.clone()
    } else {
        // the largest size up to 24 (times the scale) at which the title fits the width
        let (w, _) = root.dim_in_pixel();
        let mut size = 24.0 * sc;
        while size > 10.0 * sc {
            let style = TextStyle::from((FONT, size).into_font());
            let (tw, _) = root.estimate_text_size(&fig.title, &style).map_err(be)?;
            if (tw as f64) <= 0.92 * w as f64 {
                break;
            }
            size -= 1.0;
        }
        root.titled(&fig.title, (FONT, size).into_font())
            .map_err(be)?
    };
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols);
    let cells = area.split_evenly((rows, cols));
    for (p, cell) in fig.panels.iter().zip(cells.iter()) {
        draw_panel(cell, p, sc)?;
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
    if let Some(h) = &p.heatmap {
        if let (Some(a), Some(b), Some(c), Some(d)) = (
            h.x_edges.first(),
            h.x_edges.last(),
            h.y_edges.first(),
            h.y_edges.last(),
        ) {
            (x0, x1, y0, y1) = (x0.min(*a), x1.max(*b), y0.min(*c), y1.max(*d));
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

/// Pixels of `v` at scale `sc`, at least 1.
fn px(v: f64, sc: f64) -> u32 {
    ((v * sc).round() as u32).max(1)
}

/// Colour of series `i` of a panel.
fn series_color(p: &LineChart, i: usize) -> RGBColor {
    match p.series[i].color {
        Some((r, g, b)) => RGBColor(r, g, b),
        None => PALETTE[i % PALETTE.len()],
    }
}

/// Stroke of series `i`: thin for long series (thick lines render dense zigzags with gaps),
/// times its relative width and the figure scale.
fn series_stroke(p: &LineChart, i: usize, points: usize, sc: f64) -> u32 {
    let base = if points > 800 { 1.0 } else { 2.0 };
    let rel = if p.series[i].width > 0.0 {
        p.series[i].width
    } else {
        1.0
    };
    px(base * rel, sc)
}

/// The legend over the axes (outside them, so that it never hides data): entries in rows
/// as wide as the panel allows, starting at the plotting area's left edge `x_start`.
/// Returns the height it takes (0 without entries); draws only when `draw`.
fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &LineChart,
    sc: f64,
    x_start: i32,
    draw: bool,
) -> Result<u32, PlotError> {
    let font = TextStyle::from((FONT, 14.0 * sc).into_font());
    let (w, _) = area.dim_in_pixel();
    let (sample, gap, row_h) = (
        px(26.0, sc) as i32,
        px(18.0, sc) as i32,
        px(20.0, sc) as i32,
    );
    let (mut x, mut row) = (x_start, 0);
    let mut any = false;
    for (i, s) in p.series.iter().enumerate() {
        if s.label.is_empty() {
            continue;
        }
        let (tw, _) = area.estimate_text_size(&s.label, &font).map_err(be)?;
        let entry = sample + px(6.0, sc) as i32 + tw as i32;
        if any && x + entry > w as i32 - px(8.0, sc) as i32 {
            x = x_start;
            row += 1;
        }
        any = true;
        if draw {
            let y = row * row_h + row_h / 2 + px(2.0, sc) as i32;
            let color = series_color(p, i);
            let style = ShapeStyle::from(color).stroke_width(series_stroke(p, i, 0, sc).max(2));
            match s.style {
                SeriesStyle::Points => {
                    area.draw(&Circle::new(
                        (x + sample / 2, y),
                        px(4.0, sc),
                        color.filled(),
                    ))
                    .map_err(be)?;
                }
                SeriesStyle::Dashed => {
                    for k in 0..3 {
                        let x0 = x + k * sample / 3;
                        area.draw(&PathElement::new(
                            vec![(x0, y), (x0 + sample / 5, y)],
                            style,
                        ))
                        .map_err(be)?;
                    }
                }
                SeriesStyle::Line | SeriesStyle::LinePoints => {
                    area.draw(&PathElement::new(vec![(x, y), (x + sample, y)], style))
                        .map_err(be)?;
                    if s.style == SeriesStyle::LinePoints {
                        area.draw(&Circle::new(
                            (x + sample / 2, y),
                            px(4.0, sc),
                            color.filled(),
                        ))
                        .map_err(be)?;
                    }
                }
            }
            area.draw(&Text::new(
                s.label.clone(),
                (x + sample + px(6.0, sc) as i32, y),
                font.pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(be)?;
        }
        x += entry + gap;
    }
    Ok(if any {
        ((row + 1) * row_h) as u32 + px(4.0, sc)
    } else {
        0
    })
}

/// Viridis colour at `v` in [0, 1].
fn viridis(v: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let v = if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = v * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let t = f - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + t * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The panel letter (if any) at the left of `area`, centred `y` pixels (unscaled) down.
fn draw_letter<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &LineChart,
    sc: f64,
    y: f64,
) -> Result<(), PlotError> {
    if p.letter.is_empty() {
        return Ok(());
    }
    area.draw(&Text::new(
        p.letter.clone(),
        (px(8.0, sc) as i32, px(y, sc) as i32),
        TextStyle::from((FONT, 21.0 * sc).into_font().style(FontStyle::Bold))
            .pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(be)?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    p: &LineChart,
    sc: f64,
) -> Result<(), PlotError> {
    let ((x0, x1), (y0, y1)) = ranges(p);
    let (margin, x_area, y_area) = (px(12.0, sc), px(50.0, sc), px(82.0, sc));
    let mut area = cell.clone();
    let x_start = (margin + y_area) as i32;
    // title line (with the panel letter at its left), then the legend (the letter at its left
    // when there is no title), then the axes
    let legend_h = legend_strip(&area, p, sc, x_start, false)?;
    let letter_in_legend = p.title.is_empty() && legend_h > 0;
    if !p.title.is_empty() || (!p.letter.is_empty() && !letter_in_legend) {
        let (top, rest) = area.split_vertically(px(30.0, sc));
        if !p.title.is_empty() {
            let (w, _) = top.dim_in_pixel();
            top.draw(&Text::new(
                p.title.clone(),
                ((w / 2) as i32, px(16.0, sc) as i32),
                TextStyle::from((FONT, 18.0 * sc).into_font())
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ))
            .map_err(be)?;
        }
        if !letter_in_legend {
            draw_letter(&top, p, sc, 16.0)?;
        }
        area = rest;
    }
    if legend_h > 0 {
        let (top, rest) = area.split_vertically(legend_h);
        legend_strip(&top, p, sc, x_start, true)?;
        if letter_in_legend {
            draw_letter(&top, p, sc, 12.0)?;
        }
        area = rest;
    }
    let (main, bar) = if p.heatmap.is_some() {
        let (w, _) = area.dim_in_pixel();
        let (a, b) = area.split_horizontally(w.saturating_sub(px(105.0, sc)));
        (a, Some(b))
    } else {
        (area, None)
    };
    let mut b = ChartBuilder::on(&main);
    b.margin_top(px(8.0, sc))
        .margin_bottom(margin)
        .margin_left(margin)
        .margin_right(px(28.0, sc))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    if p.log_y {
        let chart = b
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(be)?;
        draw_contents(chart, p, (y0, y1), sc)?;
    } else {
        let chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(be)?;
        draw_contents(chart, p, (y0, y1), sc)?;
    }
    if let (Some(bar), Some(h)) = (bar, &p.heatmap) {
        let (lo, hi) = h.range;
        let mut cb = ChartBuilder::on(&bar);
        cb.margin_top(px(8.0, sc))
            .margin_bottom(margin)
            .margin_left(px(4.0, sc))
            .margin_right(px(4.0, sc))
            .x_label_area_size(x_area)
            .set_label_area_size(LabelAreaPosition::Right, px(72.0, sc));
        let mut c = cb.build_cartesian_2d(0.0..1.0, lo..hi).map_err(be)?;
        let n = 128;
        c.draw_series((0..n).map(|k| {
            let (a, b) = (
                lo + (hi - lo) * k as f64 / n as f64,
                lo + (hi - lo) * (k + 1) as f64 / n as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                viridis((k as f64 + 0.5) / n as f64).filled(),
            )
        }))
        .map_err(be)?;
        let span = hi - lo;
        c.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(h.label.as_str())
            .label_style((FONT, 14.0 * sc).into_font())
            .axis_desc_style((FONT, 15.0 * sc).into_font())
            .y_labels(7)
            .y_label_formatter(&|v| linear_tick(*v, (lo, hi), span))
            .draw()
            .map_err(be)?;
    }
    Ok(())
}

/// A label box (pixels, relative to the plotting area): x0, y0, x1, y1.
type LabelBox = (i32, i32, i32, i32);

/// Whether `a` comes within `gap` pixels of a placed box.
fn overlaps(a: LabelBox, placed: &[LabelBox], gap: i32) -> bool {
    placed
        .iter()
        .any(|b| a.0 < b.2 + gap && b.0 < a.2 + gap && a.1 < b.3 + gap && b.1 < a.3 + gap)
}

fn draw_contents<'a, DB: DrawingBackend + 'a, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    p: &LineChart,
    (y0, y1): (f64, f64),
    sc: f64,
) -> Result<(), PlotError>
where
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let (xa, xb) = (chart.x_range().start, chart.x_range().end);
    let xspan = xb - xa;
    let decades = if p.log_y && y0 > 0.0 {
        (y1 / y0).log10()
    } else {
        0.0
    };
    let log = p.log_y;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style((FONT, 15.0 * sc).into_font())
        .axis_desc_style((FONT, 17.0 * sc).into_font())
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(212, 212, 212))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| linear_tick(*v, (xa, xb), xspan))
        .y_label_formatter(&|v| {
            if log {
                log_tick(*v, decades)
            } else {
                linear_tick(*v, (y0, y1), y1 - y0)
            }
        })
        .draw()
        .map_err(be)?;

    if let Some(h) = &p.heatmap {
        let ny = h.y_edges.len() - 1;
        let (lo, hi) = h.range;
        let cells = (0..h.x_edges.len() - 1).flat_map(|i| (0..ny).map(move |j| (i, j)));
        chart
            .draw_series(cells.filter_map(|(i, j)| {
                let v = h.values[i * ny + j];
                v.is_finite().then(|| {
                    Rectangle::new(
                        [
                            (h.x_edges[i], h.y_edges[j]),
                            (h.x_edges[i + 1], h.y_edges[j + 1]),
                        ],
                        viridis((v - lo) / (hi - lo)).filled(),
                    )
                })
            }))
            .map_err(be)?;
    }

    // marker lines first, under the data
    let marker_style = ShapeStyle::from(RGBColor(150, 150, 150)).stroke_width(px(1.0, sc));
    let mut markers: Vec<_> = p
        .markers
        .iter()
        .filter(|m| m.x >= xa && m.x <= xb)
        .collect();
    markers.sort_by(|a, b| a.x.total_cmp(&b.x));
    for m in markers.iter().filter(|m| m.at_y.is_none()) {
        chart
            .draw_series(DashedLineSeries::new(
                [(m.x, y0), (m.x, y1)],
                px(6.0, sc),
                px(4.0, sc),
                marker_style,
            ))
            .map_err(be)?;
    }

    for (i, s) in p.series.iter().enumerate() {
        let color = series_color(p, i);
        let (x, y) = decimate(&s.x, &s.y, 1500);
        let style = ShapeStyle::from(color).stroke_width(series_stroke(p, i, x.len(), sc));
        for seg in segments(&x, &y, p.log_y) {
            if matches!(
                s.style,
                SeriesStyle::Line | SeriesStyle::LinePoints | SeriesStyle::Dashed
            ) {
                if s.style == SeriesStyle::Dashed {
                    chart
                        .draw_series(DashedLineSeries::new(
                            seg.iter().copied(),
                            px(8.0, sc),
                            px(5.0, sc),
                            style,
                        ))
                        .map_err(be)?;
                } else {
                    chart
                        .draw_series(LineSeries::new(seg.iter().copied(), style))
                        .map_err(be)?;
                }
            }
            if matches!(s.style, SeriesStyle::Points | SeriesStyle::LinePoints) {
                chart
                    .draw_series(
                        seg.iter()
                            .map(|&(a, b)| Circle::new((a, b), px(4.0, sc), color.filled())),
                    )
                    .map_err(be)?;
            }
        }
    }

    // labels last, over the data, inside the plotting area and clear of each other: a line's
    // label beside its top (right of the line, or left of it at the right edge), staggered
    // down in rows; a point's label centred over it, moved up while it overlaps, else left out
    let pa = chart.plotting_area().strip_coord_spec();
    let base = chart.plotting_area().get_base_pixel();
    let (pw, ph) = pa.dim_in_pixel();
    let (pw, ph) = (pw as i32, ph as i32);
    let font = (FONT, 13.0 * sc).into_font().color(&RGBColor(60, 60, 60));
    let pad = px(3.0, sc) as i32;
    let mut placed: Vec<LabelBox> = Vec::new();
    for m in markers.iter().filter(|m| !m.label.is_empty()) {
        let (tw, th) = pa.estimate_text_size(&m.label, &font).map_err(be)?;
        let (tw, th) = (tw as i32, th as i32);
        let (bx, by) = chart.backend_coord(&(m.x, m.at_y.unwrap_or(y1)));
        let (lx, ly) = (bx - base.0, by - base.1);
        let spot = match m.at_y {
            None => {
                let mut x0 = lx + pad;
                if x0 + tw > pw - 2 {
                    x0 = lx - pad - tw;
                }
                let x0 = x0.clamp(2, (pw - tw - 2).max(2));
                (0..5)
                    .map(|row| {
                        let y0 = pad + row * (th + pad);
                        (x0, y0, x0 + tw, y0 + th)
                    })
                    .find(|b| !overlaps(*b, &placed, pad))
            }
            Some(_) => {
                let x0 = (lx - tw / 2).clamp(2, (pw - tw - 2).max(2));
                (0..4)
                    .map(|k| {
                        let y0 = (ly - pad - th - k * (th + pad)).max(2);
                        (x0, y0, x0 + tw, y0 + th)
                    })
                    .find(|b| !overlaps(*b, &placed, pad) && b.3 < ph)
            }
        };
        let Some(b) = spot else { continue };
        placed.push(b);
        pa.draw(&Rectangle::new(
            [(b.0 - 1, b.1 - 1), (b.2 + 1, b.3 + 1)],
            WHITE.mix(0.8).filled(),
        ))
        .map_err(be)?;
        pa.draw(&Text::new(m.label.clone(), (b.0, b.1), font.clone()))
            .map_err(be)?;
    }
    Ok(())
}

/// Tick label of a linear axis over `range`: one format per axis (exponent form when the
/// axis reaches 1e5 or stays below 1e-3, else the shortest plain decimals); rounding noise
/// (below 1e-9 of the span) is zero.
fn linear_tick(v: f64, range: (f64, f64), span: f64) -> String {
    let m = range.0.abs().max(range.1.abs());
    if v.abs() <= 1e-9 * span.abs() {
        "0".into()
    } else if !(1e-3..1e5).contains(&m) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

/// Superscript digits of an integer exponent.
fn superscript(e: i32) -> String {
    const D: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s: String = e
        .unsigned_abs()
        .to_string()
        .chars()
        .map(|c| D[c.to_digit(10).unwrap_or(0) as usize])
        .collect();
    if e < 0 {
        s.insert(0, '⁻');
    }
    s
}

/// Tick label of a log axis spanning `decades`: one format for the whole axis, powers of ten
/// 10ⁿ; ticks between decades unlabelled unless the axis spans less than 1.5 decades
/// (then m×10ⁿ).
fn log_tick(v: f64, decades: f64) -> String {
    if !(v > 0.0 && v.is_finite()) {
        return String::new();
    }
    let mut e = v.log10().floor() as i32;
    let mut m = v / 10f64.powi(e);
    if m >= 9.9999 {
        e += 1;
        m /= 10.0;
    }
    if (m - 1.0).abs() < 1e-4 {
        format!("10{}", superscript(e))
    } else if decades < 1.5 {
        let t = format!("{m:.2}");
        let t = t.trim_end_matches('0').trim_end_matches('.');
        format!("{t}×10{}", superscript(e))
    } else {
        String::new()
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
    fn ticks_have_one_format_per_axis() {
        assert_eq!(linear_tick(0.0, (0.0, 1.0), 1.0), "0");
        assert_eq!(linear_tick(-5.6e-17, (-0.4, 0.4), 0.8), "0");
        assert_eq!(linear_tick(2.5, (0.0, 3.0), 3.0), "2.5");
        assert_eq!(linear_tick(1500.0, (0.0, 6000.0), 6000.0), "1500");
        // an axis reaching 1e5: every tick in exponent form, 5e4 too
        assert_eq!(linear_tick(5e4, (0.0, 1.5e5), 1.5e5), "5.0e4");
        assert_eq!(linear_tick(1.5e8, (0.0, 2e8), 2e8), "1.5e8");
        // a log axis over decades: powers of ten only, the ticks between unlabelled
        assert_eq!(log_tick(1e-4, 5.0), "10⁻⁴");
        assert_eq!(log_tick(0.001, 5.0), "10⁻³");
        assert_eq!(log_tick(10.0, 5.0), "10¹");
        assert_eq!(log_tick(1.0, 5.0), "10⁰");
        assert_eq!(log_tick(2e-4, 5.0), "");
        assert_eq!(log_tick(2e-4, 1.0), "2×10⁻⁴");
    }
}
