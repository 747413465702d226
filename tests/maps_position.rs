//! The friction coefficient between position nodes (src/maps/lookup.rs: cubic Hermite in the
//! mesh position with monotone node slopes, `MU_S`): against fresh solves of the full EHL
//! solver at the middle of every position cell, at the map's own load nodes and speed (so the
//! load and speed interpolants are exact and only the position interpolant errs).
//!
//! Why: with the linear interpolant of before, the widest position cells (at the path's ends,
//! 380-420 um on the 121-point axis) left mu errors of 0.6-1.0 % of `maps verify`'s floor at
//! light load near the path start, above the 0.5 % bound of tracker issue 14 (README,
//! operating envelope).

use tribogear::config::Config;
use tribogear::geometry::GearPair;
use tribogear::maps::build::{solve_point, PointSolver};
use tribogear::maps::lookup::MU;
use tribogear::maps::store::ContactMap;
use tribogear::maps::{MapGrid, MapLookup};

/// A light-load sub-map of the paper pair: 2400 rpm, three loads over 700-1400 N (where the
/// envelope map's mu errs most), `np` positions, the envelope's 1025 EHL nodes.
fn config(np: usize) -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.maps.load_min_n = 700.0;
    cfg.maps.load_max_n = 1400.0;
    cfg.maps.load_points = 3;
    cfg.maps.position_points = np;
    cfg.maps.crack_severities = vec![0.0];
    cfg.ehl.nodes = 1025;
    cfg
}

/// Largest relative error (floor: 2 % of the map's largest |mu|, as `maps verify`) at the
/// middle of every position cell and load node, of the lookup (`MapLookup::sample`, and the
/// time loop's `MapLookup::some`, which must agree with it) and of the linear interpolant
/// between the same two nodes (the former lookup); and the widest cell (m).
fn errors(np: usize) -> (f64, f64, f64) {
    let cfg = config(np);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let pair = GearPair::from_config(&cfg).unwrap();
    let solver = PointSolver::new(&cfg, &pair);
    let mut ws = solver.workspace();
    let g = &map.grid;
    let floor = 0.02 * map.tdc[5].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let lookup = MapLookup::new(&map, g.speeds_rpm[0], true, false).unwrap();
    let (mut herm, mut lin, mut widest) = (0.0f64, 0.0f64, 0.0f64);
    for (j, &f) in g.loads_n.iter().enumerate() {
        for k in 0..g.positions_m.len() - 1 {
            let (sa, sb) = (g.positions_m[k], g.positions_m[k + 1]);
            widest = widest.max(sb - sa);
            let s = 0.5 * (sa + sb);
            let one = MapGrid {
                speeds_rpm: g.speeds_rpm.clone(),
                loads_n: vec![f],
                positions_m: vec![s],
                cracks: vec![0.0],
            };
            let exact = solve_point(&solver, &mut ws, &one, 0)
                .lubricated
                .unwrap()
                .mu
                .abs();
            let den = exact.max(floor);
            let got = lookup.sample(f, s).unwrap().mu;
            let [(fast, _)] = lookup.some(f, s, [MU]);
            assert!(
                (fast.abs() - got).abs() <= 1e-12 * got.max(floor),
                "some {fast} vs sample {got} at F = {f} N, s = {s} m"
            );
            let node = |k: usize| map.tdc[5][g.flat(0, j, k)];
            let linear = (0.5 * (node(k) + node(k + 1))).abs();
            herm = herm.max((got - exact).abs() / den);
            lin = lin.max((linear - exact).abs() / den);
        }
    }
    (herm, lin, widest)
}

/// The envelope map's 121-point position axis (cells up to 487 um at the path's ends) and
/// 241 points: the cubic Hermite meets the 0.5 % bound where the linear interpolant does not,
/// and converges faster than it. Measured (this change, 2 cores): 121 points Hermite 5.7e-4,
/// linear 1.9e-2 (990 N, 1.3 mm from the path start, beside a zero of mu along the path);
/// 241 points Hermite 3.0e-5, linear 1.7e-3. 25-45 s (2900 EHL solves).
#[test]
fn mu_between_position_nodes_follows_the_solver() {
    let (h1, l1, w1) = errors(121);
    let (h2, l2, w2) = errors(241);
    eprintln!(
        "widest cell {w1:.3e} / {w2:.3e} m: Hermite {h1:.3e} / {h2:.3e}, \
         linear {l1:.3e} / {l2:.3e}"
    );
    assert!(
        l1 > 5e-3,
        "the test's cells are too narrow to tell the interpolants apart"
    );
    assert!(
        h1 < 0.1 * l1 && h2 < 0.1 * l2,
        "Hermite not 10x better than linear"
    );
    assert!(
        h1 < 5e-3,
        "Hermite {h1:e} above 0.5 % on the envelope's axis"
    );
    // the finer axis: the Hermite's error falls by more than the linear interpolant's
    assert!(
        h1 / h2 > l1 / l2,
        "Hermite {:.2}x, linear {:.2}x",
        h1 / h2,
        l1 / l2
    );
}
