//! Low-rank (Woodbury) corrections of the factorised band preconditioner.

use super::band::BandLu;
use super::error::PreconditionerError;

/// In transient steps the banded factorisation is kept while the active set differs from the
/// one it was built for in at most this many nodes: the Reynolds rows of those nodes are
/// corrected by a low-rank (Woodbury) update ([`LowRank`]), one extra band solve per newly
/// changed node instead of a refactorisation (the cavitation front moves 1-2 nodes per Newton
/// step).
pub(super) const WB_MAX: usize = 8;

/// Capacitance matrix of the two dense rows and up to [`WB_MAX`] changed rows.
type Capacitance = [[f64; WB_MAX + 2]; WB_MAX + 2];

/// Low-rank (Woodbury) corrections of the factorised band matrix `B`: the two dense rows (load
/// balance eq. 16 and the elastic slope row, as `e_1 v1^T` and `e_{2n-1} v2^T` on identity rows
/// of `B`) and up to [`WB_MAX`] Reynolds rows `e_{2i} u_i^T` of nodes whose active status
/// changed since the factorisation: `M = B + E U^T`,
/// `M^-1 = B^-1 - Z C^-1 U^T B^-1` with `Z = B^-1 E` and the capacitance `C = I + U^T Z`.
#[derive(Debug)]
pub(super) struct LowRank {
    /// `B^-1 e_1` (load row), `B^-1 e_{2n-1}` (slope row).
    z1: Vec<f64>,
    z2: Vec<f64>,
    /// Inverse capacitance of the two dense rows alone (2 x 2, row-major).
    cinv2: [f64; 4],
    /// `B^-1 e_{2 node}` per slot (`WB_MAX` slots of length 2n) and the slot's node
    /// (`usize::MAX`: empty); kept while `B` is.
    zs: Vec<f64>,
    zs_node: [usize; WB_MAX],
    /// Changed rows in use (`k` of them): slot, first column `2(i-2)` and the row change over
    /// 8 columns.
    pub(super) k: usize,
    slot: [usize; WB_MAX],
    col0: [usize; WB_MAX],
    u: [[f64; 8]; WB_MAX],
    /// Inverse capacitance `(2 + k)^2` (row-major) when `k > 0`.
    cinv: Vec<f64>,
}

impl LowRank {
    pub(super) fn new(n: usize) -> Self {
        Self {
            z1: vec![0.0; 2 * n],
            z2: vec![0.0; 2 * n],
            cinv2: [0.0; 4],
            zs: vec![0.0; WB_MAX * 2 * n],
            zs_node: [usize::MAX; WB_MAX],
            k: 0,
            slot: [0; WB_MAX],
            col0: [0; WB_MAX],
            u: [[0.0; 8]; WB_MAX],
            cinv: vec![0.0; (WB_MAX + 2) * (WB_MAX + 2)],
        }
    }

    /// After a new factorisation of `band`: the dense-row part only (`slope_p`: the slope
    /// row's pressure coefficients, `dx`: the load row's).
    pub(super) fn reset(
        &mut self,
        band: &BandLu,
        slope_p: &[f64],
        dx: f64,
    ) -> Result<(), PreconditionerError> {
        let nn = self.z1.len();
        self.k = 0;
        self.zs_node = [usize::MAX; WB_MAX];
        self.z1.fill(0.0);
        self.z1[1] = 1.0;
        band.solve(&mut self.z1);
        self.z2.fill(0.0);
        self.z2[nn - 1] = 1.0;
        band.solve(&mut self.z2);
        let c11 = 1.0 + load_row_dot(dx, &self.z1);
        let c12 = load_row_dot(dx, &self.z2);
        let c21 = slope_row_dot(slope_p, &self.z1);
        let c22 = 1.0 + slope_row_dot(slope_p, &self.z2);
        let det = c11 * c22 - c12 * c21;
        if !det.is_finite() || det == 0.0 {
            return Err(PreconditionerError::SingularCapacitance { rows: 2 });
        }
        self.cinv2 = [c22 / det, -c12 / det, -c21 / det, c11 / det];
        Ok(())
    }

    /// Use the row changes `u[j]` of `nodes[j]` (columns `2(nodes[j] - 2) ..`).
    pub(super) fn update(
        &mut self,
        band: &BandLu,
        slope_p: &[f64],
        dx: f64,
        nodes: &[usize],
        u: &[[f64; 8]],
    ) -> Result<(), PreconditionerError> {
        let k = nodes.len();
        self.k = 0;
        if k == 0 {
            return Ok(());
        }
        self.assign_slots(band, nodes)?;
        self.store_rows(nodes, u);
        let c = self.capacitance(slope_p, dx, k);
        self.invert_capacitance(c, k + 2)?;
        self.k = k;
        Ok(())
    }

    /// Slots for `nodes`: the band solves `B^-1 e_{2i}` of nodes already present are kept, the
    /// others are computed into free slots. Leaves the slot of `nodes[j]` in `self.slot[j]`.
    fn assign_slots(&mut self, band: &BandLu, nodes: &[usize]) -> Result<(), PreconditionerError> {
        let nn = self.z1.len();
        let mut taken = [false; WB_MAX];
        let mut slot = [usize::MAX; WB_MAX];
        for (j, &i) in nodes.iter().enumerate() {
            if let Some(sl) = self.zs_node.iter().position(|&m| m == i) {
                slot[j] = sl;
                taken[sl] = true;
            }
        }
        for (j, &i) in nodes.iter().enumerate() {
            if slot[j] != usize::MAX {
                continue;
            }
            let sl = (0..WB_MAX)
                .find(|&m| !taken[m])
                .ok_or(PreconditionerError::TooManyChanges { limit: WB_MAX })?;
            taken[sl] = true;
            slot[j] = sl;
            let z = &mut self.zs[sl * nn..(sl + 1) * nn];
            z.fill(0.0);
            z[2 * i] = 1.0;
            band.solve(z);
            self.zs_node[sl] = i;
        }
        self.slot[..nodes.len()].copy_from_slice(&slot[..nodes.len()]);
        Ok(())
    }

    /// The row changes with their first column (node 1 has no columns -2, -1).
    fn store_rows(&mut self, nodes: &[usize], u: &[[f64; 8]]) {
        for j in 0..nodes.len() {
            if nodes[j] >= 2 {
                self.col0[j] = 2 * nodes[j] - 4;
                self.u[j] = u[j];
            } else {
                // node 1: no columns -2, -1 (zero); start at column 0
                self.col0[j] = 0;
                self.u[j] = [0.0; 8];
                self.u[j][..6].copy_from_slice(&u[j][2..]);
            }
        }
    }

    /// Capacitance `C = I + U^T Z` over (dense rows, `k` changed rows).
    fn capacitance(&self, slope_p: &[f64], dx: f64, k: usize) -> Capacitance {
        let nn = self.z1.len();
        let mut c = [[0.0f64; WB_MAX + 2]; WB_MAX + 2];
        for b in 0..k + 2 {
            let zb: &[f64] = match b {
                0 => &self.z1,
                1 => &self.z2,
                _ => &self.zs[self.slot[b - 2] * nn..(self.slot[b - 2] + 1) * nn],
            };
            c[0][b] = load_row_dot(dx, zb);
            c[1][b] = slope_row_dot(slope_p, zb);
            for j in 0..k {
                c[j + 2][b] = self.row_dot(j, zb);
            }
            c[b][b] += 1.0;
        }
        c
    }

    /// `self.cinv = C^-1` of the leading `kk x kk` block by Gauss-Jordan with partial pivoting.
    fn invert_capacitance(
        &mut self,
        mut c: Capacitance,
        kk: usize,
    ) -> Result<(), PreconditionerError> {
        let singular = PreconditionerError::SingularCapacitance { rows: kk };
        let mut inv = [[0.0f64; WB_MAX + 2]; WB_MAX + 2];
        for (a, r) in inv.iter_mut().enumerate().take(kk) {
            r[a] = 1.0;
        }
        let scale = c
            .iter()
            .take(kk)
            .flat_map(|r| r[..kk].iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for col in 0..kk {
            let piv = (col..kk)
                .max_by(|&a, &b| c[a][col].abs().total_cmp(&c[b][col].abs()))
                .unwrap_or(col);
            // (also rejects NaN)
            if c[piv][col].abs().partial_cmp(&(1e-12 * scale)) != Some(std::cmp::Ordering::Greater)
            {
                return Err(singular);
            }
            c.swap(col, piv);
            inv.swap(col, piv);
            let d = 1.0 / c[col][col];
            for m in 0..kk {
                c[col][m] *= d;
                inv[col][m] *= d;
            }
            for r in 0..kk {
                if r != col {
                    let f = c[r][col];
                    if f != 0.0 {
                        for m in 0..kk {
                            c[r][m] -= f * c[col][m];
                            inv[r][m] -= f * inv[col][m];
                        }
                    }
                }
            }
        }
        for a in 0..kk {
            for b in 0..kk {
                let v = inv[a][b];
                if !v.is_finite() {
                    return Err(singular);
                }
                self.cinv[a * kk + b] = v;
            }
        }
        Ok(())
    }

    /// `u_j . x` of changed row `j`.
    fn row_dot(&self, j: usize, x: &[f64]) -> f64 {
        let c0 = self.col0[j];
        let w = &x[c0..c0 + 8];
        (0..8).map(|m| self.u[j][m] * w[m]).sum()
    }

    /// `out = M^-1 r`.
    pub(super) fn apply(
        &self,
        band: &BandLu,
        slope_p: &[f64],
        dx: f64,
        r: &[f64],
        out: &mut [f64],
    ) {
        out.copy_from_slice(r);
        band.solve(out);
        let a1 = load_row_dot(dx, out);
        let a2 = slope_row_dot(slope_p, out);
        let (z1, z2) = (&self.z1, &self.z2);
        if self.k == 0 {
            let cinv = self.cinv2;
            let t1 = cinv[0] * a1 + cinv[1] * a2;
            let t2 = cinv[2] * a1 + cinv[3] * a2;
            for k in 0..out.len() {
                out[k] -= z1[k] * t1 + z2[k] * t2;
            }
            return;
        }
        let nn = out.len();
        let kk = self.k + 2;
        let mut a = [0.0; WB_MAX + 2];
        a[0] = a1;
        a[1] = a2;
        for j in 0..self.k {
            a[j + 2] = self.row_dot(j, out);
        }
        let mut t = [0.0; WB_MAX + 2];
        for (m, tm) in t.iter_mut().enumerate().take(kk) {
            *tm = (0..kk).map(|b| self.cinv[m * kk + b] * a[b]).sum();
        }
        for k in 0..nn {
            out[k] -= z1[k] * t[0] + z2[k] * t[1];
        }
        for j in 0..self.k {
            let sl = self.slot[j];
            let z = &self.zs[sl * nn..(sl + 1) * nn];
            let tj = t[j + 2];
            for (o, zv) in out.iter_mut().zip(z) {
                *o -= zv * tj;
            }
        }
    }
}

/// `v1 . x` of the load-balance row (eq. 16) as a correction of the identity row 1:
/// `dX sum_j x_{2j} - x_1`.
fn load_row_dot(dx: f64, x: &[f64]) -> f64 {
    // four partial sums (see `gmres::dot`) over the pressure entries
    let mut acc = [0.0f64; 4];
    let c = x.chunks_exact(8);
    let mut tail = 0.0;
    for (j, v) in c.remainder().iter().enumerate() {
        if j % 2 == 0 {
            tail += v;
        }
    }
    for q in c {
        for k in 0..4 {
            acc[k] += q[2 * k];
        }
    }
    dx * ((acc[0] + acc[1]) + (acc[2] + acc[3]) + tail) - x[1]
}

/// `v2 . x` of the elastic slope row as a correction of the identity row `2n - 1`:
/// `sum_j slope_p_j x_{2j} - x_1`.
fn slope_row_dot(slope_p: &[f64], x: &[f64]) -> f64 {
    let n = slope_p.len();
    let mut acc = [0.0f64; 4];
    let m = n - n % 4;
    for j in (0..m).step_by(4) {
        for k in 0..4 {
            acc[k] += slope_p[j + k] * x[2 * (j + k)];
        }
    }
    let mut tail = 0.0;
    for j in m..n {
        tail += slope_p[j] * x[2 * j];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail - x[1]
}
