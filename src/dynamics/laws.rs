//! Tooth-pair laws that need no contact maps, and the plant built from the configuration.
//!
//! [`StiffnessTable`] tabulates the structural pair stiffness k_li(s) of eq. 10 along the
//! path of contact once, so the time loop interpolates instead of integrating eqs. 5-8.
//! [`HertzLaw`] is the literature's traditional TVMS: k_li in series with the constant Hertz
//! stiffness, constant Coulomb friction, no film.

use super::mesh::{ContactError, FilmArm, PairAt, PairLaw, Surface};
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
    /// 1 / ds_m (1/m): the time loop multiplies instead of dividing.
    per_ds_per_m: f64,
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
            per_ds_per_m: 1.0 / ds,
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
            per_ds_per_m: self.per_ds_per_m,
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
        let x = ((s_m - self.s0_m) * self.per_ds_per_m).clamp(0.0, (v.len() - 1) as f64);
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
    fn force(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64), ContactError> {
        let k = 1.0
            / (1.0 / self.table.k_li_n_per_m(pair.s_m, pair.cracked) + 1.0 / self.hertz_n_per_m);
        Ok((k * delta_m, k))
    }
    #[inline]
    fn force_curvature(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64, f64), ContactError> {
        // linear in the deflection
        self.force(pair, delta_m).map(|(f, k)| (f, k, 0.0))
    }
    #[inline]
    fn surface(&self, _pair: PairAt, _force_n: f64) -> Result<Surface, ContactError> {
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
/// Deformation coordination per pair (eqs. 2 and 12, see [`PairLaw`]): a pair carrying F at
/// position s closes its rigid gap by g(F) = F / k_li(s) + h0(F, s), with h0 the absolute
/// rigid-body approach of eq. 15 (the same log-kernel datum x0 for the film and the dry
/// contact, so a dry pair starts at g = 0 and a lubricated one at g < 0, separated by its
/// film). Each pair has its own law: in double contact the entering and the leaving pair
/// carry what their own films and stiffnesses give at the common eps_d.
///
/// Below the map's lightest load F_min the approach is continued by physics, not by the
/// grid: the dry part by the closed-form line-contact approach (src/ehl/reference.rs)
/// scaled to the map at F_min, the film by the Moes central-film formula scaled likewise
/// (the light-load film is rigid-isoviscous, h ~ 1/F, where that formula is exact). Below
/// the onset force F_on ([`LightLoad::onset_force_n`]) the law is a linear ramp to F = 0
/// with the slope k_e(F_on), so it is C1 at F_on. Eq. 2's h_c^max of a pair is thus its own
/// gap at which it starts to carry load, -g_0 = -(g(F_on) - F_on / k_e(F_on)), close to its
/// central film at F_on (about 40 um at 30 N for the paper pair, rising along the path
/// with the entrainment speed); no result depends on F_min, and results converge as
/// F_on -> 0 (tests/film_onset.rs).
///
/// Given the mesh deflection, F comes from the inverse law F(delta), tabulated at the load
/// nodes with its exact slope dF/d delta = 1/(1/k_li + dh0/dF) = k_e of eq. 10 and
/// interpolated by cubic Hermite (no inner iteration); between position nodes the two
/// nodes' laws are blended linearly, with the stiffness table's k_li at the pair's own
/// position ([`MapLaw::force_curvature`]).
///
/// Speed ([`MapLaw::set_speed_rpm`], per time step): every table above (inverse laws, onsets,
/// the light-load extension, film arms) is built at each speed node of the map. At a node
/// speed the law reads that node's tables (the numbers of a one-speed map). Between nodes the
/// node data of the forward law, g(F_j) and dg/dF = 1/k_e at the law's load nodes F_j, are
/// blended over the speed nodes with the lookup's weights ([`crate::maps::SpeedAxis`]), and
/// the inverse law is the same Hermite construction on the blended data, built only for the
/// cells a step uses (remembered per law until the speed changes): forces are interpolated
/// in speed at fixed load, as `maps verify` checks the map. A run at one speed between nodes
/// builds every law's cells at it once instead ([`MapLaw::freeze_speed`]).
#[derive(Debug, Clone)]
pub struct MapLaw {
    /// Contact map view at the law's current speed.
    pub lookup: crate::maps::MapLookup,
    /// Structural pair stiffness at the run's crack severity.
    pub table: StiffnessTable,
    /// Constant friction coefficient (DDC); `None` uses the lubricated map's mu (TDC).
    pub coulomb_mu: Option<f64>,
    /// Film dynamics of the lubricated law (see [`MapLaw::with_film`]).
    film: SurrogateFilm,
    /// The tables of every speed node (one for the dry law, which does not depend on speed).
    nodes: Vec<LawNode>,
    /// What the blended (between-node) path needs; `None` with a single speed node.
    blend: Option<Blended>,
    /// Position nodes.
    np: usize,
    /// eq. 2's film allowance D (m) at the current speed.
    datum_m: f64,
    /// Largest D over the map's speed range (m).
    datum_max_m: f64,
    /// Weights of the current speed (a copy of the lookup's) and a counter that changes with
    /// them, which dates the remembered blended cells.
    speed: crate::maps::SpeedWeights,
    epoch: u64,
    /// The force laws and onsets of every law at one speed between nodes, built by
    /// [`MapLaw::freeze_speed`] for a run that stays there, with the epoch they belong to:
    /// the same cells the blended path builds, so the same numbers.
    held: Option<(u64, LawNode)>,
    /// Largest tabulated load (N) and whether the lookup clamps, cached for `force`.
    f_max: f64,
    clamps: bool,
    /// Structural compliance 1/k_li (m/N) at every law's position node, laid out as the
    /// inverse laws: what the node laws were built with, so that `force_curvature` can put
    /// the table's own k_li(s) between the nodes (see [`MapLaw::force_curvature`]).
    node_flex_m_per_n: Vec<f64>,
}

/// What a [`MapLaw`] reads its force laws and onsets from at its current speed.
enum Tables<'a> {
    /// Node form: a speed node's tables or the held ones of [`MapLaw::freeze_speed`].
    Node(&'a LawNode),
    /// Between speed nodes: the per-law blended cells.
    Blended(&'a Blended),
}

/// A [`MapLaw`]'s tables at one speed node.
#[derive(Debug, Clone)]
struct LawNode {
    /// Inverse laws F(delta) at every map position node, for the healthy (laws 0..np) and
    /// the cracked tooth (np..2 np): built once, so the time loop only interpolates.
    inverse: InverseLaws,
    /// eq. 2's film allowance D (m): the largest onset gap -g_0 over all laws.
    datum_m: f64,
    /// Onset deflection delta_0 = D + g_0 of every law (m), laid out as the inverse laws.
    onset_m: Vec<f64>,
    /// Film arms at the map nodes for [`SurrogateFilm::Relaxation`]: per law (laid out as the
    /// inverse laws) and load node, (k_1 (N/m), eta = k_1 tau (N s/m)), interpolated
    /// bilinearly in (F, s). They are evaluated once per step at the previous step's force,
    /// so tabulating them at the nodes costs no accuracy that matters and saves the per-step
    /// map lookups; both stay finite (zero) where a node has no arm.
    arms: Vec<[f64; 2]>,
}

/// The forward-law node data of every speed node, laid out for blending, and the remembered
/// blended cells.
#[derive(Debug, Clone)]
struct Blended {
    /// Speed nodes in `gc` per law node: at least four (zeros past the map's last), so a
    /// blend always runs over four.
    ns: usize,
    /// Nodes per law: the onset (F = 0 at delta_0) and the load nodes.
    nn: usize,
    /// Node forces (N), common to all laws and speeds: 0, then the load nodes.
    force: Vec<f64>,
    /// gc[(l * nn + j) * ns + i] = (gap closure g (m), compliance dg/dF = 1/k_e (m/N)) of law
    /// l at node j and speed node i; node 0 holds the onset gap g_0 and the compliance at F_on
    /// (the ramp's slope).
    gc: Vec<[f64; 2]>,
    /// Per speed cell, the laws whose onset gap can be the largest in that cell (the film
    /// allowance D is their maximum): ranges into `candidates`.
    cand_range: Vec<(usize, usize)>,
    candidates: Vec<u32>,
    /// Blended cell in use per law: (epoch, cell j, [delta_j, delta_j+1, c0, c1, c2, c3]).
    memo: Vec<std::cell::Cell<(u64, usize, [f64; 6])>>,
    /// Blended onset gap g_0 per law: (epoch, g_0) ([`Blended::onset_gap`]).
    onset_memo: Vec<std::cell::Cell<(u64, f64)>>,
}

impl Blended {
    /// Blended component `i` (0: gap closure g (m), 1: compliance (m/N)) of law `l` at node
    /// `j`: sum_m w_m x_m in the order m = 0..3.
    #[inline(always)]
    fn blend(&self, sp: &crate::maps::SpeedWeights, l: usize, j: usize, i: usize) -> f64 {
        let o = (l * self.nn + j) * self.ns + sp.first;
        let x: &[[f64; 2]; 4] = self.gc[o..o + 4].try_into().expect("four nodes");
        let mut v = 0.0;
        for m in 0..4 {
            v += sp.w[m] * x[m][i];
        }
        v
    }

    /// Blended gap closure g of law `l` at node `j` (m).
    #[inline(always)]
    fn gap(&self, sp: &crate::maps::SpeedWeights, l: usize, j: usize) -> f64 {
        self.blend(sp, l, j, 0)
    }

    /// Blended onset gap g_0 of law `l` at the weights `sp` of `epoch`: remembered per law
    /// until the speed changes, as the onsets and every force evaluation of a step between
    /// speed nodes ask for it (the same numbers as [`Self::gap`]).
    #[inline(always)]
    fn onset_gap(&self, sp: &crate::maps::SpeedWeights, epoch: u64, l: usize) -> f64 {
        let (e, g) = self.onset_memo[l].get();
        if e == epoch {
            return g;
        }
        let g = self.gap(sp, l, 0);
        self.onset_memo[l].set((epoch, g));
        g
    }

    /// Cell `j` of law `l` at datum `d` in the form of [`InverseLaws`]' cells, given the
    /// blended gap closures `ga`, `gb` at nodes `j` and `j + 1` (the cell search has them;
    /// `gb` is not read past the largest load).
    #[inline(always)]
    fn cell(
        &self,
        sp: &crate::maps::SpeedWeights,
        d: f64,
        l: usize,
        j: usize,
        ga: f64,
        gb: f64,
    ) -> [f64; 6] {
        if j + 1 == self.nn {
            // past the largest load: linear continuation
            let ca = self.blend(sp, l, j, 1);
            return [d + ga, f64::INFINITY, self.force[j], 1.0 / ca, 0.0, 0.0];
        }
        let cb = self.blend(sp, l, j + 1, 1);
        let (da, db) = (d + ga, d + gb);
        if j == 0 {
            // the ramp below the onset force, with the slope k_e(F_on)
            return [da, db, 0.0, 1.0 / cb, 0.0, 0.0];
        }
        let ca = self.blend(sp, l, j, 1);
        let h = db - da;
        let (a, b) = (self.force[j], self.force[j + 1]);
        let (ka, kb) = (1.0 / ca, 1.0 / cb);
        let c2 = (3.0 * (b - a) / h - 2.0 * ka - kb) / h;
        let c3 = (2.0 * (a - b) / h + ka + kb) / (h * h);
        [da, db, a, ka, c2, c3]
    }

    /// F, dF/d delta, d2F/d delta2 and d3F/d delta3 of law `l` at `delta_m`, datum `d`,
    /// epoch `epoch`, starting the cell search at `guess`; and the cell found.
    #[inline(always)]
    fn eval(
        &self,
        sp: &crate::maps::SpeedWeights,
        epoch: u64,
        d: f64,
        l: usize,
        delta_m: f64,
        guess: usize,
    ) -> ([f64; 4], usize) {
        let (e, mj, mc) = self.memo[l].get();
        let inside = |c: &[f64; 6]| c[0] <= delta_m && delta_m < c[1];
        let (j, c) = if e == epoch && inside(&mc) {
            (mj, mc)
        } else {
            let g0 = self.onset_gap(sp, epoch, l);
            if delta_m < d + g0 {
                return ([0.0; 4], 0);
            }
            // the gap closures at j and j + 1 carried along for the cell
            let gap = |j: usize| if j == 0 { g0 } else { self.gap(sp, l, j) };
            let mut j = guess.min(self.nn - 1);
            let mut ga = gap(j);
            while j > 0 && d + ga > delta_m {
                j -= 1;
                ga = gap(j);
            }
            let next = |j: usize| {
                if j + 1 < self.nn {
                    self.gap(sp, l, j + 1)
                } else {
                    f64::NAN
                }
            };
            let mut gb = next(j);
            while j + 1 < self.nn && d + gb <= delta_m {
                j += 1;
                ga = gb;
                gb = next(j);
            }
            let c = self.cell(sp, d, l, j, ga, gb);
            self.memo[l].set((epoch, j, c));
            (j, c)
        };
        (cell_at(&c, delta_m), j)
    }
}

/// F, dF/d delta, d2F/d delta2 and d3F/d delta3 at `delta_m` of an inverse-law cell
/// [delta_j, delta_j+1, c0, c1, c2, c3] (the cubic in delta - delta_j of [`InverseLaws`] and
/// [`Blended::cell`]).
#[inline(always)]
fn cell_at(c: &[f64; 6], delta_m: f64) -> [f64; 4] {
    let [d0, _, c0, c1, c2, c3] = *c;
    let x = delta_m - d0;
    [
        c0 + x * (c1 + x * (c2 + x * c3)),
        c1 + x * (2.0 * c2 + x * (3.0 * c3)),
        2.0 * c2 + x * (6.0 * c3),
        6.0 * c3,
    ]
}

/// What a tooth pair does below the lightest load of a map: the physics that continues the
/// map's approach h0(F) down to the onset force (see [`MapLaw`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LightLoad {
    /// Onset force F_on (N): below it the pair law is a linear ramp to zero.
    pub onset_force_n: f64,
    /// Pair geometry (curvature radii, surface speeds along the path).
    pub pair: GearPair,
    /// Pinion speed (rpm) of the Moes film; [`MapLaw::new`] uses each speed node of the map.
    pub speed_rpm: f64,
    /// Face width (m), reduced modulus E' (Pa) and log-kernel reference length x0 (m).
    pub face_width_m: f64,
    pub e_reduced_pa: f64,
    pub x0_m: f64,
    /// Ambient viscosity (Pa s) and pressure-viscosity coefficient (1/Pa).
    pub eta0_pa_s: f64,
    pub alpha_pv_per_pa: f64,
}

impl LightLoad {
    /// From the configuration, at its speed.
    pub fn from_config(cfg: &Config, pair: &GearPair) -> Self {
        Self {
            onset_force_n: cfg.dynamics.contact_onset_force_n,
            pair: pair.clone(),
            speed_rpm: cfg.operating.pinion_speed_rpm,
            face_width_m: cfg.gear.face_width_m,
            e_reduced_pa: crate::contact::reduced_modulus_pa(cfg),
            x0_m: cfg.ehl.kernel_reference_length_m,
            eta0_pa_s: cfg.lubricant.viscosity_pa_s,
            alpha_pv_per_pa: cfg.lubricant.pressure_viscosity_per_pa,
        }
    }

    /// Closed-form dry approach h0 (m) and dh0/dF (m/N) at (F, s).
    fn dry(&self, force_n: f64, s_m: f64) -> (f64, f64) {
        use crate::ehl::reference::{dry_approach_m, dry_compliance_m_per_n};
        let r = self.pair.kinematics(s_m, 1.0).r_eq_m;
        let (l, e) = (self.face_width_m, self.e_reduced_pa);
        (
            dry_approach_m(force_n / l, r, e, self.x0_m),
            dry_compliance_m_per_n(force_n, l, r, e, self.x0_m),
        )
    }

    /// Moes central film (m) and its dF-derivative (m/N) at (F, s) and `speed_rpm`.
    fn film(&self, force_n: f64, s_m: f64, speed_rpm: f64) -> (f64, f64) {
        use crate::ehl::reference::{dimensionless_groups, moes_central_film_m};
        let k = self
            .pair
            .kinematics(s_m, crate::geometry::rpm_to_rad_s(speed_rpm));
        let h = |f: f64| {
            let g = dimensionless_groups(
                f / self.face_width_m,
                k.r_eq_m,
                self.e_reduced_pa,
                self.eta0_pa_s,
                k.u_entrain_m_s,
                self.alpha_pv_per_pa,
            );
            moes_central_film_m(&g, k.r_eq_m)
        };
        let e = 1e-4;
        let (hp, hm) = (h(force_n * (1.0 + e)), h(force_n * (1.0 - e)));
        (h(force_n), (hp - hm) / (2.0 * e * force_n))
    }
}

/// Why a [`MapLaw`] cannot be built or moved to a speed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawError {
    /// The onset force lies outside (0, largest map load).
    #[error("dynamics.contact_onset_force_n = {onset_n} N must lie in (0, {max_n:e}) N, below the map's largest load")]
    OnsetOutsideMap {
        /// Onset force (N).
        onset_n: f64,
        /// Largest map load (N).
        max_n: f64,
    },
    /// A light-load approach is not finite.
    #[error("pair law at s = {s_m:e} m: approach h0 = {h0_m:e} m, dh0/dF = {c_m_per_n:e} m/N at F = {force_n:e} N is not finite and positive-sloped")]
    BadApproach {
        /// Position (m).
        s_m: f64,
        /// Force (N).
        force_n: f64,
        /// Approach (m).
        h0_m: f64,
        /// Compliance (m/N).
        c_m_per_n: f64,
    },
    /// A pinion speed outside the map's speed axis.
    #[error(
        "pinion speed {speed_rpm} rpm is outside the map's speeds [{min_rpm}, {max_rpm}] rpm \
         (maps.speeds_rpm; speed never clamps): build a map whose speeds cover it"
    )]
    SpeedOutOfRange {
        /// Requested speed (rpm).
        speed_rpm: f64,
        /// Lowest map speed (rpm).
        min_rpm: f64,
        /// Highest map speed (rpm).
        max_rpm: f64,
    },
}

/// F(delta) of every tooth pair law, one law per (tooth, position node), in flat arrays.
/// Law `l` has the nodes `delta[l * stride ..][..stride]`: node 0 is the onset (F = 0), node
/// j >= 1 the load node j - 1 with delta_j = D + F_j / k_li + h0(F_j) and slope
/// k_e,j = 1/(1/k_li + dh0/dF), and a last entry +inf. Cell j (between nodes j and j + 1,
/// `cells[l * (stride - 1) + j]`) holds [delta_j, delta_j+1, c0, c1, c2, c3]: the cubic
/// Hermite interpolant with the exact slopes in power form of x = delta - delta_j, so an
/// evaluation is one record, two Horner polynomials and no division. Cell 0 is the exactly
/// linear ramp below the onset force, the last cell the linear continuation past the largest
/// load; below node 0 the force is zero.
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
    /// Append the law with nodes (delta, force, k_e), force[0] = 0 at the onset delta[0].
    fn push(&mut self, delta: &[f64], force: &[f64], k_e: &[f64]) {
        let n = delta.len();
        debug_assert!(n + 1 == self.stride && force.len() == n && k_e.len() == n);
        self.delta.extend_from_slice(delta);
        self.delta.push(f64::INFINITY);
        self.cells.push([delta[0], delta[1], 0.0, k_e[0], 0.0, 0.0]);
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

    /// F, dF/d delta, d2F/d delta2 and d3F/d delta3 of law `l` at `delta_m` >= 0, and the
    /// cell it fell in. The search tries cell `guess` and its neighbours first.
    #[inline(always)]
    fn eval_from(&self, l: usize, delta_m: f64, guess: usize) -> ([f64; 4], usize) {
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
            if delta_m < d[0] {
                // below the onset: no load
                return ([0.0; 4], 0);
            }
            let j = d.partition_point(|&x| x <= delta_m).max(1) - 1;
            j.min(nc - 1)
        };
        (cell_at(&cells[j], delta_m), j)
    }

    /// [`InverseLaws::eval_from`] for the neighbouring laws `l` and `l + 1` (two position
    /// nodes, the same tooth) at one deflection. Law `l` starts from its previous cell;
    /// law `l + 1`, whose cells follow the same load nodes, from the one law `l` found.
    #[inline(always)]
    fn eval_pair(&self, l: usize, delta_m: f64) -> [[f64; 4]; 2] {
        let hint = &self.hint[l];
        let (a, j) = self.eval_from(l, delta_m, hint.get() as usize);
        hint.set(j as u32);
        let (b, _) = self.eval_from(l + 1, delta_m, j);
        [a, b]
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
        for n in &mut self.nodes {
            n.arms.clear();
        }
        if let (SurrogateFilm::Relaxation { probe_step_s }, true) = (film, self.lookup.lubricated) {
            let run_rpm = self.lookup.speed_rpm();
            let speeds = self.lookup.speed_axis().nodes_rpm().to_vec();
            for (node, &rpm) in self.nodes.iter_mut().zip(&speeds) {
                self.lookup
                    .set_speed_rpm(rpm)
                    .expect("a node of the map's own speed axis");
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
                            node.arms.push(if k1 > 0.0 {
                                [k1, k1 * arm.relaxation_time_s]
                            } else {
                                [0.0, 0.0]
                            });
                        }
                    }
                }
            }
            self.lookup
                .set_speed_rpm(run_rpm)
                .expect("the law's own speed");
        }
        self
    }

    /// Law over `lookup` with the structural `table`, continued below the map's lightest load
    /// by `light` (see [`MapLaw`]), at the lookup's speed.
    pub fn new(
        mut lookup: crate::maps::MapLookup,
        table: StiffnessTable,
        coulomb_mu: Option<f64>,
        light: &LightLoad,
    ) -> Result<Self, LawError> {
        let (_, f_max) = lookup.load_range_n();
        let f_on = light.onset_force_n;
        if !(f_on > 0.0 && f_on < f_max) {
            return Err(LawError::OnsetOutsideMap {
                onset_n: f_on,
                max_n: f_max,
            });
        }
        let np = lookup.positions_m().len();
        let run_rpm = lookup.speed_rpm();
        let speeds = lookup.speed_axis().nodes_rpm().to_vec();
        let ns = speeds.len();
        let mut nodes = Vec::with_capacity(ns);
        let mut forward = Vec::with_capacity(ns);
        for &rpm in &speeds {
            lookup
                .set_speed_rpm(rpm)
                .expect("a node of the map's own speed axis");
            let (node, fw, force) = Self::node_tables(&lookup, &table, light, rpm)?;
            nodes.push(node);
            forward.push((fw, force));
        }
        lookup
            .set_speed_rpm(run_rpm)
            .expect("the lookup's own speed");
        let mut datum_max = nodes.iter().fold(0.0f64, |m, n| m.max(n.datum_m));
        let blend = (ns > 1).then(|| {
            let force = forward[0].1.clone();
            let nn = force.len();
            let laws = 2 * np;
            let ns4 = ns.max(4);
            let mut gc = vec![[0.0; 2]; laws * nn * ns4];
            for (i, (fw, _)) in forward.iter().enumerate() {
                for (l, (g, c)) in fw.iter().enumerate() {
                    for j in 0..nn {
                        gc[(l * nn + j) * ns4 + i] = [g[j], c[j]];
                    }
                }
            }
            let mut b = Blended {
                ns: ns4,
                nn,
                force,
                gc,
                cand_range: Vec::with_capacity(ns - 1),
                candidates: Vec::new(),
                memo: vec![std::cell::Cell::new((0, 0, [0.0; 6])); laws],
                onset_memo: vec![std::cell::Cell::new((0, 0.0)); laws],
            };
            // the laws that hold the largest onset gap somewhere in each speed cell (sampled
            // at 65 speeds per cell; the onset gaps are smooth in speed)
            let axis = lookup.speed_axis().clone();
            for c in 0..ns - 1 {
                let start = b.candidates.len();
                for t in 0..=64 {
                    let sp = axis.in_cell(0.0, c, t as f64 / 64.0);
                    let (mut best, mut arg) = (f64::NEG_INFINITY, 0);
                    for l in 0..laws {
                        let v = -b.gap(&sp, l, 0);
                        if v > best {
                            (best, arg) = (v, l);
                        }
                    }
                    datum_max = datum_max.max(best);
                    if !b.candidates[start..].contains(&(arg as u32)) {
                        b.candidates.push(arg as u32);
                    }
                }
                b.cand_range.push((start, b.candidates.len()));
            }
            b
        });
        let node_flex_m_per_n = (0..2)
            .flat_map(|c| {
                let table = &table;
                lookup
                    .positions_m()
                    .iter()
                    .map(move |&s| 1.0 / table.k_li_n_per_m(s, c == 1))
            })
            .collect();
        let mut law = Self {
            f_max,
            clamps: lookup.clamps(),
            node_flex_m_per_n,
            speed: *lookup.speed_weights(),
            lookup,
            table,
            coulomb_mu,
            film: SurrogateFilm::QuasiStatic,
            datum_m: 0.0,
            datum_max_m: datum_max,
            nodes,
            blend,
            np,
            epoch: 1,
            held: None,
        };
        law.datum_m = law.datum_at_speed();
        Ok(law)
    }

    /// The tables of one speed node (the lookup at that node): the law's node, the forward
    /// law's node data per law (g, dg/dF) with the onset first, and the node forces.
    #[allow(clippy::type_complexity)]
    fn node_tables(
        lookup: &crate::maps::MapLookup,
        table: &StiffnessTable,
        light: &LightLoad,
        speed_rpm: f64,
    ) -> Result<(LawNode, Vec<(Vec<f64>, Vec<f64>)>, Vec<f64>), LawError> {
        use crate::maps::lookup::{H0, H_C};
        let (f_min, f_max) = lookup.load_range_n();
        let f_on = light.onset_force_n;
        let nl = lookup.load_nodes();
        let np = lookup.positions_m().len();
        // the law's load nodes: F_on, geometric nodes (ratio <= 1.1) up to F_min where the
        // onset lies below the map, then the map's nodes above F_on
        let mut loads = vec![f_on];
        if f_on < f_min {
            let n = ((f_min / f_on).ln() / 1.1f64.ln()).ceil() as usize;
            loads.extend((1..n).map(|i| f_on * (f_min / f_on).powf(i as f64 / n as f64)));
        }
        let first_map = (0..nl).find(|&j| lookup.node(0, j, H0).0 > f_on * (1.0 + 1e-12));
        let first_map = first_map.unwrap_or(nl);
        loads.extend((first_map..nl).map(|j| lookup.node(0, j, H0).0));
        let nn = loads.len();
        let n_pre = nn - (nl - first_map);
        // per law: gap closures g(F) (m), slopes k_e (N/m) and compliances 1/k_e at the nodes
        let mut gaps = Vec::with_capacity(2 * np);
        for c in 0..2 {
            for (k, &s) in lookup.positions_m().iter().enumerate() {
                let k_li = table.k_li_n_per_m(s, c == 1);
                let (_, h0_min, _) = lookup.node(k, 0, H0);
                let hc_min = lookup.node(k, 0, H_C).1;
                let (e_min, _) = light.dry(f_min, s);
                let (film_min, _) = light.film(f_min, s, speed_rpm);
                let mut g = Vec::with_capacity(nn + 1);
                let mut ke = Vec::with_capacity(nn + 1);
                let mut comp = Vec::with_capacity(nn + 1);
                for (i, &f) in loads.iter().enumerate() {
                    let (h0, dh0) = if i >= n_pre {
                        // a map node
                        let j = first_map + i - n_pre;
                        let (_, h0, dh0) = lookup.node(k, j, H0);
                        (h0, dh0)
                    } else if f >= f_min {
                        let c = lookup.sample(f, s).map_err(|_| LawError::OnsetOutsideMap {
                            onset_n: f,
                            max_n: f_max,
                        })?;
                        (c.h0_m, c.compliance_m_per_n)
                    } else if lookup.lubricated {
                        // film by the Moes ratio, elastic part by the dry closed form
                        let (e, de) = light.dry(f, s);
                        let (h, dh) = light.film(f, s, speed_rpm);
                        let scale = hc_min / film_min;
                        (
                            h0_min + (e - e_min) - scale * (h - film_min),
                            de - scale * dh,
                        )
                    } else {
                        let (e, de) = light.dry(f, s);
                        (h0_min * e / e_min, h0_min * de / e_min)
                    };
                    if !(h0.is_finite() && dh0.is_finite() && dh0 > 0.0) {
                        return Err(LawError::BadApproach {
                            s_m: s,
                            force_n: f,
                            h0_m: h0,
                            c_m_per_n: dh0,
                        });
                    }
                    g.push(f / k_li + h0);
                    ke.push(1.0 / (1.0 / k_li + dh0));
                    comp.push(1.0 / k_li + dh0);
                }
                gaps.push((g, ke, comp));
            }
        }
        // the onset of each law: the ramp with slope k_e(F_on) ending at (g(F_on), F_on)
        let onset_gap: Vec<f64> = gaps.iter().map(|(g, ke, _)| g[0] - f_on / ke[0]).collect();
        let datum = onset_gap.iter().fold(0.0f64, |m, &g0| m.max(-g0));
        let mut inverse = InverseLaws {
            stride: nn + 2,
            delta: Vec::with_capacity(2 * np * (nn + 2)),
            cells: Vec::with_capacity(2 * np * (nn + 1)),
            hint: Vec::with_capacity(2 * np),
        };
        let mut force = vec![0.0];
        force.extend_from_slice(&loads);
        let mut forward = Vec::with_capacity(2 * np);
        for ((g, ke, comp), &g0) in gaps.iter().zip(onset_gap.iter()) {
            let mut delta = vec![datum + g0];
            delta.extend(g.iter().map(|x| datum + x));
            let mut k_e = vec![ke[0]];
            k_e.extend_from_slice(ke);
            inverse.push(&delta, &force, &k_e);
            let mut fg = vec![g0];
            fg.extend_from_slice(g);
            let mut fc = vec![comp[0]];
            fc.extend_from_slice(comp);
            forward.push((fg, fc));
        }
        Ok((
            LawNode {
                inverse,
                datum_m: datum,
                onset_m: onset_gap.iter().map(|g0| datum + g0).collect(),
                arms: Vec::new(),
            },
            forward,
            force,
        ))
    }

    /// Move the law to pinion speed `rpm` (per time step of a run with varying speed: O(1),
    /// no allocation). Afterwards every [`PairLaw`] method answers at that speed, including
    /// the film allowance [`PairLaw::gap_datum_m`] (films grow with speed) and the onsets.
    /// An error names the speed and the map's speed range (speed never clamps).
    #[inline]
    pub fn set_speed_rpm(&mut self, rpm: f64) -> Result<(), LawError> {
        if rpm.to_bits() == self.speed.rpm.to_bits() {
            return Ok(());
        }
        if let Err(e) = self.lookup.set_speed_rpm(rpm) {
            let (min_rpm, max_rpm) = match e {
                crate::maps::MapError::SpeedOutOfRange { min, max, .. } => (min, max),
                _ => self.lookup.speed_axis().range_rpm(),
            };
            return Err(LawError::SpeedOutOfRange {
                speed_rpm: rpm,
                min_rpm,
                max_rpm,
            });
        }
        self.speed = *self.lookup.speed_weights();
        self.epoch += 1;
        self.datum_m = self.datum_at_speed();
        Ok(())
    }

    /// For a run that stays at the current speed: between speed nodes, build the force laws
    /// and onsets of every law at it once (as a speed node has them), so the time loop reads
    /// them as at a node instead of through the per-law blended cells; and the lookup's
    /// speed blend once ([`crate::maps::MapLookup::freeze_speed`]). The cells are those the
    /// blended path builds (the same blended gap closures, compliances and Hermite
    /// construction), so the answers are the same bits. Nothing to do at a node speed or on a
    /// one-speed map; a later speed change goes back to blending. Costs one build of every
    /// cell (per tooth, position node and load node of the laws: callgrind, about 3.6 M
    /// instructions on the paper map's grid, a fifth of a revolution's).
    pub fn freeze_speed(&mut self) {
        self.lookup.freeze_speed();
        self.held = None;
        let (None, Some(b)) = (self.speed.node, &self.blend) else {
            return;
        };
        let (sp, d, nn, laws) = (&self.speed, self.datum_m, b.nn, 2 * self.np);
        let mut inverse = InverseLaws {
            stride: nn + 1,
            delta: Vec::with_capacity(laws * (nn + 1)),
            cells: Vec::with_capacity(laws * nn),
            hint: Vec::with_capacity(laws),
        };
        let mut onset_m = Vec::with_capacity(laws);
        let (mut delta, mut k_e) = (vec![0.0; nn], vec![0.0; nn]);
        for l in 0..laws {
            for j in 0..nn {
                delta[j] = d + b.gap(sp, l, j);
                k_e[j] = 1.0 / b.blend(sp, l, j, 1);
            }
            inverse.push(&delta, &b.force, &k_e);
            onset_m.push(delta[0]);
        }
        self.held = Some((
            self.epoch,
            LawNode {
                inverse,
                datum_m: d,
                onset_m,
                arms: Vec::new(),
            },
        ));
    }

    /// The tables the law reads at the current speed: node form (a speed node's, the held
    /// ones of [`MapLaw::freeze_speed`], or the one node of a one-speed map), else the
    /// blended path between speed nodes.
    #[inline(always)]
    fn tables(&self) -> Tables<'_> {
        match (self.speed.node, &self.blend, &self.held) {
            (Some(i), _, _) => Tables::Node(&self.nodes[i]),
            (None, Some(_), Some((e, n))) if *e == self.epoch => Tables::Node(n),
            (None, Some(b), _) => Tables::Blended(b),
            (None, None, _) => Tables::Node(&self.nodes[0]),
        }
    }

    /// The film allowance D at the current speed: the largest onset gap over all laws.
    #[inline]
    fn datum_at_speed(&self) -> f64 {
        let sp = &self.speed;
        match (sp.node, &self.blend) {
            (Some(i), _) => self.nodes[i].datum_m,
            (None, Some(b)) => {
                let (a, e) = b.cand_range[sp.cell];
                b.candidates[a..e].iter().fold(0.0f64, |m, &l| {
                    m.max(-b.onset_gap(sp, self.epoch, l as usize))
                })
            }
            (None, None) => self.nodes[0].datum_m,
        }
    }

    /// Current pinion speed (rpm).
    pub fn speed_rpm(&self) -> f64 {
        self.speed.rpm
    }

    /// The speeds the law accepts (rpm): the map's speed range (the dry law: any).
    pub fn speed_range_rpm(&self) -> (f64, f64) {
        if self.lookup.lubricated {
            self.lookup.speed_axis().range_rpm()
        } else {
            (0.0, f64::INFINITY)
        }
    }

    /// The largest film allowance D over the map's speed range (m): what eq. 2's backlash
    /// must exceed for a run over the whole range.
    pub fn max_gap_datum_m(&self) -> f64 {
        self.datum_max_m
    }

    /// Onset deflections of laws `l` and `l + 1` at the current speed (m).
    #[inline(always)]
    fn onsets(&self, l: usize) -> (f64, f64) {
        match self.tables() {
            Tables::Node(n) => (n.onset_m[l], n.onset_m[l + 1]),
            Tables::Blended(b) => (
                self.datum_m + b.onset_gap(&self.speed, self.epoch, l),
                self.datum_m + b.onset_gap(&self.speed, self.epoch, l + 1),
            ),
        }
    }

    /// eq. 2's h_c^max of the pair at `s_m` (m): the film gap -g_0 at which it starts to
    /// carry load (linear in position between the nodes), at the current speed.
    pub fn film_onset_gap_m(&self, s_m: f64, cracked: bool) -> f64 {
        let (k, w) = self.lookup.position_cell(s_m);
        let l = cracked as usize * self.np + k;
        let (a, b) = self.onsets(l);
        self.datum_m - (a + w * (b - a))
    }
}

impl PairLaw for MapLaw {
    fn gap_datum_m(&self) -> f64 {
        self.datum_m
    }

    /// The law moves to `speed_rpm` ([`MapLaw::set_speed_rpm`], the map's speed axis); a
    /// speed outside the map's speeds is refused with its range.
    fn set_speed_rpm(&mut self, speed_rpm: f64) -> Result<(), ContactError> {
        MapLaw::set_speed_rpm(self, speed_rpm).map_err(|e| match e {
            LawError::SpeedOutOfRange {
                speed_rpm,
                min_rpm,
                max_rpm,
            } => ContactError::SpeedOutsideMap {
                speed_rpm,
                min_rpm,
                max_rpm,
            },
            _ => ContactError::SpeedOutsideMap {
                speed_rpm,
                min_rpm: f64::NAN,
                max_rpm: f64::NAN,
            },
        })
    }

    #[inline]
    fn onset_m(&self, pair: PairAt) -> (f64, f64) {
        let (k, w) = self.lookup.position_cell(pair.s_m);
        let l = pair.cracked as usize * self.np + k;
        let (a, b) = self.onsets(l);
        if w <= 0.0 {
            (a, a)
        } else if w >= 1.0 {
            (b, b)
        } else {
            (a.min(b), a.max(b))
        }
    }

    #[inline]
    fn force(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64), ContactError> {
        self.force_curvature(pair, delta_m).map(|(f, k, _)| (f, k))
    }

    /// F(delta) by linear blending in position of the two neighbouring nodes' inverse laws
    /// (cubic Hermite in delta, so the curvature is that of the blended cubics), with the
    /// structural compliance 1/k_li(s) of the stiffness table at the pair's own position.
    ///
    /// Why the last part: the blend carries the nodes' structural compliances linearly
    /// between the map's position nodes (up to 0.49 mm apart at the path's ends on the
    /// 121-point axis), where k_li(s) of eq. 10 is curved: 0.05-0.13 % of the compliance at a
    /// cell's middle, which put the 1500 rpm `check --film steady-damped` DTE RMS gap at
    /// 0.130 % instead of 0.056 % (3 mesh cycles; README, eqs. 2 and 12). The blended law is
    /// taken as g_b(F), the blend's own gap closure, with structural compliance c_b, the
    /// linear blend of the node values; the pair's law is then g(F) = g_b(F) + e F with
    /// e = 1/k_li(s) - c_b (a series spring, zero at a node). One Newton step on it from the
    /// blended force, F = F_b / (1 + k_b e), is exact for a linear law and errs by
    /// O((k_b e)^2) otherwise (|k_b e| <= 1.3e-3 here); its slope and curvature are the
    /// derivatives of that expression, so force, stiffness and the integrator's Taylor
    /// remainders stay consistent (tests/law_structure.rs).
    #[inline(always)]
    fn force_curvature(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64, f64), ContactError> {
        let (k, w) = self.lookup.position_cell(pair.s_m);
        let l = pair.cracked as usize * self.np + k;
        let sp = &self.speed;
        let [n0, n1] = match self.tables() {
            Tables::Node(nd) => {
                if delta_m <= nd.onset_m[l].min(nd.onset_m[l + 1]) {
                    return Ok((0.0, 0.0, 0.0));
                }
                nd.inverse.eval_pair(l, delta_m)
            }
            Tables::Blended(b) => {
                let (oa, ob) = self.onsets(l);
                if delta_m <= oa.min(ob) {
                    return Ok((0.0, 0.0, 0.0));
                }
                let guess = b.memo[l].get().1;
                let (x, j) = b.eval(sp, self.epoch, self.datum_m, l, delta_m, guess);
                let (y, _) = b.eval(sp, self.epoch, self.datum_m, l + 1, delta_m, j);
                [x, y]
            }
        };
        // F, slope, curvature and its derivative of the position blend
        let [fb, kb, cb, tb]: [f64; 4] = std::array::from_fn(|i| n0[i] + w * (n1[i] - n0[i]));
        let (ca, cz) = (self.node_flex_m_per_n[l], self.node_flex_m_per_n[l + 1]);
        let e = 1.0 / self.table.k_li_n_per_m(pair.s_m, pair.cracked) - (ca + w * (cz - ca));
        let q = 1.0 / (1.0 + kb * e);
        let f = fb * q;
        if !self.clamps && f > self.f_max * (1.0 + 1e-12) {
            return Err(ContactError::AboveMap {
                force_n: f,
                s_m: pair.s_m,
                max_n: self.f_max,
            });
        }
        // the first and second derivatives of F_b q with q = 1 / (1 + k_b e): q' = -e k_b' q^2,
        // q'' = -e k_b'' q^2 + 2 q'^2 / q (the second sizes the Taylor remainders of
        // `advance_linear` and the load-sharing slopes, so it is the exact one)
        let dq = -e * cb * q * q;
        let ddq = -e * tb * q * q + 2.0 * dq * dq / q;
        Ok((f, kb * q + fb * dq, cb * q + 2.0 * kb * dq + fb * ddq))
    }

    #[inline(always)]
    fn surface(&self, pair: PairAt, force_n: f64) -> Result<Surface, ContactError> {
        use crate::maps::lookup::{H_C, MU};
        if !self.lookup.lubricated {
            return Ok(Surface::dry(self.coulomb_mu.unwrap_or(0.0)));
        }
        // below the map's lightest load film and friction hold their edge values (outputs
        // only: the force law carries its own light-load film, see `MapLaw`)
        let [(mu, _), (h_c, _)] = self.lookup.some(force_n, pair.s_m, [MU, H_C]);
        Ok(Surface {
            // the map holds the signed coefficient; friction magnitude |mu| (eq. 18), or
            // the configured Coulomb one
            mu: self.coulomb_mu.unwrap_or(mu.abs()),
            h_c_m: h_c,
        })
    }

    #[inline]
    fn damping(&self, pair: PairAt, force_n: f64) -> Result<f64, ContactError> {
        use crate::maps::lookup::{H0, SQUEEZE};
        if !self.lookup.lubricated || self.film != SurrogateFilm::QuasiStatic {
            return Ok(0.0);
        }
        // the film damper sits in parallel with the contact spring, in series with k_li: seen
        // at the mesh deflection rate it is reduced by (k_e/k_c)^2
        let [(_, compliance), (squeeze, _)] = self.lookup.some(force_n, pair.s_m, [H0, SQUEEZE]);
        let k_li = self.table.k_li_n_per_m(pair.s_m, pair.cracked);
        let ratio = compliance / (1.0 / k_li + compliance);
        Ok(squeeze * ratio * ratio)
    }

    #[inline(always)]
    fn film_arm(&self, pair: PairAt, force_n: f64) -> Result<FilmArm, ContactError> {
        if self.nodes[0].arms.is_empty() {
            return Ok(FilmArm::NONE);
        }
        let (k, w) = self.lookup.position_cell(pair.s_m);
        let (j, t) = self.lookup.load_fraction(force_n);
        let nl = self.lookup.load_nodes();
        let l = (pair.cracked as usize * self.np + k) * nl + j;
        let mix = |a: &[[f64; 2]], i: usize| {
            let at = |n: usize| a[n][i] + t * (a[n + 1][i] - a[n][i]);
            let (v0, v1) = (at(l), at(l + nl));
            v0 + w * (v1 - v0)
        };
        let sp = &self.speed;
        let (k1, eta) = match sp.node {
            Some(i) => {
                let a = &self.nodes[i].arms;
                (mix(a, 0), mix(a, 1))
            }
            None => {
                // both arms in one pass over the speed nodes, each in the order of
                // `SpeedWeights::blend` (0 + w_0 x_0 + w_1 x_1 + ..: the same numbers), with the
                // per-node bilinear interpolation inlined (through `blend` it was a call per
                // node and quantity, the largest cost of a step between speed nodes)
                let (mut k1, mut eta) = (0.0, 0.0);
                for m in 0..sp.n {
                    let a = &self.nodes[sp.first + m].arms;
                    k1 += sp.w[m] * mix(a, 0);
                    eta += sp.w[m] * mix(a, 1);
                }
                (k1, eta)
            }
        };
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
