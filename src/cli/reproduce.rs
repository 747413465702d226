//! `tribogear reproduce`: the paper's study end to end into one folder: the maps (built if
//! missing), the three contact models over the crack severities, the check mode on the
//! most severe case, the figures 4b-9 and a markdown report that sets each finding of the
//! paper next to what this program gets.

use super::maps::load_or_build_map;
use super::sweep::run_cases;
use super::{load_config, ConfigArg};
use anyhow::{bail, Context, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use tribogear::analysis::indicators::Indicators;
use tribogear::analysis::modes::natural_modes_from_config;
use tribogear::config::{Config, ContactModel};
use tribogear::dynamics::case::simulate;
use tribogear::dynamics::coupled::{check, CheckDiff, CheckSettings};
use tribogear::io::output::{write_check_h5, write_simulation_h5, Summary};
use tribogear::plot::{self, figures, SimRecord};
use tribogear::stiffness::mesh::MeshStiffness;
use tribogear::study::sweep::{self, SweepRow};
use tribogear::study::{amplitude_at, cluster, revolution_spectrum, Cluster};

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

/// Paper values quoted by the report (section 4 of the paper).
const PAPER_P2P_DDC_UM: f64 = 44.29;
const PAPER_P2P_TDC_UM: f64 = 42.25;
const PAPER_CLUSTER_BAND_HZ: (f64, f64) = (4800.0, 5800.0);

#[derive(Serialize)]
struct ModelRun {
    model: String,
    crack: f64,
    dte: Indicators,
    z_p: Indicators,
    x_p: Indicators,
    /// amplitudes of the first four mesh harmonics of the DTE (m)
    mesh_harmonics_m: [f64; 4],
    file: String,
}

#[derive(Serialize)]
struct CheckSummary {
    cycles: f64,
    surrogate: Indicators,
    coupled: Indicators,
    diff: CheckDiff,
    speedup: f64,
    coupled_wall_s: f64,
}

#[derive(Serialize)]
struct StudySummary {
    config_hash: String,
    git_commit: String,
    map: String,
    f_pinion_hz: f64,
    f_mesh_hz: f64,
    natural_frequencies_hz: Vec<f64>,
    stiffness_healthy_mean_n_per_m: f64,
    stiffness_cracked_min_n_per_m: f64,
    runs: Vec<ModelRun>,
    /// DTE of the TDC model at the worst crack with the quasi-static squeeze damper
    /// (`dynamics.film_dynamics = "quasi-static"`) instead of the relaxing film.
    tdc_quasi_static_dte: Indicators,
    cluster: Option<Cluster>,
    sweep: Vec<SweepRow>,
    check: Option<CheckSummary>,
}

fn fig(out: &Path, name: &str, f: Result<plot::Figure, plot::PlotError>) -> Result<()> {
    let f = f.with_context(|| format!("figure {name}"))?;
    plot::figure(&f, &out.join("figures").join(name)).with_context(|| format!("drawing {name}"))?;
    Ok(())
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "**no**"
    }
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
    let modes = natural_modes_from_config(&cfg)?;
    let natural: Vec<f64> =
        modes.mesh_frequencies_hz(tribogear::analysis::modes::LABEL_MIN_MESH_ENERGY);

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
        figures::mesh_stiffness(&cfg, &stiff_cracks, Some(4.0), 64, None),
    )?;

    // figures 6-8: the three models at the worst crack, and TDC over the cracks for figure 5
    eprintln!("reproduce: time series of the three models at crack {worst}");
    let mut runs = Vec::new();
    let mut records = Vec::new();
    for m in [
        ContactModel::Traditional,
        ContactModel::Ddc,
        ContactModel::Tdc,
    ] {
        let mut c = cfg.clone();
        c.simulation.model = m;
        c.crack.severity = worst;
        let sim = simulate(&c, Some(&map), |_, _| {})?;
        let file = out
            .join("data")
            .join(format!("run_{}_{worst}.h5", m.name()));
        write_simulation_h5(&file, &c, &sim, &hash)?;
        let s = Summary::of(&sim);
        let spec = revolution_spectrum(&sim.record.dte, sim.settings.dt_s(), fp);
        runs.push(ModelRun {
            model: m.to_string(),
            crack: worst,
            dte: s.dte,
            z_p: s.z_p,
            x_p: s.x_p,
            mesh_harmonics_m: [1.0, 2.0, 3.0, 4.0].map(|k| amplitude_at(&spec, k * f_mesh)),
            file: file.display().to_string(),
        });
        records.push(SimRecord::read(&file, "")?);
    }
    // the paper's lower TDC vibration against the film model: TDC with the quasi-static damper
    let tdc_quasi_static_dte = {
        let mut c = cfg.clone();
        c.simulation.model = ContactModel::Tdc;
        c.crack.severity = worst;
        c.dynamics.film_dynamics = tribogear::config::FilmDynamics::QuasiStatic;
        Summary::of(&simulate(&c, Some(&map), |_, _| {})?).dte
    };
    let labels: Vec<String> = runs.iter().map(|r| r.model.to_uppercase()).collect();
    for sig in ["dte", "z_p", "x_p"] {
        fig(
            out,
            &format!("fig6_timeseries_{sig}"),
            figures::timeseries(&records[1..], &labels[1..], sig, Some(2.0), None),
        )?;
    }
    for (r, name) in records.iter().zip(["traditional", "ddc", "tdc"]) {
        let opts = figures::SpectrumOptions {
            fmin_hz: 0.0,
            fmax_hz: Some(4.0 * f_mesh.max(PAPER_CLUSTER_BAND_HZ.1 / 4.0)),
            log: true,
            natural_hz: natural.clone(),
            title: Some(format!(
                "DTE spectrum, {}, crack {worst}",
                name.to_uppercase()
            )),
        };
        fig(
            out,
            &format!("fig7_spectrum_{name}"),
            figures::spectrum(r, "dte", &opts),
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
                "DTE spectrum {:.1}-{:.1} kHz, TDC, crack {worst}",
                band.0 / 1e3,
                band.1 / 1e3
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
        let mut cc = cfg.clone();
        cc.simulation.model = ContactModel::Tdc;
        cc.crack.severity = c;
        let file = out.join("data").join(format!("run_tdc_{c}.h5"));
        if !file.exists() {
            let sim = simulate(&cc, Some(&map), |_, _| {})?;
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
    let cases = sweep::grid(
        &[
            ContactModel::Traditional,
            ContactModel::Ddc,
            ContactModel::Tdc,
        ],
        &cracks,
        &[cfg.operating.pinion_speed_rpm],
    );
    let rows = run_cases(&cfg, Some(&map), &cases, None)?;
    let csv = sweep::to_csv(&rows);
    tribogear::io::write_atomic(&out.join("data").join("sweep.csv"), csv.as_bytes())?;
    fig(out, "fig9_indicators", figures::indicators(&rows, None))?;

    // check mode on the worst case
    let check_summary = if a.check_cycles > 0.0 {
        eprintln!(
            "reproduce: check mode ({} mesh cycles, fully coupled)",
            a.check_cycles
        );
        let mut c = cfg.clone();
        c.simulation.model = ContactModel::Tdc;
        c.crack.severity = worst;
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
        let per = |r: &tribogear::dynamics::coupled::WindowRun| r.wall_s / r.record.t.len() as f64;
        let sur = SimRecord::read(&file, "surrogate")?;
        let cou = SimRecord::read(&file, "coupled")?;
        fig(
            out,
            "check_overlay_dte",
            figures::overlay(&sur, &cou, ["surrogate", "coupled"], "dte", None, None),
        )?;
        Some(CheckSummary {
            cycles: a.check_cycles,
            surrogate: Indicators::of(&res.surrogate.record.dte),
            coupled: Indicators::of(&res.coupled.record.dte),
            diff: CheckDiff::of(&res.surrogate.record, &res.coupled.record),
            speedup: per(&res.coupled) / per(&res.surrogate),
            coupled_wall_s: res.coupled.wall_s,
        })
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
    let mut report = report(&cfg, &summary, worst);
    report.push_str(&robustness(&cfg, &map)?);
    tribogear::io::write_atomic(&out.join("report.md"), report.as_bytes())?;
    println!("{}", out.join("report.md").display());
    Ok(())
}

/// The report's section on the resonance margin of the case and the paper's findings as
/// judged by `tribogear::study` (the one-at-a-time sensitivity is `tribogear sensitivity`).
fn robustness(cfg: &Config, map: &tribogear::maps::ContactMap) -> Result<String> {
    use tribogear::study::{findings, FINDINGS};
    let k = tribogear::dynamics::case::static_mesh_stiffness(cfg, ContactModel::Tdc, Some(map))?;
    let lin = tribogear::analysis::modes::linearisation(cfg, &k)?;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Resonance margin and findings\n\nTDC mean mesh stiffness {:.4e} N/m (`tribogear \
         modes`). Margins of the mesh harmonics to the nearest mode carrying >= 10 % of the \
         mesh strain energy (the paper: 2400 rpm is away from the resonance region):\n\n\
         | harmonic | frequency (Hz) | nearest mode (Hz) | separation |\n|---|---|---|---|",
        lin.stiffness_n_per_m
    );
    for m in &lin.resonance_margin {
        let _ = writeln!(
            o,
            "| {} | {:.0} | {} | {} |",
            m.harmonic,
            m.frequency_hz,
            m.nearest_mode_hz.map_or("-".into(), |f| format!("{f:.0}")),
            m.separation_rel
                .map_or("-".into(), |x| format!("{:.1} %", 100.0 * x))
        );
    }
    let f = findings(cfg, map)?;
    let _ = writeln!(o, "\nThe paper's findings judged on DDC/TDC runs at 0/35/70 % (`src/study.rs`; their sensitivity to the unstated parameters: `tribogear sensitivity`, docs/sensitivity.md):\n\n| finding | test | holds |\n|---|---|---|");
    for (i, (name, test)) in FINDINGS.iter().enumerate() {
        let _ = writeln!(o, "| {name} | {test} | {} |", yes(f.holds[i]));
    }
    Ok(o)
}

/// The markdown report: each finding of the paper next to this program's number.
fn report(cfg: &Config, s: &StudySummary, worst: f64) -> String {
    let um = |x: f64| x * 1e6;
    let run = |m: &str| s.runs.iter().find(|r| r.model == m).expect("all three run");
    let (tra, ddc, tdc) = (run("traditional"), run("ddc"), run("tdc"));
    let rows =
        |m: &str| -> Vec<&SweepRow> { s.sweep.iter().filter(|r| r.model.name() == m).collect() };
    let rising = |m: &str, f: fn(&SweepRow) -> f64| {
        let r = rows(m);
        r.len() > 1 && f(r[r.len() - 1]) > f(r[0])
    };
    let monotone =
        |m: &str, f: fn(&SweepRow) -> f64| rows(m).windows(2).all(|w| f(w[1]) >= f(w[0]));
    let mut o = String::new();
    let _ = writeln!(o, "# tribogear: the paper's study reproduced\n");
    let _ = writeln!(
        o,
        "Program {} (commit {}), config hash `{}`, map `{}`. Case: {} rpm, {} N m, crack \
         severities {:?}; the figures are in `figures/`, the data in `data/` \
         (`summary.json` holds every number below).\n",
        env!("CARGO_PKG_VERSION"),
        s.git_commit,
        &s.config_hash[..12],
        s.map,
        cfg.operating.pinion_speed_rpm,
        cfg.operating.pinion_torque_n_m,
        s.sweep
            .iter()
            .filter(|r| r.model == ContactModel::Tdc)
            .map(|r| r.crack)
            .collect::<Vec<_>>()
    );
    let _ = writeln!(
        o,
        "| Paper (section 4) | Paper value | This program | Agrees |"
    );
    let _ = writeln!(o, "|---|---|---|---|");
    let _ = writeln!(
        o,
        "| DTE peak-to-peak, DDC, {:.0} % crack (fig. 6) | {PAPER_P2P_DDC_UM} um | {:.2} um | {:+.0} % |",
        worst * 100.0,
        um(ddc.dte.peak_to_peak),
        (um(ddc.dte.peak_to_peak) / PAPER_P2P_DDC_UM - 1.0) * 100.0
    );
    let _ = writeln!(
        o,
        "| DTE peak-to-peak, TDC, {:.0} % crack (fig. 6) | {PAPER_P2P_TDC_UM} um | {:.2} um | {:+.0} % |",
        worst * 100.0,
        um(tdc.dte.peak_to_peak),
        (um(tdc.dte.peak_to_peak) / PAPER_P2P_TDC_UM - 1.0) * 100.0
    );
    let _ = writeln!(
        o,
        "| TDC peak-to-peak below DDC's | 42.25 < 44.29 um | {:.2} vs {:.2} um | {} |",
        um(tdc.dte.peak_to_peak),
        um(ddc.dte.peak_to_peak),
        yes(tdc.dte.peak_to_peak < ddc.dte.peak_to_peak)
    );
    let _ = writeln!(
        o,
        "| TDC waveform shifted down against DDC (film reduces the backlash) | qualitative | mean DTE {:.3} vs {:.3} um | {} |",
        um(tdc.dte.mean),
        um(ddc.dte.mean),
        yes(tdc.dte.mean < ddc.dte.mean)
    );
    let harm = (0..4).all(|k| tdc.mesh_harmonics_m[k] < ddc.mesh_harmonics_m[k]);
    let _ = writeln!(
        o,
        "| First four mesh harmonics of the DTE smaller with lubrication (conclusion 2) | qualitative | TDC/DDC {} | {} |",
        (0..4)
            .map(|k| format!("{:.3}", tdc.mesh_harmonics_m[k] / ddc.mesh_harmonics_m[k]))
            .collect::<Vec<_>>()
            .join(", "),
        yes(harm)
    );
    match &s.cluster {
        Some(c) => {
            let _ = writeln!(
                o,
                "| Frequency cluster in {:.1}-{:.1} kHz with sidebands at the pinion rate (figs. 7-8) | {:.0} Hz spacing | {} sidebands (mesh harmonics excluded), centre {:.0} Hz, median spacing {:.1} Hz | {} |",
                c.band_hz.0 / 1e3,
                c.band_hz.1 / 1e3,
                s.f_pinion_hz,
                c.peaks_hz.len(),
                c.strongest_hz,
                c.median_spacing_hz,
                yes((c.median_spacing_hz - s.f_pinion_hz).abs() < 0.05 * s.f_pinion_hz)
            );
        }
        None => {
            let _ = writeln!(
                o,
                "| Frequency cluster in 4.8-5.8 kHz (figs. 7-8) | present | no peak in the band | **no** |"
            );
        }
    }
    let _ = writeln!(
        o,
        "| Natural frequencies of the linearised model (`tribogear modes`) | clusters near resonances | {} Hz | see fig. 7 |",
        s.natural_frequencies_hz
            .iter()
            .map(|f| format!("{f:.0}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for m in ["ddc", "tdc"] {
        let _ = writeln!(
            o,
            "| RMS and kurtosis of the DTE rise with the crack, {} (fig. 9a) | rising | RMS {:.3} -> {:.3} um, kurtosis {:.3} -> {:.3}; monotone: {} / {} | {} |",
            m.to_uppercase(),
            um(rows(m)[0].dte_rms_m),
            um(rows(m).last().expect("rows").dte_rms_m),
            rows(m)[0].dte_kurtosis,
            rows(m).last().expect("rows").dte_kurtosis,
            monotone(m, |r| r.dte_rms_m),
            monotone(m, |r| r.dte_kurtosis),
            yes(rising(m, |r| r.dte_rms_m) && rising(m, |r| r.dte_kurtosis))
        );
    }
    let last = |m: &str| *rows(m).last().expect("rows");
    let (d, t) = (last("ddc"), last("tdc"));
    let _ = writeln!(
        o,
        "| Lubrication lowers the DTE and z_p indicators slightly (figs. 9a, 9c), {:.0} % crack | TDC < DDC | DTE RMS {:.3} vs {:.3} um, z_p RMS {:.3} vs {:.3} um | {} |",
        worst * 100.0,
        um(t.dte_rms_m),
        um(d.dte_rms_m),
        um(t.z_p_rms_m),
        um(d.z_p_rms_m),
        yes(t.dte_rms_m < d.dte_rms_m && t.z_p_rms_m < d.z_p_rms_m)
    );
    let _ = writeln!(
        o,
        "| Off-line-of-action indicators higher with lubrication (fig. 9b, abstract) | TDC > DDC | x_p RMS {:.4} vs {:.4} um, kurtosis {:.3} vs {:.3} | {} |",
        um(t.x_p_rms_m),
        um(d.x_p_rms_m),
        t.x_p_kurtosis,
        d.x_p_kurtosis,
        yes(t.x_p_rms_m > d.x_p_rms_m && t.x_p_kurtosis > d.x_p_kurtosis)
    );
    let _ = writeln!(
        o,
        "| x_p indicators rise with the crack, TDC (fig. 9b) | rising | RMS {:.4} -> {:.4} um, kurtosis {:.3} -> {:.3} | {} |",
        um(rows("tdc")[0].x_p_rms_m),
        um(t.x_p_rms_m),
        rows("tdc")[0].x_p_kurtosis,
        t.x_p_kurtosis,
        yes(rising("tdc", |r| r.x_p_rms_m) && rising("tdc", |r| r.x_p_kurtosis))
    );
    let _ = writeln!(
        o,
        "| z_p indicators smaller than the DTE's (bearings stiffer than the mesh) | z_p < DTE | RMS {:.3} vs {:.3} um | {} |",
        um(t.z_p_rms_m),
        um(t.dte_rms_m),
        yes(t.z_p_rms_m < t.dte_rms_m)
    );
    let q = &s.tdc_quasi_static_dte;
    let _ = writeln!(
        o,
        "| TDC with the quasi-static squeeze damper instead of the relaxing film, {:.0} % crack: below DDC | TDC < DDC | DTE p2p {:.2} vs {:.2} um, RMS {:.3} vs {:.3} um | {} |",
        worst * 100.0,
        um(q.peak_to_peak),
        um(ddc.dte.peak_to_peak),
        um(q.rms),
        um(ddc.dte.rms),
        yes(q.peak_to_peak < ddc.dte.peak_to_peak && q.rms < ddc.dte.rms)
    );
    let _ = writeln!(
        o,
        "| Traditional model (static-load contact stiffness), {:.0} % crack | not given | DTE p2p {:.2} um | - |",
        worst * 100.0,
        um(tra.dte.peak_to_peak)
    );
    let _ = writeln!(
        o,
        "\nMesh stiffness (fig. 4b): healthy mean {:.4e} N/m, minimum with the {:.0} % crack {:.4e} N/m.\n",
        s.stiffness_healthy_mean_n_per_m,
        worst * 100.0,
        s.stiffness_cracked_min_n_per_m
    );
    if let Some(c) = &s.check {
        let _ = writeln!(o, "## Surrogate against the fully coupled model\n");
        let _ = writeln!(
            o,
            "Check mode on the TDC case at {:.0} % crack over {} mesh cycles (the coupled run \
             solves the transient EHL problem of every pair in every step): DTE RMS {:.4} vs \
             {:.4} um ({:.2} %), peak-to-peak {:.3} vs {:.3} um ({:.2} %), kurtosis {:.4} vs \
             {:.4} ({:.2} %), largest pointwise DTE gap {:.2} % of the peak-to-peak; \
             speedup {:.0} (coupled {:.1} s). Targets: RMS and peak-to-peak within 1 %, \
             kurtosis within 2 %: {}.\n",
            worst * 100.0,
            c.cycles,
            um(c.surrogate.rms),
            um(c.coupled.rms),
            c.diff.dte_rms_rel * 100.0,
            um(c.surrogate.peak_to_peak),
            um(c.coupled.peak_to_peak),
            c.diff.dte_peak_to_peak_rel * 100.0,
            c.surrogate.kurtosis,
            c.coupled.kurtosis,
            c.diff.dte_kurtosis_rel * 100.0,
            c.diff.dte_max_abs_over_p2p * 100.0,
            c.speedup,
            c.coupled_wall_s,
            if c.diff.dte_rms_rel <= 0.01
                && c.diff.dte_peak_to_peak_rel <= 0.01
                && c.diff.dte_kurtosis_rel <= 0.02
            {
                "met"
            } else {
                "**not met**"
            }
        );
    }
    let _ = writeln!(o, "## Where and why the numbers differ from the paper\n");
    let _ = writeln!(
        o,
        "- The paper does not give the torque, the bores, the bearing stiffness, the damping or \
         the gear inertia; `configs/paper.toml` documents each assumption (500 N m, bearing \
         stiffness 1.5e9 N/m, damping ratios, J_g chosen from the modes). The DTE level and \
         peak-to-peak scale with the torque and the damping, so the absolute values are not \
         expected to match; the orderings and trends are the comparable findings.\n\
         - The crack-severity reference (through-thickness), the limit line and the crack's \
         effect on the fillet foundation follow documented constructions where the paper's \
         exact forms could not be retrieved (see the stiffness issue).\n\
         - The TDC model here uses the EHL maps at the dynamic tooth force; the check-mode \
         section above quantifies how far that surrogate is from solving the transient EHL \
         problem in every step."
    );
    let _ = writeln!(
        o,
        "- The film's damping decides how lubrication changes the vibration. The transient EHL \
         film (eq. 14 with its squeeze term, as the check mode solves it) damps far less above \
         ~1 kHz than its quasi-static squeeze damping says (at s = 14.9 mm and 9 kN: loss angle \
         1.9 deg against 6.3 deg at 3.4 kHz); the default surrogate reproduces that with a \
         relaxing film element per pair. The quasi-static damper (the table's row) damps more: TDC \
         DTE RMS {:.3} um with it against {:.3} um with the relaxing film (DDC {:.3} um). The \
         paper's lower TDC amplitudes are consistent with a film damping nearer the \
         quasi-static one, or with more structural damping than assumed here.",
        um(q.rms),
        um(tdc.dte.rms),
        um(ddc.dte.rms)
    );
    o
}
