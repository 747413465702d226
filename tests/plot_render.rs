//! The drawing layer on plain data: formats by extension, gaps, log axes, markers, errors.

use std::path::Path;
use tribogear::plot::{
    self, figure, line_chart, render_as, Figure, Format, LineChart, Marker, PlotError, Series,
    SeriesStyle,
};

fn png_dims(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

fn chart() -> LineChart {
    let x: Vec<f64> = (0..500).map(|i| i as f64 * 0.01).collect();
    let mut y: Vec<f64> = x.iter().map(|v| 2.0 + v.sin()).collect();
    y[100] = f64::NAN; // a gap
    LineChart {
        title: "Plain data chart".into(),
        x_label: "time (ms)".into(),
        y_label: "DTE (µm)".into(),
        series: vec![
            Series::line("first", x.clone(), y),
            Series::line(
                "second",
                x.clone(),
                x.iter().map(|v| 2.0 + v.cos()).collect(),
            )
            .with_style(SeriesStyle::Dashed),
            Series::line("points", vec![1.0, 2.0, 3.0], vec![1.5, 2.5, 2.0])
                .with_style(SeriesStyle::LinePoints),
        ],
        markers: vec![Marker::line(2.5, "marker label")],
        ..Default::default()
    }
}

#[test]
fn line_chart_writes_png_and_svg_by_extension() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("sub/chart");
    let written = line_chart(&chart(), &stem).unwrap();
    assert_eq!(written.len(), 2);
    assert_eq!(png_dims(&stem.with_extension("png")), (1000, 620));
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    for t in [
        "<svg",
        "Plain data chart",
        "DTE (µm)",
        "marker label",
        "second",
    ] {
        assert!(svg.contains(t), "{t}");
    }
    // explicit format, own size; no temporary files left
    let mut fig = Figure::grid("Two panels", vec![chart(), chart()], 2);
    fig.size = (900, 400);
    let png = dir.path().join("two.png");
    render_as(&fig, &png, Format::Png).unwrap();
    assert_eq!(png_dims(&png), (900, 400));
    for e in std::fs::read_dir(dir.path()).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!n.contains("tmp"), "{n}");
    }
}

#[test]
fn log_axis_skips_non_positive_values() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = chart();
    c.log_y = true;
    c.series[0].y[0] = 0.0;
    c.series[0].y[1] = -1.0;
    let out = dir.path().join("log.svg");
    figure(&Figure::grid("Log axis", vec![c], 1), &out).unwrap();
    assert!(std::fs::read_to_string(&out).unwrap().contains("Log axis"));
}

#[test]
fn bad_inputs_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = chart();
    c.series[0].y.pop();
    let e = line_chart(&c, &dir.path().join("a.png")).unwrap_err();
    assert!(matches!(e, PlotError::Data(_)), "{e}");
    assert!(e.to_string().contains("first"));
    let empty = LineChart {
        series: vec![Series::line("nan", vec![0.0], vec![f64::NAN])],
        ..Default::default()
    };
    assert!(line_chart(&empty, &dir.path().join("b.png")).is_err());
    let e = line_chart(&chart(), &dir.path().join("c.jpg")).unwrap_err();
    assert!(matches!(e, PlotError::Extension { .. }), "{e}");
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    let _ = plot::Figure::grid("", vec![], 1); // an empty figure is constructible ...
    assert!(figure(
        &plot::Figure::grid("", vec![], 1),
        &dir.path().join("d.svg")
    )
    .is_err());
}
