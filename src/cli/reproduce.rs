//! `tribogear reproduce`: the paper's study end to end into one folder: the maps (built if
//! missing), the three contact models over the crack severities, the check mode on the
//! most severe case, the figures 4b-9 and a markdown report that sets each finding of the
//! paper next to what this program gets.

use super::maps::load_or_build_map;
use super::{load_config, ConfigArg};
use anyhow::{bail, Result};
use indicatif::ProgressBar;
use std::path::PathBuf;
use tribogear::reproduce::{reproduce, Progress};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Contact map (default: the config's default map, built if missing).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "reproduce")]
    out: PathBuf,
    /// Crack severities of the study (the last is the case of figures 6-8 and the check).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,0.1,0.2,0.3,0.4,0.5,0.6,0.7"
    )]
    cracks: Vec<f64>,
    /// Mesh cycles of the check-mode window (0 skips the check).
    #[arg(long, value_name = "N", default_value_t = 10.0)]
    check_cycles: f64,
}

pub fn run(a: Args) -> Result<()> {
    let cfg = load_config(a.config.config.as_deref())?;
    if a.cracks.is_empty() {
        bail!("--cracks: give at least one crack severity");
    }
    if !(a.check_cycles.is_finite() && a.check_cycles >= 0.0) {
        bail!(
            "--check-cycles {}: must be a finite number >= 0 (0 skips the check)",
            a.check_cycles
        );
    }
    // the sweep's cases run in parallel, each with its record
    super::check_memory_budget(
        super::recorded_steps(&cfg),
        rayon::current_num_threads().min(2 * a.cracks.len()) as f64,
    )?;
    let (map, map_path) = load_or_build_map(a.config.config.as_deref(), &cfg, a.maps.as_deref())?;
    let header = super::sweep::sweep_header(&cfg, Some((&map, &map_path)));
    let sweep_bar = ProgressBar::new(0);
    let check_bar = ProgressBar::new(0);
    let mut check_progress = |d: u64, t: u64| {
        check_bar.set_length(t);
        check_bar.set_position(d);
    };
    let report = reproduce(
        &cfg,
        &map,
        &map_path,
        &a.cracks,
        a.check_cycles,
        &a.out,
        &header,
        Progress {
            stage: &|s| eprintln!("reproduce: {s}"),
            sweep: &|d, t| {
                sweep_bar.set_length(t);
                sweep_bar.set_position(d)
            },
            check: &mut check_progress,
        },
    )?;
    sweep_bar.finish_and_clear();
    check_bar.finish_and_clear();
    println!("{}", report.display());
    Ok(())
}
