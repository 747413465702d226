//! Natural frequencies and mode shapes of the linearised 6-DOF model.
//!
//! Linearising eqs. 1a-1f about a loaded operating point inside the contact zone (eq. 2
//! with `|eps_d| > b`, so `d eps / d eps_d = 1`), without friction and damping, and with the
//! time-varying mesh stiffness replaced by its mean `k_m`, gives
//!
//! ```text
//! M q'' + (K_b + k_m a a^T) q = 0,   q = [theta_p, theta_g, z_p, z_g, x_p, x_g]
//! M   = diag(J_p, J_g, M_p, M_g, M_p, M_g)
//! K_b = diag(0, 0, k_zp, k_zg, k_xp, k_xg)          (bearings)
//! a   = [r_bp, -r_bg, 1, -1, 0, 0]                  (eps_d = a . q, eq. 2)
//! ```
//!
//! The generalized problem `K phi = omega^2 M phi` is solved as the standard symmetric
//! problem `(M^-1/2 K M^-1/2) u = omega^2 u`, `phi = M^-1/2 u`, so the shapes are
//! mass-normalised (`phi_i^T M phi_j = delta_ij`). The spectrum always contains:
//! * a rigid-body rotation at 0 Hz (`r_bp theta_p = r_bg theta_g`, no bearing motion): the
//!   model has no torsional stiffness to ground;
//! * two pure off-line-of-action modes `sqrt(k_x / M_i) / 2 pi`: without friction the x DOFs
//!   are coupled to nothing (friction couples them weakly in the full model);
//! * three modes coupling the relative rotation with `z_p`, `z_g` through the mesh. These
//!   are the ones the mesh-stiffness fluctuation (and a crack) excites; their share of the
//!   modal strain energy stored in the mesh is reported as
//!   [`Mode::mesh_energy_fraction`].

use nalgebra::{Matrix6, SymmetricEigen};
use serde::Serialize;

use super::{Plant, NDOF};
use crate::config::Config;

/// Names of the generalized coordinates, in order.
pub const DOF_NAMES: [&str; NDOF] = ["theta_p", "theta_g", "z_p", "z_g", "x_p", "x_g"];

/// Relative threshold on `omega^2 / max omega^2` below which a mode counts as rigid-body.
pub const RIGID_BODY_REL_TOL: f64 = 1e-9;

/// One natural mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Natural frequency (Hz); exactly 0 for a rigid-body mode.
    pub frequency_hz: f64,
    /// Eigenvalue `omega^2` as computed (rad^2/s^2); may be a tiny negative number for a
    /// rigid-body mode.
    pub omega_squared: f64,
    /// Mass-normalised shape `phi` (`phi^T M phi = 1`), in the units of the coordinates
    /// (rad, m) per sqrt(kg m^2 ...); sign fixed so the largest mass-weighted component is
    /// positive.
    pub shape: [f64; NDOF],
    /// True for the rigid-body rotation (no restoring stiffness).
    pub rigid_body: bool,
    /// Share of the modal strain energy stored in the mesh spring,
    /// `k_m (a . phi)^2 / omega^2` (0 for a rigid-body mode; 1 for a mode with no bearing
    /// deflection).
    pub mesh_energy_fraction: f64,
    /// Mesh deflection of the mass-normalised shape, `a . phi` (m per unit modal coordinate).
    pub mesh_deflection: f64,
    /// Coordinate with the largest share of the modal kinetic energy `m_i phi_i^2`.
    pub dominant_dof: &'static str,
}

/// All six modes, ascending in frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Modes {
    /// Mean mesh stiffness used (N/m).
    pub k_mean_n_per_m: f64,
    /// Natural frequencies (Hz), ascending; rigid-body modes are 0.
    pub frequencies_hz: Vec<f64>,
    /// Mass-normalised shapes, same order as `frequencies_hz`.
    pub shapes: Vec<[f64; NDOF]>,
    /// The modes with their diagnostics, same order.
    pub modes: Vec<Mode>,
}

/// Mesh-energy share from which a mode counts as a resonance of the mesh excitation in the
/// resonance margins (issue 12: "modes that carry at least 10 % of the mesh energy"); the
/// bearing-dominated modes below it barely respond to the mesh force.
pub const RESONANCE_MIN_MESH_ENERGY: f64 = 0.1;

/// Mesh-energy share from which `spectrum`, `plot spectrum --modes` and `reproduce` mark a
/// mode next to spectral peaks (1 %: weakly coupled modes can still show under the crack's
/// broadband excitation).
pub const LABEL_MIN_MESH_ENERGY: f64 = 0.01;

impl Mode {
    /// Elastic and storing at least `min_fraction` of its strain energy in the mesh spring:
    /// the one test by which the codebase selects mesh (DTE-visible) modes.
    pub fn is_mesh_mode(&self, min_fraction: f64) -> bool {
        !self.rigid_body && self.mesh_energy_fraction >= min_fraction
    }
}

impl Modes {
    /// The elastic (non-rigid-body) modes.
    pub fn elastic(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| !m.rigid_body)
    }

    /// The modes with [`Mode::is_mesh_mode`]`(min_fraction)`, ascending in frequency.
    pub fn mesh_modes(&self, min_fraction: f64) -> impl Iterator<Item = &Mode> {
        self.modes
            .iter()
            .filter(move |m| m.is_mesh_mode(min_fraction))
    }

    /// Frequencies (Hz) of [`Modes::mesh_modes`].
    pub fn mesh_frequencies_hz(&self, min_fraction: f64) -> Vec<f64> {
        self.mesh_modes(min_fraction)
            .map(|m| m.frequency_hz)
            .collect()
    }

    /// Modes whose frequency lies in `[lo_hz, hi_hz]`.
    pub fn in_band(&self, lo_hz: f64, hi_hz: f64) -> Vec<&Mode> {
        self.modes
            .iter()
            .filter(|m| m.frequency_hz >= lo_hz && m.frequency_hz <= hi_hz)
            .collect()
    }
}

impl std::fmt::Display for Modes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "natural modes at mean mesh stiffness {:.4e} N/m",
            self.k_mean_n_per_m
        )?;
        writeln!(
            f,
            "{:>3} {:>11} {:>8} {:>9}  {:<8} shape (mass-normalised) {:?}",
            "#", "f (Hz)", "rigid", "mesh E", "dominant", DOF_NAMES
        )?;
        for (i, m) in self.modes.iter().enumerate() {
            write!(
                f,
                "{:>3} {:>11.2} {:>8} {:>9.3}  {:<8}",
                i + 1,
                m.frequency_hz,
                if m.rigid_body { "yes" } else { "" },
                m.mesh_energy_fraction,
                m.dominant_dof
            )?;
            for c in m.shape {
                write!(f, " {c:>10.3e}")?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

/// Stiffness matrix `K_b + k_m a a^T` of the linearised model (row-major, SI units).
pub fn stiffness_matrix(plant: &Plant, k_mean_n_per_m: f64) -> [[f64; NDOF]; NDOF] {
    let mut k = [[0.0; NDOF]; NDOF];
    for (i, row) in k.iter_mut().enumerate() {
        for (j, kij) in row.iter_mut().enumerate() {
            *kij = k_mean_n_per_m * plant.a[i] * plant.a[j];
        }
        row[i] += plant.k[i];
    }
    k
}

/// Natural frequencies and mass-normalised mode shapes of `plant` with the mesh spring
/// `k_mean_n_per_m` (see the module docs). Masses must be positive; the result is sorted by
/// ascending frequency.
pub fn natural_modes(plant: &Plant, k_mean_n_per_m: f64) -> Modes {
    debug_assert!(
        plant.m.iter().all(|&m| m > 0.0 && m.is_finite()),
        "masses and inertias must be positive: {:?}",
        plant.m
    );
    let k = stiffness_matrix(plant, k_mean_n_per_m);
    let s: [f64; NDOF] = plant.m.map(|m| 1.0 / m.sqrt()); // M^-1/2
    let a = Matrix6::from_fn(|i, j| s[i] * k[i][j] * s[j]);
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..NDOF).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lambda_max = eig.eigenvalues.iter().fold(0.0f64, |m, &l| m.max(l.abs()));

    let mut modes = Vec::with_capacity(NDOF);
    for &c in &order {
        let lambda = eig.eigenvalues[c];
        let u = eig.eigenvectors.column(c);
        // Sign: largest mass-weighted component (= component of u) positive.
        let imax = (0..NDOF)
            .max_by(|&i, &j| u[i].abs().total_cmp(&u[j].abs()))
            .unwrap_or(0);
        let sign = if u[imax] < 0.0 { -1.0 } else { 1.0 };
        // (`+ 0.0` turns -0.0 into 0.0 for tidy output.)
        let shape: [f64; NDOF] = std::array::from_fn(|i| sign * s[i] * u[i] + 0.0);
        let rigid_body = lambda <= RIGID_BODY_REL_TOL * lambda_max;
        let mesh_deflection: f64 = (0..NDOF).map(|i| plant.a[i] * shape[i]).sum();
        let mesh_energy_fraction = if rigid_body {
            0.0
        } else {
            (k_mean_n_per_m * mesh_deflection * mesh_deflection / lambda).min(1.0)
        };
        modes.push(Mode {
            frequency_hz: if rigid_body {
                0.0
            } else {
                lambda.sqrt() / (2.0 * std::f64::consts::PI)
            },
            omega_squared: lambda,
            shape,
            rigid_body,
            mesh_energy_fraction,
            mesh_deflection: if rigid_body { 0.0 } else { mesh_deflection },
            dominant_dof: DOF_NAMES[imax],
        });
    }
    Modes {
        k_mean_n_per_m,
        frequencies_hz: modes.iter().map(|m| m.frequency_hz).collect(),
        shapes: modes.iter().map(|m| m.shape).collect(),
        modes,
    }
}

/// Mean mesh stiffness of the healthy pair over one revolution (N/m), with the configured
/// `samples_per_mesh`.
pub fn mean_mesh_stiffness(cfg: &Config) -> crate::Result<f64> {
    let mesh = crate::stiffness::mesh::MeshStiffness::from_config(cfg, 0.0)?;
    let rev = mesh.revolution(cfg.stiffness.samples_per_mesh)?;
    Ok(rev.stats().mean)
}

/// Natural modes of the configured pair at its healthy mean mesh stiffness
/// ([`mean_mesh_stiffness`]), with the plant of [`crate::dynamics::laws::plant_from_config`].
pub fn natural_modes_from_config(cfg: &Config) -> crate::Result<Modes> {
    let pair = crate::geometry::GearPair::from_config(cfg)?;
    let k_mean = mean_mesh_stiffness(cfg)?;
    let plant = crate::dynamics::laws::plant_from_config(cfg, &pair, k_mean);
    Ok(natural_modes(&plant, k_mean))
}

/// Mesh harmonics k f_m whose resonance margins are reported (k = 1..4: the paper discusses
/// "the first four order mesh frequency", section 4).
pub const MARGIN_HARMONICS: u32 = 4;

/// Separation of one mesh harmonic from the nearest mesh mode.
///
/// `separation_rel = |k f_m - f_mode| / f_mode` is |r - 1| for the frequency ratio
/// r = k f_m / f_mode, the variable of a mode's amplification
/// 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2): it measures the distance in the mode's own
/// bandwidth (half-power width ~ 2 zeta in r), the same whichever side the harmonic lies on
/// to first order, and does not depend on the harmonic number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResonanceMargin {
    /// Harmonic number k.
    pub harmonic: u32,
    /// k f_m (Hz).
    pub frequency_hz: f64,
    /// Nearest (smallest `separation_rel`) mesh mode at the mean mesh stiffness (Hz); `None`
    /// when no mode carries enough mesh energy.
    pub nearest_mode_hz: Option<f64>,
    /// |k f_m - f_mode| / f_mode of that mode.
    pub separation_rel: Option<f64>,
    /// The same mode at the smallest and at the largest k_m of the mesh period (Hz): the band
    /// it sweeps between single and double contact.
    pub nearest_mode_band_hz: Option<[f64; 2]>,
    /// Separation of k f_m from that band relative to its nearer edge (0 inside the band).
    pub band_separation_rel: Option<f64>,
}

/// One mesh mode over the stiffness range of the mesh period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeBand {
    /// Position in the ascending mode list (0-based, the same at every stiffness: each sorted
    /// eigenvalue grows continuously with k_m, the mesh term being positive semi-definite).
    pub index: usize,
    /// At the mean k_m (Hz).
    pub frequency_hz: f64,
    /// At the smallest k_m of the period (Hz).
    pub frequency_at_min_stiffness_hz: f64,
    /// At the largest k_m of the period (Hz).
    pub frequency_at_max_stiffness_hz: f64,
    /// Mesh-energy share at the mean k_m.
    pub mesh_energy_fraction: f64,
}

/// Resonance margins of the harmonics 1..=`harmonics` of `mesh_frequency_hz` against the modes
/// of `modes` with [`Mode::is_mesh_mode`]`(min_fraction)`; `band` holds the same system's modes
/// at the smallest and the largest mesh stiffness (matched by index).
pub fn resonance_margins(
    modes: &Modes,
    band: [&Modes; 2],
    mesh_frequency_hz: f64,
    harmonics: u32,
    min_fraction: f64,
) -> Vec<ResonanceMargin> {
    (1..=harmonics)
        .map(|k| {
            let f = k as f64 * mesh_frequency_hz;
            let rel = |f_mode: f64| (f - f_mode).abs() / f_mode;
            let nearest = modes
                .modes
                .iter()
                .enumerate()
                .filter(|(_, m)| m.is_mesh_mode(min_fraction))
                .min_by(|a, b| rel(a.1.frequency_hz).total_cmp(&rel(b.1.frequency_hz)));
            let band_hz = nearest.map(|(i, _)| {
                let (lo, hi) = (band[0].frequencies_hz[i], band[1].frequencies_hz[i]);
                [lo.min(hi), lo.max(hi)]
            });
            ResonanceMargin {
                harmonic: k,
                frequency_hz: f,
                nearest_mode_hz: nearest.map(|(_, m)| m.frequency_hz),
                separation_rel: nearest.map(|(_, m)| rel(m.frequency_hz)),
                nearest_mode_band_hz: band_hz,
                band_separation_rel: band_hz.map(|[lo, hi]| {
                    if f < lo {
                        rel(lo)
                    } else if f > hi {
                        rel(hi)
                    } else {
                        0.0
                    }
                }),
            }
        })
        .collect()
}

/// The linearised model at a contact model's mesh stiffness (eqs. 1a-1f about the static
/// load, k_m from `dynamics::case::static_mesh_stiffness`), with the resonance margins of the
/// mesh harmonics at the configured speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linearisation {
    /// Mean mesh stiffness used (N/m).
    pub stiffness_n_per_m: f64,
    /// Smallest k_m over the mesh period (N/m).
    pub stiffness_min_n_per_m: f64,
    /// Largest k_m over the mesh period (N/m).
    pub stiffness_max_n_per_m: f64,
    /// Mesh frequency f_m = Z_p n_p / 60 (Hz).
    pub mesh_frequency_hz: f64,
    /// Modes at the mean stiffness.
    #[serde(flatten)]
    pub modes: Modes,
    /// Modes at the smallest and the largest stiffness of the period.
    #[serde(skip)]
    pub modes_at_stiffness_range: [Modes; 2],
    /// The mesh modes ([`RESONANCE_MIN_MESH_ENERGY`]) over the stiffness range.
    pub mesh_mode_bands: Vec<ModeBand>,
    /// Margins of the harmonics 1..=[`MARGIN_HARMONICS`] ([`RESONANCE_MIN_MESH_ENERGY`]).
    pub resonance_margin: Vec<ResonanceMargin>,
}

/// [`Linearisation`] of the plant of `cfg` (masses, inertias, bearings) with the mesh spring
/// of `stiffness`; the contact model enters only through `stiffness`.
pub fn linearisation(
    cfg: &Config,
    stiffness: &crate::dynamics::StaticMeshStiffness,
) -> crate::Result<Linearisation> {
    let pair = crate::geometry::GearPair::from_config(cfg)?;
    let k = stiffness.mean_n_per_m;
    let plant = crate::dynamics::laws::plant_from_config(cfg, &pair, k);
    let modes = natural_modes(&plant, k);
    let lo = natural_modes(&plant, stiffness.min_n_per_m);
    let hi = natural_modes(&plant, stiffness.max_n_per_m);
    let f_mesh = pair.pinion.teeth as f64 * cfg.operating.pinion_speed_rpm / 60.0;
    let resonance_margin = resonance_margins(
        &modes,
        [&lo, &hi],
        f_mesh,
        MARGIN_HARMONICS,
        RESONANCE_MIN_MESH_ENERGY,
    );
    let mesh_mode_bands = modes
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.is_mesh_mode(RESONANCE_MIN_MESH_ENERGY))
        .map(|(i, m)| ModeBand {
            index: i,
            frequency_hz: m.frequency_hz,
            frequency_at_min_stiffness_hz: lo.frequencies_hz[i],
            frequency_at_max_stiffness_hz: hi.frequencies_hz[i],
            mesh_energy_fraction: m.mesh_energy_fraction,
        })
        .collect();
    Ok(Linearisation {
        stiffness_n_per_m: k,
        stiffness_min_n_per_m: stiffness.min_n_per_m,
        stiffness_max_n_per_m: stiffness.max_n_per_m,
        mesh_frequency_hz: f_mesh,
        modes,
        modes_at_stiffness_range: [lo, hi],
        mesh_mode_bands,
        resonance_margin,
    })
}

impl std::fmt::Display for Linearisation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.modes)?;
        writeln!(
            f,
            "mesh stiffness over the mesh period: min {:.4e}, mean {:.4e}, max {:.4e} N/m",
            self.stiffness_min_n_per_m, self.stiffness_n_per_m, self.stiffness_max_n_per_m
        )?;
        writeln!(
            f,
            "mesh modes (>= {:.0} % mesh energy) over that range:",
            100.0 * RESONANCE_MIN_MESH_ENERGY
        )?;
        for b in &self.mesh_mode_bands {
            writeln!(
                f,
                "  mode {}: {:.1} Hz at min, {:.1} Hz at mean, {:.1} Hz at max stiffness (mesh E {:.3})",
                b.index + 1,
                b.frequency_at_min_stiffness_hz,
                b.frequency_hz,
                b.frequency_at_max_stiffness_hz,
                b.mesh_energy_fraction
            )?;
        }
        writeln!(
            f,
            "resonance margins at f_m = {:.1} Hz (|k f_m - f_mode| / f_mode):",
            self.mesh_frequency_hz
        )?;
        for m in &self.resonance_margin {
            write!(f, "  {} f_m = {:>7.1} Hz:", m.harmonic, m.frequency_hz)?;
            match (m.nearest_mode_hz, m.separation_rel, m.nearest_mode_band_hz) {
                (Some(fm), Some(r), Some([lo, hi])) => writeln!(
                    f,
                    " nearest mesh mode {fm:.1} Hz, separation {:.1} % (mode band {lo:.0}-{hi:.0} Hz, {:.1} % from it)",
                    100.0 * r,
                    100.0 * m.band_separation_rel.unwrap_or(0.0)
                )?,
                _ => writeln!(f, " no mesh mode")?,
            }
        }
        Ok(())
    }
}
