//! The gear-pair dynamics with the traditional (Hertz) contact: the static limit, friction
//! power, separation near zero torque, and the crack's signature in the DTE.

use tribogear::analysis::indicators::Indicators;
use tribogear::config::Config;
use tribogear::dynamics::laws::{
    mesh_damping_n_s_per_m, plant_from_config, HertzLaw, StiffnessTable,
};
use tribogear::dynamics::run::{run, static_start, Record, RunSettings};
use tribogear::dynamics::GearMesh;
use tribogear::geometry::{rpm_to_rad_s, GearPair};
use tribogear::stiffness::mesh::MeshStiffness;

struct Case {
    cfg: Config,
    pair: GearPair,
    table: StiffnessTable,
    hertz: f64,
    k_mean: f64,
}

fn case(severity: f64, mu: f64, torque: f64) -> Case {
    let mut cfg = Config::paper();
    cfg.dynamics.dry_friction_coefficient = mu;
    cfg.operating.pinion_torque_n_m = torque;
    let model = MeshStiffness::from_config(&cfg, severity).unwrap();
    let k_mean = MeshStiffness::from_config(&cfg, 0.0)
        .unwrap()
        .revolution(64)
        .unwrap()
        .stats()
        .mean;
    Case {
        pair: model.pair.clone(),
        table: StiffnessTable::new(&model, 1025).unwrap(),
        hertz: model.hertz_n_per_m,
        k_mean,
        cfg,
    }
}

fn simulate(c: &Case, rpm: f64, steps_per_mesh: usize, transient: f64, revs: f64) -> Record {
    let plant = plant_from_config(&c.cfg, &c.pair, c.k_mean);
    let law = HertzLaw {
        table: c.table.clone(),
        hertz_n_per_m: c.hertz,
        mu: c.cfg.dynamics.dry_friction_coefficient,
    };
    let cm = mesh_damping_n_s_per_m(&c.cfg, &c.pair, c.k_mean);
    let omega = rpm_to_rad_s(rpm);
    let mut mesh = GearMesh::new(
        c.pair.clone(),
        law,
        omega,
        c.cfg.gear.backlash_m,
        cm,
        Some(0),
    );
    let settings = RunSettings {
        omega_pinion_rad_s: omega,
        teeth_pinion: c.pair.pinion.teeth,
        steps_per_mesh,
        transient_revolutions: transient,
        revolutions: revs,
    };
    let start = static_start(&plant, c.k_mean, c.cfg.gear.backlash_m);
    run(&plant, &mut mesh, &settings, start, |_, _| {}).unwrap()
}

#[test]
fn static_limit_dte_equals_static_deflection() {
    // At 20 rpm the mesh period (71 ms) is ~400 natural periods: the response is
    // quasi-static, and with no friction eps_d = b + (T_p / r_bp) / sum_j k_j(s_j) (eqs. 2, 11).
    let c = case(0.7, 0.0, 500.0);
    // (0.05 revolutions of start-up: the lightly damped bearing modes, zeta 0.02, decay in it)
    let rec = simulate(&c, 20.0, 4096, 0.05, 0.1);
    let f = 500.0 / c.pair.pinion.base_m;
    let mut checked = 0;
    for i in (0..rec.t.len()).step_by(97) {
        let s = rec.s[i];
        // skip samples within 20 % of a mesh period of a pair entering or leaving: the step
        // in stiffness excites the mesh and bearing modes (2-6 kHz, bearing damping ratio 0.02),
        // which need several ms to decay
        let near_edge = s.iter().filter(|x| x.is_finite()).any(|&x| {
            let (lo, hi) = c.pair.single_zone_m();
            [c.pair.s_start_m, c.pair.s_end_m, lo, hi]
                .iter()
                .any(|e| (x - e).abs() < 0.2 * c.pair.base_pitch_m)
        });
        if near_edge {
            continue;
        }
        let mut k = 0.0;
        for (j, x) in s.iter().enumerate() {
            if x.is_finite() {
                let cracked = rec.tooth_force[i][j] > 0.0 && is_cracked(&c, rec.t[i], *x);
                k += 1.0 / (1.0 / c.table.k_li_n_per_m(*x, cracked) + 1.0 / c.hertz);
            }
        }
        let expected = c.cfg.gear.backlash_m + f / k;
        let rel = (rec.dte[i] - expected).abs() / (expected - c.cfg.gear.backlash_m);
        assert!(
            rel < 5e-3,
            "t {} s {:?}: dte {} vs static {} ({rel:e})",
            rec.t[i],
            s,
            rec.dte[i],
            expected
        );
        checked += 1;
    }
    assert!(checked > 20);
}

/// Whether the pair at `s_m` at time `t` is the cracked tooth 0 (nominal rotation from 0).
fn is_cracked(c: &Case, t: f64, s_m: f64) -> bool {
    let theta = rpm_to_rad_s(20.0) * t;
    (c.pair.tooth_position_m(0, theta) - s_m).abs() < 1e-9
}

#[test]
fn friction_power_is_never_positive_and_reverses_at_pitch() {
    let c = case(0.0, 0.07, 500.0);
    let rec = simulate(&c, 2400.0, 128, 1.0, 1.0);
    let omega = rpm_to_rad_s(2400.0);
    let mut before = 0;
    let mut after = 0;
    for i in 0..rec.t.len() {
        for j in 0..2 {
            let s = rec.s[i][j];
            if !s.is_finite() || rec.tooth_force[i][j] <= 0.0 {
                continue;
            }
            let kin = c.pair.kinematics(s, omega);
            // friction force on the pinion along +x; the pinion surface slides at -u_s along x
            // relative to the gear (see dynamics::model docs)
            let fx = rec.mu[i][j] * rec.tooth_force[i][j] * kin.u_slide_m_s.signum();
            let power = fx * (-kin.u_slide_m_s);
            assert!(power <= 0.0, "positive friction power {power} at s = {s}");
            if s < c.pair.s_pitch_m {
                before += 1
            } else {
                after += 1
            }
        }
    }
    assert!(before > 0 && after > 0);
}

#[test]
fn crack_raises_indicators_and_separation_appears_at_low_torque() {
    let healthy = Indicators::of(&simulate(&case(0.0, 0.07, 500.0), 2400.0, 128, 2.0, 1.0).dte);
    let cracked = Indicators::of(&simulate(&case(0.7, 0.07, 500.0), 2400.0, 128, 2.0, 1.0).dte);
    // RMS is not asserted: it is dominated by the healthy mesh-harmonic response (near a
    // resonance it hides the crack, configs/paper-resonant.toml); the crack's impulse shows in
    // the kurtosis and the peak-to-peak
    assert!(
        cracked.kurtosis > healthy.kurtosis,
        "{cracked:?} vs {healthy:?}"
    );
    assert!(cracked.peak_to_peak > healthy.peak_to_peak);
    // near-zero torque at a speed near a resonance (2 f_m on the 2.99 kHz theta_p mode of the
    // paper case at 2135 rpm, `tribogear modes`): the teeth lose contact at times
    let light = simulate(&case(0.7, 0.07, 2.0), 2135.0, 128, 2.0, 1.0);
    let apart = light.mesh_force.iter().filter(|f| **f == 0.0).count();
    assert!(apart > 0, "no separation at 2 N m");
}

#[test]
fn back_side_contact_pushes_back() {
    // eq. 2: for eps_d < -b the back flanks touch and the mesh force is negative
    use tribogear::dynamics::{MeshLaw, Newmark, State, NDOF};
    let c = case(0.0, 0.07, 0.0);
    let law = HertzLaw {
        table: c.table.clone(),
        hertz_n_per_m: c.hertz,
        mu: 0.07,
    };
    let omega = rpm_to_rad_s(2400.0);
    let b = c.cfg.gear.backlash_m;
    let mut mesh = GearMesh::new(c.pair.clone(), law, omega, b, 0.0, None);
    mesh.prepare(0.0).unwrap();
    let d = 2e-6;
    let front = mesh.evaluate(b + d, 0.0).unwrap();
    let back = mesh.evaluate(-b - d, 0.0).unwrap();
    assert!(front.mesh_force_n > 0.0);
    assert!(
        (back.mesh_force_n + front.mesh_force_n).abs() < 1e-9 * front.mesh_force_n,
        "antisymmetric"
    );
    assert_eq!(
        mesh.evaluate(0.5 * b, 0.0).unwrap().mesh_force_n,
        0.0,
        "free play"
    );
    // dynamically: no torque, the pinion thrown backwards through the free play at 0.5 m/s
    // along the line of action hits the back flank and rebounds
    let plant = plant_from_config(&c.cfg, &c.pair, c.k_mean);
    let nm = Newmark::new(&plant, 1e-6);
    let mut st = State {
        t: 0.0,
        q: [0.0; NDOF],
        v: [0.0; NDOF],
        a: [0.0; NDOF],
    };
    st.v[0] = -0.5 / c.pair.pinion.base_m;
    let mesh_c = mesh_damping_n_s_per_m(&c.cfg, &c.pair, c.k_mean);
    let law = HertzLaw {
        table: c.table.clone(),
        hertz_n_per_m: c.hertz,
        mu: 0.07,
    };
    let mut mesh = GearMesh::new(c.pair.clone(), law, omega, b, mesh_c, None);
    nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
    let mut min_force: f64 = 0.0;
    let mut rebounded = false;
    for _ in 0..2000 {
        let out = nm.step(&plant, &mut mesh, &mut st).unwrap();
        min_force = min_force.min(out.mesh.mesh_force_n);
        let eps_dot: f64 = (0..NDOF).map(|i| plant.a[i] * st.v[i]).sum();
        if min_force < 0.0 && eps_dot > 0.0 {
            rebounded = true;
        }
    }
    assert!(min_force < -1e3, "back-side impact force {min_force}");
    assert!(rebounded);
}

/// DTE RMS (m) of the paper case run with the Hertz contact (no map needed) at
/// `steps_per_mesh`.
fn paper_hertz_dte_rms(steps_per_mesh: usize) -> f64 {
    let mut cfg = Config::paper();
    cfg.simulation.model = tribogear::config::ContactModel::Hertz;
    cfg.simulation.steps_per_mesh = steps_per_mesh;
    let sim = tribogear::dynamics::case::simulate(&cfg, None, |_, _| {}).unwrap();
    Indicators::of(&sim.record.dte).rms
}

/// The paper case (Hertz contact, which needs no map) at 576 steps per mesh: its tooth
/// entries fall 1.0e-6 of a step before a step's end, where the split step
/// (src/dynamics/newmark.rs, `step_located`) leaves a last part that short. Newmark solved
/// for q, not its increment, multiplied q's round-off by 1e12 in that part's acceleration:
/// the DTE was kicked by 2 um, the pair rattled on its back flanks for revolutions and the
/// DTE RMS came out 10x too large or more (60.5 um here, 0.126 mm from `simulate --model
/// hertz`, against 6.20 um; 896 steps per mesh likewise).
/// Reference: the neighbouring resolutions 512 and 640 steps per mesh, whose events fall
/// nowhere near a step's end; the DTE RMS moves by 0.05 % between them (README "Time
/// step"), so 576 must lie within 0.2 % of both.
#[test]
fn a_resolution_with_events_at_step_ends_converges_like_its_neighbours() {
    let rms = paper_hertz_dte_rms;
    let (lo, mid, hi) = (rms(512), rms(576), rms(640));
    eprintln!("DTE RMS at 512 / 576 / 640 steps per mesh: {lo:e} / {mid:e} / {hi:e}");
    for other in [lo, hi] {
        assert!(
            (mid / other - 1.0).abs() < 2e-3,
            "{lo:e} / {mid:e} / {hi:e}"
        );
    }
}

/// The paper case (Hertz contact) converges at Newmark's second order in the step: the DTE
/// RMS's differences between 128, 256 and 512 steps per mesh shrink 4x per halving.
/// Reference: the trapezoidal rule's order with every clock-located jump (entries, exits,
/// the friction's reversal at the pitch point) split out (src/dynamics/newmark.rs,
/// `step_located`). Before the jumps at a step's very end were split too (the paper case's
/// entries fall on the step grid, up to the summed time's round-off), the differences gave
/// order 0.9: 0.25 % then 0.13 %.
#[test]
fn the_paper_case_converges_at_second_order_in_the_step() {
    let rms = paper_hertz_dte_rms;
    let (a, b, c) = (rms(128), rms(256), rms(512));
    let order = ((a - b) / (b - c)).log2();
    eprintln!("DTE RMS at 128 / 256 / 512 steps per mesh: {a:e} / {b:e} / {c:e}, order {order:.2}");
    assert!((1.7..2.3).contains(&order), "order {order}");
}
