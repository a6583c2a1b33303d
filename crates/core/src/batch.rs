//! The batch API: the streaming estimator over a whole log.
//!
//! Contract:
//! - [`identify_log`] drives the same per-wheel streaming estimators as
//!   [`crate::Estimator::push`] over every sample, so batch and streaming give identical
//!   results by construction (and a test checks it bit for bit). Results go to a caller's
//!   sink, once per sample in log order, so the caller chooses how to store them (CSV
//!   rows, plot columns).
//! - [`identify_wheel`] runs one wheel's estimator alone: exactly that wheel's part of
//!   [`identify_log`] (a test checks it bit for bit). The workbench runs the four wheels
//!   in parallel Web Workers with it.
//! - [`identify_wheels`] runs the four wheels, each with its own sink, on up to four
//!   threads: the wheels' estimators share nothing, so each wheel's estimates are exactly
//!   its part of [`identify_log`] however many threads run them (a test checks it). The
//!   caller's thread takes wheel 0 (and every `threads`-th after it), scoped threads the
//!   others. Nothing passes between the threads but the log, read-only: handing every
//!   estimate to one thread (tried, in blocks over channels) cost more than it saved on
//!   two cores. In wasm, which has no threads here, the wheels run one after another.
//!   On the project's 2-core machine two threads run 1.2–1.6× as fast as one
//!   (`docs/benchmarks.md`); the CLI's `plot` and `report` use it, through
//!   `roadid_report::analyse_on`, on every core.
//! - The only error is an invalid configuration, found before any sample is read.

use crate::config::Config;
use crate::error::ConfigError;
use crate::estimator::{Wheel, WheelEstimate, WheelEstimator};
use crate::vehicle::{Estimator, Log};

/// Runs the estimator over a whole log, calling `sink(i, estimates)` for each sample.
pub fn identify_log(
    log: &Log,
    config: &Config,
    mut sink: impl FnMut(usize, &[WheelEstimate; 4]),
) -> Result<Estimator, ConfigError> {
    let mut estimator = Estimator::new(config)?;
    for i in 0..log.len() {
        if let Some(sample) = log.sample(i) {
            sink(i, &estimator.push(&sample));
        }
    }
    Ok(estimator)
}

/// Runs wheel `wheel`'s estimator alone over a whole log, calling `sink(i, estimate)` for
/// each sample: the same estimates as that wheel's in [`identify_log`].
pub fn identify_wheel(
    log: &Log,
    config: &Config,
    wheel: Wheel,
    mut sink: impl FnMut(usize, &WheelEstimate),
) -> Result<WheelEstimator, ConfigError> {
    config.validate()?;
    let mut estimator = WheelEstimator::new(wheel, config);
    run_wheel(&mut estimator, log, &mut sink);
    Ok(estimator)
}

fn run_wheel(
    estimator: &mut WheelEstimator,
    log: &Log,
    sink: &mut impl FnMut(usize, &WheelEstimate),
) {
    for (i, sample) in log.wheel_samples(estimator.wheel()).enumerate() {
        sink(i, &estimator.push(&sample));
    }
}

/// Runs the four wheels' estimators over a whole log on `threads` threads (at most four;
/// one, or zero, runs them on the caller's; always the caller's in wasm). `sinks[w]` gets
/// wheel `w`'s estimates in [`Wheel::ALL`] order, on whichever thread runs that wheel.
///
/// Each wheel's estimator is built on the thread that runs it, so its state does not share
/// cache lines with another thread's; the sinks should not share them either (four
/// counters side by side in one array made two threads slower than one).
pub fn identify_wheels<S>(
    threads: usize,
    log: &Log,
    config: &Config,
    sinks: [S; 4],
) -> Result<Estimator, ConfigError>
where
    S: FnMut(usize, &WheelEstimate) + Send,
{
    config.validate()?;
    let groups = threads.clamp(1, 4);
    let mut grouped: Vec<Vec<(Wheel, S)>> = (0..groups).map(|_| Vec::new()).collect();
    for (w, job) in Wheel::ALL.into_iter().zip(sinks).enumerate() {
        grouped[w % groups].push(job);
    }
    let run = |group: Vec<(Wheel, S)>| -> Vec<WheelEstimator> {
        let run_one = |(wheel, mut sink): (Wheel, S)| {
            let mut estimator = WheelEstimator::new(wheel, config);
            run_wheel(&mut estimator, log, &mut sink);
            estimator
        };
        group.into_iter().map(run_one).collect()
    };
    let mut estimators = run_groups(grouped, run);
    estimators.sort_by_key(|e| e.wheel() as usize);
    let mut estimators = estimators.into_iter();
    // Every group returned each of its wheels: four in, four out.
    Ok(Estimator::from_wheels(std::array::from_fn(|_| {
        estimators.next().expect("four wheels in, four out")
    })))
}

/// `run` over each group, group 0 on the caller's thread and the others on scoped threads
/// (natively); the groups' results in one list.
fn run_groups<G: Send, R: Send>(groups: Vec<G>, run: impl Fn(G) -> Vec<R> + Copy + Send) -> Vec<R> {
    let mut groups = groups.into_iter();
    let own = groups.next();
    #[cfg(not(target_arch = "wasm32"))]
    return std::thread::scope(|scope| {
        let helpers: Vec<_> = groups.map(|g| scope.spawn(move || run(g))).collect();
        let mut all = own.map(run).unwrap_or_default();
        for helper in helpers {
            all.extend(
                helper
                    .join()
                    .unwrap_or_else(|e| std::panic::resume_unwind(e)),
            );
        }
        all
    });
    #[cfg(target_arch = "wasm32")]
    own.into_iter().chain(groups).flat_map(run).collect()
}
