//! The batch simulation engine: step maps, noise, batched runs.

pub mod batch;
pub mod discretize;
pub mod noise;
