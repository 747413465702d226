//! Dry line contact with the EHL solver's elastic model: Hertz pressure and half-width
//! (b = sqrt(8wR/(pi E')), p_h = 2w/(pi b), docs/physics.md section 5) and the contact compliance of
//! eq. 9 against the closed form 1/k_c = (4/(pi E' L)) ln(2 x0/b) (docs/physics.md; re-derived in
//! src/ehl/reference.rs and checked in tests/ehl_reference.rs).

use tribogear::ehl::reference::*;
use tribogear::ehl::*;

const E_RED: f64 = 210e9 / (1.0 - 0.09);

fn contact(force: f64) -> ContactInput {
    ContactInput {
        force_n: force,
        face_width_m: 0.03,
        r_eq_m: 12.064e-3,
        e_reduced_pa: E_RED,
        u_p_m_s: 0.0,
        u_g_m_s: 0.0,
    }
}

#[test]
fn dry_matches_hertz_and_closed_form_compliance() {
    for &x0 in &[2e-3, 5e-3] {
        for &f in &[1000.0, 10135.0, 30000.0] {
            let c = contact(f);
            let s = SolverSettings {
                nodes: 1024,
                x0_m: x0,
                ..Default::default()
            };
            let d = solve_dry(&c, &s).unwrap();
            assert!(
                (d.p_max_pa / d.hertz_p_pa - 1.0).abs() < 0.01,
                "p_max {} vs {}",
                d.p_max_pa,
                d.hertz_p_pa
            );
            assert!(
                (d.half_width_m / d.hertz_b_m - 1.0).abs() < 0.01,
                "a {} vs b {}",
                d.half_width_m,
                d.hertz_b_m
            );
            let kc = dry_compliance_m_per_n(f, 0.03, c.r_eq_m, E_RED, x0);
            assert!(
                (d.compliance_m_per_n / kc - 1.0).abs() < 2e-3,
                "compliance {} vs {}",
                d.compliance_m_per_n,
                kc
            );
            let h0 = dry_approach_m(c.w_n_per_m(), c.r_eq_m, E_RED, x0);
            assert!((d.h0_m / h0 - 1.0).abs() < 2e-3, "h0 {} vs {}", d.h0_m, h0);
            // load balance and complementarity
            let dx = d.x_m[1] - d.x_m[0];
            let load: f64 = d.p_pa.iter().sum::<f64>() * dx;
            assert!((load / c.w_n_per_m() - 1.0).abs() < 1e-9);
            for (p, g) in d.p_pa.iter().zip(d.gap_m.iter()) {
                assert!(*p >= 0.0 && *g >= 0.0);
                assert!(*p == 0.0 || *g < 1e-3 * h0);
            }
        }
    }
}

/// x0 = e b/2 reproduces the constant Hertz stiffness k_h = pi E' L/4 (5.437e9 N/m,
/// docs/physics.md section 2) to within 1%.
#[test]
fn dry_hertz_special_case() {
    let f = 10135.0;
    let c = contact(f);
    let x0 = std::f64::consts::E * c.hertz_b_m() / 2.0;
    let d = solve_dry(
        &c,
        &SolverSettings {
            x0_m: x0,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        (1.0 / d.compliance_m_per_n / 5.437e9 - 1.0).abs() < 0.01,
        "k = {}",
        1.0 / d.compliance_m_per_n
    );
}

/// At heavy load the lubricated compliance dh0/dF (eq. 9, exact derivative of the discrete EHL
/// equations) approaches the dry one; at light load the film adds compliance.
#[test]
fn ehl_compliance_tends_to_dry_at_heavy_load() {
    let lub = Lubricant::m1(5e6);
    let wp = 2.0 * std::f64::consts::PI * 100.0 / 60.0;
    let rp = 17.956e-3;
    let rg = 54.723e-3 - rp;
    let c = ContactInput {
        force_n: 30000.0,
        face_width_m: 0.03,
        r_eq_m: rp * rg / (rp + rg),
        e_reduced_pa: E_RED,
        u_p_m_s: wp * rp,
        u_g_m_s: wp * 42.0 / 86.0 * rg,
    };
    let s = SolverSettings::default();
    let e = solve_steady(&c, &lub, &s).unwrap();
    let kc = dry_compliance_m_per_n(c.force_n, 0.03, c.r_eq_m, E_RED, s.x0_m);
    assert!(
        (e.compliance_m_per_n / kc - 1.0).abs() < 0.02,
        "EHL {} vs dry {}",
        e.compliance_m_per_n,
        kc
    );
    // finite-difference check of the EHL compliance (two extra solves at F(1 +- 1%))
    let mut cp = c;
    cp.force_n *= 1.01;
    let mut cm = c;
    cm.force_n *= 0.99;
    let hp = solve_steady(&cp, &lub, &s).unwrap().h0_m;
    let hm = solve_steady(&cm, &lub, &s).unwrap().h0_m;
    let fd = (hp - hm) / (0.02 * c.force_n);
    assert!(
        (e.compliance_m_per_n / fd - 1.0).abs() < 0.01,
        "analytic {} vs FD {}",
        e.compliance_m_per_n,
        fd
    );
}

/// At a light load (film not negligible against the deformation, M ~ 0.7) the analytic
/// compliance equals the finite difference of h0(F) on the same grid (fixed physical domain),
/// and exceeds the dry value.
#[test]
fn ehl_compliance_light_load_matches_finite_difference() {
    let lub = Lubricant::m1(5e6);
    let wp = 2.0 * std::f64::consts::PI * 6000.0 / 60.0;
    let (rp, rg) = (14e-3, 54.723e-3 - 14e-3);
    let c = ContactInput {
        force_n: 1500.0,
        face_width_m: 0.03,
        r_eq_m: rp * rg / (rp + rg),
        e_reduced_pa: E_RED,
        u_p_m_s: wp * rp,
        u_g_m_s: wp * 42.0 / 86.0 * rg,
    };
    let s = SolverSettings::default();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let e = ws.solve_steady(&c, &lub).unwrap();
    let st = e.transient_state();
    let d = 0.005;
    let mut cp = c;
    cp.force_n *= 1.0 + d;
    let mut cm = c;
    cm.force_n *= 1.0 - d;
    let hp = ws.solve_steady_on_state_grid(&cp, &lub, &st).unwrap().h0_m;
    let hm = ws.solve_steady_on_state_grid(&cm, &lub, &st).unwrap().h0_m;
    let fd = (hp - hm) / (2.0 * d * c.force_n);
    assert!(
        (e.compliance_m_per_n / fd - 1.0).abs() < 1e-3,
        "analytic {} vs FD {}",
        e.compliance_m_per_n,
        fd
    );
    let kc = dry_compliance_m_per_n(c.force_n, 0.03, c.r_eq_m, E_RED, s.x0_m);
    assert!(
        e.compliance_m_per_n > kc,
        "EHL {} dry {}",
        e.compliance_m_per_n,
        kc
    );
}

/// Along a load axis (as in a map, 100 N to 30 kN, each solve on its own grid): the compliance
/// (exact derivative of the discrete problem, no finite differences) stays within 0.1 % of the
/// closed form with a smooth (load-independent) ratio, and a central difference of the solved
/// h0(F) over +-0.5 % agrees with it within 0.1 %. Whatever the lubricated domain of the
/// workspace (the map widens it to hundreds of b at light load), the dry result is the same.
#[test]
fn dry_compliance_smooth_along_load_axis() {
    let x0 = 2e-3;
    let base = SolverSettings {
        nodes: 1025,
        x0_m: x0,
        ..Default::default()
    };
    let wide = SolverSettings {
        x_in_over_b: -300.0,
        x_out_over_b: 20.0,
        ..base
    };
    let mut ws = EhlWorkspace::new(&base).unwrap();
    let mut ws_wide = EhlWorkspace::new(&wide).unwrap();
    let mut ratios = Vec::new();
    for k in 0..25 {
        let f = 100.0 * (300.0f64).powf(k as f64 / 24.0);
        let c = contact(f);
        let d = ws.solve_dry(&c).unwrap();
        let dw = ws_wide.solve_dry(&c).unwrap();
        assert_eq!(d.h0_m, dw.h0_m);
        assert_eq!(d.compliance_m_per_n, dw.compliance_m_per_n);
        let kc = dry_compliance_m_per_n(f, 0.03, c.r_eq_m, E_RED, x0);
        ratios.push(d.compliance_m_per_n / kc);
        let e = 5e-3;
        let hp = ws.solve_dry(&contact(f * (1.0 + e))).unwrap().h0_m;
        let hm = ws.solve_dry(&contact(f * (1.0 - e))).unwrap().h0_m;
        let fd = (hp - hm) / (2.0 * e * f);
        assert!(
            (d.compliance_m_per_n / fd - 1.0).abs() < 1e-3,
            "F {f}: compliance {} vs FD of h0(F) {fd}",
            d.compliance_m_per_n
        );
    }
    for (k, r) in ratios.iter().enumerate() {
        assert!((r - 1.0).abs() < 1e-3, "load {k}: ratio to closed form {r}");
    }
    // smooth: second differences of the ratio along the (geometric) axis are tiny
    for w in ratios.windows(3) {
        assert!((w[0] - 2.0 * w[1] + w[2]).abs() < 1e-5, "{w:?}");
    }
}

/// The dry solve reports its real conjugate-gradient work: fewer iterations than the limit
/// (20 per node) and the final pressure criterion, above 0 and below the tolerance
/// `min(tol_p, 1e-8)`; the load balance to round-off. (Before, the residual was not reported
/// and `ehl --dry --json` printed 0.)
#[test]
fn dry_reports_iterations_and_residual() {
    for nodes in [200usize, 1024] {
        let s = SolverSettings {
            nodes,
            ..Default::default()
        };
        let tol = s.tol_p.min(1e-8);
        for f in [500.0, 10135.0] {
            let d = solve_dry(&contact(f), &s).unwrap();
            assert!(
                d.iterations > 3 && d.iterations < 20 * nodes,
                "{nodes} nodes, {f} N: {} iterations",
                d.iterations
            );
            assert!(
                d.residual_p > 0.0 && d.residual_p < tol,
                "{nodes} nodes, {f} N: residual_p {:e}",
                d.residual_p
            );
            assert!(d.residual_w < 1e-12, "residual_w {:e}", d.residual_w);
        }
    }
}
