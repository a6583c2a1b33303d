//! roadid's plots and report data: result series ([`series`], [`analysis`]) and their
//! figures ([`mod@metrics`]), decimation
//! ([`downsample`]) and the plotting code ([`plot`], and [`pareto`] for sweeps) shared
//! by the web app (canvas), the CLI and the reports (SVG), with any log channel on the same
//! time axis ([`channels`]) and cursor figures ([`measure`]); the static HTML report itself
//! ([`html`]).

pub mod analysis;
pub mod channels;
pub mod downsample;
pub mod format;
pub mod html;
pub mod measure;
pub mod metrics;
pub mod pareto;
pub mod plot;
pub mod segments;
pub mod series;

pub use analysis::{analyse, analyse_on, metrics, Analysis, AnalysisBuilder, WheelSummary};
pub use metrics::{wheel_metrics, ChangeLatency, TruthMetrics, WheelMetrics, WheelParts};
pub use plot::{draw_identification, identification_svg};
pub use segments::{segments, Segment};
pub use series::{analyse_wheel, LogAxes, WheelSeries};
