//! shoal-sweep: Monte-Carlo sweeps of shoal runs — sweep files, the grid of runs with stable ids
//! and seeds, shards, resumable `runs.jsonl` records and the statistics of their summaries. It
//! builds on shoal-sim and is handed its algorithms ([`shoal_sim::Algorithms`]); it knows no
//! concrete pilot, draws no picture and prints nothing (the CLI does both).
// Nothing read from a user's files may panic: a failure is an error that says where.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

pub mod plan;
pub mod runner;
pub mod shard;
pub mod spec;
pub mod stats;
pub mod summary;

use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};

pub use plan::{Cell, Plan, PlannedRun};
pub use runner::{KeptRun, Options, Progress, Report, RunError, RunSink, execute};
pub use shard::Shard;
pub use spec::{RawSweep, Sweep};
pub use summary::Summary;

/// Why a sweep could not be read, planned or run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A file could not be read or written.
    #[error("{origin}: {source}")]
    Io {
        /// The file or folder.
        origin: String,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The sweep file is malformed.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What RON said.
        message: String,
    },
    /// A value of the sweep is out of its range.
    #[error("{origin}: {field} = {value}: {reason}")]
    Invalid {
        /// The file.
        origin: String,
        /// The field, as a path into the file.
        field: String,
        /// The value found.
        value: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// A base scenario, or one cell of it, is refused.
    #[error(transparent)]
    Scenario(#[from] shoal_sim::ScenarioError),
    /// An algorithm cannot run on a cell.
    #[error("{run}: {reason}")]
    Algorithm {
        /// `scenario/algorithm/cell`.
        run: String,
        /// Why.
        reason: String,
    },
    /// A records file holds something that is not a run record.
    #[error("{}:{line}: {reason}", path.display())]
    Records {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The folder holds a run of the same id made from a different scenario.
    #[error(
        "{id}: the folder already holds this run made from a different scenario ({recorded}, now {now}): \
         a base file or an override changed since; sweep into a new folder"
    )]
    Changed {
        /// The run id.
        id: String,
        /// The hash recorded.
        recorded: String,
        /// The hash now.
        now: String,
    },
    /// The folder's runs were made by another build of the program.
    #[error(
        "{}: its runs were made by another build ({earlier}; this one is {now}): resuming would mix \
         the results of two versions; sweep into a new folder, or pass --allow-other-build",
        dir.display()
    )]
    OtherBuild {
        /// The folder.
        dir: PathBuf,
        /// The build recorded.
        earlier: String,
        /// This build.
        now: String,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
}

/// The largest sweep file read, bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Reads a (sweep) text file of at most [`MAX_FILE_BYTES`].
pub(crate) fn read_text(path: &Path) -> Result<String, SweepError> {
    let origin = path.display().to_string();
    let io = |source| SweepError::Io {
        origin: origin.clone(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(SweepError::Invalid {
            origin,
            field: "(file)".to_string(),
            value: format!("more than {MAX_FILE_BYTES} bytes"),
            reason: "a sweep file is at most 1 MiB".to_string(),
        });
    }
    String::from_utf8(bytes).map_err(|e| SweepError::Invalid {
        origin,
        field: "(file)".to_string(),
        value: format!("byte {}", e.utf8_error().valid_up_to()),
        reason: "the file is not UTF-8 text".to_string(),
    })
}

/// Writes `contents` to `path` atomically: a sibling temporary file, then a rename.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), SweepError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        std::fs::create_dir_all(dir)?;
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(contents)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        SweepError::Io {
            origin: path.display().to_string(),
            source,
        }
    })
}
