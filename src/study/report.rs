//! The report of `tribogear reproduce`: which runs the paper's study makes, the numbers it
//! keeps of them ([`StudySummary`], written as `summary.json`) and their markdown rendering,
//! each finding of the paper next to this program's number. The CLI runs the cases, writes
//! the files and draws the figures; everything it reports is decided here.

use super::sweep::{SweepCase, SweepRow};
use super::{findings, Cluster, FINDINGS};
use crate::analysis::indicators::Indicators;
use crate::config::{Config, ContactModel};
use crate::dynamics::case::{static_mesh_stiffness, CaseError, Simulation};
use crate::dynamics::coupled::{CheckDiff, CheckOutcome, WindowRun};
use crate::dynamics::modes::{linearisation, RESONANCE_MIN_MESH_ENERGY};
use crate::maps::ContactMap;
use crate::output::Summary;
use serde::Serialize;
use std::fmt::Write as _;

/// Paper values quoted by the report (section 4 of the paper).
pub const PAPER_P2P_DDC_UM: f64 = 44.29;
/// See [`PAPER_P2P_DDC_UM`].
pub const PAPER_P2P_TDC_UM: f64 = 42.25;
/// The band of the paper's frequency clusters (figs. 7-8).
pub const PAPER_CLUSTER_BAND_HZ: (f64, f64) = (4800.0, 5800.0);

/// The three models of figures 6-9, in the order the report and the figures list them.
pub const MODELS: [ContactModel; 3] = [
    ContactModel::Traditional,
    ContactModel::Ddc,
    ContactModel::Tdc,
];

/// `cfg` with `model` and the crack severity `crack`: the configuration of one run.
pub fn run_config(cfg: &Config, model: ContactModel, crack: f64) -> Config {
    let mut c = cfg.clone();
    c.simulation.model = model;
    c.crack.severity = crack;
    c
}

/// The indicator sweep of figure 9: [`MODELS`] over `cracks` at the configured speed.
pub fn sweep_cases(cfg: &Config, cracks: &[f64]) -> Vec<SweepCase> {
    super::sweep::grid(&MODELS, cracks, &[cfg.operating.pinion_speed_rpm])
}

/// DTE of TDC at `crack` with the quasi-static squeeze damper instead of the relaxing film:
/// the paper's lower TDC vibration set against the film model.
pub fn tdc_quasi_static_dte(
    cfg: &Config,
    map: &ContactMap,
    crack: f64,
) -> Result<Indicators, CaseError> {
    let mut c = run_config(cfg, ContactModel::Tdc, crack);
    c.dynamics.film_dynamics = crate::config::FilmDynamics::QuasiStatic;
    Ok(Summary::of(&crate::dynamics::case::simulate(&c, Some(map), |_, _| {})?).dte)
}

/// One model's run at the worst crack (figures 6-7).
#[derive(Debug, Clone, Serialize)]
pub struct ModelRun {
    /// Contact model.
    pub model: ContactModel,
    /// Crack severity.
    pub crack: f64,
    /// DTE, z_p and x_p indicators (m; JSON keys `dte`, `z_p`, `x_p` as before).
    #[serde(flatten)]
    pub summary: Summary,
    /// amplitudes of the first four mesh harmonics of the DTE (m)
    pub mesh_harmonics_m: [f64; 4],
    /// The run's HDF5 file.
    pub file: String,
}

impl ModelRun {
    /// The numbers kept of `sim` (a run of `model` at `crack`, written to `file`); the mesh
    /// harmonics from the spectrum of its whole revolutions.
    pub fn of(
        model: ContactModel,
        crack: f64,
        sim: &Simulation,
        cfg: &Config,
        file: String,
    ) -> Self {
        let fp = cfg.operating.pinion_speed_rpm / 60.0;
        let f_mesh = fp * cfg.gear.teeth_pinion as f64;
        let s = Summary::of(sim);
        let spec = super::revolution_spectrum(&sim.record.dte, sim.settings.dt_s(), fp);
        Self {
            model,
            crack,
            summary: s,
            mesh_harmonics_m: [1.0, 2.0, 3.0, 4.0].map(|k| super::amplitude_at(&spec, k * f_mesh)),
            file,
        }
    }
}

/// The check mode on the worst case: surrogate against the fully coupled model.
#[derive(Debug, Clone, Serialize)]
pub struct CheckSummary {
    /// Mesh cycles compared.
    pub cycles: f64,
    /// DTE of the surrogate window (m).
    #[serde(serialize_with = "crate::analysis::indicators::serialize_m")]
    pub surrogate: Indicators,
    /// DTE of the coupled window (m).
    #[serde(serialize_with = "crate::analysis::indicators::serialize_m")]
    pub coupled: Indicators,
    /// Their differences.
    pub diff: CheckDiff,
    /// Wall time per step, coupled over surrogate.
    pub speedup: f64,
    /// Wall time of the coupled window (s).
    pub coupled_wall_s: f64,
}

impl CheckSummary {
    /// The numbers kept of a check over `cycles` mesh cycles.
    pub fn of(cycles: f64, res: &CheckOutcome) -> Self {
        let per = |r: &WindowRun| r.wall_s / r.record.t.len() as f64;
        Self {
            cycles,
            surrogate: Indicators::of(&res.surrogate.record.dte),
            coupled: Indicators::of(&res.coupled.record.dte),
            diff: CheckDiff::of(&res.surrogate.record, &res.coupled.record),
            speedup: per(&res.coupled) / per(&res.surrogate),
            coupled_wall_s: res.coupled.wall_s,
        }
    }
}

/// Every number of the report (`data/summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct StudySummary {
    /// blake3 of the canonical configuration.
    pub config_hash: String,
    /// Commit of the program.
    pub git_commit: String,
    /// The contact map's path.
    pub map: String,
    /// Pinion rotation frequency (Hz).
    pub f_pinion_hz: f64,
    /// Mesh frequency (Hz).
    pub f_mesh_hz: f64,
    /// Mesh-mode frequencies marked in the spectra (Hz).
    pub natural_frequencies_hz: Vec<f64>,
    /// Mean structural mesh stiffness of the healthy pair (N/m).
    pub stiffness_healthy_mean_n_per_m: f64,
    /// Smallest structural mesh stiffness with the worst crack (N/m).
    pub stiffness_cracked_min_n_per_m: f64,
    /// [`MODELS`] at the worst crack.
    pub runs: Vec<ModelRun>,
    /// DTE of the TDC model at the worst crack with the quasi-static squeeze damper
    /// (`dynamics.film_dynamics = "quasi-static"`) instead of the relaxing film.
    #[serde(serialize_with = "crate::analysis::indicators::serialize_m")]
    pub tdc_quasi_static_dte: Indicators,
    /// The TDC cluster in [`PAPER_CLUSTER_BAND_HZ`], if any.
    pub cluster: Option<Cluster>,
    /// The indicator sweep ([`sweep_cases`]).
    pub sweep: Vec<SweepRow>,
    /// The check mode, unless skipped.
    pub check: Option<CheckSummary>,
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "**no**"
    }
}

impl StudySummary {
    /// The markdown report: each finding of the paper next to this program's number; `worst`
    /// is the crack severity of the three model runs.
    pub fn markdown(&self, cfg: &Config, worst: f64) -> String {
        let mut o = String::new();
        self.write_header(&mut o, cfg);
        self.write_dte_findings(&mut o, worst);
        self.write_spectrum_findings(&mut o);
        self.write_indicator_findings(&mut o, worst);
        self.write_stiffness_and_check(&mut o, worst);
        self.write_differences(&mut o);
        o
    }

    /// The traditional, DDC and TDC runs at the worst crack.
    fn model_runs(&self) -> (&ModelRun, &ModelRun, &ModelRun) {
        let run = |m: ContactModel| {
            self.runs
                .iter()
                .find(|r| r.model == m)
                .expect("all three run")
        };
        (
            run(ContactModel::Traditional),
            run(ContactModel::Ddc),
            run(ContactModel::Tdc),
        )
    }

    /// The sweep's rows of model `m`, in crack order.
    fn sweep_rows(&self, m: ContactModel) -> Vec<&SweepRow> {
        self.sweep.iter().filter(|r| r.model == m).collect()
    }

    /// Whether indicator `f` of model `m` is larger at the worst crack than without one.
    fn rising(&self, m: ContactModel, f: fn(&SweepRow) -> f64) -> bool {
        let r = self.sweep_rows(m);
        r.len() > 1 && f(r[r.len() - 1]) > f(r[0])
    }

    /// Whether indicator `f` of model `m` never falls as the crack grows.
    fn monotone(&self, m: ContactModel, f: fn(&SweepRow) -> f64) -> bool {
        self.sweep_rows(m).windows(2).all(|w| f(w[1]) >= f(w[0]))
    }

    /// Title, provenance and the case, and the findings table's head.
    fn write_header(&self, o: &mut String, cfg: &Config) {
        let s = self;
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
    }

    /// Rows of the DTE's level, waveform and mesh harmonics (fig. 6, conclusion 2).
    fn write_dte_findings(&self, o: &mut String, worst: f64) {
        let um = |x: f64| x * 1e6;
        let (_, ddc, tdc) = self.model_runs();
        let _ = writeln!(
        o,
        "| DTE peak-to-peak, DDC, {:.0} % crack (fig. 6) | {PAPER_P2P_DDC_UM} um | {:.2} um | {:+.0} % |",
        worst * 100.0,
        um(ddc.summary.dte.peak_to_peak),
        (um(ddc.summary.dte.peak_to_peak) / PAPER_P2P_DDC_UM - 1.0) * 100.0
    );
        let _ = writeln!(
        o,
        "| DTE peak-to-peak, TDC, {:.0} % crack (fig. 6) | {PAPER_P2P_TDC_UM} um | {:.2} um | {:+.0} % |",
        worst * 100.0,
        um(tdc.summary.dte.peak_to_peak),
        (um(tdc.summary.dte.peak_to_peak) / PAPER_P2P_TDC_UM - 1.0) * 100.0
    );
        let _ = writeln!(
            o,
            "| TDC peak-to-peak below DDC's | 42.25 < 44.29 um | {:.2} vs {:.2} um | {} |",
            um(tdc.summary.dte.peak_to_peak),
            um(ddc.summary.dte.peak_to_peak),
            yes(tdc.summary.dte.peak_to_peak < ddc.summary.dte.peak_to_peak)
        );
        let _ = writeln!(
        o,
        "| TDC waveform shifted down against DDC (film reduces the backlash) | qualitative | mean DTE {:.3} vs {:.3} um | {} |",
        um(tdc.summary.dte.mean),
        um(ddc.summary.dte.mean),
        yes(tdc.summary.dte.mean < ddc.summary.dte.mean)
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
    }

    /// Rows of the spectra: the frequency cluster and the modes (figs. 7-8).
    fn write_spectrum_findings(&self, o: &mut String) {
        let s = self;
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
    }

    /// Rows of the indicators against the crack and between the models (fig. 9).
    fn write_indicator_findings(&self, o: &mut String, worst: f64) {
        let s = self;
        let um = |x: f64| x * 1e6;
        let (tra, ddc, _) = self.model_runs();
        let rows = |m: ContactModel| self.sweep_rows(m);
        let rising = |m: ContactModel, f: fn(&SweepRow) -> f64| self.rising(m, f);
        let monotone = |m: ContactModel, f: fn(&SweepRow) -> f64| self.monotone(m, f);
        for m in [ContactModel::Ddc, ContactModel::Tdc] {
            let _ = writeln!(
            o,
            "| RMS and kurtosis of the DTE rise with the crack, {} (fig. 9a) | rising | RMS {:.3} -> {:.3} um, kurtosis {:.3} -> {:.3}; monotone: {} / {} | {} |",
            m.name().to_uppercase(),
            um(rows(m)[0].dte_rms_m),
            um(rows(m).last().expect("rows").dte_rms_m),
            rows(m)[0].dte_kurtosis,
            rows(m).last().expect("rows").dte_kurtosis,
            monotone(m, |r| r.dte_rms_m),
            monotone(m, |r| r.dte_kurtosis),
            yes(rising(m, |r| r.dte_rms_m) && rising(m, |r| r.dte_kurtosis))
        );
        }
        let last = |m: ContactModel| *rows(m).last().expect("rows");
        let (d, t) = (last(ContactModel::Ddc), last(ContactModel::Tdc));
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
        um(rows(ContactModel::Tdc)[0].x_p_rms_m),
        um(t.x_p_rms_m),
        rows(ContactModel::Tdc)[0].x_p_kurtosis,
        t.x_p_kurtosis,
        yes(rising(ContactModel::Tdc, |r| r.x_p_rms_m) && rising(ContactModel::Tdc, |r| r.x_p_kurtosis))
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
        um(ddc.summary.dte.peak_to_peak),
        um(q.rms),
        um(ddc.summary.dte.rms),
        yes(q.peak_to_peak < ddc.summary.dte.peak_to_peak && q.rms < ddc.summary.dte.rms)
    );
        let _ = writeln!(
        o,
        "| Traditional model (static-load contact stiffness), {:.0} % crack | not given | DTE p2p {:.2} um | - |",
        worst * 100.0,
        um(tra.summary.dte.peak_to_peak)
    );
    }

    /// The mesh stiffness (fig. 4b) and the check mode's section.
    fn write_stiffness_and_check(&self, o: &mut String, worst: f64) {
        let s = self;
        let um = |x: f64| x * 1e6;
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
    }

    /// Where and why the numbers differ from the paper.
    fn write_differences(&self, o: &mut String) {
        let s = self;
        let um = |x: f64| x * 1e6;
        let (_, ddc, tdc) = self.model_runs();
        let q = &s.tdc_quasi_static_dte;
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
        um(tdc.summary.dte.rms),
        um(ddc.summary.dte.rms)
    );
    }
}

/// The report's section on the resonance margin of the case and the paper's findings as
/// judged by `tribogear::study` (the one-at-a-time sensitivity is `tribogear sensitivity`).
pub fn robustness_markdown(cfg: &Config, map: &ContactMap) -> Result<String, CaseError> {
    let k = static_mesh_stiffness(cfg, ContactModel::Tdc, Some(map))?;
    let lin = linearisation(cfg, &k)?;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Resonance margin and findings\n\nTDC mean mesh stiffness {:.4e} N/m (`tribogear \
         modes`). Margins of the mesh harmonics to the nearest mode carrying >= {:.0} % of the \
         mesh strain energy (the paper: 2400 rpm is away from the resonance region):\n\n\
         | harmonic | frequency (Hz) | nearest mode (Hz) | separation |\n|---|---|---|---|",
        lin.stiffness_n_per_m,
        100.0 * RESONANCE_MIN_MESH_ENERGY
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
