//! `tribogear sweep`: the condition-indicator study of the paper's figure 9 (RMS and
//! kurtosis of dte, z_p, x_p against crack severity, per model), cases in parallel.

use super::maps::load_or_build_map;
use super::{load_config, ConfigArg};
use anyhow::{bail, Context, Result};
use indicatif::ProgressBar;
use std::path::PathBuf;
use tribogear::config::ContactModel;
use tribogear::provenance::CsvHeader;
use tribogear::study::sweep::{self, SweepRow};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Contact map (default: the config's default map; it must exist).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Models, comma separated (tdc, ddc, traditional, hertz).
    #[arg(long, value_delimiter = ',', default_value = "ddc,tdc")]
    models: Vec<String>,
    /// Crack severities, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,0.1,0.2,0.3,0.4,0.5,0.6,0.7"
    )]
    cracks: Vec<f64>,
    /// Pinion speeds (rpm), comma separated (default: the config's).
    #[arg(long, value_delimiter = ',')]
    speeds: Vec<f64>,
    /// Recorded revolutions per case (default: the config's).
    #[arg(long, value_name = "N")]
    revolutions: Option<f64>,
    /// Run only part I of N of the cases (1-based, e.g. 2/4), for a cluster job array.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Instead of running: join the CSV tables of shards (given here) into --out.
    #[arg(long, value_name = "CSV", num_args = 1..)]
    merge: Vec<PathBuf>,
    /// Write the table as CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn emit(rows: &[SweepRow], header: &CsvHeader, a: &Args) -> Result<()> {
    if let Some(p) = &a.out {
        tribogear::io::write_atomic(p, sweep::to_csv(header, rows).as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "rows": rows }))?
        );
    } else {
        println!(
            "{:>5} {:>12} {:>6} {:>7} {:>10} {:>8} {:>10} {:>10} {:>8} {:>10} {:>8}",
            "case",
            "model",
            "crack",
            "rpm",
            "dte_rms",
            "dte_kur",
            "dte_p2p",
            "z_p_rms",
            "z_p_kur",
            "x_p_rms",
            "x_p_kur"
        );
        for r in rows {
            println!(
                "{:>5} {:>12} {:>6.2} {:>7.0} {:>8.4}um {:>8.3} {:>8.3}um {:>8.4}um {:>8.3} {:>8.4}um {:>8.3}",
                r.case, r.model, r.crack, r.speed_rpm, r.dte_rms_m * 1e6, r.dte_kurtosis, r.dte_peak_to_peak_m * 1e6, r.z_p_rms_m * 1e6, r.z_p_kurtosis, r.x_p_rms_m * 1e6, r.x_p_kurtosis
            );
        }
    }
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    if let Some(out) = &a.out {
        let inputs: Vec<&std::path::Path> = a
            .merge
            .iter()
            .chain(a.config.config.iter())
            .chain(a.maps.iter())
            .map(PathBuf::as_path)
            .collect();
        super::refuse_input_as_output("--out", out, &inputs)?;
    }
    if let Some(r) = a.revolutions {
        super::positive("--revolutions", r)?;
    }
    if !a.merge.is_empty() {
        let mut header: Option<CsvHeader> = None;
        let parts = a
            .merge
            .iter()
            .map(|p| {
                let text = std::fs::read_to_string(p)
                    .with_context(|| format!("reading {}", p.display()))?;
                // the joined table keeps the shards' provenance (they must agree), with
                // the command that joined them
                let h = CsvHeader::from_csv(&text).with_context(|| {
                    format!(
                        "{}: no provenance header (a sweep table of this version?)",
                        p.display()
                    )
                })?;
                if let Some(first) = &header {
                    if (&first.provenance.config_hash, &first.map_physics_hash)
                        != (&h.provenance.config_hash, &h.map_physics_hash)
                    {
                        bail!(
                            "{}: config hash {} / map {} differ from the first shard's {} / {}",
                            p.display(),
                            h.provenance.config_hash,
                            h.map_physics_hash,
                            first.provenance.config_hash,
                            first.map_physics_hash
                        );
                    }
                } else {
                    header = Some(h);
                }
                sweep::read_csv(&text).with_context(|| format!("reading {}", p.display()))
            })
            .collect::<Result<Vec<_>>>()?;
        let rows = sweep::merge(parts)?;
        let mut header = header.expect("at least one shard");
        header.command = super::command_line();
        return emit(&rows, &header, &a);
    }
    let cfg = load_config(a.config.config.as_deref())?;
    let models: Vec<ContactModel> = a
        .models
        .iter()
        .map(|m| m.parse())
        .collect::<Result<_, _>>()?;
    let speeds = if a.speeds.is_empty() {
        vec![cfg.operating.pinion_speed_rpm]
    } else {
        a.speeds.clone()
    };
    let mut cases = sweep::grid(&models, &a.cracks, &speeds);
    if let Some(sh) = &a.shard {
        let (i, n) = sh.split_once('/').context("--shard must look like I/N")?;
        let (i, n): (usize, usize) = (i.trim().parse()?, n.trim().parse()?);
        if n == 0 || i == 0 || i > n {
            bail!("--shard {sh}: need 1 <= I <= N");
        }
        cases = sweep::shard(cases, i, n);
    }
    // the cases run in parallel, each with its record
    let mut longest = cfg.clone();
    if let Some(r) = a.revolutions {
        longest.simulation.revolutions = r;
    }
    super::check_memory_budget(
        super::recorded_steps(&longest),
        rayon::current_num_threads().min(cases.len()) as f64,
    )?;
    let needs_map = models.iter().any(|m| *m != ContactModel::Hertz);
    let map = if needs_map {
        Some(load_or_build_map(
            a.config.config.as_deref(),
            &cfg,
            a.maps.as_deref(),
        )?)
    } else {
        None
    };
    let rows = run_cases(&cfg, map.as_ref().map(|m| &m.0), &cases, a.revolutions)?;
    let header = sweep_header(&cfg, map.as_ref().map(|(m, p)| (m, p.as_path())));
    emit(&rows, &header, &a)
}

/// [`sweep::run_cases`] with a progress bar on stderr. Shared with `reproduce`.
pub fn run_cases(
    cfg: &tribogear::config::Config,
    map: Option<&tribogear::maps::ContactMap>,
    cases: &[sweep::SweepCase],
    revolutions: Option<f64>,
) -> Result<Vec<SweepRow>> {
    let pb = ProgressBar::new(cases.len() as u64);
    Ok(sweep::run_cases(cfg, map, cases, revolutions, &|| {
        pb.inc(1)
    })?)
}

/// The provenance header of a sweep table run with `cfg` over `map` (and its path). Shared
/// with `reproduce`.
pub fn sweep_header(
    cfg: &tribogear::config::Config,
    map: Option<(&tribogear::maps::ContactMap, &std::path::Path)>,
) -> CsvHeader {
    let path = map.map(|(_, p)| p.display().to_string());
    CsvHeader::new(
        "sweep table",
        cfg,
        map.map(|(m, _)| m.provenance.physics_hash.as_str())
            .zip(path.as_deref()),
        &super::command_line(),
    )
}
