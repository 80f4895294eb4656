//! replay.html: one self-contained page whose data is the run, frame for frame.

use shoal_report::{ReplayRun, replay_html};

use crate::support::{group, single};

/// The JSON object between the data element's tags.
fn data(page: &str) -> serde_json::Value {
    let open = r#"<script id="run-data" type="application/json">"#;
    let start = page.find(open).expect("the data element") + open.len();
    let end = start + page[start..].find("</script>").expect("its end");
    serde_json::from_str(&page[start..end]).expect("the data is JSON")
}

/// A comparison holds every run, in the order given, over the one scene.
#[test]
fn a_comparison_holds_each_run() {
    let run = single();
    let runs = [
        shoal_report::ReplayRun {
            algorithm: "proposed",
            recording: &run.recording,
            detail: "first",
            decisions: None,
        },
        shoal_report::ReplayRun {
            algorithm: "mine",
            recording: &run.recording,
            detail: "second",
            decisions: Some(&run.decisions),
        },
    ];
    let d = data(&shoal_report::comparison_html(&run.scenario, &runs));
    let listed = d["runs"].as_array().unwrap();
    assert_eq!(listed.len(), 2);
    assert_eq!(listed[1]["algorithm"], "mine");
    assert_eq!(listed[1]["detail"], "second");
    assert_eq!(
        listed[1]["frames"].as_array().unwrap().len(),
        run.recording.frames.len()
    );
    // Only the run whose decisions were kept shows them.
    assert!(listed[0].get("minds").is_none());
    assert!(listed[1]["minds"]["samples"].as_array().is_some());
}

#[test]
fn the_page_holds_the_run_frame_for_frame() {
    for run in [group(), single()] {
        let replay = ReplayRun {
            algorithm: "proposed",
            recording: &run.recording,
            detail: "a <detail> & more",
            decisions: Some(&run.decisions),
        };
        let page = replay_html(&run.scenario, &replay);
        let d = data(&page);
        let n = run.scenario.vehicles.len();
        let frames = d["runs"][0]["frames"].as_array().unwrap();
        assert_eq!(frames.len(), run.recording.frames.len());
        for (f, frame) in frames.iter().zip(&run.recording.frames) {
            let f = f.as_array().unwrap();
            assert_eq!(f.len(), 2 + 4 * n);
            assert!((f[0].as_f64().unwrap() - frame.time_s).abs() <= 0.005);
            for (v, s) in frame.vehicles.iter().enumerate() {
                assert!((f[2 + 4 * v].as_f64().unwrap() - s.pose.position.x).abs() <= 0.005);
                assert!((f[3 + 4 * v].as_f64().unwrap() - s.pose.position.y).abs() <= 0.005);
                let b = f[5 + 4 * v].as_u64().unwrap() as usize;
                assert_eq!(d["behaviors"][b], s.behavior.name());
            }
        }
        assert_eq!(
            d["obstacles"].as_array().unwrap().len(),
            run.scenario.world.obstacles().len()
        );
        assert_eq!(d["vehicles"].as_array().unwrap().len(), n);
        // Every follower has its slot in the original formation, as the formation places it.
        let slots = d["formations"][0]["slots"].as_array().unwrap();
        assert_eq!(slots.len(), n - 1);
        let shape = run.scenario.formation.shape_in_body();
        for slot in slots {
            let v = slot[0].as_u64().unwrap() as usize;
            let offset = shape[run.scenario.vehicles[v].slot.unwrap() + 1];
            let (x, y) = (slot[1].as_f64().unwrap(), slot[2].as_f64().unwrap());
            assert!((x - offset.x).abs() <= 0.005 && (y - offset.y).abs() <= 0.005);
        }
        assert_eq!(
            d["runs"][0]["outcome"]["kind"],
            run.metrics.outcome.as_str()
        );
        // A name with markup in it stays text: it neither ends the data early nor becomes markup.
        assert_eq!(d["runs"][0]["detail"], "a <detail> & more");
        assert_eq!(page.matches("</script>").count(), 2);
        // Nothing to fetch: no address outside the page.
        assert!(!page.contains("http://") && !page.contains("https://"));
        // The same run gives the same page, to the byte.
        assert_eq!(page, replay_html(&run.scenario, &replay));
    }
}

/// What the vehicles knew: at most one decision per vehicle per recorded frame, each with the
/// ping's sectors, the command it gave and the hulls it remembered, as the log kept them; the
/// planner's sectors only while it avoided obstacles.
#[test]
fn the_page_holds_what_each_vehicle_knew() {
    for run in [group(), single()] {
        let log = &run.decisions;
        let replay = ReplayRun {
            algorithm: "proposed",
            recording: &run.recording,
            detail: "",
            decisions: Some(log),
        };
        let d = data(&replay_html(&run.scenario, &replay));
        let minds = &d["runs"][0]["minds"];
        let samples = minds["samples"].as_array().unwrap();
        let n = run.scenario.vehicles.len();
        assert_eq!(samples.len(), log.samples.len());
        assert!(samples.len() <= run.recording.frames.len() * n);
        // Every vehicle decided from the start and kept deciding.
        for v in 0..n {
            let mine: Vec<_> = log.samples.iter().filter(|s| s.vehicle == v).collect();
            assert!(mine.len() * 2 >= run.recording.frames.len(), "vehicle {v}");
            assert!(mine.windows(2).all(|w| w[1].time_s > w[0].time_s));
        }
        let hulls = minds["hulls"].as_array().unwrap();
        assert_eq!(hulls.len(), log.hulls.len());
        let mut planned = 0;
        for (s, kept) in samples.iter().zip(&log.samples) {
            let sectors = s["r"].as_array().unwrap();
            assert_eq!(
                sectors.len(),
                run.scenario.vehicles[kept.vehicle].sonar.sectors
            );
            for (r, &k) in sectors.iter().zip(&kept.sector_ranges) {
                match r.as_u64().unwrap() {
                    0 => assert_eq!(k, kept.max_range),
                    dm => assert!((dm as f64 / 10.0 - k).abs() <= 0.05 + 1e-9),
                }
            }
            let ids = s["k"].as_array().unwrap();
            assert_eq!(ids.len(), kept.hulls.len());
            for id in ids {
                let outline = hulls[id.as_u64().unwrap() as usize].as_array().unwrap();
                assert!(outline.len() >= 2 && outline.len().is_multiple_of(2));
            }
            assert!((s["c"][0].as_f64().unwrap() - kept.heading).abs() <= 5e-4);
            if let Some(plan) = kept.plan.as_ref() {
                planned += 1;
                let bits = s["plan"]["a"].as_str().unwrap();
                assert_eq!(bits.len(), plan.admissible.len());
                for (b, &a) in bits.chars().zip(&plan.admissible) {
                    assert_eq!(b == '1', a);
                }
            } else {
                assert!(s.get("plan").is_none());
            }
        }
        // Both fixtures pass an obstacle: the vehicles saw it, remembered it and avoided it.
        assert!(!log.hulls.is_empty());
        assert!(planned > 0);
    }
}
