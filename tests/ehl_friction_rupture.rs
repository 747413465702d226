//! The friction integral of eqs. 17-18 ends at the film rupture point, which lies between grid
//! nodes (the Reynolds condition: p reaches zero with zero slope, `ehl::friction`). When it
//! ended at the first cavitated node, mu stepped by about dx tau / 2 whenever the rupture
//! crossed a node: 1.0e-5 at 979.6 N, s = 12.313 mm, 928 rpm on the paper pair (1025 EHL
//! nodes), 2.4-3.0e-5 at 650-1200 N and 2400-6000 rpm near the start of the path, i.e. 1-3 %
//! of |mu| there (measured with the map build's solver settings, December 2026). A physical
//! answer must not move with the grid: along a fine load sweep that moves the rupture across
//! grid nodes, mu and the rupture point must be smooth.

use tribogear::config::Config;
use tribogear::contact::{lubricant, settings_for, solver_settings, GearContact};
use tribogear::ehl::EhlWorkspace;
use tribogear::geometry::GearPair;

/// The cavitation node: the first node past the pressure peak with p <= 0.
fn cavitation_node(p: &[f64]) -> usize {
    let ipk = (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
    (ipk + 1..p.len())
        .find(|&i| p[i] <= 0.0)
        .unwrap_or(p.len() - 1)
}

#[test]
fn friction_and_rupture_point_are_smooth_where_the_rupture_crosses_grid_nodes() {
    let cfg = Config::paper();
    let pair = GearPair::from_config(&cfg).unwrap();
    let gc = GearContact::new(&cfg, &pair);
    let lub = lubricant(&cfg);
    let base = solver_settings(&cfg);
    let (rpm, s) = (928.0, 12.313e-3);
    let loads: Vec<f64> = (0..=40).map(|i| 960.0 + i as f64).collect();
    let mut ws: Option<EhlWorkspace> = None;
    let mut rows = Vec::new();
    for &f in &loads {
        let ci = gc.input(f, s, rpm);
        let st = settings_for(&base, &ci, &lub);
        if ws.as_ref().is_none_or(|w| w.settings() != &st) {
            ws = Some(EhlWorkspace::new(&st).unwrap());
        }
        let sol = ws.as_mut().unwrap().solve_steady(&ci, &lub).unwrap();
        let dx = sol.x_m[1] - sol.x_m[0];
        rows.push((f, sol.mu, sol.x_cav_m, cavitation_node(&sol.p_pa), dx));
    }
    let crossings = rows.windows(2).filter(|w| w[0].3 != w[1].3).count();
    // second differences of mu along the (uniform) load sweep, and steps of the rupture point
    // against the grid spacing
    let d2: Vec<f64> = rows
        .windows(3)
        .map(|w| (w[2].1 - 2.0 * w[1].1 + w[0].1).abs())
        .collect();
    let d2_max = d2.iter().cloned().fold(0.0, f64::max);
    let dxc_max = rows
        .windows(2)
        .map(|w| (w[1].2 - w[0].2).abs() / w[0].4)
        .fold(0.0, f64::max);
    eprintln!(
        "{crossings} node crossings; max |d2 mu| {d2_max:.2e}; max rupture step {dxc_max:.3} dx"
    );
    for r in &rows {
        eprintln!(
            "F {:.0} N: mu {:.7e}, x_cav {:.6e} m, node {}",
            r.0, r.1, r.2, r.3
        );
    }
    assert!(
        crossings >= 1,
        "the sweep must move the rupture across a node"
    );
    assert!(
        d2_max < 3e-6,
        "mu second difference {d2_max:e} (a step of 1e-5 before)"
    );
    assert!(
        dxc_max < 0.5,
        "the rupture point jumps by {dxc_max} grid spacings"
    );
}
