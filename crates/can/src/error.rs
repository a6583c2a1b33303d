//! What can go wrong with a DBC file or its frames, said for the person who gave them.

use can_dbc::DbcError as ParserError;

use crate::frame_id::FrameId;

#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum DbcError {
    /// Text the DBC grammar does not accept, where it stops.
    #[error("{file}: line {line}, column {column}: not DBC syntax ({expected})")]
    Syntax {
        file: String,
        line: usize,
        column: usize,
        expected: String,
    },
    /// Syntax that parses but does not make a database (a number out of range).
    #[error("{file}: {reason}")]
    Invalid { file: String, reason: String },
    /// A signal whose bits cannot be read.
    #[error("{file}: message {message}, signal {signal}: {reason}")]
    Signal {
        file: String,
        message: String,
        signal: String,
        reason: String,
    },
    /// Not one frame of the log has an identifier the databases define.
    #[error(
        "no frame of the log has an identifier that {files} defines: the log has {seen}; \
         the DBC defines {defined}"
    )]
    NoMatchingFrame {
        files: String,
        seen: String,
        defined: String,
    },
}

impl DbcError {
    pub(crate) fn from_parser(file: &str, error: ParserError) -> DbcError {
        match error {
            ParserError::Pest(e) => {
                let (line, column) = match e.line_col {
                    pest::error::LineColLocation::Pos(at) => at,
                    pest::error::LineColLocation::Span(at, _) => at,
                };
                let expected = match &e.variant {
                    pest::error::ErrorVariant::ParsingError { positives, .. } => positives
                        .iter()
                        .map(|r| format!("{r:?}"))
                        .collect::<Vec<_>>()
                        .join(" or "),
                    pest::error::ErrorVariant::CustomError { message } => message.clone(),
                };
                DbcError::Syntax {
                    file: file.to_string(),
                    line,
                    column,
                    expected: format!("expected {expected}"),
                }
            }
            other => DbcError::Invalid {
                file: file.to_string(),
                reason: other.to_string(),
            },
        }
    }

    /// The error for frames none of whose identifiers `databases` defines.
    pub fn no_matching_frame(
        files: &[&str],
        seen: impl IntoIterator<Item = FrameId>,
        defined: impl IntoIterator<Item = FrameId>,
    ) -> DbcError {
        DbcError::NoMatchingFrame {
            files: files.join(", "),
            seen: listed(seen),
            defined: listed(defined),
        }
    }
}

/// Up to 20 identifiers, sorted, then how many more.
fn listed(ids: impl IntoIterator<Item = FrameId>) -> String {
    let mut ids: Vec<FrameId> = ids.into_iter().collect();
    ids.sort();
    ids.dedup();
    if ids.is_empty() {
        return "none".to_string();
    }
    let shown: Vec<String> = ids.iter().take(20).map(FrameId::to_string).collect();
    match ids.len().saturating_sub(20) {
        0 => shown.join(", "),
        more => format!("{} and {more} more", shown.join(", ")),
    }
}
