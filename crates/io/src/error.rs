//! Log input errors: each names where the problem is (file, line, column or channel).

use roadid_core::bounds::Shown;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum LogError {
    #[error("{file}: the file is empty")]
    Empty { file: String },
    #[error("{file}: there is a header but no data rows")]
    HeaderOnly { file: String },
    #[error("{file}: {size} bytes is over the {limit}-byte limit for one log")]
    TooLarge { file: String, size: u64, limit: u64 },
    #[error(
        "{file}: a NUL byte at offset {offset}: this is not a text file (not CSV), \
         and not MDF (no MDF identification block)"
    )]
    NotText { file: String, offset: usize },
    #[error(
        "{file}: named like an MDF file, but it does not start with an MDF identification \
         block (\"MDF     \" or \"UnFinMF \"; it starts with {start:?}): a damaged or other file"
    )]
    NotMdf { file: String, start: String },
    #[error("{file}: the header line is {bytes} bytes, over the {limit}-byte limit")]
    HeaderTooLong {
        file: String,
        bytes: usize,
        limit: usize,
    },
    #[error("{file}:{line}: the header has {columns} columns, more than the {limit} allowed")]
    TooManyColumns {
        file: String,
        line: u64,
        columns: usize,
        limit: usize,
    },
    #[error("{file}:{line}:{column}: a field of {bytes} bytes, over the {limit}-byte limit")]
    FieldTooLong {
        file: String,
        line: u64,
        column: usize,
        bytes: usize,
        limit: usize,
    },
    #[error(
        "{file}:{line}:{column}: a quoted field runs over the end of its line: \
         a quote that is not closed?"
    )]
    UnclosedQuote {
        file: String,
        line: u64,
        column: usize,
    },
    #[error("{file}:{line}:{column}: {channel:?} is {text:?}, which is not a number")]
    NotANumber {
        file: String,
        line: u64,
        column: usize,
        channel: String,
        text: String,
    },
    #[error("{file}:{line}: {found} fields where the header has {expected}")]
    Ragged {
        file: String,
        line: u64,
        expected: usize,
        found: usize,
    },
    #[error("{file}:{line}:{column}: header {name:?} appears twice (also column {first})")]
    DuplicateChannel {
        file: String,
        line: u64,
        column: usize,
        first: usize,
        name: String,
    },
    #[error("{file}:{line}:{column}: time {value} s does not come after {previous} s")]
    TimeNotIncreasing {
        file: String,
        line: u64,
        column: usize,
        previous: f64,
        value: f64,
    },
    #[error(
        "{file}: time channel {channel:?} [{unit}] steps by {} s at the median, \
         faster than the {limit_hz} Hz a vehicle log can have; is its unit right?",
        Shown(*median_dt_s)
    )]
    ImplausibleRate {
        file: String,
        channel: String,
        unit: String,
        median_dt_s: f64,
        limit_hz: f64,
    },
    #[error("{file}: channel {channel:?}: its conversion formula {formula:?} does not parse ({message})")]
    MdfFormula {
        file: String,
        channel: String,
        formula: String,
        message: String,
    },
    #[error("{file}: required channel {channel:?} is missing ({hint}); the log has: {available}")]
    MissingChannel {
        file: String,
        channel: String,
        hint: String,
        available: String,
    },
    #[error("{file}: signal {signal:?} (channel {channel:?}) has unit [{unit}], which is not one of: {accepted}; set input.units.{signal}")]
    UnknownUnit {
        file: String,
        signal: String,
        channel: String,
        unit: String,
        accepted: String,
    },
    #[error("{file}: not a readable MDF4 file: {message}")]
    Mdf { file: String, message: String },
    #[error("{file}: no channel group of this MDF4 file has a master (time) channel")]
    NoTimeMaster { file: String },
    #[error(transparent)]
    Dbc(#[from] roadid_can::DbcError),
    #[error(
        "{file}: the log holds raw bus frames ({structures}) and no decoded signals; \
         give the DBC file(s) that decode them (--dbc FILE in the CLI; in the \
         workbench, open or drop the DBC with the log)"
    )]
    NeedsDbc { file: String, structures: String },
    #[error("{file}:{line}: {message}")]
    Malformed {
        file: String,
        line: u64,
        message: String,
    },
}
