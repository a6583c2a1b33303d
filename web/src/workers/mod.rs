//! Where the identification runs: a pool of Web Workers ([`pool`]), the messages the page
//! and the workers exchange ([`message`]), what waits to be posted to each ([`outbox`]),
//! and the worker's own program ([`worker`]).

pub mod message;
pub mod outbox;
pub mod pool;
pub mod worker;
