//! Compliance of one involute spur-gear tooth by the potential-energy method (paper eqs. 5-8).
//!
//! # Model
//! Yang & Lin (1987) / Tian (2004) cantilever on the tooth centre line, in Tian's angle form
//! (docs/physics.md section 2), plus the Sainsot et al. (2004) fillet foundation and the Chen & Shao
//! (2011) root crack ([`super::crack`]).
//!
//! Tooth frame: origin at the gear centre, x along the tooth centre line, y across it.
//! Half tooth angle at the base circle `alpha_2 = pi/(2Z) + inv(alpha_0)`. The flank is
//! `X(a) = r_b[(a - alpha_2) sin a + cos a]`, `Y(a) = r_b[(alpha_2 - a) cos a + sin a]`
//! (`a = alpha_2` on the base circle, `X^2 + Y^2 = r_b^2 [1 + (alpha_2 - a)^2]`).
//!
//! **Load angle.** A contact at roll length `s` (distance along the line of action from this
//! gear's base-circle tangency point) has `tan(alpha_c) = s / r_b`. The line of action is
//! tangent to the base circle at the point T whose polar angle from the centre line is
//! `alpha_2 - tan(alpha_c)` (the involute starts at polar angle alpha_2 and the string unwound
//! up to T has length `r_b tan(alpha_c)`), so the load makes the angle
//! `alpha_1 = tan(alpha_c) - alpha_2 = s / r_b - alpha_2` with the normal to the centre line,
//! and the contact point is the flank point `a = -alpha_1` (check: its radius is
//! `r_b sqrt(1 + tan^2 alpha_c)`). This confirms the brief's guess. The load line crosses the
//! centre line at `r_b / cos(alpha_1)` from the gear centre.
//!
//! **Energies.** With `F_b = F cos(alpha_1)`, `F_a = F sin(alpha_1)` and the contact at
//! `(X_c, Y_c)`, the moment at section x is `M = F_b (X_c - x) - F_a Y_c = F (r_b - x cos alpha_1)`
//! (because `X_c cos(alpha_1) - Y_c sin(alpha_1) = r_b`). Then
//! `1/k_b = int M^2/(F^2 E I_x) dx`, `1/k_s = int 1.2 cos^2(alpha_1)/(G A_x) dx`,
//! `1/k_a = int sin^2(alpha_1)/(E A_x) dx`, `G = E / (2(1 + nu))`, `I_x = (2h_x)^3 L/12`,
//! `A_x = 2 h_x L` (healthy). Substituting `x = X(a)`, `dx = r_b (a - alpha_2) cos a da`
//! gives exactly Tian's integrals of docs/physics.md section 2 (the tests check this against a
//! direct Cartesian integral).
//!
//! **Root branches.** Z >= 42 (root circle above the base circle): the flank is the involute
//! from the root circle, `a_f = alpha_2 - sqrt((r_f/r_b)^2 - 1)` (42T: 0.011458, 86T: -0.226811,
//! reproduced by a test), no rectangle. Z <= 41: the involute from the base circle (`a =
//! alpha_2`) plus a straight flank parallel to the centre line, half thickness
//! `h_b = r_b sin(alpha_2)`, from `x_b = r_b cos(alpha_2)` down to where it meets the root
//! circle, `x_0 = sqrt(r_f^2 - h_b^2)`. The rectangle's contributions are integrals in x of the
//! same `M^2/(EI)`, `1/(GA)`, `1/(EA)` (no mixing of angle and length units).
//!
//! **Fillet foundation** (eq. 8): `u_f = r_b / cos(alpha_1) - r_f` (distance along the centre
//! line from the root circle to where the load line crosses it), `S_f = 2 r_f theta_f`,
//! `h_f = r_f / r_int` (see [`super::fillet`]). With a crack see
//! [`CrackGeometry::foundation_terms`].
//!
//! # Numerics
//! The integrands do not depend on the contact point except through `cos(alpha_1)` and the
//! upper limit, so with `xi = x - x_0`, `M/F = m_0 - cos(alpha_1) xi`, `m_0 = r_b - x_0 cos(alpha_1)`:
//! `1/k_b = m_0^2 K_0 - 2 m_0 c K_1 + c^2 K_2`, `K_n = int xi^n/(E I) dx`, and
//! `1/k_s = 2.4 (1 + nu) c^2 K_s`, `1/k_a = s^2 K_s`, `K_s = int 1/(E A) dx`.
//! [`ToothModel::new`] tabulates the cumulative integrals `K(a)` from the root up to a grid of
//! flank points (Gauss-Legendre, 24 points per panel, panel ends at every kink of the cracked
//! section); a query adds one 16-point Gauss-Legendre integral over the partial panel. Both
//! agree with a brute-force composite rule to 1e-11 relative or better (tests; ~1e-13 seen).

use super::crack::{Crack, CrackGeometry};
use super::error::StiffnessError;
use super::fillet::{rack_tip_radius_coef, root_half_angle_rad, SainsotCoefficients};
use super::quadrature::GaussLegendre;

/// Geometry and material of one gear (one tooth of it). SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothParams {
    /// Number of teeth Z.
    pub teeth: u32,
    /// Module m (m).
    pub module_m: f64,
    /// Standard pressure angle alpha_0 (rad).
    pub pressure_angle_rad: f64,
    /// Addendum coefficient h_a* (1.0 standard).
    pub addendum_coef: f64,
    /// Dedendum coefficient h_f* (1.25 standard); clearance c* = h_f* - h_a*.
    pub dedendum_coef: f64,
    /// Face width L (m).
    pub face_width_m: f64,
    /// Young's modulus E (Pa).
    pub youngs_pa: f64,
    /// Poisson's ratio nu.
    pub poisson: f64,
    /// Bore (shaft hole) radius r_int (m), used for Sainsot's `h_f = r_f / r_int`.
    pub bore_radius_m: f64,
}

impl ToothParams {
    /// The paper's pinion (Table 1): Z 42, m 2.5 mm, 20 deg, L 30 mm, E 210 GPa, nu 0.3; bore
    /// radius 15 mm is the project's assumption (the paper does not give it).
    pub fn paper_pinion() -> Self {
        Self {
            teeth: 42,
            module_m: 2.5e-3,
            pressure_angle_rad: 20f64.to_radians(),
            addendum_coef: 1.0,
            dedendum_coef: 1.25,
            face_width_m: 30e-3,
            youngs_pa: 210e9,
            poisson: 0.3,
            bore_radius_m: 15e-3,
        }
    }

    /// The paper's gear: as [`Self::paper_pinion`] with Z 86 and bore radius 30 mm (assumed).
    pub fn paper_gear() -> Self {
        Self {
            teeth: 86,
            bore_radius_m: 30e-3,
            ..Self::paper_pinion()
        }
    }

    /// Pitch radius r = m Z / 2 (m).
    pub fn pitch_radius_m(&self) -> f64 {
        0.5 * self.module_m * self.teeth as f64
    }
    /// Base radius r_b = r cos(alpha_0) (m).
    pub fn base_radius_m(&self) -> f64 {
        self.pitch_radius_m() * self.pressure_angle_rad.cos()
    }
    /// Tip radius r_a = r + h_a* m (m).
    pub fn tip_radius_m(&self) -> f64 {
        self.pitch_radius_m() + self.addendum_coef * self.module_m
    }
    /// Root radius r_f = r - h_f* m (m).
    pub fn root_radius_m(&self) -> f64 {
        self.pitch_radius_m() - self.dedendum_coef * self.module_m
    }

    fn validate(&self) -> Result<(), StiffnessError> {
        let bad = |name, value: f64, reason| {
            Err(StiffnessError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if self.teeth < 6 {
            return bad("teeth", self.teeth as f64, "at least 6 teeth");
        }
        if !pos(self.module_m) {
            return bad("module_m", self.module_m, "must be positive");
        }
        if !(pos(self.pressure_angle_rad) && self.pressure_angle_rad < 0.6) {
            return bad(
                "pressure_angle_rad",
                self.pressure_angle_rad,
                "must be in (0, 0.6)",
            );
        }
        if !pos(self.addendum_coef) {
            return bad("addendum_coef", self.addendum_coef, "must be positive");
        }
        if !(self.dedendum_coef.is_finite() && self.dedendum_coef > self.addendum_coef) {
            return bad(
                "dedendum_coef",
                self.dedendum_coef,
                "must exceed the addendum coefficient",
            );
        }
        if !pos(self.face_width_m) {
            return bad("face_width_m", self.face_width_m, "must be positive");
        }
        if !pos(self.youngs_pa) {
            return bad("youngs_pa", self.youngs_pa, "must be positive");
        }
        if !(self.poisson.is_finite() && self.poisson > -1.0 && self.poisson < 0.5) {
            return bad("poisson", self.poisson, "must be in (-1, 0.5)");
        }
        if !(pos(self.bore_radius_m) && self.bore_radius_m < self.root_radius_m()) {
            return bad(
                "bore_radius_m",
                self.bore_radius_m,
                "must be positive and below the root radius",
            );
        }
        Ok(())
    }
}

/// Compliance components of one tooth at one contact point (m/N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothCompliance {
    /// 1/k_b (eq. 5).
    pub bending_m_per_n: f64,
    /// 1/k_s (eq. 7).
    pub shear_m_per_n: f64,
    /// 1/k_a (eq. 6).
    pub axial_m_per_n: f64,
    /// 1/k_f (eq. 8).
    pub foundation_m_per_n: f64,
}

impl ToothCompliance {
    /// Sum of the four compliances (m/N).
    pub fn total(&self) -> f64 {
        self.bending_m_per_n + self.shear_m_per_n + self.axial_m_per_n + self.foundation_m_per_n
    }
    /// Sum without the fillet foundation (m/N).
    pub fn without_foundation(&self) -> f64 {
        self.bending_m_per_n + self.shear_m_per_n + self.axial_m_per_n
    }
}

/// Constant Hertzian contact stiffness of the traditional model,
/// `k_h = pi E L / (4 (1 - nu^2))` (N/m); 5.437e9 N/m for the paper pair (docs/physics.md section 2).
pub fn hertz_stiffness_n_per_m(youngs_pa: f64, poisson: f64, face_width_m: f64) -> f64 {
    std::f64::consts::PI * youngs_pa * face_width_m / (4.0 * (1.0 - poisson * poisson))
}

/// One-shot tooth compliance. Builds a [`ToothModel`] each call: use the model directly when
/// evaluating many contact points.
pub fn tooth_compliance(
    tooth: &ToothParams,
    roll_length_m: f64,
    crack: Option<&Crack>,
) -> Result<ToothCompliance, StiffnessError> {
    ToothModel::new(tooth, crack.copied())?.compliance(roll_length_m)
}

/// `inv(a) = tan(a) - a`.
fn involute_fn(a: f64) -> f64 {
    a.tan() - a
}

/// Number of uniform panels of the flank table (kinks are added).
const TABLE_PANELS: usize = 48;
/// Gauss-Legendre order for table panels.
const TABLE_ORDER: usize = 24;
/// Gauss-Legendre order for the partial panel of a query.
const QUERY_ORDER: usize = 16;

/// Precomputed per-tooth model (geometry constants, Sainsot coefficients, crack, integral
/// tables); [`Self::compliance`] costs one 16-point quadrature.
#[derive(Debug, Clone)]
pub struct ToothModel {
    params: ToothParams,
    r_b: f64,
    r_f: f64,
    alpha2: f64,
    /// Flank parameter at the lower end of the involute (alpha_2 or a_f).
    a_root: f64,
    /// Flank parameter at the tip circle.
    a_tip: f64,
    /// Section x where the beam is clamped (root circle), m.
    x0: f64,
    /// Half thickness at the root end of the flank (crack start), m.
    h_c: f64,
    root_below_base: bool,
    roll_min: f64,
    roll_max: f64,
    theta_f: f64,
    s_f: f64,
    sainsot: SainsotCoefficients,
    crack: Option<CrackGeometry>,
    /// Rectangle (Z <= 41) moments [K0, K1, K2, Ks].
    rect: [f64; 4],
    /// Flank table nodes, descending from a_root to a_tip.
    nodes: Vec<f64>,
    /// Cumulative moments from a_root to each node.
    cum: Vec<[f64; 4]>,
    gl_query: GaussLegendre,
}

impl ToothModel {
    /// Build the model of one tooth; `crack = None` (or severity 0) is a healthy tooth.
    pub fn new(params: &ToothParams, crack: Option<Crack>) -> Result<Self, StiffnessError> {
        params.validate()?;
        if let Some(c) = &crack {
            c.validate()?;
        }
        let z = params.teeth as f64;
        let a0 = params.pressure_angle_rad;
        let r_b = params.base_radius_m();
        let r_f = params.root_radius_m();
        let r_a = params.tip_radius_m();
        let alpha2 = std::f64::consts::PI / (2.0 * z) + involute_fn(a0);
        let root_below_base = r_f < r_b;
        let a_tip = alpha2 - ((r_a / r_b).powi(2) - 1.0).sqrt();
        let (a_root, x0, h_c, roll_min) = if root_below_base {
            let h_b = r_b * alpha2.sin();
            (alpha2, (r_f * r_f - h_b * h_b).sqrt(), h_b, 0.0)
        } else {
            let d = ((r_f / r_b).powi(2) - 1.0).sqrt();
            let a_f = alpha2 - d;
            let x = r_b * ((a_f - alpha2) * a_f.sin() + a_f.cos());
            let y = r_b * ((alpha2 - a_f) * a_f.cos() + a_f.sin());
            (a_f, x, y, r_b * d)
        };
        let roll_max = (r_a * r_a - r_b * r_b).sqrt();
        if a_tip >= a_root {
            return Err(StiffnessError::InvalidParameter {
                name: "addendum_coef",
                value: params.addendum_coef,
                reason: "tip circle below the start of the involute",
            });
        }
        let y_tip = r_b * ((alpha2 - a_tip) * a_tip.cos() + a_tip.sin());
        if y_tip <= 0.0 {
            return Err(StiffnessError::InvalidParameter {
                name: "addendum_coef",
                value: params.addendum_coef,
                reason: "pointed tooth (zero tip thickness)",
            });
        }
        let x_tip = r_b * ((a_tip - alpha2) * a_tip.sin() + a_tip.cos());

        let clearance = params.dedendum_coef - params.addendum_coef;
        let rho = rack_tip_radius_coef(a0, clearance);
        let theta_f = root_half_angle_rad(params.teeth, a0, params.dedendum_coef, rho);
        let s_f = 2.0 * r_f * theta_f;
        let sainsot = SainsotCoefficients::new(theta_f, r_f / params.bore_radius_m);

        let crack_geom = crack
            .filter(|c| c.severity > 0.0)
            .map(|c| CrackGeometry::new(&c, x0, h_c, x_tip, y_tip, r_a));

        let mut model = Self {
            params: *params,
            r_b,
            r_f,
            alpha2,
            a_root,
            a_tip,
            x0,
            h_c,
            root_below_base,
            roll_min,
            roll_max,
            theta_f,
            s_f,
            sainsot,
            crack: crack_geom,
            rect: [0.0; 4],
            nodes: Vec::new(),
            cum: Vec::new(),
            gl_query: GaussLegendre::new(QUERY_ORDER),
        };
        if let (Some(cg), Some(c)) = (&model.crack, &crack) {
            model.check_crack_geometry(cg, c)?;
        }
        model.build_tables();
        Ok(model)
    }

    /// Tooth parameters.
    pub fn params(&self) -> &ToothParams {
        &self.params
    }
    /// Admissible roll lengths `(min, max)` (m): lower end of the modelled involute (base
    /// circle for Z <= 41, root circle for Z >= 42) to the tip circle.
    pub fn roll_range_m(&self) -> (f64, f64) {
        (self.roll_min, self.roll_max)
    }
    /// `alpha_2 = pi/(2Z) + inv(alpha_0)` (rad).
    pub fn alpha2_rad(&self) -> f64 {
        self.alpha2
    }
    /// Flank parameter at the root end of the involute: alpha_2 (Z <= 41) or a_f (Z >= 42).
    pub fn root_flank_parameter_rad(&self) -> f64 {
        self.a_root
    }
    /// Flank parameter at the tip circle (rad).
    pub fn tip_flank_parameter_rad(&self) -> f64 {
        self.a_tip
    }
    /// `true` for the Z <= 41 branch (root circle below the base circle).
    pub fn root_below_base(&self) -> bool {
        self.root_below_base
    }
    /// Root section x_0 (m from the gear centre along the centre line): the clamp of the beam
    /// and the crack start.
    pub fn root_section_x_m(&self) -> f64 {
        self.x0
    }
    /// Half thickness at the crack start h_c (m).
    pub fn root_half_thickness_m(&self) -> f64 {
        self.h_c
    }
    /// Sainsot's theta_f (rad).
    pub fn theta_f_rad(&self) -> f64 {
        self.theta_f
    }
    /// Sainsot's S_f = 2 r_f theta_f (m).
    pub fn s_f_m(&self) -> f64 {
        self.s_f
    }
    /// Sainsot coefficients L*, M*, P*, Q*.
    pub fn sainsot(&self) -> &SainsotCoefficients {
        &self.sainsot
    }
    /// Resolved crack geometry, `None` for a healthy tooth (also for severity 0).
    pub fn crack_geometry(&self) -> Option<&CrackGeometry> {
        self.crack.as_ref()
    }
    /// Load angle alpha_1 = s / r_b - alpha_2 (rad) for roll length `roll_length_m`.
    pub fn load_angle_rad(&self, roll_length_m: f64) -> f64 {
        roll_length_m / self.r_b - self.alpha2
    }
    /// Flank point (X, Y) (m) at parameter `a`.
    pub fn flank_point_m(&self, a: f64) -> (f64, f64) {
        let (s, c) = a.sin_cos();
        let d = self.alpha2 - a;
        (self.r_b * (c - d * s), self.r_b * (d * c + s))
    }

    /// Half thickness of the cracked-side of a section (m): the profile's `h` when healthy.
    fn cracked_side(&self, x: f64, h: f64) -> f64 {
        match &self.crack {
            Some(cg) => cg.effective_half_thickness_m(x, h),
            None => h,
        }
    }

    /// Moments integrand in `a` on the involute: [xi^0, xi^1, xi^2]/(E I) and 1/(E A), times
    /// dx/d(-a) = r_b (alpha_2 - a) cos a.
    #[inline]
    fn flank_integrand(&self, a: f64) -> [f64; 4] {
        let (s, c) = a.sin_cos();
        let d = self.alpha2 - a;
        let x = self.r_b * (c - d * s);
        let h = self.r_b * (d * c + s);
        let dxda = self.r_b * d * c;
        let t = h + self.cracked_side(x, h);
        self.section_terms(x, t, dxda)
    }

    /// [xi^n/(E I)] and 1/(E A) for a section of full thickness `t` at `x`, times `jac`.
    #[inline]
    fn section_terms(&self, x: f64, t: f64, jac: f64) -> [f64; 4] {
        let e = self.params.youngs_pa;
        let l = self.params.face_width_m;
        let xi = x - self.x0;
        let inv_ei = 12.0 / (e * t * t * t * l) * jac;
        [inv_ei, inv_ei * xi, inv_ei * xi * xi, jac / (e * t * l)]
    }

    /// Rectangle (Z <= 41) integrand in x.
    fn rect_integrand(&self, x: f64) -> [f64; 4] {
        let h_b = self.h_c;
        let t = h_b + self.cracked_side(x, h_b);
        self.section_terms(x, t, 1.0)
    }

    /// Kinks of the cracked section on [lo, hi] of a function `g` (sign changes of g).
    fn sign_changes<G: Fn(f64) -> f64>(g: G, lo: f64, hi: f64, samples: usize) -> Vec<f64> {
        let mut out = Vec::new();
        let h = (hi - lo) / samples as f64;
        let mut a = lo;
        let mut ga = g(a);
        for i in 1..=samples {
            let b = if i == samples { hi } else { lo + h * i as f64 };
            let gb = g(b);
            if ga * gb < 0.0 {
                let (mut l, mut r, mut gl) = (a, b, ga);
                for _ in 0..200 {
                    let m = 0.5 * (l + r);
                    if m <= l || m >= r {
                        break;
                    }
                    let gm = g(m);
                    if gm == 0.0 {
                        l = m;
                        r = m;
                        break;
                    }
                    if gl * gm < 0.0 {
                        r = m;
                    } else {
                        l = m;
                        gl = gm;
                    }
                }
                out.push(0.5 * (l + r));
            }
            a = b;
            ga = gb;
        }
        out
    }

    fn check_crack_geometry(
        &self,
        cg: &CrackGeometry,
        crack: &Crack,
    ) -> Result<(), StiffnessError> {
        let invalid = || StiffnessError::InvalidCrack {
            severity: crack.severity,
            max: crack.reference.max_severity(),
        };
        let n = 2000;
        for i in 0..=n {
            let a = self.a_root + (self.a_tip - self.a_root) * i as f64 / n as f64;
            let (x, h) = self.flank_point_m(a);
            if h + cg.effective_half_thickness_m(x, h) <= 0.0 {
                return Err(invalid());
            }
        }
        if self.root_below_base {
            let x_b = self.r_b * self.alpha2.cos();
            for i in 0..=200 {
                let x = self.x0 + (x_b - self.x0) * i as f64 / 200.0;
                if self.h_c + cg.effective_half_thickness_m(x, self.h_c) <= 0.0 {
                    return Err(invalid());
                }
            }
        }
        Ok(())
    }

    fn build_tables(&mut self) {
        let gl = GaussLegendre::new(TABLE_ORDER);
        // Rectangle part (Z <= 41), fully loaded for every contact point on the involute.
        if self.root_below_base {
            let x_b = self.r_b * self.alpha2.cos();
            let mut cuts = vec![self.x0];
            if let Some(cg) = &self.crack {
                let h_b = self.h_c;
                cuts.extend(Self::sign_changes(
                    |x| cg.limit_y_m(x) - h_b,
                    self.x0,
                    x_b,
                    256,
                ));
            }
            cuts.push(x_b);
            let mut acc = [0.0; 4];
            for w in cuts.windows(2) {
                for p in 0..4 {
                    let lo = w[0] + (w[1] - w[0]) * p as f64 / 4.0;
                    let hi = w[0] + (w[1] - w[0]) * (p + 1) as f64 / 4.0;
                    let v = gl.integrate_n(|x| self.rect_integrand(x), lo, hi);
                    for k in 0..4 {
                        acc[k] += v[k];
                    }
                }
            }
            self.rect = acc;
        }
        // Flank nodes: uniform in a, plus kinks of the cracked section.
        let mut nodes: Vec<f64> = (0..=TABLE_PANELS)
            .map(|i| self.a_root + (self.a_tip - self.a_root) * i as f64 / TABLE_PANELS as f64)
            .collect();
        nodes[TABLE_PANELS] = self.a_tip;
        if let Some(cg) = &self.crack {
            let g = |a: f64| {
                let (x, h) = self.flank_point_m(a);
                cg.limit_y_m(x) - h
            };
            // Search on [a_tip, a_root]; skip the tip itself, where the limit line ends on the
            // profile by construction.
            let span = self.a_root - self.a_tip;
            let kinks = Self::sign_changes(g, self.a_tip + 1e-9 * span, self.a_root, 1024);
            nodes.extend(kinks);
            nodes.sort_by(|a, b| b.partial_cmp(a).unwrap_or(std::cmp::Ordering::Equal));
            nodes.dedup_by(|a, b| (*a - *b).abs() < 1e-12 * span);
        }
        let mut cum = Vec::with_capacity(nodes.len());
        let mut acc = [0.0; 4];
        cum.push(acc);
        for w in nodes.windows(2) {
            // Integrate from w[1] (lower a, further from root) to w[0].
            let v = gl.integrate_n(|a| self.flank_integrand(a), w[1], w[0]);
            for k in 0..4 {
                acc[k] += v[k];
            }
            cum.push(acc);
        }
        self.nodes = nodes;
        self.cum = cum;
    }

    /// Cumulative moments [K0, K1, K2, Ks] from the root section up to flank parameter `a_c`.
    fn moments_to(&self, a_c: f64) -> [f64; 4] {
        // nodes descending; find the first node <= a_c (k+1), so a_c in [nodes[k+1], nodes[k]].
        let idx = self.nodes.partition_point(|&n| n > a_c);
        let mut out = self.rect;
        if idx == 0 {
            // a_c == a_root (or above, clamped): no flank part.
            return out;
        }
        let k = idx - 1;
        let part = if a_c < self.nodes[k] {
            self.gl_query
                .integrate_n(|a| self.flank_integrand(a), a_c, self.nodes[k])
        } else {
            [0.0; 4]
        };
        for i in 0..4 {
            out[i] += self.cum[k][i] + part[i];
        }
        out
    }

    fn check_roll(&self, roll_length_m: f64) -> Result<f64, StiffnessError> {
        let tol = 1e-12 * self.roll_max;
        if !(roll_length_m.is_finite()
            && roll_length_m >= self.roll_min - tol
            && roll_length_m <= self.roll_max + tol)
        {
            return Err(StiffnessError::OutsideProfile {
                roll_length_m,
                min: self.roll_min,
                max: self.roll_max,
            });
        }
        Ok(roll_length_m.clamp(self.roll_min, self.roll_max))
    }

    /// Flank parameter of the contact, clamped to the modelled flank.
    fn contact_parameter(&self, roll: f64) -> f64 {
        (self.alpha2 - roll / self.r_b).clamp(self.a_tip, self.a_root)
    }

    fn assemble(&self, roll: f64, k: [f64; 4]) -> ToothCompliance {
        let alpha1 = self.load_angle_rad(roll);
        let (s, c) = alpha1.sin_cos();
        let m0 = self.r_b - self.x0 * c;
        let bending = m0 * m0 * k[0] - 2.0 * m0 * c * k[1] + c * c * k[2];
        let shear = 2.4 * (1.0 + self.params.poisson) * c * c * k[3];
        let axial = s * s * k[3];
        let u_f = self.r_b / c - self.r_f;
        let (alpha_f, u_f, s_f) = match &self.crack {
            Some(cg) => cg.foundation_terms(alpha1, u_f, self.s_f),
            None => (alpha1, u_f, self.s_f),
        };
        let foundation = self.sainsot.compliance_m_per_n(
            alpha_f,
            u_f,
            s_f,
            self.params.youngs_pa,
            self.params.face_width_m,
        );
        ToothCompliance {
            bending_m_per_n: bending,
            shear_m_per_n: shear,
            axial_m_per_n: axial,
            foundation_m_per_n: foundation,
        }
    }

    /// Tooth compliance at the contact point `roll_length_m` (m along the line of action from
    /// this gear's base-circle tangency point). Error if it is outside [`Self::roll_range_m`].
    pub fn compliance(&self, roll_length_m: f64) -> Result<ToothCompliance, StiffnessError> {
        let roll = self.check_roll(roll_length_m)?;
        let a_c = self.contact_parameter(roll);
        Ok(self.assemble(roll, self.moments_to(a_c)))
    }

    /// Same as [`Self::compliance`] but integrating from scratch with a composite
    /// Gauss-Legendre rule of `order` points on `panels` equal panels between consecutive
    /// kinks (for convergence checks; slow).
    pub fn compliance_direct(
        &self,
        roll_length_m: f64,
        order: usize,
        panels: usize,
    ) -> Result<ToothCompliance, StiffnessError> {
        let roll = self.check_roll(roll_length_m)?;
        let a_c = self.contact_parameter(roll);
        let gl = GaussLegendre::new(order);
        let panels = panels.max(1);
        let mut acc = [0.0; 4];
        let mut add = |v: [f64; 4]| {
            for k in 0..4 {
                acc[k] += v[k];
            }
        };
        if self.root_below_base {
            let x_b = self.r_b * self.alpha2.cos();
            let mut cuts = vec![self.x0];
            if let Some(cg) = &self.crack {
                let h_b = self.h_c;
                cuts.extend(Self::sign_changes(
                    |x| cg.limit_y_m(x) - h_b,
                    self.x0,
                    x_b,
                    4096,
                ));
            }
            cuts.push(x_b);
            for w in cuts.windows(2) {
                for p in 0..panels {
                    let lo = w[0] + (w[1] - w[0]) * p as f64 / panels as f64;
                    let hi = w[0] + (w[1] - w[0]) * (p + 1) as f64 / panels as f64;
                    add(gl.integrate_n(|x| self.rect_integrand(x), lo, hi));
                }
            }
        }
        let mut cuts = vec![a_c];
        if let Some(cg) = &self.crack {
            let g = |a: f64| {
                let (x, h) = self.flank_point_m(a);
                cg.limit_y_m(x) - h
            };
            if a_c < self.a_root {
                let span = self.a_root - a_c;
                cuts.extend(Self::sign_changes(g, a_c + 1e-9 * span, self.a_root, 8192));
            }
        }
        cuts.push(self.a_root);
        for w in cuts.windows(2) {
            for p in 0..panels {
                let lo = w[0] + (w[1] - w[0]) * p as f64 / panels as f64;
                let hi = w[0] + (w[1] - w[0]) * (p + 1) as f64 / panels as f64;
                add(gl.integrate_n(|a| self.flank_integrand(a), lo, hi));
            }
        }
        Ok(self.assemble(roll, acc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_constants_of_paper_pair() {
        // docs/physics.md section 2: a_f 42T 0.011458, 86T -0.226811; section 4: h_c(42T) 2.5802 mm.
        let p = ToothModel::new(&ToothParams::paper_pinion(), None).unwrap();
        assert!(!p.root_below_base());
        assert!(
            (p.root_flank_parameter_rad() - 0.011458).abs() < 5e-7,
            "{}",
            p.root_flank_parameter_rad()
        );
        assert!(
            (p.root_half_thickness_m() - 2.5802e-3).abs() < 5e-8,
            "{}",
            p.root_half_thickness_m()
        );
        let g = ToothModel::new(&ToothParams::paper_gear(), None).unwrap();
        assert!(
            (g.root_flank_parameter_rad() + 0.226811).abs() < 5e-7,
            "{}",
            g.root_flank_parameter_rad()
        );
        let small = ToothParams {
            teeth: 30,
            ..ToothParams::paper_pinion()
        };
        assert!(ToothModel::new(&small, None).unwrap().root_below_base());
        let t41 = ToothParams {
            teeth: 41,
            ..ToothParams::paper_pinion()
        };
        assert!(ToothModel::new(&t41, None).unwrap().root_below_base());
    }

    #[test]
    fn table_matches_brute_force() {
        for z in [20u32, 42, 86] {
            let p = ToothParams {
                teeth: z,
                ..ToothParams::paper_pinion()
            };
            let m = ToothModel::new(&p, None).unwrap();
            let (lo, hi) = m.roll_range_m();
            for i in 0..=10 {
                let s = lo + (hi - lo) * i as f64 / 10.0;
                let a = m.compliance(s).unwrap();
                let b = m.compliance_direct(s, 30, 40).unwrap();
                let rel = (a.total() - b.total()).abs() / b.total();
                assert!(rel < 1e-12, "z={z} s={s} rel={rel}");
            }
        }
    }
}
