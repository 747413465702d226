//! The dimensional solution from a converged iterate: film and pressure profiles, central
//! film, cavitation point, friction (eqs. 17-18), sensitivities, and the state for a transient
//! continuation.

use super::error::EhlError;
use super::friction::{friction_per_width, FilmEnd};
use super::grid::argmax;
use super::input::ContactInput;
use super::problem::Problem;
use super::solution::EhlSolution;
use super::state::TransientState;
use super::workspace::EhlWorkspace;
use std::f64::consts::PI;

/// Film thickness at `x = 0` (m) by linear interpolation between the nodes around the centre
/// node `ic`.
fn central_film(x_m: &[f64], h_m: &[f64], ic: usize, x_ic: f64) -> f64 {
    let n = x_m.len();
    let i0 = if x_ic > 0.0 && ic > 0 { ic - 1 } else { ic };
    let i1 = (i0 + 1).min(n - 1);
    let t = if i1 > i0 {
        (0.0 - x_m[i0]) / (x_m[i1] - x_m[i0])
    } else {
        0.0
    };
    h_m[i0] + t * (h_m[i1] - h_m[i0])
}

/// The "upper limit of the central film" of eq. 2: the largest film over `|x| <= b` (m),
/// at least `h_c_m`.
fn upper_central_film(x_m: &[f64], h_m: &[f64], b_m: f64, h_c_m: f64) -> f64 {
    x_m.iter()
        .zip(h_m.iter())
        .filter(|(x, _)| x.abs() <= b_m)
        .map(|(_, h)| *h)
        .fold(h_c_m, f64::max)
}

impl EhlWorkspace {
    /// Build the dimensional solution (+ sensitivities if `sens`) from the converged state.
    pub(super) fn finish(
        &mut self,
        c: &ContactInput,
        pr: &Problem,
        iterations: usize,
        sens: bool,
        time_s: f64,
    ) -> Result<EhlSolution, EhlError> {
        let sc = pr.sc;
        let hs = sc.h_scale();
        self.film(pr);
        self.props(pr);
        let lnb = (sc.b / self.settings.x0_m).ln();
        let psum_dx = self.grid.dx * self.it.p.iter().sum::<f64>();
        let h0_m = -hs * (self.it.hc + lnb * psum_dx / PI);
        let x_m: Vec<f64> = self.grid.x.iter().map(|x| x * sc.b).collect();
        let p_pa: Vec<f64> = self.it.p.iter().map(|p| p * sc.ph).collect();
        let h_m: Vec<f64> = self.it.h.iter().map(|h| h * hs).collect();
        let b_act = c.hertz_b_m();
        let ic = self.center_index();
        let h_c_m = central_film(&x_m, &h_m, ic, self.grid.x[ic]);
        let h_min_m = h_m.iter().cloned().fold(f64::INFINITY, f64::min);
        let h_c_upper_m = upper_central_film(&x_m, &h_m, b_act, h_c_m);
        let ipk = argmax(&p_pa);
        let p_max_pa = p_pa[ipk];
        let end = FilmEnd::locate(&p_pa, ipk);
        let dxm = self.grid.dx * sc.b;
        let friction_force_n =
            friction_per_width(pr, c.u_slide_m_s(), &p_pa, &h_m, dxm, hs, end) * c.face_width_m;
        let mu = friction_force_n.abs() / c.force_n;
        let (compliance, csq) = if sens {
            self.sensitivities(c, pr)?
        } else {
            (f64::NAN, f64::NAN)
        };
        let state = TransientState {
            sc,
            x_in: self.settings.x_in_over_b,
            x_out: self.settings.x_out_over_b,
            p: self.it.p.clone(),
            hc: self.it.hc,
            q: self.reynolds.q.clone(),
            h0_m,
            time_s,
            r_now: c.r_eq_m,
        };
        let g = c.groups(pr.lub);
        let resw = (psum_dx - pr.load).abs() / pr.load;
        let sol = EhlSolution {
            x_m,
            p_pa,
            h_m,
            h0_m,
            h_c_m,
            h_min_m,
            h_c_upper_m,
            p_max_pa,
            x_cav_m: end.x(&self.grid.x, self.grid.dx) * sc.b,
            friction_force_n,
            mu,
            compliance_m_per_n: compliance,
            squeeze_damping_n_s_per_m: csq,
            iterations,
            residual_p: self.last_eps.0,
            residual_w: resw,
            hertz_b_m: b_act,
            hertz_p_pa: c.hertz_p_pa(),
            moes_m: g.m,
            moes_l: g.l,
            state,
        };
        check_solution(&sol, c, pr, sens, iterations)?;
        Ok(sol)
    }
}

/// Every reported number finite and the film positive (with the sensitivities if computed;
/// no squeeze damping for a transient step).
fn check_solution(
    sol: &EhlSolution,
    c: &ContactInput,
    pr: &Problem,
    sens: bool,
    iterations: usize,
) -> Result<(), EhlError> {
    let (compliance, csq) = (sol.compliance_m_per_n, sol.squeeze_damping_n_s_per_m);
    let finite = sol.p_pa.iter().chain(sol.h_m.iter()).all(|v| v.is_finite())
        && sol.h0_m.is_finite()
        && sol.mu.is_finite()
        && sol.h_min_m.is_finite()
        && (!sens || (compliance.is_finite() && (pr.q_old.is_some() || csq.is_finite())));
    if !finite || sol.h_min_m <= 0.0 {
        return Err(EhlError::NonFinite {
            what: "solution (p, h, h0, mu, compliance or h_min <= 0)",
            iteration: iterations,
            force_n: c.force_n,
            r_eq_m: c.r_eq_m,
            u_entrain_m_s: c.u_entrain_m_s(),
        });
    }
    Ok(())
}
