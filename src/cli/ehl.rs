//! `tribogear ehl`: one EHL (or dry) line-contact solve of a tooth pair of the configured
//! gear at mesh position s, with the full solver used by the maps.

use super::{load_config, ConfigArg};
use anyhow::{bail, Context, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use tribogear::config::{DensityLaw, RheologyLaw, ViscosityLaw};
use tribogear::contact::{lubricant, settings_for, solver_settings, GearContact};
use tribogear::ehl::EhlWorkspace;
use tribogear::geometry::GearPair;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Normal force on one tooth pair (N); default: the nominal T_p / r_bp.
    #[arg(long, value_name = "N")]
    load: Option<f64>,
    /// Mesh position s from N1 in mm, or `pitch`.
    #[arg(long, value_name = "MM|pitch", default_value = "pitch")]
    position: String,
    /// Pinion speed (rpm); default: operating.pinion_speed_rpm.
    #[arg(long, value_name = "RPM")]
    speed: Option<f64>,
    /// Dry contact (same elastic model, no lubricant).
    #[arg(long)]
    dry: bool,
    /// Grid nodes (default: ehl.nodes).
    #[arg(long, value_name = "N")]
    nodes: Option<usize>,
    /// Newtonian lubricant (the Eyring stress to infinity).
    #[arg(long)]
    newtonian: bool,
    /// Barus viscosity instead of Roelands.
    #[arg(long)]
    barus: bool,
    /// Constant density instead of Dowson-Higginson.
    #[arg(long)]
    incompressible: bool,
    /// Write x, p, h (and viscosity) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Report {
    model: &'static str,
    force_n: f64,
    position_m: f64,
    speed_rpm: f64,
    h_c_m: f64,
    h_min_m: f64,
    h_c_upper_m: f64,
    h0_m: f64,
    p_max_pa: f64,
    mu: f64,
    friction_force_n: f64,
    k_c_n_per_m: f64,
    squeeze_damping_n_s_per_m: f64,
    r_eq_m: f64,
    u_entrain_m_s: f64,
    slide_roll_ratio: f64,
    hertz_p_pa: f64,
    hertz_b_m: f64,
    moes_m: f64,
    moes_l: f64,
    nodes: usize,
    iterations: usize,
    residual_p: f64,
    residual_w: f64,
    wall_s: f64,
    /// Values to distrust, with the reason (also printed to stderr).
    warnings: Vec<String>,
}

/// Largest friction coefficient |mu| that passes without a warning: lubricated (and dry
/// steel) contacts stay far below 1; the Newtonian-Barus model has no limiting shear stress
/// and at sliding positions reaches absurd values (1e15).
const MU_PLAUSIBLE_MAX: f64 = 1.0;

/// Warnings about the results of one solve.
fn warnings(mu: f64) -> Vec<String> {
    let mut w = Vec::new();
    if mu.is_nan() || mu.abs() > MU_PLAUSIBLE_MAX {
        w.push(format!(
            "implausible friction coefficient mu = {mu:e} (|mu| > {MU_PLAUSIBLE_MAX}): a \
             Newtonian film (no limiting shear stress, e.g. --newtonian with --barus) shears \
             without bound at sliding positions; the Ree-Eyring rheology gives usable values"
        ));
    }
    w
}

pub fn run(a: Args) -> Result<()> {
    let mut cfg = load_config(a.config.config.as_deref())?;
    if a.newtonian {
        cfg.lubricant.rheology = RheologyLaw::Newtonian;
    }
    if a.barus {
        cfg.lubricant.viscosity_law = ViscosityLaw::Barus;
    }
    if a.incompressible {
        cfg.lubricant.density_law = DensityLaw::Incompressible;
    }
    if let Some(n) = a.nodes {
        cfg.ehl.nodes = n;
    }
    if let Some(v) = a.speed {
        cfg.operating.pinion_speed_rpm = v;
    }
    cfg.validate().context("command-line options")?;
    let pair = GearPair::from_config(&cfg)?;
    let s = if a.position.trim().eq_ignore_ascii_case("pitch") {
        pair.s_pitch_m
    } else {
        let mm: f64 = a.position.trim().parse().with_context(|| {
            format!("--position {}: expected millimetres or `pitch`", a.position)
        })?;
        mm * 1e-3
    };
    if !(pair.s_start_m..=pair.s_end_m).contains(&s) {
        bail!(
            "--position {:.4} mm is outside the path of contact [{:.4}, {:.4}] mm",
            s * 1e3,
            pair.s_start_m * 1e3,
            pair.s_end_m * 1e3
        );
    }
    let force = match a.load {
        Some(f) => super::positive("--load", f)?,
        None => cfg.operating.pinion_torque_n_m / pair.pinion.base_m,
    };
    let speed = cfg.operating.pinion_speed_rpm;
    let c = GearContact::new(&cfg, &pair).input(force, s, speed);
    let lub = lubricant(&cfg);
    let settings = settings_for(&solver_settings(&cfg), &c, &lub);
    let mut ws = EhlWorkspace::new(&settings)?;
    let kin = pair.kinematics(s, tribogear::geometry::rpm_to_rad_s(speed));
    let g = c.groups(&lub);
    let t0 = std::time::Instant::now();
    let header = tribogear::provenance::CsvHeader::new(
        if a.dry {
            "dry contact CSV"
        } else {
            "EHL contact CSV"
        },
        &cfg,
        None,
        &super::command_line(),
    );
    let mut csv = String::new();
    let report = if a.dry {
        let d = ws.solve_dry(&c)?;
        csv.push_str(&header.render(&[("x_m", "m"), ("p_pa", "Pa"), ("gap_m", "m")]));
        for i in 0..d.x_m.len() {
            writeln!(csv, "{:.9e},{:.9e},{:.9e}", d.x_m[i], d.p_pa[i], d.gap_m[i])?;
        }
        Report {
            model: "dry",
            force_n: force,
            position_m: s,
            speed_rpm: speed,
            h_c_m: 0.0,
            h_min_m: 0.0,
            h_c_upper_m: 0.0,
            h0_m: d.h0_m,
            p_max_pa: d.p_max_pa,
            mu: cfg.dynamics.dry_friction_coefficient,
            friction_force_n: cfg.dynamics.dry_friction_coefficient * force,
            k_c_n_per_m: 1.0 / d.compliance_m_per_n,
            squeeze_damping_n_s_per_m: 0.0,
            r_eq_m: c.r_eq_m,
            u_entrain_m_s: c.u_entrain_m_s(),
            slide_roll_ratio: kin.slide_roll_ratio,
            hertz_p_pa: d.hertz_p_pa,
            hertz_b_m: d.hertz_b_m,
            moes_m: g.m,
            moes_l: g.l,
            nodes: settings.nodes,
            iterations: d.iterations,
            residual_p: d.residual_p,
            residual_w: d.residual_w,
            wall_s: t0.elapsed().as_secs_f64(),
            warnings: warnings(cfg.dynamics.dry_friction_coefficient),
        }
    } else {
        let r = ws.solve_steady(&c, &lub)?;
        csv.push_str(&header.render(&[
            ("x_m", "m"),
            ("p_pa", "Pa"),
            ("h_m", "m"),
            ("viscosity_pa_s", "Pa s"),
        ]));
        for i in 0..r.x_m.len() {
            writeln!(
                csv,
                "{:.9e},{:.9e},{:.9e},{:.9e}",
                r.x_m[i],
                r.p_pa[i],
                r.h_m[i],
                lub.viscosity_pa_s(r.p_pa[i])
            )?;
        }
        Report {
            model: "ehl",
            force_n: force,
            position_m: s,
            speed_rpm: speed,
            h_c_m: r.h_c_m,
            h_min_m: r.h_min_m,
            h_c_upper_m: r.h_c_upper_m,
            h0_m: r.h0_m,
            p_max_pa: r.p_max_pa,
            mu: r.mu,
            friction_force_n: r.friction_force_n,
            k_c_n_per_m: 1.0 / r.compliance_m_per_n,
            squeeze_damping_n_s_per_m: r.squeeze_damping_n_s_per_m,
            r_eq_m: c.r_eq_m,
            u_entrain_m_s: c.u_entrain_m_s(),
            slide_roll_ratio: kin.slide_roll_ratio,
            hertz_p_pa: r.hertz_p_pa,
            hertz_b_m: r.hertz_b_m,
            moes_m: r.moes_m,
            moes_l: r.moes_l,
            nodes: settings.nodes,
            iterations: r.iterations,
            residual_p: r.residual_p,
            residual_w: r.residual_w,
            wall_s: t0.elapsed().as_secs_f64(),
            warnings: warnings(r.mu),
        }
    };
    if let Some(p) = &a.out {
        tribogear::io::write_atomic(p, csv.as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let r = &report;
        println!(
            "tribogear ehl ({}): F = {:.1} N at s = {:.4} mm, {} rpm (M = {:.2}, L = {:.2})",
            r.model,
            r.force_n,
            r.position_m * 1e3,
            r.speed_rpm,
            r.moes_m,
            r.moes_l
        );
        println!(
            "  h_c {:.4} um  h_min {:.4} um  h0 {:.4} um",
            r.h_c_m * 1e6,
            r.h_min_m * 1e6,
            r.h0_m * 1e6
        );
        println!(
            "  p_max {:.1} MPa (Hertz {:.1} MPa, b {:.1} um)",
            r.p_max_pa * 1e-6,
            r.hertz_p_pa * 1e-6,
            r.hertz_b_m * 1e6
        );
        println!(
            "  mu {:.5}  k_c {:.4e} N/m  squeeze damping {:.3e} N s/m",
            r.mu, r.k_c_n_per_m, r.squeeze_damping_n_s_per_m
        );
        println!(
            "  {} iterations, residuals p {:.2e} w {:.2e}, {:.1} ms",
            r.iterations,
            r.residual_p,
            r.residual_w,
            r.wall_s * 1e3
        );
    }
    Ok(())
}
