//! Integration tests of shoal-sim.

mod scenarios;
