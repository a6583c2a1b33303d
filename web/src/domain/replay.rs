//! A replay of the loaded log through the streaming estimator, as in the car.

use std::sync::Arc;

use roadid_core::Config;
use roadid_report::Analysis;

use crate::domain::log::LoadedLog;
use crate::error::WebError;

/// A replay: the streaming estimator fed the loaded log a few samples at a time, as in the
/// car, its results growing. Replayed to the end it equals [`roadid_report::analyse`] (the core's
/// streaming and batch APIs agree, and a test checks it here too).
pub struct Replay {
    log: Arc<LoadedLog>,
    estimator: roadid_core::Estimator,
    builder: roadid_report::AnalysisBuilder,
    next: usize,
}

impl Replay {
    pub fn new(log: Arc<LoadedLog>, config: &Config) -> Result<Self, WebError> {
        Ok(Self {
            estimator: roadid_core::Estimator::new(config)?,
            builder: roadid_report::AnalysisBuilder::new(config),
            log,
            next: 0,
        })
    }

    /// Feeds the samples up to log time `until_s`, at most `max_samples` of them; true
    /// once the whole log is in.
    pub fn advance(&mut self, until_s: f64, max_samples: usize) -> bool {
        let log = &self.log.log;
        let end = self.next.saturating_add(max_samples).min(log.len());
        while self.next < end && log.time_s[self.next] <= until_s {
            if let Some(sample) = log.sample(self.next) {
                let estimates = self.estimator.push(&sample);
                self.builder.push(log, self.next, &estimates);
            }
            self.next += 1;
        }
        self.done()
    }

    pub fn done(&self) -> bool {
        self.next >= self.log.log.len()
    }

    /// The log's first time: a replay's clock starts there.
    pub fn start_s(&self) -> f64 {
        self.log.log.time_s.first().copied().unwrap_or(0.0)
    }

    /// The log time the replay has reached: its last sample fed, or the start.
    pub fn at_s(&self) -> f64 {
        let t = &self.log.log.time_s;
        self.next
            .checked_sub(1)
            .and_then(|i| t.get(i))
            .copied()
            .unwrap_or(self.start_s())
    }

    /// The status line while it plays and once it is done, e.g. "replay at 10×: 3.20 s of
    /// 10.00 s through the streaming estimator, as in the car".
    pub fn status(&self, speed: &str) -> String {
        let t = &self.log.log.time_s;
        let (start, end) = (self.start_s(), t.last().copied().unwrap_or(0.0));
        let pace = match speed {
            "1" => "1×",
            "10" => "10×",
            _ => "full speed",
        };
        if self.done() {
            format!(
                "replay done: {:.2} s of log through the streaming estimator",
                end - start
            )
        } else {
            format!(
                "replay at {pace}: {:.2} s of {:.2} s through the streaming estimator, as in the car",
                self.at_s() - start,
                end - start
            )
        }
    }

    pub fn snapshot(&self) -> Analysis {
        self.builder
            .snapshot(&self.log.truth, self.estimator.totals())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::log::scenario_log;

    #[test]
    fn the_status_says_how_far_the_replay_is() {
        let log = Arc::new(scenario_log("snow-braking").unwrap());
        let (t0, t_end) = (log.log.time_s[0], *log.log.time_s.last().unwrap());
        let mut replay = Replay::new(log.clone(), &Config::default()).unwrap();
        assert!(replay.status("10").starts_with("replay at 10×: 0.00 s of "));
        replay.advance(t0 + 1.0, usize::MAX);
        let at = replay.at_s() - t0;
        assert!((at - 1.0).abs() <= 0.002, "{at}");
        let want = format!("replay at 1×: {at:.2} s of {:.2} s", t_end - t0);
        assert!(
            replay.status("1").starts_with(&want),
            "{}",
            replay.status("1")
        );
        replay.advance(f64::INFINITY, usize::MAX);
        assert_eq!(
            replay.status("max"),
            format!(
                "replay done: {:.2} s of log through the streaming estimator",
                t_end - t0
            )
        );
    }

    #[test]
    fn a_replay_to_the_end_is_the_batch_result() {
        let log = Arc::new(scenario_log("snow-braking").unwrap());
        let config = Config::default();
        let mut replay = Replay::new(log.clone(), &config).unwrap();
        let start = replay.start_s();
        // In steps of 0.25 s of log time, as a 10× replay ticking every 25 ms would.
        let mut until = start;
        let mut steps = 0;
        while !replay.advance(until, usize::MAX) {
            until += 0.25;
            steps += 1;
            let partial = replay.snapshot();
            assert!(partial.time_s.last().is_none_or(|&t| t <= until));
        }
        assert!(steps > 4);
        let (streamed, batch) = (
            replay.snapshot(),
            roadid_report::analyse(&log.log, &log.truth, &config).unwrap(),
        );
        // Bit for bit (NaN marks "none" and is not equal to itself under ==).
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&streamed.time_s), bits(&batch.time_s));
        assert_eq!(
            bits(&streamed.vehicle_speed_m_s),
            bits(&batch.vehicle_speed_m_s)
        );
        for (a, b) in streamed.wheels.iter().zip(&batch.wheels) {
            for (x, y) in a.columns().into_iter().zip(b.columns()) {
                assert_eq!(bits(x), bits(y));
            }
        }
        assert_eq!(streamed.truth.road, batch.truth.road);
        assert_eq!(streamed.skipped, batch.skipped);
    }
}
