//! The J_g question (Table 1 gives J_g = 4.77e-4 kg m^2; a solid 86-tooth disc of 7.2 kg has
//! about 4.2e-2, so 4.77e-2 may be intended), decided by the natural frequencies: the paper
//! (section 4, 2400 rpm, mesh 1680 Hz) sees a crack-induced frequency cluster in the DTE
//! spectrum in [4800, 5800] Hz that shifts slightly when lubrication softens the mesh.
//!
//! The DTE sees only modes that deflect the mesh: the measure used is the share of modal
//! strain energy in the mesh spring, `Mode::mesh_energy_fraction`. The x (off line of action)
//! modes have none and never appear in the DTE of the linear model.
//!
//! Run with `--nocapture` to print the tables. The assertions pin the qualitative facts the
//! recommendation rests on; if stiffness or config changes move them, this test says so.

use tribogear::config::Config;
use tribogear::dynamics::laws::plant_from_config;
use tribogear::dynamics::modes::{natural_modes, Modes};
use tribogear::geometry::GearPair;
use tribogear::stiffness::mesh::MeshStiffness;

const BAND_HZ: (f64, f64) = (4800.0, 5800.0);

fn modes(jg: f64, kb: f64, k_mesh: f64) -> Modes {
    let mut cfg = Config::paper();
    cfg.dynamics.inertia_gear_kg_m2 = jg;
    cfg.dynamics.bearing_stiffness_loa_n_per_m = kb;
    cfg.dynamics.bearing_stiffness_oloa_n_per_m = kb;
    let pair = GearPair::from_config(&cfg).unwrap();
    natural_modes(&plant_from_config(&cfg, &pair, k_mesh), k_mesh)
}

/// Elastic modes that deflect the mesh noticeably (visible in the DTE).
fn mesh_modes(m: &Modes) -> Vec<(f64, f64)> {
    m.mesh_modes(0.05)
        .map(|x| (x.frequency_hz, x.mesh_energy_fraction))
        .collect()
}

#[test]
fn gear_inertia_decided_by_the_4_8_to_5_8_khz_cluster() {
    let cfg = Config::paper();
    // configs/paper.toml adopted 4.77e-2 on the strength of this test
    assert_eq!(
        cfg.dynamics.inertia_gear_kg_m2, 4.77e-2,
        "config changed; revisit"
    );
    let healthy = MeshStiffness::from_config(&cfg, 0.0)
        .unwrap()
        .revolution(256)
        .unwrap()
        .stats();
    let cracked = MeshStiffness::from_config(&cfg, 0.7)
        .unwrap()
        .revolution(256)
        .unwrap()
        .stats();
    println!(
        "mesh stiffness: healthy mean {:.4e} min {:.4e} max {:.4e}; 70 % crack min {:.4e} N/m",
        healthy.mean, healthy.min, healthy.max, cracked.min
    );

    for jg in [4.77e-4, 4.77e-2] {
        for kb in [1.2e9, 1.5e9, 1.7e9] {
            let m = modes(jg, kb, healthy.mean);
            println!("\nJ_g = {jg:.2e} kg m^2, k_bearing = {kb:.1e} N/m (both directions)\n{m}");
        }
    }

    // Table value J_g = 4.77e-4: the only mesh-active elastic mode is the torsional one far
    // above the band, for every bearing stiffness and any mesh stiffness between the cracked
    // single-contact minimum and the double-contact maximum. In the band there is at most a
    // pinion bearing mode, which barely deflects the mesh (and so cannot shift with film
    // stiffness either).
    for kb in [1.2e9, 1.5e9, 1.7e9] {
        for k in [cracked.min, healthy.min, healthy.mean, healthy.max] {
            let m = modes(4.77e-4, kb, k);
            let mm = mesh_modes(&m);
            assert_eq!(mm.len(), 1, "{mm:?}");
            assert!(mm[0].0 > 9000.0, "{mm:?}");
            for x in m.in_band(BAND_HZ.0, BAND_HZ.1) {
                assert!(x.mesh_energy_fraction < 0.02, "{x:?}");
            }
        }
    }

    // J_g = 4.77e-2: the highest coupled mode carries most of the mesh energy and sweeps
    // through the band as the mesh stiffness varies over the revolution: at the project's
    // k_b = 1.5e9 it is at ~5.6 kHz in healthy single contact, ~5.0 kHz while the 70 %
    // cracked tooth carries the load alone, ~6.3 kHz at the mean stiffness.
    let top = |k: f64, kb: f64| {
        let m = modes(4.77e-2, kb, k);
        let x = m.modes.last().unwrap().clone();
        assert!(x.mesh_energy_fraction > 0.1, "{x:?}");
        x.frequency_hz
    };
    let kb = 1.5e9;
    let f_stc = top(healthy.min, kb);
    let f_crack = top(cracked.min, kb);
    let f_mean = top(healthy.mean, kb);
    println!("\nJ_g 4.77e-2, k_b 1.5e9: top mesh mode {f_crack:.0} Hz (cracked STC), {f_stc:.0} Hz (healthy STC), {f_mean:.0} Hz (mean)");
    assert!((BAND_HZ.0..=BAND_HZ.1).contains(&f_stc), "{f_stc}");
    assert!((BAND_HZ.0..=BAND_HZ.1).contains(&f_crack), "{f_crack}");
    assert!(f_mean > BAND_HZ.1 && f_mean < 6600.0, "{f_mean}");
    // Mesh-sensitive: 10 % softer mesh (film compliance) lowers it by a few percent.
    let f_soft = top(0.9 * healthy.mean, kb);
    assert!(f_soft < 0.98 * f_mean, "{f_soft} {f_mean}");
}
