//! Pair and mesh stiffness along the path of contact (eqs. 10-11).
//!
//! A tooth pair in contact at mesh position `s` is a series connection of the pinion tooth
//! (roll length `s` from N1) and the gear tooth (roll length `N1N2 - s` from N2), each with
//! bending, shear, axial and fillet-foundation compliance. Their sum is the
//! load-independent pair compliance `1/k_li` of eq. 10. The traditional model adds the
//! constant Hertz compliance; the load-dependent models add `1/k_c` from the contact maps.
//! The total mesh stiffness sums the pairs in contact (eq. 11).

use super::{
    hertz_stiffness_n_per_m, Crack, StiffnessError, ToothCompliance, ToothModel, ToothParams,
};
use crate::config::{Config, LimitLineShape, SeverityReference as CfgSeverity};
use crate::geometry::GearPair;

/// Compliances of the two teeth of one pair (m/N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCompliance {
    /// Pinion tooth.
    pub pinion: ToothCompliance,
    /// Gear tooth.
    pub gear: ToothCompliance,
}

impl PairCompliance {
    /// 1/k_li of eq. 10 (m/N).
    pub fn load_independent_m_per_n(&self) -> f64 {
        self.pinion.total() + self.gear.total()
    }
}

/// Structural stiffness model of the pair with an optional crack on pinion tooth 0.
#[derive(Debug, Clone)]
pub struct MeshStiffness {
    /// Pair geometry.
    pub pair: GearPair,
    pinion_healthy: ToothModel,
    pinion_cracked: ToothModel,
    gear: ToothModel,
    /// Crack on pinion tooth 0 (None = healthy gear pair).
    pub crack: Option<Crack>,
    /// Constant Hertz stiffness k_h = pi E L / (4 (1 - nu^2)) (N/m), traditional model.
    pub hertz_n_per_m: f64,
}

/// Time-varying mesh stiffness sampled over one pinion revolution.
#[derive(Debug, Clone, PartialEq)]
pub struct Revolution {
    /// Pinion angle (rad), cell mid-points of a uniform grid over [0, 2 pi).
    pub theta_rad: Vec<f64>,
    /// For each sample, the pairs in contact: (pinion tooth, s (m), k_li (N/m)); second slot
    /// `None` in single contact.
    pub pairs: Vec<[Option<PairSample>; 2]>,
    /// Total mesh stiffness with the constant Hertz contact, sum over pairs of
    /// 1/(1/k_li + 1/k_h) (N/m), eq. 11 with the traditional contact.
    pub k_mesh_hertz_n_per_m: Vec<f64>,
}

/// One tooth pair at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSample {
    /// Pinion tooth index (0 = cracked tooth).
    pub pinion_tooth: u32,
    /// Mesh position (m).
    pub s_m: f64,
    /// Load-independent pair stiffness k_li (N/m), eq. 10.
    pub k_li_n_per_m: f64,
}

/// Summary statistics of a stiffness signal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Mean (N/m).
    #[serde(rename = "mean_n_per_m")]
    pub mean: f64,
    /// Minimum (N/m).
    #[serde(rename = "min_n_per_m")]
    pub min: f64,
    /// Maximum (N/m).
    #[serde(rename = "max_n_per_m")]
    pub max: f64,
}

impl Stats {
    /// Stats of a non-empty slice.
    pub fn of(v: &[f64]) -> Self {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let min = v.iter().copied().fold(f64::INFINITY, f64::min);
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self { mean, min, max }
    }
}

/// Tooth parameters of the pinion and the gear from the configuration.
pub fn tooth_params(cfg: &Config) -> (ToothParams, ToothParams) {
    let g = &cfg.gear;
    let m = &cfg.material;
    let mk = |teeth, youngs_pa, poisson, bore_radius_m| ToothParams {
        teeth,
        module_m: g.module_m,
        pressure_angle_rad: g.pressure_angle_deg.to_radians(),
        addendum_coef: g.addendum_coef,
        dedendum_coef: g.dedendum_coef,
        face_width_m: g.face_width_m,
        youngs_pa,
        poisson,
        bore_radius_m,
    };
    (
        mk(
            g.teeth_pinion,
            m.youngs_pinion_pa,
            m.poisson_pinion,
            g.bore_radius_pinion_m,
        ),
        mk(
            g.teeth_gear,
            m.youngs_gear_pa,
            m.poisson_gear,
            g.bore_radius_gear_m,
        ),
    )
}

/// The crack of the configuration with severity `severity` (None when zero).
pub fn crack_from_config(cfg: &Config, severity: f64) -> Option<Crack> {
    (severity > 0.0).then(|| Crack {
        angle_rad: cfg.crack.angle_deg.to_radians(),
        severity,
        reference: match cfg.crack.severity_reference {
            CfgSeverity::ThroughThickness => super::SeverityReference::ThroughThickness,
            CfgSeverity::CentreLine => super::SeverityReference::CentreLine,
        },
        limit_line: match cfg.crack.limit_line {
            LimitLineShape::Parabolic => super::LimitLine::Parabolic,
            LimitLineShape::Straight => super::LimitLine::Straight,
            LimitLineShape::Parallel => super::LimitLine::Parallel,
            LimitLineShape::ChenShao => super::LimitLine::ChenShao,
        },
        affects_foundation: cfg.crack.affects_foundation,
    })
}

impl MeshStiffness {
    /// Model of the configured pair with the configured crack angle and `severity`.
    pub fn from_config(cfg: &Config, severity: f64) -> crate::Result<Self> {
        let pair = GearPair::from_config(cfg)?;
        let (p, g) = tooth_params(cfg);
        let crack = crack_from_config(cfg, severity);
        // Each body contributes half of the equal-material Hertz compliance
        // 4 (1 - nu^2) / (pi E L), so dissimilar materials combine in series.
        let hertz_n_per_m = 1.0
            / (1.0 / (2.0 * hertz_stiffness_n_per_m(p.youngs_pa, p.poisson, p.face_width_m))
                + 1.0 / (2.0 * hertz_stiffness_n_per_m(g.youngs_pa, g.poisson, g.face_width_m)));
        Ok(Self {
            pinion_healthy: ToothModel::new(&p, None)?,
            pinion_cracked: ToothModel::new(&p, crack)?,
            gear: ToothModel::new(&g, None)?,
            pair,
            crack,
            hertz_n_per_m,
        })
    }

    /// Compliances of the pair at `s_m`; `cracked` selects the cracked pinion tooth.
    pub fn pair_compliance(
        &self,
        s_m: f64,
        cracked: bool,
    ) -> Result<PairCompliance, StiffnessError> {
        let pinion = if cracked {
            &self.pinion_cracked
        } else {
            &self.pinion_healthy
        };
        Ok(PairCompliance {
            pinion: pinion.compliance(s_m)?,
            gear: self.gear.compliance(self.pair.n1n2_m - s_m)?,
        })
    }

    /// Load-independent pair stiffness k_li (N/m) of eq. 10 at `s_m`.
    pub fn k_li_n_per_m(&self, s_m: f64, cracked: bool) -> Result<f64, StiffnessError> {
        Ok(1.0
            / self
                .pair_compliance(s_m, cracked)?
                .load_independent_m_per_n())
    }

    /// Pair stiffness with the constant Hertz contact, 1/(1/k_li + 1/k_h) (N/m).
    pub fn k_pair_hertz_n_per_m(&self, s_m: f64, cracked: bool) -> Result<f64, StiffnessError> {
        Ok(1.0 / (1.0 / self.k_li_n_per_m(s_m, cracked)? + 1.0 / self.hertz_n_per_m))
    }

    /// Time-varying mesh stiffness over one pinion revolution with `samples_per_mesh`
    /// samples per mesh period; the cracked tooth (0) meshes once, starting at theta = 0.
    pub fn revolution(&self, samples_per_mesh: usize) -> Result<Revolution, StiffnessError> {
        let n = samples_per_mesh * self.pair.pinion.teeth as usize;
        let mut out = Revolution {
            theta_rad: Vec::with_capacity(n),
            pairs: Vec::with_capacity(n),
            k_mesh_hertz_n_per_m: Vec::with_capacity(n),
        };
        for i in 0..n {
            // mid-point samples: a sample never sits exactly on the entry of a pair (which
            // happens at whole mesh periods), so every mesh cycle is sampled alike
            let theta = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
            let mut row = [None, None];
            let mut k_total = 0.0;
            for (slot, p) in self.pair.pairs_in_contact(theta).iter().enumerate() {
                if let Some(p) = p {
                    let cracked = self.crack.is_some() && p.pinion_tooth == 0;
                    let k_li = self.k_li_n_per_m(p.s_m, cracked)?;
                    k_total += 1.0 / (1.0 / k_li + 1.0 / self.hertz_n_per_m);
                    row[slot] = Some(PairSample {
                        pinion_tooth: p.pinion_tooth,
                        s_m: p.s_m,
                        k_li_n_per_m: k_li,
                    });
                }
            }
            out.theta_rad.push(theta);
            out.pairs.push(row);
            out.k_mesh_hertz_n_per_m.push(k_total);
        }
        Ok(out)
    }
}

impl Revolution {
    /// Stats over the whole revolution.
    pub fn stats(&self) -> Stats {
        Stats::of(&self.k_mesh_hertz_n_per_m)
    }

    /// Stats over one mesh period in which neither pair is pinion tooth 0 (the healthy part
    /// of the revolution), taken half a revolution away from the cracked tooth.
    pub fn healthy_cycle_stats(&self, teeth_pinion: u32) -> Stats {
        let per_mesh = self.theta_rad.len() / teeth_pinion as usize;
        let start = per_mesh * (teeth_pinion as usize / 2);
        Stats::of(&self.k_mesh_hertz_n_per_m[start..start + per_mesh])
    }
}
