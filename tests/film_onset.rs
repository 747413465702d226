//! Eqs. 2 and 12 per tooth pair (src/dynamics/laws.rs, `MapLaw`): each pair closes its own
//! gap g = eps_d - b by F / k_li + h0(F) with its own absolute film approach, and starts to
//! carry load at its own onset. No result may depend on where the map's load axis starts
//! (a grid edge) and results must converge as the onset force (a regularisation of the
//! hydrodynamic tail) goes to zero.

use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::{map_law, simulate, static_sharing, CaseSetup};
use tribogear::dynamics::PairLaw;
use tribogear::maps::store::ContactMap;
use tribogear::output::Summary;

/// The tiny test configuration with a load axis fine enough for 0.3 % (13 loads instead of
/// 7: cells of ratio 1.6 in load, not 2.6) and a given lightest load, as a fraction of the
/// nominal single-pair force T_p / r_bp (`maps.load_min_n` is in N).
fn config(load_min_fraction: f64) -> Config {
    let mut cfg = Config::from_toml_str(include_str!("../configs/tiny.toml"), "tiny.toml").unwrap();
    cfg.maps.load_points = 13;
    let f_nom = cfg.operating.pinion_torque_n_m
        / tribogear::geometry::GearPair::from_config(&cfg)
            .unwrap()
            .pinion
            .base_m;
    cfg.maps.load_min_n = load_min_fraction * f_nom;
    cfg.maps.crack_severities = vec![0.0, 0.7];
    cfg
}

fn run(cfg: &Config, map: &ContactMap, model: ContactModel, crack: f64) -> Summary {
    let mut cfg = cfg.clone();
    cfg.simulation.model = model;
    cfg.crack.severity = crack;
    Summary::of(&simulate(&cfg, Some(map), |_, _| {}).unwrap())
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The issue this fixes (tracker issue 12): with one shared film limit taken at the map's
/// lightest load and each pair's approach re-zeroed there, moving that load from 1 % to 5 %
/// of the nominal tooth force moved the paper case's TDC DTE RMS by 6 %. Now both maps give
/// the same answer within 0.3 % (RMS, peak-to-peak, mean), healthy and cracked.
#[test]
fn tdc_does_not_depend_on_where_the_map_load_axis_starts() {
    let (a, b) = (config(0.01), config(0.05));
    let (ma, mb) = (
        ContactMap::build_in_memory(&a, None).unwrap(),
        ContactMap::build_in_memory(&b, None).unwrap(),
    );
    for crack in [0.0, 0.7] {
        for model in [ContactModel::Tdc, ContactModel::Ddc] {
            let (x, y) = (run(&a, &ma, model, crack), run(&b, &mb, model, crack));
            let (rms, p2p, mean) = (
                rel(y.dte.rms, x.dte.rms),
                rel(y.dte.peak_to_peak, x.dte.peak_to_peak),
                rel(y.dte.mean, x.dte.mean),
            );
            assert!(
                rms < 3e-3 && p2p < 3e-3 && mean < 3e-3,
                "{model:?} crack {crack}: DTE rms {:e} vs {:e} ({rms:e}), p2p {:e} vs {:e} \
                 ({p2p:e}), mean {:e} vs {:e} ({mean:e})",
                x.dte.rms,
                y.dte.rms,
                x.dte.peak_to_peak,
                y.dte.peak_to_peak,
                x.dte.mean,
                y.dte.mean
            );
        }
    }
}

/// The onset force is a regularisation: halving it (60 N -> 30 N, 0.6 % -> 0.3 % of the
/// nominal tooth force; at 15 N the onset film would exceed the backlash at the end of the
/// path) moves the TDC indicators by less than 0.1 %.
#[test]
fn results_converge_as_the_onset_force_goes_to_zero() {
    let cfg = config(0.01);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let mut cfg = cfg;
    cfg.dynamics.contact_onset_force_n = 60.0;
    let mut half = cfg.clone();
    half.dynamics.contact_onset_force_n = 30.0;
    for crack in [0.0, 0.7] {
        let (x, y) = (
            run(&cfg, &map, ContactModel::Tdc, crack),
            run(&half, &map, ContactModel::Tdc, crack),
        );
        for (name, p, q) in [
            ("rms", x.dte.rms, y.dte.rms),
            ("p2p", x.dte.peak_to_peak, y.dte.peak_to_peak),
            ("mean", x.dte.mean, y.dte.mean),
            ("kurtosis", x.dte.kurtosis, y.dte.kurtosis),
        ] {
            assert!(rel(q, p) < 1e-3, "crack {crack} {name}: {p:e} vs {q:e}");
        }
    }
}

/// Deformation coordination per pair (eq. 12): at static load sharing in double contact,
/// each pair's deflection, read back from the law the time loop uses, equals its own
/// F / k_li + h0(F) + D, with h0 from the map lookup (an independent interpolation: Hermite
/// in ln F over the map's nodes, not the law's inverse Hermite in delta). With one shared
/// film datum (the old convention) the two pairs' residuals differed by the difference of
/// their light-load films, microns.
#[test]
fn each_pair_obeys_its_own_deformation_coordination() {
    // 17 positions: the law blends its per-node laws at a fixed deflection, the lookup h0 at a
    // fixed force; the two agree to second order in the position cell
    let mut cfg = config(0.01);
    cfg.maps.position_points = 17;
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let mut c7 = cfg.clone();
    c7.crack.severity = 0.7;
    let cs = CaseSetup::new(&c7).unwrap();
    let law = map_law(&c7, &map, cs.table.clone(), true).unwrap();
    let pair = &cs.pair;
    let f_total = c7.operating.pinion_torque_n_m / pair.pinion.base_m;
    let d = law.gap_datum_m();
    assert!(d > 1e-6, "a lubricated law has a film allowance: {d:e}");
    let mut checked = 0;
    for i in 0..40 {
        // angles across a mesh period; keep those in double contact
        let theta = (i as f64 + 0.37) / 40.0 * std::f64::consts::TAU / pair.pinion.teeth as f64;
        let pairs = pair.pairs_in_contact(theta);
        if pairs.iter().flatten().count() < 2 {
            continue;
        }
        let shares = static_sharing(pair, &law, Some(0), theta, f_total).unwrap();
        // the common mesh deflection, from the sum of the pair forces by bisection on law
        let mut residuals = Vec::new();
        for (p, &(f, k)) in pairs.iter().zip(shares.iter()) {
            let Some(p) = p else { continue };
            let cracked = p.pinion_tooth == 0;
            assert!(f > 0.0 && k > 0.0);
            // the deflection at which this pair's law gives f (inverse by bisection)
            let (mut lo, mut hi) = (0.0, 1e-3);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let at = tribogear::dynamics::PairAt {
                    tooth: p.pinion_tooth,
                    s_m: p.s_m,
                    cracked,
                };
                if law.force(at, mid).unwrap().0 < f {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let delta = 0.5 * (lo + hi);
            let k_li = cs.table.k_li_n_per_m(p.s_m, cracked);
            let h0 = law.lookup.sample(f, p.s_m).unwrap().h0_m;
            residuals.push((delta - d - f / k_li - h0, delta, f / k_li));
        }
        // both pairs at one mesh deflection
        assert!(
            (residuals[0].1 - residuals[1].1).abs() < 1e-12,
            "{residuals:?}"
        );
        for (r, _, flex) in &residuals {
            // within 0.5 % of the structural deflection F / k_li (~20 um): the law blends its
            // per-node laws at a fixed deflection (with the table's k_li(s) put in between
            // them), the check uses the lookup's h0 at a fixed force, second order in the
            // position cell apart. Measured: -3.9e-3 to 4e-5 of F / k_li; with the nodes'
            // k_li carried linearly between them (before tests/law_structure.rs),
            // -6.9e-3 to 7.4e-3
            assert!(
                r.abs() < 0.005 * flex,
                "theta {theta}: residual {r:e} m, F/k_li {flex:e}"
            );
        }
        // the pairs' residuals agree within 0.2 um; the old shared datum set them apart by
        // the difference of the pairs' light-load films (about 3 um one base pitch apart)
        assert!(
            (residuals[0].0 - residuals[1].0).abs() < 2e-7,
            "{residuals:?}"
        );
        checked += 1;
    }
    assert!(checked >= 5, "{checked} double-contact angles");
}

/// Eq. 2's h_c^max per pair is its film gap at the onset force: close to the map's (or the
/// Moes-continued) central film there, larger toward the end of the path (entrainment speed
/// and radius of curvature grow along it), and a few tens of microns for the paper pair at
/// 30 N (rigid-isoviscous: about 11 um at 101 N, h ~ 1/F, so ~38 um).
#[test]
fn onset_gap_is_each_pairs_light_load_film() {
    let cfg = config(0.01);
    let map = ContactMap::build_in_memory(&cfg, None).unwrap();
    let cs = CaseSetup::new(&cfg).unwrap();
    let law = map_law(&cfg, &map, cs.table.clone(), true).unwrap();
    let (sa, se) = (cs.pair.s_start_m, cs.pair.s_end_m);
    let g_start = law.film_onset_gap_m(sa, false);
    let g_end = law.film_onset_gap_m(se, false);
    assert!(g_end > 1.2 * g_start, "{g_start:e} {g_end:e}");
    assert!(
        (1e-5..8e-5).contains(&g_start) && (1e-5..1e-4).contains(&g_end),
        "{g_start:e} {g_end:e}"
    );
    // the largest onset gap is the law's film allowance D
    assert!(law.gap_datum_m() >= g_end * (1.0 - 1e-12));
    // DDC: a dry pair starts at zero gap (to the ramp's few nanometres)
    let dry = map_law(&cfg, &map, cs.table.clone(), false).unwrap();
    assert_eq!(dry.gap_datum_m(), 0.0);
    assert!(dry.film_onset_gap_m(sa, false).abs() < 1e-8);
}
