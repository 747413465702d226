//! EHL solver benchmarks (one core): steady solve at the paper's pitch point (R = 12.064 mm,
//! nominal 10.1 kN on one pair, pinion 2400 rpm, 1024 nodes), a warm-started transient step,
//! and a baseline (one DC-FFT deformation evaluation of the same grid) to report ratios.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use tribogear::ehl::kernel::ElasticKernel;
use tribogear::ehl::*;

fn pitch_contact(force: f64) -> ContactInput {
    tribogear::ehl::samples::pitch_contact(force, 2400.0, 1.0)
}

fn benches(c: &mut Criterion) {
    let lub = Lubricant::m1(5e6);
    let s = SolverSettings::default();
    let nominal = 500.0 / 49.334e-3;
    let contact = pitch_contact(nominal);

    let mut g = c.benchmark_group("ehl");
    g.sample_size(20);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(3));

    let mut kern = ElasticKernel::new(s.nodes, 6.0 / (s.nodes - 1) as f64, 1.0);
    let p: Vec<f64> = (0..s.nodes)
        .map(|i| (i as f64 * 0.01).sin().abs())
        .collect();
    let mut out = vec![0.0; s.nodes];
    g.bench_function("baseline_dcfft_1024", |b| {
        b.iter(|| {
            kern.convolve(black_box(&p), &mut out);
            black_box(out[0])
        })
    });

    let mut ws = EhlWorkspace::new(&s).unwrap();
    g.bench_function("steady_pitch_1024", |b| {
        b.iter(|| black_box(ws.solve_steady(black_box(&contact), &lub).unwrap().h_c_m))
    });

    let s_nosens = SolverSettings {
        sensitivities: false,
        ..s
    };
    let mut ws2 = EhlWorkspace::new(&s_nosens).unwrap();
    g.bench_function("steady_pitch_1024_no_sensitivities", |b| {
        b.iter(|| black_box(ws2.solve_steady(black_box(&contact), &lub).unwrap().h_c_m))
    });

    // the step without the optional tangent compliance (as measured before it existed)
    let state = ws2.solve_steady(&contact, &lub).unwrap().transient_state();
    let next = pitch_contact(nominal * 1.01);
    g.bench_function("transient_step_warm_1024", |b| {
        b.iter(|| {
            black_box(
                ws2.solve_transient(black_box(&next), &lub, &state, 1e-5)
                    .unwrap()
                    .0
                    .h_c_m,
            )
        })
    });
    g.finish();
}

// No HTML plots: criterion draws them with plotters, whose text rendering here is the
// pure-Rust ab_glyph backend (no system fonts) that criterion does not register a font for.
criterion_group! {
    name = ehl;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(ehl);
