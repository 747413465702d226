//! Friction power from what the integrator applies: the generalized mesh force of every
//! Newmark step (`StepOutput::generalized_force`, the force used to recover the new state)
//! minus its normal part, times the velocities the step integrated plus the nominal rotation. Sliding friction can only
//! dissipate: with the paper's conventions (src/dynamics/model.rs) its power is
//! F_x (-rho_p theta_p' + rho_g theta_g' + x_p' - x_g') = -mu |F| |u_s| <= 0 per pair. A sign
//! error in a friction arm or direction (e.g. rho_g -> -rho_g in `Plant::friction_directions`)
//! makes it positive over half the path, and a factor error breaks the balance with
//! mu |F| |u_s| from the recorded pair forces and the nominal kinematics.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::{map_law, CaseSetup};
use tribogear::dynamics::laws::HertzLaw;
use tribogear::dynamics::run::static_start;
use tribogear::dynamics::{GearMesh, MeshLaw, Newmark, PairLaw, NDOF};
use tribogear::maps::store::ContactMap;

/// (applied friction power (W), -mu |F| |u_s| from the pair forces (W), smallest nominal
/// |u_s| of the pairs in contact (m/s)) per step over one revolution after one revolution of
/// start-up.
fn powers<P: PairLaw>(cfg: &Config, cs: &CaseSetup, law: P) -> Vec<(f64, f64, f64)>
where
    GearMesh<P>: MeshLaw,
{
    let mut mesh = cs.mesh(cfg, law);
    let plant = &cs.plant;
    let nm = Newmark::new(plant, cs.settings.dt_s());
    let mut state = static_start(plant, cs.k_mean_n_per_m, cfg.gear.backlash_m);
    nm.initial_acceleration(plant, &mut mesh, &mut state)
        .unwrap();
    let per_rev = cs.settings.steps_per_mesh * cs.pair.pinion.teeth as usize;
    let mut out = Vec::new();
    for i in 0..2 * per_rev {
        let step = nm.step(plant, &mut mesh, &mut state).unwrap();
        if i < per_rev {
            continue;
        }
        // the applied generalized force without its normal part -a F_dm, times the total
        // velocities: the integrated ones (vibration about the nominal rotation) plus the
        // nominal rotation itself, omega_p and omega_g = omega_p Z_p / Z_g (the coordinates
        // are the rotations beyond it; eps_d = r_bp theta_p - r_bg theta_g)
        let w = cs.settings.omega_pinion_rad_s;
        let nominal = [
            w,
            w * cs.pair.pinion.teeth as f64 / cs.pair.gear.teeth as f64,
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        let p: f64 = (0..NDOF)
            .map(|k| {
                let friction = step.generalized_force[k] + plant.a[k] * step.mesh.mesh_force_n;
                friction * (state.v[k] + nominal[k])
            })
            .sum();
        let mut expected = 0.0;
        let mut slowest = f64::INFINITY;
        for j in 0..2 {
            let s = step.mesh.s_m[j];
            if s.is_nan() {
                continue;
            }
            let kin = cs.pair.kinematics(s, cs.settings.omega_pinion_rad_s);
            expected -= step.mesh.mu[j] * step.mesh.tooth_force_n[j].abs() * kin.u_slide_m_s.abs();
            slowest = slowest.min(kin.u_slide_m_s.abs());
        }
        out.push((p, expected, slowest));
    }
    out
}

fn check(name: &str, p: &[(f64, f64, f64)]) {
    let scale = p.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
    assert!(scale > 0.0, "{name}: no friction");
    // dissipative wherever every pair slides at >= 0.5 m/s: the friction direction follows
    // the nominal sliding, and the vibration velocities (~0.25 m/s for a 12 um DTE at
    // 3.4 kHz) can reverse the true sliding only next to the pitch point (within ~0.7 mm)
    let far: Vec<f64> = p.iter().filter(|x| x.2 > 0.5).map(|x| x.0).collect();
    assert!(
        far.len() > p.len() / 2,
        "{name}: {} of {} steps",
        far.len(),
        p.len()
    );
    let worst = far.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert!(
        worst <= 0.0,
        "{name}: friction power up to {worst} W (scale {scale} W)"
    );
    // and in balance with mu |F| |u_s| over the revolution (3 %: the vibration velocities,
    // 1.4 % for the Hertz case)
    let (sum_p, sum_e): (f64, f64) = p.iter().fold((0.0, 0.0), |a, x| (a.0 + x.0, a.1 + x.1));
    assert!(
        (sum_p / sum_e - 1.0).abs() < 0.03,
        "{name}: applied {sum_p} W vs mu |F| |u_s| {sum_e} W summed"
    );
}

#[test]
fn friction_power_of_the_applied_forces_is_dissipative() {
    let cfg = Config::paper();
    let cs = CaseSetup::new(&cfg).unwrap();
    let hertz = HertzLaw {
        table: cs.table.clone(),
        hertz_n_per_m: cs.structure.hertz_n_per_m,
        mu: cfg.dynamics.dry_friction_coefficient,
    };
    check("hertz", &powers(&cfg, &cs, hertz));
    // the lubricated map law, friction from the map (tiny map)
    let mut tiny =
        Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    tiny.simulation.model = ContactModel::Tdc;
    let map = ContactMap::build_in_memory(&tiny, None).unwrap();
    let cs = CaseSetup::new(&tiny).unwrap();
    let tdc = map_law(&tiny, &map, cs.table.clone(), true).unwrap();
    check("tdc", &powers(&tiny, &cs, tdc));
}
