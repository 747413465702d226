//! `tribogear spectrum FILE.h5`: amplitude spectrum of a simulated signal over whole pinion
//! revolutions, with mesh harmonics, pinion-rate sidebands and natural-frequency clusters
//! labelled (paper figures 7-8).

use anyhow::{bail, Context, Result};
use serde::Serialize;
use std::path::PathBuf;
use tribogear::analysis::spectrum::{amplitude_spectrum, peaks, Peak};
use tribogear::config::Config;
use tribogear::io::h5::H5Reader;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Output file of `tribogear simulate --out`.
    file: PathBuf,
    /// Signal: dte, z_p, z_g, x_p, x_g, theta_p, theta_g, mesh_force.
    #[arg(long, default_value = "dte")]
    signal: String,
    /// Number of largest peaks listed.
    #[arg(long, default_value_t = 40)]
    peaks: usize,
    /// Write the spectrum (freq_hz, amplitude) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Order spectrum (order tracking): resample to the shaft angle (the run's `shaft_angle`,
    /// else the constant-speed rotation) so that mesh orders (42, 84, ...) and their
    /// sidebands (42 +- 1) stay put while the speed changes (profile runs).
    #[arg(long)]
    order: bool,
    /// Samples per revolution of the order resampling.
    #[arg(long, value_name = "N", default_value_t = 4096, requires = "order")]
    samples_per_rev: usize,
}

/// A labelled peak of an order spectrum.
#[derive(Serialize)]
struct OrderPeak {
    order: f64,
    amplitude: f64,
    label: String,
}

#[derive(Serialize)]
struct OrderReport {
    file: String,
    signal: String,
    /// unit of the peaks' `amplitude` (the signal's)
    amplitude_unit: String,
    mesh_order: u32,
    revolutions: usize,
    resolution_orders: f64,
    peaks: Vec<OrderPeak>,
}

#[derive(Serialize)]
struct Report {
    file: String,
    signal: String,
    /// unit of the peaks' `amplitude` (the signal's)
    amplitude_unit: String,
    f_mesh_hz: f64,
    f_pinion_hz: f64,
    revolutions: usize,
    resolution_hz: f64,
    natural_frequencies_hz: Vec<f64>,
    peaks: Vec<Peak>,
}

pub fn run(a: Args) -> Result<()> {
    if let Some(p) = &a.out {
        super::refuse_input_as_output("--out", p, &[&a.file])?;
    }
    let r = H5Reader::open(&a.file)?;
    if r.attr_str("/", "format").unwrap_or_default() != "tribogear simulation" {
        bail!("{} is not a tribogear simulation output", a.file.display());
    }
    let (x, _) = r
        .dataset_f64(&a.signal)
        .with_context(|| format!("signal `{}`", a.signal))?;
    let dt = r.attr_f64("/", "dt_s")?;
    let rpm = r.attr_f64("/", "speed_rpm")?;
    let cfg = Config::from_toml_str(
        &r.attr_str("/", "config_toml")?,
        &a.file.display().to_string(),
    )?;
    let fp = rpm / 60.0;
    let z = cfg.gear.teeth_pinion;
    if a.order {
        return order(&a, &r, &cfg, &x, fp, z);
    }
    // whole revolutions only, so that the mesh harmonics and sidebands fall on bins
    let per_rev = (1.0 / (fp * dt)).round() as usize;
    let revs = x.len() / per_rev;
    if revs == 0 {
        bail!("the record holds less than one pinion revolution");
    }
    let x = &x[x.len() - revs * per_rev..];
    let s = amplitude_spectrum(x, 1.0 / dt);
    let (natural, stored) = tribogear::output::mesh_modes_of_run(&r, "/", &cfg)?;
    if !stored {
        eprintln!(
            "note: {} stores no mesh modes of its model (written by an older version); labelling \
             the modes at the constant-Hertz mesh stiffness",
            a.file.display()
        );
    }
    let report = Report {
        file: a.file.display().to_string(),
        signal: a.signal.clone(),
        amplitude_unit: signal_unit(&r, &a.signal),
        f_mesh_hz: fp * z as f64,
        f_pinion_hz: fp,
        revolutions: revs,
        resolution_hz: fp / revs as f64,
        peaks: peaks(&s, fp, z, &natural, a.peaks, 1e-3, 0.1),
        natural_frequencies_hz: natural,
    };
    if let Some(p) = &a.out {
        write_csv(p, ("freq_hz", "Hz"), &r, &a.signal, &cfg, &s)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "spectrum of {} in {}: {} revolutions, resolution {:.2} Hz, f_mesh {:.1} Hz, f_pinion {:.2} Hz",
            report.signal, report.file, report.revolutions, report.resolution_hz, report.f_mesh_hz, report.f_pinion_hz
        );
        for p in &report.peaks {
            println!(
                "  {:>9.1} Hz  {:>12.4e}  {}",
                p.freq_hz, p.amplitude, p.label
            );
        }
    }
    Ok(())
}

/// `spectrum --order`: the order spectrum with mesh orders and sidebands labelled (order k Z_p
/// is "k*fm", k Z_p + n is "k*fm+n*fp" with f_p one order).
fn order(a: &Args, r: &H5Reader, cfg: &Config, x: &[f64], fp: f64, z: u32) -> Result<()> {
    if a.samples_per_rev < 8 * z as usize {
        bail!(
            "--samples-per-rev {}: need at least {} (8 per mesh order period)",
            a.samples_per_rev,
            8 * z
        );
    }
    let angle = match r.dataset_f64("shaft_angle") {
        Ok((v, _)) => v,
        Err(_) => {
            // a constant-speed run: the nominal rotation that times the mesh
            let (t, _) = r.dataset_f64("t")?;
            let w = std::f64::consts::TAU * fp;
            t.iter().map(|t| w * t).collect()
        }
    };
    let (s, revs) = tribogear::analysis::spectrum::order_spectrum(&angle, x, a.samples_per_rev)
        .with_context(|| format!("order spectrum of {}", a.file.display()))?;
    let report = OrderReport {
        file: a.file.display().to_string(),
        signal: a.signal.clone(),
        amplitude_unit: signal_unit(r, &a.signal),
        mesh_order: z,
        revolutions: revs,
        resolution_orders: 1.0 / revs as f64,
        peaks: peaks(&s, 1.0, z, &[], a.peaks, 1e-3, 0.1)
            .into_iter()
            .map(|p| OrderPeak {
                order: p.freq_hz,
                amplitude: p.amplitude,
                label: p.label,
            })
            .collect(),
    };
    if let Some(p) = &a.out {
        write_csv(p, ("order", "1"), r, &a.signal, cfg, &s)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "order spectrum of {} in {}: {} revolutions, resolution {:.4} orders, mesh order {}",
            report.signal, report.file, report.revolutions, report.resolution_orders, z
        );
        for p in &report.peaks {
            println!("  {:>9.3}  {:>12.4e}  {}", p.order, p.amplitude, p.label);
        }
    }
    Ok(())
}

/// Unit of `signal` in the run file `r`: its `units` attribute (UDUNITS: m, rad, N); files
/// without one hold the SI signals of docs/schema.md.
fn signal_unit(r: &H5Reader, signal: &str) -> String {
    r.attr_str(signal, "units").unwrap_or_else(|_| {
        match signal {
            "theta_p" | "theta_g" | "shaft_angle" => "rad",
            "mesh_force" => "N",
            _ => "m",
        }
        .to_string()
    })
}

/// The spectrum as CSV (`axis` with its unit, the amplitude in the signal's unit) after the
/// provenance header of the run file `r` (its configuration and map), written atomically.
fn write_csv(
    path: &std::path::Path,
    axis: (&str, &str),
    r: &H5Reader,
    signal: &str,
    cfg: &Config,
    s: &tribogear::analysis::spectrum::Spectrum,
) -> Result<()> {
    let unit = signal_unit(r, signal);
    let amplitude = format!("amplitude_{}", unit.to_lowercase().replace('/', "_per_"));
    let map_hash = r
        .attr_str("/", "map_physics_hash")
        .unwrap_or_else(|_| "none".into());
    let header = tribogear::provenance::CsvHeader::new(
        if axis.0 == "order" {
            "order spectrum CSV"
        } else {
            "spectrum CSV"
        },
        cfg,
        (map_hash != "none").then_some((map_hash.as_str(), "none")),
        &super::command_line(),
    );
    let mut csv = header.render(&[axis, (&amplitude, &unit)]);
    for (f, v) in s.freq_hz.iter().zip(&s.amplitude) {
        csv.push_str(&format!("{f:.6},{v:.9e}\n"));
    }
    tribogear::io::write_atomic(path, csv.as_bytes())?;
    Ok(())
}
