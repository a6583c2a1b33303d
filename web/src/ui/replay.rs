//! Replays the loaded log through the streaming estimator at 1×, 10× or as fast as it
//! goes; the plots and figures grow as they would in the car, and the status line says
//! how far it is. An edit or another log ends it (the whole-log result replaces it).

use std::cell::RefCell;
use std::time::Duration;

use leptos::prelude::*;

use crate::domain::replay::Replay;
use crate::ui::workbench::{use_workbench, Workbench};

const TICK: Duration = Duration::from_millis(50);

/// Log time per tick at `speed`, and at most how many samples: 1× and 10× follow the
/// clock; "max" takes 20 000 samples a tick.
fn pace(speed: &str) -> (f64, usize) {
    match speed {
        "1" => (TICK.as_secs_f64(), usize::MAX),
        "10" => (10.0 * TICK.as_secs_f64(), usize::MAX),
        _ => (f64::INFINITY, 20_000),
    }
}

/// The replay's timer, while one plays.
type Timer = StoredValue<Option<IntervalHandle>>;

fn stop(timer: Timer) {
    if let Some(handle) = timer.get_value() {
        handle.clear();
    }
    timer.set_value(None);
}

/// Starts a replay of the log at `speed`, its snapshot the result on show each tick.
fn play(workbench: Workbench, speed: &str, status: RwSignal<String>, timer: Timer) {
    stop(timer);
    let Some(current) = workbench.log.get_untracked() else {
        return;
    };
    let replay = match Replay::new(current, &workbench.config.get_untracked()) {
        Ok(r) => r,
        Err(e) => return workbench.fail(e),
    };
    let (per_tick_s, per_tick_samples) = pace(speed);
    workbench.status.set(Some(replay.status(speed)));
    let speed = speed.to_string();
    let clock = RefCell::new((replay.start_s(), replay));
    status.set("playing".into());
    let tick = move || {
        let mut clock = clock.borrow_mut();
        let (until, replay) = &mut *clock;
        *until += per_tick_s;
        let done = replay.advance(*until, per_tick_samples);
        let snapshot = replay.snapshot();
        workbench.runs.update(|r| r.replayed(snapshot));
        workbench.status.set(Some(replay.status(&speed)));
        if done {
            status.set("done".into());
            if let Some(handle) = timer.get_value() {
                handle.clear();
            }
        }
    };
    timer.set_value(set_interval_with_handle(tick, TICK).ok());
}

/// The stop button: the replay ends where it is, and the status line says so.
fn halt(workbench: Workbench, timer: Timer, status: RwSignal<String>) {
    if timer.get_value().is_some() {
        workbench.status.set(Some(
            "replay stopped: the plot shows the log up to where it stopped; an edit runs the \
             whole log again"
                .into(),
        ));
    }
    stop(timer);
    status.set("stopped".into());
}

#[component]
pub fn ReplayPanel() -> impl IntoView {
    let workbench = use_workbench();
    let speed = RwSignal::new("10".to_string());
    let status = RwSignal::new("idle".to_string());
    let timer: Timer = StoredValue::new(None);
    // An edit or a new log ends a replay.
    Effect::new(move |_| {
        workbench.log.track();
        workbench.config.track();
        stop(timer);
        status.set("idle".into());
    });
    let start = move |_| play(workbench, &speed.get_untracked(), status, timer);
    view! {
        <div class="replay" id="replay" data-status=move || status.get()>
            <label for="replay-speed">"Replay"</label>
            <select id="replay-speed" on:change=move |ev| speed.set(event_target_value(&ev))>
                <option value="1">"1×"</option>
                <option value="10" selected=true>"10×"</option>
                <option value="max">"as fast as possible"</option>
            </select>
            <button type="button" id="replay-play" on:click=start>"play"</button>
            <button type="button" id="replay-stop" on:click=move |_| halt(workbench, timer, status)>"stop"</button>
            <span class="status">{move || status.get()}</span>
        </div>
    }
}
