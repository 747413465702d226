//! `tribogear reproduce`: the paper's study end to end into one folder: the maps (built if
//! missing), the three contact models over the crack severities, the check mode on the
//! most severe case, the figures 4b-9 and a markdown report that sets each finding of the
//! paper next to what this program gets.

use super::maps::load_or_build_map;
use super::sweep::run_cases;
use super::{load_config, ConfigArg};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use tribogear::config::ContactModel;
use tribogear::dynamics::case::{simulate_in, CaseCache};
use tribogear::dynamics::coupled::{check, CheckSettings};
use tribogear::output::{write_check_h5, write_simulation_h5};
use tribogear::plot::{self, figures, SimRecord};
use tribogear::stiffness::mesh::MeshStiffness;
use tribogear::study::report::{self, CheckSummary, ModelRun, StudySummary, PAPER_CLUSTER_BAND_HZ};
use tribogear::study::sweep;
use tribogear::study::{cluster, revolution_spectrum};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Contact map (default: the config's default map, built if missing).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "reproduce")]
    out: PathBuf,
    /// Crack severities of the study (the last is the case of figures 6-8 and the check).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,0.1,0.2,0.3,0.4,0.5,0.6,0.7"
    )]
    cracks: Vec<f64>,
    /// Mesh cycles of the check-mode window (0 skips the check).
    #[arg(long, value_name = "N", default_value_t = 10.0)]
    check_cycles: f64,
}

fn fig(out: &Path, name: &str, f: Result<plot::Figure, plot::PlotError>) -> Result<()> {
    let f = f.with_context(|| format!("figure {name}"))?;
    plot::figure(&f, &out.join("figures").join(name)).with_context(|| format!("drawing {name}"))?;
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    let cfg = load_config(a.config.config.as_deref())?;
    if a.cracks.is_empty() {
        bail!("--cracks: give at least one crack severity");
    }
    let mut cracks = a.cracks.clone();
    cracks.sort_by(f64::total_cmp);
    let worst = *cracks.last().expect("non-empty");
    if !(a.check_cycles.is_finite() && a.check_cycles >= 0.0) {
        bail!(
            "--check-cycles {}: must be a finite number >= 0 (0 skips the check)",
            a.check_cycles
        );
    }
    // the sweep's cases run in parallel, each with its record
    super::check_memory_budget(
        super::recorded_steps(&cfg),
        rayon::current_num_threads().min(2 * cracks.len()) as f64,
    )?;
    let (map, map_path) = load_or_build_map(a.config.config.as_deref(), &cfg, a.maps.as_deref())?;
    let out = &a.out;
    for d in ["data", "figures"] {
        std::fs::create_dir_all(out.join(d))
            .with_context(|| format!("creating {}", out.join(d).display()))?;
    }
    let hash = map.provenance.physics_hash.clone();
    let fp = cfg.operating.pinion_speed_rpm / 60.0;
    let z = cfg.gear.teeth_pinion;
    let f_mesh = fp * z as f64;

    // figure 4b: mesh stiffness
    eprintln!("reproduce: mesh stiffness");
    let healthy = MeshStiffness::from_config(&cfg, 0.0)?
        .revolution(cfg.stiffness.samples_per_mesh)?
        .stats();
    let cracked = MeshStiffness::from_config(&cfg, worst)?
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
        figures::mesh_stiffness(&cfg, &stiff_cracks, Some(4.0), 64, None)
            .map(|f| f.lettered(&["(b)"])),
    )?;

    // figures 6-8: the three models at the worst crack, and TDC over the cracks for figure 5
    eprintln!("reproduce: time series of the three models at crack {worst}");
    let mut runs = Vec::new();
    let mut records = Vec::new();
    // the runs share their structures and map laws
    let cache = CaseCache::new(Some(&map));
    for m in report::MODELS {
        let c = report::run_config(&cfg, m, worst);
        let sim = simulate_in(&cache, &c, None, |_, _| {})?;
        let file = out
            .join("data")
            .join(format!("run_{}_{worst}.h5", m.name()));
        write_simulation_h5(&file, &c, &sim, &hash)?;
        runs.push(ModelRun::of(m, worst, &sim, &c, file.display().to_string()));
        records.push(SimRecord::read(&file, "")?);
    }
    let tdc_quasi_static_dte = report::tdc_quasi_static_dte(&cfg, &map, worst)?;
    let labels: Vec<String> = runs.iter().map(|r| r.model.name().to_uppercase()).collect();
    // the mesh modes of each model's own linearisation, as its run file stores them
    let naturals = runs
        .iter()
        .map(|r| {
            let h5 = tribogear::io::h5::H5Reader::open(std::path::Path::new(&r.file))?;
            Ok(tribogear::output::mesh_modes_of_run(&h5, "/", &cfg)?.0)
        })
        .collect::<Result<Vec<Vec<f64>>>>()?;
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
    eprintln!("reproduce: film and friction along the path (figure 5)");
    let film_cracks: Vec<f64> = stiff_cracks.clone();
    fig(
        out,
        "fig5_film_map",
        figures::film_from_map(&cfg, &map, &film_cracks, 1.0, None),
    )?;
    let mut film_runs = Vec::new();
    for &c in &film_cracks {
        let cc = report::run_config(&cfg, ContactModel::Tdc, c);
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
    eprintln!("reproduce: indicator sweep");
    let rows = run_cases(&cfg, Some(&map), &report::sweep_cases(&cfg, &cracks), None)?;
    let csv = sweep::to_csv(
        &super::sweep::sweep_header(&cfg, Some((&map, &map_path))),
        &rows,
    );
    tribogear::io::write_atomic(&out.join("data").join("sweep.csv"), csv.as_bytes())?;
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
    let check_summary = if a.check_cycles > 0.0 {
        eprintln!(
            "reproduce: check mode ({} mesh cycles, fully coupled)",
            a.check_cycles
        );
        let c = report::run_config(&cfg, ContactModel::Tdc, worst);
        let settings = CheckSettings {
            cycles: a.check_cycles,
            ..CheckSettings::default()
        };
        let pb = indicatif::ProgressBar::new(0);
        let res = check(&c, &map, &settings, |d, t| {
            pb.set_length(t);
            pb.set_position(d);
        })?;
        pb.finish_and_clear();
        let file = out.join("data").join("check.h5");
        write_check_h5(&file, &c, &res, &hash)?;
        let sur = SimRecord::read(&file, "surrogate")?;
        let cou = SimRecord::read(&file, "coupled")?;
        fig(
            out,
            "check_overlay_dte",
            figures::overlay(&sur, &cou, ["surrogate", "coupled"], "dte", None, None),
        )?;
        Some(CheckSummary::of(a.check_cycles, &res))
    } else {
        None
    };

    let summary = StudySummary {
        config_hash: cfg.hash_hex(),
        git_commit: tribogear::provenance::GIT_COMMIT.into(),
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
    tribogear::io::write_atomic(
        &out.join("data").join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    let mut text = summary.markdown(&cfg, worst);
    text.push_str(&report::robustness_markdown(&cfg, &map)?);
    tribogear::io::write_atomic(&out.join("report.md"), text.as_bytes())?;
    println!("{}", out.join("report.md").display());
    Ok(())
}
