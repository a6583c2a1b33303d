//! roadid's CAN databases and raw bus frames.
//!
//! A vehicle's bus carries frames (an identifier and up to 8 or 64 bytes); a DBC file says
//! which signals each frame's bytes hold. [`Database::parse`] reads a DBC file ([`dbc`]) and
//! lays out its signals ([`layout`]); [`decode()`] turns a log's
//! [`Frames`] into one time series per message and multiplex case. The crate knows no file
//! format of logs: `roadid-io` finds the frames in an MDF4 bus-logging group and gives
//! the decoded signals to the log mapping as channels.

pub mod database;
pub mod dbc;
pub mod decode;
pub mod error;
pub mod frame_id;
pub mod layout;

pub use database::{Database, MessagePlan, SignalPlan};
pub use decode::{decode, Decoded, Decoding, Frames, SignalSeries};
pub use error::DbcError;
pub use frame_id::FrameId;
pub use layout::{Kind, Layout};
