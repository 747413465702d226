//! Operating profiles: pinion speed and torque over time, piecewise linear between points
//! (a test rig's run-up, coast-down or fluctuating load).
//!
//! Formulation (prescribed speed of the driving side). The rigid rotation follows the profile:
//! the pinion turns by theta_nom(t) = integral of Omega(t) dt, the gear by theta_nom Z_p / Z_g,
//! and the six coordinates of eqs. 1a-1f stay the vibration about that rotation. In those
//! coordinates a varying speed adds the inertial terms -J_p alpha and -J_g alpha Z_p / Z_g
//! (alpha = dOmega/dt) to eqs. 1a and 1b. The pinion torque T_p(t) is the profile's; the gear's
//! load torque is the one that keeps the drive on the prescribed rotation (a speed-controlled
//! brake): T_g = (T_p - J_p alpha) r_bg / r_bp - J_g alpha Z_p / Z_g, so the rigid-body mode
//! (r_bp theta_p = r_bg theta_g) carries no net force and the mean mesh force is
//! (T_p - J_p alpha) / r_bp. The mesh position, the mesh frequency and the entrainment and
//! sliding speeds follow the instantaneous rotation. At a constant profile every term reduces
//! to the constant-speed model (alpha = 0, theta_nom = Omega t).

/// One point of a profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
pub struct ProfilePoint {
    /// Time (s).
    pub t_s: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// Pinion torque (N m).
    pub torque_n_m: f64,
}

/// Errors of a profile, each naming the point (time) and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// Fewer than two points.
    #[error("{source_name}: a profile needs at least 2 points, found {found}")]
    TooShort {
        /// File or origin.
        source_name: String,
        /// Points found.
        found: usize,
    },
    /// A value is not finite or outside its range.
    #[error("{source_name}: at t = {t_s} s, {quantity} = {value} is outside {range}")]
    OutOfRange {
        /// File or origin.
        source_name: String,
        /// Time of the point (s).
        t_s: f64,
        /// Quantity name with units.
        quantity: &'static str,
        /// Value given.
        value: f64,
        /// Valid range.
        range: String,
    },
    /// Times do not increase.
    #[error(
        "{source_name}: time must increase strictly, but t = {t_s} s follows t = {previous_s} s"
    )]
    NotMonotone {
        /// File or origin.
        source_name: String,
        /// Offending time (s).
        t_s: f64,
        /// The time before it (s).
        previous_s: f64,
    },
    /// The file does not parse.
    #[error("{source_name}: {message}")]
    Parse {
        /// File or origin.
        source_name: String,
        /// What is wrong, with the line where known.
        message: String,
    },
}

/// A validated piecewise-linear profile starting at t = 0. Two profiles are equal when their
/// points are (wherever they were read from).
#[derive(Debug, Clone)]
pub struct Profile {
    /// Where the profile came from (file name), for errors.
    source_name: String,
    points: Vec<ProfilePoint>,
    /// Pinion angle of the rigid rotation at each point (rad): exact integral of the speed.
    angle_rad: Vec<f64>,
}

/// Instantaneous operating state from a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operating {
    /// Rigid-rotation pinion angle theta_nom (rad).
    pub angle_rad: f64,
    /// Pinion speed Omega (rad/s).
    pub omega_rad_s: f64,
    /// Pinion angular acceleration dOmega/dt (rad/s^2).
    pub alpha_rad_s2: f64,
    /// Pinion torque (N m).
    pub torque_n_m: f64,
}

const RPM: f64 = std::f64::consts::TAU / 60.0;

impl PartialEq for Profile {
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points
    }
}

impl Profile {
    /// Validate `points` (times strictly increasing from 0, speeds in (0, 1e5] rpm, torques in
    /// (0, 1e6] N m, all finite). `source_name` names the origin in errors.
    pub fn new(points: Vec<ProfilePoint>, source_name: &str) -> Result<Self, ProfileError> {
        let src = || source_name.to_string();
        if points.len() < 2 {
            return Err(ProfileError::TooShort {
                source_name: src(),
                found: points.len(),
            });
        }
        let range = |t_s: f64, quantity: &'static str, value: f64, lo: f64, hi: f64| {
            if value.is_finite() && value > lo && value <= hi {
                Ok(())
            } else {
                Err(ProfileError::OutOfRange {
                    source_name: src(),
                    t_s,
                    quantity,
                    value,
                    range: format!("({lo}, {hi:e}]"),
                })
            }
        };
        if !(points[0].t_s == 0.0) {
            return Err(ProfileError::OutOfRange {
                source_name: src(),
                t_s: points[0].t_s,
                quantity: "the first time (s)",
                value: points[0].t_s,
                range: "{0} (a profile starts at t = 0)".into(),
            });
        }
        for (i, p) in points.iter().enumerate() {
            if !p.t_s.is_finite() {
                return Err(ProfileError::OutOfRange {
                    source_name: src(),
                    t_s: p.t_s,
                    quantity: "time (s)",
                    value: p.t_s,
                    range: "finite".into(),
                });
            }
            if i > 0 && p.t_s <= points[i - 1].t_s {
                return Err(ProfileError::NotMonotone {
                    source_name: src(),
                    t_s: p.t_s,
                    previous_s: points[i - 1].t_s,
                });
            }
            range(p.t_s, "pinion speed (rpm)", p.speed_rpm, 0.0, 1e5)?;
            range(p.t_s, "pinion torque (N m)", p.torque_n_m, 0.0, 1e6)?;
        }
        let mut angle_rad = vec![0.0];
        for w in points.windows(2) {
            let dt = w[1].t_s - w[0].t_s;
            let last = *angle_rad.last().expect("non-empty");
            // the speed is linear over the segment: the trapezoid is exact
            angle_rad.push(last + 0.5 * (w[0].speed_rpm + w[1].speed_rpm) * RPM * dt);
        }
        Ok(Self {
            source_name: source_name.to_string(),
            points,
            angle_rad,
        })
    }

    /// A profile holding `speed_rpm` and `torque_n_m` for `duration_s`.
    pub fn constant(
        speed_rpm: f64,
        torque_n_m: f64,
        duration_s: f64,
    ) -> Result<Self, ProfileError> {
        Self::ramp(
            speed_rpm,
            speed_rpm,
            torque_n_m,
            duration_s,
            "constant profile",
        )
    }

    /// A linear speed ramp from `speed0_rpm` to `speed1_rpm` over `duration_s` at the constant
    /// torque `torque_n_m`, named `source_name`.
    pub fn ramp(
        speed0_rpm: f64,
        speed1_rpm: f64,
        torque_n_m: f64,
        duration_s: f64,
        source_name: &str,
    ) -> Result<Self, ProfileError> {
        let p = |t_s, speed_rpm| ProfilePoint {
            t_s,
            speed_rpm,
            torque_n_m,
        };
        Self::new(
            vec![p(0.0, speed0_rpm), p(duration_s, speed1_rpm)],
            source_name,
        )
    }

    /// Parse a TOML profile: `[[point]]` tables with `t_s`, `speed_rpm`, `torque_n_m`.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, ProfileError> {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct File {
            #[serde(default)]
            description: Option<String>,
            point: Vec<ProfilePoint>,
        }
        let f: File = toml::from_str(text).map_err(|e| ProfileError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        let _ = f.description;
        Self::new(f.point, source_name)
    }

    /// Parse a CSV profile with the header `t_s,speed_rpm,torque_n_m` (lines starting with
    /// `#` and blank lines are skipped).
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self, ProfileError> {
        let err = |line: usize, message: String| ProfileError::Parse {
            source_name: source_name.to_string(),
            message: format!("line {line}: {message}"),
        };
        let mut rows = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (hl, header) = rows.next().ok_or_else(|| err(1, "empty file".into()))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        if cols != ["t_s", "speed_rpm", "torque_n_m"] {
            return Err(err(
                hl + 1,
                format!("header {header:?}, expected \"t_s,speed_rpm,torque_n_m\""),
            ));
        }
        let mut points = Vec::new();
        for (i, line) in rows {
            let v: Vec<&str> = line.split(',').map(str::trim).collect();
            if v.len() != 3 {
                return Err(err(i + 1, format!("{} fields, expected 3", v.len())));
            }
            let num = |s: &str| {
                s.parse::<f64>()
                    .map_err(|_| err(i + 1, format!("{s:?} is not a number")))
            };
            points.push(ProfilePoint {
                t_s: num(v[0])?,
                speed_rpm: num(v[1])?,
                torque_n_m: num(v[2])?,
            });
        }
        Self::new(points, source_name)
    }

    /// The points.
    pub fn points(&self) -> &[ProfilePoint] {
        &self.points
    }

    /// Duration (s).
    pub fn duration_s(&self) -> f64 {
        self.points.last().expect("validated").t_s
    }

    /// (smallest, largest) pinion speed (rpm).
    pub fn speed_range_rpm(&self) -> (f64, f64) {
        self.range_of(|p| p.speed_rpm)
    }

    /// (smallest, largest) pinion torque (N m).
    pub fn torque_range_n_m(&self) -> (f64, f64) {
        self.range_of(|p| p.torque_n_m)
    }

    /// (smallest, largest) of `f` over the points (the extremes of a piecewise-linear
    /// profile lie at its points).
    fn range_of(&self, f: fn(&ProfilePoint) -> f64) -> (f64, f64) {
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(f(p)), hi.max(f(p)))
            })
    }

    /// Whether the profile stays inside a map: every speed inside the map's speed axis
    /// `speeds_rpm` (min, max) (speed never clamps: a run may not leave the tabulated
    /// speeds), and every mean tooth force T_p / r_bp (`base_radius_m` = r_bp) at most the
    /// map's largest load `load_max_n`. A torque above it is refused, or with `clamp`
    /// (`maps.clamp`) returned as a warning: the run then clamps the loads to the map's edge.
    /// The error or warning names the time, the quantity and the range.
    pub fn fit_map(
        &self,
        speeds_rpm: (f64, f64),
        load_max_n: f64,
        base_radius_m: f64,
        clamp: bool,
    ) -> Result<Vec<String>, ProfileError> {
        let mut warnings = Vec::new();
        for p in &self.points {
            if !(speeds_rpm.0..=speeds_rpm.1).contains(&p.speed_rpm) {
                return Err(ProfileError::OutOfRange {
                    source_name: self.source_name.clone(),
                    t_s: p.t_s,
                    quantity: "pinion speed (rpm)",
                    value: p.speed_rpm,
                    range: format!(
                        "the map's speeds [{}, {}] rpm (maps.speeds_rpm; speed never clamps)",
                        speeds_rpm.0, speeds_rpm.1
                    ),
                });
            }
            let force_n = p.torque_n_m / base_radius_m;
            if force_n > load_max_n {
                let max_torque = load_max_n * base_radius_m;
                if !clamp {
                    return Err(ProfileError::OutOfRange {
                        source_name: self.source_name.clone(),
                        t_s: p.t_s,
                        quantity: "pinion torque (N m)",
                        value: p.torque_n_m,
                        range: format!(
                            "(0, {max_torque:.6}] N m: its tooth force {force_n:.6e} N is above the map's largest load {load_max_n:.6e} N (maps.load_max_n; set maps.clamp = true to clamp)"
                        ),
                    });
                }
                warnings.push(format!(
                    "{}: at t = {} s, pinion torque (N m) = {} puts its tooth force {force_n:.6e} N above the map's largest load {load_max_n:.6e} N (torque {max_torque:.6} N m): loads are clamped to the map's edge there (maps.clamp = true)",
                    self.source_name, p.t_s, p.torque_n_m
                ));
            }
        }
        Ok(warnings)
    }

    /// The operating state at `t_s` (held at the last point beyond the end, rotating on at the
    /// last speed). `hint` is the segment of a previous call (updated), so a time loop finds
    /// its segment in O(1).
    #[inline]
    pub fn at(&self, t_s: f64, hint: &mut usize) -> Operating {
        let p = &self.points;
        let n = p.len();
        let mut i = (*hint).min(n - 2);
        while i > 0 && t_s < p[i].t_s {
            i -= 1;
        }
        while i + 2 < n && t_s >= p[i + 1].t_s {
            i += 1;
        }
        *hint = i;
        let (a, b) = (p[i], p[i + 1]);
        let dt = b.t_s - a.t_s;
        if t_s >= b.t_s {
            // past the end: constant last speed and torque
            return Operating {
                angle_rad: self.angle_rad[i + 1] + b.speed_rpm * RPM * (t_s - b.t_s),
                omega_rad_s: b.speed_rpm * RPM,
                alpha_rad_s2: 0.0,
                torque_n_m: b.torque_n_m,
            };
        }
        let tau = (t_s - a.t_s).max(0.0);
        let alpha = (b.speed_rpm - a.speed_rpm) * RPM / dt;
        let w0 = a.speed_rpm * RPM;
        Operating {
            angle_rad: self.angle_rad[i] + w0 * tau + 0.5 * alpha * tau * tau,
            omega_rad_s: w0 + alpha * tau,
            alpha_rad_s2: alpha,
            torque_n_m: a.torque_n_m + (b.torque_n_m - a.torque_n_m) * tau / dt,
        }
    }
}

/// The configuration a run under `profile` starts from: `cfg` at the profile's first speed
/// (the map law and the linearisation are built there), or `cfg` itself without a profile.
pub fn start_config<'a>(
    cfg: &'a crate::config::Config,
    profile: Option<&Profile>,
) -> std::borrow::Cow<'a, crate::config::Config> {
    match profile {
        Some(p) => {
            let mut c = cfg.clone();
            c.operating.pinion_speed_rpm = p.points()[0].speed_rpm;
            std::borrow::Cow::Owned(c)
        }
        None => std::borrow::Cow::Borrowed(cfg),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> Profile {
        Profile::from_toml_str(
            "[[point]]\nt_s = 0.0\nspeed_rpm = 600.0\ntorque_n_m = 500.0\n\
             [[point]]\nt_s = 2.0\nspeed_rpm = 3000.0\ntorque_n_m = 300.0\n",
            "ramp",
        )
        .unwrap()
    }

    #[test]
    fn linear_ramp_angle_is_the_closed_form() {
        // theta = w0 t + alpha t^2 / 2 for a linear speed ramp (uniform acceleration)
        let p = ramp();
        let (w0, alpha) = (600.0 * RPM, 2400.0 * RPM / 2.0);
        let mut h = 0;
        for &t in &[0.0, 0.3, 1.0, 1.7, 2.0] {
            let o = p.at(t, &mut h);
            let exact = w0 * t + 0.5 * alpha * t * t;
            assert!((o.angle_rad - exact).abs() < 1e-12 * exact.max(1.0), "{t}");
            assert!((o.omega_rad_s - (w0 + alpha * t)).abs() < 1e-12 * o.omega_rad_s);
            assert!((o.torque_n_m - (500.0 - 100.0 * t)).abs() < 1e-12 * 500.0);
        }
        // beyond the end: the last speed, no acceleration
        let o = p.at(3.0, &mut h);
        assert_eq!(o.alpha_rad_s2, 0.0);
        let end = w0 * 2.0 + 0.5 * alpha * 4.0;
        assert!((o.angle_rad - (end + 3000.0 * RPM)).abs() < 1e-9);
        // a hint from a later segment still finds the right one
        let mut late = 5;
        assert_eq!(p.at(0.5, &mut late), p.at(0.5, &mut 0));
    }

    #[test]
    fn csv_and_toml_agree_and_bad_points_are_named() {
        let csv = Profile::from_csv_str(
            "# run-up\nt_s,speed_rpm,torque_n_m\n0,600,500\n2,3000,300\n",
            "ramp.csv",
        )
        .unwrap();
        assert_eq!(csv, ramp());
        let e = Profile::from_csv_str("t_s,speed_rpm,torque_n_m\n0,600,500\n0.5,-3,500\n", "x.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t = 0.5 s") && e.contains("pinion speed (rpm) = -3"),
            "{e}"
        );
        let e = Profile::from_csv_str(
            "t_s,speed_rpm,torque_n_m\n0,600,500\n1,600,500\n1,700,500\n",
            "x.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("t = 1 s follows t = 1 s"), "{e}");
        let e = Profile::from_csv_str("t_s,rpm,torque\n0,600,500\n", "x.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("expected"), "{e}");
        let e = Profile::from_toml_str(
            "[[point]]\nt_s = 0.0\nspeed_rpm = 600.0\ntorque_n_m = 500.0\n",
            "one.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("at least 2 points"), "{e}");
    }
}
