//! What can go wrong in choosing what to write.

use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum ResultsError {
    #[error("no column named {name:?}; the columns are {known}")]
    UnknownColumn { name: String, known: String },
    #[error("the column {name:?} is listed twice")]
    RepeatedColumn { name: &'static str },
    #[error("--every {every}: keep every Nth sample with N of 1 or more")]
    ZeroEvery { every: usize },
    #[error("the column {column:?} is the truth marked on the log, and there is none: give a truth file (--truth FILE, or STEM.truth.json beside the log)")]
    NoTruth { column: &'static str },
}
