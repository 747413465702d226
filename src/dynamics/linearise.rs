//! The mesh stiffness the simulated system is linearised at: the tangent total mesh stiffness
//! k_m = sum_j dF_j/d delta (eqs. 10-11) of a pair law at the static load, over one mesh
//! period.
//!
//! The load-dependent models (DDC, TDC) have no single mesh stiffness: each pair's k_e of
//! eq. 10 depends on the load it carries, and the load is shared by deformation coordination
//! (eqs. 12-13). Under the quasi-static tooth force T_p / r_bp the pairs in contact deflect by
//! the same delta with F_1 + F_2 = T_p / r_bp; their slopes dF_j/d delta at that deflection
//! are the pair stiffnesses about which the equations of motion (eqs. 1a-1f) linearise, and
//! their sum is eq. 11's k_m. [`mesh_stiffness_at_load`] samples that over one mesh period;
//! `dynamics::case::static_mesh_stiffness` builds the pair law of a contact model for it.

use super::case::{static_sharing, CaseError};
use super::mesh::PairLaw;
use crate::geometry::GearPair;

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
) -> Result<StaticMeshStiffness, CaseError> {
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
        let shares =
            static_sharing(pair, law, None, theta, force_n).map_err(CaseError::StaticSharing)?;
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
