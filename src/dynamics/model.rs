//! The 6-DOF lateral-torsional model of eqs. 1a-1f and the mesh interface (eqs. 2, 12-13).
//!
//! Sign conventions (derived from the plane geometry, checked by the friction-power test):
//! the line of action runs from N1 (pinion tangency) to N2 along +z; +x is normal to it,
//! pointing from the pinion centre toward the line. A positive pinion rotation moves the
//! contact point toward N2 (at r_bp theta_dot). The normal mesh force F acts on the pinion
//! along -z and on the gear along +z (eqs. 1c, 1d). The friction force on the pinion along
//! +x is F_x = mu |F| sign(u_s) with u_s = u_p - u_g the sliding speed (the pinion surface
//! moves along -x at u_p); on the gear it is -F_x. Torques: pinion -r_bp F - rho_p F_x,
//! gear +r_bg F + rho_g F_x; translations x_p: +F_x, x_g: -F_x. Friction power
//! F_x (v_px - v_gx) = -mu |F| |u_s| <= 0.

/// Number of degrees of freedom: [theta_p, theta_g, z_p, z_g, x_p, x_g].
pub const NDOF: usize = 6;

/// Linear part of eqs. 1a-1f (diagonal in these coordinates) and the mesh direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// Diagonal mass matrix [J_p, J_g, M_p, M_g, M_p, M_g] (kg m^2, kg).
    pub m: [f64; NDOF],
    /// Diagonal linear damping [c_tp, c_tg, c_zp, c_zg, c_xp, c_xg] (N m s, N s/m).
    pub c: [f64; NDOF],
    /// Diagonal linear stiffness [0, 0, k_zp, k_zg, k_xp, k_xg] (N/m).
    pub k: [f64; NDOF],
    /// External generalized force [T_p, -T_g, 0, 0, 0, 0] (N m).
    pub f_ext: [f64; NDOF],
    /// Mesh direction: eps_d = a . q = r_bp theta_p - r_bg theta_g + z_p - z_g (eq. 2).
    pub a: [f64; NDOF],
}

/// Everything the mesh produces at one deflection state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshEvaluation {
    /// Total normal mesh force F_dm including mesh damping (N).
    pub mesh_force_n: f64,
    /// dF_dm / d eps_d (N/m).
    pub d_force_d_eps: f64,
    /// dF_dm / d eps_d_dot (N s/m).
    pub d_force_d_epsdot: f64,
    /// Normal force of each tooth pair (N); slot 0 is the pair nearer the path start.
    pub tooth_force_n: [f64; 2],
    /// Friction force on the pinion along +x for each pair (N).
    pub friction_n: [f64; 2],
    /// d friction / d eps_d (N/m).
    pub d_friction_d_eps: [f64; 2],
    /// d friction / d eps_d_dot (N s/m).
    pub d_friction_d_epsdot: [f64; 2],
    /// Friction coefficient of each pair.
    pub mu: [f64; 2],
    /// Central film thickness of each pair (m; 0 for dry models).
    pub h_c_m: [f64; 2],
    /// Mesh position of each pair (m; NaN when the slot is empty).
    pub s_m: [f64; 2],
    /// Tangent stiffness dF_j/d delta of each pair under its dynamic force (N/m; eq. 10's k_e
    /// in series form, with the film arm's share for TDC): what the integrator linearises
    /// about. 0 for a pair that carries no load. Their sum is eq. 11's k_m (figure 4b). A
    /// final tangent update (`advance_linear`, below the Newton tolerance) keeps the value of
    /// the evaluation it starts from.
    pub pair_stiffness_n_per_m: [f64; 2],
}

impl MeshEvaluation {
    /// No contact at all.
    pub const NONE: MeshEvaluation = MeshEvaluation {
        mesh_force_n: 0.0,
        d_force_d_eps: 0.0,
        d_force_d_epsdot: 0.0,
        tooth_force_n: [0.0; 2],
        friction_n: [0.0; 2],
        d_friction_d_eps: [0.0; 2],
        d_friction_d_epsdot: [0.0; 2],
        mu: [0.0; 2],
        h_c_m: [0.0; 2],
        s_m: [f64::NAN; 2],
        pair_stiffness_n_per_m: [0.0; 2],
    };
}

/// One tooth pair in mesh, as the mesh hands it to its [`PairLaw`]: which pinion tooth, where
/// along the path, cracked or not. Laws that keep per-pair state (the coupled check) find it
/// by `tooth`, not by comparing positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairAt {
    /// Pinion tooth index.
    pub tooth: u32,
    /// Mesh position s (m).
    pub s_m: f64,
    /// Whether this is the cracked tooth.
    pub cracked: bool,
}

/// Why a pair law gave no answer.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// The tooth load left the map and the map does not clamp.
    #[error("tooth load {force_n:e} N at s = {s_m:e} m above the map's {max_n:e} N (maps.clamp = false)")]
    AboveMap {
        /// Load reached (N).
        force_n: f64,
        /// Position (m).
        s_m: f64,
        /// Largest tabulated load (N).
        max_n: f64,
    },
    /// A speed-dependent law was asked for a speed it does not hold.
    #[error("pinion speed {speed_rpm} rpm outside the map's speeds [{min_rpm}, {max_rpm}] rpm")]
    SpeedOutsideMap {
        /// Speed asked for (rpm).
        speed_rpm: f64,
        /// Smallest map speed (rpm).
        min_rpm: f64,
        /// Largest map speed (rpm).
        max_rpm: f64,
    },
    /// A law with per-pair state was asked about a pair it holds no state for.
    #[error("no contact law set for pinion tooth {tooth} at s = {s_m:e} m")]
    NoLaw {
        /// Pinion tooth.
        tooth: u32,
        /// Position (m).
        s_m: f64,
    },
}

/// The mesh as the integrator sees it.
pub trait MeshLaw {
    /// Prepare for time `t_s` (contact positions, per-pair constants). Called once per step.
    fn prepare(&mut self, t_s: f64) -> Result<(), ContactError>;
    /// Friction arms (rho_p, rho_g) of the two slots (m), zeros for an empty slot.
    fn arms(&self) -> [(f64, f64); 2];
    /// Forces at deflection `eps_m` and its rate `eps_dot_m_s`.
    fn evaluate(&mut self, eps_m: f64, eps_dot_m_s: f64) -> Result<MeshEvaluation, ContactError>;
    /// The first time in (`t0_s`, `t1_s`) at which the set of tooth pairs in contact changes
    /// (a pair enters or leaves the path of contact) or a pair's friction reverses (its
    /// sliding changes sign at the pitch point), if any: where the mesh or friction force
    /// jumps with the clock, so that the integrator can end a sub-step there (see
    /// [`crate::dynamics::Newmark::step_located`]). None by default.
    fn contact_change_s(&self, _t0_s: f64, _t1_s: f64) -> Option<f64> {
        None
    }
    /// Move the latest evaluation `ev` by (`d_eps`, `d_epsdot`) along its tangent, without
    /// evaluating again: the integrator's last Newton update when the linearisation error
    /// is below its tolerance. `accept` gets estimates of the Taylor remainders (N) of the
    /// mesh force and the two friction forces; if it refuses, or the mesh cannot estimate
    /// them (a kink nearby, a law without curvature), the answer is `false` and nothing
    /// changes. On `true`, `ev` and the mesh's memory are those of an evaluation at the
    /// moved point, to first order.
    fn advance_linear(
        &mut self,
        _ev: &mut MeshEvaluation,
        _d_eps: f64,
        _d_epsdot: f64,
        _accept: &dyn Fn([f64; 3]) -> bool,
    ) -> bool {
        false
    }
}

impl Plant {
    /// Generalized force of the mesh on the 6 DOFs: -a F_dm + sum_j b_j F_x,j, with the
    /// friction directions `b` of [`Plant::friction_directions`].
    pub fn generalized_force(
        &self,
        ev: &MeshEvaluation,
        b: &([f64; NDOF], [f64; NDOF]),
    ) -> [f64; NDOF] {
        let mut f = [0.0; NDOF];
        for i in 0..NDOF {
            f[i] = -self.a[i] * ev.mesh_force_n
                + b.0[i] * ev.friction_n[0]
                + b.1[i] * ev.friction_n[1];
        }
        f
    }

    /// Friction direction vectors b_j = [-rho_p, rho_g, 0, 0, 1, -1] of the two slots.
    pub fn friction_directions<L: MeshLaw>(&self, law: &L) -> ([f64; NDOF], [f64; NDOF]) {
        let arms = law.arms();
        let b = |(rp, rg): (f64, f64)| {
            if rp == 0.0 && rg == 0.0 {
                [0.0; NDOF]
            } else {
                [-rp, rg, 0.0, 0.0, 1.0, -1.0]
            }
        };
        (b(arms[0]), b(arms[1]))
    }
}
