//! The `lvwind` binary: parse the command line, call the library, map errors to exit codes
//! (2 for bad input, 1 for a failure during the run).

use clap::Parser;

fn main() {
    let cli = lvwind::cli::Cli::parse();
    if let Err(e) = lvwind::cli::run(cli) {
        eprintln!("lvwind: error: {e}");
        std::process::exit(e.exit_code());
    }
}
