//! Integration tests of shoal-planner.

mod sector;
