//! Condition indicators of a sampled signal, eqs. 3-4 of the paper: RMS of the
//! mean-removed signal and (non-excess) kurtosis, plus mean and peak-to-peak.

/// Indicators of one signal, computed on exactly the samples given. Not serialisable by
/// itself: the signal's unit belongs in the keys, so outputs serialise through
/// [`serialize_m`] (the signals of the outputs are all lengths).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Indicators {
    /// RMS about the mean, eq. 3 (signal units).
    pub rms: f64,
    /// Kurtosis, eq. 4 (dimensionless; Gaussian 3, sine 1.5). NaN-free: 0 for a constant.
    pub kurtosis: f64,
    /// Maximum minus minimum (signal units).
    pub peak_to_peak: f64,
    /// Mean (signal units).
    pub mean: f64,
}

impl Indicators {
    /// Indicators of `x` (two passes: mean first, then central moments, for accuracy).
    /// An empty slice gives all zeros.
    pub fn of(x: &[f64]) -> Self {
        if x.is_empty() {
            return Self {
                rms: 0.0,
                kurtosis: 0.0,
                peak_to_peak: 0.0,
                mean: 0.0,
            };
        }
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let (mut m2, mut m4) = (0.0, 0.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in x {
            let d = v - mean;
            let d2 = d * d;
            m2 += d2;
            m4 += d2 * d2;
            lo = lo.min(v);
            hi = hi.max(v);
        }
        m2 /= n;
        m4 /= n;
        Self {
            rms: m2.sqrt(),
            kurtosis: if m2 > 0.0 { m4 / (m2 * m2) } else { 0.0 },
            peak_to_peak: hi - lo,
            mean,
        }
    }
}

/// Serialise the indicators of a signal in metres with the unit in each key: `rms_m`,
/// `kurtosis` (dimensionless), `peak_to_peak_m`, `mean_m` (for serde's `serialize_with`).
pub fn serialize_m<S: serde::Serializer>(ind: &Indicators, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct;
    let mut st = s.serialize_struct("Indicators", 4)?;
    st.serialize_field("rms_m", &ind.rms)?;
    st.serialize_field("kurtosis", &ind.kurtosis)?;
    st.serialize_field("peak_to_peak_m", &ind.peak_to_peak)?;
    st.serialize_field("mean_m", &ind.mean)?;
    st.end()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sine_closed_forms() {
        // A sampled sine over whole periods: RMS = A/sqrt(2), kurtosis = 3/2 exactly
        // (E[sin^4]/E[sin^2]^2 = (3/8)/(1/4)), p2p = 2A for samples that hit the peaks.
        let a = 2.5;
        let n = 4000;
        let x: Vec<f64> = (0..n)
            .map(|i| 1.0 + a * (2.0 * PI * 5.0 * i as f64 / n as f64).sin())
            .collect();
        let ind = Indicators::of(&x);
        assert!((ind.rms - a / 2f64.sqrt()).abs() < 1e-12);
        assert!((ind.kurtosis - 1.5).abs() < 1e-12);
        assert!((ind.mean - 1.0).abs() < 1e-12);
        assert!((ind.peak_to_peak - 2.0 * a).abs() < 1e-9);
    }

    #[test]
    fn impulsive_signal_has_high_kurtosis() {
        // One spike of height h in n zeros: kurtosis -> n for large n (direct computation:
        // mean h/n, m2 ~ h^2/n, m4 ~ h^4/n).
        let n = 1000;
        let mut x = vec![0.0; n];
        x[10] = 1.0;
        let ind = Indicators::of(&x);
        let mean = 1.0 / n as f64;
        let m2 = ((1.0 - mean).powi(2) + (n as f64 - 1.0) * mean * mean) / n as f64;
        let m4 = ((1.0 - mean).powi(4) + (n as f64 - 1.0) * mean.powi(4)) / n as f64;
        assert!((ind.kurtosis - m4 / (m2 * m2)).abs() < 1e-9 * ind.kurtosis);
        assert!(ind.kurtosis > 900.0);
        assert_eq!(Indicators::of(&[3.0; 5]).kurtosis, 0.0);
    }
}
