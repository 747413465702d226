//! Python interop tests: the interpreter, and whether the modules they need import.

use std::process::Command;

/// The interpreter (`TRIBOGEAR_PYTHON`, default `python3`).
pub fn python() -> String {
    std::env::var("TRIBOGEAR_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// True if `import {modules}` works; otherwise the test `test` is skipped (a note on stderr),
/// or fails when `TRIBOGEAR_REQUIRE_H5PY=1` (CI sets it).
pub fn modules_available(test: &str, modules: &str) -> bool {
    let out = Command::new(python())
        .args(["-c", &format!("import {modules}")])
        .output();
    let reason = match out {
        Ok(o) if o.status.success() => return true,
        Ok(o) => String::from_utf8_lossy(&o.stderr).trim().to_string(),
        Err(e) => format!("cannot run {}: {e}", python()),
    };
    if std::env::var("TRIBOGEAR_REQUIRE_H5PY").as_deref() == Ok("1") {
        panic!("{test}: TRIBOGEAR_REQUIRE_H5PY=1 but `import {modules}` fails: {reason}");
    }
    eprintln!("{test}: skipped: `import {modules}` fails ({reason})");
    false
}
