//! shoal-formation's integration tests: one binary, one module per concept.
