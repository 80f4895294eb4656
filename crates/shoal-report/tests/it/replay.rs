//! replay.html: one self-contained page whose data is the run, frame for frame.

use shoal_report::replay_html;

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
        },
        shoal_report::ReplayRun {
            algorithm: "mine",
            recording: &run.recording,
            detail: "second",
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
}

#[test]
fn the_page_holds_the_run_frame_for_frame() {
    for run in [group(), single()] {
        let page = replay_html(
            &run.scenario,
            &run.recording,
            "proposed",
            "a <detail> & more",
        );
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
        assert_eq!(
            page,
            replay_html(
                &run.scenario,
                &run.recording,
                "proposed",
                "a <detail> & more"
            )
        );
    }
}
