//! The identification plot, drawn by plotters on any backend: a `<canvas>` in the web
//! app, SVG in reports and docs. One function, so that every surface shows the same.
//!
//! Contract: [`draw_identification`] fills the given area with three panels sharing
//! one time axis over `view` (seconds): μmax identified (and true, when the log has
//! it); the recognised road as a step plot with road names on the axis; slip with
//! the identified s_op. Series are min/max-decimated to the pixel width first.
//! Road colours are the Okabe–Ito palette, distinguishable with common colour blindness.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::downsample::min_max;
use crate::series::Analysis;

/// Okabe–Ito: colour-blind-safe categorical colours.
pub const ROAD_COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(230, 159, 0),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];
const TRUTH: RGBColor = RGBColor(120, 120, 120);

/// A plotting failure, as text (backends' error types differ).
pub type PlotError = String;

fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    format!("plot: {e:?}")
}

/// Splits a series at NaN into drawable runs.
fn runs(points: Vec<(f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for p in points {
        if p.1.is_finite() {
            if let Some(run) = out.last_mut() {
                run.push(p);
            }
        } else if out.last().is_some_and(|r| !r.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// The log's full time range, or (0, 1) for an empty log.
pub fn full_range(a: &Analysis) -> (f64, f64) {
    match (a.time_s.first(), a.time_s.last()) {
        (Some(&t0), Some(&t1)) if t1 > t0 => (t0, t1),
        _ => (0.0, 1.0),
    }
}

pub fn draw_identification<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    analysis: &Analysis,
    wheel: usize,
    view: (f64, f64),
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let columns = root.dim_in_pixel().0 as usize;
    let panels = root.split_evenly((3, 1));
    let s = &analysis.wheels[wheel.min(3)];
    let t = &analysis.time_s;
    let decimate = |y: &[f64]| runs(min_max(t, y, view.0, view.1, columns));
    let y_top = s
        .mu_max
        .iter()
        .chain(analysis.truth.mu_max[wheel.min(3)].iter().flatten())
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.2, f64::max)
        * 1.15;

    let mut chart = ChartBuilder::on(&panels[0])
        .margin(6)
        .x_label_area_size(18)
        .y_label_area_size(110)
        .caption("identified μmax", ("sans-serif", 14))
        .build_cartesian_2d(view.0..view.1, 0.0..y_top)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(8)
        .y_labels(5)
        .draw()
        .map_err(err)?;
    if let Some(truth) = &analysis.truth.mu_max[wheel.min(3)] {
        for run in decimate(truth) {
            chart
                .draw_series(LineSeries::new(run, TRUTH.stroke_width(1)))
                .map_err(err)?;
        }
    }
    for run in decimate(&s.mu_max) {
        chart
            .draw_series(LineSeries::new(run, ROAD_COLOURS[0].stroke_width(2)))
            .map_err(err)?;
    }

    let names = &analysis.road_names;
    let n_roads = names.len().max(1);
    let mut chart = ChartBuilder::on(&panels[1])
        .margin(6)
        .x_label_area_size(18)
        .y_label_area_size(110)
        .caption("recognised road", ("sans-serif", 14))
        .build_cartesian_2d(view.0..view.1, -0.5..(n_roads as f64 - 0.5))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(8)
        .y_labels(n_roads)
        .y_label_formatter(&|y| {
            names
                .get(y.round().max(0.0) as usize)
                .cloned()
                .unwrap_or_default()
        })
        .draw()
        .map_err(err)?;
    for run in decimate(&s.road) {
        let colour = ROAD_COLOURS[run[0].1 as usize % ROAD_COLOURS.len()];
        let steps: Vec<(f64, f64)> = run
            .windows(2)
            .flat_map(|w| [w[0], (w[1].0, w[0].1)])
            .chain(run.last().copied())
            .collect();
        chart
            .draw_series(LineSeries::new(steps, colour.stroke_width(3)))
            .map_err(err)?;
    }

    let mut chart = ChartBuilder::on(&panels[2])
        .margin(6)
        .x_label_area_size(22)
        .y_label_area_size(110)
        .caption("slip ratio and identified s_op", ("sans-serif", 14))
        .build_cartesian_2d(view.0..view.1, 0.0..0.4)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(8)
        .y_labels(5)
        .x_desc("time [s]")
        .draw()
        .map_err(err)?;
    for run in decimate(&s.slip) {
        chart
            .draw_series(LineSeries::new(run, ROAD_COLOURS[1].stroke_width(1)))
            .map_err(err)?;
    }
    for run in decimate(&s.optimal_slip) {
        chart
            .draw_series(LineSeries::new(run, ROAD_COLOURS[4].stroke_width(2)))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// The same plot as an SVG document.
pub fn identification_svg(
    analysis: &Analysis,
    wheel: usize,
    size: (u32, u32),
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_identification(&root, analysis, wheel, full_range(analysis))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_break_at_nan() {
        let r = runs(vec![
            (0.0, 1.0),
            (1.0, f64::NAN),
            (2.0, 2.0),
            (3.0, 3.0),
            (4.0, f64::NAN),
        ]);
        assert_eq!(r, vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
    }
}
