//! Banded preconditioner of the Newton system (differential deflection, Hughes, Elcoat & Evans
//! 2000) with the two dense rows and changed Reynolds rows as low-rank corrections.
//!
//! Unknowns are interleaved (`2i`: `P_i`, `2i + 1`: `H_i`). Row `2i` is the Reynolds row of
//! node `i` (identity at the boundary and at nodes held by the cavitation active set); row
//! `2i + 1` is the film equation differenced twice in `i`, whose elastic coefficients decay
//! like `1/k^2` and are truncated to the band; row 1 (load balance eq. 16) and row `2n - 1`
//! (the elastic slope) are dense and enter through [`LowRank`].

use super::band::BandLu;
use super::error::PreconditionerError;
use super::kernel::{strip_log_integral, ElasticKernel};
use super::low_rank::{LowRank, WB_MAX};
use super::problem::Scales;
use super::reynolds::ReynoldsRows;
use std::f64::consts::PI;

/// The factorised preconditioner and the data it was built from.
#[derive(Debug)]
pub(super) struct Preconditioner {
    band: BandLu,
    pub(super) low_rank: LowRank,
    /// Second differences of the elastic kernel over `/pi`, `|i - j| = 0..=band half-width`
    /// (the pressure coefficients of the differenced film rows).
    deflection_band: Vec<f64>,
    /// Pressure coefficients `(K_{n-1-j} - K_j)/pi` of the dense slope row.
    slope_p: Vec<f64>,
    /// Reynolds rows the band matrix was built with (for the low-rank active-set updates).
    factored_jac_p: Vec<[f64; 4]>,
    factored_jac_h: Vec<[f64; 4]>,
    /// Active set the band matrix was built with.
    pub(super) factored_active: Vec<bool>,
    /// The factorisation may be reused (transient sequences only; steady solves invalidate it
    /// so that their results do not depend on the call history).
    pub(super) valid: bool,
    /// Grid scales it was built on.
    pub(super) scales: Option<Scales>,
    /// Refactor on every active-set change (set for transient retries).
    pub(super) strict: bool,
}

impl Preconditioner {
    /// Storage for `n` nodes, the kernel `kern` of grid spacing `dx` and a band of
    /// `half_band` nodes.
    pub(super) fn new(n: usize, half_band: usize, kern: &ElasticKernel) -> Self {
        let m = half_band.min(n - 1);
        let deflection_band: Vec<f64> = (0..=m)
            .map(|k| {
                let k = k as f64;
                (strip_log_integral(k + 1.0) - 2.0 * strip_log_integral(k)
                    + strip_log_integral(k - 1.0))
                    / PI
            })
            .collect();
        let kc = kern.coefficients();
        let slope_p: Vec<f64> = (0..n).map(|j| (kc[n - 1 - j] - kc[j]) / PI).collect();
        let kl = (2 * m + 1).max(4);
        let ku = (2 * m).max(3);
        Self {
            band: BandLu::new(2 * n, kl, ku),
            low_rank: LowRank::new(n),
            deflection_band,
            slope_p,
            factored_jac_p: vec![[0.0; 4]; n],
            factored_jac_h: vec![[0.0; 4]; n],
            factored_active: vec![false; n],
            valid: false,
            scales: None,
            strict: false,
        }
    }

    /// Does `active` differ from the factorisation's active set?
    pub(super) fn active_changed(&self, active: &[bool]) -> bool {
        active
            .iter()
            .zip(&self.factored_active)
            .any(|(a, b)| a != b)
    }

    /// Band matrix of the current Reynolds rows and active set, factorised, with the
    /// dense-row Woodbury data. Records rows and active set for [`Self::update`]; `valid` is
    /// the caller's.
    pub(super) fn build(
        &mut self,
        dx: f64,
        rows: &ReynoldsRows,
        active: &[bool],
    ) -> Result<(), PreconditionerError> {
        self.fill_band(dx, rows, active);
        self.band
            .factor()
            .map_err(|column| PreconditionerError::SingularPivot { column })?;
        self.factored_jac_p.copy_from_slice(&rows.jac_p);
        self.factored_jac_h.copy_from_slice(&rows.jac_h);
        self.factored_active.copy_from_slice(active);
        self.low_rank.reset(&self.band, &self.slope_p, dx)
    }

    fn fill_band(&mut self, dx: f64, rows: &ReynoldsRows, active: &[bool]) {
        let n = active.len();
        let m = self.deflection_band.len() - 1;
        let idx = 1.0 / dx;
        let (jp, jh) = (&rows.jac_p, &rows.jac_h);
        self.band.clear();
        for i in 0..n {
            let r = 2 * i;
            if i == 0 || i == n - 1 || active[i] {
                self.band.set(r, r, 1.0);
            } else {
                for k in 0..4 {
                    let j = i + k;
                    if j < 2 {
                        continue;
                    }
                    let j = j - 2;
                    if j >= n {
                        continue;
                    }
                    if jp[i][k] != 0.0 {
                        self.band.set(r, 2 * j, jp[i][k]);
                    }
                    if jh[i][k] != 0.0 {
                        self.band.set(r, 2 * j + 1, jh[i][k]);
                    }
                }
            }
            let r = 2 * i + 1;
            if i == 0 || i == n - 1 {
                self.band.set(r, r, 1.0);
            } else {
                self.band.set(r, r - 2, idx);
                self.band.set(r, r, -2.0 * idx);
                self.band.set(r, r + 2, idx);
                let lo = i.saturating_sub(m);
                let hi = (i + m).min(n - 1);
                for j in lo..=hi {
                    self.band.set(r, 2 * j, self.deflection_band[i.abs_diff(j)]);
                }
            }
        }
    }

    /// Low-rank correction of the factorisation for the nodes whose active status differs
    /// from the factorisation's (their rows become the current identity or Reynolds row).
    /// Err if more than [`WB_MAX`] nodes changed or the capacitance matrix is singular.
    pub(super) fn update(
        &mut self,
        dx: f64,
        rows: &ReynoldsRows,
        active: &[bool],
    ) -> Result<(), PreconditionerError> {
        let n = active.len();
        let mut nodes = [0usize; WB_MAX];
        let mut k = 0;
        for i in 1..n - 1 {
            if active[i] != self.factored_active[i] {
                if k == WB_MAX {
                    return Err(PreconditionerError::TooManyChanges { limit: WB_MAX });
                }
                nodes[k] = i;
                k += 1;
            }
        }
        let row = |active: bool, jp: &[f64; 4], jh: &[f64; 4]| {
            let mut r = [0.0; 8];
            if active {
                r[4] = 1.0;
            } else {
                for m in 0..4 {
                    r[2 * m] = jp[m];
                    r[2 * m + 1] = jh[m];
                }
            }
            r
        };
        let mut u = [[0.0; 8]; WB_MAX];
        for (uj, &i) in u.iter_mut().zip(&nodes[..k]) {
            let new = row(active[i], &rows.jac_p[i], &rows.jac_h[i]);
            let old = row(
                self.factored_active[i],
                &self.factored_jac_p[i],
                &self.factored_jac_h[i],
            );
            for m in 0..8 {
                // columns 2(i-2) + m (node 1 has no columns -2, -1)
                uj[m] = new[m] - old[m];
            }
        }
        self.low_rank
            .update(&self.band, &self.slope_p, dx, &nodes[..k], &u[..k])
    }

    /// `out = M^-1 r`.
    pub(super) fn apply(&self, dx: f64, r: &[f64], out: &mut [f64]) {
        self.low_rank.apply(&self.band, &self.slope_p, dx, r, out);
    }
}

#[cfg(test)]
mod tests {
    use super::super::grid::argmax;
    use super::super::problem::{Problem, Scales};
    use super::super::samples::pitch_contact;
    use super::super::{EhlWorkspace, Lubricant, SolverSettings};

    /// The low-rank active-set update of the factorised preconditioner applies the same
    /// operator as a fresh factorisation for the new active set (same Jacobian values).
    #[test]
    fn low_rank_update_matches_refactorisation() {
        let lub = Lubricant::m1(5e6);
        let s = SolverSettings {
            nodes: 256,
            ..Default::default()
        };
        let mut ws = EhlWorkspace::new(&s).unwrap();
        let c = pitch_contact(10135.0, 2400.0, 1.0);
        ws.solve_steady(&c, &lub).unwrap();
        let pr = Problem::new(&c, &lub, Scales::of(&c));
        ws.film(&pr);
        ws.props(&pr);
        ws.residual_jacobian(&pr);
        let ipk = argmax(&ws.it.p);
        ws.active_rule(ipk);
        let first = (0..ws.grid.n).find(|&i| ws.active[i]).unwrap();
        let nn = 2 * ws.grid.n;
        let dx = ws.grid.dx;
        let r: Vec<f64> = (0..nn).map(|i| (0.37 * i as f64).sin()).collect();
        let mut fresh = vec![0.0; nn];
        let mut updated = vec![0.0; nn];
        // release the first two held nodes, hold three free ones upstream of the front
        let flips = [first, first + 1, first - 3, first - 5, first - 6];
        for k in 1..=flips.len() {
            ws.active_rule(ipk);
            ws.precond.build(dx, &ws.reynolds, &ws.active).unwrap();
            for &i in &flips[..k] {
                ws.active[i] = !ws.active[i];
            }
            ws.precond.update(dx, &ws.reynolds, &ws.active).unwrap();
            assert_eq!(ws.precond.low_rank.k, k);
            ws.precond.apply(dx, &r, &mut updated);
            ws.precond.build(dx, &ws.reynolds, &ws.active).unwrap();
            ws.precond.apply(dx, &r, &mut fresh);
            let scale = fresh.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = fresh
                .iter()
                .zip(&updated)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                err <= 1e-9 * scale,
                "{k} flips: error {err:e}, scale {scale:e}"
            );
        }
    }
}
