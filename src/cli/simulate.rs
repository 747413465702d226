//! `tribogear simulate`: the fast stage. With no arguments: the paper's case (tdc, 70 %
//! crack, 2400 rpm), building the default map first if it is missing.

use super::maps::{default_map_path, load_or_build_map};
use super::{
    check_memory_budget, load_config, positive, recorded_steps, refuse_input_as_output, ConfigArg,
};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;
use tribogear::config::ContactModel;
use tribogear::dynamics::case::simulate;
use tribogear::dynamics::run::{Record, RunSettings};

use tribogear::output::{
    simulation_csv, write_simulation_daq_h5, write_simulation_h5, DaqOptions, Summary,
    DAQ_CHANNELS, DAQ_PROFILE_CHANNELS,
};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Contact map file (default: the config's default map, built if missing).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Contact model (default: simulation.model of the config).
    #[arg(long, value_parser = super::model_arg(&ContactModel::ALL))]
    model: Option<ContactModel>,
    /// Crack severity (overrides crack.severity).
    #[arg(long, value_name = "X")]
    crack: Option<f64>,
    /// Pinion speed (rpm).
    #[arg(long, value_name = "RPM")]
    speed: Option<f64>,
    /// Pinion torque (N m). The map's load axis is in newtons: any torque whose tooth loads
    /// the map covers runs on the same map.
    #[arg(long, value_name = "NM")]
    torque: Option<f64>,
    /// Recorded revolutions.
    #[arg(long, value_name = "N", conflicts_with = "duration")]
    revolutions: Option<f64>,
    /// Recorded duration (s), rounded to whole steps.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Operating profile (TOML `[[point]]` tables or CSV `t_s,speed_rpm,torque_n_m`;
    /// piecewise linear): speed and torque follow it and the whole profile is recorded.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["revolutions", "duration", "speed", "torque"])]
    profile: Option<PathBuf>,
    /// Write the recorded window as HDF5.
    #[arg(long, value_name = "FILE.h5")]
    out: Option<PathBuf>,
    /// Write the recorded window as CSV.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Also write the DAQ channels resampled to this rate (Hz; e.g. 20000, 25600) through an
    /// anti-aliasing filter, as the group `daq/` of --out (docs/schema.md, "DAQ group").
    #[arg(long, value_name = "HZ", requires = "out")]
    sample_rate: Option<f64>,
    /// Measurement noise on the DAQ's measured channels at this signal-to-noise ratio (dB;
    /// power about the mean), white Gaussian.
    #[arg(long, value_name = "DB", requires = "sample_rate")]
    noise_snr_db: Option<f64>,
    /// Seed of the measurement noise (0 to 2^63 - 1; default 0).
    #[arg(long, value_name = "N", requires = "noise_snr_db")]
    noise_seed: Option<u64>,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

/// The DAQ options of `a`, validated (option, value and range in the error).
fn daq_options(a: &Args, dt_s: f64) -> Result<Option<DaqOptions>> {
    let Some(fs) = a.sample_rate else {
        return Ok(None);
    };
    let step_rate = 1.0 / dt_s;
    if !(fs.is_finite() && fs > 0.0 && fs <= step_rate) {
        anyhow::bail!(
            "--sample-rate {fs}: must be a finite number > 0 Hz and at most the simulation's \
             step rate 1/dt = {step_rate:.6} Hz (raise simulation.steps_per_mesh for more)"
        );
    }
    let noise = match a.noise_snr_db {
        None => None,
        Some(snr) => {
            if !(snr.is_finite() && (-100.0..=300.0).contains(&snr)) {
                anyhow::bail!("--noise-snr-db {snr}: must be a finite number in [-100, 300] dB");
            }
            let seed = a.noise_seed.unwrap_or(0);
            if seed > i64::MAX as u64 {
                anyhow::bail!("--noise-seed {seed}: must be in [0, {}]", i64::MAX);
            }
            Some((snr, seed))
        }
    };
    Ok(Some(DaqOptions {
        sample_rate_hz: fs,
        noise,
    }))
}

#[derive(Serialize)]
struct Report {
    model: String,
    crack: f64,
    speed_rpm: f64,
    torque_n_m: f64,
    steps: usize,
    dt_s: f64,
    duration_s: f64,
    wall_s: f64,
    steps_per_s: f64,
    newton_iterations_per_step: f64,
    #[serde(serialize_with = "tribogear::analysis::indicators::serialize_m")]
    dte: tribogear::analysis::indicators::Indicators,
    #[serde(serialize_with = "tribogear::analysis::indicators::serialize_m")]
    z_p: tribogear::analysis::indicators::Indicators,
    #[serde(serialize_with = "tribogear::analysis::indicators::serialize_m")]
    x_p: tribogear::analysis::indicators::Indicators,
    map: String,
    config_hash: String,
    git_commit: String,
}

pub fn run(a: Args) -> Result<()> {
    let mut cfg = load_config(a.config.config.as_deref())?;
    if let Some(m) = a.model {
        cfg.simulation.model = m;
    }
    if let Some(x) = a.crack {
        cfg.crack.severity = x;
    }
    if let Some(x) = a.speed {
        cfg.operating.pinion_speed_rpm = x;
    }
    if let Some(x) = a.torque {
        cfg.operating.pinion_torque_n_m = x;
    }
    if let Some(x) = a.revolutions {
        cfg.simulation.revolutions = positive("--revolutions", x)?;
    }
    if let Some(d) = a.duration {
        cfg.simulation.revolutions =
            positive("--duration", d)? * cfg.operating.pinion_speed_rpm / 60.0;
    }
    cfg.validate().context("command-line options")?;
    let profile = a.profile.as_deref().map(super::load_profile).transpose()?;
    let (steps, dt_s, per_step) = match &profile {
        Some(p) => {
            let s = tribogear::dynamics::case::profile_settings(&cfg, p);
            let bytes = Record::BYTES_PER_STEP + Record::PROFILE_BYTES_PER_STEP;
            (s.recorded_steps() as f64, s.dt_s(), bytes as f64)
        }
        None => {
            let s = RunSettings {
                omega_pinion_rad_s: cfg.operating.pinion_speed_rpm * std::f64::consts::TAU / 60.0,
                teeth_pinion: cfg.gear.teeth_pinion,
                steps_per_mesh: cfg.simulation.steps_per_mesh,
                transient_revolutions: 0.0,
                revolutions: cfg.simulation.revolutions,
            };
            (
                recorded_steps(&cfg),
                s.dt_s(),
                Record::BYTES_PER_STEP as f64,
            )
        }
    };
    let daq = daq_options(&a, dt_s)?;
    // the DAQ group's channels at the full rate (output::daq_channels), then resampled
    let daq_per_step = daq.map_or(0.0, |d| {
        let channels = (DAQ_CHANNELS
            + if profile.is_some() {
                DAQ_PROFILE_CHANNELS
            } else {
                0
            }) as f64;
        channels * 8.0 * (1.0 + d.sample_rate_hz * dt_s)
    });
    // the budget counts steps of Record::BYTES_PER_STEP: these steps' bytes in that unit
    check_memory_budget(
        steps * (per_step + daq_per_step) / Record::BYTES_PER_STEP as f64,
        1.0,
    )?;
    let model = cfg.simulation.model;
    let map_path = (model != ContactModel::Hertz).then(|| {
        a.maps
            .clone()
            .unwrap_or_else(|| default_map_path(a.config.config.as_deref(), &cfg))
    });
    let inputs: Vec<&std::path::Path> = a
        .config
        .config
        .iter()
        .chain(map_path.iter())
        .map(PathBuf::as_path)
        .collect();
    if let Some(p) = &a.out {
        refuse_input_as_output("--out", p, &inputs)?;
    }
    if let Some(p) = &a.csv {
        refuse_input_as_output("--csv", p, &inputs)?;
    }
    let map = if model == ContactModel::Hertz {
        None
    } else {
        // a profile leaving the map is refused before a map is built
        let lookup_cfg = match &profile {
            Some(p) => super::fit_profile(&cfg, p)?,
            None => cfg.clone(),
        };
        Some(load_or_build_map(
            a.config.config.as_deref(),
            &lookup_cfg,
            a.maps.as_deref(),
        )?)
    };
    let pb = ProgressBar::new(0);
    pb.set_style(
        ProgressStyle::with_template(
            "simulate [{elapsed_precise}] {wide_bar} {percent}% ETA {eta}",
        )
        .expect("template"),
    );
    let progress = |done, total| {
        pb.set_length(total);
        pb.set_position(done);
    };
    let map_ref = map.as_ref().map(|m| &m.0);
    let sim = match &profile {
        None => simulate(&cfg, map_ref, progress),
        Some(p) => tribogear::dynamics::case::simulate_profile(&cfg, map_ref, p.clone(), progress),
    }
    .with_context(|| match &map {
        Some((_, p)) => format!("simulating model {model:?} over the map {}", p.display()),
        None => format!("simulating model {model:?}"),
    })?;
    pb.finish_and_clear();
    let map_hash = map
        .as_ref()
        .map(|m| m.0.provenance.physics_hash.clone())
        .unwrap_or_else(|| "none".into());
    if let Some(p) = &a.out {
        match &daq {
            None => write_simulation_h5(p, &cfg, &sim, &map_hash)
                .with_context(|| format!("writing {}", p.display()))?,
            Some(d) => write_simulation_daq_h5(p, &cfg, &sim, &map_hash, d).with_context(|| {
                format!(
                    "writing {} with --sample-rate {}",
                    p.display(),
                    d.sample_rate_hz
                )
            })?,
        }
    }
    if let Some(p) = &a.csv {
        let map_path = map.as_ref().map(|m| m.1.display().to_string());
        let header = tribogear::provenance::CsvHeader::new(
            "run CSV",
            &cfg,
            map_path.as_deref().map(|path| (map_hash.as_str(), path)),
            &super::command_line(),
        );
        tribogear::io::write_atomic(p, simulation_csv(&header, &sim).as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let sum = Summary::of(&sim);
    let steps = sim.settings.transient_steps() + sim.settings.recorded_steps();
    let report = Report {
        model: model.to_string(),
        crack: cfg.crack.severity,
        speed_rpm: cfg.operating.pinion_speed_rpm,
        torque_n_m: cfg.operating.pinion_torque_n_m,
        steps: sim.record.t.len(),
        dt_s: sim.settings.dt_s(),
        duration_s: sim.record.t.len() as f64 * sim.settings.dt_s(),
        wall_s: sim.wall_s,
        steps_per_s: steps as f64 / sim.wall_s,
        newton_iterations_per_step: sim.record.newton_iterations as f64 / steps as f64,
        dte: sum.dte,
        z_p: sum.z_p,
        x_p: sum.x_p,
        map: map
            .as_ref()
            .map(|m| m.1.display().to_string())
            .unwrap_or_else(|| "none".into()),
        config_hash: cfg.hash_hex(),
        git_commit: tribogear::provenance::GIT_COMMIT.into(),
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let um = |x: f64| x * 1e6;
        println!(
            "tribogear simulate: model {}, crack {:.2}, {} rpm, {} N m; {} steps recorded (dt {:.3e} s), {:.0} steps/s",
            report.model, report.crack, report.speed_rpm, report.torque_n_m, report.steps, report.dt_s, report.steps_per_s
        );
        for (name, i) in [("dte", sum.dte), ("z_p", sum.z_p), ("x_p", sum.x_p)] {
            println!(
                "  {name:<4} mean {:>9.4} um  rms {:>8.4} um  p2p {:>8.4} um  kurtosis {:>7.3}",
                um(i.mean),
                um(i.rms),
                um(i.peak_to_peak),
                i.kurtosis
            );
        }
        if let Some(p) = &a.out {
            println!("  written to {}", p.display());
        }
    }
    Ok(())
}
