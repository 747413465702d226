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

/// `map` with its one speed's data copied to each of `speeds` (rpm): a map with several
/// speed nodes for measuring the cost of the speed interpolation, which does not depend on
/// the values.
pub fn speeds_copied(map: &ContactMap, speeds: &[f64]) -> ContactMap {
    assert_eq!(map.grid.speeds_rpm.len(), 1);
    let mut multi = map.clone();
    multi.grid.speeds_rpm = speeds.to_vec();
    for f in multi.tdc.iter_mut() {
        *f = f.repeat(speeds.len());
    }
    multi.tdc_ok = multi.tdc_ok.repeat(speeds.len());
    multi.done = multi.done.repeat(speeds.len());
    multi
}
