//! Lubricant properties of eq. 14: pressure-viscosity (Roelands, Barus), pressure-density
//! (Dowson-Higginson) and rheology (Newtonian, Ree-Eyring of eq. 17).

use super::error::{check_pos, check_range, EhlError};

/// Pressure-viscosity law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ViscosityModel {
    /// Roelands: `eta = eta0 exp{(ln eta0 + 9.67)[(1 + p/p0)^z - 1]}`,
    /// `z = alpha p0/(ln eta0 + 9.67)` (so that the low-pressure slope equals `alpha`).
    Roelands {
        /// Roelands reference pressure (Pa), 1.96e8.
        p0_pa: f64,
    },
    /// Barus: `eta = eta0 exp(alpha p)`.
    Barus,
}

/// Pressure-density law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DensityModel {
    /// Dowson-Higginson: `rho/rho0 = 1 + 0.6e-9 p/(1 + 1.7e-9 p)` (p in Pa).
    DowsonHigginson,
    /// `rho = rho0`.
    Incompressible,
}

/// Rheology of the lubricant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Rheology {
    /// Newtonian fluid.
    Newtonian,
    /// Ree-Eyring fluid, shear rate `(tau0/eta) sinh(tau/tau0)`: the exact isothermal
    /// generalized Reynolds equation (eq. 14, Yang & Wen's integrals in closed form, see
    /// [`super::rheology`]): pressure flux `(rho h^3/(12 eta)) Phi(S, t) dp/dx` with
    /// `S = eta (u_g - u_p)/(tau0 h)`, `t = h (dp/dx)/(2 tau0)`, `rho* = rho_e = rho`, and the
    /// exact surface stress of eq. 17 `tau(0) = tau0 (asinh(S t/sinh t) - t)` for friction.
    /// `tau0 -> infinity` gives `Phi = 1` and the Newtonian equations (to round-off at
    /// `tau0` = 1e30; exactly the Newtonian code path for `tau0 = inf`).
    ReeEyring {
        /// Eyring stress (Pa); a few MPa for gear oils.
        tau0_pa: f64,
    },
}

/// Lubricant properties (isothermal).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Lubricant {
    /// Ambient viscosity (Pa s).
    pub eta0_pa_s: f64,
    /// Pressure-viscosity coefficient (1/Pa).
    pub alpha_pv_per_pa: f64,
    /// Ambient density (kg/m^3).
    pub rho0_kg_m3: f64,
    /// Viscosity law.
    pub viscosity: ViscosityModel,
    /// Density law.
    pub density: DensityModel,
    /// Rheology.
    pub rheology: Rheology,
}

impl Lubricant {
    /// The paper's M1 oil (eta0 0.1135 Pa s, rho0 908 kg/m^3, alpha 19.95 GPa^-1) with the
    /// paper's model: Roelands (p0 = 1.96e8 Pa), Dowson-Higginson density, Ree-Eyring with the
    /// given `tau0` (5 MPa is a common value for gear oils; the paper does not state it).
    pub fn m1(tau0_pa: f64) -> Self {
        Self {
            eta0_pa_s: 0.1135,
            alpha_pv_per_pa: 19.95e-9,
            rho0_kg_m3: 908.0,
            viscosity: ViscosityModel::Roelands { p0_pa: 1.96e8 },
            density: DensityModel::DowsonHigginson,
            rheology: Rheology::ReeEyring { tau0_pa },
        }
    }

    /// M1 with the simplest physics (Barus, incompressible, Newtonian): the setting of the
    /// Moes fit.
    pub fn m1_newtonian_barus_incompressible() -> Self {
        Self {
            viscosity: ViscosityModel::Barus,
            density: DensityModel::Incompressible,
            rheology: Rheology::Newtonian,
            ..Self::m1(f64::INFINITY)
        }
    }

    /// Roelands exponent `z = alpha p0/(ln eta0 + 9.67)` (eta0 in Pa s); 0.5218 for M1.
    pub fn roelands_z(&self, p0_pa: f64) -> f64 {
        self.alpha_pv_per_pa * p0_pa / (self.eta0_pa_s.ln() + 9.67)
    }

    /// `(ln(eta/eta0), d ln(eta)/dp)` at pressure `p` (Pa); negative `p` is treated as 0.
    pub fn ln_viscosity_ratio(&self, p_pa: f64) -> (f64, f64) {
        let p = p_pa.max(0.0);
        match self.viscosity {
            ViscosityModel::Barus => (self.alpha_pv_per_pa * p, self.alpha_pv_per_pa),
            ViscosityModel::Roelands { p0_pa } => {
                let a = self.eta0_pa_s.ln() + 9.67;
                let z = self.roelands_z(p0_pa);
                let base = 1.0 + p / p0_pa;
                let pw = base.powf(z);
                (a * (pw - 1.0), a * z * pw / base / p0_pa)
            }
        }
    }

    /// Newtonian (low-shear) viscosity (Pa s) at pressure `p` (Pa).
    pub fn viscosity_pa_s(&self, p_pa: f64) -> f64 {
        self.eta0_pa_s * self.ln_viscosity_ratio(p_pa).0.exp()
    }

    /// `(rho/rho0, d(rho/rho0)/dp)` at pressure `p` (Pa).
    pub fn density_ratio(&self, p_pa: f64) -> (f64, f64) {
        let p = p_pa.max(0.0);
        match self.density {
            DensityModel::Incompressible => (1.0, 0.0),
            DensityModel::DowsonHigginson => {
                let d = 1.0 + 1.7e-9 * p;
                (1.0 + 0.6e-9 * p / d, 0.6e-9 / (d * d))
            }
        }
    }

    /// Eyring stress `tau0` (Pa), `+inf` for Newtonian.
    pub fn tau0_pa(&self) -> f64 {
        match self.rheology {
            Rheology::Newtonian => f64::INFINITY,
            Rheology::ReeEyring { tau0_pa } => tau0_pa,
        }
    }

    /// Shear stress (Pa) of a simple shear flow at shear rate `gamma` (1/s) and viscosity `eta`:
    /// `eta gamma` (Newtonian) or `tau0 asinh(eta gamma/tau0)` (Ree-Eyring).
    pub fn shear_stress_pa(&self, eta_pa_s: f64, gamma_per_s: f64) -> f64 {
        let t0 = self.tau0_pa();
        if t0.is_infinite() {
            eta_pa_s * gamma_per_s
        } else {
            t0 * (eta_pa_s * gamma_per_s / t0).asinh()
        }
    }

    pub(crate) fn validate(&self) -> Result<(), EhlError> {
        check_pos("eta0_pa_s", self.eta0_pa_s)?;
        check_range(
            "alpha_pv_per_pa",
            self.alpha_pv_per_pa,
            0.0,
            1e-6,
            "[0, 1e-6] 1/Pa",
        )?;
        check_pos("rho0_kg_m3", self.rho0_kg_m3)?;
        if let ViscosityModel::Roelands { p0_pa } = self.viscosity {
            check_pos("roelands p0_pa", p0_pa)?;
            if self.eta0_pa_s.ln() + 9.67 <= 0.0 {
                return Err(EhlError::InvalidInput {
                    name: "eta0_pa_s (Roelands needs ln eta0 + 9.67 > 0)",
                    value: self.eta0_pa_s,
                    range: "> 6.3e-5 Pa s",
                });
            }
        }
        if let Rheology::ReeEyring { tau0_pa } = self.rheology {
            if tau0_pa.is_nan() || tau0_pa <= 0.0 {
                return Err(EhlError::InvalidInput {
                    name: "tau0_pa",
                    value: tau0_pa,
                    range: "> 0 (may be +inf)",
                });
            }
        }
        Ok(())
    }
}
