//! Criterion benchmark: time-varying mesh stiffness of one pinion revolution (42 mesh
//! periods x 256 samples, healthy and 70 % cracked), against a baseline of one single pair
//! evaluation measured in the same run.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tribogear::config::Config;
use tribogear::stiffness::mesh::MeshStiffness;

fn bench(c: &mut Criterion) {
    let cfg = Config::paper();
    let cracked = MeshStiffness::from_config(&cfg, 0.7).unwrap();
    let s = cracked.pair.s_pitch_m;
    let mut g = c.benchmark_group("stiffness");
    g.sample_size(20);
    g.bench_function("pair_k_li_one_point_baseline", |b| {
        b.iter(|| cracked.k_li_n_per_m(black_box(s), true).unwrap())
    });
    g.bench_function("revolution_256_per_mesh_cracked", |b| {
        b.iter(|| cracked.revolution(black_box(256)).unwrap())
    });
    g.bench_function("model_setup_cracked", |b| {
        b.iter(|| MeshStiffness::from_config(black_box(&cfg), 0.7).unwrap())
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
