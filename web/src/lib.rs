//! The roadid workbench: a thin Leptos layer over the core, compiled to wasm.
//!
//! Four layers, each using only those before it:
//! - [`error`]: the page's errors.
//! - [`domain`]: plain Rust over the core, tested natively: the log, the edits, undo, the
//!   run model, the plot's view, the replay, the sweep's bookkeeping, share links.
//! - [`workers`]: where identification runs: the Web Worker pool, its messages and the
//!   worker's own program.
//! - [`browser`]: files, `localStorage`, downloads, the page's URL, the canvas backend
//!   and the heap.
//! - [`ui`]: the components, sharing the [`ui::workbench::Workbench`] context.
//!
//! [`mount`] starts the page.

pub mod browser;
pub mod domain;
pub mod error;
pub mod ui;
pub mod workers;

use workers::pool::{Analyser, WORKER_SCRIPT};

/// Mounts the workbench on `<body>`, identifying in Web Workers; a panic is logged to
/// the console.
pub fn mount() {
    mount_with(Analyser::workers(WORKER_SCRIPT, Analyser::worker_count()));
}

/// Mounts the workbench with the identification on the main thread (the page's tests,
/// which are served without the worker's script).
pub fn mount_on_main_thread() {
    mount_with(Analyser::MainThread);
}

fn mount_with(analyser: Analyser) {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(
        move || leptos::view! { <ui::app::App analyser=analyser.clone() /> },
    );
}
