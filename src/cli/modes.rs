//! `tribogear modes`: natural frequencies and mode shapes of the 6-DOF model linearised at the
//! chosen contact model's mean mesh stiffness under the static load, with the resonance
//! margins of the mesh harmonics.

use super::maps::load_or_build_map;
use super::{load_config, ConfigArg};
use anyhow::Result;
use tribogear::config::ContactModel;
use tribogear::dynamics::case::static_mesh_stiffness;
use tribogear::dynamics::modes::linearisation;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Contact model whose mesh stiffness is used: tdc, ddc, traditional or hertz (default:
    /// simulation.model of the config).
    #[arg(long, value_name = "MODEL")]
    model: Option<String>,
    /// Contact map file for tdc, ddc and traditional (default: the config's default map,
    /// built if missing).
    #[arg(long, value_name = "FILE")]
    maps: Option<std::path::PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let cfg = load_config(a.config.config.as_deref())?;
    let model = match &a.model {
        Some(m) => m.parse()?,
        None => cfg.simulation.model,
    };
    let map = if model == ContactModel::Hertz {
        None
    } else {
        Some(load_or_build_map(a.config.config.as_deref(), &cfg, a.maps.as_deref())?.0)
    };
    let stiffness = static_mesh_stiffness(&cfg, model, map.as_ref())?;
    let lin = linearisation(&cfg, &stiffness)?;
    let name = model.name();
    if a.json {
        let mut v = serde_json::to_value(&lin)?;
        v["model"] = serde_json::json!(name);
        v["natural_frequencies_hz"] = serde_json::json!(lin.modes.frequencies_hz);
        v["inertia_gear_kg_m2"] = serde_json::json!(cfg.dynamics.inertia_gear_kg_m2);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "contact model {name} at the static tooth force {:.1} N",
            stiffness.force_n
        );
        println!("{lin}");
    }
    Ok(())
}
