//! Transient EHL (eq. 14 with the d(rho_e h)/dt term, backward Euler), squeeze response and
//! the quasi-static squeeze damping.

use tribogear::ehl::samples::gear_contact;
use tribogear::ehl::*;

/// Starting from the steady solution at 80% load and holding 100% load, the transient
/// solution converges to the steady 100% solution.
#[test]
fn constant_load_transient_converges_to_steady() {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let c1 = gear_contact(15e-3, 0.8 * 10135.0, 2400.0);
    let c2 = gear_contact(15e-3, 10135.0, 2400.0);
    let mut st = ws.solve_steady(&c1, &lub).unwrap().transient_state();
    // steady reference on the same grid (scaled by the 80% load's Hertz width)
    let steady2 = ws.solve_steady_on_state_grid(&c2, &lub, &st).unwrap();
    let dt = 1e-5; // ~ 1/(64 f_mesh) at 2400 rpm
    let mut last = None;
    for _ in 0..200 {
        let (sol, next) = ws.solve_transient(&c2, &lub, &st, dt).unwrap();
        st = next;
        last = Some(sol);
    }
    let sol = last.unwrap();
    assert!((st.time_s() - 200.0 * dt).abs() < 1e-12);
    assert!(
        (sol.h_c_m / steady2.h_c_m - 1.0).abs() < 1e-3,
        "h_c {} vs {}",
        sol.h_c_m,
        steady2.h_c_m
    );
    assert!((sol.h_min_m / steady2.h_min_m - 1.0).abs() < 1e-3);
    assert!(
        (sol.h0_m / steady2.h0_m - 1.0).abs() < 1e-5,
        "h0 {} vs {}",
        sol.h0_m,
        steady2.h0_m
    );
    assert!((sol.p_max_pa / steady2.p_max_pa - 1.0).abs() < 1e-3);
}

/// A load step gives a finite, delayed film response: the film change in the first step is
/// smaller than the full steady change, and it relaxes monotonically toward the new steady film.
#[test]
fn load_step_gives_finite_squeeze_response() {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let c1 = gear_contact(17.956e-3, 8000.0, 2400.0);
    let c2 = gear_contact(17.956e-3, 12000.0, 2400.0);
    let s1 = ws.solve_steady(&c1, &lub).unwrap();
    let mut st = s1.transient_state();
    let s2 = ws.solve_steady_on_state_grid(&c2, &lub, &st).unwrap();
    let dt = 2e-6;
    let mut hc = vec![s1.h_c_m];
    let mut h0 = vec![s1.h0_m];
    for _ in 0..150 {
        let (sol, next) = ws.solve_transient(&c2, &lub, &st, dt).unwrap();
        assert!(sol.p_pa.iter().all(|p| p.is_finite() && *p >= 0.0));
        hc.push(sol.h_c_m);
        h0.push(sol.h0_m);
        st = next;
    }
    let full = s2.h_c_m - s1.h_c_m; // negative: more load, thinner film
    assert!(full < 0.0);
    let first = hc[1] - hc[0];
    assert!(
        first.abs() < 0.5 * full.abs(),
        "first-step film change {first:e} vs full {full:e}"
    );
    // approach: h0 grows toward the new steady value, ends close to it
    assert!(h0[1] > h0[0]);
    assert!((h0.last().unwrap() / s2.h0_m - 1.0).abs() < 2e-3);
    assert!(
        (hc.last().unwrap() / s2.h_c_m - 1.0).abs() < 0.01,
        "{} vs {}",
        hc.last().unwrap(),
        s2.h_c_m
    );
}

/// Quasi-static squeeze damping c_sq = dF/d(dh0/dt) is positive and finite over a range of
/// conditions.
#[test]
fn squeeze_damping_positive_finite() {
    let lub = Lubricant::m1(5e6);
    let mut ws = EhlWorkspace::new(&SolverSettings::default()).unwrap();
    for &(s, f, rpm) in &[
        (17.956e-3, 10135.0, 2400.0),
        (12e-3, 3000.0, 1000.0),
        (24e-3, 25000.0, 300.0),
        (17.956e-3, 1000.0, 8000.0),
    ] {
        let sol = ws.solve_steady(&gear_contact(s, f, rpm), &lub).unwrap();
        let c = sol.squeeze_damping_n_s_per_m;
        assert!(
            c.is_finite() && c > 0.0 && c < 1e8,
            "c_sq {c} at s {s} F {f} rpm {rpm}"
        );
        assert!(sol.compliance_m_per_n > 0.0 && sol.compliance_m_per_n.is_finite());
    }
}

/// Consistency of c_sq with the transient solver: under a slow load ramp (quasi-static), the
/// approach lags the steady approach by dh0 = -c_sq (dF/dt)/k_c^2 (from F = F_s(h0) + c_sq dh0/dt).
#[test]
fn squeeze_damping_consistent_with_transient_ramp() {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let f0 = 9000.0;
    let f1 = 11000.0;
    let tr = 2e-3;
    let steps = 400;
    let dt = tr / steps as f64;
    let pos = 17.956e-3;
    let mut st = ws
        .solve_steady(&gear_contact(pos, f0, 2400.0), &lub)
        .unwrap()
        .transient_state();
    let st0 = st.clone();
    let mut sol = None;
    for k in 1..=steps {
        let f = f0 + (f1 - f0) * k as f64 / steps as f64;
        let (so, next) = ws
            .solve_transient(&gear_contact(pos, f, 2400.0), &lub, &st, dt)
            .unwrap();
        st = next;
        sol = Some(so);
    }
    let sol = sol.unwrap();
    let stdy = ws
        .solve_steady_on_state_grid(&gear_contact(pos, f1, 2400.0), &lub, &st0)
        .unwrap();
    let kc = 1.0 / stdy.compliance_m_per_n;
    let fdot = (f1 - f0) / tr;
    let lag = stdy.h0_m - sol.h0_m;
    let pred = stdy.squeeze_damping_n_s_per_m * fdot / (kc * kc);
    assert!(lag > 0.0, "lag {lag:e}");
    assert!(
        (lag / pred - 1.0).abs() < 0.03,
        "lag {lag:e} vs c_sq prediction {pred:e}"
    );
}

/// A tooth-pair load history from 10% to 300% of nominal and back (as over a mesh cycle),
/// with the contact position moving: the transient sequence regrids as the Hertz width changes
/// and stays converged; holding the final load it returns to the steady solution.
#[test]
fn large_load_history_with_regridding() {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let nominal = 500.0 / 49.334e-3;
    let mut st = ws
        .solve_steady(&gear_contact(14e-3, 0.1 * nominal, 2400.0), &lub)
        .unwrap()
        .transient_state();
    let b0 = st.reference_b_m();
    let dt = 1e-5;
    let steps = 120;
    let mut max_b_ratio: f64 = 1.0;
    for k in 1..=steps {
        let t = k as f64 / steps as f64;
        let f = nominal * (0.1 + 2.9 * (std::f64::consts::PI * t).sin().powi(2));
        let pos = 14e-3 + 6e-3 * t;
        let (sol, next) = ws
            .solve_transient(&gear_contact(pos, f, 2400.0), &lub, &st, dt)
            .unwrap();
        assert!(sol.h_min_m > 0.0 && sol.p_max_pa.is_finite());
        st = next;
        max_b_ratio = max_b_ratio.max(st.reference_b_m() / b0);
    }
    assert!(
        max_b_ratio > 2.0,
        "expected regridding, b ratio {max_b_ratio}"
    );
    let c_end = gear_contact(20e-3, nominal * 0.1, 2400.0);
    for _ in 0..200 {
        let (_, next) = ws.solve_transient(&c_end, &lub, &st, dt).unwrap();
        st = next;
    }
    let (sol, st2) = ws.solve_transient(&c_end, &lub, &st, dt).unwrap();
    let steady = ws.solve_steady_on_state_grid(&c_end, &lub, &st2).unwrap();
    assert!(
        (sol.h_c_m / steady.h_c_m - 1.0).abs() < 2e-3,
        "h_c {} vs {}",
        sol.h_c_m,
        steady.h_c_m
    );
    assert!(
        (sol.h0_m / steady.h0_m - 1.0).abs() < 1e-4,
        "h0 {} vs {}",
        sol.h0_m,
        steady.h0_m
    );
}

/// Transient tangent compliance (settings.sensitivities on): dh0/dF at the fixed previous time
/// level equals the central difference of two transient steps from the same previous state at
/// F (1 +- 0.1 %); the squeeze film makes the step stiffer than the steady contact.
#[test]
fn transient_tangent_compliance_matches_finite_difference() {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let s_off = SolverSettings {
        sensitivities: false,
        ..s
    };
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let mut ws_off = EhlWorkspace::new(&s_off).unwrap();
    let pos = 17.956e-3;
    let f = 10135.0;
    let steady = ws
        .solve_steady(&gear_contact(pos, f, 2400.0), &lub)
        .unwrap();
    let st = steady.transient_state();
    let dt = 1e-5;
    let f1 = 1.02 * f;
    let (sol, _) = ws
        .solve_transient(&gear_contact(pos, f1, 2400.0), &lub, &st, dt)
        .unwrap();
    assert!(sol.squeeze_damping_n_s_per_m.is_nan());
    let d = 1e-3;
    let mut h = [0.0; 2];
    for (k, sg) in [1.0, -1.0].iter().enumerate() {
        let c = gear_contact(pos, f1 * (1.0 + sg * d), 2400.0);
        let (so, _) = ws_off.solve_transient(&c, &lub, &st, dt).unwrap();
        assert!(so.compliance_m_per_n.is_nan());
        h[k] = so.h0_m;
    }
    let fd = (h[0] - h[1]) / (2.0 * d * f1);
    assert!(
        (sol.compliance_m_per_n / fd - 1.0).abs() < 2e-3,
        "tangent {} vs FD {fd}",
        sol.compliance_m_per_n
    );
    assert!(
        sol.compliance_m_per_n > 0.0 && sol.compliance_m_per_n < steady.compliance_m_per_n,
        "transient {} steady {}",
        sol.compliance_m_per_n,
        steady.compliance_m_per_n
    );
}
