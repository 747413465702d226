//! Newton iteration on the coupled Reynolds / film / load equations (eqs. 14-16) with the
//! cavitation active set, converged to eq. 19.
//!
//! Newton unknowns are `(P_i, H_i)` interleaved; the elastic rows are replaced by their second
//! difference in `i` (near-banded, Hughes et al. 2000) plus one slope row, and `Hc` is
//! eliminated through the film equation at node 0.

use super::grid::argmax;
use super::problem::{Eq19, Problem};
use super::workspace::EhlWorkspace;

/// Relative (preconditioned) tolerance of the inner GMRES solves of Newton steps.
const LIN_TOL: f64 = 1e-4;
/// Steady forcing: the inner tolerance is `STEADY_FORCING eps_p` (at most [`LIN_TOL`]).
const STEADY_FORCING: f64 = 1e-2;
/// Transient steps: inner tolerance
/// `min(TRANSIENT_LIN_TOL, max(TRANSIENT_FORCING eps_p, TRANSIENT_TARGET_FORCING tol_p/eps_p))`
/// with `eps_p` the last relative pressure update: a forcing term proportional to the Newton
/// step while the update is large (keeps the local convergence superlinear; steady solves
/// use `1e-2 eps_p`, at most `LIN_TOL`), loosened near convergence, where the step only has
/// to be accurate relative to the eq. 19 tolerance (an update of `eps_p` solved to relative
/// `eta` leaves an error `eta eps_p`, and `eta >= 0.03 tol_p/eps_p` is what that needs;
/// the former `0.3 eps_p` solved the last, ~1e-5 steps to 1e-5..1e-6 for nothing). Why
/// looser than steady: the warm-started step's Newton iteration is limited by the pressure
/// spike and the cavitation front (contraction ~0.2-0.8 per step even with exact linear
/// solves), so solving each linearisation to 1e-7 bought nothing. The error this leaves in
/// the final iterate is the relative linear residual times the last update, below
/// `TRANSIENT_LIN_TOL * tol_p` = 1e-8 relative: far inside eq. 19's 1e-5.
/// (The loose tolerance relies on the exact-active-set preconditioner of
/// [`super::low_rank::LowRank`]: with a preconditioner lagging the active set, its residual
/// does not measure the error.)
/// Measured at the pitch point (dt = 1e-5 s, N = 1024), Newton / GMRES iterations over 30
/// steps of a sinusoidal load history (0.7 rad per step), 1 % amplitude: 115 / 1161 with the
/// former `1e-2 eps_p` (at most 1e-4), 101 / 770 with `0.3 eps_p` and the lagged
/// preconditioner, 108 / 830 with this and the low-rank updates (in 70 % of the time);
/// 5 % amplitude 274 / 2090 -> 243 / 2081. The bench step: 5 / 36 -> 5 / 27. (The count of a
/// single step is chaotic in round-off.)
const TRANSIENT_FORCING: f64 = 0.3;
const TRANSIENT_TARGET_FORCING: f64 = 0.03;
const TRANSIENT_LIN_TOL: f64 = 1e-3;
/// In transient steps the factorisation is also kept while the last linear solve needed at
/// most this many GMRES iterations (the other rows keep the Jacobian values of the
/// factorisation; a factorisation costs about five GMRES iterations). Over the histories of
/// [`TRANSIENT_FORCING`] 13 did better than 10, 16 or 25 (which let GMRES grow to 30-40 %
/// more iterations).
const PREC_SLOW_GMRES: usize = 13;
/// The same for steady solves and transient retries (which refactor on every active-set
/// change anyway).
const PREC_SLOW_GMRES_STRICT: usize = 25;
/// GMRES iteration limits of a Newton step's solve and of its retry after a refactorisation.
const GMRES_MAX_IT: usize = 200;
const GMRES_RETRY_MAX_IT: usize = 400;

/// How the preconditioner is kept across the iterations of one Newton attempt.
#[derive(Clone, Copy)]
struct PrecondPolicy {
    /// Keep the factorisation across active-set changes by low-rank updates (transient first
    /// attempts); otherwise refactor on every change (robust at light load).
    lag: bool,
    /// Refactor when the last linear solve took more GMRES iterations than this.
    slow: usize,
}

impl EhlWorkspace {
    /// Newton iterations from the current (p, hc). Ok(eq. 19 criteria) on convergence,
    /// Err(last criteria) otherwise.
    ///
    /// Globalisation: the step is only cut so that the film stays positive (at most 3/4 of
    /// the way to h = 0 at any node); there is no line search. Robustness comes from the
    /// starting points (warm starts, nested grids, load continuation) and the drivers'
    /// retries.
    pub(super) fn newton(
        &mut self,
        pr: &Problem,
        max_iter: usize,
        iters: &mut usize,
    ) -> Result<Eq19, Eq19> {
        let mut last = (f64::NAN, f64::NAN);
        let mut last_lin = 0usize;
        let policy = self.precond_policy(pr);
        for _ in 0..max_iter {
            *iters += 1;
            self.linearise(pr);
            if !self.linear.rhs.iter().all(|v| v.is_finite()) {
                return Err(last);
            }
            let Ok(refactored) = self.refresh_precond(policy, last_lin) else {
                return Err(last);
            };
            let lin_tol = self.linear_tolerance(pr, last.0);
            let Ok(li) = self.solve_step(lin_tol, refactored) else {
                return Err(last);
            };
            last_lin = li;
            self.last_linear_iterations += li;
            if !self.linear.sol.iter().all(|v| v.is_finite()) {
                return Err(last);
            }
            let alpha = self.step_length();
            last = self.take_step(pr, alpha);
            let (eps_p, eps_w) = last;
            if !eps_p.is_finite() || !self.it.hc.is_finite() {
                return Err(last);
            }
            if alpha == 1.0 && eps_p <= self.settings.tol_p && eps_w <= self.settings.tol_w {
                self.film(pr);
                self.last_eps = last;
                return Ok(last);
            }
        }
        Err(last)
    }

    /// The preconditioner policy of an attempt: transient steps (first attempt) keep the
    /// factorisation across active-set changes (low-rank updates); steady solves and retries
    /// refactor on every active-set change. Steady problems never reuse a preconditioner, so
    /// that their results are independent of the call history.
    fn precond_policy(&mut self, pr: &Problem) -> PrecondPolicy {
        let lag = pr.q_old.is_some() && !self.precond.strict;
        if pr.q_old.is_none() {
            self.precond.valid = false;
            self.precond.scales = None;
        }
        PrecondPolicy {
            lag,
            slow: if lag {
                PREC_SLOW_GMRES
            } else {
                PREC_SLOW_GMRES_STRICT
            },
        }
    }

    /// Film, Reynolds rows, active set and right-hand side at the current iterate.
    fn linearise(&mut self, pr: &Problem) {
        self.film(pr);
        self.props(pr);
        self.residual_jacobian(pr);
        let ipk = argmax(&self.it.p);
        self.active_rule(ipk);
        self.fill_rhs(pr);
    }

    /// The banded preconditioner is refactored only when needed (first iteration, slow GMRES,
    /// or, without the lag, a changed active set): GMRES always applies the exact Jacobian, so
    /// lagged Jacobian values only cost a few extra Krylov iterations. With the lag a changed
    /// active set is a low-rank update of the factorisation. Ok(refactored).
    fn refresh_precond(&mut self, policy: PrecondPolicy, last_lin: usize) -> Result<bool, ()> {
        let changed = self.precond.active_changed(&self.active);
        let mut refactor =
            !self.precond.valid || last_lin > policy.slow || (changed && !policy.lag);
        if !refactor
            && policy.lag
            && self
                .precond
                .update(self.grid.dx, &self.reynolds, &self.active)
                .is_err()
        {
            refactor = true;
        }
        if refactor {
            self.precond
                .build(self.grid.dx, &self.reynolds, &self.active)
                .map_err(|_| ())?;
            self.precond.valid = true;
        }
        Ok(refactor)
    }

    /// Inexact Newton: the linear tolerance tightens with the last pressure update `eps_p` so
    /// the final iterate satisfies the discrete equations well beyond eq. 19's 1e-5.
    fn linear_tolerance(&self, pr: &Problem, eps_p: f64) -> f64 {
        let (fc, cap) = if pr.q_old.is_some() {
            (TRANSIENT_FORCING, TRANSIENT_LIN_TOL)
        } else {
            (STEADY_FORCING, LIN_TOL)
        };
        let lin_tol = if pr.q_old.is_some() {
            (fc * eps_p).max(TRANSIENT_TARGET_FORCING * self.settings.tol_p / eps_p)
        } else {
            fc * eps_p
        };
        let lin_tol = lin_tol.clamp(1e-8, cap);
        if lin_tol.is_finite() {
            lin_tol
        } else {
            cap
        }
    }

    /// GMRES on the Newton system; if it misses `lin_tol` with a kept (not just refactored)
    /// preconditioner, refactor and solve again. Ok(GMRES iterations).
    fn solve_step(&mut self, lin_tol: f64, refactored: bool) -> Result<usize, ()> {
        let (mut li, rel) = self.linear_solve(lin_tol, GMRES_MAX_IT);
        if rel > lin_tol && !refactored {
            self.precond
                .build(self.grid.dx, &self.reynolds, &self.active)
                .map_err(|_| ())?;
            let (l2, _) = self.linear_solve(lin_tol, GMRES_RETRY_MAX_IT);
            li += l2;
        }
        Ok(li)
    }

    /// Solve J sol = rhs by preconditioned GMRES.
    pub(super) fn linear_solve(&mut self, rtol: f64, max_it: usize) -> (usize, f64) {
        let Self {
            grid,
            reynolds,
            active,
            precond,
            linear,
            ..
        } = self;
        linear.solve(grid, reynolds, active, precond, rtol, max_it)
    }

    /// Step length keeping the film positive: at most 3/4 of the way to `H = 0` at any node.
    fn step_length(&self) -> f64 {
        let mut alpha: f64 = 1.0;
        for i in 0..self.grid.n {
            let dh = self.linear.sol[2 * i + 1];
            let h = self.it.h[i];
            if dh < 0.0 && h > 0.0 {
                alpha = alpha.min(0.75 * h / (-dh));
            }
        }
        alpha
    }

    /// Move `(P, Hc)` by `alpha` times the Newton step (pressures clamped at 0) and measure
    /// the eq. 19 criteria of the update.
    fn take_step(&mut self, pr: &Problem, alpha: f64) -> Eq19 {
        let n = self.grid.n;
        let dhc = self.linear.hc_change(&self.grid);
        let it = &mut self.it;
        it.p_old.copy_from_slice(&it.p);
        let sol = &self.linear.sol;
        for i in 0..n {
            it.p[i] = (it.p_old[i] + alpha * sol[2 * i]).max(0.0);
        }
        it.p[0] = 0.0;
        it.p[n - 1] = 0.0;
        it.hc += alpha * dhc;
        let mut dsum = 0.0;
        let mut psum = 0.0;
        for i in 0..n {
            dsum += (it.p[i] - it.p_old[i]).abs();
            psum += it.p[i].abs();
        }
        let eps_p = if psum > 0.0 {
            dsum / psum
        } else {
            f64::INFINITY
        };
        let eps_w = (self.grid.dx * it.p.iter().sum::<f64>() - pr.load).abs() / pr.load;
        (eps_p, eps_w)
    }

    /// Newton right-hand side `-F` for the current active set.
    pub(super) fn fill_rhs(&mut self, pr: &Problem) {
        let n = self.grid.n;
        let p = &self.it.p;
        let rhs = &mut self.linear.rhs;
        let loadres = self.grid.dx * p.iter().sum::<f64>() - pr.load;
        for i in 0..n {
            rhs[2 * i] = if i == 0 || i == n - 1 || self.active[i] {
                -p[i]
            } else {
                -self.reynolds.res[i]
            };
            rhs[2 * i + 1] = 0.0;
        }
        rhs[1] = -loadres;
        rhs[2 * n - 1] = 0.0;
    }

    /// Reynolds cavitation (p = 0 and dp/dx = 0 at the film rupture point) as a primal-dual
    /// active set (complementarity p >= 0, R <= 0, p R = 0) downstream of the pressure peak
    /// `ipk`: a node is held at p = 0 when p = 0 and its Reynolds residual is non-positive
    /// (the film would otherwise need a negative pressure); Newton steps that drive pressures
    /// negative are clamped, which moves the rupture point upstream; a positive residual at a
    /// held node releases it. The front moves about one cell per iteration, which is why
    /// [`EhlWorkspace`] uses nested iteration from coarse grids.
    pub(super) fn active_rule(&mut self, ipk: usize) {
        let n = self.grid.n;
        for i in 0..n {
            self.active[i] =
                i > ipk && i < n - 1 && self.it.p[i] <= 0.0 && self.reynolds.res[i] <= 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::problem::{Problem, Scales};
    use super::super::samples::pitch_contact;
    use super::super::{EhlWorkspace, Lubricant, SolverSettings};

    /// The Newton step must satisfy F(z + t dz) - F(z) = -t F(z) + O(t^2) for all rows.
    #[test]
    fn newton_step_is_consistent_directional_derivative() {
        for lub in [
            Lubricant::m1_newtonian_barus_incompressible(),
            Lubricant::m1(5e6),
        ] {
            for slide in [1.0, 1.3] {
                directional_check(&lub, slide);
            }
        }
    }

    fn directional_check(lub: &Lubricant, slide: f64) {
        let lub = *lub;
        let s = SolverSettings {
            nodes: 256,
            ..Default::default()
        };
        let mut ws = EhlWorkspace::new(&s).unwrap();
        let c = pitch_contact(4054.0, 1000.0, slide);
        let pr = Problem::new(&c, &lub, Scales::of(&c));
        ws.init_hertz(&c, &pr, 1.0);
        ws.init_hc_moes(&c, &pr);
        let n = ws.grid.n;
        // smooth positive pressure everywhere inside so no clamping occurs
        for i in 1..n - 1 {
            ws.it.p[i] += 0.05;
        }
        ws.film(&pr);
        ws.props(&pr);
        ws.residual_jacobian(&pr);
        ws.active.fill(false);
        ws.fill_rhs(&pr);
        ws.precond
            .build(ws.grid.dx, &ws.reynolds, &ws.active)
            .unwrap();
        let f0: Vec<f64> = ws.linear.rhs.iter().map(|v| -v).collect();
        let (_it, rel) = ws.linear_solve(1e-12, 2000);
        assert!(rel < 1e-10, "GMRES did not converge: {rel}");
        let dhc = ws.linear.hc_change(&ws.grid);
        let p0 = ws.it.p.clone();
        let hc0 = ws.it.hc;
        let h0v = ws.it.h.clone();
        let t = 1e-6;
        for i in 0..n {
            ws.it.p[i] = p0[i] + t * ws.linear.sol[2 * i];
        }
        ws.it.hc = hc0 + t * dhc;
        ws.film(&pr);
        // film change vs dH from the linear solution
        let mut maxdh: f64 = 0.0;
        let mut maxh: f64 = 0.0;
        for i in 0..n {
            let dh_fd = (ws.it.h[i] - h0v[i]) / t;
            maxdh = maxdh.max((dh_fd - ws.linear.sol[2 * i + 1]).abs());
            maxh = maxh.max(ws.linear.sol[2 * i + 1].abs());
        }
        ws.props(&pr);
        ws.residual_jacobian(&pr);
        ws.fill_rhs(&pr);
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in 0..n {
            let f1 = -ws.linear.rhs[2 * i];
            let dd = (f1 - f0[2 * i]) / t;
            worst = worst.max((dd + f0[2 * i]).abs());
            scale = scale.max(f0[2 * i].abs());
        }
        assert!(maxdh <= 1e-4 * maxh.max(1e-6));
        assert!(worst <= 1e-4 * scale);
    }
}
