//! Newton's linearised last update (`Newmark::linear_acceptance`, `MeshLaw::advance_linear`)
//! on the TDC map law of the tiny configuration: the mesh's Taylor-remainder estimate is the
//! actual second-order error of the linearised forces (checked against evaluations at the
//! moved point), and a run that accepts linearised updates follows the run that evaluates
//! every iterate to within the Newton tolerance's reach, with about half the evaluations.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::{map_law, CaseSetup};
use tribogear::dynamics::laws::MapLaw;
use tribogear::dynamics::run::static_start;
use tribogear::dynamics::{GearMesh, MeshLaw, Newmark, State};
use tribogear::maps::store::ContactMap;

fn tiny() -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.simulation.model = ContactModel::Tdc;
    cfg.crack.severity = 0.7;
    cfg
}

fn setup(cfg: &Config, map: &ContactMap) -> (CaseSetup, GearMesh<MapLaw>) {
    let cs = CaseSetup::new(cfg).unwrap();
    let law = map_law(cfg, map, cs.table.clone(), true).unwrap();
    let mesh = cs.mesh(cfg, law);
    (cs, mesh)
}

/// DTE per step and the Newton iterations over `steps` steps from the static start.
fn integrate(cfg: &Config, map: &ContactMap, linear: bool, steps: usize) -> (Vec<f64>, usize) {
    let (cs, mut mesh) = setup(cfg, map);
    let mut nm = Newmark::new(&cs.plant, cs.settings.dt_s());
    nm.linear_acceptance = linear;
    let mut st: State = static_start(&cs.plant, cs.k_mean_n_per_m, cfg.gear.backlash_m);
    nm.initial_acceleration(&cs.plant, &mut mesh, &mut st)
        .unwrap();
    let mut dte = Vec::with_capacity(steps);
    let mut iterations = 0;
    for _ in 0..steps {
        let out = nm.step(&cs.plant, &mut mesh, &mut st).unwrap();
        dte.push(out.eps_d);
        iterations += out.iterations;
    }
    (dte, iterations)
}

#[test]
fn linearised_updates_follow_the_fully_evaluated_run() {
    let mut cfg = tiny();
    // the paper's step (the tiny config's 64 steps per mesh make the predictor 8 times
    // worse: fewer first updates are accurate enough)
    cfg.simulation.steps_per_mesh = 128;
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    // four revolutions: start-up, single and double contact, the cracked tooth meshing
    let steps = 4 * 42 * cfg.simulation.steps_per_mesh;
    let (full, it_full) = integrate(&cfg, &map, false, steps);
    let (lin, it_lin) = integrate(&cfg, &map, true, steps);
    let p2p = full.iter().cloned().fold(f64::MIN, f64::max)
        - full.iter().cloned().fold(f64::MAX, f64::min);
    let max_diff = full
        .iter()
        .zip(&lin)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // each step's difference is below the Newton tolerance (1e-13 m); over the run they add
    // up through the dynamics but stay far below anything a DTE signal shows
    eprintln!("max |dDTE| {max_diff:e} m of p2p {p2p:e} m; {it_full} / {it_lin} iterations");
    assert!(
        max_diff < 1e-7 * p2p,
        "max |dDTE| {max_diff:e} m, p2p {p2p:e} m"
    );
    let (per_full, per_lin) = (it_full as f64 / steps as f64, it_lin as f64 / steps as f64);
    assert!(
        per_full >= 1.9 && per_lin < 1.3,
        "evaluations per step: {per_full} evaluating every iterate, {per_lin} linearised"
    );
}

#[test]
fn taylor_remainder_estimate_matches_the_linearisation_error() {
    let cfg = tiny();
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let (cs, mut mesh) = setup(&cfg, &map);
    // run into the steady state, then probe around a step's first iterate in double and in
    // single contact
    let mut nm = Newmark::new(&cs.plant, cs.settings.dt_s());
    nm.linear_acceptance = false;
    let mut st = static_start(&cs.plant, cs.k_mean_n_per_m, cfg.gear.backlash_m);
    nm.initial_acceleration(&cs.plant, &mut mesh, &mut st)
        .unwrap();
    let a = cs.plant.a;
    let dot = |x: &[f64; 6]| x.iter().zip(&a).map(|(p, q)| p * q).sum::<f64>();
    let c1 = 2.0 / cs.settings.dt_s();
    let mut probed = [false; 2];
    for _ in 0..2 * 42 * cfg.simulation.steps_per_mesh {
        nm.step(&cs.plant, &mut mesh, &mut st).unwrap();
        let pairs = mesh.slot_pairs().iter().flatten().count();
        if st.t < 1.0 / 40.0 || probed[pairs - 1] {
            continue;
        }
        probed[pairs - 1] = true;
        let mut m0 = mesh.clone();
        m0.prepare(st.t + cs.settings.dt_s()).unwrap();
        let (eps, eps_dot) = (dot(&st.q), dot(&st.v));
        let ev0 = m0.evaluate(eps, eps_dot).unwrap();
        let mut errs = Vec::new();
        for d in [4e-8, 2e-8, 1e-8] {
            let mut lin = ev0;
            let rem = std::cell::Cell::new([0.0; 3]);
            let mut ml = m0.clone();
            assert!(ml.advance_linear(&mut lin, d, c1 * d, &|r| {
                rem.set(r);
                true
            }));
            let mut me = m0.clone();
            let exact = me.evaluate(eps + d, eps_dot + c1 * d).unwrap();
            let r = rem.get();
            let e_force = (lin.mesh_force_n - exact.mesh_force_n).abs();
            let e_fric: Vec<f64> = (0..2)
                .map(|j| (lin.friction_n[j] - exact.friction_n[j]).abs())
                .collect();
            // the estimate is the leading Taylor term: the actual error within a factor 2
            // of it (the integrator's safety factor is 8)
            assert!(
                e_force <= 2.0 * r[0] && e_force >= 0.5 * r[0],
                "{pairs} pairs, d = {d:e}: mesh force error {e_force:e} N, estimate {:e} N",
                r[0]
            );
            for j in 0..2 {
                assert!(
                    e_fric[j] <= 2.0 * r[j + 1] + 1e-12 * exact.friction_n[j].abs(),
                    "{pairs} pairs, d = {d:e}: friction {j} error {:e} N, estimate {:e} N",
                    e_fric[j],
                    r[j + 1]
                );
            }
            errs.push(e_force);
        }
        // second order: halving the step quarters the error
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!((3.0..5.0).contains(&ratio), "{pairs} pairs: ratio {ratio}");
        }
    }
    assert!(probed == [true, true], "single and double contact probed");
}
