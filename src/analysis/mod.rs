//! Signal analysis: condition indicators (eqs. 3-4), spectra, resampling to a DAQ rate and
//! measurement noise. Pure functions of sampled
//! signals: this layer imports nothing of the crate, so the dynamics may use it (the modes of
//! the linearised model live with the model, in `dynamics::modes`).

pub mod indicators;
pub mod resample;
pub mod spectrum;
