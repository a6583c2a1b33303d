//! The workbench mounted in headless Chromium: drive the components and check the DOM.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen::JsCast;
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{Document, HtmlInputElement};

wasm_bindgen_test_configure!(run_in_browser);

fn document() -> Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a document")
}

/// Lets Leptos run its effects (they are scheduled, not synchronous).
async fn settle() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .expect("window")
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, 50)
            .expect("timer");
    });
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .expect("timer fired");
}

fn texts(selector: &str) -> Vec<String> {
    let nodes = document().query_selector_all(selector).expect("selector");
    (0..nodes.length())
        .filter_map(|i| nodes.item(i))
        .filter_map(|n| n.text_content())
        .collect()
}

/// Sets an input's value and fires `event` on it, as the page would see it.
fn fill(id: &str, value: &str, event: &str) {
    let input: HtmlInputElement = document()
        .get_element_by_id(id)
        .expect(id)
        .dyn_into()
        .expect("an input");
    input.set_value(value);
    input
        .dispatch_event(&web_sys::Event::new(event).expect("event"))
        .expect("dispatch");
}

/// A typed value committed (`change`, as on Enter or leaving the field).
fn set_input(id: &str, value: &str) {
    fill(id, value, "change");
}

fn cell(selector: &str) -> String {
    texts(selector).into_iter().next().unwrap_or_default()
}

#[wasm_bindgen_test]
async fn demo_then_edits() {
    // A fresh start: no configuration kept from an earlier run.
    web_sys::window()
        .and_then(|w| w.local_storage().ok().flatten())
        .map(|s| s.clear());
    roadid_web::mount_on_main_thread();
    settle().await;
    the_demo_is_identified_and_drawn().await;
    an_invalid_lambda_keeps_the_result().await;
    a_high_minimum_slip_identifies_nothing().await;
    the_metrics_and_the_road_table_follow_edits().await;
    an_invalid_c1_changes_nothing().await;
    the_configuration_is_stored_and_undone().await;
    a_named_set_round_trips().await;
    a_replay_ends_where_the_batch_did().await;
    the_plot_zooms_and_reads_out_at_the_cursor().await;
}

async fn the_demo_is_identified_and_drawn() {
    assert_eq!(
        texts("#results tbody td.road"),
        ["snow"; 4],
        "the demo's identification"
    );
    let plot = document().get_element_by_id("plot").expect("canvas");
    assert_eq!(plot.get_attribute("data-drawn").as_deref(), Some("true"));
}

async fn an_invalid_lambda_keeps_the_result() {
    // An invalid λ: its reason beside it, the input flagged, the old result kept.
    set_input("forgetting-factor", "1.5");
    settle().await;
    let reason = (document().get_element_by_id("forgetting-factor-error")).expect("its reason");
    assert!(!reason.has_attribute("hidden"));
    assert_eq!(
        reason.text_content().unwrap_or_default(),
        "forgetting factor λ: 1.5 is outside (0, 1]"
    );
    assert_eq!(texts("#results tbody td.road"), ["snow"; 4]);
}

async fn a_high_minimum_slip_identifies_nothing() {
    // A minimum slip above every slip in the log: nothing is ever identified.
    set_input("forgetting-factor", "0.98");
    set_input("min-slip", "0.5");
    settle().await;
    assert!(document()
        .get_element_by_id("error")
        .expect("error box")
        .has_attribute("hidden"));
    assert_eq!(texts("#results tbody td.road"), ["not identified"; 4]);

    // Metrics, now and before the last edit (min_slip 0.5 identified nothing).
    assert!(
        metric_row("identified").starts_with("identified0 %"),
        "{}",
        metric_row("identified")
    );
}

async fn the_metrics_and_the_road_table_follow_edits() {
    // Back to a working threshold, then the road table: snow's c1 raised from 0.195 to
    // 0.6 moves its derived μmax, and the demo's last road is no longer snow.
    set_input("min-slip", "0.03");
    settle().await;
    assert_eq!(texts("#results tbody td.road"), ["snow"; 4]);
    // Now most of the log is identified (the same figure as the result table's), before
    // the edit none of it; the joint braking's road changes are followed.
    let now = cell("#metrics tbody tr:first-child td.now");
    assert_eq!(now, texts("#results tbody tr:first-child td")[3]);
    assert!(
        now.trim_end_matches(" %").parse::<f64>().unwrap_or(0.0) > 90.0,
        "{now}"
    );
    assert_eq!(cell("#metrics tbody tr:first-child td.before"), "0 %");
    let latency = metric_row("latency after each road change");
    assert!(
        latency.contains("wet asphalt at") && latency.contains("snow at"),
        "{latency}"
    );
    assert_eq!(cell("#roads tr[data-road='1'] td.mu-max"), "0.190");
    set_input("road-1-c1", "0.6");
    settle().await;
    assert_eq!(cell("#roads tr[data-road='1'] td.mu-max"), "0.595");
    assert!(
        texts("#results tbody td.road").iter().all(|r| r != "snow"),
        "{:?}",
        texts("#results tbody td.road")
    );
}

async fn an_invalid_c1_changes_nothing() {
    // An invalid c1: beside it, the road as the table counts it and its range; nothing
    // changes.
    let before = texts("#results tbody td.road");
    set_input("road-1-c1", "-1");
    settle().await;
    let reason = (document().get_element_by_id("road-1-c1-error")).expect("its reason");
    let message = reason.text_content().unwrap_or_default();
    assert!(
        message.starts_with("road 2 c1: -1 is outside (0, 5]"),
        "{message}"
    );
    assert_eq!(texts("#results tbody td.road"), before);
    assert_eq!(cell("#roads tr[data-road='1'] td.mu-max"), "0.595");
}

async fn the_configuration_is_stored_and_undone() {
    // The configuration is kept for the next visit.
    let stored = web_sys::window()
        .and_then(|w| w.local_storage().ok().flatten())
        .and_then(|s| {
            s.get_item(roadid_web::domain::parameters::STORAGE_KEY)
                .ok()
                .flatten()
        })
        .unwrap_or_default();
    assert!(stored.contains("\"c1\": 0.6"), "{stored}");

    // Undo brings back snow's c1 of 0.195 (and the demo's snow), redo the 0.6 again.
    click("undo");
    settle().await;
    assert_eq!(cell("#roads tr[data-road='1'] td.mu-max"), "0.190");
    assert_eq!(texts("#results tbody td.road"), ["snow"; 4]);
    click("redo");
    settle().await;
    assert_eq!(cell("#roads tr[data-road='1'] td.mu-max"), "0.595");
    // Undo also restores an estimator input's text.
    click("undo");
    click("undo");
    settle().await;
    let input: HtmlInputElement = document()
        .get_element_by_id("min-slip")
        .expect("min-slip")
        .dyn_into()
        .expect("input");
    assert_eq!(input.value(), "0.5");
}

async fn a_named_set_round_trips() {
    // A named parameter set: saved, the window changed, then loaded back.
    let window_before = value_of("window");
    set_text("set-name", "wet tests");
    click("save-set");
    settle().await;
    assert!(
        texts("#sets option").contains(&"wet tests".to_string()),
        "{:?}",
        texts("#sets option")
    );
    set_input("window", "0.7");
    settle().await;
    assert_eq!(value_of("window"), "0.7");
    let select: web_sys::HtmlSelectElement = document()
        .get_element_by_id("sets")
        .expect("sets")
        .dyn_into()
        .expect("select");
    select.set_value("wet tests");
    select
        .dispatch_event(&web_sys::Event::new("change").expect("event"))
        .expect("dispatch");
    click("load-set");
    settle().await;
    assert_eq!(value_of("window"), window_before);
    click("delete-set");
    settle().await;
    assert!(!texts("#sets option").contains(&"wet tests".to_string()));
}

async fn a_replay_ends_where_the_batch_did() {
    // A replay as fast as it goes: the streaming estimator ends where the batch run did.
    let batch = texts("#results tbody td.road");
    let speed: web_sys::HtmlSelectElement = document()
        .get_element_by_id("replay-speed")
        .expect("speed")
        .dyn_into()
        .expect("select");
    speed.set_value("max");
    speed
        .dispatch_event(&web_sys::Event::new("change").expect("event"))
        .expect("dispatch");
    click("replay-play");
    let replay = document().get_element_by_id("replay").expect("replay");
    for _ in 0..100 {
        settle().await;
        if replay.get_attribute("data-status").as_deref() == Some("done") {
            break;
        }
    }
    assert_eq!(replay.get_attribute("data-status").as_deref(), Some("done"));
    assert_eq!(texts("#results tbody td.road"), batch);
}

/// The metrics table's row that starts with `label`, as text.
fn metric_row(label: &str) -> String {
    let rows = texts("#metrics tbody tr");
    rows.into_iter()
        .find(|r| r.starts_with(label))
        .unwrap_or_default()
}

fn value_of(id: &str) -> String {
    let input: HtmlInputElement = document()
        .get_element_by_id(id)
        .expect(id)
        .dyn_into()
        .expect("an input");
    input.value()
}

/// Typing into a text input (an `input` event, as a keyboard would give).
fn set_text(id: &str, value: &str) {
    fill(id, value, "input");
}

fn click(id: &str) {
    let button: web_sys::HtmlElement = document()
        .get_element_by_id(id)
        .expect(id)
        .dyn_into()
        .expect("an element");
    button.click();
}

/// Mouse wheel over the time panels zooms about the pointer; the cursor read-out follows
/// the pointer; double-click resets. (Part of `demo_then_edits`: one app per page.)
async fn the_plot_zooms_and_reads_out_at_the_cursor() {
    settle().await;
    let canvas = document().get_element_by_id("plot").expect("canvas");
    let full = canvas.get_attribute("data-view").unwrap_or_default();
    let rect = canvas.get_bounding_client_rect();
    // Canvas pixel 400 of 1000: over the time axis (116 to 660 px).
    let x = rect.left() + rect.width() * 0.4;
    let y = rect.top() + rect.height() * 0.3;
    let init = web_sys::WheelEventInit::new();
    init.set_client_x(x as i32);
    init.set_client_y(y as i32);
    init.set_delta_y(-100.0);
    init.set_cancelable(true);
    let wheel = web_sys::WheelEvent::new_with_event_init_dict("wheel", &init).expect("event");
    canvas.dispatch_event(&wheel).expect("dispatch");
    settle().await;
    let zoomed = canvas.get_attribute("data-view").unwrap_or_default();
    let span = |v: &str| {
        let p: Vec<f64> = v.split(' ').filter_map(|x| x.parse().ok()).collect();
        p.get(1).zip(p.first()).map_or(0.0, |(b, a)| b - a)
    };
    assert!(
        (span(&zoomed) - 0.8 * span(&full)).abs() < 1e-3,
        "{full} → {zoomed}"
    );

    let init = web_sys::MouseEventInit::new();
    init.set_client_x(x as i32);
    init.set_client_y(y as i32);
    let moved =
        web_sys::MouseEvent::new_with_mouse_event_init_dict("mousemove", &init).expect("event");
    canvas.dispatch_event(&moved).expect("dispatch");
    settle().await;
    let readout = cell("#readout");
    assert!(
        readout.starts_with("t ") && readout.contains("road "),
        "{readout}"
    );

    let double = web_sys::MouseEvent::new("dblclick").expect("event");
    canvas.dispatch_event(&double).expect("dispatch");
    settle().await;
    assert_eq!(canvas.get_attribute("data-view").unwrap_or_default(), full);
}

/// What `heap::warm` relies on: memory the heap grew by and freed again is reused, so a
/// run's columns allocated after it grow the memory no further.
#[wasm_bindgen_test]
fn a_warmed_heap_takes_a_runs_columns_without_growing() {
    use roadid_web::browser::heap;
    use std::arch::wasm32::memory_size;
    let bytes = 8 * heap::CHUNK_BYTES;
    let mut held = Vec::with_capacity(bytes);
    let mut steps = 1;
    while !heap::commit_chunk(&mut held, bytes) {
        steps += 1;
    }
    assert_eq!((held.len(), steps), (bytes, 8));
    drop(held);
    let warmed = memory_size(0);
    // 26 columns of a 10-minute 1 kHz log (4.8 MB each, 125 MB) in the 128 MB freed.
    let columns: Vec<Vec<f64>> = (0..26).map(|_| vec![1.0; 600_000]).collect();
    assert_eq!(memory_size(0), warmed, "wasm pages after the columns");
    assert_eq!(std::hint::black_box(columns).len(), 26);
}

/// A canvas of the plot's size, attached to the page.
fn attached_canvas() -> web_sys::HtmlCanvasElement {
    let canvas: web_sys::HtmlCanvasElement = document()
        .create_element("canvas")
        .expect("canvas")
        .unchecked_into();
    canvas.set_width(1000);
    canvas.set_height(800);
    document()
        .body()
        .expect("body")
        .append_child(&canvas)
        .expect("attached");
    canvas
}

/// The page's canvas measures a label as plotters' own measurement (a `<span>` laid out in
/// the page) does, to a pixel or two: the plots' layout does not change with the backend.
#[wasm_bindgen_test]
fn the_canvas_measures_text_as_the_page_lays_it_out() {
    use plotters::prelude::*;
    use plotters::style::IntoFont;
    let canvas = roadid_web::browser::canvas::Canvas::new(attached_canvas()).expect("a 2D canvas");
    for (text, size) in [
        ("μ-s samples and table curves", 14.0),
        ("dry asphalt", 11.0),
        ("0.25", 12.0),
        ("vehicle speed (grey) and rim speed ω·R [m/s]", 14.0),
    ] {
        let font = ("sans-serif", size).into_font();
        let by_layout = font.box_size(text).expect("laid out");
        let by_canvas = canvas
            .estimate_text_size(text, &TextStyle::from(font.clone()))
            .expect("measured");
        let (dw, dh) = (
            by_canvas.0.abs_diff(by_layout.0),
            by_canvas.1.abs_diff(by_layout.1),
        );
        assert!(
            dw <= 2 && dh <= 2,
            "{text:?} at {size} px: canvas {by_canvas:?}, layout {by_layout:?}"
        );
        assert!(by_canvas.0 > 0 && by_canvas.1 as f64 >= size);
    }
}

/// Drawing the plot on the page's canvas adds nothing to the page, not even for a moment:
/// no text is measured by laying out an element. The same plot through plotters-canvas's
/// backend alone does add some, which shows that the check can see them.
#[wasm_bindgen_test]
fn drawing_the_plot_adds_no_element_to_the_page() {
    use plotters::prelude::IntoDrawingArea;
    let sim = roadid_sim::simulate(
        &roadid_sim::scenario("paper-joint-braking").expect("a scenario"),
        roadid_sim::SimOptions::default(),
    );
    let analysis = roadid_report::analyse(&sim.log, &sim.truth(), &roadid_core::Config::default())
        .expect("valid configuration");
    let end = analysis.time_s.last().copied().unwrap_or(1.0);
    let canvas = attached_canvas();
    let observer =
        web_sys::MutationObserver::new(&js_sys::Function::new_no_args("")).expect("observer");
    let options = web_sys::MutationObserverInit::new();
    options.set_child_list(true);
    options.set_subtree(true);
    observer
        .observe_with_options(&document().body().expect("body"), &options)
        .expect("observing");
    let root = roadid_web::browser::canvas::Canvas::new(canvas.clone())
        .expect("a 2D canvas")
        .into_drawing_area();
    roadid_report::draw_identification(
        &root,
        &analysis,
        roadid_report::plot::Plotted::One(roadid_core::Wheel::FrontLeft),
        (0.0, end),
        Some(end / 2.0),
    )
    .expect("drawn");
    assert_eq!(
        observer.take_records().length(),
        0,
        "elements added or removed"
    );
    let root = plotters_canvas::CanvasBackend::with_canvas_object(canvas)
        .expect("a 2D canvas")
        .into_drawing_area();
    roadid_report::draw_identification(
        &root,
        &analysis,
        roadid_report::plot::Plotted::One(roadid_core::Wheel::FrontLeft),
        (0.0, end),
        Some(end / 2.0),
    )
    .expect("drawn");
    assert!(observer.take_records().length() > 0, "plotters' spans seen");
    observer.disconnect();
}
