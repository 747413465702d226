//! The integration tests, one crate: each `tests/<name>.rs` is a module of it.
//!
//! One test binary instead of one per file: each binary links the whole library and its
//! dependencies (about 50 MB with the release profile's line tables), so 57 binaries took
//! 2.9 GB of `target/` and a link each. A CI machine with little free disk failed in the
//! linker (SIGBUS) building them. Run one file's tests with
//! `cargo test --release --test suite <name>::`.
//!
//! The tests share one process: none of them changes the environment, the working directory
//! or a process-wide setting, and the command-line runs write their temporary files under
//! per-process names (`io::temp_path_for`), so tests of different files may run at once.

mod common;

mod analysis_resample;
mod check_mode;
mod check_profile;
mod cli_daq;
mod cli_ehl;
mod cli_pipeline;
mod cli_plot;
mod cli_profile_map;
mod cli_reproduce_check;
mod cli_sensitivity;
mod cli_stiffness;
mod cli_sweep;
mod config;
mod csv_provenance;
mod dataset;
mod dynamics_linear_acceptance;
mod dynamics_maps;
mod dynamics_newmark;
mod dynamics_sensors;
mod dynamics_traditional;
mod ehl_adopt;
mod ehl_dry;
mod ehl_envelope;
mod ehl_friction_rupture;
mod ehl_kernel;
mod ehl_light_load;
mod ehl_reference;
mod ehl_steady;
mod ehl_transient;
mod ehl_work;
mod film_onset;
mod film_relaxation;
mod friction_power;
mod geometry;
mod h5_python;
mod h5_roundtrip;
mod h5_xarray;
mod law_structure;
mod layers;
mod maps_envelope;
mod maps_pipeline;
mod maps_position;
mod maps_speed;
mod mesh_stiffness;
mod modes_linear;
mod modes_paper;
mod modes_stiffness;
mod plot_overlay;
mod plot_render;
mod plot_stft;
mod profile_energy;
mod profile_run;
mod robustness;
mod run_stiffness;
mod stiffness_crack;
mod stiffness_tooth;
mod time_step;
