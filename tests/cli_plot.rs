//! `tribogear plot <kind>`: every kind writes a valid PNG and SVG from tiny inputs (a tiny
//! map, two tiny simulate runs, a tiny sweep), built once in a temporary directory.

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::common;
use common::TINY;

fn run(args: &[&str]) -> String {
    String::from_utf8(common::run(args)).unwrap()
}

fn fails(args: &[&str]) -> String {
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

struct Inputs {
    _dir: tempfile::TempDir,
    dir: PathBuf,
    map: String,
    tdc: String,
    ddc: String,
    healthy: String,
    sweep: String,
    /// A run-up 1200 -> 2400 rpm (Hertz model, crack 70 %) under an operating profile.
    runup: String,
}

/// Map, runs and sweep table shared by the tests of this file (built once).
fn inputs() -> &'static Inputs {
    static I: OnceLock<Inputs> = OnceLock::new();
    I.get_or_init(|| {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().to_path_buf();
        let p = |n: &str| dir.join(n).to_str().unwrap().to_string();
        let (map, tdc, ddc, healthy, sweep) = (
            p("m.h5"),
            p("tdc.h5"),
            p("ddc.h5"),
            p("tdc0.h5"),
            p("sweep.csv"),
        );
        run(&["maps", "build", "--config", TINY, "--out", &map]);
        for (model, crack, out) in [
            ("tdc", "0.7", &tdc),
            ("ddc", "0.7", &ddc),
            ("tdc", "0", &healthy),
        ] {
            run(&[
                "simulate", "--config", TINY, "--maps", &map, "--model", model, "--crack", crack,
                "--out", out,
            ]);
        }
        let prof = dir.join("up.csv");
        std::fs::write(
            &prof,
            "t_s,speed_rpm,torque_n_m\n0,1200,500\n0.05,1200,500\n0.45,2400,500\n",
        )
        .unwrap();
        let runup = p("runup.h5");
        run(&[
            "simulate",
            "--config",
            TINY,
            "--model",
            "hertz",
            "--crack",
            "0.7",
            "--profile",
            prof.to_str().unwrap(),
            "--out",
            &runup,
        ]);
        run(&[
            "sweep", "--config", TINY, "--maps", &map, "--models", "ddc,tdc", "--cracks", "0,0.7",
            "--out", &sweep,
        ]);
        Inputs {
            _dir: d,
            dir,
            map,
            tdc,
            ddc,
            healthy,
            sweep,
            runup,
        }
    })
}

/// Width and height of a PNG file, after checking its signature and IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert!(b.len() > 1000, "{}: {} bytes", path.display(), b.len());
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

/// Check `stem.png` and `stem.svg` (written by an --out without extension).
fn check_both(stem: &Path, title: &str) {
    let (w, h) = png_size(&stem.with_extension("png"));
    assert!(w >= 600 && h >= 400, "{w} x {h}");
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(svg.contains("<svg"), "no <svg in {}", stem.display());
    assert!(
        svg.contains(title),
        "{}: title `{title}` not in the SVG",
        stem.display()
    );
}

/// The text elements of an SVG (their contents, trimmed).
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

/// No temporary file left next to the outputs named `stems` (only those: the other tests of
/// this file write into the same directory at the same time).
fn no_temporaries(dir: &Path, stems: &[&str]) {
    for e in std::fs::read_dir(dir).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        let ours = stems.iter().any(|s| n.starts_with(&format!("{s}.")));
        assert!(!(ours && n.contains(".tmp")), "temporary file left: {n}");
    }
}

#[test]
fn plot_timeseries_png_and_svg() {
    let i = inputs();
    let out = i.dir.join("fig6");
    let stdout = run(&[
        "plot",
        "timeseries",
        &i.ddc,
        &i.tdc,
        "--labels",
        "DDC,TDC",
        "--revolutions",
        "0.5",
        "--title",
        "Figure six DTE",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(stdout.contains("fig6.png") && stdout.contains("fig6.svg"));
    check_both(&out, "Figure six DTE");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("time (ms)") && svg.contains("µm"));
    assert!(svg.contains("DDC") && svg.contains("TDC"));
    // two runs: both curves, their difference in a panel of its own, the cracked tooth's
    // entries marked; the default title names the case they share
    assert!(svg.contains("difference DDC - TDC"), "no difference panel");
    assert!(svg.contains("crack enters"), "crack engagement not marked");
    let auto = i.dir.join("fig6auto.svg");
    run(&[
        "plot",
        "timeseries",
        &i.ddc,
        &i.tdc,
        "--out",
        auto.to_str().unwrap(),
    ]);
    let svg = std::fs::read_to_string(&auto).unwrap();
    assert!(
        svg.contains("DTE: DDC vs TDC, crack 70 %, 2400 rpm, 500 N m"),
        "case not in the title"
    );
    // per-slot signal, default title, one format by extension
    let png = i.dir.join("hc.png");
    run(&[
        "plot",
        "timeseries",
        &i.tdc,
        "--signal",
        "h_c",
        "--out",
        png.to_str().unwrap(),
    ]);
    png_size(&png);
    assert!(!i.dir.join("hc.svg").exists());
    let svg = i.dir.join("mf.svg");
    run(&[
        "plot",
        "timeseries",
        &i.tdc,
        "--signal",
        "mesh_force",
        "--out",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("mesh force") && text.contains("kN"));
    no_temporaries(&i.dir, &["fig6", "hc", "mf"]);
    // unknown signal and extension are errors naming the problem
    let e = fails(&[
        "plot",
        "timeseries",
        &i.tdc,
        "--signal",
        "nope",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(e.contains("nope") && e.contains("dte"), "{e}");
    let e = fails(&["plot", "timeseries", &i.tdc, "--out", "x.pdf"]);
    assert!(e.contains("extension"), "{e}");
}

#[test]
fn plot_spectrum_png_and_svg() {
    let i = inputs();
    let out = i.dir.join("fig7");
    run(&[
        "plot",
        "spectrum",
        &i.ddc,
        "--title",
        "Figure seven spectrum",
        "--modes",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "Figure seven spectrum");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("1fm") && svg.contains("frequency (Hz)"));
    let log = i.dir.join("fig7log");
    run(&[
        "plot",
        "spectrum",
        &i.tdc,
        "--log",
        "--fmin",
        "1000",
        "--fmax",
        "6000",
        "--out",
        log.to_str().unwrap(),
    ]);
    check_both(&log, "Spectrum of DTE");
    // the log axis in one format: powers of ten, no plain decimals or exponent forms beside
    let svg = std::fs::read_to_string(log.with_extension("svg")).unwrap();
    let texts = svg_texts(&svg);
    assert!(
        texts.iter().any(|t| t.starts_with("10⁻")),
        "no power-of-ten ticks"
    );
    let plain = |t: &String| t.parse::<f64>().is_ok_and(|v| v != 0.0 && v < 1.0);
    assert!(
        !texts.iter().any(|t| t.contains("e-") || plain(t)),
        "mixed tick formats: {texts:?}"
    );
    assert!(
        svg.contains("TDC, crack 70 %, 2400 rpm, 500 N m"),
        "case not in the title"
    );
}

/// `--width/--height/--dpi` on every kind: the PNG has the requested pixels; --dpi alone
/// scales the default size; values outside the ranges are refused naming option, value and
/// range.
#[test]
fn plot_size_options_set_the_pixels_and_are_checked() {
    let i = inputs();
    let png = i.dir.join("sized.png");
    run(&[
        "plot",
        "stiffness",
        "--config",
        TINY,
        "--samples",
        "16",
        "--width",
        "800",
        "--height",
        "500",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(png_size(&png), (800, 500));
    let png = i.dir.join("dpi.png");
    run(&[
        "plot",
        "timeseries",
        &i.tdc,
        "--dpi",
        "200",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(
        png_size(&png),
        (2000, 1240),
        "default 1000 x 620 at 200 dpi"
    );
    for (kind, file) in [
        ("spectrum", &i.tdc),
        ("overlay", &i.tdc),
        ("spectrogram", &i.runup),
        ("indicators", &i.sweep),
    ] {
        let e = fails(&["plot", kind, file, "--width", "10", "--out", "x.png"]);
        assert!(
            e.contains("--width 10") && e.contains("200") && e.contains("12000"),
            "{kind}: {e}"
        );
    }
    let e = fails(&[
        "plot", "film", "--runs", &i.tdc, "--height", "99999", "--out", "x.png",
    ]);
    assert!(e.contains("--height 99999"), "{e}");
    let e = fails(&["plot", "timeseries", &i.tdc, "--dpi", "0", "--out", "x.png"]);
    assert!(e.contains("--dpi 0") && e.contains("600"), "{e}");
}

/// `plot spectrum --order` of a run-up: the x axis in orders, mesh orders 42 and 84 marked,
/// sidebands 42 +- n (n <= 6) labelled at their peaks.
#[test]
fn plot_order_spectrum_of_a_run_up() {
    let i = inputs();
    let out = i.dir.join("orders");
    run(&[
        "plot",
        "spectrum",
        "--order",
        &i.runup,
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "Order spectrum of DTE");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("order (events per pinion revolution)"));
    let texts = svg_texts(&svg);
    let has = |t: &str| texts.iter().any(|x| x == t);
    assert!(
        has("42") && has("84"),
        "mesh orders not labelled: {texts:?}"
    );
    let sideband = (1..=6).any(|n| {
        ["42", "84", "126"]
            .iter()
            .any(|m| has(&format!("{m}+{n}")) || has(&format!("{m}-{n}")))
    });
    assert!(sideband, "no sideband labelled: {texts:?}");
    assert!(
        svg.contains("1200 → 2400 rpm"),
        "speed range not in the title"
    );
    let e = fails(&[
        "plot", "spectrum", "--order", &i.runup, "--fmax", "100", "--out", "x.png",
    ]);
    assert!(e.contains("--fmax"), "{e}");
}

/// `plot spectrogram` of a run-up: a colour map with its dB scale and the mesh frequency
/// from the run's speed; impossible windows are refused.
#[test]
fn plot_spectrogram_of_a_run_up() {
    let i = inputs();
    let out = i.dir.join("sg");
    run(&[
        "plot",
        "spectrogram",
        &i.runup,
        "--window-s",
        "0.02",
        "--overlap",
        "0.75",
        "--fmax",
        "8000",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "Spectrogram of DTE");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    for t in [
        "mesh frequency f_m = 42 n(t) / 60",
        "dB re 1 µm",
        "time (s)",
        "frequency (Hz)",
    ] {
        assert!(svg.contains(t), "{t}");
    }
    no_temporaries(&i.dir, &["sg"]);
    let e = fails(&[
        "plot",
        "spectrogram",
        &i.runup,
        "--overlap",
        "1",
        "--out",
        "x.png",
    ]);
    assert!(e.contains("--overlap 1") && e.contains("0.95"), "{e}");
    let e = fails(&[
        "plot",
        "spectrogram",
        &i.runup,
        "--window-s",
        "5",
        "--out",
        "x.png",
    ]);
    assert!(e.contains("window") && e.contains("samples"), "{e}");
}

#[test]
fn plot_stiffness_png_and_svg() {
    let i = inputs();
    let out = i.dir.join("fig4b");
    run(&[
        "plot",
        "stiffness",
        "--config",
        TINY,
        "--cracks",
        "0,0.35,0.7",
        "--samples",
        "16",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "Mesh stiffness for several crack severities");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("crack 35 %") && svg.contains("N/m"));
}

/// Figure 4(b) from runs: the mesh stiffness the integrators used and the cracked tooth's
/// load share, read from the runs' `pair_stiffness` and `ldf` datasets.
#[test]
fn plot_stiffness_from_runs() {
    let i = inputs();
    let out = i.dir.join("fig4b_runs");
    run(&[
        "plot",
        "stiffness",
        "--runs",
        &i.ddc,
        &i.tdc,
        "--labels",
        "DDC,TDC",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "dynamic runs");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("DDC") && svg.contains("TDC") && svg.contains("cracked tooth enters"));
    // a window the record does not hold is refused, naming the record's span
    let e = fails(&[
        "plot",
        "stiffness",
        "--runs",
        &i.ddc,
        "--cycles",
        "1000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        e.contains("does not hold") && e.contains("1000 mesh cycles"),
        "{e}"
    );
}

#[test]
fn plot_film_from_map_and_runs() {
    let i = inputs();
    let out = i.dir.join("fig5");
    run(&[
        "plot",
        "film",
        "--maps",
        &i.map,
        "--cracks",
        "0,0.7",
        "--title",
        "Figure five film",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "Figure five film");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("h_min") && svg.contains("DTC"));
    let runs = i.dir.join("fig5runs");
    run(&[
        "plot",
        "film",
        "--runs",
        &i.healthy,
        &i.tdc,
        "--out",
        runs.to_str().unwrap(),
    ]);
    check_both(&runs, "dynamic runs");
    let svg = std::fs::read_to_string(runs.with_extension("svg")).unwrap();
    assert!(svg.contains("crack 0 %") && svg.contains("crack 70 %"));
    let e = fails(&["plot", "film", "--out", out.to_str().unwrap()]);
    assert!(e.contains("--maps"), "{e}");
}

#[test]
fn plot_indicators_png_and_svg() {
    let i = inputs();
    let out = i.dir.join("fig9");
    run(&[
        "plot",
        "indicators",
        &i.sweep,
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "Condition indicators against crack severity");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    for t in [
        "DTE RMS",
        "x_p kurtosis",
        "TDC",
        "DDC",
        "crack severity (%)",
    ] {
        assert!(svg.contains(t), "{t}");
    }
}

#[test]
fn plot_overlay_of_two_runs() {
    let i = inputs();
    let out = i.dir.join("overlay");
    run(&[
        "plot",
        "overlay",
        &i.ddc,
        &i.tdc,
        "--labels",
        "dry,lubricated",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_both(&out, "dry vs lubricated");
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.contains("difference dry - lubricated"));
    // a simulate output has no surrogate/coupled groups
    let e = fails(&["plot", "overlay", &i.tdc, "--out", out.to_str().unwrap()]);
    assert!(e.contains("surrogate"), "{e}");
}
