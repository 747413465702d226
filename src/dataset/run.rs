//! Running a dataset: the simulations of a shard in parallel (rayon), each cut into its
//! windows, each window written as one run file; runs whose file exists are never redone.

use super::index::{index_path, write_index, IndexRow};
use super::{ChannelInfo, Dataset, DatasetError, Drive, Manifest, SimCase};
use crate::analysis::resample::{add_noise, stream_of, Resampler};
use crate::config::ContactModel;
use crate::dynamics::case::{simulate_in, CaseCache, Simulation};
use crate::io::h5::{H5Reader, H5Writer};
use crate::maps::ContactMap;
use crate::output::{daq_channels, put_provenance};
use crate::provenance::CsvHeader;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// What a call of [`run_dataset`] did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunStats {
    /// Simulations integrated.
    pub sims_run: usize,
    /// Simulations whose runs were all on disk already.
    pub sims_skipped: usize,
    /// Run files written.
    pub runs_written: usize,
    /// Run files found complete and kept.
    pub runs_kept: usize,
    /// Time steps integrated (start-up transients included).
    pub steps: u64,
    /// Wall time of the whole call (s).
    pub wall_s: f64,
    /// Bytes of the run files written.
    pub bytes_written: u64,
    /// Seconds of signal in the run files written.
    pub signal_s: f64,
    /// Stopped by `stopped()` before every simulation ran (no index written).
    pub interrupted: bool,
    /// The index written (the shard's, or the whole grid's).
    pub index: Option<PathBuf>,
}

/// The run file of run `run` (relative to the dataset folder).
pub fn run_file(run: usize) -> String {
    format!("runs/run-{run:06}.h5")
}

/// Run the simulations of `shard` (0-based index, parts; `None`: all) of `ds` into the folder
/// `out` with `threads` threads (`None`: rayon's default) on `map`, skipping runs whose file
/// exists; `progress(done, total)` counts runs. `stopped()` is asked before each simulation:
/// when it says so, the simulations running finish and are written, no index is written, and
/// the stats say `interrupted`. `command` goes into the index's provenance.
#[allow(clippy::too_many_arguments)]
pub fn run_dataset(
    ds: &Dataset,
    map: Option<&ContactMap>,
    out: &Path,
    shard: Option<(usize, usize)>,
    threads: Option<usize>,
    command: &str,
    stopped: &(dyn Fn() -> bool + Sync),
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<RunStats, DatasetError> {
    let t0 = std::time::Instant::now();
    let file_err = |path: &Path, message: String| DatasetError::File {
        path: path.to_path_buf(),
        message,
    };
    std::fs::create_dir_all(out.join("runs"))
        .map_err(|e| file_err(out, format!("creating the folder: {e}")))?;
    claim_folder(ds, out)?;
    let sims = match shard {
        Some((i, n)) => ds.shard(i, n),
        None => ds.sims.iter().collect(),
    };
    let total = (sims.len() * ds.runs_per_sim()) as u64;
    let done = AtomicU64::new(0);
    progress(0, total);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| file_err(out, format!("thread pool: {e}")))?;
    // what the simulations share (structures, map laws), built once for all of them
    let cache = CaseCache::new(map);
    let results: Vec<Option<SimOutcome>> = pool.install(|| {
        sims.par_iter()
            .map(|s| {
                if stopped() {
                    return Ok(None);
                }
                let r = run_sim(ds, &cache, out, s)?;
                let n = done.fetch_add(r.rows.len() as u64, Ordering::SeqCst) + r.rows.len() as u64;
                progress(n, total);
                Ok(Some(r))
            })
            .collect::<Result<_, DatasetError>>()
    })?;
    let mut stats = RunStats::default();
    let mut rows = Vec::new();
    for r in &results {
        match r {
            None => stats.interrupted = true,
            Some(o) => {
                if o.steps > 0 {
                    stats.sims_run += 1;
                } else {
                    stats.sims_skipped += 1;
                }
                stats.steps += o.steps;
                stats.runs_written += o.written;
                stats.runs_kept += o.rows.len() - o.written;
                stats.bytes_written += o.bytes;
                stats.signal_s += o.signal_s;
                rows.extend(o.rows.iter().cloned());
            }
        }
    }
    if !stats.interrupted {
        rows.sort_by_key(|r| r.run);
        let header = CsvHeader::new(
            "dataset index",
            &ds.loaded.config,
            (ds.map_hash != "none").then_some((ds.map_hash.as_str(), ds.map_path.as_str())),
            command,
        );
        let path = index_path(out, shard);
        crate::io::write_atomic(&path, write_index(&header, &rows).as_bytes())
            .map_err(|e| file_err(&path, format!("writing: {e}")))?;
        stats.index = Some(path);
    }
    stats.wall_s = t0.elapsed().as_secs_f64();
    Ok(stats)
}

/// Write the manifest into `out`, or check that the one there is this dataset's.
fn claim_folder(ds: &Dataset, out: &Path) -> Result<(), DatasetError> {
    let path = out.join("manifest.json");
    if let Ok(text) = std::fs::read_to_string(&path) {
        let found: Manifest = serde_json::from_str(&text).map_err(|e| DatasetError::File {
            path: path.clone(),
            message: format!("not a dataset manifest: {e}"),
        })?;
        if found.dataset_hash != ds.hash {
            return Err(DatasetError::Foreign {
                dir: out.to_path_buf(),
                found: found.dataset_hash,
                expected: ds.hash.clone(),
            });
        }
        return Ok(());
    }
    let text = serde_json::to_string_pretty(&ds.manifest()).expect("manifest serialises") + "\n";
    crate::io::write_atomic(&path, text.as_bytes()).map_err(|e| DatasetError::File {
        path,
        message: format!("writing: {e}"),
    })
}

/// What one simulation left.
struct SimOutcome {
    rows: Vec<IndexRow>,
    written: usize,
    steps: u64,
    bytes: u64,
    signal_s: f64,
}

/// The row stored in an existing run file, checked to belong to `ds`.
fn kept_row(ds: &Dataset, path: &Path) -> Result<IndexRow, DatasetError> {
    let bad = |message: String| DatasetError::File {
        path: path.to_path_buf(),
        message,
    };
    let r = H5Reader::open(path).map_err(|e| {
        bad(format!(
            "unreadable run file: {e} (remove it to redo the run)"
        ))
    })?;
    let hash = r
        .attr_str("/", "dataset_hash")
        .map_err(|e| bad(e.to_string()))?;
    if hash != ds.hash {
        return Err(bad(format!(
            "belongs to dataset {hash}, not {} (remove it or choose another --out)",
            ds.hash
        )));
    }
    let row = r
        .attr_str("/", "index_row")
        .map_err(|e| bad(e.to_string()))?;
    serde_json::from_str(&row).map_err(|e| bad(format!("index_row: {e}")))
}

fn run_sim(
    ds: &Dataset,
    cache: &CaseCache,
    out: &Path,
    s: &SimCase,
) -> Result<SimOutcome, DatasetError> {
    let (repeats, seeds) = (ds.repeats(), &ds.seeds);
    let runs: Vec<(usize, usize, Option<u64>)> = (0..repeats)
        .flat_map(|r| {
            seeds
                .iter()
                .enumerate()
                .map(move |(k, seed)| ((s.index * repeats + r) * seeds.len() + k, r, *seed))
        })
        .collect();
    let missing: Vec<bool> = runs
        .iter()
        .map(|(run, _, _)| !out.join(run_file(*run)).is_file())
        .collect();
    let mut outcome = SimOutcome {
        rows: Vec::with_capacity(runs.len()),
        written: 0,
        steps: 0,
        bytes: 0,
        signal_s: 0.0,
    };
    if !missing.iter().any(|m| *m) {
        for (run, _, _) in &runs {
            outcome.rows.push(kept_row(ds, &out.join(run_file(*run)))?);
        }
        return Ok(outcome);
    }
    let plan = ds.plan(s);
    let cfg = s.config(&ds.loaded.config, plan.revolutions);
    let profile = match &s.drive {
        Drive::Constant { .. } => None,
        Drive::Profile { profile, .. } => Some(profile.clone()),
    };
    let sim = simulate_in(cache, &cfg, profile, |_, _| {}).map_err(|e| DatasetError::Simulate {
        sim: s.index,
        label: s.label(),
        source: Box::new(e),
    })?;
    outcome.steps = (sim.settings.transient_steps() + sim.record.t.len()) as u64;
    let wanted = match s.drive {
        Drive::Constant { .. } => &ds.channels,
        Drive::Profile { .. } => &ds.profile_channels,
    };
    let (times, rate_hz, values) = channels(ds, s, &sim, wanted)?;
    let m = plan.window_samples.unwrap_or(times.len());
    if times.len() < repeats * m {
        return Err(DatasetError::Case {
            sim: s.index,
            label: s.label(),
            message: format!(
                "the record gives {} samples, the windows need {} x {m} (internal planning error)",
                times.len(),
                repeats
            ),
        });
    }
    // the Hertz model runs without the map
    let map_hash = if cache.map().is_some() && s.model != ContactModel::Hertz {
        ds.map_hash.as_str()
    } else {
        "none"
    };
    let ((speed_min, speed_max), (torque_min, torque_max)) = s.ranges();
    for ((run, r, seed), miss) in runs.iter().zip(&missing) {
        let path = out.join(run_file(*run));
        if !miss {
            outcome.rows.push(kept_row(ds, &path)?);
            continue;
        }
        let span = r * m..(r + 1) * m;
        let row = IndexRow {
            run: *run,
            file: run_file(*run),
            group: "/".into(),
            simulation: s.index,
            model: s.model,
            crack: s.crack,
            profile: match &s.drive {
                Drive::Profile { label, .. } => label.clone(),
                Drive::Constant { .. } => String::new(),
            },
            speed_min_rpm: speed_min,
            speed_max_rpm: speed_max,
            torque_min_n_m: torque_min,
            torque_max_n_m: torque_max,
            repeat: *r,
            noise_seed: *seed,
            noise_snr_db: seed.and(ds.loaded.spec.output.noise_snr_db),
            t_start_s: times[span.start],
            duration_s: m as f64 / rate_hz,
            samples: m,
            sample_rate_hz: rate_hz,
        };
        let mut w = H5Writer::new();
        let h5 = |e: crate::io::h5::H5Error| DatasetError::File {
            path: path.clone(),
            message: e.to_string(),
        };
        w.attr_str("/", "format", "tribogear dataset run")
            .map_err(h5)?;
        put_provenance(&mut w, &cfg, map_hash).map_err(h5)?;
        w.attr_str("/", "dataset_hash", &ds.hash).map_err(h5)?;
        w.attr_str(
            "/",
            "index_row",
            &serde_json::to_string(&row).expect("row serialises"),
        )
        .map_err(h5)?;
        w.attr_i64("/", "run", *run as i64).map_err(h5)?;
        w.attr_i64("/", "repeat", *r as i64).map_err(h5)?;
        w.attr_str("/", "profile", &row.profile).map_err(h5)?;
        w.attr_f64("/", "sample_rate_hz", rate_hz).map_err(h5)?;
        w.attr_f64("/", "dt_s", sim.settings.dt_s()).map_err(h5)?;
        match (seed, ds.loaded.spec.output.noise_snr_db) {
            (Some(seed), Some(snr)) => {
                w.attr_i64("/", "noise_seed", *seed as i64).map_err(h5)?;
                w.attr_f64("/", "noise_snr_db", snr).map_err(h5)?;
            }
            _ => w.attr_str("/", "noise", "none").map_err(h5)?,
        }
        w.dataset_f64("time", &times[span.clone()], &[m], "s")
            .map_err(h5)?;
        w.coordinate("time", "sample time (simulation time)")
            .map_err(h5)?;
        for (c, v) in wanted.iter().zip(&values) {
            let mut x = v[span.clone()].to_vec();
            let sigma = match (seed, ds.loaded.spec.output.noise_snr_db) {
                (Some(seed), Some(snr)) if c.measured => {
                    add_noise(&mut x, snr, *seed, noise_stream(&c.name, *r)).map_err(|e| {
                        DatasetError::File {
                            path: path.clone(),
                            message: format!("noise on {}: {e}", c.name),
                        }
                    })?
                }
                _ => 0.0,
            };
            w.dataset_f64(&c.name, &x, &[m], &c.units).map_err(h5)?;
            w.dims(&c.name, &["time"], &c.long_name).map_err(h5)?;
            if c.measured {
                w.attr_f64(&c.name, "noise_std", sigma).map_err(h5)?;
            }
        }
        w.write_atomic(&path).map_err(h5)?;
        outcome.bytes += std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        outcome.signal_s += row.duration_s;
        outcome.written += 1;
        outcome.rows.push(row);
    }
    Ok(outcome)
}

/// The noise stream of channel `name` in window `repeat`: window 0 draws what
/// `simulate --noise-seed` draws on that channel, later windows their own streams.
pub fn noise_stream(name: &str, repeat: usize) -> u64 {
    if repeat == 0 {
        stream_of(name)
    } else {
        stream_of(&format!("{name}#{repeat}"))
    }
}

/// Times (s), sample rate (Hz) and one series per channel.
type Sampled = (Vec<f64>, f64, Vec<Vec<f64>>);

/// The times (s), the sample rate (Hz) and the values of the `wanted` channels of `sim`:
/// resampled to the spec's DAQ rate, or at the step rate.
fn channels(
    ds: &Dataset,
    s: &SimCase,
    sim: &Simulation,
    wanted: &[ChannelInfo],
) -> Result<Sampled, DatasetError> {
    let all = daq_channels(&sim.record, &sim.plant);
    let picked: Vec<&[f64]> = wanted
        .iter()
        .map(|c| {
            all.iter()
                .find(|a| a.name == c.name)
                .map(|a| a.values.as_slice())
                .expect("channels were checked against daq_channels")
        })
        .collect();
    let dt = sim.settings.dt_s();
    match ds.loaded.spec.output.sample_rate_hz {
        None => Ok((
            sim.record.t.clone(),
            1.0 / dt,
            picked.iter().map(|v| v.to_vec()).collect(),
        )),
        Some(fs) => {
            let t0 = sim.record.t.first().copied().unwrap_or(0.0);
            let daq_err = |e: crate::analysis::resample::ResampleError| DatasetError::Case {
                sim: s.index,
                label: s.label(),
                message: e.to_string(),
            };
            let rs = Resampler::new(t0, dt, sim.record.t.len(), fs).map_err(daq_err)?;
            let v = rs.apply(&picked).map_err(daq_err)?;
            Ok((rs.times(), fs, v))
        }
    }
}
