//! Cost against room level (`tvl optimize --plot`): every design as a grey
//! dot, the Pareto front as its designs joined by a step line (the quietest
//! level to be had for a cost: flat until the next design of the front, which
//! invents no design between two), the limit as a dashed line labelled where
//! it hides no point, the cheapest design that meets it ringed and labelled,
//! and a legend naming each.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::linear_axis;
use super::style::{self, font, LINE, THIN};
use super::svg::{Frame, Overlay};
use crate::number;

/// What the figure holds: points are (cost per metre, room level in dB(A)).
pub struct Pareto<'a> {
    pub title: &'a str,
    /// Every design that has a cost.
    pub designs: &'a [(f64, f64)],
    /// Those of `designs` that meet the limit but break a `require`: drawn
    /// as rings, not dots (empty without requirements).
    pub broken: &'a [(f64, f64)],
    /// The Pareto front, cheapest first.
    pub front: &'a [(f64, f64)],
    /// The limit, in the y axis's unit (NaN: none).
    pub limit: f64,
    /// The y axis's title.
    pub y_title: &'a str,
    /// The y values' unit, as the labels write it (`dB(A)`).
    pub unit: &'a str,
    /// The limit line's label.
    pub limit_label: String,
    /// The cheapest design that meets the limit and its label (its choices).
    pub cheapest: Option<((f64, f64), String)>,
    /// The figure's size, px.
    pub size: (u32, u32),
}

/// The figure as SVG of the default size: `designs` and `front` as in [`Pareto`].
#[cfg(test)]
pub fn render(title: &str, designs: &[(f64, f64)], front: &[(f64, f64)], limit: f64) -> Result<String, String> {
    draw(&Pareto {
        title,
        designs,
        broken: &[],
        front,
        limit,
        y_title: ROOM_LEVEL,
        unit: "dB(A)",
        limit_label: format!("limit {} dB(A)", number::level(limit)),
        cheapest: None,
        size: (style::WIDTH, style::HEIGHT),
    })
}

/// The y axis title of a figure of room levels.
pub const ROOM_LEVEL: &str = "Room level L_pA (dB(A))";

/// The y axis title of a figure of exceedances (several receivers or per-band limits).
pub const EXCEEDANCE: &str = "Governing exceedance L − (limit − margin) (dB)";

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

/// The front as a step line: from each design level to the next design's
/// cost, then down to its level.
pub fn steps(front: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut pts = Vec::with_capacity(2 * front.len());
    for (i, &p) in front.iter().enumerate() {
        if i > 0 {
            pts.push((p.0, front[i - 1].1));
        }
        pts.push(p);
    }
    pts
}

/// The figure as an SVG document.
pub fn draw(fig: &Pareto) -> Result<String, String> {
    let mut svg = String::new();
    let overlay = draw_into(fig, &mut svg).map_err(|e| e.to_string())?;
    overlay.add_to(&mut svg);
    Ok(svg)
}

fn draw_into(fig: &Pareto, svg: &mut String) -> Result<Overlay, Box<dyn std::error::Error>> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let designs: Vec<(f64, f64)> = fig.designs.iter().filter(finite).copied().collect();
    let front: Vec<(f64, f64)> = fig.front.iter().filter(finite).copied().collect();
    let (x0, x1) = range(designs.iter().map(|p| p.0), f64::NAN);
    let (y0, y1) = range(designs.iter().map(|p| p.1), fig.limit);
    let (x, y) = (linear_axis(x0, x1), linear_axis(y0, y1));
    let (front_colour, limit_colour, best_colour) = (style::PALETTE[0], style::PALETTE[1], style::PALETTE[2]);

    let root = SVGBackend::with_string(svg, fig.size).into_drawing_area();
    let body = style::page(&root, fig.title)?;
    let mut chart =
        style::chart(&body, style::MARGIN_RIGHT, style::Y_LABEL_AREA).build_cartesian_2d(x.clone(), y.clone())?;
    let tick = |v: &f64| number::tick_linear(*v);
    style::mesh(&mut chart, "Cost per metre of track (the file's currency per m)", fig.y_title, &tick, &tick)?;
    let frame = Frame::through(x.range, y.range, |p| chart.backend_coord(&p));
    let mut overlay = Overlay::default();
    // Page positions of every design and of points along the front's steps
    // and the limit line: what the labels and the legend must not hide.
    let dots: Vec<(f64, f64)> = designs.iter().map(|&p| frame.map(p)).collect();
    let front_page: Vec<(f64, f64)> = steps(&front).into_iter().map(|p| frame.map(p)).collect();
    let mut marks = dots.clone();
    let mut along = |a: (f64, f64), b: (f64, f64)| {
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / 3.0).ceil().max(1.0) as usize;
        marks.extend(
            (0..=n).map(|i| (a.0 + (b.0 - a.0) * i as f64 / n as f64, a.1 + (b.1 - a.1) * i as f64 / n as f64)),
        );
    };
    for w in front_page.windows(2) {
        along(w[0], w[1]);
    }
    let limit_line =
        fig.limit.is_finite().then(|| (frame.map((x.range.0, fig.limit)), frame.map((x.range.1, fig.limit))));
    if let Some((a, b)) = limit_line {
        along(a, b);
    }
    let covers = |a: (f64, f64), b: (f64, f64), pts: &[(f64, f64)]| {
        pts.iter().any(|d| d.0 >= a.0 - 4.0 && d.0 <= b.0 + 4.0 && d.1 >= a.1 - 4.0 && d.1 <= b.1 + 4.0)
    };
    // The legend's box: the first corner of the plot where it hides nothing.
    let broken: Vec<(f64, f64)> = fig.broken.iter().filter(finite).map(|&p| frame.map(p)).collect();
    let entries_n =
        2 + fig.limit.is_finite() as usize + fig.cheapest.is_some() as usize + (!broken.is_empty()) as usize;
    let legend_names =
        ["design", "Pareto front", "limit", "cheapest that meets the limit", "meets the limit, breaks a requirement"];
    let lw = legend_names.iter().map(|e| style::text_width(e, style::LEGEND_PX)).max().unwrap_or(0) as f64 + 60.0;
    let lh = (style::LEGEND_ROW * entries_n as i32 + 8) as f64;
    let (pl, pr, pt, pb) = (frame.px.0, frame.px.1, frame.py.1, frame.py.0);
    let corners =
        [(pr - lw - 8.0, pt + 8.0), (pr - lw - 8.0, pb - lh - 8.0), (pl + 8.0, pt + 8.0), (pl + 8.0, pb - lh - 8.0)];
    let legend_at = *corners.iter().find(|c| !covers(**c, (c.0 + lw, c.1 + lh), &marks)).unwrap_or(&corners[0]);
    let legend_box = (legend_at, (legend_at.0 + lw, legend_at.1 + lh));
    let in_legend = |a: (f64, f64), b: (f64, f64)| {
        a.0 < legend_box.1 .0 && b.0 > legend_box.0 .0 && a.1 < legend_box.1 .1 && b.1 > legend_box.0 .1
    };
    let clear = |a: (f64, f64), b: (f64, f64)| !covers(a, b, &marks) && !in_legend(a, b);
    let (on, off) = style::dash(THIN);
    if let Some((a, b)) = limit_line {
        overlay.line(&[a, b], limit_colour, THIN + 1, Some((on, off)));
        // The label: above the line at the right, else below, else at the
        // left, wherever it covers no design.
        let label = fig.limit_label.clone();
        let (w, h) = (style::text_width(&label, style::TICK_PX) as f64, style::TICK_PX as f64 + 2.0);
        let mut spots = vec![];
        // Along the line from the right, above then below, in steps of a label.
        let mut at = b.0 - 6.0 - w;
        while at >= a.0 + 6.0 {
            spots.push((at, a.1 - 5.0 - h, HPos::Left));
            spots.push((at, a.1 + 5.0, HPos::Left));
            at -= w / 2.0;
        }
        spots.push((b.0 - 6.0 - w, a.1 - 5.0 - h, HPos::Left));
        // The label's own line is not an obstacle to it.
        let clear_of_dots = |p: (f64, f64), q: (f64, f64)| !covers(p, q, &dots) && !in_legend(p, q);
        let spot = spots.iter().find(|s| clear_of_dots((s.0, s.1), (s.0 + w, s.1 + h))).unwrap_or(&spots[0]);
        let text = font(style::TICK_PX).color(&limit_colour).pos(Pos::new(spot.2, VPos::Top));
        root.draw(&Text::new(label, (spot.0.round() as i32, spot.1.round() as i32), text))?;
    }
    for &d in &dots {
        if broken.contains(&d) {
            overlay.ring(d, style::DOT as f64 + 1.0, style::KEY_GREY, THIN);
        } else {
            overlay.dot(d, style::DOT as f64, style::KEY_GREY);
        }
    }
    overlay.line(&front_page, front_colour, LINE, None);
    for &p in &front {
        overlay.dot(frame.map(p), style::DOT as f64 + 1.5, front_colour);
    }
    if let Some((p, label)) = &fig.cheapest {
        if p.0.is_finite() && p.1.is_finite() {
            let at = frame.map(*p);
            overlay.ring(at, style::DOT as f64 + 6.0, best_colour, LINE);
            let lines = [
                format!(
                    "cheapest that meets the limit: {} per m, {} {}",
                    number::money(p.0),
                    number::level(p.1),
                    fig.unit
                ),
                label.clone(),
            ];
            let w = lines.iter().map(|l| style::text_width(l, style::TICK_PX)).max().unwrap_or(0) as f64;
            let h = 2.0 * (style::TICK_PX as f64 + 4.0);
            // Beside the point, where it stays in the plot and hides nothing.
            let inside =
                |p: (f64, f64)| p.0 >= pl + 2.0 && p.0 + w <= pr - 2.0 && p.1 >= pt + 2.0 && p.1 + h <= pb - 2.0;
            let (right, left) = (at.0 + 12.0, at.0 - 12.0 - w);
            let (below, above) = (at.1 + 12.0, at.1 - 12.0 - h);
            let far_above = at.1 - 40.0 - h;
            let far_below = at.1 + 40.0;
            let spots = [
                (right, above),
                (right, below),
                (left, above),
                (left, below),
                (right, far_above),
                (right, far_below),
                (left, far_above),
                (left, far_below),
            ];
            let (x0, y0) = spots
                .iter()
                .copied()
                .find(|&p| inside(p) && clear(p, (p.0 + w, p.1 + h)))
                .or_else(|| spots.iter().copied().find(|&p| inside(p)))
                .unwrap_or((right.min(pr - w - 2.0).max(pl + 2.0), above.max(pt + 2.0)));
            for (i, l) in lines.iter().enumerate() {
                let style = font(style::TICK_PX).color(&style::TEXT).pos(Pos::new(HPos::Left, VPos::Top));
                root.draw(&Text::new(
                    l.clone(),
                    (x0.round() as i32, (y0 + i as f64 * (style::TICK_PX as f64 + 4.0)).round() as i32),
                    style,
                ))?;
            }
        }
    }

    // The legend, in the upper right corner of the plot.
    let mut entries: Vec<(&str, RGBColor)> = vec![("design", style::KEY_GREY), ("Pareto front", front_colour)];
    if fig.limit.is_finite() {
        entries.push(("limit", limit_colour));
    }
    if fig.cheapest.is_some() {
        entries.push(("cheapest that meets the limit", best_colour));
    }
    if !broken.is_empty() {
        entries.push(("meets the limit, breaks a requirement", style::KEY_GREY));
    }
    let row = style::LEGEND_ROW;
    let (lx, ly) = (legend_at.0.round() as i32, legend_at.1.round() as i32);
    let (lw, lh) = (lw.round() as i32, lh.round() as i32);
    root.draw(&Rectangle::new([(lx, ly), (lx + lw, ly + lh)], WHITE.mix(0.9).filled()))?;
    root.draw(&Rectangle::new([(lx, ly), (lx + lw, ly + lh)], style::FRAME.stroke_width(THIN)))?;
    for (i, (text, colour)) in entries.iter().enumerate() {
        let yc = ly + 4 + row / 2 + row * i as i32;
        let key = (lx + 12, lx + 42);
        match i {
            0 => {
                root.draw(&Circle::new(((key.0 + key.1) / 2, yc), style::DOT, colour.filled()))?;
            }
            1 => {
                let step = vec![(key.0, yc - 5), (key.0 + 15, yc - 5), (key.0 + 15, yc + 5), (key.1, yc + 5)];
                root.draw(&PathElement::new(step, colour.stroke_width(LINE)))?;
                root.draw(&Circle::new((key.0 + 15, yc + 5), style::DOT + 1, colour.filled()))?;
            }
            _ if text.starts_with("meets the limit") => {
                root.draw(&Circle::new(((key.0 + key.1) / 2, yc), style::DOT + 1, colour.stroke_width(THIN)))?;
            }
            _ if *text == "limit" => {
                root.draw(&DashedPathElement::new(vec![(key.0, yc), (key.1, yc)], on, off, colour.stroke_width(LINE)))?;
            }
            _ => {
                root.draw(&Circle::new(((key.0 + key.1) / 2, yc), style::DOT + 6, colour.stroke_width(LINE)))?;
            }
        }
        let left = font(style::LEGEND_PX).color(&style::TEXT).pos(Pos::new(HPos::Left, VPos::Center));
        root.draw(&Text::new(text.to_string(), (lx + 50, yc), left))?;
    }
    root.present()?;
    Ok(overlay)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_is_a_staircase_through_its_designs() {
        let s = steps(&[(1.0, 30.0), (2.0, 28.0), (4.0, 27.0)]);
        assert_eq!(s, [(1.0, 30.0), (2.0, 30.0), (2.0, 28.0), (4.0, 28.0), (4.0, 27.0)]);
        assert!(steps(&[]).is_empty());
    }
}
