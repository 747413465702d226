//! `tribogear stiffness`: time-varying mesh stiffness of the configured pair over one
//! pinion revolution, healthy and with the crack on pinion tooth 0.

use super::{load_config, ConfigArg};
use anyhow::{ensure, Context, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use tribogear::provenance::Provenance;
use tribogear::stiffness::mesh::{MeshStiffness, Stats};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Crack severity q/q_max (overrides crack.severity of the config; 0 = healthy).
    #[arg(long, value_name = "X")]
    crack: Option<f64>,
    /// Write the per-angle table as CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Print one JSON object to stdout instead of the text summary.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Summary {
    contact_ratio: f64,
    /// Healthy pair stiffness at the pitch point with the Hertz contact (N/m).
    single_pair_pitch_n_per_m: f64,
    /// Constant Hertz contact stiffness (N/m).
    hertz_n_per_m: f64,
    /// Mesh cycle with no cracked tooth (N/m).
    healthy: Stats,
    /// Whole revolution with the crack (N/m).
    cracked: Stats,
    crack: f64,
    crack_angle_deg: f64,
    severity_reference: String,
    samples: usize,
    wall_s: f64,
    program: String,
    git_commit: String,
    config_hash: String,
}

pub fn run(a: Args) -> Result<()> {
    let t0 = std::time::Instant::now();
    let mut cfg = load_config(a.config.config.as_deref())?;
    if let Some(x) = a.crack {
        cfg.crack.severity = x;
        cfg.validate().context("--crack")?;
    }
    let severity = cfg.crack.severity;
    let samples = cfg.stiffness.samples_per_mesh;
    let cracked_model = MeshStiffness::from_config(&cfg, severity)?;
    let rev = cracked_model.revolution(samples)?;
    let healthy_model = MeshStiffness::from_config(&cfg, 0.0)?;
    let healthy_rev = healthy_model.revolution(samples)?;
    let pair = &cracked_model.pair;
    ensure!(
        rev.theta_rad.len() == healthy_rev.theta_rad.len(),
        "internal: sample mismatch"
    );

    if let Some(path) = &a.out {
        let mut csv = String::new();
        let header = tribogear::provenance::CsvHeader::new(
            "stiffness CSV",
            &cfg,
            None,
            &super::command_line(),
        );
        csv.push_str(&header.render(&[
            ("theta_rad", "rad"),
            ("tooth_1", "-"),
            ("s1_m", "m"),
            ("k_li1_n_per_m", "N/m"),
            ("tooth_2", "-"),
            ("s2_m", "m"),
            ("k_li2_n_per_m", "N/m"),
            ("k_mesh_hertz_n_per_m", "N/m"),
            ("k_mesh_hertz_healthy_n_per_m", "N/m"),
        ]));
        for i in 0..rev.theta_rad.len() {
            write!(csv, "{:.9}", rev.theta_rad[i])?;
            for p in rev.pairs[i] {
                match p {
                    Some(p) => write!(
                        csv,
                        ",{},{:.9e},{:.9e}",
                        p.pinion_tooth, p.s_m, p.k_li_n_per_m
                    )?,
                    None => write!(csv, ",,,")?,
                }
            }
            writeln!(
                csv,
                ",{:.9e},{:.9e}",
                rev.k_mesh_hertz_n_per_m[i], healthy_rev.k_mesh_hertz_n_per_m[i]
            )?;
        }
        tribogear::io::write_atomic(path, csv.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }

    let prov = Provenance::new(&cfg);
    let summary = Summary {
        contact_ratio: pair.contact_ratio(),
        single_pair_pitch_n_per_m: healthy_model.k_pair_hertz_n_per_m(pair.s_pitch_m, false)?,
        hertz_n_per_m: cracked_model.hertz_n_per_m,
        healthy: healthy_rev.healthy_cycle_stats(pair.pinion.teeth),
        cracked: rev.stats(),
        crack: severity,
        crack_angle_deg: cfg.crack.angle_deg,
        severity_reference: format!("{:?}", cfg.crack.severity_reference),
        samples: rev.theta_rad.len(),
        wall_s: t0.elapsed().as_secs_f64(),
        program: prov.program,
        git_commit: prov.git_commit,
        config_hash: prov.config_hash,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        let s = &summary;
        println!("tribogear stiffness: {}", cfg.description);
        println!("  contact ratio                 {:.4}", s.contact_ratio);
        println!(
            "  Hertz contact stiffness       {:.4e} N/m",
            s.hertz_n_per_m
        );
        println!(
            "  single pair at pitch (Hertz)  {:.4e} N/m",
            s.single_pair_pitch_n_per_m
        );
        println!(
            "  healthy mesh   mean {:.4e}  min {:.4e}  max {:.4e} N/m",
            s.healthy.mean, s.healthy.min, s.healthy.max
        );
        println!(
            "  crack {:.2}     mean {:.4e}  min {:.4e}  max {:.4e} N/m",
            s.crack, s.cracked.mean, s.cracked.min, s.cracked.max
        );
        if let Some(p) = &a.out {
            println!("  table written to {}", p.display());
        }
    }
    Ok(())
}
