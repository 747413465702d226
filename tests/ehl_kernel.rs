//! DC-FFT elastic deformation (paper eq. 15; Liu, Wang & Liu 2000) against direct summation and
//! against the Hertz solution.

use std::f64::consts::PI;
use tribogear::ehl::kernel::{deflection_m, strip_log_integral, ElasticKernel};
use tribogear::ehl::reference;

/// docs/physics.md section 5: A(k) = (k+1/2)(ln|k+1/2|-1) - (k-1/2)(ln|k-1/2|-1) is the integral of
/// ln|s| over [k-1/2, k+1/2]; check against a fine midpoint quadrature.
#[test]
fn strip_integral_matches_quadrature() {
    for k in [0.0f64, 1.0, 2.0, 7.0, 100.0] {
        let m = 200_000;
        let mut s = 0.0;
        for j in 0..m {
            let x = k - 0.5 + (j as f64 + 0.5) / m as f64;
            s += x.abs().ln() / m as f64;
        }
        let a = strip_log_integral(k);
        // the k = 0 integrand is singular: midpoint error ~ ln(m)/m
        let tol = if k == 0.0 { 1e-4 } else { 1e-9 };
        assert!((a - s).abs() < tol, "k {k}: {a} vs {s}");
    }
}

/// DC-FFT product equals the O(N^2) direct sum to round-off, for several sizes (including
/// non powers of two) and a rough pressure.
#[test]
fn dcfft_equals_direct_sum() {
    for n in [17usize, 256, 1000, 1025] {
        let mut k = ElasticKernel::new(n, 1e-6, 2e-3);
        let p: Vec<f64> = (0..n)
            .map(|i| 1e9 * ((i as f64 * 0.37).sin().abs() + (i % 7) as f64 * 0.1))
            .collect();
        let mut a = vec![0.0; n];
        let mut b = vec![0.0; n];
        k.convolve(&p, &mut a);
        k.convolve_direct(&p, &mut b);
        let scale = b.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for i in 0..n {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * scale,
                "n {n} i {i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }
}

/// Deflection of the Hertz pressure p_h sqrt(1 - x^2/b^2): inside |x| < b the deformed gap
/// x^2/2R - v(x) is flat (that is the Hertz solution); outside it grows. Hertz: b = sqrt(8wR/(pi E')),
/// p_h = 2w/(pi b) with E' = E/(1-nu^2) (docs/physics.md section 5).
#[test]
fn hertz_pressure_gives_flat_gap() {
    let e = 210e9 / (1.0 - 0.3f64 * 0.3);
    let r = 12.064e-3;
    let w = 10135.0 / 0.03;
    let b = reference::hertz_half_width(w, r, e);
    let ph = reference::hertz_pressure(w, r, e);
    let n = 4001;
    let x0 = -2.0 * b;
    let dx = 4.0 * b / (n - 1) as f64;
    let x: Vec<f64> = (0..n).map(|i| x0 + i as f64 * dx).collect();
    let p: Vec<f64> = x
        .iter()
        .map(|x| {
            if x.abs() < b {
                ph * (1.0 - x * x / (b * b)).sqrt()
            } else {
                0.0
            }
        })
        .collect();
    let v = deflection_m(&p, dx, 2e-3, e);
    let gap: Vec<f64> = x
        .iter()
        .zip(v.iter())
        .map(|(x, v)| x * x / (2.0 * r) - v)
        .collect();
    let ic = n / 2;
    let g0 = gap[ic];
    // flat inside (excluding the cells at the edges, where the discrete pressure is rough)
    let span = x
        .iter()
        .zip(gap.iter())
        .filter(|(x, _)| x.abs() < 0.95 * b)
        .map(|(_, g)| (g - g0).abs())
        .fold(0.0, f64::max);
    let x2r = b * b / (2.0 * r); // magnitude of the rigid gap change over the contact
    assert!(span < 2e-3 * x2r, "gap variation {span:e} vs rigid {x2r:e}");
    // outside the gap opens
    assert!(gap[0] - g0 > 0.3 * x2r);
    assert!(gap[n - 1] - g0 > 0.3 * x2r);
    // centre: the gap -h0 + x^2/2R - v vanishes in contact, so h0 = -v(0); closed form
    // h0 = (4w/(pi E'))(ln(2 x0/b) + 1/2) (from int sqrt(b^2-s^2) ln|s| ds = (pi b^2/2)(ln(b/2) - 1/2))
    let h0 = reference::dry_approach_m(w, r, e, 2e-3);
    assert!(
        (-v[ic] - h0).abs() < 2e-3 * h0,
        "-v(0) {} vs {}",
        -v[ic],
        h0
    );
    let _ = PI;
}
