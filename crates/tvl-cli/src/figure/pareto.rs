//! Cost against room level (`tvl optimize --plot`): every design as a grey
//! dot, the Pareto front as a line through its designs, the limit as a
//! dashed line with its value.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::linear_axis;
use super::style::{self, font, LINE, THIN};
use crate::number;

/// The figure as SVG: `designs` and `front` are (cost per metre, room level
/// in dB(A)) points, the front cheapest first; `limit` is in dB(A).
pub fn render(title: &str, designs: &[(f64, f64)], front: &[(f64, f64)], limit: f64) -> Result<String, String> {
    let mut svg = String::new();
    draw(title, designs, front, limit, &mut svg).map_err(|e| e.to_string())?;
    Ok(svg)
}

/// The range of `values` (and `also`, if finite), or 0 … 1 when none is finite.
fn range(values: impl Iterator<Item = f64>, also: f64) -> (f64, f64) {
    let (lo, hi) = values
        .chain(std::iter::once(also))
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

fn draw(
    title: &str,
    designs: &[(f64, f64)],
    front: &[(f64, f64)],
    limit: f64,
    svg: &mut String,
) -> Result<(), Box<dyn std::error::Error>> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let designs: Vec<(f64, f64)> = designs.iter().filter(finite).copied().collect();
    let front: Vec<(f64, f64)> = front.iter().filter(finite).copied().collect();
    let (x0, x1) = range(designs.iter().map(|p| p.0), f64::NAN);
    let (y0, y1) = range(designs.iter().map(|p| p.1), limit);
    let (x, y) = (linear_axis(x0, x1), linear_axis(y0, y1));
    let (front_colour, limit_colour) = (style::PALETTE[0], style::PALETTE[1]);

    let root = SVGBackend::with_string(svg, (style::WIDTH, style::HEIGHT)).into_drawing_area();
    let body = style::page(&root, title)?;
    let mut chart =
        style::chart(&body, style::MARGIN_RIGHT, style::Y_LABEL_AREA).build_cartesian_2d(x.clone(), y.clone())?;
    let tick = |v: &f64| number::tick_linear(*v);
    style::mesh(&mut chart, "Cost per metre of track", "Room level (dB(A))", &tick, &tick)?;
    if limit.is_finite() {
        let (on, off) = style::dash(THIN);
        let line = vec![(x.range.0, limit), (x.range.1, limit)];
        chart.draw_series(std::iter::once(DashedPathElement::new(line, on, off, limit_colour.stroke_width(THIN))))?;
        let label = format!("limit {} dB(A)", number::level(limit));
        let at = chart.backend_coord(&(x.range.1, limit));
        let text = font(style::TICK_PX).color(&limit_colour).pos(Pos::new(HPos::Right, VPos::Bottom));
        chart.plotting_area().strip_coord_spec().draw(&Text::new(label, (at.0 - 4, at.1 - 4), text))?;
    }
    chart.draw_series(designs.iter().map(|&p| Circle::new(p, style::DOT, style::KEY_GREY.filled())))?;
    chart.draw_series(LineSeries::new(front.iter().copied(), front_colour.stroke_width(LINE)))?;
    chart.draw_series(front.iter().map(|&p| Circle::new(p, style::DOT + 1, front_colour.filled())))?;
    root.present()?;
    Ok(())
}
