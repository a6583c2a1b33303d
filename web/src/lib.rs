//! The roadid workbench: a thin Leptos layer over the core, compiled to wasm.
//! [`state`] holds the domain; [`app`] the components, [`editors`] the configuration
//! editors, [`canvas`] the plots' canvas backend; [`pool`] runs the identification in Web
//! Workers ([`worker`] is their program, [`message`] what they exchange); [`heap`] commits
//! the page's memory ahead of the first edits; [`mount`] starts it.

pub mod app;
pub mod canvas;
pub mod editors;
pub mod heap;
pub mod message;
pub mod pool;
pub mod share;
pub mod state;
pub mod sweep_results;
pub mod tuning;
pub mod worker;

use pool::Analyser;

/// Mounts the workbench on `<body>`, identifying in Web Workers; a panic is logged to
/// the console.
pub fn mount() {
    let analyser = Analyser::workers(pool::WORKER_SCRIPT, Analyser::worker_count());
    mount_with(analyser);
}

/// Mounts the workbench with the identification on the main thread (the page's tests,
/// which are served without the worker's script).
pub fn mount_on_main_thread() {
    mount_with(Analyser::MainThread);
}

fn mount_with(analyser: Analyser) {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(move || leptos::view! { <app::App analyser=analyser.clone() /> });
}
