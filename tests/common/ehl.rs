//! Shared EHL harness: the reference contacts of `tribogear::ehl::samples` solved on a fresh
//! workspace, returned with the solver's work (Newton and GMRES iterations, dry CG
//! iterations), so that a test can pin that work exactly (diffsol-style) and a change in
//! solver effort shows as a failing count instead of a slower run.

use tribogear::ehl::*;

/// The solver's work on one solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Work {
    /// Newton iterations (`EhlSolution::iterations`: all nesting levels and fallbacks).
    pub newton: usize,
    /// GMRES iterations (`EhlWorkspace::last_linear_iterations` over the solve).
    pub gmres: usize,
}

/// Steady solve of `c` on a fresh workspace with `s`.
pub fn steady(c: &ContactInput, lub: &Lubricant, s: &SolverSettings) -> (EhlSolution, Work) {
    let mut ws = EhlWorkspace::new(s).unwrap();
    let sol = ws.solve_steady(c, lub).unwrap();
    let work = Work {
        newton: sol.iterations,
        gmres: ws.last_linear_iterations,
    };
    (sol, work)
}

/// From the steady solution of `from`, `steps` backward-Euler steps of `dt_s` at the load of
/// `to` on one fresh workspace; the work of the transient steps only (the start excluded).
pub fn transient(
    from: &ContactInput,
    to: &ContactInput,
    lub: &Lubricant,
    s: &SolverSettings,
    dt_s: f64,
    steps: usize,
) -> (EhlSolution, Work) {
    let mut ws = EhlWorkspace::new(s).unwrap();
    let mut st = ws.solve_steady(from, lub).unwrap().transient_state();
    ws.last_linear_iterations = 0;
    let (mut newton, mut last) = (0, None);
    for _ in 0..steps {
        let (sol, next) = ws.solve_transient(to, lub, &st, dt_s).unwrap();
        newton += sol.iterations;
        st = next;
        last = Some(sol);
    }
    let work = Work {
        newton,
        gmres: ws.last_linear_iterations,
    };
    (last.expect("steps > 0"), work)
}

/// Assert that `got` is the `pinned` work of the reference case `name`, saying how to update
/// the pin when the change of solver effort is intended.
pub fn assert_work(name: &str, got: Work, pinned: Work) {
    assert_eq!(
        got, pinned,
        "{name}: solver work changed from {pinned:?} to {got:?}; if intended (and the solution \
         checks still pass), update the pin in tests/ehl_work.rs and say why in the commit"
    );
}
