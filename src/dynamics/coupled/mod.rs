//! Check mode: the surrogate (map lookups) against the fully coupled model, in which every
//! time step solves the contact problem of each tooth pair at its dynamic tooth force, the
//! transient EHL problem of eq. 14 with its squeeze term from the previous time level (or the
//! dry contact for the DDC model), and iterates load sharing and dynamics until they agree, as
//! in the paper's numerical scheme (figure 3).
//!
//! Both windows start from the same state of a surrogate run (its start-up transient
//! discarded) and run the same steps; only the pair law differs.
//!
//! Coupled step. For each pair in contact the contact approach a(F) of eq. 12
//! (delta = F / k_li + a(F)) is linearised about the latest contact solution,
//! a(F) ~ a_j + c_j (F - F_j); the Newmark step is solved with these linear laws (exactly as a
//! surrogate step, load sharing by deformation coordination included); the contact problem is
//! then solved at each new pair force F, and the pass is repeated until the deformation
//! coordination residual |F / k_li + a(F) - delta|, expressed as a force through the pair
//! stiffness, is below `force_tol` times the pair force for every pair (eq. 19's load
//! criterion). The slope c_j starts at the steady compliance and is updated by secants
//! within the step (the transient film is stiffer than the steady one at fixed history). The
//! transient state of a pair is committed only when its step has converged.
//!
//! Conventions shared with the surrogate ([`super::laws::MapLaw`]) so that the two differ only
//! by the contact solution: each pair's own deformation coordination g = F / k_li + h0(F)
//! with the absolute rigid-body approach h0 (eqs. 2, 12), the mesh deflection measured from
//! b - D with the surrogate's film allowance D, the linear ramp below the onset force F_on
//! (here from an exact steady solve at F_on at the pair's position, where the surrogate
//! interpolates or continues the map), friction and film per step. A pair's first step in
//! contact (or its first above F_on) has no film history: it is solved steady.

mod contact;
mod diff;
mod law;
mod settings;
mod window;

pub use diff::CheckDiff;
pub use settings::{CheckError, CheckOutcome, CheckSettings, FilmModel, WindowRun};

use crate::config::Config;
use crate::dynamics::profile::Profile;
use crate::maps::ContactMap;
use std::sync::Arc;
use window::{CheckCase, CoupledWindow};

/// Run the check of `cfg` (model tdc or ddc, crack, speed from the config) over `map`: the
/// surrogate window ([`CheckCase::surrogate`]) and the same window fully coupled from the
/// same state ([`CoupledWindow`]). `progress(done, total)` is called after every coupled
/// step.
pub fn check(
    cfg: &Config,
    map: &ContactMap,
    cs_settings: &CheckSettings,
    progress: impl FnMut(u64, u64),
) -> Result<CheckOutcome, CheckError> {
    compare(
        cfg,
        CheckCase::new(cfg, map, cs_settings, None)?,
        cs_settings,
        progress,
    )
}

/// [`check`] under an operating profile (`dynamics::profile`): both windows run under
/// `profile` (speed and torque varying within the window, the coupled contacts solved at each
/// step's speed), starting where the crack engages `lead_cycles` mesh periods after the first
/// such place at or after `start_s` (s); `cycles` mesh periods at the speed there. Both
/// records carry the profile's speed, torque and shaft angle.
pub fn check_profile(
    cfg: &Config,
    map: &ContactMap,
    cs_settings: &CheckSettings,
    profile: Arc<Profile>,
    start_s: f64,
    progress: impl FnMut(u64, u64),
) -> Result<CheckOutcome, CheckError> {
    let case = CheckCase::new(cfg, map, cs_settings, Some((profile, start_s)))?;
    compare(cfg, case, cs_settings, progress)
}

/// The surrogate window of `case`, then the coupled one from its start.
fn compare(
    cfg: &Config,
    case: CheckCase,
    cs_settings: &CheckSettings,
    mut progress: impl FnMut(u64, u64),
) -> Result<CheckOutcome, CheckError> {
    let (surrogate, start, memory) = case.surrogate(cfg)?;
    let mut coupled = CoupledWindow::new(cfg, &case, cs_settings, start, memory);
    let t0 = std::time::Instant::now();
    for step in 0..case.window {
        coupled.step()?;
        progress(step as u64 + 1, case.window as u64);
    }
    let mut cou = coupled.run;
    cou.wall_s = t0.elapsed().as_secs_f64();
    cou.film_regrids = coupled
        .solver
        .regrids
        .load(std::sync::atomic::Ordering::Relaxed);
    Ok(CheckOutcome {
        surrogate,
        coupled: cou,
        settings: case.cs.settings,
        warmup_steps: case.warmup,
        k_mean_n_per_m: case.cs.k_mean_n_per_m,
    })
}
