//! shoal-cli: the `shoal` command line as a library — `run`, `compare`, `validate`, `sweep`,
//! `summarize` over a set of named algorithms — so that a user's own binary offers its
//! algorithms beside the built-ins (`App::new().algorithm("mine", "what it is", factory).run()`,
//! or `App::with_algorithms(..)` for a whole set of one's own). Library errors become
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

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use shoal_sim::shoal_behavior::Pilot;
use shoal_sim::{Algorithms, Built, Override, Scenario};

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
    /// noise, dropout and clutter, comms loss and jitter, navigation error, a Gauss-Markov
    /// current, RRT's sampler, and a generated world whose `seed_from_run` is true. A scenario with none of these gives the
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
    /// Run a scenario and write trajectory.csv, metrics.json, world.json, figure.svg,
    /// deviation.svg and replay.html.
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

/// A user's algorithm for [`App::algorithm`]: the pilots for a scenario, one per vehicle, leader
/// first, or why it cannot run there (said to the user as an input error).
pub type PilotFactory = dyn Fn(&Scenario) -> Result<Vec<Box<dyn Pilot>>, String> + Sync;

/// An algorithm registered with [`App::algorithm`].
struct UserAlgorithm {
    name: String,
    what: String,
    factory: Box<PilotFactory>,
}

/// The App's set of algorithms and the user's, as one set.
struct WithUsers<'a> {
    base: &'a dyn Algorithms,
    users: &'a [UserAlgorithm],
}

impl WithUsers<'_> {
    fn user(&self, name: &str) -> Option<&UserAlgorithm> {
        self.users.iter().find(|u| u.name == name)
    }

    /// Every name once, and each a word `--algorithms a,b` can list.
    fn check_names(&self) -> Result<(), String> {
        let mut seen = std::collections::BTreeSet::new();
        for (name, _) in self.list() {
            let word = !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
            if !word {
                return Err(format!(
                    "the algorithm name `{name}` is not a word of letters, digits, `-` and `_`"
                ));
            }
            if !seen.insert(name.clone()) {
                return Err(format!("the algorithm `{name}` is registered twice"));
            }
        }
        Ok(())
    }
}

impl Algorithms for WithUsers<'_> {
    fn list(&self) -> Vec<(String, String)> {
        let mut all = self.base.list();
        all.extend(self.users.iter().map(|u| (u.name.clone(), u.what.clone())));
        all
    }

    fn build(&self, name: &str, scenario: &Scenario) -> Result<Built, String> {
        match self.user(name) {
            Some(user) => Ok(Built {
                pilots: (user.factory)(scenario).map_err(|e| format!("{name}: {e}"))?,
                parameters: serde_json::Value::Null,
            }),
            None => self.base.build(name, scenario),
        }
    }

    fn check(&self, name: &str, scenario: &Scenario) -> Result<(), String> {
        match self.user(name) {
            Some(_) => self.build(name, scenario).map(|_| ()),
            None => self.base.check(name, scenario),
        }
    }
}

/// The `shoal` command line over a set of algorithms.
pub struct App {
    algorithms: Box<dyn Algorithms>,
    users: Vec<UserAlgorithm>,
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
            users: Vec::new(),
        }
    }

    /// Adds an algorithm beside the others: `--algorithm NAME` (and `compare`, `validate`,
    /// `sweep`, `algorithms`) then runs the pilots `factory` builds for the scenario. `what` is
    /// its line in `shoal algorithms`. A name must be a word (letters, digits, `-`, `_`) and
    /// taken once: every command refuses to start otherwise. For example, the proposed method
    /// with one's own planner:
    ///
    /// ```no_run
    /// # use shoal_cli::App;
    /// # use shoal_sim::shoal_behavior::planner::SectorPlanner;
    /// App::new()
    ///     .algorithm("mine", "the proposed method with my planner", |scenario| {
    ///         let planner = SectorPlanner::new(scenario.behavior.planner).map_err(|e| e.to_string())?;
    ///         shoal_sim::proposed_pilots_with(scenario, || planner.clone()).map_err(|e| e.to_string())
    ///     })
    ///     .run();
    /// ```
    pub fn algorithm(
        mut self,
        name: &str,
        what: &str,
        factory: impl Fn(&Scenario) -> Result<Vec<Box<dyn Pilot>>, String> + Sync + 'static,
    ) -> Self {
        self.users.push(UserAlgorithm {
            name: name.to_string(),
            what: what.to_string(),
            factory: Box::new(factory),
        });
        self
    }

    /// Parses the process's arguments, runs the command and returns its exit code.
    pub fn run(&self) -> ExitCode {
        self.run_from(std::env::args_os())
    }

    /// Runs the command line `args` (the program's name first, as in `std::env::args_os`) and
    /// returns its exit code.
    pub fn run_from<I, T>(&self, args: I) -> ExitCode
    where
        I: IntoIterator<Item = T>,
        T: Into<OsString> + Clone,
    {
        let cli = match Cli::try_parse_from(args) {
            Ok(cli) => cli,
            Err(e) => {
                // Usage errors and --help / --version, as clap prints them.
                let _ = e.print();
                return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
            }
        };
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
        let with_users = WithUsers {
            base: self.algorithms.as_ref(),
            users: &self.users,
        };
        with_users.check_names().map_err(Failure::input)?;
        let algorithms: &dyn Algorithms = &with_users;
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
