//! Solving map grid points with the full solvers. Pure numerics: the caller decides which
//! points to solve (all, a shard, what a checkpoint lacks) and receives results through a
//! callback, so progress bars and checkpoint files stay in the driver.

use super::grid::MapGrid;
use crate::config::Config;
use crate::contact::{lubricant, solver_settings, GearContact};
use crate::ehl::{EhlWorkspace, Lubricant};
use crate::geometry::GearPair;
use rayon::prelude::*;

/// Lubricated (TDC) contact at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LubricatedPoint {
    /// Rigid-body approach h0 (m), eq. 15.
    pub h0_m: f64,
    /// Contact compliance dh0/dF (m/N), eq. 9.
    pub compliance_m_per_n: f64,
    /// Central film (m).
    pub h_c_m: f64,
    /// Minimum film (m).
    pub h_min_m: f64,
    /// Upper limit of the central film, eq. 2 (m).
    pub h_c_upper_m: f64,
    /// Signed friction coefficient: friction force on the pinion surface along the rolling
    /// direction over the normal force (|mu| is eq. 18).
    pub mu: f64,
    /// Maximum pressure (Pa).
    pub p_max_pa: f64,
    /// Squeeze damping (N s/m).
    pub squeeze_damping_n_s_per_m: f64,
    /// Dynamic compliance (m/N): the transient tangent compliance dh0/dF after one
    /// backward-Euler step of t_ref = 1/(2 pi f_ref) from this steady film
    /// (`maps.film_match_frequency_hz`); between the frozen-film and the steady compliance.
    pub dynamic_compliance_m_per_n: f64,
    /// Final eq.-19 pressure residual.
    pub residual_p: f64,
    /// Final eq.-19 load residual.
    pub residual_w: f64,
    /// Newton iterations.
    pub iterations: i64,
}

/// Dry (DDC) contact at one (load, position) point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DryPoint {
    /// Rigid-body approach h0 (m).
    pub h0_m: f64,
    /// Contact compliance dh0/dF (m/N).
    pub compliance_m_per_n: f64,
    /// Maximum pressure (Pa).
    pub p_max_pa: f64,
}

/// Result of one contact grid point: lubricated always, dry only on the first speed (the
/// dry contact does not depend on speed). Errors are kept as text with their numbers so a
/// map records failed points instead of aborting the build.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Flat grid index.
    pub index: usize,
    /// Lubricated solution or the solver's error message.
    pub lubricated: Result<LubricatedPoint, String>,
    /// Dry solution (first speed only).
    pub dry: Option<Result<DryPoint, String>>,
}

/// Everything needed to solve points, built once.
#[derive(Debug, Clone)]
pub struct PointSolver {
    contact: GearContact,
    lub: Lubricant,
    settings: crate::ehl::SolverSettings,
    /// Step of the dynamic-compliance probe, 1/(2 pi f_ref) (s).
    film_probe_step_s: f64,
}

impl PointSolver {
    /// From the configuration.
    pub fn new(cfg: &Config, pair: &GearPair) -> Self {
        Self {
            contact: GearContact::new(cfg, pair),
            lub: lubricant(cfg),
            settings: solver_settings(cfg),
            film_probe_step_s: film_probe_step_s(cfg),
        }
    }

    /// A fresh solver workspace (one per thread).
    pub fn workspace(&self) -> EhlWorkspace {
        EhlWorkspace::new(&self.settings).expect("validated config gives valid EHL settings")
    }
}

/// Step of the film's dynamic-compliance probe, t_ref = 1/(2 pi f_ref) (s): a backward-Euler
/// step of t_ref sees the film as a first-order relaxation sees a harmonic load at f_ref
/// (resolvent at the real Laplace variable 1/t_ref).
pub fn film_probe_step_s(cfg: &Config) -> f64 {
    1.0 / (2.0 * std::f64::consts::PI * cfg.maps.film_match_frequency_hz)
}

/// Solve grid point `index` of `grid`. The lubricated domain is widened where the inlet
/// build-up needs it (light loads, thick films: [`SolverSettings::suggested_domain`]), never
/// narrowed below the configured one; `ws` is replaced when the domain changes.
///
/// [`SolverSettings::suggested_domain`]: crate::ehl::SolverSettings::suggested_domain
pub fn solve_point(
    solver: &PointSolver,
    ws: &mut EhlWorkspace,
    grid: &MapGrid,
    index: usize,
) -> PointResult {
    let (i_speed, i_load, i_pos) = grid.unflat(index);
    let c = solver.contact.input(
        grid.loads_n[i_load],
        grid.positions_m[i_pos],
        grid.speeds_rpm[i_speed],
    );
    let want = crate::contact::settings_for(&solver.settings, &c, &solver.lub);
    if ws.settings() != &want {
        match EhlWorkspace::new(&want) {
            Ok(w) => *ws = w,
            // a failed point with the reason, never a panic of the whole build
            Err(e) => {
                return PointResult {
                    index,
                    lubricated: Err(e.to_string()),
                    dry: (i_speed == 0).then(|| Err(e.to_string())),
                }
            }
        }
    }
    let lubricated = ws
        .solve_steady(&c, &solver.lub)
        .and_then(|s| {
            // the film's dynamic compliance: one transient step of t_ref from the steady film
            // at the same load (the step's tangent compliance; no load change, so Newton starts
            // converged and the cost is about one linear solve)
            let (d, _) = ws.solve_transient(
                &c,
                &solver.lub,
                &s.transient_state(),
                solver.film_probe_step_s,
            )?;
            Ok((s, d.compliance_m_per_n))
        })
        .map(|(s, dynamic)| LubricatedPoint {
            h0_m: s.h0_m,
            compliance_m_per_n: s.compliance_m_per_n,
            h_c_m: s.h_c_m,
            h_min_m: s.h_min_m,
            h_c_upper_m: s.h_c_upper_m,
            // signed (friction force on the pinion along the rolling direction over the normal
            // force): smooth through the load where Couette and Poiseuille shear cancel,
            // where |mu| has a kink; lookups return the magnitude
            mu: s.friction_force_n / c.force_n,
            p_max_pa: s.p_max_pa,
            squeeze_damping_n_s_per_m: s.squeeze_damping_n_s_per_m,
            dynamic_compliance_m_per_n: dynamic,
            residual_p: s.residual_p,
            residual_w: s.residual_w,
            iterations: s.iterations as i64,
        })
        .map_err(|e| e.to_string());
    // the dry contact is solved on its own grid (+-1.25 of its Hertz half-width, independent of
    // the widened lubricated domain of `ws`) with the exact discrete compliance dh0/dF
    let dry = (i_speed == 0).then(|| {
        ws.solve_dry(&c)
            .map(|d| DryPoint {
                h0_m: d.h0_m,
                compliance_m_per_n: d.compliance_m_per_n,
                p_max_pa: d.p_max_pa,
            })
            .map_err(|e| e.to_string())
    });
    PointResult {
        index,
        lubricated,
        dry,
    }
}

/// Solve `indices` in parallel (rayon, one workspace per worker); `sink` receives each result
/// as it completes (from worker threads, so it must be `Sync`). Results are deterministic:
/// every point is solved from the same cold start whatever the thread count or order.
pub fn solve_points<F>(solver: &PointSolver, grid: &MapGrid, indices: &[usize], sink: F)
where
    F: Fn(PointResult) + Sync,
{
    solve_points_until(solver, grid, indices, &|| false, sink);
}

/// As [`solve_points`], but no new point is started once `stop()` returns true (an
/// interrupted build): the points already being solved still reach `sink`, the rest are
/// skipped.
pub fn solve_points_until<F>(
    solver: &PointSolver,
    grid: &MapGrid,
    indices: &[usize],
    stop: &(dyn Fn() -> bool + Sync),
    sink: F,
) where
    F: Fn(PointResult) + Sync,
{
    indices.par_iter().for_each_init(
        || solver.workspace(),
        |ws, &i| {
            if !stop() {
                sink(solve_point(solver, ws, grid, i));
            }
        },
    );
}
