//! The batch API: the streaming estimator over a whole log.
//!
//! Contract:
//! - [`identify_log`] drives the same per-wheel streaming estimators as
//!   [`crate::Estimator::push`] over every sample (a block of samples a wheel at a time),
//!   so batch and streaming give identical results (a test checks it bit for bit).
//!   Results go to a caller's sink, once per sample in log order, so the caller chooses
//!   how to store them (CSV rows, plot columns).
//! - [`identify_wheel`] runs one wheel's estimator alone: exactly that wheel's part of
//!   [`identify_log`] (a test checks it bit for bit). The workbench runs the four wheels
//!   in parallel Web Workers with it.
//! - [`identify_wheels`] runs the four wheels, each with its own sink, on up to four
//!   threads: the wheels' estimators share nothing, so each wheel's estimates are exactly
//!   its part of [`identify_log`] however many threads run them (a test checks it). The
//!   caller's thread takes wheel 0 (and every `threads`-th after it), scoped threads the
//!   others. Nothing passes between the threads but the log, read-only: each wheel's
//!   estimates go to that wheel's sink on its own thread. In wasm, which has no threads
//!   here, the wheels run one after another. The CLI's `plot` and `report` use it,
//!   through `roadid_report::analyse_on`, on every core.
//! - Natively on x86-64 the per-wheel loop is compiled twice, for AVX2 and for the
//!   baseline, and the CPU's is chosen at run time ([`crate::lanes`]); the results are
//!   the same bits.
//! - The only error is an invalid configuration, found before any sample is read.

use crate::checks::{checked, vehicle_verdicts};
use crate::config::Config;
use crate::error::ConfigError;
use crate::estimator::{WheelEstimate, WheelEstimator, WheelSample};
use crate::vehicle::{Estimator, Log};
use crate::wheel::Wheel;

/// Samples per block of [`identify_log`].
const BLOCK: usize = 1024;

/// Runs the estimator over a whole log, calling `sink(i, estimates)` for each sample.
///
/// The wheels share nothing, so each runs over a block of 1024 samples alone (its
/// state stays in cache, and its loop is the one [`identify_wheel`] runs), then the
/// block's estimates go to `sink` in sample order: the same estimates as four streaming
/// estimators fed sample by sample (a test checks it).
pub fn identify_log(
    log: &Log,
    config: &Config,
    mut sink: impl FnMut(usize, &[WheelEstimate; 4]),
) -> Result<Estimator, ConfigError> {
    config.validate()?;
    let mut wheels = Wheel::ALL.map(|w| WheelEstimator::new(w, config));
    let (flags, checks) = checked(log, config);
    let mut samples = Wheel::ALL.map(|w| log.wheel_samples(w, &flags));
    let mut block: [Vec<WheelEstimate>; 4] = std::array::from_fn(|_| Vec::with_capacity(BLOCK));
    let mut start = 0;
    while start < log.len() {
        let len = BLOCK.min(log.len() - start);
        for ((estimator, samples), out) in wheels.iter_mut().zip(&mut samples).zip(&mut block) {
            out.clear();
            run_wheel(estimator, samples.by_ref().take(len), &mut |_, e| {
                out.push(*e)
            });
        }
        for k in 0..len {
            if let (Some(a), Some(b), Some(c), Some(d)) = (
                block[0].get(k),
                block[1].get(k),
                block[2].get(k),
                block[3].get(k),
            ) {
                sink(start + k, &[*a, *b, *c, *d]);
            }
        }
        start += len;
    }
    Ok(Estimator::from_parts(checks, wheels))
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
    let verdicts = vehicle_verdicts(log, config);
    run_wheel(
        &mut estimator,
        log.wheel_samples(wheel, &verdicts),
        &mut sink,
    );
    Ok(estimator)
}

/// One wheel's estimator over `samples`: compiled for AVX2 and for the baseline, the one
/// the CPU runs chosen at run time (the same bits either way: [`crate::lanes`]).
fn run_wheel(
    estimator: &mut WheelEstimator,
    samples: impl Iterator<Item = WheelSample>,
    sink: &mut impl FnMut(usize, &WheelEstimate),
) {
    #[cfg(target_arch = "x86_64")]
    if crate::lanes::has_avx2() {
        // SAFETY: the CPU runs AVX2, checked just above.
        return unsafe { run_wheel_avx2(estimator, samples, sink) };
    }
    run_wheel_loop(estimator, samples, sink)
}

#[inline(always)]
fn run_wheel_loop(
    estimator: &mut WheelEstimator,
    samples: impl Iterator<Item = WheelSample>,
    sink: &mut impl FnMut(usize, &WheelEstimate),
) {
    for (i, sample) in samples.enumerate() {
        sink(i, &estimator.push(&sample));
    }
}

/// [`run_wheel_loop`] compiled for AVX2.
///
/// # Safety
/// Only on a CPU that runs AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_wheel_avx2(
    estimator: &mut WheelEstimator,
    samples: impl Iterator<Item = WheelSample>,
    sink: &mut impl FnMut(usize, &WheelEstimate),
) {
    run_wheel_loop(estimator, samples, sink)
}

/// Runs the four wheels' estimators over a whole log on `threads` threads (at most four;
/// one, or zero, runs them on the caller's; always the caller's in wasm). `sinks[w]` gets
/// wheel `w`'s estimates in [`Wheel::ALL`] order, on whichever thread runs that wheel.
///
/// Each wheel's estimator is built on the thread that runs it, so its state does not share
/// cache lines with another thread's; the sinks should not share them either (counters
/// side by side in one array would bounce one cache line between the cores).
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
    let (flags, checks) = checked(log, config);
    let groups = threads.clamp(1, 4);
    let mut grouped: Vec<Vec<(Wheel, S)>> = (0..groups).map(|_| Vec::new()).collect();
    for (w, job) in Wheel::ALL.into_iter().zip(sinks).enumerate() {
        grouped[w % groups].push(job);
    }
    let run = |group: Vec<(Wheel, S)>| -> Vec<WheelEstimator> {
        let run_one = |(wheel, mut sink): (Wheel, S)| {
            let mut estimator = WheelEstimator::new(wheel, config);
            run_wheel(&mut estimator, log.wheel_samples(wheel, &flags), &mut sink);
            estimator
        };
        group.into_iter().map(run_one).collect()
    };
    let mut estimators = run_groups(grouped, run);
    estimators.sort_by_key(|e| e.wheel() as usize);
    let mut estimators = estimators.into_iter();
    // Every group returned each of its wheels: four in, four out.
    Ok(Estimator::from_parts(
        checks,
        std::array::from_fn(|_| estimators.next().expect("four wheels in, four out")),
    ))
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
