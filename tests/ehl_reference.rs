//! Closed-form references recomputed from their formulas (docs/physics.md section 5), including the
//! worked example quoted there (pitch point of the paper gear, pinion 200 N m, 1000 rpm).

use tribogear::ehl::reference::*;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// docs/physics.md example: M 3.92, L 16.2, b 134 um, p_h 641 MPa, Moes h_c 1.179 um,
/// D-H h_min 0.918 um. Recomputed here from the formulas; tolerances reflect the 3-4 digits given.
#[test]
fn physics_md_worked_example() {
    let e = 210e9 / (1.0 - 0.09);
    let rp = 17.956e-3; // paper pitch-point radius of curvature (docs/physics.md section 1)
    let rg = 54.723e-3 - rp;
    let r = rp * rg / (rp + rg);
    assert!(rel(r, 12.064e-3) < 1e-4);
    let f = 200.0 / 49.334e-3; // torque / base radius
    let w = f / 0.03;
    let omega = 2.0 * std::f64::consts::PI * 1000.0 / 60.0;
    let u_e = omega * rp; // rolling at the pitch point: u_p = u_g
    let g = dimensionless_groups(w, r, e, 0.1135, u_e, 19.95e-9);
    assert!(rel(g.m, 3.92) < 2e-3, "M {}", g.m);
    assert!(rel(g.l, 16.2) < 2e-3, "L {}", g.l);
    assert!(rel(hertz_half_width(w, r, e), 134e-6) < 5e-3);
    assert!(rel(hertz_pressure(w, r, e), 641e6) < 2e-3);
    assert!(
        rel(moes_central_film_m(&g, r), 1.179e-6) < 2e-3,
        "hc {}",
        moes_central_film_m(&g, r)
    );
    assert!(
        rel(dowson_higginson_min_film_m(&g, r), 0.918e-6) < 2e-3,
        "hmin {}",
        dowson_higginson_min_film_m(&g, r)
    );
    // docs/physics.md: Dowson-Toyoda and D-H "agree within 3%" for this gear (central vs central-ish)
    let dt = dowson_toyoda_central_film_m(&g, r);
    assert!(dt > 0.5e-6 && dt < 2e-6);
}

/// Moes fit asymptotes: rigid-isoviscous H = 3/M for M -> 0 with L = 0, elastic-isoviscous
/// 2.621 M^-1/5 for large M (Moes 1992 as quoted in docs/physics.md).
#[test]
fn moes_asymptotes() {
    assert!(rel(moes_central_h(1e-4, 1e-9), 3.0 / 1e-4) < 1e-3);
    assert!(rel(moes_central_h(1e4, 1e-9), 2.621 * 1e4f64.powf(-0.2)) < 2e-2);
}

/// Dry compliance closed form vs finite difference of the dry approach (both docs/physics.md / eq. 15);
/// the Hertz constant k_h = pi E' L/4 is the case x0 = e b/2.
#[test]
fn dry_compliance_closed_form() {
    let e = 230.77e9;
    let r = 12.064e-3;
    let lw = 0.03;
    let f = 10135.0;
    let x0 = 2e-3;
    let d = 1e-4;
    let h = |f: f64| dry_approach_m(f / lw, r, e, x0);
    let fd = (h(f * (1.0 + d)) - h(f * (1.0 - d))) / (2.0 * d * f);
    assert!(rel(dry_compliance_m_per_n(f, lw, r, e, x0), fd) < 1e-6);
    let b = hertz_half_width(f / lw, r, e);
    let kh = std::f64::consts::PI * e * lw / 4.0;
    let c = dry_compliance_m_per_n(f, lw, r, e, std::f64::consts::E * b / 2.0);
    assert!(rel(1.0 / c, kh) < 1e-9);
    // docs/physics.md section 2: k_h = 5.437e9 N/m for E = 210 GPa, nu = 0.3, L = 30 mm
    assert!(rel(kh, 5.437e9) < 1e-3, "k_h {kh}");
}
