//! Commands and options (clap), and the one place that turns an error into exit status 2.

mod accuracy;
mod apply;
mod calibrate;
mod compare;
mod io;
mod profile;
mod simulate;

use clap::{CommandFactory, Parser, Subcommand, ValueEnum};
use std::process::ExitCode;

/// `drillcal --version`: version and commit.
const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("DRILLCAL_COMMIT"), ")");

/// Table orientations and reference-free calibration of directional-drilling sensor
/// modules (3-axis accelerometer + 3-axis magnetometer).
///
/// Angles take 73, -35.5, 61°50', 61d50m (negative values as --dip -35 or --dip=-35).
#[derive(Parser)]
#[command(name = "drillcal", version = VERSION, propagate_version = true, arg_required_else_help = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Optimal and common table orientations for a dip, their dilution and table time.
    Profile(profile::Args),
    /// Three-step calibration (sensor frame, Z-axis, X-axis) of a CSV of raw readings.
    Calibrate(calibrate::Args),
    /// Readings of a simulated module with known errors over a profile.
    Simulate(simulate::Args),
    /// Predicted accuracy of the dual and common profiles, checked by Monte Carlo.
    Accuracy(accuracy::Args),
    /// A calibration applied to later readings: survey angles and QC against the reference field.
    Apply(apply::Args),
    /// Two calibrations of one module: every parameter's change in its own uncertainty.
    Compare(compare::Args),
    /// A shell completion script (bash, zsh, fish, powershell, elvish) on standard output.
    Completions {
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// Output format of the commands that print a result.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
}

/// Runs the command line; the error of any step is one line on stderr and exit 2.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print(); // --help, --version
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.render().to_string();
            let mut lines = text.lines();
            let first = lines.next().unwrap_or("");
            eprintln!("drillcal: {}", first.strip_prefix("error: ").unwrap_or(first));
            for l in lines {
                eprintln!("{l}");
            }
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Profile(a) => profile::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Accuracy(a) => accuracy::run(a),
        Command::Apply(a) => apply::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "drillcal", &mut std::io::stdout());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("drillcal: {msg}");
            ExitCode::from(2)
        }
    }
}
