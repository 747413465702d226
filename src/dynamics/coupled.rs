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

use super::case::{map_law, CaseError, CaseSetup};
use super::laws::MapLaw;
use super::mesh::{ContactError, GearMesh, MeshMemory, PairAt, PairLaw, Surface};
use super::model::MeshLaw;
use super::newmark::{DynamicsError, Newmark, State, StepOutput};
use super::run::{advance, static_start, Record, RunSettings};
use crate::config::{Config, ContactModel};
use crate::contact::{lubricant, settings_for, solver_settings, GearContact};
use crate::ehl::{EhlError, EhlWorkspace, Lubricant, SolverSettings, TransientState};
use crate::maps::ContactMap;
use rayon::prelude::*;

/// How the coupled window treats the lubricant film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FilmModel {
    /// The paper's model: one backward-Euler step of eq. 14 (squeeze term from the previous
    /// time level) per pair and step.
    #[default]
    Transient,
    /// Diagnostics: a steady EHL solve per pair and step (no film history), with the
    /// quasi-static squeeze damper (`squeeze_damper`) or none. With the damper this is the
    /// quasi-static surrogate's model (`dynamics.film_dynamics = "quasi-static"`, which the
    /// surrogate window then uses) solved exactly, so its distance to the surrogate is the
    /// map's interpolation error alone, and its distance to the transient run is the error of
    /// the quasi-static squeeze model.
    QuasiSteady {
        /// Add the film's quasi-static squeeze damping, as the surrogate does.
        squeeze_damper: bool,
    },
}

/// Settings of a check run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckSettings {
    /// Mesh periods in the compared window.
    pub cycles: f64,
    /// Mesh periods of the window before the cracked tooth engages (the window starts this
    /// much before the end of the surrogate's start-up transient), so that the crack's
    /// engagement lies inside the window.
    pub lead_cycles: f64,
    /// Deformation-coordination tolerance (relative to the pair force), eq. 19's 1e-5.
    pub force_tol: f64,
    /// Maximum coupling passes per step before the step fails.
    pub max_passes: usize,
    /// Film model of the coupled window (lubricated check only).
    pub film: FilmModel,
}

impl Default for CheckSettings {
    fn default() -> Self {
        Self {
            cycles: 10.0,
            lead_cycles: 2.0,
            force_tol: 1e-5,
            max_passes: 40,
            film: FilmModel::Transient,
        }
    }
}

/// One run of the compared window.
#[derive(Debug, Clone)]
pub struct WindowRun {
    /// Recorded window (every step).
    pub record: Record,
    /// Wall time of the window's time loop (s).
    pub wall_s: f64,
    /// Contact solves (EHL or dry) over the window (0 for the surrogate).
    pub contact_solves: u64,
    /// Coupling passes over the window (1 per step for the surrogate).
    pub passes: u64,
    /// Transient film histories moved to a grid for a much lighter or heavier load (see
    /// `EhlWorkspace::adopt_state`); 0 for the surrogate.
    pub film_regrids: u64,
}

/// Result of a check.
#[derive(Debug, Clone)]
pub struct CheckOutcome {
    /// Surrogate window.
    pub surrogate: WindowRun,
    /// Fully coupled window.
    pub coupled: WindowRun,
    /// Time-integration settings (step).
    pub settings: RunSettings,
    /// Steps of the start-up transient before the window.
    pub warmup_steps: usize,
    /// Mean healthy mesh stiffness (N/m).
    pub k_mean_n_per_m: f64,
}

/// Errors of the check mode.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// Set-up or surrogate failure.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// Time integration failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// Only the map models have a coupled counterpart.
    #[error("check mode compares the map models tdc and ddc, not {0:?}")]
    Model(ContactModel),
    /// A contact solve failed inside the coupled loop.
    #[error("contact solve failed at t = {time_s:e} s, pair at s = {s_m:e} m, F = {force_n} N: {source}")]
    Contact {
        /// Time (s).
        time_s: f64,
        /// Mesh position (m).
        s_m: f64,
        /// Pair force (N).
        force_n: f64,
        /// Solver error (with its residuals).
        source: EhlError,
    },
    /// The coupling passes of a step did not converge.
    #[error("coupled step at t = {time_s:e} s not converged after {passes} passes: deformation-coordination residual {residual:e} of the pair force (tolerance {tol:e}), pair forces {forces:?} N")]
    NotConverged {
        /// Time (s).
        time_s: f64,
        /// Passes done.
        passes: usize,
        /// Largest relative residual of the last pass.
        residual: f64,
        /// Tolerance.
        tol: f64,
        /// Pair forces of the last pass (N).
        forces: [f64; 2],
    },
}

/// Linearised contact law of one pair in the current step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairLin {
    tooth: u32,
    s_m: f64,
    cracked: bool,
    /// 1 / k_li (m/N)
    flex_m_per_n: f64,
    /// onset force F_on (N), the ramp slope below it k_e(F_on) (N/m) and the gap closure
    /// g(F_on) = F_on / k_li + h0(F_on) (m)
    f_on_n: f64,
    k_on_n_per_m: f64,
    g_on_m: f64,
    /// the film allowance D (m): delta = g + D
    datum_m: f64,
    /// linearisation point: force (N), approach h0 (m), slope dh0/dF (m/N)
    f_lin_n: f64,
    h0_lin_m: f64,
    c_lin_m_per_n: f64,
    /// friction coefficient and central film (m) at the linearisation point
    mu: f64,
    h_c_m: f64,
    /// squeeze damping seen at the mesh deflection rate (N s/m; quasi-steady film only)
    damping_n_s_per_m: f64,
}

impl PairLin {
    /// Rigid-body approach h0(F) of the linear law (m).
    fn approach_m(&self, f_n: f64) -> f64 {
        self.h0_lin_m + self.c_lin_m_per_n * (f_n - self.f_lin_n)
    }

    /// Onset deflection (m): where the ramp below F_on reaches zero force.
    fn onset_m(&self) -> f64 {
        self.datum_m + self.g_on_m - self.f_on_n / self.k_on_n_per_m
    }

    /// F(delta) and dF/d delta: the linear law above F_on, the ramp below.
    fn force(&self, delta_m: f64) -> (f64, f64) {
        let g = delta_m - self.datum_m;
        let k_lin = 1.0 / (self.flex_m_per_n + self.c_lin_m_per_n);
        // g = F flex + h0(F) solved for F
        let f_lin = (g - self.approach_m(0.0)) * k_lin;
        if f_lin >= self.f_on_n {
            return (f_lin, k_lin);
        }
        let f_ramp = self.f_on_n + self.k_on_n_per_m * (g - self.g_on_m);
        if f_ramp <= 0.0 {
            (0.0, 0.0)
        } else if f_ramp < self.f_on_n {
            (f_ramp, self.k_on_n_per_m)
        } else {
            // between the ramp's end and the linear law's start: held at F_on
            (self.f_on_n, 0.0)
        }
    }
}

/// Pair law of the coupled window: the per-step linear laws set by the driver.
#[derive(Debug, Clone)]
struct CoupledLaw {
    slots: [Option<PairLin>; 2],
    lubricated: bool,
    coulomb_mu: f64,
    /// the surrogate's film allowance D (m)
    datum_m: f64,
}

impl CoupledLaw {
    /// The law of pinion tooth `pair.tooth` (pairs found by identity).
    fn slot(&self, pair: PairAt) -> Result<&PairLin, ContactError> {
        self.slots
            .iter()
            .flatten()
            .find(|l| l.tooth == pair.tooth)
            .ok_or(ContactError::NoLaw {
                tooth: pair.tooth,
                s_m: pair.s_m,
            })
    }
}

impl PairLaw for CoupledLaw {
    fn force(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64), ContactError> {
        Ok(self.slot(pair)?.force(delta_m))
    }
    fn gap_datum_m(&self) -> f64 {
        self.datum_m
    }
    fn onset_m(&self, pair: PairAt) -> (f64, f64) {
        // before the driver sets the step's laws (its first `prepare`): no onset yet
        self.slot(pair)
            .map(|l| (l.onset_m(), l.onset_m()))
            .unwrap_or((0.0, 0.0))
    }
    fn surface(&self, pair: PairAt, _force_n: f64) -> Result<Surface, ContactError> {
        if self.lubricated {
            let l = self.slot(pair)?;
            Ok(Surface {
                mu: l.mu,
                h_c_m: l.h_c_m,
            })
        } else {
            Ok(Surface::dry(self.coulomb_mu))
        }
    }
    // the transient film carries its squeeze term itself; the quasi-steady diagnostic adds
    // the surrogate's damper, (k_e / k_c)^2-reduced like there
    fn damping(&self, pair: PairAt, _force_n: f64) -> Result<f64, ContactError> {
        // the driver's first `prepare` of a step (to learn the pairs) comes before their laws
        // are set: zero there; the step's own `prepare` sees the laws
        Ok(self.slot(pair).map(|l| l.damping_n_s_per_m).unwrap_or(0.0))
    }
}

/// Contact solution of one pair at one force.
#[derive(Debug, Clone)]
struct Solved {
    h0_m: f64,
    mu: f64,
    h_c_m: f64,
    /// steady solutions only (NaN otherwise): compliance (m/N), squeeze damping (N s/m)
    compliance_m_per_n: f64,
    squeeze_n_s_per_m: f64,
    state: Option<TransientState>,
}

/// The contact problem of one pinion tooth while it is in mesh.
struct ToothContact {
    tooth: u32,
    ws: Option<EhlWorkspace>,
    /// workspace of the solve at the total tooth force (film and friction)
    probe_ws: Option<EhlWorkspace>,
    /// committed previous time level (lubricated), None before the first solve
    prev: Option<TransientState>,
    datum_ws: Option<EhlWorkspace>,
    datum_state: Option<TransientState>,
    /// linear law of the current step and whether its point was solved in this step
    lin: Option<PairLin>,
    fresh: bool,
    /// solution of the latest pass, committed when the step converges
    pending: Option<Solved>,
}

/// Everything the coupled driver needs to solve contacts.
struct ContactSolver {
    contact: GearContact,
    lub: Lubricant,
    base: SolverSettings,
    speed_rpm: f64,
    lubricated: bool,
    film: FilmModel,
    /// film histories moved to a grid for the new load (see `ContactSolver::at_force`)
    regrids: std::sync::atomic::AtomicU64,
}

impl ContactSolver {
    fn workspace_for(&self, ws: &mut Option<EhlWorkspace>, want: &SolverSettings) {
        if ws.as_ref().map(|w| w.settings() != want).unwrap_or(true) {
            *ws = Some(EhlWorkspace::new(want).expect("validated config gives valid settings"));
        }
    }

    /// Steady (or dry) solution at (F, s): h0 (m), compliance (m/N), h_c (m), mu, state.
    fn steady(
        &self,
        ws: &mut Option<EhlWorkspace>,
        warm: Option<&TransientState>,
        force_n: f64,
        s_m: f64,
    ) -> Result<(f64, f64, Solved), EhlError> {
        let c = self.contact.input(force_n, s_m, self.speed_rpm);
        let want = settings_for(&self.base, &c, &self.lub);
        let same = ws.as_ref().is_some_and(|w| w.settings() == &want);
        self.workspace_for(ws, &want);
        let w = ws.as_mut().expect("just made");
        if self.lubricated {
            let sol = match warm {
                Some(st) if same && st.nodes() == want.nodes => {
                    w.solve_steady_from(&c, &self.lub, st)?
                }
                _ => w.solve_steady(&c, &self.lub)?,
            };
            Ok((
                sol.h0_m,
                sol.compliance_m_per_n,
                Solved {
                    h0_m: sol.h0_m,
                    mu: (sol.friction_force_n / force_n).abs(),
                    h_c_m: sol.h_c_m,
                    compliance_m_per_n: sol.compliance_m_per_n,
                    squeeze_n_s_per_m: sol.squeeze_damping_n_s_per_m,
                    state: Some(sol.transient_state()),
                },
            ))
        } else {
            let d = w.solve_dry(&c)?;
            Ok((
                d.h0_m,
                d.compliance_m_per_n,
                Solved {
                    h0_m: d.h0_m,
                    mu: 0.0,
                    h_c_m: 0.0,
                    compliance_m_per_n: d.compliance_m_per_n,
                    squeeze_n_s_per_m: 0.0,
                    state: None,
                },
            ))
        }
    }

    /// The contact at the new force: one backward-Euler step of eq. 14 from the committed
    /// level, or steady when the pair has no history (or the contact is dry).
    fn at_force(
        &self,
        t: &mut ToothContact,
        force_n: f64,
        s_m: f64,
        dt_s: f64,
    ) -> Result<Solved, EhlError> {
        if let FilmModel::QuasiSteady { .. } = self.film {
            // warm started from the pair's latest solution when the grid is the same
            let warm = t
                .pending
                .as_ref()
                .and_then(|p| p.state.clone())
                .or_else(|| t.prev.clone());
            return Ok(self.steady(&mut t.ws, warm.as_ref(), force_n, s_m)?.2);
        }
        let c = self.contact.input(force_n, s_m, self.speed_rpm);
        if let (Some(ws), true) = (&t.ws, t.prev.is_some()) {
            // The transient grid keeps its extent in units of the Hertz half-width, while a
            // lighter load needs a longer inlet (in those units) for a flooded film
            // (`SolverSettings::suggested_domain`): a heavy-load grid starves the light-load
            // film (30 % thinner at 2 % of the nominal load), and a light-load grid under a
            // heavy load resolves the Hertz zone with a handful of nodes. When the needed
            // inlet differs from the grid's by 25 % (or is under 0.6 of it), the film
            // history moves to a grid for the new load (`EhlWorkspace::adopt_state`; counted).
            let want = settings_for(&self.base, &c, &self.lub);
            let have = ws.settings().x_in_over_b;
            if want.x_in_over_b < 1.25 * have || want.x_in_over_b > 0.6 * have {
                let mut nws =
                    EhlWorkspace::new(&want).expect("validated config gives valid settings");
                let prev = t.prev.as_ref().expect("checked above");
                t.prev = Some(nws.adopt_state(prev, &c, &self.lub)?);
                t.ws = Some(nws);
                self.regrids
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
        }
        match (&t.prev, self.lubricated) {
            (Some(prev), true) => {
                let ws = t.ws.as_mut().expect("a pair with history has a workspace");
                let (sol, state) = ws.solve_transient(&c, &self.lub, prev, dt_s)?;
                Ok(Solved {
                    h0_m: sol.h0_m,
                    mu: (sol.friction_force_n / force_n).abs(),
                    h_c_m: sol.h_c_m,
                    compliance_m_per_n: f64::NAN,
                    squeeze_n_s_per_m: f64::NAN,
                    state: Some(state),
                })
            }
            _ => Ok(self.steady(&mut t.ws, None, force_n, s_m)?.2),
        }
    }
}

impl ToothContact {
    /// A pair entering the mesh: no workspace, no history, no law yet.
    fn new(tooth: u32) -> Self {
        Self {
            tooth,
            ws: None,
            probe_ws: None,
            prev: None,
            datum_ws: None,
            datum_state: None,
            lin: None,
            fresh: false,
            pending: None,
        }
    }
}

/// The window both runs share: case, step, lengths, the surrogate's law.
struct CheckCase {
    cs: CaseSetup,
    nm: Newmark,
    /// time step (s)
    dt_s: f64,
    lubricated: bool,
    /// start-up steps before the window, and the window's steps
    warmup: usize,
    window: usize,
    law: MapLaw,
}

impl CheckCase {
    fn new(cfg: &Config, map: &ContactMap, settings: &CheckSettings) -> Result<Self, CheckError> {
        let lubricated = match cfg.simulation.model {
            ContactModel::Tdc => true,
            ContactModel::Ddc => false,
            m => return Err(CheckError::Model(m)),
        };
        let cs = CaseSetup::new(cfg)?;
        let run = cs.settings;
        let spm = run.steps_per_mesh as f64;
        let warmup = (run.transient_steps() as f64 - settings.lead_cycles * spm)
            .max(0.0)
            .round() as usize;
        let window = (settings.cycles * spm).round().max(1.0) as usize;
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
        let nm = Newmark::new(&cs.plant, run.dt_s());
        Ok(Self {
            cs,
            nm,
            dt_s: run.dt_s(),
            lubricated,
            warmup,
            window,
            law,
        })
    }

    /// The surrogate: start-up transient (discarded), then the window. Returns the window run
    /// and the state and mesh memory at its start, where the coupled run starts too.
    fn surrogate(&self, cfg: &Config) -> Result<(WindowRun, State, MeshMemory), CheckError> {
        let (plant, nm) = (&self.cs.plant, &self.nm);
        let mut mesh = self.cs.mesh(cfg, self.law.clone());
        let mut state = static_start(plant, self.cs.k_mean_n_per_m, cfg.gear.backlash_m);
        nm.initial_acceleration(plant, &mut mesh, &mut state)?;
        advance(nm, plant, &mut mesh, &mut state, self.warmup, None, |_| {})?;
        let (start, memory) = (state, mesh.memory());
        let mut run = WindowRun {
            record: Record::default(),
            wall_s: 0.0,
            contact_solves: 0,
            passes: self.window as u64,
            film_regrids: 0,
        };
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
        Ok((run, start, memory))
    }
}

/// The fully coupled window: every step solves each pair's contact (EHL or dry) at its force
/// and iterates load sharing and dynamics to eq. 19's tolerance.
struct CoupledWindow<'a> {
    case: &'a CheckCase,
    settings: &'a CheckSettings,
    solver: ContactSolver,
    mesh: GearMesh<CoupledLaw>,
    state: State,
    teeth: Vec<ToothContact>,
    /// the onset force (N) and the map's largest load (N), whose compliance seeds new pairs
    f_on_n: f64,
    f_max_n: f64,
    /// whether the pairs carry the quasi-static squeeze damper
    damper: bool,
    run: WindowRun,
}

impl<'a> CoupledWindow<'a> {
    fn new(
        cfg: &Config,
        case: &'a CheckCase,
        settings: &'a CheckSettings,
        start: State,
        memory: MeshMemory,
    ) -> Self {
        let lubricated = case.lubricated;
        let solver = ContactSolver {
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
        let mut mesh = case.cs.mesh(
            cfg,
            CoupledLaw {
                slots: [None, None],
                lubricated,
                coulomb_mu: cfg.dynamics.dry_friction_coefficient,
                datum_m: case.law.gap_datum_m(),
            },
        );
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
        }
    }

    /// The pairs in mesh at `t_new` with their laws for the step: each pair's onset from an
    /// exact steady solve at F_on, its linearisation carried over from the previous step (a
    /// new pair: at F_on with the map's stiffest slope). Pairs leaving the mesh lose their
    /// film history.
    fn linearise_pairs(&mut self, t_new: f64) -> Result<PairsInMesh, CheckError> {
        self.mesh
            .prepare(t_new)
            .map_err(|source| DynamicsError::Contact {
                time_s: t_new,
                source,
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
    fn solve_contacts(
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
    fn step(&mut self) -> Result<(), CheckError> {
        let t_new = self.state.t + self.case.dt_s;
        let mem = self.mesh.memory();
        let s0 = self.state;
        let pairs = self.linearise_pairs(t_new)?;
        let (plant, nm) = (&self.case.cs.plant, &self.case.nm);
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
            let out = nm.step(plant, &mut self.mesh, &mut self.state)?;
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
        self.run.record.newton_iterations += out.iterations as u64;
        Ok(())
    }
}

/// (pinion tooth, mesh position (m), cracked) of the pairs in the mesh's two slots.
type PairsInMesh = [Option<(u32, f64, bool)>; 2];

impl ContactSolver {
    /// One pair's part of a coupling pass at elastic force `f` and total force `f_tot` (N):
    /// (residual, whether a contact was solved). On the onset ramp the law is exact and no
    /// film is solved.
    fn pass(
        &self,
        t: &mut ToothContact,
        f: f64,
        f_tot: f64,
        damper: bool,
        dt: f64,
        t_new: f64,
    ) -> Result<(f64, bool), CheckError> {
        let lin = t.lin.expect("set for every pair in mesh");
        if f < lin.f_on_n {
            t.pending = None;
            return Ok((0.0, false));
        }
        let failed = |force_n: f64| {
            move |e| CheckError::Contact {
                time_s: t_new,
                s_m: lin.s_m,
                force_n,
                source: e,
            }
        };
        let sol = self.at_force(t, f, lin.s_m, dt).map_err(failed(f))?;
        // deformation-coordination residual as a force
        let res = (sol.h0_m - lin.approach_m(f)).abs()
            / (lin.flex_m_per_n + lin.c_lin_m_per_n)
            / f.max(lin.f_on_n);
        let mut next = lin;
        if t.fresh && (f - lin.f_lin_n).abs() > 1e-9 * f {
            let c = (sol.h0_m - lin.h0_lin_m) / (f - lin.f_lin_n);
            // the passes contract while |c - c_lin| < 1/k_li + c_lin and converge fastest at
            // the exact slope; the light-load film is far softer than the tooth (c up to
            // ~3/k_li at 2 % of the nominal load), so only non-physical secants are refused
            if c.is_finite() && c > 0.0 && c < 1e3 * lin.flex_m_per_n {
                next.c_lin_m_per_n = c;
            }
        }
        next.f_lin_n = f;
        next.h0_lin_m = sol.h0_m;
        (next.mu, next.h_c_m) = (sol.mu, sol.h_c_m);
        if (f_tot - f).abs() > 1e-3 * f && f_tot >= lin.f_on_n {
            // the same film at the total force, from the same previous level (own workspace,
            // on the grid of the pair's history)
            if let Some(w) = &t.ws {
                let want = *w.settings();
                self.workspace_for(&mut t.probe_ws, &want);
            }
            let mut probe = ToothContact::new(t.tooth);
            probe.ws = t.probe_ws.take();
            probe.prev = t.prev.clone();
            let at_tot = self.at_force(&mut probe, f_tot, lin.s_m, dt);
            t.probe_ws = probe.ws;
            let at_tot = at_tot.map_err(failed(f_tot))?;
            (next.mu, next.h_c_m) = (at_tot.mu, at_tot.h_c_m);
        }
        if damper {
            let ratio = sol.compliance_m_per_n / (lin.flex_m_per_n + sol.compliance_m_per_n);
            next.damping_n_s_per_m = sol.squeeze_n_s_per_m * ratio * ratio;
        }
        t.lin = Some(next);
        t.fresh = true;
        t.pending = Some(sol);
        Ok((res, true))
    }
}

/// Run the check of `cfg` (model tdc or ddc, crack, speed from the config) over `map`: the
/// surrogate window ([`CheckCase::surrogate`]) and the same window fully coupled from the
/// same state ([`CoupledWindow`]). `progress(done, total)` is called after every coupled
/// step.
pub fn check(
    cfg: &Config,
    map: &ContactMap,
    cs_settings: &CheckSettings,
    mut progress: impl FnMut(u64, u64),
) -> Result<CheckOutcome, CheckError> {
    let case = CheckCase::new(cfg, map, cs_settings)?;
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

/// How far the surrogate window is from the coupled one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CheckDiff {
    /// |RMS_s - RMS_c| / RMS_c of the DTE (eq. 3, about its mean).
    pub dte_rms_rel: f64,
    /// |K_s - K_c| / K_c of the DTE (eq. 4).
    pub dte_kurtosis_rel: f64,
    /// Relative difference of the DTE peak-to-peak.
    pub dte_peak_to_peak_rel: f64,
    /// Largest pointwise |DTE_s - DTE_c| over the coupled peak-to-peak.
    pub dte_max_abs_over_p2p: f64,
    /// |mean_s - mean_c| of the DTE over the coupled peak-to-peak.
    pub dte_mean_over_p2p: f64,
    /// Largest pointwise relative difference of the central film of the pairs in contact.
    pub h_c_max_rel: f64,
    /// Largest pointwise |mu_s - mu_c| over the window's largest coupled |mu| (mu passes
    /// through zero at the pitch point, where a pointwise ratio means nothing).
    pub mu_max_rel: f64,
    /// Largest pointwise |F_s - F_c| of the tooth forces over the largest coupled one.
    pub tooth_force_max_rel: f64,
}

impl CheckDiff {
    /// Compare two records of the same window (same steps).
    pub fn of(sur: &Record, cou: &Record) -> Self {
        use crate::analysis::indicators::Indicators;
        let (is, ic) = (Indicators::of(&sur.dte), Indicators::of(&cou.dte));
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let n = sur.dte.len().min(cou.dte.len());
        let mut dte_max: f64 = 0.0;
        let (mut hc, mut dmu, mut mu_c, mut df, mut f_c): (f64, f64, f64, f64, f64) =
            (0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            dte_max = dte_max.max((sur.dte[i] - cou.dte[i]).abs());
            for j in 0..2 {
                let (hs, hcc) = (sur.h_c[i][j], cou.h_c[i][j]);
                if hs > 0.0 && hcc > 0.0 {
                    hc = hc.max(rel(hs, hcc));
                }
                dmu = dmu.max((sur.mu[i][j] - cou.mu[i][j]).abs());
                mu_c = mu_c.max(cou.mu[i][j].abs());
                df = df.max((sur.tooth_force[i][j] - cou.tooth_force[i][j]).abs());
                f_c = f_c.max(cou.tooth_force[i][j].abs());
            }
        }
        Self {
            dte_rms_rel: rel(is.rms, ic.rms),
            dte_kurtosis_rel: rel(is.kurtosis, ic.kurtosis),
            dte_peak_to_peak_rel: rel(is.peak_to_peak, ic.peak_to_peak),
            dte_max_abs_over_p2p: dte_max / ic.peak_to_peak,
            dte_mean_over_p2p: (is.mean - ic.mean).abs() / ic.peak_to_peak,
            h_c_max_rel: hc,
            mu_max_rel: if mu_c > 0.0 { dmu / mu_c } else { 0.0 },
            tooth_force_max_rel: if f_c > 0.0 { df / f_c } else { 0.0 },
        }
    }
}
