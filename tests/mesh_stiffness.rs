//! Pair and mesh stiffness of the paper pair: against ISO 6336-1 estimates, against the
//! crack limits (zero crack = healthy, monotone in severity, local to the cracked tooth).

#![allow(clippy::needless_range_loop)]

use tribogear::config::Config;
use tribogear::stiffness::mesh::MeshStiffness;

fn paper(severity: f64) -> MeshStiffness {
    MeshStiffness::from_config(&Config::paper(), severity).unwrap()
}

/// ISO 6336-1:2006 clause 9 (method B): theoretical single stiffness of a solid spur pair
/// c'_th = 1/q', q' = C1 + C2/z1 + C3/z2 (+ profile-shift terms, zero here), with
/// C1 = 0.04723, C2 = 0.15551, C3 = 0.25791 (mm um / N per mm face width); c' = c'_th C_M C_R C_B
/// with C_M = 0.8 (theory-to-measurement correction), C_R = 1 (solid blanks),
/// C_B = [1 + 0.5 (1.2 - h_fP/m)] [1 - 0.02 (20 - alpha)] = 0.975 for h_fP/m = 1.25;
/// mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25). Units N/(mm um) -> N/m: x b(mm) x 1e6.
fn iso6336(z1: f64, z2: f64, eps: f64, face_mm: f64) -> (f64, f64, f64) {
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2;
    let c_th = 1.0 / q;
    let c_single = c_th * 0.8 * 1.0 * (1.0 + 0.5 * (1.2 - 1.25));
    let to_n_per_m = face_mm * 1e6;
    (
        c_th * to_n_per_m,
        c_single * to_n_per_m,
        c_single * (0.75 * eps + 0.25) * to_n_per_m,
    )
}

#[test]
fn healthy_stiffness_against_iso6336() {
    let m = paper(0.0);
    let eps = m.pair.contact_ratio();
    let (c_th, c_single, c_mesh) = iso6336(42.0, 86.0, eps, 30.0);
    // hand check of the ISO numbers: q' = 0.0539316 -> c'_th = 18.542 N/(mm um).
    assert!((c_th / 30e6 - 18.542).abs() < 1e-3);
    let k_pitch = m.k_pair_hertz_n_per_m(m.pair.s_pitch_m, false).unwrap();
    let rev = m.revolution(256).unwrap();
    let mean = rev.stats().mean;
    // The potential-energy model (with Sainsot's foundation and the assumed bores) is known to
    // be softer than ISO's empirical c' (which includes C_M = 0.8 from measurements); accept
    // 25 % on the levels. The ratio mean/single is a purely geometric load-sharing check:
    // ISO's (0.75 eps + 0.25) = 1.584 must match within 5 %.
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        rel(k_pitch, c_single) < 0.25,
        "single: PE {k_pitch:e} vs ISO {c_single:e}"
    );
    assert!(
        rel(mean, c_mesh) < 0.25,
        "mesh: PE {mean:e} vs ISO {c_mesh:e}"
    );
    assert!(
        rel(mean / k_pitch, c_mesh / c_single) < 0.05,
        "ratio {} vs {}",
        mean / k_pitch,
        c_mesh / c_single
    );
    // and it is below ISO's theoretical (uncorrected, C_M = 1) single stiffness.
    assert!(k_pitch < c_th);
}

#[test]
fn independent_script_sanity_numbers() {
    // docs/physics.md section 4 (independent script, straight limit line, bores 15/30 mm):
    // healthy single-pair stiffness 3.54-3.56e8 N/m, mean mesh 5.74e8 N/m. Our foundation
    // and integration are derived separately, so allow 5 %.
    let m = paper(0.0);
    let k_pitch = m.k_pair_hertz_n_per_m(m.pair.s_pitch_m, false).unwrap();
    let mean = m.revolution(256).unwrap().stats().mean;
    assert!((k_pitch / 3.55e8 - 1.0).abs() < 0.05, "{k_pitch:e}");
    assert!((mean / 5.74e8 - 1.0).abs() < 0.05, "{mean:e}");
}

#[test]
fn zero_crack_is_healthy_and_crack_is_local_and_monotone() {
    let healthy = paper(0.0).revolution(64).unwrap();
    let zero = MeshStiffness::from_config(&Config::paper(), 0.0)
        .unwrap()
        .revolution(64)
        .unwrap();
    assert_eq!(healthy, zero);
    let mut prev = healthy.k_mesh_hertz_n_per_m.clone();
    for sev in [0.1, 0.3, 0.5, 0.7] {
        let rev = paper(sev).revolution(64).unwrap();
        for i in 0..rev.theta_rad.len() {
            let has_cracked_tooth = rev.pairs[i].iter().flatten().any(|p| p.pinion_tooth == 0);
            let k = rev.k_mesh_hertz_n_per_m[i];
            if has_cracked_tooth {
                assert!(k < prev[i], "severity {sev} sample {i}: {k} !< {}", prev[i]);
            } else {
                assert_eq!(
                    k, healthy.k_mesh_hertz_n_per_m[i],
                    "crack leaked to sample {i}"
                );
            }
        }
        prev = rev.k_mesh_hertz_n_per_m;
    }
}
