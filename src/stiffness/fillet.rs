//! Fillet-foundation compliance of Sainsot, Velex & Duverger (2004), paper eq. 8.
//!
//! P. Sainsot, P. Velex, O. Duverger, "Contribution of gear body to tooth deflections - a new
//! bidimensional analytical formula", J. Mech. Design 126 (2004) 748-752:
//!
//! ```text
//! delta_f / F = cos^2(alpha_m) / (E L) * { L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2(alpha_m)) }
//! X*(h_f, theta_f) = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F
//! ```
//!
//! with `h_f = r_f / r_int` (root radius over bore radius) and `theta_f` the half angle of the
//! tooth at the root circle (from the tooth centre line to the junction of fillet and root
//! circle). The coefficient table is the one of docs/physics.md section 3 (the same numbers appear in
//! three public codes: petrobras/ross, PHM-BGU `getParam.m`, a Python stiffness solver; the
//! PHM-BGU code uses the same ordering [1/theta^2, h^2, h/theta, 1/theta, h, 1]).
//!
//! `theta_f` is derived here from the generating rack (standard rack, root radius rho*):
//! the point of the rack tip line where the tip rounding ends generates the fillet/root junction.
//! That point lies `m [pi/4 + (h_f* - rho*) tan(alpha0) + rho*/cos(alpha0)]` from the rack
//! tooth-space centre along the pitch line, and rolling maps pitch-line length to angle by 1/r,
//! so
//!
//! ```text
//! theta_f = [pi/2 + 2 tan(alpha0) (h_f* - rho*) + 2 rho*/cos(alpha0)] / Z
//! ```
//!
//! which is docs/physics.md's formula with its `h_a*` read as the RACK addendum = gear dedendum
//! coefficient h_f* (1.25). The rack tip radius `rho* = c*/(1 - sin(alpha0))` (c* = h_f* - h_a*)
//! is the largest radius whose rounding stays inside the clearance zone (the straight flank of
//! the rack still reaches depth h_a* m): the rounding touches the flank at depth
//! `h_f* m - rho (1 - sin alpha0)`; setting that equal to `h_a* m` gives the formula. For 20 deg
//! and c* = 0.25 it is 0.380, the ISO 53 profile A value rho_fP = 0.38 m, which verifies it.

/// Coefficients of Sainsot's polynomial fits, rows L*, M*, P*, Q*; columns A..F.
pub const SAINSOT_TABLE: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// The four dimensionless Sainsot coefficients of one gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SainsotCoefficients {
    /// L*
    pub l: f64,
    /// M*
    pub m: f64,
    /// P*
    pub p: f64,
    /// Q*
    pub q: f64,
}

impl SainsotCoefficients {
    /// Evaluate the polynomial fits at `theta_f_rad` and `h_f = r_f / r_int`.
    pub fn new(theta_f_rad: f64, h_f: f64) -> Self {
        let t = theta_f_rad;
        let basis = [1.0 / (t * t), h_f * h_f, h_f / t, 1.0 / t, h_f, 1.0];
        let eval = |row: &[f64; 6]| row.iter().zip(basis).map(|(c, b)| c * b).sum::<f64>();
        Self {
            l: eval(&SAINSOT_TABLE[0]),
            m: eval(&SAINSOT_TABLE[1]),
            p: eval(&SAINSOT_TABLE[2]),
            q: eval(&SAINSOT_TABLE[3]),
        }
    }

    /// Fillet-foundation compliance (m/N) for a load at angle `alpha_rad` to the normal of the
    /// tooth centre line (Tian's alpha_1), whose line of action crosses the centre line at
    /// `u_f_m` above the root circle, on a root of arc length `s_f_m`; Young's modulus
    /// `youngs_pa`, face width `face_width_m`. Eq. 8 of the paper.
    pub fn compliance_m_per_n(
        &self,
        alpha_rad: f64,
        u_f_m: f64,
        s_f_m: f64,
        youngs_pa: f64,
        face_width_m: f64,
    ) -> f64 {
        let r = u_f_m / s_f_m;
        let (s, c) = alpha_rad.sin_cos();
        let tan2 = (s / c) * (s / c);
        c * c / (youngs_pa * face_width_m)
            * (self.l * r * r + self.m * r + self.p * (1.0 + self.q * tan2))
    }
}

/// Tip radius coefficient of the standard generating rack, `rho* = c* / (1 - sin alpha0)`.
pub fn rack_tip_radius_coef(pressure_angle_rad: f64, clearance_coef: f64) -> f64 {
    clearance_coef / (1.0 - pressure_angle_rad.sin())
}

/// Half angle of the tooth at the root circle (rad), derived from the generating rack (see the
/// module docs): `theta_f = [pi/2 + 2 tan(a0)(h_f* - rho*) + 2 rho*/cos(a0)] / Z`.
pub fn root_half_angle_rad(
    teeth: u32,
    pressure_angle_rad: f64,
    dedendum_coef: f64,
    rho_coef: f64,
) -> f64 {
    let a0 = pressure_angle_rad;
    (std::f64::consts::FRAC_PI_2
        + 2.0 * a0.tan() * (dedendum_coef - rho_coef)
        + 2.0 * rho_coef / a0.cos())
        / teeth as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rho_star_is_iso53_profile_a() {
        let rho = rack_tip_radius_coef(20f64.to_radians(), 0.25);
        assert!((rho - 0.380).abs() < 1e-3, "{rho}");
    }

    #[test]
    fn theta_f_from_rack_geometry_direct() {
        // Independent construction: half width of the rack tip flat end plus rounding, measured
        // from the space centre, divided by the pitch radius.
        let z = 42u32;
        let m = 2.5e-3;
        let a0 = 20f64.to_radians();
        let rho = rack_tip_radius_coef(a0, 0.25) * m;
        let r = m * z as f64 / 2.0;
        let h = 1.25 * m;
        // rack flank at depth d: x = pi m/4 + d tan a0; rounding centre offset rho/cos a0 in x.
        let x_centre = std::f64::consts::PI * m / 4.0 + (h - rho) * a0.tan() + rho / a0.cos();
        let theta = x_centre / r;
        let t = root_half_angle_rad(z, a0, 1.25, rack_tip_radius_coef(a0, 0.25));
        assert!((theta - t).abs() < 1e-15, "{theta} {t}");
        assert!((t - 0.071733).abs() < 2e-6, "{t}");
    }

    #[test]
    fn coefficients_are_positive_for_paper_pinion() {
        let t = root_half_angle_rad(
            42,
            20f64.to_radians(),
            1.25,
            rack_tip_radius_coef(20f64.to_radians(), 0.25),
        );
        let c = SainsotCoefficients::new(t, 49.375 / 15.0);
        assert!(c.l > 0.0 && c.m > 0.0 && c.p > 0.0 && c.q > 0.0, "{c:?}");
    }
}
