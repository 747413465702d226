//! `tribogear maps build | merge | info | verify`: the offline stage.

use super::{load_config, read_map, refuse_input_as_output, ConfigArg, Interrupted};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;
use tribogear::config::Config;
use tribogear::geometry::GearPair;
use tribogear::maps::build::{solve_points_until, PointSolver};
use tribogear::maps::store::ContactMap;
use tribogear::maps::verify::{verify_map, ErrStat, VerifyOptions, BOUNDS};

#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Solve every grid point with the full solvers and write the map (resumable).
    Build(BuildArgs),
    /// Join shard files into one map, checking they are compatible and complete.
    Merge(MergeArgs),
    /// Axes, datasets, provenance and failed points of a map file.
    Info(InfoArgs),
    /// Off-grid accuracy of a map against the full solver.
    Verify(VerifyArgs),
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BuildArgs {
    #[command(flatten)]
    config: ConfigArg,
    /// Output file (default: the config's default map path under maps/).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Build only shard I of N (1-based, e.g. 3/8) into a partial map file.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Stop after solving N more points, leaving the checkpoint (run again to resume).
    #[arg(long, value_name = "N")]
    stop_after: Option<usize>,
    /// Overwrite an existing --out file that is not this configuration's complete map.
    #[arg(long)]
    force: bool,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard files.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Merged map.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    /// Map file.
    file: PathBuf,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct VerifyArgs {
    #[command(flatten)]
    config: ConfigArg,
    /// Map file (default: the config's default map).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Random off-grid samples (plus cell centres along the load and position axes). The
    /// default is dense enough to find the light-load corners where mu errs most (with the
    /// former linear position interpolant 24 samples reported the default map's mu within
    /// 0.5 % where 400 found 7 above it; README, operating envelope); 5.1 s on the default map
    /// on 2 cores.
    #[arg(long, default_value_t = 400)]
    samples: usize,
    /// Random (load, position) samples at the middle (in ln speed) of every speed cell of a
    /// map with several speeds, where the speed interpolation errs most (the envelope map with
    /// both defaults: 888 samples, 9.7 s).
    #[arg(long, default_value_t = 40)]
    speed_samples: usize,
    /// Seed of the sample generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// List the samples above a bound (at most this many per quantity, largest error first):
    /// speed, load, position, lookup, solver and refined values. JSON lists them all.
    #[arg(long, value_name = "N", default_value_t = 0)]
    list: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(c: Command) -> Result<()> {
    match c {
        Command::Build(a) => build(a),
        Command::Merge(a) => merge(a),
        Command::Info(a) => info(a),
        Command::Verify(a) => verify(a),
    }
}

/// Default map file of a configuration: `maps/<name>-<physics hash prefix>.h5` where name is
/// the config file stem or `paper` for the built-in configuration.
pub fn default_map_path(config_path: Option<&Path>, cfg: &Config) -> PathBuf {
    let stem = config_path
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "paper".into());
    let hash = tribogear::maps::store::physics_hash(cfg);
    PathBuf::from("maps").join(format!("{stem}-{}.h5", &hash[..12]))
}

/// The map a command uses: `--maps FILE` (must exist), or the configuration's default map,
/// built first (with its progress bar) when missing. Checked against the config's physics.
pub fn load_or_build_map(
    config_path: Option<&Path>,
    cfg: &Config,
    maps: Option<&Path>,
) -> Result<(ContactMap, PathBuf)> {
    let path = maps
        .map(Path::to_path_buf)
        .unwrap_or_else(|| default_map_path(config_path, cfg));
    if !path.exists() {
        if maps.is_some() {
            bail!("map file {} does not exist", path.display());
        }
        // a speed the map to be built would not hold (the lubricated model reads the speed
        // axis; the dry contact runs at any speed): refuse now, not after the build
        let rpm = cfg.operating.pinion_speed_rpm;
        let speeds = &cfg.maps.speeds_rpm;
        let off_axis = !speeds.iter().any(|&v| v <= rpm) || !speeds.iter().any(|&v| v >= rpm);
        if cfg.simulation.model == tribogear::config::ContactModel::Tdc && off_axis {
            bail!(
                "operating.pinion_speed_rpm = {rpm} rpm lies outside maps.speeds_rpm = {speeds:?} of the map {} that would be built for it (speed never clamps): add the speed to maps.speeds_rpm or run at a tabulated speed",
                path.display()
            );
        }
        eprintln!(
            "default map {} is missing: building it (once)",
            path.display()
        );
        build_map(cfg, &path, None, None, None)?;
    }
    let m = read_map(&path)?;
    m.check_physics(cfg, &path.display().to_string())?;
    Ok((m, path))
}

pub(super) fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let (i, n) = s
        .split_once('/')
        .context("--shard must look like I/N, e.g. 2/8")?;
    let (i, n): (usize, usize) = (i.trim().parse()?, n.trim().parse()?);
    if n == 0 || i == 0 || i > n {
        bail!("--shard {s}: need 1 <= I <= N");
    }
    Ok((i - 1, n))
}

fn checkpoint_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".ckpt");
    out.with_file_name(name)
}

/// The signal (SIGINT, SIGTERM) that asked a running build to stop, 0 while none did.
static STOP_SIGNAL: OnceLock<Arc<AtomicUsize>> = OnceLock::new();
/// Set once a stop was asked for, and after a build: a further signal then ends the
/// process at once (the default action).
static STOP_ARMED: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The stop flag of `maps build`, with the handlers installed on first use: the first
/// SIGINT/SIGTERM during a build sets it (the build writes its checkpoint and exits), a
/// second one, or one after the build, terminates as usual.
pub(super) fn stop_signal() -> &'static Arc<AtomicUsize> {
    STOP_SIGNAL.get_or_init(|| {
        let flag = Arc::new(AtomicUsize::new(0));
        let armed = STOP_ARMED
            .get_or_init(|| Arc::new(AtomicBool::new(false)))
            .clone();
        for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            // the conditional default first: it sees `armed` as it was before this signal
            let ok = signal_hook::flag::register_conditional_default(sig, armed.clone())
                .and_then(|_| signal_hook::flag::register(sig, armed.clone()))
                .and_then(|_| signal_hook::flag::register_usize(sig, flag.clone(), sig as usize));
            if let Err(e) = ok {
                eprintln!("warning: no handler for signal {sig} ({e}): an interrupted build keeps only its last checkpoint");
            }
        }
        flag
    })
}

/// Dropped when a build ends, however it ends: signals terminate the process again.
pub(super) struct RestoreSignals;

impl Drop for RestoreSignals {
    fn drop(&mut self) {
        if let Some(a) = STOP_ARMED.get() {
            a.store(true, Ordering::SeqCst);
        }
    }
}

/// `OUT.lock`, held while a build writes OUT (and its checkpoint): a second build of the
/// same target is refused while the first runs. Removed when dropped.
struct BuildLock(PathBuf);

impl BuildLock {
    fn acquire(out: &Path) -> Result<Self> {
        let mut name = out.file_name().unwrap_or_default().to_os_string();
        name.push(".lock");
        let lock = out.with_file_name(name);
        if let Some(dir) = lock.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&lock)
            {
                Ok(mut f) => {
                    use std::io::Write;
                    writeln!(f, "{}", std::process::id())?;
                    return Ok(Self(lock));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&lock).unwrap_or_default();
                    match text.trim().parse::<u32>() {
                        Ok(pid) if tribogear::io::process_alive(pid) => bail!(
                            "another `maps build` (pid {pid}) is building {}: refusing to build \
                             it twice at once (lock file {}; if that process is not a build, \
                             delete the lock file)",
                            out.display(),
                            lock.display()
                        ),
                        _ => {
                            eprintln!(
                                "removing the stale lock {} (its build no longer runs)",
                                lock.display()
                            );
                            let _ = std::fs::remove_file(&lock);
                        }
                    }
                }
                Err(e) => {
                    return Err(e).with_context(|| format!("creating {}", lock.display()));
                }
            }
        }
        bail!("cannot take the lock {}", lock.display())
    }
}

impl Drop for BuildLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Merge the solved points of the map file `path` (a checkpoint, or a temporary file left by
/// a killed build) into `map` when it holds the same grid and physics; says what it did.
fn absorb(map: &mut ContactMap, path: &Path, what: &str) -> bool {
    match read_map(path) {
        Ok(old)
            if old.grid == map.grid
                && old.provenance.physics_hash == map.provenance.physics_hash =>
        {
            let before = map.done.iter().filter(|d| **d != 0).count();
            if map.merge(&old).is_err() {
                return false;
            }
            let after = map.done.iter().filter(|d| **d != 0).count();
            map.provenance.build_wall_s =
                map.provenance.build_wall_s.max(old.provenance.build_wall_s);
            eprintln!(
                "resuming from {what} {}: {} points solved there ({} new)",
                path.display(),
                old.done.iter().filter(|d| **d != 0).count(),
                after - before
            );
            true
        }
        Ok(_) => {
            eprintln!(
                "ignoring {what} {}: another grid or configuration",
                path.display()
            );
            false
        }
        Err(e) => {
            eprintln!("ignoring {what} {}: {e:#}", path.display());
            false
        }
    }
}

/// Build (or resume) the map of `cfg` into `out`; used by `maps build` and by `simulate` when
/// the default map is missing. With `stop_after`, at most that many points are solved and
/// only the checkpoint is written (returns `None`). Holds `OUT.lock` throughout; resumes from
/// the checkpoint and from temporary files of killed builds of the same target (then removed).
/// SIGINT/SIGTERM: the points being solved finish, the checkpoint is written, and
/// [`Interrupted`] is returned.
pub fn build_map(
    cfg: &Config,
    out: &Path,
    threads: Option<usize>,
    shard: Option<(usize, usize)>,
    stop_after: Option<usize>,
) -> Result<Option<ContactMap>> {
    let pair = GearPair::from_config(cfg)?;
    let ckpt = checkpoint_path(out);
    let _lock = BuildLock::acquire(out)?;
    let stop = stop_signal();
    let _restore = RestoreSignals;
    let mut map = ContactMap::empty(cfg, &pair)?;
    if ckpt.exists() {
        absorb(&mut map, &ckpt, "checkpoint");
    }
    // killed during a checkpoint or the final write: complete temporary files, never renamed
    let stale: Vec<PathBuf> = tribogear::io::stale_temps_of(&ckpt)
        .into_iter()
        .chain(tribogear::io::stale_temps_of(out))
        .collect();
    for t in &stale {
        absorb(&mut map, t, "the temporary file of an interrupted build");
    }
    let mut todo: Vec<usize> = match shard {
        Some((i, n)) => map
            .grid
            .shard_points(i, n)
            .into_iter()
            .filter(|p| map.done[*p] == 0)
            .collect(),
        None => map.missing(),
    };
    let stopping = stop_after.is_some_and(|n| n < todo.len());
    if let Some(n) = stop_after {
        todo.truncate(n);
    }
    let solver = PointSolver::new(cfg, &pair);
    let pb = ProgressBar::new(todo.len() as u64);
    pb.set_style(
        ProgressStyle::with_template(
            "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} points, {per_sec}, ETA {eta}",
        )
        .expect("template"),
    );
    pb.set_message(format!("maps build {}", out.display()));
    let t0 = Instant::now();
    let wall_before = map.provenance.build_wall_s;
    let grid = map.grid.clone();
    let shared = Mutex::new((map, Instant::now()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()?;
    let stopped = || stop.load(Ordering::SeqCst) != 0;
    pool.install(|| {
        solve_points_until(&solver, &grid, &todo, &stopped, |r| {
            let mut g = shared.lock().expect("lock");
            g.0.insert(&r);
            pb.inc(1);
            if g.1.elapsed().as_secs_f64() > 10.0 && !stopped() {
                g.0.provenance.build_wall_s = wall_before + t0.elapsed().as_secs_f64();
                if let Err(e) = g.0.write(&ckpt) {
                    pb.println(format!("warning: checkpoint not written: {e}"));
                }
                g.1 = Instant::now();
            }
        })
    });
    pb.finish_and_clear();
    let (mut map, _) = shared.into_inner().expect("lock");
    map.provenance.build_wall_s = wall_before + t0.elapsed().as_secs_f64();
    map.failures.sort();
    let signal = stop.load(Ordering::SeqCst);
    if stopping || signal != 0 {
        map.write(&ckpt)
            .with_context(|| format!("writing {}", ckpt.display()))?;
        for t in &stale {
            let _ = std::fs::remove_file(t);
        }
        if signal != 0 {
            let kept = map.done.iter().filter(|d| **d != 0).count();
            return Err(Interrupted {
                signal: signal as i32,
                message: format!(
                    "maps build {} interrupted: checkpoint {} keeps {kept} of {} points; run \
                     the same command again to resume",
                    out.display(),
                    ckpt.display(),
                    map.done.len()
                ),
            }
            .into());
        }
        return Ok(None);
    }
    map.write(out)
        .with_context(|| format!("writing {}", out.display()))?;
    let _ = std::fs::remove_file(&ckpt);
    for t in &stale {
        let _ = std::fs::remove_file(t);
    }
    Ok(Some(map))
}

/// What `maps build --out OUT` does with an existing OUT (no `--force`): nothing when it is
/// this configuration's map with every point (of the shard) solved; otherwise an error, so
/// that a map of another configuration, or a foreign file, is never overwritten silently.
fn existing_target(
    cfg: &Config,
    out: &Path,
    shard: Option<(usize, usize)>,
) -> Result<Option<ContactMap>> {
    if !out.exists() {
        return Ok(None);
    }
    let hint = "use --force to overwrite it, or choose another --out";
    let map = read_map(out)
        .with_context(|| format!("{} exists and is not a usable map; {hint}", out.display()))?;
    map.check_physics(cfg, &out.display().to_string())
        .with_context(|| format!("{} exists; {hint}", out.display()))?;
    let pair = GearPair::from_config(cfg)?;
    if map.grid != tribogear::maps::MapGrid::from_config(cfg, &pair) {
        bail!("{} exists with other axes; {hint}", out.display());
    }
    let points = match shard {
        Some((i, n)) => map.grid.shard_points(i, n),
        None => (0..map.done.len()).collect(),
    };
    let missing = points.iter().filter(|&&p| map.done[p] == 0).count();
    if missing > 0 {
        bail!(
            "{} exists, built for this configuration but with {missing} of {} points not \
             solved (a shard or another build's output?); {hint}",
            out.display(),
            points.len()
        );
    }
    eprintln!(
        "{} is already this configuration's complete map ({} points): nothing to do",
        out.display(),
        points.len()
    );
    Ok(Some(map))
}

fn build(a: BuildArgs) -> Result<()> {
    let cfg = load_config(a.config.config.as_deref())?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let out = a.out.unwrap_or_else(|| {
        let p = default_map_path(a.config.config.as_deref(), &cfg);
        match shard {
            Some((i, n)) => p.with_extension(format!("shard-{}-of-{n}.h5", i + 1)),
            None => p,
        }
    });
    if let Some(c) = &a.config.config {
        refuse_input_as_output("--out", &out, &[c])?;
    }
    let existing = if a.force {
        None
    } else {
        existing_target(&cfg, &out, shard)?
    };
    let map = match existing {
        Some(m) => m,
        None => {
            let Some(map) = build_map(&cfg, &out, a.threads, shard, a.stop_after)? else {
                eprintln!(
                    "stopped early; checkpoint {} kept: run again to resume",
                    checkpoint_path(&out).display()
                );
                return Ok(());
            };
            let done = map.done.iter().filter(|d| **d != 0).count();
            eprintln!(
                "wrote {}: {done}/{} points, {} failed, {:.1} s solving",
                out.display(),
                map.done.len(),
                map.failures.len(),
                map.provenance.build_wall_s
            );
            map
        }
    };
    let failed = map.failures.len();
    if failed > 0 {
        bail!("{failed} points failed; first: {}", map.failures[0].1);
    }
    Ok(())
}

fn merge(a: MergeArgs) -> Result<()> {
    let mut it = a.shards.iter();
    let first = it.next().expect("clap requires one");
    let inputs: Vec<&Path> = a.shards.iter().map(PathBuf::as_path).collect();
    refuse_input_as_output("--out", &a.out, &inputs)?;
    let mut map = read_map(first)?;
    for p in it {
        let other = read_map(p)?;
        map.merge(&other)
            .with_context(|| format!("merging {}", p.display()))?;
    }
    map.require_complete()
        .context("the shards do not cover the whole grid")?;
    map.write(&a.out)?;
    eprintln!("merged {} shards into {}", a.shards.len(), a.out.display());
    Ok(())
}

#[derive(Serialize)]
struct Info {
    file: String,
    program: String,
    git_commit: String,
    physics_hash: String,
    created_unix_s: i64,
    build_wall_s: f64,
    axes: serde_json::Value,
    points: usize,
    done: usize,
    failed: Vec<serde_json::Value>,
    checksums: String,
    datasets: Vec<String>,
    solver_settings: serde_json::Value,
}

fn info(a: InfoArgs) -> Result<()> {
    let map = read_map(&a.file)?;
    let h5 = tribogear::io::h5::H5Reader::open(&a.file)?;
    let names = h5.dataset_names();
    let checksums = if h5
        .attr_str("/", tribogear::maps::integrity::CHECKSUM_SCHEME_ATTR)
        .is_err()
    {
        "absent (written before maps carried checksums)"
    } else if super::globals().skip_map_checksums {
        "present, not tested (--skip-map-checksums)"
    } else {
        "blake3 per dataset, all match"
    };
    let g = &map.grid;
    let i = Info {
        file: a.file.display().to_string(),
        program: map.provenance.program.clone(),
        git_commit: map.provenance.git_commit.clone(),
        physics_hash: map.provenance.physics_hash.clone(),
        created_unix_s: map.provenance.created_unix_s,
        build_wall_s: map.provenance.build_wall_s,
        axes: serde_json::json!({
            "speed_rpm": g.speeds_rpm, "load_n": g.loads_n, "position_m": g.positions_m, "crack": g.cracks,
        }),
        points: map.done.len(),
        done: map.done.iter().filter(|d| **d != 0).count(),
        failed: map
            .failures
            .iter()
            .map(|(idx, m)| {
                let (s, l, p) = g.unflat(*idx);
                serde_json::json!({"index": idx, "speed_rpm": g.speeds_rpm[s], "load_n": g.loads_n[l], "position_m": g.positions_m[p], "error": m})
            })
            .collect(),
        checksums: checksums.into(),
        datasets: names,
        solver_settings: serde_json::from_str(&map.provenance.solver_settings).unwrap_or_default(),
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&i)?);
    } else {
        println!(
            "{}: {} ({}), physics {}",
            i.file,
            i.program,
            i.git_commit,
            &i.physics_hash[..12]
        );
        println!(
            "  axes: {} speeds, {} loads [{:.4e}, {:.4e}] N, {} positions [{:.4e}, {:.4e}] m, {} cracks",
            g.speeds_rpm.len(),
            g.loads_n.len(),
            g.loads_n[0],
            g.loads_n[g.loads_n.len() - 1],
            g.positions_m.len(),
            g.positions_m[0],
            g.positions_m[g.positions_m.len() - 1],
            g.cracks.len()
        );
        println!(
            "  points: {}/{} done, {} failed, {:.1} s solving",
            i.done,
            i.points,
            i.failed.len(),
            i.build_wall_s
        );
        for f in i.failed.iter().take(10) {
            println!("  failed: {f}");
        }
        println!("  checksums: {}", i.checksums);
        println!("  datasets: {}", i.datasets.join(", "));
    }
    Ok(())
}

fn verify(a: VerifyArgs) -> Result<()> {
    let cfg = load_config(a.config.config.as_deref())?;
    let path = a
        .maps
        .unwrap_or_else(|| default_map_path(a.config.config.as_deref(), &cfg));
    let map = read_map(&path)?;
    map.check_physics(&cfg, &path.display().to_string())?;
    let opts = VerifyOptions {
        samples: a.samples,
        speed_samples: a.speed_samples,
        seed: a.seed,
    };
    let progress = super::progress::Progress::new("maps verify", "solves");
    let report = verify_map(&cfg, &map, opts, &|done, total| {
        progress.set(done as u64, total as u64)
    })?;
    progress.finish();
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("maps verify {}: {} samples", path.display(), report.samples);
        println!(
            "  (relative to max(|exact|, {} x the map's largest value); samples above a bound \
             are solved again with {} instead of {} EHL nodes: \"beyond resolution\" is the \
             error in excess of the reference's own discretisation error)",
            report.rel_err_floor_fraction_of_max, report.refined_solver_nodes, report.solver_nodes
        );
        let print = |q: &std::collections::BTreeMap<String, ErrStat>| {
            for (k, v) in q {
                let bound = BOUNDS.iter().find(|b| b.0 == k).map(|b| b.1);
                println!(
                    "  {k:<12} max {:.3e}  rms {:.3e}{}{}",
                    v.max_rel_err,
                    v.rms_rel_err,
                    match bound {
                        Some(b) if v.max_rel_err <= b => format!("  (bound {b:.1e}: met)"),
                        Some(b) => format!(
                            "  (bound {b:.1e}: exceeded at {} samples; beyond the solver's \
                             resolution {:.3e}: {})",
                            v.above_bound,
                            v.max_rel_err_beyond_solver_resolution,
                            if v.max_rel_err_beyond_solver_resolution <= b {
                                "met"
                            } else {
                                "EXCEEDED"
                            }
                        ),
                        None => String::new(),
                    },
                    if v.non_finite > 0 {
                        format!("  {} NON-FINITE", v.non_finite)
                    } else {
                        String::new()
                    }
                );
            }
        };
        print(&report.quantities);
        for (k, b) in BOUNDS {
            let rows: Vec<_> = report
                .above_bound
                .iter()
                .filter(|r| r.quantity == k)
                .take(a.list)
                .collect();
            if rows.is_empty() {
                continue;
            }
            println!(
                "  {k} above its bound {b:.1e} (largest {} shown):",
                rows.len()
            );
            println!(
                "    {:>9} {:>10} {:>11} {:>12} {:>12} {:>12} {:>9} {:>9}",
                "speed_rpm",
                "load_n",
                "position_m",
                "lookup",
                "solver",
                "refined",
                "rel_err",
                "beyond"
            );
            for r in rows {
                println!(
                    "    {:>9.1} {:>10.1} {:>11.5e} {:>12.5e} {:>12.5e} {:>12} {:>9.2e} {:>9.2e}",
                    r.speed_rpm,
                    r.load_n,
                    r.position_m,
                    r.lookup,
                    r.solver,
                    r.refined.map_or("failed".into(), |v| format!("{v:.5e}")),
                    r.rel_err,
                    r.rel_err_beyond_solver_resolution
                );
            }
        }
        if report.refined_failed > 0 {
            println!(
                "  {} of {} refined solves failed: those samples keep their whole error",
                report.refined_failed, report.refined_samples
            );
        }
        if !report.off_node_speeds_rpm.is_empty() {
            println!(
                "  of which at the off-node speeds {:?} rpm ({} samples):",
                report
                    .off_node_speeds_rpm
                    .iter()
                    .map(|s| (s * 10.0).round() / 10.0)
                    .collect::<Vec<_>>(),
                report.off_node_samples
            );
            print(&report.off_node_quantities);
        }
    }
    let bad: Vec<String> = report
        .quantities
        .iter()
        .filter(|(_, v)| v.non_finite > 0)
        .map(|(k, v)| format!("{k} ({} of {})", v.non_finite, v.n() + v.non_finite))
        .collect();
    if !bad.is_empty() {
        bail!(
            "maps verify {}: non-finite values or errors in {} (a NaN is a failure, not a zero error)",
            path.display(),
            bad.join(", ")
        );
    }
    Ok(())
}
