//! A sweep's errors: each names the parameter, cell, log or limit it is about.

use roadid_core::ConfigError;
use thiserror::Error;

use crate::{Cell, MAX_CELLS, MAX_VALUES};

#[derive(Debug, Clone, PartialEq, Error)]
pub enum TuneError {
    #[error("grid: {name} has no values")]
    NoValues { name: String },
    #[error("grid: {name}: a range needs finite from ≤ to and step > 0")]
    BadRange { name: String },
    #[error("grid: {name}: {count:e} values, more than the {MAX_VALUES} a parameter may have")]
    TooManyValues { name: String, count: f64 },
    #[error("{source_name}: {message}")]
    GridFile {
        source_name: String,
        message: String,
    },
    #[error("grid: {lambdas} × {windows} × {slips} × {roads} cells, more than the {MAX_CELLS} a sweep may have")]
    TooManyCells {
        lambdas: usize,
        windows: usize,
        slips: usize,
        roads: usize,
    },
    #[error("grid: road coefficient {0:?}: must be c1, c2 or c3")]
    NoCoefficient(String),
    #[error("grid: no road {0:?} in the table")]
    NoRoad(String),
    /// A cell the core's validation refused, and why (boxed: the rest are small).
    #[error("grid cell ({}): {}", .0.0, .0.1)]
    InvalidCell(Box<(Cell, ConfigError)>),
    #[error("objective {name:?}: one of {}", crate::Objective::NAMES.join(", "))]
    NoObjective { name: String },
    #[error(transparent)]
    NoTruth(#[from] NoTruth),
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("--cell {cell}: the grid has {cells} cells (0 to {})", cells.saturating_sub(1))]
    NoCell { cell: usize, cells: usize },
}

/// A log without truth, which a sweep cannot score.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "{log}: no truth (mu_max_true or road_true columns), so a sweep cannot score it; \
     simulator logs have it; mark the known roads (the workbench, or a STEM.truth.json \
     file beside the log), or add the columns to the log"
)]
pub struct NoTruth {
    pub log: String,
}
