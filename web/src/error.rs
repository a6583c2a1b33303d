//! The workbench's errors. Each says what failed and where, in the words the page shows
//! under the log source; the crates below give theirs, and this wraps them unchanged.

use roadid_core::bounds::{Bounds, Shown};
use roadid_core::ConfigError;
use roadid_exchange::ExchangeError;
use roadid_io::{ConfigFileError, LogError};
use roadid_report::html::ParameterFileError;
use roadid_tune::TuneError;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum WebError {
    /// An edit the core's validation refused; the configuration in use stays.
    #[error(transparent)]
    Config(Box<ConfigError>),
    #[error(transparent)]
    ConfigFile(Box<ConfigFileError>),
    #[error(transparent)]
    Log(Box<LogError>),
    #[error(transparent)]
    Parameters(Box<ParameterFileError>),
    #[error(transparent)]
    Tune(Box<TuneError>),
    #[error(transparent)]
    NoTruth(#[from] roadid_tune::NoTruth),
    #[error(transparent)]
    ShareLink(Box<ShareLinkError>),
    #[error(transparent)]
    Truth(Box<roadid_io::TruthFileError>),
    #[error(transparent)]
    List(Box<ListError>),
    #[error("{label}: {text:?} is not a number")]
    NotANumber { label: String, text: String },
    #[error("{label}: {} is outside {bounds}", Shown(*value))]
    OutOfBounds {
        label: String,
        value: f64,
        bounds: Bounds,
    },
    #[error("no scenario {0:?}")]
    NoScenario(String),
    #[error("{0}: the browser could not read the file")]
    Unreadable(String),
    #[error("{url}: {why}")]
    Fetch { url: String, why: FetchFailure },
    #[error("{what}: the browser refused to make the file ({why})")]
    Download { what: String, why: &'static str },
    #[error("export: {0}")]
    Export(Box<ExchangeError>),
    #[error(transparent)]
    ExportResult(Box<crate::domain::export::ExportFailure>),
    #[error("channel panel {panel}: its y range needs two numbers, the first below the second (or neither, for automatic)")]
    YRange { panel: usize },
    #[error("parameter set: give it a name")]
    UnnamedSet,
    #[error("sweep: choose at least one log (the open log, a file or a scenario)")]
    NoSweepLog,
    #[error("sweep stopped: cell {cell} on {log}: {error}")]
    SweepStopped {
        cell: usize,
        log: String,
        error: Box<WebError>,
    },
    #[error("Apply: {0}")]
    Apply(Box<TuneError>),
    /// What a Web Worker answered: its own error, as its text (the worker's typed error
    /// does not cross the message channel).
    #[error("{0}")]
    Worker(String),
    #[error(transparent)]
    Message(Box<MessageError>),
    #[error("the Web Worker stopped; run the sweep again")]
    WorkerStopped,
    #[error("the Web Worker stopped while reading the file: open it again")]
    WorkerStoppedReading,
}

/// Why a URL's content could not be had.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FetchFailure {
    #[error("not a URL")]
    NotAUrl,
    #[error("only http and https URLs are opened, not {0}")]
    Scheme(String),
    #[error("could not be fetched (offline, or another origin without CORS)")]
    Unreachable,
    #[error("not an HTTP response")]
    NotHttp,
    #[error("HTTP {status} {status_text}")]
    Status { status: u16, status_text: String },
    #[error("{bytes} bytes, more than the {limit} allowed")]
    TooLarge { bytes: u64, limit: u64 },
    #[error("the body could not be read")]
    Body,
    #[error("not text")]
    NotText,
}

/// `From` each crate's error, boxed: the crates' errors are large, and a `Result` with
/// this error is returned on every path of the page.
macro_rules! boxed_from {
    ($($variant:ident: $error:ty),* $(,)?) => {$(
        impl From<$error> for WebError {
            fn from(e: $error) -> WebError {
                WebError::$variant(Box::new(e))
            }
        }
    )*};
}

boxed_from! {
    Config: ConfigError,
    ConfigFile: ConfigFileError,
    Log: LogError,
    Parameters: ParameterFileError,
    Tune: TuneError,
    ShareLink: ShareLinkError,
    Truth: roadid_io::TruthFileError,
    List: ListError,
    Message: MessageError,
    ExportResult: crate::domain::export::ExportFailure,
}

impl WebError {
    /// A URL's failure.
    pub fn fetch(url: &str, why: FetchFailure) -> WebError {
        WebError::Fetch {
            url: url.to_string(),
            why,
        }
    }
}

/// Why a share link could not be opened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShareLinkError {
    #[error("share link: {chars} characters, more than the {max} a link may carry")]
    TooLong { chars: usize, max: usize },
    #[error("share link: damaged (not base64url); was it cut short?")]
    NotBase64,
    #[error("share link: damaged (does not inflate), or larger than 1 MiB")]
    DoesNotInflate,
    #[error("share link: damaged (not the state's JSON)")]
    NotJson,
    #[error("share link: made by another version of roadid")]
    OtherVersion,
    #[error("share link: no configuration")]
    NoConfiguration,
    #[error("share link: its channel panels are not a layout (at most 8 panels of 6 channels)")]
    NotPanels,
    #[error(transparent)]
    Config(#[from] roadid_io::ConfigFileError),
}

/// Why a list of values typed into the tuning panel was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ListError {
    #[error("{label}: `{text}` is not a number")]
    NotANumber { label: String, text: String },
    #[error("{label}: `{text}` is neither a number nor from:to:step")]
    NotARange { label: String, text: String },
    #[error("{label}: give at least one value")]
    Empty { label: String },
    #[error(transparent)]
    Range(#[from] TuneError),
}

/// What is wrong with a message between the page and a worker.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MessageError {
    #[error("worker message: no `{0}`")]
    Missing(String),
    /// `what` (a field, a column) is not the `expected` kind of value.
    #[error("worker message: {what} is not {expected}")]
    Wrong {
        what: String,
        expected: &'static str,
    },
    #[error("worker message: `{key}` = {value} is not a count")]
    NotACount { key: String, value: f64 },
    #[error("worker message: wheel {0} does not exist")]
    NoWheel(usize),
    #[error("worker message: {found} columns, expected {expected}")]
    Columns { found: u32, expected: usize },
    #[error("worker message: `{key}` has {found} wheels")]
    Wheels { key: String, found: u32 },
    #[error("worker message: {owner} has no {part}")]
    NoPart { owner: String, part: &'static str },
    #[error("worker message: {0}: a code without a label, or a label twice")]
    Labels(String),
    #[error("worker message: 5 figures expected")]
    Figures,
    #[error("worker message: unknown {direction} `{kind}`")]
    Unknown {
        direction: &'static str,
        kind: String,
    },
}
