//! Argument parsing (clap) and dispatch. Errors are `anyhow` with context here; the
//! library returns typed errors.

mod check;
mod dataset;
mod ehl;
pub mod maps;
mod modes;
mod plot;
mod progress;
mod reproduce;
mod sensitivity;
mod simulate;
mod spectrum;
mod stiffness;
mod sweep;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use tribogear::config::{Config, ContactModel};

/// Tribo-dynamics of a spur gear pair with a cracked pinion tooth running in oil.
#[derive(Debug, Parser)]
#[command(name = "tribogear", version = concat!(env!("CARGO_PKG_VERSION"), " (", env!("TRIBOGEAR_GIT_COMMIT"), ")"))]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Open contact maps without testing their per-dataset checksums (faster on very large
    /// maps; the finiteness and axis checks still run).
    #[arg(long, global = true)]
    skip_map_checksums: bool,
    /// Largest recorded time series a run may allocate (GiB); a longer run is refused
    /// before it starts, naming its size.
    #[arg(
        long,
        global = true,
        value_name = "GIB",
        default_value_t = 2.0,
        allow_negative_numbers = true
    )]
    memory_budget_gib: f64,
}

/// Options of the top-level command that every subcommand sees.
#[derive(Debug, Clone, Copy)]
struct Globals {
    skip_map_checksums: bool,
    memory_budget_bytes: f64,
}

static GLOBALS: std::sync::OnceLock<Globals> = std::sync::OnceLock::new();

fn globals() -> Globals {
    *GLOBALS.get_or_init(|| Globals {
        skip_map_checksums: false,
        memory_budget_bytes: 2.0 * GIB,
    })
}

const GIB: f64 = (1u64 << 30) as f64;

/// Read a contact map (checksums tested unless `--skip-map-checksums`), naming the file in
/// the error.
pub fn read_map(path: &Path) -> Result<tribogear::maps::ContactMap> {
    tribogear::maps::ContactMap::read_with(path, !globals().skip_map_checksums)
        .with_context(|| format!("reading map {}", path.display()))
}

/// clap parser of a `--model` value among `models`: their names listed in the help as the
/// possible values, parsed by `ContactModel`'s `FromStr` (the one spelling of a model).
fn model_arg(
    models: &'static [ContactModel],
) -> impl clap::builder::TypedValueParser<Value = ContactModel> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(models.iter().map(|m| m.name()))
        .map(|s| s.parse::<ContactModel>().expect("a listed name parses"))
}

/// `v` of the option `name` when it is a finite number > 0.
pub fn positive(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        anyhow::bail!("{name} {v}: must be a finite number > 0")
    }
}

/// Bytes the time loop records per step (`tribogear::dynamics::run::Record::BYTES_PER_STEP`:
/// time, DTE, mesh force, q, v, a and the six per-slot arrays).
const RECORD_BYTES_PER_STEP: f64 = tribogear::dynamics::run::Record::BYTES_PER_STEP as f64;

/// Recorded steps of the window of `cfg` (the time loop's rounding aside).
pub fn recorded_steps(cfg: &Config) -> f64 {
    cfg.simulation.revolutions
        * f64::from(cfg.gear.teeth_pinion)
        * cfg.simulation.steps_per_mesh as f64
}

/// Refuse a run that would record `steps` steps in each of `windows` windows (2 in check
/// mode) when that exceeds the memory budget (`--memory-budget-gib`): before anything is
/// allocated, naming the size.
pub fn check_memory_budget(steps: f64, windows: f64) -> Result<()> {
    let bytes = windows * steps * RECORD_BYTES_PER_STEP;
    let budget = globals().memory_budget_bytes;
    if bytes.is_nan() || bytes > budget {
        anyhow::bail!(
            "the run would record {steps:.3e} steps{}, {:.2} GiB, more than the memory budget \
             of {:.2} GiB: shorten it (--revolutions, --duration, --cycles) or raise \
             --memory-budget-gib",
            if windows > 1.0 {
                format!(" in each of {windows} windows")
            } else {
                String::new()
            },
            bytes / GIB,
            budget / GIB
        );
    }
    Ok(())
}

/// Refuse to write `out` when it is one of the command's `inputs` (the same file by
/// another spelling included): the input would be destroyed.
pub fn refuse_input_as_output(option: &str, out: &Path, inputs: &[&Path]) -> Result<()> {
    fn key(p: &Path) -> PathBuf {
        if let Ok(c) = p.canonicalize() {
            return c;
        }
        // not there yet: its directory resolved, its name as given
        let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
        let dir = parent
            .map(|d| d.canonicalize().unwrap_or_else(|_| d.to_path_buf()))
            .unwrap_or_else(|| std::env::current_dir().unwrap_or_default());
        dir.join(p.file_name().unwrap_or_default())
    }
    let k = key(out);
    if let Some(i) = inputs.iter().find(|i| key(i) == k) {
        anyhow::bail!(
            "{option} {} is also an input of this command ({}): refusing to overwrite it; \
             choose another output file",
            out.display(),
            i.display()
        );
    }
    Ok(())
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Structural mesh stiffness over one pinion revolution (eqs. 5-8, 10-11).
    Stiffness(stiffness::Args),
    /// One EHL (or dry) line-contact solve of a tooth pair (eqs. 9, 14-19).
    Ehl(ehl::Args),
    /// Contact maps: the offline stage (build, merge, info, verify).
    #[command(subcommand)]
    Maps(maps::Command),
    /// The fast stage: 6-DOF tribo-dynamic simulation over the maps (eqs. 1-4, 12-13).
    Simulate(simulate::Args),
    /// The surrogate against the fully coupled model (EHL solved in every step) over one window.
    Check(check::Args),
    /// Labelled runs over a grid of cracks, speeds or profiles, torques, models and noise
    /// seeds for fault-diagnosis research (resumable, shardable; docs/dataset.md).
    Dataset(dataset::Args),
    /// Natural frequencies and mode shapes of the linearised model.
    Modes(modes::Args),
    /// Condition indicators against crack severity per model (paper figure 9).
    Sweep(sweep::Args),
    /// Amplitude spectrum of a simulated signal with labelled peaks (figures 7-8).
    Spectrum(spectrum::Args),
    /// PNG/SVG figures: time series, spectra, mesh stiffness, film, indicators, overlays.
    #[command(subcommand)]
    Plot(plot::Command),
    /// The paper's study end to end: runs, check, figures and a report in one folder.
    Reproduce(reproduce::Args),
    /// The paper's findings under one-at-a-time variations of its unstated parameters.
    Sensitivity(sensitivity::Args),
}

/// Parse the command line and run.
pub fn run() -> Result<()> {
    let cli = Cli::parse();
    positive("--memory-budget-gib", cli.memory_budget_gib)?;
    let _ = GLOBALS.set(Globals {
        skip_map_checksums: cli.skip_map_checksums,
        memory_budget_bytes: cli.memory_budget_gib * GIB,
    });
    match cli.command {
        Command::Stiffness(a) => stiffness::run(a),
        Command::Ehl(a) => ehl::run(a),
        Command::Maps(c) => maps::run(c),
        Command::Simulate(a) => simulate::run(a),
        Command::Check(a) => check::run(a),
        Command::Dataset(a) => dataset::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Spectrum(a) => spectrum::run(a),
        Command::Plot(c) => plot::run(c),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Sensitivity(a) => sensitivity::run(a),
    }
}

/// A command stopped by a signal after saving its work: `main` prints the message and
/// exits with the conventional status 128 + signal.
#[derive(Debug)]
pub struct Interrupted {
    /// Signal number (SIGINT 2, SIGTERM 15).
    pub signal: i32,
    /// What was kept, and how to go on.
    pub message: String,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Interrupted {}

/// Read an operating profile: CSV (`.csv`: `t_s,speed_rpm,torque_n_m`) or TOML (`[[point]]`).
pub fn load_profile(path: &Path) -> Result<std::sync::Arc<tribogear::dynamics::profile::Profile>> {
    use tribogear::dynamics::profile::Profile;
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading the profile {}", path.display()))?;
    let name = path.display().to_string();
    let profile = if path.extension().is_some_and(|e| e == "csv") {
        Profile::from_csv_str(&text, &name)?
    } else {
        Profile::from_toml_str(&text, &name)?
    };
    Ok(std::sync::Arc::new(profile))
}

/// Refuse a profile that leaves the config's map (its speed axis, its largest load) before
/// any map is built or run; with `maps.clamp` a torque above the map is a warning on stderr.
/// Only the lubricated model (tdc) reads the speed axis: the dry contact (ddc, traditional)
/// does not depend on speed and runs at any. Returns the config to look the map up with: at
/// the profile's first speed (the map's physics do not depend on the operating speed, so it
/// is the same map).
pub fn fit_profile(
    cfg: &Config,
    profile: &tribogear::dynamics::profile::Profile,
) -> Result<Config> {
    let pair = tribogear::geometry::GearPair::from_config(cfg)?;
    let range = if cfg.simulation.model == ContactModel::Tdc {
        // the axis is validated strictly increasing and non-empty
        let speeds = &cfg.maps.speeds_rpm;
        (speeds[0], speeds[speeds.len() - 1])
    } else {
        (0.0, f64::INFINITY)
    };
    for w in profile.fit_map(
        range,
        cfg.maps.load_max_n,
        pair.pinion.base_m,
        cfg.maps.clamp,
    )? {
        eprintln!("warning: {w}");
    }
    Ok(tribogear::dynamics::profile::start_config(cfg, Some(profile)).into_owned())
}

/// Load the configuration file, or the built-in paper case when none is given.
pub fn load_config(path: Option<&Path>) -> Result<Config> {
    match path {
        None => Ok(Config::paper()),
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("cannot read config file {}", p.display()))?;
            Ok(Config::from_toml_str(&text, &p.display().to_string())?)
        }
    }
}

/// Options shared by the commands that take a configuration.
#[derive(Debug, clap::Args)]
pub struct ConfigArg {
    /// Configuration file (TOML); default: the built-in configs/paper.toml.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// The command line of this process, for the provenance header of the CSVs it writes
/// (arguments with spaces or quotes single-quoted, as a shell would take them back).
pub fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+@%".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}
