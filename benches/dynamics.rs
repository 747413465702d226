//! Criterion benchmark of the time loop: one Newmark step and one revolution of the paper
//! case (2400 rpm, 128 steps per mesh period) with the traditional Hertz contact and with the
//! TDC map law (with the configured film relaxation; the paper map `maps/paper-<hash>.h5`, read from the file when present, else
//! built in memory, a few minutes). Baselines in the same run: one evaluation of the Hertz mesh
//! law (the contact work inside a Newton iteration) and the Hertz step and revolution, so the
//! TDC figures can be read as ratios that do not depend on the machine's load.
//!
//! Varying speed (tracker issue 14): one revolution of a run-up on a map with four speed nodes
//! (the paper map's data copied to 2000, 2400, 2900 and 3500 rpm: the cost of the speed
//! interpolation does not depend on the values), 2450 -> 2850 rpm in the time of one revolution
//! at the mean speed, so the speed lies between nodes at every step, with the step the CLI
//! takes for a profile (128 steps per mesh period at the top speed: 5782 steps), against the
//! constant-speed TDC revolution above (5376 steps) in the same run.

mod common;
use common::{paper_map, speeds_copied};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::sync::Arc;
use tribogear::config::Config;
use tribogear::dynamics::laws::{
    mesh_damping_n_s_per_m, plant_from_config, HertzLaw, LightLoad, MapLaw, StiffnessTable,
    SurrogateFilm,
};
use tribogear::dynamics::profile::Profile;
use tribogear::dynamics::run::{profile_start, run, run_profile, static_start, RunSettings};
use tribogear::dynamics::{GearMesh, MeshLaw, Newmark};
use tribogear::geometry::rpm_to_rad_s;
use tribogear::maps::MapLookup;
use tribogear::stiffness::mesh::MeshStiffness;

fn bench(c: &mut Criterion) {
    let cfg = Config::paper();
    let model = MeshStiffness::from_config(&cfg, 0.7).unwrap();
    let k_mean = MeshStiffness::from_config(&cfg, 0.0)
        .unwrap()
        .revolution(64)
        .unwrap()
        .stats()
        .mean;
    let pair = model.pair.clone();
    let plant = plant_from_config(&cfg, &pair, k_mean);
    let table = StiffnessTable::new(&model, 2049).unwrap();
    let law = HertzLaw {
        table: table.clone(),
        hertz_n_per_m: model.hertz_n_per_m,
        mu: 0.07,
    };
    let omega = rpm_to_rad_s(2400.0);
    let cm = mesh_damping_n_s_per_m(&cfg, &pair, k_mean);
    let mut mesh = GearMesh::new(pair.clone(), law, omega, cfg.gear.backlash_m, cm, Some(0));
    let settings = RunSettings {
        omega_pinion_rad_s: omega,
        teeth_pinion: 42,
        steps_per_mesh: 128,
        transient_revolutions: 0.0,
        revolutions: 1.0,
    };
    let start = static_start(&plant, k_mean, cfg.gear.backlash_m);
    let map = paper_map(&cfg);
    let mut g = c.benchmark_group("dynamics");
    g.sample_size(20);
    mesh.prepare(0.0).unwrap();
    let eps0 = cfg.gear.backlash_m + 2e-5;
    g.bench_function("mesh_law_evaluate_baseline", |b| {
        b.iter(|| mesh.evaluate(black_box(eps0), black_box(0.0)).unwrap())
    });
    let nm = Newmark::new(&plant, settings.dt_s());
    let mut st = start;
    nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
    g.bench_function("newmark_step_hertz", |b| {
        b.iter(|| nm.step(&plant, &mut mesh, &mut st).unwrap())
    });
    g.bench_function("revolution_5376_steps_hertz", |b| {
        b.iter(|| run(&plant, &mut mesh, &settings, start, |_, _| {}).unwrap())
    });
    let tdc = MapLaw::new(
        MapLookup::new(&map, 2400.0, true, cfg.maps.clamp).unwrap(),
        table.clone(),
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap()
    .with_film(SurrogateFilm::from_config(&cfg));
    let mut mesh = GearMesh::new(pair.clone(), tdc, omega, cfg.gear.backlash_m, cm, Some(0));
    let mut st = start;
    nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
    g.bench_function("newmark_step_tdc", |b| {
        b.iter(|| nm.step(&plant, &mut mesh, &mut st).unwrap())
    });
    g.bench_function("revolution_5376_steps_tdc", |b| {
        b.iter(|| run(&plant, &mut mesh, &settings, start, |_, _| {}).unwrap())
    });
    // the run-up: one revolution at the mean speed, never at a speed node
    let (v0, v1) = (2450.0, 2850.0);
    let profile = Profile::ramp(
        v0,
        v1,
        cfg.operating.pinion_torque_n_m,
        60.0 / (0.5 * (v0 + v1)),
        "bench run-up",
    )
    .unwrap();
    let dt_run_up = std::f64::consts::TAU / rpm_to_rad_s(v1) / (42.0 * 128.0);
    let multi = speeds_copied(&map, &[2000.0, 2400.0, 2900.0, 3500.0]);
    let table_off = table.clone();
    let tdc = MapLaw::new(
        MapLookup::new(&multi, v0, true, cfg.maps.clamp).unwrap(),
        table,
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap()
    .with_film(SurrogateFilm::from_config(&cfg));
    let mut mesh = GearMesh::new(
        pair.clone(),
        tdc,
        rpm_to_rad_s(v0),
        cfg.gear.backlash_m,
        cm,
        Some(0),
    );
    mesh.follow(Arc::new(profile.clone()));
    let start = profile_start(&plant, &profile, k_mean, cfg.gear.backlash_m);
    let steps = run_profile(&plant, &mut mesh, &profile, dt_run_up, start, |_, _| {})
        .unwrap()
        .t
        .len();
    assert_eq!(
        steps, 5782,
        "the run-up's step count (named in the benchmark)"
    );
    g.bench_function("revolution_run_up_5782_steps_tdc_4_speeds", |b| {
        b.iter(|| run_profile(&plant, &mut mesh, &profile, dt_run_up, start, |_, _| {}).unwrap())
    });
    // the shipped run-up's rate (configs/profiles/run-up.toml, 600 -> 3000 rpm in 2 s: 1200
    // rpm/s) over one revolution about the same mean speed, its step from its own top speed
    let mean = 0.5 * (v0 + v1);
    let rev_s = 60.0 / mean;
    let (w0, w1) = (mean - 600.0 * rev_s, mean + 600.0 * rev_s);
    let slow = Profile::ramp(
        w0,
        w1,
        cfg.operating.pinion_torque_n_m,
        rev_s,
        "bench run-up",
    )
    .unwrap();
    let dt_slow = std::f64::consts::TAU / rpm_to_rad_s(w1) / (42.0 * 128.0);
    mesh.follow(Arc::new(slow.clone()));
    let start_slow = profile_start(&plant, &slow, k_mean, cfg.gear.backlash_m);
    let steps = run_profile(&plant, &mut mesh, &slow, dt_slow, start_slow, |_, _| {})
        .unwrap()
        .t
        .len();
    assert_eq!(
        steps, 5404,
        "the slow run-up's step count (named in the benchmark)"
    );
    g.bench_function(
        "revolution_run_up_1200_rpm_per_s_5404_steps_tdc_4_speeds",
        |b| {
            b.iter(|| {
                run_profile(&plant, &mut mesh, &slow, dt_slow, start_slow, |_, _| {}).unwrap()
            })
        },
    );
    // a constant speed between the nodes of the same map, frozen as `simulate` freezes a
    // constant-speed run (the map's and the force laws' blends once; the film arms still
    // blend the speed nodes at every step)
    let mut off = MapLaw::new(
        MapLookup::new(&multi, mean, true, cfg.maps.clamp).unwrap(),
        table_off,
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap()
    .with_film(SurrogateFilm::from_config(&cfg));
    off.freeze_speed();
    let omega_off = rpm_to_rad_s(mean);
    let mut mesh = GearMesh::new(
        pair.clone(),
        off,
        omega_off,
        cfg.gear.backlash_m,
        cm,
        Some(0),
    );
    let settings_off = RunSettings {
        omega_pinion_rad_s: omega_off,
        ..settings
    };
    let start = static_start(&plant, k_mean, cfg.gear.backlash_m);
    g.bench_function("revolution_5376_steps_tdc_off_node_4_speeds", |b| {
        b.iter(|| run(&plant, &mut mesh, &settings_off, start, |_, _| {}).unwrap())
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
