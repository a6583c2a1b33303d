//! A second log overlaid on the plot: opened from a file, lined up with the open log at
//! their starts, at their first braking, or by a typed shift, and removed. The plot draws
//! its μmax dotted ([`roadid_report::plot::SecondLog`]); the line here says what is shown.

use leptos::prelude::*;

use crate::browser::files;
use crate::domain::second::Align;
use crate::error::WebError;
use crate::ui::workbench::use_workbench;

#[component]
pub fn SecondLogControls() -> impl IntoView {
    let workbench = use_workbench();
    let choice = RwSignal::new("start".to_string());
    let shift_text = RwSignal::new(String::from("0"));
    let align = move || {
        let (choice, text) = (choice.get_untracked(), shift_text.get_untracked());
        match Align::of_choice(&choice, &text) {
            Some(a) => workbench.second_align.set(a),
            None => workbench.fail(WebError::NotANumber {
                label: "second log's shift [s]".into(),
                text,
            }),
        }
    };
    let open = move |ev: leptos::ev::Event| {
        if let Some(file) = files::chosen_file(&ev) {
            workbench.load_second(file);
        }
    };
    let shown = move || workbench.second.with(Option::is_some);
    let by_shift = move || choice.get() == Align::Shift(0.0).choice();
    let status = move || match (workbench.second.get(), workbench.second_overlay()) {
        (None, _) => String::new(),
        (Some(_), Some((_, shift, name))) => {
            format!("{name}: its μmax dotted, shifted {shift:+.3} s")
        }
        (Some(l), None) => format!(
            "{}: not drawn: the alignment's event is not in both logs",
            l.source
        ),
    };
    let options = [
        ("start", "at their starts"),
        ("braking", "at their first braking"),
        ("shift", "by a shift"),
    ]
    .map(|(v, label)| view! { <option value=v>{label}</option> });
    view! {
        <div class="second-log">
            <label for="second-file">"Overlay a second log"</label>
            <input id="second-file" type="file" on:change=open />
            <label for="second-align">"lined up"</label>
            <select id="second-align" on:change=move |ev| { choice.set(event_target_value(&ev)); align() }>{options}</select>
            <input id="second-shift" type="text" inputmode="decimal" aria-label="shift of the second log [s]"
                hidden=move || !by_shift() prop:value=move || shift_text.get()
                on:change=move |ev| { shift_text.set(event_target_value(&ev)); align() } />
            <button type="button" id="second-remove" hidden=move || !shown()
                on:click=move |_| workbench.second.set(None)>"Remove"</button>
            <span id="second-status" class="source">{status}</span>
        </div>
    }
}
