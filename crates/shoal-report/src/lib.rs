//! shoal-report: turns recorded runs into pictures (SVG text) and tables (plain text, Markdown).
//! It depends on shoal-sim (recording and metrics types) and shoal-geom only, never on a pilot
//! or a baseline, and does no file I/O: it returns Strings and the caller writes them.
//!
//! Output is deterministic: the same inputs give byte-identical SVG and text (no timestamps, no
//! random ids, no hash-map order, fixed decimals).

mod deviation;
mod draw;
mod num;
mod replay;
mod scene;
mod stats_plot;
mod style;
mod table;
mod view;

pub use deviation::{DeviationOptions, deviation_svg};
pub use replay::{ReplayRun, comparison_html, replay_html};
pub use scene::{SceneOptions, comparison_svg, scene_svg};
pub use stats_plot::{CdfSeries, IntervalSeries, cdf_plot_svg, interval_plot_svg};
pub use table::{comparison_markdown, summary_table};
