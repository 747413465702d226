//! What every output file records so a result can be traced and reproduced: program
//! version, git commit, the full configuration and its hash, and solver settings.

use crate::config::Config;
use serde::Serialize;

/// Program version (Cargo package version).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// Git commit the binary was built from (`git describe --always --dirty`), or "unknown".
pub const GIT_COMMIT: &str = env!("TRIBOGEAR_GIT_COMMIT");

/// Provenance record attached to outputs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Provenance {
    /// Program name and version.
    pub program: String,
    /// Git commit.
    pub git_commit: String,
    /// blake3 hash of the canonical configuration.
    pub config_hash: String,
    /// The full configuration, canonical TOML.
    pub config_toml: String,
}

impl Provenance {
    /// Provenance of a run with `cfg`.
    pub fn new(cfg: &Config) -> Self {
        Self {
            program: format!("tribogear {VERSION}"),
            git_commit: GIT_COMMIT.to_string(),
            config_hash: cfg.hash_hex(),
            config_toml: cfg.canonical_toml(),
        }
    }
}

/// The provenance header that starts every CSV the program writes (docs/schema.md, "CSV
/// files"): `# key: value` comment lines with the same keys in every file ([`CSV_KEYS`]),
/// the configuration last (each canonical TOML line prefixed by `# `), then the column
/// row. `pandas.read_csv(path, comment="#")` reads every CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvHeader {
    /// What the table is (`"run CSV"`, `"sweep table"`), written as `format: tribogear ...`.
    pub format: String,
    /// Program, commit and configuration of the run the table belongs to.
    pub provenance: Provenance,
    /// Physics hash of the contact map used, `"none"` without a map.
    pub map_physics_hash: String,
    /// Path of the contact map file used, `"none"` without one (or when only its hash is known).
    pub map_path: String,
    /// The command line that wrote the file.
    pub command: String,
}

/// The keys of the `# key: value` lines of every CSV header, in their order.
pub const CSV_KEYS: [&str; 9] = [
    "format",
    "program",
    "git_commit",
    "command",
    "config_hash",
    "map_physics_hash",
    "map_path",
    "units",
    "config_toml",
];

impl CsvHeader {
    /// Header of a table `format` from a run with `cfg`, the map (`physics hash`, `path`) if
    /// one was used, and the command line.
    pub fn new(format: &str, cfg: &Config, map: Option<(&str, &str)>, command: &str) -> Self {
        let (hash, path) = map.unwrap_or(("none", "none"));
        Self {
            format: format.to_string(),
            provenance: Provenance::new(cfg),
            map_physics_hash: hash.to_string(),
            map_path: path.to_string(),
            command: command.to_string(),
        }
    }

    /// The header of a CSV written by [`CsvHeader::render`] (`None` without one): what a
    /// table joined from shards keeps of theirs.
    pub fn from_csv(text: &str) -> Option<Self> {
        let kv = parse_csv_header(text);
        let get = |key: &str| kv.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
        Some(Self {
            format: get("format")?
                .strip_prefix("tribogear ")
                .map(str::to_string)?,
            provenance: Provenance {
                program: get("program")?,
                git_commit: get("git_commit")?,
                config_hash: get("config_hash")?,
                config_toml: get("config_toml")?,
            },
            map_physics_hash: get("map_physics_hash")?,
            map_path: get("map_path")?,
            command: get("command")?,
        })
    }

    /// The header text: the comment lines, then the row of column names. `columns` are
    /// (name, unit) pairs; the name carries the unit (`dte_m`), the unit is spelled out in
    /// the `units` line (`1` for dimensionless, `-` for labels).
    pub fn render(&self, columns: &[(&str, &str)]) -> String {
        use std::fmt::Write as _;
        let p = &self.provenance;
        let one_line = |s: &str| s.replace(['\n', '\r'], " ");
        let units: Vec<String> = columns.iter().map(|(c, u)| format!("{c} [{u}]")).collect();
        let mut s = String::new();
        let _ = writeln!(s, "# format: tribogear {}", one_line(&self.format));
        let _ = writeln!(s, "# program: {}", p.program);
        let _ = writeln!(s, "# git_commit: {}", p.git_commit);
        let _ = writeln!(s, "# command: {}", one_line(&self.command));
        let _ = writeln!(s, "# config_hash: {}", p.config_hash);
        let _ = writeln!(s, "# map_physics_hash: {}", self.map_physics_hash);
        let _ = writeln!(s, "# map_path: {}", one_line(&self.map_path));
        let _ = writeln!(s, "# units: {}", units.join(", "));
        let _ = writeln!(s, "# config_toml:");
        for line in p.config_toml.lines() {
            let _ = writeln!(s, "# {line}");
        }
        let names: Vec<&str> = columns.iter().map(|(c, _)| *c).collect();
        let _ = writeln!(s, "{}", names.join(","));
        s
    }
}

/// The `# key: value` lines of a CSV header written by [`CsvHeader::render`], in order;
/// the value of `config_toml` is the configuration (the `# ` prefixes removed). Stops at the
/// first line that is not a comment.
pub fn parse_csv_header(text: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut in_config = false;
    for line in text.lines() {
        let Some(rest) = line.strip_prefix('#') else {
            break;
        };
        let rest = rest.strip_prefix(' ').unwrap_or(rest);
        if in_config {
            let toml = &mut out.last_mut().expect("config_toml key pushed").1;
            toml.push_str(rest);
            toml.push('\n');
        } else if let Some((k, v)) = rest
            .split_once(": ")
            .or(rest.strip_suffix(':').map(|k| (k, "")))
        {
            in_config = k == "config_toml";
            out.push((k.to_string(), v.to_string()));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_header_round_trips_keys_and_config() {
        let cfg = Config::paper();
        let h = CsvHeader::new("test", &cfg, Some(("abc", "maps/x.h5")), "tribogear x");
        let text = h.render(&[("t_s", "s"), ("mu", "1")]);
        assert!(text.ends_with("\nt_s,mu\n"), "{text}");
        let kv = parse_csv_header(&text);
        let keys: Vec<&str> = kv.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, CSV_KEYS);
        assert_eq!(kv[7].1, "t_s [s], mu [1]");
        let back = Config::from_toml_str(&kv[8].1, "header").unwrap();
        assert_eq!(back.hash_hex(), cfg.hash_hex());
        assert_eq!(CsvHeader::from_csv(&text), Some(h));
    }
}
