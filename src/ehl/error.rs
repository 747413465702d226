//! Errors of the EHL module (imported by every other file of `ehl`) and input range checks.

/// Errors of the EHL module; every variant carries the numbers needed to reproduce it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EhlError {
    /// An input is out of its valid range (or not finite).
    #[error("invalid EHL input {name} = {value}: expected {range}")]
    InvalidInput {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// Valid range.
        range: &'static str,
    },
    /// Newton iterations (incl. load continuation) did not reach the eq.-19 criteria.
    #[error("EHL solver not converged after {iterations} iterations (residual_p {residual_p:e}, residual_w {residual_w:e}) at F = {force_n} N, R = {r_eq_m} m, u_e = {u_entrain_m_s} m/s, u_s = {u_slide_m_s} m/s, M = {moes_m}, L = {moes_l}, nodes = {nodes}")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last pressure criterion.
        residual_p: f64,
        /// Last load criterion.
        residual_w: f64,
        /// Force (N).
        force_n: f64,
        /// Radius (m).
        r_eq_m: f64,
        /// Entrainment speed (m/s).
        u_entrain_m_s: f64,
        /// Sliding speed (m/s).
        u_slide_m_s: f64,
        /// Moes M.
        moes_m: f64,
        /// Moes L.
        moes_l: f64,
        /// Grid nodes.
        nodes: usize,
    },
    /// A non-finite number appeared (overflow of viscosity, breakdown of the linear solver).
    #[error("non-finite value in {what} at iteration {iteration} (F = {force_n} N, R = {r_eq_m} m, u_e = {u_entrain_m_s} m/s)")]
    NonFinite {
        /// Where.
        what: &'static str,
        /// Newton iteration.
        iteration: usize,
        /// Force (N).
        force_n: f64,
        /// Radius (m).
        r_eq_m: f64,
        /// Entrainment speed (m/s).
        u_entrain_m_s: f64,
    },
    /// The transient state does not match the workspace grid.
    #[error("transient state has {state_nodes} nodes, workspace has {nodes}")]
    StateMismatch {
        /// Nodes in the state.
        state_nodes: usize,
        /// Nodes in the workspace.
        nodes: usize,
    },
    /// A conjugate-gradient solve of the dry contact (`solve`: "contact", or "compliance" for
    /// the eq. 9 derivative) stopped before its tolerance (iteration limit, or breakdown).
    #[error("dry {solve} solve not converged after {iterations} of {max_iterations} CG iterations (residual {residual:e}, tolerance {tolerance:e}) at F = {force_n} N, R = {r_eq_m} m, nodes = {nodes}")]
    DryNotConverged {
        /// Which solve.
        solve: &'static str,
        /// Iterations done.
        iterations: usize,
        /// Iteration limit.
        max_iterations: usize,
        /// Last relative residual (pressure change, or residual norm for "compliance"; NaN
        /// if none was measured).
        residual: f64,
        /// Its tolerance.
        tolerance: f64,
        /// Force (N).
        force_n: f64,
        /// Radius (m).
        r_eq_m: f64,
        /// Grid nodes.
        nodes: usize,
    },
    /// The preconditioner of the sensitivity solves (eq. 9 compliance, squeeze damping) could
    /// not be built at the converged solution.
    #[error("EHL sensitivity preconditioner: {source} (F = {force_n} N, R = {r_eq_m} m, u_e = {u_entrain_m_s} m/s)")]
    Preconditioner {
        /// What failed.
        source: PreconditionerError,
        /// Force (N).
        force_n: f64,
        /// Radius (m).
        r_eq_m: f64,
        /// Entrainment speed (m/s).
        u_entrain_m_s: f64,
    },
}

/// Why the banded preconditioner of the Newton system could not be built or corrected. Inside
/// Newton it ends the attempt (the drivers' fallbacks follow); in the sensitivities it is
/// returned as [`EhlError::Preconditioner`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum PreconditionerError {
    /// The band LU met a zero or non-finite pivot in this column (unknowns interleaved:
    /// column `2i` is `P_i`, `2i + 1` is `H_i`).
    #[error("band LU: zero or non-finite pivot in column {column}")]
    SingularPivot {
        /// Column of the band matrix.
        column: usize,
    },
    /// The Woodbury capacitance matrix (two dense rows plus changed Reynolds rows) is
    /// singular or not finite.
    #[error("singular Woodbury capacitance matrix of {rows} rows")]
    SingularCapacitance {
        /// Its order.
        rows: usize,
    },
    /// More nodes changed their active status than the low-rank update holds (the caller
    /// refactors instead).
    #[error("more than {limit} nodes changed active status since the factorisation")]
    TooManyChanges {
        /// The limit.
        limit: usize,
    },
}

pub(crate) fn check_pos(name: &'static str, v: f64) -> Result<(), EhlError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(EhlError::InvalidInput {
            name,
            value: v,
            range: "finite and > 0",
        })
    }
}

pub(crate) fn check_range(
    name: &'static str,
    v: f64,
    lo: f64,
    hi: f64,
    range: &'static str,
) -> Result<(), EhlError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(EhlError::InvalidInput {
            name,
            value: v,
            range,
        })
    }
}
