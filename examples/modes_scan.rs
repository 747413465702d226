//! Scan of the paper's unstated dynamic parameters against its own statements (issue 12):
//! bearing stiffness k_b = 2-3 times the mean mesh stiffness (section 4, on z_p), the
//! 2400 rpm case "away from the resonance region" (f_m, 2 f_m, 3 f_m each at least 10 % from
//! every mode with >= 10 % mesh energy), and a crack cluster "near resonance" in
//! [4800, 5800] Hz (a mesh mode there). The gear inertia J_g takes Table 1's 4.77e-4, the
//! configured 4.77e-2 and disc estimates.
//!
//! The mesh stiffness is each model's at the static load (`dynamics::case::static_mesh_stiffness`,
//! healthy pair); the bearing stiffness does not enter the maps, so one map serves the scan.
//!
//!     cargo run --release --example modes_scan -- [MAP.h5] [--config F]
//!
//! (default map: the first `maps/<config stem>-*.h5`). Prints markdown tables.
//!
//! Result on the default paper map (k_m at the static load: TDC 5.113e8, DDC 5.169e8 N/m):
//! today's k_b = 1.5e9 N/m (2.9 k_m) puts the theta_p mesh mode 2 % below 2 f_m = 3360 Hz.
//! With J_g = 4.77e-2 (a disc scaled like Table 1's J_p gives 4.78e-2) every statement holds
//! for k_z = 2.01-2.33 k_m (TDC) and 2.00-2.29 k_m (DDC): the theta_p mode drops below
//! 2 f_m / 1.1 while the z_p mesh mode stays above 3 f_m / 0.9 and inside 4.8-5.8 kHz.
//! k_z = 1.12e9 N/m (2.2 k_m) is near the best margin (11-12 % for 2 f_m and 3 f_m, both
//! models, and still >= 10 % at +-5 %); k_x = 1.2e9 N/m keeps the x modes 18 % from 1..3 f_m.
//! Table 1's J_g = 4.77e-4 is far from resonance but has no mesh mode below 13 kHz. Caveat:
//! the z_g bearing mode (~5 % mesh energy, below the criterion) sits 5-10 % above f_m there.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::static_mesh_stiffness;
use tribogear::dynamics::modes::{
    linearisation, resonance_margins, Linearisation, RESONANCE_MIN_MESH_ENERGY,
};
use tribogear::maps::store::ContactMap;

/// The paper's cluster band (section 4, figures 7b-8b).
const BAND_HZ: (f64, f64) = (4800.0, 5800.0);
/// "Away from resonance": each of f_m, 2 f_m, 3 f_m at least this far from every mesh mode.
const MARGIN_REL: f64 = 0.1;

/// How one parameter set meets the paper's statements.
struct Verdict {
    /// Smallest separation of 1..3 f_m from a mesh mode at the mean stiffness.
    min_margin: f64,
    /// The harmonic with that separation.
    worst_harmonic: u32,
    /// Smallest separation of 1..3 f_m from the mesh modes' bands over the period (0 inside).
    min_band_margin: f64,
    /// A mesh mode at the mean stiffness in [4800, 5800] Hz.
    mode_in_band: Option<f64>,
}

fn verdict(lin: &Linearisation) -> Verdict {
    let first3 = &lin.resonance_margin[..3];
    let worst = first3
        .iter()
        .min_by(|a, b| {
            a.separation_rel
                .unwrap()
                .total_cmp(&b.separation_rel.unwrap())
        })
        .unwrap();
    let band = lin
        .mesh_mode_bands
        .iter()
        .flat_map(|b| {
            let (lo, hi) = (
                b.frequency_at_min_stiffness_hz,
                b.frequency_at_max_stiffness_hz,
            );
            first3.iter().map(move |m| {
                let f = m.frequency_hz;
                if f < lo {
                    (lo - f) / lo
                } else if f > hi {
                    (f - hi) / hi
                } else {
                    0.0
                }
            })
        })
        .fold(f64::INFINITY, f64::min);
    Verdict {
        min_margin: worst.separation_rel.unwrap(),
        worst_harmonic: worst.harmonic,
        min_band_margin: band,
        mode_in_band: lin
            .modes
            .mesh_modes(RESONANCE_MIN_MESH_ENERGY)
            .map(|m| m.frequency_hz)
            .find(|f| (BAND_HZ.0..=BAND_HZ.1).contains(f)),
    }
}

fn with(cfg: &Config, jg: f64, kz: f64, kx: f64) -> Config {
    let mut c = cfg.clone();
    c.dynamics.inertia_gear_kg_m2 = jg;
    c.dynamics.bearing_stiffness_loa_n_per_m = kz;
    c.dynamics.bearing_stiffness_oloa_n_per_m = kx;
    c
}

fn mesh_modes(lin: &Linearisation) -> String {
    lin.mesh_mode_bands
        .iter()
        .map(|b| {
            format!(
                "{:.0} ({:.0}-{:.0})",
                b.frequency_hz, b.frequency_at_min_stiffness_hz, b.frequency_at_max_stiffness_hz
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The x (off-line-of-action) bearing modes' separation from 1..3 f_m: they carry no mesh
/// energy (friction alone drives them), so they are not in the criterion, but x_p sees them.
fn x_margin(lin: &Linearisation) -> f64 {
    lin.modes
        .modes
        .iter()
        .filter(|m| m.dominant_dof.starts_with('x'))
        .flat_map(|m| {
            (1..=3).map(move |k| {
                (k as f64 * lin.mesh_frequency_hz - m.frequency_hz).abs() / m.frequency_hz
            })
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cfg_path = args
        .iter()
        .position(|a| a == "--config")
        .map(|i| args[i + 1].clone());
    let cfg = match &cfg_path {
        Some(p) => Config::from_toml_str(&std::fs::read_to_string(p)?, p)?,
        None => Config::paper(),
    };
    let map_path = match args.iter().find(|a| a.ends_with(".h5")) {
        Some(p) => std::path::PathBuf::from(p),
        None => {
            let stem = cfg_path
                .as_deref()
                .map(|p| {
                    std::path::Path::new(p)
                        .file_stem()
                        .unwrap()
                        .to_string_lossy()
                        .into_owned()
                })
                .unwrap_or_else(|| "paper".into());
            let mut found: Vec<_> = std::fs::read_dir("maps")?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    let n = p.file_name().unwrap().to_string_lossy();
                    n.starts_with(&format!("{stem}-")) && n.ends_with(".h5")
                })
                .collect();
            found.sort();
            found.into_iter().next().ok_or("no map under maps/")?
        }
    };
    let map = ContactMap::read(&map_path)?;
    let pair = tribogear::geometry::GearPair::from_config(&cfg)?;
    println!(
        "map {}; f_m = {:.0} Hz; criterion: 1..3 f_m >= {:.0} % from every mode with >= {:.0} % mesh energy; mesh mode in [{}, {}] Hz\n",
        map_path.display(),
        pair.pinion.teeth as f64 * cfg.operating.pinion_speed_rpm / 60.0,
        100.0 * MARGIN_REL,
        100.0 * RESONANCE_MIN_MESH_ENERGY,
        BAND_HZ.0,
        BAND_HZ.1
    );

    // disc estimates of J_g: 0.5 m r^2 at the pitch radius, and with the 30 mm bore
    let (m_g, r_g, r_bore) = (
        cfg.dynamics.mass_gear_kg,
        pair.gear.pitch_m,
        cfg.gear.bore_radius_gear_m,
    );
    let j_disc = 0.5 * m_g * r_g * r_g;
    let j_ring = 0.5 * m_g * (r_g * r_g + r_bore * r_bore);
    // J_p / (0.5 M_p r_p^2): how far Table 1's pinion inertia is from its solid disc
    let jp_ratio = cfg.dynamics.inertia_pinion_kg_m2
        / (0.5 * cfg.dynamics.mass_pinion_kg * pair.pinion.pitch_m * pair.pinion.pitch_m);
    println!(
        "J_g estimates: solid disc {j_disc:.3e}, with bore {j_ring:.3e}, disc x (J_p / pinion disc = {jp_ratio:.3}) {:.3e} kg m^2\n",
        j_disc * jp_ratio
    );
    let jgs = [4.77e-4, j_disc, j_ring, j_disc * jp_ratio, 4.77e-2];

    for model in [ContactModel::Tdc, ContactModel::Ddc] {
        let k = static_mesh_stiffness(&cfg, model, Some(&map))?;
        let km = k.mean_n_per_m;
        println!(
            "## {model:?}: k_m mean {:.4e} N/m (min {:.4e}, max {:.4e})\n",
            km, k.min_n_per_m, k.max_n_per_m
        );
        println!(
            "today's config (k_b {:.2e} N/m = {:.2} k_m, J_g {:.2e}):",
            cfg.dynamics.bearing_stiffness_loa_n_per_m,
            cfg.dynamics.bearing_stiffness_loa_n_per_m / km,
            cfg.dynamics.inertia_gear_kg_m2
        );
        let today = linearisation(&cfg, &k)?;
        print!("{today}");
        println!();
        println!("| J_g (kg m^2) | k_z / k_m | k_z (N/m) | mesh modes, Hz (band over the period) | min margin 1-3 f_m (harmonic) | band margin | mode in 4.8-5.8 kHz | all met |");
        println!("|---|---|---|---|---|---|---|---|");
        for &jg in &jgs {
            let mut best: Option<(f64, Linearisation, Verdict)> = None;
            for i in 0..=20 {
                let ratio = 2.0 + 0.05 * i as f64;
                let lin = linearisation(&with(&cfg, jg, ratio * km, ratio * km), &k)?;
                let v = verdict(&lin);
                if i % 5 == 0 {
                    row(jg, ratio, km, &lin, &v);
                }
                let score = |v: &Verdict| (v.mode_in_band.is_some() as u8, v.min_margin);
                if best.as_ref().is_none_or(|b| score(&v) > score(&b.2)) {
                    best = Some((ratio, lin, v));
                }
            }
            let (ratio, lin, v) = best.unwrap();
            print!("| best of 2.00-3.00 step 0.05: ");
            row(jg, ratio, km, &lin, &v);
        }
        // the k_z / k_m interval that meets both statements, J_g = 4.77e-2, step 0.01
        let ok: Vec<f64> = (0..=100)
            .map(|i| 2.0 + 0.01 * i as f64)
            .filter(|r| {
                let lin = linearisation(&with(&cfg, 4.77e-2, r * km, r * km), &k).unwrap();
                let v = verdict(&lin);
                v.min_margin >= MARGIN_REL && v.mode_in_band.is_some()
            })
            .collect();
        println!(
            "\nJ_g 4.77e-2: k_z / k_m meeting all, step 0.01: {:?}",
            ok.iter().map(|r| format!("{r:.2}")).collect::<Vec<_>>()
        );
        // the same with the weakly coupled modes (>= 5 % mesh energy: the z_g bearing mode)
        let ok5: Vec<f64> = (0..=100)
            .map(|i| 2.0 + 0.01 * i as f64)
            .filter(|r| {
                let lin = linearisation(&with(&cfg, 4.77e-2, r * km, r * km), &k).unwrap();
                let [lo, hi] = &lin.modes_at_stiffness_range;
                let m = resonance_margins(&lin.modes, [lo, hi], lin.mesh_frequency_hz, 3, 0.05);
                m.iter().all(|x| x.separation_rel.unwrap() >= MARGIN_REL)
                    && verdict(&lin).mode_in_band.is_some()
            })
            .collect();
        println!(
            "J_g 4.77e-2: the same counting modes with >= 5 % mesh energy: {:?}",
            ok5.iter().map(|r| format!("{r:.2}")).collect::<Vec<_>>()
        );
        // k_x: the x modes carry no mesh energy; their margin to 1..3 f_m for x_p
        println!("\nx (OLOA) bearing modes vs 1..3 f_m, J_g 4.77e-2:");
        for i in 0..=4 {
            let ratio = 2.0 + 0.25 * i as f64;
            let lin = linearisation(&with(&cfg, 4.77e-2, 2.5 * km, ratio * km), &k)?;
            let fx: Vec<String> = lin
                .modes
                .modes
                .iter()
                .filter(|m| m.dominant_dof.starts_with('x'))
                .map(|m| format!("{:.0}", m.frequency_hz))
                .collect();
            println!(
                "  k_x = {ratio:.2} k_m: x modes {} Hz, min margin {:.1} %",
                fx.join(", "),
                100.0 * x_margin(&lin)
            );
        }
        println!();
    }
    candidates(&cfg, &map)?;
    Ok(())
}

/// Named parameter sets in absolute values, each under both models' stiffness: the modes
/// with their mesh energy and every margin (including the modes below 10 % mesh energy).
fn candidates(cfg: &Config, map: &ContactMap) -> Result<(), Box<dyn std::error::Error>> {
    let sets = [
        ("today (paper.toml)", 4.77e-2, 1.5e9, 1.5e9),
        ("Table 1 J_g", 4.77e-4, 1.5e9, 1.5e9),
        ("Table 1 J_g, recommended k_b", 4.77e-4, 1.12e9, 1.2e9),
        ("middle of 2-3 k_m", 4.77e-2, 1.28e9, 1.28e9),
        ("recommended", 4.77e-2, 1.12e9, 1.2e9),
        ("recommended, solid-disc J_g", 4.16e-2, 1.12e9, 1.2e9),
        ("recommended, k_z -5 %", 4.77e-2, 1.064e9, 1.2e9),
        ("recommended, k_z +5 %", 4.77e-2, 1.176e9, 1.2e9),
    ];
    println!("## candidate sets\n");
    println!("| set | model | J_g (kg m^2) | k_z, k_x (N/m) | k_z/k_m, k_x/k_m | modes Hz (mesh E) | margins 1..4 f_m | x-mode margin 1..3 f_m | mesh mode in band | away (>= 10 %) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for model in [ContactModel::Tdc, ContactModel::Ddc] {
        let k = static_mesh_stiffness(cfg, model, Some(map))?;
        let km = k.mean_n_per_m;
        for (name, jg, kz, kx) in sets {
            let lin = linearisation(&with(cfg, jg, kz, kx), &k)?;
            let v = verdict(&lin);
            let modes: Vec<String> = lin
                .modes
                .elastic()
                .map(|m| format!("{:.0} ({:.2})", m.frequency_hz, m.mesh_energy_fraction))
                .collect();
            let margins: Vec<String> = lin
                .resonance_margin
                .iter()
                .map(|m| format!("{:.1} %", 100.0 * m.separation_rel.unwrap()))
                .collect();
            println!(
                "| {name} | {model:?} | {jg:.3e} | {kz:.3e}, {kx:.3e} | {:.2}, {:.2} | {} | {} | {:.1} % | {} | {} |",
                kz / km,
                kx / km,
                modes.join(", "),
                margins.join(", "),
                100.0 * x_margin(&lin),
                v.mode_in_band
                    .map(|f| format!("{f:.0}"))
                    .unwrap_or_else(|| "no".into()),
                if v.min_margin >= MARGIN_REL { "yes" } else { "no" }
            );
        }
    }
    Ok(())
}

fn row(jg: f64, ratio: f64, km: f64, lin: &Linearisation, v: &Verdict) {
    let all = v.min_margin >= MARGIN_REL && v.mode_in_band.is_some();
    println!(
        "| {jg:.3e} | {ratio:.2} | {:.3e} | {} | {:.1} % ({} f_m) | {:.1} % | {} | {} |",
        ratio * km,
        mesh_modes(lin),
        100.0 * v.min_margin,
        v.worst_harmonic,
        100.0 * v.min_band_margin,
        v.mode_in_band
            .map(|f| format!("{f:.0}"))
            .unwrap_or_else(|| "no".into()),
        if all { "yes" } else { "no" }
    );
}
