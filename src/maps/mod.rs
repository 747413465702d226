//! Precomputed contact maps: the offline stage of the surrogate pipeline.
//!
//! The full EHL solver (lubricated, TDC) and its dry-contact mode (DDC) are solved on a grid
//! of (pinion speed, tooth-pair load, mesh position); the structural pair stiffness k_li of
//! eq. 10 on (crack severity, position); the combined stiffness k_e = 1/(1/k_li + 1/k_c) on
//! (crack, load, position). Each quantity is stored on exactly the axes it depends on (the
//! contact of a pair does not know about the crack: the crack changes the load it carries).
//!
//! * [`grid`]: the axes from the configuration, point indexing, shards.
//! * [`build`]: solving grid points (pure numerics, parallel, progress via a callback).
//! * [`map`]: the map in memory (fields, axes, provenance) and its errors.
//! * [`store`]: HDF5 write/read, merge of shards, the physics hash.
//! * [`integrity`]: checksums and the checks a map passes before use.
//! * [`lookup`]: fast interpolation for the time loop.
//! * [`verify`]: the lookup against fresh solves off the nodes (`maps verify`).

pub mod build;
pub mod grid;
pub mod integrity;
pub mod lookup;
pub mod map;
pub mod store;
pub mod verify;

pub use build::{solve_point, PointResult};
pub use grid::MapGrid;
pub use lookup::{ContactSample, MapLookup, SpeedAxis, SpeedWeights};
pub use store::{ContactMap, MapError};
