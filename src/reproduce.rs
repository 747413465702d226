//! The paper's study end to end into one folder (`tribogear reproduce`): the three contact
//! models over the crack severities, the check mode on the most severe case, figures 4b-9,
//! the data behind them and a markdown report that sets each finding of the paper next to
//! what this program gets. Pure study logic: the CLI loads the configuration and the map,
//! shows the progress this reports and prints the report's path. A layer above `study` and
//! `plot` (it runs the one and draws with the other; `plot` draws `study`'s tables).

use crate::config::{Config, ContactModel};
use crate::dynamics::case::{simulate_in, CaseCache, CaseError};
use crate::dynamics::coupled::{check, CheckError, CheckSettings};
use crate::io::h5::H5Error;
use crate::maps::ContactMap;
use crate::output::{write_check_h5, write_simulation_h5};
use crate::plot::{self, figures, PlotError, SimRecord};
use crate::provenance::CsvHeader;
use crate::stiffness::mesh::MeshStiffness;
use crate::study::report::{self, CheckSummary, ModelRun, StudySummary, PAPER_CLUSTER_BAND_HZ};
use crate::study::sweep::{self, run_cases, SweepError};
use crate::study::{cluster, revolution_spectrum};
use std::path::{Path, PathBuf};

/// What can stop the study.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    #[error("cracks: give at least one crack severity")]
    NoCracks,
    #[error("check cycles {0}: must be a finite number >= 0 (0 skips the check)")]
    CheckCycles(f64),
    #[error(transparent)]
    Model(#[from] crate::Error),
    #[error(transparent)]
    Stiffness(#[from] crate::stiffness::error::StiffnessError),
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error(transparent)]
    Check(#[from] CheckError),
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error(transparent)]
    H5(#[from] H5Error),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("figure {name}: {source}")]
    Figure {
        name: String,
        source: Box<PlotError>,
    },
    #[error("writing {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// How the study reports its progress (the CLI draws it).
pub struct Progress<'a> {
    /// A stage begins (a short phrase).
    pub stage: &'a dyn Fn(&str),
    /// Cases of the indicator sweep done of all (called from worker threads).
    pub sweep: &'a (dyn Fn(u64, u64) + Sync),
    /// The check mode's progress (done, total).
    pub check: &'a mut dyn FnMut(u64, u64),
}

/// Draw figure `f` as `out/figures/name` (PNG and SVG).
fn fig(out: &Path, name: &str, f: Result<plot::Figure, PlotError>) -> Result<(), ReproduceError> {
    let figure_err = |source| ReproduceError::Figure {
        name: name.to_string(),
        source: Box::new(source),
    };
    let f = f.map_err(figure_err)?;
    plot::figure(&f, &out.join("figures").join(name)).map_err(figure_err)?;
    Ok(())
}

/// Write `bytes` to `path` through a temporary file.
fn write(path: &Path, bytes: &[u8]) -> Result<(), ReproduceError> {
    crate::io::write_atomic(path, bytes).map_err(|source| ReproduceError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Run the study of `cfg` on `map` (read from `map_path`) over the crack severities `cracks`
/// (the largest is the case of figures 6-8 and of the check mode, over `check_cycles` mesh
/// cycles, 0 to skip it) into the folder `out` (`data/`, `figures/`, `report.md`);
/// `sweep_header` heads the sweep table. Returns the report's path.
#[allow(clippy::too_many_arguments)]
pub fn reproduce(
    cfg: &Config,
    map: &ContactMap,
    map_path: &Path,
    cracks: &[f64],
    check_cycles: f64,
    out: &Path,
    sweep_header: &CsvHeader,
    progress: Progress,
) -> Result<PathBuf, ReproduceError> {
    let Progress {
        stage,
        sweep: sweep_progress,
        check: check_progress,
    } = progress;
    if cracks.is_empty() {
        return Err(ReproduceError::NoCracks);
    }
    let mut cracks = cracks.to_vec();
    cracks.sort_by(f64::total_cmp);
    let worst = *cracks.last().expect("non-empty");
    if !(check_cycles.is_finite() && check_cycles >= 0.0) {
        return Err(ReproduceError::CheckCycles(check_cycles));
    }
    for d in ["data", "figures"] {
        let dir = out.join(d);
        std::fs::create_dir_all(&dir).map_err(|source| ReproduceError::Io { path: dir, source })?;
    }
    let hash = map.provenance.physics_hash.clone();
    let fp = cfg.operating.pinion_speed_rpm / 60.0;
    let z = cfg.gear.teeth_pinion;
    let f_mesh = fp * z as f64;

    // figure 4b: mesh stiffness
    stage("mesh stiffness");
    let healthy = MeshStiffness::from_config(cfg, 0.0)?
        .revolution(cfg.stiffness.samples_per_mesh)?
        .stats();
    let cracked = MeshStiffness::from_config(cfg, worst)?
        .revolution(cfg.stiffness.samples_per_mesh)?
        .stats();
    let stiff_cracks: Vec<f64> = {
        let mut v = vec![0.0, worst / 2.0, worst];
        v.dedup();
        v
    };
    fig(
        out,
        "fig4b_mesh_stiffness",
        figures::mesh_stiffness(cfg, &stiff_cracks, Some(4.0), 64, None)
            .map(|f| f.lettered(&["(b)"])),
    )?;

    // figures 6-8: the three models at the worst crack, and TDC over the cracks for figure 5
    stage(&format!("time series of the three models at crack {worst}"));
    let mut runs = Vec::new();
    let mut records = Vec::new();
    // the runs share their structures and map laws
    let cache = CaseCache::new(Some(map));
    for m in report::MODELS {
        let c = report::run_config(cfg, m, worst);
        let sim = simulate_in(&cache, &c, None, |_, _| {})?;
        let file = out
            .join("data")
            .join(format!("run_{}_{worst}.h5", m.name()));
        write_simulation_h5(&file, &c, &sim, &hash)?;
        runs.push(ModelRun::of(m, worst, &sim, &c, file.display().to_string()));
        records.push(SimRecord::read(&file, "")?);
    }
    let tdc_quasi_static_dte = report::tdc_quasi_static_dte(cfg, map, worst)?;
    let labels: Vec<String> = runs.iter().map(|r| r.model.name().to_uppercase()).collect();
    // the mesh modes of each model's own linearisation, as its run file stores them
    let naturals = runs
        .iter()
        .map(|r| {
            let h5 = crate::io::h5::H5Reader::open(Path::new(&r.file))?;
            Ok(crate::output::mesh_modes_of_run(&h5, "/", cfg)?.0)
        })
        .collect::<Result<Vec<Vec<f64>>, ReproduceError>>()?;
    let natural = naturals[2].clone();
    fig(
        out,
        "fig4b_mesh_stiffness_runs",
        figures::mesh_stiffness_from_runs(
            &records,
            &labels,
            4.0,
            Some(&format!(
                "Mesh stiffness under the dynamic tooth force, crack {:.0} %, {:.0} rpm, {:.0} N m",
                100.0 * worst,
                cfg.operating.pinion_speed_rpm,
                cfg.operating.pinion_torque_n_m
            )),
        ),
    )?;
    for (sig, letter) in [("dte", "(a)"), ("z_p", "(b)"), ("x_p", "(c)")] {
        fig(
            out,
            &format!("fig6_timeseries_{sig}"),
            figures::timeseries(&records[1..], &labels[1..], sig, Some(2.0), None)
                .map(|f| f.lettered(&[letter])),
        )?;
    }
    for (((r, name), nat), letter) in records
        .iter()
        .zip(["traditional", "ddc", "tdc"])
        .zip(&naturals)
        .zip(["(a)", "(b)", "(c)"])
    {
        let opts = figures::SpectrumOptions {
            fmin_hz: 0.0,
            fmax_hz: Some(4.0 * f_mesh.max(PAPER_CLUSTER_BAND_HZ.1 / 4.0)),
            log: true,
            natural_hz: nat.clone(),
            title: None,
        };
        fig(
            out,
            &format!("fig7_spectrum_{name}"),
            figures::spectrum(r, "dte", &opts).map(|f| f.lettered(&[letter])),
        )?;
    }
    let tdc_spec = {
        let r = &records[2];
        let (x, _) = (r.signal("dte")?.data.clone(), ());
        revolution_spectrum(&x, r.dt_s, fp)
    };
    let band = PAPER_CLUSTER_BAND_HZ;
    let clus = cluster(&tdc_spec, band, f_mesh);
    {
        let opts = figures::SpectrumOptions {
            fmin_hz: band.0,
            fmax_hz: Some(band.1),
            log: false,
            natural_hz: natural.clone(),
            title: Some(format!(
                "DTE spectrum {:.1}-{:.1} kHz: {}",
                band.0 / 1e3,
                band.1 / 1e3,
                records[2].case_label()
            )),
        };
        fig(
            out,
            "fig8_cluster_tdc",
            figures::spectrum(&records[2], "dte", &opts),
        )?;
    }
    stage("film and friction along the path (figure 5)");
    let film_cracks: Vec<f64> = stiff_cracks.clone();
    fig(
        out,
        "fig5_film_map",
        figures::film_from_map(cfg, map, &film_cracks, 1.0, None),
    )?;
    let mut film_runs = Vec::new();
    for &c in &film_cracks {
        let cc = report::run_config(cfg, ContactModel::Tdc, c);
        let file = out.join("data").join(format!("run_tdc_{c}.h5"));
        if !file.exists() {
            let sim = simulate_in(&cache, &cc, None, |_, _| {})?;
            write_simulation_h5(&file, &cc, &sim, &hash)?;
        }
        film_runs.push(SimRecord::read(&file, "")?);
    }
    let film_labels: Vec<String> = film_cracks
        .iter()
        .map(|c| format!("crack {:.0} %", c * 100.0))
        .collect();
    fig(
        out,
        "fig5_film_runs",
        figures::film_from_runs(&film_runs, &film_labels, None),
    )?;

    // figure 9: the indicator study
    stage("indicator sweep");
    let cases = report::sweep_cases(cfg, &cracks);
    let done = std::sync::atomic::AtomicU64::new(0);
    let total = cases.len() as u64;
    let rows = run_cases(cfg, Some(map), &cases, None, &|| {
        let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        sweep_progress(d, total)
    })?;
    let csv = sweep::to_csv(sweep_header, &rows);
    write(&out.join("data").join("sweep.csv"), csv.as_bytes())?;
    let fig9_title = format!(
        "Condition indicators against crack severity, {:.0} rpm, {:.0} N m",
        cfg.operating.pinion_speed_rpm, cfg.operating.pinion_torque_n_m
    );
    fig(
        out,
        "fig9_indicators",
        figures::indicators(&rows, Some(&fig9_title)),
    )?;

    // check mode on the worst case
    let check_summary = if check_cycles > 0.0 {
        stage(&format!(
            "check mode ({} mesh cycles, fully coupled)",
            check_cycles
        ));
        let c = report::run_config(cfg, ContactModel::Tdc, worst);
        let settings = CheckSettings {
            cycles: check_cycles,
            ..CheckSettings::default()
        };
        let res = check(&c, map, &settings, check_progress)?;
        let file = out.join("data").join("check.h5");
        write_check_h5(&file, &c, &res, &hash)?;
        let sur = SimRecord::read(&file, "surrogate")?;
        let cou = SimRecord::read(&file, "coupled")?;
        fig(
            out,
            "check_overlay_dte",
            figures::overlay(&sur, &cou, ["surrogate", "coupled"], "dte", None, None),
        )?;
        Some(CheckSummary::of(check_cycles, &res))
    } else {
        None
    };

    let summary = StudySummary {
        config_hash: cfg.hash_hex(),
        git_commit: crate::provenance::GIT_COMMIT.into(),
        map: map_path.display().to_string(),
        f_pinion_hz: fp,
        f_mesh_hz: f_mesh,
        natural_frequencies_hz: natural,
        stiffness_healthy_mean_n_per_m: healthy.mean,
        stiffness_cracked_min_n_per_m: cracked.min,
        runs,
        tdc_quasi_static_dte,
        cluster: clus,
        sweep: rows,
        check: check_summary,
    };
    write(
        &out.join("data").join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    let mut text = summary.markdown(cfg, worst);
    text.push_str(&report::robustness_markdown(cfg, map)?);
    let report = out.join("report.md");
    write(&report, text.as_bytes())?;
    Ok(report)
}
