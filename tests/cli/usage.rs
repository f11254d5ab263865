//! Usage errors as clap reports them (issue 26): the message whole, with the Usage line of
//! the subcommand and the hint to its --help, on stderr, exit code 2; nothing on stdout.

use std::process::Command;

fn lvwind(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lvwind"))
        .args(args)
        .output()
        .expect("cannot start lvwind")
}

#[test]
fn a_usage_error_exits_2_with_clap_s_usage_line() {
    for (args, usage) in [
        (&["run", "--bogus"][..], "Usage: lvwind run [OPTIONS]"),
        (&["profile"][..], "Usage: lvwind profile <FILES>..."),
        (&["batch"][..], "Usage: lvwind batch <INPUTS>..."),
        // a value clap cannot parse: clap names the option (and gives no Usage line)
        (&["run", "--sample-rate", "fast"][..], "for '--sample-rate <SAMPLE_RATE>'"),
        (&["no-such-command"][..], "Usage: lvwind [COMMAND]"),
    ] {
        let out = lvwind(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(stderr.contains(usage), "{args:?}: no '{usage}' in:\n{stderr}");
        assert!(
            stderr.contains("For more information, try '--help'."),
            "{args:?}: no help hint in:\n{stderr}"
        );
    }
}
