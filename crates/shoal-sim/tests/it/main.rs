//! Integration tests of shoal-sim.
