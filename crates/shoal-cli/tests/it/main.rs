//! Integration tests of the shoal command line.
