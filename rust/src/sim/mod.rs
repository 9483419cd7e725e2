//! The batch simulation engine: step maps, noise, batched runs.

pub mod batch;
pub mod chacha;
pub mod discretize;
pub mod noise;
