//! The scene as the paper draws it (its Figs. 9-21): obstacles, tracks, formation snapshots,
//! starts, goal, formation switches; and the overlay of several algorithms on one scene.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use shoal_geom::DVec2;
use shoal_sim::{Frame, Recording, Scenario};

use crate::draw::{self, Area, DrawResult, Swatch};
use crate::num::fixed;
use crate::style;
use crate::view::{self, Bounds};

/// How [`scene_svg`] draws a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneOptions {
    /// The algorithm's name, shown in the title next to the scenario's (empty: left out).
    pub algorithm: String,
    /// Interval between formation snapshots, s (the paper shows the group every so often so
    /// its shape can be read off the figure). Not finite or not positive: start and end only.
    pub snapshot_every_s: f64,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            algorithm: String::new(),
            snapshot_every_s: 30.0,
        }
    }
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

const MARGIN: u32 = 14;
const TITLE_H: u32 = 50;
const X_LABEL_H: u32 = 44;
const Y_LABEL_W: u32 = 62;
const LEGEND_W: u32 = 200;
const PLOT_MAX: (u32, u32) = (1000, 720);
const PLOT_MIN: (u32, u32) = (320, 160);
/// At most this many formation snapshots, whatever the interval.
const MAX_SNAPSHOTS: usize = 200;
/// A scene drawn so small that the group at a formation switch spans fewer pixels than this (a
/// long thin waterway, a long channel) gets a zoomed panel at each switch below it: drawn
/// whole, the group's tracks lie on top of each other.
const INSET_BELOW_PX: f64 = 30.0;
/// At most this many panels (the first switches).
const MAX_INSETS: usize = 4;
/// A panel's height, pixels (its title included).
const INSET_H: u32 = 300;
/// A panel's title row, pixels.
const INSET_TITLE_H: u32 = 22;
/// A panel spans at least this much, m, and at least this many times the group's spread at the
/// switch (the farthest follower from the leader, either way), across its shorter side.
const INSET_MIN_SPAN_M: f64 = 60.0;
const INSET_SPREAD: f64 = 1.5;
/// In a panel the group is shown every this many seconds.
const INSET_SNAPSHOT_S: f64 = 20.0;

/// The vehicles of a recording: the scenario's, or more if the frames say so.
fn vehicle_count(scenario: &Scenario, recording: &Recording) -> usize {
    let in_frames = recording
        .frames
        .iter()
        .map(|f| f.vehicles.len())
        .max()
        .unwrap_or(0);
    scenario.vehicles.len().max(in_frames)
}

/// Vehicle `id`'s track: its finite positions, frame by frame.
fn track(frames: &[Frame], id: usize) -> Vec<DVec2> {
    frames
        .iter()
        .filter_map(|f| f.vehicles.iter().find(|v| v.id == id))
        .map(|v| v.pose.position)
        .filter(|p| p.is_finite())
        .collect()
}

/// Everything the vehicles did, for the window.
fn action<'r>(
    scenario: &'r Scenario,
    recordings: impl Iterator<Item = &'r Recording> + 'r,
) -> impl Iterator<Item = DVec2> + 'r {
    let tracks = recordings.flat_map(|r| {
        r.frames
            .iter()
            .flat_map(|f| f.vehicles.iter().map(|v| v.pose.position))
    });
    scenario
        .vehicles
        .iter()
        .map(|v| v.start.position)
        .chain(std::iter::once(scenario.goal))
        .chain(tracks)
}

/// The scene's layout: window in metres and canvas size in pixels.
struct Layout {
    window: Bounds,
    size: (u32, u32),
}

fn layout(window: Bounds, legend_rows: usize) -> Layout {
    let plot = view::plot_pixels(&window, PLOT_MAX, PLOT_MIN);
    let legend_h = legend_rows as u32 * draw::LEGEND_ROW as u32 + 2 * MARGIN;
    let chart_h = plot.1 + X_LABEL_H + 2 * MARGIN;
    Layout {
        window,
        size: (
            plot.0 + Y_LABEL_W + 2 * MARGIN + LEGEND_W,
            TITLE_H + chart_h.max(legend_h),
        ),
    }
}

/// Builds the chart in `area` with equal x and y scales over `window`, and draws its axes.
fn scene_chart<'a, 'b>(area: &'a Area<'b>, window: &Bounds) -> DrawResult<Chart<'a, 'b>> {
    let build = |w: &Bounds| {
        ChartBuilder::on(area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_H)
            .y_label_area_size(Y_LABEL_W)
            .build_cartesian_2d(w.min.x..w.max.x, w.min.y..w.max.y)
    };
    // Build once to learn the plotting area's pixels, then again with equal scales on it.
    let pixels = build(window)?.plotting_area().dim_in_pixel();
    let w = view::equal_aspect(window, pixels);
    let mut chart = build(&w)?;
    let decimals = usize::from(w.size().max_element() < 20.0);
    let fmt = move |v: &f64| fixed(*v, decimals);
    chart
        .configure_mesh()
        .x_labels((pixels.0 / 80).max(3) as usize)
        .y_labels((pixels.1 / 80).max(3) as usize)
        .bold_line_style(style::GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(style::INK)
        .label_style(draw::text(11.0, &style::INK, HPos::Center))
        .axis_desc_style(draw::text(14.0, &style::INK, HPos::Center))
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()?;
    Ok(chart)
}

/// Obstacles overlapping the visible window, clipped to it, filled grey with a darker rim.
fn draw_obstacles(chart: &mut Chart<'_, '_>, scenario: &Scenario) -> DrawResult {
    let x = chart.x_range();
    let y = chart.y_range();
    let window = Bounds {
        min: DVec2::new(x.start, y.start),
        max: DVec2::new(x.end, y.end),
    };
    for obstacle in scenario.world.obstacles() {
        let (min, max) = obstacle.bounds();
        if !(Bounds { min, max }).overlaps(&window) {
            continue;
        }
        let outline = view::clip_polygon(&obstacle.outline(48), &window);
        if outline.len() < 3 {
            continue;
        }
        let pts: Vec<(f64, f64)> = outline.iter().map(|p| (p.x, p.y)).collect();
        chart.draw_series(std::iter::once(Polygon::new(
            pts.clone(),
            style::OBSTACLE.filled(),
        )))?;
        let mut rim = pts.clone();
        rim.push(pts[0]);
        chart.draw_series(std::iter::once(PathElement::new(
            rim,
            style::OBSTACLE_EDGE.stroke_width(1),
        )))?;
    }
    Ok(())
}

/// Each obstacle's number (as the messages and world.json number it) at its centre, where the
/// obstacle is drawn wide enough to hold it: in a field of small cylinders the numbers would
/// hide the obstacles.
fn draw_obstacle_numbers(
    root: &Area<'_>,
    chart: &Chart<'_, '_>,
    scenario: &Scenario,
) -> DrawResult {
    let area = chart.plotting_area().get_pixel_range();
    for (id, obstacle) in scenario.world.obstacles().iter().enumerate() {
        let (min, max) = obstacle.bounds();
        let (a, b) = (pixel(chart, min), pixel(chart, max));
        let label = id.to_string();
        let wide =
            (b.0 - a.0).abs() >= 8 + draw::text_width(&label, 10.0) && (a.1 - b.1).abs() >= 14;
        let at = pixel(chart, (min + max) * 0.5);
        if wide && area.0.contains(&at.0) && area.1.contains(&at.1) {
            root.draw(&Text::new(
                label,
                at,
                draw::text(10.0, &style::INK, HPos::Center),
            ))?;
        }
    }
    Ok(())
}

/// Where a run that ended at a vehicle (a contact, a trap, a pilot's failure) ended: a ring
/// round that vehicle's last position and the outcome's name.
fn draw_end(root: &Area<'_>, chart: &Chart<'_, '_>, recording: &Recording) -> DrawResult {
    let Some(vehicle) = recording.outcome.and_then(|o| o.vehicle()) else {
        return Ok(());
    };
    let Some(p) = recording
        .frames
        .last()
        .and_then(|f| f.vehicles.iter().find(|v| v.id == vehicle))
        .map(|v| v.pose.position)
        .filter(|p| p.is_finite())
    else {
        return Ok(());
    };
    let at = pixel(chart, p);
    root.draw(&Circle::new(at, 9, style::GOAL.stroke_width(3)))?;
    let name = recording.outcome.map(|o| o.name()).unwrap_or_default();
    let label = format!("{} (vehicle {vehicle})", name.replace('_', " "));
    let right = chart.plotting_area().get_pixel_range().0.end;
    let (x, h) = if at.0 + 14 + draw::text_width(&label, 12.0) < right {
        (at.0 + 13, HPos::Left)
    } else {
        (at.0 - 13, HPos::Right)
    };
    root.draw(&Text::new(
        label,
        (x, at.1 + 14),
        draw::text(12.0, &style::GOAL, h),
    ))?;
    Ok(())
}

fn pixel(chart: &Chart<'_, '_>, p: DVec2) -> (i32, i32) {
    chart.backend_coord(&(p.x, p.y))
}

fn draw_starts_and_goal(root: &Area<'_>, chart: &Chart<'_, '_>, scenario: &Scenario) -> DrawResult {
    for v in &scenario.vehicles {
        draw::start_marker(root, pixel(chart, v.start.position))?;
    }
    draw::goal_marker(root, pixel(chart, scenario.goal))
}

/// The frames to show the formation at: the first, one per interval, and the last.
fn snapshot_frames(frames: &[Frame], every_s: f64) -> Vec<&Frame> {
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        return Vec::new();
    };
    let span = last.time_s - first.time_s;
    let mut out = vec![first];
    if every_s.is_finite() && every_s > 0.0 {
        let every = every_s.max(span / MAX_SNAPSHOTS as f64);
        let mut next = first.time_s + every;
        for f in frames {
            if f.time_s >= next - 1e-9 {
                out.push(f);
                next += every * ((f.time_s - next) / every + 1.0).floor().max(1.0);
            }
        }
    }
    let last_shown = out.last().map_or(f64::NEG_INFINITY, |f| f.time_s);
    let min_gap = if every_s.is_finite() && every_s > 0.0 {
        0.3 * every_s
    } else {
        0.0
    };
    if last.time_s > last_shown + min_gap || out.len() == 1 {
        out.push(last);
    }
    out.dedup_by(|a, b| a.time_s == b.time_s);
    out
}

/// The group at each snapshot: thin lines from the leader to each follower (coloured by the
/// commanded formation), then a triangle per vehicle.
fn draw_snapshots(
    root: &Area<'_>,
    chart: &Chart<'_, '_>,
    recording: &Recording,
    every_s: f64,
) -> DrawResult {
    // Where snapshot times were written, in pixels: a time is left out where it would run
    // into an earlier one (a group that stood still, a long thin scene drawn small).
    let mut labelled: Vec<(i32, i32)> = Vec::new();
    for frame in snapshot_frames(&recording.frames, every_s) {
        draw_group(root, chart, frame)?;
        // The snapshot's time, below the leader (switches are labelled above it).
        if let Some(leader) = frame.vehicles.iter().find(|v| v.id == 0)
            && leader.pose.position.is_finite()
        {
            let at = pixel(chart, leader.pose.position);
            let label = format!("{} s", fixed(frame.time_s, 0));
            let room = draw::text_width(&label, 10.0) + 8;
            if labelled
                .iter()
                .all(|p| (p.0 - at.0).abs() >= room || (p.1 - at.1).abs() >= 14)
            {
                labelled.push(at);
                root.draw(&Text::new(
                    label,
                    (at.0, at.1 + 12),
                    draw::text(10.0, &style::INK, HPos::Center),
                ))?;
            }
        }
    }
    Ok(())
}

/// The group of one frame: thin lines from the leader to each follower (coloured by the
/// commanded formation), then a triangle per vehicle.
fn draw_group(root: &Area<'_>, chart: &Chart<'_, '_>, frame: &Frame) -> DrawResult {
    let line = style::formation(&frame.formation.map(style::kind_name).unwrap_or_default());
    if let Some(leader) = frame.vehicles.iter().find(|v| v.id == 0) {
        let from = pixel(chart, leader.pose.position);
        for f in frame.vehicles.iter().filter(|v| v.id != 0) {
            root.draw(&PathElement::new(
                vec![from, pixel(chart, f.pose.position)],
                line.stroke_width(1),
            ))?;
        }
    }
    for v in &frame.vehicles {
        if v.pose.position.is_finite() && v.pose.heading.is_finite() {
            draw::vehicle_marker(
                root,
                pixel(chart, v.pose.position),
                v.pose.heading,
                style::vehicle(v.id),
            )?;
        }
    }
    Ok(())
}

/// Vehicle `id`'s position at `t`, interpolated between frames.
fn position_at(frames: &[Frame], id: usize, t: f64) -> Option<DVec2> {
    let at = |f: &Frame| {
        f.vehicles
            .iter()
            .find(|v| v.id == id)
            .map(|v| v.pose.position)
    };
    let k = frames.partition_point(|f| f.time_s <= t);
    match (k.checked_sub(1).and_then(|i| frames.get(i)), frames.get(k)) {
        (Some(a), Some(b)) if b.time_s > a.time_s => {
            let s = (t - a.time_s) / (b.time_s - a.time_s);
            Some(at(a)?.lerp(at(b)?, s))
        }
        (Some(a), _) => at(a),
        (None, Some(b)) => at(b),
        (None, None) => None,
    }
}

/// Formation switches on the leader's track: a dot and "→ inline".
fn draw_switches(root: &Area<'_>, chart: &Chart<'_, '_>, recording: &Recording) -> DrawResult {
    let right = chart.plotting_area().get_pixel_range().0.end;
    for s in &recording.switches {
        let Some(p) = position_at(&recording.frames, 0, s.time_s) else {
            continue;
        };
        let at = pixel(chart, p);
        draw::switch_marker(root, at)?;
        let label = format!("→ {}", style::kind_name(s.to));
        let fits = at.0 + 10 + draw::text_width(&label, 12.0) < right;
        let (x, h) = if fits {
            (at.0 + 9, HPos::Left)
        } else {
            (at.0 - 9, HPos::Right)
        };
        root.draw(&Text::new(
            label,
            (x, at.1 - 13),
            draw::text(12.0, &style::SWITCH, h),
        ))?;
    }
    Ok(())
}

fn subtitle(recording: &Recording, vehicles: usize) -> String {
    let group = match vehicles {
        1 => "1 vehicle".to_string(),
        n => format!("{n} vehicles"),
    };
    match recording.outcome {
        Some(o) => format!("{group} · {} at t = {} s", o.name(), fixed(o.time_s(), 1)),
        None => group,
    }
}

/// The scene of one run, as the paper draws it: grey obstacles, each vehicle's track in its own
/// colour (leader dark blue), the formation every `options.snapshot_every_s` as triangles
/// joined leader to followers, start squares, the goal star and the formation switches on the
/// leader's track; axes in metres at equal scales, a legend on the right. Deterministic: the
/// same inputs give the same bytes.
pub fn scene_svg(scenario: &Scenario, recording: &Recording, options: &SceneOptions) -> String {
    let n = vehicle_count(scenario, recording);
    let mut legend: Vec<(Swatch, String)> = (0..n)
        .map(|id| {
            (
                Swatch::Line {
                    color: style::vehicle(id),
                    width: 2,
                    dashed: false,
                },
                style::vehicle_label(id),
            )
        })
        .collect();
    legend.push((Swatch::Patch(style::OBSTACLE), "obstacle".to_string()));
    legend.push((Swatch::Start, "start".to_string()));
    legend.push((Swatch::Goal, "goal".to_string()));
    let mut formations: Vec<String> = Vec::new();
    for f in snapshot_frames(&recording.frames, options.snapshot_every_s) {
        let name = f.formation.map(style::kind_name).unwrap_or_default();
        if n > 1 && !formations.contains(&name) {
            formations.push(name);
        }
    }
    for name in &formations {
        let label = if name.is_empty() {
            "formation".to_string()
        } else {
            format!("formation: {name}")
        };
        legend.push((
            Swatch::Snapshot {
                vehicle: style::LEADER,
                line: style::formation(name),
            },
            label,
        ));
    }
    if n == 1 {
        legend.push((Swatch::Pose(style::LEADER), "pose".to_string()));
    }
    if !recording.switches.is_empty() {
        legend.push((Swatch::Switch, "formation switch".to_string()));
    }

    let window = view::scene_bounds(
        action(scenario, std::iter::once(recording)),
        &scenario.world,
    );
    let mut lay = layout(window, legend.len());
    let insets = insets(&lay.window, recording, n);
    if !insets.is_empty() {
        lay.size.1 += INSET_H;
    }
    let title = if options.algorithm.is_empty() {
        scenario.name.clone()
    } else {
        format!("{} — {}", scenario.name, options.algorithm)
    };
    draw::render(lay.size, |root| {
        root.fill(&WHITE)?;
        draw::title(root, &title, &subtitle(recording, n))?;
        let (_, body) = root.split_vertically(TITLE_H);
        let (body, panels) = if insets.is_empty() {
            (body, None)
        } else {
            let (top, bottom) = body.split_vertically(lay.size.1 - TITLE_H - INSET_H);
            (top, Some(bottom))
        };
        if let Some(panels) = panels {
            draw_insets(root, &panels, scenario, recording, &insets, n)?;
        }
        let (chart_area, legend_area) = body.split_horizontally(lay.size.0 - LEGEND_W);
        let mut chart = scene_chart(&chart_area, &lay.window)?;
        draw_obstacles(&mut chart, scenario)?;
        for id in 0..n {
            let pts = track(&recording.frames, id);
            chart.draw_series(LineSeries::new(
                pts.iter().map(|p| (p.x, p.y)),
                style::vehicle(id).stroke_width(2),
            ))?;
        }
        draw_obstacle_numbers(root, &chart, scenario)?;
        draw_snapshots(root, &chart, recording, options.snapshot_every_s)?;
        draw_starts_and_goal(root, &chart, scenario)?;
        draw_switches(root, &chart, recording)?;
        draw_end(root, &chart, recording)?;
        draw::legend_column(&legend_area, (8, MARGIN as i32), &legend)?;
        Ok(())
    })
}

/// One zoomed panel: what it shows and round which window.
struct Inset {
    title: String,
    time_s: f64,
    window: Bounds,
}

/// The panels of a scene drawn small: one round the leader at each of the first formation
/// switches where the group spans fewer than [`INSET_BELOW_PX`] pixels of the whole, wide
/// enough for its spread; none for a single vehicle or a run without switches.
fn insets(window: &Bounds, recording: &Recording, vehicles: usize) -> Vec<Inset> {
    if vehicles < 2 {
        return Vec::new();
    }
    let pixels = view::plot_pixels(window, PLOT_MAX, PLOT_MIN);
    let size = window.size();
    let per_m = (f64::from(pixels.0) / size.x).min(f64::from(pixels.1) / size.y);
    recording
        .switches
        .iter()
        .take(MAX_INSETS)
        .filter_map(|sw| {
            let centre = position_at(&recording.frames, 0, sw.time_s)?;
            let spread = (1..vehicles)
                .filter_map(|id| position_at(&recording.frames, id, sw.time_s))
                .map(|p| p.distance(centre))
                .filter(|d| d.is_finite())
                .fold(0.0, f64::max);
            // A spread that is not a number reads as wide: no panel.
            let small = spread * per_m < INSET_BELOW_PX;
            if !small {
                return None;
            }
            let half = 0.5 * INSET_MIN_SPAN_M.max(INSET_SPREAD * 2.0 * spread);
            Some(Inset {
                title: format!("→ {} at {} s", style::kind_name(sw.to), fixed(sw.time_s, 0)),
                time_s: sw.time_s,
                window: Bounds {
                    min: centre - DVec2::splat(half),
                    max: centre + DVec2::splat(half),
                },
            })
        })
        .collect()
}

/// The panels side by side in `area` (markers drawn on `root`, in its pixels): obstacles, the tracks clipped to the panel, the group
/// every [`INSET_SNAPSHOT_S`] while it is inside, and the switch.
fn draw_insets(
    root: &Area<'_>,
    area: &Area<'_>,
    scenario: &Scenario,
    recording: &Recording,
    insets: &[Inset],
    vehicles: usize,
) -> DrawResult {
    // Half the width at least per panel: one panel across the whole would zoom out again.
    let width = area.dim_in_pixel().0 / insets.len().max(2) as u32;
    for (k, inset) in insets.iter().enumerate() {
        let panel = area
            .clone()
            .shrink((width * k as u32, 0), (width, area.dim_in_pixel().1));
        panel.draw(&Text::new(
            inset.title.clone(),
            ((Y_LABEL_W + MARGIN) as i32, (INSET_TITLE_H / 2) as i32 + 4),
            draw::text(12.0, &style::SWITCH, HPos::Left),
        ))?;
        let (_, body) = panel.split_vertically(INSET_TITLE_H);
        let mut chart = scene_chart(&body, &inset.window)?;
        draw_obstacles(&mut chart, scenario)?;
        let (x, y) = (chart.x_range(), chart.y_range());
        let window = Bounds {
            min: DVec2::new(x.start, y.start),
            max: DVec2::new(x.end, y.end),
        };
        for id in 0..vehicles {
            for piece in view::clip_polyline(&track(&recording.frames, id), &window) {
                chart.draw_series(LineSeries::new(
                    piece.iter().map(|p| (p.x, p.y)),
                    style::vehicle(id).stroke_width(2),
                ))?;
            }
        }
        for frame in snapshot_frames(&recording.frames, INSET_SNAPSHOT_S) {
            if frame
                .vehicles
                .iter()
                .all(|v| window.contains(v.pose.position))
            {
                draw_group(root, &chart, frame)?;
            }
        }
        if let Some(p) =
            position_at(&recording.frames, 0, inset.time_s).filter(|&p| window.contains(p))
        {
            draw::switch_marker(root, pixel(&chart, p))?;
        }
    }
    Ok(())
}

/// Every algorithm's tracks over the same scene, one colour per algorithm: the leader (or the
/// single vehicle) solid and thick (the first algorithm's thickest, so that identical tracks
/// stay visible), followers dashed and thin, so paths can be compared at a glance. `runs` pairs an algorithm's name with its recording.
pub fn comparison_svg(scenario: &Scenario, runs: &[(String, Recording)]) -> String {
    // Earlier algorithms are drawn wider and underneath, so that one whose track is another's
    // shows as a rim round it instead of vanishing; followers get a dash of their own.
    let leader_width = |k: usize| 2 + 2 * runs.len().min(4).saturating_sub(1 + k) as u32;
    let dash = |k: usize| (6 + 3 * (k % 4) as u32, 4 + (k % 4) as u32);
    let n = runs
        .iter()
        .map(|(_, r)| vehicle_count(scenario, r))
        .max()
        .unwrap_or(scenario.vehicles.len());
    let mut legend: Vec<(Swatch, String)> = runs
        .iter()
        .enumerate()
        .map(|(k, (name, r))| {
            let label = match r.outcome {
                Some(o) => format!("{name} ({})", o.name()),
                None => name.clone(),
            };
            (
                Swatch::Line {
                    color: style::algorithm(k),
                    width: leader_width(k),
                    dashed: false,
                },
                label,
            )
        })
        .collect();
    if n > 1 {
        legend.push((
            Swatch::Line {
                color: style::INK,
                width: 3,
                dashed: false,
            },
            "leader".to_string(),
        ));
        legend.push((
            Swatch::Line {
                color: style::INK,
                width: 1,
                dashed: true,
            },
            "followers".to_string(),
        ));
    }
    legend.push((Swatch::Patch(style::OBSTACLE), "obstacle".to_string()));
    legend.push((Swatch::Start, "start".to_string()));
    legend.push((Swatch::Goal, "goal".to_string()));

    let window = view::scene_bounds(
        action(scenario, runs.iter().map(|(_, r)| r)),
        &scenario.world,
    );
    let lay = layout(window, legend.len());
    let title = format!("{} — comparison", scenario.name);
    let sub = format!(
        "{} algorithm{} · {} vehicle{}",
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        n,
        if n == 1 { "" } else { "s" }
    );
    draw::render(lay.size, |root| {
        root.fill(&WHITE)?;
        draw::title(root, &title, &sub)?;
        let (_, body) = root.split_vertically(TITLE_H);
        let (chart_area, legend_area) = body.split_horizontally(lay.size.0 - LEGEND_W);
        let mut chart = scene_chart(&chart_area, &lay.window)?;
        draw_obstacles(&mut chart, scenario)?;
        for (k, (_, recording)) in runs.iter().enumerate() {
            let color = style::algorithm(k);
            let (on, off) = dash(k);
            for id in (1..n).rev() {
                let pts = track(&recording.frames, id);
                chart.draw_series(DashedLineSeries::new(
                    pts.iter().map(|p| (p.x, p.y)),
                    on,
                    off,
                    color.stroke_width(1),
                ))?;
            }
            let pts = track(&recording.frames, 0);
            chart.draw_series(LineSeries::new(
                pts.iter().map(|p| (p.x, p.y)),
                color.stroke_width(leader_width(k)),
            ))?;
        }
        draw_obstacle_numbers(root, &chart, scenario)?;
        draw_starts_and_goal(root, &chart, scenario)?;
        for (_, recording) in runs {
            draw_end(root, &chart, recording)?;
        }
        draw::legend_column(&legend_area, (8, MARGIN as i32), &legend)?;
        Ok(())
    })
}
