//! Newton-GMRES solver of the coupled Reynolds / film / load equations (eqs. 14-16, 19).
//!
//! Dimensionless variables (Venner & Lubrecht) with reference scales `(b_r, p_r, R_r, w_r)`
//! (Hertz values of a reference load): `X = x/b_r`, `P = p/p_r`, `H = h R_r/b_r^2`.
//! * Reynolds (eq. 14 divided by `12 u_e`, backward Euler in time):
//!   `d/dX(eps dP/dX) - d(rho H)/dX - beta (rho H - (rho H)_old) = 0`, with
//!   `eps = rho H^3/(eta* lambda)`, `lambda = 12 eta0 u_e R_r^2/(b_r^3 p_r)`,
//!   `beta = b_r/(u_e dt)` (0 for steady); flux form, face `eps` = mean of nodes, upwind wedge.
//! * Film (eq. 15): `H = Hc + (R_r/R) X^2/2 - (1/pi) sum_j K_{|i-j|} P_j`; `Hc` absorbs `h0` and
//!   the `x0` term: `h0 = -(b_r^2/R_r)[Hc + (1/pi) ln(b_r/x0) sum_j P_j dX]`.
//! * Load (eq. 16): `sum_j P_j dX = (pi/2) w/w_r`.
//!
//! Newton unknowns are `(P_i, H_i)` interleaved; the elastic rows are replaced by their second
//! difference in `i` (near-banded, Hughes et al. 2000) plus one slope row, and `Hc` is
//! eliminated through the film equation at node 0. The exact Jacobian is applied matrix-free
//! (DC-FFT for the elastic part) inside right-preconditioned GMRES.

use super::band::BandLu;
use super::dry::DryGrid;
use super::kernel::{strip_log_integral, ElasticKernel};
use super::reference;
use super::rheology::{eyring_flow_factor, eyring_lower_surface_stress};
use super::{ContactInput, EhlError, EhlSolution, Lubricant, SolverSettings, Upwind};
use std::f64::consts::PI;

const H_FLOOR: f64 = 1e-9;
/// Relative (preconditioned) tolerance of the inner GMRES solves of Newton steps.
const LIN_TOL: f64 = 1e-4;
/// Transient steps: inner tolerance
/// `min(TRANSIENT_LIN_TOL, max(TRANSIENT_FORCING eps_p, TRANSIENT_TARGET_FORCING tol_p/eps_p))`
/// with `eps_p` the last relative pressure update: a forcing term proportional to the Newton
/// step while the update is large (keeps the local convergence superlinear; steady solves
/// use `1e-2 eps_p`, at most `LIN_TOL`), loosened near convergence, where the step only has
/// to be accurate relative to the eq. 19 tolerance (an update of `eps_p` solved to relative
/// `eta` leaves an error `eta eps_p`, and `eta >= 0.03 tol_p/eps_p` is what that needs;
/// the former `0.3 eps_p` solved the last, ~1e-5 steps to 1e-5..1e-6 for nothing). Why
/// looser than steady: the warm-started step's Newton iteration is limited by the pressure
/// spike and the cavitation front (contraction ~0.2-0.8 per step even with exact linear
/// solves), so solving each linearisation to 1e-7 bought nothing. The error this leaves in
/// the final iterate is the relative linear residual times the last update, below
/// `TRANSIENT_LIN_TOL * tol_p` = 1e-8 relative: far inside eq. 19's 1e-5.
/// (The loose tolerance relies on the exact-active-set preconditioner of [`LowRank`]: with
/// a preconditioner lagging the active set, its residual does not measure the error.)
/// Measured at the pitch point (dt = 1e-5 s, N = 1024), Newton / GMRES iterations over 30
/// steps of a sinusoidal load history (0.7 rad per step), 1 % amplitude: 115 / 1161 with the
/// former `1e-2 eps_p` (at most 1e-4), 101 / 770 with `0.3 eps_p` and the lagged
/// preconditioner, 108 / 830 with this and the low-rank updates (in 70 % of the time);
/// 5 % amplitude 274 / 2090 -> 243 / 2081. The bench step: 5 / 36 -> 5 / 27. (The count of a
/// single step is chaotic in round-off.)
const TRANSIENT_FORCING: f64 = 0.3;
const TRANSIENT_TARGET_FORCING: f64 = 0.03;
const TRANSIENT_LIN_TOL: f64 = 1e-3;
/// A transient step regrids when (current Hertz b)/(state's grid b) leaves this range.
const REGRID_LO: f64 = 0.6;
const REGRID_HI: f64 = 1.3;
/// In transient steps the banded factorisation is kept while the active set differs from the
/// one it was built for in at most this many nodes: the Reynolds rows of those nodes are
/// corrected by a low-rank (Woodbury) update ([`LowRank`]), one extra band solve per newly
/// changed node instead of a refactorisation (the cavitation front moves 1-2 nodes per Newton
/// step) ...
const WB_MAX: usize = 8;
/// ... and while the last linear solve needed at most this many GMRES iterations (the other
/// rows keep the Jacobian values of the factorisation; a factorisation costs about five
/// GMRES iterations). Over the histories of [`TRANSIENT_FORCING`] 13 did better than 10,
/// 16 or 25 (which let GMRES grow to 30-40 % more iterations).
const PREC_SLOW_GMRES: usize = 13;
/// The same for steady solves and transient retries (which refactor on every active-set
/// change anyway).
const PREC_SLOW_GMRES_STRICT: usize = 25;
/// Nested iteration stops halving the grid below this many nodes.
const COARSEST: usize = 96;

/// Reference scales of a (sequence of) solve(s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scales {
    pub(crate) b: f64,
    pub(crate) ph: f64,
    pub(crate) r: f64,
    pub(crate) w: f64,
}

impl Scales {
    fn of(c: &ContactInput) -> Self {
        let w = c.w_n_per_m();
        Self {
            b: c.hertz_b_m(),
            ph: c.hertz_p_pa(),
            r: c.r_eq_m,
            w,
        }
    }
    fn h_scale(&self) -> f64 {
        self.b * self.b / self.r
    }
}

/// Previous time level of a transient sequence (eq. 14's `d(rho_e h)/dt` term) plus the
/// warm-start data. Obtain one from [`EhlSolution::transient_state`]; the grid scale (the Hertz
/// half-width of the load it was created at) is kept until the load changes the Hertz width by
/// more than a factor 0.6-1.3, then the state is remapped.
#[derive(Debug, Clone)]
pub struct TransientState {
    pub(crate) sc: Scales,
    pub(crate) x_in: f64,
    pub(crate) x_out: f64,
    pub(crate) p: Vec<f64>,
    pub(crate) hc: f64,
    pub(crate) q: Vec<f64>,
    pub(crate) h0_m: f64,
    pub(crate) time_s: f64,
    /// Equivalent radius (m) at this time level (the film's x^2/2R term).
    pub(crate) r_now: f64,
}

impl TransientState {
    /// Rigid-body approach `h0` (m) at this time level.
    pub fn h0_m(&self) -> f64 {
        self.h0_m
    }
    /// Accumulated time (s) since the state was created from a steady solution.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
    /// Number of grid nodes.
    pub fn nodes(&self) -> usize {
        self.p.len()
    }
    /// Grid reference half-width (m).
    pub fn reference_b_m(&self) -> f64 {
        self.sc.b
    }
    /// `rho_e h` per node (kg/m^2).
    pub fn rho_h_kg_m2(&self, rho0_kg_m3: f64) -> Vec<f64> {
        let hs = self.sc.h_scale();
        self.q.iter().map(|q| q * hs * rho0_kg_m3).collect()
    }
}

struct Problem<'a> {
    sc: Scales,
    geo: f64,
    load: f64,
    lambda: f64,
    beta: f64,
    q_old: Option<&'a [f64]>,
    lub: &'a Lubricant,
    us_abs: f64,
    tau0: f64,
    /// Ree-Eyring with finite `tau0`: the face flow factor `Phi(S, t)` of `ehl::rheology`.
    eyring: bool,
    /// `t = kappa H dP/dX` (`t = h (dp/dx)/(2 tau0)` in dimensionless variables).
    kappa: f64,
    u_e: f64,
}

impl<'a> Problem<'a> {
    fn new(c: &ContactInput, lub: &'a Lubricant, sc: Scales) -> Self {
        let u_e = c.u_entrain_m_s();
        Self {
            sc,
            geo: sc.r / c.r_eq_m,
            load: 0.5 * PI * c.w_n_per_m() / sc.w,
            lambda: 12.0 * lub.eta0_pa_s * u_e * sc.r * sc.r / (sc.b.powi(3) * sc.ph),
            beta: 0.0,
            q_old: None,
            lub,
            us_abs: c.u_slide_m_s().abs(),
            tau0: lub.tau0_pa(),
            eyring: lub.tau0_pa().is_finite(),
            kappa: sc.h_scale() * sc.ph / (2.0 * lub.tau0_pa() * sc.b),
            u_e,
        }
    }
}

/// Restarted GMRES with left preconditioning (Saad, alg. 9.4, Givens rotations).
#[derive(Debug)]
struct Gmres {
    n: usize,
    m: usize,
    v: Vec<f64>,
    hm: Vec<f64>,
    cs: Vec<f64>,
    sn: Vec<f64>,
    g: Vec<f64>,
    y: Vec<f64>,
    w: Vec<f64>,
    z: Vec<f64>,
}

impl Gmres {
    fn new(n: usize, m: usize) -> Self {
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
    fn solve(
        &mut self,
        b: &[f64],
        x: &mut [f64],
        rtol: f64,
        max_it: usize,
        mut matvec: impl FnMut(&[f64], &mut [f64]),
        mut prec: impl FnMut(&[f64], &mut [f64]),
    ) -> (usize, f64) {
        let n = self.n;
        let m = self.m;
        x.fill(0.0);
        let mut total = 0;
        let mut first = true;
        let mut bnorm = 0.0;
        let mut rel;
        loop {
            // r = M^-1 (b - A x)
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
            rel = beta / bnorm;
            if rel <= rtol || total >= max_it || !beta.is_finite() {
                return (total, rel);
            }
            self.v[..n].iter_mut().for_each(|t| *t /= beta);
            self.g.fill(0.0);
            self.g[0] = beta;
            let mut k = 0;
            for j in 0..m {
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
                total += 1;
                k = j + 1;
                rel = self.g[j + 1].abs() / bnorm;
                if rel <= rtol || total >= max_it || hn == 0.0 {
                    break;
                }
            }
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
            if rel <= rtol || total >= max_it {
                return (total, rel);
            }
        }
    }
}

/// Linear interpolation of (xs, ys) at the points xt (clamped at the ends).
fn interpolate(xs: &[f64], ys: &[f64], xt: &[f64], out: &mut [f64]) {
    let n = xs.len();
    let dx = (xs[n - 1] - xs[0]) / (n - 1) as f64;
    for (o, &x) in out.iter_mut().zip(xt) {
        let t = ((x - xs[0]) / dx).clamp(0.0, (n - 1) as f64);
        let i = (t.floor() as usize).min(n - 2);
        let f = t - i as f64;
        *o = ys[i] * (1.0 - f) + ys[i + 1] * f;
    }
}

fn argmax(a: &[f64]) -> usize {
    let mut k = 0;
    for (i, v) in a.iter().enumerate() {
        if *v > a[k] {
            k = i;
        }
    }
    k
}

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

/// Reusable solver workspace: grid, DC-FFT plans, Jacobian/preconditioner storage and Krylov
/// basis are allocated once in [`EhlWorkspace::new`]; subsequent solves do not reallocate
/// (except the returned solution vectors). One workspace per thread.
#[derive(Debug)]
pub struct EhlWorkspace {
    pub(crate) s: SolverSettings,
    pub(crate) n: usize,
    pub(crate) dx: f64,
    pub(crate) x: Vec<f64>,
    pub(crate) kern: ElasticKernel,
    dd: Vec<f64>,
    v2p: Vec<f64>,
    pub(crate) p: Vec<f64>,
    pub(crate) h: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) hc: f64,
    eps: Vec<f64>,
    eps_p: Vec<f64>,
    eps_h: Vec<f64>,
    /// Nodal Eyring sliding parameter `S = eta |u_s|/(tau0 h)` and its P, H derivatives.
    es: Vec<f64>,
    es_p: Vec<f64>,
    es_h: Vec<f64>,
    /// Face fluxes `eps_f Phi_f (P_{i+1} - P_i)` and their derivatives by (P_i, P_{i+1},
    /// H_i, H_{i+1}).
    fx: Vec<[f64; 5]>,
    q: Vec<f64>,
    q_p: Vec<f64>,
    q_h: Vec<f64>,
    res: Vec<f64>,
    active: Vec<bool>,
    jp: Vec<[f64; 4]>,
    jh: Vec<[f64; 4]>,
    band: BandLu,
    /// Reynolds rows the band matrix was built with (for the low-rank active-set updates).
    prec_jp: Vec<[f64; 4]>,
    prec_jh: Vec<[f64; 4]>,
    lr: LowRank,
    rhs: Vec<f64>,
    sol: Vec<f64>,
    pub(crate) tp: Vec<f64>,
    pub(crate) ty: Vec<f64>,
    gm: Gmres,
    /// Next coarser grid (half the nodes) for nested iteration.
    coarse: Option<Box<EhlWorkspace>>,
    /// Cumulative inner GMRES iterations since creation (diagnostics; may be reset by the caller).
    pub last_linear_iterations: usize,
    last_eps: (f64, f64),
    /// The banded preconditioner may be reused (transient sequences only; steady solves
    /// invalidate it so that their results do not depend on the call history).
    prec_valid: bool,
    prec_active: Vec<bool>,
    prec_scales: Option<Scales>,
    /// Refactor the preconditioner on every active-set change (set for transient retries).
    strict_prec: bool,
    /// Dry-contact grid (created on the first dry solve).
    dry: Option<Box<DryGrid>>,
}

impl EhlWorkspace {
    /// Allocate for the given settings (validated).
    pub fn new(s: &SolverSettings) -> Result<Self, EhlError> {
        s.validate()?;
        let n = s.nodes;
        let dx = (s.x_out_over_b - s.x_in_over_b) / (n - 1) as f64;
        let x: Vec<f64> = (0..n).map(|i| s.x_in_over_b + i as f64 * dx).collect();
        let kern = ElasticKernel::new(n, dx, 1.0);
        let m = s.precond_band.min(n - 1);
        let dd: Vec<f64> = (0..=m)
            .map(|k| {
                let k = k as f64;
                (strip_log_integral(k + 1.0) - 2.0 * strip_log_integral(k)
                    + strip_log_integral(k - 1.0))
                    / PI
            })
            .collect();
        let kc = kern.coefficients();
        let v2p: Vec<f64> = (0..n).map(|j| (kc[n - 1 - j] - kc[j]) / PI).collect();
        let kl = (2 * m + 1).max(4);
        let ku = (2 * m).max(3);
        Ok(Self {
            s: *s,
            n,
            dx,
            x,
            kern,
            dd,
            v2p,
            p: vec![0.0; n],
            h: vec![0.0; n],
            y: vec![0.0; n],
            hc: 0.0,
            eps: vec![0.0; n],
            eps_p: vec![0.0; n],
            eps_h: vec![0.0; n],
            es: vec![0.0; n],
            es_p: vec![0.0; n],
            es_h: vec![0.0; n],
            fx: vec![[0.0; 5]; n],
            q: vec![0.0; n],
            q_p: vec![0.0; n],
            q_h: vec![0.0; n],
            res: vec![0.0; n],
            active: vec![false; n],
            jp: vec![[0.0; 4]; n],
            jh: vec![[0.0; 4]; n],
            band: BandLu::new(2 * n, kl, ku),
            prec_jp: vec![[0.0; 4]; n],
            prec_jh: vec![[0.0; 4]; n],
            lr: LowRank::new(n),
            rhs: vec![0.0; 2 * n],
            sol: vec![0.0; 2 * n],
            tp: vec![0.0; n],
            ty: vec![0.0; n],
            gm: Gmres::new(2 * n, 40),
            coarse: if n >= 2 * COARSEST {
                Some(Box::new(EhlWorkspace::new(&SolverSettings {
                    nodes: n / 2,
                    sensitivities: false,
                    ..*s
                })?))
            } else {
                None
            },
            last_linear_iterations: 0,
            last_eps: (f64::NAN, f64::NAN),
            prec_valid: false,
            prec_active: vec![false; n],
            prec_scales: None,
            strict_prec: false,
            dry: None,
        })
    }

    /// The dry-contact grid (same node count), allocated on first use.
    pub(crate) fn dry_grid(&mut self) -> &mut DryGrid {
        let n = self.n;
        self.dry.get_or_insert_with(|| Box::new(DryGrid::new(n)))
    }

    /// The settings this workspace was built for.
    pub fn settings(&self) -> &SolverSettings {
        &self.s
    }

    /// Steady solution of eqs. 14-16 with Reynolds cavitation, converged to eq. 19.
    pub fn solve_steady(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
    ) -> Result<EhlSolution, EhlError> {
        c.validate(true)?;
        lub.validate()?;
        let sc = Scales::of(c);
        let pr = Problem::new(c, lub, sc);
        let iters = self.solve_fresh(c, &pr)?;
        self.finish(c, &pr, iters, self.s.sensitivities, 0.0)
    }

    /// Steady solve warm-started from a previous solution's state (same grid). Useful when
    /// sweeping a map: neighbouring operating points converge in a few Newton steps.
    pub fn solve_steady_from(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
        start: &TransientState,
    ) -> Result<EhlSolution, EhlError> {
        c.validate(true)?;
        lub.validate()?;
        self.check_state(start)?;
        let sc = Scales::of(c);
        let pr = Problem::new(c, lub, sc);
        // rescale the start pressure to the new reference (same X grid in units of b)
        let fac = start.sc.ph / sc.ph;
        for (p, ps) in self.p.iter_mut().zip(start.p.iter()) {
            *p = ps * fac;
        }
        let mut it = 0;
        self.init_hc_moes(c, &pr);
        match self.newton(&pr, self.s.max_iter, &mut it) {
            Ok(_) => self.finish(c, &pr, it, self.s.sensitivities, 0.0),
            Err(_) => {
                let more = self.solve_fresh(c, &pr)?;
                self.finish(c, &pr, it + more, self.s.sensitivities, 0.0)
            }
        }
    }

    /// Steady solve on the grid of a transient state (its reference half-width and pressure)
    /// warm started from it: the steady limit of [`EhlWorkspace::solve_transient`] on exactly
    /// the same discretisation, e.g. to compare a transient run with its steady state or for a
    /// quasi-static step in a coupled simulation. Sensitivities follow the settings.
    pub fn solve_steady_on_state_grid(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
        state: &TransientState,
    ) -> Result<EhlSolution, EhlError> {
        c.validate(true)?;
        lub.validate()?;
        self.check_state(state)?;
        self.check_fits(c, state)?;
        let pr = Problem::new(c, lub, state.sc);
        self.p.copy_from_slice(&state.p);
        self.hc = state.hc;
        let mut it = 0;
        if self.newton(&pr, self.s.max_iter, &mut it).is_err() {
            it += self.solve_continuation(c, &pr)?;
        }
        self.finish(c, &pr, it, self.s.sensitivities, state.time_s)
    }

    fn check_fits(&self, c: &ContactInput, st: &TransientState) -> Result<(), EhlError> {
        let ba = c.hertz_b_m() / st.sc.b;
        if ba > 0.9 * self.s.x_out_over_b.min(-self.s.x_in_over_b) {
            return Err(EhlError::InvalidInput {
                name: "hertz_b / state reference b (load grew beyond the state's grid; start a new state from a steady solve)",
                value: ba,
                range: "< 0.9 min(|x_in/b|, x_out/b)",
            });
        }
        Ok(())
    }

    /// One backward-Euler step of the transient eq. 14 over `dt_s` from `prev` (warm started
    /// from `prev`), for the new operating point `c` (load, radius, speeds may all change).
    /// Returns the solution at the new time level and the state to pass to the next step.
    /// With `settings.sensitivities` the solution's `compliance_m_per_n` is the transient
    /// tangent compliance `dh0/dF` at the fixed previous time level (exact derivative of the
    /// discrete backward-Euler step, one extra linear solve; stiffer than the steady compliance
    /// because the squeeze film resists the approach); the quasi-static squeeze damping is not
    /// defined for a step (NaN). Time
    /// discretisation: backward Euler (first order, unconditionally stable).
    pub fn solve_transient(
        &mut self,
        c: &ContactInput,
        lub: &Lubricant,
        prev: &TransientState,
        dt_s: f64,
    ) -> Result<(EhlSolution, TransientState), EhlError> {
        c.validate(true)?;
        lub.validate()?;
        self.check_state(prev)?;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(EhlError::InvalidInput {
                name: "dt_s",
                value: dt_s,
                range: "finite and > 0",
            });
        }
        // Regrid when the Hertz half-width has drifted far from the state's grid scale (the
        // contact would leave the domain, or be resolved by too few nodes).
        let ba = c.hertz_b_m() / prev.sc.b;
        let regridded;
        let prev = if !(REGRID_LO..=REGRID_HI).contains(&ba) {
            regridded = self.regrid_state(prev, Scales::of(c), lub);
            &regridded
        } else {
            prev
        };
        let sc = prev.sc;
        self.check_fits(c, prev)?;
        let mut pr = Problem::new(c, lub, sc);
        pr.beta = sc.b / (pr.u_e * dt_s);
        pr.q_old = Some(&prev.q);
        self.p.copy_from_slice(&prev.p);
        self.hc = prev.hc;
        // the previous step's preconditioner is reused only on the same grid scale
        if self.prec_scales != Some(sc) {
            self.prec_valid = false;
        }
        self.prec_scales = Some(sc);
        let mut it = 0;
        let mut conv = self.newton(&pr, self.s.max_iter, &mut it);
        if conv.is_err() {
            // retry from the previous level with fresh preconditioners
            self.prec_valid = false;
            self.p.copy_from_slice(&prev.p);
            self.hc = prev.hc;
            self.strict_prec = true;
            conv = self.newton(&pr, self.s.max_iter, &mut it);
            self.strict_prec = false;
        }
        if conv.is_err() {
            // restart from the steady-type initial guess with load continuation
            let more = self.solve_continuation(c, &pr)?;
            it += more;
        }
        let sol = self.finish(c, &pr, it, self.s.sensitivities, prev.time_s + dt_s)?;
        let st = sol.transient_state();
        Ok((sol, st))
    }

    /// Map a transient state onto the grid of new reference scales (same settings): pressure
    /// and `rho h` are interpolated where the grids overlap; outside the old domain the old film
    /// is evaluated from eq. 15 (rigid gap + deflection of the old pressure, direct strip
    /// integrals) at ambient density; `Hc` follows from continuity of `h0`.
    fn regrid_state(&mut self, st: &TransientState, sc: Scales, lub: &Lubricant) -> TransientState {
        let n = self.n;
        let so = st.sc;
        let (hs_o, hs_n) = (so.h_scale(), sc.h_scale());
        // the state's own dimensionless grid (the workspace's unless the state comes from a
        // workspace with another extent: `adopt_state`), old scale
        let no = st.p.len();
        let dxo = (st.x_out - st.x_in) / (no - 1) as f64;
        let xo: Vec<f64> = (0..no).map(|i| st.x_in + i as f64 * dxo).collect();
        let (x_lo, x_hi) = (xo[0] * so.b, xo[no - 1] * so.b);
        let geo_o = so.r / st.r_now;
        let mut p = vec![0.0; n];
        let mut q = vec![0.0; n];
        let mut tmp = vec![0.0; n];
        let xo_new: Vec<f64> = self.x.iter().map(|x| x * sc.b / so.b).collect();
        interpolate(&xo, &st.p, &xo_new, &mut tmp);
        for i in 0..n {
            let xm = self.x[i] * sc.b;
            if xm >= x_lo && xm <= x_hi {
                p[i] = tmp[i] * so.ph / sc.ph;
            }
        }
        interpolate(&xo, &st.q, &xo_new, &mut tmp);
        for i in 0..n {
            let xm = self.x[i] * sc.b;
            if xm >= x_lo && xm <= x_hi {
                q[i] = tmp[i] * hs_o / hs_n;
            } else {
                let xd = xm / so.b;
                let mut defl = 0.0;
                for (j, pj) in st.p.iter().enumerate() {
                    if *pj != 0.0 {
                        let k = (xd - xo[j]) / dxo;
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
        let lnb = (sc.b / self.s.x0_m).ln();
        let hc = -st.h0_m / hs_n - lnb * self.dx * p.iter().sum::<f64>() / PI;
        TransientState {
            sc,
            x_in: self.s.x_in_over_b,
            x_out: self.s.x_out_over_b,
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
            return Err(EhlError::StateMismatch {
                state_nodes: st.p.len(),
                nodes: self.n,
            });
        }
        Ok(self.regrid_state(st, Scales::of(c), lub))
    }

    fn check_state(&self, st: &TransientState) -> Result<(), EhlError> {
        if st.p.len() != self.n || st.x_in != self.s.x_in_over_b || st.x_out != self.s.x_out_over_b
        {
            return Err(EhlError::StateMismatch {
                state_nodes: st.p.len(),
                nodes: self.n,
            });
        }
        Ok(())
    }

    /// Solve from scratch by nested iteration: the problem is solved on a grid with half the
    /// nodes (recursively, down to ~100 nodes, starting from the Hertz pressure and the Moes
    /// film), then interpolated as initial guess. Why: the cavitation front of an active-set
    /// Newton method moves about one cell per iteration, and the outlet spike needs a close
    /// initial guess; on the coarse grids both are cheap, on the fine grid only a few Newton
    /// steps remain. If a coarse level fails (very heavy loads, whose thin film the coarse
    /// grids cannot resolve) the cascade is abandoned at once and this grid starts directly
    /// from Hertz/Moes; the last resort is load continuation.
    fn solve_fresh(&mut self, c: &ContactInput, pr: &Problem) -> Result<usize, EhlError> {
        self.prec_valid = false;
        let mut it = 0;
        let mut ok = pr.q_old.is_none() && self.coarse.is_some() && self.cascade(c, pr, &mut it);
        if !ok {
            self.init_hertz(c, pr, 1.0);
            self.init_hc_moes(c, pr);
            ok = self.newton(pr, self.s.max_iter, &mut it).is_ok();
        }
        if ok {
            return Ok(it);
        }
        let more = self.solve_continuation(c, pr)?;
        Ok(it + more)
    }

    /// Nested iteration without fallbacks: coarsest level from Hertz/Moes, then each finer
    /// level from the interpolated coarser solution. Returns false as soon as a level fails
    /// (e.g. a very heavy load whose film the coarse grids cannot resolve); the caller then
    /// starts directly on its own grid.
    fn cascade(&mut self, c: &ContactInput, pr: &Problem, it: &mut usize) -> bool {
        let from_coarse = match self.coarse.as_mut() {
            Some(cw) => {
                if !cw.cascade(c, pr, it) {
                    return false;
                }
                let (cx, cp, chc) = (&cw.x, &cw.p, cw.hc);
                interpolate(cx, cp, &self.x, &mut self.p);
                self.hc = chc;
                true
            }
            None => false,
        };
        if !from_coarse {
            self.init_hertz(c, pr, 1.0);
            self.init_hc_moes(c, pr);
        }
        self.newton(pr, self.s.max_iter.min(40), it).is_ok()
    }

    /// Continuation in load: 10%, 25%, ..., 100% of the target load, each warm started.
    fn solve_continuation(&mut self, c: &ContactInput, pr: &Problem) -> Result<usize, EhlError> {
        let fr = [0.1, 0.25, 0.4, 0.55, 0.7, 0.85, 1.0];
        let mut it = 0;
        let mut last = (f64::NAN, f64::NAN);
        let mut sub = Problem {
            q_old: pr.q_old,
            ..*pr
        };
        self.init_hertz(c, pr, fr[0]);
        let mut cc = *c;
        cc.force_n = c.force_n * fr[0];
        self.init_hc_moes(&cc, pr);
        for &f in fr.iter() {
            sub.load = pr.load * f;
            match self.newton(&sub, 2 * self.s.max_iter, &mut it) {
                Ok(_) => {}
                Err(e) => {
                    last = e;
                    let g = c.groups(pr.lub);
                    return Err(EhlError::NotConverged {
                        iterations: it,
                        residual_p: last.0,
                        residual_w: last.1,
                        force_n: c.force_n,
                        r_eq_m: c.r_eq_m,
                        u_entrain_m_s: c.u_entrain_m_s(),
                        u_slide_m_s: c.u_slide_m_s(),
                        moes_m: g.m,
                        moes_l: g.l,
                        nodes: self.n,
                    });
                }
            }
        }
        let _ = last;
        Ok(it)
    }

    /// Hertz pressure of `frac` of the load as initial guess. On a grid too coarse for the
    /// Hertz zone (very light loads on a widely extended domain: half-width below two node
    /// spacings) the same load is spread over two spacings, so that nodes carry it.
    fn init_hertz(&mut self, c: &ContactInput, pr: &Problem, frac: f64) {
        let wr = frac * c.w_n_per_m() / pr.sc.w;
        let a = (wr / pr.geo).sqrt().max(2.0 * self.dx); // b/b_r, b^2 ~ w R
        let pm = wr / a;
        for (p, &x) in self.p.iter_mut().zip(self.x.iter()) {
            let t = x / a;
            *p = if t.abs() < 1.0 {
                pm * (1.0 - t * t).sqrt()
            } else {
                0.0
            };
        }
        self.p[0] = 0.0;
        self.p[self.n - 1] = 0.0;
    }

    /// Choose Hc so that the central film equals the Moes estimate for the current pressure.
    fn init_hc_moes(&mut self, c: &ContactInput, pr: &Problem) {
        let g = c.groups(pr.lub);
        let hm = reference::moes_central_film_m(&g, c.r_eq_m) / pr.sc.h_scale();
        self.kern.convolve(&self.p, &mut self.y);
        let ic = self.center_index();
        let xc = self.x[ic];
        self.hc = hm + self.y[ic] / PI - pr.geo * xc * xc / 2.0;
        // keep the whole film positive
        let mut hmin = f64::INFINITY;
        for i in 0..self.n {
            let h = self.hc + pr.geo * self.x[i] * self.x[i] / 2.0 - self.y[i] / PI;
            hmin = hmin.min(h);
        }
        if hmin < 0.5 * hm {
            self.hc += 0.5 * hm - hmin;
        }
    }

    fn center_index(&self) -> usize {
        let i = ((-self.s.x_in_over_b) / self.dx).round() as usize;
        i.min(self.n - 1)
    }

    /// H from P and Hc (eq. 15).
    fn film(&mut self, pr: &Problem) {
        self.kern.convolve(&self.p, &mut self.y);
        for i in 0..self.n {
            let x = self.x[i];
            self.h[i] = self.hc + pr.geo * x * x / 2.0 - self.y[i] / PI;
        }
    }

    /// Nodal flow coefficients and their derivatives: the Newtonian `eps = rho H^3/(eta lambda)`
    /// and, for Ree-Eyring, `S = eta |u_s|/(tau0 h)`; the Eyring flow factor is a face quantity
    /// (it depends on the pressure gradient) applied in [`Self::residual_jacobian`].
    fn props(&mut self, pr: &Problem) {
        let lub = pr.lub;
        let pref = pr.sc.ph;
        let hs = pr.sc.h_scale();
        let sfac = lub.eta0_pa_s * pr.us_abs / (pr.tau0 * hs);
        for i in 0..self.n {
            let hh = self.h[i].max(H_FLOOR);
            let pd = self.p[i].max(0.0) * pref;
            let (lne, dlne) = lub.ln_viscosity_ratio(pd);
            let (rho, drho) = lub.density_ratio(pd);
            let dl_p = dlne * pref;
            let e = rho * hh * hh * hh / pr.lambda * (-lne).exp();
            self.eps[i] = e;
            self.eps_p[i] = e * (drho * pref / rho - dl_p);
            let free = self.h[i] > H_FLOOR;
            self.eps_h[i] = if free { e * 3.0 / hh } else { 0.0 };
            if pr.eyring {
                let sv = sfac * lne.exp() / hh;
                self.es[i] = sv;
                self.es_p[i] = sv * dl_p;
                self.es_h[i] = if free { -sv / hh } else { 0.0 };
            }
            self.q[i] = rho * hh;
            self.q_p[i] = drho * pref * hh;
            self.q_h[i] = if free { rho } else { 0.0 };
        }
    }

    fn couette_coef(&self, i: usize) -> [f64; 3] {
        let idx = 1.0 / self.dx;
        match self.s.upwind {
            Upwind::Second if i >= 2 => [0.5 * idx, -2.0 * idx, 1.5 * idx],
            Upwind::Second => [0.0, -1.5 * idx, 1.5 * idx],
            Upwind::First => [0.0, -idx, idx],
        }
    }

    /// Face fluxes of the pressure (Poiseuille) term, `eps_f Phi_f (P_{i+1} - P_i)` with
    /// `eps_f` the mean of the nodal `eps` and the exact Ree-Eyring factor
    /// `Phi_f = Phi(S_f, t_f)` (`S_f` the mean of the nodal `S`, `t_f = kappa H_f dP/dX`,
    /// `H_f` the mean film), 1 for a Newtonian fluid; with derivatives.
    fn face_fluxes(&mut self, pr: &Problem) {
        let n = self.n;
        let idx = 1.0 / self.dx;
        for f in 0..n - 1 {
            let (l, r) = (f, f + 1);
            let ef = 0.5 * (self.eps[l] + self.eps[r]);
            let d = self.p[r] - self.p[l];
            if !pr.eyring {
                self.fx[f] = [
                    ef * d,
                    0.5 * self.eps_p[l] * d - ef,
                    0.5 * self.eps_p[r] * d + ef,
                    0.5 * self.eps_h[l] * d,
                    0.5 * self.eps_h[r] * d,
                ];
                continue;
            }
            let sf = 0.5 * (self.es[l] + self.es[r]);
            let hf = 0.5 * (self.h[l].max(H_FLOOR) + self.h[r].max(H_FLOOR));
            let tf = pr.kappa * hf * d * idx;
            let (phi, phi_s, phi_t) = eyring_flow_factor(sf, tf);
            let g = ef * phi;
            // d t_f / d P_r = kappa H_f/dX = -d t_f/d P_l; d t_f/d H = kappa d/(2 dX) (if free)
            let tp = pr.kappa * hf * idx;
            let th = 0.5 * pr.kappa * d * idx;
            let th_l = if self.h[l] > H_FLOOR { th } else { 0.0 };
            let th_r = if self.h[r] > H_FLOOR { th } else { 0.0 };
            let ed = ef * d;
            self.fx[f] = [
                g * d,
                0.5 * self.eps_p[l] * phi * d + ed * (0.5 * phi_s * self.es_p[l] - phi_t * tp) - g,
                0.5 * self.eps_p[r] * phi * d + ed * (0.5 * phi_s * self.es_p[r] + phi_t * tp) + g,
                0.5 * self.eps_h[l] * phi * d + ed * (0.5 * phi_s * self.es_h[l] + phi_t * th_l),
                0.5 * self.eps_h[r] * phi * d + ed * (0.5 * phi_s * self.es_h[r] + phi_t * th_r),
            ];
        }
    }

    /// Reynolds residuals (all interior nodes, unconstrained) and Jacobian rows.
    fn residual_jacobian(&mut self, pr: &Problem) {
        let n = self.n;
        let idx2 = 1.0 / (self.dx * self.dx);
        self.face_fluxes(pr);
        for i in 1..n - 1 {
            let cq = self.couette_coef(i);
            let (fm, fp) = (self.fx[i - 1], self.fx[i]);
            let qm2 = if i >= 2 { self.q[i - 2] } else { 0.0 };
            let cou = cq[0] * qm2 + cq[1] * self.q[i - 1] + cq[2] * self.q[i];
            let tr = match pr.q_old {
                Some(qo) => pr.beta * (self.q[i] - qo[i]),
                None => 0.0,
            };
            self.res[i] = idx2 * (fp[0] - fm[0]) - cou - tr;
            let bt = if pr.q_old.is_some() { pr.beta } else { 0.0 };
            let (qpm2, qhm2) = if i >= 2 {
                (self.q_p[i - 2], self.q_h[i - 2])
            } else {
                (0.0, 0.0)
            };
            self.jp[i] = [
                -cq[0] * qpm2,
                -idx2 * fm[1] - cq[1] * self.q_p[i - 1],
                idx2 * (fp[1] - fm[2]) - (cq[2] + bt) * self.q_p[i],
                idx2 * fp[2],
            ];
            self.jh[i] = [
                -cq[0] * qhm2,
                -idx2 * fm[3] - cq[1] * self.q_h[i - 1],
                idx2 * (fp[3] - fm[4]) - (cq[2] + bt) * self.q_h[i],
                idx2 * fp[4],
            ];
        }
        self.res[0] = 0.0;
        self.res[n - 1] = 0.0;
    }

    /// Banded preconditioner + Woodbury data.
    fn build_precond(&mut self) -> Result<(), ()> {
        let n = self.n;
        let m = self.dd.len() - 1;
        let idx = 1.0 / self.dx;
        self.band.clear();
        for i in 0..n {
            let r = 2 * i;
            if i == 0 || i == n - 1 || self.active[i] {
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
                    if self.jp[i][k] != 0.0 {
                        self.band.set(r, 2 * j, self.jp[i][k]);
                    }
                    if self.jh[i][k] != 0.0 {
                        self.band.set(r, 2 * j + 1, self.jh[i][k]);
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
                    self.band.set(r, 2 * j, self.dd[i.abs_diff(j)]);
                }
            }
        }
        self.band.factor().map_err(|_| ())?;
        self.prec_jp.copy_from_slice(&self.jp);
        self.prec_jh.copy_from_slice(&self.jh);
        self.lr.reset(&self.band, &self.v2p, self.dx)
    }

    /// Low-rank correction of the factorised preconditioner for the nodes whose active status
    /// differs from the factorisation's (their rows become the current identity or Reynolds
    /// row). Err if more than [`WB_MAX`] nodes changed or the capacitance matrix is singular.
    fn update_precond(&mut self) -> Result<(), ()> {
        let n = self.n;
        let mut nodes = [0usize; WB_MAX];
        let mut k = 0;
        for i in 1..n - 1 {
            if self.active[i] != self.prec_active[i] {
                if k == WB_MAX {
                    return Err(());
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
            let new = row(self.active[i], &self.jp[i], &self.jh[i]);
            let old = row(self.prec_active[i], &self.prec_jp[i], &self.prec_jh[i]);
            for m in 0..8 {
                // columns 2(i-2) + m (node 1 has no columns -2, -1)
                uj[m] = new[m] - old[m];
            }
        }
        self.lr
            .update(&self.band, &self.v2p, self.dx, &nodes[..k], &u[..k])
    }

    /// Solve J sol = rhs by preconditioned GMRES.
    fn linear_solve(&mut self, rtol: f64, max_it: usize) -> (usize, f64) {
        let n = self.n;
        let dx = self.dx;
        let Self {
            kern,
            jp,
            jh,
            active,
            band,
            lr,
            v2p,
            rhs,
            sol,
            tp,
            ty,
            gm,
            ..
        } = self;
        let act: &[bool] = active;
        let (jp, jh, band, lr, v2p) = (&*jp, &*jh, &*band, &*lr, &*v2p);
        let matvec = |v: &[f64], out: &mut [f64]| {
            for j in 0..n {
                tp[j] = v[2 * j];
            }
            kern.convolve(tp, ty);
            for i in 0..n {
                let r = 2 * i;
                if i == 0 || i == n - 1 || act[i] {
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
        let prec = |r: &[f64], out: &mut [f64]| lr.apply(band, v2p, dx, r, out);
        gm.solve(rhs, sol, rtol, max_it, matvec, prec)
    }

    /// Newton iterations from the current (p, hc). Ok((eps_p, eps_w)) on convergence.
    ///
    /// Globalisation: the step is only cut so that the film stays positive (at most 3/4 of
    /// the way to h = 0 at any node); there is no line search. Robustness comes from the
    /// starting points (warm starts, nested grids, load continuation) and the drivers'
    /// retries.
    fn newton(
        &mut self,
        pr: &Problem,
        max_iter: usize,
        iters: &mut usize,
    ) -> Result<(f64, f64), (f64, f64)> {
        let n = self.n;
        let mut last = (f64::NAN, f64::NAN);
        let mut p_old = vec![0.0; n];
        let mut last_lin = 0usize;
        // transient steps (first attempt) keep the factorisation across active-set changes
        // (low-rank updates); steady solves and retries refactor on every active-set change
        // (robust at light load)
        let lag_ok = pr.q_old.is_some() && !self.strict_prec;
        let slow = if lag_ok {
            PREC_SLOW_GMRES
        } else {
            PREC_SLOW_GMRES_STRICT
        };
        if pr.q_old.is_none() {
            // steady problems never reuse a preconditioner: results independent of history
            self.prec_valid = false;
            self.prec_scales = None;
        }
        for _ in 0..max_iter {
            *iters += 1;
            self.film(pr);
            self.props(pr);
            self.residual_jacobian(pr);
            let ipk = argmax(&self.p);
            self.active_rule(ipk);
            self.fill_rhs(pr);
            if !self.rhs.iter().all(|v| v.is_finite()) {
                return Err(last);
            }
            // The banded preconditioner is refactored only when needed (first iteration, slow
            // GMRES, or, without the lag, a changed active set): GMRES always applies the exact
            // Jacobian, so lagged Jacobian values only cost a few extra Krylov iterations. In
            // transient steps a changed active set is a low-rank update of the factorisation.
            let changed = self
                .active
                .iter()
                .zip(&self.prec_active)
                .any(|(a, b)| a != b);
            let mut refactor = !self.prec_valid || last_lin > slow || (changed && !lag_ok);
            if !refactor && lag_ok && self.update_precond().is_err() {
                refactor = true;
            }
            if refactor {
                if self.build_precond().is_err() {
                    return Err(last);
                }
                self.prec_valid = true;
                self.prec_active.copy_from_slice(&self.active);
            }
            // inexact Newton: the linear tolerance tightens with the last pressure update so the
            // final iterate satisfies the discrete equations well beyond eq. 19's 1e-5
            let (fc, cap) = if pr.q_old.is_some() {
                (TRANSIENT_FORCING, TRANSIENT_LIN_TOL)
            } else {
                (1e-2, LIN_TOL)
            };
            let lin_tol = if pr.q_old.is_some() {
                (fc * last.0).max(TRANSIENT_TARGET_FORCING * self.s.tol_p / last.0)
            } else {
                fc * last.0
            };
            let lin_tol = lin_tol.clamp(1e-8, cap);
            let lin_tol = if lin_tol.is_finite() { lin_tol } else { cap };
            let (mut li, mut rel) = self.linear_solve(lin_tol, 200);
            if rel > lin_tol && !refactor {
                if self.build_precond().is_err() {
                    return Err(last);
                }
                self.prec_active.copy_from_slice(&self.active);
                let (l2, r2) = self.linear_solve(lin_tol, 400);
                li += l2;
                rel = r2;
            }
            let _ = rel;
            last_lin = li;
            self.last_linear_iterations += li;
            if !self.sol.iter().all(|v| v.is_finite()) {
                return Err(last);
            }
            // step length keeping the film positive
            let mut alpha: f64 = 1.0;
            for i in 0..n {
                let dh = self.sol[2 * i + 1];
                let h = self.h[i];
                if dh < 0.0 && h > 0.0 {
                    alpha = alpha.min(0.75 * h / (-dh));
                }
            }
            let dhc = self.sol[1] + self.kc0_dot() / PI;
            p_old.copy_from_slice(&self.p);
            let hc_old = self.hc;
            self.apply_step(&p_old, hc_old, alpha, dhc);
            let mut dsum = 0.0;
            let mut psum = 0.0;
            for i in 0..n {
                dsum += (self.p[i] - p_old[i]).abs();
                psum += self.p[i].abs();
            }
            let eps_p = if psum > 0.0 {
                dsum / psum
            } else {
                f64::INFINITY
            };
            let eps_w = (self.dx * self.p.iter().sum::<f64>() - pr.load).abs() / pr.load;
            last = (eps_p, eps_w);
            if !eps_p.is_finite() || !self.hc.is_finite() {
                return Err(last);
            }
            if alpha == 1.0 && eps_p <= self.s.tol_p && eps_w <= self.s.tol_w {
                self.film(pr);
                self.last_eps = last;
                return Ok(last);
            }
        }
        Err(last)
    }

    fn apply_step(&mut self, p_old: &[f64], hc_old: f64, alpha: f64, dhc: f64) {
        let n = self.n;
        for i in 0..n {
            self.p[i] = (p_old[i] + alpha * self.sol[2 * i]).max(0.0);
        }
        self.p[0] = 0.0;
        self.p[n - 1] = 0.0;
        self.hc = hc_old + alpha * dhc;
    }

    /// Newton right-hand side `-F` for the current active set.
    fn fill_rhs(&mut self, pr: &Problem) {
        let n = self.n;
        let loadres = self.dx * self.p.iter().sum::<f64>() - pr.load;
        for i in 0..n {
            self.rhs[2 * i] = if i == 0 || i == n - 1 || self.active[i] {
                -self.p[i]
            } else {
                -self.res[i]
            };
            self.rhs[2 * i + 1] = 0.0;
        }
        self.rhs[1] = -loadres;
        self.rhs[2 * n - 1] = 0.0;
    }

    /// Reynolds cavitation (p = 0 and dp/dx = 0 at the film rupture point) as a primal-dual
    /// active set (complementarity p >= 0, R <= 0, p R = 0) downstream of the pressure peak:
    /// a node is held at p = 0 when p = 0 and its Reynolds residual is non-positive (the film
    /// would otherwise need a negative pressure); Newton steps that drive pressures negative
    /// are clamped, which moves the rupture point upstream; a positive residual at a held node
    /// releases it. The front moves about one cell per iteration, which is why
    /// [`EhlWorkspace`] uses nested iteration from coarse grids.
    fn active_rule(&mut self, ipk: usize) {
        let n = self.n;
        for i in 0..n {
            self.active[i] = i > ipk && i < n - 1 && self.p[i] <= 0.0 && self.res[i] <= 0.0;
        }
    }

    /// Build the dimensional solution (+ sensitivities) from the converged state.
    fn finish(
        &mut self,
        c: &ContactInput,
        pr: &Problem,
        iterations: usize,
        sens: bool,
        time_s: f64,
    ) -> Result<EhlSolution, EhlError> {
        let n = self.n;
        let sc = pr.sc;
        let hs = sc.h_scale();
        self.film(pr);
        self.props(pr);
        let lnb = (sc.b / self.s.x0_m).ln();
        let psum_dx = self.dx * self.p.iter().sum::<f64>();
        let h0_m = -hs * (self.hc + lnb * psum_dx / PI);
        let x_m: Vec<f64> = self.x.iter().map(|x| x * sc.b).collect();
        let p_pa: Vec<f64> = self.p.iter().map(|p| p * sc.ph).collect();
        let h_m: Vec<f64> = self.h.iter().map(|h| h * hs).collect();
        let b_act = c.hertz_b_m();
        let ic = self.center_index();
        // linear interpolation at x = 0
        let h_c_m = {
            let i0 = if self.x[ic] > 0.0 && ic > 0 {
                ic - 1
            } else {
                ic
            };
            let i1 = (i0 + 1).min(n - 1);
            let t = if i1 > i0 {
                (0.0 - x_m[i0]) / (x_m[i1] - x_m[i0])
            } else {
                0.0
            };
            h_m[i0] + t * (h_m[i1] - h_m[i0])
        };
        let h_min_m = h_m.iter().cloned().fold(f64::INFINITY, f64::min);
        let h_c_upper_m = x_m
            .iter()
            .zip(h_m.iter())
            .filter(|(x, _)| x.abs() <= b_act)
            .map(|(_, h)| *h)
            .fold(h_c_m, f64::max);
        let mut ipk = 0;
        for i in 0..n {
            if p_pa[i] > p_pa[ipk] {
                ipk = i;
            }
        }
        let p_max_pa = p_pa[ipk];
        let mut icav = n - 1;
        for (i, &pv) in p_pa.iter().enumerate().skip(ipk + 1) {
            if pv <= 0.0 {
                icav = i;
                break;
            }
        }
        // friction (eq. 17 at z = 0, integrated over the full film inlet..cavitation, eq. 18)
        let us = c.u_slide_m_s();
        let dxm = self.dx * sc.b;
        let mut ff = 0.0;
        for i in 0..=icav {
            let eta = pr.lub.viscosity_pa_s(p_pa[i]);
            let hh = h_m[i].max(H_FLOOR * hs);
            let dpdx = if i == 0 {
                (p_pa[1] - p_pa[0]) / dxm
            } else if i == n - 1 {
                (p_pa[i] - p_pa[i - 1]) / dxm
            } else {
                (p_pa[i + 1] - p_pa[i - 1]) / (2.0 * dxm)
            };
            // eq. 17 at z = 0: Newtonian eta u_s/h - (h/2) dp/dx; Ree-Eyring exact
            // tau0 (asinh(S B(t)) - t) (ehl::rheology)
            let tau = if pr.eyring {
                let sv = eta * us / (pr.tau0 * hh);
                let tv = 0.5 * hh * dpdx / pr.tau0;
                pr.tau0 * eyring_lower_surface_stress(sv, tv)
            } else {
                eta * us / hh - 0.5 * hh * dpdx
            };
            let wgt = if i == 0 || i == icav { 0.5 } else { 1.0 };
            ff += wgt * tau * dxm;
        }
        let friction_force_n = ff * c.face_width_m;
        let mu = friction_force_n.abs() / c.force_n;

        let (mut compliance, mut csq) = (f64::NAN, f64::NAN);
        if sens {
            let (a, b) = self.sensitivities(c, pr)?;
            compliance = a;
            csq = b;
        }
        // state for transient continuation
        let q: Vec<f64> = self.q.clone();
        let state = TransientState {
            sc,
            x_in: self.s.x_in_over_b,
            x_out: self.s.x_out_over_b,
            p: self.p.clone(),
            hc: self.hc,
            q,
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
            x_cav_m: self.x[icav] * sc.b,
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
        Ok(sol)
    }

    /// Compliance dh0/dF and quasi-static squeeze damping from the converged Jacobian.
    fn sensitivities(&mut self, c: &ContactInput, pr: &Problem) -> Result<(f64, f64), EhlError> {
        let n = self.n;
        let sc = pr.sc;
        let hs = sc.h_scale();
        let nonfinite = |what| EhlError::NonFinite {
            what,
            iteration: 0,
            force_n: c.force_n,
            r_eq_m: c.r_eq_m,
            u_entrain_m_s: c.u_entrain_m_s(),
        };
        self.residual_jacobian(pr);
        let ipk = argmax(&self.p);
        for i in 0..n {
            self.active[i] = i > ipk && i < n - 1 && self.p[i] <= 0.0;
        }
        self.prec_valid = false;
        self.build_precond()
            .map_err(|_| nonfinite("sensitivity preconditioner"))?;
        // (a) load sensitivity
        self.rhs.fill(0.0);
        self.rhs[1] = 0.5 * PI / sc.w;
        self.linear_solve(1e-9, 400);
        let dhc_a = self.sol[1] + self.kc0_dot() / PI;
        let dh0_dw = -hs * (dhc_a + (sc.b / self.s.x0_m).ln() / (2.0 * sc.w));
        let compliance = dh0_dw / c.face_width_m;
        if pr.q_old.is_some() {
            // transient step: (a) is the tangent compliance at the fixed previous time level
            // (the Jacobian contains the backward-Euler term); no quasi-static damping
            if !compliance.is_finite() {
                return Err(nonfinite("sensitivities"));
            }
            return Ok((compliance, f64::NAN));
        }
        // (b) squeeze source: d(rho H)/dt = g dh0/dt, g = (dQ/dw)/(dh0/dw)
        let coef = sc.b / pr.u_e;
        let mut gsrc = vec![0.0; n];
        for (i, g) in gsrc.iter_mut().enumerate() {
            let dq = self.q_p[i] * self.sol[2 * i] + self.q_h[i] * self.sol[2 * i + 1];
            *g = dq / dh0_dw;
        }
        self.rhs.fill(0.0);
        for i in 1..n - 1 {
            if !self.active[i] {
                self.rhs[2 * i] = coef * gsrc[i];
            }
        }
        self.linear_solve(1e-9, 400);
        let dhc_b = self.sol[1] + self.kc0_dot() / PI;
        let dh0_ds = -hs * dhc_b;
        let dw_ds = -dh0_ds / dh0_dw;
        let csq = dw_ds * c.face_width_m;
        if !compliance.is_finite() || !csq.is_finite() {
            return Err(nonfinite("sensitivities"));
        }
        Ok((compliance, csq))
    }

    /// sum_j K_j dP_j for the current linear solution (film equation at node 0).
    fn kc0_dot(&self) -> f64 {
        let k = self.kern.coefficients();
        (0..self.n).map(|j| k[j] * self.sol[2 * j]).sum()
    }
}

/// Low-rank (Woodbury) corrections of the factorised band matrix `B`: the two dense rows (load
/// balance eq. 16 and the elastic slope row, as `e_1 v1^T` and `e_{2n-1} v2^T` on identity rows
/// of `B`) and up to [`WB_MAX`] Reynolds rows `e_{2i} u_i^T` of nodes whose active status
/// changed since the factorisation: `M = B + E U^T`,
/// `M^-1 = B^-1 - Z C^-1 U^T B^-1` with `Z = B^-1 E` and the capacitance `C = I + U^T Z`.
#[derive(Debug)]
struct LowRank {
    /// `B^-1 e_1`, `B^-1 e_{2n-1}`.
    z1: Vec<f64>,
    z2: Vec<f64>,
    /// Inverse capacitance of the two dense rows alone.
    cinv2: [f64; 4],
    /// `B^-1 e_{2 node}` per slot (`WB_MAX` slots of length 2n) and the slot's node
    /// (`usize::MAX`: empty); kept while `B` is.
    zs: Vec<f64>,
    zs_node: [usize; WB_MAX],
    /// Changed rows in use: slot, first column `2(i-2)` and the row change over 8 columns.
    k: usize,
    slot: [usize; WB_MAX],
    col0: [usize; WB_MAX],
    u: [[f64; 8]; WB_MAX],
    /// Inverse capacitance `(2 + k)^2` (row-major) when `k > 0`.
    cinv: Vec<f64>,
}

impl LowRank {
    fn new(n: usize) -> Self {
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

    /// After a new factorisation of `band`: the dense-row part only.
    fn reset(&mut self, band: &BandLu, v2p: &[f64], dx: f64) -> Result<(), ()> {
        let nn = self.z1.len();
        self.k = 0;
        self.zs_node = [usize::MAX; WB_MAX];
        self.z1.fill(0.0);
        self.z1[1] = 1.0;
        band.solve(&mut self.z1);
        self.z2.fill(0.0);
        self.z2[nn - 1] = 1.0;
        band.solve(&mut self.z2);
        let c11 = 1.0 + v1_dot(dx, &self.z1);
        let c12 = v1_dot(dx, &self.z2);
        let c21 = v2_dot(v2p, &self.z1);
        let c22 = 1.0 + v2_dot(v2p, &self.z2);
        let det = c11 * c22 - c12 * c21;
        if !det.is_finite() || det == 0.0 {
            return Err(());
        }
        self.cinv2 = [c22 / det, -c12 / det, -c21 / det, c11 / det];
        Ok(())
    }

    /// Use the row changes `u[j]` of `nodes[j]` (columns `2(nodes[j] - 2) ..`).
    fn update(
        &mut self,
        band: &BandLu,
        v2p: &[f64],
        dx: f64,
        nodes: &[usize],
        u: &[[f64; 8]],
    ) -> Result<(), ()> {
        let nn = self.z1.len();
        let k = nodes.len();
        self.k = 0;
        if k == 0 {
            return Ok(());
        }
        // slots: keep the solves of nodes already present, fill the others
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
            let sl = (0..WB_MAX).find(|&m| !taken[m]).ok_or(())?;
            taken[sl] = true;
            slot[j] = sl;
            let z = &mut self.zs[sl * nn..(sl + 1) * nn];
            z.fill(0.0);
            z[2 * i] = 1.0;
            band.solve(z);
            self.zs_node[sl] = i;
        }
        for j in 0..k {
            self.slot[j] = slot[j];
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
        // capacitance C = I + U^T Z over (dense rows, changed rows), inverted by Gauss-Jordan
        let kk = k + 2;
        let mut c = [[0.0f64; WB_MAX + 2]; WB_MAX + 2];
        for b in 0..kk {
            let zb: &[f64] = match b {
                0 => &self.z1,
                1 => &self.z2,
                _ => &self.zs[self.slot[b - 2] * nn..(self.slot[b - 2] + 1) * nn],
            };
            c[0][b] = v1_dot(dx, zb);
            c[1][b] = v2_dot(v2p, zb);
            for j in 0..k {
                c[j + 2][b] = self.row_dot(j, zb);
            }
            c[b][b] += 1.0;
        }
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
                return Err(());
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
                    return Err(());
                }
                self.cinv[a * kk + b] = v;
            }
        }
        self.k = k;
        Ok(())
    }

    /// `u_j . x` of changed row `j`.
    fn row_dot(&self, j: usize, x: &[f64]) -> f64 {
        let c0 = self.col0[j];
        let w = &x[c0..c0 + 8];
        (0..8).map(|m| self.u[j][m] * w[m]).sum()
    }

    /// `out = M^-1 r`.
    fn apply(&self, band: &BandLu, v2p: &[f64], dx: f64, r: &[f64], out: &mut [f64]) {
        out.copy_from_slice(r);
        band.solve(out);
        let a1 = v1_dot(dx, out);
        let a2 = v2_dot(v2p, out);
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

fn v1_dot(dx: f64, x: &[f64]) -> f64 {
    // four partial sums (see `dot`) over the pressure entries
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

fn v2_dot(v2p: &[f64], x: &[f64]) -> f64 {
    let n = v2p.len();
    let mut acc = [0.0f64; 4];
    let m = n - n % 4;
    for j in (0..m).step_by(4) {
        for k in 0..4 {
            acc[k] += v2p[j + k] * x[2 * (j + k)];
        }
    }
    let mut tail = 0.0;
    for j in m..n {
        tail += v2p[j] * x[2 * j];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail - x[1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehl::{ContactInput, Lubricant, SolverSettings};

    fn pitch(force: f64, rpm: f64) -> ContactInput {
        let wp = 2.0 * PI * rpm / 60.0;
        let wg = wp * 42.0 / 86.0;
        let rp = 17.956e-3;
        let rg = 54.723e-3 - rp;
        ContactInput {
            force_n: force,
            face_width_m: 0.03,
            r_eq_m: rp * rg / (rp + rg),
            e_reduced_pa: 210e9 / (1.0 - 0.09),
            u_p_m_s: wp * rp,
            u_g_m_s: wg * rg * 1.3,
        }
    }

    /// Reynolds-row Jacobian entries against central finite differences.
    #[test]
    fn reynolds_jacobian_matches_finite_differences() {
        for lub in [
            Lubricant::m1_newtonian_barus_incompressible(),
            Lubricant::m1(5e6),
        ] {
            let s = SolverSettings {
                nodes: 200,
                ..Default::default()
            };
            let mut ws = EhlWorkspace::new(&s).unwrap();
            let c = pitch(4054.0, 1000.0);
            let pr = Problem::new(&c, &lub, Scales::of(&c));
            ws.init_hertz(&c, &pr, 1.0);
            ws.init_hc_moes(&c, &pr);
            let mut it = 0;
            let _ = ws.newton(&pr, 3, &mut it);
            ws.film(&pr);
            // perturb the film to get generic slopes
            for i in 0..ws.n {
                ws.h[i] *= 1.0 + 0.1 * (i as f64 * 0.3).sin();
            }
            ws.props(&pr);
            ws.residual_jacobian(&pr);
            let r0 = ws.res.clone();
            let jp = ws.jp.clone();
            let jh = ws.jh.clone();
            let n = ws.n;
            for j in [60usize, 100, 120, 121, 140, 150] {
                for var in 0..2 {
                    let base = if var == 0 { ws.p[j] } else { ws.h[j] };
                    let d = 1e-6 * base.abs().max(1e-3);
                    let set = |ws: &mut EhlWorkspace, v: f64| {
                        if var == 0 {
                            ws.p[j] = v
                        } else {
                            ws.h[j] = v
                        }
                    };
                    set(&mut ws, base + d);
                    ws.props(&pr);
                    ws.residual_jacobian(&pr);
                    let rp = ws.res.clone();
                    set(&mut ws, base - d);
                    ws.props(&pr);
                    ws.residual_jacobian(&pr);
                    let rm = ws.res.clone();
                    set(&mut ws, base);
                    for i in 1..n - 1 {
                        if i + 1 < j || i > j + 2 {
                            continue;
                        }
                        let k = j + 2 - i;
                        let an = if var == 0 { jp[i][k] } else { jh[i][k] };
                        let fd = (rp[i] - rm[i]) / (2.0 * d);
                        let sc = an.abs().max(fd.abs()).max(1e-12 * r0[i].abs().max(1.0));
                        assert!(
                            (an - fd).abs() <= 1e-4 * sc,
                            "var {var} row {i} col {j}: an {an} fd {fd}"
                        );
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests_dir {
    use super::*;
    use crate::ehl::{ContactInput, Lubricant, SolverSettings};

    /// The Newton step must satisfy F(z + t dz) - F(z) = -t F(z) + O(t^2) for all rows.
    #[test]
    fn newton_step_is_consistent_directional_derivative() {
        for lub in [
            Lubricant::m1_newtonian_barus_incompressible(),
            Lubricant::m1(5e6),
        ] {
            for slide in [1.0, 1.3] {
                directional_check(&lub, slide);
            }
        }
    }

    /// The paper gear's pitch point at `rpm` with the gear speed scaled by `slide`.
    fn contact(force: f64, rpm: f64, slide: f64) -> ContactInput {
        let wp = 2.0 * PI * rpm / 60.0;
        let rp = 17.956e-3;
        let rg = 54.723e-3 - rp;
        ContactInput {
            force_n: force,
            face_width_m: 0.03,
            r_eq_m: rp * rg / (rp + rg),
            e_reduced_pa: 210e9 / 0.91,
            u_p_m_s: wp * rp,
            u_g_m_s: wp * 42.0 / 86.0 * rg * slide,
        }
    }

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
        let c = contact(10135.0, 2400.0, 1.0);
        ws.solve_steady(&c, &lub).unwrap();
        let pr = Problem::new(&c, &lub, Scales::of(&c));
        ws.film(&pr);
        ws.props(&pr);
        ws.residual_jacobian(&pr);
        let ipk = argmax(&ws.p);
        ws.active_rule(ipk);
        let first = (0..ws.n).find(|&i| ws.active[i]).unwrap();
        let nn = 2 * ws.n;
        let r: Vec<f64> = (0..nn).map(|i| (0.37 * i as f64).sin()).collect();
        let mut fresh = vec![0.0; nn];
        let mut updated = vec![0.0; nn];
        // release the first two held nodes, hold three free ones upstream of the front
        let flips = [first, first + 1, first - 3, first - 5, first - 6];
        for k in 1..=flips.len() {
            ws.active_rule(ipk);
            ws.build_precond().unwrap();
            ws.prec_active.copy_from_slice(&ws.active);
            for &i in &flips[..k] {
                ws.active[i] = !ws.active[i];
            }
            ws.update_precond().unwrap();
            assert_eq!(ws.lr.k, k);
            ws.lr.apply(&ws.band, &ws.v2p, ws.dx, &r, &mut updated);
            ws.build_precond().unwrap();
            ws.lr.apply(&ws.band, &ws.v2p, ws.dx, &r, &mut fresh);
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
    fn directional_check(lub: &Lubricant, slide: f64) {
        let lub = *lub;
        let s = SolverSettings {
            nodes: 256,
            ..Default::default()
        };
        let mut ws = EhlWorkspace::new(&s).unwrap();
        let c = contact(4054.0, 1000.0, slide);
        let pr = Problem::new(&c, &lub, Scales::of(&c));
        ws.init_hertz(&c, &pr, 1.0);
        ws.init_hc_moes(&c, &pr);
        // smooth positive pressure everywhere inside so no clamping occurs
        for i in 1..ws.n - 1 {
            ws.p[i] += 0.05;
        }
        ws.film(&pr);
        ws.props(&pr);
        ws.residual_jacobian(&pr);
        ws.active.fill(false);
        ws.fill_rhs(&pr);
        ws.build_precond().unwrap();
        let f0: Vec<f64> = ws.rhs.iter().map(|v| -v).collect();
        let (_it, rel) = ws.linear_solve(1e-12, 2000);
        assert!(rel < 1e-10, "GMRES did not converge: {rel}");
        let dhc = ws.sol[1] + ws.kc0_dot() / PI;
        let p0 = ws.p.clone();
        let hc0 = ws.hc;
        let h0v = ws.h.clone();
        let t = 1e-6;
        for i in 0..ws.n {
            ws.p[i] = p0[i] + t * ws.sol[2 * i];
        }
        ws.hc = hc0 + t * dhc;
        ws.film(&pr);
        // film change vs dH from the linear solution
        let mut maxdh: f64 = 0.0;
        let mut maxh: f64 = 0.0;
        for i in 0..ws.n {
            let dh_fd = (ws.h[i] - h0v[i]) / t;
            maxdh = maxdh.max((dh_fd - ws.sol[2 * i + 1]).abs());
            maxh = maxh.max(ws.sol[2 * i + 1].abs());
        }
        ws.props(&pr);
        ws.residual_jacobian(&pr);
        ws.fill_rhs(&pr);
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in 0..ws.n {
            let f1 = -ws.rhs[2 * i];
            let dd = (f1 - f0[2 * i]) / t;
            worst = worst.max((dd + f0[2 * i]).abs());
            scale = scale.max(f0[2 * i].abs());
        }
        assert!(maxdh <= 1e-4 * maxh.max(1e-6));
        assert!(worst <= 1e-4 * scale);
    }
}
