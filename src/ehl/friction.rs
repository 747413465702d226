//! Friction on the pinion surface (eqs. 17-18).

use super::problem::{Problem, H_FLOOR};
use super::rheology::eyring_lower_surface_stress;

/// Where the full film ends: the cavitation node `node` (the first node downstream of the
/// pressure peak with p <= 0, the last node if none) and the fraction `fraction` in (0, 1] of
/// the cell `[x_{node-1}, x_node]` that lies before the film rupture. The rupture point is
/// where the pressure reaches zero with zero slope (the Reynolds condition), so p ~ (x_r - x)^2
/// just upstream of it and sqrt(p) is linear in x there; sqrt(p) through the two nodes before
/// `node` extrapolated to zero gives x_r between the grid nodes. Integrating only to the node
/// instead made the friction step by about dx tau / 2 whenever the rupture crossed a node
/// (2.4-3.0e-5 in mu at 650-1200 N near the start of the paper pair's path, 1-3 % of |mu|
/// there), a dependence on the grid that no map refinement removed. `fraction` is 1 (the node
/// itself) where there is no rupture inside the domain or too few nodes between the peak and
/// it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct FilmEnd {
    pub node: usize,
    pub fraction: f64,
}

impl FilmEnd {
    /// The film end of the pressure `p_pa` whose peak is node `ipk`.
    pub fn locate(p_pa: &[f64], ipk: usize) -> Self {
        let node = (ipk + 1..p_pa.len())
            .find(|&i| p_pa[i] <= 0.0)
            .unwrap_or(p_pa.len() - 1);
        let fraction = if node < ipk + 3 || p_pa[node] > 0.0 || p_pa[node - 1] <= 0.0 {
            1.0
        } else {
            let (a, b) = (p_pa[node - 2].max(0.0).sqrt(), p_pa[node - 1].sqrt());
            if a > b {
                (b / (a - b)).clamp(0.0, 1.0)
            } else {
                1.0
            }
        };
        Self { node, fraction }
    }

    /// Position of the rupture on the grid `x` of spacing `dx` (same units).
    pub fn x(&self, x: &[f64], dx: f64) -> f64 {
        if self.node > 0 {
            x[self.node - 1] + self.fraction * dx
        } else {
            x[0]
        }
    }
}

/// Friction force per unit width (N/m) on the pinion surface (z = 0) along +x: the shear
/// stress of eq. 17 at z = 0 integrated by the trapezoidal rule over the full film, from the
/// inlet to the film rupture `end` ([`FilmEnd`]; the shear in the part of its last cell
/// before the rupture interpolated linearly); eq. 18 divides
/// the total by the load. Newtonian `eta u_s/h - (h/2) dp/dx`; Ree-Eyring the exact
/// `tau0 (asinh(S B(t)) - t)` ([`super::rheology`]). `p_pa`, `h_m` on nodes spaced `dxm` (m);
/// `hs` the film scale (m).
pub(super) fn friction_per_width(
    pr: &Problem,
    u_slide_m_s: f64,
    p_pa: &[f64],
    h_m: &[f64],
    dxm: f64,
    hs: f64,
    end: FilmEnd,
) -> f64 {
    let (icav, rupture) = (end.node, end.fraction);
    let n = p_pa.len();
    let us = u_slide_m_s;
    let tau = |i: usize| {
        let eta = pr.lub.viscosity_pa_s(p_pa[i]);
        let hh = h_m[i].max(H_FLOOR * hs);
        let dpdx = if i == 0 {
            (p_pa[1] - p_pa[0]) / dxm
        } else if i == n - 1 {
            (p_pa[i] - p_pa[i - 1]) / dxm
        } else {
            (p_pa[i + 1] - p_pa[i - 1]) / (2.0 * dxm)
        };
        if pr.eyring {
            let sv = eta * us / (pr.tau0 * hh);
            let tv = 0.5 * hh * dpdx / pr.tau0;
            pr.tau0 * eyring_lower_surface_stress(sv, tv)
        } else {
            eta * us / hh - 0.5 * hh * dpdx
        }
    };
    if icav == 0 {
        return 0.0;
    }
    // the trapezoidal rule over the nodes up to icav - 1, then the part of the last cell
    // before the rupture
    let last = icav - 1;
    let mut ff = 0.0;
    let mut t_last = 0.0;
    for i in 0..=last {
        let t = tau(i);
        // end weights 1/2 (none over the empty interval of a single node)
        let wgt = match (i == 0, i == last) {
            (true, true) => 0.0,
            (false, false) => 1.0,
            _ => 0.5,
        };
        ff += wgt * t * dxm;
        t_last = t;
    }
    let (t0, t1) = (t_last, tau(icav));
    ff + dxm * rupture * (t0 + 0.5 * rupture * (t1 - t0))
}
