//! The reusable solver workspace: its buffers grouped by the phase that owns them.

use super::dry::DryGrid;
use super::error::EhlError;
use super::grid::Grid;
use super::linear::NewtonSystem;
use super::precond::Preconditioner;
use super::problem::{Eq19, Problem};
use super::reynolds::ReynoldsRows;
use super::settings::SolverSettings;
use super::state::TransientState;
use std::f64::consts::PI;

/// Nested iteration stops halving the grid below this many nodes.
pub(super) const COARSEST: usize = 96;

/// The Newton iterate: nodal pressure, film and the rigid shift of the film equation.
#[derive(Debug)]
pub(super) struct Iterate {
    /// Dimensionless pressure `P_i`.
    pub(super) p: Vec<f64>,
    /// Dimensionless film `H_i` (eq. 15) of the last [`EhlWorkspace::film`].
    pub(super) h: Vec<f64>,
    /// Deflection sum `sum_j K_{|i-j|} P_j` of the last convolution.
    pub(super) deflection: Vec<f64>,
    /// `Hc`: absorbs `h0` and the `x0` term of eq. 15.
    pub(super) hc: f64,
    /// `P` before the current Newton step (for the eq. 19 pressure criterion).
    pub(super) p_old: Vec<f64>,
}

/// Reusable solver workspace: grid, DC-FFT plans, Jacobian/preconditioner storage and Krylov
/// basis are allocated once in [`EhlWorkspace::new`]; later solves allocate only what they
/// return (the solution's vectors and its transient state, a regridded state) and the dry
/// grid on the first dry solve. One workspace per thread.
#[derive(Debug)]
pub struct EhlWorkspace {
    pub(super) settings: SolverSettings,
    pub(super) grid: Grid,
    pub(super) it: Iterate,
    pub(super) reynolds: ReynoldsRows,
    /// Nodes held at `P = 0` by the cavitation active set ([`EhlWorkspace::active_rule`]).
    pub(super) active: Vec<bool>,
    pub(super) precond: Preconditioner,
    pub(super) linear: NewtonSystem,
    /// Eq. 19 criteria of the last converged Newton attempt.
    pub(super) last_eps: Eq19,
    /// Next coarser grid (half the nodes) for nested iteration.
    pub(super) coarse: Option<Box<EhlWorkspace>>,
    /// Cumulative inner GMRES iterations since creation (diagnostics; may be reset by the caller).
    pub last_linear_iterations: usize,
    /// Dry-contact grid (created on the first dry solve).
    dry: Option<Box<DryGrid>>,
}

impl EhlWorkspace {
    /// Allocate for the given settings (validated).
    pub fn new(s: &SolverSettings) -> Result<Self, EhlError> {
        s.validate()?;
        let grid = Grid::new(s);
        let n = grid.n;
        let precond = Preconditioner::new(n, s.precond_band, &grid.kern);
        Ok(Self {
            settings: *s,
            grid,
            it: Iterate {
                p: vec![0.0; n],
                h: vec![0.0; n],
                deflection: vec![0.0; n],
                hc: 0.0,
                p_old: vec![0.0; n],
            },
            reynolds: ReynoldsRows::new(n),
            active: vec![false; n],
            precond,
            linear: NewtonSystem::new(n),
            last_eps: (f64::NAN, f64::NAN),
            coarse: if n >= 2 * COARSEST {
                Some(Box::new(EhlWorkspace::new(&SolverSettings {
                    nodes: n / 2,
                    sensitivities: false,
                    ..*s
                })?))
            } else {
                None
            },
            last_linear_iterations: 0,
            dry: None,
        })
    }

    /// The settings this workspace was built for.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// The dry-contact grid (same node count), allocated on first use.
    pub(super) fn dry_grid(&mut self) -> &mut DryGrid {
        let n = self.grid.n;
        self.dry.get_or_insert_with(|| Box::new(DryGrid::new(n)))
    }

    /// H from P and Hc (eq. 15): `H = Hc + (R_r/R) X^2/2 - (1/pi) sum_j K_{|i-j|} P_j`.
    pub(super) fn film(&mut self, pr: &Problem) {
        let it = &mut self.it;
        self.grid.kern.convolve(&it.p, &mut it.deflection);
        for i in 0..self.grid.n {
            let x = self.grid.x[i];
            it.h[i] = it.hc + pr.geo * x * x / 2.0 - it.deflection[i] / PI;
        }
    }

    /// Nodal flow coefficients of eq. 14 at the current iterate.
    pub(super) fn props(&mut self, pr: &Problem) {
        self.reynolds.props(&self.it.p, &self.it.h, pr);
    }

    /// Reynolds residuals and Jacobian rows at the current iterate (after [`Self::props`]).
    pub(super) fn residual_jacobian(&mut self, pr: &Problem) {
        let (g, it) = (&self.grid, &self.it);
        self.reynolds
            .assemble(&it.p, &it.h, g.dx, self.settings.upwind, pr);
    }

    /// The error for a state that does not fit this workspace's grid.
    pub(super) fn state_mismatch(&self, st: &TransientState) -> EhlError {
        EhlError::StateMismatch {
            state_nodes: st.p.len(),
            nodes: self.grid.n,
        }
    }

    /// Node nearest to `x = 0`.
    pub(super) fn center_index(&self) -> usize {
        let i = ((-self.settings.x_in_over_b) / self.grid.dx).round() as usize;
        i.min(self.grid.n - 1)
    }
}
