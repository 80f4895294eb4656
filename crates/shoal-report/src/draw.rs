//! Drawing helpers shared by the figures: the SVG canvas, text styles, pixel-space markers and
//! the legend panel. Markers are drawn in pixels (not metres) so they look the same at every
//! scale.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use shoal_geom::DVec2;

use crate::style;

/// The canvas every figure draws on.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// What drawing can fail with. The SVG backend writes into memory, so only a bug fails.
pub(crate) type DrawResult<T = ()> = Result<T, Box<dyn std::error::Error>>;

/// The font family written into the SVG; the viewer picks its own sans-serif face.
pub(crate) const FONT: &str = "sans-serif";

/// Draws a figure of `size` pixels into a String. A drawing failure yields a small SVG saying
/// so instead of a panic or a half-written document.
pub(crate) fn render(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> DrawResult) -> String {
    let mut buf = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        draw(&root).and_then(|()| root.present().map_err(Into::into))
    };
    match result {
        Ok(()) => buf,
        Err(e) => failure_svg(&e.to_string()),
    }
}

fn failure_svg(message: &str) -> String {
    let escaped = message
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    format!(
        "<svg width=\"600\" height=\"40\" viewBox=\"0 0 600 40\" xmlns=\"http://www.w3.org/2000/svg\">\n\
         <text x=\"10\" y=\"25\" font-family=\"sans-serif\" font-size=\"14\">drawing failed: {escaped}</text>\n</svg>\n"
    )
}

/// A text style of `size` px, anchored at `h` and vertically centred.
pub(crate) fn text(size: f64, color: &'static RGBColor, h: HPos) -> TextStyle<'static> {
    (FONT, plotters_font_size(size))
        .into_font()
        .color(color)
        .pos(Pos::new(h, VPos::Center))
}

/// The size to hand plotters for text of `size` px: it writes `font-size = size / 1.24`, so
/// pick the float whose quotient is exactly `size` and the SVG says `13`, not
/// `13.000000000000002`.
fn plotters_font_size(size: f64) -> f64 {
    let mut up = size * 1.24;
    let mut down = up;
    for _ in 0..16 {
        if up / 1.24 == size {
            return up;
        }
        if down / 1.24 == size {
            return down;
        }
        up = up.next_up();
        down = down.next_down();
    }
    size * 1.24
}

/// The figure's title and subtitle in the band at the top.
pub(crate) fn title(root: &Area<'_>, title: &str, subtitle: &str) -> DrawResult {
    root.draw(&Text::new(
        title.to_string(),
        (14, 16),
        text(17.0, &style::INK, HPos::Left),
    ))?;
    if !subtitle.is_empty() {
        root.draw(&Text::new(
            subtitle.to_string(),
            (14, 36),
            text(12.0, &style::INK, HPos::Left),
        ))?;
    }
    Ok(())
}

fn px(p: (i32, i32), offset: DVec2) -> (i32, i32) {
    (p.0 + offset.x.round() as i32, p.1 + offset.y.round() as i32)
}

/// A vehicle drawn as a triangle pointing along `heading` (rad, from +x counter-clockwise).
pub(crate) fn vehicle_marker(
    area: &Area<'_>,
    at: (i32, i32),
    heading: f64,
    color: RGBColor,
) -> DrawResult {
    // Pixel y grows downwards.
    let fwd = DVec2::new(heading.cos(), -heading.sin());
    let side = DVec2::new(-fwd.y, fwd.x);
    let pts = vec![
        px(at, fwd * 8.0),
        px(at, -fwd * 5.0 + side * 4.5),
        px(at, -fwd * 5.0 - side * 4.5),
    ];
    area.draw(&Polygon::new(pts.clone(), color.filled()))?;
    let mut outline = pts.clone();
    outline.push(pts[0]);
    area.draw(&PathElement::new(outline, WHITE.stroke_width(1)))?;
    Ok(())
}

/// A start marker: a hollow square.
pub(crate) fn start_marker(area: &Area<'_>, at: (i32, i32)) -> DrawResult {
    area.draw(&Rectangle::new(
        [(at.0 - 5, at.1 - 5), (at.0 + 5, at.1 + 5)],
        style::INK.stroke_width(2),
    ))?;
    Ok(())
}

/// The goal marker: a five-pointed star.
pub(crate) fn goal_marker(area: &Area<'_>, at: (i32, i32)) -> DrawResult {
    let pts: Vec<(i32, i32)> = (0..10)
        .map(|i| {
            let r = if i % 2 == 0 { 10.0 } else { 4.2 };
            let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * f64::from(i) / 5.0;
            px(at, DVec2::new(a.cos(), -a.sin()) * r)
        })
        .collect();
    area.draw(&Polygon::new(pts, style::GOAL.filled()))?;
    Ok(())
}

/// A formation-switch marker: a filled dot with a white rim.
pub(crate) fn switch_marker(area: &Area<'_>, at: (i32, i32)) -> DrawResult {
    area.draw(&Circle::new(at, 6, WHITE.filled()))?;
    area.draw(&Circle::new(at, 4, style::SWITCH.filled()))?;
    Ok(())
}

/// What a legend row shows before its label.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A line sample.
    Line {
        color: RGBColor,
        width: u32,
        dashed: bool,
    },
    /// A filled patch (obstacles, behaviours).
    Patch(RGBColor),
    /// A vehicle triangle joined by a formation line.
    Snapshot { vehicle: RGBColor, line: RGBColor },
    /// A vehicle triangle alone.
    Pose(RGBColor),
    /// The start square.
    Start,
    /// The goal star.
    Goal,
    /// The switch dot.
    Switch,
}

/// Height of one legend row, px.
pub(crate) const LEGEND_ROW: i32 = 20;

/// A legend row's swatch, `at` being the left end of its 28 px wide sample, vertically centred.
pub(crate) fn swatch(area: &Area<'_>, at: (i32, i32), swatch: Swatch) -> DrawResult {
    let (x, y) = at;
    match swatch {
        Swatch::Line {
            color,
            width,
            dashed,
        } => {
            if dashed {
                for k in 0..3 {
                    let x0 = x + k * 10;
                    area.draw(&PathElement::new(
                        vec![(x0, y), (x0 + 6, y)],
                        color.stroke_width(width),
                    ))?;
                }
            } else {
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 28, y)],
                    color.stroke_width(width),
                ))?;
            }
        }
        Swatch::Patch(color) => {
            area.draw(&Rectangle::new(
                [(x + 4, y - 6), (x + 24, y + 6)],
                color.filled(),
            ))?;
        }
        Swatch::Snapshot { vehicle, line } => {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 26, y)],
                line.stroke_width(1),
            ))?;
            vehicle_marker(area, (x + 14, y), 0.0, vehicle)?;
        }
        Swatch::Pose(color) => vehicle_marker(area, (x + 14, y), 0.0, color)?,
        Swatch::Start => start_marker(area, (x + 14, y))?,
        Swatch::Goal => goal_marker(area, (x + 14, y))?,
        Swatch::Switch => switch_marker(area, (x + 14, y))?,
    }
    Ok(())
}

/// A vertical legend: one row per entry, starting at `origin` (top left) of `area`.
pub(crate) fn legend_column(
    area: &Area<'_>,
    origin: (i32, i32),
    entries: &[(Swatch, String)],
) -> DrawResult {
    for (k, (sw, label)) in entries.iter().enumerate() {
        let y = origin.1 + LEGEND_ROW / 2 + k as i32 * LEGEND_ROW;
        swatch(area, (origin.0, y), *sw)?;
        area.draw(&Text::new(
            label.clone(),
            (origin.0 + 36, y),
            text(12.0, &style::INK, HPos::Left),
        ))?;
    }
    Ok(())
}

/// Rough width of `label` in px at `size` px (sans-serif averages about 0.58 em per character).
pub(crate) fn text_width(label: &str, size: f64) -> i32 {
    (label.chars().count() as f64 * size * 0.58).ceil() as i32
}
