//! A redraw of the plot after a zoom, on a `<canvas>` in headless Chromium, for a
//! million-sample log (1000 s at 1 kHz): the cost of one frame of zooming or panning.
//! Issue 6's bound is 16 ms. Run with `scripts/bench.sh`.
#![cfg(target_arch = "wasm32")]

use std::time::Duration;

use plotters::prelude::IntoDrawingArea;
use plotters_canvas::CanvasBackend;
use roadid_core::Config;
use roadid_report::downsample::BlockIndex;
use roadid_web::browser::canvas::Canvas;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::{wasm_bindgen_bench, wasm_bindgen_test_configure, Criterion};

wasm_bindgen_test_configure!(run_in_browser);

/// The core benchmark's log generator (braking on wet asphalt), shared, not copied.
#[allow(dead_code)]
#[path = "../../crates/core/benches/common/mod.rs"]
mod common;

#[wasm_bindgen_bench]
fn redraw_after_zoom(c: &mut Criterion) {
    // The same plot of a 10 000-sample log: the drawing's fixed cost (axes, labels, canvas),
    // beside which the million-sample figure shows what the samples themselves cost.
    // The page's backend (text measured on the canvas) and, side by side, plotters-canvas's
    // own (text measured by a forced layout of the page per label).
    for (samples, name, backend) in [
        (
            10_000,
            "plot/redraw 10k samples after a zoom (wasm)",
            Backend::Page,
        ),
        (
            1_000_000,
            "plot/redraw 1M samples after a zoom (wasm)",
            Backend::Page,
        ),
        (
            1_000_000,
            "plot/redraw 1M samples after a zoom, plotters' text measurement (wasm)",
            Backend::Plotters,
        ),
    ] {
        redraw(c, samples, name, backend);
    }
}

/// What the page computes from one wheel's new result before the plot and the metrics show
/// it, on a 10-minute 1 kHz log: the plotted series' block indexes and the wheel's metrics.
#[wasm_bindgen_bench]
fn derive_one_wheel(c: &mut Criterion) {
    let log = common::synthetic_log(600.0, 1000.0);
    let mut analysis = roadid_report::analyse(&log, &Default::default(), &Config::default())
        .expect("valid configuration");
    *c = std::mem::take(c)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    c.bench_function(
        "plot/block indexes of one wheel, 600k samples (wasm)",
        |b| {
            b.iter(|| {
                analysis.derived = Default::default();
                analysis.block_indexes(roadid_core::Wheel::FrontLeft)[0]
                    .max(|i| analysis.wheels[0].slip[i])
            })
        },
    );
    // The same seven series (the log has no truth) through the one-pass reference, side
    // by side.
    let s = &analysis.wheels[0];
    let columns: [&[f64]; 6] = [
        &s.slip,
        &s.optimal_slip,
        &s.road,
        &s.mu_max,
        &s.rim_speed_m_s,
        &analysis.vehicle_speed_m_s,
    ];
    c.bench_function("plot/block indexes one pass, 600k samples (wasm)", |b| {
        b.iter(|| {
            let mu = BlockIndex::one_pass(s.mu.len(), |i| s.mu[i].abs());
            let rest = columns.map(|y| BlockIndex::one_pass(y.len(), |i| y[i]));
            (
                mu.max(|i| s.mu[i].abs()),
                rest.map(|index| index.max(|i| s.slip[i])),
            )
        })
    });
    c.bench_function("plot/metrics of one wheel, 600k samples (wasm)", |b| {
        b.iter(|| roadid_report::metrics(&analysis, roadid_core::Wheel::FrontLeft).switches)
    });
}

#[derive(Clone, Copy)]
enum Backend {
    /// `roadid_web::browser::canvas::Canvas`, as the page draws.
    Page,
    /// `plotters_canvas::CanvasBackend` alone.
    Plotters,
}

fn redraw(c: &mut Criterion, samples: usize, name: &str, backend: Backend) {
    let log = common::synthetic_log(samples as f64 * 1e-3, 1000.0);
    let analysis = roadid_report::analyse(&log, &Default::default(), &Config::default())
        .expect("valid configuration");
    let length_s = samples as f64 * 1e-3;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .expect("document");
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .expect("canvas")
        .unchecked_into();
    canvas.set_width(1000);
    canvas.set_height(800);
    document
        .body()
        .expect("body")
        .append_child(&canvas)
        .expect("attached");
    *c = std::mem::take(c)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let mut zoom = 0usize;
    c.bench_function(name, |b| {
        b.iter(|| {
            // A different window each time, 10 % to 80 % of the log wide, as zooming gives.
            zoom = (zoom + 1) % 8;
            let start = 0.05 * zoom as f64 * length_s;
            let view = (start, start + 0.1 * (zoom + 1) as f64 * length_s);
            let cursor = Some(view.0 + 0.01 * length_s);
            match backend {
                Backend::Page => {
                    let root = Canvas::new(canvas.clone())
                        .expect("canvas")
                        .into_drawing_area();
                    roadid_report::draw_identification(
                        &root,
                        &analysis,
                        roadid_report::plot::Plotted::One(roadid_core::Wheel::FrontLeft),
                        view,
                        cursor,
                    )
                }
                Backend::Plotters => {
                    let root = CanvasBackend::with_canvas_object(canvas.clone())
                        .expect("backend")
                        .into_drawing_area();
                    roadid_report::draw_identification(
                        &root,
                        &analysis,
                        roadid_report::plot::Plotted::One(roadid_core::Wheel::FrontLeft),
                        view,
                        cursor,
                    )
                }
            }
        })
    });
}
