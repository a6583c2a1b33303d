//! The export worker: the pool's worker with the Parquet writer, started for one Parquet
//! export (`crate::workers::export_worker`); trunk builds it beside the page.
fn main() {
    roadid_web::workers::worker::start_exporting();
}
