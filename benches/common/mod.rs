//! Shared by the benchmarks.

use tribogear::config::Config;
use tribogear::maps::store::{physics_hash, ContactMap};

/// The paper map: the default map file if it is there and matches, else built in memory.
pub fn paper_map(cfg: &Config) -> ContactMap {
    let path =
        std::path::PathBuf::from("maps").join(format!("paper-{}.h5", &physics_hash(cfg)[..12]));
    if let Ok(map) = ContactMap::read(&path) {
        if map.check_physics(cfg, "").is_ok() && map.require_complete().is_ok() {
            return map;
        }
    }
    eprintln!(
        "{} missing: building the paper map in memory",
        path.display()
    );
    ContactMap::build_in_memory(cfg, None).unwrap()
}
