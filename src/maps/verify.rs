//! `maps verify`: the lookup's interpolation against fresh solves of the full EHL and dry
//! solvers at points off the map's nodes (pure numerics; the CLI prints the report).
//!
//! Errors are relative, against max(|exact|, [`REL_ERR_FLOOR`] x the largest |value| of that
//! quantity in the map). The reference is itself a discretised solve (`ehl.nodes`): where the
//! lookup misses a bound, the sample is solved again on the refined grid (2 N - 1 nodes) and
//! the report also gives the error in excess of the reference's own discretisation error,
//! |lookup - solve_N| - |solve_2N-1 - solve_N| (the part of the difference an interpolation of
//! N-node solves can be asked to remove). The envelope map's numbers, and where mu exceeds
//! its bound until that resolution is taken off, are in README.md (operating envelope).

use super::build::{solve_point, LubricatedPoint, PointSolver};
use super::grid::MapGrid;
use super::lookup::MapLookup;
use super::map::{ContactMap, MapError};
use crate::config::Config;
use crate::error::GeometryError;
use crate::geometry::GearPair;
use serde::Serialize;
use std::collections::BTreeMap;

/// Floor of the relative errors, as a fraction of the largest |value| of a quantity in the
/// map: quantities that pass through zero (mu at the pitch point in pure rolling, h0 where the
/// film and the elastic approach cancel) would otherwise report meaningless relative errors of
/// a tiny absolute error.
pub const REL_ERR_FLOOR: f64 = 0.02;

/// Accuracy bounds of the lookup (tracker issue 14): h0, h_c, mu 0.5 %, k_c 2 %, relative
/// (with the floor [`REL_ERR_FLOOR`]); reported, not enforced.
pub const BOUNDS: [(&str, f64); 4] = [("h0", 5e-3), ("h_c", 5e-3), ("mu", 5e-3), ("k_c", 2e-2)];

/// What can stop a verification.
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    #[error(transparent)]
    Map(#[from] MapError),
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error("solver failed at {rpm} rpm, F = {force_n} N, s = {s_m} m: {message}")]
    Solver {
        rpm: f64,
        force_n: f64,
        s_m: f64,
        message: String,
    },
}

/// Sampling of a verification.
#[derive(Debug, Clone, Copy)]
pub struct VerifyOptions {
    /// Random off-grid samples (plus cell centres along the load-position diagonal).
    pub samples: usize,
    /// Random (load, position) samples at the middle (in ln speed) of every speed cell.
    pub speed_samples: usize,
    /// Seed of the sample generator.
    pub seed: u64,
}

/// Error statistics of one quantity.
#[derive(Debug, Serialize, Default, Clone, Copy)]
pub struct ErrStat {
    pub max_rel_err: f64,
    pub rms_rel_err: f64,
    /// Samples whose map value, solver value or error is not finite (NaN): failures,
    /// kept out of max and rms.
    pub non_finite: usize,
    /// Where the largest error is: (pinion speed rpm, tooth load N, mesh position m).
    pub worst_at: [f64; 3],
    /// Samples above the quantity's bound (bounded quantities only).
    pub above_bound: usize,
    /// Largest relative error in excess of the reference's own discretisation error (module
    /// doc): equal to `max_rel_err` when no sample is above the bound.
    pub max_rel_err_beyond_solver_resolution: f64,
    /// The reference's discretisation error |solve_2N-1 - solve_N| at the sample with the
    /// largest error, relative as the errors are (0 when no sample is above the bound).
    pub solver_resolution_at_worst: f64,
    #[serde(skip)]
    sum_sq: f64,
    #[serde(skip)]
    n: usize,
}

impl ErrStat {
    /// Number of finite samples.
    pub fn n(&self) -> usize {
        self.n
    }

    fn add(&mut self, e: f64, at: [f64; 3]) {
        if !e.is_finite() {
            // f64::max ignores NaN: counted here, or a NaN map would score "no error"
            self.non_finite += 1;
            return;
        }
        if e > self.max_rel_err || self.n == 0 {
            self.worst_at = at;
        }
        self.max_rel_err = self.max_rel_err.max(e);
        self.sum_sq += e * e;
        self.n += 1;
        self.rms_rel_err = (self.sum_sq / self.n as f64).sqrt();
    }
}

/// One sample where a bounded quantity misses its bound: where, the three values, and the
/// errors, relative as in [`ErrStat`].
#[derive(Debug, Serialize, Clone, PartialEq)]
pub struct AboveBound {
    pub quantity: &'static str,
    pub speed_rpm: f64,
    pub load_n: f64,
    pub position_m: f64,
    /// The lookup's value.
    pub lookup: f64,
    /// The reference solve's value (`solver_nodes`).
    pub solver: f64,
    /// The refined solve's value (`refined_solver_nodes`); `None` if it failed.
    pub refined: Option<f64>,
    pub rel_err: f64,
    pub rel_err_beyond_solver_resolution: f64,
}

/// The report of [`verify_map`].
#[derive(Debug, Serialize)]
pub struct VerifyReport {
    pub samples: usize,
    /// see [`REL_ERR_FLOOR`]
    pub rel_err_floor_fraction_of_max: f64,
    /// Bounds of tracker issue 14 (max relative error).
    pub bounds: BTreeMap<String, f64>,
    /// EHL nodes of the reference solves and of the refined solves of samples above a bound.
    pub solver_nodes: usize,
    pub refined_solver_nodes: usize,
    /// Samples solved again on the refined grid (above a bound in some quantity).
    pub refined_samples: usize,
    /// Refined solves that failed (their samples keep their whole error).
    pub refined_failed: usize,
    pub quantities: BTreeMap<String, ErrStat>,
    /// Speeds between the map's speed nodes that were sampled (rpm): the middle of each speed
    /// cell in ln speed.
    pub off_node_speeds_rpm: Vec<f64>,
    pub off_node_samples: usize,
    /// Errors of the samples at `off_node_speeds_rpm` alone.
    pub off_node_quantities: BTreeMap<String, ErrStat>,
    /// Every sample above a bound, per bounded quantity, largest error first: where a map
    /// misses, to decide which axis to refine.
    pub above_bound: Vec<AboveBound>,
}

/// Small deterministic generator (splitmix64) so verification samples are reproducible
/// without a dependency.
struct SplitMix(u64);
impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Relative error of `approx` against `exact` with the floor `REL_ERR_FLOOR x scale`.
fn denominator(exact: f64, scale: f64) -> f64 {
    exact.abs().max(REL_ERR_FLOOR * scale)
}

/// The error of `approx` against the N-node solve `exact` in excess of that solve's own
/// discretisation error |`refined` - `exact`|, relative to `den` (0 when within it).
pub fn beyond_resolution(approx: f64, exact: f64, refined: f64, den: f64) -> f64 {
    ((approx - exact).abs() - (refined - exact).abs()).max(0.0) / den
}

/// Names of the lubricated quantities compared, in the order of [`lookup_values`] and
/// [`solver_values`].
const LUBRICATED: [&str; 9] = [
    "h0",
    "k_c",
    "h_c",
    "h_min",
    "h_c_upper",
    "mu",
    "p_max",
    "squeeze",
    "dynamic_k_c",
];

/// The lookup's values of [`LUBRICATED`].
fn lookup_values(m: &super::ContactSample) -> [f64; 9] {
    [
        m.h0_m,
        1.0 / m.compliance_m_per_n,
        m.h_c_m,
        m.h_min_m,
        m.h_c_upper_m,
        m.mu,
        m.p_max_pa,
        m.squeeze_damping_n_s_per_m,
        1.0 / m.dynamic_compliance_m_per_n,
    ]
}

/// The solver's values of [`LUBRICATED`] (the map point holds the signed mu, lookups return
/// its magnitude).
fn solver_values(l: &LubricatedPoint) -> [f64; 9] {
    [
        l.h0_m,
        1.0 / l.compliance_m_per_n,
        l.h_c_m,
        l.h_min_m,
        l.h_c_upper_m,
        l.mu.abs(),
        l.p_max_pa,
        l.squeeze_damping_n_s_per_m,
        1.0 / l.dynamic_compliance_m_per_n,
    ]
}

/// One quantity at one sample: name, lookup value, N-node solve, denominator.
type Compared = (&'static str, f64, f64, f64);

/// Verify the lookups of `map` against the solvers of `cfg`; `progress(done, total)` is
/// called after every solved point (the total grows when samples are solved again).
pub fn verify_map(
    cfg: &Config,
    map: &ContactMap,
    opts: VerifyOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<VerifyReport, VerifyError> {
    let pair = GearPair::from_config(cfg)?;
    let solver = PointSolver::new(cfg, &pair);
    let g = &map.grid;
    let speed = g.speeds_rpm[0];
    let mut lub = MapLookup::new(map, speed, true, false)?;
    let dry = MapLookup::new(map, speed, false, false)?;
    // points (speed, F, s): random (ln speed, ln F, s) inside the axes, cell centres along the
    // load-position diagonal at the first speed, and random (ln F, s) at the middle of every
    // speed cell (in ln speed)
    let mut rng = SplitMix(opts.seed);
    let (ul, uh) = (g.loads_n[0].ln(), g.loads_n[g.loads_n.len() - 1].ln());
    let (sl, sh) = (g.positions_m[0], g.positions_m[g.positions_m.len() - 1]);
    let ns = g.speeds_rpm.len();
    let (xl, xh) = (g.speeds_rpm[0].ln(), g.speeds_rpm[ns - 1].ln());
    let mut pts: Vec<(f64, f64, f64)> = (0..opts.samples)
        .map(|_| {
            (
                // one speed: no draw, so a one-speed map gets the samples it always got
                if ns == 1 {
                    speed
                } else {
                    (xl + (xh - xl) * rng.next_f64()).exp()
                },
                (ul + (uh - ul) * rng.next_f64()).exp(),
                sl + (sh - sl) * rng.next_f64(),
            )
        })
        .collect();
    let off_node_speeds: Vec<f64> = g
        .speeds_rpm
        .windows(2)
        .map(|w| (w[0] * w[1]).sqrt())
        .collect();
    for &sp in &off_node_speeds {
        for _ in 0..opts.speed_samples {
            pts.push((
                sp,
                (ul + (uh - ul) * rng.next_f64()).exp(),
                sl + (sh - sl) * rng.next_f64(),
            ));
        }
    }
    let (nl, np) = (g.loads_n.len(), g.positions_m.len());
    for c in 0..nl.min(np) - 1 {
        let j = c * (nl - 1) / (nl.min(np) - 1);
        let k = c * (np - 1) / (nl.min(np) - 1);
        let j = j.min(nl - 2);
        let k = k.min(np - 2);
        pts.push((
            speed,
            (g.loads_n[j] * g.loads_n[j + 1]).sqrt(),
            0.5 * (g.positions_m[k] + g.positions_m[k + 1]),
        ));
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = std::sync::atomic::AtomicUsize::new(0);
    let solve_all = |solver: &PointSolver, pts: &[(f64, f64, f64)]| {
        use rayon::prelude::*;
        use std::sync::atomic::Ordering::Relaxed;
        total.fetch_add(pts.len(), Relaxed);
        pts.par_iter()
            .map_init(
                || solver.workspace(),
                |ws, &(rpm, f, s)| {
                    // a one-point grid at the sample reuses the exact map-building code path
                    let one = MapGrid {
                        speeds_rpm: vec![rpm],
                        loads_n: vec![f],
                        positions_m: vec![s],
                        cracks: vec![0.0],
                    };
                    let r = solve_point(solver, ws, &one, 0);
                    progress(done.fetch_add(1, Relaxed) + 1, total.load(Relaxed));
                    r
                },
            )
            .collect::<Vec<_>>()
    };
    let results = solve_all(&solver, &pts);
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let inv_max = |v: &[f64]| v.iter().fold(0.0f64, |m, c| m.max(1.0 / c));
    let scale_of = |name: &str| match name {
        "h0" => amax(&map.tdc[0]),
        "k_c" => inv_max(&map.tdc[1]),
        "h_c" => amax(&map.tdc[2]),
        "h_min" => amax(&map.tdc[3]),
        "h_c_upper" => amax(&map.tdc[4]),
        "mu" => amax(&map.tdc[5]),
        "p_max" => amax(&map.tdc[6]),
        "squeeze" => amax(&map.tdc[7]),
        "dynamic_k_c" => inv_max(&map.tdc[8]),
        "dry_h0" => amax(&map.ddc[0]),
        _ => inv_max(&map.ddc[1]),
    };
    let scales: BTreeMap<&str, f64> = LUBRICATED
        .into_iter()
        .chain(["dry_h0", "dry_k_c"])
        .map(|n| (n, scale_of(n)))
        .collect();
    let bound_of = |name: &str| BOUNDS.iter().find(|b| b.0 == name).map(|b| b.1);
    // every sample's comparisons, and whether a bounded quantity misses its bound there
    let mut compared: Vec<Vec<Compared>> = Vec::with_capacity(pts.len());
    let mut refine: Vec<usize> = Vec::new();
    for (i, (&(rpm, f, s), r)) in pts.iter().zip(&results).enumerate() {
        let l = r.lubricated.as_ref().map_err(|e| VerifyError::Solver {
            rpm,
            force_n: f,
            s_m: s,
            message: e.clone(),
        })?;
        lub.set_speed_rpm(rpm)?;
        let m = lub.sample(f, s)?;
        let mut c: Vec<Compared> = LUBRICATED
            .iter()
            .zip(lookup_values(&m).into_iter().zip(solver_values(l)))
            .map(|(&n, (a, e))| (n, a, e, denominator(e, scales[n])))
            .collect();
        if let Some(Ok(d)) = &r.dry {
            let m = dry.sample(f, s)?;
            for (n, a, e) in [
                ("dry_h0", m.h0_m, d.h0_m),
                (
                    "dry_k_c",
                    1.0 / m.compliance_m_per_n,
                    1.0 / d.compliance_m_per_n,
                ),
            ] {
                c.push((n, a, e, denominator(e, scales[n])));
            }
        }
        let above = c
            .iter()
            .any(|&(n, a, e, den)| bound_of(n).is_some_and(|b| ((a - e) / den).abs() > b));
        if above {
            refine.push(i);
        }
        compared.push(c);
    }
    // the samples above a bound, solved again on the refined grid
    let mut fine_cfg = cfg.clone();
    // (capped at the largest grid a configuration may ask for, 2^16 nodes)
    fine_cfg.ehl.nodes = (2 * cfg.ehl.nodes - 1).min(1 << 16);
    let fine_solver = PointSolver::new(&fine_cfg, &pair);
    let fine_pts: Vec<(f64, f64, f64)> = refine.iter().map(|&i| pts[i]).collect();
    let fine = solve_all(&fine_solver, &fine_pts);
    // a refined solve that fails leaves its sample's error whole (no resolution is taken
    // off), counted in `refined_failed`
    let mut refined: BTreeMap<usize, LubricatedPoint> = BTreeMap::new();
    let mut refined_failed = 0;
    for (&i, r) in refine.iter().zip(fine) {
        match r.lubricated {
            Ok(l) => {
                refined.insert(i, l);
            }
            Err(_) => refined_failed += 1,
        }
    }
    let mut q = BTreeMap::<String, ErrStat>::new();
    let mut q_off = BTreeMap::<String, ErrStat>::new();
    let mut off_samples = 0;
    let mut above_list = Vec::new();
    for (i, c) in compared.iter().enumerate() {
        let (rpm, f, s) = pts[i];
        let off = off_node_speeds.contains(&rpm);
        off_samples += off as usize;
        // the refined solve's value of each lubricated quantity (None: not refined, or dry)
        let fine_value = |name: &str| {
            let l = refined.get(&i)?;
            let at = LUBRICATED.iter().position(|&n| n == name)?;
            Some(solver_values(l)[at])
        };
        for &(name, a, e, den) in c {
            let rel = ((a - e) / den).abs();
            let bound = bound_of(name);
            // above a bound: the refined value, the error beyond it and its resolution, once
            // for the list and both statistics
            let above = bound.is_some_and(|b| rel > b);
            let fv = if above { fine_value(name) } else { None };
            let (beyond, resolution) = match fv {
                Some(fv) => (beyond_resolution(a, e, fv, den), ((fv - e) / den).abs()),
                None => (rel, 0.0),
            };
            if above {
                above_list.push(AboveBound {
                    quantity: name,
                    speed_rpm: rpm,
                    load_n: f,
                    position_m: s,
                    lookup: a,
                    solver: e,
                    refined: fv,
                    rel_err: rel,
                    rel_err_beyond_solver_resolution: beyond,
                });
            }
            for (stats, take) in [(&mut q, true), (&mut q_off, off)] {
                if !take {
                    continue;
                }
                let st = stats.entry(name.to_string()).or_default();
                let worst_before = st.max_rel_err;
                st.add(rel, [rpm, f, s]);
                if bound.is_none() {
                    continue;
                }
                st.above_bound += above as usize;
                if rel.is_finite() {
                    st.max_rel_err_beyond_solver_resolution =
                        st.max_rel_err_beyond_solver_resolution.max(beyond);
                    if rel > worst_before || st.n == 1 {
                        st.solver_resolution_at_worst = resolution;
                    }
                }
            }
        }
    }
    Ok(VerifyReport {
        samples: q.get("h0").map(|e| e.n).unwrap_or(0),
        rel_err_floor_fraction_of_max: REL_ERR_FLOOR,
        bounds: BOUNDS.iter().map(|(k, b)| (k.to_string(), *b)).collect(),
        solver_nodes: cfg.ehl.nodes,
        refined_solver_nodes: fine_cfg.ehl.nodes,
        refined_samples: refine.len(),
        refined_failed,
        quantities: q,
        off_node_speeds_rpm: off_node_speeds,
        off_node_samples: off_samples,
        off_node_quantities: q_off,
        above_bound: {
            above_list.sort_by(|x, y| {
                (x.quantity, y.rel_err)
                    .partial_cmp(&(y.quantity, x.rel_err))
                    .expect("finite")
            });
            above_list
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The excess over the reference's resolution: a lookup 9e-6 off an N-node solve that
    /// itself differs from the refined solve by 5e-6 errs 4e-6 beyond it (the envelope map's
    /// mu at 908 rpm, 651 N, s = 11.58 mm: lookup 1.7239e-3, 1025 nodes 1.7147e-3, 2049 nodes
    /// 1.7103e-3); within it, nothing.
    #[test]
    fn beyond_resolution_is_the_excess_over_the_reference_error() {
        let den = 1.0434e-3;
        let e = beyond_resolution(1.723917e-3, 1.714701e-3, 1.710301e-3, den);
        assert!(((e * den) - (9.216e-6 - 4.400e-6)).abs() < 1e-12, "{e}");
        assert_eq!(beyond_resolution(1.0 + 1e-6, 1.0, 1.0 - 2e-6, 1.0), 0.0);
        // the sign of either difference does not matter
        let a = beyond_resolution(1.0 - 5e-6, 1.0, 1.0 + 1e-6, 1.0);
        assert!((a - 4e-6).abs() < 1e-15, "{a}");
    }
}
