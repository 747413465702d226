//! The condition-indicator study of the paper's figure 9: RMS and kurtosis of dte, z_p and
//! x_p against crack severity, per model and speed. One row type, one CSV writer and one CSV
//! reader, shared by `tribogear sweep`, `tribogear plot indicators` and `reproduce`.

use crate::config::{Config, ContactModel};
use crate::dynamics::case::{simulate_in, CaseCache, CaseError};
use crate::error::{ConfigError, UnknownContactModel};
use crate::maps::ContactMap;
use crate::output::Summary;
use crate::provenance::CsvHeader;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One case of a sweep: the configuration with `model`, `crack` and `speed_rpm` set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepCase {
    /// Index in the whole sweep (kept by shards, so that their tables merge).
    pub case: usize,
    /// Contact model.
    pub model: ContactModel,
    /// Crack severity.
    pub crack: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
}

/// One row of the study (SI units). The JSON names are the CLI's (`dte_rms`), the CSV
/// column names carry the unit (`dte_rms_m`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepRow {
    /// Index of the case in the sweep.
    pub case: usize,
    /// Contact model.
    pub model: ContactModel,
    /// Crack severity (fraction).
    pub crack: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// DTE RMS (m).
    #[serde(alias = "dte_rms")]
    pub dte_rms_m: f64,
    /// DTE kurtosis.
    pub dte_kurtosis: f64,
    /// DTE peak-to-peak (m).
    #[serde(alias = "dte_peak_to_peak")]
    pub dte_peak_to_peak_m: f64,
    /// z_p RMS (m).
    #[serde(alias = "z_p_rms")]
    pub z_p_rms_m: f64,
    /// z_p kurtosis.
    pub z_p_kurtosis: f64,
    /// x_p RMS (m).
    #[serde(alias = "x_p_rms")]
    pub x_p_rms_m: f64,
    /// x_p kurtosis.
    pub x_p_kurtosis: f64,
}

/// Errors of a sweep: a case that fails, a table that cannot be read or parts that do not
/// merge.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The configuration of a case is out of range.
    #[error("case {case}")]
    Config {
        /// Case index.
        case: usize,
        /// Why.
        #[source]
        source: ConfigError,
    },
    /// A case's simulation failed.
    #[error("case {}: {}, crack {}, {} rpm", .case.case, .case.model, .case.crack, .case.speed_rpm)]
    Case {
        /// The case.
        case: SweepCase,
        /// Why (boxed: a case error is large and the rows are the common path).
        #[source]
        source: Box<CaseError>,
    },
    /// The table has no header.
    #[error("sweep table: empty")]
    Empty,
    /// A column is missing.
    #[error("sweep table: no column {column} (header: {header})")]
    NoColumn {
        /// The column's name.
        column: &'static str,
        /// The header found.
        header: String,
    },
    /// A field does not parse.
    #[error("sweep table line {line}: field `{column}` is not a number")]
    NotANumber {
        /// Line (1-based).
        line: usize,
        /// Column name.
        column: String,
    },
    /// A model name does not parse.
    #[error("sweep table line {line}")]
    Model {
        /// Line (1-based).
        line: usize,
        /// Why.
        #[source]
        source: UnknownContactModel,
    },
    /// The table has a header and no rows.
    #[error("sweep table: no rows")]
    NoRows,
    /// Merged parts hold a case twice.
    #[error("the parts overlap (a case appears twice)")]
    Overlap,
    /// Merged parts miss cases.
    #[error("the parts are incomplete: {found} of {expected} cases")]
    Incomplete {
        /// Rows found.
        found: usize,
        /// Cases of the sweep (the largest index + 1).
        expected: usize,
    },
}

/// Every combination of `models` x `cracks` x `speeds_rpm` (speed varying fastest),
/// numbered in that order.
pub fn grid(models: &[ContactModel], cracks: &[f64], speeds_rpm: &[f64]) -> Vec<SweepCase> {
    let mut cases = Vec::new();
    for &model in models {
        for &crack in cracks {
            for &speed_rpm in speeds_rpm {
                cases.push(SweepCase {
                    case: cases.len(),
                    model,
                    crack,
                    speed_rpm,
                });
            }
        }
    }
    cases
}

/// The cases of part `index` (1-based) of `parts`: every `parts`-th case, for a cluster job
/// array whose tables [`merge`] joins.
pub fn shard(cases: Vec<SweepCase>, index: usize, parts: usize) -> Vec<SweepCase> {
    cases
        .into_iter()
        .filter(|c| c.case % parts == index - 1)
        .collect()
}

/// Run `cases` in parallel (rayon), each on `cfg` with its model, crack and speed set and
/// `revolutions` (if given) as the recorded window; `progress()` after each case. Rows in
/// the order of `cases`.
pub fn run_cases(
    cfg: &Config,
    map: Option<&ContactMap>,
    cases: &[SweepCase],
    revolutions: Option<f64>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRow>, SweepError> {
    // what the cases share (structures, map laws), built once
    let cache = CaseCache::new(map);
    cases
        .par_iter()
        .map(|&case| {
            let row = run_case(cfg, &cache, case, revolutions);
            progress();
            row
        })
        .collect()
}

fn run_case(
    cfg: &Config,
    cache: &CaseCache,
    case: SweepCase,
    revolutions: Option<f64>,
) -> Result<SweepRow, SweepError> {
    let mut c = cfg.clone();
    c.simulation.model = case.model;
    c.crack.severity = case.crack;
    c.operating.pinion_speed_rpm = case.speed_rpm;
    if let Some(r) = revolutions {
        c.simulation.revolutions = r;
    }
    c.validate().map_err(|source| SweepError::Config {
        case: case.case,
        source,
    })?;
    let sim = simulate_in(cache, &c, None, |_, _| {}).map_err(|e| SweepError::Case {
        case,
        source: Box::new(e),
    })?;
    let s = Summary::of(&sim);
    Ok(SweepRow {
        case: case.case,
        model: case.model,
        crack: case.crack,
        speed_rpm: case.speed_rpm,
        dte_rms_m: s.dte.rms,
        dte_kurtosis: s.dte.kurtosis,
        dte_peak_to_peak_m: s.dte.peak_to_peak,
        z_p_rms_m: s.z_p.rms,
        z_p_kurtosis: s.z_p.kurtosis,
        x_p_rms_m: s.x_p.rms,
        x_p_kurtosis: s.x_p.kurtosis,
    })
}

/// The CSV header: the row's fields with their units.
const COLUMNS: [&str; 11] = [
    "case",
    "model",
    "crack",
    "speed_rpm",
    "dte_rms_m",
    "dte_kurtosis",
    "dte_peak_to_peak_m",
    "z_p_rms_m",
    "z_p_kurtosis",
    "x_p_rms_m",
    "x_p_kurtosis",
];

/// Units of [`COLUMNS`] (`1` dimensionless, `-` a label).
const UNITS: [&str; 11] = ["1", "-", "1", "rpm", "m", "1", "m", "m", "1", "m", "1"];

/// The table as CSV after the provenance `header`: the indicators with 13 significant digits, so that a table read back
/// and written again is the same text (what [`merge`] of shards relies on).
pub fn to_csv(header: &CsvHeader, rows: &[SweepRow]) -> String {
    let columns: Vec<(&str, &str)> = COLUMNS.into_iter().zip(UNITS).collect();
    let mut s = header.render(&columns);
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e}\n",
            r.case,
            r.model,
            r.crack,
            r.speed_rpm,
            r.dte_rms_m,
            r.dte_kurtosis,
            r.dte_peak_to_peak_m,
            r.z_p_rms_m,
            r.z_p_kurtosis,
            r.x_p_rms_m,
            r.x_p_kurtosis
        ));
    }
    s
}

/// Parse a table of [`to_csv`]: columns found by name (the RMS ones also without their
/// `_m`), `#` lines and blank lines ignored.
pub fn read_csv(text: &str) -> Result<Vec<SweepRow>, SweepError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (_, header) = lines.next().ok_or(SweepError::Empty)?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut idx = [0usize; 11];
    for (k, column) in COLUMNS.into_iter().enumerate() {
        let bare = column.strip_suffix("_rms_m").map(|c| format!("{c}_rms"));
        idx[k] = cols
            .iter()
            .position(|c| *c == column || Some(*c) == bare.as_deref())
            .ok_or_else(|| SweepError::NoColumn {
                column,
                header: header.to_string(),
            })?;
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let field = |k: usize| f.get(idx[k]).copied().unwrap_or("");
        let bad = |k: usize| SweepError::NotANumber {
            line: i + 1,
            column: cols[idx[k]].to_string(),
        };
        let num = |k: usize| field(k).parse::<f64>().map_err(|_| bad(k));
        rows.push(SweepRow {
            case: field(0).parse().map_err(|_| bad(0))?,
            model: field(1).parse().map_err(|source| SweepError::Model {
                line: i + 1,
                source,
            })?,
            crack: num(2)?,
            speed_rpm: num(3)?,
            dte_rms_m: num(4)?,
            dte_kurtosis: num(5)?,
            dte_peak_to_peak_m: num(6)?,
            z_p_rms_m: num(7)?,
            z_p_kurtosis: num(8)?,
            x_p_rms_m: num(9)?,
            x_p_kurtosis: num(10)?,
        });
    }
    if rows.is_empty() {
        return Err(SweepError::NoRows);
    }
    Ok(rows)
}

/// Join the tables of shards: rows sorted by case, refused when a case appears twice or
/// one of 0..=max is missing.
pub fn merge(parts: Vec<Vec<SweepRow>>) -> Result<Vec<SweepRow>, SweepError> {
    let mut rows: Vec<SweepRow> = parts.into_iter().flatten().collect();
    rows.sort_by_key(|r| r.case);
    if rows.windows(2).any(|w| w[0].case == w[1].case) {
        return Err(SweepError::Overlap);
    }
    if let Some(last) = rows.last() {
        if last.case + 1 != rows.len() {
            return Err(SweepError::Incomplete {
                found: rows.len(),
                expected: last.case + 1,
            });
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(case: usize, model: ContactModel) -> SweepRow {
        SweepRow {
            case,
            model,
            crack: 0.7,
            speed_rpm: 2400.0,
            dte_rms_m: 1.234_567_890_123_4e-6,
            dte_kurtosis: 3.0,
            dte_peak_to_peak_m: 4e-6,
            z_p_rms_m: 2e-7,
            z_p_kurtosis: 3.1,
            x_p_rms_m: 3e-8,
            x_p_kurtosis: 2.9,
        }
    }

    /// Written and read back, a table writes the same text; columns are found by name.
    #[test]
    fn csv_round_trip_is_text_identical() {
        let header = CsvHeader::new("sweep table", &Config::paper(), None, "test");
        let text = to_csv(
            &header,
            &[row(0, ContactModel::Ddc), row(1, ContactModel::Tdc)],
        );
        let first_row = text.lines().position(|l| !l.starts_with('#')).unwrap();
        assert!(text
            .lines()
            .nth(first_row)
            .unwrap()
            .starts_with("case,model,crack,speed_rpm,dte_rms_m,"));
        let back = read_csv(&text).unwrap();
        assert_eq!(back[1].model, ContactModel::Tdc);
        assert_eq!(to_csv(&header, &back), text);
        let by_name = "# comment\nmodel,case,x_p_kurtosis,x_p_rms,z_p_kurtosis,z_p_rms_m,dte_peak_to_peak_m,dte_kurtosis,dte_rms,speed_rpm,crack\n\
                       ddc,0,2.9,3e-8,3.1,2e-7,4e-6,3,1e-6,2400,0\n";
        let r = read_csv(by_name).unwrap();
        assert_eq!(
            (r[0].model, r[0].z_p_rms_m, r[0].x_p_kurtosis),
            (ContactModel::Ddc, 2e-7, 2.9)
        );
        assert!(matches!(
            read_csv("model,crack\nddc,0\n"),
            Err(SweepError::NoColumn { .. })
        ));
        let bad = text.replace(",ddc,", ",dry,");
        assert!(matches!(
            read_csv(&bad),
            Err(SweepError::Model { line, .. }) if line == first_row + 2
        ));
    }

    /// Shards of a grid merge into the grid's rows; overlapping or incomplete parts are
    /// refused.
    #[test]
    fn shards_merge_and_gaps_are_refused() {
        let cases = grid(
            &[ContactModel::Ddc, ContactModel::Tdc],
            &[0.0, 0.7],
            &[2400.0],
        );
        assert_eq!(cases.len(), 4);
        assert_eq!((cases[2].model, cases[2].crack), (ContactModel::Tdc, 0.0));
        let rows = |c: Vec<SweepCase>| c.iter().map(|c| row(c.case, c.model)).collect();
        let (a, b) = (shard(cases.clone(), 1, 2), shard(cases.clone(), 2, 2));
        assert_eq!(a.len() + b.len(), 4);
        let merged = merge(vec![rows(b.clone()), rows(a)]).unwrap();
        assert_eq!(merged, rows(cases));
        assert!(matches!(
            merge(vec![rows(b.clone())]),
            Err(SweepError::Incomplete {
                found: 2,
                expected: 4
            })
        ));
        assert!(matches!(
            merge(vec![rows(b.clone()), rows(b)]),
            Err(SweepError::Overlap)
        ));
    }
}
