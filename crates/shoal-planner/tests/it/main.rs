//! Integration tests of shoal-planner.

mod corridor;
mod sector;
