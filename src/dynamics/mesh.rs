//! The gear mesh as a [`MeshLaw`]: contact positions from the nominal rotation, the
//! backlash function of eq. 2, load sharing by deformation coordination (eqs. 12-13),
//! mesh damping and tooth friction. What a tooth pair does under load (its force-deflection
//! law, friction coefficient and film) is a [`PairLaw`], so the traditional, DDC and TDC
//! models share every line here and differ only in the pair law.

pub use super::model::{ContactError, PairAt};
use super::model::{MeshEvaluation, MeshLaw};
use crate::geometry::GearPair;

/// Force-deflection law, friction and film of one tooth pair.
///
/// Deflection datum (eqs. 2 and 12 per pair). The mesh measures its deflection from
/// b - D, delta = eps_d - (b - D) on the drive flank, with one constant D of the law,
/// [`PairLaw::gap_datum_m`]. A pair's rigid gap closure is g = eps_d - b = delta - D, and
/// the pair obeys its own deformation coordination g = F/k_li + h0(F) (eq. 12 with the
/// absolute rigid-body approach h0 of eq. 15, negative while a film separates the flanks), so
/// two pairs in double contact with different films carry different loads at one eps_d, and
/// no pair's law depends on another's. Each pair starts to carry load at its own onset
/// deflection ([`PairLaw::onset_m`]), eq. 2's eps_d = b - h_c^max per pair.
pub trait PairLaw {
    /// Elastic normal force (N) and its slope dF/d delta (N/m) of the pair at mesh position
    /// `s_m` carrying the mesh deflection `delta_m >= 0`; `cracked` selects the cracked tooth.
    /// The slope is the pair's equivalent stiffness k_e of eq. 10. Zero force and slope below
    /// the pair's onset.
    fn force(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64), ContactError>;
    /// eq. 2's film allowance D (m): the mesh deflection is measured from b - D. A constant of
    /// the law, at least the largest film gap at which any pair starts to carry load; 0 for a
    /// dry law.
    fn gap_datum_m(&self) -> f64 {
        0.0
    }
    /// The mesh deflections (m) between which the pair at `s_m` starts to carry load: zero
    /// force up to the first, positive force above the second (they differ where a law blends
    /// two position nodes with different onsets). (0, 0) for a law loaded from delta = 0.
    fn onset_m(&self, _pair: PairAt) -> (f64, f64) {
        (0.0, 0.0)
    }
    /// [`PairLaw::force`] with the curvature d2F/d delta2 (N/m^2) as a third value, for the
    /// integrator's estimate of its linearisation error; infinite (the default) where the
    /// law cannot tell, which makes the integrator evaluate every Newton iterate.
    fn force_curvature(&self, pair: PairAt, delta_m: f64) -> Result<(f64, f64, f64), ContactError> {
        self.force(pair, delta_m)
            .map(|(f, k)| (f, k, f64::INFINITY))
    }
    /// Friction coefficient and central film thickness (m; zero when dry) at `force_n`. The mesh evaluates them once per time step,
    /// at the tooth force of the step's first Newton iterate (the Newmark predictor with the
    /// last acceleration, an O(dt^3) estimate of the new force), so the remaining iterations
    /// need only [`PairLaw::force`].
    fn surface(&self, pair: PairAt, force_n: f64) -> Result<Surface, ContactError>;
    /// Extra damping of the pair seen at the mesh deflection rate (N s/m), e.g. the film's
    /// quasi-static squeeze damping; zero by default.
    fn damping(&self, _pair: PairAt, _force_n: f64) -> Result<f64, ContactError> {
        Ok(0.0)
    }
    /// The pair's film relaxation element (a Maxwell arm parallel to the pair spring);
    /// none by default.
    fn film_arm(&self, _pair: PairAt, _force_n: f64) -> Result<FilmArm, ContactError> {
        Ok(FilmArm::NONE)
    }
    /// Set the pinion speed (rpm) the law answers for (a profile run calls it every step); a
    /// law whose answers do not depend on speed accepts any (the default).
    fn set_speed_rpm(&mut self, _speed_rpm: f64) -> Result<(), ContactError> {
        Ok(())
    }
}

/// What a tooth pair's surfaces do at a load: friction and film.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Friction coefficient |mu| (eq. 18).
    pub mu: f64,
    /// Central film thickness (m).
    pub h_c_m: f64,
}

impl Surface {
    /// Dry contact with Coulomb friction `mu`.
    pub fn dry(mu: f64) -> Self {
        Surface { mu, h_c_m: 0.0 }
    }
}

/// A Maxwell element (spring `stiffness_n_per_m` in series with a dashpot, relaxation time
/// `relaxation_time_s`) parallel to a tooth pair's steady spring: the pair as a standard
/// linear solid. Its force F_a obeys dF_a/dt = k_1 d delta/dt - F_a / tau, so a slow
/// deflection sees the damper eta = k_1 tau (the quasi-static squeeze damping) and a fast one
/// the extra stiffness k_1 (the film cannot follow). Integrated over a step by the
/// trapezoidal rule, like Newmark's average acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmArm {
    /// Spring k_1 (N/m); 0: no arm.
    pub stiffness_n_per_m: f64,
    /// Relaxation time tau = eta / k_1 (s).
    pub relaxation_time_s: f64,
}

impl FilmArm {
    /// No film arm.
    pub const NONE: FilmArm = FilmArm {
        stiffness_n_per_m: 0.0,
        relaxation_time_s: f64::INFINITY,
    };

    /// The arm of a pair whose contact is a relaxing film, from the contact's steady
    /// compliance `c0` = dh0/dF (m/N, eq. 9), quasi-static squeeze damping `c_sq` (N s/m),
    /// dynamic compliance `c_ref` (m/N: the tangent compliance of one backward-Euler step of
    /// `t_ref` s from the steady film) and the structural stiffness `k_li` (N/m, eq. 10) in
    /// series.
    ///
    /// The contact is taken as a standard linear solid, C(s) = c0 - dC s tau / (1 + s tau):
    /// its low-frequency limit is the quasi-static damper, dC tau = c0^2 c_sq, and a step of
    /// t_ref sees C(1/t_ref) = c_ref, so tau = c0^2 c_sq / (c0 - c_ref) - t_ref (positive for any
    /// sum of relaxations). In series with 1/k_li the pair's compliance is C_p0 = 1/k_li + c0
    /// slowly and C_pi = C_p0 - dC fast; the equivalent parallel (Zener) form has the arm
    /// k_1 = 1/C_pi - 1/C_p0 and tau_a = tau C_pi / C_p0, so that k_1 tau_a = c_sq (k_e/k_c)^2,
    /// the quasi-static damper seen at the mesh deflection.
    pub fn from_film(c0: f64, c_sq: f64, c_ref: f64, t_ref: f64, k_li: f64) -> FilmArm {
        let d = c0 * c0 * c_sq;
        let drop = c0 - c_ref;
        if !(d > 0.0 && drop > 0.0 && t_ref > 0.0 && k_li > 0.0 && d.is_finite()) {
            return FilmArm::NONE;
        }
        let tau = d / drop - t_ref;
        if !(tau > 0.0 && tau.is_finite()) {
            return FilmArm::NONE;
        }
        // a relaxing part above c0 would mean a negative frozen compliance: keep it below
        let dc = (d / tau).min(0.95 * c0);
        let cp0 = 1.0 / k_li + c0;
        let cpi = cp0 - dc;
        FilmArm {
            stiffness_n_per_m: dc / (cpi * cp0),
            relaxation_time_s: tau * cpi / cp0,
        }
    }

    /// Force (N) and d force / d delta (N/m) at the end of a step of `dt_s` that moves the
    /// deflection from `delta_prev_m` (force `f_prev_n`) to `delta_m` (trapezoidal rule).
    #[inline(always)]
    pub fn step(&self, dt_s: f64, f_prev_n: f64, delta_prev_m: f64, delta_m: f64) -> (f64, f64) {
        let (f0, k) = self.step_line(dt_s, f_prev_n, delta_prev_m);
        (f0 + k * delta_m, k)
    }

    /// [`FilmArm::step`] as the line F = f0 + k delta of the step's end deflection: (f0 (N),
    /// k (N/m)), so a Newton iteration pays one multiply-add per pair.
    #[inline(always)]
    pub fn step_line(&self, dt_s: f64, f_prev_n: f64, delta_prev_m: f64) -> (f64, f64) {
        let h = 0.5 * dt_s / self.relaxation_time_s;
        let g = 1.0 / (1.0 + h);
        let k = g * self.stiffness_n_per_m;
        (g * (1.0 - h) * f_prev_n - k * delta_prev_m, k)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Slot {
    s_m: f64,
    cracked: bool,
    rho_p: f64,
    rho_g: f64,
    /// sign of the sliding speed u_p - u_g at the nominal kinematics (-1, 0, 1)
    slide_sign: f64,
    /// pinion tooth in this slot
    tooth: u32,
    /// the pair law's extra damping (N s/m) at the previous step's force
    extra_damping: f64,
    /// the pair's film arm over this step ([`FilmArm::step_line`] from the previous step's
    /// end, its parameters at the previous step's force): force f0 + k delta; (0, 0) without
    /// an arm and in the run's first step, where the arm starts relaxed
    arm_line: (f64, f64),
    /// friction coefficient at the step's first iterate (see `PairLaw::surface`)
    mu: f64,
    /// central film at the step's first iterate (m)
    h_c: f64,
    /// the pair law's onset deflections (m, [`PairLaw::onset_m`])
    onset: (f64, f64),
}

impl Slot {
    #[inline(always)]
    fn at(&self) -> PairAt {
        PairAt {
            tooth: self.tooth,
            s_m: self.s_m,
            cracked: self.cracked,
        }
    }
}

/// What a [`GearMesh`] carries between steps (see [`GearMesh::memory`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshMemory {
    last_force: [(u32, f64); 2],
    last_arm: [(u32, f64); 2],
    last_arm_delta: [(u32, f64); 2],
    last_delta_m: f64,
    t_prepared_s: f64,
    clock: [f64; 3],
}

/// Gear mesh over a pair law `P`.
#[derive(Debug, Clone)]
pub struct GearMesh<P> {
    /// Pair geometry.
    pub pair: GearPair,
    /// The tooth-pair law.
    pub law: P,
    /// Nominal pinion speed (rad/s).
    pub omega_pinion_rad_s: f64,
    /// Pinion angle at t = 0 (rad); 0 means the cracked tooth enters contact at t = 0.
    pub theta0_rad: f64,
    /// Backlash b of eq. 2 (m).
    pub backlash_m: f64,
    /// Mesh damping coefficient c_m (N s/m), acting only while the teeth are in contact.
    pub mesh_damping_n_s_per_m: f64,
    /// Deflection beyond the first pair's onset over which the mesh damping ramps in from zero
    /// at first contact (m).
    /// A damper that switches on at full strength at contact makes the mesh force jump
    /// with the approach speed, so the step equation can have no root; ramping it in over a
    /// small deflection (Hunt-Crossley-like) keeps the force continuous. Default 0.1 um,
    /// about 0.5 % of the nominal static deflection of the paper pair.
    pub damping_ramp_m: f64,
    /// Index of the cracked pinion tooth (None: healthy).
    pub cracked_tooth: Option<u32>,
    /// An operating profile the rotation follows instead of the constant
    /// `omega_pinion_rad_s` (see `dynamics::profile`), with its segment hint.
    profile: Option<(std::sync::Arc<crate::dynamics::profile::Profile>, usize)>,
    /// The law's film allowance D of eq. 2 (m, [`PairLaw::gap_datum_m`]).
    gap_datum_m: f64,
    slots: [Option<Slot>; 2],
    /// (pinion tooth, |tooth force| (N)) of the latest evaluation per slot: the pair law's
    /// force-dependent damping is evaluated at the previous step's force (lagged one step).
    last_force: [(u32, f64); 2],
    /// (pinion tooth, film arm force (N)) of the latest evaluation per slot, and (pinion
    /// tooth, deflection (m)) where that arm force was reached: where the next step's arm
    /// update starts. A pair that carries no load has no arm force and waits at its onset.
    /// A pair entering the mesh starts from no arm force at the previous mesh deflection
    /// `last_delta_m` (NaN before the first) or its onset, whichever is larger, so its film
    /// resists the deflection's change, not the deflection it enters at.
    last_arm: [(u32, f64); 2],
    last_arm_delta: [(u32, f64); 2],
    last_delta_m: f64,
    /// Time of the latest `prepare` (s; NaN before the first).
    t_prepared_s: f64,
    /// The pinion angle (rad), speed (rad/s) and angular acceleration (rad/s^2) that timed the
    /// latest `prepare`, at `t_prepared_s`: [`MeshLaw::contact_change_s`] carries the angle
    /// forward from them (exact at constant speed and inside a profile segment) instead of
    /// looking the profile up again.
    clock: [f64; 3],
    /// Whether friction and film still have to be evaluated in this step.
    friction_pending: bool,
    /// What the latest evaluation knows about its neighbourhood, for
    /// [`MeshLaw::advance_linear`].
    local: Local,
}

/// The latest evaluation's local expansion (see [`MeshLaw::advance_linear`]): valid only in
/// contact, outside the damping ramp, with every pair curvature known.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Local {
    valid: bool,
    /// sign of the deflection and |delta| (m)
    sign: f64,
    delta_abs_m: f64,
    /// sum of the pair curvatures d2F/d|delta|2 and of the slopes (N/m^2, N/m)
    curvature_sum: f64,
    k_total: f64,
    /// damping coefficient (N s/m) and force (N) of the mesh
    c: f64,
    f_damp: f64,
    /// the first pair's onset deflection (m)
    first_onset_m: f64,
    /// per slot: d2F/d|delta|2 (N/m^2), d share / d eps (1/m), tooth force partials
    /// d/d eps (N/m) and d/d eps_dot (N s/m)
    curvature: [f64; 2],
    d_share: [f64; 2],
    d_pair_d_eps: [f64; 2],
    d_pair_d_epsdot: [f64; 2],
}

impl<P: PairLaw> GearMesh<P> {
    /// New mesh; call [`MeshLaw::prepare`] before use.
    pub fn new(
        pair: GearPair,
        law: P,
        omega_pinion_rad_s: f64,
        backlash_m: f64,
        mesh_damping_n_s_per_m: f64,
        cracked_tooth: Option<u32>,
    ) -> Self {
        Self {
            pair,
            omega_pinion_rad_s,
            theta0_rad: 0.0,
            backlash_m,
            mesh_damping_n_s_per_m,
            damping_ramp_m: 1e-7,
            cracked_tooth,
            profile: None,
            gap_datum_m: law.gap_datum_m(),
            law,
            slots: [None, None],
            last_force: [(u32::MAX, 0.0); 2],
            last_arm: [(u32::MAX, 0.0); 2],
            last_arm_delta: [(u32::MAX, 0.0); 2],
            last_delta_m: f64::NAN,
            t_prepared_s: f64::NAN,
            clock: [0.0; 3],
            friction_pending: true,
            local: Local::default(),
        }
    }

    /// Follow `profile`: the mesh position, the kinematics and the pair law's speed from the
    /// profile's rotation at each step (`dynamics::profile`).
    pub fn follow(&mut self, profile: std::sync::Arc<crate::dynamics::profile::Profile>) {
        self.profile = Some((profile, 0));
    }

    /// The backlash b - D (m) from which eq. 2's deflection is measured ([`PairLaw`]).
    pub fn effective_backlash_m(&self) -> f64 {
        (self.backlash_m - self.gap_datum_m).max(0.0)
    }

    /// Eq. 2: the mesh deflection for a given DTE.
    pub fn deflection_m(&self, eps_m: f64) -> f64 {
        let b = self.effective_backlash_m();
        if eps_m > b {
            eps_m - b
        } else if eps_m < -b {
            eps_m + b
        } else {
            0.0
        }
    }

    /// Pinion angle that times the mesh at `t_s` (rad): the nominal rotation, or the
    /// profile's (looked up from the current segment hint, which is not moved).
    fn theta_at(&self, t_s: f64) -> f64 {
        match &self.profile {
            None => self.theta0_rad + self.omega_pinion_rad_s * t_s,
            Some((p, hint)) => {
                let mut h = *hint;
                self.theta0_rad + p.at(t_s, &mut h).angle_rad
            }
        }
    }

    /// The pairs in contact after the latest [`MeshLaw::prepare`]: (pinion tooth, mesh
    /// position s (m), cracked) per slot.
    pub fn slot_pairs(&self) -> [Option<(u32, f64, bool)>; 2] {
        self.slots.map(|s| s.map(|s| (s.tooth, s.s_m, s.cracked)))
    }

    /// The state the mesh carries from one step to the next (last pair forces, film arms). A driver that repeats a step (the coupled check mode iterates each step until
    /// the film and the dynamics agree) takes it before the step and restores it before
    /// every repetition, so each pass starts from the same previous step.
    pub fn memory(&self) -> MeshMemory {
        MeshMemory {
            last_force: self.last_force,
            last_arm: self.last_arm,
            last_arm_delta: self.last_arm_delta,
            last_delta_m: self.last_delta_m,
            t_prepared_s: self.t_prepared_s,
            clock: self.clock,
        }
    }

    /// Restore a state taken by [`GearMesh::memory`].
    pub fn restore(&mut self, m: MeshMemory) {
        self.last_force = m.last_force;
        self.last_arm = m.last_arm;
        self.last_arm_delta = m.last_arm_delta;
        self.last_delta_m = m.last_delta_m;
        self.t_prepared_s = m.t_prepared_s;
        self.clock = m.clock;
    }

    /// Load sharing at a positive deflection: forces, slopes and curvatures per slot.
    #[inline(always)]
    fn pair_forces(&self, delta: f64) -> Result<[(f64, f64, f64); 2], ContactError> {
        let mut out = [(0.0, 0.0, 0.0); 2];
        for (o, slot) in out.iter_mut().zip(self.slots.iter()) {
            if let Some(sl) = slot {
                *o = self.law.force_curvature(sl.at(), delta)?;
            }
        }
        Ok(out)
    }
}

/// The value remembered for pinion tooth `tooth`, 0 if it was not in contact.
#[inline(always)]
fn of_tooth(memory: &[(u32, f64); 2], tooth: u32) -> f64 {
    memory
        .iter()
        .find(|(t, _)| *t == tooth)
        .map_or(0.0, |x| x.1)
}

impl<P: PairLaw> MeshLaw for GearMesh<P> {
    #[inline(always)]
    fn prepare(&mut self, t_s: f64) -> Result<(), ContactError> {
        let theta = match &mut self.profile {
            None => {
                let theta = self.theta_at(t_s);
                self.clock = [theta, self.omega_pinion_rad_s, 0.0];
                theta
            }
            Some((p, hint)) => {
                let op = p.at(t_s, hint);
                self.clock = [
                    self.theta0_rad + op.angle_rad,
                    op.omega_rad_s,
                    op.alpha_rad_s2,
                ];
                self.omega_pinion_rad_s = op.omega_rad_s;
                self.law
                    .set_speed_rpm(op.omega_rad_s * 60.0 / std::f64::consts::TAU)?;
                // the film allowance D follows the speed; the remembered deflections move with
                // it so that the physical gap closure delta - D they stand for is unchanged
                let d = self.law.gap_datum_m();
                if d != self.gap_datum_m {
                    let shift = d - self.gap_datum_m;
                    self.gap_datum_m = d;
                    self.last_delta_m += shift;
                    for m in self.last_arm_delta.iter_mut().filter(|m| m.0 != u32::MAX) {
                        m.1 += shift;
                    }
                }
                self.theta0_rad + op.angle_rad
            }
        };
        let pairs = self.pair.pairs_in_contact(theta);
        // the film arms start from the previous step's end; a first call (or a restart at an
        // earlier time, a new run on the same mesh) starts them relaxed
        let first = self.t_prepared_s.is_nan() || t_s < self.t_prepared_s;
        let arm_dt_s = if first { 0.0 } else { t_s - self.t_prepared_s };
        self.t_prepared_s = t_s;
        self.friction_pending = true;
        for (slot, p) in self.slots.iter_mut().zip(pairs.iter()) {
            *slot = match p {
                None => None,
                Some(p) => {
                    let (rho_p, rho_g) = self.pair.curvature_radii_m(p.s_m);
                    let kin = self.pair.kinematics(p.s_m, self.omega_pinion_rad_s);
                    let cracked = self.cracked_tooth == Some(p.pinion_tooth);
                    let last = of_tooth(&self.last_force, p.pinion_tooth);
                    let at = PairAt {
                        tooth: p.pinion_tooth,
                        s_m: p.s_m,
                        cracked,
                    };
                    let onset = self.law.onset_m(at);
                    // a pair entering contact brings an unloaded film
                    let arm = self.law.film_arm(at, last)?;
                    let arm_line = if first || arm.stiffness_n_per_m <= 0.0 {
                        (0.0, 0.0)
                    } else {
                        let from = self
                            .last_arm_delta
                            .iter()
                            .find(|(t, _)| *t == p.pinion_tooth)
                            .map_or(self.last_delta_m.max(onset.0), |x| x.1);
                        arm.step_line(arm_dt_s, of_tooth(&self.last_arm, p.pinion_tooth), from)
                    };
                    Some(Slot {
                        s_m: p.s_m,
                        cracked,
                        rho_p,
                        rho_g,
                        slide_sign: if kin.u_slide_m_s > 0.0 {
                            1.0
                        } else if kin.u_slide_m_s < 0.0 {
                            -1.0
                        } else {
                            0.0
                        },
                        tooth: p.pinion_tooth,
                        extra_damping: self.law.damping(at, last)?,
                        arm_line,
                        mu: 0.0,
                        h_c: 0.0,
                        onset,
                    })
                }
            };
        }
        Ok(())
    }

    /// A pair enters at s_A when the travel r_bp theta passes a whole number of base pitches,
    /// leaves at s_E when it passes a whole number plus (s_E - s_A) / p_b (the contact
    /// ratio's fraction), and crosses the pitch point, where its sliding and so its friction
    /// force reverse, at a whole number plus the fraction of (s_P - s_A) / p_b: the first such
    /// crossing between the angles at `t0_s` and `t1_s`, its time interpolated linearly in
    /// the angle over the interval (exact at constant speed; under a profile its error is
    /// second order in the interval). When `t0_s` is the latest `prepare`'s time (the time
    /// loop's case) the angle at `t1_s` is carried from that prepare's angle, speed and
    /// acceleration (exact inside a profile segment), else both are looked up.
    fn contact_change_s(&self, t0_s: f64, t1_s: f64) -> Option<f64> {
        let p = &self.pair;
        let per_rad = p.pinion.base_m / p.base_pitch_m;
        let (theta0, theta1) = if t0_s == self.t_prepared_s {
            let [th, w, a] = self.clock;
            let h = t1_s - t0_s;
            (th, th + h * (w + 0.5 * a * h))
        } else {
            (self.theta_at(t0_s), self.theta_at(t1_s))
        };
        let (u0, u1) = (theta0 * per_rad, theta1 * per_rad);
        // no forward rotation over the interval (or no number): no change
        if u1.partial_cmp(&u0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        // the next travel above u0 (in base pitches) whose fraction is `f`
        let next = |f: f64| {
            let u = u0.floor() + f;
            if u <= u0 {
                u + 1.0
            } else {
                u
            }
        };
        let mut u = next(0.0).min(next(p.contact_ratio().fract()));
        if p.s_pitch_m > p.s_start_m && p.s_pitch_m < p.s_end_m {
            u = u.min(next(((p.s_pitch_m - p.s_start_m) / p.base_pitch_m).fract()));
        }
        (u < u1).then(|| t0_s + (u - u0) / (u1 - u0) * (t1_s - t0_s))
    }

    fn arms(&self) -> [(f64, f64); 2] {
        let arm = |s: &Option<Slot>| s.map(|s| (s.rho_p, s.rho_g)).unwrap_or((0.0, 0.0));
        [arm(&self.slots[0]), arm(&self.slots[1])]
    }

    #[inline(always)]
    fn evaluate(&mut self, eps_m: f64, eps_dot_m_s: f64) -> Result<MeshEvaluation, ContactError> {
        let mut ev = MeshEvaluation::NONE;
        for (s, slot) in ev.s_m.iter_mut().zip(self.slots.iter()) {
            if let Some(sl) = slot {
                *s = sl.s_m;
            }
        }
        self.local.valid = false;
        let delta = self.deflection_m(eps_m);
        let sign = delta.signum();
        let delta_abs = delta.abs();
        // the first pair's onset: below it no pair carries load
        let first_onset = self
            .slots
            .iter()
            .flatten()
            .map(|s| s.onset.0)
            .fold(f64::INFINITY, f64::min);
        let depth = delta_abs - first_onset;
        if delta == 0.0 || depth <= 0.0 {
            // teeth apart: no force, the films unload and wait at their onsets
            for (j, slot) in self.slots.iter().enumerate() {
                self.last_arm[j] = (u32::MAX, 0.0);
                self.last_arm_delta[j] = slot.map_or((u32::MAX, 0.0), |s| (s.tooth, s.onset.0));
            }
            self.last_delta_m = delta_abs;
            return Ok(ev);
        }
        let mut forces = self.pair_forces(delta_abs)?;
        // film arms (standard-linear-solid pairs) add to the steady springs of the pairs that
        // carry load; they are linear in delta, so the curvature stays the steady springs'
        let l = &mut self.local;
        for j in 0..2 {
            let Some(sl) = &self.slots[j] else {
                self.last_arm[j] = (u32::MAX, 0.0);
                self.last_arm_delta[j] = (u32::MAX, 0.0);
                continue;
            };
            if forces[j].0 <= 0.0 {
                self.last_arm[j] = (sl.tooth, 0.0);
                self.last_arm_delta[j] = (sl.tooth, sl.onset.0.max(delta_abs));
                continue;
            }
            let (f0, k) = sl.arm_line;
            let fa = f0 + k * delta_abs;
            forces[j].0 += fa;
            forces[j].1 += k;
            self.last_arm[j] = (sl.tooth, fa);
            self.last_arm_delta[j] = (sl.tooth, delta_abs);
        }
        self.last_delta_m = delta_abs;
        let k_total = forces[0].1 + forces[1].1;
        let f_el = forces[0].0 + forces[1].0;
        let curvature_sum = forces[0].2 + forces[1].2;
        let curved = curvature_sum.is_finite();
        // damping ramped in over damping_ramp_m beyond the first onset (continuity at first
        // contact)
        let in_ramp = depth < self.damping_ramp_m;
        let (ramp, d_ramp_d_eps) = if in_ramp {
            (depth / self.damping_ramp_m, sign / self.damping_ramp_m)
        } else {
            (1.0, 0.0)
        };
        let c_full = self.mesh_damping_n_s_per_m
            + self
                .slots
                .iter()
                .flatten()
                .map(|s| s.extra_damping)
                .sum::<f64>();
        let c = c_full * ramp;
        let f_damp = c * eps_dot_m_s;
        let total = sign * f_el + f_damp;
        // no adhesion: the teeth push (front flank, delta > 0) or the back flanks push
        // (delta < 0), never pull, even while the damper would
        if total * sign <= 0.0 {
            return Ok(ev);
        }
        ev.mesh_force_n = total;
        ev.d_force_d_eps = k_total + c_full * d_ramp_d_eps * eps_dot_m_s;
        ev.d_force_d_epsdot = c;
        (l.sign, l.delta_abs_m, l.curvature_sum) = (sign, delta_abs, curvature_sum);
        (l.k_total, l.c, l.f_damp) = (k_total, c, f_damp);
        l.first_onset_m = first_onset;
        for j in 0..2 {
            let Some(sl) = &mut self.slots[j] else {
                continue;
            };
            let (fj, kj, cj) = forces[j];
            // the damping force is shared in proportion to the pair stiffness (eq. 13's LDF)
            let share = if k_total > 0.0 { kj / k_total } else { 0.5 };
            // d share / d eps (the pairs' curvatures move the shares)
            let d_share = if k_total > 0.0 && curved {
                sign * (cj * k_total - kj * curvature_sum) / (k_total * k_total)
            } else {
                0.0
            };
            let f_pair = sign * fj + f_damp * share;
            ev.tooth_force_n[j] = f_pair;
            ev.pair_stiffness_n_per_m[j] = kj;
            self.last_force[j] = (sl.tooth, f_pair.abs());
            if self.friction_pending {
                let sf = self.law.surface(sl.at(), f_pair.abs())?;
                (sl.mu, sl.h_c) = (sf.mu, sf.h_c_m);
            }
            let mu = sl.mu;
            ev.mu[j] = mu;
            ev.h_c_m[j] = sl.h_c;
            // F_x = mu |F| sign(u_s); d f_pair / d eps = kj (+ ramp and share terms)
            let fs = f_pair.signum();
            ev.friction_n[j] = mu * f_pair.abs() * sl.slide_sign;
            let d_pair_d_eps = kj + c_full * d_ramp_d_eps * eps_dot_m_s * share + f_damp * d_share;
            let d_pair_d_epsdot = c * share;
            let dfx_dabs = mu * sl.slide_sign * fs;
            ev.d_friction_d_eps[j] = dfx_dabs * d_pair_d_eps;
            ev.d_friction_d_epsdot[j] = dfx_dabs * d_pair_d_epsdot;
            (l.curvature[j], l.d_share[j]) = (cj, d_share);
            (l.d_pair_d_eps[j], l.d_pair_d_epsdot[j]) = (d_pair_d_eps, d_pair_d_epsdot);
        }
        l.valid = curved && !in_ramp;
        self.friction_pending = false;
        Ok(ev)
    }

    /// Moves the latest evaluation by (d_eps, d_epsdot) along its tangent. Taylor remainders
    /// (half the second derivative times the squared increments) of the mesh force and the
    /// two friction forces: the pair curvatures from the laws, the share terms of eq. 13's
    /// load sharing with d2 share estimated as 2 |d share| |sum curvature| / k_total.
    fn advance_linear(
        &mut self,
        ev: &mut MeshEvaluation,
        d_eps: f64,
        d_epsdot: f64,
        accept: &dyn Fn([f64; 3]) -> bool,
    ) -> bool {
        let l = &self.local;
        if !l.valid {
            return false;
        }
        // the step must stay on this smooth branch: in contact, outside the damping ramp, no
        // pair crossing its onset, the mesh and every tooth force keeping their sign with
        // margin
        let delta_abs = l.delta_abs_m + l.sign * d_eps;
        let d_force = ev.d_force_d_eps * d_eps + ev.d_force_d_epsdot * d_epsdot;
        if delta_abs - l.first_onset_m < self.damping_ramp_m
            || d_force.abs() > 0.5 * ev.mesh_force_n.abs()
        {
            return false;
        }
        let (lo, hi) = (l.delta_abs_m.min(delta_abs), l.delta_abs_m.max(delta_abs));
        if self
            .slots
            .iter()
            .flatten()
            .any(|s| lo <= s.onset.1 && hi >= s.onset.0)
        {
            return false;
        }
        let (e2, ed) = (d_eps * d_eps, (d_eps * d_epsdot).abs());
        let mut rem = [0.5 * l.curvature_sum.abs() * e2, 0.0, 0.0];
        let mut d_pair = [0.0; 2];
        for j in 0..2 {
            if self.slots[j].is_none() {
                continue;
            }
            d_pair[j] = l.d_pair_d_eps[j] * d_eps + l.d_pair_d_epsdot[j] * d_epsdot;
            if d_pair[j].abs() > 0.5 * ev.tooth_force_n[j].abs() {
                return false;
            }
            let d2_share = 2.0 * l.d_share[j].abs() * l.curvature_sum.abs() / l.k_total;
            let pair = 0.5 * (l.curvature[j].abs() + l.f_damp.abs() * d2_share) * e2
                + l.c * l.d_share[j].abs() * ed;
            rem[j + 1] = ev.mu[j] * pair;
        }
        if !accept(rem) {
            return false;
        }
        ev.mesh_force_n += d_force;
        for j in 0..2 {
            let Some(sl) = &self.slots[j] else { continue };
            ev.tooth_force_n[j] += d_pair[j];
            // mu |F| sign(u_s) is linear in F while F keeps its sign
            ev.friction_n[j] +=
                ev.d_friction_d_eps[j] * d_eps + ev.d_friction_d_epsdot[j] * d_epsdot;
            self.last_force[j] = (sl.tooth, ev.tooth_force_n[j].abs());
            if l.delta_abs_m <= sl.onset.0 {
                // a pair below its onset stays there (checked above)
                continue;
            }
            // the arm is the line f0 + k |delta| (evaluated as in `evaluate`, then moved)
            let (f0, k) = sl.arm_line;
            self.last_arm[j] = (sl.tooth, f0 + k * l.delta_abs_m + k * l.sign * d_eps);
            self.last_arm_delta[j] = (sl.tooth, delta_abs);
        }
        self.last_delta_m = delta_abs;
        self.local.valid = false;
        true
    }
}
