//! Restarted GMRES with left preconditioning (Saad, alg. 9.4, Givens rotations) and the
//! reductions it uses.

/// Krylov basis and Hessenberg storage of restarted GMRES(`m`) on vectors of length `n`.
#[derive(Debug)]
pub(super) struct Gmres {
    n: usize,
    /// Restart length.
    m: usize,
    /// Orthonormal basis `V`, `m + 1` vectors of length `n`, vector-major.
    v: Vec<f64>,
    /// Hessenberg matrix `(m + 1) x m`, row-major, turned upper triangular by the rotations.
    hm: Vec<f64>,
    /// Givens rotations (cosines, sines).
    cs: Vec<f64>,
    sn: Vec<f64>,
    /// Rotated right-hand side `beta e_1` of the least-squares problem.
    g: Vec<f64>,
    /// Least-squares solution (basis coefficients).
    y: Vec<f64>,
    /// Scratch: the preconditioned new direction, then the true residual.
    w: Vec<f64>,
    /// Scratch: `A v_j`.
    z: Vec<f64>,
}

impl Gmres {
    pub(super) fn new(n: usize, m: usize) -> Self {
        Self {
            n,
            m,
            v: vec![0.0; (m + 1) * n],
            hm: vec![0.0; (m + 1) * m],
            cs: vec![0.0; m],
            sn: vec![0.0; m],
            g: vec![0.0; m + 1],
            y: vec![0.0; m],
            w: vec![0.0; n],
            z: vec![0.0; n],
        }
    }

    /// Solves `A x = b` from `x = 0` with left preconditioning (minimises the preconditioned
    /// residual `|M^-1 (b - A x)|`, which approximates the error in `x` and so is insensitive to
    /// the very different row scales of the Reynolds and elastic equations). Returns
    /// (iterations, relative preconditioned residual).
    pub(super) fn solve(
        &mut self,
        b: &[f64],
        x: &mut [f64],
        rtol: f64,
        max_it: usize,
        mut matvec: impl FnMut(&[f64], &mut [f64]),
        mut prec: impl FnMut(&[f64], &mut [f64]),
    ) -> (usize, f64) {
        let n = self.n;
        x.fill(0.0);
        let mut total = 0;
        let mut first = true;
        let mut bnorm = 0.0;
        loop {
            // v_0 = M^-1 (b - A x)
            if first {
                prec(b, &mut self.v[..n]);
                bnorm = norm(&self.v[..n]);
                if bnorm == 0.0 {
                    return (0, 0.0);
                }
                first = false;
            } else {
                matvec(x, &mut self.w);
                for i in 0..n {
                    self.w[i] = b[i] - self.w[i];
                }
                prec(&self.w, &mut self.v[..n]);
            }
            let beta = norm(&self.v[..n]);
            let rel = beta / bnorm;
            if rel <= rtol || total >= max_it || !beta.is_finite() {
                return (total, rel);
            }
            self.v[..n].iter_mut().for_each(|t| *t /= beta);
            self.g.fill(0.0);
            self.g[0] = beta;
            let (k, rel) = self.cycle(bnorm, rtol, max_it, &mut total, &mut matvec, &mut prec);
            self.add_correction(k, x);
            if rel <= rtol || total >= max_it {
                return (total, rel);
            }
        }
    }

    /// One restart cycle of at most `m` Arnoldi steps from the normalised `v_0`; returns the
    /// basis size `k` and the relative residual of the least-squares problem.
    fn cycle(
        &mut self,
        bnorm: f64,
        rtol: f64,
        max_it: usize,
        total: &mut usize,
        matvec: &mut impl FnMut(&[f64], &mut [f64]),
        prec: &mut impl FnMut(&[f64], &mut [f64]),
    ) -> (usize, f64) {
        let mut k = 0;
        let mut rel = f64::NAN;
        for j in 0..self.m {
            let hn = self.arnoldi_step(j, matvec, prec);
            self.rotate_column(j);
            *total += 1;
            k = j + 1;
            rel = self.g[j + 1].abs() / bnorm;
            if rel <= rtol || *total >= max_it || hn == 0.0 {
                break;
            }
        }
        (k, rel)
    }

    /// `w = M^-1 A v_j` orthogonalised against `v_0..v_j` (modified Gram-Schmidt) into column
    /// `j` of the Hessenberg matrix and `v_{j+1}`; returns the new subdiagonal entry.
    fn arnoldi_step(
        &mut self,
        j: usize,
        matvec: &mut impl FnMut(&[f64], &mut [f64]),
        prec: &mut impl FnMut(&[f64], &mut [f64]),
    ) -> f64 {
        let (n, m) = (self.n, self.m);
        matvec(&self.v[j * n..(j + 1) * n], &mut self.z);
        prec(&self.z, &mut self.w);
        for i in 0..=j {
            let vi = &self.v[i * n..(i + 1) * n];
            let h = dot(&self.w, vi);
            self.hm[i * m + j] = h;
            for (wt, vt) in self.w.iter_mut().zip(vi) {
                *wt -= h * vt;
            }
        }
        let hn = norm(&self.w);
        self.hm[(j + 1) * m + j] = hn;
        if hn > 0.0 {
            let vn = &mut self.v[(j + 1) * n..(j + 2) * n];
            for (a, b) in vn.iter_mut().zip(self.w.iter()) {
                *a = b / hn;
            }
        }
        hn
    }

    /// Applies the previous rotations to Hessenberg column `j`, then the new one that zeroes
    /// its subdiagonal entry (also to the right-hand side `g`).
    fn rotate_column(&mut self, j: usize) {
        let m = self.m;
        for i in 0..j {
            let a = self.hm[i * m + j];
            let bb = self.hm[(i + 1) * m + j];
            self.hm[i * m + j] = self.cs[i] * a + self.sn[i] * bb;
            self.hm[(i + 1) * m + j] = -self.sn[i] * a + self.cs[i] * bb;
        }
        let a = self.hm[j * m + j];
        let bb = self.hm[(j + 1) * m + j];
        let r = a.hypot(bb);
        let (c, s) = if r == 0.0 {
            (1.0, 0.0)
        } else {
            (a / r, bb / r)
        };
        self.cs[j] = c;
        self.sn[j] = s;
        self.hm[j * m + j] = r;
        self.hm[(j + 1) * m + j] = 0.0;
        self.g[j + 1] = -s * self.g[j];
        self.g[j] *= c;
    }

    /// Back substitution of the `k x k` triangular system and `x += V_k y`.
    fn add_correction(&mut self, k: usize, x: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        for i in (0..k).rev() {
            let mut s = self.g[i];
            for l in i + 1..k {
                s -= self.hm[i * m + l] * self.y[l];
            }
            let d = self.hm[i * m + i];
            self.y[i] = if d != 0.0 { s / d } else { 0.0 };
        }
        for l in 0..k {
            let yl = self.y[l];
            let vl = &self.v[l * n..(l + 1) * n];
            for (xt, vt) in x.iter_mut().zip(vl) {
                *xt += yl * vt;
            }
        }
    }
}

/// Euclidean norm.
fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Dot product with eight independent partial sums (a single running sum is one long chain
/// of dependent additions: ~4 cycles per element at the Krylov vectors' length 2N).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])) + tail
}
