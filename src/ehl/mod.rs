//! Elastohydrodynamic line contact (paper section 3.3-3.4, eqs. 9, 14-19).
//!
//! Pure numerics: no I/O, no printing. One tooth-pair contact is modelled as an infinitely long
//! line contact of two elastic cylinders of equivalent radius `R` (paper eq. 15) lubricated by a
//! piezo-viscous, compressible, optionally Ree-Eyring fluid (eqs. 14, 17) with the Reynolds
//! cavitation condition `p >= 0`, load balance (eq. 16) fixing the rigid-body approach `h0`, and
//! the convergence criteria of eq. 19.
//!
//! # Sign and unit conventions
//! * `x` runs in the entrainment (rolling) direction; the inlet is at negative `x`.
//! * `E'` = `e_reduced_pa` = `E/(1-nu^2)` for two equal bodies (230.77 GPa for steel); then
//!   `b = sqrt(8 w R/(pi E'))` and the deflection coefficient is `4/(pi E')` as in eq. 15.
//! * `h0` is the rigid-body approach of eq. 15 (`h = -h0 + x^2/2R - v(x)`): it grows with load.
//!   Its absolute value depends on the log-kernel reference length `x0` through
//!   `(4w/(pi E')) ln x0`, hence so does the contact compliance `dh0/dF` (eq. 9): for a dry
//!   contact `dh0/dF = (4/(pi E' L)) ln(2 x0/b)`. The constant Hertz stiffness
//!   `k_h = pi E' L/4` corresponds to `x0 = e b/2`. `x0` is a physical input (e.g. distance
//!   from the contact to the tooth centre line, a few mm) supplied by the caller.
//! * Surface speeds `u_p` (pinion, lower surface `z = 0`) and `u_g` (gear, `z = h`); entrainment
//!   `u_e = (u_p + u_g)/2 > 0` is required; sliding `u_g - u_p` enters eq. 17.
//!
//! # Numerical method (why)
//! A dense Newton method costs O(N^3) per iteration (0.8-4 s at N = 1025 in numpy). Here the
//! unknowns are nodal `p` and `h` coupled (Hughes, Elcoat & Evans 2000 "differential
//! deflection"): the elastic equation is differenced twice, so its influence coefficients decay
//! like 1/k^2 and a banded truncation is a good preconditioner. Each Newton step solves the
//! *exact* linearisation by left-preconditioned GMRES whose matrix-vector products use DC-FFT
//! (O(N log N)); the preconditioner is a banded LU (partial pivoting) with the two dense rows
//! (load balance eq. 16, elastic slope) added by a rank-2 Woodbury correction, refactored only
//! when the active set changes (in transient steps the Reynolds rows of up to 8 nodes whose
//! active status changed are further Woodbury corrections, and the factorisation is renewed
//! when GMRES slows down). Cavitation (Reynolds condition) is a primal-dual active set
//! downstream of the pressure peak; since its front moves about one cell per Newton step, a
//! cold solve uses nested iteration (the same problem on N/2, N/4, ... >= 96 nodes first, each
//! interpolated as the initial guess of the next), starting from the Hertz pressure and the
//! Moes film. If Newton fails the solver falls back to a direct start and then to continuation
//! in load. Converged means eq. 19 (pressure change and load error <= tol) with a full step.
//! All results are checked for finiteness.
//!
//! # Derived quantities
//! * `h_c_upper_m` (the "upper limit of the central film" of eq. 2): maximum film thickness
//!   over the Hertzian zone `|x| <= b`.
//! * `compliance_m_per_n` = `dh0/dF` (eq. 9) by exact differentiation of the discrete
//!   equations (one extra linear solve with the converged Jacobian).
//! * `squeeze_damping_n_s_per_m` = `c_sq = dF/d(dh0/dt)` at fixed `h0` in the quasi-static
//!   (low-frequency) limit: the film follows its steady shape, `d(rho h)/dt =
//!   (d(rho h)/dh0)_steady dh0/dt`, this source enters eq. 14's time term, and the extra load
//!   needed to keep `h0` fixed is computed by a second linear solve. Checked against the lag of
//!   `h0` in a transient load ramp (`F = F_s(h0) + c_sq dh0/dt`).
//! * Friction (eqs. 17-18): shear stress on the pinion surface (z = 0), integrated from the
//!   inlet to the rupture point: Newtonian `eta u_s/h - (h/2) dp/dx`, Ree-Eyring the exact
//!   `tau0 (asinh(S t/sinh t) - t)` ([`rheology`]; first order in `t` it is the Couette Eyring
//!   stress `tau0 asinh(S)` plus the Poiseuille part).
//!
//! # Rheology (eq. 14)
//! The Ree-Eyring generalized Reynolds equation is solved in its exact isothermal form (the
//! Yang-Wen integrals `F0`, `F1` of `eta* = eta (tau/tau0)/sinh(tau/tau0)` with the linear
//! stress of eq. 17 evaluated in closed form, [`rheology`]): the pressure flux carries the
//! face factor `Phi(S, t)` (`S` the Couette, `t` the pressure-gradient stress over `tau0`),
//! included in the exact Newton Jacobian. (Until solver revision 2 a film-constant secant
//! viscosity `eta asinh(S)/S` was used: it neglects the gradient stress and takes the secant
//! instead of the tangent fluidity; at the default pitch point the exact form changes h_c by
//! -0.5 %, h_min by -1.9 %, p_max by -4 % (outlet spike) and mu by +3 %.)
//!
//! # Transient
//! [`EhlWorkspace::solve_transient`] takes one backward-Euler step (first order in time) of
//! eq. 14 from a [`TransientState`]; the grid scale (Hertz width of the state's reference load)
//! is kept while the current Hertz width stays within 0.6-1.3 of it, otherwise the state is
//! remapped (pressure and `rho h` interpolated, the old film outside the old domain evaluated
//! from eq. 15, `h0` continuous), so a sequence can follow a mesh-cycle load history. For
//! comparisons on the same grid use [`EhlWorkspace::solve_steady_on_state_grid`].
//!
//! See [`EhlWorkspace`] for the entry points; free functions [`solve_steady`], [`solve_dry`],
//! [`solve_transient`] allocate a workspace per call.

mod band;
mod dry;
pub mod kernel;
pub mod reference;
pub mod rheology;
mod solver;

pub use dry::DrySolution;
pub use solver::{EhlWorkspace, TransientState};

use std::f64::consts::PI;

/// Pressure-viscosity law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ViscosityModel {
    /// Roelands: `eta = eta0 exp{(ln eta0 + 9.67)[(1 + p/p0)^z - 1]}`,
    /// `z = alpha p0/(ln eta0 + 9.67)` (so that the low-pressure slope equals `alpha`).
    Roelands {
        /// Roelands reference pressure (Pa), 1.96e8.
        p0_pa: f64,
    },
    /// Barus: `eta = eta0 exp(alpha p)`.
    Barus,
}

/// Pressure-density law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DensityModel {
    /// Dowson-Higginson: `rho/rho0 = 1 + 0.6e-9 p/(1 + 1.7e-9 p)` (p in Pa).
    DowsonHigginson,
    /// `rho = rho0`.
    Incompressible,
}

/// Rheology of the lubricant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Rheology {
    /// Newtonian fluid.
    Newtonian,
    /// Ree-Eyring fluid, shear rate `(tau0/eta) sinh(tau/tau0)`: the exact isothermal
    /// generalized Reynolds equation (eq. 14, Yang & Wen's integrals in closed form, see
    /// [`rheology`]): pressure flux `(rho h^3/(12 eta)) Phi(S, t) dp/dx` with
    /// `S = eta (u_g - u_p)/(tau0 h)`, `t = h (dp/dx)/(2 tau0)`, `rho* = rho_e = rho`, and the
    /// exact surface stress of eq. 17 `tau(0) = tau0 (asinh(S t/sinh t) - t)` for friction.
    /// `tau0 -> infinity` gives `Phi = 1` and the Newtonian equations (to round-off at
    /// `tau0` = 1e30; exactly the Newtonian code path for `tau0 = inf`).
    ReeEyring {
        /// Eyring stress (Pa); a few MPa for gear oils.
        tau0_pa: f64,
    },
}

/// Lubricant properties (isothermal).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Lubricant {
    /// Ambient viscosity (Pa s).
    pub eta0_pa_s: f64,
    /// Pressure-viscosity coefficient (1/Pa).
    pub alpha_pv_per_pa: f64,
    /// Ambient density (kg/m^3).
    pub rho0_kg_m3: f64,
    /// Viscosity law.
    pub viscosity: ViscosityModel,
    /// Density law.
    pub density: DensityModel,
    /// Rheology.
    pub rheology: Rheology,
}

impl Lubricant {
    /// The paper's M1 oil (eta0 0.1135 Pa s, rho0 908 kg/m^3, alpha 19.95 GPa^-1) with the
    /// paper's model: Roelands (p0 = 1.96e8 Pa), Dowson-Higginson density, Ree-Eyring with the
    /// given `tau0` (5 MPa is a common value for gear oils; the paper does not state it).
    pub fn m1(tau0_pa: f64) -> Self {
        Self {
            eta0_pa_s: 0.1135,
            alpha_pv_per_pa: 19.95e-9,
            rho0_kg_m3: 908.0,
            viscosity: ViscosityModel::Roelands { p0_pa: 1.96e8 },
            density: DensityModel::DowsonHigginson,
            rheology: Rheology::ReeEyring { tau0_pa },
        }
    }

    /// M1 with the simplest physics (Barus, incompressible, Newtonian): the setting of the
    /// Moes fit.
    pub fn m1_newtonian_barus_incompressible() -> Self {
        Self {
            viscosity: ViscosityModel::Barus,
            density: DensityModel::Incompressible,
            rheology: Rheology::Newtonian,
            ..Self::m1(f64::INFINITY)
        }
    }

    /// Roelands exponent `z = alpha p0/(ln eta0 + 9.67)` (eta0 in Pa s); 0.5218 for M1.
    pub fn roelands_z(&self, p0_pa: f64) -> f64 {
        self.alpha_pv_per_pa * p0_pa / (self.eta0_pa_s.ln() + 9.67)
    }

    /// `(ln(eta/eta0), d ln(eta)/dp)` at pressure `p` (Pa); negative `p` is treated as 0.
    pub fn ln_viscosity_ratio(&self, p_pa: f64) -> (f64, f64) {
        let p = p_pa.max(0.0);
        match self.viscosity {
            ViscosityModel::Barus => (self.alpha_pv_per_pa * p, self.alpha_pv_per_pa),
            ViscosityModel::Roelands { p0_pa } => {
                let a = self.eta0_pa_s.ln() + 9.67;
                let z = self.roelands_z(p0_pa);
                let base = 1.0 + p / p0_pa;
                let pw = base.powf(z);
                (a * (pw - 1.0), a * z * pw / base / p0_pa)
            }
        }
    }

    /// Newtonian (low-shear) viscosity (Pa s) at pressure `p` (Pa).
    pub fn viscosity_pa_s(&self, p_pa: f64) -> f64 {
        self.eta0_pa_s * self.ln_viscosity_ratio(p_pa).0.exp()
    }

    /// `(rho/rho0, d(rho/rho0)/dp)` at pressure `p` (Pa).
    pub fn density_ratio(&self, p_pa: f64) -> (f64, f64) {
        let p = p_pa.max(0.0);
        match self.density {
            DensityModel::Incompressible => (1.0, 0.0),
            DensityModel::DowsonHigginson => {
                let d = 1.0 + 1.7e-9 * p;
                (1.0 + 0.6e-9 * p / d, 0.6e-9 / (d * d))
            }
        }
    }

    /// Eyring stress `tau0` (Pa), `+inf` for Newtonian.
    pub fn tau0_pa(&self) -> f64 {
        match self.rheology {
            Rheology::Newtonian => f64::INFINITY,
            Rheology::ReeEyring { tau0_pa } => tau0_pa,
        }
    }

    /// Shear stress (Pa) of a simple shear flow at shear rate `gamma` (1/s) and viscosity `eta`:
    /// `eta gamma` (Newtonian) or `tau0 asinh(eta gamma/tau0)` (Ree-Eyring).
    pub fn shear_stress_pa(&self, eta_pa_s: f64, gamma_per_s: f64) -> f64 {
        let t0 = self.tau0_pa();
        if t0.is_infinite() {
            eta_pa_s * gamma_per_s
        } else {
            t0 * (eta_pa_s * gamma_per_s / t0).asinh()
        }
    }

    fn validate(&self) -> Result<(), EhlError> {
        check_pos("eta0_pa_s", self.eta0_pa_s)?;
        check_range(
            "alpha_pv_per_pa",
            self.alpha_pv_per_pa,
            0.0,
            1e-6,
            "[0, 1e-6] 1/Pa",
        )?;
        check_pos("rho0_kg_m3", self.rho0_kg_m3)?;
        if let ViscosityModel::Roelands { p0_pa } = self.viscosity {
            check_pos("roelands p0_pa", p0_pa)?;
            if self.eta0_pa_s.ln() + 9.67 <= 0.0 {
                return Err(EhlError::InvalidInput {
                    name: "eta0_pa_s (Roelands needs ln eta0 + 9.67 > 0)",
                    value: self.eta0_pa_s,
                    range: "> 6.3e-5 Pa s",
                });
            }
        }
        if let Rheology::ReeEyring { tau0_pa } = self.rheology {
            if tau0_pa.is_nan() || tau0_pa <= 0.0 {
                return Err(EhlError::InvalidInput {
                    name: "tau0_pa",
                    value: tau0_pa,
                    range: "> 0 (may be +inf)",
                });
            }
        }
        Ok(())
    }
}

/// Operating point of one tooth-pair contact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactInput {
    /// Normal force carried by this tooth pair (N), `F` of eq. 16 (`w = F/L`).
    pub force_n: f64,
    /// Face width `L` (m).
    pub face_width_m: f64,
    /// Equivalent radius of curvature `R = rho_p rho_g/(rho_p + rho_g)` (m).
    pub r_eq_m: f64,
    /// `E' = E/(1-nu^2)` for two equal bodies, generally `2/E' = sum (1-nu_i^2)/E_i` (Pa).
    pub e_reduced_pa: f64,
    /// Pinion surface speed in the rolling direction (m/s).
    pub u_p_m_s: f64,
    /// Gear surface speed in the rolling direction (m/s).
    pub u_g_m_s: f64,
}

impl ContactInput {
    /// Load per unit width `w = F/L` (N/m).
    pub fn w_n_per_m(&self) -> f64 {
        self.force_n / self.face_width_m
    }
    /// Entrainment speed `u_e = (u_p + u_g)/2` (the `u_r` of eq. 14), m/s.
    pub fn u_entrain_m_s(&self) -> f64 {
        0.5 * (self.u_p_m_s + self.u_g_m_s)
    }
    /// Sliding speed `u_g - u_p` (eq. 17), m/s.
    pub fn u_slide_m_s(&self) -> f64 {
        self.u_g_m_s - self.u_p_m_s
    }
    /// Hertz half-width (m).
    pub fn hertz_b_m(&self) -> f64 {
        reference::hertz_half_width(self.w_n_per_m(), self.r_eq_m, self.e_reduced_pa)
    }
    /// Hertz maximum pressure (Pa).
    pub fn hertz_p_pa(&self) -> f64 {
        reference::hertz_pressure(self.w_n_per_m(), self.r_eq_m, self.e_reduced_pa)
    }
    /// Dimensionless groups (W, U, G, M, L) with the lubricant's `eta0` and `alpha`.
    pub fn groups(&self, lub: &Lubricant) -> reference::DimensionlessGroups {
        reference::dimensionless_groups(
            self.w_n_per_m(),
            self.r_eq_m,
            self.e_reduced_pa,
            lub.eta0_pa_s,
            self.u_entrain_m_s(),
            lub.alpha_pv_per_pa,
        )
    }

    fn validate(&self, lubricated: bool) -> Result<(), EhlError> {
        check_range("force_n", self.force_n, 1e-3, 1e8, "[1e-3, 1e8] N")?;
        check_range(
            "face_width_m",
            self.face_width_m,
            1e-5,
            10.0,
            "[1e-5, 10] m",
        )?;
        check_range("r_eq_m", self.r_eq_m, 1e-6, 10.0, "[1e-6, 10] m")?;
        check_range(
            "e_reduced_pa",
            self.e_reduced_pa,
            1e6,
            1e13,
            "[1e6, 1e13] Pa",
        )?;
        if lubricated {
            if !self.u_p_m_s.is_finite() {
                return Err(EhlError::InvalidInput {
                    name: "u_p_m_s",
                    value: self.u_p_m_s,
                    range: "finite",
                });
            }
            if !self.u_g_m_s.is_finite() {
                return Err(EhlError::InvalidInput {
                    name: "u_g_m_s",
                    value: self.u_g_m_s,
                    range: "finite",
                });
            }
            check_range(
                "u_entrain_m_s",
                self.u_entrain_m_s(),
                1e-4,
                1e3,
                "[1e-4, 1e3] m/s (entrainment must be positive)",
            )?;
        }
        Ok(())
    }
}

/// Discretisation of the Couette (wedge) term of eq. 14.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Upwind {
    /// First-order upwind (most robust, O(dx) error).
    First,
    /// Second-order upwind (`(3 Q_i - 4 Q_{i-1} + Q_{i-2})/(2 dx)`), Venner & Lubrecht.
    Second,
}

/// Numerical settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverSettings {
    /// Number of uniform grid nodes (>= 16). The speed targets assume ~1000.
    pub nodes: usize,
    /// Domain start in Hertz half-widths (e.g. -4.5). At light loads (Moes M < ~2) the inlet
    /// pressure build-up extends further; use [`SolverSettings::suggested_domain`].
    pub x_in_over_b: f64,
    /// Domain end in Hertz half-widths (e.g. 1.5).
    pub x_out_over_b: f64,
    /// Reference length `x0` (m) of the log kernel of eq. 15. Shifts `h0` by
    /// `(4w/(pi E')) ln x0` and so sets the contact compliance of eq. 9.
    pub x0_m: f64,
    /// Pressure criterion of eq. 19 (`sum|p - p~|/sum|p|`), 1e-5.
    pub tol_p: f64,
    /// Load criterion of eq. 19 (`|sum p dx - w|/w`), 1e-5.
    pub tol_w: f64,
    /// Maximum Newton iterations per attempt.
    pub max_iter: usize,
    /// Couette-term discretisation.
    pub upwind: Upwind,
    /// Half bandwidth (in nodes) of the differential-deflection preconditioner.
    pub precond_band: usize,
    /// Compute compliance `dh0/dF` (eq. 9) and squeeze damping (two extra linear solves).
    pub sensitivities: bool,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            nodes: 1024,
            x_in_over_b: -4.5,
            x_out_over_b: 1.5,
            x0_m: 2.0e-3,
            tol_p: 1e-5,
            tol_w: 1e-5,
            max_iter: 60,
            upwind: Upwind::Second,
            precond_band: 8,
            sensitivities: true,
        }
    }
}

impl SolverSettings {
    /// Domain `[x_in/b, x_out/b]` wide enough that the solution is fully flooded (independent
    /// of the inlet position) at the given operating point. With `l = sqrt(2 R h_c)/b`, `h_c`
    /// from the Moes fit (the inlet pressure build-up scales like `sqrt(2 R h)`):
    /// `x_in/b = -max(4.5, 24 l)` and `x_out/b = 1.5 sqrt(1 + l^2)`, both capped at 1000 in
    /// magnitude (the settings' valid range; only very light loads reach the caps).
    ///
    /// Why so wide: the film converges slowly with the inlet distance. Measured on the paper's
    /// gear at the pitch point (2400 rpm, N = 1025): with the former `max(4.5, 3 l)` the film
    /// was starved by 15 % at 155 N (h_c 5.26 um vs 6.18 um flooded), 4-5 % at 2.7-5 kN and
    /// 1 % at 15 kN; with `24 l` the change of `h0` when the inlet is moved twice as far is
    /// 1.2 % at 111 N, 0.7 % at 323 N, < 0.1 % from 941 N up. Because the domain moves with the
    /// load, `dh0/dF` along the family of solutions differs from the fixed-domain compliance
    /// by `(dh0/dx_in)(dx_in/dF)`: with `3 l` that was +16 % at 150 N (finite difference of
    /// `h0` over load / compliance = 1.165, accounted for by the measured `dh0/dx_in`), and a
    /// +2.5 % kink where `max(4.5, 3 l)` switched branch (~5 kN); with `24 l` the ratio is
    /// within 1 +- 0.006 from 101 N to 30 kN, and the rule is smooth in load (`24 l > 4.5`
    /// throughout, `x_out` has no kink). At heavy load (`l ~ 0.5-1`) the domain stays
    /// 12-25 `b`, so the pressure spike keeps ~40 nodes per `b` at N = 1025; at light load the
    /// contact is rigid (no spike) and `dx` of up to ~0.5 `b` is harmless.
    pub fn suggested_domain(c: &ContactInput, lub: &Lubricant) -> (f64, f64) {
        let g = c.groups(lub);
        let hc = reference::moes_central_film_m(&g, c.r_eq_m);
        let l = (2.0 * c.r_eq_m * hc).sqrt() / c.hertz_b_m();
        (
            -(4.5f64).max(24.0 * l).min(1000.0),
            (1.5 * (1.0 + l * l).sqrt()).min(1000.0),
        )
    }

    fn validate(&self) -> Result<(), EhlError> {
        if self.nodes < 16 || self.nodes > 1 << 20 {
            return Err(EhlError::InvalidInput {
                name: "nodes",
                value: self.nodes as f64,
                range: "[16, 2^20]",
            });
        }
        check_range(
            "x_in_over_b",
            self.x_in_over_b,
            -1e3,
            -1.05,
            "[-1000, -1.05]",
        )?;
        check_range("x_out_over_b", self.x_out_over_b, 1.05, 1e3, "[1.05, 1000]")?;
        check_range("x0_m", self.x0_m, 1e-9, 10.0, "[1e-9, 10] m")?;
        check_range("tol_p", self.tol_p, 1e-14, 0.1, "[1e-14, 0.1]")?;
        check_range("tol_w", self.tol_w, 1e-14, 0.1, "[1e-14, 0.1]")?;
        if self.max_iter == 0 {
            return Err(EhlError::InvalidInput {
                name: "max_iter",
                value: 0.0,
                range: ">= 1",
            });
        }
        if self.precond_band == 0 || self.precond_band > 64 {
            return Err(EhlError::InvalidInput {
                name: "precond_band",
                value: self.precond_band as f64,
                range: "[1, 64]",
            });
        }
        Ok(())
    }
}

/// Converged EHL solution (SI units).
#[derive(Debug, Clone)]
pub struct EhlSolution {
    /// Node positions (m), inlet first, `x = 0` at the contact centre.
    pub x_m: Vec<f64>,
    /// Film pressure (Pa), `>= 0`.
    pub p_pa: Vec<f64>,
    /// Film thickness (m), eq. 15.
    pub h_m: Vec<f64>,
    /// Rigid-body approach `h0` of eq. 15 (m), depends on `x0`.
    pub h0_m: f64,
    /// Central film thickness at `x = 0` (m, linear interpolation).
    pub h_c_m: f64,
    /// Minimum film thickness over the domain (m) (outlet constriction).
    pub h_min_m: f64,
    /// "Upper limit of the central film" for the backlash of eq. 2: the maximum film thickness
    /// over the Hertzian zone `|x| <= b` (m). At heavy load this is the film at the inlet edge of
    /// the flat Hertzian plateau; it is >= `h_c_m`.
    pub h_c_upper_m: f64,
    /// Maximum pressure (Pa).
    pub p_max_pa: f64,
    /// Position of the cavitation (film rupture) point (m): first node downstream of the
    /// pressure peak where `p = 0`.
    pub x_cav_m: f64,
    /// Friction force on the pinion surface (z = 0) along +x, `L int tau(z=0) dx` over the full
    /// film (inlet to cavitation) with `tau` from eq. 17 (N). Sign: positive when the fluid
    /// drags the pinion surface forward (u_g > u_p).
    pub friction_force_n: f64,
    /// Friction coefficient of eq. 18, `|F_f|/F`.
    pub mu: f64,
    /// Contact compliance `dh0/dF` (m/N), eq. 9, from the exact derivative of the discrete
    /// equations at the solution (one extra linear solve), i.e. at a fixed physical domain.
    /// (Finite differences of separate solves whose domain is given in units of their own `b`
    /// also contain the motion of the inlet boundary with load: negligible at heavy load, large
    /// for starved light-load contacts.) In a transient step: the tangent compliance at the fixed
    /// previous time level ([`EhlWorkspace::solve_transient`]). NaN if sensitivities are off.
    pub compliance_m_per_n: f64,
    /// Quasi-static squeeze damping `c_sq = dF/d(dh0/dt)` at fixed `h0` (N s/m per tooth
    /// pair): the extra load carried when the approach changes at rate `dh0/dt` while the film
    /// follows its quasi-static shape `d(rho h)/dt = d(rho h)_steady/dh0 * dh0/dt` (low
    /// frequency limit of eq. 14's time term). NaN if sensitivities are off.
    pub squeeze_damping_n_s_per_m: f64,
    /// Newton iterations, summed over all nested-iteration levels and fallback attempts.
    pub iterations: usize,
    /// Final eq.-19 pressure criterion.
    pub residual_p: f64,
    /// Final eq.-19 load criterion.
    pub residual_w: f64,
    /// Hertz half-width of this load (m).
    pub hertz_b_m: f64,
    /// Hertz pressure of this load (Pa).
    pub hertz_p_pa: f64,
    /// Moes load parameter M.
    pub moes_m: f64,
    /// Moes material parameter L.
    pub moes_l: f64,
    pub(crate) state: TransientState,
}

impl EhlSolution {
    /// State object to start a transient sequence from this solution.
    pub fn transient_state(&self) -> TransientState {
        self.state.clone()
    }
}

/// Errors of the EHL module; every variant carries the numbers needed to reproduce it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EhlError {
    /// An input is out of its valid range (or not finite).
    #[error("invalid EHL input {name} = {value}: expected {range}")]
    InvalidInput {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// Valid range.
        range: &'static str,
    },
    /// Newton iterations (incl. load continuation) did not reach the eq.-19 criteria.
    #[error("EHL solver not converged after {iterations} iterations (residual_p {residual_p:e}, residual_w {residual_w:e}) at F = {force_n} N, R = {r_eq_m} m, u_e = {u_entrain_m_s} m/s, u_s = {u_slide_m_s} m/s, M = {moes_m}, L = {moes_l}, nodes = {nodes}")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last pressure criterion.
        residual_p: f64,
        /// Last load criterion.
        residual_w: f64,
        /// Force (N).
        force_n: f64,
        /// Radius (m).
        r_eq_m: f64,
        /// Entrainment speed (m/s).
        u_entrain_m_s: f64,
        /// Sliding speed (m/s).
        u_slide_m_s: f64,
        /// Moes M.
        moes_m: f64,
        /// Moes L.
        moes_l: f64,
        /// Grid nodes.
        nodes: usize,
    },
    /// A non-finite number appeared (overflow of viscosity, breakdown of the linear solver).
    #[error("non-finite value in {what} at iteration {iteration} (F = {force_n} N, R = {r_eq_m} m, u_e = {u_entrain_m_s} m/s)")]
    NonFinite {
        /// Where.
        what: &'static str,
        /// Newton iteration.
        iteration: usize,
        /// Force (N).
        force_n: f64,
        /// Radius (m).
        r_eq_m: f64,
        /// Entrainment speed (m/s).
        u_entrain_m_s: f64,
    },
    /// The transient state does not match the workspace grid.
    #[error("transient state has {state_nodes} nodes, workspace has {nodes}")]
    StateMismatch {
        /// Nodes in the state.
        state_nodes: usize,
        /// Nodes in the workspace.
        nodes: usize,
    },
}

fn check_pos(name: &'static str, v: f64) -> Result<(), EhlError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(EhlError::InvalidInput {
            name,
            value: v,
            range: "finite and > 0",
        })
    }
}

fn check_range(
    name: &'static str,
    v: f64,
    lo: f64,
    hi: f64,
    range: &'static str,
) -> Result<(), EhlError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(EhlError::InvalidInput {
            name,
            value: v,
            range,
        })
    }
}

/// Steady EHL solve (allocates a workspace; use [`EhlWorkspace::solve_steady`] for repeats).
pub fn solve_steady(
    c: &ContactInput,
    lub: &Lubricant,
    s: &SolverSettings,
) -> Result<EhlSolution, EhlError> {
    EhlWorkspace::new(s)?.solve_steady(c, lub)
}

/// One implicit (backward Euler) time step of eq. 14 from `prev` over `dt_s`, warm started.
pub fn solve_transient(
    c: &ContactInput,
    lub: &Lubricant,
    s: &SolverSettings,
    prev: &TransientState,
    dt_s: f64,
) -> Result<(EhlSolution, TransientState), EhlError> {
    EhlWorkspace::new(s)?.solve_transient(c, lub, prev, dt_s)
}

/// Dry contact with the same elastic model (p >= 0, gap >= 0, load balance).
pub fn solve_dry(c: &ContactInput, s: &SolverSettings) -> Result<DrySolution, EhlError> {
    EhlWorkspace::new(s)?.solve_dry(c)
}

#[allow(dead_code)]
pub(crate) const HALF_PI: f64 = PI / 2.0;
