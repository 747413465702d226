//! The short-time spectrum behind `plot spectrogram` (`tribogear::plot::stft`), against
//! signals whose instantaneous frequency and amplitude are known in closed form.

use std::f64::consts::TAU;
use tribogear::plot::stft;

/// Bin of the largest amplitude of a frame (DC left out).
fn ridge(frame: &[f64]) -> usize {
    (1..frame.len())
        .max_by(|&i, &j| frame[i].total_cmp(&frame[j]))
        .unwrap()
}

/// A linear chirp f(t) = f0 + k t: in every frame the largest bin lies within one bin of the
/// instantaneous frequency at the frame's centre. The Hann window is symmetric, so for a
/// linear chirp the expected magnitude is symmetric about the centre frequency; one bin is the
/// grid's resolution. (A frame time taken at the frame's start instead of its centre is off
/// by k * window / 2 = 51 Hz, 2.6 bins.)
#[test]
fn chirp_ridge_follows_the_instantaneous_frequency_within_a_bin() {
    let fs = 20_000.0;
    let (f0, k) = (500.0, 2000.0); // 500 -> 4500 Hz in 2 s
    let n = (2.0 * fs) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (TAU * (f0 * t + 0.5 * k * t * t)).sin()
        })
        .collect();
    let window = 1024;
    let st = stft(&x, fs, window, 256, window).unwrap();
    let df = fs / window as f64;
    assert!(st.t_s.len() > 100, "{} frames", st.t_s.len());
    let mut worst: f64 = 0.0;
    for (i, &tc) in st.t_s.iter().enumerate() {
        let f_ridge = st.freq_hz[ridge(st.frame(i))];
        let f_inst = f0 + k * tc;
        worst = worst.max((f_ridge - f_inst).abs() / df);
    }
    eprintln!("chirp: worst ridge offset {worst:.3} bins");
    assert!(worst <= 1.0, "ridge off by {worst:.3} bins");
}

/// A stationary tone on a bin, over a DC offset: every frame recovers its amplitude (the
/// window's gain normalised out, mean removed) within 1 %, and the DC bin stays near zero.
#[test]
fn stationary_tone_keeps_its_amplitude_within_one_percent() {
    let fs = 25_600.0;
    let (window, nfft) = (2000, 4096); // zero padding 2.05x
    let f = 120.0 * fs / nfft as f64; // on a bin of the padded grid
    let amp = 2.5e-6;
    let x: Vec<f64> = (0..50_000)
        .map(|i| 1e-6 + amp * (TAU * f * i as f64 / fs + 0.3).cos())
        .collect();
    let st = stft(&x, fs, window, 1500, nfft).unwrap();
    assert_eq!(st.freq_hz.len(), nfft / 2 + 1);
    assert!((st.freq_hz[120] - f).abs() < 1e-9);
    for i in 0..st.t_s.len() {
        let fr = st.frame(i);
        assert_eq!(ridge(fr), 120, "frame {i}");
        let rel = (fr[120] - amp).abs() / amp;
        assert!(rel < 0.01, "frame {i}: amplitude {} vs {amp}", fr[120]);
        // the 1e-6 offset (0.4 amp) is gone; what is left is the tone's own mean over a
        // frame that holds no whole number of its cycles (<= amp / (pi * 58 cycles))
        assert!(fr[0] < 1e-2 * amp, "frame {i}: DC {}", fr[0]);
    }
    // frames every hop, centred half a window in
    assert!((st.t_s[0] - 0.5 * window as f64 / fs).abs() < 1e-12);
    assert!((st.t_s[1] - st.t_s[0] - 1500.0 / fs).abs() < 1e-12);
}

/// Windows the record cannot hold, a zero hop and a short FFT are refused with the numbers.
#[test]
fn stft_refuses_impossible_windows() {
    let x = vec![0.0; 100];
    let e = stft(&x, 1000.0, 200, 10, 256).unwrap_err().to_string();
    assert!(e.contains("200") && e.contains("100"), "{e}");
    let e = stft(&x, 1000.0, 50, 0, 64).unwrap_err().to_string();
    assert!(e.contains("hop 0"), "{e}");
    let e = stft(&x, 1000.0, 50, 10, 32).unwrap_err().to_string();
    assert!(e.contains("32") && e.contains("50"), "{e}");
    assert!(stft(&x, 0.0, 50, 10, 64).is_err());
}
