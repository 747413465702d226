//! Resampling to a data-acquisition (DAQ) rate with an anti-aliasing filter, and seeded
//! measurement noise: pure functions of sampled signals (nothing of the crate is imported).
//!
//! **Filter.** Band-limited interpolation (a continuous-time low-pass kernel evaluated at the
//! offsets between the input grid and the output grid), which is low-pass filtering and
//! resampling in one step for any ratio of rates, integer or not. The kernel is a
//! Kaiser-windowed sinc, h(tau) = 2 f_c sinc(2 f_c tau) w(tau / T_h), designed for
//! - passband edge 0.4 fs (tones below it keep their amplitude to the ripple, about 1e-4),
//! - stopband edge 0.5 fs (the output's Nyquist frequency; everything from there up to the
//!   input's Nyquist frequency is attenuated by the design's 80 dB, so nothing aliases),
//! - cut-off f_c = 0.45 fs, Kaiser beta = 0.1102 (A - 8.7) with A = 80 dB, and the span
//!   2 T_h = (A - 7.95) / (2.285 2 pi (0.1 fs)) (Kaiser's length formula), about 50 output
//!   periods.
//!
//! The weights of each output sample are normalised to sum 1 (a constant passes exactly).
//! Output samples lie on the global grid k / fs (k integer) and only where the kernel's whole
//! span lies inside the input, so a record loses about T_h = 25 output periods at each end
//! and no sample is filtered against padding.

use thiserror::Error;

/// Errors of resampling and noise.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ResampleError {
    /// The DAQ rate is not a finite positive number or is above the input's rate.
    #[error(
        "sample rate {rate_hz} Hz: must be finite, > 0 and at most the input's sample rate \
         {input_rate_hz} Hz (1 / dt)"
    )]
    Rate {
        /// Requested rate (Hz).
        rate_hz: f64,
        /// Rate of the input grid (Hz).
        input_rate_hz: f64,
    },
    /// The input step is not a finite positive number.
    #[error("input step {dt_s} s: must be finite and > 0")]
    Step {
        /// Input step (s).
        dt_s: f64,
    },
    /// The record is shorter than the filter's span: no output sample would be clean.
    #[error(
        "the record of {duration_s} s is shorter than the anti-aliasing filter's span of \
         {span_s} s at {rate_hz} Hz (about 50 output periods): record longer or sample faster"
    )]
    TooShort {
        /// Input duration (s).
        duration_s: f64,
        /// Filter span 2 T_h (s).
        span_s: f64,
        /// Requested rate (Hz).
        rate_hz: f64,
    },
    /// A channel's length differs from the input grid's.
    #[error("channel {index} has {found} samples, the input grid {expected}")]
    Length {
        /// Channel index.
        index: usize,
        /// Samples of the grid.
        expected: usize,
        /// Samples of the channel.
        found: usize,
    },
    /// The SNR is not finite.
    #[error("signal-to-noise ratio {snr_db} dB: must be a finite number")]
    Snr {
        /// Requested SNR (dB).
        snr_db: f64,
    },
}

/// Passband edge as a fraction of the output rate.
pub const PASSBAND_FRACTION: f64 = 0.4;
/// Stopband edge as a fraction of the output rate (its Nyquist frequency).
pub const STOPBAND_FRACTION: f64 = 0.5;
/// Design stopband attenuation (dB).
pub const ATTENUATION_DB: f64 = 80.0;
/// Kernel table points per output period (linear interpolation in the table: relative error
/// about (pi / 1024)^2 / 8 ~ 1e-6, far below the 1e-4 stopband).
const TABLE_PER_UNIT: f64 = 1024.0;
/// Outputs per tile of [`Resampler::apply`] (its input, transposed, is a few hundred kB).
const TILE: usize = 256;

/// One-line description of the filter (a file attribute).
pub fn filter_description() -> String {
    format!(
        "Kaiser-windowed sinc band-limited interpolation: passband edge {PASSBAND_FRACTION} fs, \
         stopband from {STOPBAND_FRACTION} fs at {ATTENUATION_DB} dB design attenuation, \
         cut-off {} fs, weights normalised to unit DC gain; samples at k/fs where the whole \
         kernel lies inside the record",
        0.5 * (PASSBAND_FRACTION + STOPBAND_FRACTION)
    )
}

/// Modified Bessel function I0 (power series; converges for every argument used here).
fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..200 {
        term *= q / (k as f64 * k as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Half the span T_h (s) of the anti-aliasing filter at output rate `rate_hz` (Kaiser's
/// length estimate for [`ATTENUATION_DB`] over the transition band from [`PASSBAND_FRACTION`]
/// to [`STOPBAND_FRACTION`] of the rate): the time a record loses at each end.
pub fn half_span_s(rate_hz: f64) -> f64 {
    let df = (STOPBAND_FRACTION - PASSBAND_FRACTION) * rate_hz;
    // the span first, then halved (exact): the span Resampler reports is twice this, bit for bit
    0.5 * ((ATTENUATION_DB - 7.95) / (2.285 * std::f64::consts::TAU * df))
}

/// Resampler from a uniform input grid (t0 + n dt, n < n_in) to the DAQ grid k / fs.
#[derive(Debug, Clone)]
pub struct Resampler {
    dt: f64,
    t0: f64,
    n_in: usize,
    fs: f64,
    /// Half span T_h (s).
    half_span_s: f64,
    /// First output index k0 (time k0 / fs).
    k0: i64,
    n_out: usize,
    /// Kernel h(u) (in units of fs, u = tau fs) on u = j / TABLE_PER_UNIT, j = 0..
    table: Vec<f64>,
}

impl Resampler {
    /// A resampler of `n_in` samples starting at `t0_s`, step `dt_s`, to `rate_hz`.
    pub fn new(t0_s: f64, dt_s: f64, n_in: usize, rate_hz: f64) -> Result<Self, ResampleError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ResampleError::Step { dt_s });
        }
        let input_rate_hz = 1.0 / dt_s;
        if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= input_rate_hz) {
            return Err(ResampleError::Rate {
                rate_hz,
                input_rate_hz,
            });
        }
        let half_span_s = half_span_s(rate_hz);
        let span_s = 2.0 * half_span_s;
        let duration_s = n_in.saturating_sub(1) as f64 * dt_s;
        let t_end = t0_s + duration_s;
        let k0 = ((t0_s + half_span_s) * rate_hz).ceil() as i64;
        let k_last = ((t_end - half_span_s) * rate_hz).floor() as i64;
        if n_in < 2 || k_last < k0 {
            return Err(ResampleError::TooShort {
                duration_s,
                span_s,
                rate_hz,
            });
        }
        let beta = 0.1102 * (ATTENUATION_DB - 8.7);
        let u_h = half_span_s * rate_hz;
        let fc = 0.5 * (PASSBAND_FRACTION + STOPBAND_FRACTION); // in units of fs
        let n_tab = (u_h * TABLE_PER_UNIT).ceil() as usize + 2;
        let i0b = bessel_i0(beta);
        let table = (0..n_tab)
            .map(|j| {
                let u = j as f64 / TABLE_PER_UNIT;
                let r = u / u_h;
                if r >= 1.0 {
                    return 0.0;
                }
                let x = 2.0 * fc * u;
                let sinc = if x == 0.0 {
                    1.0
                } else {
                    (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x)
                };
                2.0 * fc * sinc * bessel_i0(beta * (1.0 - r * r).sqrt()) / i0b
            })
            .collect();
        Ok(Self {
            dt: dt_s,
            t0: t0_s,
            n_in,
            fs: rate_hz,
            half_span_s,
            k0,
            n_out: (k_last - k0 + 1) as usize,
            table,
        })
    }

    /// Output rate (Hz).
    pub fn rate_hz(&self) -> f64 {
        self.fs
    }

    /// Half the filter's span T_h (s): the time lost at each end of the record.
    pub fn half_span_s(&self) -> f64 {
        self.half_span_s
    }

    /// Output samples.
    pub fn len(&self) -> usize {
        self.n_out
    }

    /// Whether there are no output samples (never, once constructed).
    pub fn is_empty(&self) -> bool {
        self.n_out == 0
    }

    /// Output times (s): (k0 + k) / fs.
    pub fn times(&self) -> Vec<f64> {
        (0..self.n_out)
            .map(|k| (self.k0 + k as i64) as f64 / self.fs)
            .collect()
    }

    #[inline]
    fn kernel(&self, u: f64) -> f64 {
        let x = u.abs() * TABLE_PER_UNIT;
        let j = x as usize;
        if j + 1 >= self.table.len() {
            return 0.0;
        }
        let f = x - j as f64;
        self.table[j] + f * (self.table[j + 1] - self.table[j])
    }

    /// Output `k`'s time (s) and the first and last input sample inside its filter span
    /// (both non-decreasing in `k`).
    #[inline]
    fn taps(&self, k: usize) -> (f64, usize, usize) {
        let t = (self.k0 + k as i64) as f64 / self.fs;
        let lo = ((t - self.half_span_s - self.t0) / self.dt).ceil().max(0.0) as usize;
        let hi = (((t + self.half_span_s - self.t0) / self.dt).floor() as usize).min(self.n_in - 1);
        (t, lo, hi)
    }

    /// Resample every channel (each of the input grid's length); one output per channel.
    pub fn apply(&self, channels: &[&[f64]]) -> Result<Vec<Vec<f64>>, ResampleError> {
        for (index, c) in channels.iter().enumerate() {
            if c.len() != self.n_in {
                return Err(ResampleError::Length {
                    index,
                    expected: self.n_in,
                    found: c.len(),
                });
            }
        }
        let mut out: Vec<Vec<f64>> = channels
            .iter()
            .map(|_| Vec::with_capacity(self.n_out))
            .collect();
        let nc = channels.len();
        let mut w: Vec<f64> = Vec::new();
        let mut acc = vec![0.0; nc];
        // the input of a tile of TILE outputs, row-major (one row of nc channel values per
        // input sample), so that the inner loop reads contiguous memory
        let mut rows: Vec<f64> = Vec::new();
        for k_first in (0..self.n_out).step_by(TILE) {
            let k_end = (k_first + TILE).min(self.n_out);
            let first = self.taps(k_first).1;
            let last = self.taps(k_end - 1).2;
            rows.clear();
            rows.resize((last - first + 1) * nc, 0.0);
            for (j, c) in channels.iter().enumerate() {
                for (i, x) in c[first..=last].iter().enumerate() {
                    rows[i * nc + j] = *x;
                }
            }
            for k in k_first..k_end {
                let (t, lo, hi) = self.taps(k);
                w.clear();
                let mut sum = 0.0;
                for n in lo..=hi {
                    let tn = self.t0 + n as f64 * self.dt;
                    let h = self.kernel((t - tn) * self.fs);
                    w.push(h);
                    sum += h;
                }
                // taps outer, channels inner: one independent accumulator per channel (the
                // adds of a channel do not wait for each other), each channel still summed in
                // tap order from -0.0 as `Iterator::sum` does, so the numbers are the same bits
                // as a dot product per channel
                acc.fill(-0.0);
                for (n, h) in (lo..=hi).zip(&w) {
                    let row = &rows[(n - first) * nc..(n - first + 1) * nc];
                    for (a, x) in acc.iter_mut().zip(row) {
                        *a += x * h;
                    }
                }
                for (a, o) in acc.iter().zip(out.iter_mut()) {
                    o.push(a / sum);
                }
            }
        }
        Ok(out)
    }
}

/// SplitMix64 (Steele, Lea, Flood 2014): seeds the generator below.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a hash of a channel name: its noise stream, so that a channel's noise does not depend
/// on which other channels a file holds.
pub fn stream_of(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// Standard normal deviates: xoshiro256** (Blackman, Vigna 2018) seeded by SplitMix64 from
/// (seed, stream), Box-Muller transform. Reproducible across platforms (integer arithmetic,
/// then `ln`, `sqrt`, `sin`, `cos` of f64).
#[derive(Debug, Clone)]
pub struct Gaussian {
    s: [u64; 4],
    spare: Option<f64>,
}

impl Gaussian {
    /// The generator of `stream` under `seed`.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut sm = seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03);
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Self { s, spare: None }
    }

    fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1] (53 bits).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// One standard normal deviate.
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let phi = std::f64::consts::TAU * self.uniform();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }
}

/// Signal power about the mean (the variance, population form) of `x`.
pub fn power_about_mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n
}

/// Add white Gaussian noise to `x` at `snr_db`: variance sigma^2 = P / 10^(SNR/10) with P the
/// signal power about the mean of `x` ([`power_about_mean`]; a constant gets no noise), drawn
/// from [`Gaussian::new`]`(seed, stream)`. Returns sigma (units of `x`).
pub fn add_noise(x: &mut [f64], snr_db: f64, seed: u64, stream: u64) -> Result<f64, ResampleError> {
    if !snr_db.is_finite() {
        return Err(ResampleError::Snr { snr_db });
    }
    let sigma = (power_about_mean(x) / 10f64.powf(snr_db / 10.0)).sqrt();
    let mut g = Gaussian::new(seed, stream);
    for v in x.iter_mut() {
        *v += sigma * g.sample();
    }
    Ok(sigma)
}
