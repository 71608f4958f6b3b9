//! The `drillcal` command line (src/cli/): parse the arguments, read the files, call the
//! core, print. Exit status 0 on success, 2 on bad input with a one-line reason on stderr.

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

/// The command line is native only; the wasm build of the crate is the library.
#[cfg(target_arch = "wasm32")]
fn main() {}
