//! Map axes and point indexing.
//!
//! A contact grid point is (speed i, load j, position k), flattened in row-major order
//! `(i * n_load + j) * n_pos + k`, the axis order of every contact dataset. Shards take the
//! points whose flat index is congruent to the shard number: an interleaved split, so every
//! shard gets a similar mix of easy and hard points.

use crate::config::Config;
use crate::geometry::GearPair;

/// The axes of a map (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct MapGrid {
    /// Pinion speeds (rpm), ascending.
    pub speeds_rpm: Vec<f64>,
    /// Tooth-pair normal loads (N), geometric spacing, ascending.
    pub loads_n: Vec<f64>,
    /// Mesh positions s (m), ascending, clustered toward the pitch point (a node), see
    /// [`side_offsets`].
    pub positions_m: Vec<f64>,
    /// Crack severities, ascending, starting at 0.
    pub cracks: Vec<f64>,
}

impl MapGrid {
    /// Axes of the configuration for the pair `pair`.
    pub fn from_config(cfg: &Config, pair: &GearPair) -> Self {
        let m = &cfg.maps;
        // in newtons, not scaled by the operating torque: one map serves every torque
        let (lo, hi) = (m.load_min_n, m.load_max_n);
        let nl = m.load_points;
        let loads_n = (0..nl)
            .map(|j| lo * (hi / lo).powf(j as f64 / (nl - 1) as f64))
            .collect();
        let (a, e) = (
            pair.s_start_m - m.position_margin_m,
            pair.s_end_m + m.position_margin_m,
        );
        // The pitch point is a node and the nodes cluster toward it (see [`side_offsets`]):
        // friction follows the Eyring traction curve, which grows like the logarithm of the
        // slide-to-roll ratio from ~1e-5 of the path half-length up and changes sign at the
        // pitch point; the other quantities vary slowly along the path.
        let p = pair.s_pitch_m;
        let np = m.position_points;
        let n1 = (((p - a) / (e - a)) * (np - 1) as f64)
            .round()
            .clamp(1.0, (np - 2) as f64) as usize;
        let n2 = np - 1 - n1;
        let left = side_offsets(n1);
        let right = side_offsets(n2);
        let positions_m = (0..np)
            .map(|k| {
                if k <= n1 {
                    p - (p - a) * left[n1 - k]
                } else {
                    p + (e - p) * right[k - n1]
                }
            })
            .collect();
        Self {
            speeds_rpm: m.speeds_rpm.clone(),
            loads_n,
            positions_m,
            cracks: m.crack_severities.clone(),
        }
    }

    /// Number of contact points (speed x load x position).
    pub fn contact_points(&self) -> usize {
        self.speeds_rpm.len() * self.loads_n.len() * self.positions_m.len()
    }

    /// Flat index of (speed, load, position).
    pub fn flat(&self, i_speed: usize, i_load: usize, i_pos: usize) -> usize {
        (i_speed * self.loads_n.len() + i_load) * self.positions_m.len() + i_pos
    }

    /// (speed, load, position) indices of a flat index.
    pub fn unflat(&self, idx: usize) -> (usize, usize, usize) {
        let np = self.positions_m.len();
        let nl = self.loads_n.len();
        (idx / (nl * np), (idx / np) % nl, idx % np)
    }

    /// Flat indices belonging to shard `shard` of `shards` (0-based).
    pub fn shard_points(&self, shard: usize, shards: usize) -> Vec<usize> {
        (0..self.contact_points())
            .filter(|i| i % shards == shard)
            .collect()
    }
}

/// Node offsets from the pitch point on one side, as fractions of that side's length:
/// `n + 1` values from 0 to 1, ascending.
///
/// Few nodes (n < 16): quadratic, `(k/n)^2`. Otherwise quadratic `(j/n_q)^2` for
/// `j = 8..=n_q` (cells growing smoothly toward the path ends) and, below `(8/n_q)^2`, a
/// geometric sequence down to `1e-5` followed by the pitch point itself. The friction
/// coefficient behaves like `asinh(delta/delta_0)` in the distance `delta` from the pitch
/// point (Eyring stress saturating at a slide-to-roll ratio of ~1e-4): a logarithm that a
/// quadratic grid resolves badly next to the pitch point (cell-centre error of the linear
/// position interpolant 45 % in the first cell, 16 um wide, with 41 quadratic nodes). On a
/// geometric sequence of ratio `r` the midpoint error of a logarithm is
/// `ln((1 + r)/(2 sqrt r))` times the logarithm's coefficient (0.025 for r = 1.56, 0.007 for
/// r = 1.27; where |mu| is small next to the pitch point the coefficient is comparable to
/// |mu|). `n_q` is chosen so that the geometric ratio matches the ratio `(9/8)^2` of the first
/// quadratic cells.
pub fn side_offsets(n: usize) -> Vec<f64> {
    if n < 16 {
        return (0..=n).map(|k| (k as f64 / n as f64).powi(2)).collect();
    }
    const DELTA_MIN: f64 = 1e-5;
    const J_C: usize = 8;
    let target = ((J_C + 1) as f64 / J_C as f64).powi(2).ln();
    // n = (n_q - J_C + 1) quadratic nodes + m geometric nodes (m >= 1)
    let (mut best, mut best_err) = (n, f64::INFINITY);
    for nq in J_C + 1..=n + J_C - 2 {
        let m = n + J_C - 1 - nq;
        if m < 1 {
            continue;
        }
        let dc = (J_C as f64 / nq as f64).powi(2);
        let ln_r = (dc / DELTA_MIN).ln() / m as f64;
        let err = (ln_r - target).abs();
        if err < best_err {
            best = nq;
            best_err = err;
        }
    }
    let nq = best;
    let m = n + J_C - 1 - nq;
    let dc = (J_C as f64 / nq as f64).powi(2);
    let r = (dc / DELTA_MIN).powf(1.0 / m as f64);
    let mut out = vec![0.0];
    // geometric: DELTA_MIN * r^i for i = 0..m-1 (the next one, i = m, is dc)
    out.extend((0..m).map(|i| DELTA_MIN * r.powi(i as i32)));
    out.extend((J_C..=nq).map(|j| (j as f64 / nq as f64).powi(2)));
    debug_assert_eq!(out.len(), n + 1);
    *out.last_mut().expect("non-empty") = 1.0;
    out
}
