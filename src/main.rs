//! The `lvwind` binary: parse the command line, call the library, map errors to exit codes
//! (2 for bad input, 1 for a failure during the run).

// `!(x > 0.0)` is deliberate: it rejects NaN as well as non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::io::Write;

mod cli;

fn main() {
    // Rust ignores SIGPIPE, which turns `lvwind ... | head` into a panic on the closed pipe;
    // the default disposition ends the program quietly instead, as other Unix tools do.
    // Files are written (atomically) before anything is printed, so none is left half-done.
    #[cfg(unix)]
    // SAFETY: called first thing, before any other thread exists; only restores a default.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // SIGINT and SIGTERM remove the temporary files of an output set being written.
    lvwind::io::install_signal_cleanup();
    std::panic::set_hook(Box::new(panic_hook));
    let cli = match cli::parse() {
        Ok(c) => c,
        // --help, --version and a usage error as clap prints them: a usage error whole, with
        // its Usage line and the subcommand's help hint, on stderr, exit 2
        Err(e) => e.exit(),
    };
    if let Err(e) = cli::run(cli) {
        let text = e.to_string();
        // every input error is one line, with invisible characters shown
        let text = match e.exit_code() {
            2 => lvwind::io::shorten(&lvwind::io::one_line(&text)),
            _ => text,
        };
        let _ = writeln!(std::io::stderr(), "lvwind: error: {text}");
        lvwind::io::cleanup_now();
        std::process::exit(e.exit_code());
    }
}

/// One line instead of the default report: a failed write on stdout (a full disk, a closed
/// terminal) ends the program with exit code 1; any other panic is a bug in lvwind, named
/// on one line (a batch catches it per flight; elsewhere the exit code is 101).
fn panic_hook(info: &std::panic::PanicHookInfo<'_>) {
    let msg = info
        .payload()
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| info.payload().downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    if let Some(rest) = msg.strip_prefix("failed printing to stdout: ") {
        let _ = writeln!(
            std::io::stderr(),
            "lvwind: error: cannot write the output to stdout: {rest}"
        );
        lvwind::io::cleanup_now();
        std::process::exit(1);
    }
    if msg.starts_with("failed printing to stderr") {
        lvwind::io::cleanup_now();
        std::process::exit(1);
    }
    let at = info
        .location()
        .map(|l| format!(" at {}:{}", l.file(), l.line()))
        .unwrap_or_default();
    let _ = writeln!(
        std::io::stderr(),
        "lvwind: internal error (a bug in lvwind, it panicked): {}{at}",
        lvwind::io::one_line(&msg)
    );
}
