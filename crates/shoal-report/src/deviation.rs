//! Formation deviation over time with the recovery threshold, and the behaviour timeline of
//! every vehicle underneath (the paper's δ figures, with the behaviour selection made visible).

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use shoal_sim::record::BEHAVIORS;
use shoal_sim::{Recording, Scenario};

use crate::draw::{self, Area, DrawResult, Swatch};
use crate::num::{fixed, opt};
use crate::style;

/// How [`deviation_svg`] draws a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DeviationOptions {
    /// The algorithm's name, shown in the title next to the scenario's (empty: left out).
    pub algorithm: String,
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

const WIDTH: u32 = 1000;
const MARGIN: u32 = 14;
const TITLE_H: u32 = 50;
const Y_LABEL_W: u32 = 92;
const DELTA_H: u32 = 330;
const NOTE_H: u32 = 56;
const BAND_H: u32 = 26;
const X_LABEL_H: u32 = 44;
const LEGEND_H: u32 = 34;

/// One behaviour held from `from` to `to` (s).
struct Run {
    from: f64,
    to: f64,
    name: &'static str,
}

/// Vehicle `id`'s behaviours as runs of equal consecutive frames.
fn behaviour_runs(recording: &Recording, id: usize, end: f64) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for frame in &recording.frames {
        let Some(v) = frame.vehicles.iter().find(|v| v.id == id) else {
            continue;
        };
        let name = v.behavior.name();
        match runs.last_mut() {
            Some(last) if last.name == name => last.to = frame.time_s,
            Some(last) => {
                last.to = frame.time_s;
                runs.push(Run {
                    from: frame.time_s,
                    to: frame.time_s,
                    name,
                });
            }
            None => runs.push(Run {
                from: frame.time_s,
                to: frame.time_s,
                name,
            }),
        }
    }
    if let Some(last) = runs.last_mut() {
        last.to = last.to.max(end);
    }
    runs
}

fn time_chart<'a, 'b>(
    area: &'a Area<'b>,
    x: (f64, f64),
    y: (f64, f64),
    x_label_h: u32,
) -> DrawResult<Chart<'a, 'b>> {
    Ok(ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_top(4)
        .x_label_area_size(x_label_h)
        .y_label_area_size(Y_LABEL_W)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?)
}

fn switch_lines(chart: &mut Chart<'_, '_>, recording: &Recording, y: (f64, f64)) -> DrawResult {
    for s in &recording.switches {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(s.time_s, y.0), (s.time_s, y.1)],
            style::SWITCH.stroke_width(1),
        )))?;
    }
    Ok(())
}

fn draw_delta(
    root: &Area<'_>,
    area: &Area<'_>,
    scenario: &Scenario,
    recording: &Recording,
    x: (f64, f64),
) -> DrawResult {
    let threshold = scenario.recovery_threshold;
    let top = recording
        .frames
        .iter()
        .filter_map(|f| f.delta)
        .filter(|d| d.is_finite())
        .fold(threshold, f64::max)
        .max(1.0)
        * 1.15;
    let mut chart = time_chart(area, x, (0.0, top), 30)?;
    let fmt = |v: &f64| fixed(*v, usize::from(top < 10.0));
    let tfmt = |v: &f64| fixed(*v, 0);
    chart
        .configure_mesh()
        .bold_line_style(style::GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(style::INK)
        .label_style(draw::text(11.0, &style::INK, HPos::Center))
        .axis_desc_style(draw::text(14.0, &style::INK, HPos::Center))
        .x_label_formatter(&tfmt)
        .y_label_formatter(&fmt)
        .y_desc("formation deviation δ (m)")
        .draw()?;
    // The threshold below which the formation counts as recovered.
    chart.draw_series(DashedLineSeries::new(
        [(x.0, threshold), (x.1, threshold)],
        8,
        5,
        style::GOAL.stroke_width(1),
    ))?;
    let (right, _) = chart.backend_coord(&(x.1, threshold));
    let (_, ty) = chart.backend_coord(&(x.0, threshold));
    root.draw(&Text::new(
        format!("recovery threshold {} m", fixed(threshold, 1)),
        (right - 6, ty - 9),
        draw::text(11.0, &style::GOAL, HPos::Right),
    ))?;
    // δ, broken where it is missing.
    let mut segment: Vec<(f64, f64)> = Vec::new();
    let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
    for f in &recording.frames {
        match f.delta.filter(|d| d.is_finite()) {
            Some(d) => segment.push((f.time_s, d)),
            None if !segment.is_empty() => segments.push(std::mem::take(&mut segment)),
            None => {}
        }
    }
    if !segment.is_empty() {
        segments.push(segment);
    }
    for s in segments {
        chart.draw_series(LineSeries::new(s, style::LEADER.stroke_width(2)))?;
    }
    switch_lines(&mut chart, recording, (0.0, top))?;
    for (k, s) in recording.switches.iter().enumerate() {
        let (sx, _) = chart.backend_coord(&(s.time_s, top));
        let (_, sy) = chart.backend_coord(&(x.0, top));
        root.draw(&Text::new(
            format!("→ {}", style::kind_name(s.to)),
            (sx + 4, sy + 10 + (k as i32 % 2) * 14),
            draw::text(11.0, &style::SWITCH, HPos::Left),
        ))?;
    }
    Ok(())
}

fn draw_note(area: &Area<'_>, note: &str) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        note.to_string(),
        ((w / 2) as i32, (h / 2) as i32),
        draw::text(14.0, &style::INK, HPos::Center),
    ))?;
    Ok(())
}

fn draw_timeline(
    root: &Area<'_>,
    area: &Area<'_>,
    recording: &Recording,
    n: usize,
    x: (f64, f64),
) -> DrawResult {
    let rows = n.max(1) as f64;
    let mut chart = time_chart(area, x, (0.0, rows), X_LABEL_H)?;
    let tfmt = |v: &f64| fixed(*v, 0);
    let none = |_: &f64| String::new();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .bold_line_style(style::GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(style::INK)
        .y_labels(0)
        .label_style(draw::text(11.0, &style::INK, HPos::Center))
        .axis_desc_style(draw::text(14.0, &style::INK, HPos::Center))
        .x_label_formatter(&tfmt)
        .y_label_formatter(&none)
        .x_desc("time (s)")
        .draw()?;
    for id in 0..n {
        // The leader on top.
        let y0 = (n - 1 - id) as f64;
        for run in behaviour_runs(recording, id, x.1) {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(run.from, y0 + 0.14), (run.to, y0 + 0.86)],
                style::behavior(run.name).filled(),
            )))?;
        }
        let (left, cy) = chart.backend_coord(&(x.0, y0 + 0.5));
        root.draw(&Text::new(
            style::vehicle_label(id),
            (left - 8, cy),
            draw::text(12.0, &style::INK, HPos::Right),
        ))?;
    }
    switch_lines(&mut chart, recording, (0.0, rows))?;
    Ok(())
}

fn draw_behaviour_legend(area: &Area<'_>, recording: &Recording) -> DrawResult {
    let mut x = (MARGIN + Y_LABEL_W) as i32;
    let y = (LEGEND_H / 2) as i32;
    let present = |name: &str| {
        recording
            .frames
            .iter()
            .any(|f| f.vehicles.iter().any(|v| v.behavior.name() == name))
    };
    for kind in BEHAVIORS {
        let name = kind.name();
        if !present(name) {
            continue;
        }
        draw::swatch(area, (x, y), Swatch::Patch(style::behavior(name)))?;
        area.draw(&Text::new(
            name.to_string(),
            (x + 30, y),
            draw::text(12.0, &style::INK, HPos::Left),
        ))?;
        x += 30 + draw::text_width(name, 12.0) + 18;
    }
    if !recording.switches.is_empty() {
        draw::swatch(
            area,
            (x, y),
            Swatch::Line {
                color: style::SWITCH,
                width: 1,
                dashed: false,
            },
        )?;
        area.draw(&Text::new(
            "formation switch".to_string(),
            (x + 34, y),
            draw::text(12.0, &style::INK, HPos::Left),
        ))?;
    }
    Ok(())
}

/// Formation deviation δ over time with the dashed recovery threshold, and underneath one band
/// per vehicle coloured by its behaviour frame by frame; formation switches are vertical lines
/// through both. A single vehicle has no δ: the figure shows its timeline and says so.
pub fn deviation_svg(
    scenario: &Scenario,
    recording: &Recording,
    options: &DeviationOptions,
) -> String {
    let n = scenario.vehicles.len().max(
        recording
            .frames
            .iter()
            .map(|f| f.vehicles.len())
            .max()
            .unwrap_or(0),
    );
    let has_delta = recording
        .frames
        .iter()
        .any(|f| f.delta.is_some_and(f64::is_finite));
    let top_h = if has_delta { DELTA_H } else { NOTE_H };
    let timeline_h = n.max(1) as u32 * BAND_H + X_LABEL_H + MARGIN + 4;
    let size = (WIDTH, TITLE_H + top_h + timeline_h + LEGEND_H);
    let t0 = recording.frames.first().map_or(0.0, |f| f.time_s);
    let t1 = recording
        .frames
        .last()
        .map_or(scenario.duration_s, |f| f.time_s)
        .max(t0 + 1.0);
    let name = if options.algorithm.is_empty() {
        scenario.name.clone()
    } else {
        format!("{} — {}", scenario.name, options.algorithm)
    };
    let title = format!("{name}: formation deviation and behaviours");
    let subtitle = if has_delta {
        let recovery = if recording.recovery_pending {
            "not recovered by the end".to_string()
        } else {
            format!("{} s", opt(recording.recovery_times_s.last().copied(), 1))
        };
        format!(
            "mean δ {} m · final δ {} m · recovery time {} · threshold {} m",
            opt(recording.mean_delta_m, 2),
            opt(recording.final_delta_m, 2),
            recovery,
            fixed(scenario.recovery_threshold, 1)
        )
    } else {
        String::new()
    };
    draw::render(size, |root| {
        root.fill(&WHITE)?;
        draw::title(root, &title, &subtitle)?;
        let (_, body) = root.split_vertically(TITLE_H);
        let (top, rest) = body.split_vertically(top_h);
        let (timeline, legend) = rest.split_vertically(timeline_h);
        if has_delta {
            draw_delta(root, &top, scenario, recording, (t0, t1))?;
        } else if n <= 1 {
            draw_note(&top, "single vehicle: no formation deviation")?;
        } else {
            draw_note(&top, "no formation deviation recorded")?;
        }
        draw_timeline(root, &timeline, recording, n, (t0, t1))?;
        draw_behaviour_legend(&legend, recording)?;
        Ok(())
    })
}
