//! Integration tests of shoal-report.
