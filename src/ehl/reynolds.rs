//! Reynolds equation (eq. 14) on the grid: nodal flow coefficients, face fluxes, residuals and
//! the exact Jacobian rows in `(P, H)`.
//!
//! Eq. 14 divided by `12 u_e`, backward Euler in time:
//! `d/dX(eps dP/dX) - d(rho H)/dX - beta (rho H - (rho H)_old) = 0` with
//! `eps = rho H^3/(eta* lambda)`; flux form, face `eps` = mean of nodes, upwind wedge.

use super::problem::{Problem, H_FLOOR};
use super::rheology::eyring_flow_factor;
use super::settings::Upwind;

/// Nodal coefficients, face fluxes, residuals and Jacobian rows of eq. 14.
#[derive(Debug)]
pub(super) struct ReynoldsRows {
    /// Poiseuille coefficient `eps = rho H^3/(eta lambda)` and its P, H derivatives.
    eps: Vec<f64>,
    eps_p: Vec<f64>,
    eps_h: Vec<f64>,
    /// Nodal Eyring sliding parameter `S = eta |u_s|/(tau0 h)` and its P, H derivatives.
    es: Vec<f64>,
    es_p: Vec<f64>,
    es_h: Vec<f64>,
    /// Face fluxes `eps_f Phi_f (P_{i+1} - P_i)` and their derivatives by (P_i, P_{i+1},
    /// H_i, H_{i+1}).
    flux: Vec<[f64; 5]>,
    /// `rho H` per node (the wedge and time terms' density-film product) and its P, H
    /// derivatives.
    pub(super) q: Vec<f64>,
    pub(super) q_p: Vec<f64>,
    pub(super) q_h: Vec<f64>,
    /// Reynolds residual per node (0 at the two boundary nodes).
    pub(super) res: Vec<f64>,
    /// Jacobian row `i` by `P` and by `H` of nodes `i-2 ..= i+1` (`jac_p[i][k]`: node
    /// `i + k - 2`).
    pub(super) jac_p: Vec<[f64; 4]>,
    pub(super) jac_h: Vec<[f64; 4]>,
}

impl ReynoldsRows {
    pub(super) fn new(n: usize) -> Self {
        Self {
            eps: vec![0.0; n],
            eps_p: vec![0.0; n],
            eps_h: vec![0.0; n],
            es: vec![0.0; n],
            es_p: vec![0.0; n],
            es_h: vec![0.0; n],
            flux: vec![[0.0; 5]; n],
            q: vec![0.0; n],
            q_p: vec![0.0; n],
            q_h: vec![0.0; n],
            res: vec![0.0; n],
            jac_p: vec![[0.0; 4]; n],
            jac_h: vec![[0.0; 4]; n],
        }
    }

    /// Nodal flow coefficients and their derivatives at `(p, h)`: the Newtonian
    /// `eps = rho H^3/(eta lambda)` and, for Ree-Eyring, `S = eta |u_s|/(tau0 h)`; the Eyring
    /// flow factor is a face quantity (it depends on the pressure gradient) applied in
    /// [`Self::assemble`].
    pub(super) fn props(&mut self, p: &[f64], h: &[f64], pr: &Problem) {
        let lub = pr.lub;
        let pref = pr.sc.ph;
        let hs = pr.sc.h_scale();
        let sfac = lub.eta0_pa_s * pr.us_abs / (pr.tau0 * hs);
        for i in 0..p.len() {
            let hh = h[i].max(H_FLOOR);
            let pd = p[i].max(0.0) * pref;
            let (lne, dlne) = lub.ln_viscosity_ratio(pd);
            let (rho, drho) = lub.density_ratio(pd);
            let dl_p = dlne * pref;
            let e = rho * hh * hh * hh / pr.lambda * (-lne).exp();
            self.eps[i] = e;
            self.eps_p[i] = e * (drho * pref / rho - dl_p);
            let free = h[i] > H_FLOOR;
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

    /// Face fluxes of the pressure (Poiseuille) term, `eps_f Phi_f (P_{i+1} - P_i)` with
    /// `eps_f` the mean of the nodal `eps` and the exact Ree-Eyring factor
    /// `Phi_f = Phi(S_f, t_f)` (`S_f` the mean of the nodal `S`, `t_f = kappa H_f dP/dX`,
    /// `H_f` the mean film), 1 for a Newtonian fluid; with derivatives.
    fn face_fluxes(&mut self, p: &[f64], h: &[f64], dx: f64, pr: &Problem) {
        let n = p.len();
        let idx = 1.0 / dx;
        for f in 0..n - 1 {
            let (l, r) = (f, f + 1);
            let ef = 0.5 * (self.eps[l] + self.eps[r]);
            let d = p[r] - p[l];
            if !pr.eyring {
                self.flux[f] = [
                    ef * d,
                    0.5 * self.eps_p[l] * d - ef,
                    0.5 * self.eps_p[r] * d + ef,
                    0.5 * self.eps_h[l] * d,
                    0.5 * self.eps_h[r] * d,
                ];
                continue;
            }
            let sf = 0.5 * (self.es[l] + self.es[r]);
            let hf = 0.5 * (h[l].max(H_FLOOR) + h[r].max(H_FLOOR));
            let tf = pr.kappa * hf * d * idx;
            let (phi, phi_s, phi_t) = eyring_flow_factor(sf, tf);
            let g = ef * phi;
            // d t_f/d P_r = kappa H_f/dX = -d t_f/d P_l; d t_f/d H = kappa d/(2 dX) (if free)
            let t_p = pr.kappa * hf * idx;
            let th = 0.5 * pr.kappa * d * idx;
            let th_l = if h[l] > H_FLOOR { th } else { 0.0 };
            let th_r = if h[r] > H_FLOOR { th } else { 0.0 };
            let ed = ef * d;
            self.flux[f] = [
                g * d,
                0.5 * self.eps_p[l] * phi * d + ed * (0.5 * phi_s * self.es_p[l] - phi_t * t_p) - g,
                0.5 * self.eps_p[r] * phi * d + ed * (0.5 * phi_s * self.es_p[r] + phi_t * t_p) + g,
                0.5 * self.eps_h[l] * phi * d + ed * (0.5 * phi_s * self.es_h[l] + phi_t * th_l),
                0.5 * self.eps_h[r] * phi * d + ed * (0.5 * phi_s * self.es_h[r] + phi_t * th_r),
            ];
        }
    }

    /// Reynolds residuals (all interior nodes, unconstrained) and Jacobian rows from the
    /// nodal coefficients of [`Self::props`].
    pub(super) fn assemble(&mut self, p: &[f64], h: &[f64], dx: f64, upwind: Upwind, pr: &Problem) {
        let n = p.len();
        let idx2 = 1.0 / (dx * dx);
        self.face_fluxes(p, h, dx, pr);
        for i in 1..n - 1 {
            let cq = couette_coef(dx, upwind, i);
            let (fm, fp) = (self.flux[i - 1], self.flux[i]);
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
            self.jac_p[i] = [
                -cq[0] * qpm2,
                -idx2 * fm[1] - cq[1] * self.q_p[i - 1],
                idx2 * (fp[1] - fm[2]) - (cq[2] + bt) * self.q_p[i],
                idx2 * fp[2],
            ];
            self.jac_h[i] = [
                -cq[0] * qhm2,
                -idx2 * fm[3] - cq[1] * self.q_h[i - 1],
                idx2 * (fp[3] - fm[4]) - (cq[2] + bt) * self.q_h[i],
                idx2 * fp[4],
            ];
        }
        self.res[0] = 0.0;
        self.res[n - 1] = 0.0;
    }
}

/// Upwind weights of `Q_{i-2}, Q_{i-1}, Q_i` in the wedge term `d(rho H)/dX` at node `i`.
fn couette_coef(dx: f64, upwind: Upwind, i: usize) -> [f64; 3] {
    let idx = 1.0 / dx;
    match upwind {
        Upwind::Second if i >= 2 => [0.5 * idx, -2.0 * idx, 1.5 * idx],
        Upwind::Second => [0.0, -1.5 * idx, 1.5 * idx],
        Upwind::First => [0.0, -idx, idx],
    }
}

#[cfg(test)]
mod tests {
    use super::super::problem::{Problem, Scales};
    use super::super::samples::pitch_contact;
    use super::super::{EhlWorkspace, Lubricant, SolverSettings};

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
            let c = pitch_contact(4054.0, 1000.0, 1.3);
            let pr = Problem::new(&c, &lub, Scales::of(&c));
            ws.init_hertz(&c, &pr, 1.0);
            ws.init_hc_moes(&c, &pr);
            let mut it = 0;
            let _ = ws.newton(&pr, 3, &mut it);
            ws.film(&pr);
            // perturb the film to get generic slopes
            for i in 0..ws.grid.n {
                ws.it.h[i] *= 1.0 + 0.1 * (i as f64 * 0.3).sin();
            }
            ws.props(&pr);
            ws.residual_jacobian(&pr);
            let r0 = ws.reynolds.res.clone();
            let jp = ws.reynolds.jac_p.clone();
            let jh = ws.reynolds.jac_h.clone();
            let n = ws.grid.n;
            for j in [60usize, 100, 120, 121, 140, 150] {
                for var in 0..2 {
                    let base = if var == 0 { ws.it.p[j] } else { ws.it.h[j] };
                    let d = 1e-6 * base.abs().max(1e-3);
                    let set = |ws: &mut EhlWorkspace, v: f64| {
                        if var == 0 {
                            ws.it.p[j] = v
                        } else {
                            ws.it.h[j] = v
                        }
                    };
                    set(&mut ws, base + d);
                    ws.props(&pr);
                    ws.residual_jacobian(&pr);
                    let rp = ws.reynolds.res.clone();
                    set(&mut ws, base - d);
                    ws.props(&pr);
                    ws.residual_jacobian(&pr);
                    let rm = ws.reynolds.res.clone();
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
