//! The time loop: start near static equilibrium, run a start-up transient that is
//! discarded, then record whole pinion revolutions. Output buffers are allocated once
//! before the loop; the loop itself does not allocate.

use super::model::{MeshLaw, Plant, NDOF};
use super::newmark::{DynamicsError, Newmark, State, StepOutput};
use super::profile::{Operating, Profile};

/// Time-integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Pinion speed (rad/s).
    pub omega_pinion_rad_s: f64,
    /// Teeth of the pinion (mesh periods per revolution).
    pub teeth_pinion: u32,
    /// Steps per mesh period.
    pub steps_per_mesh: usize,
    /// Revolutions integrated and discarded first.
    pub transient_revolutions: f64,
    /// Revolutions recorded.
    pub revolutions: f64,
}

impl RunSettings {
    /// Step (s).
    pub fn dt_s(&self) -> f64 {
        std::f64::consts::TAU
            / self.omega_pinion_rad_s
            / (self.teeth_pinion as f64 * self.steps_per_mesh as f64)
    }
    /// Steps discarded.
    pub fn transient_steps(&self) -> usize {
        (self.transient_revolutions * self.teeth_pinion as f64 * self.steps_per_mesh as f64).round()
            as usize
    }
    /// Steps recorded.
    pub fn recorded_steps(&self) -> usize {
        (self.revolutions * self.teeth_pinion as f64 * self.steps_per_mesh as f64).round() as usize
    }
}

/// Recorded time series (SI units), one entry per retained step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Record {
    /// Time (s).
    pub t: Vec<f64>,
    /// The six coordinates per step, [theta_p, theta_g, z_p, z_g, x_p, x_g].
    pub q: Vec<[f64; NDOF]>,
    /// Their velocities (rad/s, m/s): the integrator's own v at the end of each step
    /// (Newmark's v_{n+1}, `State::v`), not a difference of stored samples.
    pub v: Vec<[f64; NDOF]>,
    /// Their accelerations (rad/s^2, m/s^2): Newmark's a_{n+1} (`State::a`), the
    /// acceleration that satisfies the equations of motion at the step's converged forces.
    pub a: Vec<[f64; NDOF]>,
    /// Dynamic transmission error eps_d (m).
    pub dte: Vec<f64>,
    /// Total mesh force (N).
    pub mesh_force: Vec<f64>,
    /// Tooth force per slot (N).
    pub tooth_force: Vec<[f64; 2]>,
    /// Friction coefficient per slot.
    pub mu: Vec<[f64; 2]>,
    /// Central film per slot (m).
    pub h_c: Vec<[f64; 2]>,
    /// Mesh position per slot (m; NaN when empty).
    pub s: Vec<[f64; 2]>,
    /// Tangent stiffness of each slot's pair under its dynamic force (N/m; 0 when it carries
    /// no load); the total mesh stiffness of figure 4(b) is their sum.
    pub pair_stiffness: Vec<[f64; 2]>,
    /// Load-distribution factors of eq. 13, gamma_j = F_j / F_m with F_m = F_1 + F_2 the
    /// mesh force (1; both 0 while the teeth are apart).
    pub ldf: Vec<[f64; 2]>,
    /// Profile runs only (empty otherwise): the instantaneous pinion speed (rpm), pinion
    /// torque (N m) and shaft angle (rad) per step. The shaft angle is the prescribed rotation
    /// theta_nom that times the mesh (what a tachometer on the speed-controlled drive reads);
    /// the vibration theta_p is its own dataset. (theta_p also carries the slow drift of the
    /// free rigid-body mode under the friction losses, which the drive's controller would
    /// take out; adding it would shift the mesh orders by that drift.)
    pub speed_rpm: Vec<f64>,
    pub torque_n_m: Vec<f64>,
    pub shaft_angle_rad: Vec<f64>,
    /// Newton iterations over all steps (transient included).
    pub newton_iterations: u64,
}

impl Record {
    /// Bytes one recorded step takes in a constant-speed run: time, DTE and mesh force
    /// (3 f64), q, v and a (3 x 6 f64) and the six per-slot arrays (6 x 2 f64); a profile run
    /// adds 3 f64 (speed, torque, shaft angle), [`Record::PROFILE_BYTES_PER_STEP`]. What the
    /// CLI's memory budget counts.
    pub const BYTES_PER_STEP: usize = std::mem::size_of::<f64>() * (3 + 3 * NDOF + 6 * 2);
    /// The profile datasets' bytes per step.
    pub const PROFILE_BYTES_PER_STEP: usize = std::mem::size_of::<f64>() * 3;

    fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            q: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            a: Vec::with_capacity(n),
            dte: Vec::with_capacity(n),
            mesh_force: Vec::with_capacity(n),
            tooth_force: Vec::with_capacity(n),
            mu: Vec::with_capacity(n),
            h_c: Vec::with_capacity(n),
            s: Vec::with_capacity(n),
            pair_stiffness: Vec::with_capacity(n),
            ldf: Vec::with_capacity(n),
            speed_rpm: Vec::new(),
            torque_n_m: Vec::new(),
            shaft_angle_rad: Vec::new(),
            newton_iterations: 0,
        }
    }

    /// Append the state after a step and the step's mesh output (Newton iterations are
    /// counted by the caller, which may also count steps it does not record).
    pub fn push(&mut self, state: &State, out: &StepOutput) {
        self.t.push(state.t);
        self.q.push(state.q);
        self.v.push(state.v);
        self.a.push(state.a);
        self.dte.push(out.eps_d);
        self.mesh_force.push(out.mesh.mesh_force_n);
        self.tooth_force.push(out.mesh.tooth_force_n);
        self.mu.push(out.mesh.mu);
        self.h_c.push(out.mesh.h_c_m);
        self.s.push(out.mesh.s_m);
        self.pair_stiffness.push(out.mesh.pair_stiffness_n_per_m);
        let f = out.mesh.tooth_force_n;
        let f_m = f[0] + f[1];
        self.ldf.push(if f_m != 0.0 {
            [f[0] / f_m, f[1] / f_m]
        } else {
            [0.0; 2]
        });
    }

    /// Total mesh stiffness k_m (N/m) per step, the sum over the pairs (eq. 11).
    pub fn mesh_stiffness(&self) -> Vec<f64> {
        self.pair_stiffness.iter().map(|k| k[0] + k[1]).collect()
    }

    /// One coordinate's time series.
    pub fn coordinate(&self, i: usize) -> Vec<f64> {
        self.q.iter().map(|q| q[i]).collect()
    }

    /// One coordinate's velocity series (rad/s or m/s).
    pub fn velocity(&self, i: usize) -> Vec<f64> {
        self.v.iter().map(|v| v[i]).collect()
    }

    /// One coordinate's acceleration series (rad/s^2 or m/s^2).
    pub fn acceleration(&self, i: usize) -> Vec<f64> {
        self.a.iter().map(|a| a[i]).collect()
    }
}

/// A static-equilibrium starting guess: the mean mesh force T_p / r_bp carried by
/// `k_mean` beyond the backlash, bearings deflected by it, the gear at theta_g = 0.
pub fn static_start(plant: &Plant, k_mean_n_per_m: f64, backlash_m: f64) -> State {
    let f = plant.f_ext[0] / plant.a[0];
    let eps = backlash_m + f / k_mean_n_per_m;
    let mut q = [0.0; NDOF];
    q[2] = -f / plant.k[2];
    q[3] = f / plant.k[3];
    q[0] = (eps - q[2] + q[3]) / plant.a[0];
    State {
        t: 0.0,
        q,
        v: [0.0; NDOF],
        a: [0.0; NDOF],
    }
}

/// [`static_start`] under `profile`'s first torque: the state a profile run starts from.
pub fn profile_start(
    plant: &Plant,
    profile: &Profile,
    k_mean_n_per_m: f64,
    backlash_m: f64,
) -> State {
    let mut at0 = plant.clone();
    let tp = profile.points()[0].torque_n_m;
    at0.f_ext[0] = tp;
    at0.f_ext[1] = tp * plant.a[1] / plant.a[0];
    static_start(&at0, k_mean_n_per_m, backlash_m)
}

/// Advance `state` by `n` steps of `nm`, appending each step to `record` when given; returns
/// the Newton iterations taken. `on_step(i)` is called after step i (0-based). The one step
/// loop of every run: [`run`], the check mode's windows.
pub fn advance<L: MeshLaw>(
    nm: &Newmark,
    plant: &Plant,
    law: &mut L,
    state: &mut State,
    n: usize,
    mut record: Option<&mut Record>,
    mut on_step: impl FnMut(usize),
) -> Result<u64, DynamicsError> {
    let mut iterations = 0;
    let mut plant = plant.clone();
    for i in 0..n {
        let out = nm.step_located(&mut plant, law, state, &mut |_, _| {})?;
        iterations += out.iterations as u64;
        if let Some(r) = record.as_deref_mut() {
            r.push(state, &out);
        }
        on_step(i);
    }
    Ok(iterations)
}

/// Integrate from `state` with `law`; `progress(done, total)` is called every few thousand
/// steps (for a progress bar; pass `|_, _| {}` for none).
pub fn run<L: MeshLaw>(
    plant: &Plant,
    law: &mut L,
    settings: &RunSettings,
    mut state: State,
    mut progress: impl FnMut(u64, u64),
) -> Result<Record, DynamicsError> {
    let nm = Newmark::new(plant, settings.dt_s());
    nm.initial_acceleration(plant, law, &mut state)?;
    let (n_tr, n_rec) = (settings.transient_steps(), settings.recorded_steps());
    let total = (n_tr + n_rec) as u64;
    let mut rec = Record::with_capacity(n_rec);
    let mut tick = |i: usize| {
        if i % 4096 == 0 {
            progress(i as u64, total);
        }
    };
    let mut iterations = advance(&nm, plant, law, &mut state, n_tr, None, &mut tick)?;
    iterations += advance(&nm, plant, law, &mut state, n_rec, Some(&mut rec), |i| {
        tick(n_tr + i)
    })?;
    rec.newton_iterations = iterations;
    progress(total, total);
    Ok(rec)
}

/// The drive of a profile run (`dynamics::profile`): at each new time level it sets the
/// external torques of eqs. 1a-1b from the profile, T_p - J_p alpha on the pinion and the
/// balancing load torque on the gear (the ratio r_bg / r_bp from the plant's own mesh
/// direction), and returns the operating state there.
#[derive(Debug, Clone)]
pub struct ProfileDrive<'a> {
    profile: &'a Profile,
    /// r_bg / r_bp
    ratio: f64,
    /// segment of the latest look-up
    hint: usize,
}

impl<'a> ProfileDrive<'a> {
    /// The drive of `profile` for `plant`.
    pub fn new(profile: &'a Profile, plant: &Plant) -> Self {
        Self {
            profile,
            ratio: -plant.a[1] / plant.a[0],
            hint: 0,
        }
    }

    /// Set `plant`'s external torques for time `t_s`; the operating state there.
    #[inline]
    pub fn apply(&mut self, plant: &mut Plant, t_s: f64) -> Operating {
        let op = self.profile.at(t_s, &mut self.hint);
        let te = op.torque_n_m - plant.m[0] * op.alpha_rad_s2;
        plant.f_ext[0] = te;
        plant.f_ext[1] = -te * self.ratio;
        op
    }

    /// One step of `nm` from `state` under the profile ([`Newmark::step_located`]): the
    /// torques at the end of each part of the step, then the part; the step's output and the
    /// operating state at its end.
    #[inline]
    pub fn step<L: MeshLaw>(
        &mut self,
        nm: &Newmark,
        plant: &mut Plant,
        law: &mut L,
        state: &mut State,
    ) -> Result<(StepOutput, Operating), DynamicsError> {
        let mut op = None;
        let out = nm.step_located(plant, law, state, &mut |pl, t| {
            op = Some(self.apply(pl, t));
        })?;
        Ok((out, op.expect("set before the step's last part")))
    }
}

impl Record {
    /// Append a profile step's operating state (after [`Record::push`]).
    pub fn push_operating(&mut self, op: &Operating) {
        self.speed_rpm
            .push(op.omega_rad_s * 60.0 / std::f64::consts::TAU);
        self.torque_n_m.push(op.torque_n_m);
        self.shaft_angle_rad.push(op.angle_rad);
    }
}

/// Integrate a profile run from `state` (`dynamics::profile`): a fixed step `dt_s`, every step
/// recorded with the profile's speed, torque and shaft angle, the external torques set at each
/// new time level by a [`ProfileDrive`]. `law` must follow the same profile
/// (`GearMesh::follow`).
pub fn run_profile<L: MeshLaw>(
    plant: &Plant,
    law: &mut L,
    profile: &Profile,
    dt_s: f64,
    mut state: State,
    mut progress: impl FnMut(u64, u64),
) -> Result<Record, DynamicsError> {
    let n = (profile.duration_s() / dt_s).round() as usize;
    let mut plant = plant.clone();
    let mut drive = ProfileDrive::new(profile, &plant);
    drive.apply(&mut plant, state.t);
    let nm = Newmark::new(&plant, dt_s);
    nm.initial_acceleration(&plant, law, &mut state)?;
    let mut rec = Record::with_capacity(n);
    rec.speed_rpm.reserve(n);
    rec.torque_n_m.reserve(n);
    rec.shaft_angle_rad.reserve(n);
    for i in 0..n {
        let (out, op) = drive.step(&nm, &mut plant, law, &mut state)?;
        rec.newton_iterations += out.iterations as u64;
        rec.push(&state, &out);
        rec.push_operating(&op);
        if i % 4096 == 0 {
            progress(i as u64, n as u64);
        }
    }
    progress(n as u64, n as u64);
    Ok(rec)
}
