//! The contact map as data: its fields, axes and provenance, and the errors of maps. Reading,
//! writing and merging are in [`super::store`], the checks a map must pass in
//! [`super::integrity`]; both use this module, neither is used by it.

use super::grid::MapGrid;
use crate::io::h5::H5Error;
use thiserror::Error;

/// Errors of map files and their use.
#[derive(Debug, Error)]
pub enum MapError {
    /// HDF5 layer error (missing, truncated or foreign file, missing dataset).
    #[error(transparent)]
    H5(#[from] H5Error),
    /// Not a tribogear map, or another schema version.
    #[error("{path}: not a tribogear contact map of schema {expected} ({found})")]
    Schema {
        /// File.
        path: String,
        /// Expected schema.
        expected: i64,
        /// What was found.
        found: String,
    },
    /// A tribogear map of an earlier schema (e.g. 1: load axis scaled by the torque).
    #[error(
        "{path}: contact map of schema {found} ({why}); this version reads schema {expected} \
         (load axis in newtons, independent of the torque): rebuild it with `tribogear maps \
         build --config FILE` (maps.load_min_n / maps.load_max_n in N), or delete it and let \
         `simulate` rebuild the default map"
    )]
    OldSchema {
        /// File.
        path: String,
        /// Schema of the file.
        found: i64,
        /// Expected schema.
        expected: i64,
        /// What changed since.
        why: String,
    },
    /// The map was built for other physics than the configuration asks for.
    #[error("map {path} was built for a different configuration: {differences}")]
    PhysicsMismatch {
        /// File.
        path: String,
        /// The keys that differ with both values.
        differences: String,
    },
    /// Maps that cannot be merged.
    #[error("cannot merge: {0}")]
    Incompatible(String),
    /// A map with missing or failed points used where a complete one is needed.
    #[error("map is incomplete: {missing} of {total} points not solved, {failed} failed (first failure: {first_failure})")]
    Incomplete {
        /// Points not solved.
        missing: usize,
        /// Points in all.
        total: usize,
        /// Points whose solver returned an error.
        failed: usize,
        /// Message of the first failure.
        first_failure: String,
    },
    /// A lookup outside the map (with clamping off).
    #[error("{quantity} = {value:e} is outside the map range [{min:e}, {max:e}] (set maps.clamp = true to clamp)")]
    OutOfRange {
        /// Axis name with units.
        quantity: &'static str,
        /// Requested value.
        value: f64,
        /// Axis start.
        min: f64,
        /// Axis end.
        max: f64,
    },
    /// A map that opens but holds values that cannot be used (not finite where solved,
    /// axes not increasing, inconsistent lengths).
    #[error("map {path}: dataset `{dataset}`{index} {problem}")]
    Invalid {
        /// File.
        path: String,
        /// Dataset concerned.
        dataset: String,
        /// " at index I" (first bad flat index, row-major), or empty.
        index: String,
        /// What is wrong, with the value.
        problem: String,
    },
    /// A dataset whose bytes do not match the checksum stored when the map was written.
    #[error(
        "map {path}: dataset `{dataset}` does not match its checksum (stored blake3 {stored}, \
         computed {computed}): the file was damaged or edited after it was written (the \
         checksum covers the whole dataset, so no index can be named); rebuild the map, or \
         open it anyway with --skip-map-checksums"
    )]
    Checksum {
        /// File.
        path: String,
        /// Dataset concerned.
        dataset: String,
        /// Checksum stored in the file.
        stored: String,
        /// Checksum of the data read.
        computed: String,
    },
    /// The pinion speed is not one the map holds (clamping never applies to speed).
    #[error(
        "pinion speed {value} rpm is outside the map's speeds [{min}, {max}] rpm \
         (maps.speeds_rpm; maps.clamp applies to load and position only): build a map whose \
         speeds cover it"
    )]
    SpeedOutOfRange {
        /// Requested speed (rpm).
        value: f64,
        /// Lowest map speed (rpm).
        min: f64,
        /// Highest map speed (rpm).
        max: f64,
    },
    /// Structural stiffness evaluation failed.
    #[error(transparent)]
    Model(#[from] crate::Error),
}

/// Names, units and meaning of the lubricated contact datasets, in storage order.
pub const TDC_FIELDS: [(&str, &str); 12] = [
    ("h0", "m"),
    ("compliance", "m/N"),
    ("h_c", "m"),
    ("h_min", "m"),
    ("h_c_upper", "m"),
    ("mu", "1"),
    ("p_max", "Pa"),
    ("squeeze_damping", "N s/m"),
    ("dynamic_compliance", "m/N"),
    ("residual_p", "1"),
    ("residual_w", "1"),
    ("iterations", "1"),
];

/// Names and units of the dry contact datasets.
pub const DDC_FIELDS: [(&str, &str); 3] = [("h0", "m"), ("compliance", "m/N"), ("p_max", "Pa")];

/// Provenance of a map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapProvenance {
    /// Program and version that built it.
    pub program: String,
    /// Git commit.
    pub git_commit: String,
    /// Full configuration text (canonical TOML).
    pub config_toml: String,
    /// blake3 hash of the physics-relevant part of the configuration.
    pub physics_hash: String,
    /// Physics-relevant part (canonical TOML), to name differences.
    pub physics_toml: String,
    /// EHL solver settings (JSON).
    pub solver_settings: String,
    /// Creation time (seconds since the Unix epoch, UTC).
    pub created_unix_s: i64,
    /// Wall time spent solving points (s), summed over resumed sessions.
    pub build_wall_s: f64,
}

/// A (possibly partial) contact map.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactMap {
    /// Axes.
    pub grid: MapGrid,
    /// Lubricated fields, each of shape [speed, load, position], in [`TDC_FIELDS`] order.
    pub tdc: Vec<Vec<f64>>,
    /// Per contact point: 1 solved, 0 failed (see `done` for "not yet solved").
    pub tdc_ok: Vec<u8>,
    /// Dry fields, each of shape [load, position], in [`DDC_FIELDS`] order.
    pub ddc: Vec<Vec<f64>>,
    /// Per (load, position): 1 solved, 0 failed.
    pub ddc_ok: Vec<u8>,
    /// Per contact point: 1 when solved (successfully or not).
    pub done: Vec<u8>,
    /// First error message per failed point index (for `maps info`).
    pub failures: Vec<(usize, String)>,
    /// Structural pair stiffness k_li (N/m) on [crack, position] (eq. 10).
    pub k_li: Vec<f64>,
    /// Provenance.
    pub provenance: MapProvenance,
}
