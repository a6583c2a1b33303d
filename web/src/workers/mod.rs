//! Where the identification runs: a pool of Web Workers ([`pool`]), the messages the page
//! and the workers exchange ([`message`]), what waits to be posted to each ([`outbox`]),
//! and the worker's own program ([`worker`]); a Parquet export runs in a worker of its
//! own ([`export_worker`]).

pub mod export_worker;
pub mod message;
pub mod outbox;
pub mod pool;
pub mod worker;
