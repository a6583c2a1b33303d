//! The page's heap, committed ahead of the first edits after a big log loads.
//!
//! Contract:
//! - While a run is in flight the page holds up to three analyses of the log: the A/B
//!   comparison's previous one, the current one and the new one. So the first two edits
//!   after a load grow the page's wasm memory. The browser commits each new page of it on
//!   its first write, so those two re-runs would pay for committing it.
//! - [`warm`] takes that cost ahead of the edits: it allocates `bytes` at once (one growth
//!   of the memory, which the browser may do by copying it), then writes it, [`CHUNK_BYTES`]
//!   per task so that no task is long, then frees it.
//! - The allocator keeps what is freed (a wasm heap never shrinks), and the runs' columns
//!   are then carved from those pages (a test checks that allocating as much again does
//!   not grow the memory). Memory the heap already holds free is reused, not grown.
//! - [`wasm_memory_bytes`] gives the memory's size, for the benchmarks.

use std::cell::RefCell;

/// The size of this wasm instance's memory \[bytes\]: its peak, since a wasm memory never
/// shrinks. Exported (`wasmBindings.wasm_memory_bytes()` on the page, `wasm_bindgen.
/// wasm_memory_bytes()` in a worker) for the memory benchmarks.
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn wasm_memory_bytes() -> f64 {
    use wasm_bindgen::JsCast;
    let memory: js_sys::WebAssembly::Memory = wasm_bindgen::memory().unchecked_into();
    let buffer: js_sys::ArrayBuffer = memory.buffer().unchecked_into();
    buffer.byte_length() as f64
}
use std::rc::Rc;
use std::time::Duration;

/// The heap is warmed this much per task.
pub const CHUNK_BYTES: usize = 16 << 20;

/// Commits `bytes` of heap in the page's idle time, [`CHUNK_BYTES`] of it per task.
/// Nothing is done if the memory cannot grow by that much: the runs would then fail the
/// same way, and report it, instead of the page failing here.
pub fn warm(bytes: usize) {
    let mut held = Vec::new();
    if held.try_reserve_exact(bytes).is_ok() {
        step(Rc::new(RefCell::new(held)), bytes);
    }
}

/// Commits the next chunk of `held`; `held` goes once it has `bytes`.
fn step(held: Rc<RefCell<Vec<u8>>>, bytes: usize) {
    if !commit_chunk(&mut held.borrow_mut(), bytes) {
        leptos::prelude::set_timeout(move || step(held, bytes), Duration::ZERO);
    }
}

/// Writes `held` on by up to [`CHUNK_BYTES`], to at most `bytes`; true once it has them.
pub fn commit_chunk(held: &mut Vec<u8>, bytes: usize) -> bool {
    let len = held.len().saturating_add(CHUNK_BYTES).min(bytes);
    held.resize(len.max(held.len()), 1);
    held.len() >= bytes
}
