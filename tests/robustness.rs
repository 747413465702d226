//! Failure behaviour (issue 13): bad maps, values and command lines are refused with a
//! message naming what is wrong; inputs are never overwritten; interrupted builds keep their
//! work. Fault injection on the tiny configuration's map, edited in memory or on disk.

use crate::common;
use assert_cmd::Command;
use common::{run, TINY};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use tribogear::config::Config;
use tribogear::maps::build::{LubricatedPoint, PointResult};
use tribogear::maps::store::{ContactMap, MapError};

fn tiny_text() -> String {
    std::fs::read_to_string(TINY).unwrap()
}

fn tiny() -> Config {
    Config::from_toml_str(&tiny_text(), "tiny.toml").unwrap()
}

/// The tiny map, solved once per test binary.
fn tiny_map() -> &'static ContactMap {
    static MAP: OnceLock<ContactMap> = OnceLock::new();
    MAP.get_or_init(|| ContactMap::build_in_memory(&tiny(), None).unwrap())
}

/// A complete tiny map file in `dir`.
fn map_file(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    tiny_map().write(&p).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Run `tribogear args`, expect failure, return (exit code, stderr).
fn fails(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{args:?} succeeded: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    (out.status.code(), err)
}

/// Run `tribogear args`, expect success, return stderr.
fn stderr_of(args: &[&str]) -> String {
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?}: {err}");
    err
}

/// `simulate` the tiny case over the map `map` into the run file `out`.
fn simulate_to(map: &Path, out: &Path) {
    run(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        s(map),
        "--out",
        s(out),
    ]);
}

/// The tiny configuration with `key = old` replaced by `key = new` (whole line).
fn tiny_with(edits: &[(&str, &str)]) -> String {
    let mut text = tiny_text();
    for (key, value) in edits {
        let start = text
            .lines()
            .find(|l| l.starts_with(&format!("{key} =")))
            .unwrap_or_else(|| panic!("tiny.toml has no key {key}"))
            .to_string();
        text = text.replace(&start, &format!("{key} = {value}"));
    }
    text
}

fn config_error(edits: &[(&str, &str)]) -> String {
    Config::from_toml_str(&tiny_with(edits), "edited.toml")
        .unwrap_err()
        .to_string()
}

// ------------------------------------------------------------------------------------------
// configuration
// ------------------------------------------------------------------------------------------

#[test]
fn every_maps_and_simulation_key_is_range_checked() {
    for (key, value, named) in [
        ("position_points", "0", "maps.position_points"),
        ("position_points", "1", "maps.position_points"),
        ("load_points", "0", "maps.load_points"),
        ("speeds_rpm", "[]", "maps.speeds_rpm"),
        ("speeds_rpm", "[2400.0, 1000.0]", "maps.speeds_rpm[1]"),
        (
            "crack_severities",
            "[-0.1, 0.5]",
            "maps.crack_severities[0]",
        ),
        (
            "crack_severities",
            "[0.0, 0.7, 0.35]",
            "maps.crack_severities[2]",
        ),
        ("crack_severities", "[0.0, 1.0]", "maps.crack_severities[1]"),
        ("load_min_n", "5e4", "maps.load_min_n"),
        ("load_min_n", "0.0", "maps.load_min_n"),
        ("load_max_n", "-1.0", "maps.load_max_n"),
        ("position_margin_m", "-1e-3", "maps.position_margin_m"),
        ("steps_per_mesh", "1", "simulation.steps_per_mesh"),
        ("steps_per_mesh", "0", "simulation.steps_per_mesh"),
        ("revolutions", "0.0", "simulation.revolutions"),
        ("revolutions", "-3.0", "simulation.revolutions"),
        ("revolutions", "nan", "simulation.revolutions"),
        (
            "transient_revolutions",
            "-1.0",
            "simulation.transient_revolutions",
        ),
        ("pinion_torque_n_m", "0.0", "operating.pinion_torque_n_m"),
    ] {
        let err = config_error(&[(key, value)]);
        assert!(err.contains(named), "{key} = {value}: {err}");
    }
    // the documented minimum itself is accepted
    let min = tribogear::config::MIN_STEPS_PER_MESH.to_string();
    Config::from_toml_str(&tiny_with(&[("steps_per_mesh", &min)]), "x").unwrap();
}

#[test]
fn a_huge_junk_config_line_is_not_echoed_whole() {
    let junk = format!("junk = \"{}\"\n", "x".repeat(10_000_000));
    let err = Config::from_toml_str(&junk, "junk.toml")
        .unwrap_err()
        .to_string();
    assert!(err.len() < 2000, "{} bytes echoed", err.len());
    assert!(err.contains("more characters"), "{err}");
}

// ------------------------------------------------------------------------------------------
// maps: validation and checksums at open
// ------------------------------------------------------------------------------------------

#[test]
fn a_nan_at_a_solved_point_is_refused_naming_file_dataset_and_index() {
    let dir = tempfile::tempdir().unwrap();
    for (what, index) in [("tdc/h0", 17), ("ddc/h0", 3), ("tdc/squeeze_damping", 30)] {
        let mut m = tiny_map().clone();
        match what {
            "tdc/h0" => m.tdc[0][index] = f64::NAN,
            "ddc/h0" => m.ddc[0][index] = f64::NAN,
            _ => m.tdc[7][index] = f64::NAN,
        }
        let p = dir.path().join("nan.h5");
        m.write(&p).unwrap(); // fresh checksums: only the validation can catch it
        let err = ContactMap::read(&p).unwrap_err();
        assert!(matches!(err, MapError::Invalid { .. }), "{err}");
        let e = err.to_string();
        assert!(
            e.contains("nan.h5") && e.contains(what) && e.contains(&format!("index {index}")),
            "{e}"
        );
    }
    // a NaN where the point failed (ok = 0) is what a failed point holds: accepted as a map,
    // refused for use as incomplete
    let mut m = tiny_map().clone();
    m.tdc[0][5] = f64::NAN;
    m.tdc_ok[5] = 0;
    m.failures.push((5, "lubricated: injected".into()));
    let p = dir.path().join("failed.h5");
    m.write(&p).unwrap();
    let back = ContactMap::read(&p).unwrap();
    assert!(back.require_complete().is_err());
}

#[test]
fn axes_that_do_not_increase_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut m = tiny_map().clone();
    m.grid.loads_n.swap(2, 3);
    let p = dir.path().join("axes.h5");
    m.write(&p).unwrap();
    let e = ContactMap::read(&p).unwrap_err().to_string();
    assert!(e.contains("axes/load") && e.contains("index 3"), "{e}");
}

/// Flip the lowest mantissa bit of the (unique) stored bytes of `value` in file `p`.
fn flip_bit_of(p: &Path, value: f64) {
    let mut bytes = std::fs::read(p).unwrap();
    let needle = value.to_le_bytes();
    let hits: Vec<usize> = (0..bytes.len() - 8)
        .filter(|&i| bytes[i..i + 8] == needle)
        .collect();
    assert_eq!(hits.len(), 1, "the value's bytes are unique in the file");
    bytes[hits[0]] ^= 1;
    std::fs::write(p, bytes).unwrap();
}

#[test]
fn one_flipped_bit_fails_the_checksum_unless_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "flip.h5");
    ContactMap::read(&p).unwrap();
    flip_bit_of(&p, tiny_map().tdc[1][9]); // tdc/compliance
    let err = ContactMap::read(&p).unwrap_err();
    assert!(matches!(err, MapError::Checksum { .. }), "{err}");
    let e = err.to_string();
    assert!(e.contains("flip.h5") && e.contains("tdc/compliance"), "{e}");
    // skipping the checksum opens it (the value is finite, so the validation passes)
    let m = ContactMap::read_with(&p, false).unwrap();
    assert_ne!(m.tdc[1][9], tiny_map().tdc[1][9]);
    // the same from the command line
    let (_, err) = fails(&["maps", "info", s(&p)]);
    assert!(err.contains("tdc/compliance"), "{err}");
    run(&["maps", "info", "--skip-map-checksums", s(&p)]);
}

#[test]
fn a_solution_that_is_not_finite_is_a_failed_point() {
    let mut m = ContactMap::empty(
        &tiny(),
        &tribogear::geometry::GearPair::from_config(&tiny()).unwrap(),
    )
    .unwrap();
    let good = LubricatedPoint {
        h0_m: 1e-6,
        compliance_m_per_n: 1e-10,
        h_c_m: 1e-7,
        h_min_m: 1e-7,
        h_c_upper_m: 1e-7,
        mu: 0.03,
        p_max_pa: 1e9,
        squeeze_damping_n_s_per_m: 1e4,
        dynamic_compliance_m_per_n: 1e-10,
        residual_p: 1e-6,
        residual_w: 1e-6,
        iterations: 10,
    };
    m.insert(&PointResult {
        index: 0,
        lubricated: Ok(good),
        dry: None,
    });
    assert_eq!(m.tdc_ok[0], 1);
    m.insert(&PointResult {
        index: 1,
        lubricated: Ok(LubricatedPoint {
            h_c_m: f64::NAN,
            ..good
        }),
        dry: None,
    });
    assert_eq!((m.done[1], m.tdc_ok[1]), (1, 0), "done, but failed");
    assert!(m.failures[0].1.contains("h_c"), "{:?}", m.failures);
    assert!(
        m.tdc[2][1].is_nan(),
        "nothing of the bad solution is stored"
    );
}

#[test]
fn simulate_verify_and_check_refuse_a_nan_map_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut m = tiny_map().clone();
    for v in m.tdc[0].iter_mut() {
        *v = f64::NAN; // the case: all of tdc/h0
    }
    let p = dir.path().join("allnan.h5");
    m.write(&p).unwrap();
    for cmd in [
        vec!["simulate", "--config", TINY, "--maps", s(&p)],
        vec![
            "maps",
            "verify",
            "--config",
            TINY,
            "--maps",
            s(&p),
            "--samples",
            "2",
        ],
        vec!["check", "--config", TINY, "--maps", s(&p), "--cycles", "1"],
    ] {
        let (_, err) = fails(&cmd);
        assert!(
            err.contains("allnan.h5") && err.contains("tdc/h0") && err.contains("index 0"),
            "{cmd:?}: {err}"
        );
    }
}

#[test]
fn a_nan_in_a_checkpoint_is_solved_again_not_carried_into_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.h5");
    let mut m = tiny_map().clone();
    m.tdc[0][4] = f64::NAN;
    m.write(&dir.path().join("m.h5.ckpt")).unwrap();
    let err = stderr_of(&["maps", "build", "--config", TINY, "--out", s(&out)]);
    assert!(
        err.contains("ignoring checkpoint") && err.contains("tdc/h0"),
        "{err}"
    );
    let built = ContactMap::read(&out).unwrap();
    built.require_complete().unwrap();
    assert_eq!(built.tdc[0][4], tiny_map().tdc[0][4]);
}

// ------------------------------------------------------------------------------------------
// command-line numbers
// ------------------------------------------------------------------------------------------

#[test]
fn zero_negative_and_nan_windows_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    for (opt, v) in [
        ("--duration", "0"),
        ("--duration", "-1"),
        ("--duration", "nan"),
        ("--revolutions", "0"),
        ("--revolutions", "-3"),
    ] {
        let (_, err) = fails(&["simulate", "--config", TINY, "--maps", s(&p), opt, v]);
        assert!(err.contains(opt) && err.contains("> 0"), "{opt} {v}: {err}");
    }
    let (_, err) = fails(&[
        "sweep",
        "--config",
        TINY,
        "--maps",
        s(&p),
        "--revolutions",
        "0",
        "--cracks",
        "0",
    ]);
    assert!(err.contains("--revolutions"), "{err}");
    let (_, err) = fails(&["check", "--config", TINY, "--maps", s(&p), "--cycles", "-2"]);
    assert!(err.contains("--cycles"), "{err}");
}

#[test]
fn a_run_over_the_memory_budget_is_refused_before_it_starts_naming_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    // the budget is configurable: a tiny one refuses the normal run (first, so that a
    // broken budget fails here, not by running the huge case below)
    let (_, err) = fails(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        s(&p),
        "--memory-budget-gib",
        "1e-6",
    ]);
    assert!(err.contains("memory budget of 0.00 GiB"), "{err}");
    // 1e4 s at 2400 rpm, 42 teeth, 64 steps per mesh: 1.1e9 steps, 136 GiB
    let t0 = std::time::Instant::now();
    let (_, err) = fails(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        s(&p),
        "--duration",
        "1e4",
    ]);
    assert!(
        err.contains("GiB") && err.contains("memory budget"),
        "{err}"
    );
    assert!(t0.elapsed().as_secs_f64() < 30.0, "refused before running");
}

#[test]
fn plot_windows_must_be_positive() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("f.png");
    for (cmd, opt) in [
        (vec!["plot", "stiffness", "--cycles", "nan"], "--cycles"),
        (vec!["plot", "stiffness", "--cycles", "-1"], "--cycles"),
        (vec!["plot", "stiffness", "--samples", "0"], "--samples"),
        (
            vec!["plot", "film", "--maps", "x.h5", "--load-fraction", "0"],
            "--load-fraction",
        ),
        (
            vec!["plot", "timeseries", "x.h5", "--revolutions", "0"],
            "--revolutions",
        ),
        (
            vec!["plot", "overlay", "x.h5", "--revolutions", "-1"],
            "--revolutions",
        ),
        (vec!["plot", "spectrum", "x.h5", "--fmin", "-5"], "--fmin"),
    ] {
        let mut args = cmd.clone();
        args.extend(["--out", s(&png)]);
        let (_, err) = fails(&args);
        assert!(err.contains(opt), "{cmd:?}: {err}");
        assert!(!png.exists());
    }
}

#[test]
fn negative_numbers_parse_as_values() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    let (_, err) = fails(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        s(&p),
        "--crack",
        "-0.1",
    ]);
    assert!(
        err.contains("crack.severity") && err.contains("-0.1"),
        "{err}"
    );
    assert!(!err.contains("unexpected argument"), "{err}");
}

// ------------------------------------------------------------------------------------------
// inputs are never outputs
// ------------------------------------------------------------------------------------------

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    let before = std::fs::read(&p).unwrap();
    // another spelling of the same file counts too
    let other = dir.path().join(".").join("m.h5");
    for cmd in [
        vec![
            "simulate",
            "--config",
            TINY,
            "--maps",
            s(&p),
            "--out",
            s(&p),
        ],
        vec![
            "simulate",
            "--config",
            TINY,
            "--maps",
            s(&p),
            "--out",
            s(&other),
        ],
        vec![
            "simulate",
            "--config",
            TINY,
            "--maps",
            s(&p),
            "--csv",
            s(&p),
        ],
        vec!["check", "--config", TINY, "--maps", s(&p), "--out", s(&p)],
        vec!["maps", "merge", s(&p), "--out", s(&p)],
    ] {
        let (_, err) = fails(&cmd);
        assert!(err.contains("refusing to overwrite"), "{cmd:?}: {err}");
    }
    assert_eq!(std::fs::read(&p).unwrap(), before, "the input is unchanged");
    let run_file = dir.path().join("run.h5");
    simulate_to(&p, &run_file);
    let before = std::fs::read(&run_file).unwrap();
    let (_, err) = fails(&["spectrum", s(&run_file), "--out", s(&run_file)]);
    assert!(err.contains("refusing to overwrite"), "{err}");
    assert_eq!(std::fs::read(&run_file).unwrap(), before);
}

#[test]
fn maps_build_onto_an_existing_map() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    let before = std::fs::read(&p).unwrap();
    // same physics, complete: nothing to do
    let err = stderr_of(&["maps", "build", "--config", TINY, "--out", s(&p)]);
    assert!(err.contains("nothing to do"), "{err}");
    assert_eq!(std::fs::read(&p).unwrap(), before, "not rewritten");
    // another configuration: refused, naming the key, unless --force
    let other = dir.path().join("other.toml");
    std::fs::write(&other, tiny_with(&[("viscosity_pa_s", "0.2")])).unwrap();
    let (_, err) = fails(&["maps", "build", "--config", s(&other), "--out", s(&p)]);
    assert!(
        err.contains("lubricant.viscosity_pa_s") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read(&p).unwrap(), before);
    // a file that is no map at all
    let junk = dir.path().join("junk.h5");
    std::fs::write(&junk, b"not a map").unwrap();
    let (_, err) = fails(&["maps", "build", "--config", TINY, "--out", s(&junk)]);
    assert!(err.contains("--force"), "{err}");
    stderr_of(&[
        "maps",
        "build",
        "--config",
        TINY,
        "--out",
        s(&junk),
        "--force",
    ]);
    ContactMap::read(&junk).unwrap().require_complete().unwrap();
}

// ------------------------------------------------------------------------------------------
// interruption hygiene
// ------------------------------------------------------------------------------------------

/// A configuration whose map takes long enough to interrupt twice, 4 s apart (6561 points,
/// ~30 s on 2 idle cores).
fn slow_config(dir: &Path) -> PathBuf {
    let p = dir.join("slow.toml");
    std::fs::write(
        &p,
        tiny_with(&[("load_points", "81"), ("position_points", "81")]),
    )
    .unwrap();
    p
}

fn points_done(p: &Path) -> usize {
    ContactMap::read(p)
        .unwrap()
        .done
        .iter()
        .filter(|d| **d == 1)
        .count()
}

#[test]
#[cfg(unix)]
fn sigint_and_sigterm_write_a_checkpoint_and_say_what_is_kept() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let cfg = slow_config(dir.path());
    let out = dir.path().join("slow.h5");
    let ckpt = dir.path().join("slow.h5.ckpt");
    for (signal, name, code) in [(2, "-INT", 130), (15, "-TERM", 143)] {
        let child = std::process::Command::new(assert_cmd::cargo::cargo_bin("tribogear"))
            .args(["maps", "build", "--config", s(&cfg), "--out", s(&out)])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(4000));
        let before = if ckpt.exists() { points_done(&ckpt) } else { 0 };
        let k = std::process::Command::new("kill")
            .args([name, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(k.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "signal {signal}: {err}");
        assert_eq!(o.status.signal(), None);
        let kept = points_done(&ckpt);
        assert!(
            kept > before,
            "points solved since the last checkpoint are kept"
        );
        assert!(
            err.contains(&format!("keeps {kept} of 6561 points")),
            "{err}"
        );
        assert!(!out.exists() && !dir.path().join("slow.h5.lock").exists());
    }
}

#[test]
fn a_stranded_temporary_file_is_adopted_and_removed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.h5");
    // a complete map stranded as the final write's temporary file of a killed build (a pid
    // above Linux's pid_max never runs)
    let tmp = dir.path().join("m.h5.4194999.tmp");
    tiny_map().write(&dir.path().join("x.h5")).unwrap();
    std::fs::rename(dir.path().join("x.h5"), &tmp).unwrap();
    let err = stderr_of(&["maps", "build", "--config", TINY, "--out", s(&out)]);
    assert!(
        err.contains("m.h5.4194999.tmp") && err.contains("35 new"),
        "{err}"
    );
    assert!(!tmp.exists(), "the stale file is removed");
    assert_eq!(&ContactMap::read(&out).unwrap().tdc, &tiny_map().tdc);
    // a damaged one is removed and ignored
    std::fs::write(dir.path().join("n.h5.ckpt.4194999.tmp"), b"half a file").unwrap();
    let err = stderr_of(&[
        "maps",
        "build",
        "--config",
        TINY,
        "--out",
        s(&dir.path().join("n.h5")),
    ]);
    assert!(err.contains("ignoring"), "{err}");
    assert!(!dir.path().join("n.h5.ckpt.4194999.tmp").exists());
}

#[test]
fn a_stranded_output_temporary_file_is_removed_by_the_next_write() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    let run_file = dir.path().join("run.h5");
    // `simulate --out` killed during its write (a dead pid), and one of a live writer
    let dead = dir.path().join("run.h5.4194999.tmp");
    let live = dir
        .path()
        .join(format!("run.h5.{}.tmp", std::process::id()));
    std::fs::write(&dead, b"partial").unwrap();
    std::fs::write(&live, b"being written").unwrap();
    simulate_to(&p, &run_file);
    assert!(
        run_file.exists() && !dead.exists(),
        "the stale file is gone"
    );
    assert!(live.exists(), "a running writer's file is left alone");
}

#[test]
fn a_second_build_of_one_target_is_refused_while_the_first_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.h5");
    let lock = dir.path().join("m.h5.lock");
    // a lock held by a running process (this test)
    std::fs::write(&lock, format!("{}\n", std::process::id())).unwrap();
    let (_, err) = fails(&["maps", "build", "--config", TINY, "--out", s(&out)]);
    assert!(
        err.contains("another `maps build`") && err.contains(&std::process::id().to_string()),
        "{err}"
    );
    assert!(!out.exists());
    // a lock left by a dead build is taken over
    std::fs::write(&lock, "4194999\n").unwrap();
    let err = stderr_of(&["maps", "build", "--config", TINY, "--out", s(&out)]);
    assert!(err.contains("stale lock"), "{err}");
    assert!(out.exists() && !lock.exists());
}

// ------------------------------------------------------------------------------------------
// messages and output
// ------------------------------------------------------------------------------------------

#[test]
#[cfg(unix)]
fn broken_pipe_ends_quietly_with_sigpipe() {
    use std::os::unix::process::ExitStatusExt;
    // the reader is gone before the first line is written
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("tribogear"))
        // hertz: no contact map needed (nothing is built or printed before the first line)
        .args(["modes", "--json", "--model", "hertz"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.signal(), Some(13), "killed by SIGPIPE: {err}");
    assert!(err.is_empty(), "quiet: {err}");
}

#[test]
fn a_speed_outside_the_map_does_not_suggest_clamping() {
    let dir = tempfile::tempdir().unwrap();
    let p = map_file(dir.path(), "m.h5");
    assert!(tiny().maps.clamp, "tiny.toml clamps already");
    let (_, err) = fails(&[
        "simulate",
        "--config",
        TINY,
        "--maps",
        s(&p),
        "--speed",
        "2500",
    ]);
    assert!(!err.contains("set maps.clamp"), "{err}");
    assert!(
        err.contains("maps.speeds_rpm") && err.contains("2500") && err.contains("m.h5"),
        "{err}"
    );
}

#[test]
fn zero_torque_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("t0.toml");
    std::fs::write(&cfg, tiny_with(&[("pinion_torque_n_m", "0.0")])).unwrap();
    let (_, err) = fails(&["ehl", "--config", s(&cfg)]);
    assert!(err.contains("operating.pinion_torque_n_m"), "{err}");
}

#[test]
fn an_implausible_friction_value_carries_a_warning() {
    // Newtonian with Barus at a sliding position (near the path start, 17.5 mm): mu ~ 3e3
    let out = Command::cargo_bin("tribogear")
        .unwrap()
        .args([
            "ehl",
            "--newtonian",
            "--barus",
            "--position",
            "17.5",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["mu"].as_f64().unwrap().abs() > 1.0);
    assert!(err.contains("implausible friction"), "{err}");
    assert_eq!(v["warnings"].as_array().unwrap().len(), 1);
    // and none at the default (Ree-Eyring) model
    let v: serde_json::Value =
        serde_json::from_slice(&run(&["ehl", "--position", "17.5", "--json"])).unwrap();
    assert!(v["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn plotting_an_empty_run_file_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("empty.h5");
    let mut w = tribogear::io::h5::H5Writer::new();
    w.attr_str("/", "format", "tribogear simulation").unwrap();
    w.dataset_f64("t", &[], &[0], "s").unwrap();
    w.dataset_f64("dte", &[], &[0], "m").unwrap();
    w.write_atomic(&p).unwrap();
    let (code, err) = fails(&[
        "plot",
        "timeseries",
        s(&p),
        "--out",
        s(&dir.path().join("f.png")),
    ]);
    assert_eq!(code, Some(1));
    assert!(err.contains("no samples"), "{err}");
}
