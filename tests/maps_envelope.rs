//! Maps over an operating envelope (tracker issue 14): the load axis is in newtons and the
//! torque is not part of the map's physics, so one map serves every torque whose tooth loads
//! it covers; maps and configurations of the earlier torque-scaled schema are refused with
//! what to do instead.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::simulate;
use tribogear::geometry::GearPair;
use tribogear::maps::store::{physics_hash, ContactMap, MapError};
use tribogear::output::Summary;

/// The tiny configuration with 13 loads (cells of ratio 1.6 in load, as tests/film_onset.rs)
/// and the load axis 1-300 % of the single-pair force T_p / r_bp at `torque_n_m`.
fn config(torque_n_m: f64) -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.maps.load_points = 13;
    cfg.maps.crack_severities = vec![0.0, 0.7];
    let f_nom = torque_n_m / GearPair::from_config(&cfg).unwrap().pinion.base_m;
    cfg.maps.load_min_n = 0.01 * f_nom;
    cfg.maps.load_max_n = 3.0 * f_nom;
    cfg
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A run at 300 N m on the map built for 500 N m's load range equals a run on a map built
/// for 300 N m (its own load nodes) within what the two interpolants can differ by. The
/// tolerance: both maps interpolate the same solver fields on different nodes; with 13
/// loads the lookups' errors are h0, h_c <= 0.5 % and k_c <= 2 % (the `maps verify` bounds
/// of issue 14), and the DTE depends on k_c only through k_e = 1/(1/k_li + 1/k_c) (eq. 10),
/// where k_li is about a third of k_c: so 1 % on DTE mean and RMS, 2 % on peak-to-peak.
#[test]
fn a_run_at_300_n_m_on_the_500_n_m_map_equals_one_on_a_300_n_m_map() {
    let (c500, c300) = (config(500.0), config(300.0));
    assert_eq!(
        physics_hash(&c500),
        {
            let mut c = c500.clone();
            c.operating.pinion_torque_n_m = 123.0;
            physics_hash(&c)
        },
        "the torque is not part of the map's physics"
    );
    let (m500, m300) = (
        ContactMap::build_in_memory(&c500, None).unwrap(),
        ContactMap::build_in_memory(&c300, None).unwrap(),
    );
    for crack in [0.0, 0.7] {
        for model in [ContactModel::Tdc, ContactModel::Ddc] {
            let run = |cfg: &Config, map: &ContactMap| {
                let mut cfg = cfg.clone();
                cfg.operating.pinion_torque_n_m = 300.0;
                cfg.simulation.model = model;
                cfg.crack.severity = crack;
                Summary::of(&simulate(&cfg, Some(map), |_, _| {}).unwrap())
            };
            // the 500 N m map's configuration, run at 300 N m: no rebuild, no refusal
            let (x, y) = (run(&c500, &m500), run(&c300, &m300));
            let (mean, rms, p2p) = (
                rel(x.dte.mean, y.dte.mean),
                rel(x.dte.rms, y.dte.rms),
                rel(x.dte.peak_to_peak, y.dte.peak_to_peak),
            );
            eprintln!(
                "{model:?} crack {crack}: DTE mean {mean:.2e}, rms {rms:.2e}, p2p {p2p:.2e} \
                 (rms {:e} vs {:e} m)",
                x.dte.rms, y.dte.rms
            );
            assert!(
                mean < 1e-2 && rms < 1e-2 && p2p < 2e-2,
                "{model:?} crack {crack}: DTE mean {:e} vs {:e} ({mean:e}), rms {:e} vs {:e} \
                 ({rms:e}), p2p {:e} vs {:e} ({p2p:e})",
                x.dte.mean,
                y.dte.mean,
                x.dte.rms,
                y.dte.rms,
                x.dte.peak_to_peak,
                y.dte.peak_to_peak
            );
        }
    }
}

/// The paper's configurations keep the default map's load range: the same numbers, to the
/// bit, as 1 % and 300 % of T_p / r_bp at 500 N m (the earlier torque-scaled axis).
#[test]
fn the_shipped_configs_keep_the_default_maps_load_range() {
    for (name, text) in [
        ("paper", include_str!("../configs/paper.toml")),
        ("paper-coarse", include_str!("../configs/paper-coarse.toml")),
        (
            "paper-resonant",
            include_str!("../configs/paper-resonant.toml"),
        ),
        ("tiny", include_str!("../configs/tiny.toml")),
    ] {
        let cfg = Config::from_toml_str(text, name).unwrap();
        let f_nom = 500.0 / GearPair::from_config(&cfg).unwrap().pinion.base_m;
        assert_eq!(cfg.maps.load_min_n, 0.01 * f_nom, "{name}");
        assert_eq!(cfg.maps.load_max_n, 3.0 * f_nom, "{name}");
    }
}

#[test]
fn the_retired_fraction_keys_are_refused_naming_the_new_ones() {
    let text = include_str!("../configs/tiny.toml").replace(
        "load_min_n = 101.35026404532496",
        "load_min_fraction = 0.01",
    );
    let err = Config::from_toml_str(&text, "old.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("maps.load_min_fraction = 0.01")
            && err.contains("maps.load_min_n")
            && err.contains("old.toml"),
        "{err}"
    );
    let text = include_str!("../configs/tiny.toml")
        .replace("load_max_n = 30405.07921359749", "load_max_fraction = 3.0");
    let err = Config::from_toml_str(&text, "old.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("maps.load_max_n"), "{err}");
    // the new keys are range-checked with key, value and range
    let text = include_str!("../configs/tiny.toml")
        .replace("load_max_n = 30405.07921359749", "load_max_n = -5.0");
    let err = Config::from_toml_str(&text, "x").unwrap_err().to_string();
    assert!(
        err.contains("maps.load_max_n") && err.contains("-5") && err.contains("(0, 1e8] N"),
        "{err}"
    );
}

/// A map file of schema 1 (load axis scaled by the torque) is refused with how to rebuild.
#[test]
fn maps_of_the_torque_scaled_schema_are_refused_with_how_to_rebuild() {
    let cfg = config(500.0);
    let pair = GearPair::from_config(&cfg).unwrap();
    let map = ContactMap::empty(&cfg, &pair).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (schema, physics) in [
        (1, map.provenance.physics_toml.clone()),
        // the current schema number with the old keys in its provenance
        (
            tribogear::maps::store::SCHEMA_VERSION,
            "[maps]\nload_min_fraction = 0.01\nload_max_fraction = 3.0\n".to_string(),
        ),
    ] {
        let path = dir.path().join(format!("old-{schema}.h5"));
        let mut w = tribogear::io::h5::H5Writer::new();
        w.attr_str("/", "format", "tribogear contact map").unwrap();
        w.attr_i64("/", "schema_version", schema).unwrap();
        w.attr_str("/", "physics_toml", &physics).unwrap();
        w.write_atomic(&path).unwrap();
        let err = ContactMap::read(&path).unwrap_err();
        assert!(matches!(err, MapError::OldSchema { .. }), "{err}");
        let msg = err.to_string();
        assert!(
            msg.contains("tribogear maps build")
                && msg.contains("maps.load_min_n")
                && msg.contains(&format!("schema {schema}")),
            "{msg}"
        );
    }
}
