//! roadid's log input and output.
//!
//! Logs arrive as bytes (a file in the CLI, a `File` in the browser), are parsed into a
//! format-neutral [`Table`] of named channels, and then mapped by name and unit to the
//! estimator's [`roadid_core::Log`] ([`log::log_from_csv`]). Results and simulated logs
//! go the other way: a [`Table`] written by [`csv_log::write_csv`].

pub mod csv_log;
pub mod error;
pub mod log;
pub mod table;

pub use csv_log::{read_csv, write_csv, CsvTable, MAX_LOG_BYTES};
pub use error::LogError;
pub use log::{load_csv, log_from_csv, LoadedLog, LogSummary, Truth};
pub use table::{Channel, Table, Values};
