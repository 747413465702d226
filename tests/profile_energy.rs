//! Runs under an operating profile (src/dynamics/profile.rs, src/dynamics/run.rs `ProfileDrive`)
//! against two independent references:
//!
//! 1. Energy bookkeeping over a run-up, in the absolute (inertial) frame. The pinion turns by
//!    phi_p = theta_nom + theta_p, the gear by phi_g = theta_nom r_bp / r_bg + theta_g; with the
//!    drive torque T_p(t) of the profile and the brake torque T_g(t) that holds the prescribed
//!    rotation, eqs. 1a-1f in absolute coordinates give the work-energy balance
//!    `d/dt (KE + V) = T_p phi_p' - T_g phi_g' - v^T C v + f_mesh . v_abs`,
//!    KE = 1/2 J_p phi_p'^2 + 1/2 J_g phi_g'^2 + 1/2 sum M v^2, V = 1/2 sum k_b q^2 (bearings),
//!    f_mesh the mesh's generalized force the integrator applied (normal force, friction, mesh
//!    damping). Integrated by the trapezoidal rule from the states and forces of each step, the
//!    balance holds to the integrator's error: the residual must be small against the input
//!    work and shrink when the step is halved. Dropping the inertial term -J_p alpha of the
//!    prescribed rotation (or the brake's -J_g alpha r_bp/r_bg) leaves a residual of the
//!    rigid rotation's kinetic energy change, percent of the input, that does not converge.
//! 2. A slow torque ramp at low speed (mesh frequency 210 Hz, far below the mesh modes at
//!    ~3-7 kHz, `tribogear modes`) is quasi-static: at every step each pair carries the force of
//!    the static load sharing (eq. 12, bisection in `static_sharing`) at the instantaneous
//!    torque T(t) / r_bp and pinion angle.

use std::sync::Arc;
use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::{profile_settings, simulate_profile, static_sharing, CaseSetup};
use tribogear::dynamics::laws::HertzLaw;
use tribogear::dynamics::profile::{Operating, Profile, ProfilePoint};
use tribogear::dynamics::run::{profile_start, ProfileDrive};
use tribogear::dynamics::{Newmark, NDOF};

fn tiny() -> Config {
    let mut c = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    c.simulation.model = ContactModel::Hertz;
    c
}

/// The Hertz model's pair law of case `cs` with Coulomb friction `mu`.
fn hertz_law(cs: &CaseSetup, mu: f64) -> HertzLaw {
    HertzLaw {
        table: cs.table.clone(),
        hertz_n_per_m: cs.structure.hertz_n_per_m,
        mu,
    }
}

fn point(t_s: f64, speed_rpm: f64, torque_n_m: f64) -> ProfilePoint {
    ProfilePoint {
        t_s,
        speed_rpm,
        torque_n_m,
    }
}

/// Terms of the absolute-frame energy balance over a profile run with `steps_per_mesh` at the
/// profile's top mesh frequency (J): (input work, output work, damping loss, mesh work,
/// change of KE + V). `locate`: the integrator splits its steps where the pairs in contact
/// change (`Newmark::step_located`, what runs do); the powers here are integrated by the
/// trapezoidal rule over whole steps, which is the integrator's own quadrature only when it
/// does not split them.
fn energy_terms(cfg: &Config, profile: &Profile, steps_per_mesh: usize, locate: bool) -> [f64; 5] {
    let mut cfg = cfg.clone();
    cfg.simulation.steps_per_mesh = steps_per_mesh;
    let cs = CaseSetup::new(&cfg).unwrap();
    let dt = profile_settings(&cfg, profile).dt_s();
    let mut mesh = cs.mesh(&cfg, hertz_law(&cs, cfg.dynamics.dry_friction_coefficient));
    mesh.follow(Arc::new(profile.clone()));
    let mut plant = cs.plant.clone();
    let mut drive = ProfileDrive::new(profile, &plant);
    let mut state = profile_start(&plant, profile, cs.k_mean_n_per_m, cfg.gear.backlash_m);
    let mut op = drive.apply(&mut plant, state.t);
    let mut nm = Newmark::new(&plant, dt);
    nm.locate_contact_changes = locate;
    let ev = nm
        .initial_acceleration(&plant, &mut mesh, &mut state)
        .unwrap();
    let mut g = plant.generalized_force(&ev, &plant.friction_directions(&mesh));
    // the plant's constant parts (the drive changes only its external torques)
    let (m, c, k) = (plant.m, plant.c, plant.k);
    let (jp, jg) = (m[0], m[1]);
    // gear speed over pinion speed of the rigid rotation: r_bp / r_bg
    let ratio = -plant.a[0] / plant.a[1];
    // the absolute torques: the drive's T_p is the profile's; the brake's is what the gear's
    // equation applies, T_g = -f_ext1 - J_g alpha_g (f_ext1 carries the inertial term of the
    // gear's prescribed rotation, alpha_g = alpha r_bp / r_bg)
    let torques = |f_ext: &[f64; NDOF], alpha: f64, tp: f64| (tp, -f_ext[1] - jg * alpha * ratio);
    let energy = |v: &[f64; NDOF], q: &[f64; NDOF], omega: f64| {
        let (wp, wg) = (omega + v[0], omega * ratio + v[1]);
        let mut e = 0.5 * jp * wp * wp + 0.5 * jg * wg * wg;
        for i in 2..NDOF {
            e += 0.5 * m[i] * v[i] * v[i] + 0.5 * k[i] * q[i] * q[i];
        }
        e
    };
    // powers at one time level: input, output, damping, mesh
    let powers = |f_ext: &[f64; NDOF], g: &[f64; NDOF], v: &[f64; NDOF], op: &Operating| {
        let (omega, alpha) = (op.omega_rad_s, op.alpha_rad_s2);
        let (tp, tg) = torques(f_ext, alpha, op.torque_n_m);
        let (wp, wg) = (omega + v[0], omega * ratio + v[1]);
        let mut v_abs = *v;
        v_abs[0] += omega;
        v_abs[1] += omega * ratio;
        // the torsional dampers (c_tp, c_tg) act on the vibration about the prescribed
        // rotation: they couple each wheel to its drive, so their torque on the rigid
        // rotation is the drive's (input) and the brake's (output); their work on the
        // vibration, with that of the bearing dampers, is the damping loss v^T C v
        let damping: f64 = (0..NDOF).map(|i| c[i] * v[i] * v[i]).sum();
        let mesh: f64 = (0..NDOF).map(|i| g[i] * v_abs[i]).sum();
        [
            tp * wp - c[0] * v[0] * omega,
            tg * wg + c[1] * v[1] * omega * ratio,
            damping,
            mesh,
        ]
    };
    let e0 = energy(&state.v, &state.q, op.omega_rad_s);
    let mut p_prev = powers(&plant.f_ext, &g, &state.v, &op);
    let mut work = [0.0; 4];
    let n = (profile.duration_s() / dt).round() as usize;
    for _ in 0..n {
        let (out, op_new) = drive.step(&nm, &mut plant, &mut mesh, &mut state).unwrap();
        g = out.generalized_force;
        op = op_new;
        let p = powers(&plant.f_ext, &g, &state.v, &op);
        for (w, (a, b)) in work.iter_mut().zip(p_prev.iter().zip(&p)) {
            *w += 0.5 * dt * (a + b);
        }
        p_prev = p;
    }
    let de = energy(&state.v, &state.q, op.omega_rad_s) - e0;
    [work[0], work[1], work[2], work[3], de]
}

#[test]
fn run_up_energy_balances_to_the_integrators_error() {
    let cfg = tiny();
    // 600 -> 3000 rpm in 40 ms under a falling torque, then 10 ms at 3000 rpm
    let p = Profile::new(
        vec![
            point(0.0, 600.0, 500.0),
            point(0.04, 3000.0, 400.0),
            point(0.05, 3000.0, 450.0),
        ],
        "run-up",
    )
    .unwrap();
    let mut residuals = Vec::new();
    for (spm, locate) in [(32, false), (64, false), (32, true), (64, true)] {
        let [w_in, w_out, w_c, w_mesh, de] = energy_terms(&cfg, &p, spm, locate);
        let residual = w_in - w_out - w_c + w_mesh - de;
        eprintln!(
            "{spm} steps/mesh (split at contact changes: {locate}): input {w_in:.4} J, output {w_out:.4} J, damping {w_c:.3e} J, \
             mesh {w_mesh:.4e} J, change of KE + V {de:.4} J; residual {residual:.3e} J ({:.2e} of the input)",
            residual / w_in
        );
        // the change is the rigid rotation's kinetic energy 1/2 (J_p + J_g (r_bp/r_bg)^2) w^2
        // from 600 to 3000 rpm, the vibration's a small part
        let (jp, jg) = (
            cfg.dynamics.inertia_pinion_kg_m2,
            cfg.dynamics.inertia_gear_kg_m2,
        );
        let i = cfg.gear.teeth_pinion as f64 / cfg.gear.teeth_gear as f64;
        let w = |rpm: f64| rpm * std::f64::consts::TAU / 60.0;
        let rigid = 0.5 * (jp + jg * i * i) * (w(3000.0).powi(2) - w(600.0).powi(2));
        assert!((de / rigid - 1.0).abs() < 0.02, "{de} J vs rigid {rigid} J");
        assert!(
            w_c > 0.0 && w_mesh < 0.0,
            "damping and the mesh (friction) dissipate"
        );
        residuals.push(residual.abs() / w_in);
    }
    // measured 4.4e-5 and 2.2e-5 with whole steps: first order, because Coulomb friction
    // changes sign at the pitch point (a jump in the mesh power, which the trapezoidal rule
    // integrates to O(dt)); with the steps split where pairs enter and leave 2.2e-5 and
    // 1.9e-5 (the whole-step quadrature above no longer follows the integrator's parts, so
    // only the bound is asserted there); dropping the inertial term J_p alpha would leave
    // 1/2 J_p (w1^2 - w0^2) = 127 J (2.7 %)
    assert!(residuals.iter().all(|&r| r < 1e-4), "{residuals:?}");
    assert!(
        residuals[0] / residuals[1] > 1.5,
        "halving the step must shrink the residual ({residuals:?})"
    );
}

#[test]
fn slow_torque_ramp_tracks_the_static_load_sharing() {
    let mut cfg = tiny();
    cfg.crack.severity = 0.0;
    // no friction: its moments shift the torque balance from T / r_bp
    cfg.dynamics.dry_friction_coefficient = 0.0;
    // 60 rpm: mesh period 23.8 ms; 1024 steps per mesh period resolve the mesh modes
    cfg.operating.pinion_speed_rpm = 60.0;
    cfg.simulation.steps_per_mesh = 1024;
    let p = Profile::new(
        vec![
            point(0.0, 60.0, 300.0),
            point(0.05, 60.0, 300.0),
            point(1.05, 60.0, 700.0),
        ],
        "slow torque ramp",
    )
    .unwrap();
    let sim = simulate_profile(&cfg, None, Arc::new(p.clone()), |_, _| {}).unwrap();
    let r = &sim.record;
    let cs = CaseSetup::new(&cfg).unwrap();
    let law = hertz_law(&cs, 0.0);
    let r_bp = cs.pair.pinion.base_m;
    // A pair entering or leaving changes the mesh stiffness by a step, at any speed, and the
    // modes ring after it, longest those of the bearings (damping ratio 0.02): the comparison
    // leaves out 10 ms after each change of the pairs in contact (5 ms: 1.2 % gap, 10 ms:
    // 0.18 %, measured).
    let ringing_s = 10e-3;
    let mut last_change_s = f64::NEG_INFINITY;
    let (mut worst, mut checked): (f64, usize) = (0.0, 0);
    for i in 0..r.t.len() {
        let pairs = |k: usize| r.s[k].map(|s| s.is_nan());
        if i > 0 && pairs(i) != pairs(i - 1) {
            last_change_s = r.t[i];
        }
        // and the start-up transient (from an approximate static start)
        if r.t[i] < 0.05 || r.t[i] - last_change_s < ringing_s {
            continue;
        }
        let force = r.torque_n_m[i] / r_bp;
        let shares = static_sharing(&cs.pair, &law, None, r.shaft_angle_rad[i], force).unwrap();
        for (f, share) in r.tooth_force[i].iter().zip(&shares) {
            worst = worst.max((f - share.0).abs() / force);
        }
        checked += 1;
    }
    eprintln!(
        "{checked} of {} steps of a 300 -> 700 N m ramp at 60 rpm: worst pair-force gap {worst:.2e} of T/r_bp",
        r.t.len()
    );
    assert!(checked > r.t.len() / 4);
    assert!(worst < 5e-3, "{worst:e}");
}
