//! Healthy-tooth compliance: closed forms, an independent Cartesian integral of the beam
//! energies, both root branches, and sanity numbers for the paper pair.

use std::f64::consts::PI;
use tribogear::stiffness::quadrature::GaussLegendre;
use tribogear::stiffness::{
    hertz_stiffness_n_per_m, tooth_compliance, StiffnessError, ToothModel, ToothParams,
};

fn params(z: u32) -> ToothParams {
    ToothParams {
        teeth: z,
        ..ToothParams::paper_pinion()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Closed form: uniform cantilever of length l, bending l^3/(3EI) and shear 1.2 l/(GA),
/// integrated with the library's Gauss-Legendre rule.
#[test]
fn integrator_reproduces_uniform_cantilever() {
    let (e, nu, l_face): (f64, f64, f64) = (210e9, 0.3, 0.03);
    let g = e / (2.0 * (1.0 + nu));
    let (len, h): (f64, f64) = (5e-3, 2e-3);
    let i = (2.0 * h).powi(3) * l_face / 12.0;
    let a = 2.0 * h * l_face;
    let gl = GaussLegendre::new(8);
    let bend = gl.composite(|x| (len - x).powi(2) / (e * i), 0.0, len, 3);
    let shear = gl.integrate(|_| 1.2 / (g * a), 0.0, len);
    assert!(rel(bend, len.powi(3) / (3.0 * e * i)) < 1e-14);
    assert!(rel(shear, 1.2 * len / (g * a)) < 1e-14);
}

/// Closed form through the whole model: for Z <= 41 a contact at the base circle (roll 0)
/// loads only the straight flank below the base circle, a uniform cantilever of length
/// l = x_b - x_0, half thickness h_b = r_b sin(alpha_2), loaded at (x_b, h_b) with load angle
/// alpha_1 = -alpha_2. Then (F_b = cos a1, F_a = sin a1, M = F_b (l - xi) - F_a h_b):
/// 1/k_b = [c^2 l^3/3 - c s h_b l^2 + s^2 h_b^2 l]/(EI), 1/k_s = 1.2 c^2 l/(GA),
/// 1/k_a = s^2 l/(EA).
#[test]
fn base_circle_contact_is_a_uniform_cantilever() {
    for z in [20u32, 30, 41] {
        let p = params(z);
        let m = ToothModel::new(&p, None).unwrap();
        assert!(m.root_below_base());
        let (rmin, _) = m.roll_range_m();
        assert_eq!(rmin, 0.0);
        let c_model = m.compliance(0.0).unwrap();
        let rb = p.base_radius_m();
        let a2 = m.alpha2_rad();
        let hb = rb * a2.sin();
        let xb = rb * a2.cos();
        let x0 = (p.root_radius_m().powi(2) - hb * hb).sqrt();
        let l = xb - x0;
        let (e, nu, lf) = (p.youngs_pa, p.poisson, p.face_width_m);
        let i = (2.0 * hb).powi(3) * lf / 12.0;
        let a = 2.0 * hb * lf;
        let g = e / (2.0 * (1.0 + nu));
        let (s, c) = (-a2).sin_cos();
        let kb = (c * c * l.powi(3) / 3.0 - c * s * hb * l * l + s * s * hb * hb * l) / (e * i);
        let ks = 1.2 * c * c * l / (g * a);
        let ka = s * s * l / (e * a);
        assert!(rel(c_model.bending_m_per_n, kb) < 1e-12, "z={z}");
        assert!(rel(c_model.shear_m_per_n, ks) < 1e-12, "z={z}");
        assert!(rel(c_model.axial_m_per_n, ka) < 1e-12, "z={z}");
    }
}

/// Independent Cartesian reference for the beam energies of one healthy tooth: the flank is
/// built in polar form (half angle psi(r) = pi/(2Z) + inv(alpha_0) - inv(phi), r = r_b/cos phi),
/// the load angle is taken from the numerical profile normal at the contact, and
/// int M^2/(EI) + 1.2 F_b^2/(GA) + F_a^2/(EA) dx is integrated along the centre line (x).
/// Returns (bending, shear, axial) compliances.
fn cartesian_reference(p: &ToothParams, roll: f64) -> (f64, f64, f64) {
    let z = p.teeth as f64;
    let a0 = p.pressure_angle_rad;
    let inv = |a: f64| a.tan() - a;
    let rb = p.base_radius_m();
    let rf = p.root_radius_m();
    let (e, nu, lf) = (p.youngs_pa, p.poisson, p.face_width_m);
    let g = e / (2.0 * (1.0 + nu));
    let psi0 = PI / (2.0 * z) + inv(a0);
    // Point and derivative w.r.t. the pressure angle phi at radius r.
    let point = |phi: f64| {
        let r = rb / phi.cos();
        let th = psi0 - inv(phi);
        let drdphi = r * phi.tan();
        let dthdphi = -phi.tan().powi(2);
        let (x, y) = (r * th.cos(), r * th.sin());
        let dx = drdphi * th.cos() - r * th.sin() * dthdphi;
        let dy = drdphi * th.sin() + r * th.cos() * dthdphi;
        (x, y, dx, dy)
    };
    let phi_c = (roll / rb).atan();
    let (xc, yc, dxc, dyc) = point(phi_c);
    // Load along the profile normal into the tooth: direction (-sin a1, -cos a1) is
    // perpendicular to the tangent (dx, dy), so tan(a1) = -dy/dx.
    let a1 = (-dyc).atan2(dxc);
    let (s1, c1) = a1.sin_cos();
    let energy = |x: f64, y: f64| {
        let mm = c1 * (xc - x) - s1 * yc;
        let i = (2.0 * y).powi(3) * lf / 12.0;
        let a = 2.0 * y * lf;
        [
            mm * mm / (e * i),
            1.2 * c1 * c1 / (g * a),
            s1 * s1 / (e * a),
        ]
    };
    let gl = GaussLegendre::new(20);
    let mut acc = [0.0; 3];
    let phi_lo = if rf > rb { (rb / rf).acos() } else { 0.0 };
    let panels = 200;
    for k in 0..panels {
        let lo = phi_lo + (phi_c - phi_lo) * k as f64 / panels as f64;
        let hi = phi_lo + (phi_c - phi_lo) * (k + 1) as f64 / panels as f64;
        let v = gl.integrate_n(
            |phi| {
                let (x, y, dx, _) = point(phi);
                let en = energy(x, y);
                [en[0] * dx, en[1] * dx, en[2] * dx]
            },
            lo,
            hi,
        );
        for j in 0..3 {
            acc[j] += v[j];
        }
    }
    if rf < rb {
        // Straight flank parallel to the centre line below the base circle.
        let hb = rb * psi0.sin();
        let xb = rb * psi0.cos();
        let x0 = (rf * rf - hb * hb).sqrt();
        let v = gl.integrate_n(|x| energy(x, hb), x0, xb);
        for j in 0..3 {
            acc[j] += v[j];
        }
    }
    (acc[0], acc[1], acc[2])
}

#[test]
fn angle_form_matches_cartesian_integral_both_branches() {
    for z in [20u32, 30, 41, 42, 60, 86] {
        let p = params(z);
        let m = ToothModel::new(&p, None).unwrap();
        assert_eq!(m.root_below_base(), z <= 41, "z={z}");
        let (lo, hi) = m.roll_range_m();
        for i in 1..=8 {
            let roll = lo + (hi - lo) * i as f64 / 8.0;
            let c = m.compliance(roll).unwrap();
            let (b, s, a) = cartesian_reference(&p, roll);
            assert!(
                rel(c.bending_m_per_n, b) < 1e-9,
                "z={z} roll={roll} {} {b}",
                c.bending_m_per_n
            );
            assert!(rel(c.shear_m_per_n, s) < 1e-9, "z={z} roll={roll}");
            assert!(rel(c.axial_m_per_n, a) < 1e-9, "z={z} roll={roll}");
        }
    }
}

/// Tian's closed integrand (docs/physics.md section 2) integrated directly in the angle a, as a
/// second check of the algebra (bending, shear, axial) for Z >= 42.
#[test]
fn physics_md_tian_integrals_for_z42_and_z86() {
    for z in [42u32, 86] {
        let p = params(z);
        let m = ToothModel::new(&p, None).unwrap();
        let a2 = m.alpha2_rad();
        let af = m.root_flank_parameter_rad();
        let (e, nu, l) = (p.youngs_pa, p.poisson, p.face_width_m);
        let gl = GaussLegendre::new(20);
        let (lo, hi) = m.roll_range_m();
        for roll in [lo + 0.3 * (hi - lo), lo + 0.8 * (hi - lo)] {
            let a1 = m.load_angle_rad(roll);
            let (s1, c1) = a1.sin_cos();
            let den = |a: f64| a.sin() + (a2 - a) * a.cos();
            let kb = gl.composite(
                |a| {
                    3.0 * (1.0 + c1 * ((a2 - a) * a.sin() - a.cos())).powi(2) * (a2 - a) * a.cos()
                        / (2.0 * e * l * den(a).powi(3))
                },
                -a1,
                af,
                50,
            );
            let ks = gl.composite(
                |a| 1.2 * (1.0 + nu) * (a2 - a) * a.cos() * c1 * c1 / (e * l * den(a)),
                -a1,
                af,
                50,
            );
            let ka = gl.composite(
                |a| (a2 - a) * a.cos() * s1 * s1 / (2.0 * e * l * den(a)),
                -a1,
                af,
                50,
            );
            let c = m.compliance(roll).unwrap();
            assert!(rel(c.bending_m_per_n, kb) < 1e-9, "z={z}");
            assert!(rel(c.shear_m_per_n, ks) < 1e-11, "z={z}");
            assert!(rel(c.axial_m_per_n, ka) < 1e-11, "z={z}");
        }
    }
}

/// The tabulated evaluation equals a brute-force composite rule (convergence to 1e-8 and far
/// beyond), for both branches.
#[test]
fn quadrature_converged() {
    for z in [20u32, 30, 42, 86] {
        let m = ToothModel::new(&params(z), None).unwrap();
        let (lo, hi) = m.roll_range_m();
        for i in 0..=16 {
            let roll = lo + (hi - lo) * i as f64 / 16.0;
            let a = m.compliance(roll).unwrap();
            let b = m.compliance_direct(roll, 40, 60).unwrap();
            let c = m.compliance_direct(roll, 20, 30).unwrap();
            assert!(rel(a.total(), b.total()) < 1e-11, "z={z} roll={roll}");
            assert!((b.bending_m_per_n - c.bending_m_per_n).abs() < 1e-11 * b.total());
        }
    }
}

#[test]
fn load_angle_and_contact_geometry() {
    // alpha_1 = tan(alpha_c) - alpha_2; at the pitch point of the 42T pinion
    // alpha_c = alpha_0, so alpha_1 = tan 20deg - pi/84 - inv 20deg = 20deg - pi/84.
    let p = ToothParams::paper_pinion();
    let m = ToothModel::new(&p, None).unwrap();
    let s_pitch = p.pitch_radius_m() * p.pressure_angle_rad.sin();
    let a1 = m.load_angle_rad(s_pitch);
    assert!((a1 - (20f64.to_radians() - PI / 84.0)).abs() < 1e-15);
    // The flank point a = -alpha_1 lies on the pitch circle.
    let (x, y) = m.flank_point_m(-a1);
    assert!(rel((x * x + y * y).sqrt(), p.pitch_radius_m()) < 1e-14);
}

#[test]
fn hertz_stiffness_paper_value() {
    // docs/physics.md section 2: 5.437e9 N/m for E 210 GPa, nu 0.3, L 30 mm.
    let k = hertz_stiffness_n_per_m(210e9, 0.3, 0.03);
    assert!(rel(k, 5.437e9) < 1e-4, "{k}");
}

#[test]
fn outside_profile_and_bad_parameters_are_errors() {
    let p = ToothParams::paper_pinion();
    let m = ToothModel::new(&p, None).unwrap();
    let (lo, hi) = m.roll_range_m();
    // docs/physics.md section 1: s_E = 24.314 mm (pinion tip), root circle above base circle.
    assert!((hi - 24.314e-3).abs() < 1e-6);
    for bad in [lo - 1e-6, hi + 1e-6, f64::NAN, -1.0] {
        match m.compliance(bad) {
            Err(StiffnessError::OutsideProfile { min, max, .. }) => {
                assert_eq!((min, max), (lo, hi));
            }
            other => panic!("expected OutsideProfile for {bad}, got {other:?}"),
        }
    }
    assert!(m.compliance(lo).is_ok() && m.compliance(hi).is_ok());
    let bad_bore = ToothParams {
        bore_radius_m: 0.06,
        ..p
    };
    assert!(matches!(
        ToothModel::new(&bad_bore, None),
        Err(StiffnessError::InvalidParameter {
            name: "bore_radius_m",
            ..
        })
    ));
    let one_shot = tooth_compliance(&p, 17.956e-3, None).unwrap();
    assert_eq!(one_shot, m.compliance(17.956e-3).unwrap());
}

/// Paper pair (docs/physics.md sections 1 and 4).
struct Pair {
    pinion: ToothModel,
    gear: ToothModel,
    n1n2: f64,
    kh: f64,
}

impl Pair {
    fn new() -> Self {
        let pp = ToothParams::paper_pinion();
        let gp = ToothParams::paper_gear();
        Self {
            pinion: ToothModel::new(&pp, None).unwrap(),
            gear: ToothModel::new(&gp, None).unwrap(),
            n1n2: (pp.pitch_radius_m() + gp.pitch_radius_m()) * pp.pressure_angle_rad.sin(),
            kh: hertz_stiffness_n_per_m(pp.youngs_pa, pp.poisson, pp.face_width_m),
        }
    }
    fn k(&self, s: f64) -> f64 {
        let c = self.pinion.compliance(s).unwrap().total()
            + self.gear.compliance(self.n1n2 - s).unwrap().total()
            + 1.0 / self.kh;
        1.0 / c
    }
}

#[test]
fn paper_pair_contact_path() {
    // docs/physics.md section 1: N1N2 54.723 mm, s_A 11.185, s_E 24.314 mm.
    let pair = Pair::new();
    assert!((pair.n1n2 - 54.723e-3).abs() < 1e-6);
    let s_a = pair.n1n2 - pair.gear.roll_range_m().1;
    assert!((s_a - 11.185e-3).abs() < 1e-6, "{s_a}");
    assert!((pair.pinion.roll_range_m().1 - 24.314e-3).abs() < 1e-6);
}

/// Sanity against docs/physics.md section 4 (independent script, bores 15/30 mm): single-pair
/// stiffness 3.54-3.56e8 N/m in the single-contact zone, mean mesh stiffness 5.74e8 N/m.
/// This model gives 3.62-3.64e8 and 5.88e8 (about +2.4%). The difference is understood (see
/// `independent_script_assumptions_reproduce_physics_md`): that script evaluated theta_f with
/// the gear's addendum coefficient 1.0 in place of the rack addendum 1.25 and measured u_f from
/// the flank's root point instead of the root circle on the centre line. Tolerance here 3%.
#[test]
fn paper_pair_stiffness_sanity() {
    let pair = Pair::new();
    for s in [16.93e-3, 17.5e-3, 17.956e-3, 18.57e-3] {
        let k = pair.k(s);
        assert!(rel(k, 3.55e8) < 0.03, "s={s} k={k:e}");
    }
    let pb = PI * 2.5e-3 * 20f64.to_radians().cos();
    let s_a = pair.n1n2 - pair.gear.roll_range_m().1;
    let s_e = pair.pinion.roll_range_m().1;
    let n = 4000;
    let mut sum = 0.0;
    for i in 0..n {
        let s = s_a + pb * (i as f64 + 0.5) / n as f64;
        let mut k = pair.k(s);
        if s + pb <= s_e {
            k += pair.k(s + pb);
        }
        sum += k;
    }
    let mean = sum / n as f64;
    assert!(rel(mean, 5.74e8) < 0.03, "mean {mean:e}");
    // The fillet foundation dominates the tooth compliance here (docs/physics.md section 3).
    let c = pair.pinion.compliance(17.956e-3).unwrap();
    assert!(c.foundation_m_per_n > c.bending_m_per_n + c.shear_m_per_n + c.axial_m_per_n);
}

/// Smaller bore -> larger h_f; the foundation compliance must respond (k_f is sensitive to the
/// bore, docs/physics.md section 3) and the beam terms must not.
#[test]
fn bore_only_changes_foundation() {
    let p = ToothParams::paper_pinion();
    let q = ToothParams {
        bore_radius_m: 25e-3,
        ..p
    };
    let a = tooth_compliance(&p, 17.956e-3, None).unwrap();
    let b = tooth_compliance(&q, 17.956e-3, None).unwrap();
    assert_eq!(a.bending_m_per_n, b.bending_m_per_n);
    assert_eq!(a.shear_m_per_n, b.shear_m_per_n);
    assert!(a.foundation_m_per_n != b.foundation_m_per_n);
}

/// The docs/physics.md section 4 numbers are reproduced to 0.5% when the foundation term is
/// evaluated with that script's two assumptions: theta_f from docs/physics.md's formula with
/// h_a* = 1.0 (this crate derives it from the generating rack, whose addendum is the gear's
/// dedendum 1.25, see `fillet.rs`), and u_f measured from x_0 = X(a_f) (this crate: from r_f).
#[test]
fn independent_script_assumptions_reproduce_physics_md() {
    use tribogear::stiffness::fillet::{
        rack_tip_radius_coef, root_half_angle_rad, SainsotCoefficients,
    };
    let pair = Pair::new();
    let pp = ToothParams::paper_pinion();
    let gp = ToothParams::paper_gear();
    let kf = |m: &ToothModel, p: &ToothParams, roll: f64| {
        let a1 = m.load_angle_rad(roll);
        let rho = rack_tip_radius_coef(p.pressure_angle_rad, 0.25);
        let th = root_half_angle_rad(p.teeth, p.pressure_angle_rad, 1.0, rho);
        let rf = p.root_radius_m();
        let c = SainsotCoefficients::new(th, rf / p.bore_radius_m);
        let u = p.base_radius_m() / a1.cos() - m.root_section_x_m();
        c.compliance_m_per_n(a1, u, 2.0 * rf * th, p.youngs_pa, p.face_width_m)
    };
    let k = |s: f64| {
        let c = pair.pinion.compliance(s).unwrap().without_foundation()
            + pair
                .gear
                .compliance(pair.n1n2 - s)
                .unwrap()
                .without_foundation()
            + kf(&pair.pinion, &pp, s)
            + kf(&pair.gear, &gp, pair.n1n2 - s)
            + 1.0 / pair.kh;
        1.0 / c
    };
    for s in [16.93e-3, 17.956e-3, 18.57e-3] {
        let v = k(s);
        assert!(v > 3.535e8 && v < 3.565e8, "s={s} {v:e}");
    }
    let pb = PI * 2.5e-3 * 20f64.to_radians().cos();
    let s_a = pair.n1n2 - pair.gear.roll_range_m().1;
    let s_e = pair.pinion.roll_range_m().1;
    let n = 2000;
    let mut sum = 0.0;
    for i in 0..n {
        let s = s_a + pb * (i as f64 + 0.5) / n as f64;
        sum += k(s) + if s + pb <= s_e { k(s + pb) } else { 0.0 };
    }
    assert!(rel(sum / n as f64, 5.74e8) < 0.005, "{:e}", sum / n as f64);
}
