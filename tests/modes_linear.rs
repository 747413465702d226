//! `dynamics::modes` against independent solutions of the same eigenproblem
//! `K phi = omega^2 M phi`: a cyclic Jacobi rotation solver written here, eigenvalue counting
//! by Sylvester's law of inertia (LDL^T of K - lambda M) with bisection, and closed forms.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use tribogear::config::Config;
use tribogear::dynamics::laws::plant_from_config;
use tribogear::dynamics::modes::{natural_modes, natural_modes_from_config, stiffness_matrix};
use tribogear::dynamics::samples::TwoDof;
use tribogear::dynamics::{Plant, NDOF};
use tribogear::geometry::GearPair;
use tribogear::stiffness::mesh::MeshStiffness;

type Mat = [[f64; NDOF]; NDOF];

fn paper_plant(jg: Option<f64>) -> (Plant, f64) {
    let mut cfg = Config::paper();
    if let Some(jg) = jg {
        cfg.dynamics.inertia_gear_kg_m2 = jg;
    }
    let pair = GearPair::from_config(&cfg).unwrap();
    let k = MeshStiffness::from_config(&cfg, 0.0)
        .unwrap()
        .revolution(256)
        .unwrap()
        .stats()
        .mean;
    (plant_from_config(&cfg, &pair, k), k)
}

/// A plant with no symmetry: distinct masses and bearing stiffnesses everywhere.
fn odd_plant() -> (Plant, f64) {
    let plant = Plant {
        m: [3.1e-3, 5.3e-2, 1.9, 7.7, 1.9, 7.7],
        c: [0.0; NDOF],
        k: [0.0, 0.0, 1.1e9, 1.9e9, 0.7e9, 2.3e9],
        f_ext: [0.0; NDOF],
        a: [0.0512, -0.1043, 1.0, -1.0, 0.0, 0.0],
    };
    (plant, 4.3e8)
}

/// Eigenvalues of the symmetric matrix `a` by cyclic Jacobi rotations (independent of
/// nalgebra), ascending.
fn jacobi_eigenvalues(mut a: Mat) -> [f64; NDOF] {
    for _sweep in 0..100 {
        let off: f64 = (0..NDOF)
            .flat_map(|i| (0..NDOF).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let diag: f64 = (0..NDOF).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-32 * diag {
            break;
        }
        for p in 0..NDOF {
            for q in p + 1..NDOF {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..NDOF {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..NDOF {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut ev: [f64; NDOF] = std::array::from_fn(|i| a[i][i]);
    ev.sort_by(f64::total_cmp);
    ev
}

fn scaled(plant: &Plant, k_mean: f64) -> Mat {
    let k = stiffness_matrix(plant, k_mean);
    std::array::from_fn(|i| std::array::from_fn(|j| k[i][j] / (plant.m[i] * plant.m[j]).sqrt()))
}

/// Number of eigenvalues of `K phi = lambda M phi` below `lambda`: the number of negative
/// pivots of an LDL^T factorisation of K - lambda M (Sylvester's law of inertia).
fn count_below(k: &Mat, m: &[f64; NDOF], lambda: f64) -> usize {
    let mut a: Mat = *k;
    for (i, row) in a.iter_mut().enumerate() {
        row[i] -= lambda * m[i];
    }
    let mut negatives = 0;
    for j in 0..NDOF {
        let d = a[j][j];
        if d < 0.0 {
            negatives += 1;
        }
        let d = if d == 0.0 { -1e-300 } else { d };
        for i in j + 1..NDOF {
            let l = a[i][j] / d;
            for c in j + 1..NDOF {
                a[i][c] -= l * a[j][c];
            }
        }
    }
    negatives
}

/// The `n`-th (0-based) eigenvalue of the generalized problem by bisection on the count.
fn bisect_eigenvalue(k: &Mat, m: &[f64; NDOF], n: usize, hi: f64) -> f64 {
    let (mut lo, mut hi) = (-1.0, hi);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if count_below(k, m, mid) > n {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-14 * hi.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

fn hz(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * PI)
}

#[test]
fn frequencies_match_jacobi_and_inertia_bisection() {
    for (name, (plant, k_mean)) in [
        ("paper J_g table", paper_plant(None)),
        ("paper J_g 4.77e-2", paper_plant(Some(4.77e-2))),
        ("odd", odd_plant()),
    ] {
        let modes = natural_modes(&plant, k_mean);
        let jac = jacobi_eigenvalues(scaled(&plant, k_mean));
        let kmat = stiffness_matrix(&plant, k_mean);
        let lam_max = jac[NDOF - 1];
        for i in 0..NDOF {
            let f = modes.frequencies_hz[i];
            let f_jac = hz(jac[i]);
            let f_bis = hz(bisect_eigenvalue(&kmat, &plant.m, i, 2.0 * lam_max));
            if modes.modes[i].rigid_body {
                assert_eq!(f, 0.0);
                assert!(f_jac < 1e-3 && f_bis < 1e-3, "{name}: {f_jac} {f_bis}");
            } else {
                assert!(
                    (f - f_jac).abs() <= 1e-9 * f,
                    "{name} mode {i}: {f} vs Jacobi {f_jac}"
                );
                assert!(
                    (f - f_bis).abs() <= 1e-7 * f,
                    "{name} mode {i}: {f} vs bisection {f_bis}"
                );
            }
        }
        // Ascending.
        assert!(modes.frequencies_hz.windows(2).all(|w| w[0] <= w[1]));
    }
}

#[test]
fn shapes_are_m_orthonormal_and_k_diagonal() {
    for (plant, k_mean) in [paper_plant(None), paper_plant(Some(4.77e-2)), odd_plant()] {
        let modes = natural_modes(&plant, k_mean);
        let k = stiffness_matrix(&plant, k_mean);
        let lam_max = modes
            .modes
            .iter()
            .map(|m| m.omega_squared)
            .fold(0.0, f64::max);
        for (i, pi) in modes.shapes.iter().enumerate() {
            for (j, pj) in modes.shapes.iter().enumerate() {
                let mij: f64 = (0..NDOF).map(|r| pi[r] * plant.m[r] * pj[r]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((mij - want).abs() < 1e-10, "phi_{i}^T M phi_{j} = {mij}");
                let kij: f64 = (0..NDOF)
                    .map(|r| (0..NDOF).map(|c| pi[r] * k[r][c] * pj[c]).sum::<f64>())
                    .sum();
                let want = if i == j {
                    modes.modes[i].omega_squared
                } else {
                    0.0
                };
                assert!(
                    (kij - want).abs() < 1e-10 * lam_max,
                    "phi_{i}^T K phi_{j} = {kij}, want {want}"
                );
            }
            // K phi = omega^2 M phi, component by component.
            let w2 = modes.modes[i].omega_squared;
            for r in 0..NDOF {
                let kphi: f64 = (0..NDOF).map(|c| k[r][c] * pi[c]).sum();
                let scale = lam_max * plant.m[r] * pi.iter().map(|x| x.abs()).fold(0.0, f64::max);
                assert!((kphi - w2 * plant.m[r] * pi[r]).abs() < 1e-10 * scale);
            }
            assert_eq!(modes.modes[i].shape, *pi);
        }
    }
}

#[test]
fn one_rigid_body_rotation_at_zero_hz() {
    for (plant, k_mean) in [paper_plant(None), paper_plant(Some(4.77e-2)), odd_plant()] {
        let modes = natural_modes(&plant, k_mean);
        let rigid: Vec<_> = modes.modes.iter().filter(|m| m.rigid_body).collect();
        assert_eq!(rigid.len(), 1);
        let r = rigid[0];
        assert!(std::ptr::eq(r, &modes.modes[0]), "rigid mode sorts first");
        assert_eq!(r.frequency_hz, 0.0);
        assert_eq!(r.mesh_energy_fraction, 0.0);
        let (rbp, rbg) = (plant.a[0], -plant.a[1]);
        let s = r.shape;
        // r_bp theta_p = r_bg theta_g, no bearing motion, mass-normalised, positive.
        assert!((rbp * s[0] - rbg * s[1]).abs() < 1e-9 * rbp * s[0].abs());
        assert!(s[0] > 0.0 && s[1] > 0.0);
        for &x in &s[2..] {
            assert!(x.abs() < 1e-9 * s[0], "{s:?}");
        }
        let norm = plant.m[0] * s[0] * s[0] + plant.m[1] * s[1] * s[1];
        assert!((norm - 1.0).abs() < 1e-12);
        // Closed form of the normalised rigid mode: theta_g = (r_bp/r_bg) theta_p.
        let theta_p = 1.0 / (plant.m[0] + plant.m[1] * (rbp / rbg).powi(2)).sqrt();
        assert!((s[0] - theta_p).abs() < 1e-9 * theta_p);
    }
}

#[test]
fn closed_forms_two_dof_torsion_and_translation() {
    let (jp, jg, rp, rg, k) = (2.69e-3, 4.77e-2, 0.0493, 0.1010, 5.87e8);
    let (mp, mg, kz, kx) = (1.7, 7.2, 1.5e9, 1.3e9);
    // Torsion only (mesh direction without z): rigid mode + sqrt(k (rp^2/Jp + rg^2/Jg)),
    // and the four bearing modes sqrt(k_i/m_i).
    let torsion = Plant {
        m: [jp, jg, mp, mg, mp, mg],
        c: [0.0; NDOF],
        k: [0.0, 0.0, kz, kz, kx, kx],
        f_ext: [0.0; NDOF],
        a: [rp, -rg, 0.0, 0.0, 0.0, 0.0],
    };
    let modes = natural_modes(&torsion, k);
    let f_t = (k * (rp * rp / jp + rg * rg / jg)).sqrt() / (2.0 * PI);
    let mut want = vec![
        0.0,
        f_t,
        (kz / mp).sqrt() / (2.0 * PI),
        (kz / mg).sqrt() / (2.0 * PI),
        (kx / mp).sqrt() / (2.0 * PI),
        (kx / mg).sqrt() / (2.0 * PI),
    ];
    want.sort_by(f64::total_cmp);
    for (f, w) in modes.frequencies_hz.iter().zip(&want) {
        assert!((f - w).abs() <= 1e-10 * w.max(1.0), "{f} vs {w}");
    }
    let tors = modes
        .modes
        .iter()
        .find(|m| (m.frequency_hz - f_t).abs() < 1e-6 * f_t)
        .unwrap();
    assert!((tors.mesh_energy_fraction - 1.0).abs() < 1e-12);
    // Anti-phase: J_p theta_p = -(rp/rg) ... momentum balance J_p th_p rg + J_g th_g rp = 0.
    let s = tors.shape;
    assert!((jp * s[0] * rg + jg * s[1] * rp).abs() < 1e-9 * jp * s[0].abs() * rg);

    // Translation only (mesh acts on z only): [[kz+k, -k], [-k, kz+k]] with masses Mp, Mg,
    // the closed form of `dynamics::samples::TwoDof`.
    let translation = Plant {
        a: [0.0, 0.0, 1.0, -1.0, 0.0, 0.0],
        k: [0.0, 0.0, kz, kz, kx, kx],
        ..torsion.clone()
    };
    let modes = natural_modes(&translation, k);
    let [w1, w2] = TwoDof {
        m1: mp,
        m2: mg,
        k1: kz,
        k2: kz,
        k,
    }
    .omega_squared()
    .map(|w2| w2.sqrt() / (2.0 * PI));
    let mut want = vec![
        0.0,
        0.0,
        w1,
        w2,
        (kx / mp).sqrt() / (2.0 * PI),
        (kx / mg).sqrt() / (2.0 * PI),
    ];
    want.sort_by(f64::total_cmp);
    // Two rigid rotations now (no rotation enters the mesh).
    assert_eq!(modes.modes.iter().filter(|m| m.rigid_body).count(), 2);
    for (f, w) in modes.frequencies_hz.iter().zip(&want) {
        assert!((f - w).abs() <= 1e-10 * w.max(1.0), "{f} vs {w}");
    }
}

#[test]
fn off_line_of_action_modes_are_pure_bearing_modes() {
    let (plant, k_mean) = paper_plant(None);
    let modes = natural_modes(&plant, k_mean);
    for (dof, mass) in [(4usize, plant.m[4]), (5, plant.m[5])] {
        let f = (plant.k[dof] / mass).sqrt() / (2.0 * PI);
        let m = modes
            .modes
            .iter()
            .find(|m| m.dominant_dof == ["x_p", "x_g"][dof - 4])
            .unwrap();
        assert!((m.frequency_hz - f).abs() < 1e-9 * f);
        assert_eq!(m.mesh_energy_fraction, 0.0);
        assert!((m.shape[dof] - 1.0 / mass.sqrt()).abs() < 1e-12);
    }
}

#[test]
fn from_config_and_serialisation() {
    let cfg = Config::paper();
    let modes = natural_modes_from_config(&cfg).unwrap();
    let (plant, k_mean) = paper_plant(None);
    // The config path uses cfg.stiffness.samples_per_mesh (256 in the paper config).
    assert_eq!(cfg.stiffness.samples_per_mesh, 256);
    assert_eq!(modes, natural_modes(&plant, k_mean));
    assert!(
        (5.5e8..6.3e8).contains(&modes.k_mean_n_per_m),
        "{}",
        modes.k_mean_n_per_m
    );
    let json = serde_json::to_value(&modes).unwrap();
    assert_eq!(json["frequencies_hz"].as_array().unwrap().len(), NDOF);
    assert_eq!(json["modes"][0]["rigid_body"], serde_json::json!(true));
    // rigid rotation r_bp theta_p = r_bg theta_g: with J_g = 4.77e-2 (configs/paper.toml's
    // decision) the gear holds most of its kinetic energy, J_g theta_g^2 > J_p theta_p^2
    assert_eq!(
        json["modes"][0]["dominant_dof"],
        serde_json::json!("theta_g")
    );
    let table = modes.to_string();
    assert!(
        table.contains("yes") && table.contains("theta_p"),
        "{table}"
    );
}
