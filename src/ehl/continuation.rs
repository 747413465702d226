//! Starting points and fallbacks of a steady solve: Hertz/Moes initial guess, nested iteration
//! over coarser grids, load continuation.

use super::error::EhlError;
use super::grid::interpolate;
use super::input::ContactInput;
use super::problem::Problem;
use super::reference;
use super::workspace::EhlWorkspace;
use std::f64::consts::PI;

/// Newton iterations per level of the nested iteration (at most).
const CASCADE_MAX_ITER: usize = 40;
/// Load fractions of the continuation.
const CONTINUATION_FRACTIONS: [f64; 7] = [0.1, 0.25, 0.4, 0.55, 0.7, 0.85, 1.0];

impl EhlWorkspace {
    /// Solve from scratch by nested iteration: the problem is solved on a grid with half the
    /// nodes (recursively, down to ~100 nodes, starting from the Hertz pressure and the Moes
    /// film), then interpolated as initial guess. Why: the cavitation front of an active-set
    /// Newton method moves about one cell per iteration, and the outlet spike needs a close
    /// initial guess; on the coarse grids both are cheap, on the fine grid only a few Newton
    /// steps remain. If a coarse level fails (very heavy loads, whose thin film the coarse
    /// grids cannot resolve) the cascade is abandoned at once and this grid starts directly
    /// from Hertz/Moes; the last resort is load continuation.
    pub(super) fn solve_fresh(
        &mut self,
        c: &ContactInput,
        pr: &Problem,
    ) -> Result<usize, EhlError> {
        self.precond.valid = false;
        let mut it = 0;
        let mut ok = pr.q_old.is_none() && self.coarse.is_some() && self.cascade(c, pr, &mut it);
        if !ok {
            self.init_hertz(c, pr, 1.0);
            self.init_hc_moes(c, pr);
            ok = self.newton(pr, self.settings.max_iter, &mut it).is_ok();
        }
        if ok {
            return Ok(it);
        }
        let more = self.solve_continuation(c, pr)?;
        Ok(it + more)
    }

    /// Nested iteration without fallbacks: coarsest level from Hertz/Moes, then each finer
    /// level from the interpolated coarser solution. Returns false as soon as a level fails
    /// (e.g. a very heavy load whose film the coarse grids cannot resolve); the caller then
    /// starts directly on its own grid.
    fn cascade(&mut self, c: &ContactInput, pr: &Problem, it: &mut usize) -> bool {
        let from_coarse = match self.coarse.as_mut() {
            Some(cw) => {
                if !cw.cascade(c, pr, it) {
                    return false;
                }
                interpolate(&cw.grid.x, &cw.it.p, &self.grid.x, &mut self.it.p);
                self.it.hc = cw.it.hc;
                true
            }
            None => false,
        };
        if !from_coarse {
            self.init_hertz(c, pr, 1.0);
            self.init_hc_moes(c, pr);
        }
        self.newton(pr, self.settings.max_iter.min(CASCADE_MAX_ITER), it)
            .is_ok()
    }

    /// Continuation in load: 10%, 25%, ..., 100% of the target load, each warm started.
    pub(super) fn solve_continuation(
        &mut self,
        c: &ContactInput,
        pr: &Problem,
    ) -> Result<usize, EhlError> {
        let fr = CONTINUATION_FRACTIONS;
        let mut it = 0;
        let mut sub = Problem {
            q_old: pr.q_old,
            ..*pr
        };
        self.init_hertz(c, pr, fr[0]);
        let mut cc = *c;
        cc.force_n = c.force_n * fr[0];
        self.init_hc_moes(&cc, pr);
        for &f in fr.iter() {
            sub.load = pr.load * f;
            if let Err((residual_p, residual_w)) =
                self.newton(&sub, 2 * self.settings.max_iter, &mut it)
            {
                let g = c.groups(pr.lub);
                return Err(EhlError::NotConverged {
                    iterations: it,
                    residual_p,
                    residual_w,
                    force_n: c.force_n,
                    r_eq_m: c.r_eq_m,
                    u_entrain_m_s: c.u_entrain_m_s(),
                    u_slide_m_s: c.u_slide_m_s(),
                    moes_m: g.m,
                    moes_l: g.l,
                    nodes: self.grid.n,
                });
            }
        }
        Ok(it)
    }

    /// Hertz pressure of `frac` of the load as initial guess. On a grid too coarse for the
    /// Hertz zone (very light loads on a widely extended domain: half-width below two node
    /// spacings) the same load is spread over two spacings, so that nodes carry it.
    pub(super) fn init_hertz(&mut self, c: &ContactInput, pr: &Problem, frac: f64) {
        let wr = frac * c.w_n_per_m() / pr.sc.w;
        let a = (wr / pr.geo).sqrt().max(2.0 * self.grid.dx); // b/b_r, b^2 ~ w R
        let pm = wr / a;
        let p = &mut self.it.p;
        for (p, &x) in p.iter_mut().zip(self.grid.x.iter()) {
            let t = x / a;
            *p = if t.abs() < 1.0 {
                pm * (1.0 - t * t).sqrt()
            } else {
                0.0
            };
        }
        p[0] = 0.0;
        p[self.grid.n - 1] = 0.0;
    }

    /// Choose Hc so that the central film equals the Moes estimate for the current pressure
    /// (and the whole film stays positive).
    pub(super) fn init_hc_moes(&mut self, c: &ContactInput, pr: &Problem) {
        let g = c.groups(pr.lub);
        let hm = reference::moes_central_film_m(&g, c.r_eq_m) / pr.sc.h_scale();
        let ic = self.center_index();
        let (grid, it) = (&mut self.grid, &mut self.it);
        grid.kern.convolve(&it.p, &mut it.deflection);
        let xc = grid.x[ic];
        it.hc = hm + it.deflection[ic] / PI - pr.geo * xc * xc / 2.0;
        let mut hmin = f64::INFINITY;
        for i in 0..grid.n {
            let h = it.hc + pr.geo * grid.x[i] * grid.x[i] / 2.0 - it.deflection[i] / PI;
            hmin = hmin.min(h);
        }
        if hmin < 0.5 * hm {
            it.hc += 0.5 * hm - hmin;
        }
    }
}
