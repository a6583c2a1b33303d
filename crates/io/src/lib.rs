//! roadid's log input and output.
//!
//! Logs arrive as bytes (a file in the CLI, a `File` in the browser): CSV
//! ([`csv_log`]) or ASAM MDF4 ([`mdf`]). Both are parsed into a format-neutral [`Table`]
//! of named channels, then mapped by name and unit to the estimator's
//! [`roadid_core::Log`] ([`log::log_from_table`]), with channel guessing ([`guess`]),
//! unit conversion ([`units`]), the signals Section 2 derives ([`mod@derive`]) and the
//! plausibility screen ([`screen`]).
//! [`load_log`] does all of it. Results and simulated logs go the other way: a [`Table`]
//! written by [`csv_log::write_csv`]. [`channels`] lists every channel of a file as it is.

pub mod bus;
pub mod bus_write;
pub mod can_trace;
pub mod channels;
pub mod config_json;
pub mod csv_log;
pub mod derive;
pub mod error;
pub mod guess;
pub mod log;
pub mod mdf;
pub mod mdf3;
pub mod mdf_data;
pub mod mdf_finalise;
pub mod mdf_select;
pub mod mdf_sort;
pub mod mdf_write;
pub mod screen;
pub mod source;
pub mod table;
pub mod truth_marks;
pub mod units;

pub use channels::{list_channels, ChannelSummary};
pub use config_json::{read_config, write_config, ConfigFileError};
pub use csv_log::{
    check_size, csv_field, read_csv, write_csv, CsvTable, MAX_COLUMNS, MAX_LOG_BYTES,
};
pub use error::LogError;
pub use log::{
    channels_read, load_log, log_from_table, parse_log, parse_selected, signal_sources, summarise,
    Labels, LoadedLog, LogSummary, Origin, ParsedLog, SignalOrigin, Truth,
};
pub use mdf::{signals_table, Signal};
pub use roadid_can::{Database, DbcError};
pub use screen::SignalCheck;
pub use source::{Source, SourceError};
pub use table::{Channel, Table, UnreadChannel, Values};
pub use truth_marks::{
    read_truth_marks, sidecar_path, write_truth_marks, Mark, TruthFileError, TruthMarks,
};
