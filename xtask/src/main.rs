//! xtask: project chores run as `cargo xtask <task>` (ci, tidy).

fn main() {}
