//! roadid's identification results as files, for the CLI, `roadid batch` and the Python
//! package alike.
//!
//! Contract:
//! - [`csv`]: one row per sample and wheel, in the [`columns`] chosen, numbers at a
//!   [`number::Precision`], every sample, every nth, or only where the identification
//!   changes; nothing allocated per field.
//! - [`arrays`]: the same results as columns in memory, for the Python package.
//! - [`mf4`]: the same results as an MDF 4.10 file, the road as a value-to-text
//!   conversion.
//! - `parquet` (feature `parquet`): the same rows as an Apache Parquet file.
//! - [`summary`]: a log's identification summed up per wheel (time on each road, μmax
//!   quantiles, flag counts), a row of `roadid batch`'s summary.
//! - [`mod@write`]: a log's identification written to a file in any of the formats, and
//!   summed up, as one job of a batch.
//! - What the caller chose wrongly (an unknown column, `--every 0`) is a
//!   [`ResultsError`].

pub mod arrays;
pub mod columns;
pub mod csv;
mod error;
pub mod mf4;
pub mod number;
#[cfg(feature = "parquet")]
pub mod parquet;
pub mod rows;
pub mod summary;
pub mod write;

pub use columns::{parse_columns, Column};
pub use csv::CsvRows;
pub use error::ResultsError;
pub use number::{push_number, Precision};
pub use rows::{OutputOptions, RowFilter, Rows};
pub use write::{identify_to_file, result_paths, write_file, ResultFormat, WriteError};
