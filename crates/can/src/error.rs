//! What can go wrong with a DBC file or its frames, said for the person who gave them.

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
