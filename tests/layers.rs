//! The modules import one way (docs/ARCHITECTURE.md): `scripts/layers.py` finds no import
//! cycle between top-level modules or between the files of a folder.

#[test]
fn no_import_cycle() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/layers.py");
    let out = std::process::Command::new("python3")
        .arg(script)
        .output()
        .expect("python3 runs scripts/layers.py");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("cycles: 0"), "{text}");
    // the layer the dynamics may use imports nothing of the crate
    assert!(
        !text.lines().any(|l| l.starts_with("analysis ->")),
        "{text}"
    );
}
