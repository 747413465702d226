//! Resampling to a DAQ rate keeps a passband tone (amplitude and time alignment against the
//! exact tone at the output times), removes tones above the output's Nyquist frequency (no
//! alias: the design's 80 dB, tested >= 60 dB), puts samples on k / fs; noise reaches the
//! requested SNR (the estimate's spread over 2^18 samples is about 0.02 dB) and is
//! reproducible by seed.

use tribogear::analysis::resample::{add_noise, power_about_mean, Resampler};

const DT: f64 = 1.0 / 215_040.0; // the paper case's step rate
const FS: f64 = 25_600.0;

fn tone(f: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (std::f64::consts::TAU * f * (i as f64 * DT) + 0.3).sin())
        .collect()
}

#[test]
fn passband_tone_keeps_amplitude_and_phase_and_aliases_are_removed() {
    let n = 100_000;
    let rs = Resampler::new(0.0, DT, n, FS).unwrap();
    let t = rs.times();
    assert_eq!(t.len(), rs.len());
    for (k, tk) in t.iter().enumerate().skip(1) {
        assert!(((tk * FS).round() - tk * FS).abs() < 1e-6 && tk > &t[k - 1]);
    }
    assert!(
        t[0] >= rs.half_span_s() && *t.last().unwrap() <= (n - 1) as f64 * DT - rs.half_span_s()
    );
    for f in [100.0, 1680.0, 5000.0, 0.39 * FS] {
        let y = &rs.apply(&[&tone(f, n)]).unwrap()[0];
        let err = y
            .iter()
            .zip(&t)
            .map(|(y, t)| (y - (std::f64::consts::TAU * f * t + 0.3).sin()).abs())
            .fold(0.0, f64::max);
        eprintln!("passband {f} Hz: max error {err:.2e} of the amplitude");
        assert!(err < 0.01, "{f} Hz: {err}");
    }
    for f in [0.5 * FS, 0.55 * FS, 0.8 * FS, 1.3 * FS, 3.7 * FS] {
        let y = &rs.apply(&[&tone(f, n)]).unwrap()[0];
        let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let db = -20.0 * peak.log10();
        eprintln!("stopband {f} Hz: {db:.1} dB");
        assert!(db >= 60.0, "{f} Hz attenuated by {db} dB only");
    }
}

#[test]
fn noise_has_the_requested_snr_and_follows_its_seed() {
    let n = 1 << 18;
    let x = tone(1000.0, n);
    for snr in [0.0, 20.0, 40.0] {
        let mut y = x.clone();
        add_noise(&mut y, snr, 42, 7).unwrap();
        let noise: Vec<f64> = y.iter().zip(&x).map(|(a, b)| a - b).collect();
        let got = 10.0 * (power_about_mean(&x) / power_about_mean(&noise)).log10();
        eprintln!("snr {snr} dB: measured {got:.4} dB");
        assert!((got - snr).abs() < 0.2, "{got} dB for {snr}");
    }
    let run = |seed| {
        let mut y = x.clone();
        add_noise(&mut y, 10.0, seed, 7).unwrap();
        y
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1), run(2));
}
