//! `tribogear sensitivity`: the paper's findings under one-at-a-time variations of the values
//! the paper does not give (study logic in `tribogear::study`; this file parses and prints).

use super::maps::load_or_build_map;
use super::{load_config, ConfigArg};
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use tribogear::config::ContactModel;
use tribogear::dynamics::case::static_mesh_stiffness;
use tribogear::study::{default_assumptions, sensitivity, Sensitivity, FINDINGS};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Folder for sensitivity.json and sensitivity.md (created; files written atomically).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the JSON to stdout.
    #[arg(long)]
    json: bool,
    /// Only these assumptions (comma-separated names: bearing_stiffness,
    /// kernel_reference_length, eyring_stress, torque, mesh_damping, crack_reading, limit_line).
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    only: Vec<String>,
}

/// The table of `s` as Markdown: one row per assumption value, a column per finding.
pub fn markdown(s: &Sensitivity) -> String {
    let mut t = String::from("| assumption | value | TDC / DDC DTE RMS at 70 % (um) |");
    for (name, _) in FINDINGS {
        t.push_str(&format!(" {name} |"));
    }
    t.push_str("\n|---|---|---|");
    t.push_str(&"---|".repeat(FINDINGS.len()));
    t.push('\n');
    let mark = |b: bool| if b { "yes" } else { "**no**" };
    t.push_str("| (chosen case) | | |");
    for &h in &s.base.holds {
        t.push_str(&format!(" {} |", mark(h)));
    }
    t.push('\n');
    for a in &s.assumptions {
        for (i, v) in a.values.iter().enumerate() {
            t.push_str(&format!(
                "| {} | {v:.4e} | {:.3} / {:.3} |",
                a.name,
                a.tdc_dte_rms_70_m[i] * 1e6,
                a.ddc_dte_rms_70_m[i] * 1e6
            ));
            for (name, _) in FINDINGS {
                t.push_str(&format!(" {} |", mark(a.findings[name][i])));
            }
            t.push('\n');
        }
    }
    t
}

pub fn run(a: Args) -> Result<()> {
    let cfg_path = a.config.config.as_deref();
    let cfg = load_config(cfg_path)?;
    let (base_map, _) = load_or_build_map(cfg_path, &cfg, None)?;
    let k = static_mesh_stiffness(&cfg, ContactModel::Tdc, Some(&base_map))?.mean_n_per_m;
    let mut list = default_assumptions(&cfg, k);
    if !a.only.is_empty() {
        for n in &a.only {
            if !list.iter().any(|x| x.name == n) {
                bail!(
                    "--only {n}: unknown assumption (valid: {})",
                    list.iter().map(|x| x.name).collect::<Vec<_>>().join(", ")
                );
            }
        }
        list.retain(|x| a.only.iter().any(|n| n == x.name));
    }
    let t0 = std::time::Instant::now();
    let s = sensitivity(
        &cfg,
        &list,
        |c| -> Result<_> { Ok(load_or_build_map(cfg_path, c, None)?.0) },
        |done, total| eprintln!("sensitivity: {done}/{total} configurations"),
    )?;
    eprintln!("sensitivity: {:.1} s", t0.elapsed().as_secs_f64());
    let mut v = serde_json::to_value(&s)?;
    v["provenance"] = serde_json::to_value(tribogear::provenance::Provenance::new(&cfg))?;
    v["wall_s"] = t0.elapsed().as_secs_f64().into();
    v["finding_tests"] = FINDINGS
        .iter()
        .map(|(n, t)| (n.to_string(), serde_json::Value::from(*t)))
        .collect::<serde_json::Map<_, _>>()
        .into();
    let text = serde_json::to_string_pretty(&v)?;
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (name, body) in [
            ("sensitivity.json", text.clone()),
            ("sensitivity.md", markdown(&s)),
        ] {
            let p = dir.join(name);
            let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
            std::fs::write(&tmp, body).with_context(|| format!("writing {}", tmp.display()))?;
            std::fs::rename(&tmp, &p).with_context(|| format!("renaming to {}", p.display()))?;
        }
    }
    if a.json {
        println!("{text}");
    } else {
        println!("{}", markdown(&s));
    }
    Ok(())
}
