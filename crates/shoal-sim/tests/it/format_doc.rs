//! docs/scenario-format.md is the schema's own reference, and scenarios/reference.ron shows
//! every section of the format.

use std::path::{Path, PathBuf};

use shoal_sim::Scenario;
use shoal_sim::scenario::reference::format_reference;

use crate::scenario_path;

/// The line after which docs/scenario-format.md is generated.
const MARKER: &str = "<!-- generated from crates/shoal-sim/src/scenario/raw.rs: do not edit below; \
                      `SHOAL_BLESS=1 cargo test -p shoal-sim --test it format_doc` rewrites it -->";

fn doc_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md")
}

#[test]
fn the_format_reference_is_generated_from_the_schema() {
    let path = doc_path();
    let text = std::fs::read_to_string(&path).unwrap();
    let (head, tail) = text
        .split_once(MARKER)
        .expect("docs/scenario-format.md has the generated section's marker");
    let wanted = format!("\n\n{}", format_reference());
    if std::env::var_os("SHOAL_BLESS").is_some() {
        let temporary = path.with_extension("md.tmp");
        std::fs::write(&temporary, format!("{head}{MARKER}{wanted}")).unwrap();
        std::fs::rename(&temporary, &path).unwrap();
        return;
    }
    assert!(
        tail == wanted,
        "docs/scenario-format.md is stale: the scenario schema's doc comments, types or \
         defaults changed. Rewrite it with `SHOAL_BLESS=1 cargo test -p shoal-sim --test it \
         format_doc`"
    );
}

#[test]
fn the_reference_scenario_shows_every_section_and_validates() {
    let path = scenario_path("reference");
    let text = std::fs::read_to_string(&path).unwrap();
    let schema = schemars::schema_for!(shoal_sim::scenario::raw::RawScenario);
    let sections = schema
        .as_value()
        .get("properties")
        .and_then(|p| p.as_object())
        .unwrap();
    for field in sections.keys() {
        assert!(
            text.lines()
                .any(|line| line.trim_start().starts_with(&format!("{field}:"))),
            "scenarios/reference.ron does not show `{field}`"
        );
    }
    let raw = Scenario::read_raw(&path).unwrap();
    Scenario::validate(raw, "reference").unwrap();
}
