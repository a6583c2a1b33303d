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

fn set_input(id: &str, value: &str) {
    let input: HtmlInputElement = document()
        .get_element_by_id(id)
        .expect(id)
        .dyn_into()
        .expect("an input");
    input.set_value(value);
    input
        .dispatch_event(&web_sys::Event::new("change").expect("event"))
        .expect("dispatch");
}

#[wasm_bindgen_test]
async fn demo_then_edits() {
    roadid_web::mount();
    settle().await;
    assert_eq!(
        texts("#results tbody td.road"),
        ["snow"; 4],
        "the demo's identification"
    );
    let plot = document().get_element_by_id("plot").expect("canvas");
    assert_eq!(plot.get_attribute("data-drawn").as_deref(), Some("true"));

    // An invalid λ: an inline error, the input flagged, the old result kept.
    set_input("forgetting-factor", "1.5");
    settle().await;
    let error = document().get_element_by_id("error").expect("error box");
    assert!(!error.has_attribute("hidden"));
    assert!(error
        .text_content()
        .unwrap_or_default()
        .contains("1.5 is outside"));
    assert_eq!(texts("#results tbody td.road"), ["snow"; 4]);

    // A minimum slip above every slip in the log: nothing is ever identified.
    set_input("forgetting-factor", "0.98");
    set_input("min-slip", "0.5");
    settle().await;
    assert!(document()
        .get_element_by_id("error")
        .expect("error box")
        .has_attribute("hidden"));
    assert_eq!(texts("#results tbody td.road"), ["not identified"; 4]);
}
