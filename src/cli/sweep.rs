//! `tribogear sweep`: the condition-indicator study of the paper's figure 9 (RMS and
//! kurtosis of dte, z_p, x_p against crack severity, per model), cases in parallel.

use super::maps::load_or_build_map;
use super::{load_config, ConfigArg};
use anyhow::{bail, Context, Result};
use indicatif::{ParallelProgressIterator, ProgressBar};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use tribogear::config::ContactModel;
use tribogear::dynamics::case::simulate;
use tribogear::io::output::Summary;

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

/// One row of the study.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Row {
    pub case: usize,
    pub model: String,
    pub crack: f64,
    pub speed_rpm: f64,
    pub dte_rms: f64,
    pub dte_kurtosis: f64,
    pub dte_peak_to_peak: f64,
    pub z_p_rms: f64,
    pub z_p_kurtosis: f64,
    pub x_p_rms: f64,
    pub x_p_kurtosis: f64,
}

pub fn to_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "case,model,crack,speed_rpm,dte_rms_m,dte_kurtosis,dte_peak_to_peak_m,z_p_rms_m,z_p_kurtosis,x_p_rms_m,x_p_kurtosis\n",
    );
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e}\n",
            r.case,
            r.model,
            r.crack,
            r.speed_rpm,
            r.dte_rms,
            r.dte_kurtosis,
            r.dte_peak_to_peak,
            r.z_p_rms,
            r.z_p_kurtosis,
            r.x_p_rms,
            r.x_p_kurtosis
        ));
    }
    s
}

fn from_csv(text: &str) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 11 {
            bail!("line {}: expected 11 fields, found {}", i + 1, f.len());
        }
        let num = |k: usize| -> Result<f64> {
            f[k].parse()
                .with_context(|| format!("line {}: field {}", i + 1, k + 1))
        };
        rows.push(Row {
            case: f[0].parse()?,
            model: f[1].to_string(),
            crack: num(2)?,
            speed_rpm: num(3)?,
            dte_rms: num(4)?,
            dte_kurtosis: num(5)?,
            dte_peak_to_peak: num(6)?,
            z_p_rms: num(7)?,
            z_p_kurtosis: num(8)?,
            x_p_rms: num(9)?,
            x_p_kurtosis: num(10)?,
        });
    }
    Ok(rows)
}

fn emit(rows: &[Row], a: &Args) -> Result<()> {
    if let Some(p) = &a.out {
        tribogear::io::write_atomic(p, to_csv(rows).as_bytes())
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
                r.case, r.model, r.crack, r.speed_rpm, r.dte_rms * 1e6, r.dte_kurtosis, r.dte_peak_to_peak * 1e6, r.z_p_rms * 1e6, r.z_p_kurtosis, r.x_p_rms * 1e6, r.x_p_kurtosis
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
        let mut rows = Vec::new();
        for p in &a.merge {
            rows.extend(from_csv(
                &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
            )?);
        }
        rows.sort_by_key(|r| r.case);
        if rows.windows(2).any(|w| w[0].case == w[1].case) {
            bail!("the parts overlap (a case appears twice)");
        }
        if let Some(last) = rows.last() {
            if last.case + 1 != rows.len() {
                bail!(
                    "the parts are incomplete: {} of {} cases",
                    rows.len(),
                    last.case + 1
                );
            }
        }
        return emit(&rows, &a);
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
    let mut cases = Vec::new();
    for &m in &models {
        for &c in &a.cracks {
            for &v in &speeds {
                cases.push((cases.len(), m, c, v));
            }
        }
    }
    if let Some(sh) = &a.shard {
        let (i, n) = sh.split_once('/').context("--shard must look like I/N")?;
        let (i, n): (usize, usize) = (i.trim().parse()?, n.trim().parse()?);
        if n == 0 || i == 0 || i > n {
            bail!("--shard {sh}: need 1 <= I <= N");
        }
        cases.retain(|c| c.0 % n == i - 1);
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
        let (m, _) = load_or_build_map(a.config.config.as_deref(), &cfg, a.maps.as_deref())?;
        Some(m)
    } else {
        None
    };
    let rows = run_cases(&cfg, map.as_ref(), &cases, a.revolutions)?;
    emit(&rows, &a)
}

/// Run sweep cases `(case index, model, crack, speed)` in parallel with a progress bar
/// (stderr); `revolutions` overrides the recorded window. Shared with `reproduce`.
pub fn run_cases(
    cfg: &tribogear::config::Config,
    map: Option<&tribogear::maps::ContactMap>,
    cases: &[(usize, ContactModel, f64, f64)],
    revolutions: Option<f64>,
) -> Result<Vec<Row>> {
    let pb = ProgressBar::new(cases.len() as u64);
    cases
        .par_iter()
        .progress_with(pb)
        .map(|&(case, m, crack, speed)| -> Result<Row> {
            let mut c = cfg.clone();
            c.simulation.model = m;
            c.crack.severity = crack;
            c.operating.pinion_speed_rpm = speed;
            if let Some(r) = revolutions {
                c.simulation.revolutions = r;
            }
            c.validate().with_context(|| format!("case {case}"))?;
            let sim = simulate(&c, map, |_, _| {})
                .with_context(|| format!("case {case}: {m:?}, crack {crack}, {speed} rpm"))?;
            let s = Summary::of(&sim);
            Ok(Row {
                case,
                model: m.to_string(),
                crack,
                speed_rpm: speed,
                dte_rms: s.dte.rms,
                dte_kurtosis: s.dte.kurtosis,
                dte_peak_to_peak: s.dte.peak_to_peak,
                z_p_rms: s.z_p.rms,
                z_p_kurtosis: s.z_p.kurtosis,
                x_p_rms: s.x_p.rms,
                x_p_kurtosis: s.x_p.kurtosis,
            })
        })
        .collect()
}
