//! libFuzzer target: arbitrary bytes through the scenario path. Text that is UTF-8 is parsed,
//! validated, written back to RON and read again, and, when valid, run for a short stretch of
//! simulated time; every check is the stable harness's (`crates/shoal-sim/tests/it/fuzz.rs`),
//! from the same file, and so is the time limit: a second to parse and validate, a second per
//! vehicle-ping to run. Any panic is a finding. See docs/fuzzing.md.

#![no_main]

use std::time::Duration;

use libfuzzer_sys::fuzz_target;

#[allow(dead_code)]
#[path = "../../crates/shoal-sim/tests/it/fuzz_check.rs"]
mod fuzz_check;

const LIMIT: Duration = Duration::from_secs(1);

fuzz_target!(|data: &[u8]| {
    // Bytes that are not UTF-8 never reach the parser: the file reader refuses them (the stable
    // harness checks that refusal).
    if let Ok(text) = std::str::from_utf8(data) {
        let (_, timing) = fuzz_check::check_text_timed(text, fuzz_check::SIM_S);
        assert!(
            timing.checks <= LIMIT,
            "parse and validation took {:?}",
            timing.checks
        );
        let per = timing.per_vehicle_ping();
        assert!(per <= LIMIT, "the run took {per:?} per vehicle-ping");
    }
});
