//! Newmark average-acceleration integration (gamma = 1/2, beta = 1/4) of the 6-DOF
//! lateral-torsional model, eqs. 1a-1f, with the nonlinear mesh force solved by Newton's
//! method at every step.
//!
//! The linear part of the model (inertia, bearings, torsional and bearing damping) is
//! diagonal in the coordinates q = [theta_p, theta_g, z_p, z_g, x_p, x_g]; the mesh enters
//! only through the scalar deflection eps_d = a . q (eq. 2) and the tooth forces that
//! depend on it. Eliminating q from the Newmark step equation therefore leaves ONE scalar
//! equation in eps_d per step, solved by Newton with the exact derivative: the whole step is
//! a few dozen flops plus the contact evaluations, and nothing is allocated. Starting from
//! the Newmark predictor with the last acceleration, the first Newton update is usually so
//! small that its linearisation error (estimated from the pair laws' curvature) is far below
//! the tolerance: the step then ends without evaluating the mesh again (one evaluation per
//! step instead of two; see [`Newmark::linear_acceptance`]).

use super::model::{MeshEvaluation, MeshLaw, Plant, NDOF};
use thiserror::Error;

/// Errors of the time integration.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynamicsError {
    /// Newton on the step equation did not converge.
    #[error(
        "Newton did not converge at t = {time_s:e} s after {iterations} iterations: \
         residual {residual_m:e} m (tolerance {tolerance_m:e} m), eps_d = {eps_m:e} m"
    )]
    NotConverged {
        /// Time of the failed step (s).
        time_s: f64,
        /// Iterations made.
        iterations: usize,
        /// Last residual of the scalar step equation (m).
        residual_m: f64,
        /// Its tolerance (m).
        tolerance_m: f64,
        /// Last iterate of the dynamic transmission error (m).
        eps_m: f64,
    },
    /// A state became NaN or infinite.
    #[error("non-finite state at t = {time_s:e} s")]
    NonFinite {
        /// Time (s).
        time_s: f64,
    },
    /// The contact law failed (outside its map, solver failure, ...).
    #[error("contact evaluation failed at t = {time_s:e} s: {cause}")]
    Contact {
        /// Time (s).
        time_s: f64,
        /// What the contact law said.
        cause: super::model::ContactError,
    },
}

/// Newmark parameters (average acceleration: unconditionally stable, no numerical damping).
pub const GAMMA: f64 = 0.5;
/// Newmark beta.
pub const BETA: f64 = 0.25;

/// State of the integrator: displacement, velocity and acceleration of the 6 DOFs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time (s).
    pub t: f64,
    /// q = [theta_p, theta_g (rad, relative to the nominal rotation), z_p, z_g, x_p, x_g (m)].
    pub q: [f64; NDOF],
    /// dq/dt.
    pub v: [f64; NDOF],
    /// d2q/dt2.
    pub a: [f64; NDOF],
}

/// What one step produced at the new time level (for output).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput {
    /// Dynamic transmission error eps_d (m).
    pub eps_d: f64,
    /// Mesh evaluation at the converged eps_d (forces, friction, film).
    pub mesh: MeshEvaluation,
    /// The mesh's generalized force on the 6 DOFs that the step applied (N m, N): normal
    /// force and friction (eqs. 1a-1f), as used to recover the new state.
    pub generalized_force: [f64; NDOF],
    /// Newton iterations used.
    pub iterations: usize,
}

/// Fixed-step Newmark integrator for a [`Plant`].
#[derive(Debug, Clone)]
pub struct Newmark {
    /// Time step (s).
    pub dt: f64,
    /// Inverse of the diagonal effective stiffness K + M/(beta dt^2) + gamma C/(beta dt).
    d_inv: [f64; NDOF],
    /// a_i d_inv_i (the plant's mesh direction a scaled by D^-1).
    a_d: [f64; NDOF],
    /// a . D^-1 a.
    a_da: f64,
    /// Newton tolerance on eps_d (m).
    pub tol_m: f64,
    /// Newton iteration cap.
    pub max_iter: usize,
    /// End Newton with a linearised last update ([`MeshLaw::advance_linear`]) when its
    /// estimated error is below `tol_m / 8`: usually one mesh evaluation per step instead of
    /// two. `false` evaluates at every iterate (the reference the tests compare with).
    pub linear_acceptance: bool,
    /// End a sub-step where the pairs in contact change or a pair crosses the pitch point
    /// ([`Newmark::step_located`]); off, every step is one plain step (the check mode
    /// compares its two windows so, as its coupled window steps plainly).
    pub locate_contact_changes: bool,
}

/// Safety factor of the linear acceptance on its Taylor-remainder estimate.
const LINEAR_SAFETY: f64 = 8.0;

/// Move `state` to `t_s` on its own acceleration (q += h v + h^2 a / 2, v += h a): across
/// the 2e-9 of a step that a split step leaves out around a jump, and the parts of at most
/// 1e-6 of a step before and after it.
fn drift(state: &mut State, t_s: f64) {
    let h = t_s - state.t;
    for i in 0..NDOF {
        state.q[i] += h * state.v[i] + 0.5 * h * h * state.a[i];
        state.v[i] += h * state.a[i];
    }
    state.t = t_s;
}

#[inline]
fn dot(a: &[f64; NDOF], b: &[f64; NDOF]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Newmark {
    /// Integrator for `plant` with step `dt` (s).
    pub fn new(plant: &Plant, dt: f64) -> Self {
        let mut d_inv = [0.0; NDOF];
        for (i, d) in d_inv.iter_mut().enumerate() {
            *d = 1.0
                / (plant.k[i] + plant.m[i] / (BETA * dt * dt) + GAMMA * plant.c[i] / (BETA * dt));
        }
        let mut a_d = [0.0; NDOF];
        let mut g_a = [0.0; NDOF];
        for i in 0..NDOF {
            a_d[i] = plant.a[i] * d_inv[i];
            g_a[i] = d_inv[i] * plant.a[i];
        }
        Self {
            dt,
            d_inv,
            a_d,
            a_da: dot(&plant.a, &g_a),
            tol_m: 1e-13,
            max_iter: 100,
            linear_acceptance: true,
            locate_contact_changes: true,
        }
    }

    /// Consistent initial acceleration at `state` (q, v given) from the equations of motion.
    pub fn initial_acceleration<L: MeshLaw>(
        &self,
        plant: &Plant,
        law: &mut L,
        state: &mut State,
    ) -> Result<MeshEvaluation, DynamicsError> {
        Ok(self.accelerate(plant, law, state)?.mesh)
    }

    /// [`Newmark::initial_acceleration`] with what it evaluated, as a step's output at
    /// `state.t` (no Newton iterations: `iterations` 0).
    fn accelerate<L: MeshLaw>(
        &self,
        plant: &Plant,
        law: &mut L,
        state: &mut State,
    ) -> Result<StepOutput, DynamicsError> {
        let eps = dot(&plant.a, &state.q);
        let eps_dot = dot(&plant.a, &state.v);
        law.prepare(state.t)
            .map_err(|cause| DynamicsError::Contact {
                time_s: state.t,
                cause,
            })?;
        let ev = law
            .evaluate(eps, eps_dot)
            .map_err(|cause| DynamicsError::Contact {
                time_s: state.t,
                cause,
            })?;
        let b = plant.friction_directions(law);
        let f = plant.generalized_force(&ev, &b);
        for i in 0..NDOF {
            state.a[i] =
                (plant.f_ext[i] + f[i] - plant.c[i] * state.v[i] - plant.k[i] * state.q[i])
                    / plant.m[i];
        }
        Ok(StepOutput {
            eps_d: eps,
            mesh: ev,
            generalized_force: f,
            iterations: 0,
        })
    }

    /// This integrator with step `dt` (s) instead: the same plant, tolerances and
    /// acceptance.
    fn with_step(&self, plant: &Plant, dt: f64) -> Self {
        Self {
            tol_m: self.tol_m,
            max_iter: self.max_iter,
            linear_acceptance: self.linear_acceptance,
            locate_contact_changes: self.locate_contact_changes,
            ..Self::new(plant, dt)
        }
    }

    /// [`Newmark::step`] with the step split where the set of pairs in contact changes or a
    /// pair's friction reverses ([`MeshLaw::contact_change_s`]), when
    /// `locate_contact_changes` is set. A pair entering or leaving makes the mesh force jump
    /// at a time of the clock; a step across it averages the accelerations on both sides as
    /// if the jump were at the step's middle, an impulse error of (jump) x (offset) that
    /// recurs at the same phase in every mesh cycle: first order in the step (the paper
    /// case's DTE p2p 1.6 % high at 128 steps per mesh, README "Time step"). Split there,
    /// each part is a plain Newmark step on the pairs before the jump, and the acceleration
    /// after it comes from the equations of motion with the new pairs (q and v are
    /// continuous), so the run stays second order. A part shorter than 1e-6 of the step is
    /// crossed on the state's own acceleration ([`drift`]) instead. That holds for a jump at
    /// the step's very end too: at constant speed from theta0 = 0 the entries fall on the
    /// step grid, up to the round-off of the summed time (1e-6 of a step after 1e5 steps),
    /// and must still be stepped on the old pairs up to the jump, not taken into a step that
    /// evaluates the new pairs at its end (which is the plain step's middle-of-step error
    /// again, on whichever side the round-off fell). `set_time(plant, t)` is called before
    /// every part with the time the part ends at (a profile's drive sets its torques there).
    /// The state after the step is at t + dt, as without a split.
    pub fn step_located<L: MeshLaw>(
        &self,
        plant: &mut Plant,
        law: &mut L,
        state: &mut State,
        set_time: &mut dyn FnMut(&mut Plant, f64),
    ) -> Result<StepOutput, DynamicsError> {
        let t_end = state.t + self.dt;
        // parts shorter than this are drifted, not stepped
        let near = 1e-6 * self.dt;
        // mesh evaluations and Newton iterations of the parts before the last one
        let mut extra = 0;
        // the state after the latest jump (None: no jump in this step)
        let mut restart = None;
        while let Some(t_e) = self
            .locate_contact_changes
            .then(|| law.contact_change_s(state.t, t_end))
            .flatten()
        {
            // up to just before the jump (the old pairs), then restart just after it
            let (before, after) = (t_e - 1e-9 * self.dt, (t_e + 1e-9 * self.dt).min(t_end));
            if before > state.t + near {
                set_time(plant, before);
                let out = self
                    .with_step(plant, before - state.t)
                    .step(plant, law, state)?;
                extra += out.iterations;
            }
            drift(state, after);
            set_time(plant, after);
            restart = Some(self.accelerate(plant, law, state)?);
            extra += 1;
            if after >= t_end {
                break;
            }
        }
        set_time(plant, t_end);
        let Some(mut out) = restart else {
            return self.step(plant, law, state);
        };
        if t_end - state.t > near {
            out = self
                .with_step(plant, t_end - state.t)
                .step(plant, law, state)?;
        } else if state.t < t_end {
            // the jump within `near` of the end: the rest drifted, the end's state (and mesh)
            // from the equations of motion with the new pairs
            drift(state, t_end);
            out = self.accelerate(plant, law, state)?;
            extra += 1;
        }
        state.t = t_end;
        out.iterations += extra;
        Ok(out)
    }

    /// Advance `state` by one step. The mesh law is prepared for the new time first.
    ///
    /// Step equation (Newmark) for the increment dq = q - q_hat over the predictor:
    /// D dq = r - a Phi(eps) + sum_j b_j F_f,j(eps), where D = K + M/(beta dt^2) +
    /// gamma C/(beta dt) (diagonal), r = f_ext - K q_hat - C v_hat, Phi is the mesh normal
    /// force and F_f,j the friction forces (functions of eps only, given the predictor).
    /// With g = D^{-1} x: eps = a.q_hat + a.g(r) - (a.D^-1 a) Phi(eps) +
    /// sum_j (a.D^-1 b_j) F_f,j(eps), a scalar equation solved by Newton. Solving for the
    /// increment, not q itself, keeps q's round-off (1e-16 |q|, and the rotations drift
    /// without bound with their rigid-body mode) out of a = dq / (beta dt^2): solved for q,
    /// a part 1e-6 of a step long (`step_located` before a jump near the step's end) came
    /// back with that round-off times 1e12 in its acceleration, which kicked the paper case
    /// at 576 steps per mesh by 2 um onto the back flanks (README "Time step").
    pub fn step<L: MeshLaw>(
        &self,
        plant: &Plant,
        law: &mut L,
        state: &mut State,
    ) -> Result<StepOutput, DynamicsError> {
        let dt = self.dt;
        let t_new = state.t + dt;
        let c0 = 1.0 / (BETA * dt * dt);
        let c1 = GAMMA / (BETA * dt);
        // Predictors: q_hat, v_hat such that, with the increment dq = q - q_hat,
        // a_{n+1} = c0 dq and v_{n+1} = v_hat + c1 dq.
        let mut q_hat = [0.0; NDOF];
        let mut v_hat = [0.0; NDOF];
        let mut r = [0.0; NDOF];
        for i in 0..NDOF {
            q_hat[i] = state.q[i] + dt * state.v[i] + dt * dt * (0.5 - BETA) * state.a[i];
            v_hat[i] = state.v[i] + dt * (1.0 - GAMMA) * state.a[i];
            // D dq = f_ext - K q_hat - C v_hat + (nonlinear terms)
            r[i] = plant.f_ext[i] - plant.k[i] * q_hat[i] - plant.c[i] * v_hat[i];
        }
        law.prepare(t_new).map_err(|cause| DynamicsError::Contact {
            time_s: t_new,
            cause,
        })?;
        let a = &plant.a;
        let eps_hat = dot(a, &q_hat);
        // eps_free = a . q_hat + a . D^-1 r (a . D^-1 a is a constant of the plant)
        let mut eps_free = eps_hat;
        for i in 0..NDOF {
            eps_free += a[i] * (self.d_inv[i] * r[i]);
        }
        let a_da = self.a_da;
        // a . D^-1 b_j with the friction directions b_j = [-rho_p, rho_g, 0, 0, 1, -1]
        let arms = law.arms();
        let a_db = |(rp, rg): (f64, f64)| {
            if rp == 0.0 && rg == 0.0 {
                0.0
            } else {
                self.a_d[0] * -rp + self.a_d[1] * rg + self.a_d[4] - self.a_d[5]
            }
        };
        let (a_db1, a_db2) = (a_db(arms[0]), a_db(arms[1]));
        let epsdot_hat = dot(a, &v_hat);
        // Newton on R(eps) = eps - eps_free + a_da Phi - a_db1 Ff1 - a_db2 Ff2 = 0, safeguarded
        // by bisection: R is piecewise smooth (the backlash kinks of eq. 2, pairs entering),
        // where plain Newton can cycle; a bracket [lo, hi] with R(lo) < 0 < R(hi) is kept.
        // first iterate: the Newmark predictor with a_{n+1} = a_n, O(dt^3) off
        let mut eps = eps_hat + BETA * dt * dt * dot(a, &state.a);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut iterations = 0;
        let ev = loop {
            let eps_dot = epsdot_hat + c1 * (eps - eps_hat);
            let mut ev = law
                .evaluate(eps, eps_dot)
                .map_err(|cause| DynamicsError::Contact {
                    time_s: t_new,
                    cause,
                })?;
            // d(eps_dot)/d(eps) = c1
            let dphi = ev.d_force_d_eps + c1 * ev.d_force_d_epsdot;
            let df1 = ev.d_friction_d_eps[0] + c1 * ev.d_friction_d_epsdot[0];
            let df2 = ev.d_friction_d_eps[1] + c1 * ev.d_friction_d_epsdot[1];
            let res = eps - eps_free + a_da * ev.mesh_force_n
                - a_db1 * ev.friction_n[0]
                - a_db2 * ev.friction_n[1];
            let jac = 1.0 + a_da * dphi - a_db1 * df1 - a_db2 * df2;
            iterations += 1;
            if !(res.is_finite() && jac.is_finite()) {
                return Err(DynamicsError::NonFinite { time_s: t_new });
            }
            if res == 0.0 {
                break ev;
            }
            if res > 0.0 {
                hi = hi.min(eps);
            } else {
                lo = lo.max(eps);
            }
            let mut next = eps - res / jac;
            // a step below round-off (next == eps) ends the iteration below; any other step
            // that leaves the open bracket is replaced by bisection (no cycling at kinks)
            let bisect =
                next != eps && !(next > lo && next < hi) && lo.is_finite() && hi.is_finite();
            if bisect {
                next = 0.5 * (lo + hi);
            }
            let step = next - eps;
            if step.abs() <= self.tol_m {
                // converged: the forces of this iterate stand for the next one, which is within
                // the tolerance (an extra evaluation there would change them by about
                // k tol_m ~ 1e-4 N, 1e-8 of the load, at a third of the step's cost); the state
                // below is recovered from these forces, so it satisfies the step equation
                break ev;
            }
            if self.linear_acceptance && !bisect {
                // the update's own error, |R''| step^2 / (2 |R'|), from the mesh's Taylor
                // remainders: below the tolerance, the linearised forces at `next` stand
                let tol = self.tol_m / LINEAR_SAFETY;
                let accept = |rem: [f64; 3]| {
                    (a_da * rem[0] + a_db1.abs() * rem[1] + a_db2.abs() * rem[2]) <= tol * jac.abs()
                };
                if law.advance_linear(&mut ev, step, c1 * step, &accept) {
                    break ev;
                }
            }
            eps = next;
            if iterations >= self.max_iter {
                return Err(DynamicsError::NotConverged {
                    time_s: t_new,
                    iterations,
                    residual_m: res,
                    tolerance_m: self.tol_m,
                    eps_m: eps,
                });
            }
        };
        // Recover the increment from the converged forces.
        let b = plant.friction_directions(law);
        let f = plant.generalized_force(&ev, &b);
        for i in 0..NDOF {
            let dq = self.d_inv[i] * (r[i] + f[i]);
            state.a[i] = c0 * dq;
            state.v[i] = v_hat[i] + c1 * dq;
            state.q[i] = q_hat[i] + dq;
        }
        state.t = t_new;
        if !state.q.iter().all(|x| x.is_finite()) {
            return Err(DynamicsError::NonFinite { time_s: t_new });
        }
        Ok(StepOutput {
            eps_d: dot(a, &state.q),
            mesh: ev,
            generalized_force: f,
            iterations,
        })
    }
}
