//! Converged EHL solution in SI units.

use super::state::TransientState;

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
    /// Position of the cavitation (film rupture) point (m): downstream of the pressure peak
    /// where `p` reaches zero with zero slope (the Reynolds condition), between grid nodes
    /// (`friction::FilmEnd`).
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
    /// previous time level ([`super::EhlWorkspace::solve_transient`]). NaN if sensitivities are off.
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
