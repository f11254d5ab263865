//! The `lvwind` binary: parse the command line, call the library, map errors to exit codes
//! (2 for bad input, 1 for a failure during the run).

use clap::Parser;

fn main() {
    // Rust ignores SIGPIPE, which turns `lvwind ... | head` into a panic on the closed pipe;
    // the default disposition ends the program quietly instead, as other Unix tools do.
    // Files are written (atomically) before anything is printed, so none is left half-done.
    #[cfg(unix)]
    // SAFETY: called first thing, before any other thread exists; only restores a default.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = lvwind::cli::Cli::parse();
    if let Err(e) = lvwind::cli::run(cli) {
        eprintln!("lvwind: error: {e}");
        std::process::exit(e.exit_code());
    }
}
