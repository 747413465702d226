//! The compared window: the case both runs share and its surrogate run ([`CheckCase`]),
//! and the fully coupled run from the same state ([`CoupledWindow`]).

use super::contact::{ContactSolver, PairsInMesh, ToothContact};
use super::law::{CoupledLaw, PairLin};
use super::settings::{CheckError, CheckSettings, FilmModel, WindowRun};
use crate::config::{Config, ContactModel};
use crate::contact::{lubricant, solver_settings, GearContact};
use crate::dynamics::case::profile_settings;
use crate::dynamics::case::{map_law, CaseError, CaseSetup};
use crate::dynamics::laws::MapLaw;
use crate::dynamics::mesh::{GearMesh, MeshMemory, PairLaw};
use crate::dynamics::model::Plant;
use crate::dynamics::model::{MeshLaw, PairAt};
use crate::dynamics::newmark::{DynamicsError, Newmark, State, StepOutput};
use crate::dynamics::profile::{Operating, Profile};
use crate::dynamics::run::{advance, profile_start, static_start, ProfileDrive, Record};
use crate::maps::ContactMap;
use rayon::prelude::*;
use std::sync::Arc;

/// The window both runs share: case, step, lengths, the surrogate's law.
pub(super) struct CheckCase {
    pub(super) cs: CaseSetup,
    pub(super) nm: Newmark,
    /// time step (s)
    pub(super) dt_s: f64,
    pub(super) lubricated: bool,
    /// start-up steps before the window, and the window's steps
    pub(super) warmup: usize,
    pub(super) window: usize,
    pub(super) law: MapLaw,
    /// the operating profile both windows run under (None: the config's constant speed)
    pub(super) profile: Option<Arc<Profile>>,
}

impl CheckCase {
    /// The case of `cfg`; under `profile` = (profile, t_s) the windows run under the profile
    /// (the map law built at its first speed, the step from its highest mesh frequency) and
    /// start where the crack engages `settings.lead_cycles` mesh periods after the first such
    /// place at or after t_s, with `settings.cycles` mesh periods at the speed there.
    pub(super) fn new(
        cfg: &Config,
        map: &ContactMap,
        settings: &CheckSettings,
        profile: Option<(Arc<Profile>, f64)>,
    ) -> Result<Self, CheckError> {
        let lubricated = match cfg.simulation.model {
            ContactModel::Tdc => true,
            ContactModel::Ddc => false,
            m => return Err(CheckError::Model(m)),
        };
        let at_start =
            crate::dynamics::profile::start_config(cfg, profile.as_ref().map(|(p, _)| &**p));
        let cfg: &Config = &at_start;
        let mut cs = CaseSetup::new(cfg)?;
        let (warmup, window) = match &profile {
            None => {
                let run = cs.settings;
                let spm = run.steps_per_mesh as f64;
                let warmup = (run.transient_steps() as f64 - settings.lead_cycles * spm)
                    .max(0.0)
                    .round() as usize;
                (warmup, (settings.cycles * spm).round().max(1.0) as usize)
            }
            Some((p, t_s)) => {
                cs.settings = profile_settings(cfg, p);
                profile_window(p, *t_s, cs.settings.dt_s(), cfg.gear.teeth_pinion, settings)?
            }
        };
        let run = cs.settings;
        // against the quasi-steady damped diagnostic the surrogate uses the same film model
        // (the quasi-static damper), so that their gap is the maps' alone
        let law = if settings.film
            == (FilmModel::QuasiSteady {
                squeeze_damper: true,
            }) {
            let mut qs = cfg.clone();
            qs.dynamics.film_dynamics = crate::config::FilmDynamics::QuasiStatic;
            map_law(&qs, map, cs.table.clone(), lubricated)?
        } else {
            map_law(cfg, map, cs.table.clone(), lubricated)?
        };
        // both windows step plainly: the coupled window does not split its steps where the
        // pairs change, so the surrogate's does not either, and their gap stays the maps'
        let mut nm = Newmark::new(&cs.plant, run.dt_s());
        nm.locate_contact_changes = false;
        Ok(Self {
            cs,
            nm,
            dt_s: run.dt_s(),
            lubricated,
            warmup,
            window,
            law,
            profile: profile.map(|(p, _)| p),
        })
    }

    /// The surrogate: start-up transient (discarded), then the window. Returns the window run
    /// and the state and mesh memory at its start, where the coupled run starts too.
    pub(super) fn surrogate(
        &self,
        cfg: &Config,
    ) -> Result<(WindowRun, State, MeshMemory), CheckError> {
        let (plant, nm) = (&self.cs.plant, &self.nm);
        let mut mesh = self.cs.mesh(cfg, self.law.clone());
        let mut run = WindowRun {
            record: Record::default(),
            wall_s: 0.0,
            contact_solves: 0,
            passes: self.window as u64,
            film_regrids: 0,
        };
        let (k_mean, b) = (self.cs.k_mean_n_per_m, cfg.gear.backlash_m);
        let Some(profile) = &self.profile else {
            let mut state = static_start(plant, k_mean, b);
            nm.initial_acceleration(plant, &mut mesh, &mut state)?;
            advance(nm, plant, &mut mesh, &mut state, self.warmup, None, |_| {})?;
            let (start, memory) = (state, mesh.memory());
            let t0 = std::time::Instant::now();
            run.record.newton_iterations = advance(
                nm,
                plant,
                &mut mesh,
                &mut state,
                self.window,
                Some(&mut run.record),
                |_| {},
            )?;
            run.wall_s = t0.elapsed().as_secs_f64();
            return Ok((run, start, memory));
        };
        // under the profile: the same start and drive as `dynamics::run::run_profile`
        mesh.follow(profile.clone());
        let mut plant = plant.clone();
        let mut drive = ProfileDrive::new(profile, &plant);
        let mut state = profile_start(&plant, profile, k_mean, b);
        drive.apply(&mut plant, state.t);
        nm.initial_acceleration(&plant, &mut mesh, &mut state)?;
        for _ in 0..self.warmup {
            drive.step(nm, &mut plant, &mut mesh, &mut state)?;
        }
        let (start, memory) = (state, mesh.memory());
        let t0 = std::time::Instant::now();
        for _ in 0..self.window {
            let (out, op) = drive.step(nm, &mut plant, &mut mesh, &mut state)?;
            run.record.newton_iterations += out.iterations as u64;
            run.record.push(&state, &out);
            run.record.push_operating(&op);
        }
        run.wall_s = t0.elapsed().as_secs_f64();
        Ok((run, start, memory))
    }
}

/// (warm-up steps, window steps) of a check window under `profile` with time step `dt_s`: the
/// window starts `lead_cycles` mesh periods before the cracked tooth's first engagement
/// (pinion angle a multiple of 2 pi, as in the constant-speed check) at or after `t_s`, and
/// lasts `cycles` mesh periods at the speed there; it must end inside the profile.
fn profile_window(
    profile: &Profile,
    t_s: f64,
    dt_s: f64,
    teeth_pinion: u32,
    settings: &CheckSettings,
) -> Result<(usize, usize), CheckError> {
    let duration_s = profile.duration_s();
    let outside = |end_s: f64| CheckError::ProfileWindow {
        start_s: t_s,
        end_s,
        duration_s,
    };
    if !(0.0..duration_s).contains(&t_s) {
        return Err(outside(t_s));
    }
    let tau = std::f64::consts::TAU;
    let mesh_rad = tau / teeth_pinion as f64;
    let lead_rad = settings.lead_cycles * mesh_rad;
    let mut hint = 0;
    let target = ((profile.at(t_s, &mut hint).angle_rad + lead_rad) / tau).ceil() * tau - lead_rad;
    // the first step at or after t_s whose shaft angle reaches the target (to rounding: at a
    // constant profile this is the constant-speed check's window)
    let tol_rad = 1e-9 * mesh_rad;
    let mut i = (t_s / dt_s).floor() as usize;
    let mut op: Operating = profile.at(i as f64 * dt_s, &mut hint);
    while op.angle_rad < target - tol_rad {
        i += 1;
        op = profile.at(i as f64 * dt_s, &mut hint);
        if i as f64 * dt_s > duration_s {
            return Err(outside(i as f64 * dt_s));
        }
    }
    let steps_per_mesh = mesh_rad / op.omega_rad_s / dt_s;
    let window = (settings.cycles * steps_per_mesh).round().max(1.0) as usize;
    let end_s = (i + window) as f64 * dt_s;
    if end_s > duration_s {
        return Err(outside(end_s));
    }
    Ok((i, window))
}

/// The fully coupled window: every step solves each pair's contact (EHL or dry) at its force
/// and iterates load sharing and dynamics to eq. 19's tolerance.
pub(super) struct CoupledWindow<'a> {
    pub(super) case: &'a CheckCase,
    pub(super) settings: &'a CheckSettings,
    pub(super) solver: ContactSolver,
    pub(super) mesh: GearMesh<CoupledLaw>,
    pub(super) state: State,
    pub(super) teeth: Vec<ToothContact>,
    /// the onset force (N) and the map's largest load (N), whose compliance seeds new pairs
    pub(super) f_on_n: f64,
    pub(super) f_max_n: f64,
    /// whether the pairs carry the quasi-static squeeze damper
    pub(super) damper: bool,
    pub(super) run: WindowRun,
    /// the plant, with the profile's torques of the current step (under a profile)
    pub(super) plant: Plant,
    pub(super) drive: Option<ProfileDrive<'a>>,
}

impl<'a> CoupledWindow<'a> {
    pub(super) fn new(
        cfg: &Config,
        case: &'a CheckCase,
        settings: &'a CheckSettings,
        start: State,
        memory: MeshMemory,
    ) -> Self {
        let lubricated = case.lubricated;
        let mut solver = ContactSolver {
            contact: GearContact::new(cfg, &case.cs.pair),
            lub: lubricant(cfg),
            base: solver_settings(cfg),
            speed_rpm: cfg.operating.pinion_speed_rpm,
            lubricated,
            film: settings.film,
            regrids: std::sync::atomic::AtomicU64::new(0),
        };
        let damper = lubricated
            && settings.film
                == (FilmModel::QuasiSteady {
                    squeeze_damper: true,
                });
        let mut plant = case.cs.plant.clone();
        let mut drive = case
            .profile
            .as_deref()
            .map(|p| ProfileDrive::new(p, &plant));
        let mut law = CoupledLaw {
            slots: [None, None],
            lubricated,
            coulomb_mu: cfg.dynamics.dry_friction_coefficient,
            datum_m: case.law.gap_datum_m(),
            speed_law: case.profile.as_ref().map(|_| Box::new(case.law.clone())),
        };
        if let Some(d) = &mut drive {
            // the law and the drive at the window's start, so that the mesh measures from the
            // surrogate's b - D there (the deflections in `memory` are measured from it)
            let op = d.apply(&mut plant, start.t);
            law.set_speed_rpm(rpm_of(&op))
                .expect("the surrogate ran at this speed");
            solver.speed_rpm = rpm_of(&op);
        }
        let mut mesh = case.cs.mesh(cfg, law);
        if let Some(p) = &case.profile {
            mesh.follow(p.clone());
        }
        mesh.restore(memory);
        Self {
            case,
            settings,
            solver,
            mesh,
            state: start,
            teeth: Vec::new(),
            f_on_n: cfg.dynamics.contact_onset_force_n,
            f_max_n: case.law.lookup.load_range_n().1,
            damper,
            run: WindowRun {
                record: Record::default(),
                wall_s: 0.0,
                contact_solves: 0,
                passes: 0,
                film_regrids: 0,
            },
            plant,
            drive,
        }
    }

    /// The pairs in mesh at `t_new` with their laws for the step: each pair's onset from an
    /// exact steady solve at F_on, its linearisation carried over from the previous step (a
    /// new pair: at F_on with the map's stiffest slope). Pairs leaving the mesh lose their
    /// film history.
    pub(super) fn linearise_pairs(&mut self, t_new: f64) -> Result<PairsInMesh, CheckError> {
        self.mesh
            .prepare(t_new)
            .map_err(|cause| DynamicsError::Contact {
                time_s: t_new,
                cause,
            })?;
        let pairs = self.mesh.slot_pairs();
        self.teeth
            .retain(|t| pairs.iter().flatten().any(|p| p.0 == t.tooth));
        let datum_m = self.mesh.law.datum_m;
        for &(tooth, s_m, cracked) in pairs.iter().flatten() {
            if !self.teeth.iter().any(|t| t.tooth == tooth) {
                self.teeth.push(ToothContact::new(tooth));
            }
            let t = self
                .teeth
                .iter_mut()
                .find(|t| t.tooth == tooth)
                .expect("just added");
            let f_on = self.f_on_n;
            let (h0_on, c_on, datum) = self
                .solver
                .steady(&mut t.datum_ws, t.datum_state.as_ref(), f_on, s_m)
                .map_err(|e| CheckError::Contact {
                    time_s: t_new,
                    s_m,
                    force_n: f_on,
                    source: e,
                })?;
            self.run.contact_solves += 1;
            t.datum_state = datum.state.clone();
            let c_ramp = self
                .case
                .law
                .lookup
                .sample(self.f_max_n, s_m)
                .map_err(CaseError::Map)?
                .compliance_m_per_n;
            let k_li = self.case.cs.table.k_li_n_per_m(s_m, cracked);
            let mut lin = PairLin {
                tooth,
                s_m,
                cracked,
                flex_m_per_n: 1.0 / k_li,
                f_on_n: f_on,
                k_on_n_per_m: 1.0 / (1.0 / k_li + c_on),
                g_on_m: f_on / k_li + h0_on,
                datum_m,
                // a pair without a solution is linearised at F_on (exact: the onset solve)
                // with the stiffest slope: the passes contract for any slope c_lin with
                // |c - c_lin| < 1/k_li + c_lin, fastest near the true (heavy-load) slope,
                // while the light-load compliance c(F_on) would make them crawl
                f_lin_n: f_on,
                h0_lin_m: h0_on,
                c_lin_m_per_n: c_ramp,
                mu: datum.mu,
                h_c_m: datum.h_c_m,
                damping_n_s_per_m: 0.0,
            };
            if let Some(old) = t.lin {
                lin.f_lin_n = old.f_lin_n;
                lin.h0_lin_m = old.h0_lin_m;
                lin.c_lin_m_per_n = old.c_lin_m_per_n;
                lin.mu = old.mu;
                lin.h_c_m = old.h_c_m;
                lin.damping_n_s_per_m = old.damping_n_s_per_m;
            }
            t.lin = Some(lin);
            t.fresh = false;
        }
        Ok(pairs)
    }

    /// One coupling pass's contact solutions at the pair forces of the step `out` (the pairs
    /// in parallel): each pair's film at its elastic force (deformation coordination, h0) and
    /// at its total force incl. the mesh damper's share (film and friction, as the surrogate
    /// evaluates them); the laws move to the new points. Returns the largest
    /// deformation-coordination residual (relative to the pair force).
    pub(super) fn solve_contacts(
        &mut self,
        pairs: &PairsInMesh,
        out: &StepOutput,
        t_new: f64,
    ) -> Result<f64, CheckError> {
        let delta = self.mesh.deflection_m(out.eps_d).abs();
        let forces: Vec<(u32, f64, f64)> = pairs
            .iter()
            .enumerate()
            .filter_map(|(j, p)| p.map(|p| (j, p)))
            .map(|(j, (tooth, s, cracked))| {
                let at = PairAt {
                    tooth,
                    s_m: s,
                    cracked,
                };
                let l = self.mesh.law.slot(at).expect("set by linearise_pairs");
                (tooth, l.force(delta).0, out.mesh.tooth_force_n[j].abs())
            })
            .collect();
        let (solver, damper, dt) = (&self.solver, self.damper, self.case.dt_s);
        let results: Vec<Result<(f64, bool), CheckError>> = self
            .teeth
            .par_iter_mut()
            .map(|t| {
                let (f, f_tot) = forces
                    .iter()
                    .find(|x| x.0 == t.tooth)
                    .map(|x| (x.1, x.2))
                    .unwrap_or((0.0, 0.0));
                solver.pass(t, f, f_tot, damper, dt, t_new)
            })
            .collect();
        let mut worst: f64 = 0.0;
        for r in results {
            let (res, solved) = r?;
            if solved {
                self.run.contact_solves += 1;
            }
            worst = worst.max(res);
        }
        Ok(worst)
    }

    /// One coupled step: passes of (dynamics with the current pair laws, contact solutions)
    /// until the pair forces and contacts agree to `force_tol`; then the film states become
    /// the previous time level and the step is recorded.
    pub(super) fn step(&mut self) -> Result<(), CheckError> {
        let t_new = self.state.t + self.case.dt_s;
        let mem = self.mesh.memory();
        let s0 = self.state;
        // under a profile: the torques and the contacts' speed of the new time level
        let op = self.drive.as_mut().map(|d| d.apply(&mut self.plant, t_new));
        if let Some(op) = &op {
            self.solver.speed_rpm = rpm_of(op);
        }
        let pairs = self.linearise_pairs(t_new)?;
        let nm = &self.case.nm;
        let mut passes = 0;
        let out = loop {
            passes += 1;
            self.mesh.restore(mem);
            self.state = s0;
            let teeth = &self.teeth;
            self.mesh.law.slots = pairs.map(|p| {
                p.and_then(|(tooth, _, _)| {
                    teeth.iter().find(|t| t.tooth == tooth).and_then(|t| t.lin)
                })
            });
            let out = nm.step(&self.plant, &mut self.mesh, &mut self.state)?;
            let worst = self.solve_contacts(&pairs, &out, t_new)?;
            if worst <= self.settings.force_tol {
                break out;
            }
            if passes >= self.settings.max_passes {
                return Err(CheckError::NotConverged {
                    time_s: t_new,
                    passes,
                    residual: worst,
                    tol: self.settings.force_tol,
                    forces: out.mesh.tooth_force_n,
                });
            }
        };
        self.run.passes += passes as u64;
        for t in self.teeth.iter_mut() {
            t.prev = t.pending.take().and_then(|sol| sol.state);
        }
        self.run.record.push(&self.state, &out);
        if let Some(op) = &op {
            self.run.record.push_operating(op);
        }
        self.run.record.newton_iterations += out.iterations as u64;
        Ok(())
    }
}

/// Pinion speed (rpm) of an operating state.
fn rpm_of(op: &Operating) -> f64 {
    op.omega_rad_s * 60.0 / std::f64::consts::TAU
}
