//! `tribogear check`: the surrogate against the fully coupled model over the same window
//! (see `tribogear::dynamics::coupled`).

use super::maps::{default_map_path, load_or_build_map};
use super::{check_memory_budget, load_config, positive, refuse_input_as_output, ConfigArg};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;
use tribogear::analysis::indicators::Indicators;
use tribogear::config::ContactModel;
use tribogear::dynamics::coupled::{
    check, check_profile, CheckDiff, CheckSettings, FilmModel, WindowRun,
};
use tribogear::output::{write_check_h5, Summary};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Contact map file (default: the config's default map, built if missing).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Contact model compared (default: tdc).
    #[arg(long, value_parser = super::model_arg(&[ContactModel::Tdc, ContactModel::Ddc]), default_value = "tdc")]
    model: ContactModel,
    /// Crack severity (overrides crack.severity).
    #[arg(long, value_name = "X")]
    crack: Option<f64>,
    /// Pinion speed (rpm).
    #[arg(long, value_name = "RPM")]
    speed: Option<f64>,
    /// Mesh periods in the compared window.
    #[arg(long, value_name = "N", default_value_t = 10.0)]
    cycles: f64,
    /// Mesh periods of the window before the cracked tooth engages.
    #[arg(long, value_name = "N", default_value_t = 2.0)]
    lead_cycles: f64,
    /// Deformation-coordination tolerance of a coupled step (relative, eq. 19).
    #[arg(long, value_name = "TOL", default_value_t = 1e-5)]
    tol: f64,
    /// Film of the coupled window: transient (the paper's eq. 14 with its squeeze term), or
    /// the diagnostics steady (a steady solve per step, no squeeze) and steady-damped (steady
    /// plus the quasi-static squeeze damper, against a surrogate with
    /// film_dynamics = "quasi-static": that surrogate's model solved exactly, so their gap is
    /// the map's interpolation error alone).
    #[arg(long, value_enum, default_value = "transient")]
    film: FilmArg,
    /// Operating profile (as `simulate --profile`): both windows run under it, starting where
    /// the crack engages after --at; speed and torque vary within the window.
    #[arg(long, value_name = "FILE", conflicts_with = "speed")]
    profile: Option<PathBuf>,
    /// With --profile: the window starts at the crack's first engagement (less
    /// --lead-cycles) at or after this time (s).
    #[arg(long, value_name = "S", default_value_t = 0.0, requires = "profile")]
    at: f64,
    /// Write both windows as HDF5 (groups surrogate/ and coupled/).
    #[arg(long, value_name = "FILE.h5")]
    out: Option<PathBuf>,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum FilmArg {
    Transient,
    Steady,
    SteadyDamped,
}

#[derive(Serialize)]
struct Side {
    #[serde(serialize_with = "tribogear::analysis::indicators::serialize_m")]
    dte: Indicators,
    #[serde(serialize_with = "tribogear::analysis::indicators::serialize_m")]
    z_p: Indicators,
    #[serde(serialize_with = "tribogear::analysis::indicators::serialize_m")]
    x_p: Indicators,
    wall_s: f64,
    steps: usize,
    steps_per_s: f64,
    contact_solves: u64,
    passes_per_step: f64,
    newton_iterations_per_step: f64,
    film_regrids: u64,
}

impl Side {
    fn of(r: &WindowRun) -> Self {
        let steps = r.record.t.len();
        let sum = Summary::of_record(&r.record);
        Self {
            dte: sum.dte,
            z_p: sum.z_p,
            x_p: sum.x_p,
            wall_s: r.wall_s,
            steps,
            steps_per_s: steps as f64 / r.wall_s,
            contact_solves: r.contact_solves,
            passes_per_step: r.passes as f64 / steps as f64,
            newton_iterations_per_step: r.record.newton_iterations as f64 / steps as f64,
            film_regrids: r.film_regrids,
        }
    }
}

#[derive(Serialize)]
struct Report {
    model: String,
    crack: f64,
    /// pinion speed at the window's start (rpm)
    speed_rpm: f64,
    /// the profile file, if the window runs under one, and the window's start (s)
    profile: Option<String>,
    window_start_s: f64,
    cycles: f64,
    dt_s: f64,
    warmup_steps: usize,
    force_tol: f64,
    film: String,
    surrogate: Side,
    coupled: Side,
    diff: CheckDiff,
    speedup: f64,
    map: String,
    config_hash: String,
    git_commit: String,
}

pub fn run(a: Args) -> Result<()> {
    let mut cfg = load_config(a.config.config.as_deref())?;
    cfg.simulation.model = a.model;
    if let Some(x) = a.crack {
        cfg.crack.severity = x;
    }
    if let Some(x) = a.speed {
        cfg.operating.pinion_speed_rpm = x;
    }
    cfg.validate().context("command-line options")?;
    positive("--cycles", a.cycles)?;
    if !(a.lead_cycles.is_finite() && a.lead_cycles >= 0.0) {
        anyhow::bail!(
            "--lead-cycles {}: must be a finite number >= 0",
            a.lead_cycles
        );
    }
    if !(a.tol > 0.0 && a.tol < 0.1) {
        anyhow::bail!("--tol {}: must be in (0, 0.1)", a.tol);
    }
    // two windows (surrogate and coupled) of lead + compared mesh periods
    check_memory_budget(
        (a.cycles + a.lead_cycles) * cfg.simulation.steps_per_mesh as f64,
        2.0,
    )?;
    if let Some(p) = &a.out {
        let map_path = a
            .maps
            .clone()
            .unwrap_or_else(|| default_map_path(a.config.config.as_deref(), &cfg));
        let inputs: Vec<&std::path::Path> = a
            .config
            .config
            .iter()
            .map(PathBuf::as_path)
            .chain([map_path.as_path()])
            .collect();
        refuse_input_as_output("--out", p, &inputs)?;
    }
    if !(a.at.is_finite() && a.at >= 0.0) {
        anyhow::bail!("--at {}: must be a finite time >= 0 (s)", a.at);
    }
    let profile = a.profile.as_deref().map(super::load_profile).transpose()?;
    // a profile leaving the map is refused before a map is built
    let lookup_cfg = match &profile {
        Some(p) => super::fit_profile(&cfg, p)?,
        None => cfg.clone(),
    };
    let (map, path) =
        load_or_build_map(a.config.config.as_deref(), &lookup_cfg, a.maps.as_deref())?;
    let settings = CheckSettings {
        cycles: a.cycles,
        lead_cycles: a.lead_cycles,
        force_tol: a.tol,
        film: match a.film {
            FilmArg::Transient => FilmModel::Transient,
            FilmArg::Steady => FilmModel::QuasiSteady {
                squeeze_damper: false,
            },
            FilmArg::SteadyDamped => FilmModel::QuasiSteady {
                squeeze_damper: true,
            },
        },
        ..CheckSettings::default()
    };
    let pb = ProgressBar::new(0);
    pb.set_style(
        ProgressStyle::with_template(
            "check (coupled) [{elapsed_precise}] {wide_bar} {pos}/{len} steps, ETA {eta}",
        )
        .expect("template"),
    );
    let progress = |done, total| {
        pb.set_length(total);
        pb.set_position(done);
    };
    let out = match &profile {
        None => check(&cfg, &map, &settings, progress),
        Some(p) => check_profile(&cfg, &map, &settings, p.clone(), a.at, progress),
    }
    .with_context(|| format!("check mode over the map {}", path.display()))?;
    pb.finish_and_clear();
    if let Some(p) = &a.out {
        write_check_h5(p, &cfg, &out, &map.provenance.physics_hash)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let (s, c) = (Side::of(&out.surrogate), Side::of(&out.coupled));
    let report = Report {
        model: cfg.simulation.model.to_string(),
        crack: cfg.crack.severity,
        speed_rpm: out
            .surrogate
            .record
            .speed_rpm
            .first()
            .copied()
            .unwrap_or(cfg.operating.pinion_speed_rpm),
        profile: a.profile.as_ref().map(|p| p.display().to_string()),
        window_start_s: out.surrogate.record.t.first().copied().unwrap_or(0.0)
            - out.settings.dt_s(),
        cycles: a.cycles,
        dt_s: out.settings.dt_s(),
        warmup_steps: out.warmup_steps,
        force_tol: a.tol,
        film: format!("{:?}", a.film).to_lowercase(),
        speedup: (c.wall_s / c.steps as f64) / (s.wall_s / s.steps as f64),
        diff: CheckDiff::of(&out.surrogate.record, &out.coupled.record),
        surrogate: s,
        coupled: c,
        map: path.display().to_string(),
        config_hash: cfg.hash_hex(),
        git_commit: tribogear::provenance::GIT_COMMIT.into(),
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let um = |x: f64| x * 1e6;
        println!(
            "tribogear check: model {}, crack {:.2}, {} rpm, {} mesh cycles ({} steps, dt {:.3e} s)",
            report.model, report.crack, report.speed_rpm, report.cycles, report.coupled.steps, report.dt_s
        );
        for (name, side) in [
            ("surrogate", &report.surrogate),
            ("coupled", &report.coupled),
        ] {
            println!(
                "  {name:<9} dte rms {:>8.4} um  p2p {:>8.4} um  kurtosis {:>7.4}  wall {:.3} s",
                um(side.dte.rms),
                um(side.dte.peak_to_peak),
                side.dte.kurtosis,
                side.wall_s
            );
        }
        let d = &report.diff;
        println!(
            "  diff: rms {:.3e}, p2p {:.3e}, kurtosis {:.3e}, max |dDTE|/p2p {:.3e}, h_c {:.3e}, mu {:.3e}; speedup {:.0}",
            d.dte_rms_rel, d.dte_peak_to_peak_rel, d.dte_kurtosis_rel, d.dte_max_abs_over_p2p, d.h_c_max_rel, d.mu_max_rel, report.speedup
        );
        if let Some(p) = &a.out {
            println!("  written to {}", p.display());
        }
    }
    Ok(())
}
