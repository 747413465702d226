//! Steps across a change of the pairs in contact (src/dynamics/newmark.rs,
//! `Newmark::step_located`; src/dynamics/mesh.rs, `contact_change_s`). When a tooth pair
//! enters or leaves the path of contact the mesh stiffness jumps at a time of the clock,
//! and when a pair crosses the pitch point its friction force reverses; a Newmark step
//! across such a jump is first order in the step, a step split there keeps Newmark's
//! second order, wherever in the step the jump falls (its very end included).
//!
//! References: (1) a mass on a spring whose stiffness jumps from k1 to k2 at t_s under a
//! constant force, in closed form (the free response about the static deflection before the
//! jump, continued with the state at t_s after it); (2) the pair geometry itself
//! (`GearPair::pairs_in_contact`, `GearPair::kinematics`): the mesh's change times must be
//! where their answers change. Mutations: `locate_contact_changes` off (the old stepping)
//! fails (1); the exit fraction, the entry taken one pitch late or the pitch crossing left
//! out in `contact_change_s` fails (2); the acceleration not recomputed after the jump fails
//! (1); a jump within 1e-6 of a step from its end taken into that step (the old rule) fails
//! (1) at eta 1e-10 (5.7x the error).

use tribogear::config::Config;
use tribogear::dynamics::mesh::{GearMesh, PairAt, PairLaw, Surface};
use tribogear::dynamics::samples::SdofStep;
use tribogear::dynamics::{ContactError, MeshEvaluation, MeshLaw, Newmark, State, NDOF};
use tribogear::geometry::GearPair;

/// A spring k1 that becomes k2 at `t_switch_s`, along z_p (the others pinned), unstretched
/// at z_p = `offset_m`.
struct Switched {
    k1: f64,
    k2: f64,
    t_switch_s: f64,
    k: f64,
    offset_m: f64,
}

impl MeshLaw for Switched {
    fn prepare(&mut self, t_s: f64) -> Result<(), ContactError> {
        self.k = if t_s < self.t_switch_s {
            self.k1
        } else {
            self.k2
        };
        Ok(())
    }
    fn arms(&self) -> [(f64, f64); 2] {
        [(0.0, 0.0); 2]
    }
    fn evaluate(&mut self, eps: f64, _eps_dot: f64) -> Result<MeshEvaluation, ContactError> {
        let mut ev = MeshEvaluation::NONE;
        ev.mesh_force_n = self.k * (eps - self.offset_m);
        ev.d_force_d_eps = self.k;
        Ok(ev)
    }
    fn contact_change_s(&self, t0_s: f64, t1_s: f64) -> Option<f64> {
        (t0_s < self.t_switch_s && self.t_switch_s < t1_s).then_some(self.t_switch_s)
    }
}

/// The paper pinion's mass on one pair's stiffness under the nominal tooth force (the step
/// response of `dynamics::samples`), and the two pairs' stiffness after the jump.
const BEFORE: SdofStep = SdofStep {
    m: 1.7,
    k: 3.6e8,
    f0: 1.0e4,
};
const K2: f64 = 6.3e8;

/// Exact z(t): the step response on k1 up to t_s, then about f0/k2 with the state at t_s.
fn exact(t: f64, t_s: f64) -> f64 {
    let SdofStep { m, k, f0 } = BEFORE;
    if t <= t_s {
        return BEFORE.exact(t);
    }
    let (w1, w2) = (BEFORE.omega(), (K2 / m).sqrt());
    let (z, v) = (BEFORE.exact(t_s), f0 / k * w1 * (w1 * t_s).sin());
    let x = t - t_s;
    f0 / K2 + (z - f0 / K2) * (w2 * x).cos() + v / w2 * (w2 * x).sin()
}

/// The switched spring, unstretched at z_p = `offset_m`, over 3 T1 (T1 the period on k1) in
/// steps of T1 / `per_period`, with the jump a fraction `phase` of a step into the step
/// nearest 1.37 T1. Returns the largest departure of the carried acceleration from the
/// equation of motion m a = f0 - k (z - offset) over the steps (relative to f0 / m), and
/// |z - exact| at the end relative to the static deflection f0 / k2.
fn switched_run(per_period: usize, phase: f64, offset_m: f64, locate: bool) -> (f64, f64) {
    let mut plant = BEFORE.plant();
    let dt = BEFORE.period() / per_period as f64;
    let t_s = ((1.37 * per_period as f64).floor() + phase) * dt;
    let mut nm = Newmark::new(&plant, dt);
    nm.locate_contact_changes = locate;
    let mut law = Switched {
        k1: BEFORE.k,
        k2: K2,
        t_switch_s: t_s,
        k: BEFORE.k,
        offset_m,
    };
    let mut st = State {
        t: 0.0,
        q: [0.0, 0.0, offset_m, 0.0, 0.0, 0.0],
        v: [0.0; NDOF],
        a: [0.0; NDOF],
    };
    nm.initial_acceleration(&plant, &mut law, &mut st).unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..3 * per_period {
        nm.step_located(&mut plant, &mut law, &mut st, &mut |_, _| {})
            .unwrap();
        let f = BEFORE.f0 - law.k * (st.q[2] - offset_m);
        worst = worst.max((st.a[2] - f / BEFORE.m).abs() / (BEFORE.f0 / BEFORE.m));
    }
    let err = (st.q[2] - offset_m - exact(st.t, t_s)).abs() / (BEFORE.f0 / K2);
    (worst, err)
}

/// |z - exact| at the end of [`switched_run`] with the jump a quarter of a step into its step
/// (the same place in the step at every resolution, so that the old stepping's error,
/// (jump) x (offset from the step's middle), is the same multiple of the step).
fn error(per_period: usize, locate: bool) -> f64 {
    switched_run(per_period, 0.25, 0.0, locate).1
}

#[test]
fn a_step_split_at_a_stiffness_jump_is_second_order() {
    let order = |e: &[f64]| (e[0] / e[1]).log2();
    let located: Vec<f64> = [64, 128, 256].iter().map(|&n| error(n, true)).collect();
    let plain: Vec<f64> = [64, 128, 256].iter().map(|&n| error(n, false)).collect();
    eprintln!("split {located:?}, plain {plain:?}");
    for w in located.windows(2) {
        assert!((1.8..2.3).contains(&order(w)), "split: {located:?}");
    }
    // the old stepping: first order, and the larger error from 128 steps per period on
    assert!((0.7..1.3).contains(&order(&plain[1..])), "plain: {plain:?}");
    assert!(plain[1] > 2.0 * located[1] && plain[2] > 4.0 * located[2]);
}

/// A jump just before a step's end leaves a short last part. Newmark solved for q recovered
/// that part's acceleration as 4 (q - q_hat) / h^2 and multiplied the round-off of q by
/// 1 / h^2: the paper case at 576 steps per mesh, a jump 1.0e-6 of a step before its end,
/// was kicked by 2 um and rattled on the back flanks for four revolutions (README "Time
/// step"). Here the spring is unstretched at z_p = 1 m, as the gear rotations drift far from
/// zero with their rigid-body mode, so that q's round-off (1e-16 m) is not negligible
/// against 1 / h^2. Reference: after every step the acceleration the integrator carries
/// satisfies the equation of motion m a = f0 - k (z - 1 m) (to 1e-8 of f0 / m), and the
/// response matches the closed form as well as a jump in the middle of a step does.
/// Mutation: the step solved for q instead of its increment (the old `Newmark::step`)
/// fails both (3e3 and 80x the error at eta = 2e-6).
#[test]
fn a_jump_just_before_a_step_end_gives_no_kick() {
    // the jump a fraction eta of a step before the end of its step
    let run = |eta: f64| switched_run(128, 1.0 - eta, 1.0, true);
    let (_, mid) = run(0.5);
    // 5e-7 and 1e-10: within 1e-6 of a step from its end, where the step must still be
    // taken on the old spring up to the jump (a plain step across it errs 4x more here)
    for eta in [1e-10, 5e-7, 2e-6, 1e-5, 1e-4, 1e-3, 5e-3, 2e-2] {
        let (eom, err) = run(eta);
        eprintln!(
            "eta {eta:e}: equation of motion {eom:.1e}, response error {err:.2e} (mid {mid:.2e})"
        );
        assert!(
            eom < 1e-8,
            "eta {eta:e}: acceleration off its equation by {eom:e}"
        );
        assert!(
            err < 2.0 * mid,
            "eta {eta:e}: error {err:e} against {mid:e}"
        );
    }
}

/// A pair law that carries no load: only the mesh's clock is exercised.
struct Idle;

impl PairLaw for Idle {
    fn force(&self, _pair: PairAt, _delta_m: f64) -> Result<(f64, f64), ContactError> {
        Ok((0.0, 0.0))
    }
    fn surface(&self, _pair: PairAt, _force_n: f64) -> Result<Surface, ContactError> {
        Ok(Surface::dry(0.0))
    }
}

#[test]
fn contact_changes_are_where_the_pairs_in_contact_change_or_cross_the_pitch_point() {
    let cfg = Config::paper();
    let pair = GearPair::from_config(&cfg).unwrap();
    let omega = 2400.0 * std::f64::consts::TAU / 60.0;
    let mut mesh = GearMesh::new(pair.clone(), Idle, omega, 0.0, 0.0, None);
    // three mesh periods, 1/128 of one per interval, the entries (at whole periods from
    // theta0 = 0) moved off the intervals' ends: every entry, exit and pitch-point crossing
    // is found once, at the time where the pairs in contact or the side of the pitch point
    // a pair is on change (to 1e-9 of the interval), and no other
    let t_mesh = std::f64::consts::TAU / omega / cfg.gear.teeth_pinion as f64;
    let dt = t_mesh / 128.0;
    mesh.theta0_rad = 0.3 * omega * dt;
    // each pair in contact: its tooth and whether it is past the pitch point (the friction
    // force's sign, src/dynamics/mesh.rs `slide_sign`, from the sliding speed)
    let state = |t: f64| {
        pair.pairs_in_contact(mesh.theta0_rad + omega * t).map(|p| {
            p.map(|p| {
                let kin = pair.kinematics(p.s_m, omega);
                (p.pinion_tooth, kin.u_slide_m_s > 0.0)
            })
        })
    };
    let (mut changes, mut pitch) = (0, 0);
    for i in 0..3 * 128 {
        let (t0, t1) = (i as f64 * dt, (i + 1) as f64 * dt);
        match mesh.contact_change_s(t0, t1) {
            Some(t_e) => {
                changes += 1;
                assert!(t0 < t_e && t_e < t1);
                let (before, after) = (state(t_e - 1e-9 * dt), state(t_e + 1e-9 * dt));
                assert_eq!(before, state(t0), "interval {i}");
                assert_ne!(after, before, "interval {i}");
                // nothing changes between the change and the interval's end
                assert_eq!(after, state(t1), "interval {i}");
                let teeth = |x: &[Option<(u32, bool)>; 2]| x.map(|p| p.map(|p| p.0));
                if teeth(&before) == teeth(&after) {
                    pitch += 1;
                }
            }
            None => assert_eq!(state(t1), state(t0), "interval {i}"),
        }
    }
    // an entry, an exit and a pitch-point crossing per mesh period
    assert_eq!((changes, pitch), (9, 3));
}
