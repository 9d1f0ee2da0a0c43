//! The curve of the paper's Fig. 4(d) (`tvl damping --plot`): the apparent
//! damping ratio of a random layer against the scatter of its paths, from the
//! half-power bandwidth and from the least-squares fit, over the material
//! damping of its springs.

use plotters::prelude::*;

use super::style::{self, LINE, THIN};
use crate::damping::Point;
use crate::number;

/// The curve as SVG: apparent damping (%) against cov (%).
pub fn render(points: &[Point], damp: f64, title: &str) -> Result<String, Box<dyn std::error::Error>> {
    let mut svg = String::new();
    {
        let (half_power, least_squares, material) = (style::PALETTE[0], style::PALETTE[1], style::KEY_GREY);
        let x_hi = points.iter().map(|p| 100.0 * p.cov).fold(0.0f64, f64::max).max(1.0) * 1.05;
        let y_hi = points.iter().map(|p| 100.0 * p.half_power.max(p.least_squares)).fold(100.0 * damp, f64::max);
        let y_hi = (y_hi * 1.1).max(1.0);
        let root = SVGBackend::with_string(&mut svg, (style::WIDTH, style::HEIGHT)).into_drawing_area();
        let body = style::page(&root, title)?;
        let mut chart =
            style::chart(&body, style::MARGIN_RIGHT, style::Y_LABEL_AREA).build_cartesian_2d(0.0..x_hi, 0.0..y_hi)?;
        let whole = |v: &f64| number::fixed(*v, 0);
        style::mesh(
            &mut chart,
            "Coefficient of variation of the paths (%)",
            "Apparent damping ratio ξ (%)",
            &whole,
            &whole,
        )?;
        let key = |c: RGBColor, w: u32| {
            move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + style::SERIES_KEY, y)], c.stroke_width(w))
        };
        let series = |f: fn(&Point) -> f64| points.iter().map(move |p| (100.0 * p.cov, 100.0 * f(p)));
        chart
            .draw_series(LineSeries::new(series(|p| p.half_power), half_power.stroke_width(LINE)))?
            .label("half-power bandwidth")
            .legend(key(half_power, LINE));
        chart
            .draw_series(series(|p| p.half_power).map(|(x, y)| Circle::new((x, y), style::DOT, half_power.filled())))?;
        chart
            .draw_series(LineSeries::new(series(|p| p.least_squares), least_squares.stroke_width(LINE)))?
            .label("least-squares SDOF fit")
            .legend(key(least_squares, LINE));
        chart.draw_series(
            series(|p| p.least_squares).map(|(x, y)| Circle::new((x, y), style::DOT, least_squares.filled())),
        )?;
        chart
            .draw_series(LineSeries::new(vec![(0.0, 100.0 * damp), (x_hi, 100.0 * damp)], material.stroke_width(THIN)))?
            .label("material damping")
            .legend(key(material, THIN));
        style::series_legend(&mut chart)?;
        root.present()?;
    }
    Ok(svg)
}
