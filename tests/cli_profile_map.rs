//! A run that would leave its map is refused before any map is built or any step is taken,
//! naming the time, the quantity and the valid range (src/dynamics/profile.rs `fit_map`,
//! src/cli/maps.rs `load_or_build_map`); with `maps.clamp` a torque above the map is a warning
//! and the run goes on.

use crate::common;

use assert_cmd::Command;
use std::time::Instant;

/// Run in `dir`, where the configs' default maps (`maps/NAME-HASH.h5`) do not exist.
fn output(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::cargo_bin("tribogear")
        .unwrap()
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The tiny config with its map folder in `dir` (so no map exists) and edits.
fn config_in(dir: &std::path::Path, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(common::TINY).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    write(dir, "tiny.toml", &text)
}

/// `simulate --config CFG [extra] --model ddc --profile PROF --out RUN` in `dir`.
fn simulate_ddc_profile(
    dir: &std::path::Path,
    cfg: &str,
    extra: &[&str],
    prof: &str,
    run: &std::path::Path,
) -> std::process::Output {
    let mut args = vec!["simulate", "--config", cfg];
    args.extend_from_slice(extra);
    args.extend_from_slice(&[
        "--model",
        "ddc",
        "--profile",
        prof,
        "--out",
        run.to_str().unwrap(),
    ]);
    output(dir, &args)
}

#[test]
fn a_speed_outside_the_map_to_be_built_is_refused_before_building() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config_in(dir.path(), &[]);
    let maps = dir.path().join("maps");
    let t0 = Instant::now();
    // the map does not exist: the default one would be built, but 7000 rpm is off its axis
    let out = output(
        dir.path(),
        &["simulate", "--config", &cfg, "--speed", "7000"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("7000") && err.contains("maps.speeds_rpm") && err.contains("2400"),
        "{err}"
    );
    assert!(!err.contains("building"), "no build started: {err}");
    assert!(t0.elapsed().as_secs_f64() < 20.0);
    assert!(!maps.exists());
}

#[test]
fn a_profile_outside_the_map_speeds_is_refused_naming_time_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config_in(dir.path(), &[]);
    let prof = write(
        dir.path(),
        "p.csv",
        "t_s,speed_rpm,torque_n_m\n0,2400,500\n0.01,2400,500\n0.02,3000,500\n",
    );
    let out = output(
        dir.path(),
        &["simulate", "--config", &cfg, "--profile", &prof],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("t = 0.02 s")
            && err.contains("pinion speed (rpm) = 3000")
            && err.contains("[2400, 2400] rpm"),
        "{err}"
    );
    assert!(!err.contains("building"), "no build started: {err}");
    // the dry contact does not depend on speed: DDC runs the same profile on that map
    let run = dir.path().join("ddc.h5");
    let out = simulate_ddc_profile(dir.path(), &cfg, &[], &prof, &run);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(run.exists());
}

#[test]
fn a_profile_torque_above_the_map_is_refused_or_clamped_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    // tiny's largest load is 30405 N; r_bp = 49.3 mm: 1600 N m puts 32.4 kN on the teeth
    let prof = write(
        dir.path(),
        "p.csv",
        "t_s,speed_rpm,torque_n_m\n0,2400,500\n0.004,2400,1600\n0.008,2400,500\n",
    );
    let strict = config_in(dir.path(), &[("clamp = true", "clamp = false")]);
    let out = output(
        dir.path(),
        &[
            "simulate",
            "--config",
            &strict,
            "--model",
            "ddc",
            "--profile",
            &prof,
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "refused without maps.clamp");
    assert!(
        err.contains("t = 0.004 s")
            && err.contains("pinion torque (N m) = 1600")
            && err.contains("maps.clamp"),
        "{err}"
    );
    let clamped = config_in(dir.path(), &[]);
    let cfg = tribogear::config::Config::from_toml_str(
        &std::fs::read_to_string(&clamped).unwrap(),
        "tiny.toml",
    )
    .unwrap();
    assert!(cfg.maps.clamp);
    let map = dir.path().join("map.h5");
    tribogear::maps::store::ContactMap::build_in_memory(&cfg, None)
        .unwrap()
        .write(&map)
        .unwrap();
    let run = dir.path().join("run.h5");
    let maps = ["--maps", map.to_str().unwrap()];
    let out = simulate_ddc_profile(dir.path(), &clamped, &maps, &prof, &run);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("warning") && err.contains("t = 0.004 s") && err.contains("clamped"),
        "{err}"
    );
    assert!(run.exists());
}
