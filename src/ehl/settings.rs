//! Numerical settings of the EHL solver (grid, domain, eq. 19 tolerances, preconditioner).

use super::error::{check_range, EhlError};
use super::input::ContactInput;
use super::lubricant::Lubricant;
use super::reference;

/// Discretisation of the Couette (wedge) term of eq. 14.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Upwind {
    /// First-order upwind (most robust, O(dx) error).
    First,
    /// Second-order upwind (`(3 Q_i - 4 Q_{i-1} + Q_{i-2})/(2 dx)`), Venner & Lubrecht.
    Second,
}

/// Numerical settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverSettings {
    /// Number of uniform grid nodes (>= 16). The speed targets assume ~1000.
    pub nodes: usize,
    /// Domain start in Hertz half-widths (e.g. -4.5). At light loads (Moes M < ~2) the inlet
    /// pressure build-up extends further; use [`SolverSettings::suggested_domain`].
    pub x_in_over_b: f64,
    /// Domain end in Hertz half-widths (e.g. 1.5).
    pub x_out_over_b: f64,
    /// Reference length `x0` (m) of the log kernel of eq. 15. Shifts `h0` by
    /// `(4w/(pi E')) ln x0` and so sets the contact compliance of eq. 9.
    pub x0_m: f64,
    /// Pressure criterion of eq. 19 (`sum|p - p~|/sum|p|`), 1e-5.
    pub tol_p: f64,
    /// Load criterion of eq. 19 (`|sum p dx - w|/w`), 1e-5.
    pub tol_w: f64,
    /// Maximum Newton iterations per attempt.
    pub max_iter: usize,
    /// Couette-term discretisation.
    pub upwind: Upwind,
    /// Half bandwidth (in nodes) of the differential-deflection preconditioner.
    pub precond_band: usize,
    /// Compute compliance `dh0/dF` (eq. 9) and squeeze damping (two extra linear solves).
    pub sensitivities: bool,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            nodes: 1024,
            x_in_over_b: -4.5,
            x_out_over_b: 1.5,
            x0_m: 2.0e-3,
            tol_p: 1e-5,
            tol_w: 1e-5,
            max_iter: 60,
            upwind: Upwind::Second,
            precond_band: 8,
            sensitivities: true,
        }
    }
}

impl SolverSettings {
    /// Domain `[x_in/b, x_out/b]` wide enough that the solution is fully flooded (independent
    /// of the inlet position) at the given operating point. With `l = sqrt(2 R h_c)/b`, `h_c`
    /// from the Moes fit (the inlet pressure build-up scales like `sqrt(2 R h)`):
    /// `x_in/b = -max(4.5, 24 l)` and `x_out/b = 1.5 sqrt(1 + l^2)`, both capped at 1000 in
    /// magnitude (the settings' valid range; only very light loads reach the caps).
    ///
    /// Why so wide: the film converges slowly with the inlet distance. Measured on the paper's
    /// gear at the pitch point (2400 rpm, N = 1025): with the former `max(4.5, 3 l)` the film
    /// was starved by 15 % at 155 N (h_c 5.26 um vs 6.18 um flooded), 4-5 % at 2.7-5 kN and
    /// 1 % at 15 kN; with `24 l` the change of `h0` when the inlet is moved twice as far is
    /// 1.2 % at 111 N, 0.7 % at 323 N, < 0.1 % from 941 N up. Because the domain moves with the
    /// load, `dh0/dF` along the family of solutions differs from the fixed-domain compliance
    /// by `(dh0/dx_in)(dx_in/dF)`: with `3 l` that was +16 % at 150 N (finite difference of
    /// `h0` over load / compliance = 1.165, accounted for by the measured `dh0/dx_in`), and a
    /// +2.5 % kink where `max(4.5, 3 l)` switched branch (~5 kN); with `24 l` the ratio is
    /// within 1 +- 0.006 from 101 N to 30 kN, and the rule is smooth in load (`24 l > 4.5`
    /// throughout, `x_out` has no kink). At heavy load (`l ~ 0.5-1`) the domain stays
    /// 12-25 `b`, so the pressure spike keeps ~40 nodes per `b` at N = 1025; at light load the
    /// contact is rigid (no spike) and `dx` of up to ~0.5 `b` is harmless.
    pub fn suggested_domain(c: &ContactInput, lub: &Lubricant) -> (f64, f64) {
        let g = c.groups(lub);
        let hc = reference::moes_central_film_m(&g, c.r_eq_m);
        let l = (2.0 * c.r_eq_m * hc).sqrt() / c.hertz_b_m();
        (
            -(4.5f64).max(24.0 * l).min(1000.0),
            (1.5 * (1.0 + l * l).sqrt()).min(1000.0),
        )
    }

    pub(crate) fn validate(&self) -> Result<(), EhlError> {
        if self.nodes < 16 || self.nodes > 1 << 20 {
            return Err(EhlError::InvalidInput {
                name: "nodes",
                value: self.nodes as f64,
                range: "[16, 2^20]",
            });
        }
        check_range(
            "x_in_over_b",
            self.x_in_over_b,
            -1e3,
            -1.05,
            "[-1000, -1.05]",
        )?;
        check_range("x_out_over_b", self.x_out_over_b, 1.05, 1e3, "[1.05, 1000]")?;
        check_range("x0_m", self.x0_m, 1e-9, 10.0, "[1e-9, 10] m")?;
        check_range("tol_p", self.tol_p, 1e-14, 0.1, "[1e-14, 0.1]")?;
        check_range("tol_w", self.tol_w, 1e-14, 0.1, "[1e-14, 0.1]")?;
        if self.max_iter == 0 {
            return Err(EhlError::InvalidInput {
                name: "max_iter",
                value: 0.0,
                range: ">= 1",
            });
        }
        if self.precond_band == 0 || self.precond_band > 64 {
            return Err(EhlError::InvalidInput {
                name: "precond_band",
                value: self.precond_band as f64,
                range: "[1, 64]",
            });
        }
        Ok(())
    }
}
