//! Configuration: TOML with SI units spelled out in every key name.
//!
//! Unknown keys are rejected (`deny_unknown_fields`), every value is range-checked by
//! [`Config::validate`], and each error names the key, the value and the valid range.
//! The built-in defaults are `configs/paper.toml`, compiled into the binary so that the
//! program runs on a fresh machine with no files at all.

use crate::error::{ConfigError, UnknownContactModel};
use serde::{Deserialize, Serialize};

/// The paper's case (Table 1 plus documented assumptions), compiled in.
pub const PAPER_TOML: &str = include_str!("../configs/paper.toml");

/// Full configuration of one study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Free-text description of the case.
    #[serde(default)]
    pub description: String,
    /// Gear pair geometry.
    pub gear: GearConfig,
    /// Elastic properties.
    pub material: MaterialConfig,
    /// Masses, inertias, supports and damping (eqs. 1a-1f).
    pub dynamics: DynamicsConfig,
    /// Operating point.
    pub operating: OperatingConfig,
    /// The root crack on one pinion tooth.
    pub crack: CrackConfig,
    /// Lubricant (M1 oil in the paper).
    pub lubricant: LubricantConfig,
    /// EHL solver settings.
    pub ehl: EhlConfig,
    /// Numerical settings of the structural stiffness model.
    pub stiffness: StiffnessConfig,
    /// Axes of the precomputed contact maps (offline stage).
    pub maps: MapsConfig,
    /// Time integration of the fast stage.
    pub simulation: SimulationConfig,
}

/// Contact model of the dynamics (paper section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// Tribo-dynamic coupled: lubricated maps at the dynamic tooth force.
    Tdc,
    /// Dry-dynamic coupled: dry contact maps at the dynamic tooth force, Coulomb friction.
    Ddc,
    /// Dry contact stiffness at the quasi-static tooth force, fixed before the run.
    Traditional,
    /// The literature's TVMS: constant Hertz contact stiffness, Coulomb friction.
    Hertz,
}

impl ContactModel {
    /// Every model, in the order the CLI's help lists them.
    pub const ALL: [ContactModel; 4] = [
        ContactModel::Tdc,
        ContactModel::Ddc,
        ContactModel::Traditional,
        ContactModel::Hertz,
    ];

    /// The one spelling of the model: the config value (serde's snake_case), the CLI's
    /// `--model(s)` value, the sweep CSV's `model` column and the HDF5 `model` attribute.
    pub fn name(self) -> &'static str {
        match self {
            ContactModel::Tdc => "tdc",
            ContactModel::Ddc => "ddc",
            ContactModel::Traditional => "traditional",
            ContactModel::Hertz => "hertz",
        }
    }

    /// The valid names, comma separated (for error messages and help texts).
    pub fn names() -> String {
        Self::ALL.map(Self::name).join(", ")
    }
}

impl std::fmt::Display for ContactModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // `pad`, not `write_str`: table columns format the name with a width
        f.pad(self.name())
    }
}

impl std::str::FromStr for ContactModel {
    type Err = UnknownContactModel;

    /// The [`ContactModel::name`] of a model, surrounding blanks ignored.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownContactModel { value: s.into() })
    }
}

/// Time integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Contact model.
    pub model: ContactModel,
    /// Newmark steps per mesh period.
    pub steps_per_mesh: usize,
    /// Start-up transient discarded (pinion revolutions).
    pub transient_revolutions: f64,
    /// Recorded window (pinion revolutions).
    pub revolutions: f64,
}

/// Axes of the contact maps. Loads are tooth-pair normal forces in newtons, geometrically
/// spaced (the map does not depend on the operating torque: one map serves every torque
/// whose tooth loads it covers); positions are uniform over the
/// path of contact widened by a margin (clustered toward the pitch point, which is a node);
/// speeds and crack severities are listed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapsConfig {
    /// Smallest tabulated tooth-pair load (N).
    pub load_min_n: f64,
    /// Largest tabulated tooth-pair load (N).
    pub load_max_n: f64,
    /// Number of load points (geometric spacing).
    pub load_points: usize,
    /// Number of mesh positions (uniform over the path of contact plus margins).
    pub position_points: usize,
    /// Margin added before s_A and after s_E (m).
    pub position_margin_m: f64,
    /// Crack severities tabulated for the structural stiffness (must include 0).
    pub crack_severities: Vec<f64>,
    /// Pinion speeds tabulated (rpm), ascending.
    pub speeds_rpm: Vec<f64>,
    /// Outside the map: clamp to its edge (true) or return an error (false).
    pub clamp: bool,
    /// Frequency f_ref (Hz) at which each map point also records the film's dynamic
    /// compliance: the transient tangent compliance after one backward-Euler step of
    /// 1/(2 pi f_ref) from the steady film (eq. 14's time term). With the quasi-static squeeze
    /// damping it fixes the film relaxation model of the TDC surrogate
    /// ([`FilmDynamics::Relaxation`]); choose it inside the band of the DTE's dominant modes.
    #[serde(default = "default_film_match_frequency_hz")]
    pub film_match_frequency_hz: f64,
}

fn default_film_match_frequency_hz() -> f64 {
    3000.0
}

/// How the TDC surrogate represents the film's time dependence (eq. 14's squeeze term).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FilmDynamics {
    /// A relaxing film: per tooth pair a Maxwell element (spring in series with a dashpot)
    /// parallel to the steady pair spring, whose low-frequency limit is the quasi-static
    /// squeeze damper and whose high-frequency stiffness is the film's dynamic compliance at
    /// `maps.film_match_frequency_hz` (standard-linear-solid fit).
    #[default]
    Relaxation,
    /// The quasi-static (low-frequency) squeeze damper in parallel with the mesh
    /// (Kelvin-Voigt): over-damps the film above ~1 kHz.
    QuasiStatic,
}

/// Involute spur gear pair, standard (unshifted) teeth on a standard centre distance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearConfig {
    /// Number of pinion teeth Z_p.
    pub teeth_pinion: u32,
    /// Number of gear teeth Z_g.
    pub teeth_gear: u32,
    /// Normal module m (m).
    pub module_m: f64,
    /// Pressure angle alpha_0 (degrees).
    pub pressure_angle_deg: f64,
    /// Addendum coefficient h_a* (addendum = h_a* m).
    pub addendum_coef: f64,
    /// Dedendum coefficient h_f* (dedendum = h_f* m).
    pub dedendum_coef: f64,
    /// Face width L (m).
    pub face_width_m: f64,
    /// Backlash b of eq. 2 (m): the free play on each side of the mesh, |eps_d| <= b.
    pub backlash_m: f64,
    /// Pinion bore radius r_int for the fillet-foundation model (m).
    pub bore_radius_pinion_m: f64,
    /// Gear bore radius r_int for the fillet-foundation model (m).
    pub bore_radius_gear_m: f64,
}

/// Linear-elastic properties of the two gears.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialConfig {
    /// Young's modulus of the pinion E_p (Pa).
    pub youngs_pinion_pa: f64,
    /// Young's modulus of the gear E_g (Pa).
    pub youngs_gear_pa: f64,
    /// Poisson's ratio of the pinion.
    pub poisson_pinion: f64,
    /// Poisson's ratio of the gear.
    pub poisson_gear: f64,
}

/// Lumped-parameter data of eqs. 1a-1f.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// Pinion mass M_p (kg).
    pub mass_pinion_kg: f64,
    /// Gear mass M_g (kg).
    pub mass_gear_kg: f64,
    /// Pinion polar moment of inertia J_p (kg m^2).
    pub inertia_pinion_kg_m2: f64,
    /// Gear polar moment of inertia J_g (kg m^2).
    pub inertia_gear_kg_m2: f64,
    /// Bearing stiffness along the line of action, both gears (N/m).
    pub bearing_stiffness_loa_n_per_m: f64,
    /// Bearing stiffness off the line of action, both gears (N/m).
    pub bearing_stiffness_oloa_n_per_m: f64,
    /// Damping ratio of the bearings, c = 2 zeta sqrt(k M).
    pub bearing_damping_ratio: f64,
    /// Damping ratio of the mesh, c_m = 2 zeta sqrt(k_m m_e).
    pub mesh_damping_ratio: f64,
    /// Torsional damping ratio of each gear body on its shaft.
    pub torsional_damping_ratio: f64,
    /// Constant Coulomb friction coefficient of the traditional and DDC models.
    pub dry_friction_coefficient: f64,
    /// Film dynamics of the TDC surrogate.
    #[serde(default)]
    pub film_dynamics: FilmDynamics,
    /// Tooth force (N) below which a pair's force-deflection law (eq. 12) is a linear ramp
    /// to zero: where eq. 2's film "generates contact force". Each pair's h_c^max is its own
    /// film gap at this force (src/dynamics/laws.rs). A regularisation of the
    /// hydrodynamic tail, not data: results converge as it goes to zero
    /// (tests/film_onset.rs), and it must keep the onset film below the backlash.
    #[serde(default = "default_contact_onset_force_n")]
    pub contact_onset_force_n: f64,
}

/// Default of [`DynamicsConfig::contact_onset_force_n`] (N): 1 N per mm of the paper's
/// 30 mm face, 0.3 % of its nominal tooth force; the onset film (~40 um) stays well below
/// the 120 um backlash.
pub fn default_contact_onset_force_n() -> f64 {
    30.0
}

/// Operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingConfig {
    /// Pinion input torque T_p (N m).
    pub pinion_torque_n_m: f64,
    /// Pinion speed (rev/min).
    pub pinion_speed_rpm: f64,
}

/// How crack severity is normalised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeverityReference {
    /// severity = q / q_max with q_max = 2 h_c / sin(v): the crack's projection across the
    /// tooth equals the whole root thickness, so 0.5 reaches the centre line.
    ThroughThickness,
    /// severity = q / q_max with q_max = h_c / sin(v): 1.0 reaches the centre line.
    CentreLine,
}

/// Straight root crack on one pinion tooth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrackConfig {
    /// Crack angle v between the crack and the tooth centre line (degrees).
    pub angle_deg: f64,
    /// Crack severity q / q_max (0 = healthy).
    pub severity: f64,
    /// What q_max is.
    pub severity_reference: SeverityReference,
    /// Shape of the limit line from the crack tip to the tooth tip.
    pub limit_line: LimitLineShape,
    /// Whether the crack also changes the fillet-foundation stiffness (eq. 8 with the
    /// cracked tooth's alpha'_1, u'_f, S'_f); `false` keeps the healthy k_f.
    pub affects_foundation: bool,
}

/// Limit line of the cracked section (from the crack tip to the tooth tip).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitLineShape {
    /// Parabola with its vertex at the crack tip through the tooth tip (the paper).
    Parabolic,
    /// Straight line from the crack tip to the tooth tip.
    Straight,
    /// Parallel to the centre line through the crack tip (Tian 2004).
    Parallel,
    /// Chen & Shao (2011): parallel below the centre line, parabolic past it.
    ChenShao,
}

/// Pressure-viscosity law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscosityLaw {
    /// Roelands (1966).
    Roelands,
    /// Barus exp(alpha p).
    Barus,
}

/// Pressure-density law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityLaw {
    /// Dowson-Higginson (1966).
    DowsonHigginson,
    /// Constant density.
    Incompressible,
}

/// Shear-stress law of the film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RheologyLaw {
    /// Ree-Eyring with Eyring stress tau_0 (eq. 17).
    ReeEyring,
    /// Newtonian.
    Newtonian,
}

/// Lubricant properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LubricantConfig {
    /// Ambient viscosity eta_0 (Pa s).
    pub viscosity_pa_s: f64,
    /// Ambient density rho_0 (kg/m^3).
    pub density_kg_m3: f64,
    /// Pressure-viscosity coefficient alpha (1/Pa).
    pub pressure_viscosity_per_pa: f64,
    /// Roelands reference pressure p_0 (Pa).
    pub roelands_p0_pa: f64,
    /// Eyring stress tau_0 (Pa).
    pub eyring_stress_pa: f64,
    /// Viscosity law.
    pub viscosity_law: ViscosityLaw,
    /// Density law.
    pub density_law: DensityLaw,
    /// Rheology.
    pub rheology: RheologyLaw,
}

/// EHL solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EhlConfig {
    /// Grid nodes across the domain.
    pub nodes: usize,
    /// Inlet boundary in Hertz half-widths (negative).
    pub x_in_over_b: f64,
    /// Outlet boundary in Hertz half-widths (positive).
    pub x_out_over_b: f64,
    /// Reference length x_0 of the log kernel in eq. 15 (m): sets the datum of h_0, hence k_c.
    pub kernel_reference_length_m: f64,
    /// Convergence tolerance on pressure, eq. 19.
    pub tol_pressure: f64,
    /// Convergence tolerance on load, eq. 19.
    pub tol_load: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

/// Numerical settings of the potential-energy stiffness model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessConfig {
    /// Pinion angle samples per mesh period for the time-varying mesh stiffness.
    pub samples_per_mesh: usize,
}

/// Range check helper: `lo < v <= hi` style bounds with open/closed ends.
struct Check<'a> {
    errors: &'a mut Vec<ConfigError>,
}

impl Check<'_> {
    /// `v` must be finite and lie in `range`, written in interval notation such as
    /// `(0, 0.05]`; the same text appears in the error message, followed by `unit`.
    fn real(&mut self, key: &str, v: f64, range: &str, unit: &str) {
        let (lo_open, hi_open) = (range.starts_with('('), range.ends_with(')'));
        let inner = &range[1..range.len() - 1];
        let (lo, hi) = inner.split_once(',').expect("interval has a comma");
        let lo: f64 = lo.trim().parse().expect("interval bound parses");
        let hi: f64 = hi.trim().parse().expect("interval bound parses");
        let ok = v.is_finite()
            && (if lo_open { v > lo } else { v >= lo })
            && (if hi_open { v < hi } else { v <= hi });
        if !ok {
            let range = if unit.is_empty() {
                range.to_string()
            } else {
                format!("{range} {unit}")
            };
            self.errors.push(ConfigError::OutOfRange {
                key: key.to_string(),
                value: format!("{v}"),
                range,
            });
        }
    }

    /// A list that must be non-empty, strictly increasing, each value in `range` (as in
    /// [`Check::real`]); an error names the list element (`key[i]`).
    fn increasing(&mut self, key: &str, v: &[f64], range: &str, unit: &str) {
        if v.is_empty() {
            self.errors.push(ConfigError::OutOfRange {
                key: key.to_string(),
                value: "[]".into(),
                range: format!("a non-empty list of values in {range} {unit}")
                    .trim_end()
                    .to_string(),
            });
            return;
        }
        for (i, &x) in v.iter().enumerate() {
            self.real(&format!("{key}[{i}]"), x, range, unit);
            if i > 0 && x.is_finite() && v[i - 1].is_finite() && x <= v[i - 1] {
                self.errors.push(ConfigError::OutOfRange {
                    key: format!("{key}[{i}]"),
                    value: format!("{x}"),
                    range: format!(
                        "greater than {key}[{}] = {} (strictly increasing)",
                        i - 1,
                        v[i - 1]
                    ),
                });
            }
        }
    }

    fn int(&mut self, key: &str, v: usize, lo: usize, hi: usize) {
        if v < lo || v > hi {
            self.errors.push(ConfigError::OutOfRange {
                key: key.to_string(),
                value: v.to_string(),
                range: format!("[{lo}, {hi}]"),
            });
        }
    }
}

/// Fewest Newmark steps per mesh period `simulation.steps_per_mesh` accepts. The DTE converges
/// at second order in the step (the steps are split at every jump, README "Time step"), but
/// from a coarse start: measured on the tiny case (`configs/tiny.toml`: TDC, 70 % crack,
/// 2400 rpm, 1 revolution recorded), DTE RMS against 1024 steps per mesh: 64 steps -3.8 %,
/// 96 -1.7 %, 128 -0.95 %, 256 -0.23 % (the paper case runs 128: +0.53 %); the report
/// of 1 step per mesh: 7.8 um instead of 11.3 um.
pub const MIN_STEPS_PER_MESH: usize = 64;

/// Longest stretch of the TOML parser's message echoed back: a parse error quotes the
/// offending line, which may be megabytes of junk.
const MAX_ECHO_CHARS: usize = 200;

/// `message` with every line cut to [`MAX_ECHO_CHARS`] characters (the cut says how much was
/// left out).
fn truncate_lines(message: &str) -> String {
    message
        .lines()
        .map(|l| {
            let n = l.chars().count();
            if n <= MAX_ECHO_CHARS {
                l.to_string()
            } else {
                let head: String = l.chars().take(MAX_ECHO_CHARS).collect();
                format!("{head}... ({} more characters)", n - MAX_ECHO_CHARS)
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Keys of earlier versions that now mean something else: an error naming their replacement
/// (serde's "unknown field" would list every key and not say why).
fn refuse_retired_keys(text: &str, source_name: &str) -> Result<(), ConfigError> {
    let Ok(t) = text.parse::<toml::Table>() else {
        return Ok(()); // the parser proper reports it
    };
    let maps = t.get("maps").and_then(|m| m.as_table());
    for (old, new) in [
        ("load_min_fraction", "maps.load_min_n"),
        ("load_max_fraction", "maps.load_max_n"),
    ] {
        if let Some(v) = maps.and_then(|m| m.get(old)) {
            return Err(ConfigError::Parse {
                source_name: source_name.to_string(),
                message: format!(
                    "maps.{old} = {v} is no longer accepted: the map's load axis is in newtons \
                     and does not depend on the torque; give {new} (N) instead, e.g. \
                     {v} x T_p / r_bp (the paper's T_p / r_bp at 500 N m is 10135.03 N)"
                ),
            });
        }
    }
    Ok(())
}

impl Config {
    /// The built-in paper case.
    pub fn paper() -> Self {
        Self::from_toml_str(PAPER_TOML, "<built-in configs/paper.toml>")
            .expect("built-in configs/paper.toml is valid")
    }

    /// Parse and validate TOML text; `source_name` appears in error messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, ConfigError> {
        refuse_retired_keys(text, source_name)?;
        let cfg: Config = toml::from_str(text).map_err(|e| ConfigError::Parse {
            source_name: source_name.to_string(),
            message: truncate_lines(&e.to_string()),
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Check every value against its valid range; returns the first error found
    /// (all errors are listed in its message when there are several).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let mut errors = Vec::new();
        let mut c = Check {
            errors: &mut errors,
        };
        self.check_gear(&mut c);
        self.check_material(&mut c);
        self.check_dynamics(&mut c);
        self.check_operating(&mut c);
        let max_severity = self.check_crack(&mut c);
        self.check_lubricant(&mut c);
        self.check_ehl(&mut c);
        self.check_maps(&mut c, max_severity);
        self.check_stiffness(&mut c);
        self.check_simulation(&mut c);
        let mp = &self.maps;
        if mp.load_min_n >= mp.load_max_n {
            errors.push(ConfigError::Inconsistent {
                message: format!(
                    "maps.load_min_n = {} N must be smaller than maps.load_max_n = {} N",
                    mp.load_min_n, mp.load_max_n
                ),
            });
        }
        if mp.crack_severities.first().is_some_and(|&c| c != 0.0) {
            errors.push(ConfigError::Inconsistent {
                message: format!(
                    "maps.crack_severities must start at 0 (the healthy tooth), found {:?}",
                    mp.crack_severities
                ),
            });
        }

        if errors.is_empty() && self.gear.bore_radius_pinion_m >= self.root_radius_pinion_m() {
            errors.push(ConfigError::Inconsistent {
                message: format!(
                    "gear.bore_radius_pinion_m = {} m must be smaller than the pinion root radius {} m",
                    self.gear.bore_radius_pinion_m,
                    self.root_radius_pinion_m()
                ),
            });
        }
        if errors.is_empty() && self.gear.bore_radius_gear_m >= self.root_radius_gear_m() {
            errors.push(ConfigError::Inconsistent {
                message: format!(
                    "gear.bore_radius_gear_m = {} m must be smaller than the gear root radius {} m",
                    self.gear.bore_radius_gear_m,
                    self.root_radius_gear_m()
                ),
            });
        }
        match errors.len() {
            0 => Ok(()),
            1 => Err(errors.remove(0)),
            _ => {
                let first = errors.remove(0);
                let rest: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
                Err(match first {
                    ConfigError::OutOfRange { key, value, range } => ConfigError::OutOfRange {
                        key,
                        value,
                        range: format!("{range}; also: {}", rest.join("; ")),
                    },
                    other => other,
                })
            }
        }
    }

    /// Gear geometry (`[gear]`).
    fn check_gear(&self, c: &mut Check) {
        let g = &self.gear;
        c.int("gear.teeth_pinion", g.teeth_pinion as usize, 12, 400);
        c.int("gear.teeth_gear", g.teeth_gear as usize, 12, 1000);
        c.real("gear.module_m", g.module_m, "(0, 0.05]", "m");
        c.real(
            "gear.pressure_angle_deg",
            g.pressure_angle_deg,
            "[14.5, 30]",
            "deg",
        );
        c.real("gear.addendum_coef", g.addendum_coef, "[0.5, 1.5]", "");
        c.real("gear.dedendum_coef", g.dedendum_coef, "[1, 1.6]", "");
        c.real("gear.face_width_m", g.face_width_m, "(0, 1]", "m");
        c.real("gear.backlash_m", g.backlash_m, "[0, 1e-3]", "m");
        c.real(
            "gear.bore_radius_pinion_m",
            g.bore_radius_pinion_m,
            "(0, 1]",
            "m",
        );
        c.real(
            "gear.bore_radius_gear_m",
            g.bore_radius_gear_m,
            "(0, 1]",
            "m",
        );
    }

    /// Elastic constants (`[material]`).
    fn check_material(&self, c: &mut Check) {
        let m = &self.material;
        c.real(
            "material.youngs_pinion_pa",
            m.youngs_pinion_pa,
            "[1e9, 1e12]",
            "Pa",
        );
        c.real(
            "material.youngs_gear_pa",
            m.youngs_gear_pa,
            "[1e9, 1e12]",
            "Pa",
        );
        c.real("material.poisson_pinion", m.poisson_pinion, "[0, 0.5)", "");
        c.real("material.poisson_gear", m.poisson_gear, "[0, 0.5)", "");
    }

    /// Masses, inertias, bearings, damping, friction and the contact onset (`[dynamics]`).
    fn check_dynamics(&self, c: &mut Check) {
        let d = &self.dynamics;
        c.real(
            "dynamics.mass_pinion_kg",
            d.mass_pinion_kg,
            "(0, 1e5]",
            "kg",
        );
        c.real("dynamics.mass_gear_kg", d.mass_gear_kg, "(0, 1e5]", "kg");
        c.real(
            "dynamics.inertia_pinion_kg_m2",
            d.inertia_pinion_kg_m2,
            "(0, 1e4]",
            "kg m^2",
        );
        c.real(
            "dynamics.inertia_gear_kg_m2",
            d.inertia_gear_kg_m2,
            "(0, 1e4]",
            "kg m^2",
        );
        c.real(
            "dynamics.bearing_stiffness_loa_n_per_m",
            d.bearing_stiffness_loa_n_per_m,
            "(0, 1e12]",
            "N/m",
        );
        c.real(
            "dynamics.bearing_stiffness_oloa_n_per_m",
            d.bearing_stiffness_oloa_n_per_m,
            "(0, 1e12]",
            "N/m",
        );
        c.real(
            "dynamics.bearing_damping_ratio",
            d.bearing_damping_ratio,
            "[0, 1]",
            "",
        );
        c.real(
            "dynamics.mesh_damping_ratio",
            d.mesh_damping_ratio,
            "[0, 1]",
            "",
        );
        c.real(
            "dynamics.torsional_damping_ratio",
            d.torsional_damping_ratio,
            "[0, 1]",
            "",
        );
        c.real(
            "dynamics.dry_friction_coefficient",
            d.dry_friction_coefficient,
            "[0, 1]",
            "",
        );
        c.real(
            "dynamics.contact_onset_force_n",
            d.contact_onset_force_n,
            "(0, 1e5]",
            "N",
        );
    }

    /// Speed and torque (`[operating]`).
    fn check_operating(&self, c: &mut Check) {
        let o = &self.operating;
        // zero torque leaves no mesh force
        c.real(
            "operating.pinion_torque_n_m",
            o.pinion_torque_n_m,
            "(0, 1e6]",
            "N m",
        );
        c.real(
            "operating.pinion_speed_rpm",
            o.pinion_speed_rpm,
            "(0, 1e5]",
            "rpm",
        );
    }

    /// The crack (`[crack]`); returns the largest severity its reference allows.
    fn check_crack(&self, c: &mut Check) -> f64 {
        let k = &self.crack;
        c.real("crack.angle_deg", k.angle_deg, "(0, 90)", "deg");
        // through_thickness: 1.0 would cut the tooth off; centre_line: 2.0 (the same crack)
        let max_severity = match k.severity_reference {
            SeverityReference::ThroughThickness => 1.0,
            SeverityReference::CentreLine => 2.0,
        };
        c.real(
            "crack.severity",
            k.severity,
            &format!("[0, {max_severity})"),
            "",
        );
        max_severity
    }

    /// The oil (`[lubricant]`).
    fn check_lubricant(&self, c: &mut Check) {
        let l = &self.lubricant;
        c.real(
            "lubricant.viscosity_pa_s",
            l.viscosity_pa_s,
            "[1e-5, 1e3]",
            "Pa s",
        );
        c.real(
            "lubricant.density_kg_m3",
            l.density_kg_m3,
            "[100, 3000]",
            "kg/m^3",
        );
        c.real(
            "lubricant.pressure_viscosity_per_pa",
            l.pressure_viscosity_per_pa,
            "[0, 1e-7]",
            "1/Pa",
        );
        c.real(
            "lubricant.roelands_p0_pa",
            l.roelands_p0_pa,
            "[1e6, 1e10]",
            "Pa",
        );
        c.real(
            "lubricant.eyring_stress_pa",
            l.eyring_stress_pa,
            "[1e3, 1e12]",
            "Pa",
        );
    }

    /// The EHL solver (`[ehl]`).
    fn check_ehl(&self, c: &mut Check) {
        let e = &self.ehl;
        c.int("ehl.nodes", e.nodes, 16, 1 << 16);
        c.real(
            "ehl.x_in_over_b",
            e.x_in_over_b,
            "[-50.0, -1.0]",
            "Hertz half-widths",
        );
        c.real(
            "ehl.x_out_over_b",
            e.x_out_over_b,
            "[1, 20]",
            "Hertz half-widths",
        );
        c.real(
            "ehl.kernel_reference_length_m",
            e.kernel_reference_length_m,
            "[1e-6, 1]",
            "m",
        );
        c.real("ehl.tol_pressure", e.tol_pressure, "[1e-14, 1e-2]", "");
        c.real("ehl.tol_load", e.tol_load, "[1e-14, 1e-2]", "");
        c.int("ehl.max_iterations", e.max_iterations, 1, 1_000_000);
    }

    /// The contact maps' axes (`[maps]`), crack severities below `max_severity`.
    fn check_maps(&self, c: &mut Check, max_severity: f64) {
        let mp = &self.maps;
        c.real("maps.load_min_n", mp.load_min_n, "(0, 1e8]", "N");
        c.real("maps.load_max_n", mp.load_max_n, "(0, 1e8]", "N");
        // two nodes per axis at least: the lookups interpolate in cells; the position axis
        // puts the pitch point on a node with a cell on either side (three nodes)
        c.int("maps.load_points", mp.load_points, 2, 100_000);
        c.int("maps.position_points", mp.position_points, 3, 100_000);
        c.real(
            "maps.position_margin_m",
            mp.position_margin_m,
            "[0, 0.01]",
            "m",
        );
        c.increasing(
            "maps.crack_severities",
            &mp.crack_severities,
            &format!("[0, {max_severity})"),
            "",
        );
        c.increasing("maps.speeds_rpm", &mp.speeds_rpm, "(0, 1e5]", "rpm");
        c.real(
            "maps.film_match_frequency_hz",
            self.maps.film_match_frequency_hz,
            "[10, 1e6]",
            "Hz",
        );
    }

    /// Mesh-stiffness sampling (`[stiffness]`).
    fn check_stiffness(&self, c: &mut Check) {
        c.int(
            "stiffness.samples_per_mesh",
            self.stiffness.samples_per_mesh,
            4,
            1_000_000,
        );
    }

    /// The time loop (`[simulation]`).
    fn check_simulation(&self, c: &mut Check) {
        let sim = &self.simulation;
        c.int(
            "simulation.steps_per_mesh",
            sim.steps_per_mesh,
            MIN_STEPS_PER_MESH,
            1_000_000,
        );
        c.real(
            "simulation.transient_revolutions",
            sim.transient_revolutions,
            "[0, 1e6]",
            "revolutions",
        );
        c.real(
            "simulation.revolutions",
            sim.revolutions,
            "(0, 1e6]",
            "revolutions",
        );
    }

    fn root_radius_pinion_m(&self) -> f64 {
        let g = &self.gear;
        g.module_m * (g.teeth_pinion as f64 / 2.0 - g.dedendum_coef)
    }

    fn root_radius_gear_m(&self) -> f64 {
        let g = &self.gear;
        g.module_m * (g.teeth_gear as f64 / 2.0 - g.dedendum_coef)
    }

    /// Canonical text of the configuration (TOML re-serialised from the parsed values), so
    /// that comments and formatting do not change the hash.
    pub fn canonical_toml(&self) -> String {
        toml::to_string(self).expect("config serialises")
    }

    /// blake3 hash (hex) of the canonical configuration.
    pub fn hash_hex(&self) -> String {
        blake3::hash(self.canonical_toml().as_bytes())
            .to_hex()
            .to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_config_is_valid_and_hash_ignores_comments() {
        let c = Config::paper();
        let with_comment = format!("# extra comment\n{PAPER_TOML}");
        let c2 = Config::from_toml_str(&with_comment, "x").unwrap();
        assert_eq!(c.hash_hex(), c2.hash_hex());
        let round = Config::from_toml_str(&c.canonical_toml(), "round trip").unwrap();
        assert_eq!(c, round);
    }

    /// The printed and parsed name is serde's config spelling, for every model, and an
    /// unknown name is refused naming it and the valid ones.
    #[test]
    fn contact_model_name_is_the_config_spelling() {
        for m in ContactModel::ALL {
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(json, format!("\"{m}\""));
            assert_eq!(format!(" {m} ").parse::<ContactModel>(), Ok(m));
        }
        assert_eq!(format!("{:>6}|", ContactModel::Ddc), "   ddc|");
        let e = "Tdc".parse::<ContactModel>().unwrap_err().to_string();
        assert_eq!(
            e,
            "unknown model `Tdc` (valid: tdc, ddc, traditional, hertz)"
        );
    }
}
