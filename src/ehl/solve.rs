//! The public solve entry points of [`EhlWorkspace`]: steady (fresh, warm, on a transient
//! state's grid), one transient step, and the dry contact.

use super::dry::DrySolution;
use super::error::EhlError;
use super::input::ContactInput;
use super::lubricant::Lubricant;
use super::problem::{Problem, Scales};
use super::solution::EhlSolution;
use super::state::TransientState;
use super::workspace::EhlWorkspace;

/// A transient step regrids when (current Hertz b)/(state's grid b) leaves this range.
const REGRID_LO: f64 = 0.6;
const REGRID_HI: f64 = 1.3;

impl EhlWorkspace {
    /// Steady solution of eqs. 14-16 with Reynolds cavitation, converged to eq. 19.
    pub fn solve_steady(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
    ) -> Result<EhlSolution, EhlError> {
        self.check_inputs(c, lub, None)?;
        let sc = Scales::of(c);
        let pr = Problem::new(c, lub, sc);
        let iters = self.solve_fresh(c, &pr)?;
        self.finish(c, &pr, iters, self.settings.sensitivities, 0.0)
    }

    /// Steady solve warm-started from a previous solution's state (same grid). Useful when
    /// sweeping a map: neighbouring operating points converge in a few Newton steps.
    pub fn solve_steady_from(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
        start: &TransientState,
    ) -> Result<EhlSolution, EhlError> {
        self.check_inputs(c, lub, Some(start))?;
        let sc = Scales::of(c);
        let pr = Problem::new(c, lub, sc);
        // rescale the start pressure to the new reference (same X grid in units of b)
        let fac = start.sc.ph / sc.ph;
        for (p, ps) in self.it.p.iter_mut().zip(start.p.iter()) {
            *p = ps * fac;
        }
        let mut it = 0;
        self.init_hc_moes(c, &pr);
        match self.newton(&pr, self.settings.max_iter, &mut it) {
            Ok(_) => self.finish(c, &pr, it, self.settings.sensitivities, 0.0),
            Err(_) => {
                let more = self.solve_fresh(c, &pr)?;
                self.finish(c, &pr, it + more, self.settings.sensitivities, 0.0)
            }
        }
    }

    /// Steady solve on the grid of a transient state (its reference half-width and pressure)
    /// warm started from it: the steady limit of [`EhlWorkspace::solve_transient`] on exactly
    /// the same discretisation, e.g. to compare a transient run with its steady state or for a
    /// quasi-static step in a coupled simulation. Sensitivities follow the settings.
    pub fn solve_steady_on_state_grid(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
        state: &TransientState,
    ) -> Result<EhlSolution, EhlError> {
        self.check_inputs(c, lub, Some(state))?;
        self.check_fits(c, state)?;
        let pr = Problem::new(c, lub, state.sc);
        self.it.p.copy_from_slice(&state.p);
        self.it.hc = state.hc;
        let mut it = 0;
        if self.newton(&pr, self.settings.max_iter, &mut it).is_err() {
            it += self.solve_continuation(c, &pr)?;
        }
        self.finish(c, &pr, it, self.settings.sensitivities, state.time_s)
    }

    /// One backward-Euler step of the transient eq. 14 over `dt_s` from `prev` (warm started
    /// from `prev`), for the new operating point `c` (load, radius, speeds may all change).
    /// Returns the solution at the new time level and the state to pass to the next step.
    /// With `settings.sensitivities` the solution's `compliance_m_per_n` is the transient
    /// tangent compliance `dh0/dF` at the fixed previous time level (exact derivative of the
    /// discrete backward-Euler step, one extra linear solve; stiffer than the steady compliance
    /// because the squeeze film resists the approach); the quasi-static squeeze damping is not
    /// defined for a step (NaN). Time discretisation: backward Euler (first order,
    /// unconditionally stable).
    pub fn solve_transient(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
        prev: &TransientState,
        dt_s: f64,
    ) -> Result<(EhlSolution, TransientState), EhlError> {
        self.check_inputs(c, lub, Some(prev))?;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(EhlError::InvalidInput {
                name: "dt_s",
                value: dt_s,
                range: "finite and > 0",
            });
        }
        // Regrid when the Hertz half-width has drifted far from the state's grid scale (the
        // contact would leave the domain, or be resolved by too few nodes).
        let ba = c.hertz_b_m() / prev.sc.b;
        let regridded;
        let prev = if !(REGRID_LO..=REGRID_HI).contains(&ba) {
            regridded = self.regrid_state(prev, Scales::of(c), lub);
            &regridded
        } else {
            prev
        };
        let sc = prev.sc;
        self.check_fits(c, prev)?;
        let mut pr = Problem::new(c, lub, sc);
        pr.beta = sc.b / (pr.u_e * dt_s);
        pr.q_old = Some(&prev.q);
        let it = self.transient_newton(c, &pr, prev)?;
        let sol = self.finish(c, &pr, it, self.settings.sensitivities, prev.time_s + dt_s)?;
        let st = sol.transient_state();
        Ok((sol, st))
    }

    /// Newton for a transient step from `prev`: with the previous step's preconditioner (on
    /// the same grid scale), then retried with fresh, strict preconditioners, then from the
    /// steady-type start with load continuation. Returns the Newton iterations.
    fn transient_newton(
        &mut self,
        c: &ContactInput,
        pr: &Problem,
        prev: &TransientState,
    ) -> Result<usize, EhlError> {
        self.it.p.copy_from_slice(&prev.p);
        self.it.hc = prev.hc;
        // the previous step's preconditioner is reused only on the same grid scale
        if self.precond.scales != Some(pr.sc) {
            self.precond.valid = false;
        }
        self.precond.scales = Some(pr.sc);
        let mut it = 0;
        let mut conv = self.newton(pr, self.settings.max_iter, &mut it);
        if conv.is_err() {
            // retry from the previous level with fresh preconditioners
            self.precond.valid = false;
            self.it.p.copy_from_slice(&prev.p);
            self.it.hc = prev.hc;
            self.precond.strict = true;
            conv = self.newton(pr, self.settings.max_iter, &mut it);
            self.precond.strict = false;
        }
        if conv.is_err() {
            // restart from the steady-type initial guess with load continuation
            it += self.solve_continuation(c, pr)?;
        }
        Ok(it)
    }

    /// Dry contact solve on the workspace's dry grid (see [`DrySolution`] and the module
    /// documentation of `ehl::dry`).
    pub fn solve_dry(&mut self, c: &ContactInput) -> Result<DrySolution, EhlError> {
        c.validate(false)?;
        let tol = self.settings.tol_p.min(1e-8);
        let x0 = self.settings.x0_m;
        self.dry_grid().solve_contact(c, tol, x0)
    }

    /// Valid inputs and, if given, a state from a workspace with this grid.
    fn check_inputs(
        &self,
        c: &ContactInput,
        lub: &Lubricant,
        state: Option<&TransientState>,
    ) -> Result<(), EhlError> {
        c.validate(true)?;
        lub.validate()?;
        match state {
            Some(st)
                if st.p.len() != self.grid.n
                    || st.x_in != self.settings.x_in_over_b
                    || st.x_out != self.settings.x_out_over_b =>
            {
                Err(self.state_mismatch(st))
            }
            _ => Ok(()),
        }
    }

    /// The contact of `c` must fit the state's grid.
    fn check_fits(&self, c: &ContactInput, st: &TransientState) -> Result<(), EhlError> {
        let ba = c.hertz_b_m() / st.sc.b;
        if ba > 0.9 * self.settings.x_out_over_b.min(-self.settings.x_in_over_b) {
            return Err(EhlError::InvalidInput {
                name: "hertz_b / state reference b (load grew beyond the state's grid; start a new state from a steady solve)",
                value: ba,
                range: "< 0.9 min(|x_in/b|, x_out/b)",
            });
        }
        Ok(())
    }
}
