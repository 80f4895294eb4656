//! Integration tests of shoal-planner.

mod conformance;
mod corridor;
mod sector;
