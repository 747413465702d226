//! Straight root crack on one tooth (Chen & Shao 2011; limit lines after Tian 2004 / Chen &
//! Shao 2011 / Mohammed, Rantatalo & Aidanpaa 2013).
//!
//! # Geometry (tooth frame: x along the tooth centre line from the gear centre, y across it)
//! * The crack starts at the root point of the modelled flank, `(x_0, h_c)`: for Z >= 42 the
//!   point where the (extended) involute meets the root circle, `h_c = Y(a_f)` (42T, m 2.5:
//!   2.5802 mm, docs/physics.md section 4; the test reproduces it); for Z <= 41 the foot of the
//!   straight flank below the base circle, `h_c = r_b sin(alpha_2)`.
//! * It runs straight, towards the centre line and towards the gear body, at angle `v` to the
//!   centre line (paper: v = pi/3). Depth q: tip at `(x_0 - q cos v, h_q)`, `h_q = h_c - q sin v`
//!   (Chen & Shao's h_q). `h_q >= 0`: tip below (not past) the centre line; `h_q < 0`: past it.
//! * Severity: paper section 4, "ratio of actual crack depth to theoretical maximum value across
//!   tooth thickness", read in two ways ([`SeverityReference`]):
//!   `CentreLine`: `q_max = h_c / sin v`; `ThroughThickness`: `q_max = 2 h_c / sin v` (the
//!   crack's transverse projection equals the whole root thickness; 0.5 = centre line).
//! * Limit line (boundary of the unloaded material above the crack, [`LimitLine`]). The
//!   effective half thickness on the cracked side of a section is `min(h_x, y_lim(x))`
//!   (negative past the centre line), so `I_x = (h_x + y_eff)^3 L / 12`,
//!   `A_x = (h_x + y_eff) L` (Chen & Shao 2011, both cases; the shift of the neutral axis is
//!   neglected as there). Forms, with `xi = (x - x_q)/(x_a - x_q)` towards the tooth tip
//!   corner `(x_a, h_a)` on the cracked flank and `r_a` the tooth top on the centre line:
//!   - [`LimitLine::Parabolic`] (default, the project's `parabolic`): vertex at the crack tip,
//!     axis across the tooth (tangent parallel to the centre line at the crack tip, as Tian's
//!     line, where the stress flow turns round the tip), through the tooth tip corner:
//!     `y_lim = h_q + (h_a - h_q) xi^2`. My construction; it removes more material than the
//!     straight line.
//!   - [`LimitLine::ChenShao`]: `h_q >= 0`: Tian's line parallel to the centre line,
//!     `y_lim = h_q`; `h_q < 0`: the parabola from the crack tip to the tooth top on the
//!     addendum circle, vertex there and axis on the centre line,
//!     `y_lim = h_q sqrt((r_a - x)/(r_a - x_q))`. This is my reading of the paper ("limit line
//!     between the end point of crack and tip of addendum circle can be supposed to a
//!     parabola", past the centre line a second case applies) and of Chen & Shao 2011, as far
//!     as I remember the latter (its text could not be retrieved here).
//!   - [`LimitLine::ParabolicToothTipVertex`]: `y_lim = h_a - (h_a - h_q)(1 - xi)^2`.
//!   - [`LimitLine::Straight`]: `y_lim = h_q + (h_a - h_q) xi` (docs/physics.md's independent script).
//!   - [`LimitLine::Parallel`]: `y_lim = h_q` in both cases (only valid while the tooth tip keeps
//!     material, `h_q > -h_a`).
//!
//!   **Uncertain**: the exact published parabola could not be retrieved; which form the paper
//!   used is not known. `Parabolic`, `ChenShao` and `Parallel` are continuous at q -> 0 and through
//!   the centre-line case switch. `Straight` and `ParabolicToothTipVertex` jump at q = 0+
//!   (their q -> 0 limit still cuts the flank, whose half thickness is concave in x): the
//!   stiffness drops by 2-15% for an infinitesimal crack. docs/physics.md's independent numbers
//!   (straight line, healthy k_f) are reproduced to ~1% by `LimitLine::Straight` without
//!   foundation effect (tests), which validates the crack geometry (start, direction, depth).
//! * Crack effect on the fillet foundation (paper's alpha'_1, u'_f, S'_f from ref. \[7\]): the
//!   exact published form could not be retrieved; a physically reasoned version is used and
//!   documented in [`CrackGeometry::foundation_terms`].

use super::error::StiffnessError;

/// Which "theoretical maximum depth" the severity refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeverityReference {
    /// `q_max = h_c / sin v`: severity 1 puts the crack tip on the tooth centre line.
    CentreLine,
    /// `q_max = 2 h_c / sin v`: severity 1 means the crack's transverse projection equals the
    /// whole root thickness; 0.5 = centre line. The project's default; with it the paper's 70%
    /// is past the centre line.
    #[default]
    ThroughThickness,
}

impl SeverityReference {
    /// Exclusive upper bound of the severity for this reference (through-thickness crack).
    pub fn max_severity(self) -> f64 {
        match self {
            Self::CentreLine => 2.0,
            Self::ThroughThickness => 1.0,
        }
    }

    /// Maximum depth `q_max` (m) for root half thickness `h_c_m` and crack angle `angle_rad`.
    pub fn q_max_m(self, h_c_m: f64, angle_rad: f64) -> f64 {
        match self {
            Self::CentreLine => h_c_m / angle_rad.sin(),
            Self::ThroughThickness => 2.0 * h_c_m / angle_rad.sin(),
        }
    }
}

/// Shape of the limit line from the crack tip to the tooth tip (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitLine {
    /// Parabola, vertex at the crack tip, through the tooth tip corner (default; the
    /// project's configuration calls it `parabolic`).
    #[default]
    Parabolic,
    /// Parallel line below the centre line, parabola to the tooth top on the centre line past
    /// it (my reading of Chen & Shao 2011).
    ChenShao,
    /// Straight line from the crack tip to the tooth tip corner.
    Straight,
    /// Line parallel to the centre line through the crack tip (Tian 2004).
    Parallel,
    /// Parabola through the same two points with its vertex at the tooth tip corner (tangent
    /// parallel to the centre line there).
    ParabolicToothTipVertex,
}

/// A straight root crack on one tooth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crack {
    /// Angle v between crack and tooth centre line (rad); paper: pi/3.
    pub angle_rad: f64,
    /// q / q_max of `reference`; 0 = healthy.
    pub severity: f64,
    /// Meaning of the severity.
    pub reference: SeverityReference,
    /// Limit line model.
    pub limit_line: LimitLine,
    /// Whether the crack also changes the fillet-foundation compliance
    /// ([`CrackGeometry::foundation_terms`]); `true` in the paper's model (eq. 8 with
    /// alpha'_1, u'_f, S'_f). `false` reproduces models that keep the healthy k_f.
    pub affects_foundation: bool,
}

impl Crack {
    /// The paper's crack angle, pi/3.
    pub const PAPER_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_3;

    /// Crack with the paper's angle (pi/3), [`LimitLine::Parabolic`] and crack effect on the
    /// fillet foundation.
    pub fn new(severity: f64, reference: SeverityReference) -> Self {
        Self {
            angle_rad: Self::PAPER_ANGLE_RAD,
            severity,
            reference,
            limit_line: LimitLine::Parabolic,
            affects_foundation: true,
        }
    }

    /// Same crack with or without its effect on the fillet foundation.
    pub fn with_foundation_effect(mut self, affects_foundation: bool) -> Self {
        self.affects_foundation = affects_foundation;
        self
    }

    /// Same crack with another limit line.
    pub fn with_limit_line(mut self, limit_line: LimitLine) -> Self {
        self.limit_line = limit_line;
        self
    }

    /// Check angle and severity range (geometry-independent part).
    pub(crate) fn validate(&self) -> Result<(), StiffnessError> {
        let v = self.angle_rad;
        if !(v.is_finite() && v > 0.0 && v <= std::f64::consts::FRAC_PI_2) {
            return Err(StiffnessError::InvalidCrackAngle { angle_rad: v });
        }
        let max = self.reference.max_severity();
        let s = self.severity;
        if !(s.is_finite() && s >= 0.0 && s < max) {
            return Err(StiffnessError::InvalidCrack { severity: s, max });
        }
        Ok(())
    }
}

/// Resolved crack geometry on a given tooth (SI, tooth frame of the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackGeometry {
    /// Crack depth q (m).
    pub depth_m: f64,
    /// Crack angle v (rad).
    pub angle_rad: f64,
    /// Crack start on the centre-line axis, x_0 (m from gear centre).
    pub start_x_m: f64,
    /// Half thickness at the crack start, h_c (m).
    pub start_half_thickness_m: f64,
    /// Crack tip x (m), `x_0 - q cos v`.
    pub tip_x_m: f64,
    /// Crack tip y = h_q (m), `h_c - q sin v`; negative past the centre line.
    pub tip_y_m: f64,
    /// Tooth tip corner on the cracked flank, x (m).
    pub tooth_tip_x_m: f64,
    /// Tooth tip corner half thickness h_a (m).
    pub tooth_tip_y_m: f64,
    /// Tooth top on the centre line (tip radius r_a), x (m).
    pub tooth_top_x_m: f64,
    /// Limit line model.
    pub limit_line: LimitLine,
    /// Whether the fillet foundation is modified by the crack.
    pub affects_foundation: bool,
}

impl CrackGeometry {
    /// Build from the tooth geometry; `crack` must have been validated.
    pub(crate) fn new(
        crack: &Crack,
        start_x_m: f64,
        h_c_m: f64,
        tooth_tip_x_m: f64,
        tooth_tip_y_m: f64,
        tooth_top_x_m: f64,
    ) -> Self {
        let v = crack.angle_rad;
        let q = crack.severity * crack.reference.q_max_m(h_c_m, v);
        Self {
            depth_m: q,
            angle_rad: v,
            start_x_m,
            start_half_thickness_m: h_c_m,
            tip_x_m: start_x_m - q * v.cos(),
            tip_y_m: h_c_m - q * v.sin(),
            tooth_tip_x_m,
            tooth_tip_y_m,
            tooth_top_x_m,
            limit_line: crack.limit_line,
            affects_foundation: crack.affects_foundation,
        }
    }

    /// `true` when the crack tip is past the tooth centre line (Chen & Shao's case 2).
    pub fn past_centre_line(&self) -> bool {
        self.tip_y_m < 0.0
    }

    /// Limit line y (m) at section x (m); below the crack tip it is `h_q`.
    pub fn limit_y_m(&self, x_m: f64) -> f64 {
        let hq = self.tip_y_m;
        let xi = ((x_m - self.tip_x_m) / (self.tooth_tip_x_m - self.tip_x_m)).clamp(0.0, 1.0);
        match self.limit_line {
            LimitLine::Parallel => hq,
            LimitLine::Straight => hq + (self.tooth_tip_y_m - hq) * xi,
            LimitLine::ChenShao => {
                if hq >= 0.0 {
                    hq
                } else {
                    let r = (self.tooth_top_x_m - x_m) / (self.tooth_top_x_m - self.tip_x_m);
                    hq * r.clamp(0.0, 1.0).sqrt()
                }
            }
            LimitLine::Parabolic => hq + (self.tooth_tip_y_m - hq) * xi * xi,
            LimitLine::ParabolicToothTipVertex => {
                self.tooth_tip_y_m - (self.tooth_tip_y_m - hq) * (1.0 - xi) * (1.0 - xi)
            }
        }
    }

    /// Effective cracked-side half thickness of a section of half thickness `h_x_m` at `x_m`.
    pub fn effective_half_thickness_m(&self, x_m: f64, h_x_m: f64) -> f64 {
        h_x_m.min(self.limit_y_m(x_m))
    }

    /// Crack's effect on the Sainsot fillet-foundation terms of eq. 8 (physically reasoned
    /// version; the exact alpha'_1, u'_f, S'_f of Chen & Shao 2013 could not be retrieved).
    ///
    /// As in the paper's eq. 8, only alpha'_1, u'_f and S'_f change; L*, M*, P*, Q* keep their
    /// healthy values (they are "described in \[23\]", Sainsot, and the fits are not extrapolated).
    /// The load path into the gear body must pass through the uncracked ligament, which runs
    /// from the crack tip (`q cos v` below the crack start) to the other end of the root:
    ///
    /// ```text
    /// S'_f = S_f - q sin v          (crack's transverse projection removed from the root width)
    /// u'_f = u_f + q cos v / 2      (lever arm measured to the ligament's mid-depth)
    /// alpha'_1 = alpha_1            (tilt of the ligament neglected)
    /// ```
    ///
    /// All reduce to the healthy values at q = 0, and `u'_f/S'_f` grows with q, so k_f falls
    /// monotonically (checked over the whole flank for Z 20-86 in the tests). A first version
    /// with the root centre moved to the ligament's mid-line (`u'_f = u_f - (q sin v/2)
    /// tan(alpha_1)`) made k_f stiffer with the crack low on the flank, and was dropped.
    /// Returns `(alpha'_1, u'_f, S'_f)`; the healthy values if `affects_foundation` is false.
    pub fn foundation_terms(&self, alpha1_rad: f64, u_f_m: f64, s_f_m: f64) -> (f64, f64, f64) {
        if !self.affects_foundation {
            return (alpha1_rad, u_f_m, s_f_m);
        }
        let (sv, cv) = self.angle_rad.sin_cos();
        (
            alpha1_rad,
            u_f_m + 0.5 * self.depth_m * cv,
            s_f_m - self.depth_m * sv,
        )
    }
}
