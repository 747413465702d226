//! The paper's figures built from the project's data: each function returns a [`Figure`]
//! (draw it with [`super::figure`]) and, where the numbers are of interest on their own,
//! a `*_curves` companion returns them as plain data. One file per kind of figure: time
//! series (`time`), spectra (`spectra`), mesh stiffness (`stiffness`), film (`film`), the
//! sweep's indicators (`indicators`); the helpers they share live here.

use super::data::SimRecord;
use super::Signal;
use super::{Figure, LineChart, Marker, PlotError, Series, SeriesStyle};
use crate::analysis::spectrum::amplitude_spectrum;
use crate::config::Config;
use crate::dynamics::laws::{LightLoad, MapLaw, StiffnessTable};
use crate::geometry::{rpm_to_rad_s, GearPair};
use crate::maps::{ContactMap, MapLookup};
use crate::stiffness::mesh::MeshStiffness;
use crate::study::sweep::SweepRow;

mod film;
mod indicators;
mod spectra;
mod stiffness;
mod time;

pub use film::*;
pub use indicators::*;
pub use spectra::*;
pub use stiffness::*;
pub use time::*;

/// Display factor and unit of a stored quantity: metres as µm (mesh position `s` as mm),
/// newtons as kN, seconds as ms; others unchanged.
pub fn display_units(name: &str, si_units: &str) -> (f64, String) {
    match si_units {
        "m" if name == "s" || name.ends_with("/s") => (1e3, "mm".into()),
        "m" => (1e6, "µm".into()),
        "N" => (1e-3, "kN".into()),
        "s" => (1e3, "ms".into()),
        "1" | "" => (1.0, String::new()),
        u => (1.0, u.to_string()),
    }
}

/// Human name of a stored signal.
pub fn signal_name(name: &str) -> String {
    match name {
        "dte" => "DTE".into(),
        "z_p" => "pinion z_p (LOA)".into(),
        "x_p" => "pinion x_p (OLOA)".into(),
        "z_g" => "gear z_g (LOA)".into(),
        "x_g" => "gear x_g (OLOA)".into(),
        "theta_p" => "pinion angle θ_p".into(),
        "theta_g" => "gear angle θ_g".into(),
        "mesh_force" => "mesh force".into(),
        "tooth_force" => "tooth force".into(),
        "mu" => "friction coefficient µ".into(),
        "h_c" => "central film h_c".into(),
        "s" => "mesh position s".into(),
        other => other.to_string(),
    }
}

/// Axis label "name (unit)" (no parentheses when dimensionless).
fn axis(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} ({unit})")
    }
}

/// The first `revolutions` pinion revolutions of the record (all of it if `None`).
fn window(rec: &SimRecord, revolutions: Option<f64>) -> usize {
    let n = rec.t.len();
    match revolutions {
        Some(r) if rec.samples_per_revolution() > 0 => {
            ((r * rec.samples_per_revolution() as f64).round() as usize).clamp(1, n)
        }
        _ => n,
    }
}

/// What the records share, for a title: "crack 70 %, 2400 rpm, 500 N m" when crack and
/// operating point agree ("" when they differ).
fn shared_case(records: &[&SimRecord]) -> String {
    let first = records[0];
    let same = records.iter().all(|r| {
        (r.crack == first.crack || (r.crack.is_nan() && first.crack.is_nan()))
            && r.operating_label() == first.operating_label()
    });
    if !same {
        return String::new();
    }
    let crack = first
        .crack
        .is_finite()
        .then(|| format!("crack {:.0} %", 100.0 * first.crack));
    let op = Some(first.operating_label()).filter(|o| !o.is_empty());
    [crack, op]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(", ")
}

/// Line widths of `n` curves over each other: the first widest and drawn first, the last
/// thinnest on top, so that none hides another.
fn layered_width(i: usize, n: usize) -> f64 {
    if n < 2 {
        1.0
    } else {
        2.2 - 1.2 * i as f64 / (n - 1) as f64
    }
}

/// Vertical markers where the cracked tooth enters the mesh in `rec` (time axis in ms from
/// `t0`, up to `t_end`); none when the record cannot say (no stored configuration or `s`).
fn crack_markers(rec: &SimRecord, t0: f64, t_end: f64) -> Vec<Marker> {
    rec.crack_entries_s()
        .unwrap_or_default()
        .into_iter()
        .filter(|&t| t <= t_end)
        .map(|t| Marker::line((t - t0) * 1e3, "crack enters"))
        .collect()
}

/// The scalar signal `name` of `rec` (an error for a per-pair signal).
fn scalar_signal<'a>(rec: &'a SimRecord, name: &str) -> Result<&'a Signal, PlotError> {
    let sig = rec.signal(name)?;
    if sig.columns() != 1 {
        return Err(PlotError::Data(format!(
            "signal `{name}` has {} columns; a spectrum needs a scalar signal",
            sig.columns()
        )));
    }
    Ok(sig)
}
