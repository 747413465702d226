//! Exact isothermal Ree-Eyring flow of a thin film (the generalized Reynolds equation of
//! eq. 14 with Yang & Wen's (1990) integrals evaluated in closed form).
//!
//! Momentum balance makes the shear stress linear across the film (eq. 17):
//! `tau(z) = tau1 + z dp/dx`. A Ree-Eyring fluid has shear rate
//! `du/dz = (tau0/eta) sinh(tau/tau0)`, i.e. the Yang-Wen effective viscosity
//! `eta* = eta (tau/tau0)/sinh(tau/tau0)` with `F0 = int dz/eta*`, `F1 = int z dz/eta*`,
//! `eta_e = h/F0(h)`, `eta'_e = h^2/F1(h)`. With `rho` uniform across the film (isothermal)
//! the integrals are elementary. In the dimensionless groups
//!
//! * `S = eta (u_g - u_p)/(tau0 h)` (Couette stress of the Newtonian fluid over `tau0`),
//! * `t = h (dp/dx)/(2 tau0)` (half the pressure-gradient stress difference across the film),
//!
//! the no-slip conditions `u(0) = u_p`, `u(h) = u_g` give the mid-film stress `tau_m`:
//! `sinh(tau_m/tau0) = S B(t)`, `B(t) = t/sinh t`, and the surface stresses
//! `tau(0) = tau0 (asinh(S B) - t)`, `tau(h) = tau0 (asinh(S B) + t)`. The volume flux is
//!
//! `q = u_e h - (h^3/(12 eta)) Phi(S, t) dp/dx`,
//! `Phi = A(t) sqrt(1 + S^2 B(t)^2)`, `A(t) = 3 (t cosh t - sinh t)/t^3`,
//!
//! exactly (the Couette flux stays `u_e h` because `sinh` is odd). So eq. 14 becomes
//! `d/dx[(rho h^3/(12 eta)) Phi dp/dx] = d(rho u_e h)/dx + d(rho h)/dt`: in Yang-Wen's notation
//! `rho* = rho_e = rho` and `(rho/eta)_e = rho Phi/eta`. `Phi` is even in `S` and `t`,
//! `Phi = 1 + O(S^2 + t^2)`, and `Phi -> 1` as `tau0 -> infinity` (Newtonian Reynolds). Two
//! limits: a pure Poiseuille flow (`S = 0`) has `Phi = A(t) >= 1`; a Couette-dominated flow
//! (`t -> 0`) has `Phi = sqrt(1 + S^2) = cosh(tau/tau0)`, the tangent (not the secant)
//! fluidity, because a small pressure gradient perturbs the shear rate by `cosh(tau/tau0)/eta`.
//! (The former film-constant secant viscosity `eta asinh(S)/S` under-estimated the pressure
//! flow by `S/(asinh(S) sqrt(1 + S^2))`, a factor ~ln(2S) at high slip.)

/// Up to `|t| = T_EXACT` the flow factor is exact; beyond, its `t` argument saturates smoothly
/// (C^1) toward `T_SAT` (`t_eff = T_EXACT + (T_SAT - T_EXACT) tanh((|t| - T_EXACT)/(T_SAT -
/// T_EXACT))`). Why: at the film-rupture point the pressure falls from hundreds of MPa to 0
/// within a cell while the viscosity returns to ambient, so the discrete gradient stress
/// `h dp/dx` there reaches hundreds of MPa (`t` ~ 30-90 at `tau0` = 5 MPa) and the exact
/// `Phi ~ 3 e^t/(2 t^2)` (~1e14) makes the Newton iteration around the moving cavitation front
/// cycle. Such stresses are far beyond any lubricant's limiting shear stress (the Eyring law is
/// not credible there); `T_EXACT` = 6 is 60 MPa of pressure-gradient stress at 5 MPa. Inside the
/// contact (`|t|` < 1) the factor is exact.
pub const T_EXACT: f64 = 6.0;
/// Saturation value of `|t|` (see [`T_EXACT`]).
pub const T_SAT: f64 = 10.0;

/// `(t_eff, dt_eff/dt)`.
fn saturate(t: f64) -> (f64, f64) {
    let a = t.abs();
    if a <= T_EXACT {
        (t, 1.0)
    } else {
        let w = T_SAT - T_EXACT;
        let th = ((a - T_EXACT) / w).tanh();
        ((T_EXACT + w * th).copysign(t), 1.0 - th * th)
    }
}

/// `(sinh t, cosh t)` where the closed forms of `A(t)`, [`b_fn`] need them (|t| >= 0.1;
/// unused below).
fn sinh_cosh(t: f64) -> (f64, f64) {
    if t.abs() < 0.1 {
        (f64::NAN, f64::NAN)
    } else {
        (t.sinh(), t.cosh())
    }
}

/// `(A(t), A'(t))`, `A(t) = 3 (t cosh t - sinh t)/t^3` (series below |t| = 0.1).
#[cfg(test)]
fn a_fn(t: f64) -> (f64, f64) {
    a_fn_sc(t, sinh_cosh(t))
}

/// `(A(t), A'(t))`, `A(t) = 3 (t cosh t - sinh t)/t^3` (series below |t| = 0.1), with
/// `(sinh t, cosh t)` from [`sinh_cosh`].
fn a_fn_sc(t: f64, (sh, ch): (f64, f64)) -> (f64, f64) {
    let t2 = t * t;
    if t.abs() < 0.1 {
        (
            1.0 + t2 * (1.0 / 10.0 + t2 * (1.0 / 280.0 + t2 * (1.0 / 15120.0 + t2 / 1330560.0))),
            t * (1.0 / 5.0 + t2 * (1.0 / 70.0 + t2 * (1.0 / 2520.0 + t2 / 166320.0))),
        )
    } else {
        let a = 3.0 * (t * ch - sh) / (t2 * t);
        (a, 3.0 * sh / t2 - 3.0 * a / t)
    }
}

/// `(B(t), B'(t))`, `B(t) = t/sinh t` (series below |t| = 0.1).
fn b_fn(t: f64) -> (f64, f64) {
    b_fn_sc(t, sinh_cosh(t))
}

/// [`b_fn`] with `(sinh t, cosh t)` from [`sinh_cosh`].
fn b_fn_sc(t: f64, (sh, ch): (f64, f64)) -> (f64, f64) {
    let t2 = t * t;
    if t.abs() < 0.1 {
        (
            1.0 + t2
                * (-1.0 / 6.0
                    + t2 * (7.0 / 360.0 + t2 * (-31.0 / 15120.0 + t2 * 127.0 / 604800.0))),
            t * (-1.0 / 3.0 + t2 * (7.0 / 90.0 + t2 * (-31.0 / 2520.0 + t2 * 127.0 / 75600.0))),
        )
    } else {
        (t / sh, (sh - t * ch) / (sh * sh))
    }
}

/// Pressure-flow factor `Phi(S, t)` of the Ree-Eyring film and its partial derivatives
/// `(Phi, dPhi/dS, dPhi/dt)` (see the module documentation).
pub fn eyring_flow_factor(s: f64, t: f64) -> (f64, f64, f64) {
    let (tc, dtc) = saturate(t);
    // sinh and cosh once for both factors
    let sc = sinh_cosh(tc);
    let (a, da) = a_fn_sc(tc, sc);
    let (b, db) = b_fn_sc(tc, sc);
    let sb = s * b;
    let r = (1.0 + sb * sb).sqrt();
    let phi = a * r;
    let dphi_ds = a * sb * b / r;
    let dphi_dt = (da * r + a * sb * s * db / r) * dtc;
    (phi, dphi_ds, dphi_dt)
}

/// Shear stress on the lower surface `z = 0` over `tau0`: `asinh(S B(t)) - t` (signed `S`,
/// `t`; eq. 17 at `z = 0` with the Eyring `eta_e`, `eta'_e`). Newtonian limit `S - t`.
pub fn eyring_lower_surface_stress(s: f64, t: f64) -> f64 {
    (s * b_fn(saturate(t).0).0).asinh() - t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference by quadrature of the velocity profile: for given (S, t) find the mid stress
    /// by bisection on the no-slip condition, then integrate u(z) (Simpson, 4000 panels) for
    /// the flux; compare with the closed forms. Units: tau0 = eta = h = 1, so S = u_s and
    /// dp/dx = 2t.
    fn quadrature(s: f64, t: f64) -> (f64, f64) {
        let g = 2.0 * t;
        let slide = |tau1: f64| {
            // u(1) - u(0) = int_0^1 sinh(tau1 + g z) dz
            let m = 4000;
            let hz = 1.0 / m as f64;
            let mut acc = 0.0;
            for k in 0..=m {
                let w = if k == 0 || k == m {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                acc += w * (tau1 + g * k as f64 * hz).sinh();
            }
            acc * hz / 3.0
        };
        let (mut lo, mut hi) = (-60.0, 60.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if slide(mid) < s {
                lo = mid
            } else {
                hi = mid
            }
        }
        let tau1 = 0.5 * (lo + hi);
        // flux relative to the lower wall: int_0^1 u(z) dz with u(z) = int_0^z sinh(..)
        //   = int_0^1 (1 - z) sinh(tau1 + g z) dz
        let m = 4000;
        let hz = 1.0 / m as f64;
        let mut q = 0.0;
        for k in 0..=m {
            let z = k as f64 * hz;
            let w = if k == 0 || k == m {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            q += w * (1.0 - z) * (tau1 + g * z).sinh();
        }
        q *= hz / 3.0;
        // q = u_e h - h^3/(12 eta) Phi dp/dx - u_p h = s/2 - Phi 2t/12
        let phi = if t != 0.0 {
            (s / 2.0 - q) * 6.0 / t
        } else {
            f64::NAN
        };
        (phi, tau1)
    }

    #[test]
    fn flow_factor_and_stress_match_quadrature() {
        for &s in &[0.0, 0.3, 1.0, 5.0, 40.0, -7.0] {
            for &t in &[0.02, 0.09, 0.11, 0.5, 1.5, 4.0, -2.0, 5.9] {
                let (phi_q, tau1_q) = quadrature(s, t);
                let (phi, _, _) = eyring_flow_factor(s, t);
                assert!(
                    (phi / phi_q - 1.0).abs() < 1e-8,
                    "S {s} t {t}: Phi {phi} vs quadrature {phi_q}"
                );
                let tau1 = eyring_lower_surface_stress(s, t);
                assert!(
                    (tau1 - tau1_q).abs() < 1e-8 * (1.0 + tau1.abs()),
                    "S {s} t {t}: tau(0) {tau1} vs {tau1_q}"
                );
            }
        }
    }

    #[test]
    fn flow_factor_derivatives_and_limits() {
        for &s in &[0.0, 0.5, 3.0, 200.0] {
            for &t in &[0.0, 0.05, 0.0999, 0.1001, 0.7, 3.0, 5.0, 7.0, 15.0] {
                let (phi, ds, dt) = eyring_flow_factor(s, t);
                let e = 1e-6;
                let fd_s =
                    (eyring_flow_factor(s + e, t).0 - eyring_flow_factor(s - e, t).0) / (2.0 * e);
                let fd_t =
                    (eyring_flow_factor(s, t + e).0 - eyring_flow_factor(s, t - e).0) / (2.0 * e);
                assert!((ds - fd_s).abs() < 1e-6 * (1.0 + phi), "dS at {s} {t}");
                assert!((dt - fd_t).abs() < 1e-6 * (1.0 + phi), "dt at {s} {t}");
            }
        }
        // Newtonian limit: exactly 1 for vanishing S and t, Couette limit cosh, Poiseuille A
        assert_eq!(eyring_flow_factor(1e-20, 1e-20).0, 1.0);
        assert_eq!(eyring_flow_factor(0.0, 0.0), (1.0, 0.0, 0.0));
        let (p, _, _) = eyring_flow_factor(10.0, 1e-9);
        assert!((p / 101f64.sqrt() - 1.0).abs() < 1e-15);
        assert_eq!(eyring_lower_surface_stress(1e-20, 1e-20), 0.0);
        assert!((eyring_lower_surface_stress(1e-9, 0.0) / 1e-9 - 1.0).abs() < 1e-15);
        // continuity of the series/closed-form switch
        for f in [a_fn, b_fn] {
            let (lo, hi) = (f(0.1 - 1e-12), f(0.1 + 1e-12));
            assert!((lo.0 - hi.0).abs() < 1e-13 && (lo.1 - hi.1).abs() < 1e-11);
        }
    }
}
