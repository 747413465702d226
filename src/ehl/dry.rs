//! Dry line contact with the same elastic model (Polonsky & Keer 1999 conjugate gradient,
//! DC-FFT products): `p >= 0`, gap `>= 0`, `p * gap = 0`, load balance eq. 16.
//!
//! # Grid
//! The dry problem is solved on its own uniform grid of `nodes` nodes over
//! `[-DRY_HALF_DOMAIN, DRY_HALF_DOMAIN]` Hertz half-widths of the load being solved
//! (independent of the lubricated domain, which at light loads is widened to tens or hundreds
//! of `b` and would leave only a few nodes in the contact). In these units the discrete problem
//! is the same for every load (dimensionless load `pi/2`, unit curvature): the dimensionless
//! pressure and rigid shift `Hc` are load independent and
//! `h0(F) = -(b^2/R) (Hc + (1/2) ln(b/x0))` is an exactly smooth function of `F` along a map's
//! load axis (no grid-alignment jitter).
//!
//! # Compliance (eq. 9)
//! `dh0/dF` is the exact derivative of the discrete dry problem at fixed grid with the active
//! set (loaded nodes `C`) fixed at the solution: differentiating `gap_i = 0` (i in C) and the
//! load balance gives `M_CC dP = -dHc 1`, `dX sum dP = dload` with the compliance matrix
//! `M = -K/pi`, so one extra linear solve `M_CC v = 1` (conjugate gradient with DC-FFT
//! products; `M_CC` is symmetric positive definite for a contact narrower than the kernel's
//! reference length) gives `dHc/dload = -1/(dX sum v)`. This is the discrete analogue of the
//! flat-punch increment of a Hertz contact (the contact-width change does not contribute at
//! first order because the pressure vanishes at the edges), whose continuum value is the closed
//! form `(4/(pi E' L)) ln(2 x0/b)`. The former central difference of two solves at F(1 +- 1 %)
//! on the workspace grid mixed in active-set changes (1.65 % noise at 150 N on a widened
//! lubricated grid).

use super::error::EhlError;
use super::input::ContactInput;
use super::kernel::ElasticKernel;
use std::f64::consts::PI;

/// Half-extent of the dry grid in Hertz half-widths of the solved load.
pub const DRY_HALF_DOMAIN: f64 = 1.25;

/// Conjugate-gradient iterations of the contact solve per grid node (limit `20 n`).
const CONTACT_MAX_IT_PER_NODE: usize = 20;
/// Conjugate-gradient iterations of the compliance solve per grid node (limit `4 n`).
const COMPLIANCE_MAX_IT_PER_NODE: usize = 4;
/// Relative residual norm the compliance solve reaches.
const COMPLIANCE_TOL: f64 = 1e-13;

/// A converged conjugate-gradient solve: (value, iterations, final relative residual).
type CgDone = (f64, usize, f64);

/// Where a conjugate-gradient solve stopped without converging.
#[derive(Debug, Clone, Copy)]
struct CgStop {
    iterations: usize,
    /// Last relative residual (NaN if none was measured).
    residual: f64,
}

/// Dry contact solution (SI units).
#[derive(Debug, Clone)]
pub struct DrySolution {
    /// Node positions (m) of the dry grid (`nodes` nodes over `+-DRY_HALF_DOMAIN b`).
    pub x_m: Vec<f64>,
    /// Contact pressure (Pa).
    pub p_pa: Vec<f64>,
    /// Gap between the deformed surfaces (m), 0 in contact.
    pub gap_m: Vec<f64>,
    /// Rigid-body approach `h0` of eq. 15 (m), with the workspace's `x0`.
    pub h0_m: f64,
    /// Maximum pressure (Pa).
    pub p_max_pa: f64,
    /// Contact half-width (m): half the extent of the loaded cells.
    pub half_width_m: f64,
    /// `dh0/dF` (m/N), eq. 9: exact derivative of the discrete dry problem with the active set
    /// fixed (one extra linear solve, see the module documentation).
    pub compliance_m_per_n: f64,
    /// Conjugate-gradient iterations of the main solve.
    pub iterations: usize,
    /// Final relative pressure change `sum|p - p~|/sum p` of the main solve (the eq.-19
    /// pressure criterion; below the tolerance `min(tol_p, 1e-8)`).
    pub residual_p: f64,
    /// Final relative load error `|sum p dx - w|/w`.
    pub residual_w: f64,
    /// Conjugate-gradient iterations of the compliance solve.
    pub compliance_iterations: usize,
    /// Hertz half-width (m).
    pub hertz_b_m: f64,
    /// Hertz pressure (Pa).
    pub hertz_p_pa: f64,
}

/// Grid, kernel and buffers of the dry problem (allocated once per workspace, on first use).
#[derive(Debug)]
pub(crate) struct DryGrid {
    n: usize,
    /// Node spacing and nodes in units of the solved load's Hertz half-width.
    dx: f64,
    x: Vec<f64>,
    kern: ElasticKernel,
    /// Dimensionless pressure `p/p_h`.
    p: Vec<f64>,
    /// Gap in units of `b^2/R` (0 in contact).
    gap: Vec<f64>,
    /// Scratch: the deflection `K P` (main solve), the residual (compliance solve).
    y: Vec<f64>,
    /// Conjugate direction.
    t: Vec<f64>,
    /// `M t` with the compliance matrix `M = -K/pi`.
    r: Vec<f64>,
    /// Previous pressure (main solve), the solution `v` (compliance solve).
    old: Vec<f64>,
    /// Loaded nodes `p > 0` fixed for the compliance solve.
    active: Vec<bool>,
}

impl DryGrid {
    pub(crate) fn new(n: usize) -> Self {
        let dx = 2.0 * DRY_HALF_DOMAIN / (n - 1) as f64;
        let x = (0..n).map(|i| -DRY_HALF_DOMAIN + i as f64 * dx).collect();
        Self {
            n,
            dx,
            x,
            kern: ElasticKernel::new(n, dx, 1.0),
            p: vec![0.0; n],
            gap: vec![0.0; n],
            y: vec![0.0; n],
            t: vec![0.0; n],
            r: vec![0.0; n],
            old: vec![0.0; n],
            active: vec![false; n],
        }
    }

    /// Polonsky-Keer CG for the dimensionless problem (load `f pi/2`, unit curvature, grid in
    /// units of the b of the load `f = 1`). Leaves P in `p` and the gap in `gap`; returns (Hc,
    /// iterations, final relative pressure change).
    fn solve(&mut self, f: f64, tol: f64) -> Result<CgDone, CgStop> {
        let n = self.n;
        let load = 0.5 * PI * f;
        self.hertz_start(f);
        let mut g_old = 1.0;
        let mut delta = 0.0;
        let max_it = CONTACT_MAX_IT_PER_NODE * n;
        let mut residual = f64::NAN;
        for it in 0..max_it {
            let (gg, nc) = self.gap_and_direction(delta, g_old);
            g_old = gg.max(1e-300);
            let tau = self.step_size(nc);
            let overlap = self.update_pressure(tau);
            delta = if overlap { 0.0 } else { 1.0 };
            let Some(change) = self.balance_load(load) else {
                break;
            };
            residual = change;
            if change < tol && it > 2 {
                return Ok((self.final_gap(), it + 1, change));
            }
        }
        Err(CgStop {
            iterations: max_it,
            residual,
        })
    }

    /// Initial guess: the Hertz pressure of load `f`; no conjugate direction yet.
    fn hertz_start(&mut self, f: f64) {
        let a = f.sqrt();
        for i in 0..self.n {
            let t = self.x[i] / a;
            self.p[i] = if t.abs() < 1.0 {
                a * (1.0 - t * t).sqrt()
            } else {
                0.0
            };
            self.t[i] = 0.0;
        }
    }

    /// The gap without rigid shift, `X^2/2 - K P/pi`, less its mean over the loaded nodes,
    /// and the new conjugate direction `t` (restarted when `delta = 0`). Returns (the squared
    /// gap norm over the loaded nodes, their count).
    fn gap_and_direction(&mut self, delta: f64, g_old: f64) -> (f64, usize) {
        let n = self.n;
        self.kern.convolve(&self.p, &mut self.y);
        let mut gsum = 0.0;
        let mut nc = 0usize;
        for i in 0..n {
            self.gap[i] = 0.5 * self.x[i] * self.x[i] - self.y[i] / PI;
            if self.p[i] > 0.0 {
                gsum += self.gap[i];
                nc += 1;
            }
        }
        let gbar = if nc > 0 { gsum / nc as f64 } else { 0.0 };
        let mut gg = 0.0;
        for i in 0..n {
            self.gap[i] -= gbar;
            if self.p[i] > 0.0 {
                gg += self.gap[i] * self.gap[i];
            }
        }
        for i in 0..n {
            self.t[i] = if self.p[i] > 0.0 {
                self.gap[i] + delta * (gg / g_old) * self.t[i]
            } else {
                0.0
            };
        }
        (gg, nc)
    }

    /// CG step length `tau = (gap . t)/(t . M t)` over the `nc` loaded nodes with the
    /// compliance `M = -K/pi` (it increases the gap), `M t` less its mean.
    fn step_size(&mut self, nc: usize) -> f64 {
        let n = self.n;
        self.kern.convolve(&self.t, &mut self.r);
        let mut rsum = 0.0;
        for v in self.r.iter_mut() {
            *v = -*v / PI;
        }
        for i in 0..n {
            if self.p[i] > 0.0 {
                rsum += self.r[i];
            }
        }
        let rbar = if nc > 0 { rsum / nc as f64 } else { 0.0 };
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..n {
            if self.p[i] > 0.0 {
                self.r[i] -= rbar;
                num += self.gap[i] * self.t[i];
                den += self.r[i] * self.t[i];
            }
        }
        if den != 0.0 {
            num / den
        } else {
            0.0
        }
    }

    /// `p -= tau t` on the loaded nodes (clamped at 0); unloaded nodes that overlap
    /// (negative gap) are loaded. Keeps the old pressure in `old`; returns whether any
    /// node overlapped (the next direction then restarts).
    fn update_pressure(&mut self, tau: f64) -> bool {
        self.old.copy_from_slice(&self.p);
        for i in 0..self.n {
            if self.p[i] > 0.0 {
                self.p[i] = (self.p[i] - tau * self.t[i]).max(0.0);
            }
        }
        let mut overlap = false;
        for i in 0..self.n {
            if self.old[i] <= 0.0 && self.gap[i] < 0.0 {
                self.p[i] -= tau * self.gap[i];
                overlap = true;
            }
        }
        overlap
    }

    /// Zero end pressures and scale `p` to the load (eq. 16); returns the relative pressure
    /// change `sum|p - old|/sum p`, or None if the pressure vanished or is NaN.
    fn balance_load(&mut self, load: f64) -> Option<f64> {
        let n = self.n;
        self.p[0] = 0.0;
        self.p[n - 1] = 0.0;
        let s: f64 = self.dx * self.p.iter().sum::<f64>();
        if s.is_nan() || s <= 0.0 {
            return None;
        }
        for p in self.p.iter_mut() {
            *p *= load / s;
        }
        let (mut dsum, mut psum) = (0.0, 0.0);
        for i in 0..n {
            dsum += (self.p[i] - self.old[i]).abs();
            psum += self.p[i];
        }
        Some(dsum / psum)
    }

    /// Final gap and rigid shift: gap = Hc + X^2/2 - KP/pi = 0 on contact; returns Hc.
    fn final_gap(&mut self) -> f64 {
        self.kern.convolve(&self.p, &mut self.y);
        let (mut s0, mut m0) = (0.0, 0usize);
        for i in 0..self.n {
            self.gap[i] = 0.5 * self.x[i] * self.x[i] - self.y[i] / PI;
            if self.p[i] > 0.0 {
                s0 += self.gap[i];
                m0 += 1;
            }
        }
        let hc = -s0 / m0.max(1) as f64;
        for v in self.gap.iter_mut() {
            *v += hc;
        }
        hc
    }

    /// `dHc/dload` at the current solution with the active set `C = {p > 0}` fixed: CG on
    /// `M_CC v = 1` (`M = -K/pi`), then `dHc/dload = -1/(dX sum v)`. Returns (value,
    /// iterations, final relative residual norm).
    fn dhc_dload(&mut self) -> Result<CgDone, CgStop> {
        let n = self.n;
        // v in self.old, residual in self.gap-sized buffers: reuse t (direction), r (M t),
        // y (residual)
        for (a, p) in self.active.iter_mut().zip(&self.p) {
            *a = *p > 0.0;
        }
        let act = &self.active;
        let nc = act.iter().filter(|a| **a).count();
        if nc == 0 {
            return Err(CgStop {
                iterations: 0,
                residual: f64::NAN,
            });
        }
        for i in 0..n {
            self.old[i] = 0.0;
            self.y[i] = if act[i] { 1.0 } else { 0.0 };
            self.t[i] = self.y[i];
        }
        let mut rr: f64 = nc as f64;
        let r0 = rr.sqrt();
        let max_it = COMPLIANCE_MAX_IT_PER_NODE * n;
        for it in 0..max_it {
            if rr.sqrt() <= COMPLIANCE_TOL * r0 {
                let s: f64 = self.old.iter().sum();
                return Ok((-1.0 / (self.dx * s), it, rr.sqrt() / r0));
            }
            self.kern.convolve(&self.t, &mut self.r);
            let mut tmt = 0.0;
            for i in 0..n {
                self.r[i] = if act[i] { -self.r[i] / PI } else { 0.0 };
                tmt += self.t[i] * self.r[i];
            }
            if tmt.is_nan() || tmt <= 0.0 {
                return Err(CgStop {
                    iterations: it,
                    residual: rr.sqrt() / r0,
                });
            }
            let a = rr / tmt;
            let mut rr_new = 0.0;
            for i in 0..n {
                self.old[i] += a * self.t[i];
                self.y[i] -= a * self.r[i];
                rr_new += self.y[i] * self.y[i];
            }
            let bta = rr_new / rr;
            rr = rr_new;
            for i in 0..n {
                self.t[i] = self.y[i] + bta * self.t[i];
            }
        }
        Err(CgStop {
            iterations: max_it,
            residual: rr.sqrt() / r0,
        })
    }
}

impl DryGrid {
    /// Dry contact of `c` on this grid to the relative pressure tolerance `tol`, with the
    /// kernel reference length `x0_m` (see [`DrySolution`] and the module documentation).
    pub(crate) fn solve_contact(
        &mut self,
        c: &ContactInput,
        tol: f64,
        x0_m: f64,
    ) -> Result<DrySolution, EhlError> {
        c.validate(false)?;
        let b = c.hertz_b_m();
        let ph = c.hertz_p_pa();
        let hs = b * b / c.r_eq_m;
        let n = self.n;
        let not_conv = |solve: &'static str, tolerance: f64, max_it_per_node: usize| {
            move |stop: CgStop| EhlError::DryNotConverged {
                solve,
                iterations: stop.iterations,
                max_iterations: max_it_per_node * n,
                residual: stop.residual,
                tolerance,
                force_n: c.force_n,
                r_eq_m: c.r_eq_m,
                nodes: n,
            }
        };
        let (hc, it, residual_p) =
            self.solve(1.0, tol)
                .map_err(not_conv("contact", tol, CONTACT_MAX_IT_PER_NODE))?;
        let residual_w = (self.dx * self.p.iter().sum::<f64>() - 0.5 * PI).abs() / (0.5 * PI);
        let lnb = (b / x0_m).ln();
        // h0 = -hs (Hc + lnb * sum P dX / pi), sum P dX = pi/2
        let h0_m = -hs * (hc + 0.5 * lnb);
        // compliance: load = (pi/2) F/F_ref on the fixed grid of F_ref = F
        let (dhc, cit, _) = self.dhc_dload().map_err(not_conv(
            "compliance",
            COMPLIANCE_TOL,
            COMPLIANCE_MAX_IT_PER_NODE,
        ))?;
        let dh0_dload = -hs * (dhc + lnb / PI);
        let compliance_m_per_n = dh0_dload * 0.5 * PI / c.force_n;
        let p_pa: Vec<f64> = self.p.iter().map(|p| p * ph).collect();
        let sol = DrySolution {
            x_m: self.x.iter().map(|x| x * b).collect(),
            p_max_pa: p_pa.iter().cloned().fold(0.0, f64::max),
            p_pa,
            gap_m: self.gap.iter().map(|v| v.max(0.0) * hs).collect(),
            h0_m,
            half_width_m: self.loaded_half_width() * b,
            compliance_m_per_n,
            iterations: it,
            residual_p,
            residual_w,
            compliance_iterations: cit,
            hertz_b_m: b,
            hertz_p_pa: ph,
        };
        if !(sol.h0_m.is_finite()
            && sol.compliance_m_per_n.is_finite()
            && sol.compliance_m_per_n > 0.0
            && sol.p_pa.iter().all(|p| p.is_finite()))
        {
            return Err(EhlError::NonFinite {
                what: "dry solution",
                iteration: it,
                force_n: c.force_n,
                r_eq_m: c.r_eq_m,
                u_entrain_m_s: 0.0,
            });
        }
        Ok(sol)
    }

    /// Half the extent of the loaded cells (in units of `b`), 0 if none.
    fn loaded_half_width(&self) -> f64 {
        let (mut lo, mut hi) = (usize::MAX, 0);
        for (i, &p) in self.p.iter().enumerate() {
            if p > 0.0 {
                lo = lo.min(i);
                hi = hi.max(i);
            }
        }
        if hi >= lo {
            0.5 * ((hi - lo) as f64 + 1.0) * self.dx
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::samples::pitch_contact;
    use super::*;

    /// A contact solve that cannot reach its tolerance (0 here) within 20 iterations per node
    /// fails with `DryNotConverged`, carrying the iterations done, the limit and the last
    /// residual.
    #[test]
    fn non_convergence_is_a_typed_error() {
        let mut g = DryGrid::new(64);
        match g.solve_contact(&pitch_contact(10135.0, 2400.0, 1.0), 0.0, 2e-3) {
            Err(EhlError::DryNotConverged {
                solve,
                iterations,
                max_iterations,
                residual,
                tolerance,
                nodes,
                ..
            }) => {
                assert_eq!(solve, "contact");
                assert_eq!((iterations, max_iterations, nodes), (20 * 64, 20 * 64, 64));
                assert_eq!(tolerance, 0.0);
                assert!(
                    residual.is_finite() && residual >= 0.0,
                    "residual {residual:e}"
                );
            }
            other => panic!("expected DryNotConverged, got {other:?}"),
        }
    }

    /// The fixed-active-set derivative `dHc/dload` equals a central difference of two dry
    /// solves on the same grid at load `(pi/2)(1 +- d)` whose active sets are identical to the
    /// base solution's (so the difference measures the same smooth branch), solved to 1e-13.
    #[test]
    fn compliance_solve_matches_careful_finite_difference() {
        for n in [200usize, 1024] {
            let mut g = DryGrid::new(n);
            g.solve(1.0, 1e-13).unwrap();
            let act: Vec<bool> = g.p.iter().map(|p| *p > 0.0).collect();
            let (dhc, _, _) = g.dhc_dload().unwrap();
            let d = 1e-5;
            let (hp, _, _) = g.solve(1.0 + d, 1e-13).unwrap();
            let act_p: Vec<bool> = g.p.iter().map(|p| *p > 0.0).collect();
            let (hm, _, _) = g.solve(1.0 - d, 1e-13).unwrap();
            let act_m: Vec<bool> = g.p.iter().map(|p| *p > 0.0).collect();
            assert!(
                act == act_p && act == act_m,
                "active set changed at n = {n}"
            );
            let fd = (hp - hm) / (2.0 * d * 0.5 * PI);
            println!("n {n}: dHc/dload {dhc} fd {fd} rel {:e}", dhc / fd - 1.0);
            assert!((dhc / fd - 1.0).abs() < 1e-8, "n {n}: {dhc} vs {fd}");
        }
    }
}
