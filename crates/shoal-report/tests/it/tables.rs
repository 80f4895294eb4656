//! The terminal summary and the Markdown comparison tables.

use shoal_report::{comparison_markdown, summary_table};
use shoal_sim::Metrics;

use crate::support::{group, single};

/// The table rows of a Markdown document (lines starting with `|`), split into cells.
fn markdown_rows(md: &str) -> Vec<Vec<String>> {
    md.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// Every cell that looks numeric parses to a finite number.
fn assert_numbers_finite(rows: &[Vec<String>]) {
    for row in rows {
        for cell in row {
            for part in cell.split(" / ") {
                if part.starts_with(|c: char| c.is_ascii_digit() || c == '-')
                    && !part.starts_with("---")
                {
                    let v: f64 = part.parse().unwrap_or_else(|_| panic!("number {part:?}"));
                    assert!(v.is_finite(), "{part}");
                }
            }
            assert!(!cell.contains("NaN") && !cell.contains("inf"), "{cell}");
        }
    }
}

fn with_nulls(m: &Metrics) -> Metrics {
    let mut m = m.clone();
    m.algorithm = "apf".to_string();
    m.mean_formation_deviation_m = None;
    m.formation_recovery_time_s = None;
    m.min_inter_vehicle_distance_m = None;
    m.max_inter_vehicle_distance_m = None;
    m.min_obstacle_clearance_m = f64::INFINITY;
    m
}

#[test]
fn formation_table_has_every_row_and_column() {
    let rows = [group().metrics.clone(), with_nulls(&group().metrics)];
    let md = comparison_markdown(&rows);
    assert!(md.contains("### tiny_group: formation"));
    let table = markdown_rows(&md);
    assert_eq!(table.len(), 2 + 2, "header, rule, one row per run:\n{md}");
    for row in &table {
        assert_eq!(row.len(), 7, "{row:?}");
    }
    assert_eq!(table[0][0], "algorithm");
    assert_eq!(table[0][2], "mean formation deviation (m)");
    assert_eq!(table[0][5], "collisions");
    assert_eq!(table[2][0], "proposed");
    assert_eq!(table[3][0], "apf");
    for k in [2, 3, 4, 6] {
        assert_eq!(table[3][k], "—", "null column {k}: {:?}", table[3]);
    }
    assert_ne!(table[2][2], "—", "the run has a mean deviation");
    assert!(table[2][4].contains(" / "), "min / max");
    assert_numbers_finite(&table[2..]);
}

#[test]
fn single_vehicle_table_like_table_2() {
    let m = single().metrics.clone();
    let mut other = m.clone();
    other.algorithm = "rrt | seeded".to_string();
    other.vehicles.clear();
    let md = comparison_markdown(&[m, other]);
    assert!(md.contains("### tiny_single: single vehicle"));
    assert!(!md.contains("formation"));
    let table = markdown_rows(&md);
    assert_eq!(table.len(), 4);
    assert_eq!(table[0].len(), 6);
    assert_eq!(table[0][3], "planner compute time (µs, mean decision)");
    assert_eq!(
        table[0][5],
        "smoothness: heading change while avoiding (deg)"
    );
    assert_eq!(table[2][1], single().metrics.outcome);
    assert!(md.contains("rrt \\| seeded"), "pipes escaped");
    assert_eq!(&table[3][3..], ["—", "—", "—"]);
    assert_numbers_finite(&table[2..]);
}

#[test]
fn mixed_scenarios_give_one_section_each() {
    let md = comparison_markdown(&[group().metrics.clone(), single().metrics.clone()]);
    let group_at = md.find("### tiny_group").expect("group section");
    let single_at = md.find("### tiny_single").expect("single section");
    assert!(group_at < single_at, "order of first appearance");
    assert_eq!(
        md,
        comparison_markdown(&[group().metrics.clone(), single().metrics.clone()])
    );
    assert_eq!(comparison_markdown(&[]), "_No runs._\n");
}

#[test]
fn summary_lists_the_run_and_every_vehicle() {
    let m = &group().metrics;
    let text = summary_table(m);
    for key in [
        "outcome",
        "sim time",
        "wall time",
        "real-time factor",
        "min obstacle clearance",
        "inter-vehicle distance",
        "formation deviation",
        "recovery time",
        "formation switches",
    ] {
        assert!(text.contains(key), "{key}:\n{text}");
    }
    assert!(text.starts_with("tiny_group — proposed\n"));
    let vehicle_rows: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("leader") || l.contains("follower"))
        .collect();
    assert_eq!(vehicle_rows.len(), 3, "{text}");
    assert!(!text.contains("NaN") && !text.contains("inf"));
    assert_eq!(text, summary_table(m));
}

#[test]
fn summary_shows_nulls_as_dashes() {
    let mut m = with_nulls(&single().metrics);
    m.final_formation_deviation_m = None;
    m.vehicles[0].time_s = None;
    let text = summary_table(&m);
    let line = |key: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(key))
            .unwrap_or_else(|| panic!("{key}:\n{text}"))
            .to_string()
    };
    assert!(line("recovery time").trim_end().ends_with('—'));
    assert!(line("inter-vehicle distance").trim_end().ends_with('—'));
    assert!(line("formation deviation").trim_end().ends_with('—'));
    assert!(line("min obstacle clearance").trim_end().ends_with('—'));
    let leader = line("0  leader");
    assert!(leader.contains('—'), "{leader}");
}

/// A run with faults says which, and who led after a takeover; one without says nothing of
/// either.
#[test]
fn the_summary_names_the_faults_and_the_leader_changes() {
    let plain = summary_table(&group().metrics);
    let keyed = |text: &str, key: &str| {
        text.lines()
            .any(|l| l.trim_start().starts_with(&format!("{key}  ")))
    };
    assert!(
        !keyed(&plain, "faults") && !keyed(&plain, "leader"),
        "{plain}"
    );
    let mut m = group().metrics.clone();
    m.faults = vec![
        shoal_sim::metrics::FaultRecord {
            kind: "vehicle_lost".to_string(),
            vehicle: Some(0),
            from_s: 12.0,
            to_s: None,
            how: Some("stops".to_string()),
            angle_deg: None,
        },
        shoal_sim::metrics::FaultRecord {
            kind: "comms_blackout".to_string(),
            vehicle: None,
            from_s: 3.0,
            to_s: Some(9.5),
            how: None,
            angle_deg: None,
        },
    ];
    m.leader_changes = vec![shoal_sim::metrics::LeaderRecord {
        t: 73.25,
        vehicle: 1,
    }];
    let text = summary_table(&m);
    assert!(
        text.contains(
            "vehicle_lost of vehicle 0 at 12.0 s, comms_blackout of every vehicle 3.0-9.5 s"
        ),
        "{text}"
    );
    assert!(text.contains("vehicle 1 from 73.2 s"), "{text}");
    assert!(keyed(&text, "faults") && keyed(&text, "leader"), "{text}");
}
