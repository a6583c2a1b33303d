//! The workbench's domain: plain Rust over the core, with no browser in it, so that it is
//! tested natively. The components in [`crate::ui`] render it and dispatch to it.
//!
//! - [`log`]: the loaded log, where it came from and how its file was mapped.
//! - [`channels`]: the channel panels and the measurement cursors' table.
//! - [`export`]: the result files the page exports, the CLI's bytes.
//! - [`fields`]: the configuration's numbers as the page names them, and errors in those
//!   words.
//! - [`parameters`]: the gate every edit goes through, and the stored configurations.
//! - [`history`]: undo and redo.
//! - [`run`]: which identification is on show while runs start, preview and finish.
//! - [`view`]: the plot's time view.
//! - [`replay`]: the log through the streaming estimator, as in the car.
//! - [`sweep`]: the tuning panel's grid, answers and results table.
//! - [`second`]: a second log overlaid, and how it lines up.
//! - [`share`]: the state a share link carries.
//! - [`truth`]: truth the engineer marks on the log.

pub mod channels;
pub mod export;
pub mod fields;
pub mod history;
pub mod log;
pub mod parameters;
pub mod replay;
pub mod run;
pub mod second;
pub mod share;
pub mod sweep;
pub mod truth;
pub mod view;
