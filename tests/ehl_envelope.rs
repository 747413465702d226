//! Robustness envelope: the default (paper) model - Roelands, Dowson-Higginson, Ree-Eyring
//! tau0 = 5 MPa - must converge (eq. 19) at every contact position of the paper gear's path of
//! contact (s = 11.185..24.314 mm from N1, docs/physics.md section 1), tooth loads 5%..300% of the
//! nominal 10.1 kN (500 N m / r_b 49.334 mm) and pinion speeds 100..10000 rpm, on a coarse grid.

use rayon::prelude::*;
use tribogear::ehl::samples::gear_contact;
use tribogear::ehl::*;

fn sweep(lub: Lubricant, nodes: usize, auto_domain: bool, mu_max: f64) {
    let nominal = 500.0 / 49.334e-3;
    let positions: Vec<f64> = (0..7)
        .map(|k| 11.185e-3 + (24.314e-3 - 11.185e-3) * k as f64 / 6.0)
        .collect();
    let loads = [0.05, 0.25, 1.0, 2.0, 3.0];
    let speeds = [100.0, 500.0, 2400.0, 6000.0, 10000.0];
    let mut cases = Vec::new();
    for &s in &positions {
        for &l in &loads {
            for &n in &speeds {
                cases.push((s, l * nominal, n));
            }
        }
    }
    let results: Vec<_> = cases
        .par_iter()
        .map(|&(s, f, rpm)| {
            let c = gear_contact(s, f, rpm);
            let (xi, xo) = if auto_domain {
                SolverSettings::suggested_domain(&c, &lub)
            } else {
                (-4.5, 1.5)
            };
            let st = SolverSettings {
                nodes,
                x_in_over_b: xi,
                x_out_over_b: xo,
                ..Default::default()
            };
            let r = solve_steady(&c, &lub, &st);
            (s, f, rpm, r)
        })
        .collect();
    let mut failures = Vec::new();
    for (s, f, rpm, r) in &results {
        match r {
            Ok(sol) => {
                let ok = sol.h_c_m > 0.0
                    && sol.h_min_m > 0.0
                    && sol.h_min_m <= sol.h_c_m * 1.0001
                    && sol.mu.is_finite()
                    && sol.mu < mu_max
                    && sol.compliance_m_per_n > 0.0
                    && sol.squeeze_damping_n_s_per_m > 0.0
                    && sol.residual_w <= 1e-5;
                if !ok {
                    failures.push(format!(
                        "s {s} F {f} rpm {rpm}: implausible h_c {} h_min {} mu {} comp {} csq {}",
                        sol.h_c_m,
                        sol.h_min_m,
                        sol.mu,
                        sol.compliance_m_per_n,
                        sol.squeeze_damping_n_s_per_m
                    ));
                }
            }
            Err(e) => failures.push(format!("s {s} F {f} rpm {rpm}: {e}")),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} failed:\n{}",
        failures.len(),
        results.len(),
        failures.join("\n")
    );
}

#[test]
fn envelope_default_model_coarse_grid() {
    sweep(Lubricant::m1(5e6), 256, true, 0.2);
}

#[test]
fn envelope_default_model_fixed_domain() {
    sweep(Lubricant::m1(5e6), 256, false, 0.2);
}

/// Newtonian + Barus (no shear thinning): converges everywhere too; its friction is
/// unphysically large at GPa pressures (Barus viscosity), so only finiteness is checked.
#[test]
fn envelope_newtonian_barus_coarse_grid() {
    sweep(
        Lubricant {
            rheology: Rheology::Newtonian,
            viscosity: ViscosityModel::Barus,
            ..Lubricant::m1(5e6)
        },
        256,
        true,
        f64::INFINITY,
    );
}

/// The same envelope on the production grid (1024 nodes).
#[test]
fn envelope_default_model_1024_nodes() {
    sweep(Lubricant::m1(5e6), 1024, true, 0.2);
}

/// The widened domain of `suggested_domain` is always a valid setting, down to loads far
/// below any map's (1 N on the paper pair at 10000 rpm: a film thicker than the Hertz
/// half-width, where the rule hits its caps); before the caps were applied in full it gave
/// x_out/b = 1500 > 1000 there, and a map build for a small torque panicked on it.
#[test]
fn suggested_domain_is_always_valid() {
    let lub = Lubricant::m1(5e6);
    let base = SolverSettings::default();
    let mut capped = false;
    for &force in &[1.0, 10.0, 100.0, 1e3, 1e4, 3e4] {
        for &rpm in &[100.0, 2400.0, 10000.0] {
            for &s in &[11.185e-3, 17.956e-3, 24.314e-3] {
                let c = gear_contact(s, force, rpm);
                let (x_in, x_out) = SolverSettings::suggested_domain(&c, &lub);
                capped |= x_out >= 1000.0;
                let set = SolverSettings {
                    x_in_over_b: x_in,
                    x_out_over_b: x_out,
                    ..base
                };
                assert!(
                    EhlWorkspace::new(&set).is_ok(),
                    "F = {force} N, {rpm} rpm, s = {s} m: domain [{x_in}, {x_out}] b"
                );
            }
        }
    }
    assert!(capped, "the sweep reaches the cap of x_out");
}

/// A film thicker than the Hertz width: a map point of a 5 N m torque's map (1 % of the
/// paper's; 22.75 N at s = 12.313 mm, 2400 rpm, M = 0.017, h_c about 3 b). Its widened domain
/// [-1000, ~138] b puts 1.1 b between the 1025 nodes, more than the Hertz half-width of the
/// load continuation's first stage (0.32 b at 10 % of the load): a Hertz start on the nodes
/// inside it carried no load, and the solve failed at its first iteration. It must converge
/// and agree with a grid four times finer.
#[test]
fn film_thicker_than_the_contact_on_a_coarse_wide_grid() {
    use tribogear::config::Config;
    use tribogear::contact::{lubricant, settings_for, solver_settings, GearContact};
    use tribogear::stiffness::mesh::MeshStiffness;
    let cfg = Config::paper();
    let pair = MeshStiffness::from_config(&cfg, 0.0).unwrap().pair.clone();
    let c = GearContact::new(&cfg, &pair).input(22.75, 12.313e-3, 2400.0);
    let lub = lubricant(&cfg);
    let set = settings_for(&solver_settings(&cfg), &c, &lub);
    assert!(set.x_in_over_b <= -999.0 && set.nodes == 1025, "{set:?}");
    let solve = |nodes: usize| {
        let s = SolverSettings { nodes, ..set };
        EhlWorkspace::new(&s).unwrap().solve_steady(&c, &lub)
    };
    let coarse = solve(1025).expect("1025 nodes");
    let fine = solve(4097).expect("4097 nodes");
    assert!(
        coarse.h_c_m > 2.0 * c.hertz_b_m(),
        "h_c {:e} m",
        coarse.h_c_m
    );
    let rel = (coarse.h_c_m - fine.h_c_m).abs() / fine.h_c_m;
    assert!(rel < 1e-3, "h_c {:e} vs {:e} m", coarse.h_c_m, fine.h_c_m);
}
