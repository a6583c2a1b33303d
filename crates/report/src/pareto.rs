//! The Pareto plot of a sweep, drawn by plotters on any backend (the workbench's canvas,
//! SVG in tests): every setting as a point of two figures that are both minimised, the
//! settings on the front joined in order and drawn large.
//!
//! Contract: [`draw_pareto`] fills the given area. Points with a non-finite coordinate
//! are not drawn; with none left, the area says so. `front` holds indexes into `points`
//! in ascending order of x (as `roadid_tune::pareto_front` gives them); `chosen`, if
//! any, is ringed.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{err, legend, Mark, PlotError, ROAD_COLOURS};

const OTHERS: RGBColor = RGBColor(150, 150, 150);

/// The plot of `points` with `front` and `chosen` marked; `labels` name the axes.
pub fn draw_pareto<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    points: &[(f64, f64)],
    front: &[usize],
    chosen: Option<usize>,
    labels: (&str, &str),
) -> Result<(), PlotError> {
    area.fill(&WHITE).map_err(err)?;
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let Some(((x0, x1), (y0, y1))) = bounds(&finite) else {
        let style = ("sans-serif", 14).into_font().color(&BLACK);
        area.draw(&Text::new(
            "no setting has both figures: the logs need road_true",
            (10, 20),
            style,
        ))
        .map_err(err)?;
        return area.present().map_err(err);
    };
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(finite.iter().map(|&p| Circle::new(p, 3, OTHERS.filled())))
        .map_err(err)?;
    let on_front: Vec<(f64, f64)> = front
        .iter()
        .filter_map(|&i| points.get(i).copied())
        .collect();
    let colour = ROAD_COLOURS[0];
    chart
        .draw_series(LineSeries::new(
            on_front.iter().copied(),
            colour.stroke_width(2),
        ))
        .map_err(err)?;
    chart
        .draw_series(on_front.iter().map(|&p| Circle::new(p, 5, colour.filled())))
        .map_err(err)?;
    let mut rows = vec![("Pareto front", Mark::Dot(colour, 4))];
    if let Some(p) = chosen
        .and_then(|i| points.get(i))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
    {
        chart
            .draw_series([Circle::new(*p, 9, ROAD_COLOURS[4].stroke_width(2))])
            .map_err(err)?;
        rows.push(("best score", Mark::Ring(ROAD_COLOURS[4], 5)));
    }
    legend(&chart, SeriesLabelPosition::UpperRight, &rows)?;
    area.present().map_err(err)
}

/// The axes' ranges: the points' extent with 5 % room, and some room when all are equal.
fn bounds(points: &[(f64, f64)]) -> Option<((f64, f64), (f64, f64))> {
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            0.05 * lo.abs().max(1e-3)
        };
        (lo.is_finite()).then_some((lo - pad, hi + pad))
    };
    Some((
        range(&mut points.iter().map(|p| p.0))?,
        range(&mut points.iter().map(|p| p.1))?,
    ))
}

/// The same plot as an SVG document.
pub fn pareto_svg(
    points: &[(f64, f64)],
    front: &[usize],
    chosen: Option<usize>,
    labels: (&str, &str),
    size: (u32, u32),
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_pareto(&root, points, front, chosen, labels)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_finite_point_is_drawn_and_the_front_again_large() {
        let points = [(0.1, 5.0), (0.2, 1.0), (0.3, 4.0), (f64::NAN, 1.0)];
        let svg = pareto_svg(
            &points,
            &[0, 1],
            Some(1),
            ("wrong road", "latency [s]"),
            (400, 300),
        )
        .unwrap();
        // Three small grey dots, two front dots, the ring and the two legend marks.
        assert_eq!(svg.matches("<circle").count(), 3 + 2 + 1 + 2);
        assert_eq!(
            svg.matches(r#"r="5""#).count(),
            2 + 1,
            "front dots and the ring's legend"
        );
        assert!(svg.contains("Pareto front") && svg.contains("latency [s]"));
    }

    #[test]
    fn no_finite_point_says_why() {
        let svg = pareto_svg(&[(f64::NAN, 1.0)], &[], None, ("a", "b"), (300, 200)).unwrap();
        assert!(svg.contains("need road_true"));
        assert_eq!(svg.matches("<circle").count(), 0);
    }

    #[test]
    fn bounds_pad_the_extent() {
        let b = bounds(&[(0.0, 1.0), (1.0, 3.0)]).unwrap();
        assert_eq!(b, ((-0.05, 1.05), (0.9, 3.1)));
        assert_eq!(bounds(&[]), None);
        assert_eq!(bounds(&[(2.0, 2.0)]), Some(((1.9, 2.1), (1.9, 2.1))));
    }
}
