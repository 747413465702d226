//! Gear geometry against closed forms for the paper pair (42/86, m = 2.5 mm, 20 deg,
//! standard rack 1.0/1.25). Reference values: docs/physics.md section 1,
//! re-derived by hand from r = mZ/2, r_b = r cos(a0), r_a = r + m, N1N2 = a sin(a0),
//! s_A = N1N2 - sqrt(r_ag^2 - r_bg^2), s_E = sqrt(r_ap^2 - r_bp^2), p_b = pi m cos(a0).

use std::f64::consts::PI;
use tribogear::config::Config;
use tribogear::geometry::{rpm_to_rad_s, ContactZone, GearPair};

fn paper() -> GearPair {
    GearPair::from_config(&Config::paper()).unwrap()
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tol {tol})");
}

#[test]
fn paper_pair_line_of_action_and_contact_ratio() {
    let g = paper();
    // docs/physics.md section 1: N1N2 = 54.723 mm, s_A = 11.185, s_P = 17.956, s_E = 24.314 mm,
    // p_b = 7.380 mm, eps = 1.7789 (all quoted to the last digit shown).
    close(g.n1n2_m * 1e3, 54.723, 5e-4, "N1N2");
    close(g.s_start_m * 1e3, 11.185, 5e-4, "s_A");
    close(g.s_pitch_m * 1e3, 17.956, 5e-4, "s_P");
    close(g.s_end_m * 1e3, 24.314, 5e-4, "s_E");
    close(g.base_pitch_m * 1e3, 7.380, 5e-4, "p_b");
    close(g.contact_ratio(), 1.7789, 5e-5, "contact ratio");
    // single-contact zone [16.93, 18.57] mm; the pitch point lies inside it.
    let (lo, hi) = g.single_zone_m();
    close(lo * 1e3, 16.93, 5e-3, "single zone start");
    close(hi * 1e3, 18.57, 5e-3, "single zone end");
    assert_eq!(g.zone(g.s_pitch_m).unwrap(), ContactZone::Single);
    assert_eq!(g.zone(12e-3).unwrap(), ContactZone::Double);
    assert_eq!(g.zone(24e-3).unwrap(), ContactZone::Double);
    assert!(g.zone(25e-3).is_err());
    // pitch point closed forms: s_P = r_p sin(a0) and R = 12.064 mm.
    close(
        g.s_pitch_m,
        g.pinion.pitch_m * 20f64.to_radians().sin(),
        1e-15,
        "s_P = r_p sin a0",
    );
    let k = g.kinematics(g.s_pitch_m, 1.0);
    close(k.r_eq_m * 1e3, 12.064, 5e-4, "R at pitch");
    // radii: r_bp = 49.334 mm, r_f = 49.375 mm, both gears root-above-base (Z >= 42).
    close(g.pinion.base_m * 1e3, 49.334, 5e-4, "r_bp");
    close(g.pinion.root_m * 1e3, 49.375, 1e-9, "r_fp");
    assert!(!g.pinion.root_below_base() && !g.gear.root_below_base());
}

#[test]
fn root_below_base_branch_is_detected() {
    // r_f > r_b exactly when Z >= 42 for the 20 deg rack with h_f* = 1.25 (docs/physics.md s.1):
    // r_f - r_b = m (Z/2 (1 - cos a0) - 1.25), zero at Z = 2.5/(1 - cos 20deg) = 41.45.
    let g41 = GearPair::new(41, 86, 2.5e-3, 20f64.to_radians(), 1.0, 1.25).unwrap();
    let g42 = GearPair::new(42, 86, 2.5e-3, 20f64.to_radians(), 1.0, 1.25).unwrap();
    assert!(g41.pinion.root_below_base());
    assert!(!g42.pinion.root_below_base());
    // Z = 20 pinion: still a valid mesh (no interference for 20 deg, Z >= 18 against 86).
    let g20 = GearPair::new(20, 86, 2.5e-3, 20f64.to_radians(), 1.0, 1.25).unwrap();
    assert!(g20.pinion.root_below_base());
    assert!(g20.contact_ratio() > 1.0);
    // Z = 10 against 86 interferes (gear tip reaches below the pinion base tangency).
    assert!(GearPair::new(10, 86, 2.5e-3, 20f64.to_radians(), 1.0, 1.25).is_err());
}

#[test]
fn kinematics_pure_rolling_at_pitch_and_sliding_reverses() {
    let g = paper();
    let w = rpm_to_rad_s(2400.0);
    close(w, 2.0 * PI * 40.0, 1e-12, "2400 rpm = 40 Hz");
    let k = g.kinematics(g.s_pitch_m, w);
    // At the pitch point both surfaces roll at omega_p r_p sin(a0).
    close(k.u_slide_m_s, 0.0, 1e-12, "no sliding at pitch");
    close(
        k.u_pinion_m_s,
        w * g.pinion.pitch_m * 20f64.to_radians().sin(),
        1e-12,
        "u_p at pitch",
    );
    let before = g.kinematics(g.s_start_m, w);
    let after = g.kinematics(g.s_end_m, w);
    assert!(before.u_slide_m_s < 0.0 && after.u_slide_m_s > 0.0);
    // radii of curvature add up to N1N2 everywhere
    close(
        before.rho_pinion_m + before.rho_gear_m,
        g.n1n2_m,
        1e-15,
        "rho sum",
    );
}

#[test]
fn contact_pairs_follow_the_zones_over_a_revolution() {
    let g = paper();
    let n = 42 * 400;
    let mut single = 0usize;
    for i in 0..n {
        let th = 2.0 * PI * (i as f64 + 0.5) / n as f64;
        let p = g.pairs_in_contact(th);
        let first = p[0].expect("always one pair in contact");
        match p[1] {
            Some(second) => {
                assert_eq!(g.zone(first.s_m).unwrap(), ContactZone::Double);
                assert_eq!(g.zone(second.s_m).unwrap(), ContactZone::Double);
            }
            None => {
                single += 1;
                assert_eq!(g.zone(first.s_m).unwrap(), ContactZone::Single);
            }
        }
    }
    // fraction of time in single contact = 2 - eps (for 1 <= eps < 2).
    close(
        single as f64 / n as f64,
        2.0 - g.contact_ratio(),
        2.0 / 400.0,
        "single fraction",
    );
    // each pinion tooth is in contact for exactly eps mesh periods per revolution
    let tooth0 = (0..n)
        .filter(|i| {
            let th = 2.0 * PI * (*i as f64 + 0.5) / n as f64;
            g.pairs_in_contact(th)
                .iter()
                .flatten()
                .any(|p| p.pinion_tooth == 0)
        })
        .count();
    close(
        tooth0 as f64 / n as f64 * 42.0,
        g.contact_ratio(),
        42.0 * 2.0 / n as f64,
        "engagement",
    );
}
