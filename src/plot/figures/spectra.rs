//! Amplitude spectra (figures 7-8), order spectra of runs under a profile and the
//! spectrogram of a run-up.

use super::*;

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
/// re 1 display unit, [`stft`](crate::plot::stft)) with the instantaneous mesh frequency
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
    let st = crate::plot::stft(&sig.data, fs, n_win, hop, n_win.next_power_of_two())?;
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
        heatmap: Some(crate::plot::Heatmap {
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
