//! Plots as PNG and SVG with no system library: `plotters` with its pure-Rust bitmap and SVG
//! backends and a bundled TTF font (DejaVu Sans, `assets/fonts/`), registered once.
//!
//! Two layers:
//! * drawing ([`figure`], [`line_chart`], [`render_as`]) from plain data: a [`Figure`] is a grid of
//!   [`LineChart`] panels, each with [`Series`] (x/y slices, label, style), vertical
//!   [`Marker`]s (e.g. mesh harmonics), axis labels with their units and an optional log scale;
//! * the paper's figures built from the project's data ([`figures`]): time series (figure 6),
//!   spectra (7-8), mesh stiffness (4b), film and friction along the path of contact (5),
//!   condition indicators against crack (9) and surrogate/coupled overlays.
//!
//! The output format follows the extension of the path: `.png`, `.svg`, or none for both
//! (`F.png` and `F.svg`). Every file is written atomically (temporary name, then rename).

pub mod data;
pub mod figures;
mod render;

pub use data::{stft, Signal, SimRecord, Stft};
pub use render::{figure, line_chart, outputs_for, render_as, Format};

use std::path::PathBuf;

/// Errors of the plotting layer.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The output file could not be written.
    #[error("cannot write plot {path}: {message}", path = .path.display())]
    Io {
        /// File concerned.
        path: PathBuf,
        /// What the operating system or the encoder said.
        message: String,
    },
    /// The output path has an extension that is neither `png` nor `svg`.
    #[error("plot output {path}: unknown extension (use .png, .svg, or none for both)", path = .path.display())]
    Extension {
        /// The path as given.
        path: PathBuf,
    },
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Backend(String),
    /// The bundled font could not be registered.
    #[error("the bundled font assets/fonts/DejaVuSans.ttf is not a valid TrueType font")]
    Font,
    /// The data cannot be plotted (empty, mismatched lengths, missing column or signal).
    #[error("{0}")]
    Data(String),
    /// An input HDF5 file could not be read.
    #[error(transparent)]
    H5(#[from] crate::io::h5::H5Error),
    /// A contact map is unusable.
    #[error(transparent)]
    Map(#[from] crate::maps::MapError),
    /// Model set-up failed (configuration, geometry, stiffness).
    #[error(transparent)]
    Model(#[from] crate::Error),
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// Solid line (NaN values break the line).
    #[default]
    Line,
    /// Dashed line.
    Dashed,
    /// Markers only.
    Points,
    /// Line with markers.
    LinePoints,
}

/// One curve of a panel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text ("" = no legend entry).
    pub label: String,
    /// Abscissae (plot units).
    pub x: Vec<f64>,
    /// Ordinates (plot units), same length as `x`; non-finite values leave gaps.
    pub y: Vec<f64>,
    /// Drawing style.
    pub style: SeriesStyle,
    /// Line width relative to the default (0 = default).
    pub width: f64,
    /// Colour (RGB) instead of the palette's.
    pub color: Option<(u8, u8, u8)>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Line,
            width: 0.0,
            color: None,
        }
    }

    /// The same series with another style.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series with a line `width` relative to the default.
    pub fn with_width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }

    /// The same series in colour `rgb`.
    pub fn with_color(mut self, rgb: (u8, u8, u8)) -> Self {
        self.color = Some(rgb);
        self
    }
}

/// A vertical line across a panel at `x` with an optional label at its top (labels are kept
/// inside the axes and staggered so that they neither overlap nor leave the panel); or, with
/// `at_y`, a label over the data point (x, y) (e.g. a sideband peak) and no line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Marker {
    /// Position (plot units of the x axis).
    pub x: f64,
    /// Label ("" = none).
    pub label: String,
    /// Label a point at this ordinate instead of drawing a line.
    pub at_y: Option<f64>,
}

impl Marker {
    /// A vertical line at `x` labelled `label`.
    pub fn line(x: f64, label: impl Into<String>) -> Self {
        Self {
            x,
            label: label.into(),
            at_y: None,
        }
    }
}

/// A colour map over a panel's axes (e.g. a spectrogram): cell (i, j) spans
/// `x_edges[i]..x_edges[i + 1]` by `y_edges[j]..y_edges[j + 1]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Heatmap {
    /// Cell edges along x (plot units), increasing; one more than the cells.
    pub x_edges: Vec<f64>,
    /// Cell edges along y (plot units), increasing; one more than the cells.
    pub y_edges: Vec<f64>,
    /// Values, row-major by x: `values[i * ny + j]`; non-finite cells are left blank.
    pub values: Vec<f64>,
    /// Values mapped to the ends of the colour scale (lower values are clamped).
    pub range: (f64, f64),
    /// Colour-bar label with its unit.
    pub label: String,
}

/// One panel: axes, curves and markers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LineChart {
    /// Panel letter as the paper prints it, e.g. "(b)" ("" = none), at the top left.
    pub letter: String,
    /// Panel caption.
    pub title: String,
    /// x-axis description with its unit, e.g. "time (ms)".
    pub x_label: String,
    /// y-axis description with its unit, e.g. "DTE (µm)".
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// Logarithmic y axis (non-positive values are left out).
    pub log_y: bool,
    /// Fixed x range; `None` = the data's.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` = the data's with a 5 % margin.
    pub y_range: Option<(f64, f64)>,
    /// A colour map under the curves (spectrogram), with its colour bar at the right.
    pub heatmap: Option<Heatmap>,
}

/// A grid of panels under one title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title over the whole figure ("" = none).
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<LineChart>,
    /// Panels per row (at least 1).
    pub columns: usize,
    /// Size in pixels (PNG) / user units (SVG).
    pub size: (u32, u32),
    /// Scale of text, line widths and margins (dots per inch / 100): a figure twice as large
    /// at scale 2 looks the same, with finer detail.
    pub scale: f64,
}

impl Figure {
    /// A figure of `panels` in `columns` columns, sized 640 x 420 per panel (plus the title).
    pub fn grid(title: impl Into<String>, panels: Vec<LineChart>, columns: usize) -> Self {
        let columns = columns.max(1);
        let rows = panels.len().div_ceil(columns).max(1);
        let (w, h) = if panels.len() <= 1 {
            (1000, 620)
        } else {
            (640 * columns as u32, 420 * rows as u32 + 50)
        };
        Self {
            title: title.into(),
            panels,
            columns,
            size: (w, h),
            scale: 1.0,
        }
    }

    /// The same figure with panel letters ("(a)", ...) on its first panels, in order.
    pub fn lettered(mut self, letters: &[&str]) -> Self {
        for (p, l) in self.panels.iter_mut().zip(letters) {
            p.letter = l.to_string();
        }
        self
    }

    /// Pixel size and resolution: `dpi` / 100 scales text and lines (default 100) and the
    /// default size with them; `width`/`height` (pixels) override the size.
    pub fn sized(mut self, width: Option<u32>, height: Option<u32>, dpi: Option<f64>) -> Self {
        let scale = dpi.map_or(1.0, |d| d / 100.0);
        self.scale = scale;
        self.size = (
            width.unwrap_or((self.size.0 as f64 * scale).round() as u32),
            height.unwrap_or((self.size.1 as f64 * scale).round() as u32),
        );
        self
    }
}

/// Allowed `--width`/`--height` (pixels) and `--dpi` of a figure.
pub const SIZE_RANGE_PX: (u32, u32) = (200, 12_000);
/// Allowed dots per inch (100 is the default look).
pub const DPI_RANGE: (f64, f64) = (50.0, 600.0);
