//! Remapping a transient state onto new grid scales (a transient step whose Hertz width left
//! the state's range, or a workspace with another domain: [`EhlWorkspace::adopt_state`]).

use super::error::EhlError;
use super::grid::interpolate_at;
use super::input::ContactInput;
use super::kernel::strip_log_integral;
use super::lubricant::Lubricant;
use super::problem::{Scales, H_FLOOR};
use super::state::TransientState;
use super::workspace::EhlWorkspace;
use std::f64::consts::PI;

impl EhlWorkspace {
    /// Map a transient state onto the grid of new reference scales (same settings): pressure
    /// and `rho h` are interpolated where the grids overlap; outside the old domain the old film
    /// is evaluated from eq. 15 (rigid gap + deflection of the old pressure, direct strip
    /// integrals) at ambient density; `Hc` follows from continuity of `h0`. Allocates only the
    /// new state.
    pub(super) fn regrid_state(
        &self,
        st: &TransientState,
        sc: Scales,
        lub: &Lubricant,
    ) -> TransientState {
        let n = self.grid.n;
        let so = st.sc;
        let (hs_o, hs_n) = (so.h_scale(), sc.h_scale());
        // the state's own dimensionless grid (the workspace's unless the state comes from a
        // workspace with another extent: `adopt_state`), old scale
        let no = st.p.len();
        let dxo = (st.x_out - st.x_in) / (no - 1) as f64;
        let xo = |i: usize| st.x_in + i as f64 * dxo;
        let (xo_first, xo_last) = (xo(0), xo(no - 1));
        let (x_lo, x_hi) = (xo_first * so.b, xo_last * so.b);
        let geo_o = so.r / st.r_now;
        let mut p = vec![0.0; n];
        let mut q = vec![0.0; n];
        for i in 0..n {
            let xm = self.grid.x[i] * sc.b;
            // node i in units of the old scale
            let xi_old = self.grid.x[i] * sc.b / so.b;
            if xm >= x_lo && xm <= x_hi {
                p[i] = interpolate_at(xo_first, xo_last, &st.p, xi_old) * so.ph / sc.ph;
                q[i] = interpolate_at(xo_first, xo_last, &st.q, xi_old) * hs_o / hs_n;
            } else {
                let xd = xm / so.b;
                let mut defl = 0.0;
                for (j, pj) in st.p.iter().enumerate() {
                    if *pj != 0.0 {
                        let k = (xd - xo(j)) / dxo;
                        defl += dxo * (strip_log_integral(k) + dxo.ln()) * pj;
                    }
                }
                let h_o = st.hc + geo_o * xd * xd / 2.0 - defl / PI;
                let (rho, _) = lub.density_ratio(0.0);
                q[i] = rho * h_o.max(H_FLOOR) * hs_o / hs_n;
            }
        }
        p[0] = 0.0;
        p[n - 1] = 0.0;
        let lnb = (sc.b / self.settings.x0_m).ln();
        let hc = -st.h0_m / hs_n - lnb * self.grid.dx * p.iter().sum::<f64>() / PI;
        TransientState {
            sc,
            x_in: self.settings.x_in_over_b,
            x_out: self.settings.x_out_over_b,
            p,
            hc,
            q,
            h0_m: st.h0_m,
            time_s: st.time_s,
            r_now: st.r_now,
        }
    }

    /// A transient state from a workspace with another domain extent (or node count) remapped
    /// onto this workspace's grid, at the Hertz scale of `c`: pressure and `rho h` interpolated
    /// in physical coordinates, the film outside the old domain from its rigid shape and the
    /// old pressure's deformation (as a regrid does). So a transient sequence can move to a
    /// grid that suits a much lighter or heavier load (a light load needs a longer inlet, in
    /// units of its half-width, for a flooded film) without losing its history.
    pub fn adopt_state(
        &mut self,
        st: &TransientState,
        c: &ContactInput,
        lub: &Lubricant,
    ) -> Result<TransientState, EhlError> {
        c.validate(true)?;
        if st.p.len() < 2 {
            return Err(self.state_mismatch(st));
        }
        Ok(self.regrid_state(st, Scales::of(c), lub))
    }
}
