//! File output that never leaves a corrupt file behind: everything is written to a
//! temporary file next to the target and renamed into place only when complete.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Temporary path used while `path` is being written (same directory, so rename is atomic).
pub fn temp_path_for(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "output".into());
    name.push(format!(".{}.tmp", std::process::id()));
    path.with_file_name(name)
}

/// Whether process `pid` runs (Linux: `/proc/<pid>` exists). Where that cannot be told, every
/// process counts as running, so nothing of a live writer is ever removed.
pub fn process_alive(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    Path::new("/proc").join(pid.to_string()).exists()
}

/// Temporary files of `path` ([`temp_path_for`] names: `<name>.<pid>.tmp`) left by
/// processes that no longer run (killed while writing), oldest first.
pub fn stale_temps_of(path: &Path) -> Vec<PathBuf> {
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Vec::new();
    };
    let dir = match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => d.to_path_buf(),
        None => PathBuf::from("."),
    };
    let Ok(entries) = fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut out: Vec<(std::time::SystemTime, PathBuf)> = entries
        .flatten()
        .filter_map(|e| {
            let f = e.file_name().to_string_lossy().into_owned();
            let pid = f
                .strip_prefix(&name)?
                .strip_prefix('.')?
                .strip_suffix(".tmp")?;
            let pid: u32 = pid.parse().ok()?;
            let mine = pid == std::process::id();
            (!mine && !process_alive(pid)).then(|| {
                let t = e.metadata().and_then(|m| m.modified()).ok();
                (t.unwrap_or(std::time::UNIX_EPOCH), dir.join(&f))
            })
        })
        .collect();
    out.sort();
    out.into_iter().map(|(_, p)| p).collect()
}

/// Write `bytes` to `path` atomically (temp file, fsync, rename). Stale temporary files of
/// `path` from killed writers ([`stale_temps_of`]) are removed first.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    for stale in stale_temps_of(path) {
        let _ = fs::remove_file(stale);
    }
    let tmp = temp_path_for(path);
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

pub mod h5;
