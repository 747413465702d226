//! Elastohydrodynamic line contact (paper section 3.3-3.4, eqs. 9, 14-19).
//!
//! Pure numerics: no I/O, no printing. One tooth-pair contact is modelled as an infinitely long
//! line contact of two elastic cylinders of equivalent radius `R` (paper eq. 15) lubricated by a
//! piezo-viscous, compressible, optionally Ree-Eyring fluid (eqs. 14, 17) with the Reynolds
//! cavitation condition `p >= 0`, load balance (eq. 16) fixing the rigid-body approach `h0`, and
//! the convergence criteria of eq. 19.
//!
//! # Sign and unit conventions
//! * `x` runs in the entrainment (rolling) direction; the inlet is at negative `x`.
//! * `E'` = `e_reduced_pa` = `E/(1-nu^2)` for two equal bodies (230.77 GPa for steel); then
//!   `b = sqrt(8 w R/(pi E'))` and the deflection coefficient is `4/(pi E')` as in eq. 15.
//! * `h0` is the rigid-body approach of eq. 15 (`h = -h0 + x^2/2R - v(x)`): it grows with load.
//!   Its absolute value depends on the log-kernel reference length `x0` through
//!   `(4w/(pi E')) ln x0`, hence so does the contact compliance `dh0/dF` (eq. 9): for a dry
//!   contact `dh0/dF = (4/(pi E' L)) ln(2 x0/b)`. The constant Hertz stiffness
//!   `k_h = pi E' L/4` corresponds to `x0 = e b/2`. `x0` is a physical input (e.g. distance
//!   from the contact to the tooth centre line, a few mm) supplied by the caller.
//! * Surface speeds `u_p` (pinion, lower surface `z = 0`) and `u_g` (gear, `z = h`); entrainment
//!   `u_e = (u_p + u_g)/2 > 0` is required; sliding `u_g - u_p` enters eq. 17.
//!
//! # Numerical method (why)
//! A dense Newton method costs O(N^3) per iteration (0.8-4 s at N = 1025 in numpy). Here the
//! unknowns are nodal `p` and `h` coupled (Hughes, Elcoat & Evans 2000 "differential
//! deflection"): the elastic equation is differenced twice, so its influence coefficients decay
//! like 1/k^2 and a banded truncation is a good preconditioner. Each Newton step solves the
//! *exact* linearisation by left-preconditioned GMRES whose matrix-vector products use DC-FFT
//! (O(N log N)); the preconditioner is a banded LU (partial pivoting) with the two dense rows
//! (load balance eq. 16, elastic slope) added by a rank-2 Woodbury correction, refactored only
//! when the active set changes (in transient steps the Reynolds rows of up to 8 nodes whose
//! active status changed are further Woodbury corrections, and the factorisation is renewed
//! when GMRES slows down). Cavitation (Reynolds condition) is a primal-dual active set
//! downstream of the pressure peak; since its front moves about one cell per Newton step, a
//! cold solve uses nested iteration (the same problem on N/2, N/4, ... >= 96 nodes first, each
//! interpolated as the initial guess of the next), starting from the Hertz pressure and the
//! Moes film. If Newton fails the solver falls back to a direct start and then to continuation
//! in load. Converged means eq. 19 (pressure change and load error <= tol) with a full step.
//! All results are checked for finiteness.
//!
//! # Derived quantities
//! * `h_c_upper_m` (the "upper limit of the central film" of eq. 2): maximum film thickness
//!   over the Hertzian zone `|x| <= b`.
//! * `compliance_m_per_n` = `dh0/dF` (eq. 9) by exact differentiation of the discrete
//!   equations (one extra linear solve with the converged Jacobian).
//! * `squeeze_damping_n_s_per_m` = `c_sq = dF/d(dh0/dt)` at fixed `h0` in the quasi-static
//!   (low-frequency) limit: the film follows its steady shape, `d(rho h)/dt =
//!   (d(rho h)/dh0)_steady dh0/dt`, this source enters eq. 14's time term, and the extra load
//!   needed to keep `h0` fixed is computed by a second linear solve. Checked against the lag of
//!   `h0` in a transient load ramp (`F = F_s(h0) + c_sq dh0/dt`).
//! * Friction (eqs. 17-18): shear stress on the pinion surface (z = 0), integrated from the
//!   inlet to the rupture point: Newtonian `eta u_s/h - (h/2) dp/dx`, Ree-Eyring the exact
//!   `tau0 (asinh(S t/sinh t) - t)` ([`rheology`]; first order in `t` it is the Couette Eyring
//!   stress `tau0 asinh(S)` plus the Poiseuille part).
//!
//! # Rheology (eq. 14)
//! The Ree-Eyring generalized Reynolds equation is solved in its exact isothermal form (the
//! Yang-Wen integrals `F0`, `F1` of `eta* = eta (tau/tau0)/sinh(tau/tau0)` with the linear
//! stress of eq. 17 evaluated in closed form, [`rheology`]): the pressure flux carries the
//! face factor `Phi(S, t)` (`S` the Couette, `t` the pressure-gradient stress over `tau0`),
//! included in the exact Newton Jacobian. (Until solver revision 2 a film-constant secant
//! viscosity `eta asinh(S)/S` was used: it neglects the gradient stress and takes the secant
//! instead of the tangent fluidity; at the default pitch point the exact form changes h_c by
//! -0.5 %, h_min by -1.9 %, p_max by -4 % (outlet spike) and mu by +3 %.)
//!
//! # Transient
//! [`EhlWorkspace::solve_transient`] takes one backward-Euler step (first order in time) of
//! eq. 14 from a [`TransientState`]; the grid scale (Hertz width of the state's reference load)
//! is kept while the current Hertz width stays within 0.6-1.3 of it, otherwise the state is
//! remapped (pressure and `rho h` interpolated, the old film outside the old domain evaluated
//! from eq. 15, `h0` continuous), so a sequence can follow a mesh-cycle load history. For
//! comparisons on the same grid use [`EhlWorkspace::solve_steady_on_state_grid`].
//!
//! See [`EhlWorkspace`] for the entry points; free functions [`solve_steady`], [`solve_dry`],
//! [`solve_transient`] allocate a workspace per call.
//!
//! # Files (one-way layers: a file imports only files listed before it; `error` is used by all)
//! * the paper's formulas: [`kernel`] (eq. 15 deflection), [`rheology`] (eqs. 14, 17
//!   Ree-Eyring integrals), [`reference`](mod@reference) (Hertz, Moes, dimensionless groups);
//! * data: `error` ([`EhlError`]), `lubricant`, `input` ([`ContactInput`]), `settings`,
//!   `problem` (reference scales, dimensionless coefficients), `state` ([`TransientState`]),
//!   `solution` ([`EhlSolution`]);
//! * numerics without the workspace: `band` (band LU), `gmres`, `low_rank` (Woodbury
//!   corrections), `grid`, `reynolds` (eq. 14 residual and Jacobian), `precond`, `linear` (the
//!   matrix-free Jacobian in GMRES), `friction` (eqs. 17-18), `dry` (the dry contact);
//! * the workspace and its phases: `workspace` (buffers), `newton`, `continuation` (initial
//!   guesses, nested iteration, load continuation), `sensitivities`, `outputs`, `regrid`,
//!   `solve` (the public entry points).

mod band;
mod continuation;
mod dry;
mod error;
mod friction;
mod gmres;
mod grid;
mod input;
pub mod kernel;
mod linear;
mod low_rank;
mod lubricant;
mod newton;
mod outputs;
mod precond;
mod problem;
pub mod reference;
mod regrid;
mod reynolds;
pub mod rheology;
pub mod samples;
mod sensitivities;
mod settings;
mod solution;
mod solve;
mod state;
mod workspace;

pub use dry::DrySolution;
pub use error::{EhlError, PreconditionerError};
pub use input::ContactInput;
pub use lubricant::{DensityModel, Lubricant, Rheology, ViscosityModel};
pub use settings::{SolverSettings, Upwind};
pub use solution::EhlSolution;
pub use state::TransientState;
pub use workspace::EhlWorkspace;

/// Steady EHL solve (allocates a workspace; use [`EhlWorkspace::solve_steady`] for repeats).
pub fn solve_steady(
    c: &ContactInput,
    lub: &Lubricant,
    s: &SolverSettings,
) -> Result<EhlSolution, EhlError> {
    EhlWorkspace::new(s)?.solve_steady(c, lub)
}

/// One implicit (backward Euler) time step of eq. 14 from `prev` over `dt_s`, warm started.
pub fn solve_transient(
    c: &ContactInput,
    lub: &Lubricant,
    s: &SolverSettings,
    prev: &TransientState,
    dt_s: f64,
) -> Result<(EhlSolution, TransientState), EhlError> {
    EhlWorkspace::new(s)?.solve_transient(c, lub, prev, dt_s)
}

/// Dry contact with the same elastic model (p >= 0, gap >= 0, load balance).
pub fn solve_dry(c: &ContactInput, s: &SolverSettings) -> Result<DrySolution, EhlError> {
    EhlWorkspace::new(s)?.solve_dry(c)
}
