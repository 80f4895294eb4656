//! Integration tests of shoal-behavior.
