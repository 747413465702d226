//! `tribogear plot <kind>`: PNG and SVG figures (paper figures 4b-9 and check-mode
//! overlays). The output format follows `--out`: `.png`, `.svg`, or no extension for both.
//! The drawing is in the library (`tribogear::plot`); this only reads inputs.

use super::load_config;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use tribogear::io::h5::H5Reader;
use tribogear::plot::{self, figures, SimRecord};

#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Time series of simulate outputs over each other (figure 6).
    Timeseries(TimeseriesArgs),
    /// Amplitude spectrum of a simulate output with the mesh harmonics marked (figures 7-8).
    Spectrum(SpectrumArgs),
    /// Mesh stiffness over mesh cycles for several crack severities (figure 4b).
    Stiffness(StiffnessArgs),
    /// Film thickness, friction and load of the cracked tooth pair along the path of contact
    /// for several crack severities (figure 5), from a contact map or from simulate outputs.
    Film(FilmArgs),
    /// RMS and kurtosis of dte, z_p, x_p against crack severity from a sweep table (figure 9).
    Indicators(IndicatorsArgs),
    /// Short-time spectrum of a simulate output (time against frequency, colour = amplitude
    /// in dB) with the instantaneous mesh frequency from the run's speed drawn over it; for
    /// run-ups and coast-downs (`simulate --profile`).
    Spectrogram(SpectrogramArgs),
    /// Surrogate vs coupled run: a check-mode file (groups surrogate/, coupled/) or two
    /// simulate outputs, with their difference.
    Overlay(OverlayArgs),
}

/// Options every kind shares.
#[derive(Debug, clap::Args)]
pub struct OutArgs {
    /// Output: F.png, F.svg, or F without extension for both.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Figure title (default: generated from the data).
    #[arg(long)]
    title: Option<String>,
    /// Width in pixels (default: the figure's own, times --dpi / 100).
    #[arg(long, value_name = "PX")]
    width: Option<u32>,
    /// Height in pixels (default: the figure's own, times --dpi / 100).
    #[arg(long, value_name = "PX")]
    height: Option<u32>,
    /// Resolution: text and lines scale with dpi / 100 (default 100).
    #[arg(long, value_name = "N")]
    dpi: Option<f64>,
}

impl OutArgs {
    /// Refuse a size or resolution outside the allowed ranges, naming option, value and range.
    fn check(&self) -> Result<()> {
        let (lo, hi) = plot::SIZE_RANGE_PX;
        for (name, v) in [("--width", self.width), ("--height", self.height)] {
            if let Some(v) = v.filter(|v| !(lo..=hi).contains(v)) {
                bail!("{name} {v}: must be between {lo} and {hi} pixels");
            }
        }
        let (lo, hi) = plot::DPI_RANGE;
        if let Some(d) = self.dpi.filter(|d| !(*d >= lo && *d <= hi)) {
            bail!("--dpi {d}: must be between {lo} and {hi}");
        }
        Ok(())
    }
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct TimeseriesArgs {
    /// Outputs of `tribogear simulate --out` (one curve each).
    #[arg(required = true, num_args = 1..)]
    files: Vec<PathBuf>,
    /// Signal: dte, z_p, x_p, z_g, x_g, theta_p, theta_g, mesh_force, tooth_force, mu, h_c, s.
    #[arg(long, default_value = "dte")]
    signal: String,
    /// Plot only the first N pinion revolutions of each record.
    #[arg(long, value_name = "N")]
    revolutions: Option<f64>,
    /// Legend labels, comma separated (default: model and crack of each file).
    #[arg(long, value_delimiter = ',')]
    labels: Vec<String>,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SpectrumArgs {
    /// Output of `tribogear simulate --out`.
    file: PathBuf,
    /// Signal (scalar): dte, z_p, x_p, z_g, x_g, mesh_force, ...
    #[arg(long, default_value = "dte")]
    signal: String,
    /// Lowest frequency shown (Hz).
    #[arg(long, value_name = "HZ", default_value_t = 0.0)]
    fmin: f64,
    /// Highest frequency shown (Hz; default 6 mesh frequencies).
    #[arg(long, value_name = "HZ")]
    fmax: Option<f64>,
    /// Logarithmic amplitude axis.
    #[arg(long)]
    log: bool,
    /// Also mark the natural frequencies of the linearised model (modes that deflect the mesh).
    #[arg(long, conflicts_with = "order")]
    modes: bool,
    /// Order spectrum (order tracking): resampled to the shaft angle, x axis in orders, mesh
    /// orders (42, 84, ...) marked and the largest sidebands (42 +- n) labelled.
    #[arg(long, conflicts_with_all = ["fmin", "fmax"])]
    order: bool,
    /// Samples per revolution of the order resampling.
    #[arg(long, value_name = "N", default_value_t = 4096, requires = "order")]
    samples_per_rev: usize,
    /// Lowest order shown (with --order).
    #[arg(long, value_name = "ORDER", default_value_t = 0.0, requires = "order")]
    min_order: f64,
    /// Highest order shown (with --order; default 4.5 mesh orders).
    #[arg(long, value_name = "ORDER", requires = "order")]
    max_order: Option<f64>,
    /// Sideband peaks labelled (with --order).
    #[arg(long, value_name = "N", default_value_t = 8, requires = "order")]
    sidebands: usize,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SpectrogramArgs {
    /// Output of `tribogear simulate --out` (e.g. with --profile).
    file: PathBuf,
    /// Signal (scalar): dte, z_p, x_p, z_g, x_g, mesh_force, ...
    #[arg(long, default_value = "dte")]
    signal: String,
    /// Window length (s).
    #[arg(long, value_name = "S", default_value_t = 0.025)]
    window_s: f64,
    /// Overlap of consecutive windows, 0 to 0.95.
    #[arg(long, value_name = "X", default_value_t = 0.5)]
    overlap: f64,
    /// Highest frequency shown (Hz; default 4.5 times the highest mesh frequency).
    #[arg(long, value_name = "HZ")]
    fmax: Option<f64>,
    /// Colour range below the largest amplitude (dB).
    #[arg(long, value_name = "DB", default_value_t = 60.0)]
    range_db: f64,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct StiffnessArgs {
    #[command(flatten)]
    config: super::ConfigArg,
    /// Crack severities, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "0,0.35,0.7")]
    cracks: Vec<f64>,
    /// Mesh cycles shown, from one cycle before the cracked tooth enters; Z_p or more shows
    /// the whole revolution.
    #[arg(long, value_name = "N", default_value_t = 4.0)]
    cycles: f64,
    /// Samples per mesh period (default: the config's stiffness.samples_per_mesh).
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Instead of the quasi-static curves: simulate outputs (e.g. traditional, DDC and TDC);
    /// draws the mesh stiffness each run's integrator used under its dynamic tooth force and
    /// the cracked tooth's load-distribution factor (figure 4b).
    #[arg(long, value_name = "FILE.h5", num_args = 1.., conflicts_with_all = ["cracks", "samples", "config"])]
    runs: Vec<PathBuf>,
    /// Legend labels for --runs, comma separated (default: model and crack of each file).
    #[arg(long, value_delimiter = ',', requires = "runs")]
    labels: Vec<String>,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct FilmArgs {
    /// Contact map: film and friction along the path under static load sharing.
    #[arg(long, value_name = "MAP.h5", conflicts_with = "runs")]
    maps: Option<PathBuf>,
    /// Instead of a map: simulate outputs (one per crack severity); the cracked tooth's first
    /// complete pass in each.
    #[arg(long, value_name = "FILE.h5", num_args = 1..)]
    runs: Vec<PathBuf>,
    /// Configuration (with --maps; default: the one the map was built with).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Crack severities (with --maps), comma separated.
    #[arg(long, value_delimiter = ',', default_value = "0,0.35,0.7")]
    cracks: Vec<f64>,
    /// Mesh force as a fraction of the nominal T_p / r_bp (with --maps).
    #[arg(long, value_name = "X", default_value_t = 1.0)]
    load_fraction: f64,
    /// Legend labels for --runs, comma separated (default: crack of each file).
    #[arg(long, value_delimiter = ',')]
    labels: Vec<String>,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(Debug, clap::Args)]
pub struct IndicatorsArgs {
    /// Table written by `tribogear sweep --out`.
    file: PathBuf,
    #[command(flatten)]
    out: OutArgs,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct OverlayArgs {
    /// A check-mode output (groups surrogate/ and coupled/), or two simulate outputs.
    #[arg(required = true, num_args = 1..=2)]
    files: Vec<PathBuf>,
    /// Signal: dte, z_p, x_p, mesh_force, tooth_force, mu, h_c, ...
    #[arg(long, default_value = "dte")]
    signal: String,
    /// Labels of the two runs (default: surrogate,coupled).
    #[arg(long, value_delimiter = ',')]
    labels: Vec<String>,
    /// Plot only the first N pinion revolutions.
    #[arg(long, value_name = "N")]
    revolutions: Option<f64>,
    #[command(flatten)]
    out: OutArgs,
}

/// The files a plot command reads and the `--out` it was given.
fn inputs_and_out(c: &Command) -> (Vec<PathBuf>, &Path) {
    match c {
        Command::Timeseries(a) => (a.files.clone(), &a.out.out),
        Command::Spectrum(a) => (vec![a.file.clone()], &a.out.out),
        Command::Spectrogram(a) => (vec![a.file.clone()], &a.out.out),
        Command::Stiffness(a) => (
            a.config.config.iter().chain(&a.runs).cloned().collect(),
            &a.out.out,
        ),
        Command::Film(a) => (
            a.maps
                .iter()
                .chain(&a.runs)
                .chain(&a.config)
                .cloned()
                .collect(),
            &a.out.out,
        ),
        Command::Indicators(a) => (vec![a.file.clone()], &a.out.out),
        Command::Overlay(a) => (a.files.clone(), &a.out.out),
    }
}

/// The size options of a plot command.
fn out_args(c: &Command) -> &OutArgs {
    match c {
        Command::Timeseries(a) => &a.out,
        Command::Spectrum(a) => &a.out,
        Command::Spectrogram(a) => &a.out,
        Command::Stiffness(a) => &a.out,
        Command::Film(a) => &a.out,
        Command::Indicators(a) => &a.out,
        Command::Overlay(a) => &a.out,
    }
}

/// Refuse numbers that would plot nothing or nonsense (zero, negative, NaN windows).
fn check_numbers(c: &Command) -> Result<()> {
    use super::positive;
    out_args(c).check()?;
    match c {
        Command::Timeseries(TimeseriesArgs { revolutions, .. })
        | Command::Overlay(OverlayArgs { revolutions, .. }) => {
            if let Some(r) = revolutions {
                positive("--revolutions", *r)?;
            }
        }
        Command::Spectrum(a) => {
            if !(a.fmin.is_finite() && a.fmin >= 0.0) {
                bail!("--fmin {}: must be a finite number >= 0", a.fmin);
            }
            if let Some(f) = a.fmax {
                positive("--fmax", f)?;
            }
            if !(a.min_order.is_finite() && a.min_order >= 0.0) {
                bail!("--min-order {}: must be a finite number >= 0", a.min_order);
            }
            if let Some(o) = a.max_order {
                positive("--max-order", o)?;
            }
        }
        Command::Spectrogram(a) => {
            positive("--window-s", a.window_s)?;
            if !(a.overlap >= 0.0 && a.overlap <= 0.95) {
                bail!("--overlap {}: must be between 0 and 0.95", a.overlap);
            }
            if let Some(f) = a.fmax {
                positive("--fmax", f)?;
            }
            positive("--range-db", a.range_db)?;
        }
        Command::Stiffness(a) => {
            positive("--cycles", a.cycles)?;
            if a.samples.is_some_and(|n| n < 4) {
                bail!("--samples {:?}: need at least 4 per mesh period", a.samples);
            }
        }
        Command::Film(a) => {
            positive("--load-fraction", a.load_fraction)?;
        }
        Command::Indicators(_) => {}
    }
    Ok(())
}

pub fn run(c: Command) -> Result<()> {
    check_numbers(&c)?;
    let (inputs, out) = inputs_and_out(&c);
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    for (p, _) in plot::outputs_for(out)? {
        super::refuse_input_as_output("--out", &p, &inputs)?;
    }
    let (width, height, dpi) = {
        let o = out_args(&c);
        (o.width, o.height, o.dpi)
    };
    let (fig, out) = match c {
        Command::Timeseries(a) => {
            let recs = a
                .files
                .iter()
                .map(|f| read_record(f, ""))
                .collect::<Result<Vec<_>>>()?;
            (
                figures::timeseries(
                    &recs,
                    &a.labels,
                    &a.signal,
                    a.revolutions,
                    a.out.title.as_deref(),
                )?,
                a.out.out,
            )
        }
        Command::Spectrum(a) if a.order => {
            let rec = read_record(&a.file, "")?;
            let opts = figures::OrderOptions {
                samples_per_rev: a.samples_per_rev,
                min_order: a.min_order,
                max_order: a.max_order,
                log: a.log,
                sidebands: a.sidebands,
                title: a.out.title.clone(),
            };
            (
                figures::order_spectrum(&rec, &a.signal, &opts)
                    .with_context(|| format!("order spectrum of {}", a.file.display()))?,
                a.out.out,
            )
        }
        Command::Spectrogram(a) => {
            let rec = read_record(&a.file, "")?;
            let opts = figures::SpectrogramOptions {
                window_s: a.window_s,
                overlap: a.overlap,
                fmax_hz: a.fmax,
                range_db: a.range_db,
                title: a.out.title.clone(),
            };
            (
                figures::spectrogram(&rec, &a.signal, &opts)
                    .with_context(|| format!("spectrogram of {}", a.file.display()))?,
                a.out.out,
            )
        }
        Command::Spectrum(a) => {
            let rec = read_record(&a.file, "")?;
            let mut opts = figures::SpectrumOptions {
                fmin_hz: a.fmin,
                fmax_hz: a.fmax,
                log: a.log,
                title: a.out.title.clone(),
                ..Default::default()
            };
            if a.modes {
                let cfg = rec
                    .config
                    .as_ref()
                    .context("--modes: the file stores no configuration")?;
                let r = tribogear::io::h5::H5Reader::open(&a.file)?;
                let (natural, stored) = tribogear::output::mesh_modes_of_run(&r, "/", cfg)?;
                if !stored {
                    eprintln!(
                        "note: {} stores no mesh modes of its model (older version); marking the \
                         modes at the constant-Hertz mesh stiffness",
                        a.file.display()
                    );
                }
                opts.natural_hz = natural;
            }
            (figures::spectrum(&rec, &a.signal, &opts)?, a.out.out)
        }
        Command::Stiffness(a) if !a.runs.is_empty() => {
            let recs = a
                .runs
                .iter()
                .map(|f| read_record(f, ""))
                .collect::<Result<Vec<_>>>()?;
            let labels: Vec<String> = recs
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    a.labels
                        .get(i)
                        .filter(|l| !l.is_empty())
                        .cloned()
                        .unwrap_or_else(|| r.default_label())
                })
                .collect();
            (
                figures::mesh_stiffness_from_runs(
                    &recs,
                    &labels,
                    a.cycles,
                    a.out.title.as_deref(),
                )?,
                a.out.out,
            )
        }
        Command::Stiffness(a) => {
            let cfg = load_config(a.config.config.as_deref())?;
            let samples = a.samples.unwrap_or(cfg.stiffness.samples_per_mesh);
            (
                figures::mesh_stiffness(
                    &cfg,
                    &a.cracks,
                    Some(a.cycles),
                    samples,
                    a.out.title.as_deref(),
                )?,
                a.out.out,
            )
        }
        Command::Film(a) => {
            let fig = if let Some(mp) = &a.maps {
                let map = super::read_map(mp)?;
                let cfg = match &a.config {
                    Some(p) => load_config(Some(p))?,
                    None => tribogear::config::Config::from_toml_str(
                        &map.provenance.config_toml,
                        &mp.display().to_string(),
                    )
                    .context("the configuration stored in the map")?,
                };
                map.check_physics(&cfg, &mp.display().to_string())?;
                figures::film_from_map(
                    &cfg,
                    &map,
                    &a.cracks,
                    a.load_fraction,
                    a.out.title.as_deref(),
                )?
            } else if !a.runs.is_empty() {
                let recs = a
                    .runs
                    .iter()
                    .map(|f| read_record(f, ""))
                    .collect::<Result<Vec<_>>>()?;
                figures::film_from_runs(&recs, &a.labels, a.out.title.as_deref())?
            } else {
                bail!("give --maps MAP.h5 or --runs FILE.h5...");
            };
            (fig, a.out.out)
        }
        Command::Indicators(a) => {
            let text = std::fs::read_to_string(&a.file)
                .with_context(|| format!("cannot read {}", a.file.display()))?;
            let rows = tribogear::study::sweep::read_csv(&text)
                .with_context(|| format!("reading {}", a.file.display()))?;
            (
                figures::indicators(&rows, a.out.title.as_deref())?,
                a.out.out,
            )
        }
        Command::Overlay(a) => {
            let (ra, rb) = if a.files.len() == 1 {
                let r = H5Reader::open(&a.files[0])?;
                let groups = r.group_names();
                for g in ["surrogate", "coupled"] {
                    if !groups.iter().any(|n| n == g) {
                        bail!(
                            "{} has no group `{g}/` (a check-mode output has surrogate/ and \
                             coupled/; or give two simulate outputs)",
                            a.files[0].display()
                        );
                    }
                }
                (
                    SimRecord::from_reader(&r, "surrogate")?,
                    SimRecord::from_reader(&r, "coupled")?,
                )
            } else {
                (read_record(&a.files[0], "")?, read_record(&a.files[1], "")?)
            };
            let la = a.labels.first().map_or("surrogate", String::as_str);
            let lb = a.labels.get(1).map_or("coupled", String::as_str);
            (
                figures::overlay(
                    &ra,
                    &rb,
                    [la, lb],
                    &a.signal,
                    a.revolutions,
                    a.out.title.as_deref(),
                )?,
                a.out.out,
            )
        }
    };
    let fig = fig.sized(width, height, dpi);
    for p in plot::figure(&fig, &out)? {
        println!("wrote {}", p.display());
    }
    Ok(())
}

fn read_record(path: &Path, group: &str) -> Result<SimRecord> {
    SimRecord::read(path, group).with_context(|| format!("reading {}", path.display()))
}
