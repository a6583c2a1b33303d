//! The identification plot, drawn by plotters on any backend: a `<canvas>` in the web
//! app, SVG in reports, the CLI and the docs. One function, so that every surface shows
//! the same, in the layout of the paper's Figs. 5–9.
//!
//! Contract: [`draw_identification`] fills the given area. Left, five panels share one
//! time axis over `view` (seconds): vehicle speed with the wheel's rim speed; slip with
//! the identified s_op; the instantaneous |μ|; the recognised road as a step plot with
//! road names on the axis; μmax identified with its band [mu_max_lo, mu_max_hi] as thin
//! lines (and true, when the log has it), over spans shaded where the flags say the
//! samples are not to be trusted (red: μ does not measure the road or the sample was
//! skipped; grey: the sample does not identify, [`crate::series::Trust`]). Right, the
//! μ-s plane: the (slip, |μ|) samples in `view`
//! against the table's Burckhardt curves, as in Fig. 7. Time series are min/max-decimated
//! to the pixel width through the analysis's block indexes (so a redraw costs the pixel
//! columns, not the samples), the scatter thinned to [`MAX_SCATTER_POINTS`]. Road colours are the
//! Okabe–Ito palette, distinguishable with common colour blindness (`tests/road_colours.rs`
//! measures the six roads' distances under simulated protanopia, deuteranopia, tritanopia).

use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use roadid_core::Wheel;

use crate::analysis::Analysis;
use crate::downsample::{min_max_columns, BlockIndex, Columns};
use crate::series::Trust;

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
/// A colour per wheel (fl fr rl rr) when all four are overlaid: black, brown, indigo and
/// dark grey, dark tones the road colours do not use, so that no wheel is mistaken for a
/// road (each is at least 22 ΔE*ab from every road colour and from the other wheels, in
/// normal vision and the three dichromacies; `tests/road_colours.rs`).
pub const WHEEL_COLOURS: [RGBColor; 4] = [
    RGBColor(0, 0, 0),
    RGBColor(102, 51, 0),
    RGBColor(51, 34, 136),
    RGBColor(80, 80, 80),
];
/// At most this many points in the μ-s scatter.
pub const MAX_SCATTER_POINTS: usize = 3000;
const FONT: (&str, u32) = ("sans-serif", 14);
/// The axes' tick labels and descriptions: a fixed 12 px, where plotters' default is 12 %
/// of the plotting area's height (7 px on a 100 px panel).
const LABEL_FONT: (&str, u32) = ("sans-serif", 12);
/// Share of the width the time panels take; the μ-s plane has the rest.
pub(crate) const TIME_PANELS_SHARE: (u32, u32) = (2, 3);
const MARGIN: u32 = 6;
const Y_LABEL_WIDTH: u32 = 110;
pub(crate) const CURSOR: RGBColor = RGBColor(200, 0, 0);
/// The shading of spans whose samples cannot be trusted, and of those that do not identify.
const UNTRUSTED: RGBAColor = RGBAColor(213, 94, 0, 0.18);
const NOT_IDENTIFYING: RGBAColor = RGBAColor(120, 120, 120, 0.15);

/// Which wheels a figure shows: one, or all four overlaid (a colour each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Plotted {
    One(Wheel),
    AllFour,
}

impl Plotted {
    /// Every choice, in the order the page and the report list them.
    pub const ALL: [Plotted; 5] = [
        Plotted::One(Wheel::FrontLeft),
        Plotted::One(Wheel::FrontRight),
        Plotted::One(Wheel::RearLeft),
        Plotted::One(Wheel::RearRight),
        Plotted::AllFour,
    ];

    /// The wheels drawn, in [`Wheel::ALL`] order.
    pub fn wheels(self) -> Vec<Wheel> {
        match self {
            Plotted::One(w) => vec![w],
            Plotted::AllFour => Wheel::ALL.to_vec(),
        }
    }

    /// The wheel whose figures (metrics, read-out) go with the plot: the plotted one, or
    /// the front left when all four are overlaid.
    pub fn figures_wheel(self) -> Wheel {
        match self {
            Plotted::One(w) => w,
            Plotted::AllFour => Wheel::FrontLeft,
        }
    }

    /// `fl` … `rr`, or `all`: as the CLI's `--wheel` and the page's wheel choice say it.
    pub fn code(self) -> &'static str {
        match self {
            Plotted::One(w) => w.code(),
            Plotted::AllFour => "all",
        }
    }

    /// The choice whose [`Plotted::code`] is `code`.
    pub fn from_code(code: &str) -> Option<Plotted> {
        Plotted::ALL.into_iter().find(|p| p.code() == code)
    }
}

/// The time at pixel column `x` of a plot `width` pixels wide showing `view`, if `x` is
/// over the time panels' plotting area: how the page turns a mouse position into a time.
pub fn time_at_pixel(width: u32, view: (f64, f64), x: f64) -> Option<f64> {
    let (x0, x1) = time_axis_pixels(width);
    (x >= x0 && x <= x1 && x1 > x0).then(|| view.0 + (x - x0) / (x1 - x0) * (view.1 - view.0))
}

/// The pixel range of the time axis: after the margin and the y labels, up to the margin.
fn time_axis_pixels(width: u32) -> (f64, f64) {
    let left = width * TIME_PANELS_SHARE.0 / TIME_PANELS_SHARE.1;
    (
        f64::from(MARGIN + Y_LABEL_WIDTH),
        f64::from(left.saturating_sub(MARGIN)),
    )
}

/// A plotting failure, as text (backends' error types differ).
/// A drawing backend's failure (plotters' error is generic over the backend, so its
/// description is what is kept).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(String);

pub(crate) fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError(format!("{e:?}"))
}

pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Splits a series at NaN into drawable runs.
pub(crate) fn runs(points: Vec<(f64, f64)>) -> Vec<Vec<(f64, f64)>> {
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
    time_range(&a.time_s)
}

/// The range of the times `time_s` (non-decreasing), or (0, 1) for less than a span.
pub fn time_range(time_s: &[f64]) -> (f64, f64) {
    match (time_s.first(), time_s.last()) {
        (Some(&t0), Some(&t1)) if t1 > t0 => (t0, t1),
        _ => (0.0, 1.0),
    }
}

/// One panel's axes. [`Axes::over_time`] gives the time panels' defaults.
pub(crate) struct Axes<'f> {
    caption: &'f str,
    x: Range<f64>,
    y: Range<f64>,
    x_desc: &'f str,
    y_desc: &'f str,
    y_labels: usize,
    y_format: &'f dyn Fn(&f64) -> String,
    /// Room for the y labels; equal on the time panels, so their x axes line up.
    y_label_width: u32,
}

impl<'f> Axes<'f> {
    pub(crate) fn over_time(caption: &'f str, x: Range<f64>, y: Range<f64>) -> Self {
        Self {
            caption,
            x,
            y,
            x_desc: "",
            y_desc: "",
            y_labels: 5,
            y_format: &number,
            y_label_width: Y_LABEL_WIDTH,
        }
    }
}

pub(crate) fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: Axes<'_>,
) -> Result<Chart<'a, DB>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(if axes.x_desc.is_empty() { 18 } else { 32 })
        .y_label_area_size(axes.y_label_width)
        .caption(axes.caption, FONT)
        .build_cartesian_2d(axes.x, axes.y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(8)
        .y_labels(axes.y_labels)
        // Four light lines between labelled ones (plotters draws ten): a readable grid,
        // and a third of the lines to draw on every redraw.
        .max_light_lines(4)
        .label_style(LABEL_FONT)
        .y_label_formatter(axes.y_format)
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .draw()
        .map_err(err)?;
    Ok(chart)
}

pub(crate) fn lines<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    runs: Vec<Vec<(f64, f64)>>,
    style: ShapeStyle,
) -> Result<(), PlotError> {
    for run in runs {
        chart
            .draw_series(LineSeries::new(run, style))
            .map_err(err)?;
    }
    Ok(())
}

/// A vertical line at the cursor time across a time panel.
pub(crate) fn cursor_line<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    cursor: Option<f64>,
    y: Range<f64>,
) -> Result<(), PlotError> {
    if let Some(c) = cursor {
        chart
            .draw_series(LineSeries::new(
                [(c, y.start), (c, y.end)],
                CURSOR.stroke_width(1),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// The spans of a decimated trust series ([`Trust`] levels over time) where it is not
/// ordinary: (from, to, level), each from a point to the next one with another level.
fn trust_spans(points: &[(f64, f64)]) -> Vec<(f64, f64, u8)> {
    let mut spans: Vec<(f64, f64, u8)> = Vec::new();
    for pair in points.windows(2) {
        let ((t0, level), (t1, _)) = (pair[0], pair[1]);
        let level = level as u8;
        if level == Trust::Ordinary as u8 {
            continue;
        }
        match spans.last_mut() {
            Some(last) if last.2 == level && last.1 >= t0 => last.1 = t1,
            _ => spans.push((t0, t1, level)),
        }
    }
    spans
}

/// Shades `spans` across a time panel of height `y`.
fn shade<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    spans: &[(f64, f64, u8)],
    y: Range<f64>,
) -> Result<(), PlotError> {
    let rectangles = spans.iter().map(|&(t0, t1, level)| {
        let colour = if level >= Trust::Untrusted as u8 {
            UNTRUSTED
        } else {
            NOT_IDENTIFYING
        };
        Rectangle::new([(t0, y.start), (t1, y.end)], colour.filled())
    });
    chart.draw_series(rectangles).map_err(err)?;
    Ok(())
}

fn number(y: &f64) -> String {
    format!("{y:.2}")
}

/// What the identification plot draws beside its analysis: the measurement cursors A
/// (solid) and B (dashed) on the time panels, the identification before the last
/// edit, its μmax dashed (drawn only where it is of the same log: the same time axis),
/// and a second log's μmax, dotted, with a legend naming it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overlay<'a> {
    pub cursors: [Option<f64>; 2],
    pub before: Option<&'a Analysis>,
    pub second: Option<SecondLog<'a>>,
}

/// Another log's identification drawn over this one's: its times plus `shift_s` on this
/// log's time axis, its μmax of the same wheels.
#[derive(Debug, Clone, Copy)]
pub struct SecondLog<'a> {
    pub analysis: &'a Analysis,
    pub shift_s: f64,
    /// Its name for the legend.
    pub name: &'a str,
}

/// The second log's colour: a purple neither a road nor a wheel has.
pub const SECOND: RGBColor = RGBColor(117, 112, 179);

/// The second log's μmax of wheel `w` over `view` (this log's times), dotted, in
/// `columns` pixel columns.
fn draw_second<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    second: &SecondLog<'_>,
    w: Wheel,
    view: (f64, f64),
    columns: usize,
) -> Result<(), PlotError> {
    let other = second.analysis;
    let (s, ix) = (&other.wheels[w.index()], other.block_indexes(w));
    let shift = second.shift_s;
    let t = &other.time_s;
    let bins = Columns::new(t, view.0 - shift, view.1 - shift, columns);
    let points = min_max_columns(t, |i| s.mu_max[i], s.mu_max.len(), &ix[4], &bins);
    for run in runs(points) {
        let shifted: Vec<(f64, f64)> = run.into_iter().map(|(t, y)| (t + shift, y)).collect();
        let dotted = DashedLineSeries::new(shifted, 2, 3, SECOND.stroke_width(2));
        chart.draw_series(dotted).map_err(err)?;
    }
    Ok(())
}

/// The colour of the measurement cursors A and B (the hover cursor is [`CURSOR`]'s).
pub(crate) const MEASURE: RGBColor = RGBColor(40, 40, 40);

/// Cursor A as a solid line and B as a dashed one across a time panel of height `y`.
pub(crate) fn measurement_cursors<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    [a, b]: [Option<f64>; 2],
    y: Range<f64>,
) -> Result<(), PlotError> {
    if let Some(a) = a {
        let line = [(a, y.start), (a, y.end)];
        chart
            .draw_series(LineSeries::new(line, MEASURE.stroke_width(1)))
            .map_err(err)?;
    }
    if let Some(b) = b {
        let line = [(b, y.start), (b, y.end)];
        let dashed = DashedLineSeries::new(line, 6, 4, MEASURE.stroke_width(1));
        chart.draw_series(dashed).map_err(err)?;
    }
    Ok(())
}

/// Whether `before` is of the same log as `now`: the same time axis.
fn same_log(now: &Analysis, before: &Analysis) -> bool {
    now.time_s.len() == before.time_s.len()
        && now.time_s.first() == before.time_s.first()
        && now.time_s.last() == before.time_s.last()
}

/// Draws the figure of the `plotted` wheel (or the four overlaid, a colour each) over the time range `view`; with a `cursor` time, a cursor line on the
/// time panels, and the μ-s plane shows only the window [cursor − T, cursor] with the road
/// recognised at the cursor drawn thick.
pub fn draw_identification<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    analysis: &Analysis,
    plotted: Plotted,
    view: (f64, f64),
    cursor: Option<f64>,
) -> Result<(), PlotError> {
    draw_identification_over(root, analysis, plotted, view, cursor, Overlay::default())
}

/// [`draw_identification`] with an [`Overlay`]: the measurement cursors and the
/// identification before the last edit.
pub fn draw_identification_over<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    analysis: &Analysis,
    plotted: Plotted,
    view: (f64, f64),
    cursor: Option<f64>,
    extra: Overlay<'_>,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let overlay = plotted == Plotted::AllFour;
    let shown = plotted.wheels();
    let width = root.dim_in_pixel().0;
    let left_width = width * TIME_PANELS_SHARE.0 / TIME_PANELS_SHARE.1;
    let (left, right) = root.split_horizontally(left_width);
    let panels = left.split_evenly((5, 1));
    let t = &analysis.time_s;
    // One set of pixel columns for every series on the time axis.
    let bins = Columns::new(t, view.0, view.1, left_width as usize);
    let decimate =
        |y: &[f64], index: &BlockIndex| runs(min_max_columns(t, |i| y[i], y.len(), index, &bins));
    // Alone, a wheel's series have their own colours; overlaid, each wheel has one.
    let colour = |w: Wheel, alone: RGBColor| {
        if overlay {
            WHEEL_COLOURS[w.index()]
        } else {
            alone
        }
    };
    let series = |w: Wheel| (&analysis.wheels[w.index()], analysis.block_indexes(w));
    let truth = |w: Wheel| analysis.truth.mu_max[w.index()].as_deref();

    // The y ranges from the block indexes: a redraw does not scan the whole log for them.
    let top = |index: &BlockIndex, y: &[f64]| index.max(|i| y[i]).unwrap_or(0.0);
    let (mut mu_top, mut v_top) = (0.2f64, 1.0f64);
    for &w in &shown {
        let (s, ix) = series(w);
        mu_top = mu_top
            .max(top(&ix[4], &s.mu_max))
            .max(top(&ix[5], truth(w).unwrap_or(&[])));
        v_top = v_top.max(top(&ix[6], &s.rim_speed_m_s));
    }
    let vx_index = &series(shown[0]).1[7];
    v_top = v_top.max(top(vx_index, &analysis.vehicle_speed_m_s)) * 1.05;
    mu_top *= 1.15;
    let x = view.0..view.1;
    let wheels_named = if overlay {
        " · fl black, fr brown, rl indigo, rr grey"
    } else {
        ""
    };

    let caption = format!("vehicle speed (grey) and rim speed ω·R [m/s]{wheels_named}");
    let mut speed = panel(&panels[0], Axes::over_time(&caption, x.clone(), 0.0..v_top))?;
    cursor_line(&mut speed, cursor, 0.0..v_top)?;
    measurement_cursors(&mut speed, extra.cursors, 0.0..v_top)?;
    lines(
        &mut speed,
        decimate(&analysis.vehicle_speed_m_s, vx_index),
        TRUTH.stroke_width(2),
    )?;
    let axes = Axes::over_time("slip ratio and identified s_op", x.clone(), 0.0..0.4);
    let mut slip = panel(&panels[1], axes)?;
    cursor_line(&mut slip, cursor, 0.0..0.4)?;
    measurement_cursors(&mut slip, extra.cursors, 0.0..0.4)?;
    let caption = "instantaneous |μ| = |Fx|/Fz; thick: a locked wheel's sliding μ";
    let axes = Axes::over_time(caption, x.clone(), 0.0..mu_top);
    let mut mu = panel(&panels[2], axes)?;
    cursor_line(&mut mu, cursor, 0.0..mu_top)?;
    measurement_cursors(&mut mu, extra.cursors, 0.0..mu_top)?;
    let axes = Axes {
        x_desc: "time [s]",
        ..Axes::over_time(
            "μmax, band; grey: true; dashed: before edit; shaded: untrusted",
            x.clone(),
            0.0..mu_top,
        )
    };
    let mut mu_max = panel(&panels[4], axes)?;
    for &w in &shown {
        let (s, ix) = series(w);
        let level = |i: usize| Trust::of(s.flags[i]) as u8 as f64;
        let points = min_max_columns(t, level, s.flags.len(), &ix[10], &bins);
        shade(&mut mu_max, &trust_spans(&points), 0.0..mu_top)?;
    }
    cursor_line(&mut mu_max, cursor, 0.0..mu_top)?;
    measurement_cursors(&mut mu_max, extra.cursors, 0.0..mu_top)?;
    let before = extra.before.filter(|b| same_log(analysis, b));
    let mut roads = Vec::new();
    for (k, &w) in shown.iter().enumerate() {
        let (s, ix) = series(w);
        lines(
            &mut speed,
            decimate(&s.rim_speed_m_s, &ix[6]),
            colour(w, ROAD_COLOURS[0]).stroke_width(1),
        )?;
        lines(
            &mut slip,
            decimate(&s.slip, &ix[0]),
            colour(w, ROAD_COLOURS[1]).stroke_width(1),
        )?;
        lines(
            &mut slip,
            decimate(&s.optimal_slip, &ix[1]),
            colour(w, ROAD_COLOURS[4]).stroke_width(2),
        )?;
        let abs_mu = runs(min_max_columns(
            t,
            |i| s.mu[i].abs(),
            s.mu.len(),
            &ix[2],
            &bins,
        ));
        lines(&mut mu, abs_mu, colour(w, ROAD_COLOURS[0]).stroke_width(1))?;
        lines(
            &mut mu,
            decimate(&s.mu_sliding, &ix[11]),
            colour(w, ROAD_COLOURS[4]).stroke_width(2),
        )?;
        if let Some(truth) = truth(w) {
            lines(&mut mu_max, decimate(truth, &ix[5]), TRUTH.stroke_width(1))?;
        }
        for (band, index) in [(&s.mu_max_lo, &ix[8]), (&s.mu_max_hi, &ix[9])] {
            lines(
                &mut mu_max,
                decimate(band, index),
                colour(w, ROAD_COLOURS[0]).stroke_width(1),
            )?;
        }
        if let Some(b) = before {
            let (old, old_ix) = (&b.wheels[w.index()], b.block_indexes(w));
            let style = colour(w, ROAD_COLOURS[0]).stroke_width(1);
            for run in decimate(&old.mu_max, &old_ix[4]) {
                let dashed = DashedLineSeries::new(run, 5, 4, style);
                mu_max.draw_series(dashed).map_err(err)?;
            }
        }
        lines(
            &mut mu_max,
            decimate(&s.mu_max, &ix[4]),
            colour(w, ROAD_COLOURS[0]).stroke_width(2),
        )?;
        // On top, so that a second log as good as this one still shows.
        if let Some(second) = &extra.second {
            draw_second(&mut mu_max, second, w, view, left_width as usize)?;
        }
        // Overlaid, the wheels' road lines sit side by side within each road's row.
        let offset = if overlay {
            (k as f64 - 1.5) * 0.15
        } else {
            0.0
        };
        roads.push((decimate(&s.road, &ix[3]), offset));
    }
    if let Some(second) = &extra.second {
        let label = format!("{}, shifted {:+.3} s", second.name, second.shift_s);
        legend(
            &mu_max,
            SeriesLabelPosition::UpperRight,
            &[(&label, Mark::Line(SECOND))],
        )?;
    }
    draw_roads(&panels[3], analysis, &roads, x, cursor)?;

    let samples = cursor.map_or(view, |c| (c - analysis.window_s, c));
    draw_mu_slip(&right, analysis, &shown, samples, mu_top, cursor)?;
    root.present().map_err(err)
}

/// A wheel's decimated road series (its drawable runs) and its row offset in the panel.
type RoadRows = (Vec<Vec<(f64, f64)>>, f64);

/// The recognised road as steps, one [`RoadRows`] per shown wheel.
fn draw_roads<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    analysis: &Analysis,
    roads_shown: &[RoadRows],
    x: Range<f64>,
    cursor: Option<f64>,
) -> Result<(), PlotError> {
    let roads = &analysis.roads;
    let n_roads = roads.len().max(1);
    let name = |y: &f64| {
        roads
            .get(y.round().max(0.0) as usize)
            .map(|r| r.name.clone())
            .unwrap_or_default()
    };
    let y = -0.5..(n_roads as f64 - 0.5);
    let axes = Axes {
        y_labels: n_roads.max(6),
        y_format: &name,
        ..Axes::over_time("recognised road", x, y)
    };
    let mut chart = panel(area, axes)?;
    cursor_line(&mut chart, cursor, -0.5..(n_roads as f64 - 0.5))?;
    for (road, offset) in roads_shown {
        for run in road {
            // One segment per stretch of the same road, in that road's colour.
            for stretch in run.chunk_by(|a, b| a.1 == b.1) {
                let colour = ROAD_COLOURS[stretch[0].1 as usize % ROAD_COLOURS.len()];
                let last = stretch[stretch.len() - 1].0;
                let end = run.iter().find(|p| p.0 > last).map_or(last, |p| p.0);
                let y = stretch[0].1 + offset;
                chart
                    .draw_series(LineSeries::new(
                        [(stretch[0].0, y), (end, y)],
                        colour.stroke_width(3),
                    ))
                    .map_err(err)?;
            }
        }
    }
    Ok(())
}

/// The (slip, |μ|) samples in `view` against each table road's curve (Fig. 7); the road
/// recognised at `cursor`, if any, drawn thick.
fn draw_mu_slip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    analysis: &Analysis,
    wheels: &[Wheel],
    view: (f64, f64),
    mu_top: f64,
    cursor: Option<f64>,
) -> Result<(), PlotError> {
    let first_wheel = wheels.first().copied().unwrap_or(Wheel::FrontLeft);
    let s = &analysis.wheels[first_wheel.index()];
    let highlighted = cursor
        .and_then(|c| analysis.sample_at(c))
        .and_then(|i| s.road.get(i))
        .filter(|r| !r.is_nan())
        .map(|&r| r as usize);
    // The samples in view of every shown wheel, thinned to MAX_SCATTER_POINTS by a stride
    // (no copy of the rest).
    let t = &analysis.time_s;
    let (first, end) = (
        t.partition_point(|&x| x < view.0),
        t.partition_point(|&x| x <= view.1),
    );
    let step = (wheels.len() * end.saturating_sub(first))
        .div_ceil(MAX_SCATTER_POINTS)
        .max(1);
    let points: Vec<(f64, f64)> = wheels
        .iter()
        .flat_map(|&w| {
            let s = &analysis.wheels[w.index()];
            let range = first..end.max(first).min(s.slip.len()).min(s.mu.len());
            range.step_by(step).map(move |i| (s.slip[i], s.mu[i].abs()))
        })
        .filter(|(slip, mu)| slip.is_finite() && mu.is_finite())
        .collect();
    let slip_top = points.iter().map(|p| p.0).fold(0.25, f64::max).min(1.0);
    // Room above the curves for the legend, which would cover snow's and ice's low
    // curves in the lower corner.
    let axes = Axes {
        x_desc: "slip ratio",
        y_desc: "|μ|",
        y_label_width: 56,
        ..Axes::over_time(
            "μ-s samples and table curves",
            0.0..slip_top,
            0.0..mu_top * 1.45,
        )
    };
    let mut chart = panel(area, axes)?;
    for (j, road) in analysis.roads.iter().enumerate() {
        let colour = ROAD_COLOURS[j % ROAD_COLOURS.len()];
        let width = if highlighted == Some(j) { 5 } else { 2 };
        let curve = (0..=200).map(|i| {
            let slip = slip_top * i as f64 / 200.0;
            (slip, road.mu(slip))
        });
        chart
            .draw_series(LineSeries::new(curve, colour.stroke_width(width)))
            .map_err(err)?;
    }
    // One dot per pixel: a dot drawn again on the same pixel changes nothing on screen,
    // and keeps an SVG report small.
    let mut drawn = std::collections::HashSet::new();
    let distinct: Vec<(f64, f64)> = points
        .into_iter()
        .filter(|p| drawn.insert(chart.backend_coord(p)))
        .collect();
    chart
        .draw_series(
            distinct
                .into_iter()
                .map(|p| Circle::new(p, 1, TRUTH.filled())),
        )
        .map_err(err)?;
    let rows: Vec<(&str, Mark)> = (analysis.roads.iter().enumerate())
        .map(|(j, road)| {
            (
                road.name.as_str(),
                Mark::Line(ROAD_COLOURS[j % ROAD_COLOURS.len()]),
            )
        })
        .collect();
    legend(&chart, SeriesLabelPosition::UpperRight, &rows)
}

/// What a legend row shows left of its label.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mark {
    /// A line in that colour, as a curve is drawn.
    Line(RGBColor),
    /// A filled dot of that radius.
    Dot(RGBColor, i32),
    /// A ring of that radius.
    Ring(RGBColor, i32),
}

/// The legend box every plot draws, in the `corner` of the chart's plotting area: one row
/// per `(label, mark)`, laid out by [`legend_layout`]. Drawn here rather than by plotters
/// because its labels are measured through the backend (`estimate_text_size`): plotters'
/// own legend measures them by the font, which in the browser is a forced layout of the
/// whole page per label (`web/src/canvas.rs` measures on the canvas instead).
pub(crate) fn legend<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    corner: SeriesLabelPosition,
    rows: &[(&str, Mark)],
) -> Result<(), PlotError> {
    let area = chart.plotting_area().strip_coord_spec();
    let font: TextStyle = LEGEND_FONT.into();
    let sizes = rows
        .iter()
        .map(|(label, _)| area.estimate_text_size(label, &font))
        .collect::<Result<Vec<_>, _>>()
        .map_err(err)?;
    let layout = legend_layout(&sizes, area.dim_in_pixel(), corner);
    area.draw(&Rectangle::new(layout.frame, WHITE.mix(0.8).filled()))
        .and_then(|()| area.draw(&Rectangle::new(layout.frame, TRUTH)))
        .map_err(err)?;
    for ((label, mark), &(top, middle)) in rows.iter().zip(&layout.rows) {
        let (mx, my) = (layout.mark_x, middle);
        let drawn = match *mark {
            Mark::Line(c) => area.draw(&PathElement::new(
                vec![(mx, my), (mx + 14, my)],
                c.stroke_width(2),
            )),
            Mark::Dot(c, r) => area.draw(&Circle::new((mx + 8, my), r, c.filled())),
            Mark::Ring(c, r) => area.draw(&Circle::new((mx + 8, my), r, c.stroke_width(2))),
        };
        drawn
            .and_then(|()| area.draw_text(label, &font.color(&BLACK), (layout.text_x, top)))
            .map_err(err)?;
    }
    Ok(())
}

const LEGEND_FONT: (&str, u32) = ("sans-serif", 11);

/// Where a legend's parts go, in the plotting area's pixels.
#[derive(Debug, Clone, PartialEq)]
struct LegendLayout {
    frame: [(i32, i32); 2],
    /// Per row: the top of its label and the middle of its mark.
    rows: Vec<(i32, i32)>,
    mark_x: i32,
    text_x: i32,
}

/// The layout of plotters' series labels for labels of `sizes` (width, height) in an area
/// of `area` pixels: 10 px margins, 30 px for the mark, rows 1.25 font sizes apart, the
/// frame 5 px from the `corner`'s edges (any but the four corners: lower right).
fn legend_layout(
    sizes: &[(u32, u32)],
    area: (u32, u32),
    corner: SeriesLabelPosition,
) -> LegendLayout {
    const MARGIN: i32 = 10;
    const MARK_WIDTH: i32 = 30;
    const INSET: i32 = 5;
    let line_height = 1.25 * f64::from(LEGEND_FONT.1);
    let row_y = |k: usize| (k as f64 * line_height).round() as i32;
    let text_width = sizes.iter().map(|&(w, _)| w as i32).max().unwrap_or(0);
    let text_height = (sizes.iter().enumerate())
        .map(|(k, &(_, h))| row_y(k) + h as i32)
        .max()
        .unwrap_or(0);
    let (w, h) = (
        text_width + MARK_WIDTH + 2 * MARGIN,
        text_height + 2 * MARGIN,
    );
    use SeriesLabelPosition::{LowerLeft, UpperLeft, UpperRight};
    let x = match corner {
        UpperLeft | LowerLeft => INSET,
        _ => area.0 as i32 - w - INSET,
    };
    let y = match corner {
        UpperLeft | UpperRight => INSET,
        _ => area.1 as i32 - h - INSET,
    };
    let rows = (sizes.iter().enumerate())
        .map(|(k, &(_, text_h))| {
            let top = y + MARGIN + row_y(k);
            (top, top + text_h as i32 / 2)
        })
        .collect();
    LegendLayout {
        frame: [(x, y), (x + w, y + h)],
        rows,
        mark_x: x + MARGIN,
        text_x: x + MARGIN + MARK_WIDTH,
    }
}

/// The same plot as an SVG document.
pub fn identification_svg(
    analysis: &Analysis,
    plotted: Plotted,
    size: (u32, u32),
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_identification(&root, analysis, plotted, full_range(analysis), None)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two labels, 50 and 80 px wide and 13 px high, in a 400 × 300 px area. By hand: the
    /// frame is 80 + 30 + 2·10 = 130 px wide and round(1.25·11) + 13 + 2·10 = 47 px high,
    /// 5 px from the corner's edges; the rows' tops 10 and 10 + 14 px below its top, their
    /// marks' middles 6 px lower; marks 10 px, labels 40 px right of its left edge.
    #[test]
    fn a_legend_is_laid_out_as_plotters_lays_out_series_labels() {
        let sizes = [(50, 13), (80, 13)];
        let lower_right = legend_layout(&sizes, (400, 300), SeriesLabelPosition::LowerRight);
        assert_eq!(
            lower_right,
            LegendLayout {
                frame: [(265, 248), (395, 295)],
                rows: vec![(258, 264), (272, 278)],
                mark_x: 275,
                text_x: 305,
            }
        );
        let upper_left = legend_layout(&sizes, (400, 300), SeriesLabelPosition::UpperLeft);
        assert_eq!(upper_left.frame, [(5, 5), (135, 52)]);
        assert_eq!(upper_left.rows, vec![(15, 21), (29, 35)]);
        let upper_right = legend_layout(&sizes, (400, 300), SeriesLabelPosition::UpperRight);
        assert_eq!(upper_right.frame, [(265, 5), (395, 52)]);
        // No rows: an empty frame of margins alone.
        let empty = legend_layout(&[], (400, 300), SeriesLabelPosition::LowerRight);
        assert_eq!(
            (empty.frame, empty.rows.len()),
            ([(345, 275), (395, 295)], 0)
        );
    }

    /// The μ-s plane's legend names every road of the table, once.
    #[test]
    fn the_legend_names_each_road() {
        let sim = roadid_sim::simulate(
            &roadid_sim::scenario("paper-joint-braking").unwrap(),
            roadid_sim::SimOptions::default(),
        );
        let analysis =
            crate::analyse(&sim.log, &sim.truth(), &roadid_core::Config::default()).unwrap();
        let svg =
            identification_svg(&analysis, Plotted::One(Wheel::FrontLeft), (1000, 800)).unwrap();
        for road in &analysis.roads {
            let text = format!(">\n{}\n</text>", road.name);
            // Once on the recognised-road axis, once in the legend.
            assert_eq!(svg.matches(&text).count(), 2, "{}", road.name);
        }
        // The μ axis is named; the legend sits in the upper corner, above every curve:
        // its frame ends higher (a smaller y) than the highest curve's top on screen.
        assert_eq!(svg.matches(">\n|μ|\n</text>").count(), 1);
        let legend_rows: Vec<f64> = (analysis.roads.iter())
            .filter_map(|r| {
                let at = svg.rfind(&format!(">\n{}\n</text>", r.name))?;
                let tag = &svg[svg[..at].rfind("<text")?..at];
                let y = tag.split("y=\"").nth(1)?.split('"').next()?;
                y.parse().ok()
            })
            .collect();
        let lowest_row = legend_rows.iter().copied().fold(f64::MIN, f64::max);
        let top_of_curves = svg
            .split("<polyline")
            .skip(1)
            .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
            // The table's curves: 201 points each.
            .filter(|points| points.split_whitespace().count() == 201)
            .flat_map(|points| {
                (points.split_whitespace())
                    .filter_map(|xy| xy.split(',').nth(1)?.parse::<f64>().ok())
            })
            .fold(f64::MAX, f64::min);
        assert_eq!(legend_rows.len(), analysis.roads.len());
        assert!(top_of_curves < f64::MAX, "the curves are found");
        assert!(
            lowest_row < top_of_curves,
            "legend {lowest_row} vs curves {top_of_curves}"
        );
    }

    #[test]
    fn pixels_map_to_times_over_the_time_axis_only() {
        // 1200 px wide: time panels 800 px, axis from 116 to 794 px.
        let view = (2.0, 4.0);
        assert_eq!(time_at_pixel(1200, view, 116.0), Some(2.0));
        assert_eq!(time_at_pixel(1200, view, 794.0), Some(4.0));
        assert_eq!(time_at_pixel(1200, view, 455.0), Some(3.0));
        assert_eq!(time_at_pixel(1200, view, 100.0), None, "over the y labels");
        assert_eq!(time_at_pixel(1200, view, 900.0), None, "over the μ-s plane");
    }

    /// Every text of the figure is at least 11 px (the legend's; tick labels 12 px) at
    /// any size: plotters' default tick labels are 12 % of the panel's height. Its SVG
    /// backend writes a size as `size / 1.24` (plotters-svg 0.3's `draw_text`).
    #[test]
    fn text_keeps_its_size_on_a_small_figure() {
        let sim = roadid_sim::simulate(
            &roadid_sim::scenario("paper-braking").unwrap(),
            roadid_sim::SimOptions::default(),
        );
        let a = crate::analyse(&sim.log, &sim.truth(), &roadid_core::Config::default()).unwrap();
        let svg = identification_svg(&a, Plotted::One(Wheel::FrontLeft), (670, 536)).unwrap();
        let sizes: Vec<f64> = svg
            .split("font-size=\"")
            .skip(1)
            .filter_map(|rest| rest.split('"').next()?.parse().ok())
            .collect();
        assert!(sizes.len() > 20, "{} texts", sizes.len());
        let smallest = sizes.iter().copied().fold(f64::INFINITY, f64::min) * 1.24;
        assert!(smallest >= 11.0 - 1e-9, "smallest text {smallest} px");
    }

    #[test]
    fn all_four_wheels_overlay_in_one_figure() {
        let sim = roadid_sim::simulate(
            &roadid_sim::scenario("split-mu-braking").unwrap(),
            roadid_sim::SimOptions::default(),
        );
        let a = crate::analyse(&sim.log, &sim.truth(), &roadid_core::Config::default()).unwrap();
        let lines = |svg: &str| svg.matches("<polyline").count();
        let one = identification_svg(&a, Plotted::One(Wheel::FrontLeft), (1000, 860)).unwrap();
        let all = identification_svg(&a, Plotted::AllFour, (1000, 860)).unwrap();
        assert!(
            lines(&all) > lines(&one),
            "{} vs {}",
            lines(&all),
            lines(&one)
        );
        assert!(all.contains("fl black, fr brown, rl indigo, rr grey"));
        assert!(!one.contains("fl black"));
    }

    /// With an overlay: the measurement cursors on the four time panels (A a line, B
    /// dashes, in their own colour), and the identification before an edit dashed in the
    /// μmax panel, but only when it is of the same log.
    #[test]
    fn the_overlay_draws_the_cursors_and_the_identification_before() {
        let sim = roadid_sim::simulate(
            &roadid_sim::scenario("snow-braking").unwrap(),
            roadid_sim::SimOptions::default(),
        );
        let config = roadid_core::Config::default();
        let now = crate::analyse(&sim.log, &sim.truth(), &config).unwrap();
        let mut edited = config.clone();
        edited.estimator.window_s = 0.4;
        let before = crate::analyse(&sim.log, &sim.truth(), &edited).unwrap();
        let other_sim = roadid_sim::simulate(
            &roadid_sim::scenario("ice-braking").unwrap(),
            roadid_sim::SimOptions::default(),
        );
        let other = crate::analyse(&other_sim.log, &other_sim.truth(), &config).unwrap();
        let draw = |extra: Overlay<'_>| {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (1000, 860)).into_drawing_area();
                let plotted = Plotted::One(Wheel::FrontLeft);
                draw_identification_over(&root, &now, plotted, full_range(&now), None, extra)
                    .unwrap();
            }
            svg
        };
        let plain = draw(Overlay::default());
        let t = &now.time_s;
        let cursors = [Some(t[t.len() / 4]), Some(t[t.len() / 2])];
        let with_cursors = draw(Overlay {
            cursors,
            ..Overlay::default()
        });
        let measure = |svg: &str| svg.matches("#282828").count();
        assert_eq!(measure(&plain), 0);
        assert!(
            measure(&with_cursors) >= 4 * (1 + 2),
            "{}",
            measure(&with_cursors)
        );
        // The dashed μmax adds its dashes (segments) to the plot; another log's adds none.
        let segments = |svg: &str| svg.matches("<polyline").count() + svg.matches("<line").count();
        let dashed = draw(Overlay {
            before: Some(&before),
            ..Overlay::default()
        });
        assert!(
            segments(&dashed) > segments(&plain) + 10,
            "{} vs {}",
            segments(&dashed),
            segments(&plain)
        );
        let elsewhere = draw(Overlay {
            before: Some(&other),
            ..Overlay::default()
        });
        assert_eq!(segments(&elsewhere), segments(&plain));
        // A second log: its μmax dotted in its own colour, and a legend naming it; shifted
        // out of the view, only the legend's mark is left.
        let second = |shift_s| {
            draw(Overlay {
                second: Some(SecondLog {
                    analysis: &other,
                    shift_s,
                    name: "lap 2",
                }),
                ..Overlay::default()
            })
        };
        let purple = |svg: &str| svg.matches("#7570B3").count();
        let (over, away) = (second(0.0), second(1e4));
        assert_eq!(purple(&plain), 0);
        assert!(purple(&over) > 10, "{}", purple(&over));
        assert!(over.contains("lap 2, shifted +0.000 s"));
        assert_eq!(purple(&away), 1, "the legend's line only");
    }

    #[test]
    fn trust_spans_join_equal_levels_and_skip_ordinary_ones() {
        let points = [
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (3.0, 2.0),
            (4.0, 0.0),
            (5.0, 1.0),
            (6.0, 0.0),
        ];
        assert_eq!(
            trust_spans(&points),
            [(1.0, 3.0, 1), (3.0, 4.0, 2), (5.0, 6.0, 1)]
        );
        assert!(trust_spans(&[(0.0, 0.0), (1.0, 0.0)]).is_empty());
    }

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
