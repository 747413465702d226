//! The library's error type. Variants carry the numbers a user needs to act on them
//! (key, value and valid range; residuals; the offending input).

use thiserror::Error;

/// Result alias used across the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A configuration value that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// The TOML text does not parse, or has an unknown or missing key.
    #[error("config {source_name}: {message}")]
    Parse {
        /// File name or "<built-in>".
        source_name: String,
        /// The parser's message (names the key and the line).
        message: String,
    },
    /// A value lies outside its valid range.
    #[error("config key `{key}` = {value} is out of range: valid range is {range}")]
    OutOfRange {
        /// Dotted key, e.g. `gear.module_m`.
        key: String,
        /// The rejected value, as written.
        value: String,
        /// The valid range with units, e.g. `(0, 0.05] m`.
        range: String,
    },
    /// Values that are each valid but inconsistent with each other.
    #[error("config: {message}")]
    Inconsistent {
        /// What is inconsistent, with the numbers.
        message: String,
    },
}

/// A contact model name that is none of [`crate::config::ContactModel::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error(
    "unknown model `{value}` (valid: {})",
    crate::config::ContactModel::names()
)]
pub struct UnknownContactModel {
    /// The name given (trimmed).
    pub value: String,
}

/// Gear geometry that cannot be meshed as modelled.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// The path of contact starts below the pinion base circle (undercut/interference).
    #[error(
        "interference: path of contact starts at s = {s_start_m:e} m, before the pinion base \
         tangency point (undercut is not modelled)"
    )]
    Interference {
        /// Start of the path of contact from N1 (m).
        s_start_m: f64,
    },
    /// The contact ratio is outside the range the load-sharing model handles.
    #[error("contact ratio {contact_ratio} is outside the modelled range [1, 2)")]
    ContactRatio {
        /// Transverse contact ratio.
        contact_ratio: f64,
    },
    /// A mesh position outside the path of contact was asked for.
    #[error(
        "mesh position s = {s_m:e} m lies outside the path of contact [{min_m:e}, {max_m:e}] m"
    )]
    OutsidePath {
        /// Requested position (m).
        s_m: f64,
        /// Path start (m).
        min_m: f64,
        /// Path end (m).
        max_m: f64,
    },
}

/// Any error of the library.
#[derive(Debug, Error)]
pub enum Error {
    /// Bad configuration.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Impossible geometry.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// Tooth stiffness model failure (contact outside the profile, impossible crack).
    #[error(transparent)]
    Stiffness(#[from] crate::stiffness::StiffnessError),
}
