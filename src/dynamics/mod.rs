//! Tribo-dynamics of the gear pair: the 6-DOF model (eqs. 1a-1f), the mesh with backlash,
//! load sharing and friction (eqs. 2, 12-13), and Newmark time integration.

pub mod case;
pub mod coupled;
pub mod laws;
pub mod linearise;
pub mod mesh;
pub mod model;
pub mod modes;
pub mod newmark;
pub mod profile;
pub mod run;
pub mod samples;

pub use linearise::{mesh_stiffness_at_load, StaticMeshStiffness};
pub use mesh::{FilmArm, GearMesh, PairLaw, Surface};
pub use model::{ContactError, MeshEvaluation, MeshLaw, PairAt, Plant, NDOF};
pub use newmark::{DynamicsError, Newmark, State, StepOutput};
