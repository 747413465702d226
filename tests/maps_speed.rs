//! Speed as an axis of the time loop (tracker issue 14): the lookup and the map law
//! interpolate in speed at every step (cubic Hermite in ln speed, `maps::SpeedAxis`); at
//! off-node speeds they must agree with the full EHL solver within the bounds (h0,
//! h_c, mu 0.5 %, k_c 2 %), at node speeds reproduce a one-speed map bit for bit, and refuse
//! speeds outside the map naming the speed and the range.

use tribogear::config::Config;
use tribogear::dynamics::case::CaseSetup;
use tribogear::dynamics::laws::{LawError, LightLoad, MapLaw};
use tribogear::dynamics::PairLaw;
use tribogear::geometry::GearPair;
use tribogear::maps::build::{solve_point, PointSolver};
use tribogear::maps::store::ContactMap;
use tribogear::maps::{MapGrid, MapLookup, SpeedAxis};

#[path = "../benches/common/mod.rs"]
mod bench_common;

/// Speed nodes of the test map: those of configs/envelope.toml, 500 to 6000 rpm in ratios of
/// at most 1.30 with the paper's 2400 rpm a node.
const SPEEDS: [f64; 11] = [
    500.0, 650.0, 845.0, 1095.0, 1425.0, 1850.0, 2400.0, 3020.0, 3795.0, 4770.0, 6000.0,
];

/// The pair at `s_m` as the mesh names it (tooth 0).
fn at(s_m: f64, cracked: bool) -> tribogear::dynamics::PairAt {
    tribogear::dynamics::PairAt {
        tooth: 0,
        s_m,
        cracked,
    }
}

fn tiny(speeds: &[f64]) -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.maps.speeds_rpm = speeds.to_vec();
    cfg.maps.crack_severities = vec![0.0, 0.7];
    cfg
}

fn law(cfg: &Config, map: &ContactMap, rpm: f64) -> MapLaw {
    let mut cfg = cfg.clone();
    cfg.operating.pinion_speed_rpm = rpm;
    cfg.crack.severity = 0.7;
    let case = CaseSetup::new(&cfg).unwrap();
    let pair = GearPair::from_config(&cfg).unwrap();
    MapLaw::new(
        MapLookup::new(map, rpm, true, cfg.maps.clamp).unwrap(),
        case.table.clone(),
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap()
}

/// Relative error with the floor of `maps verify`: against max(|exact|, 2 % of the largest
/// |value| of the quantity), so quantities through zero (mu at the pitch point) do not report
/// the relative error of a tiny absolute one.
fn rel(approx: f64, exact: f64, scale: f64) -> f64 {
    ((approx - exact) / exact.abs().max(0.02 * scale)).abs()
}

/// At the middle (in ln speed) of every speed cell, at every load and position node (so the
/// load and position interpolants are exact and only the speed interpolation errs), the
/// lookup against the full EHL solve at that speed, with the paper's 1025 EHL nodes (the
/// tiny case's 257 leave jumps of 2e-4 in mu along the speed). Bounds: tracker issue 14.
/// Measured with the 11 nodes (ratios <= 1.30): h0 2.7e-4, h_c 1.5e-3, k_c 3.6e-3, mu 2.0e-3;
/// with the former 7 (ratios <= 1.58) h0 1.7e-3, h_c 3.4e-3, k_c 5.1e-3, mu 1.3e-2 at one
/// zero crossing of mu (|mu| 1.2e-4, where a 2 % bound applied; elsewhere below 5e-3).
#[test]
fn off_node_speeds_agree_with_the_full_ehl_solver() {
    let mut cfg = tiny(&SPEEDS);
    cfg.ehl.nodes = 1025;
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let pair = GearPair::from_config(&cfg).unwrap();
    let solver = PointSolver::new(&cfg, &pair);
    let mut ws = solver.workspace();
    let g = &map.grid;
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (s_h0, s_hc, s_mu) = (amax(&map.tdc[0]), amax(&map.tdc[2]), amax(&map.tdc[5]));
    let s_kc = map.tdc[1].iter().fold(0.0f64, |m, c| m.max(1.0 / c));
    let mut lookup = MapLookup::new(&map, SPEEDS[0], true, false).unwrap();
    let mut worst = [0.0f64; 4];
    let mut bad = Vec::new();
    for w in SPEEDS.windows(2) {
        let rpm = (w[0] * w[1]).sqrt();
        lookup.set_speed_rpm(rpm).unwrap();
        for (j, &f) in g.loads_n.iter().enumerate() {
            for (k, &s) in g.positions_m.iter().enumerate() {
                let one = MapGrid {
                    speeds_rpm: vec![rpm],
                    loads_n: vec![f],
                    positions_m: vec![s],
                    cracks: vec![0.0],
                };
                let exact = solve_point(&solver, &mut ws, &one, 0).lubricated.unwrap();
                let m = lookup.sample(f, s).unwrap();
                let e = [
                    rel(m.h0_m, exact.h0_m, s_h0),
                    rel(m.h_c_m, exact.h_c_m, s_hc),
                    rel(m.mu, exact.mu.abs(), s_mu),
                    rel(
                        1.0 / m.compliance_m_per_n,
                        1.0 / exact.compliance_m_per_n,
                        s_kc,
                    ),
                ];
                for (a, b) in worst.iter_mut().zip(e) {
                    *a = a.max(b);
                }
                if !(e[0] <= 5e-3 && e[1] <= 5e-3 && e[2] <= 5e-3 && e[3] <= 2e-2) {
                    bad.push(format!(
                        "{rpm:.1} rpm, F {f:.1} N (node {j}), s {s:e} m (node {k}): relative \
                         errors h0 {:.2e}, h_c {:.2e}, mu {:.2e} ({:e} vs {:e}), k_c {:.2e}",
                        e[0],
                        e[1],
                        e[2],
                        m.mu,
                        exact.mu.abs(),
                        e[3]
                    ));
                }
            }
        }
    }
    eprintln!(
        "worst off-node-speed errors: h0 {:.2e}, h_c {:.2e}, mu {:.2e}, k_c {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The map law between speed nodes against a law over a one-speed map built at that very
/// speed (full EHL): forces at deflections along the path, the film allowance D and the onset
/// gaps (the light-load extension must follow the speed too).
#[test]
fn the_law_between_speed_nodes_matches_a_law_built_at_that_speed() {
    let cfg = tiny(&SPEEDS);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let rpm = (SPEEDS[6] * SPEEDS[7]).sqrt();
    let one_cfg = tiny(&[rpm]);
    let one_map = ContactMap::build_in_memory(&one_cfg, None).unwrap();
    let mut blended = law(&cfg, &map, SPEEDS[0]);
    blended.set_speed_rpm(rpm).unwrap();
    let exact = law(&one_cfg, &one_map, rpm);
    let d = (blended.gap_datum_m(), exact.gap_datum_m());
    assert!(
        (d.0 - d.1).abs() <= 5e-3 * d.1,
        "film allowance D {:e} vs {:e} m",
        d.0,
        d.1
    );
    let pair = GearPair::from_config(&cfg).unwrap();
    for i in 0..=8 {
        let s = pair.s_start_m + (pair.s_end_m - pair.s_start_m) * i as f64 / 8.0;
        for cracked in [false, true] {
            let (ga, gb) = (
                blended.film_onset_gap_m(s, cracked),
                exact.film_onset_gap_m(s, cracked),
            );
            assert!(
                (ga - gb).abs() <= 5e-3 * gb.abs(),
                "onset gap at s = {s:e} m: {ga:e} vs {gb:e} m"
            );
            // deflections from light load to about twice the nominal tooth force
            for x in [1e-6, 5e-6, 2e-5, 4e-5] {
                let (fa, ka) = blended.force(at(s, cracked), d.0 + x - 1e-5).unwrap();
                let (fb, kb) = exact.force(at(s, cracked), d.1 + x - 1e-5).unwrap();
                let scale = exact.force(at(s, cracked), d.1 + 4e-5).unwrap().0;
                assert!(
                    (fa - fb).abs() <= 1e-2 * scale && (ka - kb).abs() <= 2e-2 * kb.max(1.0),
                    "s = {s:e} m, cracked {cracked}, delta - D = {:e} m: F {fa:e} vs {fb:e} N, \
                     k_e {ka:e} vs {kb:e} N/m",
                    x - 1e-5
                );
            }
        }
    }
}

/// At a node speed the multi-speed map answers with that node's tables alone: the numbers of
/// a map holding that one speed, bit for bit, also after the law visited other speeds (the
/// remembered blended cells must not leak into the node path).
#[test]
fn node_speeds_reproduce_a_one_speed_map_bit_for_bit() {
    let cfg = tiny(&SPEEDS);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let node = SPEEDS[6];
    let one_cfg = tiny(&[node]);
    let one_map = ContactMap::build_in_memory(&one_cfg, None).unwrap();
    let mut multi = law(&cfg, &map, SPEEDS[0]);
    let single = law(&one_cfg, &one_map, node);
    let pair = GearPair::from_config(&cfg).unwrap();
    let check = |multi: &MapLaw| {
        assert_eq!(multi.gap_datum_m(), single.gap_datum_m());
        for i in 0..=12 {
            let s = pair.s_start_m + (pair.s_end_m - pair.s_start_m) * i as f64 / 12.0;
            for cracked in [false, true] {
                assert_eq!(
                    multi.onset_m(at(s, cracked)),
                    single.onset_m(at(s, cracked))
                );
                for x in [-1e-6, 2e-6, 1e-5, 3e-5] {
                    let delta = single.gap_datum_m() + x;
                    assert_eq!(
                        multi.force_curvature(at(s, cracked), delta).unwrap(),
                        single.force_curvature(at(s, cracked), delta).unwrap(),
                        "s {s:e}, delta {delta:e}"
                    );
                }
                for f in [50.0, 3000.0, 12000.0] {
                    assert_eq!(
                        multi.surface(at(s, cracked), f).unwrap(),
                        single.surface(at(s, cracked), f).unwrap()
                    );
                    assert_eq!(
                        multi.film_arm(at(s, cracked), f).unwrap(),
                        single.film_arm(at(s, cracked), f).unwrap()
                    );
                    assert_eq!(
                        multi.lookup.sample(f, s).unwrap(),
                        single.lookup.sample(f, s).unwrap()
                    );
                }
            }
        }
    };
    // visit an off-node speed and evaluate there first
    multi.set_speed_rpm(2500.0).unwrap();
    let s_mid = 0.5 * (pair.s_start_m + pair.s_end_m);
    multi
        .force(at(s_mid, false), multi.gap_datum_m() + 1e-5)
        .unwrap();
    multi.set_speed_rpm(node).unwrap();
    check(&multi);
    // and the law moved to the node from a speed just beside it (1e-7 relative, outside the
    // node tolerance) is continuous: within 1e-5 of the node law
    multi.set_speed_rpm(node * (1.0 + 1e-7)).unwrap();
    let delta = single.gap_datum_m() + 2e-5;
    let (fa, _) = multi.force(at(s_mid, true), delta).unwrap();
    let (fb, _) = single.force(at(s_mid, true), delta).unwrap();
    assert!((fa - fb).abs() <= 1e-5 * fb, "{fa:e} vs {fb:e} N");
}

/// The speed weights: sum 1, node values at nodes, and exact for cubics in ln speed (the
/// four-node Lagrange cubic).
#[test]
fn speed_weights_reproduce_cubics_in_ln_speed() {
    let axis = SpeedAxis::new(&SPEEDS);
    let f = |rpm: f64| {
        let x: f64 = rpm.ln();
        0.3 - 1.7 * x + 0.21 * x * x - 0.013 * x * x * x
    };
    for c in 0..SPEEDS.len() - 1 {
        for t in [0.0, 0.1, 0.37, 0.5, 0.81, 1.0] {
            let rpm = (SPEEDS[c].ln() + t * (SPEEDS[c + 1] / SPEEDS[c]).ln()).exp();
            let w = axis.in_cell(rpm, c, t);
            let sum: f64 = w.w[..w.n].iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "{sum}");
            let v = w.blend(|i| f(SPEEDS[i]));
            assert!(
                (v - f(rpm)).abs() < 1e-11,
                "cell {c}, t {t}: {v} vs {}",
                f(rpm)
            );
        }
    }
    let w = axis.weights(SPEEDS[3], 0).unwrap();
    assert_eq!(w.node, Some(3));
}

/// Speeds outside the map are refused naming the speed and the map's range, with clamping
/// on as well (speed never clamps: beyond the map there is no data).
#[test]
fn speeds_outside_the_map_are_refused_naming_speed_and_range() {
    let cfg = tiny(&[1200.0, 2400.0]);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    for clamp in [false, true] {
        let err = MapLookup::new(&map, 900.0, true, clamp)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("900 rpm") && err.contains("[1200, 2400] rpm"),
            "{err}"
        );
    }
    let mut l = law(&cfg, &map, 1500.0);
    let e = l.set_speed_rpm(2600.0).unwrap_err();
    assert_eq!(
        e,
        LawError::SpeedOutOfRange {
            speed_rpm: 2600.0,
            min_rpm: 1200.0,
            max_rpm: 2400.0
        }
    );
    let msg = e.to_string();
    assert!(
        msg.contains("2600 rpm") && msg.contains("[1200, 2400] rpm"),
        "{msg}"
    );
    assert!(l.set_speed_rpm(f64::NAN).is_err());
    // the law stays usable at its last valid speed
    assert_eq!(l.speed_rpm(), 1500.0);
    l.set_speed_rpm(2400.0).unwrap();
}

/// configs/envelope.toml: its speed nodes are the ones tested above, its load axis the
/// default map's, and over the whole speed range the film allowance D (the largest onset film,
/// growing with speed) stays below eq. 2's backlash, so the law is usable at every speed
/// (on the tiny grid: the onset film comes from the light-load extension, not the grid).
#[test]
fn the_envelope_config_covers_its_speeds_with_onset_films_below_the_backlash() {
    let mut cfg =
        Config::from_toml_str(include_str!("../configs/envelope.toml"), "envelope.toml").unwrap();
    assert_eq!(cfg.maps.speeds_rpm, SPEEDS.to_vec());
    let paper = Config::paper();
    assert_eq!(
        (cfg.maps.load_min_n, cfg.maps.load_max_n),
        (paper.maps.load_min_n, paper.maps.load_max_n)
    );
    let tiny = tiny(&SPEEDS);
    cfg.maps.load_points = tiny.maps.load_points;
    cfg.maps.position_points = tiny.maps.position_points;
    cfg.maps.crack_severities = tiny.maps.crack_severities.clone();
    cfg.ehl.nodes = tiny.ehl.nodes;
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let mut l = law(&cfg, &map, SPEEDS[0]);
    let mut datum = Vec::new();
    for &rpm in &SPEEDS {
        l.set_speed_rpm(rpm).unwrap();
        datum.push(l.gap_datum_m());
    }
    eprintln!(
        "film allowance D at {SPEEDS:?} rpm: {datum:?} m, max over the range {:e} m",
        l.max_gap_datum_m()
    );
    assert!(datum.windows(2).all(|w| w[1] > w[0]), "D grows with speed");
    assert!(l.max_gap_datum_m() >= datum[datum.len() - 1]);
    assert!(
        l.max_gap_datum_m() < cfg.gear.backlash_m,
        "D {:e} m reaches the backlash {:e} m",
        l.max_gap_datum_m(),
        cfg.gear.backlash_m
    );
}

/// Step cost with varying speed, for instruction counts under callgrind (repeatable, unlike
/// wall time on a shared machine): `STEP_COST_MODE=node|off|vary STEP_COST_STEPS=N valgrind
/// --tool=callgrind target/release/deps/suite-* --ignored --exact
/// maps_speed::step_cost_probe`; the per-step cost is the count difference between N and 0
/// steps over N. The paper map's data
/// copied to four speed nodes (the cost does not depend on the values), the paper case's step.
#[test]
#[ignore]
fn step_cost_probe() {
    use tribogear::dynamics::laws::{mesh_damping_n_s_per_m, plant_from_config, SurrogateFilm};
    use tribogear::dynamics::run::static_start;
    use tribogear::dynamics::{GearMesh, Newmark};
    let mode = std::env::var("STEP_COST_MODE").unwrap_or_else(|_| "node".into());
    let steps: usize = std::env::var("STEP_COST_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let cfg = Config::paper();
    let map = bench_common::paper_map(&cfg);
    let multi = bench_common::speeds_copied(&map, &[2000.0, 2400.0, 2900.0, 3500.0]);
    let case = CaseSetup::new(&cfg).unwrap();
    let pair = case.pair.clone();
    let rpm0 = if mode == "node" { 2400.0 } else { 2650.0 };
    let law = MapLaw::new(
        MapLookup::new(&multi, rpm0, true, true).unwrap(),
        case.table.clone(),
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap()
    .with_film(SurrogateFilm::from_config(&cfg));
    let omega = tribogear::geometry::rpm_to_rad_s(2400.0);
    let plant = plant_from_config(&cfg, &pair, case.k_mean_n_per_m);
    let mut mesh = GearMesh::new(
        pair.clone(),
        law,
        omega,
        cfg.gear.backlash_m,
        mesh_damping_n_s_per_m(&cfg, &pair, case.k_mean_n_per_m),
        Some(0),
    );
    let nm = Newmark::new(&plant, std::f64::consts::TAU / omega / (42.0 * 128.0));
    let mut st = static_start(&plant, case.k_mean_n_per_m, cfg.gear.backlash_m);
    nm.initial_acceleration(&plant, &mut mesh, &mut st).unwrap();
    let (mut v, mut dir) = (rpm0, 1.0);
    for _ in 0..steps {
        if mode == "vary" {
            v += dir * 5.6e-3;
            if !(2450.0..=2850.0).contains(&v) {
                dir = -dir;
            }
            mesh.law.set_speed_rpm(v).unwrap();
        }
        nm.step(&plant, &mut mesh, &mut st).unwrap();
    }
    eprintln!("{mode}: {steps} steps, theta_p {:e}", st.q[0]);
}

/// A lookup's answers between speed nodes depend on its history only through what it keeps
/// from call to call (the speed cell it tries first in `SpeedAxis::weights`, the remembered
/// position cells): a lookup with a history (speeds alternating between off-node speeds all
/// over the axis and a node, several points asked twice at each speed) must answer every point
/// exactly as a fresh lookup at that speed (the blend of the speed nodes' cubics with that
/// speed's weights), bit for bit. Mutation: with `SpeedAxis::weights` taking the cell after
/// its hint (the previous speed's cell) unchecked, this test fails at the second speed.
#[test]
fn a_lookup_with_a_speed_history_equals_a_fresh_lookup_bit_for_bit() {
    use tribogear::maps::lookup::{DYNAMIC_COMPLIANCE, H0, H_C, MU, SQUEEZE};
    let cfg = tiny(&SPEEDS);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    // off-node speeds in the end cells and inside (the four-node window moves), and a node
    let speeds = [520.0, 900.0, 1400.0, 2400.0, 2650.0, 4500.0, 5900.0];
    let mut hist = MapLookup::new(&map, speeds[0], true, true).unwrap();
    let (f_min, f_max) = hist.load_range_n();
    let (s_min, s_max) = hist.position_range_m();
    // xorshift64: a fixed pseudo-random sequence
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    // a few points, so that the same cells come back at other speeds; loads from below to
    // above the map (the clamped edges) in ln F
    let points: Vec<(f64, f64)> = (0..5)
        .map(|_| {
            let u = (0.8 * f_min).ln() + next() * ((1.2 * f_max).ln() - (0.8 * f_min).ln());
            (u.exp(), s_min + next() * (s_max - s_min))
        })
        .collect();
    let qs = [H0, H_C, MU, SQUEEZE, DYNAMIC_COMPLIANCE];
    let bits = |a: [(f64, f64); 5]| a.map(|(v, d)| (v.to_bits(), d.to_bits()));
    let mut asked = 0;
    for epoch in 0..80 {
        let rpm = speeds[(next() * speeds.len() as f64) as usize % speeds.len()];
        hist.set_speed_rpm(rpm).unwrap();
        for _ in 0..3 {
            let (f, s) = points[(next() * points.len() as f64) as usize % points.len()];
            let fresh = MapLookup::new(&map, rpm, true, true).unwrap();
            let want = bits(fresh.some(f, s, qs));
            for repeat in 0..2 {
                assert_eq!(
                    bits(hist.some(f, s, qs)),
                    want,
                    "epoch {epoch}, {rpm} rpm, F {f:e} N, s {s:e} m, repeat {repeat}"
                );
                asked += 1;
            }
        }
    }
    assert_eq!(asked, 480);
}

/// `MapLaw` remembers, per speed, the blended onset gaps and inverse-law cells it used
/// (src/dynamics/laws.rs, `Blended`) and its lookup the blended cubics: a law that has been at
/// other speeds (off-node all over the axis and a node, revisited, evaluated at the same points
/// at each, so remembered entries of an earlier speed are there to be found) must answer as a
/// fresh law built at that speed, bit for bit: film allowance, onsets, force and curvature,
/// surface, damping. Mutation: with the epoch increment in `MapLaw::set_speed_rpm` left out the
/// onsets of an earlier speed answer and this test fails.
#[test]
fn a_law_with_a_speed_history_equals_a_fresh_law_bit_for_bit() {
    let cfg = tiny(&SPEEDS);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let pair = GearPair::from_config(&cfg).unwrap();
    let speeds = [520.0, 1400.0, 2650.0, 5900.0, 2400.0];
    let mut hist = law(&cfg, &map, speeds[0]);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let answers = |l: &MapLaw| {
        let mut out = vec![l.gap_datum_m()];
        for i in 0..=8 {
            let s = pair.s_start_m + (pair.s_end_m - pair.s_start_m) * i as f64 / 8.0;
            for cracked in [false, true] {
                let (a, b) = l.onset_m(at(s, cracked));
                out.extend([a, b]);
                for x in [-1e-6, 1e-6, 4e-6, 1e-5, 3e-5] {
                    let (f, k, c) = l
                        .force_curvature(at(s, cracked), l.gap_datum_m() + x)
                        .unwrap();
                    out.extend([f, k, c]);
                }
                for f in [50.0, 3000.0, 12000.0] {
                    let sf = l.surface(at(s, cracked), f).unwrap();
                    out.extend([sf.mu, sf.h_c_m, l.damping(at(s, cracked), f).unwrap()]);
                }
            }
        }
        out
    };
    for (n, &rpm) in speeds.iter().cycle().take(2 * speeds.len()).enumerate() {
        hist.set_speed_rpm(rpm).unwrap();
        let fresh = law(&cfg, &map, rpm);
        assert_eq!(
            bits(&answers(&hist)),
            bits(&answers(&fresh)),
            "speed {n}: {rpm} rpm"
        );
    }
}

/// Instruction counts of the revolutions of benches/dynamics.rs, for callgrind:
/// `REV_COST_MODE=constant|run-up|slow-run-up|off-node REV_COST_RUNS=N valgrind
/// --tool=callgrind target/release/deps/suite-* --ignored --exact
/// maps_speed::revolution_cost_probe`;
/// the cost of a revolution is the count difference between N and 0 runs over N. `constant`:
/// the TDC revolution on the one-speed paper map, 5376 steps; the others on the paper map's
/// data copied to four speed nodes: `run-up` 2450 -> 2850 rpm in one revolution (5782 steps),
/// `slow-run-up` the shipped run-up's 1200 rpm/s about 2650 rpm (5404 steps), `off-node` a
/// constant 2650 rpm with the lookup frozen as `simulate` runs it (5376 steps), `held-profile`
/// the same through the profile loop (a constant 2650 rpm profile, 5376 steps): what a
/// profile run would cost if its speed never moved the map's interpolation, the floor of
/// any scheme that holds the speed.
#[test]
#[ignore]
fn revolution_cost_probe() {
    use std::sync::Arc;
    use tribogear::dynamics::laws::{mesh_damping_n_s_per_m, plant_from_config, SurrogateFilm};
    use tribogear::dynamics::profile::Profile;
    use tribogear::dynamics::run::{profile_start, run, run_profile, static_start};
    use tribogear::dynamics::GearMesh;
    use tribogear::geometry::rpm_to_rad_s;
    let mode = std::env::var("REV_COST_MODE").unwrap_or_else(|_| "constant".into());
    let held = mode == "held-profile";
    let run_up = mode == "run-up" || mode == "slow-run-up" || held;
    let runs: usize = std::env::var("REV_COST_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let cfg = Config::paper();
    let map = bench_common::paper_map(&cfg);
    let case = CaseSetup::new(&cfg).unwrap();
    let pair = case.pair.clone();
    let k_mean = case.k_mean_n_per_m;
    let plant = plant_from_config(&cfg, &pair, k_mean);
    let cm = mesh_damping_n_s_per_m(&cfg, &pair, k_mean);
    let (mut v0, mut v1) = (2450.0, 2850.0);
    let mean = 0.5 * (v0 + v1);
    if mode == "slow-run-up" {
        (v0, v1) = (mean - 600.0 * 60.0 / mean, mean + 600.0 * 60.0 / mean);
    }
    if held {
        (v0, v1) = (mean, mean);
    }
    let multi = bench_common::speeds_copied(&map, &[2000.0, 2400.0, 2900.0, 3500.0]);
    let (m, rpm) = match mode.as_str() {
        "constant" => (&map, 2400.0),
        "off-node" => (&multi, mean),
        _ => (&multi, v0),
    };
    let mut law = MapLaw::new(
        MapLookup::new(m, rpm, true, cfg.maps.clamp).unwrap(),
        case.table.clone(),
        None,
        &LightLoad::from_config(&cfg, &pair),
    )
    .unwrap()
    .with_film(SurrogateFilm::from_config(&cfg));
    if mode == "off-node" || held {
        // as `simulate` runs a constant speed
        law.freeze_speed();
    }
    let mut mesh = GearMesh::new(
        pair.clone(),
        law,
        rpm_to_rad_s(rpm),
        cfg.gear.backlash_m,
        cm,
        Some(0),
    );
    let profile = Profile::ramp(
        v0,
        v1,
        cfg.operating.pinion_torque_n_m,
        60.0 / (0.5 * (v0 + v1)),
        "probe run-up",
    )
    .unwrap();
    let dt_run_up = std::f64::consts::TAU / rpm_to_rad_s(v1) / (42.0 * 128.0);
    let mut settings = case.settings;
    (settings.transient_revolutions, settings.revolutions) = (0.0, 1.0);
    settings.omega_pinion_rad_s = rpm_to_rad_s(rpm);
    if run_up {
        mesh.follow(Arc::new(profile.clone()));
    }
    let (mut steps, mut iterations) = (0, 0);
    for _ in 0..runs {
        let rec = if run_up {
            let start = profile_start(&plant, &profile, k_mean, cfg.gear.backlash_m);
            run_profile(&plant, &mut mesh, &profile, dt_run_up, start, |_, _| {}).unwrap()
        } else {
            let start = static_start(&plant, k_mean, cfg.gear.backlash_m);
            run(&plant, &mut mesh, &settings, start, |_, _| {}).unwrap()
        };
        steps += rec.t.len();
        iterations += rec.newton_iterations;
    }
    eprintln!("{mode}: {runs} runs, {steps} steps, {iterations} Newton iterations");
}

/// The cases of a study share their structures and map laws through one
/// `dynamics::case::CaseCache` (src/dynamics/case.rs): each case must still give, bit for bit,
/// what `simulate` gives it alone (a fresh set-up): TDC, DDC and traditional, cracks 0 and 0.7,
/// node and off-node speeds, two torques, a run-up profile, the same case twice; and the laws
/// are built once per (crack, contact), not per case. Mutations: a cached law not moved to
/// the case's speed, or a cache key without the crack severity, make this test fail.
#[test]
fn cases_sharing_a_cache_equal_fresh_simulations_bit_for_bit() {
    use std::sync::Arc;
    use tribogear::config::ContactModel;
    use tribogear::dynamics::case::{simulate, simulate_in, simulate_profile, CaseCache};
    use tribogear::dynamics::profile::Profile;
    let mut cfg = tiny(&[1600.0, 2400.0, 3800.0]);
    (
        cfg.simulation.transient_revolutions,
        cfg.simulation.revolutions,
    ) = (0.25, 0.5);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let cache = CaseCache::new(Some(&map));
    let bits = |r: &tribogear::dynamics::run::Record| {
        let mut v: Vec<u64> = r.t.iter().chain(&r.dte).map(|x| x.to_bits()).collect();
        for (f, (m, h)) in r.tooth_force.iter().zip(r.mu.iter().zip(&r.h_c)) {
            v.extend(f.iter().chain(m).chain(h).map(|x| x.to_bits()));
        }
        v
    };
    let run_up = Arc::new(Profile::ramp(1700.0, 3000.0, 400.0, 0.01, "test run-up").unwrap());
    let mut cases = Vec::new();
    for model in [
        ContactModel::Tdc,
        ContactModel::Ddc,
        ContactModel::Traditional,
    ] {
        for crack in [0.0, 0.7] {
            for (rpm, torque) in [(2400.0, 500.0), (2000.0, 300.0), (3100.0, 500.0)] {
                cases.push((model, crack, rpm, torque, false));
            }
        }
    }
    cases.push((ContactModel::Tdc, 0.7, 2400.0, 500.0, true));
    cases.push((ContactModel::Tdc, 0.7, 2000.0, 300.0, false)); // again
    for &(model, crack, rpm, torque, profile) in &cases {
        let mut c = cfg.clone();
        c.simulation.model = model;
        c.crack.severity = crack;
        c.operating.pinion_speed_rpm = rpm;
        c.operating.pinion_torque_n_m = torque;
        let p = profile.then(|| run_up.clone());
        let shared = simulate_in(&cache, &c, p.clone(), |_, _| {}).unwrap();
        let fresh = match p {
            None => simulate(&c, Some(&map), |_, _| {}).unwrap(),
            Some(p) => simulate_profile(&c, Some(&map), p, |_, _| {}).unwrap(),
        };
        let what = format!("{model:?}, crack {crack}, {rpm} rpm, {torque} N m, profile {profile}");
        assert!(shared.record.t.len() > 100, "{what}");
        assert!(
            bits(&shared.record) == bits(&fresh.record),
            "{what}: record differs"
        );
        assert_eq!(
            shared.k_model_mean_n_per_m.to_bits(),
            fresh.k_model_mean_n_per_m.to_bits(),
            "{what}"
        );
    }
    // laws: TDC (lubricated) and DDC/traditional (dry) at cracks 0 and 0.7
    assert_eq!(cache.laws_built(), 4);
}

/// `MapLaw::freeze_speed` (a constant-speed run between speed nodes builds every law's cells
/// at its speed once, src/dynamics/laws.rs) answers as the blending law, bit for bit: the
/// force, stiffness and curvature over deflections below the onset, through the load range and
/// beyond the largest load, the onsets and the film onset gap, along the whole path of the
/// healthy and the cracked tooth, at off-node speeds in the end and inner cells (and at a node,
/// where nothing is held); after a speed change it blends again, as a fresh law. Mutations:
/// the held cells' compliance taken at the next node, or their deflections without the film
/// allowance, make this test fail.
#[test]
fn a_frozen_law_answers_as_the_blending_one_bit_for_bit() {
    let cfg = tiny(&SPEEDS);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let bits3 = |r: Result<(f64, f64, f64), _>| {
        let (f, k, c) = r.unwrap();
        [f.to_bits(), k.to_bits(), c.to_bits()]
    };
    for rpm in [520.0, 1400.0, 2400.0, 2650.0, 5900.0] {
        let blending = law(&cfg, &map, rpm);
        let mut frozen = blending.clone();
        frozen.freeze_speed();
        let (s_min, s_max) = blending.lookup.position_range_m();
        let (_, f_max) = blending.lookup.load_range_n();
        let (mut asked, mut unloaded, mut beyond) = (0, 0, 0.0f64);
        for cracked in [false, true] {
            for k in 0..=40 {
                let s = s_min + (s_max - s_min) * k as f64 / 40.0;
                let p = at(s, cracked);
                let (o0, o1) = blending.onset_m(p);
                assert_eq!(frozen.onset_m(p), (o0, o1), "{rpm} rpm, s {s:e} m");
                assert_eq!(
                    frozen.film_onset_gap_m(s, cracked).to_bits(),
                    blending.film_onset_gap_m(s, cracked).to_bits()
                );
                // deflections from below the onset to past the largest load's (the tiny
                // map clamps there: the law continues linearly)
                let mut top = o1 + 1e-6;
                while blending.force_curvature(p, top).unwrap().0 < 1.2 * f_max {
                    top += 2.0 * (top - o1);
                }
                for i in 0..=60 {
                    let delta = o0 - 2e-7 + (top - o0 + 2e-7) * i as f64 / 60.0;
                    let got = frozen.force_curvature(p, delta);
                    assert_eq!(
                        bits3(got),
                        bits3(blending.force_curvature(p, delta)),
                        "{rpm} rpm, s {s:e} m, delta {delta:e} m"
                    );
                    let f = got.unwrap().0;
                    (unloaded, beyond) = (unloaded + (f == 0.0) as usize, beyond.max(f / f_max));
                    asked += 1;
                }
            }
        }
        assert_eq!(asked, 2 * 41 * 61);
        // the deflections covered the ramp below the onset and loads past the map's largest
        assert!(
            unloaded >= 2 * 41 && beyond > 1.0,
            "{unloaded} unloaded, F/F_max {beyond}"
        );
        // moved on: blends again, as a fresh law at the new speed
        let moved = (rpm * 1.07f64).min(5990.0);
        frozen.set_speed_rpm(moved).unwrap();
        let fresh = law(&cfg, &map, moved);
        let p = at(0.5 * (s_min + s_max), true);
        let delta = fresh.onset_m(p).1 + 2e-6;
        assert_eq!(
            bits3(frozen.force_curvature(p, delta)),
            bits3(fresh.force_curvature(p, delta))
        );
    }
}

/// `MapLookup::freeze_speed` (a constant-speed run's blend of the speed nodes done once,
/// src/maps/lookup.rs) answers every `some` query as the blending lookup does, bit for bit,
/// over loads below, inside and above the map and the whole path, at off-node speeds in the
/// end and inner cells; after a speed change it blends again (the frozen table is of the old
/// speed) and still answers as a fresh lookup. Mutation: the frozen table read at the wrong
/// position column (o0 for o1) makes this test fail.
#[test]
fn a_frozen_lookup_answers_as_the_blending_one_bit_for_bit() {
    use tribogear::maps::lookup::{DYNAMIC_COMPLIANCE, H0, H_C, MU, SQUEEZE};
    let cfg = tiny(&SPEEDS);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let qs = [H0, H_C, MU, SQUEEZE, DYNAMIC_COMPLIANCE];
    let bits = |a: [(f64, f64); 5]| a.map(|(v, d)| (v.to_bits(), d.to_bits()));
    for rpm in [520.0, 1400.0, 2650.0, 5900.0] {
        let blending = MapLookup::new(&map, rpm, true, true).unwrap();
        let mut frozen = blending.clone();
        frozen.freeze_speed();
        let (f_min, f_max) = blending.load_range_n();
        let (s_min, s_max) = blending.position_range_m();
        let mut asked = 0;
        for i in 0..=40 {
            let f = (0.8 * f_min) * ((1.25 * f_max) / (0.8 * f_min)).powf(i as f64 / 40.0);
            for k in 0..=30 {
                let s = s_min + (s_max - s_min) * k as f64 / 30.0;
                assert_eq!(
                    bits(frozen.some(f, s, qs)),
                    bits(blending.some(f, s, qs)),
                    "{rpm} rpm, F {f:e} N, s {s:e} m"
                );
                asked += 1;
            }
        }
        assert_eq!(asked, 41 * 31);
        // moved on: blends again, as a fresh lookup at the new speed
        let moved = (rpm * 1.07).min(5990.0);
        frozen.set_speed_rpm(moved).unwrap();
        let fresh = MapLookup::new(&map, moved, true, true).unwrap();
        let (f, s) = (0.5 * (f_min + f_max), 0.5 * (s_min + s_max));
        assert_eq!(bits(frozen.some(f, s, qs)), bits(fresh.some(f, s, qs)));
    }
}
