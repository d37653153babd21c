//! turnover-core: the engine of *turnover*, a simulator of cellular renewing active matter
//! (Zimmer, Bittihn, Pollack 2025): dumbbell cells of two disk nodes with Hertz contacts and a
//! non-linear backbone, overdamped dynamics, pressure-regulated growth, division, death at a
//! constant rate and degradation of dead cells, in a 1D ring, a 2D periodic box or a disk.
//!
//! The model is specified in `docs/model.md`; the code cites its sections.

// Structure-of-arrays code reads best indexing several arrays by one cell index.
#![allow(clippy::needless_range_loop)]

pub mod checkpoint;
pub mod domain;
pub mod error;
pub mod forces;
mod init;
pub mod integrate;
pub mod lifecycle;
pub mod neighbors;
pub mod observe;
pub mod params;
pub mod rng;
pub mod shape;
pub mod simulation;
pub mod state;

pub use error::{CheckpointError, ConfigError, SimulationError};
pub use observe::Observation;
pub use params::Config;
pub use simulation::{ForceReport, Simulation};
pub use state::{Cell, Cells};

/// Version of this crate (also the Python package's version).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
