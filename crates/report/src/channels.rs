//! Any of a log's channels drawn on the identification's time axis: the workbench's
//! channel panels.
//!
//! Contract:
//! - [`draw_channels`] draws the panels one under another on the left
//!   two thirds of the area, as [`crate::draw_identification`] draws
//!   its time panels, so that at the same width their time axes line up (and
//!   [`crate::plot::time_at_pixel`] reads both).
//! - Each series is min–max decimated to the pixel columns over `view`, a colour each
//!   ([`SERIES_COLOURS`], in order), named with its unit in the panel's caption. A panel's
//!   y range is its own (`y`), or else that of its visible samples, padded by 5 % (±1
//!   about a flat signal; 0 to 1 with none).
//! - Cursor A is drawn solid, cursor B dashed, on every panel, as on the plot.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::downsample::min_max;
use crate::plot::{
    err, lines, measurement_cursors, panel, runs, Axes, PlotError, ROAD_COLOURS, TIME_PANELS_SHARE,
    WHEEL_COLOURS,
};

/// The series' colours, in order: the wheels' four, then two more of the roads' palette
/// (Okabe–Ito, all of them).
pub const SERIES_COLOURS: [RGBColor; 6] = [
    WHEEL_COLOURS[0],
    WHEEL_COLOURS[1],
    WHEEL_COLOURS[2],
    WHEEL_COLOURS[3],
    ROAD_COLOURS[1],
    ROAD_COLOURS[4],
];

/// The height of one panel \[px\].
pub const PANEL_HEIGHT_PX: u32 = 170;

/// One signal to draw: its name, unit and values on the log's time axis.
#[derive(Debug, Clone, Copy)]
pub struct ChannelSeries<'a> {
    pub name: &'a str,
    pub unit: &'a str,
    pub values: &'a [f64],
}

/// One panel: its series and, where the engineer set it, its y range.
#[derive(Debug, Clone, Default)]
pub struct ChannelPanel<'a> {
    pub series: Vec<ChannelSeries<'a>>,
    pub y: Option<(f64, f64)>,
}

/// The y range of `points`, padded; see the module docs.
fn auto_range(points: &[Vec<(f64, f64)>]) -> Range<f64> {
    let (lo, hi) = points
        .iter()
        .flatten()
        .filter(|p| p.1.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    if lo > hi {
        return 0.0..1.0;
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        return lo - 1.0..hi + 1.0;
    }
    let pad = 0.05 * (hi - lo);
    lo - pad..hi + pad
}

/// Draws `panels` over `view` with cursors A and B; see the module docs.
pub fn draw_channels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    time_s: &[f64],
    panels: &[ChannelPanel<'_>],
    view: (f64, f64),
    cursors: [Option<f64>; 2],
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(err)?;
    if panels.is_empty() {
        return Ok(());
    }
    let width = root.dim_in_pixel().0;
    let left_width = width * TIME_PANELS_SHARE.0 / TIME_PANELS_SHARE.1;
    let (left, _) = root.split_horizontally(left_width);
    let areas = left.split_evenly((panels.len(), 1));
    for (area, p) in areas.iter().zip(panels) {
        let decimated: Vec<Vec<(f64, f64)>> = (p.series.iter())
            .map(|s| min_max(time_s, s.values, view.0, view.1, left_width as usize))
            .collect();
        let y =
            p.y.map_or_else(|| auto_range(&decimated), |(lo, hi)| lo..hi);
        let caption: Vec<String> = (p.series.iter())
            .map(|s| {
                if s.unit.is_empty() {
                    s.name.to_string()
                } else {
                    format!("{} [{}]", s.name, s.unit)
                }
            })
            .collect();
        let caption = caption.join(" · ");
        let mut chart = panel(area, Axes::over_time(&caption, view.0..view.1, y.clone()))?;
        for (k, points) in decimated.into_iter().enumerate() {
            let colour = SERIES_COLOURS[k % SERIES_COLOURS.len()];
            lines(&mut chart, runs(points), colour.stroke_width(1))?;
        }
        measurement_cursors(&mut chart, cursors, y)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn the_y_range_pads_the_visible_samples() {
        let r = auto_range(&[vec![(0.0, 1.0), (1.0, 3.0)], vec![(0.5, f64::NAN)]]);
        assert!(
            (r.start - 0.9).abs() < 1e-12 && (r.end - 3.1).abs() < 1e-12,
            "{r:?}"
        );
        assert_eq!(auto_range(&[vec![(0.0, 2.0)]]), 1.0..3.0);
        assert_eq!(auto_range(&[]), 0.0..1.0);
    }

    /// Drawn as SVG: each series a path, its name and unit in the caption, and both
    /// cursors.
    #[wasm_bindgen_test(unsupported = test)]
    fn panels_draw_their_series_and_cursors() {
        let time: Vec<f64> = (0..1000).map(|i| f64::from(i) / 100.0).collect();
        let sine: Vec<f64> = time.iter().map(|t| t.sin()).collect();
        let ramp: Vec<f64> = time.iter().map(|t| 20.0 * t).collect();
        let panels = [
            ChannelPanel {
                series: vec![ChannelSeries {
                    name: "brake_pressure_fl",
                    unit: "bar",
                    values: &sine,
                }],
                y: None,
            },
            ChannelPanel {
                series: vec![
                    ChannelSeries {
                        name: "engine_torque",
                        unit: "Nm",
                        values: &ramp,
                    },
                    ChannelSeries {
                        name: "gear",
                        unit: "",
                        values: &sine,
                    },
                ],
                y: Some((-10.0, 250.0)),
            },
        ];
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1000, 340)).into_drawing_area();
            draw_channels(&root, &time, &panels, (0.0, 10.0), [Some(2.0), Some(5.0)]).unwrap();
            root.present().unwrap();
        }
        for text in ["brake_pressure_fl [bar]", "engine_torque [Nm] · gear"] {
            assert!(svg.contains(text), "{text}");
        }
        // Three series' polylines, and the cursors' lines (a solid one and dashes).
        let colours = SERIES_COLOURS[..2]
            .iter()
            .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2));
        for c in colours {
            assert!(svg.contains(&c), "{c}");
        }
        // Per panel, cursor A's line and at least two of B's dashes, in their colour.
        let cursors = svg.matches("#282828").count();
        assert!(cursors >= 2 * (1 + 2), "cursor A and B's dashes: {cursors}");
    }
}
