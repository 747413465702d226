//! The offline stage on the tiny configuration: HDF5 round trip, grid values equal direct
//! solver calls, exact reproduction of linear fields, shards merging bit for bit, and clear
//! errors for truncated, foreign and mismatched maps.

use tribogear::config::Config;
use tribogear::contact::{lubricant, settings_for, solver_settings, GearContact};
use tribogear::ehl::EhlWorkspace;
use tribogear::geometry::GearPair;
use tribogear::maps::store::{ContactMap, MapError};
use tribogear::maps::MapLookup;

fn tiny() -> Config {
    Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap()
}

fn build(cfg: &Config, indices: Option<Vec<usize>>) -> ContactMap {
    ContactMap::build_in_memory(cfg, indices.as_deref()).unwrap()
}

#[test]
fn round_trip_and_grid_points_equal_direct_solves() {
    let cfg = tiny();
    let map = build(&cfg, None);
    map.require_complete().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.h5");
    map.write(&path).unwrap();
    let back = ContactMap::read(&path).unwrap();
    assert_eq!(
        back, map,
        "every array and attribute survives the round trip"
    );
    // direct solver calls at grid points, with the domain rule of the map builder
    let pair = GearPair::from_config(&cfg).unwrap();
    let gc = GearContact::new(&cfg, &pair);
    let lub = lubricant(&cfg);
    let base = solver_settings(&cfg);
    let g = &map.grid;
    for idx in [0, 7, g.contact_points() / 2, g.contact_points() - 1] {
        let (i, j, k) = g.unflat(idx);
        let c = gc.input(g.loads_n[j], g.positions_m[k], g.speeds_rpm[i]);
        let s = settings_for(&base, &c, &lub);
        let mut ws = EhlWorkspace::new(&s).unwrap();
        let sol = ws.solve_steady(&c, &lub).unwrap();
        assert_eq!(map.tdc[0][idx], sol.h0_m);
        assert_eq!(map.tdc[2][idx], sol.h_c_m);
        // the map holds the signed friction coefficient; its magnitude is eq. 18's mu
        assert_eq!(map.tdc[5][idx], sol.friction_force_n / c.force_n);
        assert!((map.tdc[5][idx].abs() - sol.mu).abs() <= 1e-12 * sol.mu.max(1e-6));
        let dry = ws.solve_dry(&c).unwrap();
        assert_eq!(map.ddc[0][j * g.positions_m.len() + k], dry.h0_m);
        // and the lookup returns the node values exactly at the node
        let l = MapLookup::new(&map, g.speeds_rpm[i], true, false).unwrap();
        let x = l.sample(g.loads_n[j], g.positions_m[k]).unwrap();
        assert!((x.h0_m - sol.h0_m).abs() <= 1e-12 * sol.h0_m.abs().max(1e-9));
        assert!((x.mu - sol.mu).abs() <= 1e-12);
    }
}

#[test]
fn interpolation_reproduces_linear_fields_exactly() {
    // fields linear in (ln F, s): h0 = a + b ln F + c s (so dh0/dF = b / F), mu = d + e ln F + f s
    let cfg = tiny();
    let pair = GearPair::from_config(&cfg).unwrap();
    let mut map = ContactMap::empty(&cfg, &pair).unwrap();
    let g = map.grid.clone();
    let (a, b, c, d, e, f) = (1e-6, 2e-7, 3e-4, 0.01, 0.002, -0.4);
    for idx in 0..g.contact_points() {
        let (_, j, k) = g.unflat(idx);
        let (lf, s) = (g.loads_n[j].ln(), g.positions_m[k]);
        map.tdc[0][idx] = a + b * lf + c * s;
        map.tdc[1][idx] = b / g.loads_n[j];
        map.tdc[5][idx] = d + e * lf + f * s;
        for q in [2, 3, 4, 6, 7, 8, 9, 10] {
            map.tdc[q][idx] = 1.0;
        }
        map.done[idx] = 1;
        map.tdc_ok[idx] = 1;
    }
    for i in 0..map.ddc_ok.len() {
        map.ddc[0][i] = 0.0;
        map.ddc[1][i] = 1.0;
        map.ddc[2][i] = 1.0;
        map.ddc_ok[i] = 1;
    }
    let l = MapLookup::new(&map, g.speeds_rpm[0], true, false).unwrap();
    let (f0, f1) = l.load_range_n();
    let (s0, s1) = l.position_range_m();
    for t in [0.013, 0.27, 0.5, 0.731, 0.999] {
        for w in [0.0, 0.17, 0.62, 0.93] {
            let force = f0 * (f1 / f0).powf(t);
            let s = s0 + w * (s1 - s0);
            let x = l.sample(force, s).unwrap();
            let h0 = a + b * force.ln() + c * s;
            assert!((x.h0_m - h0).abs() < 1e-15, "h0 {} vs {h0}", x.h0_m);
            assert!((x.compliance_m_per_n - b / force).abs() < 1e-12 * b / force);
            assert!((x.mu - (d + e * force.ln() + f * s)).abs() < 1e-14);
        }
    }
    // outside the map: an error naming the axis, unless clamping
    let err = l.sample(f1 * 1.5, s0).unwrap_err().to_string();
    assert!(err.contains("tooth load") && err.contains("clamp"), "{err}");
    let lc = MapLookup::new(&map, g.speeds_rpm[0], true, true).unwrap();
    assert!(lc.sample(f1 * 1.5, s0).is_ok());
    assert!(
        MapLookup::new(&map, 1000.0, true, false).is_err(),
        "speed not in the map"
    );
}

#[test]
fn shards_merge_to_the_single_build_bit_for_bit() {
    let cfg = tiny();
    let full = build(&cfg, None);
    let pair = GearPair::from_config(&cfg).unwrap();
    let grid = ContactMap::empty(&cfg, &pair).unwrap().grid;
    let mut merged: Option<ContactMap> = None;
    for shard in 0..3 {
        let part = build(&cfg, Some(grid.shard_points(shard, 3)));
        assert!(part.require_complete().is_err());
        match merged.as_mut() {
            None => merged = Some(part),
            Some(m) => m.merge(&part).unwrap(),
        }
    }
    let merged = merged.unwrap();
    merged.require_complete().unwrap();
    assert_eq!(merged.tdc, full.tdc);
    assert_eq!(merged.ddc, full.ddc);
    assert_eq!(merged.done, full.done);
    assert_eq!(merged.k_li, full.k_li);
    // another config cannot be merged in
    let mut other_cfg = tiny();
    other_cfg.lubricant.viscosity_pa_s = 0.2;
    let other = ContactMap::empty(&other_cfg, &pair).unwrap();
    let mut m2 = merged.clone();
    let err = m2.merge(&other).unwrap_err().to_string();
    assert!(err.contains("lubricant.viscosity_pa_s"), "{err}");
}

#[test]
fn truncated_foreign_and_mismatched_maps_give_clear_errors() {
    let cfg = tiny();
    let map = build(&cfg, None);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.h5");
    map.write(&path).unwrap();
    // truncated
    let bytes = std::fs::read(&path).unwrap();
    let cut = dir.path().join("cut.h5");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let err = ContactMap::read(&cut).unwrap_err().to_string();
    assert!(err.contains("cut.h5"), "{err}");
    // foreign HDF5
    let foreign = dir.path().join("foreign.h5");
    let mut w = tribogear::io::h5::H5Writer::new();
    w.dataset_f64("x", &[1.0, 2.0], &[2], "m").unwrap();
    w.write_atomic(&foreign).unwrap();
    let err = ContactMap::read(&foreign).unwrap_err();
    assert!(matches!(err, MapError::Schema { .. }), "{err}");
    assert!(err.to_string().contains("not a tribogear contact map"));
    // mismatched physics: the message names the key and both values
    let mut other = tiny();
    other.gear.face_width_m = 0.025;
    let err = map.check_physics(&other, "m.h5").unwrap_err().to_string();
    assert!(
        err.contains("gear.face_width_m") && err.contains("0.03") && err.contains("0.025"),
        "{err}"
    );
    // what the map does not depend on does not matter
    let mut same = tiny();
    same.crack.severity = 0.2;
    same.operating.pinion_speed_rpm = 1000.0;
    same.dynamics.mesh_damping_ratio = 0.05;
    map.check_physics(&same, "m.h5").unwrap();
}

/// `maps verify` (src/maps/verify.rs) on the tiny map, and on the tiny map with every mu
/// shifted by 5 % of its largest |mu| (an error no discretisation of the reference explains):
/// the error beyond the reference's resolution never exceeds the raw error; equals it where no
/// sample is above its bound; the samples above a bound were solved again on the refined grid
/// (257 -> 513 nodes), which differs from the reference (resolution > 0); the gross error
/// stays beyond the bound after the reference's resolution is taken off. Mutations: the
/// refined solve on the reference's own grid (resolution 0) or `beyond_resolution` returning
/// 0 make this test fail.
#[test]
fn verify_reports_the_error_beyond_the_reference_resolution() {
    use tribogear::maps::verify::{verify_map, VerifyOptions, BOUNDS};
    let cfg = tiny();
    let map = build(&cfg, None);
    let opts = VerifyOptions {
        samples: 10,
        speed_samples: 0,
        seed: 3,
    };
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let r = verify_map(&cfg, &map, opts, &|_, _| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(r.solver_nodes, 257);
    assert_eq!(r.refined_solver_nodes, 513);
    assert_eq!(r.refined_failed, 0);
    assert_eq!(
        calls.into_inner(),
        r.samples + r.refined_samples,
        "one progress call per solve"
    );
    let mut above_any = 0;
    for (name, _) in BOUNDS {
        let q = &r.quantities[name];
        assert!(
            q.max_rel_err_beyond_solver_resolution <= q.max_rel_err,
            "{name}"
        );
        if q.above_bound == 0 {
            assert_eq!(
                q.max_rel_err_beyond_solver_resolution, q.max_rel_err,
                "{name}"
            );
        }
        above_any = above_any.max(q.above_bound);
    }
    assert!(r.refined_samples >= above_any);
    // the listed samples are the ones counted above each bound
    for (name, _) in BOUNDS {
        assert_eq!(
            r.above_bound.iter().filter(|a| a.quantity == name).count(),
            r.quantities[name].above_bound,
            "{name}"
        );
    }
    let mut bad = map.clone();
    let mu_max = bad.tdc[5].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for v in bad.tdc[5].iter_mut() {
        // away from zero, so |mu| moves by the same amount
        *v += 0.05 * mu_max * v.signum();
    }
    let r = verify_map(&cfg, &bad, opts, &|_, _| {}).unwrap();
    let mu = &r.quantities["mu"];
    assert_eq!(
        mu.above_bound, r.samples,
        "every sample off by 5 % of max |mu|"
    );
    assert!(r.refined_samples == r.samples);
    assert!(
        mu.solver_resolution_at_worst > 0.0,
        "the refined solve differs from the reference"
    );
    assert!(
        mu.max_rel_err_beyond_solver_resolution > 5e-3
            && mu.max_rel_err_beyond_solver_resolution
                >= mu.max_rel_err - 2.0 * mu.solver_resolution_at_worst - 1e-12,
        "{mu:?}"
    );
    // `maps verify --list`: every sample above the mu bound, largest error first, each with
    // the values it was judged on (the lookup's value is the shifted map's |mu|, not the
    // solver's), the first one the worst sample of the statistics
    let listed: Vec<_> = r
        .above_bound
        .iter()
        .filter(|a| a.quantity == "mu")
        .collect();
    assert_eq!(listed.len(), r.samples);
    assert!(listed.windows(2).all(|w| w[0].rel_err >= w[1].rel_err));
    assert_eq!(listed[0].rel_err, mu.max_rel_err);
    assert_eq!(
        [listed[0].speed_rpm, listed[0].load_n, listed[0].position_m],
        mu.worst_at
    );
    let floor = 0.02 * bad.tdc[5].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for a in &listed {
        let den = a.solver.abs().max(floor);
        assert!(((a.lookup - a.solver).abs() / den - a.rel_err).abs() < 1e-12);
        assert!(a.rel_err > 5e-3 && a.rel_err_beyond_solver_resolution <= a.rel_err);
        assert!(a.refined.is_some(), "every sample above a bound is refined");
    }
}
