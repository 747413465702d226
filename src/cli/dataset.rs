//! `tribogear dataset`: labelled runs for fault-diagnosis research over a grid given by a
//! spec file (library: `tribogear::dataset`; layout and measurements: docs/dataset.md).

use super::maps::{load_or_build_map, parse_shard, stop_signal, RestoreSignals};
use super::progress::Progress;
use super::{check_memory_budget, command_line, refuse_input_as_output, Interrupted};
use anyhow::{Context, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use tribogear::config::ContactModel;
use tribogear::dataset::{self, Dataset};
use tribogear::dynamics::run::Record;
use tribogear::output::{DAQ_CHANNELS, DAQ_PROFILE_CHANNELS};

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<Command>,
    /// The dataset spec (TOML; docs/dataset.md, configs/datasets/).
    #[arg(long, value_name = "FILE")]
    spec: Option<PathBuf>,
    /// Output folder (default: datasets/<spec name>). Rerun the same command to resume: runs
    /// whose file exists are kept.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Run only shard I of N (every N-th simulation), for a cluster job array; writes
    /// index.shard-I-of-N.csv, joined by `dataset merge`.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Threads (default: every core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// Join the shard indexes (index.shard-I-of-N.csv) of a dataset folder into index.csv,
    /// checking that every run of the grid is there once and its file exists.
    Merge {
        /// The dataset folder (the --out of the shards).
        dir: PathBuf,
        /// Print one JSON object to stdout.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Serialize)]
struct Report {
    out: String,
    index: Option<String>,
    dataset_hash: String,
    simulations: usize,
    simulations_run: usize,
    simulations_skipped: usize,
    runs: usize,
    runs_written: usize,
    runs_kept: usize,
    threads: usize,
    steps: u64,
    wall_s: f64,
    steps_per_s: f64,
    bytes_written: u64,
    signal_s: f64,
    bytes_per_signal_s: f64,
    map: String,
}

pub fn run(a: Args) -> Result<()> {
    if let Some(Command::Merge { dir, json }) = a.command {
        let m = dataset::merge(&dir, &command_line())?;
        if json {
            println!(
                "{}",
                serde_json::json!({"index": m.path.display().to_string(), "shards": m.shards, "runs": m.rows})
            );
        } else {
            println!(
                "tribogear dataset merge: {} shard tables, {} runs -> {}",
                m.shards,
                m.rows,
                m.path.display()
            );
        }
        return Ok(());
    }
    let spec_path = a
        .spec
        .as_deref()
        .context("--spec FILE is needed (or `dataset merge DIR`)")?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    if let Some(t) = a.threads {
        if t == 0 || t > 4096 {
            anyhow::bail!("--threads {t}: must be in [1, 4096]");
        }
    }
    let loaded = dataset::load_spec(spec_path)?;
    let out = a.out.clone().unwrap_or_else(|| {
        let stem = spec_path.file_stem().unwrap_or_default().to_string_lossy();
        Path::new("datasets").join(stem.as_ref())
    });
    let cfg = loaded.config.clone();
    let needs_map = loaded
        .spec
        .grid
        .models
        .iter()
        .any(|m| *m != ContactModel::Hertz);
    let map = if needs_map {
        Some(load_or_build_map(
            loaded.config_path.as_deref(),
            &cfg,
            loaded.maps_path.as_deref(),
        )?)
    } else {
        None
    };
    let map_path = map
        .as_ref()
        .map(|m| m.1.display().to_string())
        .unwrap_or_else(|| "none".into());
    let inputs: Vec<&Path> = std::iter::once(spec_path)
        .chain(loaded.config_path.as_deref())
        .chain(map.as_ref().map(|m| m.1.as_path()))
        .collect();
    let index = dataset::index::index_path(&out, shard);
    refuse_input_as_output(
        "--out (its manifest.json)",
        &out.join("manifest.json"),
        &inputs,
    )?;
    refuse_input_as_output("--out (its index)", &index, &inputs)?;
    let ds = Dataset::new(loaded, map.as_ref().map(|m| &m.0), &map_path)?;
    for w in &ds.warnings {
        eprintln!("warning: {w}");
    }
    let threads = a.threads.unwrap_or_else(rayon::current_num_threads);
    // each simulation in flight holds its record and a copy of every DAQ channel (the
    // budget counts steps of Record::BYTES_PER_STEP)
    let per_step = Record::BYTES_PER_STEP
        + Record::PROFILE_BYTES_PER_STEP
        + std::mem::size_of::<f64>() * (DAQ_CHANNELS + DAQ_PROFILE_CHANNELS);
    check_memory_budget(
        (threads * ds.max_recorded_steps()) as f64 * per_step as f64
            / Record::BYTES_PER_STEP as f64,
        1.0,
    )
    .with_context(|| {
        format!(
            "dataset: {threads} simulations at a time (--threads), the longest recording {} steps",
            ds.max_recorded_steps()
        )
    })?;
    let stop = stop_signal();
    let _restore = RestoreSignals;
    let progress = Progress::new(&format!("dataset {}", out.display()), "runs");
    let stats = dataset::run_dataset(
        &ds,
        map.as_ref().map(|m| &m.0),
        &out,
        shard,
        Some(threads),
        &command_line(),
        &|| stop.load(Ordering::SeqCst) != 0,
        &|done, total| progress.set(done, total),
    )
    .with_context(|| format!("dataset {} into {}", spec_path.display(), out.display()))?;
    progress.finish();
    if stats.interrupted {
        return Err(Interrupted {
            signal: stop.load(Ordering::SeqCst) as i32,
            message: format!(
                "dataset {} interrupted: {} run files written this time (every finished run is kept); run the same command again to resume",
                out.display(),
                stats.runs_written
            ),
        }
        .into());
    }
    let runs = match shard {
        Some((i, n)) => ds.shard(i, n).len() * ds.runs_per_sim(),
        None => ds.total_runs(),
    };
    let report = Report {
        out: out.display().to_string(),
        index: stats.index.as_ref().map(|p| p.display().to_string()),
        dataset_hash: ds.hash.clone(),
        simulations: ds.sims.len(),
        simulations_run: stats.sims_run,
        simulations_skipped: stats.sims_skipped,
        runs,
        runs_written: stats.runs_written,
        runs_kept: stats.runs_kept,
        threads,
        steps: stats.steps,
        wall_s: stats.wall_s,
        steps_per_s: stats.steps as f64 / stats.wall_s,
        bytes_written: stats.bytes_written,
        signal_s: stats.signal_s,
        bytes_per_signal_s: if stats.signal_s > 0.0 {
            stats.bytes_written as f64 / stats.signal_s
        } else {
            0.0
        },
        map: map_path,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "tribogear dataset: {} runs ({} written, {} kept) of {} simulations ({} run, {} skipped) on {} threads in {:.2} s, {:.3e} steps/s; {:.2} MB per second of signal; index {}",
            report.runs,
            report.runs_written,
            report.runs_kept,
            report.simulations_run + report.simulations_skipped,
            report.simulations_run,
            report.simulations_skipped,
            report.threads,
            report.wall_s,
            report.steps_per_s,
            report.bytes_per_signal_s / 1e6,
            report.index.as_deref().unwrap_or("none")
        );
    }
    Ok(())
}
