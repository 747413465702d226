//! The index table of a dataset (`index.csv`, or `index.shard-I-of-N.csv` per shard): one
//! row per run with its labels and the file that holds it, after the provenance header every
//! CSV of the program starts with (`pandas.read_csv(path, comment="#")`). `merge` joins the
//! shard tables of one folder into `index.csv`, checking that they cover the grid once.

use super::{DatasetError, Manifest};
use crate::config::ContactModel;
use crate::provenance::CsvHeader;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One run of a dataset: its labels, where it is and what it holds. Numbers are written
/// with Rust's shortest round-trip formatting, so a table read back and written again is
/// the same text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndexRow {
    /// Run number in the whole grid.
    pub run: usize,
    /// The run's file, relative to the dataset folder.
    pub file: String,
    /// The HDF5 group of the run in that file ("/": one file per run).
    pub group: String,
    /// The simulation the run's window was cut from.
    pub simulation: usize,
    /// Contact model.
    pub model: ContactModel,
    /// Crack severity (label).
    pub crack: f64,
    /// The profile file as the spec gives it ("" for a constant operating point).
    pub profile: String,
    /// Lowest pinion speed in the run (rpm).
    pub speed_min_rpm: f64,
    /// Highest pinion speed (rpm).
    pub speed_max_rpm: f64,
    /// Lowest pinion torque (N m).
    pub torque_min_n_m: f64,
    /// Highest pinion torque (N m).
    pub torque_max_n_m: f64,
    /// Window of the simulation (0-based).
    pub repeat: usize,
    /// Seed of the measurement noise (`None`: no noise).
    pub noise_seed: Option<u64>,
    /// Noise level (dB; `None`: no noise).
    pub noise_snr_db: Option<f64>,
    /// Time of the first sample (s, simulation time).
    pub t_start_s: f64,
    /// Samples / sample rate (s).
    pub duration_s: f64,
    /// Samples per channel.
    pub samples: usize,
    /// Sample rate (Hz).
    pub sample_rate_hz: f64,
}

/// Column names and units (`-` for labels, `1` for dimensionless).
pub const COLUMNS: [(&str, &str); 18] = [
    ("run", "-"),
    ("file", "-"),
    ("group", "-"),
    ("simulation", "-"),
    ("model", "-"),
    ("crack", "1"),
    ("profile", "-"),
    ("speed_min_rpm", "rpm"),
    ("speed_max_rpm", "rpm"),
    ("torque_min_n_m", "N m"),
    ("torque_max_n_m", "N m"),
    ("repeat", "-"),
    ("noise_seed", "-"),
    ("noise_snr_db", "dB"),
    ("t_start_s", "s"),
    ("duration_s", "s"),
    ("samples", "1"),
    ("sample_rate_hz", "Hz"),
];

impl IndexRow {
    fn csv_line(&self) -> String {
        let opt = |v: Option<String>| v.unwrap_or_default();
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            self.run,
            self.file,
            self.group,
            self.simulation,
            self.model,
            self.crack,
            self.profile,
            self.speed_min_rpm,
            self.speed_max_rpm,
            self.torque_min_n_m,
            self.torque_max_n_m,
            self.repeat,
            opt(self.noise_seed.map(|s| s.to_string())),
            opt(self.noise_snr_db.map(|s| s.to_string())),
            self.t_start_s,
            self.duration_s,
            self.samples,
            self.sample_rate_hz
        )
    }
}

/// The table text: `header`, then the rows.
pub fn write_index(header: &CsvHeader, rows: &[IndexRow]) -> String {
    let mut s = header.render(&COLUMNS);
    for r in rows {
        s.push_str(&r.csv_line());
    }
    s
}

/// Parse a table of [`write_index`] (`source` names it in errors): the header row must be
/// [`COLUMNS`] in order.
pub fn read_index(text: &str, source: &Path) -> Result<Vec<IndexRow>, DatasetError> {
    let bad = |line: usize, message: String| DatasetError::File {
        path: source.to_path_buf(),
        message: format!("line {line}: {message}"),
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
    match lines.next() {
        Some((_, h)) if h.split(',').eq(names.iter().copied()) => {}
        Some((i, h)) => {
            return Err(bad(
                i + 1,
                format!("header {h:?}, expected {:?}", names.join(",")),
            ))
        }
        None => return Err(bad(1, "no header row".into())),
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != COLUMNS.len() {
            return Err(bad(
                i + 1,
                format!("{} fields, expected {}", f.len(), COLUMNS.len()),
            ));
        }
        let num = |k: usize| {
            f[k].parse::<f64>().map_err(|_| {
                bad(
                    i + 1,
                    format!("{} = {:?} is not a number", COLUMNS[k].0, f[k]),
                )
            })
        };
        let int = |k: usize| {
            f[k].parse::<u64>().map_err(|_| {
                bad(
                    i + 1,
                    format!("{} = {:?} is not a whole number", COLUMNS[k].0, f[k]),
                )
            })
        };
        let model = f[4]
            .parse::<ContactModel>()
            .map_err(|e| bad(i + 1, e.to_string()))?;
        rows.push(IndexRow {
            run: int(0)? as usize,
            file: f[1].to_string(),
            group: f[2].to_string(),
            simulation: int(3)? as usize,
            model,
            crack: num(5)?,
            profile: f[6].to_string(),
            speed_min_rpm: num(7)?,
            speed_max_rpm: num(8)?,
            torque_min_n_m: num(9)?,
            torque_max_n_m: num(10)?,
            repeat: int(11)? as usize,
            noise_seed: if f[12].is_empty() {
                None
            } else {
                Some(int(12)?)
            },
            noise_snr_db: if f[13].is_empty() {
                None
            } else {
                Some(num(13)?)
            },
            t_start_s: num(14)?,
            duration_s: num(15)?,
            samples: int(16)? as usize,
            sample_rate_hz: num(17)?,
        });
    }
    Ok(rows)
}

/// The index file of shard `i` (0-based) of `n`, or of the whole grid.
pub fn index_path(dir: &Path, shard: Option<(usize, usize)>) -> PathBuf {
    match shard {
        None => dir.join("index.csv"),
        Some((i, n)) => dir.join(format!("index.shard-{}-of-{n}.csv", i + 1)),
    }
}

/// What [`merge`] joined.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeSummary {
    /// Shard tables joined.
    pub shards: usize,
    /// Rows of the joined table (every run of the grid).
    pub rows: usize,
    /// The table written.
    pub path: PathBuf,
}

/// Join the shard tables `index.shard-I-of-N.csv` of the dataset folder `dir` into
/// `dir/index.csv` (rows by run number, the first shard's provenance with `command`):
/// every shard 1..N present, each run of the manifest exactly once, and every run's file
/// present.
pub fn merge(dir: &Path, command: &str) -> Result<MergeSummary, DatasetError> {
    let err = |message: String| DatasetError::Merge {
        dir: dir.to_path_buf(),
        message,
    };
    let manifest_path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&manifest_path)
        .map_err(|e| err(format!("reading {}: {e}", manifest_path.display())))?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| err(format!("{}: {e}", manifest_path.display())))?;
    let mut shards: Vec<(usize, usize, PathBuf)> = Vec::new();
    let entries = std::fs::read_dir(dir).map_err(|e| err(format!("reading the folder: {e}")))?;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name
            .strip_prefix("index.shard-")
            .and_then(|r| r.strip_suffix(".csv"))
        else {
            continue;
        };
        let parsed = rest
            .split_once("-of-")
            .and_then(|(i, n)| Some((i.parse::<usize>().ok()?, n.parse::<usize>().ok()?)));
        match parsed {
            Some((i, n)) if 1 <= i && i <= n => shards.push((i, n, e.path())),
            _ => {
                return Err(err(format!(
                    "{name}: not a shard table name (index.shard-I-of-N.csv)"
                )))
            }
        }
    }
    shards.sort();
    let Some(&(_, n, _)) = shards.first() else {
        return Err(err("no shard tables (index.shard-I-of-N.csv)".into()));
    };
    if let Some((_, m, p)) = shards.iter().find(|s| s.1 != n) {
        return Err(err(format!(
            "{} is a shard of {m}, the others of {n}",
            p.display()
        )));
    }
    let have: Vec<usize> = shards.iter().map(|s| s.0).collect();
    let missing: Vec<String> = (1..=n)
        .filter(|i| !have.contains(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(err(format!(
            "shards {} of {n} have no table (not finished?)",
            missing.join(", ")
        )));
    }
    let mut header: Option<CsvHeader> = None;
    let mut rows = Vec::new();
    for (_, _, p) in &shards {
        let text =
            std::fs::read_to_string(p).map_err(|e| err(format!("reading {}: {e}", p.display())))?;
        let h = CsvHeader::from_csv(&text)
            .ok_or_else(|| err(format!("{}: no provenance header", p.display())))?;
        if let Some(first) = &header {
            if first.provenance != h.provenance || first.map_physics_hash != h.map_physics_hash {
                return Err(err(format!(
                    "{}: configuration or map differ from the first shard's",
                    p.display()
                )));
            }
        } else {
            header = Some(h);
        }
        rows.extend(read_index(&text, p)?);
    }
    rows.sort_by_key(|r| r.run);
    for w in rows.windows(2) {
        if w[0].run == w[1].run {
            return Err(err(format!("run {} is in two shard tables", w[0].run)));
        }
    }
    if rows.len() != manifest.runs || rows.last().is_some_and(|r| r.run + 1 != manifest.runs) {
        return Err(err(format!(
            "the shard tables hold {} runs, the manifest's grid {}",
            rows.len(),
            manifest.runs
        )));
    }
    if let Some(r) = rows.iter().find(|r| !dir.join(&r.file).is_file()) {
        return Err(err(format!(
            "run {}: its file {} is missing",
            r.run, r.file
        )));
    }
    let mut header = header.expect("at least one shard");
    header.command = command.to_string();
    let path = index_path(dir, None);
    crate::io::write_atomic(&path, write_index(&header, &rows).as_bytes())
        .map_err(|e| err(format!("writing {}: {e}", path.display())))?;
    Ok(MergeSummary {
        shards: shards.len(),
        rows: rows.len(),
        path,
    })
}
