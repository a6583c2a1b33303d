//! The road table: each road's Burckhardt coefficients, its derived μmax and s_op, and
//! reordering, removing, adding and resetting roads. Every change goes through the core's
//! validation.

use leptos::prelude::*;
use roadid_core::bounds::bounds_of;
use roadid_core::{paper_road_table, Config, Road};

use crate::domain::parameters::edit;
use crate::ui::number::NumberField;
use crate::ui::workbench::{use_workbench, Workbench};

/// `change` applied to the configuration in use, if the core accepts the result.
fn change(workbench: Workbench, change: impl FnOnce(&mut Config)) {
    let config = workbench.config.get_untracked();
    workbench.apply(edit(&config, change));
}

#[component]
pub fn RoadPanel() -> impl IntoView {
    let workbench = use_workbench();
    let rows = move || {
        let roads = workbench.config.with(|c| c.roads.clone());
        roads
            .into_iter()
            .enumerate()
            .map(|(i, road)| road_row(workbench, i, &road))
            .collect_view()
    };
    let add = move |_| {
        change(workbench, |c| {
            let name = format!("road {}", c.roads.len() + 1);
            c.roads.push(Road::new(name, 1.0, 25.0, 0.5));
        })
    };
    let reset = move |_| change(workbench, |c| c.roads = paper_road_table());
    view! {
        <fieldset>
            <legend>"Road table"</legend>
            <table id="roads" class="roads">
                <thead><tr><th>"name"</th><th>"c1"</th><th>"c2"</th><th>"c3"</th><th>"μmax"</th><th>"s_op"</th><th></th></tr></thead>
                <tbody>{rows}</tbody>
            </table>
            <button type="button" id="add-road" on:click=add>"add road"</button>
            <button type="button" id="reset-roads" on:click=reset>"reset to paper"</button>
        </fieldset>
    }
}

/// Road `i`'s coefficient `name` (c1, c2 or c3): read and written.
fn coefficient(i: usize, name: &'static str) -> impl IntoView {
    let pick = move |r: &Road| match name {
        "c1" => r.c1,
        "c2" => r.c2,
        _ => r.c3,
    };
    let get = move |c: &Config| c.roads.get(i).map_or(f64::NAN, pick);
    let set = move |c: &mut Config, v: f64| {
        if let Some(r) = c.roads.get_mut(i) {
            match name {
                "c1" => r.c1 = v,
                "c2" => r.c2 = v,
                _ => r.c3 = v,
            }
        }
    };
    let n = i + 1;
    view! {
        <td><NumberField id=format!("road-{i}-{name}") label=format!("road {n} {name}")
            bounds=bounds_of("road", name) get=get set=set /></td>
    }
}

fn road_row(workbench: Workbench, i: usize, road: &Road) -> impl IntoView {
    let peak = road.peak();
    let n = i + 1;
    let rename = move |ev: leptos::ev::Event| {
        let name = event_target_value(&ev);
        change(workbench, |c| {
            if let Some(r) = c.roads.get_mut(i) {
                r.name = name
            }
        })
    };
    let up = move |_| change(workbench, |c| c.roads.swap(i, i.saturating_sub(1)));
    let remove = move |_| {
        change(workbench, |c| {
            c.roads.remove(i);
        })
    };
    view! {
        <tr data-road=i.to_string()>
            <td><input type="text" value=road.name.clone() aria-label=format!("road {n} name")
                on:change=rename /></td>
            {coefficient(i, "c1")}
            {coefficient(i, "c2")}
            {coefficient(i, "c3")}
            <td class="derived mu-max">{format!("{:.3}", peak.mu_max)}</td>
            <td class="derived s-op">{format!("{:.3}", peak.optimal_slip)}</td>
            <td class="actions">
                <button type="button" aria-label=format!("move road {n} up") disabled=i == 0
                    on:click=up>"↑"</button>
                <button type="button" aria-label=format!("remove road {n}") on:click=remove>"✕"</button>
            </td>
        </tr>
    }
}
