//! The mesh stiffness the simulated system is linearised at: the tangent total mesh stiffness
//! k_m = sum_j dF_j/d delta (eqs. 10-11) of a pair law at the static load, over one mesh
//! period.
//!
//! The load-dependent models (DDC, TDC) have no single mesh stiffness: each pair's k_e of
//! eq. 10 depends on the load it carries, and the load is shared by deformation coordination
//! (eqs. 12-13). Under the quasi-static tooth force T_p / r_bp the pairs in contact deflect by
//! the same delta with F_1 + F_2 = T_p / r_bp; their slopes dF_j/d delta at that deflection
//! are the pair stiffnesses about which the equations of motion (eqs. 1a-1f) linearise, and
//! their sum is eq. 11's k_m. [`static_sharing`] finds that deflection,
//! [`mesh_stiffness_at_load`] samples k_m over one mesh period, and
//! `dynamics::case::static_mesh_stiffness` builds the pair law of a contact model for it.

use super::mesh::PairLaw;
use super::model::{ContactError, PairAt};
use crate::geometry::GearPair;

/// Why static load sharing found no deflection.
#[derive(Debug, thiserror::Error)]
pub enum SharingError {
    /// A pair law failed.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// Up to 1 cm of mesh deflection the pairs carry less than the load.
    #[error("no mesh deflection up to {max_m:e} m carries {force_n} N (the pairs carry {carried_n:e} N there)")]
    NoDeflection {
        /// Load asked for (N).
        force_n: f64,
        /// Largest deflection tried (m).
        max_m: f64,
        /// Load carried at that deflection (N).
        carried_n: f64,
    },
    /// A map lookup for the traditional model's table failed.
    #[error("traditional table: {0}")]
    Map(#[from] crate::maps::MapError),
}

/// Static load sharing of `law` at pinion angle `theta`: the mesh deflection at which the pairs
/// in contact carry `force_n` together (eqs. 12-13), and the pair forces.
pub fn static_sharing<P: PairLaw>(
    pair: &GearPair,
    law: &P,
    cracked_tooth: Option<u32>,
    theta: f64,
    force_n: f64,
) -> Result<[(f64, f64); 2], SharingError> {
    let pairs = pair.pairs_in_contact(theta);
    let total = |d: f64| -> Result<([(f64, f64); 2], f64), ContactError> {
        let mut out = [(0.0, 0.0); 2];
        let mut sum = 0.0;
        for (o, p) in out.iter_mut().zip(pairs.iter()) {
            if let Some(p) = p {
                let at = PairAt {
                    tooth: p.pinion_tooth,
                    s_m: p.s_m,
                    cracked: cracked_tooth == Some(p.pinion_tooth),
                };
                *o = law.force(at, d)?;
                sum += o.0;
            }
        }
        Ok((out, sum))
    };
    let (mut lo, mut hi) = (0.0, 1e-6);
    loop {
        let carried_n = total(hi)?.1;
        if carried_n >= force_n {
            break;
        }
        if hi > 1e-2 {
            return Err(SharingError::NoDeflection {
                force_n,
                max_m: hi,
                carried_n,
            });
        }
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if total(mid)?.1 < force_n {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    Ok(total(0.5 * (lo + hi))?.0)
}

/// Total mesh stiffness at the static load over one mesh period (healthy pair: every mesh
/// period is alike), with the static load sharing behind it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StaticMeshStiffness {
    /// Tooth force shared by the pairs in contact, T_p / r_bp (N).
    pub force_n: f64,
    /// Pinion angles of the samples (rad): cell mid-points of one mesh period, the same
    /// points as the first mesh period of `MeshStiffness::revolution`.
    pub theta_rad: Vec<f64>,
    /// Pairs in contact per sample (1 or 2).
    pub pairs_in_contact: Vec<u8>,
    /// Pair forces (N) per sample, in the slot order of `GearPair::pairs_in_contact`
    /// (0 for an empty slot).
    pub pair_force_n: Vec<[f64; 2]>,
    /// Tangent total mesh stiffness k_m (N/m) per sample, eq. 11 with each pair's k_e.
    pub k_mesh_n_per_m: Vec<f64>,
    /// Mean of `k_mesh_n_per_m` (N/m): the mesh spring of the linearised model.
    pub mean_n_per_m: f64,
    /// Smallest k_m over the period (N/m; single contact).
    pub min_n_per_m: f64,
    /// Largest k_m over the period (N/m; double contact).
    pub max_n_per_m: f64,
}

/// k_m of `law` at the static tooth force `force_n` at `samples_per_mesh` pinion angles of one
/// mesh period, no crack: at each angle the pairs in contact share `force_n` by eq. 12
/// ([`static_sharing`]) and their slopes k_e (eq. 10) are summed (eq. 11).
pub fn mesh_stiffness_at_load<P: PairLaw>(
    pair: &GearPair,
    law: &P,
    force_n: f64,
    samples_per_mesh: usize,
) -> Result<StaticMeshStiffness, SharingError> {
    let n = samples_per_mesh.max(1);
    let period = pair.mesh_angle_rad();
    let mut out = StaticMeshStiffness {
        force_n,
        theta_rad: Vec::with_capacity(n),
        pairs_in_contact: Vec::with_capacity(n),
        pair_force_n: Vec::with_capacity(n),
        k_mesh_n_per_m: Vec::with_capacity(n),
        mean_n_per_m: 0.0,
        min_n_per_m: 0.0,
        max_n_per_m: 0.0,
    };
    for i in 0..n {
        let theta = period * (i as f64 + 0.5) / n as f64;
        let shares = static_sharing(pair, law, None, theta, force_n)?;
        let count = pair.pairs_in_contact(theta).iter().flatten().count();
        out.theta_rad.push(theta);
        out.pairs_in_contact.push(count as u8);
        out.pair_force_n.push([shares[0].0, shares[1].0]);
        out.k_mesh_n_per_m.push(shares[0].1 + shares[1].1);
    }
    let stats = crate::stiffness::mesh::Stats::of(&out.k_mesh_n_per_m);
    out.mean_n_per_m = stats.mean;
    out.min_n_per_m = stats.min;
    out.max_n_per_m = stats.max;
    Ok(out)
}
