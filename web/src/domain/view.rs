//! The plot's time view (zoom about a time and pan, never leaving the log) and the
//! read-out under it.

use roadid_core::{SampleFlags, Wheel};
use roadid_report::format::fixed;
use roadid_report::Analysis;

/// The plot's drawing width \[px\] for the width its column offers \[CSS px\]: drawn 1:1,
/// so that its 14 px text stays 14 px on any screen, between [`MIN_PLOT_WIDTH_PX`] (below,
/// the browser scales it down) and [`MAX_PLOT_WIDTH_PX`]; 1000 while the column is not laid
/// out (zero, or not a number). The channel panels share it, so their time axes line up.
pub fn plot_width_px(column_css_px: f64) -> u32 {
    if column_css_px.is_nan() || column_css_px < 1.0 {
        return 1000;
    }
    column_css_px
        .floor()
        .clamp(f64::from(MIN_PLOT_WIDTH_PX), f64::from(MAX_PLOT_WIDTH_PX)) as u32
}

/// The plot's height for its width: 4 : 5, and never under 800 px, where each of its five
/// time panels holds six road names in 12 px text.
pub fn plot_height_px(width: u32) -> u32 {
    (width * 4 / 5).max(800)
}

/// The narrowest the plot is drawn \[px\]: its four time panels and the μ-s plane side by
/// side still hold their labels.
pub const MIN_PLOT_WIDTH_PX: u32 = 640;
/// The widest \[px\].
pub const MAX_PLOT_WIDTH_PX: u32 = 1600;

/// The narrowest time range the plot zooms to \[s\].
pub const MIN_SPAN_S: f64 = 0.01;

/// `view` zoomed by `factor` (below 1 zooms in) about the time `at`, within `full`.
pub fn zoom(view: (f64, f64), full: (f64, f64), at: f64, factor: f64) -> (f64, f64) {
    let full_span = full.1 - full.0;
    let span = ((view.1 - view.0) * factor).clamp(MIN_SPAN_S.min(full_span), full_span);
    let share = if view.1 > view.0 {
        ((at - view.0) / (view.1 - view.0)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let start = at - share * span;
    clamp_view((start, start + span), full)
}

/// `view` moved by `by_s` seconds, within `full`.
pub fn pan(view: (f64, f64), full: (f64, f64), by_s: f64) -> (f64, f64) {
    clamp_view((view.0 + by_s, view.1 + by_s), full)
}

/// Keeps the span and slides the range inside `full`.
fn clamp_view(view: (f64, f64), full: (f64, f64)) -> (f64, f64) {
    let span = (view.1 - view.0).min(full.1 - full.0);
    let start = view.0.clamp(full.0, full.1 - span);
    (start, start + span)
}

/// The read-out under the plot at time `cursor_s`, for `wheel`: time, speed, slip, |μ|,
/// road, μmax with its band and s_op, a locked wheel's sliding μ, and the sample's flags;
/// with a `reference_s` (shift-click), the changes from there.
pub fn readout(
    a: &Analysis,
    wheel: Wheel,
    cursor_s: f64,
    reference_s: Option<f64>,
) -> Option<String> {
    let i = a.sample_at(cursor_s)?;
    let s = &a.wheels[wheel.index()];
    let road = (s.road.get(i))
        .filter(|r| !r.is_nan())
        .and_then(|&r| a.roads.get(r as usize))
        .map_or("–".into(), |r| r.name.clone());
    let at = |v: &[f64], d: usize| fixed(v.get(i).copied(), d);
    let band = match (s.mu_max_lo.get(i), s.mu_max_hi.get(i)) {
        (Some(lo), Some(hi)) if lo.is_finite() && hi.is_finite() => {
            format!(" ({}–{})", fixed(Some(*lo), 3), fixed(Some(*hi), 3))
        }
        _ => String::new(),
    };
    let sliding = (s.mu_sliding.get(i))
        .filter(|m| m.is_finite())
        .map_or(String::new(), |m| {
            format!(" · sliding μ {}", fixed(Some(*m), 3))
        });
    let flags: Vec<&str> = (s.flags.get(i))
        .map(|&bits| SampleFlags::from_bits_truncate(bits as u16))
        .map_or(Vec::new(), |f| f.names().collect());
    let flags = if flags.is_empty() {
        String::new()
    } else {
        format!(" · flags {}", flags.join(", "))
    };
    let here = format!(
        "t {:.3} s · v {} m/s · slip {} · |μ| {} · road {road} · μmax {}{band} · s_op {}{sliding}{flags}",
        a.time_s[i],
        at(&a.vehicle_speed_m_s, 2),
        at(&s.slip, 3),
        fixed(s.mu.get(i).map(|m| m.abs()), 3),
        at(&s.mu_max, 3),
        at(&s.optimal_slip, 3),
    );
    let delta = reference_s.and_then(|r| {
        let j = a.sample_at(r)?;
        let d = |v: &[f64]| fixed(v.get(i).zip(v.get(j)).map(|(b, a)| b - a), 3);
        Some(format!(
            " · Δ from {:.3} s: Δt {:.3} s, Δv {} m/s, Δμmax {}",
            a.time_s[j],
            a.time_s[i] - a.time_s[j],
            d(&a.vehicle_speed_m_s),
            d(&s.mu_max)
        ))
    });
    Some(here + &delta.unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plot_is_drawn_at_its_columns_width_within_limits() {
        // 1024×768: an 18rem side panel, gaps and paddings leave about 670 px.
        assert_eq!(plot_width_px(670.6), 670);
        assert_eq!(plot_height_px(670), 800);
        assert_eq!(plot_height_px(1500), 1200);
        assert_eq!(plot_width_px(300.0), MIN_PLOT_WIDTH_PX);
        assert_eq!(plot_width_px(4000.0), MAX_PLOT_WIDTH_PX);
        for unknown in [0.0, -5.0, f64::NAN] {
            assert_eq!(plot_width_px(unknown), 1000);
        }
    }

    #[test]
    fn zoom_keeps_the_time_under_the_mouse_and_stays_inside() {
        let full = (0.0, 10.0);
        // Zoom in 2× about t = 2.5 in the full view: 2.5 stays a quarter of the way across.
        assert_eq!(zoom(full, full, 2.5, 0.5), (1.25, 6.25));
        // Zooming out never leaves the log; never narrower than MIN_SPAN_S.
        assert_eq!(zoom((1.25, 6.25), full, 2.5, 10.0), full);
        let tiny = zoom(full, full, 5.0, 1e-9);
        assert!((tiny.1 - tiny.0 - MIN_SPAN_S).abs() < 1e-12);
        // Pan slides but keeps the span; at the end it stops.
        assert_eq!(pan((1.0, 3.0), full, 2.0), (3.0, 5.0));
        assert_eq!(pan((7.0, 9.0), full, 5.0), (8.0, 10.0));
        assert_eq!(pan((1.0, 3.0), full, -5.0), (0.0, 2.0));
    }

    #[test]
    fn the_readout_says_the_values_at_the_cursor_and_the_change_from_the_reference() {
        let log = crate::domain::log::scenario_log("snow-braking").unwrap();
        let a =
            roadid_report::analyse(&log.log, &log.truth, &roadid_core::Config::default()).unwrap();
        let (t0, t1) = (a.time_s[100], a.time_s[2000]);
        let text = readout(&a, Wheel::FrontLeft, t1, Some(t0)).unwrap();
        assert!(text.starts_with(&format!("t {t1:.3} s · v ")), "{text}");
        let dv = a.vehicle_speed_m_s[2000] - a.vehicle_speed_m_s[100];
        assert!(text.contains(&format!("Δv {dv:.3} m/s")), "{text}");
        assert!(text.contains(&format!("Δt {:.3} s", t1 - t0)), "{text}");
        assert_eq!(readout(&a, Wheel::FrontLeft, a.time_s[0] - 1.0, None), None);
    }

    #[test]
    fn the_readout_gives_the_band_the_flags_and_a_locked_wheels_sliding_mu() {
        let log = crate::domain::log::scenario_log("locked-wheel-stop").unwrap();
        let a =
            roadid_report::analyse(&log.log, &log.truth, &roadid_core::Config::default()).unwrap();
        let s = &a.wheels[Wheel::FrontLeft.index()];
        let locked = (0..s.len())
            .find(|&i| s.mu_sliding[i].is_finite())
            .expect("a locked sample with its sliding μ");
        let text = readout(&a, Wheel::FrontLeft, a.time_s[locked], None).unwrap();
        let mu = format!("sliding μ {:.3}", s.mu_sliding[locked]);
        assert!(text.contains(&mu), "{text}");
        assert!(
            text.contains("flags ") && text.contains("wheel_locked"),
            "{text}"
        );
        let banded = (0..s.len())
            .find(|&i| s.mu_max_lo[i].is_finite())
            .expect("an identification before the lock");
        let text = readout(&a, Wheel::FrontLeft, a.time_s[banded], None).unwrap();
        let band = format!("({:.3}–{:.3})", s.mu_max_lo[banded], s.mu_max_hi[banded]);
        assert!(text.contains(&band), "{text}");
    }
}
