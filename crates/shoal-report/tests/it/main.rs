//! Integration tests of shoal-report: figures and tables from genuine short runs and from
//! hand-made recordings.

mod deviation;
mod replay;
mod scene;
mod support;
mod tables;
