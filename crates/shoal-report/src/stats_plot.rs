//! The pictures of a sweep's summary: a rate with its interval against a swept parameter, and
//! the empirical distribution (CDF) of a metric per algorithm. They take plain numbers, so any
//! tool's statistics can be drawn with them.

use plotters::prelude::*;
use plotters::style::text_anchor::HPos;

use crate::draw::{self, DrawResult};
use crate::style;

/// One algorithm's points: `(x, value, interval low, interval high)`.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalSeries {
    /// The legend's name.
    pub name: String,
    /// The points, in x order.
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// One algorithm's sample.
#[derive(Debug, Clone, PartialEq)]
pub struct CdfSeries {
    /// The legend's name.
    pub name: String,
    /// The values (any order; non-finite ones are left out).
    pub values: Vec<f64>,
}

/// A tick label: at most four decimals, trailing zeros dropped.
fn tick(x: f64) -> String {
    let text = format!("{x:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

const WIDTH: u32 = 820;
const HEIGHT: u32 = 520;

/// Value against a parameter with an error bar per point, one colour per series. `x_labels`
/// names the x positions when the parameter is not a number (positions 0, 1, ...).
pub fn interval_plot_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    x_labels: Option<&[String]>,
    series: &[IntervalSeries],
) -> String {
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (mut x0, mut x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !x0.is_finite() {
        (x0, x1) = (0.0, 1.0);
    }
    let pad = ((x1 - x0) * 0.06).max(0.5);
    let (x0, x1) = (x0 - pad, x1 + pad);
    // Series side by side at one x, so their bars do not hide each other.
    let nudge = (x1 - x0) * 0.008;
    draw::render((WIDTH, HEIGHT), |root| {
        root.fill(&WHITE)?;
        draw::title(root, title, "")?;
        let (_, body) = root.split_vertically(40);
        let mut chart = ChartBuilder::on(&body)
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, -0.02f64..1.02f64)?;
        let labels = x_labels.map(|l| l.to_vec());
        let formatter = move |x: &f64| match &labels {
            Some(l) => {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < l.len() {
                    l[k as usize].clone()
                } else {
                    String::new()
                }
            }
            None => tick(*x),
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(x_label)
            .y_desc(y_label)
            .light_line_style(WHITE)
            .bold_line_style(style::GRID)
            .x_label_formatter(&formatter)
            .label_style(draw::text(12.0, &style::INK, HPos::Center));
        if let Some(l) = x_labels {
            mesh.x_labels(l.len().max(2));
        }
        mesh.draw()?;
        for (k, s) in series.iter().enumerate() {
            let color = style::algorithm(k);
            let shift = (k as f64 - (series.len() as f64 - 1.0) / 2.0) * nudge;
            let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0 + shift, p.1)).collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
            chart.draw_series(
                s.points
                    .iter()
                    .map(|p| ErrorBar::new_vertical(p.0 + shift, p.2, p.1, p.3, color.filled(), 8)),
            )?;
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(style::GRID)
            .label_font(draw::text(12.0, &style::INK, HPos::Left))
            .position(SeriesLabelPosition::LowerRight)
            .draw()?;
        Ok(())
    })
}

/// The empirical CDF of each series' values as a step line.
pub fn cdf_plot_svg(title: &str, x_label: &str, series: &[CdfSeries]) -> String {
    let sorted: Vec<Vec<f64>> = series
        .iter()
        .map(|s| {
            let mut v: Vec<f64> = s.values.iter().copied().filter(|x| x.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            v
        })
        .collect();
    let (mut x0, mut x1) = sorted
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !x0.is_finite() {
        (x0, x1) = (0.0, 1.0);
    }
    let pad = ((x1 - x0) * 0.04).max(1e-3);
    let (x0, x1) = (x0 - pad, x1 + pad);
    draw::render((WIDTH, HEIGHT), |root| -> DrawResult {
        root.fill(&WHITE)?;
        draw::title(root, title, "")?;
        let (_, body) = root.split_vertically(40);
        let mut chart = ChartBuilder::on(&body)
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0f64..1.0f64)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("fraction of runs ≤ x")
            .light_line_style(WHITE)
            .bold_line_style(style::GRID)
            .label_style(draw::text(12.0, &style::INK, HPos::Center))
            .draw()?;
        for (k, (s, v)) in series.iter().zip(&sorted).enumerate() {
            let color = style::algorithm(k);
            let n = v.len().max(1) as f64;
            let mut pts = vec![(x0, 0.0)];
            for (i, &x) in v.iter().enumerate() {
                pts.push((x, i as f64 / n));
                pts.push((x, (i + 1) as f64 / n));
            }
            pts.push((x1, if v.is_empty() { 0.0 } else { 1.0 }));
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
                .label(format!("{} (n = {})", s.name, v.len()))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(style::GRID)
            .label_font(draw::text(12.0, &style::INK, HPos::Left))
            .position(SeriesLabelPosition::LowerRight)
            .draw()?;
        Ok(())
    })
}
