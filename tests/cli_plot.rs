//! `tribogear plot <kind>`: every kind writes a valid PNG and SVG from tiny inputs (a tiny
//! map, two tiny simulate runs, a tiny sweep), built once in a temporary directory.

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

mod common;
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
