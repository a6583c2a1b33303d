//! The workbench's Web Worker: trunk builds it beside the page (`data-type="worker"`).
fn main() {
    roadid_web::workers::worker::start();
}
