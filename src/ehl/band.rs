//! Banded LU factorisation with partial pivoting (LAPACK `gbtf2` algorithm, row-major windows).
//!
//! Used as the preconditioner of the coupled (p, h) Newton system: the Reynolds rows are local
//! and the elastic rows, written in differential-deflection form (Hughes, Elcoat & Evans 2000),
//! decay like 1/k^2 and are truncated to a band.

/// Columns per block of the triangular solves.
const BLK: usize = 4;

#[derive(Debug, Clone)]
pub(crate) struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    w: usize,
    a: Vec<f64>,
    /// Multipliers of column k for positions `k + 1 ..`, `kl + BLK - 1` per column (zero
    /// beyond `kl`).
    lmul: Vec<f64>,
    piv: Vec<usize>,
    /// Columns of U above the diagonal, `kl + ku + BLK - 1` per column (rows
    /// `k - kl - ku - BLK + 1 .. k`, ascending; zero outside the band), for the blocked
    /// column-oriented back substitution.
    ucol: Vec<f64>,
    /// Reciprocal pivots `1/U(k, k)`.
    dinv: Vec<f64>,
}

impl BandLu {
    pub(crate) fn new(n: usize, kl: usize, ku: usize) -> Self {
        let w = 2 * kl + ku + 1;
        Self {
            n,
            kl,
            ku,
            w,
            a: vec![0.0; n * w],
            lmul: vec![0.0; n * (kl + BLK - 1)],
            piv: vec![0; n],
            ucol: vec![0.0; n * (kl + ku + BLK - 1)],
            dinv: vec![0.0; n],
        }
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        // row i stores columns i-kl ..= i+ku+kl
        debug_assert!(j + self.kl >= i && j <= i + self.ku + self.kl);
        i * self.w + (j + self.kl - i)
    }

    pub(crate) fn clear(&mut self) {
        self.a.fill(0.0);
    }

    /// Set A(i, j); (i, j) must lie inside the band (|j - i| within kl / ku).
    #[inline]
    pub(crate) fn set(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(j + self.kl >= i && j <= i + self.ku);
        let k = self.idx(i, j);
        self.a[k] = v;
    }

    /// In-place factorisation. Returns Err(column) on an exactly singular pivot.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked at run time).
            return unsafe { self.factor_avx2() };
        }
        self.factor_impl()
    }

    /// [`BandLu::factor`] compiled for AVX2 (wider vectors; no FMA contraction, so the
    /// results are bitwise those of the generic build).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn factor_avx2(&mut self) -> Result<(), usize> {
        self.factor_impl()
    }

    #[inline(always)]
    fn factor_impl(&mut self) -> Result<(), usize> {
        let n = self.n;
        let (kl, ku, w) = (self.kl, self.ku, self.w);
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let last_col = (k + kl + ku).min(n - 1);
            // pivot search in column k
            let mut p = k;
            let mut best = self.a[self.idx(k, k)].abs();
            for r in k + 1..=last_row {
                let v = self.a[self.idx(r, k)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            self.piv[k] = p;
            if best == 0.0 || !best.is_finite() {
                return Err(k);
            }
            if p != k {
                for c in k..=last_col {
                    let i1 = k * w + (c + kl - k);
                    let i2 = p * w + (c + kl - p);
                    self.a.swap(i1, i2);
                }
            }
            let d = self.a[self.idx(k, k)];
            let len = last_col - k;
            let krow_start = k * w + (k + 1 + kl - k);
            for r in k + 1..=last_row {
                let ir = self.idx(r, k);
                let l = self.a[ir] / d;
                self.a[ir] = l;
                self.lmul[k * (kl + BLK - 1) + (r - k - 1)] = l;
                if l != 0.0 {
                    let rrow_start = r * w + (k + 1 + kl - r);
                    let (lo, hi) = self.a.split_at_mut(rrow_start);
                    let krow = &lo[krow_start..krow_start + len];
                    let rrow = &mut hi[..len];
                    for (x, y) in rrow.iter_mut().zip(krow.iter()) {
                        *x -= l * y;
                    }
                }
            }
        }
        // U by columns (strictly upper part) and reciprocal pivots for the back substitution
        let mu = kl + ku;
        let cw = mu + BLK - 1;
        for k in 0..n {
            self.dinv[k] = 1.0 / self.a[k * w + kl];
            let col = &mut self.ucol[k * cw..(k + 1) * cw];
            for (t, u) in col.iter_mut().enumerate() {
                // row k - (cw - t), i.e. (cw - t) left of the diagonal
                let d = cw - t;
                *u = if d <= mu && k >= d {
                    self.a[(k - d) * w + kl + d]
                } else {
                    0.0
                };
            }
        }
        Ok(())
    }

    /// Solve A x = b in place after [`BandLu::factor`].
    pub(crate) fn solve(&self, b: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked at run time).
            return unsafe { self.solve_avx2(b) };
        }
        self.solve_impl(b)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn solve_avx2(&self, b: &mut [f64]) {
        self.solve_impl(b)
    }

    /// Both sweeps in column (axpy) form, blocked by `BLK` columns: the unknowns of a block
    /// are resolved one after another inside it (short dependency chain), then the block's
    /// columns update the rest of the band in one fused pass whose vector loads and stores
    /// stay on the same `BLK`-element grid from block to block (a shifting one-column axpy
    /// re-reads its own unaligned stores and stalls on store forwarding).
    #[inline(always)]
    fn solve_impl(&self, b: &mut [f64]) {
        let n = self.n;
        let kl = self.kl;
        let mu = self.kl + self.ku;
        let lw = kl + BLK - 1;
        let cw = mu + BLK - 1;
        assert!(b.len() == n);
        let lm = |r: usize, c: usize| self.lmul[c * lw + (r - c - 1)];
        // forward (P and L interleaved as in LAPACK gbtrs). Positions at or after the block
        // end carry the block's updates as pending; a pivot swap with such a position
        // exchanges true values (stored value minus pending).
        let mut k0 = 0;
        while k0 < n {
            let k1 = (k0 + BLK).min(n);
            for k in k0..k1 {
                let p = self.piv[k];
                // (nothing pending inside the block)
                let pend: f64 = if p >= k1 {
                    (k0..k).map(|c| lm(p, c) * b[c]).sum()
                } else {
                    0.0
                };
                let vk = b[k];
                b[k] = b[p] - pend;
                b[p] = vk + pend;
                let xk = b[k];
                for r in k + 1..k1 {
                    b[r] -= lm(r, k) * xk;
                }
            }
            let rend = (k1 + kl).min(n);
            let (head, rest) = b.split_at_mut(k1);
            let tail = &mut rest[..rend - k1];
            let len = tail.len();
            // column c's multipliers for positions k1.. start at offset k1 - c - 1
            let col = |c: usize| {
                let s = c * lw + (k1 - c - 1);
                &self.lmul[s..s + len]
            };
            if k1 - k0 == BLK {
                let xs: [f64; BLK] = std::array::from_fn(|c| head[k0 + c]);
                let ls: [&[f64]; BLK] = std::array::from_fn(|c| col(k0 + c));
                fused_update(tail, &ls, &xs);
            } else {
                for c in k0..k1 {
                    let xc = head[c];
                    for (t, l) in tail.iter_mut().zip(col(c)) {
                        *t -= l * xc;
                    }
                }
            }
            k0 = k1;
        }
        // backward, blocks aligned at the end
        let mut hi = n;
        while hi > 0 {
            let lo = hi.saturating_sub(BLK);
            let um = |r: usize, c: usize| self.ucol[c * cw + (r + cw - c)];
            for k in (lo..hi).rev() {
                let xk = b[k] * self.dinv[k];
                b[k] = xk;
                for r in lo..k {
                    b[r] -= um(r, k) * xk;
                }
            }
            let r0 = lo.saturating_sub(mu);
            let (rest, head) = b.split_at_mut(lo);
            let tail = &mut rest[r0..];
            let len = tail.len();
            // column c holds rows c - cw .. c: rows r0.. start at offset r0 + cw - c
            let col = |c: usize| {
                let s = c * cw + (r0 + cw - c);
                &self.ucol[s..s + len]
            };
            if hi - lo == BLK {
                let xs: [f64; BLK] = std::array::from_fn(|c| head[c]);
                let us: [&[f64]; BLK] = std::array::from_fn(|c| col(lo + c));
                fused_update(tail, &us, &xs);
            } else {
                for c in lo..hi {
                    let xc = head[c - lo];
                    for (t, u) in tail.iter_mut().zip(col(c)) {
                        *t -= u * xc;
                    }
                }
            }
            hi = lo;
        }
    }
}

/// `tail[i] -= sum_c cols[c][i] xs[c]` (all `cols[c]` as long as `tail`).
#[inline(always)]
fn fused_update(tail: &mut [f64], cols: &[&[f64]; BLK], xs: &[f64; BLK]) {
    let len = tail.len();
    let cols: [&[f64]; BLK] = std::array::from_fn(|c| &cols[c][..len]);
    for (i, t) in tail.iter_mut().enumerate() {
        let mut acc = 0.0;
        for c in 0..BLK {
            acc += cols[c][i] * xs[c];
        }
        *t -= acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random-ish band matrix with a small diagonal (forces pivoting), as a factorisable
    /// `BandLu`, and the right-hand side `A xt`.
    fn random_band_system(
        n: usize,
        kl: usize,
        ku: usize,
        seed: u64,
        xt: &[f64],
    ) -> (BandLu, Vec<f64>) {
        let mut dense = vec![vec![0.0; n]; n];
        let mut s = seed;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut b = BandLu::new(n, kl, ku);
        for (i, row) in dense.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                if j + kl >= i && j <= i + ku {
                    let mut x = rnd();
                    if i == j {
                        x *= 1e-3;
                    }
                    *v = x;
                    b.set(i, j, x);
                }
            }
        }
        let rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| dense[i][j] * xt[j]).sum())
            .collect();
        (b, rhs)
    }

    #[test]
    fn band_lu_matches_dense_solution() {
        let n = 40;
        let (kl, ku) = (3, 2);
        let xt: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let (mut b, mut rhs) = random_band_system(n, kl, ku, 1, &xt);
        b.factor().unwrap();
        b.solve(&mut rhs);
        for i in 0..n {
            assert!(
                (rhs[i] - xt[i]).abs() < 1e-9,
                "{i}: {} vs {}",
                rhs[i],
                xt[i]
            );
        }
    }

    /// The blocked sweeps at block-unaligned sizes and the solver's band shape.
    #[test]
    fn band_lu_blocked_sweeps_all_sizes() {
        for &(n, kl, ku) in &[(1, 1, 1), (5, 2, 1), (41, 3, 2), (42, 4, 4), (103, 17, 16)] {
            let xt: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos()).collect();
            let (mut b, mut rhs) = random_band_system(n, kl, ku, 7, &xt);
            b.factor().unwrap();
            b.solve(&mut rhs);
            let err = rhs
                .iter()
                .zip(&xt)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-8, "n {n} kl {kl} ku {ku}: max error {err}");
        }
    }
}
