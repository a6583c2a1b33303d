//! The run model: which identification the page shows while runs start, send a preview
//! and finish. Plain data, so that every rule is tested natively.
//!
//! Contract:
//! - Each change of the log or the configuration starts a run ([`Runs::start`]), numbered
//!   in order. The latest wins: a preview or a result of a run older than the last one
//!   finished is dropped. (The worker pool also drops a request that a newer one replaced
//!   before it started.)
//! - A run can send the plotted wheel ahead of the others ([`Runs::preview`]). While that
//!   wheel is plotted, the plot and the metrics show the preview: during the run, and after
//!   it while the result is still that run's (the preview's series are the result's, so
//!   the plot need not redraw). Another wheel, or a newer result, hides it.
//! - The A/B "before" of a result is the result on show when it comes in, if that was of
//!   the same log ([`same_log`]); a new log has none.
//! - A failed run leaves the result on show and drops its preview.
//! - A replay's snapshot replaces the result on show, and nothing else.

use std::sync::Arc;

use roadid_core::Wheel;
use roadid_report::plot::Plotted;
use roadid_report::Analysis;

use crate::domain::log::LoadedLog;

/// A run's number: later runs have larger ones.
pub type RunId = u64;

/// A run's analysis of the plotted wheel alone, sent ahead of the others.
#[derive(Debug, Clone)]
pub struct Preview {
    pub run: RunId,
    pub wheel: Wheel,
    pub analysis: Arc<Analysis>,
    /// What it is compared with (the A/B's "before") while its run is in flight.
    pub before: Option<Arc<Analysis>>,
    /// Its run's complete result, once in.
    pub result: Option<Arc<Analysis>>,
}

/// The runs' state: the result on show, the one before it, and the preview.
#[derive(Debug, Clone, Default)]
pub struct Runs {
    started: RunId,
    finished: RunId,
    result: Option<Arc<Analysis>>,
    previous: Option<Arc<Analysis>>,
    /// The log of the last finished run.
    analysed: Option<Arc<LoadedLog>>,
    preview: Option<Preview>,
}

/// What a finished run asks of the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Finish {
    /// The result is of a new log (it has no "before").
    pub new_log: bool,
}

impl Runs {
    /// A new run's number.
    pub fn start(&mut self) -> RunId {
        self.started += 1;
        self.started
    }

    /// Run `run`'s preview of `wheel` on `log` is in; false if it came too late.
    pub fn preview(
        &mut self,
        run: RunId,
        wheel: Wheel,
        log: &LoadedLog,
        analysis: Analysis,
    ) -> bool {
        if run <= self.finished {
            return false;
        }
        self.preview = Some(Preview {
            run,
            wheel,
            analysis: Arc::new(analysis),
            before: self.before_edit(log),
            result: None,
        });
        true
    }

    /// Run `run` on `log` finished with `analysis`; `None` if a later run finished first.
    pub fn finish(
        &mut self,
        run: RunId,
        log: Arc<LoadedLog>,
        mut analysis: Analysis,
    ) -> Option<Finish> {
        if run <= self.finished {
            return None;
        }
        self.finished = run;
        let ours = self.preview.as_ref().filter(|p| p.run == run);
        if let Some(p) = ours {
            // The preview drew its wheel already: its block indexes and metrics stand.
            analysis.adopt_derived(&p.analysis, p.wheel);
        }
        let before = self.before_edit(&log);
        let new_log = before.is_none();
        self.previous = before;
        self.analysed = Some(log);
        let analysis = Arc::new(analysis);
        self.result = Some(analysis.clone());
        match &mut self.preview {
            Some(p) if p.run == run => p.result = Some(analysis),
            _ => self.preview = None,
        }
        Some(Finish { new_log })
    }

    /// Run `run` failed: its preview goes, the result on show stays.
    pub fn fail(&mut self, run: RunId) {
        if self.preview.as_ref().is_some_and(|p| p.run == run) {
            self.preview = None;
        }
    }

    /// A replay's snapshot is the result on show.
    pub fn replayed(&mut self, analysis: Analysis) {
        self.result = Some(Arc::new(analysis));
    }

    /// The result on show.
    pub fn result(&self) -> Option<Arc<Analysis>> {
        self.result.clone()
    }

    /// What the plot shows for `plotted`: the preview while it stands for the result,
    /// else the result.
    pub fn shown(&self, plotted: Plotted) -> Option<Arc<Analysis>> {
        self.ahead(plotted)
            .map(|p| p.analysis.clone())
            .or_else(|| self.result.clone())
    }

    /// The analyses the metrics compare for `plotted`: now, and before the last edit.
    pub fn figures(&self, plotted: Plotted) -> Option<(Arc<Analysis>, Option<Arc<Analysis>>)> {
        match self.ahead(plotted) {
            Some(p) if p.result.is_none() => Some((p.analysis.clone(), p.before.clone())),
            Some(p) => Some((p.analysis.clone(), self.previous.clone())),
            None => Some((self.result.clone()?, self.previous.clone())),
        }
    }

    /// The preview while it stands for the result on the `plotted` wheel: its run is in
    /// flight, or in and still the result.
    fn ahead(&self, plotted: Plotted) -> Option<&Preview> {
        let agrees = |p: &Preview| match (&p.result, &self.result) {
            (None, _) => true,
            (Some(r), Some(now)) => Arc::ptr_eq(r, now),
            (Some(_), None) => false,
        };
        let p = self.preview.as_ref()?;
        (plotted == Plotted::One(p.wheel) && agrees(p)).then_some(p)
    }

    /// The result a run on `log` is compared with: the one on show, if it is of `log`.
    fn before_edit(&self, log: &LoadedLog) -> Option<Arc<Analysis>> {
        let same = self.analysed.as_deref().is_some_and(|l| same_log(l, log));
        same.then(|| self.result.clone()).flatten()
    }
}

/// Whether `a` and `b` are the same log: the same file parse (by pointer, not by
/// content), the same file read only in its mapped channels (by its hash), or the same
/// scenario.
pub fn same_log(a: &LoadedLog, b: &LoadedLog) -> bool {
    let same_parse = match (&a.parsed, &b.parsed) {
        (Some(x), Some(y)) => Arc::ptr_eq(x, y),
        (None, None) => a.sha256 == b.sha256,
        _ => false,
    };
    a.source == b.source && same_parse
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::log::scenario_log;
    use roadid_core::Config;

    /// A tiny analysis of `log`, told apart from others by its `window_s`.
    fn marked(log: &LoadedLog, mark: f64) -> Analysis {
        let mut config = Config::default();
        config.estimator.window_s = mark;
        Analysis::assemble(&log.axes, &log.truth, &config, Default::default())
    }

    fn mark(a: Option<Arc<Analysis>>) -> Option<f64> {
        a.map(|a| a.window_s)
    }

    fn logs() -> (Arc<LoadedLog>, Arc<LoadedLog>) {
        let snow = scenario_log("snow-braking").unwrap();
        let ice = scenario_log("ice-braking").unwrap();
        (Arc::new(snow), Arc::new(ice))
    }

    const FL: Plotted = Plotted::One(Wheel::FrontLeft);
    const RR: Plotted = Plotted::One(Wheel::RearRight);

    #[test]
    fn a_result_is_shown_and_the_first_of_a_log_has_no_before() {
        let (snow, _) = logs();
        let mut runs = Runs::default();
        assert!(runs.shown(FL).is_none() && runs.figures(FL).is_none());
        let run = runs.start();
        let finish = runs.finish(run, snow.clone(), marked(&snow, 0.1));
        assert_eq!(finish, Some(Finish { new_log: true }));
        assert_eq!(mark(runs.shown(FL)), Some(0.1));
        assert_eq!(mark(runs.shown(Plotted::AllFour)), Some(0.1));
        let (now, before) = runs.figures(FL).unwrap();
        assert_eq!((now.window_s, before.is_none()), (0.1, true));
    }

    #[test]
    fn an_edit_on_the_same_log_is_compared_with_the_result_before_it() {
        let (snow, ice) = logs();
        let mut runs = Runs::default();
        let first = runs.start();
        runs.finish(first, snow.clone(), marked(&snow, 0.1));
        let edit = runs.start();
        assert_eq!(
            runs.finish(edit, snow.clone(), marked(&snow, 0.2)),
            Some(Finish { new_log: false })
        );
        let (now, before) = runs.figures(FL).unwrap();
        assert_eq!((now.window_s, mark(before)), (0.2, Some(0.1)));
        // Another log: no before, and the heap is to be warmed again.
        let other = runs.start();
        assert_eq!(
            runs.finish(other, ice.clone(), marked(&ice, 0.3)),
            Some(Finish { new_log: true })
        );
        assert_eq!(mark(runs.figures(FL).unwrap().1), None);
    }

    #[test]
    fn the_preview_stands_for_its_wheel_during_its_run_and_after_it() {
        let (snow, _) = logs();
        let mut runs = Runs::default();
        let first = runs.start();
        runs.finish(first, snow.clone(), marked(&snow, 0.1));
        let run = runs.start();
        assert!(runs.preview(run, Wheel::FrontLeft, &snow, marked(&snow, 0.2)));
        // In flight: the plotted wheel shows the preview, compared with the result before.
        assert_eq!(mark(runs.shown(FL)), Some(0.2));
        let (now, before) = runs.figures(FL).unwrap();
        assert_eq!((now.window_s, mark(before)), (0.2, Some(0.1)));
        // Another wheel, or all four, shows the result on show.
        assert_eq!(mark(runs.shown(RR)), Some(0.1));
        assert_eq!(mark(runs.shown(Plotted::AllFour)), Some(0.1));
        // In: the preview still stands (no redraw), the result is the run's.
        runs.finish(run, snow.clone(), marked(&snow, 0.25));
        assert_eq!(mark(runs.shown(FL)), Some(0.2));
        assert_eq!(mark(runs.result()), Some(0.25));
        assert_eq!(mark(runs.figures(FL).unwrap().1), Some(0.1));
        assert_eq!(mark(runs.shown(RR)), Some(0.25));
        // A replay's snapshot replaces the result: the preview no longer stands for it.
        runs.replayed(marked(&snow, 0.4));
        assert_eq!(mark(runs.shown(FL)), Some(0.4));
    }

    #[test]
    fn an_earlier_runs_preview_goes_when_a_result_without_one_comes_in() {
        let (snow, _) = logs();
        let mut runs = Runs::default();
        let previewed = runs.start();
        runs.preview(previewed, Wheel::FrontLeft, &snow, marked(&snow, 0.2));
        let plain = runs.start();
        runs.finish(plain, snow.clone(), marked(&snow, 0.3));
        assert_eq!(mark(runs.shown(FL)), Some(0.3));
    }

    #[test]
    fn the_latest_run_wins() {
        let (snow, _) = logs();
        let mut runs = Runs::default();
        let (old, new) = (runs.start(), runs.start());
        assert!(runs.finish(new, snow.clone(), marked(&snow, 0.2)).is_some());
        assert_eq!(runs.finish(old, snow.clone(), marked(&snow, 0.1)), None);
        assert!(!runs.preview(old, Wheel::FrontLeft, &snow, marked(&snow, 0.1)));
        assert_eq!(mark(runs.shown(FL)), Some(0.2));
        assert_eq!(
            mark(runs.figures(FL).unwrap().1),
            None,
            "the stale result is no before"
        );
    }

    #[test]
    fn a_failed_run_drops_its_preview_and_keeps_the_result() {
        let (snow, _) = logs();
        let mut runs = Runs::default();
        let first = runs.start();
        runs.finish(first, snow.clone(), marked(&snow, 0.1));
        let failing = runs.start();
        runs.preview(failing, Wheel::FrontLeft, &snow, marked(&snow, 0.2));
        runs.fail(failing - 1);
        assert_eq!(
            mark(runs.shown(FL)),
            Some(0.2),
            "another run's failure leaves it"
        );
        runs.fail(failing);
        assert_eq!(mark(runs.shown(FL)), Some(0.1));
        assert_eq!(mark(runs.result()), Some(0.1));
    }

    #[test]
    fn logs_are_the_same_by_source_and_parse() {
        let (snow, ice) = logs();
        assert!(same_log(&snow, &scenario_log("snow-braking").unwrap()));
        assert!(!same_log(&snow, &ice));
    }
}
