//! Reference contacts shared by the tests and benchmarks of `ehl` (russell-style samples):
//! the paper pair's pitch point (R = 12.064 mm, docs/physics.md section 1).

use super::input::ContactInput;
use std::f64::consts::PI;

/// The paper gear's pitch point carrying `force` (N) with the pinion at `rpm` and the gear
/// speed scaled by `slide` (1: the gear's kinematic speed).
pub fn pitch_contact(force: f64, rpm: f64, slide: f64) -> ContactInput {
    let wp = 2.0 * PI * rpm / 60.0;
    let rp = 17.956e-3;
    let rg = 54.723e-3 - rp;
    ContactInput {
        force_n: force,
        face_width_m: 0.03,
        r_eq_m: rp * rg / (rp + rg),
        e_reduced_pa: 210e9 / 0.91,
        u_p_m_s: wp * rp,
        u_g_m_s: wp * 42.0 / 86.0 * rg * slide,
    }
}
