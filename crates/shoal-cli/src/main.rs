//! The `shoal` binary: the command line of shoal-cli with shoal's own algorithms.

fn main() -> std::process::ExitCode {
    shoal_cli::App::new().run()
}
