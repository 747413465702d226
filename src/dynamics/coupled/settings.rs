//! What a check is asked (settings, film model) and what it gives (the two window runs,
//! the outcome, the errors).

use crate::config::ContactModel;
use crate::dynamics::case::CaseError;
use crate::dynamics::newmark::DynamicsError;
use crate::dynamics::run::{Record, RunSettings};
use crate::ehl::EhlError;

/// How the coupled window treats the lubricant film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FilmModel {
    /// The paper's model: one backward-Euler step of eq. 14 (squeeze term from the previous
    /// time level) per pair and step.
    #[default]
    Transient,
    /// Diagnostics: a steady EHL solve per pair and step (no film history), with the
    /// quasi-static squeeze damper (`squeeze_damper`) or none. With the damper this is the
    /// quasi-static surrogate's model (`dynamics.film_dynamics = "quasi-static"`, which the
    /// surrogate window then uses) solved exactly, so its distance to the surrogate is the
    /// map's interpolation error alone, and its distance to the transient run is the error of
    /// the quasi-static squeeze model.
    QuasiSteady {
        /// Add the film's quasi-static squeeze damping, as the surrogate does.
        squeeze_damper: bool,
    },
}

/// Settings of a check run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckSettings {
    /// Mesh periods in the compared window.
    pub cycles: f64,
    /// Mesh periods of the window before the cracked tooth engages (the window starts this
    /// much before the end of the surrogate's start-up transient), so that the crack's
    /// engagement lies inside the window.
    pub lead_cycles: f64,
    /// Deformation-coordination tolerance (relative to the pair force), eq. 19's 1e-5.
    pub force_tol: f64,
    /// Maximum coupling passes per step before the step fails.
    pub max_passes: usize,
    /// Film model of the coupled window (lubricated check only).
    pub film: FilmModel,
}

impl Default for CheckSettings {
    fn default() -> Self {
        Self {
            cycles: 10.0,
            lead_cycles: 2.0,
            force_tol: 1e-5,
            max_passes: 40,
            film: FilmModel::Transient,
        }
    }
}

/// One run of the compared window.
#[derive(Debug, Clone)]
pub struct WindowRun {
    /// Recorded window (every step).
    pub record: Record,
    /// Wall time of the window's time loop (s).
    pub wall_s: f64,
    /// Contact solves (EHL or dry) over the window (0 for the surrogate).
    pub contact_solves: u64,
    /// Coupling passes over the window (1 per step for the surrogate).
    pub passes: u64,
    /// Transient film histories moved to a grid for a much lighter or heavier load (see
    /// `EhlWorkspace::adopt_state`); 0 for the surrogate.
    pub film_regrids: u64,
}

/// Result of a check.
#[derive(Debug, Clone)]
pub struct CheckOutcome {
    /// Surrogate window.
    pub surrogate: WindowRun,
    /// Fully coupled window.
    pub coupled: WindowRun,
    /// Time-integration settings (step).
    pub settings: RunSettings,
    /// Steps of the start-up transient before the window.
    pub warmup_steps: usize,
    /// Mean healthy mesh stiffness (N/m).
    pub k_mean_n_per_m: f64,
}

/// Errors of the check mode.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// Set-up or surrogate failure.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// Time integration failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// Only the map models have a coupled counterpart.
    #[error("check mode compares the map models tdc and ddc, not {0}")]
    Model(ContactModel),
    /// A contact solve failed inside the coupled loop.
    #[error("contact solve failed at t = {time_s:e} s, pair at s = {s_m:e} m, F = {force_n} N: {source}")]
    Contact {
        /// Time (s).
        time_s: f64,
        /// Mesh position (m).
        s_m: f64,
        /// Pair force (N).
        force_n: f64,
        /// Solver error (with its residuals).
        source: EhlError,
    },
    /// A profile check's window does not fit in the profile.
    #[error("the check window under the profile would run from t = {start_s} s to t = {end_s} s, outside the profile's [0, {duration_s}] s: start earlier (--at) or compare fewer cycles")]
    ProfileWindow {
        /// Requested start (s).
        start_s: f64,
        /// Where the window would end (s).
        end_s: f64,
        /// The profile's duration (s).
        duration_s: f64,
    },
    /// The coupling passes of a step did not converge.
    #[error("coupled step at t = {time_s:e} s not converged after {passes} passes: deformation-coordination residual {residual:e} of the pair force (tolerance {tol:e}), pair forces {forces:?} N")]
    NotConverged {
        /// Time (s).
        time_s: f64,
        /// Passes done.
        passes: usize,
        /// Largest relative residual of the last pass.
        residual: f64,
        /// Tolerance.
        tol: f64,
        /// Pair forces of the last pass (N).
        forces: [f64; 2],
    },
}
