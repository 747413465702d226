//! How far the surrogate window is from the coupled one (eqs. 3-4 and pointwise bounds).

use crate::dynamics::run::Record;

/// How far the surrogate window is from the coupled one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CheckDiff {
    /// |RMS_s - RMS_c| / RMS_c of the DTE (eq. 3, about its mean).
    pub dte_rms_rel: f64,
    /// |K_s - K_c| / K_c of the DTE (eq. 4).
    pub dte_kurtosis_rel: f64,
    /// Relative difference of the DTE peak-to-peak.
    pub dte_peak_to_peak_rel: f64,
    /// Largest pointwise |DTE_s - DTE_c| over the coupled peak-to-peak.
    pub dte_max_abs_over_p2p: f64,
    /// |mean_s - mean_c| of the DTE over the coupled peak-to-peak.
    pub dte_mean_over_p2p: f64,
    /// Largest pointwise relative difference of the central film of the pairs in contact.
    pub h_c_max_rel: f64,
    /// Largest pointwise |mu_s - mu_c| over the window's largest coupled |mu| (mu passes
    /// through zero at the pitch point, where a pointwise ratio means nothing).
    pub mu_max_rel: f64,
    /// Largest pointwise |F_s - F_c| of the tooth forces over the largest coupled one.
    pub tooth_force_max_rel: f64,
}

impl CheckDiff {
    /// Compare two records of the same window (same steps).
    pub fn of(sur: &Record, cou: &Record) -> Self {
        use crate::analysis::indicators::Indicators;
        let (is, ic) = (Indicators::of(&sur.dte), Indicators::of(&cou.dte));
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let n = sur.dte.len().min(cou.dte.len());
        let mut dte_max: f64 = 0.0;
        let (mut hc, mut dmu, mut mu_c, mut df, mut f_c): (f64, f64, f64, f64, f64) =
            (0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            dte_max = dte_max.max((sur.dte[i] - cou.dte[i]).abs());
            for j in 0..2 {
                let (hs, hcc) = (sur.h_c[i][j], cou.h_c[i][j]);
                if hs > 0.0 && hcc > 0.0 {
                    hc = hc.max(rel(hs, hcc));
                }
                dmu = dmu.max((sur.mu[i][j] - cou.mu[i][j]).abs());
                mu_c = mu_c.max(cou.mu[i][j].abs());
                df = df.max((sur.tooth_force[i][j] - cou.tooth_force[i][j]).abs());
                f_c = f_c.max(cou.tooth_force[i][j].abs());
            }
        }
        Self {
            dte_rms_rel: rel(is.rms, ic.rms),
            dte_kurtosis_rel: rel(is.kurtosis, ic.kurtosis),
            dte_peak_to_peak_rel: rel(is.peak_to_peak, ic.peak_to_peak),
            dte_max_abs_over_p2p: dte_max / ic.peak_to_peak,
            dte_mean_over_p2p: (is.mean - ic.mean).abs() / ic.peak_to_peak,
            h_c_max_rel: hc,
            mu_max_rel: if mu_c > 0.0 { dmu / mu_c } else { 0.0 },
            tooth_force_max_rel: if f_c > 0.0 { df / f_c } else { 0.0 },
        }
    }
}
