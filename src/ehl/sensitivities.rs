//! Contact compliance `dh0/dF` (eq. 9) and quasi-static squeeze damping by exact
//! differentiation of the discrete equations at the converged solution.

use super::error::{EhlError, PreconditionerError};
use super::grid::argmax;
use super::input::ContactInput;
use super::problem::Problem;
use super::workspace::EhlWorkspace;
use std::f64::consts::PI;

/// GMRES tolerance and iteration limit of the two sensitivity solves.
const SENS_TOL: f64 = 1e-9;
const SENS_MAX_IT: usize = 400;

impl EhlWorkspace {
    /// Compliance dh0/dF and quasi-static squeeze damping from the converged Jacobian
    /// (for a transient step only the tangent compliance; damping NaN).
    pub(super) fn sensitivities(
        &mut self,
        c: &ContactInput,
        pr: &Problem,
    ) -> Result<(f64, f64), EhlError> {
        let sc = pr.sc;
        let hs = sc.h_scale();
        let nonfinite = |what| EhlError::NonFinite {
            what,
            iteration: 0,
            force_n: c.force_n,
            r_eq_m: c.r_eq_m,
            u_entrain_m_s: c.u_entrain_m_s(),
        };
        self.factor_converged_jacobian(pr)
            .map_err(|source| EhlError::Preconditioner {
                source,
                force_n: c.force_n,
                r_eq_m: c.r_eq_m,
                u_entrain_m_s: c.u_entrain_m_s(),
            })?;
        // (a) load sensitivity
        self.linear.rhs.fill(0.0);
        self.linear.rhs[1] = 0.5 * PI / sc.w;
        self.linear_solve(SENS_TOL, SENS_MAX_IT);
        let dhc_a = self.linear.hc_change(&self.grid);
        let dh0_dw = -hs * (dhc_a + (sc.b / self.settings.x0_m).ln() / (2.0 * sc.w));
        let compliance = dh0_dw / c.face_width_m;
        if pr.q_old.is_some() {
            // transient step: (a) is the tangent compliance at the fixed previous time level
            // (the Jacobian contains the backward-Euler term); no quasi-static damping
            if !compliance.is_finite() {
                return Err(nonfinite("sensitivities"));
            }
            return Ok((compliance, f64::NAN));
        }
        // (b) squeeze source: d(rho H)/dt = g dh0/dt, g = (dQ/dw)/(dh0/dw)
        self.fill_squeeze_rhs(sc.b / pr.u_e, dh0_dw);
        self.linear_solve(SENS_TOL, SENS_MAX_IT);
        let dhc_b = self.linear.hc_change(&self.grid);
        let dh0_ds = -hs * dhc_b;
        let dw_ds = -dh0_ds / dh0_dw;
        let csq = dw_ds * c.face_width_m;
        if !compliance.is_finite() || !csq.is_finite() {
            return Err(nonfinite("sensitivities"));
        }
        Ok((compliance, csq))
    }

    /// Jacobian rows at the converged iterate, its active set (held nodes: `p = 0`
    /// downstream of the peak) and a fresh factorisation, not kept for later solves.
    fn factor_converged_jacobian(&mut self, pr: &Problem) -> Result<(), PreconditionerError> {
        let n = self.grid.n;
        self.residual_jacobian(pr);
        let ipk = argmax(&self.it.p);
        for i in 0..n {
            self.active[i] = i > ipk && i < n - 1 && self.it.p[i] <= 0.0;
        }
        self.precond.valid = false;
        self.precond
            .build(self.grid.dx, &self.reynolds, &self.active)
    }

    /// Right-hand side of the squeeze solve from the load solve in `sol`: the source
    /// `coef g_i` with `g = (d(rho H)/dw)/(dh0/dw)` on the free Reynolds rows.
    fn fill_squeeze_rhs(&mut self, coef: f64, dh0_dw: f64) {
        let n = self.grid.n;
        let (r, lin) = (&self.reynolds, &mut self.linear);
        lin.rhs.fill(0.0);
        for i in 1..n - 1 {
            if !self.active[i] {
                let dq = r.q_p[i] * lin.sol[2 * i] + r.q_h[i] * lin.sol[2 * i + 1];
                lin.rhs[2 * i] = coef * (dq / dh0_dw);
            }
        }
    }
}
