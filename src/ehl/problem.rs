//! The dimensionless problem of one solve: reference scales and the coefficients of eq. 14.
//!
//! Variables (Venner & Lubrecht) with the Hertz values `(b_r, p_r, R_r, w_r)` of a reference
//! load: `X = x/b_r`, `P = p/p_r`, `H = h R_r/b_r^2`.
//! * Reynolds (eq. 14 divided by `12 u_e`): see `reynolds`.
//! * Film (eq. 15): `H = Hc + (R_r/R) X^2/2 - (1/pi) sum_j K_{|i-j|} P_j`; `Hc` absorbs `h0` and
//!   the `x0` term: `h0 = -(b_r^2/R_r)[Hc + (1/pi) ln(b_r/x0) sum_j P_j dX]`.
//! * Load (eq. 16): `sum_j P_j dX = (pi/2) w/w_r`.

use super::input::ContactInput;
use super::lubricant::Lubricant;
use std::f64::consts::PI;

/// Film floor (dimensionless `H`) in the flow coefficients: a Newton iterate may touch
/// `H <= 0`; there the derivatives by `H` are zero.
pub(super) const H_FLOOR: f64 = 1e-9;

/// The two criteria of eq. 19 as measured after a Newton step: (relative pressure change
/// `sum|P - P~|/sum|P|`, relative load error `|sum P dX - load|/load`).
pub(super) type Eq19 = (f64, f64);

/// Reference scales of a (sequence of) solve(s): the Hertz values of the reference load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scales {
    /// Hertz half-width `b_r` (m).
    pub(crate) b: f64,
    /// Hertz pressure `p_r` (Pa).
    pub(crate) ph: f64,
    /// Equivalent radius `R_r` (m).
    pub(crate) r: f64,
    /// Load per unit width `w_r` (N/m).
    pub(crate) w: f64,
}

impl Scales {
    /// The Hertz scales of `c` itself.
    pub(super) fn of(c: &ContactInput) -> Self {
        let w = c.w_n_per_m();
        Self {
            b: c.hertz_b_m(),
            ph: c.hertz_p_pa(),
            r: c.r_eq_m,
            w,
        }
    }

    /// Film scale `b_r^2/R_r` (m): `h = H b_r^2/R_r`.
    pub(super) fn h_scale(&self) -> f64 {
        self.b * self.b / self.r
    }
}

/// Coefficients of the dimensionless eqs. 14-16 for one operating point.
pub(super) struct Problem<'a> {
    /// Reference scales.
    pub(super) sc: Scales,
    /// Curvature ratio `R_r/R` of the rigid gap `(R_r/R) X^2/2` (eq. 15).
    pub(super) geo: f64,
    /// Dimensionless load `(pi/2) w/w_r` = `sum P dX` (eq. 16).
    pub(super) load: f64,
    /// `lambda = 12 eta0 u_e R_r^2/(b_r^3 p_r)` (eq. 14 divided by `12 u_e`).
    pub(super) lambda: f64,
    /// Backward-Euler coefficient `b_r/(u_e dt)` (0 for steady).
    pub(super) beta: f64,
    /// `rho H` of the previous time level (`None`: steady problem).
    pub(super) q_old: Option<&'a [f64]>,
    pub(super) lub: &'a Lubricant,
    /// Sliding speed magnitude `|u_g - u_p|` (m/s).
    pub(super) us_abs: f64,
    /// Eyring stress `tau0` (Pa), `inf` for Newtonian.
    pub(super) tau0: f64,
    /// Ree-Eyring with finite `tau0`: the face flow factor `Phi(S, t)` of `ehl::rheology`.
    pub(super) eyring: bool,
    /// `t = kappa H dP/dX` (`t = h (dp/dx)/(2 tau0)` in dimensionless variables).
    pub(super) kappa: f64,
    /// Entrainment speed `u_e` (m/s).
    pub(super) u_e: f64,
}

impl<'a> Problem<'a> {
    /// The steady problem of `c` on the grid scales `sc`.
    pub(super) fn new(c: &ContactInput, lub: &'a Lubricant, sc: Scales) -> Self {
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
