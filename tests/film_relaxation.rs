//! The TDC surrogate's film relaxation model (`FilmArm`): its closed-form identities, its
//! time integration against the exact standard-linear-solid response, and the physics it
//! stands for: the transient EHL film's dynamic compliance under a harmonic load.

use std::f64::consts::PI;
use tribogear::config::Config;
use tribogear::contact::{lubricant, settings_for, solver_settings, GearContact};
use tribogear::dynamics::FilmArm;
use tribogear::ehl::EhlWorkspace;
use tribogear::geometry::GearPair;

/// Paper pitch-region contact numbers (measured with this solver, used only as plausible
/// inputs for the identities): steady compliance, squeeze damping, dynamic compliance.
const C0: f64 = 5.8e-10;
const CSQ: f64 = 8.97e3;
const CREF: f64 = 5.55e-10;
const TREF: f64 = 1.0 / (2.0 * PI * 3000.0);
const KLI: f64 = 9.0e8;

/// Low-frequency limit: the arm is the quasi-static damper seen at the mesh deflection,
/// eta = k_1 tau = c_sq (k_e / k_c)^2 (the Kelvin-Voigt surrogate's value, MapLaw::damping);
/// high-frequency limit: k_e + k_1 = 1 / (1/k_li + c0 - dC), and the contact's SLS passes
/// through the measured dynamic compliance at the probe step.
#[test]
fn film_arm_limits_are_the_closed_forms() {
    let arm = FilmArm::from_film(C0, CSQ, CREF, TREF, KLI);
    let k_e = 1.0 / (1.0 / KLI + C0);
    let eta = arm.stiffness_n_per_m * arm.relaxation_time_s;
    let kv = CSQ * (k_e * C0).powi(2);
    assert!((eta / kv - 1.0).abs() < 1e-12, "eta {eta} vs {kv}");
    // recover the contact SLS: tau = c0^2 c_sq / (c0 - c_ref) - t_ref, dC = c0^2 c_sq / tau
    let tau = C0 * C0 * CSQ / (C0 - CREF) - TREF;
    let dc = C0 * C0 * CSQ / tau;
    let k_hi = 1.0 / (1.0 / KLI + C0 - dc);
    assert!(((k_e + arm.stiffness_n_per_m) / k_hi - 1.0).abs() < 1e-12);
    // C(s) = c0 - dC s tau / (1 + s tau) at s = 1 / t_ref is c_ref
    let x = tau / TREF;
    assert!(((C0 - dc * x / (1.0 + x)) / CREF - 1.0).abs() < 1e-12);
    // the pair relaxes faster than the contact alone (the structure is in series)
    assert!(arm.relaxation_time_s < tau && arm.relaxation_time_s > 0.0);
    // no measurable relaxation, no damping or a non-physical input: no arm
    for a in [
        FilmArm::from_film(C0, CSQ, C0, TREF, KLI),
        FilmArm::from_film(C0, 0.0, CREF, TREF, KLI),
        FilmArm::from_film(C0, f64::NAN, CREF, TREF, KLI),
        FilmArm::from_film(C0, CSQ, 1.1 * C0, TREF, KLI),
    ] {
        assert_eq!(a, FilmArm::NONE);
    }
}

/// The trapezoidal arm update against the exact steady-state response of a Maxwell element
/// to delta = A sin(w t): F = A k_1 (i w tau)/(1 + i w tau). The error is second order in dt.
#[test]
fn film_arm_step_is_second_order_against_the_exact_response() {
    let arm = FilmArm {
        stiffness_n_per_m: 2.0e8,
        relaxation_time_s: 6.0e-5,
    };
    let w = 2.0 * PI * 3376.0;
    let amp = 1e-6;
    let exact = |t: f64| {
        let x = w * arm.relaxation_time_s;
        // k_1 A (x^2 sin + x cos) / (1 + x^2)
        arm.stiffness_n_per_m * amp * (x * x * (w * t).sin() + x * (w * t).cos()) / (1.0 + x * x)
    };
    let err = |steps_per_cycle: usize| {
        let dt = 2.0 * PI / w / steps_per_cycle as f64;
        let n = 40 * steps_per_cycle; // 40 cycles: the start-up transient has decayed
        let (mut f, mut d_prev, mut e) = (exact(0.0), 0.0, 0.0f64);
        for k in 1..=n {
            let t = k as f64 * dt;
            let d = amp * (w * t).sin();
            f = arm.step(dt, f, d_prev, d).0;
            d_prev = d;
            if k > n - steps_per_cycle {
                e = e.max((f - exact(t)).abs());
            }
        }
        e / (arm.stiffness_n_per_m * amp)
    };
    let (e1, e2) = (err(32), err(64));
    assert!(e1 < 2e-2, "coarse error {e1}");
    let order = (e1 / e2).log2();
    assert!((1.8..2.2).contains(&order), "order {order} ({e1}, {e2})");
    // slope of the update is the discrete k_1 / (1 + dt / 2 tau)
    let (_, k) = arm.step(1e-5, 0.0, 0.0, 1e-9);
    assert!((k - 2.0e8 / (1.0 + 0.5e-5 / 6.0e-5)).abs() < 1e-3);
}

/// The physics: a harmonic load F0 (1 + 3 % sin w t) on the transient EHL solver (eq. 14 with
/// its squeeze term, backward Euler) at the paper gear's s = 14.9 mm, 9 kN, 2400 rpm. Its
/// dynamic compliance h0/F at 1680 Hz (the mesh frequency) and 3376 Hz (the dominant DTE mode, see
/// `tribogear modes`) is reproduced by the standard linear solid fitted from the solver's
/// own steady compliance, quasi-static damping and 3 kHz dynamic compliance (what `maps build`
/// stores and FilmArm uses): magnitude within 2 %, loss angle within 0.6 deg (measured: 0.2 %
/// and 0.2 deg at 1680 Hz). The quasi-static Kelvin-Voigt damper overstates the loss angle,
/// three times over at 3376 Hz (6.3 deg against the film's 1.9 deg), which is why the
/// surrogate relaxes instead.
#[test]
fn relaxation_model_matches_the_transient_film() {
    let cfg = Config::paper();
    let pair = GearPair::from_config(&cfg).unwrap();
    let gc = GearContact::new(&cfg, &pair);
    let lub = lubricant(&cfg);
    let (f0, s) = (9000.0, 14.9e-3);
    let c = gc.input(f0, s, 2400.0);
    let mut ws = EhlWorkspace::new(&settings_for(&solver_settings(&cfg), &c, &lub)).unwrap();
    let steady = ws.solve_steady(&c, &lub).unwrap();
    let (c0, csq) = (steady.compliance_m_per_n, steady.squeeze_damping_n_s_per_m);
    let state = steady.transient_state();
    let t_ref = 1.0 / (2.0 * PI * 3000.0);
    let c_ref = ws
        .solve_transient(&c, &lub, &state, t_ref)
        .unwrap()
        .0
        .compliance_m_per_n;
    let tau = c0 * c0 * csq / (c0 - c_ref) - t_ref;
    let dc = c0 * c0 * csq / tau;
    for (freq, steps) in [(1680.0, 120), (3376.0, 120)] {
        let w = 2.0 * PI * freq;
        let dt = 1.0 / (freq * steps as f64);
        let amp = 0.03 * f0;
        let mut st = state.clone();
        let (mut sn, mut cs) = (0.0, 0.0);
        let cycles = 5; // 2 to settle (several relaxation times), 3 measured
        for k in 1..=cycles * steps {
            let t = k as f64 * dt;
            let ck = gc.input(f0 + amp * (w * t).sin(), s, 2400.0);
            let (sol, next) = ws.solve_transient(&ck, &lub, &st, dt).unwrap();
            st = next;
            if k > 2 * steps {
                let dh = sol.h0_m - steady.h0_m;
                sn += dh * (w * t).sin();
                cs += dh * (w * t).cos();
            }
        }
        let n = (3 * steps) as f64;
        let (re, im) = (2.0 * sn / n / amp, 2.0 * cs / n / amp);
        let (mag, angle) = (
            (re * re + im * im).sqrt() / c0,
            (im / re).atan().to_degrees(),
        );
        // backward Euler sees the frequency as (1 - e^{-i w dt}) / dt: use it for the model too
        let z = num_complex_be(w, dt);
        let (mre, mim) = sls(c0, dc, tau, z);
        let (mmag, mangle) = (
            (mre * mre + mim * mim).sqrt() / c0,
            (mim / mre).atan().to_degrees(),
        );
        let kv_angle = -(w * csq * c0).atan().to_degrees();
        eprintln!(
            "{freq} Hz: film |C|/C0 {mag:.4} angle {angle:.2} deg; SLS {mmag:.4} {mangle:.2} deg; KV angle {kv_angle:.2}"
        );
        assert!((mag / mmag - 1.0).abs() < 0.02, "{freq} Hz magnitude");
        assert!((angle - mangle).abs() < 0.6, "{freq} Hz loss angle");
        assert!(
            angle < 0.0 && mag < 1.0,
            "the film lags and is stiffer than steady"
        );
        // the Kelvin-Voigt damper's loss grows like w: 1.4 times the film's at 1680 Hz, 3 times
        // at the dominant mode
        let kv_factor = if freq > 3000.0 { 2.5 } else { 1.2 };
        assert!(
            kv_angle < kv_factor * angle,
            "the Kelvin-Voigt damper over-damps"
        );
    }
}

/// Backward Euler's Laplace variable at frequency w: (1 - e^{-i w dt}) / dt as (re, im).
fn num_complex_be(w: f64, dt: f64) -> (f64, f64) {
    ((1.0 - (w * dt).cos()) / dt, (w * dt).sin() / dt)
}

/// C(z) = c0 - dC z tau / (1 + z tau) for complex z = (zr, zi).
fn sls(c0: f64, dc: f64, tau: f64, z: (f64, f64)) -> (f64, f64) {
    let (a, b) = (z.0 * tau, z.1 * tau); // z tau
    let (dr, di) = (1.0 + a, b); // 1 + z tau
    let den = dr * dr + di * di;
    // (a + i b) / (dr + i di)
    let (qr, qi) = ((a * dr + b * di) / den, (b * dr - a * di) / den);
    (c0 - dc * qr, -dc * qi)
}
