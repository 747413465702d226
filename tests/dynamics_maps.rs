//! The map-based models on the tiny configuration: condition indicators grow with crack
//! severity (paper figure 9), and the lubricated model's mean DTE lies below the dry one's
//! (paper section 4, figure 6). The tiny map is built in-process.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::simulate;
use tribogear::maps::store::ContactMap;
use tribogear::output::Summary;

fn tiny() -> Config {
    Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap()
}

fn run(map: &ContactMap, model: ContactModel, crack: f64) -> Summary {
    let mut cfg = tiny();
    cfg.simulation.model = model;
    cfg.crack.severity = crack;
    Summary::of(&simulate(&cfg, Some(map), |_, _| {}).unwrap())
}

#[test]
fn indicators_grow_with_crack_and_eq2_sign_check_film_lowers_the_mean_dte() {
    let map = ContactMap::build_in_memory(&tiny(), None).unwrap();
    for model in [ContactModel::Tdc, ContactModel::Ddc] {
        let s: Vec<Summary> = [0.0, 0.35, 0.7]
            .iter()
            .map(|&c| run(&map, model, c))
            .collect();
        for w in s.windows(2) {
            assert!(
                w[1].dte.kurtosis > w[0].dte.kurtosis,
                "{model:?}: {:?}",
                s.iter().map(|x| x.dte.kurtosis).collect::<Vec<_>>()
            );
            assert!(
                w[1].dte.peak_to_peak > w[0].dte.peak_to_peak,
                "{model:?} p2p"
            );
            assert!(
                w[1].x_p.kurtosis > w[0].x_p.kurtosis,
                "{model:?} x_p kurtosis"
            );
        }
    }
    let (tdc, ddc) = (
        run(&map, ContactModel::Tdc, 0.7),
        run(&map, ContactModel::Ddc, 0.7),
    );
    // eq. 2 sign check (not a finding of the paper): the film between the flanks lowers the
    // gap closure at a load, so the mean DTE drops (paper figure 6's downward shift)
    assert!(
        tdc.dte.mean < ddc.dte.mean,
        "eq. 2 sign: {tdc:?} vs {ddc:?}"
    );
    // The paper's lower TDC vibration comes with the squeeze film's damping. The quasi-static
    // squeeze damper reproduces it; the relaxing film (the default, which matches the coupled
    // transient EHL run: tests/film_relaxation.rs, `tribogear check`) damps less above ~1 kHz,
    // so its DTE RMS lies above the quasi-static one's (whether it lies below DDC's depends on
    // the assumed parameters: `tribogear sensitivity`).
    let mut qs = tiny();
    qs.dynamics.film_dynamics = tribogear::config::FilmDynamics::QuasiStatic;
    qs.simulation.model = ContactModel::Tdc;
    qs.crack.severity = 0.7;
    let tdc_qs = Summary::of(&simulate(&qs, Some(&map), |_, _| {}).unwrap());
    assert!(tdc_qs.dte.rms < ddc.dte.rms, "{tdc_qs:?} vs {ddc:?}");
    assert!(tdc_qs.dte.rms < tdc.dte.rms, "{tdc_qs:?} vs {tdc:?}");
    assert!((tdc_qs.dte.mean / tdc.dte.mean - 1.0).abs() < 1e-3);
    // lubricated friction follows the crack-dependent tooth load (paper: OLOA indicators of
    // the TDC model track the crack more strongly than DDC's constant Coulomb friction)
    let (tdc0, ddc0) = (
        run(&map, ContactModel::Tdc, 0.0),
        run(&map, ContactModel::Ddc, 0.0),
    );
    assert!(tdc.x_p.kurtosis / tdc0.x_p.kurtosis > ddc.x_p.kurtosis / ddc0.x_p.kurtosis);
}

/// A tooth load beyond the map's largest load is a typed error carrying the load, the position
/// and the map's limit (maps.clamp = false), not a silent extrapolation.
#[test]
fn pair_load_above_the_map_is_a_typed_error_with_its_numbers() {
    use tribogear::dynamics::case::{map_law, CaseSetup};
    use tribogear::dynamics::{ContactError, PairAt, PairLaw};
    let mut cfg = tiny();
    cfg.maps.clamp = false;
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let cs = CaseSetup::new(&cfg).unwrap();
    let law = map_law(&cfg, &map, cs.table.clone(), true).unwrap();
    let f_max = law.lookup.load_range_n().1;
    let at = PairAt {
        tooth: 3,
        s_m: 0.5 * (cs.pair.s_start_m + cs.pair.s_end_m),
        cracked: false,
    };
    assert!(
        law.force(at, 1e-5).unwrap().0 < f_max,
        "10 um is inside the map"
    );
    match law.force(at, 1e-3) {
        Err(ContactError::AboveMap {
            force_n,
            s_m,
            max_n,
        }) => {
            assert!(
                force_n > max_n && max_n == f_max && s_m == at.s_m,
                "{force_n} {max_n}"
            );
        }
        other => panic!("expected AboveMap, got {other:?}"),
    }
}
