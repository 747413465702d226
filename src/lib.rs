//! # tribogear
//!
//! Tribo-dynamics of a spur gear pair with a cracked pinion tooth running in oil, after
//! "Research on dynamics of cracked gear pair considering the lubrication effect and
//! load-dependent mesh stiffness" (2025), built as a precomputed-map surrogate pipeline.
//!
//! Data flows one way: [`config`] -> [`geometry`] -> [`stiffness`] and [`ehl`] point solutions
//! -> maps (offline) -> lookup -> time loop -> outputs -> analysis.
//!
//! Mesh position everywhere is `s`, the distance (m) along the line of action from the pinion's
//! base-circle tangency point N1.

#![allow(clippy::needless_range_loop)] // index loops read like the equations they implement

pub mod analysis;
pub mod config;
pub mod contact;
pub mod dataset;
pub mod dynamics;
pub mod ehl;
pub mod error;
pub mod geometry;
pub mod io;
pub mod maps;
pub mod output;
pub mod plot;
pub mod provenance;
pub mod reproduce;
pub mod stiffness;
pub mod study;

pub use error::{Error, Result};
