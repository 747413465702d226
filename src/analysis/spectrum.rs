//! Amplitude spectra of gear signals and the labelling of their peaks: mesh harmonics
//! k f_m, sidebands k f_m + n f_p at multiples of the pinion rate (a cracked tooth meshing once
//! per revolution modulates the mesh), and clusters near natural frequencies (paper figures
//! 7-8).

use realfft::RealFftPlanner;
use serde::Serialize;

/// One-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies (Hz).
    pub freq_hz: Vec<f64>,
    /// Amplitude of a sinusoid at that frequency (signal units): Hann-window corrected.
    pub amplitude: Vec<f64>,
}

/// A labelled spectral peak.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Amplitude (signal units).
    pub amplitude: f64,
    /// "k*fm" for mesh harmonics, "k*fm+n*fp" for sidebands, "n*fp" below the mesh
    /// frequency; " (near mode F Hz)" appended inside a natural-frequency cluster.
    pub label: String,
}

/// Amplitude spectrum of `x` sampled at `fs_hz`: mean removed, Hann window, real FFT; the
/// amplitude of a tone on a bin is recovered exactly (2 |X_k| / sum w).
pub fn amplitude_spectrum(x: &[f64], fs_hz: f64) -> Spectrum {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos())
        .collect();
    let sum_w: f64 = w.iter().sum();
    let mut input: Vec<f64> = x.iter().zip(&w).map(|(v, w)| (v - mean) * w).collect();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out)
        .expect("buffer sizes from the plan");
    let freq_hz = (0..out.len())
        .map(|k| k as f64 * fs_hz / n as f64)
        .collect();
    let amplitude = out
        .iter()
        .enumerate()
        .map(|(k, c)| {
            if k == 0 {
                c.norm() / sum_w
            } else {
                2.0 * c.norm() / sum_w
            }
        })
        .collect();
    Spectrum { freq_hz, amplitude }
}

/// Label of frequency `f` as a combination of the mesh and pinion rates (nearest multiple of
/// the pinion rate), or `None` when it is not within a quarter pinion rate of one.
pub fn label(f_hz: f64, f_pinion_hz: f64, teeth_pinion: u32) -> Option<String> {
    let n_total = (f_hz / f_pinion_hz).round();
    if (f_hz - n_total * f_pinion_hz).abs() > 0.25 * f_pinion_hz || n_total < 1.0 {
        return None;
    }
    let z = teeth_pinion as i64;
    let n_total = n_total as i64;
    let k = (n_total as f64 / z as f64).round() as i64;
    let n = n_total - k * z;
    Some(match (k, n) {
        (0, n) => format!("{n}*fp"),
        (k, 0) => format!("{k}*fm"),
        (k, n) if n > 0 => format!("{k}*fm+{n}*fp"),
        (k, n) => format!("{k}*fm-{}*fp", -n),
    })
}

/// The `max_peaks` largest local maxima of `s` above `rel_floor` times the largest
/// amplitude, labelled; peaks within `cluster_band` (relative) of a natural frequency in
/// `natural_hz` are marked as belonging to its cluster. Sorted by frequency.
pub fn peaks(
    s: &Spectrum,
    f_pinion_hz: f64,
    teeth_pinion: u32,
    natural_hz: &[f64],
    max_peaks: usize,
    rel_floor: f64,
    cluster_band: f64,
) -> Vec<Peak> {
    let a = &s.amplitude;
    let top = a.iter().skip(1).cloned().fold(0.0, f64::max);
    let mut idx: Vec<usize> = (1..a.len().saturating_sub(1))
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= rel_floor * top)
        .collect();
    idx.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
    idx.truncate(max_peaks);
    idx.sort_unstable();
    idx.into_iter()
        .map(|k| {
            let f = s.freq_hz[k];
            let mut l = label(f, f_pinion_hz, teeth_pinion).unwrap_or_else(|| "other".into());
            if let Some(fn_) = natural_hz
                .iter()
                .find(|&&fn_| fn_ > 0.0 && (f - fn_).abs() <= cluster_band * fn_)
            {
                l.push_str(&format!(" (near mode {fn_:.0} Hz)"));
            }
            Peak {
                freq_hz: f,
                amplitude: a[k],
                label: l,
            }
        })
        .collect()
}

/// Why an order spectrum cannot be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrderError {
    /// The shaft angle does not increase at sample `index`.
    #[error("the shaft angle does not increase at sample {index} ({prev_rad} -> {next_rad} rad)")]
    NotIncreasing {
        /// Sample index.
        index: usize,
        /// Angle before (rad).
        prev_rad: f64,
        /// Angle at `index` (rad).
        next_rad: f64,
    },
    /// Less than one revolution, or angle and signal of different lengths.
    #[error("an order spectrum needs at least one whole revolution of matching angle and signal samples ({revolutions:.3} revolutions, {angles} angles, {samples} samples)")]
    TooShort {
        /// Revolutions in the record.
        revolutions: f64,
        /// Angle samples.
        angles: usize,
        /// Signal samples.
        samples: usize,
    },
}

/// Order spectrum (order tracking): `x`, sampled at the shaft angles `angle_rad` (strictly
/// increasing, rad), resampled by linear interpolation at `samples_per_rev` equal steps of
/// angle over the whole revolutions the record holds, then [`amplitude_spectrum`] with one
/// revolution as the unit: the axis (`freq_hz`) is in orders (events per revolution), so a
/// mesh harmonic stays at order k Z_p while the speed changes. Returns the spectrum and the
/// revolutions used.
pub fn order_spectrum(
    angle_rad: &[f64],
    x: &[f64],
    samples_per_rev: usize,
) -> Result<(Spectrum, usize), OrderError> {
    let n = angle_rad.len();
    let too_short = |revolutions: f64| OrderError::TooShort {
        revolutions,
        angles: n,
        samples: x.len(),
    };
    if n < 2 || x.len() != n {
        return Err(too_short(0.0));
    }
    for i in 1..n {
        if angle_rad[i].partial_cmp(&angle_rad[i - 1]) != Some(std::cmp::Ordering::Greater) {
            return Err(OrderError::NotIncreasing {
                index: i,
                prev_rad: angle_rad[i - 1],
                next_rad: angle_rad[i],
            });
        }
    }
    let tau = std::f64::consts::TAU;
    let span = (angle_rad[n - 1] - angle_rad[0]) / tau;
    let revs = span.floor() as usize;
    if revs == 0 || samples_per_rev < 2 {
        return Err(too_short(span));
    }
    let m = revs * samples_per_rev;
    let step = tau / samples_per_rev as f64;
    let mut out = Vec::with_capacity(m);
    let mut j = 0;
    for k in 0..m {
        let a = angle_rad[0] + k as f64 * step;
        while j + 2 < n && angle_rad[j + 1] <= a {
            j += 1;
        }
        let w = (a - angle_rad[j]) / (angle_rad[j + 1] - angle_rad[j]);
        out.push(x[j] + w * (x[j + 1] - x[j]));
    }
    Ok((amplitude_spectrum(&out, samples_per_rev as f64), revs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_tracking_recovers_mesh_orders_through_a_run_up() {
        use std::f64::consts::TAU;
        // a run-up 10 -> 50 rev/s over 1 s (theta = w0 t + alpha t^2 / 2), sampled at 200 kHz:
        // order 42 (3 um), 84 (1 um) and the sideband 43 (0.5 um) are fixed in the angle
        // domain, smeared over 420-2100 Hz in time
        let (w0, alpha) = (10.0 * TAU, 40.0 * TAU);
        let fs = 200_000.0;
        let n = 200_000;
        let th: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                w0 * t + 0.5 * alpha * t * t
            })
            .collect();
        let x: Vec<f64> = th
            .iter()
            .map(|a| 3.0 * (42.0 * a).sin() + 1.0 * (84.0 * a).sin() + 0.5 * (43.0 * a).sin())
            .collect();
        let (s, revs) = order_spectrum(&th, &x, 1024).unwrap();
        assert_eq!(revs, 29); // 30 revolutions less the last sample step
        let at = |o: f64| {
            let k = s.freq_hz.iter().position(|f| (f - o).abs() < 1e-9).unwrap();
            s.amplitude[k]
        };
        // linear interpolation at >= 8 samples per period of order 84 (200 kHz / 50 rev/s /
        // 84 = 48 samples per period at the top speed): amplitude error ~ (pi h)^2 / 6
        assert!((at(42.0) - 3.0).abs() < 3e-3 * 3.0, "{}", at(42.0));
        assert!((at(84.0) - 1.0).abs() < 3e-3, "{}", at(84.0));
        assert!((at(43.0) - 0.5).abs() < 3e-3, "{}", at(43.0));
        // the time-domain spectrum of the same samples has no line near 3 um
        let t = amplitude_spectrum(&x, fs);
        let top = t.amplitude.iter().cloned().fold(0.0, f64::max);
        assert!(top < 1.0, "time spectrum peak {top}");
        let bad = [th[0], th[0]];
        assert!(matches!(
            order_spectrum(&bad, &[0.0, 0.0], 64),
            Err(OrderError::NotIncreasing { index: 1, .. })
        ));
    }

    #[test]
    fn tones_and_sidebands_are_recovered_exactly() {
        // 40 Hz pinion, 42 teeth: mesh 1680 Hz; 1 s at 16 kHz (whole revolutions, every
        // component on a bin). Mesh tone 3 um, 2nd harmonic 1 um, sidebands fm +- fp 0.5 um.
        let (fs, fp, z) = (16000.0, 40.0, 42u32);
        let fm = fp * z as f64;
        let n = 16000;
        let comps = [(fm, 3.0), (2.0 * fm, 1.0), (fm + fp, 0.5), (fm - fp, 0.5)];
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                7.0 + comps
                    .iter()
                    .map(|(f, a)| a * (std::f64::consts::TAU * f * t).sin())
                    .sum::<f64>()
            })
            .collect();
        let s = amplitude_spectrum(&x, fs);
        for (f, amp) in comps {
            let k = (f / (fs / n as f64)).round() as usize;
            assert!(
                (s.amplitude[k] - amp).abs() < 1e-9,
                "{f} Hz: {} vs {amp}",
                s.amplitude[k]
            );
        }
        let p = peaks(&s, fp, z, &[1700.0], 10, 0.05, 0.05);
        let labels: Vec<&str> = p.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "1*fm-1*fp (near mode 1700 Hz)",
                "1*fm (near mode 1700 Hz)",
                "1*fm+1*fp (near mode 1700 Hz)",
                "2*fm"
            ]
        );
        assert_eq!(label(41.0 * fp, fp, z).unwrap(), "1*fm-1*fp");
        assert_eq!(label(3.0 * fp, fp, z).unwrap(), "3*fp");
        assert!(label(3.5 * fp, fp, z).is_none());
    }
}
