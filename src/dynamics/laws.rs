//! Tooth-pair laws that need no contact maps, and the plant built from the configuration.
//!
//! [`StiffnessTable`] tabulates the structural pair stiffness k_li(s) of eq. 10 along the
//! path of contact once, so the time loop interpolates instead of integrating eqs. 5-8.
//! [`HertzLaw`] is the literature's traditional TVMS: k_li in series with the constant Hertz
//! stiffness, constant Coulomb friction, no film.

use super::mesh::{FilmArm, PairLaw, Surface};
use super::model::{Plant, NDOF};
use crate::config::Config;
use crate::geometry::GearPair;
use crate::stiffness::mesh::MeshStiffness;
use crate::stiffness::StiffnessError;

/// k_li(s) of the healthy and the cracked tooth pair on a uniform grid over the path of
/// contact, interpolated linearly (the grid is fine enough that the error is far below the
/// model's: see the table test).
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessTable {
    s0_m: f64,
    ds_m: f64,
    healthy_n_per_m: Vec<f64>,
    cracked_n_per_m: Vec<f64>,
}

impl StiffnessTable {
    /// Tabulate `model` with `points` samples over [s_A, s_E].
    pub fn new(model: &MeshStiffness, points: usize) -> Result<Self, StiffnessError> {
        let (a, e) = (model.pair.s_start_m, model.pair.s_end_m);
        let ds = (e - a) / (points - 1) as f64;
        let mut healthy = Vec::with_capacity(points);
        let mut cracked = Vec::with_capacity(points);
        for i in 0..points {
            let s = (a + ds * i as f64).min(e);
            healthy.push(model.k_li_n_per_m(s, false)?);
            cracked.push(if model.crack.is_some() {
                model.k_li_n_per_m(s, true)?
            } else {
                *healthy.last().expect("just pushed")
            });
        }
        Ok(Self {
            s0_m: a,
            ds_m: ds,
            healthy_n_per_m: healthy,
            cracked_n_per_m: cracked,
        })
    }

    /// Table of given stiffness values on the same uniform grid as `self` (e.g. the
    /// traditional model's pair stiffness at the static load).
    pub fn with_values(&self, healthy_n_per_m: Vec<f64>, cracked_n_per_m: Vec<f64>) -> Self {
        assert!(
            healthy_n_per_m.len() == self.healthy_n_per_m.len()
                && cracked_n_per_m.len() == self.cracked_n_per_m.len()
        );
        Self {
            s0_m: self.s0_m,
            ds_m: self.ds_m,
            healthy_n_per_m,
            cracked_n_per_m,
        }
    }

    /// Grid positions (m).
    pub fn positions_m(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.healthy_n_per_m.len()).map(|i| self.s0_m + self.ds_m * i as f64)
    }

    /// Interpolated k_li (N/m); positions are clamped to the path of contact.
    #[inline]
    pub fn k_li_n_per_m(&self, s_m: f64, cracked: bool) -> f64 {
        let v = if cracked {
            &self.cracked_n_per_m
        } else {
            &self.healthy_n_per_m
        };
        let x = ((s_m - self.s0_m) / self.ds_m).clamp(0.0, (v.len() - 1) as f64);
        let i = (x as usize).min(v.len() - 2);
        let f = x - i as f64;
        v[i] + f * (v[i + 1] - v[i])
    }
}

/// Traditional model with the constant Hertz contact: F = k delta with
/// 1/k = 1/k_li(s) + 1/k_h, constant friction coefficient, no film.
#[derive(Debug, Clone, PartialEq)]
pub struct HertzLaw {
    /// Structural pair stiffness.
    pub table: StiffnessTable,
    /// Constant Hertz stiffness (N/m).
    pub hertz_n_per_m: f64,
    /// Coulomb friction coefficient.
    pub mu: f64,
}

impl PairLaw for HertzLaw {
    #[inline]
    fn force(&self, s_m: f64, cracked: bool, delta_m: f64) -> Result<(f64, f64), String> {
        let k = 1.0 / (1.0 / self.table.k_li_n_per_m(s_m, cracked) + 1.0 / self.hertz_n_per_m);
        Ok((k * delta_m, k))
    }
    #[inline]
    fn force_curvature(
        &self,
        s_m: f64,
        cracked: bool,
        delta_m: f64,
    ) -> Result<(f64, f64, f64), String> {
        // linear in the deflection
        self.force(s_m, cracked, delta_m).map(|(f, k)| (f, k, 0.0))
    }
    #[inline]
    fn surface(&self, _s_m: f64, _cracked: bool, _force_n: f64) -> Result<Surface, String> {
        Ok(Surface::dry(self.mu))
    }
}

/// Equivalent mass of the torsional mesh mode, m_e = J_p J_g / (J_p r_bg^2 + J_g r_bp^2) (kg).
pub fn mesh_equivalent_mass_kg(cfg: &Config, pair: &GearPair) -> f64 {
    let (jp, jg) = (
        cfg.dynamics.inertia_pinion_kg_m2,
        cfg.dynamics.inertia_gear_kg_m2,
    );
    let (rp, rg) = (pair.pinion.base_m, pair.gear.base_m);
    jp * jg / (jp * rg * rg + jg * rp * rp)
}

/// Mesh damping c_m = 2 zeta_m sqrt(k_mean m_e) (N s/m).
pub fn mesh_damping_n_s_per_m(cfg: &Config, pair: &GearPair, k_mean_n_per_m: f64) -> f64 {
    2.0 * cfg.dynamics.mesh_damping_ratio
        * (k_mean_n_per_m * mesh_equivalent_mass_kg(cfg, pair)).sqrt()
}

/// The linear part of eqs. 1a-1f from the configuration. Damping: bearings
/// c = 2 zeta_b sqrt(k M); torsion c_t = 2 zeta_t sqrt(k_mean r_b^2 J) (the gear body on the
/// mesh spring). Torques: T_p from the config, T_g = T_p r_bg / r_bp (paper section 3.1).
pub fn plant_from_config(cfg: &Config, pair: &GearPair, k_mean_n_per_m: f64) -> Plant {
    let d = &cfg.dynamics;
    let (rp, rg) = (pair.pinion.base_m, pair.gear.base_m);
    let (jp, jg, mp, mg) = (
        d.inertia_pinion_kg_m2,
        d.inertia_gear_kg_m2,
        d.mass_pinion_kg,
        d.mass_gear_kg,
    );
    let (kz, kx) = (
        d.bearing_stiffness_loa_n_per_m,
        d.bearing_stiffness_oloa_n_per_m,
    );
    let cb = |k: f64, m: f64| 2.0 * d.bearing_damping_ratio * (k * m).sqrt();
    let ct = |r: f64, j: f64| 2.0 * d.torsional_damping_ratio * (k_mean_n_per_m * r * r * j).sqrt();
    let tp = cfg.operating.pinion_torque_n_m;
    let m = [jp, jg, mp, mg, mp, mg];
    let c = [
        ct(rp, jp),
        ct(rg, jg),
        cb(kz, mp),
        cb(kz, mg),
        cb(kx, mp),
        cb(kx, mg),
    ];
    let k = [0.0, 0.0, kz, kz, kx, kx];
    let f_ext = [tp, -tp * rg / rp, 0.0, 0.0, 0.0, 0.0];
    let a = [rp, -rg, 1.0, -1.0, 0.0, 0.0];
    debug_assert_eq!(m.len(), NDOF);
    Plant { m, c, k, f_ext, a }
}

/// Pair law over the contact maps: the DDC model (dry map, constant Coulomb friction) or the
/// TDC model (lubricated map: contact compliance, friction coefficient, film and squeeze
/// damping at the dynamic tooth force).
///
/// Deformation coordination (eq. 12): a pair carrying F deflects
/// delta = F / k_li(s) + a(F, s), with the contact approach a = h0(F) - h0(F_min) + F_min c_r
/// above the smallest tabulated load F_min (da/dF = dh0/dF = 1/k_c, eq. 9) and a = F c_r
/// below it, so that a(0) = 0: the pair starts to carry load at zero deflection. The ramp
/// compliance c_r is the stiffest tabulated one (at the largest load), so the ramp is short
/// (about 0.05 um for the paper pair): below 1 % of the nominal load the film's response is a
/// regularisation, not data. Given the mesh deflection, F comes from the inverse law F(delta),
/// tabulated at the load nodes with its exact slope dF/d delta = 1/(1/k_li + da/dF) = k_e of
/// eq. 10 and interpolated by cubic Hermite (no inner iteration).
#[derive(Debug, Clone)]
pub struct MapLaw {
    /// Contact map view at the run's speed.
    pub lookup: crate::maps::MapLookup,
    /// Structural pair stiffness at the run's crack severity.
    pub table: StiffnessTable,
    /// Constant friction coefficient (DDC); `None` uses the lubricated map's mu (TDC).
    pub coulomb_mu: Option<f64>,
    /// Film dynamics of the lubricated law (see [`MapLaw::with_film`]).
    film: SurrogateFilm,
    /// Film arms at the map nodes for [`SurrogateFilm::Relaxation`]: per law (laid out as the
    /// inverse laws) and load node, (k_1 (N/m), eta = k_1 tau (N s/m)), interpolated
    /// bilinearly in (F, s). They are evaluated once per step at the previous step's force,
    /// so tabulating them at the nodes costs no accuracy that matters and saves the per-step
    /// map lookups; both stay finite (zero) where a node has no arm.
    arms: Vec<[f64; 2]>,
    /// Inverse laws F(delta) at every map position node, for the healthy (laws 0..np) and
    /// the cracked tooth (np..2 np): built once, so the time loop only interpolates.
    inverse: InverseLaws,
    /// eq. 2's h_c^max at every position node (m).
    h_c_max: Vec<f64>,
    /// Largest tabulated load (N) and whether the lookup clamps, cached for `force`.
    f_max: f64,
    clamps: bool,
}

/// F(delta) of every tooth pair law, one law per (tooth, position node), in flat arrays.
/// Law `l` has the nodes `delta[l * stride ..][..stride]`: node 0 is F = 0, node j >= 1 the
/// load node j - 1 with delta_j = F_j / k_li + a(F_j) and slope k_e,j = 1/(1/k_li + da/dF),
/// and a last entry +inf. Cell j (between nodes j and j + 1, `cells[l * (stride - 1) + j]`)
/// holds [delta_j, delta_j+1, c0, c1, c2, c3]: the cubic Hermite interpolant with the exact
/// slopes in power form of x = delta - delta_j, so an evaluation is one record, two Horner
/// polynomials and no division. Cell 0 is the exactly linear ramp below the smallest load,
/// the last cell the linear continuation past the largest.
#[derive(Debug, Clone)]
struct InverseLaws {
    stride: usize,
    delta: Vec<f64>,
    cells: Vec<[f64; 6]>,
    /// Cell of the previous evaluation per law: successive calls (Newton iterates,
    /// neighbouring steps) land in the same or a neighbouring cell, so the search is usually
    /// O(1).
    hint: Vec<std::cell::Cell<u32>>,
}

impl InverseLaws {
    /// Append the law with nodes (delta, force, k_e), delta[0] = force[0] = 0.
    fn push(&mut self, delta: &[f64], force: &[f64], k_e: &[f64]) {
        let n = delta.len();
        debug_assert!(n + 1 == self.stride && force.len() == n && k_e.len() == n);
        self.delta.extend_from_slice(delta);
        self.delta.push(f64::INFINITY);
        self.cells.push([0.0, delta[1], 0.0, k_e[0], 0.0, 0.0]);
        for j in 1..n - 1 {
            let h = delta[j + 1] - delta[j];
            let (a, b) = (force[j], force[j + 1]);
            let (ka, kb) = (k_e[j], k_e[j + 1]);
            // Hermite basis in t = x / h with end slopes ka h, kb h, expanded in powers of x
            let c2 = (3.0 * (b - a) / h - 2.0 * ka - kb) / h;
            let c3 = (2.0 * (a - b) / h + ka + kb) / (h * h);
            self.cells.push([delta[j], delta[j + 1], a, ka, c2, c3]);
        }
        self.cells.push([
            delta[n - 1],
            f64::INFINITY,
            force[n - 1],
            k_e[n - 1],
            0.0,
            0.0,
        ]);
        self.hint.push(std::cell::Cell::new(0));
    }

    /// F, dF/d delta and d2F/d delta2 of law `l` at `delta_m` >= 0, and the cell it fell in.
    /// The search tries cell `guess` and its neighbours first.
    #[inline(always)]
    fn eval_from(&self, l: usize, delta_m: f64, guess: usize) -> ((f64, f64, f64), usize) {
        let nc = self.stride - 1;
        let cells = &self.cells[l * nc..(l + 1) * nc];
        let h0 = guess.min(nc - 1);
        let inside = |c: &[f64; 6]| c[0] <= delta_m && delta_m < c[1];
        let j = if inside(&cells[h0]) {
            h0
        } else if h0 + 1 < nc && inside(&cells[h0 + 1]) {
            h0 + 1
        } else if h0 > 0 && inside(&cells[h0 - 1]) {
            h0 - 1
        } else {
            let d = &self.delta[l * self.stride..(l + 1) * self.stride];
            let j = d.partition_point(|&x| x <= delta_m).max(1) - 1;
            j.min(nc - 1)
        };
        let [d0, _, c0, c1, c2, c3] = cells[j];
        let x = delta_m - d0;
        (
            (
                c0 + x * (c1 + x * (c2 + x * c3)),
                c1 + x * (2.0 * c2 + x * (3.0 * c3)),
                2.0 * c2 + x * (6.0 * c3),
            ),
            j,
        )
    }

    /// [`InverseLaws::eval_from`] for the neighbouring laws `l` and `l + 1` (two position
    /// nodes, the same tooth) at one deflection. Law `l` starts from its previous cell;
    /// law `l + 1`, whose cells follow the same load nodes, from the one law `l` found.
    #[inline(always)]
    fn eval_pair(&self, l: usize, delta_m: f64) -> [(f64, f64, f64); 2] {
        let hint = &self.hint[l];
        let (a, j) = self.eval_from(l, delta_m, hint.get() as usize);
        hint.set(j as u32);
        let (b, _) = self.eval_from(l + 1, delta_m, j);
        [a, b]
    }

    /// The ramp slope k_e,0 of law `l`.
    #[inline(always)]
    fn ramp_slope(&self, l: usize) -> f64 {
        self.cells[l * (self.stride - 1)][3]
    }
}

/// How a lubricated [`MapLaw`] represents the film's time dependence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SurrogateFilm {
    /// The quasi-static squeeze damper c_sq (k_e/k_c)^2 in parallel with the mesh.
    QuasiStatic,
    /// A film arm per pair ([`FilmArm::from_film`]) from the map's steady compliance,
    /// squeeze damping and dynamic compliance, the latter measured with a backward-Euler step
    /// of `probe_step_s` (s; [`crate::maps::build::film_probe_step_s`]).
    Relaxation {
        /// The map's dynamic-compliance probe step t_ref (s).
        probe_step_s: f64,
    },
}

impl SurrogateFilm {
    /// The configured film dynamics with the map's probe step.
    pub fn from_config(cfg: &Config) -> Self {
        match cfg.dynamics.film_dynamics {
            crate::config::FilmDynamics::QuasiStatic => SurrogateFilm::QuasiStatic,
            crate::config::FilmDynamics::Relaxation => SurrogateFilm::Relaxation {
                probe_step_s: crate::maps::build::film_probe_step_s(cfg),
            },
        }
    }
}

impl MapLaw {
    /// The same law with the film dynamics `film` (the default of [`MapLaw::new`] is
    /// [`SurrogateFilm::QuasiStatic`]; only the lubricated map has a film).
    pub fn with_film(mut self, film: SurrogateFilm) -> Self {
        use crate::maps::lookup::{DYNAMIC_COMPLIANCE, H0, SQUEEZE};
        self.film = film;
        self.arms.clear();
        if let (SurrogateFilm::Relaxation { probe_step_s }, true) = (film, self.lookup.lubricated) {
            let lk = &self.lookup;
            for c in 0..2 {
                for (k, &s) in lk.positions_m().iter().enumerate() {
                    let k_li = self.table.k_li_n_per_m(s, c == 1);
                    for j in 0..lk.load_nodes() {
                        let arm = FilmArm::from_film(
                            lk.node(k, j, H0).2,
                            lk.node(k, j, SQUEEZE).1,
                            lk.node(k, j, DYNAMIC_COMPLIANCE).1,
                            probe_step_s,
                            k_li,
                        );
                        let k1 = arm.stiffness_n_per_m;
                        self.arms.push(if k1 > 0.0 {
                            [k1, k1 * arm.relaxation_time_s]
                        } else {
                            [0.0, 0.0]
                        });
                    }
                }
            }
        }
        self
    }

    /// Law over `lookup` with the structural `table`.
    pub fn new(
        lookup: crate::maps::MapLookup,
        table: StiffnessTable,
        coulomb_mu: Option<f64>,
    ) -> Self {
        use crate::maps::lookup::{H0, H_C};
        let nl = lookup.load_nodes();
        let np = lookup.positions_m().len();
        let mut inverse = InverseLaws {
            stride: nl + 2,
            delta: Vec::with_capacity(2 * np * (nl + 2)),
            cells: Vec::with_capacity(2 * np * (nl + 1)),
            hint: Vec::with_capacity(2 * np),
        };
        let h_c_max: Vec<f64> = (0..np).map(|k| lookup.node(k, 0, H_C).1).collect();
        for c in 0..2 {
            for (k, &s) in lookup.positions_m().iter().enumerate() {
                let (f_min, h0_min, _) = lookup.node(k, 0, H0);
                // ramp compliance below the smallest load: the stiffest tabulated one
                let c_ramp = lookup.node(k, nl - 1, H0).2;
                let k_li = table.k_li_n_per_m(s, c == 1);
                let mut delta = vec![0.0];
                let mut force = vec![0.0];
                let mut k_e = vec![1.0 / (1.0 / k_li + c_ramp)];
                for j in 0..nl {
                    let (f, h0, dh0) = lookup.node(k, j, H0);
                    delta.push(f / k_li + h0 - h0_min + f_min * c_ramp);
                    force.push(f);
                    k_e.push(1.0 / (1.0 / k_li + dh0));
                }
                inverse.push(&delta, &force, &k_e);
            }
        }
        Self {
            f_max: lookup.load_range_n().1,
            clamps: lookup.clamps(),
            lookup,
            table,
            coulomb_mu,
            film: SurrogateFilm::QuasiStatic,
            arms: Vec::new(),
            inverse,
            h_c_max,
        }
    }
}

impl PairLaw for MapLaw {
    #[inline]
    fn force(&self, s_m: f64, cracked: bool, delta_m: f64) -> Result<(f64, f64), String> {
        self.force_curvature(s_m, cracked, delta_m)
            .map(|(f, k, _)| (f, k))
    }

    /// F(delta) by linear blending in position of the two neighbouring nodes' inverse laws
    /// (cubic Hermite in delta, so the curvature is that of the blended cubics).
    #[inline(always)]
    fn force_curvature(
        &self,
        s_m: f64,
        cracked: bool,
        delta_m: f64,
    ) -> Result<(f64, f64, f64), String> {
        let (k, w) = self.lookup.position_cell(s_m);
        let l = cracked as usize * self.h_c_max.len() + k;
        let inv = &self.inverse;
        if delta_m <= 0.0 {
            let (k0, k1) = (inv.ramp_slope(l), inv.ramp_slope(l + 1));
            return Ok((0.0, k0 + w * (k1 - k0), 0.0));
        }
        let [(f0, d0, e0), (f1, d1, e1)] = inv.eval_pair(l, delta_m);
        let f = f0 + w * (f1 - f0);
        if !self.clamps && f > self.f_max * (1.0 + 1e-12) {
            return Err(format!(
                "tooth load {f:e} N above the map's {:e} N (maps.clamp = false)",
                self.f_max
            ));
        }
        Ok((f, d0 + w * (d1 - d0), e0 + w * (e1 - e0)))
    }

    #[inline(always)]
    fn surface(&self, s_m: f64, _cracked: bool, force_n: f64) -> Result<Surface, String> {
        use crate::maps::lookup::{H_C, MU};
        if !self.lookup.lubricated {
            return Ok(Surface::dry(self.coulomb_mu.unwrap_or(0.0)));
        }
        // eq. 2's h_c^max, "the upper limit of the central film generating contact force": the
        // central film at the lightest tabulated load, where the pair starts to carry load.
        // With the approach datum a(0) = 0 above, contact force begins at eps_d = b - h_c^max.
        let (k, w) = self.lookup.position_cell(s_m);
        let h_max = self.h_c_max[k] + w * (self.h_c_max[k + 1] - self.h_c_max[k]);
        let [(mu, _), (h_c, _)] = self.lookup.some(force_n, s_m, [MU, H_C]);
        Ok(Surface {
            // the map holds the signed coefficient; friction magnitude |mu| (eq. 18), or
            // the configured Coulomb one
            mu: self.coulomb_mu.unwrap_or(mu.abs()),
            h_c_m: h_c,
            h_c_max_m: h_max,
        })
    }

    #[inline]
    fn damping(&self, s_m: f64, cracked: bool, force_n: f64) -> Result<f64, String> {
        use crate::maps::lookup::{H0, SQUEEZE};
        if !self.lookup.lubricated || self.film != SurrogateFilm::QuasiStatic {
            return Ok(0.0);
        }
        // the film damper sits in parallel with the contact spring, in series with k_li: seen
        // at the mesh deflection rate it is reduced by (k_e/k_c)^2
        let [(_, compliance), (squeeze, _)] = self.lookup.some(force_n, s_m, [H0, SQUEEZE]);
        let k_li = self.table.k_li_n_per_m(s_m, cracked);
        let ratio = compliance / (1.0 / k_li + compliance);
        Ok(squeeze * ratio * ratio)
    }

    #[inline(always)]
    fn film_arm(&self, s_m: f64, cracked: bool, force_n: f64) -> Result<FilmArm, String> {
        if self.arms.is_empty() {
            return Ok(FilmArm::NONE);
        }
        let (k, w) = self.lookup.position_cell(s_m);
        let (j, t) = self.lookup.load_fraction(force_n);
        let nl = self.lookup.load_nodes();
        let l = (cracked as usize * self.h_c_max.len() + k) * nl + j;
        let a = &self.arms;
        let mix = |i: usize| {
            let at = |n: usize| a[n][i] + t * (a[n + 1][i] - a[n][i]);
            let (v0, v1) = (at(l), at(l + nl));
            v0 + w * (v1 - v0)
        };
        let (k1, eta) = (mix(0), mix(1));
        Ok(if k1 > 0.0 && eta > 0.0 {
            FilmArm {
                stiffness_n_per_m: k1,
                relaxation_time_s: eta / k1,
            }
        } else {
            FilmArm::NONE
        })
    }
}
