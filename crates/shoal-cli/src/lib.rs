//! shoal-cli: the `shoal` command line as a library — `run`, `compare`, `validate`, `sweep`,
//! `summarize` over a set of named algorithms — so that a user's own binary offers its
//! algorithms beside the built-ins (`App::with_algorithms(..).run()`). Library errors become
//! one readable message and an exit code here, and only here. It names concrete baselines only
//! in `algorithms.rs`.
// Nothing read from a user's files may panic: a failure is an error that says where.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

/// Prints a line to stdout, like `println!`, but a closed pipe (`shoal sweep ... | head`) is not
/// an error worth a panic: the reader has what it wanted.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

pub mod algorithms;
mod commands;
pub mod output;
mod sweeping;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use shoal_sim::{Algorithms, Override};

pub use algorithms::Builtin;

/// How a command ended, as the exit code says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// 0: done; for `run`, the run reached its goal; for `compare`, every run did.
    Done,
    /// 1: the command failed for a reason other than its input (an output could not be
    /// written, a run panicked).
    Failed,
    /// 2: the command line or an input file is wrong (clap's usage errors are 2 as well).
    Input,
    /// 3: a run ended without reaching its goal (collision, stuck, no admissible heading,
    /// timeout).
    NotReached,
}

impl Exit {
    /// The process exit code.
    pub fn code(self) -> u8 {
        match self {
            Exit::Done => 0,
            Exit::Failed => 1,
            Exit::Input => 2,
            Exit::NotReached => 3,
        }
    }
}

/// A command's failure: what went wrong, and which exit code says so.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Failure {
    exit: Exit,
    message: String,
}

impl Failure {
    /// The user's input (flags, files) is wrong.
    pub(crate) fn input(message: impl Into<String>) -> Self {
        Self {
            exit: Exit::Input,
            message: message.into(),
        }
    }

    /// Something else went wrong.
    pub(crate) fn failed(message: impl Into<String>) -> Self {
        Self {
            exit: Exit::Failed,
            message: message.into(),
        }
    }
}

/// Cooperative obstacle avoidance for groups of AUVs in unknown waters.
#[derive(Debug, Parser)]
#[command(
    name = "shoal",
    version,
    about,
    after_help = "Exit codes: 0 done (run: reached the goal); 1 failed (an output could not be \
                  written, a run panicked); 2 bad command line or input file; 3 a run ended \
                  without reaching its goal (collision, stuck, no admissible heading, timeout)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Flags every command that reads a scenario takes.
#[derive(Debug, Args, Clone, Default)]
pub(crate) struct ScenarioFlags {
    /// Replace a scenario field, by its path as the file names it, with a RON value:
    /// `--set behavior.alpha=0.8`, `--set sonar.sectors=32`,
    /// `--set 'current=Constant(speed: 0.3, direction_deg: 90.0)'`. Repeatable; applied in
    /// order, then validated like the file.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub(crate) set: Vec<String>,
    /// The run's seed (replaces the file's `seed`). It drives every random draw of a run: sonar
    /// noise, dropout and clutter, comms loss, a Gauss-Markov current, RRT's sampler, and a
    /// generated world whose `seed_from_run` is true. A scenario with none of these gives the
    /// same run for every seed.
    #[arg(long)]
    pub(crate) seed: Option<u64>,
}

impl ScenarioFlags {
    /// The overrides, `--seed` last.
    pub(crate) fn overrides(&self) -> Result<Vec<Override>, Failure> {
        let mut out = Vec::with_capacity(self.set.len() + 1);
        for s in &self.set {
            out.push(
                s.parse::<Override>()
                    .map_err(|e| Failure::input(e.to_string()))?,
            );
        }
        if let Some(seed) = self.seed {
            out.push(Override::new("seed", seed.to_string()));
        }
        Ok(out)
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write trajectory.csv, metrics.json, figure.svg and deviation.svg.
    /// Exits 0 when every vehicle reached its goal, 3 when the run ended otherwise.
    Run {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Output folder [default: runs/<scenario name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// The algorithm to run (see `shoal algorithms`).
        #[arg(long, default_value = "proposed")]
        algorithm: String,
        #[command(flatten)]
        flags: ScenarioFlags,
        /// Leave the wall-clock figures out of metrics.json (wall time, real-time factor,
        /// decision times), so the file is the same on every machine.
        #[arg(long)]
        no_timing: bool,
    },
    /// Run several algorithms on the same scenario and seed; write each run's files, then
    /// comparison.json, comparison.md and comparison.svg. Exits 3 when a run did not reach.
    Compare {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Comma-separated algorithm names.
        #[arg(long, value_delimiter = ',', default_value = "proposed,apf")]
        algorithms: Vec<String>,
        /// Output folder [default: runs/<scenario name>/compare/].
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        flags: ScenarioFlags,
        /// Leave the wall-clock figures out of the JSON files.
        #[arg(long)]
        no_timing: bool,
    },
    /// Parse and validate a scenario file (with its overrides, and the parameters of every
    /// algorithm its `baselines` section names), or a sweep file (every cell of its grid),
    /// without running it.
    Validate {
        /// The scenario or sweep file (RON).
        file: PathBuf,
        #[command(flatten)]
        flags: ScenarioFlags,
    },
    /// Run a Monte-Carlo sweep: every cell of a grid of scenario parameters × algorithms ×
    /// repetitions, in parallel, one line per run in <out>/runs.jsonl. Re-running into the same
    /// folder skips the runs already there. Exits 0 when every run was made, whatever their
    /// outcomes.
    Sweep(sweeping::SweepArgs),
    /// Merge sweep folders (or shards of one) and write summary.md, summary.json and plots.
    Summarize(sweeping::SummarizeArgs),
    /// List the algorithms `--algorithm` accepts.
    Algorithms,
}

/// The `shoal` command line over a set of algorithms.
pub struct App {
    algorithms: Box<dyn Algorithms>,
}

impl Default for App {
    fn default() -> Self {
        Self::new()
    }
}

impl App {
    /// The command line with shoal's own algorithms.
    pub fn new() -> Self {
        Self::with_algorithms(Builtin)
    }

    /// The command line with `algorithms` (for example the built-ins and a user's own, behind
    /// one [`Algorithms`]).
    pub fn with_algorithms(algorithms: impl Algorithms + 'static) -> Self {
        Self {
            algorithms: Box::new(algorithms),
        }
    }

    /// Parses the process's arguments, runs the command and returns its exit code.
    pub fn run(&self) -> ExitCode {
        let cli = Cli::parse();
        let result = self.dispatch(cli.command);
        let exit = match result {
            Ok(exit) => exit,
            Err(failure) => {
                eprintln!("error: {}", failure.message);
                failure.exit
            }
        };
        ExitCode::from(exit.code())
    }

    fn dispatch(&self, command: Command) -> Result<Exit, Failure> {
        let algorithms = self.algorithms.as_ref();
        match command {
            Command::Run {
                scenario,
                out,
                algorithm,
                flags,
                no_timing,
            } => commands::run(algorithms, &scenario, out, &algorithm, &flags, !no_timing),
            Command::Compare {
                scenario,
                algorithms: names,
                out,
                flags,
                no_timing,
            } => commands::compare(algorithms, &scenario, &names, out, &flags, !no_timing),
            Command::Validate { file, flags } => commands::validate(algorithms, &file, &flags),
            Command::Sweep(args) => sweeping::sweep(algorithms, &args),
            Command::Summarize(args) => sweeping::summarize(&args),
            Command::Algorithms => {
                for (name, what) in algorithms.list() {
                    say!("{name:<12} {what}");
                }
                Ok(Exit::Done)
            }
        }
    }
}
