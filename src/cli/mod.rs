//! Argument parsing (clap) and dispatch. Errors are `anyhow` with context here; the
//! library returns typed errors.

mod check;
mod ehl;
pub mod maps;
mod modes;
mod plot;
mod reproduce;
mod sensitivity;
mod simulate;
mod spectrum;
mod stiffness;
mod sweep;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use tribogear::config::Config;

/// Tribo-dynamics of a spur gear pair with a cracked pinion tooth running in oil.
#[derive(Debug, Parser)]
#[command(name = "tribogear", version = concat!(env!("CARGO_PKG_VERSION"), " (", env!("TRIBOGEAR_GIT_COMMIT"), ")"))]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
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
    match cli.command {
        Command::Stiffness(a) => stiffness::run(a),
        Command::Ehl(a) => ehl::run(a),
        Command::Maps(c) => maps::run(c),
        Command::Simulate(a) => simulate::run(a),
        Command::Check(a) => check::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Spectrum(a) => spectrum::run(a),
        Command::Plot(c) => plot::run(c),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Sensitivity(a) => sensitivity::run(a),
    }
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
