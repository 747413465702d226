//! Criterion benchmark of the map lookup (the hot path of the fast stage) and of a Newmark
//! step with the TDC map law, on the paper map (the default map file `maps/paper-<hash>.h5` when
//! present, else built in memory, a few minutes). Baseline in the same run: the h0-only lookup
//! of the cheap multi-quantity path.
//!
//! Speed as an axis of the time loop: the same step on a map with four speed nodes (the paper
//! map's data copied to 2000, 2400, 2900 and 3500 rpm: the cost of the speed interpolation
//! does not depend on the values), at the node speed 2400 rpm (constant speed, the baseline),
//! at a constant off-node speed, and with the law's speed changed before every step as in a
//! run-up (5.6e-3 rpm per step: 600 -> 3000 rpm in 2 s at this step), so the ratios of the
//! three medians are the cost of varying speed.

mod common;
use common::{paper_map, speeds_copied};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tribogear::config::Config;
use tribogear::dynamics::laws::{
    mesh_damping_n_s_per_m, plant_from_config, LightLoad, MapLaw, StiffnessTable, SurrogateFilm,
};
use tribogear::dynamics::run::static_start;
use tribogear::dynamics::{GearMesh, Newmark};
use tribogear::geometry::rpm_to_rad_s;
use tribogear::maps::lookup::{H0, H_C, MU, SQUEEZE};
use tribogear::maps::MapLookup;
use tribogear::stiffness::mesh::MeshStiffness;

fn bench(c: &mut Criterion) {
    let cfg = Config::paper();
    let map = paper_map(&cfg);
    let lookup = MapLookup::new(&map, 2400.0, true, true).unwrap();
    let mut g = c.benchmark_group("maps");
    g.sample_size(20);
    g.bench_function("lookup_h0_only_baseline", |b| {
        b.iter(|| lookup.some(black_box(6543.0), black_box(0.01795), [H0]))
    });
    g.bench_function("lookup_all_quantities", |b| {
        b.iter(|| {
            lookup
                .sample(black_box(6543.0), black_box(0.01795))
                .unwrap()
        })
    });
    let structure = MeshStiffness::from_config(&cfg, 0.7).unwrap();
    let pair = structure.pair.clone();
    let k_mean = MeshStiffness::from_config(&cfg, 0.0)
        .unwrap()
        .revolution(64)
        .unwrap()
        .stats()
        .mean;
    let plant = plant_from_config(&cfg, &pair, k_mean);
    let law = MapLaw::new(
        lookup.clone(),
        StiffnessTable::new(&structure, 2049).unwrap(),
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap();
    let omega = rpm_to_rad_s(2400.0);
    let mut mesh = GearMesh::new(
        pair,
        law,
        omega,
        cfg.gear.backlash_m,
        mesh_damping_n_s_per_m(&cfg, &structure.pair, k_mean),
        Some(0),
    );
    let nm = Newmark::new(&plant, std::f64::consts::TAU / omega / (42.0 * 128.0));
    let mut st = static_start(&plant, k_mean, cfg.gear.backlash_m);
    nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
    g.bench_function("newmark_step_tdc", |b| {
        b.iter(|| nm.step(&plant, &mut mesh, &mut st).unwrap())
    });
    // the four-speed map and its steps
    let speeds = [2000.0, 2400.0, 2900.0, 3500.0];
    let multi = speeds_copied(&map, &speeds);
    let table = StiffnessTable::new(&structure, 2049).unwrap();
    let law_at = |rpm: f64| {
        MapLaw::new(
            MapLookup::new(&multi, rpm, true, true).unwrap(),
            table.clone(),
            None,
            &LightLoad::from_config(&cfg, &structure.pair),
        )
        .unwrap()
        .with_film(SurrogateFilm::from_config(&cfg))
    };
    let mesh_of = |law: MapLaw| {
        GearMesh::new(
            structure.pair.clone(),
            law,
            omega,
            cfg.gear.backlash_m,
            mesh_damping_n_s_per_m(&cfg, &structure.pair, k_mean),
            Some(0),
        )
    };
    for (name, rpm, ramp) in [
        ("newmark_step_tdc_4_speeds_node_speed_baseline", 2400.0, 0.0),
        (
            "newmark_step_tdc_4_speeds_constant_off_node_speed",
            2650.0,
            0.0,
        ),
        ("newmark_step_tdc_4_speeds_varying_speed", 2650.0, 5.6e-3),
    ] {
        let mut mesh = mesh_of(law_at(rpm));
        let mut st = static_start(&plant, k_mean, cfg.gear.backlash_m);
        nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
        let (mut v, mut dir) = (rpm, 1.0);
        g.bench_function(name, |b| {
            b.iter(|| {
                if ramp > 0.0 {
                    // up and down between 2450 and 2850 rpm, never a node
                    v += dir * ramp;
                    if !(2450.0..=2850.0).contains(&v) {
                        dir = -dir;
                    }
                    mesh.law.set_speed_rpm(black_box(v)).unwrap();
                }
                nm.step(&plant, &mut mesh, &mut st).unwrap()
            })
        });
    }
    g.bench_function("lookup_friction_film_mu_h_c", |b| {
        b.iter(|| lookup.some(black_box(6543.0), black_box(0.01795), [MU, H_C]))
    });
    g.bench_function("lookup_damping_h0_squeeze", |b| {
        b.iter(|| lookup.some(black_box(6543.0), black_box(0.01795), [H0, SQUEEZE]))
    });
    g.finish();
}

// No HTML plots: criterion draws them with plotters, whose text rendering here is the
// pure-Rust ab_glyph backend (no system fonts) that criterion does not register a font for.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
