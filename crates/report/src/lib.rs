//! roadid's plots and report data: result series ([`series`]), decimation
//! ([`downsample`]) and the plotting code ([`plot`], and [`pareto`] for sweeps) shared
//! by the web app (canvas), the CLI and the reports (SVG); the static HTML report itself
//! ([`html`]).

pub mod downsample;
pub mod html;
pub mod metrics;
pub mod pareto;
pub mod plot;
pub mod series;

pub use metrics::{metrics, wheel_metrics, ChangeLatency, TruthMetrics, WheelMetrics, WheelParts};
pub use plot::{draw_identification, identification_svg};
pub use series::{
    analyse, analyse_on, analyse_wheel, Analysis, AnalysisBuilder, LogAxes, WheelSeries,
    WheelSummary,
};
