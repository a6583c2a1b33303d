//! The six road colours of the paper's table stay apart for the common colour-vision
//! deficiencies: each pair's CIELAB distance (ΔE*ab, CIE76) after simulating protanopia,
//! deuteranopia and tritanopia is at least [`MIN_DELTA_E`].
//!
//! The simulation is Machado, Oliveira and Fernandes (2009) at severity 1, applied to
//! linear sRGB, as `colorspacious` does; the expected minima below were computed with
//! `colorspacious` 1.1.2 (`sRGB1+CVD` at severity 100, clipped to the gamut, `CIELab`
//! under D65), independently of this code.

use plotters::style::RGBColor;
use roadid_report::plot::{ROAD_COLOURS, WHEEL_COLOURS};

/// Six times the just-noticeable difference (ΔE*ab ≈ 2.3), and twice the 7.3 of a
/// red/green pair that a deuteranope confuses (see the last test).
const MIN_DELTA_E: f64 = 15.0;
/// The paper's table has six roads.
const ROADS: usize = 6;

type Matrix = [[f64; 3]; 3];

const IDENTITY: Matrix = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// Machado et al. (2009), Table 1 at severity 1.0.
const PROTANOPIA: Matrix = [
    [0.152286, 1.052583, -0.204868],
    [0.114503, 0.786281, 0.099216],
    [-0.003882, -0.048116, 1.051998],
];
const DEUTERANOPIA: Matrix = [
    [0.367322, 0.860646, -0.227968],
    [0.280085, 0.672501, 0.047413],
    [-0.011820, 0.042940, 0.968881],
];
const TRITANOPIA: Matrix = [
    [1.255528, -0.076749, -0.178779],
    [-0.078411, 0.930809, 0.147602],
    [0.004733, 0.691367, 0.303900],
];

fn to_linear(channel: u8) -> f64 {
    let c = f64::from(channel) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn times(m: &Matrix, v: [f64; 3]) -> [f64; 3] {
    m.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// CIELAB (D65) of `colour` as seen through `vision`, clipped to the sRGB gamut.
fn lab(colour: RGBColor, vision: &Matrix) -> [f64; 3] {
    let RGBColor(r, g, b) = colour;
    let rgb = times(vision, [to_linear(r), to_linear(g), to_linear(b)]).map(|c| c.clamp(0.0, 1.0));
    const SRGB_TO_XYZ: Matrix = [
        [0.4124564, 0.3575761, 0.1804375],
        [0.2126729, 0.7151522, 0.0721750],
        [0.0193339, 0.1191920, 0.9503041],
    ];
    const WHITE: [f64; 3] = [0.95047, 1.0, 1.08883];
    let xyz = times(&SRGB_TO_XYZ, rgb);
    let f = |i: usize| {
        let t: f64 = xyz[i] / WHITE[i];
        if t > (6.0f64 / 29.0).powi(3) {
            t.cbrt()
        } else {
            t / (3.0 * (6.0f64 / 29.0).powi(2)) + 4.0 / 29.0
        }
    };
    let (fx, fy, fz) = (f(0), f(1), f(2));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

fn delta_e(a: RGBColor, b: RGBColor, vision: &Matrix) -> f64 {
    let (a, b) = (lab(a, vision), lab(b, vision));
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The closest pair of road colours through `vision`: (ΔE, i, j).
fn closest_pair(vision: &Matrix) -> (f64, usize, usize) {
    let roads = &ROAD_COLOURS[..ROADS];
    let mut closest = (f64::INFINITY, 0, 0);
    for (i, &a) in roads.iter().enumerate() {
        for (j, &b) in roads.iter().enumerate().skip(i + 1) {
            let d = delta_e(a, b, vision);
            if d < closest.0 {
                closest = (d, i, j);
            }
        }
    }
    closest
}

/// colorspacious's minimum and its pair, to 0.05 ΔE (its constants and ours agree to
/// the 6 digits of Machado's Table 1).
fn assert_closest(vision: &Matrix, name: &str, want: (f64, usize, usize)) {
    let got = closest_pair(vision);
    assert!(
        got.0 >= MIN_DELTA_E,
        "{name}: roads {} and {} only {:.1} apart",
        got.1,
        got.2,
        got.0
    );
    assert!(
        (got.0 - want.0).abs() < 0.05 && (got.1, got.2) == (want.1, want.2),
        "{name}: {got:?} against colorspacious's {want:?}"
    );
}

#[test]
fn road_colours_are_apart_in_normal_vision() {
    assert_closest(&IDENTITY, "normal vision", (26.433, 0, 1));
}

#[test]
fn road_colours_are_apart_for_protanopia() {
    assert_closest(&PROTANOPIA, "protanopia", (20.663, 1, 5));
}

#[test]
fn road_colours_are_apart_for_deuteranopia() {
    assert_closest(&DEUTERANOPIA, "deuteranopia", (17.881, 2, 5));
}

#[test]
fn road_colours_are_apart_for_tritanopia() {
    assert_closest(&TRITANOPIA, "tritanopia", (16.055, 1, 2));
}

/// The check can fail: matplotlib's default red and green (tab10), 120 apart in normal
/// vision, are 7.3 apart for a deuteranope (colorspacious: 7.316).
#[test]
fn a_red_green_pair_fails_for_deuteranopia() {
    let (red, green) = (RGBColor(214, 39, 40), RGBColor(44, 160, 44));
    assert!((delta_e(red, green, &IDENTITY) - 119.789).abs() < 0.05);
    let d = delta_e(red, green, &DEUTERANOPIA);
    assert!((d - 7.316).abs() < 0.05, "{d}");
    assert!(d < MIN_DELTA_E);
}

/// The case: overlaid, the front right wheel was the orange of wet asphalt. Each
/// wheel colour is at least [`MIN_DELTA_E`] from every road colour of the paper's table and
/// from the other wheels, in normal vision and for each dichromacy. (With the former
/// Okabe–Ito wheel colours the closest wheel–road pair was 0 apart: the same colour.)
#[test]
fn wheel_colours_are_not_road_colours() {
    for (name, vision) in [
        ("normal vision", &IDENTITY),
        ("protanopia", &PROTANOPIA),
        ("deuteranopia", &DEUTERANOPIA),
        ("tritanopia", &TRITANOPIA),
    ] {
        for (w, &wheel) in WHEEL_COLOURS.iter().enumerate() {
            for (r, &road) in ROAD_COLOURS[..ROADS].iter().enumerate() {
                let d = delta_e(wheel, road, vision);
                assert!(
                    d >= MIN_DELTA_E,
                    "{name}: wheel {w} and road {r} only {d:.1} apart"
                );
            }
            for (v, &other) in WHEEL_COLOURS.iter().enumerate().skip(w + 1) {
                let d = delta_e(wheel, other, vision);
                assert!(
                    d >= MIN_DELTA_E,
                    "{name}: wheels {w} and {v} only {d:.1} apart"
                );
            }
        }
    }
    let former = RGBColor(230, 159, 0);
    assert_eq!(delta_e(former, ROAD_COLOURS[3], &IDENTITY), 0.0);
}
