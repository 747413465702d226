//! The structural stiffness k_li(s) of eq. 10 between the map's position nodes
//! (src/dynamics/laws.rs, `MapLaw::force_curvature`): a pair obeys g(F) = F / k_li(s) +
//! h0(F, s) with k_li of the stiffness table at its own position, not the two neighbouring
//! nodes' values carried linearly between them.
//!
//! Why: the map's position cells are up to 0.49 mm wide at the path's ends (121 points),
//! where k_li is curved; the linear carry-over moved the 1500 rpm `check --film
//! steady-damped` DTE RMS gap by 0.07 % and made it depend on the map's position spacing
//! (3 mesh cycles: 0.130 % with 121 positions, 0.053 % with 241; now 0.056 % and 0.053 %;
//! README, eqs. 2 and 12).

use tribogear::config::Config;
use tribogear::dynamics::case::CaseSetup;
use tribogear::dynamics::laws::{LightLoad, MapLaw, StiffnessTable};
use tribogear::dynamics::{PairAt, PairLaw};
use tribogear::maps::store::ContactMap;
use tribogear::maps::MapLookup;

fn at(s_m: f64, cracked: bool) -> PairAt {
    PairAt {
        tooth: 0,
        s_m,
        cracked,
    }
}

/// The deflection at which `law` carries `f` at `pair` (m): Newton on the law's own slope,
/// from above the onset.
fn deflection(law: &MapLaw, pair: PairAt, f: f64) -> f64 {
    let (_, hi) = law.onset_m(pair);
    let mut d = hi + 1e-9;
    for _ in 0..100 {
        let (g, k) = law.force(pair, d).unwrap();
        let step = (f - g) / k;
        d += step;
        if step.abs() < 1e-16 {
            return d;
        }
    }
    panic!("no convergence at s = {} m, F = {f} N", pair.s_m);
}

/// Two laws over the same map: the case's stiffness table, and the same table with a bump
/// of `amp` (relative) in k_li inside every map position cell (sin^2 in the cell coordinate),
/// none at the nodes, so both laws have the same node tables. Series springs
/// (an independent closed form): at one force the deflections differ by exactly
/// F (1/k_li,2(s) - 1/k_li,1(s)), at every position.
/// The map: the tiny configuration's physics and loads with the envelope map's 121-point
/// position axis (cells up to 0.49 mm at the path's ends).
fn laws(amp: f64) -> (MapLaw, MapLaw, Vec<f64>) {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.maps.crack_severities = vec![0.0, 0.7];
    cfg.crack.severity = 0.7;
    cfg.maps.position_points = 121;
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let case = CaseSetup::new(&cfg).unwrap();
    let light = LightLoad::from_config(&cfg, &case.pair);
    let lookup = || MapLookup::new(&map, 2400.0, true, cfg.maps.clamp).unwrap();
    let nodes = lookup().positions_m().to_vec();
    let samples: Vec<f64> = case.table.positions_m().collect();
    let ds = samples[1] - samples[0];
    let bumped = |cracked: bool| -> Vec<f64> {
        samples
            .iter()
            .map(|&s| {
                let k = nodes.partition_point(|&x| x <= s).clamp(1, nodes.len() - 1) - 1;
                let t = ((s - nodes[k]) / (nodes[k + 1] - nodes[k])).clamp(0.0, 1.0);
                // the table interpolates linearly between its samples: the two around a
                // node keep their values, so the table is unchanged at every node
                // (a node outside the path reads the table's end sample)
                let near = nodes.iter().any(|&x| (x - s).abs() < ds * (1.0 + 1e-9))
                    || s <= samples[0]
                    || s >= samples[samples.len() - 1];
                let b = if near {
                    0.0
                } else {
                    (std::f64::consts::PI * t).sin().powi(2)
                };
                case.table.k_li_n_per_m(s, cracked) * (1.0 + amp * b)
            })
            .collect()
    };
    let table2: StiffnessTable = case.table.with_values(bumped(false), bumped(true));
    let one = MapLaw::new(lookup(), case.table.clone(), None, &light).unwrap();
    let two = MapLaw::new(lookup(), table2, None, &light).unwrap();
    (one, two, nodes)
}

/// At the middle of every position cell inside the path, both teeth, loads from 2 % to 250 %
/// of the nominal tooth force (10.1 kN), with a 0.2 % bump (about the curvature error of k_li
/// over the envelope map's widest cells): the deflection difference is the series-spring one
/// within 1 % of itself (47 cells, those wider than ten table samples). Measured (this
/// change): worst 4.2e-3 of it (cracked tooth, 200 N, last cell before the tip, where the
/// law's own correction is largest; elsewhere <= 1.2e-3). With the nodes' k_li carried linearly
/// between them (the law before this change) the two laws are the same: error 100 %.
#[test]
fn a_pair_sees_the_tables_k_li_at_its_own_position() {
    let (one, two, nodes) = laws(0.002);
    let samples: Vec<f64> = one.table.positions_m().collect();
    let (a, e) = (samples[0], samples[samples.len() - 1]);
    let ds = samples[1] - samples[0];
    let mut worst = 0.0f64;
    let mut cells = 0;
    for k in 0..nodes.len() - 1 {
        let s = 0.5 * (nodes[k] + nodes[k + 1]);
        // cells of a few table samples (beside the pitch point) carry no bump
        if s <= a || s >= e || nodes[k + 1] - nodes[k] < 10.0 * ds {
            continue;
        }
        cells += 1;
        for cracked in [false, true] {
            for f in [200.0, 1000.0, 5000.0, 10000.0, 25000.0] {
                let p = at(s, cracked);
                let got = deflection(&two, p, f) - deflection(&one, p, f);
                let want = f
                    * (1.0 / two.table.k_li_n_per_m(s, cracked)
                        - 1.0 / one.table.k_li_n_per_m(s, cracked));
                let structural = f / one.table.k_li_n_per_m(s, cracked);
                assert!(
                    want.abs() > 1e-3 * structural,
                    "the bump must show: {want} m of {structural} m"
                );
                let err = (got - want).abs() / want.abs();
                worst = worst.max(err);
                assert!(
                    err < 1e-2,
                    "s = {s} m, cracked {cracked}, F = {f} N: deflections differ by {got} m, \
                     series springs give {want} m (error {err:.3e})"
                );
            }
        }
    }
    assert!(cells >= 40, "{cells} cells inside the path");
    eprintln!("worst relative error of the series-spring difference: {worst:.3e}");
}

/// The slope the law returns is the derivative of the force it returns, and its curvature
/// the slope's (central differences, 1 nm), also between nodes where the structural
/// correction acts, with a 20 % bump (so the correction's own terms are large): the
/// integrator's tangent matches its force.
#[test]
fn the_law_between_nodes_returns_the_slope_of_its_force() {
    let (_, two, nodes) = laws(0.2);
    for k in 0..nodes.len() - 1 {
        for t in [0.3, 0.5, 0.8] {
            let s = nodes[k] + t * (nodes[k + 1] - nodes[k]);
            for cracked in [false, true] {
                for f in [300.0, 3000.0, 20000.0] {
                    let p = at(s, cracked);
                    let d = deflection(&two, p, f);
                    let h = 1e-9;
                    let (fp, _) = two.force(p, d + h).unwrap();
                    let (fm, _) = two.force(p, d - h).unwrap();
                    let (_, k) = two.force(p, d).unwrap();
                    let fd = (fp - fm) / (2.0 * h);
                    assert!(
                        (fd - k).abs() <= 1e-5 * k,
                        "s = {s} m, cracked {cracked}, F = {f} N: slope {k} N/m, force \
                         differences {fd} N/m"
                    );
                    // and the curvature that of the slope (it sizes the integrator's Taylor
                    // remainders and the load-sharing slopes)
                    let (_, kp, _) = two.force_curvature(p, d + h).unwrap();
                    let (_, km, _) = two.force_curvature(p, d - h).unwrap();
                    let (_, _, c) = two.force_curvature(p, d).unwrap();
                    let fdc = (kp - km) / (2.0 * h);
                    assert!(
                        (fdc - c).abs() <= 1e-4 * c.abs().max(1e-3 * k / d),
                        "s = {s} m, cracked {cracked}, F = {f} N: curvature {c} N/m^2, slope \
                         differences {fdc} N/m^2"
                    );
                }
            }
        }
    }
}
