//! The `drillcal` command line (src/cli/): parse the arguments, read the files, call the
//! core, print. Exit status 0 on success, 2 on bad input with a one-line reason on stderr.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
