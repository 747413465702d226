//! Involute spur pair on the standard centre distance: radii, line of action, path of
//! contact, contact zones, tooth-pair positions versus pinion angle, and the kinematics
//! (radii of curvature, rolling and sliding speeds) at a mesh position.
//!
//! Mesh position `s` is the distance (m) along the line of action from the pinion's
//! base-circle tangency point N1 toward the gear's tangency point N2. A pinion turning by
//! `d theta` moves every contact point by `r_bp d theta` along the line of action.

use crate::config::Config;
use crate::error::GeometryError;
use std::f64::consts::PI;

/// Radii of one gear (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearRadii {
    /// Number of teeth.
    pub teeth: u32,
    /// Pitch radius r = m Z / 2.
    pub pitch_m: f64,
    /// Base radius r_b = r cos(alpha_0).
    pub base_m: f64,
    /// Tip (addendum) radius r_a = r + h_a* m.
    pub tip_m: f64,
    /// Root radius r_f = r - h_f* m.
    pub root_m: f64,
}

impl GearRadii {
    fn new(teeth: u32, module_m: f64, alpha0: f64, ha: f64, hf: f64) -> Self {
        let pitch_m = module_m * teeth as f64 / 2.0;
        Self {
            teeth,
            pitch_m,
            base_m: pitch_m * alpha0.cos(),
            tip_m: pitch_m + ha * module_m,
            root_m: pitch_m - hf * module_m,
        }
    }

    /// True when the root circle lies below the base circle (Z <= 41 for the standard
    /// 20 deg rack): the tooth then has a non-involute straight flank between the two.
    pub fn root_below_base(&self) -> bool {
        self.root_m < self.base_m
    }
}

/// Which region of the mesh cycle a position falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactZone {
    /// Two pairs share the load.
    Double,
    /// One pair carries the whole load.
    Single,
}

/// One tooth pair in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairInContact {
    /// Index of the pinion tooth (0 = the tooth that can carry the crack).
    pub pinion_tooth: u32,
    /// Mesh position s (m).
    pub s_m: f64,
}

/// Kinematics at one contact point for a given pinion speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// Pinion radius of curvature rho_p = s (m); also the pinion friction arm.
    pub rho_pinion_m: f64,
    /// Gear radius of curvature rho_g = N1N2 - s (m); also the gear friction arm.
    pub rho_gear_m: f64,
    /// Equivalent radius R = rho_p rho_g / (rho_p + rho_g) (m).
    pub r_eq_m: f64,
    /// Pinion surface speed along the line of contact u_p = omega_p rho_p (m/s).
    pub u_pinion_m_s: f64,
    /// Gear surface speed u_g = omega_g rho_g (m/s).
    pub u_gear_m_s: f64,
    /// Entrainment (mean rolling) speed u_e = (u_p + u_g)/2 (m/s).
    pub u_entrain_m_s: f64,
    /// Sliding speed u_s = u_p - u_g (m/s): negative before the pitch point, positive after.
    pub u_slide_m_s: f64,
    /// Slide-to-roll ratio u_s / u_e.
    pub slide_roll_ratio: f64,
}

/// Geometry of the pair.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    /// Pinion radii.
    pub pinion: GearRadii,
    /// Gear radii.
    pub gear: GearRadii,
    /// Pressure angle alpha_0 (rad).
    pub pressure_angle_rad: f64,
    /// Module (m).
    pub module_m: f64,
    /// Centre distance a = r_p + r_g (m).
    pub centre_distance_m: f64,
    /// Base pitch p_b = pi m cos(alpha_0) (m).
    pub base_pitch_m: f64,
    /// Length N1N2 = a sin(alpha_0) of the line of action between the tangency points (m).
    pub n1n2_m: f64,
    /// Start of the path of contact s_A (gear tip meets the pinion root side) (m).
    pub s_start_m: f64,
    /// End of the path of contact s_E (pinion tip) (m).
    pub s_end_m: f64,
    /// Pitch point s_P = r_bp tan(alpha_0) (m).
    pub s_pitch_m: f64,
}

impl GearPair {
    /// Build from the validated configuration.
    pub fn from_config(cfg: &Config) -> Result<Self, GeometryError> {
        let g = &cfg.gear;
        Self::new(
            g.teeth_pinion,
            g.teeth_gear,
            g.module_m,
            g.pressure_angle_deg.to_radians(),
            g.addendum_coef,
            g.dedendum_coef,
        )
    }

    /// Build from the basic data; standard teeth on the standard centre distance.
    pub fn new(
        teeth_pinion: u32,
        teeth_gear: u32,
        module_m: f64,
        pressure_angle_rad: f64,
        addendum_coef: f64,
        dedendum_coef: f64,
    ) -> Result<Self, GeometryError> {
        let a0 = pressure_angle_rad;
        let pinion = GearRadii::new(teeth_pinion, module_m, a0, addendum_coef, dedendum_coef);
        let gear = GearRadii::new(teeth_gear, module_m, a0, addendum_coef, dedendum_coef);
        let centre_distance_m = pinion.pitch_m + gear.pitch_m;
        let n1n2_m = centre_distance_m * a0.sin();
        let s_start_m = n1n2_m - (gear.tip_m.powi(2) - gear.base_m.powi(2)).sqrt();
        let s_end_m = (pinion.tip_m.powi(2) - pinion.base_m.powi(2)).sqrt();
        let base_pitch_m = PI * module_m * a0.cos();
        // The gear tip must meet the pinion on its involute, i.e. above its base circle and
        // above its root circle (the start of the active profile).
        let s_root_pinion = (pinion.root_m.powi(2) - pinion.base_m.powi(2))
            .max(0.0)
            .sqrt();
        if s_start_m <= s_root_pinion {
            return Err(GeometryError::Interference { s_start_m });
        }
        let pair = Self {
            pinion,
            gear,
            pressure_angle_rad: a0,
            module_m,
            centre_distance_m,
            base_pitch_m,
            n1n2_m,
            s_start_m,
            s_end_m,
            s_pitch_m: pinion.base_m * a0.tan(),
        };
        let eps = pair.contact_ratio();
        if !(1.0..2.0).contains(&eps) {
            return Err(GeometryError::ContactRatio { contact_ratio: eps });
        }
        Ok(pair)
    }

    /// Transverse contact ratio (s_E - s_A) / p_b.
    pub fn contact_ratio(&self) -> f64 {
        (self.s_end_m - self.s_start_m) / self.base_pitch_m
    }

    /// The single-contact zone [s_E - p_b, s_A + p_b] (m).
    pub fn single_zone_m(&self) -> (f64, f64) {
        (
            self.s_end_m - self.base_pitch_m,
            self.s_start_m + self.base_pitch_m,
        )
    }

    /// Zone of a position on the path of contact.
    pub fn zone(&self, s_m: f64) -> Result<ContactZone, GeometryError> {
        self.check_on_path(s_m)?;
        let (lo, hi) = self.single_zone_m();
        Ok(if s_m > lo && s_m < hi {
            ContactZone::Single
        } else {
            ContactZone::Double
        })
    }

    /// Error unless `s_m` lies on the path of contact.
    pub fn check_on_path(&self, s_m: f64) -> Result<(), GeometryError> {
        let tol = 1e-12;
        if s_m.is_finite() && s_m >= self.s_start_m - tol && s_m <= self.s_end_m + tol {
            Ok(())
        } else {
            Err(GeometryError::OutsidePath {
                s_m,
                min_m: self.s_start_m,
                max_m: self.s_end_m,
            })
        }
    }

    /// Pinion rotation (rad) over one mesh period, 2 pi / Z_p.
    pub fn mesh_angle_rad(&self) -> f64 {
        2.0 * PI / self.pinion.teeth as f64
    }

    /// Tooth pairs in contact at pinion angle `theta_rad` (any real value; periodic in 2 pi).
    ///
    /// At theta = 0 pinion tooth 0 enters contact at s_A; tooth j trails tooth 0 by j base
    /// pitches, so s_j = s_A + r_bp theta - j p_b (mod Z_p p_b = 2 pi r_bp). Returns the
    /// pairs ordered by increasing s (the first is the one nearer the start of the path);
    /// the second slot is `None` in single contact. Allocation-free.
    pub fn pairs_in_contact(&self, theta_rad: f64) -> [Option<PairInContact>; 2] {
        let zp = self.pinion.teeth;
        // = 2 pi r_bp
        let circumference = zp as f64 * self.base_pitch_m;
        // travel = x rem_euclid circumference, by floor (fmod is a software loop on this
        // target); the guards keep it in [0, circumference) against rounding
        let x = self.pinion.base_m * theta_rad;
        let mut travel = x - circumference * (x / circumference).floor();
        if travel >= circumference {
            travel -= circumference;
        } else if travel < 0.0 {
            travel += circumference;
        }
        // Tooth 0 is at s_A + travel; the tooth at the path start has travelled least.
        // Candidate j: the teeth whose s lies in [s_A, s_E].
        let mut out = [None, None];
        let mut n = 0;
        // Tooth with smallest non-negative travel is j0 = floor(travel / p_b).
        let j0 = (travel / self.base_pitch_m).floor() as i64;
        for k in 0..3i64 {
            let j = j0 - k; // teeth further along the path
            let s = self.s_start_m + travel - j as f64 * self.base_pitch_m;
            if s >= self.s_start_m - 1e-15 && s <= self.s_end_m && n < 2 {
                let tooth = j.rem_euclid(zp as i64) as u32;
                out[n] = Some(PairInContact {
                    pinion_tooth: tooth,
                    s_m: s,
                });
                n += 1;
            }
        }
        out
    }

    /// Position s of pinion tooth `tooth` at angle `theta_rad`, whether or not in contact
    /// (the value in [s_A, s_A + 2 pi r_bp)).
    pub fn tooth_position_m(&self, tooth: u32, theta_rad: f64) -> f64 {
        let circumference = self.pinion.teeth as f64 * self.base_pitch_m;
        let travel = self.pinion.base_m * theta_rad - tooth as f64 * self.base_pitch_m;
        self.s_start_m + travel.rem_euclid(circumference)
    }

    /// Radius of curvature of the pinion and the gear at `s_m` (m).
    pub fn curvature_radii_m(&self, s_m: f64) -> (f64, f64) {
        (s_m, self.n1n2_m - s_m)
    }

    /// Kinematics at `s_m` for the pinion speed `omega_pinion_rad_s` (rad/s), rigid-body
    /// rotation with the gear at omega_p Z_p / Z_g.
    pub fn kinematics(&self, s_m: f64, omega_pinion_rad_s: f64) -> ContactKinematics {
        let (rho_p, rho_g) = self.curvature_radii_m(s_m);
        let omega_g = omega_pinion_rad_s * self.pinion.teeth as f64 / self.gear.teeth as f64;
        let u_p = omega_pinion_rad_s * rho_p;
        let u_g = omega_g * rho_g;
        let u_e = 0.5 * (u_p + u_g);
        let u_s = u_p - u_g;
        ContactKinematics {
            rho_pinion_m: rho_p,
            rho_gear_m: rho_g,
            r_eq_m: rho_p * rho_g / (rho_p + rho_g),
            u_pinion_m_s: u_p,
            u_gear_m_s: u_g,
            u_entrain_m_s: u_e,
            u_slide_m_s: u_s,
            slide_roll_ratio: if u_e != 0.0 { u_s / u_e } else { 0.0 },
        }
    }
}

/// rpm to rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * 2.0 * PI / 60.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> GearPair {
        GearPair::new(42, 86, 2.5e-3, 20f64.to_radians(), 1.0, 1.25).unwrap()
    }

    #[test]
    fn pairs_cover_the_cycle_with_one_or_two() {
        let g = paper();
        let n = 4000;
        for i in 0..n {
            let th = 2.0 * PI * i as f64 / n as f64;
            let p = g.pairs_in_contact(th);
            assert!(p[0].is_some());
            let s0 = p[0].unwrap().s_m;
            assert!((g.tooth_position_m(p[0].unwrap().pinion_tooth, th) - s0).abs() < 1e-15);
            if let Some(q) = p[1] {
                // two pairs are one base pitch apart
                assert!(((q.s_m - s0) - g.base_pitch_m).abs() < 1e-12);
            }
        }
    }
}
