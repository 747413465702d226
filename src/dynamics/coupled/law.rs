//! The pair law of the coupled window: per step, each pair's contact approach linearised
//! about its latest contact solution (the module doc of `dynamics::coupled`), with the
//! surrogate's onset ramp below F_on.

use crate::dynamics::laws::MapLaw;
use crate::dynamics::mesh::{PairLaw, Surface};
use crate::dynamics::model::{ContactError, PairAt};

/// Linearised contact law of one pair in the current step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PairLin {
    pub(super) tooth: u32,
    pub(super) s_m: f64,
    pub(super) cracked: bool,
    /// 1 / k_li (m/N)
    pub(super) flex_m_per_n: f64,
    /// onset force F_on (N), the ramp slope below it k_e(F_on) (N/m) and the gap closure
    /// g(F_on) = F_on / k_li + h0(F_on) (m)
    pub(super) f_on_n: f64,
    pub(super) k_on_n_per_m: f64,
    pub(super) g_on_m: f64,
    /// the film allowance D (m): delta = g + D
    pub(super) datum_m: f64,
    /// linearisation point: force (N), approach h0 (m), slope dh0/dF (m/N)
    pub(super) f_lin_n: f64,
    pub(super) h0_lin_m: f64,
    pub(super) c_lin_m_per_n: f64,
    /// friction coefficient and central film (m) at the linearisation point
    pub(super) mu: f64,
    pub(super) h_c_m: f64,
    /// squeeze damping seen at the mesh deflection rate (N s/m; quasi-steady film only)
    pub(super) damping_n_s_per_m: f64,
}

impl PairLin {
    /// Rigid-body approach h0(F) of the linear law (m).
    pub(super) fn approach_m(&self, f_n: f64) -> f64 {
        self.h0_lin_m + self.c_lin_m_per_n * (f_n - self.f_lin_n)
    }

    /// Onset deflection (m): where the ramp below F_on reaches zero force.
    pub(super) fn onset_m(&self) -> f64 {
        self.datum_m + self.g_on_m - self.f_on_n / self.k_on_n_per_m
    }

    /// F(delta) and dF/d delta: the linear law above F_on, the ramp below.
    pub(super) fn force(&self, delta_m: f64) -> (f64, f64) {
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
pub(super) struct CoupledLaw {
    pub(super) slots: [Option<PairLin>; 2],
    pub(super) lubricated: bool,
    pub(super) coulomb_mu: f64,
    /// the surrogate's film allowance D (m)
    pub(super) datum_m: f64,
    /// under a profile: the surrogate's law, followed to each step's speed for its D (the
    /// film allowance grows with speed; both windows measure from the same b - D)
    pub(super) speed_law: Option<Box<MapLaw>>,
}

impl CoupledLaw {
    /// The law of pinion tooth `pair.tooth` (pairs found by identity).
    pub(super) fn slot(&self, pair: PairAt) -> Result<&PairLin, ContactError> {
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
    fn set_speed_rpm(&mut self, speed_rpm: f64) -> Result<(), ContactError> {
        if let Some(law) = &mut self.speed_law {
            PairLaw::set_speed_rpm(law.as_mut(), speed_rpm)?;
            self.datum_m = law.gap_datum_m();
        }
        Ok(())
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
