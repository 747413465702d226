//! The previous time level of a transient sequence (eq. 14's time term) and warm-start data.

use super::problem::Scales;

/// Previous time level of a transient sequence (eq. 14's `d(rho_e h)/dt` term) plus the
/// warm-start data. Obtain one from [`super::EhlSolution::transient_state`]; the grid scale (the
/// Hertz half-width of the load it was created at) is kept until the load changes the Hertz
/// width by more than a factor 0.6-1.3, then the state is remapped.
#[derive(Debug, Clone)]
pub struct TransientState {
    /// Grid scales (dimensionless variables of `p`, `hc`, `q`).
    pub(crate) sc: Scales,
    /// Domain `[x_in, x_out]` in units of `sc.b`.
    pub(crate) x_in: f64,
    pub(crate) x_out: f64,
    /// Dimensionless pressure `P` per node.
    pub(crate) p: Vec<f64>,
    /// Rigid shift `Hc` of the film equation.
    pub(crate) hc: f64,
    /// `rho H` per node (`rho/rho0` times the dimensionless film).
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
