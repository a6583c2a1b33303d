//! What waits to be posted to one worker, in order.

use std::sync::Arc;

use crate::domain::log::LoadedLog;
use crate::workers::message::Outgoing;

/// What waits for a worker, in order: a message, or a log still to be copied out.
pub enum Pending {
    Message(Outgoing),
    /// A log to send, copied into the worker's own buffers when its turn comes, in a task
    /// of its own (a transferred buffer serves one worker only, so each gets a copy).
    Log(u32, Arc<LoadedLog>),
}

/// What waits to be posted to a worker, in order: everything posted before it said it was
/// listening, and everything behind a log not yet sent.
#[derive(Default)]
pub struct Outbox(std::collections::VecDeque<Pending>);

impl Outbox {
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub fn push(&mut self, pending: Pending) {
        self.0.push_back(pending);
    }

    /// Drops log `generation` if it waits here; true if it did.
    pub fn drop_unsent_log(&mut self, generation: u32) -> bool {
        let at = (self.0.iter()).position(|p| matches!(p, Pending::Log(g, _) if *g == generation));
        at.and_then(|at| self.0.remove(at)).is_some()
    }

    /// What to post now: the messages up to and with the first log (one log per task);
    /// and whether more waits.
    pub fn next_batch(&mut self) -> (Vec<Pending>, bool) {
        let second_log = (self.0.iter().enumerate())
            .filter(|(_, p)| matches!(p, Pending::Log(..)))
            .nth(1)
            .map_or(self.0.len(), |(at, _)| at);
        let batch: Vec<Pending> = self.0.drain(..second_log).collect();
        (batch, !self.0.is_empty())
    }
}
