//! shoal-benches: criterion benches across shoal's crates, and the fixtures they share. A tool, not
//! a layer: nothing depends on it.
