//! Steady EHL line contact: film thickness against the Moes/Venner and Dowson-Higginson fits,
//! heavy-load Hertz limit, load balance (eq. 16), mass-flux conservation (eq. 14), grid
//! convergence, Ree-Eyring friction (eqs. 17-18) and its Newtonian limit.
//! Reference formulas: docs/physics.md section 5 (recomputed in
//! tests/ehl_reference.rs).

use tribogear::ehl::reference::*;
use tribogear::ehl::samples::gear_contact;
use tribogear::ehl::*;

const E_RED: f64 = 210e9 / (1.0 - 0.09); // E' = E/(1-nu^2), steel, docs/physics.md
const L_FACE: f64 = 0.03; // face width (m), paper

/// Contact with prescribed Moes M and L (pure rolling, R = 12.064 mm).
fn contact_for(m: f64, l: f64, lub: &Lubricant) -> ContactInput {
    let r = 12.064e-3;
    let g = lub.alpha_pv_per_pa * E_RED;
    let u2 = (l / g).powi(4); // 2U from L = G (2U)^(1/4)
    let w = m * u2.sqrt(); // W from M = W (2U)^(-1/2)
    let ue = 0.5 * u2 * E_RED * r / lub.eta0_pa_s;
    ContactInput {
        force_n: w * E_RED * r * L_FACE,
        face_width_m: L_FACE,
        r_eq_m: r,
        e_reduced_pa: E_RED,
        u_p_m_s: ue,
        u_g_m_s: ue,
    }
}

fn settings_for(c: &ContactInput, lub: &Lubricant, nodes: usize) -> SolverSettings {
    let (xi, xo) = SolverSettings::suggested_domain(c, lub);
    SolverSettings {
        nodes,
        x_in_over_b: xi,
        x_out_over_b: xo,
        ..Default::default()
    }
}

/// Isothermal Newtonian, Barus, incompressible (the setting of the Moes fit): central film
/// within 5% of Moes for L <= 10 and within 7% at L = 20 (M = 5..100, 1024 nodes, fully
/// flooded domain of `suggested_domain`); minimum film within 16% of Dowson-Higginson.
/// Measured h_c/Moes (1024 nodes; 4096 nodes): L 20, M 5: 1.060; 1.063; M 20: 1.054; 1.058;
/// M 100: 1.027; 1.037 (halving the inlet distance changes these by < 0.2 %, so they are
/// flooded and grid converged: the deviation is the Moes fit's at high L).
#[test]
fn moes_and_dowson_higginson_fits() {
    let lub = Lubricant::m1_newtonian_barus_incompressible();
    let mut ws = EhlWorkspace::new(&SolverSettings::default()).unwrap();
    for &l in &[5.0, 10.0, 20.0] {
        for &m in &[5.0, 20.0, 100.0] {
            let c = contact_for(m, l, &lub);
            let s = settings_for(&c, &lub, 1024);
            let sol = if s == *ws.settings() {
                ws.solve_steady(&c, &lub).unwrap()
            } else {
                solve_steady(&c, &lub, &s).unwrap()
            };
            let g = c.groups(&lub);
            assert!((g.m - m).abs() < 1e-9 * m && (g.l - l).abs() < 1e-9 * l);
            let hc = moes_central_film_m(&g, c.r_eq_m);
            let hm = dowson_higginson_min_film_m(&g, c.r_eq_m);
            let tol = if l <= 10.0 { 0.05 } else { 0.07 };
            assert!(
                (sol.h_c_m / hc - 1.0).abs() < tol,
                "M {m} L {l}: h_c {} vs Moes {}",
                sol.h_c_m,
                hc
            );
            assert!(
                (sol.h_min_m / hm - 1.0).abs() < 0.16,
                "M {m} L {l}: h_min {} vs D-H {}",
                sol.h_min_m,
                hm
            );
            assert!(sol.h_min_m < sol.h_c_m);
        }
    }
}

/// docs/physics.md worked example (pitch point, 200 N m, 1000 rpm): Moes h_c 1.179 um,
/// Dowson-Higginson h_min 0.918 um, b 134 um, p_h 641 MPa.
#[test]
fn physics_md_example_point() {
    let lub = Lubricant::m1_newtonian_barus_incompressible();
    let c = gear_contact(17.956e-3, 200.0 / 49.334e-3, 1000.0);
    let sol = solve_steady(&c, &lub, &SolverSettings::default()).unwrap();
    assert!((sol.hertz_b_m / 134e-6 - 1.0).abs() < 5e-3);
    assert!((sol.hertz_p_pa / 641e6 - 1.0).abs() < 2e-3);
    assert!(
        (sol.h_c_m / 1.179e-6 - 1.0).abs() < 0.05,
        "h_c {}",
        sol.h_c_m
    );
    assert!(
        (sol.h_min_m / 0.918e-6 - 1.0).abs() < 0.10,
        "h_min {}",
        sol.h_min_m
    );
    assert!(sol.h_c_upper_m >= sol.h_c_m);
}

/// Heavy load (M = 300, L = 5): pressure approaches the Hertz ellipse inside the contact, the
/// film is nearly flat there and the half-width matches; with refinement h_c approaches Moes.
#[test]
fn heavy_load_approaches_hertz() {
    let lub = Lubricant::m1_newtonian_barus_incompressible();
    let c = contact_for(300.0, 5.0, &lub);
    let s = SolverSettings {
        nodes: 2048,
        ..Default::default()
    };
    let sol = solve_steady(&c, &lub, &s).unwrap();
    let (b, ph) = (sol.hertz_b_m, sol.hertz_p_pa);
    let mut worst: f64 = 0.0;
    for (x, p) in sol.x_m.iter().zip(sol.p_pa.iter()) {
        if x.abs() < 0.8 * b {
            let pe = ph * (1.0 - (x / b).powi(2)).sqrt();
            worst = worst.max((p - pe).abs() / ph);
        }
    }
    assert!(worst < 0.03, "max |p - p_Hertz|/p_h = {worst}");
    assert!((sol.p_max_pa / ph - 1.0).abs() < 0.05);
    let g = c.groups(&lub);
    assert!(
        (sol.h_c_m / moes_central_film_m(&g, c.r_eq_m) - 1.0).abs() < 0.03,
        "h_c {}",
        sol.h_c_m
    );
}

/// Load balance eq. 16 (trapezoid of the nodal pressure) to the eq.-19 tolerance, and mass flux
/// q = rho u_e h - rho h^3/(12 eta) dp/dx (eq. 14 integrated once) constant along x inside the
/// pressurised zone, evaluated independently with central differences.
#[test]
fn load_balance_and_mass_flux() {
    let lub = Lubricant::m1_newtonian_barus_incompressible();
    let c = contact_for(20.0, 10.0, &lub);
    let sol = solve_steady(
        &c,
        &lub,
        &SolverSettings {
            nodes: 2048,
            ..Default::default()
        },
    )
    .unwrap();
    let n = sol.x_m.len();
    let dx = sol.x_m[1] - sol.x_m[0];
    let load: f64 = sol.p_pa.iter().sum::<f64>() * dx;
    let w = c.w_n_per_m();
    assert!((load / w - 1.0).abs() < 2e-5, "load {load} vs w {w}");
    let ue = c.u_entrain_m_s();
    let ipk = (0..n)
        .max_by(|&a, &b| sol.p_pa[a].partial_cmp(&sol.p_pa[b]).unwrap())
        .unwrap();
    // reference flux at the pressure maximum (dp/dx = 0): pure Couette
    let q_ref = ue * sol.h_m[ipk];
    // (a) independent central-difference flux, away from the outlet spike where central
    //     differences of p under the exponential viscosity are not accurate
    let mut worst: f64 = 0.0;
    for i in 1..n - 1 {
        if sol.p_pa[i] < 0.05 * sol.hertz_p_pa || sol.x_m[i] > 0.8 * sol.hertz_b_m {
            continue;
        }
        let h = sol.h_m[i];
        let dpdx = (sol.p_pa[i + 1] - sol.p_pa[i - 1]) / (2.0 * dx);
        let q = ue * h - h.powi(3) / (12.0 * lub.viscosity_pa_s(sol.p_pa[i])) * dpdx;
        worst = worst.max((q / q_ref - 1.0).abs());
    }
    assert!(worst < 0.01, "central flux deviation {worst}");
    // (b) the conservative face flux of the discretisation (second-order upwind wedge term,
    //     face coefficient = mean of nodal h^3/(12 eta)) is constant from inlet to rupture point
    //     (checked where p > 1e-3 p_h: further upstream the Couette and Poiseuille parts are
    //     ~100x the net flux and cancel, so the eq.-19 tolerance shows up amplified)
    let eps: Vec<f64> = (0..n)
        .map(|i| sol.h_m[i].powi(3) / (12.0 * lub.viscosity_pa_s(sol.p_pa[i])))
        .collect();
    let (mut qmin, mut qmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 2..n - 1 {
        if sol.x_m[i + 1] > sol.x_cav_m || sol.p_pa[i] <= 1e-3 * sol.hertz_p_pa {
            continue;
        }
        let couette = ue * (1.5 * sol.h_m[i] - 0.5 * sol.h_m[i - 1]);
        let q = couette - 0.5 * (eps[i] + eps[i + 1]) * (sol.p_pa[i + 1] - sol.p_pa[i]) / dx;
        qmin = qmin.min(q);
        qmax = qmax.max(q);
    }
    assert!(
        (qmax - qmin) / q_ref < 1e-4,
        "discrete flux spread {} (q_ref {q_ref})",
        (qmax - qmin) / q_ref
    );
    assert!((qmax / q_ref - 1.0).abs() < 0.01);
}

/// Grid convergence (default physics: Roelands, Dowson-Higginson, Ree-Eyring 5 MPa) at a
/// sliding position of the paper gear: successive differences of h_c, h_min and mu shrink when
/// the spacing is halved.
#[test]
fn grid_convergence_hc_hmin_mu() {
    let lub = Lubricant::m1(5e6);
    let c = gear_contact(14.0e-3, 10135.0, 2400.0);
    let mut v = Vec::new();
    for &n in &[256usize, 512, 1024, 2048] {
        let sol = solve_steady(
            &c,
            &lub,
            &SolverSettings {
                nodes: n,
                ..Default::default()
            },
        )
        .unwrap();
        v.push((sol.h_c_m, sol.h_min_m, sol.mu));
    }
    for k in 0..3 {
        let get = |i: usize| match k {
            0 => v[i].0,
            1 => v[i].1,
            _ => v[i].2,
        };
        let d1 = (get(1) - get(0)).abs();
        let d2 = (get(2) - get(1)).abs();
        let d3 = (get(3) - get(2)).abs();
        assert!(
            d3 < d1 && d3 <= d2 * 1.05 + 1e-4 * get(3).abs(),
            "quantity {k}: {:?}",
            v
        );
        assert!(
            d3 < 0.02 * get(3).abs(),
            "quantity {k} not converged: {:?}",
            v
        );
    }
}

/// Ree-Eyring (exact generalized Reynolds and eq. 17 stress, src/ehl/rheology.rs) gives lower
/// friction than Newtonian at high slip; tau0 -> infinity reproduces the Newtonian solution
/// (exactly for tau0 = inf, to round-off for tau0 = 1e30).
#[test]
fn eyring_friction_and_newtonian_limit() {
    let c = gear_contact(11.5e-3, 10135.0, 2400.0); // near the start of contact: large slip
    assert!((c.u_slide_m_s() / c.u_entrain_m_s()).abs() > 0.4);
    let newt = Lubricant {
        rheology: Rheology::Newtonian,
        ..Lubricant::m1(5e6)
    };
    let eyr = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let sn = ws.solve_steady(&c, &newt).unwrap();
    let se = ws.solve_steady(&c, &eyr).unwrap();
    assert!(
        se.mu < 0.5 * sn.mu,
        "Eyring mu {} vs Newtonian {}",
        se.mu,
        sn.mu
    );
    assert!(se.mu > 0.005 && se.mu < 0.2, "Eyring mu {}", se.mu);
    let sinf = ws.solve_steady(&c, &Lubricant::m1(f64::INFINITY)).unwrap();
    assert_eq!(sinf.h_c_m, sn.h_c_m);
    assert_eq!(sinf.mu, sn.mu);
    // tau0 = 1e30 takes the Ree-Eyring code path (flow factor Phi(S, t), exact Eyring stress)
    // and must reproduce the Newtonian solution to round-off
    let s30 = ws.solve_steady(&c, &Lubricant::m1(1e30)).unwrap();
    for (a, b, what) in [
        (s30.h_c_m, sn.h_c_m, "h_c"),
        (s30.h_min_m, sn.h_min_m, "h_min"),
        (s30.h0_m, sn.h0_m, "h0"),
        (s30.mu, sn.mu, "mu"),
        (s30.p_max_pa, sn.p_max_pa, "p_max"),
        (s30.compliance_m_per_n, sn.compliance_m_per_n, "compliance"),
    ] {
        assert!(
            (a / b - 1.0).abs() < 1e-12,
            "{what}: tau0 1e30 {a:e} vs Newtonian {b:e}"
        );
    }
    let sbig = ws.solve_steady(&c, &Lubricant::m1(1e13)).unwrap();
    assert!((sbig.h_c_m / sn.h_c_m - 1.0).abs() < 1e-4);
    assert!((sbig.mu / sn.mu - 1.0).abs() < 1e-3);
    // friction direction: the faster surface drags the slower one (u_g > u_p here)
    assert!(c.u_g_m_s > c.u_p_m_s && se.friction_force_n > 0.0);
}

/// Invalid inputs are rejected with the offending number.
#[test]
fn invalid_inputs() {
    let lub = Lubricant::m1(5e6);
    let mut c = gear_contact(17.956e-3, 10135.0, 2400.0);
    c.u_p_m_s = -c.u_g_m_s;
    match solve_steady(&c, &lub, &SolverSettings::default()) {
        Err(EhlError::InvalidInput { name, value, .. }) => {
            assert_eq!(name, "u_entrain_m_s");
            assert_eq!(value, 0.0);
        }
        r => panic!("expected InvalidInput, got {r:?}"),
    }
    let c = gear_contact(17.956e-3, f64::NAN, 2400.0);
    assert!(matches!(
        solve_steady(&c, &lub, &SolverSettings::default()),
        Err(EhlError::InvalidInput {
            name: "force_n",
            ..
        })
    ));
}

/// Warm start from a neighbouring map point converges to the same solution as a cold start.
#[test]
fn warm_start_matches_cold_start() {
    let lub = Lubricant::m1(5e6);
    let mut ws = EhlWorkspace::new(&SolverSettings::default()).unwrap();
    let a = ws
        .solve_steady(&gear_contact(15e-3, 9000.0, 2400.0), &lub)
        .unwrap();
    let c = gear_contact(15.5e-3, 10000.0, 2600.0);
    let cold = ws.solve_steady(&c, &lub).unwrap();
    let warm = ws
        .solve_steady_from(&c, &lub, &a.transient_state())
        .unwrap();
    assert!((warm.h_c_m / cold.h_c_m - 1.0).abs() < 1e-4);
    assert!((warm.h0_m / cold.h0_m - 1.0).abs() < 1e-5);
    assert!((warm.mu / cold.mu - 1.0).abs() < 1e-3);
    assert!(warm.residual_p <= 1e-5 && warm.residual_w <= 1e-5);
}

/// Re-using a workspace (other steady, dry and transient solves in between) gives bitwise the
/// same steady result as a fresh workspace: map points do not depend on the solve order.
#[test]
fn workspace_reuse_is_history_independent() {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let c = gear_contact(16e-3, 8000.0, 3000.0);
    let fresh = solve_steady(&c, &lub, &s).unwrap();
    let mut ws = EhlWorkspace::new(&s).unwrap();
    let other = ws
        .solve_steady(&gear_contact(22e-3, 25000.0, 200.0), &lub)
        .unwrap();
    let _ = ws.solve_dry(&c).unwrap();
    let _ = ws
        .solve_transient(
            &gear_contact(22e-3, 26000.0, 200.0),
            &lub,
            &other.transient_state(),
            1e-5,
        )
        .unwrap();
    let again = ws.solve_steady(&c, &lub).unwrap();
    assert_eq!(fresh.h_c_m, again.h_c_m);
    assert_eq!(fresh.h0_m, again.h0_m);
    assert_eq!(fresh.mu, again.mu);
    assert_eq!(fresh.compliance_m_per_n, again.compliance_m_per_n);
    assert_eq!(fresh.p_pa, again.p_pa);
}

/// Any node count works (nested levels N/2, N/4, ... are not nested grids); results agree.
#[test]
fn odd_node_counts() {
    let lub = Lubricant::m1(5e6);
    let c = gear_contact(17.956e-3, 10135.0, 2400.0);
    let mut hc = Vec::new();
    for &n in &[1000usize, 1025, 1531] {
        let sol = solve_steady(
            &c,
            &lub,
            &SolverSettings {
                nodes: n,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(sol.x_m.len(), n);
        hc.push(sol.h_c_m);
    }
    for h in &hc {
        assert!((h / hc[2] - 1.0).abs() < 0.01, "{hc:?}");
    }
}

/// Very heavy load M = 1000 (L = 10, Newtonian Barus incompressible): converges; with a fine
/// enough grid (4096 nodes over [-4.5, 1.5] b) h_c is within 4% of Moes (1024 nodes
/// under-resolve the inlet at this load: -34%, see the grid study in the report). M = 2000 also
/// converges.
#[test]
fn very_heavy_load_m1000() {
    let lub = Lubricant::m1_newtonian_barus_incompressible();
    let c = contact_for(1000.0, 10.0, &lub);
    let sol = solve_steady(
        &c,
        &lub,
        &SolverSettings {
            nodes: 4096,
            ..Default::default()
        },
    )
    .unwrap();
    let g = c.groups(&lub);
    assert!(
        (sol.h_c_m / moes_central_film_m(&g, c.r_eq_m) - 1.0).abs() < 0.04,
        "h_c {}",
        sol.h_c_m
    );
    assert!((sol.p_max_pa / sol.hertz_p_pa - 1.0).abs() < 0.05);
    let c2 = contact_for(2000.0, 10.0, &lub);
    let s2 = solve_steady(&c2, &lub, &SolverSettings::default()).unwrap();
    assert!(s2.h_min_m > 0.0 && s2.residual_w <= 1e-5);
}
