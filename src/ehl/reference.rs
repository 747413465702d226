//! Closed-form reference results for line contacts: Hertz, Moes/Venner central film,
//! Dowson-Higginson minimum film, Dowson-Toyoda central film, dry contact compliance.
//! Sources: docs/physics.md section 5 (formulas re-derived and checked in
//! tests/ehl_reference.rs).

use std::f64::consts::PI;

/// Hertz half-width `b = sqrt(8 w R / (pi E'))` (m) for load per unit width `w` (N/m),
/// equivalent radius `R` (m) and `E' = E/(1-nu^2)` (two equal bodies; Pa).
pub fn hertz_half_width(w_n_per_m: f64, r_eq_m: f64, e_reduced_pa: f64) -> f64 {
    (8.0 * w_n_per_m * r_eq_m / (PI * e_reduced_pa)).sqrt()
}

/// Maximum Hertz pressure `p_h = 2 w / (pi b)` (Pa).
pub fn hertz_pressure(w_n_per_m: f64, r_eq_m: f64, e_reduced_pa: f64) -> f64 {
    2.0 * w_n_per_m / (PI * hertz_half_width(w_n_per_m, r_eq_m, e_reduced_pa))
}

/// Dimensionless groups of a line contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DimensionlessGroups {
    /// `W = w/(E' R)`
    pub w: f64,
    /// `U = eta0 u_e/(E' R)`
    pub u: f64,
    /// `G = alpha E'`
    pub g: f64,
    /// Moes load `M = W (2U)^(-1/2)`
    pub m: f64,
    /// Moes material `L = G (2U)^(1/4)`
    pub l: f64,
}

/// Groups `W, U, G, M, L` for load `w` (N/m), radius `R` (m), `E'` (Pa), `eta0` (Pa s),
/// entrainment speed `u_e = (u_1 + u_2)/2` (m/s) and pressure-viscosity coefficient (1/Pa).
pub fn dimensionless_groups(
    w_n_per_m: f64,
    r_eq_m: f64,
    e_reduced_pa: f64,
    eta0_pa_s: f64,
    u_e_m_s: f64,
    alpha_per_pa: f64,
) -> DimensionlessGroups {
    let w = w_n_per_m / (e_reduced_pa * r_eq_m);
    let u = eta0_pa_s * u_e_m_s / (e_reduced_pa * r_eq_m);
    let g = alpha_per_pa * e_reduced_pa;
    DimensionlessGroups {
        w,
        u,
        g,
        m: w * (2.0 * u).powf(-0.5),
        l: g * (2.0 * u).powf(0.25),
    }
}

/// Moes/Venner fit of the dimensionless central film `H_c = (h_c/R)(2U)^(-1/2)` of an
/// isothermal Newtonian line contact (docs/physics.md section 5).
pub fn moes_central_h(m: f64, l: f64) -> f64 {
    let h_ri = 3.0 / m;
    let h_ei = 2.621 * m.powf(-0.2);
    let h_rp = 1.287 * l.powf(2.0 / 3.0);
    let h_ep = 1.311 * m.powf(-0.125) * l.powf(0.75);
    let s = (7.0 + 8.0 * (-2.0 * h_ei / h_ri).exp()) / 5.0;
    let a = (h_ri.powf(7.0 / 3.0) + h_ei.powf(7.0 / 3.0)).powf(3.0 * s / 7.0);
    let b = (h_rp.powf(-3.5) + h_ep.powf(-3.5)).powf(-2.0 * s / 7.0);
    (a + b).powf(1.0 / s)
}

/// Moes/Venner central film thickness (m).
pub fn moes_central_film_m(g: &DimensionlessGroups, r_eq_m: f64) -> f64 {
    moes_central_h(g.m, g.l) * r_eq_m * (2.0 * g.u).sqrt()
}

/// Dowson-Higginson minimum film `h_min = 2.65 R U^0.7 G^0.54 W^-0.13` (m).
pub fn dowson_higginson_min_film_m(g: &DimensionlessGroups, r_eq_m: f64) -> f64 {
    2.65 * r_eq_m * g.u.powf(0.7) * g.g.powf(0.54) * g.w.powf(-0.13)
}

/// Dowson-Toyoda central film `h_c = 3.06 R G^0.56 U^0.69 W^-0.10` (m).
pub fn dowson_toyoda_central_film_m(g: &DimensionlessGroups, r_eq_m: f64) -> f64 {
    3.06 * r_eq_m * g.g.powf(0.56) * g.u.powf(0.69) * g.w.powf(-0.10)
}

/// Dry line-contact compliance per unit force (m/N) with the log-kernel reference length `x0`
/// (paper eq. 15): `dh0/dF = (4/(pi E' L)) ln(2 x0 / b)`. Derived from the Hertz pressure:
/// inside the contact the deformed gap is flat and `h0 = (4w/(pi E'))(ln(2x0/b) + 1/2)`.
pub fn dry_compliance_m_per_n(
    force_n: f64,
    face_width_m: f64,
    r_eq_m: f64,
    e_reduced_pa: f64,
    x0_m: f64,
) -> f64 {
    let w = force_n / face_width_m;
    let b = hertz_half_width(w, r_eq_m, e_reduced_pa);
    4.0 / (PI * e_reduced_pa * face_width_m) * (2.0 * x0_m / b).ln()
}

/// Dry rigid-body approach `h0 = (4w/(pi E'))(ln(2x0/b) + 1/2)` (m) of paper eq. 15.
pub fn dry_approach_m(w_n_per_m: f64, r_eq_m: f64, e_reduced_pa: f64, x0_m: f64) -> f64 {
    let b = hertz_half_width(w_n_per_m, r_eq_m, e_reduced_pa);
    4.0 * w_n_per_m / (PI * e_reduced_pa) * ((2.0 * x0_m / b).ln() + 0.5)
}
