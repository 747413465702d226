//! The light-load film, where eq. 2's onset film comes from (Moes M < 5; the pair laws'
//! onset force of 30 N is M = 0.02 at the pitch point), against an independent closed form:
//! Martin's rigid-isoviscous line contact (H. M. Martin, "Lubrication of gear teeth",
//! Engineering 102, 1916; as given in B. J. Hamrock, "Fundamentals of Fluid Film
//! Lubrication", NASA RP-1255, 1991, ch. 18): a fully flooded rigid cylinder of radius R on a
//! plane, entrainment speed u_e = (u_1 + u_2)/2, load w per unit width carries
//! w = 4.8964 eta0 u_e R / h_c (Reynolds cavitation condition). The solver is elastic,
//! piezoviscous and compressible; at these loads the pressure (a few MPa) leaves all three
//! negligible, so it must meet Martin's film to within a few per cent.

use crate::common;
use common::run;

fn film(args: &[&str]) -> (f64, f64, f64, f64) {
    let mut a = vec!["ehl", "--json"];
    a.extend_from_slice(args);
    let v: serde_json::Value = serde_json::from_slice(&run(&a)).unwrap();
    let g = |k: &str| v[k].as_f64().unwrap();
    (g("h_c_m"), g("r_eq_m"), g("u_entrain_m_s"), g("force_n"))
}

/// Martin's central (= minimum) film (m) of the paper's face width 30 mm and eta0 = 0.1135 Pa s
/// (Table 1).
fn martin(r_m: f64, u_e: f64, force_n: f64) -> f64 {
    4.8964 * 0.1135 * u_e * r_m / (force_n / 30e-3)
}

#[test]
fn light_load_film_meets_the_rigid_isoviscous_solution() {
    // (load N, position, extra flags, tolerance): measured 0.9 %, 0.3 %, 2.4 % (100 N: the
    // pressure-viscosity effect starts, L = 20), and 0.9 % with the paper's full lubricant
    for (load, pos, flags, tol) in [
        (
            "30",
            "pitch",
            &["--newtonian", "--barus", "--incompressible"][..],
            0.02,
        ),
        (
            "30",
            "11.3",
            &["--newtonian", "--barus", "--incompressible"][..],
            0.02,
        ),
        (
            "100",
            "pitch",
            &["--newtonian", "--barus", "--incompressible"][..],
            0.04,
        ),
        ("30", "pitch", &[][..], 0.02),
    ] {
        let mut a = vec!["--load", load, "--position", pos];
        a.extend_from_slice(flags);
        let (h, r, u, f) = film(&a);
        let m = martin(r, u, f);
        assert!(
            (h / m - 1.0).abs() < tol,
            "{load} N at {pos} {flags:?}: h_c {h:e} m vs Martin {m:e} m"
        );
    }
}
