//! The workbench's components. They render the domain and dispatch to it; the computing
//! is in [`crate::domain`] and the core. The shared state is the [`workbench::Workbench`]
//! context; [`app::App`] provides it and lays out the panels, one per file.

pub mod app;
pub mod buttons;
pub mod channels;
pub mod estimator;
pub mod hint;
pub mod log;
pub mod metrics;
pub mod number;
pub mod parameter_set;
pub mod plot;
pub mod replay;
pub mod results;
pub mod roads;
pub mod second;
pub mod segments;
pub mod sweep_results;
pub mod truth;
pub mod tuning;
pub mod vehicle;
pub mod workbench;
