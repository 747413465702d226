//! Root crack on the pinion tooth: identity at severity 0, monotonicity, continuity across the
//! centre-line case switch, locality, validation, an independent integral of the reduced
//! section, and docs/physics.md section 4 sanity numbers.

use std::f64::consts::PI;
use tribogear::stiffness::quadrature::GaussLegendre;
use tribogear::stiffness::{
    hertz_stiffness_n_per_m, tooth_compliance, Crack, LimitLine, SeverityReference, StiffnessError,
    ToothModel, ToothParams,
};

const REFS: [SeverityReference; 2] = [
    SeverityReference::ThroughThickness,
    SeverityReference::CentreLine,
];
const LINES: [LimitLine; 5] = [
    LimitLine::ChenShao,
    LimitLine::Parabolic,
    LimitLine::Straight,
    LimitLine::Parallel,
    LimitLine::ParabolicToothTipVertex,
];

/// Contact points on the pinion's path of contact, s in [11.185, 24.314] mm (docs/physics.md 1),
/// both double-contact zones and the single-contact zone [16.93, 18.57] mm.
const S_POINTS: [f64; 7] = [
    11.2e-3, 13.0e-3, 15.0e-3, 16.93e-3, 17.956e-3, 18.57e-3, 24.3e-3,
];

fn pinion(crack: Option<Crack>) -> ToothModel {
    ToothModel::new(&ToothParams::paper_pinion(), crack).unwrap()
}

#[test]
fn severity_zero_is_bit_identical_to_healthy() {
    let healthy = pinion(None);
    for r in REFS {
        for ll in LINES {
            for fe in [true, false] {
                let c = Crack::new(0.0, r)
                    .with_limit_line(ll)
                    .with_foundation_effect(fe);
                let m = pinion(Some(c));
                assert!(m.crack_geometry().is_none());
                for s in S_POINTS {
                    assert_eq!(m.compliance(s).unwrap(), healthy.compliance(s).unwrap());
                }
            }
        }
    }
    let p = ToothParams::paper_pinion();
    let c = Crack::new(0.0, SeverityReference::ThroughThickness);
    assert_eq!(
        tooth_compliance(&p, 17.956e-3, Some(&c)).unwrap(),
        tooth_compliance(&p, 17.956e-3, None).unwrap()
    );
}

#[test]
fn compliance_strictly_increases_with_severity() {
    for r in REFS {
        let max = r.max_severity();
        for ll in LINES {
            // The parallel limit line runs out of material earlier past the centre line
            // (it cuts the tooth off near the tip); test it up to where it is valid.
            let mut prev: Option<Vec<(f64, f64)>> = None;
            for i in 0..=38 {
                let sev = max * i as f64 / 40.0;
                let m = match ToothModel::new(
                    &ToothParams::paper_pinion(),
                    Some(Crack::new(sev, r).with_limit_line(ll)),
                ) {
                    Ok(m) => m,
                    Err(StiffnessError::InvalidCrack { .. }) if ll == LimitLine::Parallel => break,
                    Err(e) => panic!("{r:?} {ll:?} {sev}: {e}"),
                };
                let cur: Vec<(f64, f64)> = S_POINTS
                    .iter()
                    .map(|&s| {
                        let c = m.compliance(s).unwrap();
                        (c.total(), c.without_foundation())
                    })
                    .collect();
                if let Some(p) = &prev {
                    for (k, (a, b)) in p.iter().zip(&cur).enumerate() {
                        assert!(b.0 > a.0, "{r:?} {ll:?} sev={sev} s={}", S_POINTS[k]);
                        assert!(b.1 > a.1, "{r:?} {ll:?} sev={sev} s={}", S_POINTS[k]);
                    }
                }
                prev = Some(cur);
            }
            assert!(prev.is_some());
        }
    }
}

#[test]
fn both_references_agree_and_centre_line_is_where_expected() {
    for sev in [0.1, 0.35, 0.5, 0.7, 0.9] {
        let tt = pinion(Some(Crack::new(sev, SeverityReference::ThroughThickness)));
        let cl = pinion(Some(Crack::new(2.0 * sev, SeverityReference::CentreLine)));
        assert_eq!(tt.crack_geometry(), cl.crack_geometry());
        for s in S_POINTS {
            assert_eq!(tt.compliance(s).unwrap(), cl.compliance(s).unwrap());
        }
    }
    let half = pinion(Some(Crack::new(0.5, SeverityReference::ThroughThickness)));
    let g = half.crack_geometry().unwrap();
    assert!(g.tip_y_m.abs() < 1e-18, "{}", g.tip_y_m);
    // q_max(centre line) = h_c / sin(pi/3) with h_c = 2.5802 mm (docs/physics.md section 4).
    assert!((g.depth_m - 2.5802e-3 / (PI / 3.0).sin()).abs() < 1e-7);
    let past = pinion(Some(Crack::new(0.7, SeverityReference::ThroughThickness)));
    assert!(past.crack_geometry().unwrap().past_centre_line());
    let below = pinion(Some(Crack::new(0.7, SeverityReference::CentreLine)));
    assert!(!below.crack_geometry().unwrap().past_centre_line());
}

#[test]
fn continuous_across_the_centre_line() {
    for ll in LINES {
        let at = |sev: f64| {
            pinion(Some(
                Crack::new(sev, SeverityReference::ThroughThickness).with_limit_line(ll),
            ))
        };
        let (lo, mid, hi) = (at(0.5 - 1e-9), at(0.5), at(0.5 + 1e-9));
        assert!(!lo.crack_geometry().unwrap().past_centre_line());
        assert!(hi.crack_geometry().unwrap().past_centre_line());
        for s in S_POINTS {
            let (a, b, c) = (
                lo.compliance(s).unwrap().total(),
                mid.compliance(s).unwrap().total(),
                hi.compliance(s).unwrap().total(),
            );
            assert!(a < b && b < c, "{ll:?} s={s}");
            assert!((c - a) / b < 1e-7, "{ll:?} s={s} jump {}", (c - a) / b);
        }
    }
}

#[test]
fn crack_affects_only_the_cracked_tooth() {
    let pp = ToothParams::paper_pinion();
    let gp = ToothParams::paper_gear();
    let crack = Crack::new(0.7, SeverityReference::ThroughThickness);
    let cracked = ToothModel::new(&pp, Some(crack)).unwrap();
    let neighbour = ToothModel::new(&pp, None).unwrap();
    let healthy = ToothModel::new(&pp, None).unwrap();
    let gear = ToothModel::new(&gp, None).unwrap();
    let gear_again = ToothModel::new(&gp, None).unwrap();
    let n1n2 = (pp.pitch_radius_m() + gp.pitch_radius_m()) * pp.pressure_angle_rad.sin();
    for s in S_POINTS {
        assert!(cracked.compliance(s).unwrap().total() > healthy.compliance(s).unwrap().total());
        assert_eq!(
            neighbour.compliance(s).unwrap(),
            healthy.compliance(s).unwrap()
        );
        assert_eq!(
            gear.compliance(n1n2 - s).unwrap(),
            gear_again.compliance(n1n2 - s).unwrap()
        );
    }
}

#[test]
fn invalid_cracks_are_rejected() {
    let p = ToothParams::paper_pinion();
    for (sev, r) in [
        (-0.1, SeverityReference::ThroughThickness),
        (1.0, SeverityReference::ThroughThickness),
        (1.5, SeverityReference::ThroughThickness),
        (2.0, SeverityReference::CentreLine),
        (f64::NAN, SeverityReference::CentreLine),
    ] {
        match ToothModel::new(&p, Some(Crack::new(sev, r))) {
            Err(StiffnessError::InvalidCrack { max, .. }) => assert_eq!(max, r.max_severity()),
            other => panic!("{sev} {r:?}: {other:?}"),
        }
    }
    let mut c = Crack::new(0.3, SeverityReference::ThroughThickness);
    c.angle_rad = 0.0;
    assert!(matches!(
        ToothModel::new(&p, Some(c)),
        Err(StiffnessError::InvalidCrackAngle { .. })
    ));
    // Everything the project needs (0..0.95 of the limit, both references) is accepted.
    for r in REFS {
        for i in 0..=19 {
            let sev = r.max_severity() * i as f64 / 20.0;
            assert!(
                ToothModel::new(&p, Some(Crack::new(sev, r))).is_ok(),
                "{r:?} {sev}"
            );
        }
    }
}

/// Independent integral of the reduced section, in Cartesian form along the centre line: the
/// flank from polar coordinates, the cracked side cut at the model's limit line
/// (`CrackGeometry::limit_y_m`), thickness `h + min(h, y_lim)`, plain composite rule with many
/// panels (no special care at the kink, so only ~1e-7 agreement is expected).
#[test]
fn reduced_section_matches_cartesian_integral() {
    for z in [30u32, 42] {
        let p = ToothParams {
            teeth: z,
            ..ToothParams::paper_pinion()
        };
        for (sev, ll) in [
            (0.3, LimitLine::ChenShao),
            (0.7, LimitLine::ChenShao),
            (0.3, LimitLine::Parabolic),
            (0.7, LimitLine::Parabolic),
            (0.6, LimitLine::ParabolicToothTipVertex),
            (0.7, LimitLine::Straight),
            (0.4, LimitLine::Parallel),
        ] {
            let m = ToothModel::new(
                &p,
                Some(Crack::new(sev, SeverityReference::ThroughThickness).with_limit_line(ll)),
            )
            .unwrap();
            let cg = *m.crack_geometry().unwrap();
            let inv = |a: f64| a.tan() - a;
            let rb = p.base_radius_m();
            let rf = p.root_radius_m();
            let (e, nu, lf) = (p.youngs_pa, p.poisson, p.face_width_m);
            let g = e / (2.0 * (1.0 + nu));
            let psi0 = PI / (2.0 * z as f64) + inv(p.pressure_angle_rad);
            let point = |phi: f64| {
                let r = rb / phi.cos();
                let th = psi0 - inv(phi);
                let dx = r * phi.tan() * th.cos() + r * th.sin() * phi.tan().powi(2);
                (r * th.cos(), r * th.sin(), dx)
            };
            let (lo, hi) = m.roll_range_m();
            for roll in [lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)] {
                let phi_c = (roll / rb).atan();
                let (xc, yc, _) = point(phi_c);
                let a1 = m.load_angle_rad(roll);
                let (s1, c1) = a1.sin_cos();
                let energy = |x: f64, h: f64| {
                    let t = h + h.min(cg.limit_y_m(x));
                    let mm = c1 * (xc - x) - s1 * yc;
                    [
                        12.0 * mm * mm / (e * t.powi(3) * lf),
                        1.2 * c1 * c1 / (g * t * lf),
                        s1 * s1 / (e * t * lf),
                    ]
                };
                let gl = GaussLegendre::new(4);
                let mut acc = [0.0; 3];
                let phi_lo = if rf > rb { (rb / rf).acos() } else { 0.0 };
                let panels = 20000;
                for k in 0..panels {
                    let a = phi_lo + (phi_c - phi_lo) * k as f64 / panels as f64;
                    let b = phi_lo + (phi_c - phi_lo) * (k + 1) as f64 / panels as f64;
                    let v = gl.integrate_n(
                        |phi| {
                            let (x, h, dx) = point(phi);
                            let en = energy(x, h);
                            [en[0] * dx, en[1] * dx, en[2] * dx]
                        },
                        a,
                        b,
                    );
                    for j in 0..3 {
                        acc[j] += v[j];
                    }
                }
                if rf < rb {
                    let hb = rb * psi0.sin();
                    let x0 = (rf * rf - hb * hb).sqrt();
                    let xb = rb * psi0.cos();
                    for k in 0..panels {
                        let a = x0 + (xb - x0) * k as f64 / panels as f64;
                        let b = x0 + (xb - x0) * (k + 1) as f64 / panels as f64;
                        let v = gl.integrate_n(|x| energy(x, hb), a, b);
                        for j in 0..3 {
                            acc[j] += v[j];
                        }
                    }
                }
                let c = m.compliance(roll).unwrap();
                let r = |a: f64, b: f64| (a - b).abs() / b;
                assert!(r(c.bending_m_per_n, acc[0]) < 1e-7, "z={z} {sev} {ll:?}");
                assert!(r(c.shear_m_per_n, acc[1]) < 1e-7, "z={z} {sev} {ll:?}");
                assert!(r(c.axial_m_per_n, acc[2]) < 1e-7, "z={z} {sev} {ll:?}");
                // And the tabulated evaluation equals the brute-force composite rule.
                let d = m.compliance_direct(roll, 30, 40).unwrap();
                assert!(r(c.total(), d.total()) < 1e-11);
            }
        }
    }
}

#[test]
fn foundation_terms_with_and_without_crack_effect() {
    let healthy = pinion(None);
    for sev in [0.2, 0.5, 0.8] {
        let with = pinion(Some(Crack::new(sev, SeverityReference::ThroughThickness)));
        let without = pinion(Some(
            Crack::new(sev, SeverityReference::ThroughThickness).with_foundation_effect(false),
        ));
        for s in S_POINTS {
            let h = healthy.compliance(s).unwrap();
            let a = with.compliance(s).unwrap();
            let b = without.compliance(s).unwrap();
            assert_eq!(b.foundation_m_per_n, h.foundation_m_per_n);
            assert!(
                a.foundation_m_per_n > h.foundation_m_per_n,
                "sev={sev} s={s}"
            );
            assert_eq!(a.bending_m_per_n, b.bending_m_per_n);
        }
    }
}

/// docs/physics.md section 4 (independent script: straight limit line, no crack effect on k_f,
/// bores 15/30 mm): at 70% "to the centre line" the single-contact-zone stiffness of the
/// cracked pair drops about 10% with k_f and about 26% without k_f. This model gives 10.1% and
/// 25.0% (mean over the single-contact zone [16.93, 18.57] mm).
#[test]
fn crack_sanity_against_physics_md() {
    let pp = ToothParams::paper_pinion();
    let gp = ToothParams::paper_gear();
    let healthy = ToothModel::new(&pp, None).unwrap();
    let cracked = ToothModel::new(
        &pp,
        Some(
            Crack::new(0.7, SeverityReference::CentreLine)
                .with_limit_line(LimitLine::Straight)
                .with_foundation_effect(false),
        ),
    )
    .unwrap();
    let gear = ToothModel::new(&gp, None).unwrap();
    let kh = hertz_stiffness_n_per_m(pp.youngs_pa, pp.poisson, pp.face_width_m);
    let n1n2 = (pp.pitch_radius_m() + gp.pitch_radius_m()) * pp.pressure_angle_rad.sin();
    let k = |m: &ToothModel, s: f64, with_kf: bool| {
        let (a, b) = (m.compliance(s).unwrap(), gear.compliance(n1n2 - s).unwrap());
        let c = if with_kf {
            a.total() + b.total()
        } else {
            a.without_foundation() + b.without_foundation()
        };
        1.0 / (c + 1.0 / kh)
    };
    let n = 40;
    let (mut d_with, mut d_without) = (0.0, 0.0);
    for i in 0..=n {
        let s = 16.93e-3 + (18.57e-3 - 16.93e-3) * i as f64 / n as f64;
        d_with += 1.0 - k(&cracked, s, true) / k(&healthy, s, true);
        d_without += 1.0 - k(&cracked, s, false) / k(&healthy, s, false);
    }
    d_with /= (n + 1) as f64;
    d_without /= (n + 1) as f64;
    assert!((d_with - 0.10).abs() < 0.015, "with k_f: {d_with}");
    assert!((d_without - 0.26).abs() < 0.02, "without k_f: {d_without}");
}

/// q -> 0+: the continuous limit lines give the healthy tooth back; Straight and
/// ParabolicToothTipVertex do not (their q -> 0 limit still cuts the concave flank), which is
/// documented in the crack module.
#[test]
fn vanishing_crack_limit() {
    let healthy = pinion(None);
    for ll in LINES {
        let m = pinion(Some(
            Crack::new(1e-9, SeverityReference::ThroughThickness).with_limit_line(ll),
        ));
        let worst = S_POINTS
            .iter()
            .map(|&s| {
                m.compliance(s).unwrap().total() / healthy.compliance(s).unwrap().total() - 1.0
            })
            .fold(0.0, f64::max);
        match ll {
            LimitLine::Straight | LimitLine::ParabolicToothTipVertex => {
                assert!(worst > 1e-3, "{ll:?} {worst}")
            }
            _ => assert!(worst < 1e-5, "{ll:?} {worst}"),
        }
    }
}

/// Monotonicity over the whole modelled flank (not only the paper pinion's active profile), for
/// both root branches, of the foundation term and of the total (catches a crack model that
/// stiffens k_f low on the flank).
#[test]
fn monotone_over_whole_flank_for_several_tooth_numbers() {
    for z in [20u32, 30, 42, 60, 86] {
        let p = ToothParams {
            teeth: z,
            ..ToothParams::paper_pinion()
        };
        let healthy = ToothModel::new(&p, None).unwrap();
        let (lo, hi) = healthy.roll_range_m();
        let rolls: Vec<f64> = (0..=40).map(|i| lo + (hi - lo) * i as f64 / 40.0).collect();
        let eval = |m: &ToothModel| -> Vec<(f64, f64)> {
            rolls
                .iter()
                .map(|&r| {
                    let c = m.compliance(r).unwrap();
                    (c.foundation_m_per_n, c.total())
                })
                .collect()
        };
        for ll in [
            LimitLine::Parabolic,
            LimitLine::ChenShao,
            LimitLine::Straight,
        ] {
            let mut prev = eval(&healthy);
            for k in 1..=24 {
                let sev = 0.04 * k as f64 - 0.01;
                let c = Crack::new(sev, SeverityReference::ThroughThickness).with_limit_line(ll);
                let cur = eval(&ToothModel::new(&p, Some(c)).unwrap());
                for (i, (a, b)) in prev.iter().zip(&cur).enumerate() {
                    assert!(b.0 > a.0, "z={z} {ll:?} sev={sev} roll={}", rolls[i]);
                    assert!(b.1 > a.1, "z={z} {ll:?} sev={sev} roll={}", rolls[i]);
                }
                prev = cur;
            }
        }
    }
}
