//! The operating point of one tooth-pair contact (load, geometry, surface speeds).

use super::error::{check_range, EhlError};
use super::lubricant::Lubricant;
use super::reference;

/// Operating point of one tooth-pair contact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactInput {
    /// Normal force carried by this tooth pair (N), `F` of eq. 16 (`w = F/L`).
    pub force_n: f64,
    /// Face width `L` (m).
    pub face_width_m: f64,
    /// Equivalent radius of curvature `R = rho_p rho_g/(rho_p + rho_g)` (m).
    pub r_eq_m: f64,
    /// `E' = E/(1-nu^2)` for two equal bodies, generally `2/E' = sum (1-nu_i^2)/E_i` (Pa).
    pub e_reduced_pa: f64,
    /// Pinion surface speed in the rolling direction (m/s).
    pub u_p_m_s: f64,
    /// Gear surface speed in the rolling direction (m/s).
    pub u_g_m_s: f64,
}

impl ContactInput {
    /// Load per unit width `w = F/L` (N/m).
    pub fn w_n_per_m(&self) -> f64 {
        self.force_n / self.face_width_m
    }
    /// Entrainment speed `u_e = (u_p + u_g)/2` (the `u_r` of eq. 14), m/s.
    pub fn u_entrain_m_s(&self) -> f64 {
        0.5 * (self.u_p_m_s + self.u_g_m_s)
    }
    /// Sliding speed `u_g - u_p` (eq. 17), m/s.
    pub fn u_slide_m_s(&self) -> f64 {
        self.u_g_m_s - self.u_p_m_s
    }
    /// Hertz half-width (m).
    pub fn hertz_b_m(&self) -> f64 {
        reference::hertz_half_width(self.w_n_per_m(), self.r_eq_m, self.e_reduced_pa)
    }
    /// Hertz maximum pressure (Pa).
    pub fn hertz_p_pa(&self) -> f64 {
        reference::hertz_pressure(self.w_n_per_m(), self.r_eq_m, self.e_reduced_pa)
    }
    /// Dimensionless groups (W, U, G, M, L) with the lubricant's `eta0` and `alpha`.
    pub fn groups(&self, lub: &Lubricant) -> reference::DimensionlessGroups {
        reference::dimensionless_groups(
            self.w_n_per_m(),
            self.r_eq_m,
            self.e_reduced_pa,
            lub.eta0_pa_s,
            self.u_entrain_m_s(),
            lub.alpha_pv_per_pa,
        )
    }

    pub(crate) fn validate(&self, lubricated: bool) -> Result<(), EhlError> {
        check_range("force_n", self.force_n, 1e-3, 1e8, "[1e-3, 1e8] N")?;
        check_range(
            "face_width_m",
            self.face_width_m,
            1e-5,
            10.0,
            "[1e-5, 10] m",
        )?;
        check_range("r_eq_m", self.r_eq_m, 1e-6, 10.0, "[1e-6, 10] m")?;
        check_range(
            "e_reduced_pa",
            self.e_reduced_pa,
            1e6,
            1e13,
            "[1e6, 1e13] Pa",
        )?;
        if lubricated {
            if !self.u_p_m_s.is_finite() {
                return Err(EhlError::InvalidInput {
                    name: "u_p_m_s",
                    value: self.u_p_m_s,
                    range: "finite",
                });
            }
            if !self.u_g_m_s.is_finite() {
                return Err(EhlError::InvalidInput {
                    name: "u_g_m_s",
                    value: self.u_g_m_s,
                    range: "finite",
                });
            }
            check_range(
                "u_entrain_m_s",
                self.u_entrain_m_s(),
                1e-4,
                1e3,
                "[1e-4, 1e3] m/s (entrainment must be positive)",
            )?;
        }
        Ok(())
    }
}
