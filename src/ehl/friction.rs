//! Friction on the pinion surface (eqs. 17-18).

use super::problem::{Problem, H_FLOOR};
use super::rheology::eyring_lower_surface_stress;

/// Friction force per unit width (N/m) on the pinion surface (z = 0) along +x: the shear
/// stress of eq. 17 at z = 0 integrated by the trapezoidal rule over the full film, from the
/// inlet to the cavitation node `icav` (eq. 18 divides its total by the load). Newtonian
/// `eta u_s/h - (h/2) dp/dx`; Ree-Eyring the exact `tau0 (asinh(S B(t)) - t)`
/// ([`super::rheology`]). `p_pa`, `h_m` on nodes spaced `dxm` (m); `hs` the film scale (m).
pub(super) fn friction_per_width(
    pr: &Problem,
    u_slide_m_s: f64,
    p_pa: &[f64],
    h_m: &[f64],
    dxm: f64,
    hs: f64,
    icav: usize,
) -> f64 {
    let n = p_pa.len();
    let us = u_slide_m_s;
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
    ff
}
