//! Fuzzing the scenario path on the stable toolchain: the bundled scenarios, as written and in
//! their canonical form, mutated at the byte and token level (spans deleted, inserted and
//! duplicated, numbers swapped for extreme values, names for other names, lists emptied or
//! grown to thousands of elements, groups copied over others, whole fields added, bytes that
//! are not UTF-8), then put through `fuzz_check` (parse, validate, round trip, a short run).
//!
//! `cargo test` runs a few hundred cases (`SHOAL_FUZZ_CASES` changes it). The long run is
//! ignored by default:
//!
//! ```text
//! SHOAL_FUZZ_CASES=1000000 cargo test --release -p shoal-sim --test it fuzz_long -- --ignored --nocapture
//! ```
//!
//! A failing input is written to `$CARGO_TARGET_TMPDIR/fuzz-failures/`; once its cause is
//! fixed it belongs in `tests/fuzz-regressions/`, which `fuzz_regressions_replay` replays.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::{Index, select};
use proptest::test_runner::{Config, RngSeed, TestRunner};
use shoal_sim::Scenario;
use shoal_sim::scenario::overrides::canonical_ron;

use crate::fuzz_check::{self, SIM_S, Timing, Verdict};

/// A seed: its name (for failure reports) and its text.
struct Seed {
    name: String,
    text: Vec<u8>,
}

/// Every bundled scenario (the top-level `scenarios/*.ron`) without its header comment, the
/// same in its canonical form (every field written out, so a mutation can reach each default),
/// and two small hand-written ones.
fn seeds() -> &'static [Seed] {
    static SEEDS: OnceLock<Vec<Seed>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        paths.sort();
        assert!(paths.len() >= 10, "bundled scenarios in {}", dir.display());
        let mut seeds = Vec::new();
        for path in paths {
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&path).unwrap();
            let body = &text[text.find("\n(").map_or(0, |i| i + 1)..];
            let raw = Scenario::parse(&text, &name).unwrap();
            seeds.push(Seed {
                name: name.clone(),
                text: body.as_bytes().to_vec(),
            });
            seeds.push(Seed {
                name: format!("{name} (canonical)"),
                text: canonical_ron(&raw).into_bytes(),
            });
        }
        for (name, text) in SMALL {
            seeds.push(Seed {
                name: name.to_string(),
                text: text.as_bytes().to_vec(),
            });
        }
        seeds
    })
}

const SMALL: &[(&str, &str)] = &[
    (
        "small-single",
        "(name: \"t\", duration_s: 10.0, vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))], \
         formation: Single, narrow_formation: Single, goal: (100.0, 0.0), \
         world: (obstacles: [Circle(center: (50.0, 20.0), radius: 5.0), \
         Rect(center: (70.0, -20.0), size: (4.0, 8.0), rotation_deg: 30.0), \
         Polygon(vertices: [(30.0, 30.0), (40.0, 30.0), (35.0, 40.0)])]))",
    ),
    (
        "small-slots",
        "(name: \"s\", duration_s: 5.0, model: Kinematic, vehicles: [(role: Leader, start: \
         Some((0.0, 0.0, 0.0))), (role: Follower), (role: Follower, start: Some((-20.0, 10.0, 0.0)))], \
         formation: Slots([(15.0, 150.0), (15.0, -150.0)]), narrow_formation: Inline(spacing: 12.0, \
         followers: 2), goal: (80.0, 0.0), current: Constant(speed: 0.5, direction_deg: 90.0), \
         world: (field: Some((count: 5, min: (20.0, -30.0), max: (60.0, 30.0), radius: (1.0, 2.0)))))",
    ),
];

/// Numbers a mutation puts in place of one: zeros, extremes, non-finite spellings, counts at
/// and past their limits, integers past every integer type.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "0.0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "2",
    "3",
    "1e308",
    "-1e308",
    "1e309",
    "-1e309",
    "1e-308",
    "5e-324",
    "-5e-324",
    "NaN",
    "inf",
    "-inf",
    "+inf",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "340282366920938463463374607431768211456",
    "4294967295",
    "4294967296",
    "1024",
    "1025",
    "4096",
    "4097",
    "999",
    "1000",
    "1001",
    "10000",
    "100000",
    "100001",
    "1e6",
    "1e7",
    "10000001",
    "1e8",
    "1e15",
    "3600",
    "3600.0000001",
    "360",
    "180",
    "90",
    "89.99999",
    "1e-9",
    "0.999999999",
    "1.0000001",
    "64",
    "65",
    "32",
    "33",
    "0x10",
    "1_000",
    ".5",
    "5.",
    "1e",
    "--1",
];

/// Names a mutation puts in place of one: every variant and field of the file.
const NAMES: &[&str] = &[
    "Leader",
    "Follower",
    "Single",
    "Triangle",
    "Inline",
    "FiveVehicle",
    "Slots",
    "Circle",
    "Rect",
    "Polygon",
    "Some",
    "None",
    "Remus100",
    "Kinematic",
    "Constant",
    "GaussMarkov",
    "Channel",
    "Clutter",
    "Mixed",
    "Sum",
    "Max",
    "true",
    "false",
    "name",
    "description",
    "seed",
    "seed_from_run",
    "duration_s",
    "rates",
    "world",
    "obstacles",
    "field",
    "generator",
    "vehicles",
    "role",
    "start",
    "model",
    "formation",
    "narrow_formation",
    "goal",
    "sonar",
    "perception",
    "behavior",
    "comms",
    "current",
    "trapped_after_s",
    "baselines",
    "count",
    "sections",
    "radius",
    "center",
    "size",
    "vertices",
    "spacing",
    "followers",
    "distance",
    "angle_deg",
    "sectors",
    "beams_per_sector",
    "range",
    "clearance_m",
    "turn_radius_m",
    "density_per_km2",
    "record_hz",
    "dynamics_hz",
    "rock_vertices_max",
    "unknown_field",
    "r#name",
];

/// Bytes a mutation inserts: the syntax of RON, comments, strings, a byte-order mark, and
/// sequences that are not UTF-8 (a lone continuation byte, a truncated sequence, an encoded
/// surrogate, a code point past U+10FFFF).
const TOKENS: &[&[u8]] = &[
    b"(",
    b")",
    b"[",
    b"]",
    b"{",
    b"}",
    b",",
    b":",
    b"\"",
    b"'",
    b"Some(",
    b"None",
    b"//",
    b"/*",
    b"*/",
    b"\n",
    b" ",
    b"-",
    b".",
    b"e",
    b"#",
    b"r#\"",
    b"\\",
    b"\\u{110000}",
    b"()",
    b"[]",
    b"(0.0, 0.0)",
    b"unknown_field: 1,",
    b"\xef\xbb\xbf",
    b"\x00",
    b"\xff",
    b"\xc3",
    b"\x80",
    b"\xed\xa0\x80",
    b"\xf4\x90\x80\x80",
    "é".as_bytes(),
    "\u{2028}".as_bytes(),
];

/// Whole fields a mutation adds at the top level (a duplicate of one already there is a parse
/// error, which is fine): limits, extremes and the rarer variants.
const FIELDS: &[&str] = &[
    "rates: (dynamics_hz: 1000.0, decision_hz: 1000.0, sonar_hz: 1000.0, record_hz: 1000.0),",
    "rates: (dynamics_hz: 10.0, decision_hz: 0.001, sonar_hz: 10.0, record_hz: 1e-300),",
    "sonar: (sectors: 1024, beams_per_sector: 4, range: 100000.0),",
    "sonar: (sectors: 64, beams_per_sector: 64, range: 100000.0),",
    "sonar: (sectors: 1024, beams_per_sector: 64),",
    "sonar: (opening_deg: 360.0, sectors: 1, beams_per_sector: 1, range: 5e-324),",
    "sonar: (range_sigma: 1e300, dropout_probability: 1.0, clutter_probability: 1.0),",
    "model: Kinematic,",
    "current: GaussMarkov(speed: 5.0, direction_deg: 0.0, speed_min: 0.0, speed_max: 5.0, \
     time_constant_s: 1e-300, speed_sigma: 1e300, direction_sigma_deg: 1e300, \
     direction_max_deviation_deg: 1e300),",
    "current: Constant(speed: 5.0, direction_deg: 180.0),",
    "current: Constant(speed: -5.0, direction_deg: 1e308),",
    "comms: (rate_hz: 1e300, latency_s: 1e300, loss_probability: 1.0, range_m: Some(5e-324)),",
    "comms: (rate_hz: 5e-324, latency_s: 0.0, loss_probability: 0.0, range_m: None),",
    "perception: (link_distance: 1e-300, min_incidence_deg: 89.9, memory_s: 1e6, \
     merge_distance: 1e6),",
    "perception: (link_distance: 1e6, min_incidence_deg: 0.0, memory_s: 0.0, merge_distance: 0.0),",
    "behavior: (leader_speed: 1e6, max_speed: 1e6, min_speed: 0.0, risk_distance: 1e6),",
    "behavior: (alpha: 0.0, beta: 0.0, normalization: Sum, turning_radius: 1e6, \
     separation_horizon_s: 300.0, lookahead: 1e6),",
    "behavior: (arrival_radius: 1e6, waypoint_radius: 5e-324, speed_rate: 5e-324, \
     coast_drag: 1e6, recovery_threshold: 5e-324),",
    "trapped_after_s: 5e-324,",
    "seed: 18446744073709551615,",
    "duration_s: 100000.0,",
    "baselines: {\"apf\": (k_rep: NaN, k_att: inf), \"rrt\": [1, 2, 3]},",
    "description: \"\\u{0}\\n\\\"\",",
    "world: (field: Some((count: 100000, min: (-1e7, -1e7), max: (1e7, 1e7), \
     radius: (1e-300, 1e-300), keep_clear: 0.0))),",
    "world: (field: Some((count: 100000, min: (0.0, 0.0), max: (100.0, 100.0), \
     radius: (0.1, 0.1), keep_clear: 0.0))),",
    "world: (obstacles: [Circle(center: (1e7, 1e7), radius: 1e-300), \
     Rect(center: (0.0, 0.0), size: (1e-300, 1e7), rotation_deg: 1e308)]),",
    "world: (generator: Some(Channel(sections: 64, length_max_m: 100000.0, \
     width_max_m: 100000.0, coast_m: 100000.0))),",
    "world: (generator: Some(Clutter(box_min_m: (-100000.0, -100000.0), \
     box_max_m: (100000.0, 100000.0), count: 10000, radius_min_m: 1e-300, \
     radius_max_m: 1e-300, clearance_m: Some(5e-324), turn_radius_m: Some(0.0)))),",
    "world: (generator: Some(Mixed(box_min_m: (0.0, -50.0), box_max_m: (500.0, 50.0), \
     density_per_km2: 1e300, rock_vertices_min: 32, rock_vertices_max: 32))),",
    "world: (generator: Some(Clutter(box_min_m: (50.0, -100.0), box_max_m: (400.0, 100.0), \
     count: 10000, clearance_m: Some(100000.0)))),",
    "vehicles: [],",
    "formation: Slots([]),",
    "narrow_formation: Inline(spacing: 5e-324, followers: 999),",
];

/// One edit of the input.
#[derive(Debug, Clone)]
enum Mutation {
    /// Bytes `[at, at + len)` removed.
    Delete(Index, usize),
    /// A token inserted at a byte.
    Insert(Index, &'static [u8]),
    /// Bytes `[from, from + len)` copied to `to`.
    Duplicate(Index, usize, Index),
    /// One byte replaced.
    Flip(Index, u8),
    /// One number replaced.
    Number(Index, &'static str),
    /// One name replaced.
    Name(Index, &'static str),
    /// A bracketed group (a list, a tuple, a struct) emptied.
    Clear(Index),
    /// One element of a bracketed group repeated.
    Repeat(Index, Index, usize),
    /// One bracketed group copied over another.
    Splice(Index, Index),
    /// A field added at the top level.
    Field(&'static str),
}

/// The most bytes an input grows to.
const MAX_INPUT_BYTES: usize = 1 << 20;

fn mutation() -> impl Strategy<Value = Mutation> {
    let times = prop_oneof![2usize..8, 995usize..1005, 4090usize..4100];
    prop_oneof![
        // Numbers, grown lists and added fields mostly keep the text parseable, so they reach
        // validation and the run; the byte-level edits mostly test the parser.
        1 => (any::<Index>(), 1usize..64).prop_map(|(a, n)| Mutation::Delete(a, n)),
        1 => (any::<Index>(), select(TOKENS)).prop_map(|(a, t)| Mutation::Insert(a, t)),
        1 => (any::<Index>(), 1usize..64, any::<Index>())
            .prop_map(|(a, n, b)| Mutation::Duplicate(a, n, b)),
        1 => (any::<Index>(), any::<u8>()).prop_map(|(a, b)| Mutation::Flip(a, b)),
        10 => (any::<Index>(), select(NUMBERS)).prop_map(|(a, n)| Mutation::Number(a, n)),
        1 => (any::<Index>(), select(NAMES)).prop_map(|(a, n)| Mutation::Name(a, n)),
        1 => any::<Index>().prop_map(Mutation::Clear),
        2 => (any::<Index>(), any::<Index>(), times)
            .prop_map(|(g, e, n)| Mutation::Repeat(g, e, n)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Splice(a, b)),
        3 => select(FIELDS).prop_map(Mutation::Field),
    ]
}

/// A seed and the edits made to it.
#[derive(Debug, Clone)]
struct Case {
    seed: Index,
    mutations: Vec<Mutation>,
}

fn case() -> impl Strategy<Value = Case> {
    (any::<Index>(), prop::collection::vec(mutation(), 1..5))
        .prop_map(|(seed, mutations)| Case { seed, mutations })
}

impl Case {
    fn seed(&self) -> &'static Seed {
        let seeds = seeds();
        &seeds[self.seed.index(seeds.len())]
    }

    fn bytes(&self) -> Vec<u8> {
        let mut text = self.seed().text.clone();
        for m in &self.mutations {
            apply(&mut text, m);
        }
        text
    }
}

fn is_word(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The byte spans of the numbers in `text` (`12`, `-0.5`, `1e-9`).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit() && (i == 0 || !is_word(text[i - 1]));
        if !starts {
            i += 1;
            continue;
        }
        let start = if i > 0 && text[i - 1] == b'-' {
            i - 1
        } else {
            i
        };
        let mut end = i;
        while end < text.len()
            && (text[end].is_ascii_digit()
                || matches!(text[end], b'.' | b'_' | b'e' | b'E')
                || (matches!(text[end], b'+' | b'-') && matches!(text[end - 1], b'e' | b'E')))
        {
            end += 1;
        }
        spans.push((start, end));
        i = end;
    }
    spans
}

/// The byte spans of the names in `text` (fields, variants, `true`).
fn names(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if (text[i].is_ascii_alphabetic() || text[i] == b'_') && (i == 0 || !is_word(text[i - 1])) {
            let mut end = i;
            while end < text.len() && is_word(text[end]) {
                end += 1;
            }
            spans.push((i, end));
            i = end;
        } else {
            i += 1;
        }
    }
    spans
}

/// The bracketed groups of `text`, `(open, close)` with `close` the closing bracket's index.
fn groups(text: &[u8]) -> Vec<(usize, usize)> {
    let mut open = Vec::new();
    let mut spans = Vec::new();
    for (i, &b) in text.iter().enumerate() {
        match b {
            b'(' | b'[' | b'{' => open.push((i, b)),
            b')' | b']' | b'}' => {
                let expected = match b {
                    b')' => b'(',
                    b']' => b'[',
                    _ => b'{',
                };
                if let Some((start, kind)) = open.pop()
                    && kind == expected
                {
                    spans.push((start, i));
                }
            }
            _ => {}
        }
    }
    spans
}

/// The top-level elements of the group `(open, close)`, as spans (commas not included).
fn elements(text: &[u8], (open, close): (usize, usize)) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut depth = 0i32;
    let mut start = open + 1;
    for (i, &b) in text.iter().enumerate().take(close).skip(open + 1) {
        match b {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => depth -= 1,
            b',' if depth == 0 => {
                spans.push((start, i));
                start = i + 1;
            }
            _ => {}
        }
    }
    if text[start..close].iter().any(|b| !b.is_ascii_whitespace()) {
        spans.push((start, close));
    }
    spans
}

fn replace(text: &mut Vec<u8>, (start, end): (usize, usize), with: &[u8]) {
    if text.len() - (end - start) + with.len() <= MAX_INPUT_BYTES {
        text.splice(start..end, with.iter().copied());
    }
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let len = text.len();
    match m {
        Mutation::Delete(at, n) if len > 0 => {
            let a = at.index(len);
            text.drain(a..(a + n).min(len));
        }
        Mutation::Insert(at, token) => {
            let a = at.index(len + 1);
            replace(text, (a, a), token);
        }
        Mutation::Duplicate(from, n, to) if len > 0 => {
            let a = from.index(len);
            let span = text[a..(a + n).min(len)].to_vec();
            let b = to.index(len + 1);
            replace(text, (b, b), &span);
        }
        Mutation::Flip(at, byte) if len > 0 => {
            let a = at.index(len);
            text[a] = *byte;
        }
        Mutation::Number(which, value) => {
            let spans = numbers(text);
            if !spans.is_empty() {
                replace(text, spans[which.index(spans.len())], value.as_bytes());
            }
        }
        Mutation::Name(which, value) => {
            let spans = names(text);
            if !spans.is_empty() {
                replace(text, spans[which.index(spans.len())], value.as_bytes());
            }
        }
        Mutation::Clear(which) => {
            let spans = groups(text);
            if !spans.is_empty() {
                let (open, close) = spans[which.index(spans.len())];
                replace(text, (open + 1, close), b"");
            }
        }
        Mutation::Repeat(which, element, times) => {
            let spans = groups(text);
            if spans.is_empty() {
                return;
            }
            let group = spans[which.index(spans.len())];
            let items = elements(text, group);
            if items.is_empty() {
                return;
            }
            let (start, end) = items[element.index(items.len())];
            let item = text[start..end].to_vec();
            let times = (*times).min(MAX_INPUT_BYTES / (item.len() + 1));
            let mut grown = Vec::with_capacity((item.len() + 1) * times);
            for k in 0..times {
                if k > 0 {
                    grown.push(b',');
                }
                grown.extend_from_slice(&item);
            }
            replace(text, (start, end), &grown);
        }
        Mutation::Splice(from, to) => {
            let spans = groups(text);
            if !spans.is_empty() {
                let (a, b) = spans[from.index(spans.len())];
                let piece = text[a..=b].to_vec();
                let (c, d) = spans[to.index(spans.len())];
                replace(text, (c, d + 1), &piece);
            }
        }
        Mutation::Field(field) => {
            if let Some(open) = text.iter().position(|&b| b == b'(') {
                replace(text, (open + 1, open + 1), field.as_bytes());
            }
        }
        Mutation::Delete(..) | Mutation::Duplicate(..) | Mutation::Flip(..) => {}
    }
}

/// What a run of the harness saw.
#[derive(Debug, Default)]
struct Stats {
    cases: u64,
    not_utf8: u64,
    parse_errors: u64,
    invalid: u64,
    outcomes: BTreeMap<&'static str, u64>,
    busy: Duration,
    /// Time spent on the inputs refused by the parser, by validation, and on those that ran.
    busy_parse: Duration,
    busy_invalid: Duration,
    busy_ran: Duration,
    /// With `SHOAL_FUZZ_RSS` set (Linux, one thread): the largest peak resident set over one
    /// input, kB, and that input.
    peak_rss_kb: u64,
    peak_rss_input: Vec<u8>,
    slowest: Duration,
    slowest_input: Vec<u8>,
    slowest_seed: String,
    /// Inputs whose parsing and validation, or whose run per vehicle-ping, took longer than
    /// `SHOAL_FUZZ_MAX_INPUT_S` (each is written out).
    over_limit: u64,
    /// The longest parsing and validation of one input.
    slowest_checks: Duration,
    /// The longest run per vehicle-ping of one input.
    slowest_vehicle_ping: Duration,
}

impl Stats {
    fn ran(&self) -> u64 {
        self.outcomes.values().sum()
    }

    fn add(&mut self, other: Stats) {
        self.cases += other.cases;
        self.not_utf8 += other.not_utf8;
        self.parse_errors += other.parse_errors;
        self.invalid += other.invalid;
        for (name, n) in other.outcomes {
            *self.outcomes.entry(name).or_default() += n;
        }
        self.busy += other.busy;
        self.over_limit += other.over_limit;
        self.slowest_checks = self.slowest_checks.max(other.slowest_checks);
        self.slowest_vehicle_ping = self.slowest_vehicle_ping.max(other.slowest_vehicle_ping);
        self.busy_parse += other.busy_parse;
        self.busy_invalid += other.busy_invalid;
        self.busy_ran += other.busy_ran;
        if other.peak_rss_kb > self.peak_rss_kb {
            self.peak_rss_kb = other.peak_rss_kb;
            self.peak_rss_input = other.peak_rss_input;
        }
        if other.slowest > self.slowest {
            self.slowest = other.slowest;
            self.slowest_input = other.slowest_input;
            self.slowest_seed = other.slowest_seed;
        }
    }
}

/// Where a failing input is written, named by a hash of its bytes.
fn keep_failure(bytes: &[u8]) -> PathBuf {
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let path = dir.join(format!("{hash:016x}.ron"));
    let _ = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, bytes));
    path
}

/// Checks one input, as a file would be read: text that is not UTF-8 goes through
/// `Scenario::read_text`, which must refuse it by the offset of its first bad byte.
fn check_bytes(bytes: &[u8], sim_s: f64) -> Option<Verdict> {
    check_bytes_timed(bytes, sim_s).0
}

/// [`check_bytes`], with how long its stages took.
fn check_bytes_timed(bytes: &[u8], sim_s: f64) -> (Option<Verdict>, Timing) {
    let started = Instant::now();
    match std::str::from_utf8(bytes) {
        Ok(text) => {
            let (verdict, timing) = fuzz_check::check_text_timed(text, sim_s);
            (Some(verdict), timing)
        }
        Err(bad) => {
            let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
                "fuzz-input-{}-{:?}.ron",
                std::process::id(),
                std::thread::current().id()
            ));
            std::fs::write(&path, bytes).unwrap();
            let e = Scenario::read_text(&path).expect_err("text that is not UTF-8 is refused");
            let _ = std::fs::remove_file(&path);
            let message = e.to_string();
            assert!(
                message.ends_with(&format!(
                    "(file) = byte {}: the file is not UTF-8 text",
                    bad.valid_up_to()
                )),
                "{message}"
            );
            let timing = Timing {
                checks: started.elapsed(),
                ..Timing::default()
            };
            (None, timing)
        }
    }
}

/// Runs `cases` mutated inputs on one thread, failing (after shrinking) on the first input
/// that breaks a check; the inputs are drawn from `seed`, or afresh each time without one.
fn fuzz(cases: u32, sim_s: f64, seed: Option<u64>) -> Stats {
    let config = Config {
        cases,
        source_file: Some(file!()),
        max_shrink_iters: 2048,
        rng_seed: seed.map_or(RngSeed::Random, RngSeed::Fixed),
        ..Config::default()
    };
    let stats = RefCell::new(Stats::default());
    let failing = RefCell::new(None);
    // Inputs whose runs end with one of these outcomes are written out, for a look at them.
    let keep: Vec<String> = std::env::var("SHOAL_FUZZ_KEEP")
        .map(|v| v.split(',').map(str::to_string).collect())
        .unwrap_or_default();
    let track_rss = std::env::var_os("SHOAL_FUZZ_RSS").is_some();
    let limit = Duration::from_secs_f64(env_or("SHOAL_FUZZ_MAX_INPUT_S", 1.0));
    let mut runner = TestRunner::new(config);
    let result = runner.run(&case(), |case| {
        let bytes = case.bytes();
        if track_rss {
            // Resets the peak resident set to the current one.
            std::fs::write("/proc/self/clear_refs", "5").unwrap();
        }
        let started = Instant::now();
        let verdict = std::panic::catch_unwind(|| check_bytes_timed(&bytes, sim_s));
        let took = started.elapsed();
        let rss_kb = if track_rss { peak_rss_kb() } else { 0 };
        let (verdict, timing) = match verdict {
            Ok(v) => v,
            Err(panic) => {
                // Shrinking ends on the smallest failing input: the last one kept here.
                *failing.borrow_mut() = Some((case.seed().name.clone(), bytes));
                std::panic::resume_unwind(panic);
            }
        };
        let mut s = stats.borrow_mut();
        s.cases += 1;
        s.busy += took;
        if rss_kb > s.peak_rss_kb {
            s.peak_rss_kb = rss_kb;
            s.peak_rss_input = bytes.clone();
        }
        match verdict {
            None => s.not_utf8 += 1,
            Some(Verdict::ParseError) => {
                s.parse_errors += 1;
                s.busy_parse += took;
            }
            Some(Verdict::Invalid) => {
                s.invalid += 1;
                s.busy_invalid += took;
            }
            Some(Verdict::Ran(outcome)) => {
                s.busy_ran += took;
                *s.outcomes.entry(outcome).or_default() += 1;
                if keep.iter().any(|k| k == outcome) {
                    eprintln!("{outcome}: {}", keep_failure(&bytes).display());
                }
            }
        }
        let per_vehicle_ping = timing.per_vehicle_ping();
        if timing.checks > limit || per_vehicle_ping > limit {
            s.over_limit += 1;
            eprintln!(
                "fuzz: an input took {:.3} s to check, {:.3} s per vehicle-ping to run: {}",
                timing.checks.as_secs_f64(),
                per_vehicle_ping.as_secs_f64(),
                keep_failure(&bytes).display()
            );
        }
        if timing.checks > s.slowest_checks {
            s.slowest_checks = timing.checks;
        }
        if per_vehicle_ping > s.slowest_vehicle_ping {
            s.slowest_vehicle_ping = per_vehicle_ping;
        }
        if took > s.slowest {
            s.slowest = took;
            s.slowest_input = bytes;
            s.slowest_seed = case.seed().name.clone();
        }
        Ok(())
    });
    if let Err(e) = result {
        if let Some((seed, bytes)) = failing.into_inner() {
            panic!(
                "{e}\nthe input (mutated from {seed}) is in {}",
                keep_failure(&bytes).display()
            );
        }
        panic!("{e}");
    }
    stats.into_inner()
}

/// The peak resident set of this process since the last reset, kB (`VmHWM`).
fn peak_rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(v) => v
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v} is not a number")),
        Err(_) => default,
    }
}

/// `cases` inputs over `threads` threads (thread `k` from `seed + k`, when given).
fn fuzz_parallel(cases: u64, threads: u64, sim_s: f64, seed: Option<u64>) -> Stats {
    let threads = threads.clamp(1, cases.max(1));
    let mut total = Stats::default();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let share = cases / threads + u64::from(k < cases % threads);
                let share = u32::try_from(share).expect("at most 4e9 cases per thread");
                scope.spawn(move || fuzz(share, sim_s, seed.map(|s| s.wrapping_add(k))))
            })
            .collect();
        for h in handles {
            match h.join() {
                Ok(stats) => total.add(stats),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    total
}

fn report(stats: &Stats, wall: Duration) {
    let pid = std::process::id();
    let slowest = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-slowest-{pid}.ron"));
    let _ = std::fs::write(&slowest, &stats.slowest_input);
    if stats.peak_rss_kb > 0 {
        let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-peak-rss-{pid}.ron"));
        let _ = std::fs::write(&path, &stats.peak_rss_input);
        eprintln!(
            "fuzz: largest peak resident set over one input {} MiB (in {})",
            stats.peak_rss_kb / 1024,
            path.display()
        );
    }
    eprintln!(
        "fuzz: longest parse and validation of one input {:.1} ms; longest run per \
         vehicle-ping {:.1} ms",
        stats.slowest_checks.as_secs_f64() * 1e3,
        stats.slowest_vehicle_ping.as_secs_f64() * 1e3
    );
    eprintln!(
        "fuzz: time in inputs refused by the parser {:.1} s, by validation {:.1} s, in those \
         that ran {:.1} s",
        stats.busy_parse.as_secs_f64(),
        stats.busy_invalid.as_secs_f64(),
        stats.busy_ran.as_secs_f64()
    );
    eprintln!(
        "fuzz: {} inputs in {:.1} s ({:.0}/s): {} not UTF-8, {} parse errors, {} invalid, {} ran \
         {:?}; {} over the time limit; slowest {:.1} ms (from {}, {} bytes, in {})",
        stats.cases,
        wall.as_secs_f64(),
        stats.cases as f64 / wall.as_secs_f64(),
        stats.not_utf8,
        stats.parse_errors,
        stats.invalid,
        stats.ran(),
        stats.outcomes,
        stats.over_limit,
        stats.slowest.as_secs_f64() * 1e3,
        stats.slowest_seed,
        stats.slowest_input.len(),
        slowest.display(),
    );
}

/// The harness's everyday run: a few hundred inputs reach every stage (refused by the
/// parser, refused by validation, simulated), and none breaks a check. The same inputs every
/// time (`SHOAL_FUZZ_SEED` draws others), so a failure is the change's, not the draw's.
#[test]
fn mutated_scenarios_are_refused_clearly_or_run() {
    let cases = env_or("SHOAL_FUZZ_CASES", 300u64);
    let seed = env_or("SHOAL_FUZZ_SEED", 0x5ea_5ca1e_u64);
    let started = Instant::now();
    let stats = fuzz_parallel(cases, 1, SIM_S, Some(seed));
    report(&stats, started.elapsed());
    // proptest replays the persisted failures of `proptest-regressions/fuzz.txt` first.
    assert!(stats.cases >= cases, "{} of {cases}", stats.cases);
    assert!(stats.parse_errors > 0, "{stats:?}");
    assert!(stats.invalid > 0, "{stats:?}");
    assert!(stats.ran() > 0, "{stats:?}");
}

/// The long run: `SHOAL_FUZZ_CASES` inputs (a million by default) over `SHOAL_FUZZ_THREADS`
/// threads (all cores by default): none takes longer than `SHOAL_FUZZ_MAX_INPUT_S` (1 s) to be
/// parsed and validated, nor, per vehicle-ping, to run.
#[test]
#[ignore = "long: run with --release -- --ignored"]
fn fuzz_long() {
    let cases = env_or("SHOAL_FUZZ_CASES", 1_000_000u64);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get() as u64);
    let threads = env_or("SHOAL_FUZZ_THREADS", cores);
    let limit = Duration::from_secs_f64(env_or("SHOAL_FUZZ_MAX_INPUT_S", 1.0));
    let started = Instant::now();
    let seed = std::env::var("SHOAL_FUZZ_SEED").ok().map(|v| {
        v.parse()
            .unwrap_or_else(|_| panic!("SHOAL_FUZZ_SEED={v} is not a number"))
    });
    let stats = fuzz_parallel(cases, threads, SIM_S, seed);
    report(&stats, started.elapsed());
    // proptest replays the persisted failures of `proptest-regressions/fuzz.txt` first.
    assert!(stats.cases >= cases, "{} of {cases}", stats.cases);
    assert!(
        stats.over_limit == 0,
        "{} inputs took longer than {:.3} s to check or per vehicle-ping to run (each written to \
         fuzz-failures/)",
        stats.over_limit,
        limit.as_secs_f64(),
    );
}

/// Every bundled scenario passes the checks unmutated: the canonical text round-trips to the
/// same validated scenario, and a short run ends with an outcome.
#[test]
fn every_bundled_scenario_passes_the_fuzz_checks() {
    for seed in seeds() {
        let text = std::str::from_utf8(&seed.text).unwrap();
        let verdict = fuzz_check::check_text(text, SIM_S);
        assert!(
            matches!(verdict, Verdict::Ran(_)),
            "{}: {verdict:?}",
            seed.name
        );
    }
}

/// The inputs the fuzzers found, kept in `tests/fuzz-regressions/`. Each file's first line says
/// what it must give: `// expect: parse error`, `// expect: not utf-8`, `// expect: invalid
/// FIELD: REASON` (validation names FIELD, and its reason holds REASON) or `// expect: runs
/// OUTCOME` (the short run ends with OUTCOME).
#[test]
fn fuzz_regressions_replay() {
    let replayed =
        replay_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-regressions"));
    assert!(replayed.len() >= 4, "{replayed:?}");
}

/// Replays every `.ron` file of `dir` as [`fuzz_regressions_replay`] says; how long each took.
fn replay_dir(dir: &Path) -> Vec<(PathBuf, Duration)> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    paths.sort();
    let mut replayed = Vec::new();
    for path in paths {
        let name = path.display();
        let bytes = std::fs::read(&path).unwrap();
        let first = bytes.split(|&b| b == b'\n').next().unwrap();
        let expect = std::str::from_utf8(first)
            .ok()
            .and_then(|l| l.strip_prefix("// expect: "))
            .unwrap_or_else(|| panic!("{name}: no `// expect:` line"));
        let started = Instant::now();
        let verdict = check_bytes(&bytes, SIM_S);
        let took = started.elapsed();
        if expect == "parse error" {
            assert_eq!(verdict, Some(Verdict::ParseError), "{name}");
        } else if expect == "not utf-8" {
            assert_eq!(verdict, None, "{name}");
        } else if let Some(outcome) = expect.strip_prefix("runs ") {
            assert_eq!(verdict, Some(Verdict::Ran(outcome_name(outcome))), "{name}");
        } else if let Some(rest) = expect.strip_prefix("invalid ") {
            let (field, reason) = rest.split_once(": ").unwrap_or((rest, ""));
            assert_eq!(verdict, Some(Verdict::Invalid), "{name}");
            let text = std::str::from_utf8(&bytes).unwrap();
            match Scenario::from_ron(text, "fixture.ron") {
                Err(shoal_sim::ScenarioError::Invalid {
                    field: f,
                    reason: r,
                    ..
                }) => {
                    assert_eq!(f, field, "{name}");
                    assert!(r.contains(reason), "{name}: {r}");
                    // A placement that gave up says after how many draws: never more than the
                    // bound on its work.
                    if let Some(n) = draws_in(&r) {
                        assert!(n <= 1_000_000, "{name}: {r}");
                    }
                }
                other => panic!("{name}: {other:?}"),
            }
        } else {
            panic!("{name}: unknown expectation `{expect}`");
        }
        replayed.push((path, took));
    }
    replayed
}

/// N in a reason's `(N draws)` or `(in N draws)`.
fn draws_in(reason: &str) -> Option<u64> {
    let before = &reason[..reason.find(" draws)")?];
    let digits = before.rsplit(|c: char| !c.is_ascii_digit()).next()?;
    digits.parse().ok()
}

/// An outcome's name as `Outcome::name` gives it (a `&'static str`, as `Verdict` holds).
fn outcome_name(name: &str) -> &'static str {
    [
        "reached",
        "collision",
        "no_admissible_heading",
        "stuck",
        "passage_too_narrow",
        "no_progress",
        "follower_lost",
        "numerical_failure",
        "timeout",
    ]
    .into_iter()
    .find(|&n| n == name)
    .unwrap_or_else(|| panic!("no outcome is called {name}"))
}

/// Triage: checks the input file `SHOAL_FUZZ_INPUT` and prints what it gave (the error, or the
/// run's outcome in full).
#[test]
#[ignore = "triage: SHOAL_FUZZ_INPUT=FILE cargo test -p shoal-sim --test it fuzz_input -- --ignored --nocapture"]
fn fuzz_input() {
    let path = PathBuf::from(std::env::var("SHOAL_FUZZ_INPUT").expect("SHOAL_FUZZ_INPUT=FILE"));
    let text = Scenario::read_text(&path).unwrap_or_else(|e| panic!("{e}"));
    match Scenario::from_ron(&text, fuzz_check::ORIGIN) {
        Err(e) => eprintln!("{e}"),
        Ok(s) => {
            let short = fuzz_check::short_run(&s, SIM_S);
            let pilots = shoal_sim::proposed_pilots(&short).unwrap();
            let recording = shoal_sim::run(&short, pilots).unwrap();
            eprintln!("{:?}", recording.outcome);
        }
    }
    let started = Instant::now();
    let verdict = check_bytes(&std::fs::read(&path).unwrap(), SIM_S);
    eprintln!("{verdict:?} in {:.3} s", started.elapsed().as_secs_f64());
}
