//! Text tables: a terminal summary of one run, and Markdown comparison tables in the layout of
//! the paper's Table 2 (single vehicle) and Tables 6-7 (formations).

use shoal_sim::Metrics;

use crate::num::{NONE, fixed, opt};

/// How a column is aligned.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Align {
    Left,
    Right,
}

/// Plain-text columns padded to their widest cell (counted in characters, so "—" and "µ" line
/// up).
fn text_table(header: &[(&str, Align)], rows: &[Vec<String>]) -> String {
    let mut widths: Vec<usize> = header.iter().map(|(h, _)| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: &mut dyn Iterator<Item = &str>| {
        let mut out = String::new();
        for (k, cell) in cells.enumerate() {
            let pad = widths[k].saturating_sub(cell.chars().count());
            if k > 0 {
                out.push_str("  ");
            }
            match header[k].1 {
                Align::Left => {
                    out.push_str(cell);
                    out.extend(std::iter::repeat_n(' ', pad));
                }
                Align::Right => {
                    out.extend(std::iter::repeat_n(' ', pad));
                    out.push_str(cell);
                }
            }
        }
        out.truncate(out.trim_end().len());
        out.push('\n');
        out
    };
    let mut out = line(&mut header.iter().map(|(h, _)| *h));
    let total: usize = widths.iter().sum::<usize>() + 2 * widths.len().saturating_sub(1);
    out.push_str(&"-".repeat(total));
    out.push('\n');
    for row in rows {
        out.push_str(&line(&mut row.iter().map(String::as_str)));
    }
    out
}

fn with_unit(value: String, unit: &str) -> String {
    if value == NONE {
        value
    } else {
        format!("{value} {unit}")
    }
}

/// A short plain-text summary of one run for the terminal: the run's figures, then one row per
/// vehicle. Missing values print as "—".
pub fn summary_table(metrics: &Metrics) -> String {
    let switches = if metrics.formation_switches.is_empty() {
        "0".to_string()
    } else {
        let list: Vec<String> = metrics
            .formation_switches
            .iter()
            .map(|s| format!("{} s {} → {}", fixed(s.t, 1), s.from, s.to))
            .collect();
        format!("{}: {}", list.len(), list.join(", "))
    };
    let inter = match (
        metrics.min_inter_vehicle_distance_m,
        metrics.max_inter_vehicle_distance_m,
    ) {
        (None, None) => NONE.to_string(),
        (min, max) => format!(
            "min {} · max {}",
            with_unit(opt(min, 2), "m"),
            with_unit(opt(max, 2), "m")
        ),
    };
    let delta = match (
        metrics.mean_formation_deviation_m,
        metrics.final_formation_deviation_m,
    ) {
        (None, None) => NONE.to_string(),
        (mean, last) => format!(
            "mean {} · final {}",
            with_unit(opt(mean, 2), "m"),
            with_unit(opt(last, 2), "m")
        ),
    };
    let outcome = if metrics.outcome_detail.is_empty() {
        metrics.outcome.clone()
    } else {
        format!("{}: {}", metrics.outcome, metrics.outcome_detail)
    };
    let mut facts: Vec<(&str, String)> = vec![
        ("outcome", outcome),
        ("collisions", metrics.collisions.to_string()),
        ("sim time", with_unit(fixed(metrics.sim_time_s, 1), "s")),
        ("wall time", with_unit(opt(metrics.wall_time_s, 3), "s")),
        ("real-time factor", opt(metrics.real_time_factor, 1)),
        (
            "min obstacle clearance",
            with_unit(fixed(metrics.min_obstacle_clearance_m, 2), "m"),
        ),
        ("inter-vehicle distance", inter),
        ("formation deviation", delta),
        (
            "recovery time",
            with_unit(opt(metrics.formation_recovery_time_s, 1), "s"),
        ),
        ("formation switches", switches),
        ("seed", metrics.seed.to_string()),
    ];
    // What went wrong on purpose, and who led after.
    if !metrics.faults.is_empty() {
        let faults: Vec<String> = metrics
            .faults
            .iter()
            .map(|f| {
                let who = f
                    .vehicle
                    .map_or("every vehicle".to_string(), |v| format!("vehicle {v}"));
                match f.to_s {
                    Some(to) => format!("{} of {who} {:.1}-{to:.1} s", f.kind, f.from_s),
                    None => format!("{} of {who} at {:.1} s", f.kind, f.from_s),
                }
            })
            .collect();
        facts.push(("faults", faults.join(", ")));
    }
    if !metrics.leader_changes.is_empty() {
        let changes: Vec<String> = metrics
            .leader_changes
            .iter()
            .map(|c| format!("vehicle {} from {:.1} s", c.vehicle, c.t))
            .collect();
        facts.push(("leader", changes.join(", ")));
    }
    let mut out = format!("{} — {}\n", metrics.scenario, metrics.algorithm);
    let key_w = facts.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
    for (key, value) in &facts {
        out.push_str(&format!("  {key:<key_w$}  {value}\n"));
    }
    out.push('\n');
    let rows: Vec<Vec<String>> = metrics
        .vehicles
        .iter()
        .map(|v| {
            vec![
                v.id.to_string(),
                v.role.clone(),
                if v.reached_goal { "yes" } else { "no" }.to_string(),
                opt(v.time_s, 1),
                fixed(v.path_length_m, 2),
                fixed(v.heading_change_deg, 1),
                fixed(v.min_obstacle_clearance_m, 2),
                opt(v.mean_decision_us, 1),
            ]
        })
        .collect();
    out.push_str(&text_table(
        &[
            ("id", Align::Right),
            ("role", Align::Left),
            ("reached", Align::Left),
            ("time (s)", Align::Right),
            ("path (m)", Align::Right),
            ("heading change avoiding (deg)", Align::Right),
            ("clearance (m)", Align::Right),
            ("decision (µs)", Align::Right),
        ],
        &rows,
    ));
    out
}

/// A Markdown cell: pipes escaped, line breaks flattened.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

fn markdown_table(header: &[(&str, Align)], rows: &[Vec<String>]) -> String {
    let mut out = String::from("|");
    for (h, _) in header {
        out.push_str(&format!(" {} |", cell(h)));
    }
    out.push_str("\n|");
    for (_, a) in header {
        out.push_str(match a {
            Align::Left => " --- |",
            Align::Right => " ---: |",
        });
    }
    out.push('\n');
    for row in rows {
        out.push('|');
        for c in row {
            out.push_str(&format!(" {} |", cell(c)));
        }
        out.push('\n');
    }
    out
}

fn single_row(m: &Metrics) -> Vec<String> {
    let v = m.vehicles.first();
    vec![
        m.algorithm.clone(),
        m.outcome.clone(),
        fixed(m.min_obstacle_clearance_m, 2),
        opt(v.and_then(|v| v.mean_decision_us), 1),
        opt(v.map(|v| v.path_length_m), 2),
        opt(v.map(|v| v.heading_change_deg), 1),
    ]
}

fn formation_row(m: &Metrics) -> Vec<String> {
    let inter = match (
        m.min_inter_vehicle_distance_m,
        m.max_inter_vehicle_distance_m,
    ) {
        (None, None) => NONE.to_string(),
        (min, max) => format!("{} / {}", opt(min, 2), opt(max, 2)),
    };
    vec![
        m.algorithm.clone(),
        m.outcome.clone(),
        opt(m.mean_formation_deviation_m, 2),
        opt(m.formation_recovery_time_s, 1),
        inter,
        m.collisions.to_string(),
        fixed(m.min_obstacle_clearance_m, 2),
    ]
}

const SINGLE_HEADER: [(&str, Align); 6] = [
    ("algorithm", Align::Left),
    ("outcome", Align::Left),
    ("min obstacle distance (m)", Align::Right),
    ("planner compute time (µs, mean decision)", Align::Right),
    ("path length (m)", Align::Right),
    (
        "smoothness: heading change while avoiding (deg)",
        Align::Right,
    ),
];

const FORMATION_HEADER: [(&str, Align); 7] = [
    ("algorithm", Align::Left),
    ("outcome", Align::Left),
    ("mean formation deviation (m)", Align::Right),
    ("recovery time (s)", Align::Right),
    ("min / max inter-vehicle distance (m)", Align::Right),
    ("collisions", Align::Right),
    ("min obstacle clearance (m)", Align::Right),
];

/// Markdown tables comparing runs, grouped by scenario in the order given: runs of one vehicle
/// in the layout of the paper's Table 2 (clearance, compute time, path length, smoothness),
/// formation runs in the layout of its Tables 6-7 (deviation, recovery, inter-vehicle distances,
/// collisions, clearance). Numbers have fixed decimals; missing values print as "—".
pub fn comparison_markdown(rows: &[Metrics]) -> String {
    if rows.is_empty() {
        return "_No runs._\n".to_string();
    }
    let mut scenarios: Vec<&str> = Vec::new();
    for m in rows {
        if !scenarios.contains(&m.scenario.as_str()) {
            scenarios.push(&m.scenario);
        }
    }
    let mut out = String::new();
    for scenario in scenarios {
        let of_scenario = || rows.iter().filter(move |m| m.scenario == scenario);
        let single: Vec<Vec<String>> = of_scenario()
            .filter(|m| m.vehicles.len() <= 1)
            .map(single_row)
            .collect();
        let group: Vec<Vec<String>> = of_scenario()
            .filter(|m| m.vehicles.len() > 1)
            .map(formation_row)
            .collect();
        if !single.is_empty() {
            if !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&format!("### {}: single vehicle\n\n", cell(scenario)));
            out.push_str(&markdown_table(&SINGLE_HEADER, &single));
        }
        if !group.is_empty() {
            if !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&format!("### {}: formation\n\n", cell(scenario)));
            out.push_str(&markdown_table(&FORMATION_HEADER, &group));
        }
    }
    out
}
