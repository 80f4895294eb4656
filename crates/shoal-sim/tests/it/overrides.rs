//! `--set PATH=VALUE`: every path form works, and every kind of mistake is named.

use proptest::prelude::*;
use shoal_sim::scenario::overrides::{apply, canonical_ron};
use shoal_sim::scenario::raw::{
    RawCurrent, RawFormation, RawObstacle, RawScenario, with_wide_numbers,
};
use shoal_sim::{Override, Scenario, ScenarioError};

use crate::scenario_path;

const BUNDLED: &[&str] = &[
    "five-complex",
    "five-simple",
    "formation-complex",
    "formation-discrete",
    "formation-simple",
    "narrow-waterway",
    "single-complex",
    "single-discrete",
    "single-mixed",
    "single-seamount",
    "gen-channel-triangle",
    "gen-channel-current-triangle",
    "gen-clutter-single",
    "gen-clutter-triangle",
    "gen-mixed-single",
    "gen-mixed-triangle",
    "gen-mixed-five",
    "reference",
];

fn raw(name: &str) -> RawScenario {
    Scenario::read_raw(&scenario_path(name)).unwrap()
}

fn set(raw: &RawScenario, spec: &str) -> Result<RawScenario, String> {
    let o: Override = spec
        .parse()
        .map_err(|e: shoal_sim::OverrideError| e.to_string())?;
    apply(raw, &o).map_err(|e| e.to_string())
}

#[test]
fn every_bundled_scenario_round_trips_through_its_canonical_text() {
    for name in BUNDLED {
        let raw = raw(name);
        // Read as the file reader reads (its numbers in one form each: `with_wide_numbers`).
        let back: RawScenario = with_wide_numbers(ron::from_str(&canonical_ron(&raw)).unwrap());
        assert_eq!(back, raw, "{name}");
        let scenario = Scenario::validate(raw.clone(), name).unwrap();
        let again = Scenario::from_ron(&scenario.canonical_ron(), name).unwrap();
        assert_eq!(again.hash(), scenario.hash(), "{name}");
    }
}

#[test]
fn plain_fields_sections_and_tuples() {
    let base = raw("formation-simple");
    let r = set(&base, "behavior.alpha=0.8").unwrap();
    assert_eq!(r.behavior.alpha, 0.8);
    assert_eq!(r.behavior.beta, base.behavior.beta);
    let r = set(&base, "sonar.sectors = 32").unwrap();
    assert_eq!(r.sonar.sectors, 32);
    let r = set(&base, "goal.0=300").unwrap();
    assert_eq!(r.goal, (300.0, 0.0));
    let r = set(&base, "goal=(100.0, 50.0)").unwrap();
    assert_eq!(r.goal, (100.0, 50.0));
    let r = set(&base, "seed=7").unwrap();
    assert_eq!(r.seed, 7);
    let r = set(&base, "comms.range_m=Some(50.0)").unwrap();
    assert_eq!(r.comms.range_m, Some(50.0));
    let r = set(&base, "vehicles[0].start.heading_deg=45").unwrap();
    let start = r.vehicles[0].start.unwrap();
    assert_eq!((start.x, start.y, start.heading_deg), (0.0, 0.0, 45.0));
    let r = set(&base, "name=\"other\"").unwrap();
    assert_eq!(r.name, "other");
}

#[test]
fn enum_variants_whole_and_by_field() {
    let base = raw("formation-simple");
    let r = set(&base, "formation.distance=30").unwrap();
    assert_eq!(
        r.formation,
        RawFormation::Triangle {
            distance: 30.0,
            angle_deg: 143.0
        }
    );
    let r = set(&base, "current=Constant(speed: 0.3, direction_deg: 90.0)").unwrap();
    assert_eq!(
        r.current,
        RawCurrent::Constant {
            speed: 0.3,
            direction_deg: 90.0
        }
    );
    let r = set(&r, "current.speed=0.2").unwrap();
    assert!(matches!(r.current, RawCurrent::Constant { speed, .. } if speed == 0.2));
    let r = set(&base, "world.obstacles[0].rotation_deg=30").unwrap();
    assert!(
        matches!(r.world.obstacles[0], RawObstacle::Rect { rotation_deg, .. } if rotation_deg == 30.0)
    );
    let r = set(&base, "model=Kinematic").unwrap();
    assert_eq!(r.model, shoal_sim::scenario::raw::RawModel::Kinematic);
}

#[test]
fn options_are_looked_through_and_none_must_be_given_whole() {
    let base = raw("single-discrete");
    let e = set(&base, "world.field.seed=7").unwrap_err();
    assert!(e.contains("is None") && e.contains("world.field"), "{e}");
    let r = set(
        &base,
        "world.field=Some((count: 3, min: (0.0, -50.0), max: (100.0, 50.0), radius: (1.0, 2.0)))",
    )
    .unwrap();
    let r = set(&r, "world.field.seed=9").unwrap();
    assert_eq!(r.world.field.as_ref().unwrap().seed, 9);
    assert_eq!(r.world.field.as_ref().unwrap().count, 3);
}

/// Sections the canonical text leaves out at their default (so that scenarios without them
/// keep their hash) can still be set, whole or by field; a list must be given whole.
#[test]
fn sections_left_out_at_their_default_are_set_whole_or_by_field() {
    let base = raw("formation-simple");
    assert!(!canonical_ron(&base).contains("navigation"));
    assert!(!canonical_ron(&base).contains("faults"));
    let r = set(&base, "navigation.drift_m_per_sqrt_s=0.3").unwrap();
    assert_eq!(r.navigation.drift_m_per_sqrt_s, 0.3);
    assert_eq!(r.navigation.position_sigma_m, 0.0);
    let r = set(&r, "navigation.heading_bias_deg=2.0").unwrap();
    assert_eq!(
        (
            r.navigation.drift_m_per_sqrt_s,
            r.navigation.heading_bias_deg
        ),
        (0.3, 2.0)
    );
    let r = set(&base, "navigation=(position_sigma_m: 1.5)").unwrap();
    assert_eq!(r.navigation.position_sigma_m, 1.5);
    let r = set(
        &base,
        "vehicles[1].navigation=Some((heading_sigma_deg: 3.0))",
    )
    .unwrap();
    assert_eq!(r.vehicles[1].navigation.unwrap().heading_sigma_deg, 3.0);
    let r = set(&base, "vehicles[1].comms=Some((range_m: Some(40.0)))").unwrap();
    assert_eq!(r.vehicles[1].comms.unwrap().range_m, Some(40.0));
    let r = set(&base, "faults=[ThrustLost(vehicle: 1, at_s: 5.0)]").unwrap();
    assert_eq!(r.faults.len(), 1);
    let e = set(&base, "faults[0].at_s=3.0").unwrap_err();
    assert!(e.contains("give it whole first"), "{e}");
    let e = set(&base, "navigation.drift=0.3").unwrap_err();
    assert!(e.contains("drift"), "{e}");
}

#[test]
fn a_missing_baseline_table_is_created() {
    let base = raw("single-discrete");
    let r = set(&base, "baselines.apf.k_rep=5000.0").unwrap();
    let r = set(&r, "baselines.apf.influence=40.0").unwrap();
    let r = set(&r, "baselines.rrt.seed=3").unwrap();
    let text = canonical_ron(&r);
    assert!(text.contains("\"k_rep\":5000.0"), "{text}");
    assert!(text.contains("\"influence\":40.0"), "{text}");
    assert!(text.contains("\"rrt\":{\"seed\":3}"), "{text}");
    let r = set(&r, "baselines.apf.k_rep=6000.0").unwrap();
    assert!(canonical_ron(&r).contains("\"k_rep\":6000.0"));
}

#[test]
fn each_mistake_is_named() {
    let base = raw("formation-simple");
    let cases: &[(&str, &[&str])] = &[
        ("behavior.alpha", &["PATH=VALUE"]),
        ("=3", &["path is empty"]),
        ("behavior.alpha=", &["value is empty"]),
        ("behavior..alpha=1", &["empty step"]),
        ("vehicles[x]=1", &["not an index"]),
        ("behavior.alpah=1", &["no field `alpah`", "alpha", "beta"]),
        ("sonr.sectors=3", &["no field `sonr`", "sonar"]),
        ("vehicles[5].start=None", &["3 elements", "out of range"]),
        ("goal.x=1", &["2-tuple", "no field `x`"]),
        ("behavior.alpha.x=1", &["`behavior.alpha`", "no field `x`"]),
        (
            "sonar.sectors=64.5",
            &["sonar.sectors", "64.5", "whole number", "it was 64"],
        ),
        ("sonar.range=\"far\"", &["sonar.range", "it was `60.0`"]),
        ("behavior.alpha=\"high\"", &["behavior.alpha"]),
        ("behavior.alpha=1.0, beta: 3.0", &["not a RON value"]),
        ("current.speed=1", &["`current` is None"]),
        ("formation=Square(side: 3.0)", &["Square"]),
    ];
    for (spec, needles) in cases {
        let e = set(&base, spec).unwrap_err();
        for needle in *needles {
            assert!(e.contains(needle), "{spec}: `{e}` lacks `{needle}`");
        }
        assert!(e.starts_with("--set "), "{spec}: {e}");
    }
}

#[test]
fn an_overridden_value_is_validated_like_the_file() {
    let o: Override = "behavior.alpha=-1.0".parse().unwrap();
    let e = Scenario::load_with(&scenario_path("formation-simple"), &[o]).unwrap_err();
    let ScenarioError::Invalid { origin, field, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(field, "behavior.alpha");
    assert!(origin.contains("--set behavior.alpha=-1.0"), "{e}");
    let o: Override = "behavior.alph=1.0".parse().unwrap();
    let e = Scenario::load_with(&scenario_path("formation-simple"), &[o]).unwrap_err();
    assert!(matches!(e, ScenarioError::Override { .. }), "{e}");
    assert!(e.to_string().contains("formation-simple.ron"), "{e}");
}

#[test]
fn overrides_are_recorded_and_change_the_hash() {
    let path = scenario_path("formation-simple");
    let plain = Scenario::load(&path).unwrap();
    let o: Override = "behavior.alpha=0.8".parse().unwrap();
    let set = Scenario::load_with(&path, std::slice::from_ref(&o)).unwrap();
    assert_eq!(set.overrides, vec![o]);
    assert_eq!(set.behavior.planner.alpha, 0.8);
    assert_ne!(plain.hash(), set.hash());
    // Setting a field to the value it already has is the same scenario.
    let same = Scenario::load_with(&path, &["behavior.alpha=1.0".parse().unwrap()]).unwrap();
    assert_eq!(plain.hash(), same.hash());
    assert!(plain.hash().starts_with("sha256:") && plain.hash().len() == 7 + 64);
}

#[test]
fn a_field_may_take_its_seed_from_the_run() {
    let field = "world.field=Some((count: 20, min: (100.0, -80.0), max: (300.0, 80.0), \
                 radius: (2.0, 5.0), seed_from_run: true))";
    let path = scenario_path("single-discrete");
    let with = |seed: u64| {
        let o = [
            field.parse().unwrap(),
            Override::new("seed", seed.to_string()),
        ];
        Scenario::load_with(&path, &o).unwrap()
    };
    let (a, b, a2) = (with(1), with(2), with(1));
    let centres = |s: &Scenario| format!("{:?}", s.world.obstacles());
    assert_ne!(centres(&a), centres(&b));
    assert_eq!(centres(&a), centres(&a2));
    assert!(a.seeded_parts().contains(&"world.field"));
    assert!(Scenario::load(&path).unwrap().seeded_parts().is_empty());
    // A navigation error is drawn from the seed too; a constant compass error is not.
    let with = |o: &str| {
        Scenario::load_with(&path, &[o.parse().unwrap()])
            .unwrap()
            .seeded_parts()
    };
    assert!(with("navigation.heading_sigma_deg=1.0").contains(&"navigation error"));
    assert!(with("navigation.heading_bias_deg=1.0").is_empty());
    // Both a seed and seed_from_run is refused.
    let o = [
        field.parse().unwrap(),
        "world.field.seed=4".parse().unwrap(),
    ];
    let e = Scenario::load_with(&path, &o).unwrap_err();
    assert!(e.to_string().contains("world.field.seed"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any finite value set on a numeric field reads back exactly, and the text round-trips.
    #[test]
    fn numbers_set_read_back(alpha in -1e6f64..1e6, sectors in 1usize..512, x in -1e5f64..1e5) {
        let base = raw("single-discrete");
        let r = set(&base, &format!("behavior.alpha={alpha:?}")).unwrap();
        prop_assert_eq!(r.behavior.alpha.to_bits(), alpha.to_bits());
        let r = set(&r, &format!("sonar.sectors={sectors}")).unwrap();
        prop_assert_eq!(r.sonar.sectors, sectors);
        let r = set(&r, &format!("goal.1={x:?}")).unwrap();
        prop_assert_eq!(r.goal.1.to_bits(), x.to_bits());
        let back: RawScenario = ron::from_str(&canonical_ron(&r)).unwrap();
        prop_assert_eq!(back, r);
    }
}

/// Untyped numbers (the `baselines` table) keep their value and form through the canonical
/// text: RON read 2^64 as an `f32` and wrote it as `1.8446744e19`, another number, and `-0` as
/// an `i8` that read back as a `u8` (found by fuzzing).
#[test]
fn baseline_numbers_keep_their_value_through_the_canonical_text() {
    let text = std::fs::read_to_string(scenario_path("single-discrete"))
        .unwrap()
        .replacen(
            "name:",
            "baselines: {\"rrt\": (step: 18446744073709551616, bias: 1.5, \
             list: [Some(0.1), 3.0e38, -0, -7, 300])},\n    name:",
            1,
        );
    let raw = Scenario::parse(&text, "t.ron").unwrap();
    let back = Scenario::parse(&canonical_ron(&raw), "t.ron").unwrap();
    assert_eq!(back.baselines, raw.baselines);
    let step = |r: &RawScenario| format!("{:?}", r.baselines["rrt"]);
    assert!(
        step(&raw).contains("1.8446744073709552e19"),
        "{}",
        step(&raw)
    );
}
