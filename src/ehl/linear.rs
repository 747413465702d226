//! The linear Newton system: the exact Jacobian applied matrix-free (DC-FFT for the elastic
//! part) inside left-preconditioned GMRES.

use super::gmres::Gmres;
use super::grid::Grid;
use super::precond::Preconditioner;
use super::reynolds::ReynoldsRows;
use std::f64::consts::PI;

/// GMRES restart length.
const RESTART: usize = 40;

/// Right-hand side, solution and Krylov storage of `J sol = rhs` (interleaved unknowns: `2i`
/// is `P_i`, `2i + 1` is `H_i`; row 1 is the load balance, `sol[1]` the change of `H_0`).
#[derive(Debug)]
pub(super) struct NewtonSystem {
    pub(super) rhs: Vec<f64>,
    pub(super) sol: Vec<f64>,
    /// Scratch of the Jacobian product: the pressure part of the Krylov vector ...
    krylov_p: Vec<f64>,
    /// ... and its deflection `K P`.
    krylov_deflection: Vec<f64>,
    gmres: Gmres,
}

impl NewtonSystem {
    pub(super) fn new(n: usize) -> Self {
        Self {
            rhs: vec![0.0; 2 * n],
            sol: vec![0.0; 2 * n],
            krylov_p: vec![0.0; n],
            krylov_deflection: vec![0.0; n],
            gmres: Gmres::new(2 * n, RESTART),
        }
    }

    /// Solve `J sol = rhs` by preconditioned GMRES: Reynolds rows from `rows` (identity at
    /// the boundary and at `active` nodes), the film equation differenced twice, the load
    /// balance and the slope row. Returns (iterations, relative preconditioned residual).
    pub(super) fn solve(
        &mut self,
        grid: &mut Grid,
        rows: &ReynoldsRows,
        active: &[bool],
        precond: &Preconditioner,
        rtol: f64,
        max_it: usize,
    ) -> (usize, f64) {
        let n = grid.n;
        let dx = grid.dx;
        let kern = &mut grid.kern;
        let (jp, jh) = (&rows.jac_p, &rows.jac_h);
        let Self {
            rhs,
            sol,
            krylov_p: tp,
            krylov_deflection: ty,
            gmres,
        } = self;
        let matvec = |v: &[f64], out: &mut [f64]| {
            for j in 0..n {
                tp[j] = v[2 * j];
            }
            kern.convolve(tp, ty);
            for i in 0..n {
                let r = 2 * i;
                if i == 0 || i == n - 1 || active[i] {
                    out[r] = v[r];
                } else if i >= 2 {
                    // columns (P, H) of nodes i-2 ..= i+1, without per-entry bounds tests
                    let w = &v[r - 4..r + 4];
                    let (a, b) = (&jp[i], &jh[i]);
                    let mut s = 0.0;
                    for k in 0..4 {
                        s += a[k] * w[2 * k] + b[k] * w[2 * k + 1];
                    }
                    out[r] = s;
                } else {
                    let mut s = 0.0;
                    for k in 1..4 {
                        let j = i + k - 2;
                        s += jp[i][k] * v[2 * j] + jh[i][k] * v[2 * j + 1];
                    }
                    out[r] = s;
                }
            }
            let idx = 1.0 / dx;
            for i in 1..n - 1 {
                out[2 * i + 1] = (v[2 * i - 1] - 2.0 * v[2 * i + 1] + v[2 * i + 3]) * idx
                    + (ty[i - 1] - 2.0 * ty[i] + ty[i + 1]) * idx / PI;
            }
            out[1] = dx * tp.iter().sum::<f64>();
            out[2 * n - 1] = v[2 * n - 1] - v[1] + (ty[n - 1] - ty[0]) / PI;
        };
        let prec = |r: &[f64], out: &mut [f64]| precond.apply(dx, r, out);
        gmres.solve(rhs, sol, rtol, max_it, matvec, prec)
    }

    /// Change of the rigid shift `Hc` in the solution: the film equation at node 0,
    /// `dHc = dH_0 + (1/pi) sum_j K_j dP_j`.
    pub(super) fn hc_change(&self, grid: &Grid) -> f64 {
        let k = grid.kern.coefficients();
        let kc0_dot: f64 = (0..grid.n).map(|j| k[j] * self.sol[2 * j]).sum();
        self.sol[1] + kc0_dot / PI
    }
}
