//! Map interpolation for the time loop: every contact quantity at (load, position) and the
//! current pinion speed, with its derivative in load, no allocation per call.
//!
//! Along the load axis the interpolation variable is u = ln F (the contact quantities vary
//! like powers of the load). The rigid-body approach h0 is a cubic Hermite interpolant that
//! uses the solver's exact compliance dh0/dF at the nodes (eq. 9), so h0 is C1 in load and
//! its derivative, the compliance the dynamics use, is continuous: load sharing by eq. 12
//! has no jumps. The other quantities use monotone cubic (Fritsch-Carlson) slopes. Along the
//! position axis the interpolation is linear, except for the friction coefficient: a cubic
//! Hermite with monotone node slopes along the axis (`MU_S`), as mu changes sign along the
//! path where the Couette and Poiseuille shear cancel and grows like a logarithm of the
//! slide-to-roll ratio beside the pitch point: in the widest cells (the path's ends) the
//! linear interpolant erred up to 1.9 % of `maps verify`'s floor at light load, the Hermite
//! 0.06 % (tests/maps_position.rs). (The pair laws blend the two neighbouring position
//! nodes' laws linearly: h0 and the compliance are smooth along the path.) Along the speed
//! axis ([`SpeedAxis`]): the cubic in ln(speed) through the four nearest nodes, the same
//! weights for every quantity, set once per time step by [`MapLookup::set_speed_rpm`].
//! Outside the load and position axes: an error, or the edge values when clamping is asked
//! for (h0 is then continued linearly with the edge compliance); outside the speed axis always
//! an error.

use super::map::{ContactMap, MapError};
use std::sync::Arc;

/// Quantities stored per node.
const NQ: usize = 10;
/// Quantity index: rigid-body approach h0 (m); its load derivative is the compliance.
pub const H0: usize = 0;
/// Quantity index: central film (m).
pub const H_C: usize = 1;
const H_MIN: usize = 2;
const H_UP: usize = 3;
/// Quantity index: signed friction coefficient.
pub const MU: usize = 4;
const P_MAX: usize = 5;
/// Quantity index: squeeze damping (N s/m).
pub const SQUEEZE: usize = 6;
const COMPLIANCE: usize = 7;
/// Quantity index: the film's dynamic compliance at the map's reference frequency (m/N).
pub const DYNAMIC_COMPLIANCE: usize = 8;
/// Quantity index: d mu / ds at the node (1/m), the position slope of the cubic Hermite in
/// position that [`MU`] uses (monotone slopes along the position axis per speed and load node,
/// [`position_slopes`]): computed from the map's mu, not stored in it.
const MU_S: usize = 9;

/// Everything the map says about one tooth-pair contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSample {
    /// Rigid-body approach h0 (m).
    pub h0_m: f64,
    /// dh0/dF of the interpolant (m/N): the contact compliance 1/k_c of eq. 9.
    pub compliance_m_per_n: f64,
    /// Central film (m); 0 for the dry map.
    pub h_c_m: f64,
    /// Minimum film (m); 0 for the dry map.
    pub h_min_m: f64,
    /// Upper limit of the central film of eq. 2 (m); 0 for the dry map.
    pub h_c_upper_m: f64,
    /// Friction coefficient (lubricated map; 0 for the dry map).
    pub mu: f64,
    /// d mu / dF (1/N).
    pub dmu_df_per_n: f64,
    /// Maximum pressure (Pa).
    pub p_max_pa: f64,
    /// Squeeze damping (N s/m); 0 for the dry map.
    pub squeeze_damping_n_s_per_m: f64,
    /// Dynamic compliance at the map's `film_match_frequency_hz` (m/N); 0 for the dry map.
    pub dynamic_compliance_m_per_n: f64,
}

/// Interpolating view of a map, lubricated or dry, at a pinion speed that may change at
/// every time step ([`MapLookup::set_speed_rpm`]). The tables of every speed node are kept;
/// at a node speed the lookup reads that node's tables alone (the same numbers as a map of
/// that one speed), between nodes it blends the bracketing nodes with the weights of
/// [`SpeedAxis`].
#[derive(Debug, Clone, PartialEq)]
pub struct MapLookup {
    /// ln of the load axis.
    u: Vec<f64>,
    /// Position axis (m).
    s: Vec<f64>,
    /// values[(i * np + k) * nl + j][q] at speed node i. The tables never change after
    /// construction and are shared between clones (a study's map laws over one map hold one
    /// copy, `dynamics::case::CaseCache`).
    values: Arc<[[f64; NQ]]>,
    /// d value / du at the nodes, same layout.
    slopes: Arc<[[f64; NQ]]>,
    /// The load-column Hermite cubics in power form of t:
    /// coef[((k * (nl - 1) + j) * NQ + q) * nsc + i] = [c0, c1, c2, c3] with value
    /// c0 + c1 t + c2 t^2 + c3 t^3 on load cell j of position node k at speed node i (the time
    /// loop's path evaluates them by Horner, no division). The speed nodes of one cubic are
    /// adjacent (`nsc` of them: 1 for one speed, else at least four, zeros past the map's last),
    /// so a blend between speed nodes reads 16 consecutive numbers instead of four rows a
    /// speed node's table apart.
    coef: Arc<[[f64; 4]]>,
    nsc: usize,
    /// 1 / (u[j + 1] - u[j]) per load cell.
    inv_h: Vec<f64>,
    /// The load nodes F_j (N) and 1 / (F_j+1 - F_j) per load cell (1/N).
    f_nodes: Vec<f64>,
    inv_df: Vec<f64>,
    /// u[0] and the mean cells per unit u, for the first guess of the load cell.
    u0: f64,
    cells_per_u: f64,
    clamp: bool,
    /// Whether this is the lubricated map.
    pub lubricated: bool,
    /// Load range (N), cached.
    range: (f64, f64),
    /// Last two (s, cell, weight) answers of `position_cell`.
    cell_memo: std::cell::Cell<[(f64, usize, f64); 2]>,
    /// The speed axis (lubricated: the map's speeds; dry: one node, as the dry contact does
    /// not depend on speed).
    axis: SpeedAxis,
    /// Weights at the current speed.
    speed: SpeedWeights,
    /// Stride of one speed node in `values`.
    vstride: usize,
    /// The cubics of [`Self::some`] blended once at one off-node speed (its bits, and the
    /// table laid out as `coef` of a one-speed map), for runs at a constant speed between
    /// nodes ([`Self::freeze_speed`]): the same numbers as blending at every call.
    frozen: Option<(u64, Arc<[[f64; 4]]>)>,
}

/// Where a speed lies on a map's speed axis and how the nodes are weighted there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedWeights {
    /// Pinion speed (rpm).
    pub rpm: f64,
    /// The speed node that answers alone (the speed is that node within 1e-9 relative).
    pub node: Option<usize>,
    /// First of the `n` nodes blended with the weights `w[..n]` (sum 1).
    pub first: usize,
    /// Number of nodes blended (1 to 4).
    pub n: usize,
    /// Node weights (zero beyond `n`: tables padded to four speed nodes can always blend
    /// four).
    pub w: [f64; 4],
    /// Speed cell: nodes `cell` and `cell + 1` bracket the speed.
    pub cell: usize,
}

impl SpeedWeights {
    fn at_node(rpm: f64, node: usize, cell: usize) -> Self {
        Self {
            rpm,
            node: Some(node),
            first: node,
            n: 1,
            w: [1.0, 0.0, 0.0, 0.0],
            cell,
        }
    }

    /// sum_m w_m x(first + m) over the blended nodes.
    #[inline(always)]
    pub fn blend(&self, x: impl Fn(usize) -> f64) -> f64 {
        let mut v = 0.0;
        for m in 0..self.n {
            v += self.w[m] * x(self.first + m);
        }
        v
    }
}

/// A map's speed axis. The interpolation variable is x = ln(speed): the film and the
/// Couette part of the shear vary like powers of the entrainment speed (h_c ~ u^0.67 by the
/// Moes formula at heavy loads, ~ u at light loads where the film is rigid-isoviscous,
/// docs/physics.md), which are smooth in ln u. The interpolant is the cubic through the four
/// nodes around the speed cell (the cell's nodes and one more on each side; at the ends the
/// four end nodes): error O(dx^4), about 0.94 dx^4 / 24 of the fourth derivative in the end
/// cells, 0.56 dx^4 / 24 inside, i.e. 0.24 % and 0.14 % for h ~ u at dx = ln 1.65. A cubic
/// Hermite with parabolic node slopes (C1) erred 1.4 % in h0 and h_c at light load in the end
/// cell at dx = ln 1.78 (tests/maps_speed.rs): its slopes are only O(dx^2). The weights are
/// linear in the node values, so every quantity uses one set of at most four weights per
/// speed; continuous at the nodes (kinks in the speed derivative there are harmless to the
/// dynamics, which never differentiate in speed). Three nodes: the parabola; two: linear.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedAxis {
    rpm: Vec<f64>,
    x: Vec<f64>,
    /// 1 / prod_{k != i} (x_i - x_k) of the four-node window starting at each node.
    inv_den: Vec<[f64; 4]>,
}

impl SpeedAxis {
    /// Axis over the strictly ascending speeds `rpm` (at least one).
    pub fn new(rpm: &[f64]) -> Self {
        let x: Vec<f64> = rpm.iter().map(|r| r.ln()).collect();
        let m = x.len().min(4);
        let inv_den = (0..=x.len() - m)
            .map(|first| {
                let xs = &x[first..first + m];
                let mut d = [0.0; 4];
                for (i, di) in d.iter_mut().enumerate().take(m) {
                    let mut v = 1.0;
                    for (k, &xk) in xs.iter().enumerate() {
                        if k != i {
                            v *= xs[i] - xk;
                        }
                    }
                    *di = 1.0 / v;
                }
                d
            })
            .collect();
        Self {
            rpm: rpm.to_vec(),
            x,
            inv_den,
        }
    }

    /// Speed nodes (rpm).
    pub fn nodes_rpm(&self) -> &[f64] {
        &self.rpm
    }

    /// Speed range (rpm).
    pub fn range_rpm(&self) -> (f64, f64) {
        (self.rpm[0], self.rpm[self.rpm.len() - 1])
    }

    /// Weights at `rpm` (`hint`: a speed cell to try first), or the axis range when `rpm` lies
    /// outside it: speed never clamps, a run beyond the map's speeds has no data.
    pub fn weights(&self, rpm: f64, hint: usize) -> Result<SpeedWeights, (f64, f64)> {
        let (lo, hi) = self.range_rpm();
        if !(rpm.is_finite() && rpm >= lo * (1.0 - 1e-9) && rpm <= hi * (1.0 + 1e-9)) {
            return Err((lo, hi));
        }
        let n = self.x.len();
        if n == 1 {
            return Ok(SpeedWeights::at_node(rpm, 0, 0));
        }
        let x = rpm.ln();
        let last = n - 2;
        let holds = |c: usize| c <= last && self.x[c] <= x && (x < self.x[c + 1] || c == last);
        let c = if holds(hint) {
            hint
        } else if holds(hint + 1) {
            hint + 1
        } else {
            self.x
                .partition_point(|&a| a <= x)
                .saturating_sub(1)
                .min(last)
        };
        for p in [c, c + 1] {
            if (x - self.x[p]).abs() <= 1e-9 {
                return Ok(SpeedWeights::at_node(rpm, p, c));
            }
        }
        Ok(self.at_x(rpm, c, x.clamp(self.x[c], self.x[c + 1])))
    }

    /// Weights at the fraction `tau` in [0, 1] of ln speed across speed cell `c` (blended
    /// even at its ends).
    pub fn in_cell(&self, rpm: f64, c: usize, tau: f64) -> SpeedWeights {
        self.at_x(rpm, c, self.x[c] + tau * (self.x[c + 1] - self.x[c]))
    }

    /// Lagrange weights at x = ln speed of the (up to) four nodes around speed cell `c`.
    #[inline]
    fn at_x(&self, rpm: f64, c: usize, x: f64) -> SpeedWeights {
        let n = self.x.len();
        let m = n.min(4);
        let first = c.saturating_sub(1).min(n - m);
        let xs = &self.x[first..first + m];
        let den = &self.inv_den[first];
        let mut w = [0.0; 4];
        if let Ok(xs4) = <&[f64; 4]>::try_from(xs) {
            // four nodes (every map of four speeds or more): the same products in the same
            // order as the general loop below, unrolled (it runs at every step of a run-up)
            for (i, wi) in w.iter_mut().enumerate() {
                let mut v = den[i];
                for (k, &xk) in xs4.iter().enumerate() {
                    if k != i {
                        v *= x - xk;
                    }
                }
                *wi = v;
            }
        } else {
            for (i, wi) in w.iter_mut().enumerate().take(m) {
                let mut v = den[i];
                for (k, &xk) in xs.iter().enumerate() {
                    if k != i {
                        v *= x - xk;
                    }
                }
                *wi = v;
            }
        }
        SpeedWeights {
            rpm,
            node: None,
            first,
            n: m,
            w,
            cell: c,
        }
    }
}

/// Fritsch-Carlson monotone slopes of y over x.
fn monotone_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let d: Vec<f64> = (0..n - 1)
        .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
        .collect();
    let mut m = vec![0.0; n];
    m[0] = d[0];
    m[n - 1] = d[n - 2];
    for i in 1..n - 1 {
        m[i] = if d[i - 1] * d[i] <= 0.0 {
            0.0
        } else {
            // weighted harmonic mean (Fritsch-Butland), monotone and C1
            let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            (w1 + w2) / (w1 / d[i - 1] + w2 / d[i])
        };
    }
    m
}

/// Monotone slopes of y over x for the position Hermite of mu: the Fritsch-Butland interior
/// slopes of [`monotone_slopes`] and, at the two ends, the three-point (parabolic) end slope
/// limited to keep the end cell monotone (zero against the end secant's sign, at most three
/// times the secant where the data turn), as in Fritsch & Carlson's algorithm and Moler's
/// pchip. The one-sided secant of [`monotone_slopes`] is only first order, which would leave
/// the end cells (the widest at the path's ends) with the linear interpolant's O(h^2) error.
fn position_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = monotone_slopes(x, y);
    if n < 3 {
        return m;
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if e * d0 <= 0.0 {
            0.0
        } else if d0 * d1 <= 0.0 && e.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            e
        }
    };
    let d = |i: usize| (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
    m[0] = end(x[1] - x[0], x[2] - x[1], d(0), d(1));
    m[n - 1] = end(x[n - 1] - x[n - 2], x[n - 2] - x[n - 3], d(n - 2), d(n - 3));
    m
}

/// Cubic Hermite in position on a cell of width `h` (m) at the fraction `w`, from the two
/// nodes' (value, d/dt in load) `a`, `b` and their position slopes' (value, d/dt) `pa`, `pb`
/// (per metre): the same combination for the value and for its load derivative.
#[inline(always)]
fn position_hermite(
    w: f64,
    h: f64,
    a: (f64, f64),
    b: (f64, f64),
    pa: (f64, f64),
    pb: (f64, f64),
) -> (f64, f64) {
    let v = 1.0 - w;
    let (h00, h01) = ((1.0 + 2.0 * w) * v * v, w * w * (3.0 - 2.0 * w));
    let (h10, h11) = (h * w * v * v, -h * w * w * v);
    (
        h00 * a.0 + h01 * b.0 + h10 * pa.0 + h11 * pb.0,
        h00 * a.1 + h01 * b.1 + h10 * pa.1 + h11 * pb.1,
    )
}

/// Where [`MapLookup::some`] reads: position cell `k` and the weight `ws` of its node k + 1,
/// the coefficient-set offsets `o0`, `o1` of its two columns at the load cell, the load
/// `force_n` (N), its value clamped to the load axis `fc` (N) and d t / dF `scale` (1/N).
#[derive(Debug, Clone, Copy)]
struct ReadAt {
    k: usize,
    ws: f64,
    o0: usize,
    o1: usize,
    force_n: f64,
    fc: f64,
    scale: f64,
}

/// Index i with axis[i] <= x < axis[i+1], clamped to [0, n-2].
#[inline]
fn cell(axis: &[f64], x: f64) -> usize {
    let i = axis.partition_point(|&a| a <= x);
    i.saturating_sub(1).min(axis.len() - 2)
}

impl MapLookup {
    /// View of `map` at `speed_rpm` (a speed node, or between nodes: see [`SpeedAxis`]), for
    /// the lubricated (`true`) or the dry contact (independent of speed). The map must be
    /// complete.
    pub fn new(
        map: &ContactMap,
        speed_rpm: f64,
        lubricated: bool,
        clamp: bool,
    ) -> Result<Self, MapError> {
        map.require_complete()?;
        let g = &map.grid;
        let (nl, np) = (g.loads_n.len(), g.positions_m.len());
        let axis = if lubricated {
            SpeedAxis::new(&g.speeds_rpm)
        } else {
            SpeedAxis::new(&[speed_rpm])
        };
        let ns = axis.nodes_rpm().len();
        // with several speeds the tables hold at least four nodes (zeros past the last), so
        // the blend of the time loop always runs over four with zero weights to spare
        let ns_alloc = if ns > 1 { ns.max(4) } else { 1 };
        let u: Vec<f64> = g.loads_n.iter().map(|f| f.ln()).collect();
        let mut values = vec![[0.0; NQ]; ns_alloc * nl * np];
        for i in 0..ns {
            for k in 0..np {
                for j in 0..nl {
                    let v = &mut values[(i * np + k) * nl + j];
                    if lubricated {
                        let at = |q: usize| map.tdc[q][g.flat(i, j, k)];
                        v[H0] = at(0);
                        v[COMPLIANCE] = at(1);
                        v[H_C] = at(2);
                        v[H_MIN] = at(3);
                        v[H_UP] = at(4);
                        v[MU] = at(5);
                        v[P_MAX] = at(6);
                        v[SQUEEZE] = at(7);
                        v[DYNAMIC_COMPLIANCE] = at(8);
                    } else {
                        let di = j * np + k;
                        v[H0] = map.ddc[0][di];
                        v[COMPLIANCE] = map.ddc[1][di];
                        v[P_MAX] = map.ddc[2][di];
                    }
                }
            }
        }
        // the position slopes of mu per speed and load node (zero on the dry map)
        for i in 0..ns {
            for j in 0..nl {
                let row: Vec<f64> = (0..np).map(|k| values[(i * np + k) * nl + j][MU]).collect();
                for (k, m) in position_slopes(&g.positions_m, &row)
                    .into_iter()
                    .enumerate()
                {
                    values[(i * np + k) * nl + j][MU_S] = m;
                }
            }
        }
        let mut slopes = vec![[0.0; NQ]; ns_alloc * nl * np];
        for i in 0..ns {
            for k in 0..np {
                let o = (i * np + k) * nl;
                for q in 0..NQ {
                    let col: Vec<f64> = (0..nl).map(|j| values[o + j][q]).collect();
                    let m = if q == H0 {
                        // exact: dh0/du = F dh0/dF
                        (0..nl)
                            .map(|j| g.loads_n[j] * values[o + j][COMPLIANCE])
                            .collect()
                    } else {
                        monotone_slopes(&u, &col)
                    };
                    for j in 0..nl {
                        slopes[o + j][q] = m[j];
                    }
                }
            }
        }
        let range = (u[0].exp(), u[u.len() - 1].exp());
        let inv_h: Vec<f64> = u.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let mut coef = vec![[0.0; 4]; ns_alloc * np * (nl - 1) * NQ];
        for i in 0..ns_alloc {
            for k in 0..np {
                let o = (i * np + k) * nl;
                for j in 0..nl - 1 {
                    let h = u[j + 1] - u[j];
                    let (va, vb) = (&values[o + j], &values[o + j + 1]);
                    let (sa, sb) = (&slopes[o + j], &slopes[o + j + 1]);
                    for q in 0..NQ {
                        let (a, b) = (va[q], vb[q]);
                        let (ma, mb) = (sa[q] * h, sb[q] * h);
                        coef[((k * (nl - 1) + j) * NQ + q) * ns_alloc + i] = [
                            a,
                            ma,
                            3.0 * (b - a) - 2.0 * ma - mb,
                            2.0 * (a - b) + ma + mb,
                        ];
                    }
                }
            }
        }
        let f_nodes = g.loads_n.clone();
        let inv_df = f_nodes.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let mut out = Self {
            range,
            coef: coef.into(),
            nsc: ns_alloc,
            inv_h,
            f_nodes,
            inv_df,
            u0: u[0],
            cells_per_u: (nl - 1) as f64 / (u[nl - 1] - u[0]),
            cell_memo: std::cell::Cell::new([(f64::NAN, 0, 0.0); 2]),
            u,
            s: g.positions_m.clone(),
            values: values.into(),
            slopes: slopes.into(),
            clamp,
            lubricated,
            speed: SpeedWeights::at_node(axis.nodes_rpm()[0], 0, 0),
            axis,
            vstride: np * nl,
            frozen: None,
        };
        out.set_speed_rpm(speed_rpm)?;
        Ok(out)
    }

    /// Move the view to pinion speed `rpm`: O(1), no allocation, for every time step of a
    /// run with varying speed. An error names the speed and the map's range (speed never
    /// clamps, `maps.clamp` applies to load and position only). The dry contact does not
    /// depend on speed: any finite positive speed is accepted.
    #[inline]
    pub fn set_speed_rpm(&mut self, rpm: f64) -> Result<(), MapError> {
        if rpm.to_bits() == self.speed.rpm.to_bits() {
            return Ok(());
        }
        if !self.lubricated {
            if !(rpm.is_finite() && rpm > 0.0) {
                return Err(MapError::SpeedOutOfRange {
                    value: rpm,
                    min: 0.0,
                    max: f64::INFINITY,
                });
            }
            self.speed.rpm = rpm;
            return Ok(());
        }
        self.speed = self
            .axis
            .weights(rpm, self.speed.cell)
            .map_err(|(min, max)| MapError::SpeedOutOfRange {
                value: rpm,
                min,
                max,
            })?;
        Ok(())
    }

    /// Current pinion speed (rpm).
    #[inline]
    pub fn speed_rpm(&self) -> f64 {
        self.speed.rpm
    }

    /// Interpolation weights at the current speed.
    #[inline]
    pub fn speed_weights(&self) -> &SpeedWeights {
        &self.speed
    }

    /// The speed axis (for the dry contact: one node, the construction speed).
    pub fn speed_axis(&self) -> &SpeedAxis {
        &self.axis
    }

    /// Load range (N).
    #[inline]
    pub fn load_range_n(&self) -> (f64, f64) {
        self.range
    }

    /// Whether lookups outside the map clamp (true) or fail (false).
    pub fn clamps(&self) -> bool {
        self.clamp
    }

    /// Position range (m).
    pub fn position_range_m(&self) -> (f64, f64) {
        (self.s[0], self.s[self.s.len() - 1])
    }

    /// Hermite value and d/du of quantity `q` along the load column `k` at cell `j` of speed
    /// node `i`.
    #[inline]
    fn column(&self, i: usize, k: usize, j: usize, t: f64, h: f64, q: usize) -> (f64, f64) {
        let nl = self.u.len();
        let o = i * self.vstride + k * nl;
        let (a, b) = (&self.values[o + j], &self.values[o + j + 1]);
        let (ma, mb) = (self.slopes[o + j][q] * h, self.slopes[o + j + 1][q] * h);
        let (t2, t3) = (t * t, t * t * t);
        let v = (2.0 * t3 - 3.0 * t2 + 1.0) * a[q]
            + (t3 - 2.0 * t2 + t) * ma
            + (-2.0 * t3 + 3.0 * t2) * b[q]
            + (t3 - t2) * mb;
        let d = ((6.0 * t2 - 6.0 * t) * a[q]
            + (3.0 * t2 - 4.0 * t + 1.0) * ma
            + (-6.0 * t2 + 6.0 * t) * b[q]
            + (3.0 * t2 - 2.0 * t) * mb)
            / h;
        (v, d)
    }

    /// [`Self::column`] at the current speed.
    #[inline]
    fn column_at_speed(&self, k: usize, j: usize, t: f64, h: f64, q: usize) -> (f64, f64) {
        let sp = &self.speed;
        match sp.node {
            Some(i) => self.column(i, k, j, t, h, q),
            None => {
                let (mut v, mut d) = (0.0, 0.0);
                for m in 0..sp.n {
                    let (a, b) = self.column(sp.first + m, k, j, t, h, q);
                    v += sp.w[m] * a;
                    d += sp.w[m] * b;
                }
                (v, d)
            }
        }
    }

    /// All quantities at load `force_n` (N) and position `s_m` (m), at the current speed.
    pub fn sample(&self, force_n: f64, s_m: f64) -> Result<ContactSample, MapError> {
        let (fmin, fmax) = self.load_range_n();
        let (smin, smax) = self.position_range_m();
        let tol = 1e-12;
        let s_inside = (smin - tol..=smax + tol).contains(&s_m);
        if !s_inside && !self.clamp {
            return Err(MapError::OutOfRange {
                quantity: "mesh position s (m)",
                value: s_m,
                min: smin,
                max: smax,
            });
        }
        let f_inside = (fmin * (1.0 - tol)..=fmax * (1.0 + tol)).contains(&force_n);
        if !f_inside && !self.clamp {
            return Err(MapError::OutOfRange {
                quantity: "tooth load (N)",
                value: force_n,
                min: fmin,
                max: fmax,
            });
        }
        if !force_n.is_finite() || !s_m.is_finite() {
            return Err(MapError::OutOfRange {
                quantity: "tooth load (N)",
                value: force_n,
                min: fmin,
                max: fmax,
            });
        }
        let sc = s_m.clamp(smin, smax);
        let k = cell(&self.s, sc);
        let ws = (sc - self.s[k]) / (self.s[k + 1] - self.s[k]);
        let fc = force_n.clamp(fmin, fmax);
        let u = fc.ln();
        let j = cell(&self.u, u);
        let h = self.u[j + 1] - self.u[j];
        let t = ((u - self.u[j]) / h).clamp(0.0, 1.0);
        let mut out = [0.0; NQ];
        let mut dout = [0.0; NQ];
        for q in [H0, H_C, H_MIN, H_UP, MU, P_MAX, SQUEEZE, DYNAMIC_COMPLIANCE] {
            let (v0, d0) = self.column_at_speed(k, j, t, h, q);
            let (v1, d1) = self.column_at_speed(k + 1, j, t, h, q);
            if q == MU {
                // cubic Hermite in position (see `MU_S`)
                let (v, d) = position_hermite(
                    ws,
                    self.s[k + 1] - self.s[k],
                    (v0, d0),
                    (v1, d1),
                    self.column_at_speed(k, j, t, h, MU_S),
                    self.column_at_speed(k + 1, j, t, h, MU_S),
                );
                out[q] = v;
                dout[q] = d / fc;
                continue;
            }
            out[q] = v0 + ws * (v1 - v0);
            dout[q] = (d0 + ws * (d1 - d0)) / fc; // d/dF = (d/du)/F
        }
        let mut h0 = out[H0];
        let mut compliance = dout[H0];
        let mut dmu = dout[MU];
        if force_n != fc {
            // outside the load axis (clamping): continue h0 linearly with the edge
            // compliance, hold the other quantities at their edge values
            h0 += compliance * (force_n - fc);
            dmu = 0.0;
        }
        if force_n < fmin && compliance <= 0.0 {
            compliance = f64::MIN_POSITIVE;
        }
        // the map stores the signed friction coefficient (smooth); users get |mu| (eq. 18)
        let mu_sign = if out[MU] < 0.0 { -1.0 } else { 1.0 };
        Ok(ContactSample {
            h0_m: h0,
            compliance_m_per_n: compliance,
            h_c_m: out[H_C],
            h_min_m: out[H_MIN],
            h_c_upper_m: out[H_UP],
            mu: out[MU].abs(),
            dmu_df_per_n: mu_sign * dmu,
            p_max_pa: out[P_MAX],
            squeeze_damping_n_s_per_m: out[SQUEEZE],
            dynamic_compliance_m_per_n: out[DYNAMIC_COMPLIANCE],
        })
    }
}

impl MapLookup {
    /// Position axis (m).
    pub fn positions_m(&self) -> &[f64] {
        &self.s
    }

    /// Number of load nodes.
    pub fn load_nodes(&self) -> usize {
        self.u.len()
    }

    /// Load (N), value and d/dF of quantity `q` at load node `j` of position node `k`, at the
    /// current speed.
    #[inline]
    pub fn node(&self, k: usize, j: usize, q: usize) -> (f64, f64, f64) {
        let nl = self.u.len();
        let f = self.u[j].exp();
        let at = |i: usize| {
            let o = i * self.vstride + k * nl + j;
            (self.values[o][q], self.slopes[o][q])
        };
        let (v, m) = match self.speed.node {
            Some(i) => at(i),
            None => (self.speed.blend(|i| at(i).0), self.speed.blend(|i| at(i).1)),
        };
        (f, v, m / f)
    }

    /// Position cell of `s_m` (clamped to the axis): index k and weight of node k + 1. The
    /// two most recent answers are remembered (the two tooth pairs of a step ask repeatedly).
    #[inline(always)]
    pub fn position_cell(&self, s_m: f64) -> (usize, f64) {
        let memo = self.cell_memo.get();
        if memo[0].0 == s_m {
            return (memo[0].1, memo[0].2);
        }
        if memo[1].0 == s_m {
            return (memo[1].1, memo[1].2);
        }
        self.position_cell_search(s_m)
    }

    /// The search behind [`Self::position_cell`] when `s_m` is not remembered.
    #[cold]
    #[inline(never)]
    fn position_cell_search(&self, s_m: f64) -> (usize, f64) {
        let memo = self.cell_memo.get();
        let (smin, smax) = self.position_range_m();
        let sc = s_m.clamp(smin, smax);
        // the pairs move by a fraction of a cell per step: try the remembered cells and their
        // right neighbours first (the same cell as `cell` finds: s[k] <= sc < s[k + 1], the
        // last cell closed)
        let last = self.s.len() - 2;
        let holds = |k: usize| k <= last && self.s[k] <= sc && (sc < self.s[k + 1] || k == last);
        let mut k = usize::MAX;
        for (ms, mk, _) in memo {
            if !ms.is_nan() {
                if holds(mk) {
                    k = mk;
                    break;
                }
                if holds(mk + 1) {
                    k = mk + 1;
                    break;
                }
            }
        }
        if k == usize::MAX {
            k = cell(&self.s, sc);
        }
        let w = (sc - self.s[k]) / (self.s[k + 1] - self.s[k]);
        self.cell_memo.set([(s_m, k, w), memo[0]]);
        (k, w)
    }

    /// Load cell j of `force_n` (clamped to the load axis) and the fraction t in [0, 1] of F
    /// across it, linear in F: for tables kept on the map's load nodes that the time loop
    /// reads once per step and pair (no logarithm; a bisection of the load nodes).
    #[inline(always)]
    pub fn load_fraction(&self, force_n: f64) -> (usize, f64) {
        let j = cell(&self.f_nodes, force_n);
        (
            j,
            ((force_n - self.f_nodes[j]) * self.inv_df[j]).clamp(0.0, 1.0),
        )
    }

    /// Load cell j of u = ln F, the same as `cell(&self.u, u)`: a first guess from the
    /// (geometric) load axis, corrected by walking to the cell that holds u.
    #[inline(always)]
    fn load_cell(&self, u: f64) -> usize {
        let last = self.u.len() - 2;
        let mut j = (((u - self.u0) * self.cells_per_u).max(0.0) as usize).min(last);
        while j > 0 && self.u[j] > u {
            j -= 1;
        }
        while j < last && self.u[j + 1] <= u {
            j += 1;
        }
        j
    }

    /// Blend the cubics of [`Self::some`] once at the current speed, for a run that stays at
    /// it: [`Self::some`] then reads one set per cell, as at a speed node, instead of blending
    /// four at every call (the blend is the same sum in the same order, so the answers are the
    /// same bits). Nothing to do at a node speed or on a one-speed map; a later speed change
    /// goes back to blending. Costs one blend of the table's time-loop quantities (callgrind:
    /// about a tenth of a revolution's instructions on an 89 x 121 map).
    pub fn freeze_speed(&mut self) {
        if self.speed.node.is_some() || self.nsc == 1 {
            self.frozen = None;
            return;
        }
        let cells = self.coef.len() / self.nsc;
        let mut table = vec![[0.0; 4]; cells];
        // only the quantities `some` is asked for in the time loop (the others stay zero)
        for base in (0..cells).step_by(NQ) {
            for q in [H0, H_C, MU, MU_S, SQUEEZE, DYNAMIC_COMPLIANCE] {
                table[base + q] = self.blended_one(base + q);
            }
        }
        self.frozen = Some((self.speed.rpm.to_bits(), table.into()));
    }

    /// The speed-blended cubic of coefficient set `c` (an index into `coef` without the speed
    /// node): sum_m w_m c_m over four nodes in the order m = 0..3 (the tables are padded), the
    /// one sum `some` and `freeze_speed` both use. Not remembered: a two-entry memo per
    /// quantity (valid until the weights change) measured slower than this blend of 16
    /// adjacent numbers, under a run-up (new weights every step: +3.9 % per revolution) and
    /// even at a constant off-node speed (+6 % per step): callgrind, the probes of
    /// tests/maps_speed.rs.
    #[inline(always)]
    fn blended_one(&self, c: usize) -> [f64; 4] {
        let sp = &self.speed;
        let b = c * self.nsc + sp.first;
        let a: &[[f64; 4]; 4] = self.coef[b..b + 4].try_into().expect("four nodes");
        let mut v = [0.0; 4];
        for m in 0..4 {
            for r in 0..4 {
                v[r] += sp.w[m] * a[m][r];
            }
        }
        v
    }

    /// Values and d/dF of the quantities `qs` (H0, H_C, MU, SQUEEZE, DYNAMIC_COMPLIANCE) at
    /// (`force_n`, `s_m`) and the current speed, both clamped to the map (h0 continues
    /// linearly in load with its edge slope): the time loop's cheap path, one logarithm and
    /// two Horner cubics per quantity (four for mu, whose position interpolant is the cubic
    /// Hermite of [`Self::sample`]; between speed nodes the cubics' coefficients are first
    /// blended over the speed nodes). Range checks are the caller's ([`Self::sample`] does
    /// them).
    #[inline(always)]
    pub fn some<const N: usize>(&self, force_n: f64, s_m: f64, qs: [usize; N]) -> [(f64, f64); N] {
        let (k, ws) = self.position_cell(s_m);
        let (fmin, fmax) = self.range;
        let fc = force_n.clamp(fmin, fmax);
        let u = fc.ln();
        let j = self.load_cell(u);
        let inv_h = self.inv_h[j];
        let t = ((u - self.u[j]) * inv_h).clamp(0.0, 1.0);
        // d/dF = (d/dt) / (h F)
        let scale = inv_h / fc;
        let nc = self.u.len() - 1;
        let horner = |c: &[f64; 4]| {
            (
                c[0] + t * (c[1] + t * (c[2] + t * c[3])),
                c[1] + t * (2.0 * c[2] + t * (3.0 * c[3])),
            )
        };
        let (o0, o1) = ((k * nc + j) * NQ, ((k + 1) * nc + j) * NQ);
        // the node test outside the loop over the quantities, so that the node path (every
        // constant-speed run) stays the short loop it was before the speed axis
        let frozen = match &self.frozen {
            Some((bits, table)) if *bits == self.speed.rpm.to_bits() => Some(table),
            _ => None,
        };
        let at = ReadAt {
            k,
            ws,
            o0,
            o1,
            force_n,
            fc,
            scale,
        };
        match (self.speed.node, frozen) {
            (Some(i), _) => {
                let nsc = self.nsc;
                self.some_with(qs, at, |c| horner(&self.coef[c * nsc + i]))
            }
            (None, Some(table)) => {
                // `freeze_speed` blends these only
                debug_assert!(qs
                    .iter()
                    .all(|q| matches!(*q, H0 | H_C | MU | SQUEEZE | DYNAMIC_COMPLIANCE)));
                self.some_with(qs, at, |c| horner(&table[c]))
            }
            (None, None) => self.some_with(qs, at, |c| horner(&self.blended_one(c))),
        }
    }

    /// The position step of [`Self::some`] at `at`: `cubic(c)` gives (value, d/dt) of
    /// coefficient set `c` at the load fraction; linear in position, except mu (cubic
    /// Hermite, `MU_S`). Value and d/dF; beyond the load axis h0 continues linearly and the
    /// other derivatives are zero.
    #[inline(always)]
    fn some_with<const N: usize>(
        &self,
        qs: [usize; N],
        at: ReadAt,
        cubic: impl Fn(usize) -> (f64, f64),
    ) -> [(f64, f64); N] {
        let (ws, scale) = (at.ws, at.scale);
        let mut out = [(0.0, 0.0); N];
        for (o, &q) in out.iter_mut().zip(qs.iter()) {
            let ((v0, d0), (v1, d1)) = (cubic(at.o0 + q), cubic(at.o1 + q));
            let (mut v, d) = if q == MU {
                let (v, d) = position_hermite(
                    ws,
                    self.s[at.k + 1] - self.s[at.k],
                    (v0, d0),
                    (v1, d1),
                    cubic(at.o0 + MU_S),
                    cubic(at.o1 + MU_S),
                );
                (v, d * scale)
            } else {
                (v0 + ws * (v1 - v0), (d0 + ws * (d1 - d0)) * scale)
            };
            if q == H0 {
                v += d * (at.force_n - at.fc);
            }
            *o = (
                v,
                if at.force_n == at.fc || q == H0 {
                    d
                } else {
                    0.0
                },
            );
        }
        out
    }
}
