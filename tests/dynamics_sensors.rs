//! The record's velocities and accelerations are the integrator's state (Newmark's v and a
//! after each step), consistent with the recorded displacements, and the run file stores them
//! with the housing and bearing channels (docs/schema.md, "Sensor channels").
//!
//! Reference: differences of the recorded displacement. For Newmark's average acceleration the
//! central differences of q differ from the state by the truncation terms
//! (q_{n+1} - 2 q_n + q_{n-1}) / dt^2 - a_n = dt^2 a''/4 + O(dt^4) and
//! (q_{n+1} - q_{n-1}) / (2 dt) - v_n = dt^2 a'/4 + O(dt^4) (from the Newmark update
//! relations). Inside a window where the contact state does not change (the same number of
//! loaded pairs and the same friction directions over the stencil), the response is smooth with content up to the highest
//! natural frequency f_max of the linearised plant (`dynamics::modes`, at the largest recorded
//! mesh stiffness), so by Bernstein's inequality |a''| <= w_max^2 max|a| and
//! |a'| = |v''| <= w_max^2 max|v|, w_max = 2 pi f_max: tolerance (w_max dt)^2 / 4 of the
//! channel's largest value, with a factor 2 for the O(dt^4) rest and the mesh stiffness's own
//! variation.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::simulate;
use tribogear::dynamics::modes::natural_modes;
use tribogear::io::h5::H5Reader;
use tribogear::output::write_simulation_h5;

/// Steps kept away from a change of the contact state (loaded pairs, friction direction):
/// right after one the friction forcing of x_p still moves fast (x_p's differences are off by
/// up to 25 % within 6 steps, 2 % from 8 on).
const W: usize = 8;

fn tiny_hertz() -> Config {
    let mut c = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    c.simulation.model = ContactModel::Hertz;
    c.crack.severity = 0.0;
    c
}

#[test]
fn recorded_velocity_and_acceleration_match_differences_of_the_displacement() {
    let cfg = tiny_hertz();
    let sim = simulate(&cfg, None, |_, _| {}).unwrap();
    let r = &sim.record;
    let n = r.t.len();
    assert_eq!(r.v.len(), n, "one velocity per recorded step");
    assert_eq!(r.a.len(), n, "one acceleration per recorded step");
    let dt = sim.settings.dt_s();
    let k_max = r.mesh_stiffness().into_iter().fold(0.0, f64::max);
    let f_max = natural_modes(&sim.plant, k_max)
        .frequencies_hz
        .into_iter()
        .fold(0.0, f64::max);
    let bound = 2.0 * (std::f64::consts::TAU * f_max * dt).powi(2) / 4.0;
    // smooth points: the same loaded pairs and friction directions over n-2..=n+2 (the
    // friction force reverses at the pitch point, a jump of the x forcing)
    let state = |i: usize| {
        let f = r.tooth_force[i];
        let mu = r.mu[i];
        (f[0] > 0.0, f[1] > 0.0, mu[0] > 0.0, mu[1] > 0.0)
    };
    let smooth: Vec<usize> = (W..n - W)
        .filter(|&i| (i - W..=i + W).all(|j| state(j) == state(i)))
        .collect();
    assert!(smooth.len() > n / 2, "{} smooth of {n}", smooth.len());
    for dof in 0..6 {
        let q = r.coordinate(dof);
        let (v, a) = (r.velocity(dof), r.acceleration(dof));
        let amax = smooth.iter().map(|&i| a[i].abs()).fold(0.0, f64::max);
        let vmax = smooth.iter().map(|&i| v[i].abs()).fold(0.0, f64::max);
        let (mut ea, mut ev, mut sa, mut sv) = (0.0f64, 0.0f64, 0.0, 0.0);
        for &i in &smooth {
            let d2 = (q[i + 1] - 2.0 * q[i] + q[i - 1]) / (dt * dt);
            let d1 = (q[i + 1] - q[i - 1]) / (2.0 * dt);

            ea = ea.max((d2 - a[i]).abs());
            ev = ev.max((d1 - v[i]).abs());
            sa += (d2 - a[i]).powi(2);
            sv += (d1 - v[i]).powi(2);
        }
        let m = smooth.len() as f64;
        eprintln!(
            "dof {dof}: max|D2q - a| / max|a| = {:.3e} (rms {:.3e}), max|D1q - v| / max|v| = \
             {:.3e} (rms {:.3e}); bound {bound:.3e} (f_max {f_max:.0} Hz, dt {dt:.3e} s)",
            ea / amax,
            (sa / m).sqrt() / amax,
            ev / vmax,
            (sv / m).sqrt() / vmax
        );
        assert!(ea <= bound * amax, "dof {dof}: acceleration off by {ea:e}");
        assert!(ev <= bound * vmax, "dof {dof}: velocity off by {ev:e}");
    }
}

#[test]
fn run_file_stores_velocities_accelerations_housing_and_bearing_channels() {
    let cfg = tiny_hertz();
    let sim = simulate(&cfg, None, |_, _| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    write_simulation_h5(&path, &cfg, &sim, "none").unwrap();
    let f = H5Reader::open(&path).unwrap();
    let r = &sim.record;
    for (i, dof) in ["theta_p", "theta_g", "z_p", "z_g", "x_p", "x_g"]
        .iter()
        .enumerate()
    {
        let rot = i < 2;
        let (v, _) = f.dataset_f64(&format!("v_{dof}")).unwrap();
        let (a, _) = f.dataset_f64(&format!("a_{dof}")).unwrap();
        assert_eq!(v, r.velocity(i));
        assert_eq!(a, r.acceleration(i));
        let units = |s: &str| f.units(s).unwrap();
        assert_eq!(
            units(&format!("v_{dof}")),
            if rot { "rad/s" } else { "m/s" }
        );
        assert_eq!(
            units(&format!("a_{dof}")),
            if rot { "rad/s^2" } else { "m/s^2" }
        );
    }
    // rigid housing: the shaft centre's acceleration; bearing force k_b q + c_b v
    for (name, i) in [("p_z", 2), ("p_x", 4), ("g_z", 3), ("g_x", 5)] {
        let (h, _) = f.dataset_f64(&format!("housing_acc_{name}")).unwrap();
        assert_eq!(h, r.acceleration(i));
        let (fb, shape) = f.dataset_f64(&format!("bearing_force_{name}")).unwrap();
        assert_eq!(shape, vec![r.t.len()]);
        assert_eq!(f.units(&format!("bearing_force_{name}")).unwrap(), "N");
        let (k, c) = (sim.plant.k[i], sim.plant.c[i]);
        for j in (0..r.t.len()).step_by(97) {
            let expect = k * r.q[j][i] + c * r.v[j][i];
            assert!((fb[j] - expect).abs() <= 1e-12 * expect.abs().max(1.0));
        }
    }
}
