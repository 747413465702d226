//! The uniform dimensionless grid `X_i = x_i/b_r` of a workspace, its DC-FFT kernel, and the
//! interpolation between grids (nested iteration, regrid).

use super::kernel::ElasticKernel;
use super::settings::SolverSettings;

/// Uniform grid over `[x_in/b, x_out/b]` with the log kernel of eq. 15.
#[derive(Debug)]
pub(super) struct Grid {
    pub(super) n: usize,
    /// Node spacing `dX`.
    pub(super) dx: f64,
    /// Nodes `X_i`.
    pub(super) x: Vec<f64>,
    /// DC-FFT influence coefficients `K_{|i-j|}` of the deflection (eq. 15).
    pub(super) kern: ElasticKernel,
}

impl Grid {
    pub(super) fn new(s: &SolverSettings) -> Self {
        let n = s.nodes;
        let dx = (s.x_out_over_b - s.x_in_over_b) / (n - 1) as f64;
        let x: Vec<f64> = (0..n).map(|i| s.x_in_over_b + i as f64 * dx).collect();
        let kern = ElasticKernel::new(n, dx, 1.0);
        Self { n, dx, x, kern }
    }
}

/// Linear interpolation of (xs, ys) at the points xt (clamped at the ends).
pub(super) fn interpolate(xs: &[f64], ys: &[f64], xt: &[f64], out: &mut [f64]) {
    let n = xs.len();
    for (o, &x) in out.iter_mut().zip(xt) {
        *o = interpolate_at(xs[0], xs[n - 1], ys, x);
    }
}

/// Linear interpolation at `x` of `ys` given on the uniform nodes from `x_first` to `x_last`
/// (clamped at the ends).
pub(super) fn interpolate_at(x_first: f64, x_last: f64, ys: &[f64], x: f64) -> f64 {
    let n = ys.len();
    let dx = (x_last - x_first) / (n - 1) as f64;
    let t = ((x - x_first) / dx).clamp(0.0, (n - 1) as f64);
    let i = (t.floor() as usize).min(n - 2);
    let f = t - i as f64;
    ys[i] * (1.0 - f) + ys[i + 1] * f
}

/// Index of the (first) largest entry.
pub(super) fn argmax(a: &[f64]) -> usize {
    let mut k = 0;
    for (i, v) in a.iter().enumerate() {
        if *v > a[k] {
            k = i;
        }
    }
    k
}
