//! Reference contacts shared by the tests and benchmarks of `ehl` (russell-style samples):
//! the paper pair along its line of action and its pitch point (R = 12.064 mm,
//! docs/physics.md section 1).

use super::input::ContactInput;
use std::f64::consts::PI;

/// N1N2, the line of action between the base-circle tangency points (m).
pub const N1N2_M: f64 = 54.723e-3;

/// The pitch point's distance from N1 (m).
pub const PITCH_S_M: f64 = 17.956e-3;

/// The paper pair at mesh position `s` (m from N1) carrying `force` (N) with the pinion at
/// `rpm`: rho_p = s, rho_g = N1N2 - s, u_p = w_p s, u_g = w_g (N1N2 - s), w_g = w_p 42/86,
/// steel E' = E/(1 - nu^2), face width 30 mm.
pub fn gear_contact(s: f64, force: f64, rpm: f64) -> ContactInput {
    let wp = 2.0 * PI * rpm / 60.0;
    let wg = wp * 42.0 / 86.0;
    let (rp, rg) = (s, N1N2_M - s);
    ContactInput {
        force_n: force,
        face_width_m: 0.03,
        r_eq_m: rp * rg / (rp + rg),
        e_reduced_pa: 210e9 / (1.0 - 0.09),
        u_p_m_s: wp * rp,
        u_g_m_s: wg * rg,
    }
}

/// The paper gear's pitch point carrying `force` (N) with the pinion at `rpm` and the gear
/// speed scaled by `slide` (1: the gear's kinematic speed).
pub fn pitch_contact(force: f64, rpm: f64, slide: f64) -> ContactInput {
    let mut c = gear_contact(PITCH_S_M, force, rpm);
    c.u_g_m_s *= slide;
    c
}
