//! The contact problems of the coupled window: one transient EHL (or dry) problem per pinion
//! tooth in mesh, its workspaces and film history, and one pair's part of a coupling pass.

use super::law::PairLin;
use super::settings::{CheckError, FilmModel};
use crate::contact::{settings_for, GearContact};
use crate::ehl::{EhlError, EhlWorkspace, Lubricant, SolverSettings, TransientState};

/// Contact solution of one pair at one force.
#[derive(Debug, Clone)]
pub(super) struct Solved {
    pub(super) h0_m: f64,
    pub(super) mu: f64,
    pub(super) h_c_m: f64,
    /// steady solutions only (NaN otherwise): compliance (m/N), squeeze damping (N s/m)
    pub(super) compliance_m_per_n: f64,
    pub(super) squeeze_n_s_per_m: f64,
    pub(super) state: Option<TransientState>,
}

/// The contact problem of one pinion tooth while it is in mesh.
pub(super) struct ToothContact {
    pub(super) tooth: u32,
    pub(super) ws: Option<EhlWorkspace>,
    /// workspace of the solve at the total tooth force (film and friction)
    pub(super) probe_ws: Option<EhlWorkspace>,
    /// committed previous time level (lubricated), None before the first solve
    pub(super) prev: Option<TransientState>,
    pub(super) datum_ws: Option<EhlWorkspace>,
    pub(super) datum_state: Option<TransientState>,
    /// linear law of the current step and whether its point was solved in this step
    pub(super) lin: Option<PairLin>,
    pub(super) fresh: bool,
    /// solution of the latest pass, committed when the step converges
    pub(super) pending: Option<Solved>,
}

/// Everything the coupled driver needs to solve contacts.
pub(super) struct ContactSolver {
    pub(super) contact: GearContact,
    pub(super) lub: Lubricant,
    pub(super) base: SolverSettings,
    pub(super) speed_rpm: f64,
    pub(super) lubricated: bool,
    pub(super) film: FilmModel,
    /// film histories moved to a grid for the new load (see `ContactSolver::at_force`)
    pub(super) regrids: std::sync::atomic::AtomicU64,
}

impl ContactSolver {
    pub(super) fn workspace_for(&self, ws: &mut Option<EhlWorkspace>, want: &SolverSettings) {
        if ws.as_ref().map(|w| w.settings() != want).unwrap_or(true) {
            *ws = Some(EhlWorkspace::new(want).expect("validated config gives valid settings"));
        }
    }

    /// Steady (or dry) solution at (F, s): h0 (m), compliance (m/N), h_c (m), mu, state.
    pub(super) fn steady(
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
    pub(super) fn at_force(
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
    pub(super) fn new(tooth: u32) -> Self {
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

/// (pinion tooth, mesh position (m), cracked) of the pairs in the mesh's two slots.
pub(super) type PairsInMesh = [Option<(u32, f64, bool)>; 2];

impl ContactSolver {
    /// One pair's part of a coupling pass at elastic force `f` and total force `f_tot` (N):
    /// (residual, whether a contact was solved). On the onset ramp the law is exact and no
    /// film is solved.
    pub(super) fn pass(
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
