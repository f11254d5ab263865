//! The documentation's quoted command output, checked: in the README and in every page of
//! the guide (docs/guide/), each fenced block that follows a marker line must be what the
//! marker's command prints on stdout, run in the checkout, with exit code 0:
//!
//! - `<!-- checked: lvwind ARGS -->`: the command is `lvwind ARGS --out TMP`, TMP a fresh
//!   path in a temporary directory, for every command that takes `--out` (for `run`,
//!   `batch`, `synth`, `compare`, `demo` and `stability` an output directory, for `convert`
//!   and `gust` an output file). ARGS must not give `--out` itself: what a page quotes must
//!   not depend on where the files go.
//! - `<!-- checked (no --out): lvwind ARGS -->`: the command is `lvwind ARGS`, for the
//!   commands that write no file and so take no `--out` (`table`, `vehicle`, `profile`,
//!   `atmosphere`: see each one's `--help`).
//! - `<!-- checked (exit N): lvwind ARGS -->`: as `checked:`, for a command that is to end
//!   with exit code N (`compare` on a flight the model cannot trust: its table and warnings
//!   on stdout, exit 1).
//!
//! A line that begins with `<!-- checked` in any other form fails the test, so that a
//! misspelt marker does not go unchecked. ARGS are split at whitespace, with no shell
//! quoting. The comparison is line for line, with three allowances:
//!
//! - trailing whitespace is ignored on both sides (it is invisible in the page, and editors
//!   strip it; some lines of `lvwind demo` end in a space);
//! - lines that begin with `wrote ` (the files written, which name TMP) are left out of
//!   both the printed and the quoted lines: a block may show one, as an illustration, and
//!   it is not compared;
//! - a quoted line `...` stands for any number of printed lines (none included), so a block
//!   may quote only what the page discusses: a block ending in `...` quotes the first lines
//!   of the output, `...` between two lines skips the lines between them.
//!
//! Nothing else is filtered: a quoted block must not hold what changes from run to run or
//! from machine to machine (times, thread counts, absolute paths); the quoted commands
//! print none of these but on their `wrote ` lines. A change of a printed figure fails
//! here until the documentation follows it.

use crate::common;
use std::path::{Path, PathBuf};

/// One checked block of a document.
struct Checked {
    /// The command's arguments, without `lvwind`.
    args: Vec<String>,
    /// Whether `--out TMP` is appended to them.
    out: bool,
    /// The exit code the command must end with.
    exit: i32,
    /// The quoted lines, less the `wrote ` lines and trailing whitespace.
    block: Vec<String>,
}

/// The checked blocks of `text`.
fn checked_blocks(text: &str) -> Vec<Checked> {
    let mut found = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        let marker = l.trim();
        if !marker.starts_with("<!-- checked") {
            continue;
        }
        let exit_code = marker
            .strip_prefix("<!-- checked (exit ")
            .and_then(|r| r.split_once("): lvwind "));
        let (rest, out, exit) = if let Some(r) = marker.strip_prefix("<!-- checked: lvwind ") {
            (r, true, 0)
        } else if let Some(r) = marker.strip_prefix("<!-- checked (no --out): lvwind ") {
            (r, false, 0)
        } else if let Some((code, r)) = exit_code.filter(|(c, _)| c.parse::<i32>().is_ok()) {
            (r, true, code.parse().unwrap())
        } else {
            panic!("not a checked marker: {l:?} (see tests/project/readme.rs)");
        };
        let args: Vec<String> = rest
            .trim_end_matches("-->")
            .split_whitespace()
            .map(String::from)
            .collect();
        assert!(
            !args.iter().any(|a| a == "--out" || a == "-o"),
            "{l:?}: the marker must not give --out (the test appends it)"
        );
        let open = lines.next().unwrap_or_default();
        assert!(open.starts_with("```"), "a fenced block must follow {l:?}");
        let block: Vec<String> = lines
            .by_ref()
            .take_while(|x| !x.starts_with("```"))
            .filter(|x| !x.starts_with("wrote "))
            .map(|x| String::from(x.trim_end()))
            .collect();
        found.push(Checked {
            args,
            out,
            exit,
            block,
        });
    }
    found
}

/// Whether `quoted` shows `printed`: line for line, a `...` line standing for any number of
/// printed lines.
fn shows(quoted: &[String], printed: &[&str]) -> bool {
    // the parts between the "..." lines
    let parts: Vec<&[String]> = quoted.split(|l| l.trim() == "...").collect();
    let (first, rest) = parts.split_first().expect("split yields one part at least");
    let Some((last, middle)) = rest.split_last() else {
        return same(first, printed); // no "...": the whole output
    };
    // the first part begins the output, each middle part comes at its earliest place after
    // the one before it, the last part ends the output (empty when the block ends in "...")
    if !printed.get(..first.len()).is_some_and(|p| same(first, p)) {
        return false;
    }
    let mut at = first.len();
    for part in middle.iter().filter(|p| !p.is_empty()) {
        let Some(i) = printed[at..]
            .windows(part.len())
            .position(|w| same(part, w))
        else {
            return false;
        };
        at += i + part.len();
    }
    printed.len() >= at + last.len() && same(last, &printed[printed.len() - last.len()..])
}

/// Whether the quoted lines `q` are the printed lines `p`.
fn same(q: &[String], p: &[&str]) -> bool {
    q.len() == p.len() && q.iter().zip(p).all(|(a, b)| a == b)
}

/// The README and the guide's pages.
fn documents() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut docs = vec![root.join("README.md")];
    let mut guide: Vec<PathBuf> = std::fs::read_dir(root.join("docs/guide"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    guide.sort();
    docs.extend(guide);
    docs
}

#[test]
fn the_documentations_quoted_outputs_are_what_the_commands_print() {
    let dir = common::TempDir::new("readme");
    let mut checked = 0;
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        for Checked {
            mut args,
            out,
            exit,
            block,
        } in checked_blocks(&text)
        {
            let command = format!("lvwind {}", args.join(" "));
            if out {
                // a fresh path for every block: no block sees another's files
                let path = dir.path().join(format!("out-{checked}"));
                args.extend(["--out".to_string(), path.to_string_lossy().into_owned()]);
            }
            let run = common::lvwind(&args);
            // what a terminal shows: the output, then the warnings (stderr; they are printed
            // after the output they follow)
            let printed = if exit == 0 {
                let stderr = run.stderr.clone();
                common::ok(run, &command) + &stderr
            } else {
                assert_eq!(run.code, Some(exit), "{command}: {}", run.stderr);
                run.stdout + &run.stderr
            };
            let printed: Vec<&str> = printed
                .lines()
                .filter(|l| !l.starts_with("wrote "))
                .map(str::trim_end)
                .collect();
            assert!(
                shows(&block, &printed),
                "{}: the block of `{command}` is stale: the command now prints\n{}",
                doc.display(),
                printed.join("\n")
            );
            checked += 1;
        }
    }
    // the README's worked example and the guide's 19 blocks, when this was written
    assert!(checked >= 20, "only {checked} checked blocks");
}

/// Whether the quoted lines `q` show the printed lines a, b, c, d.
fn shows_abcd(q: &[&str]) -> bool {
    let q: Vec<String> = q.iter().map(|&x| String::from(x)).collect();
    shows(&q, &["a", "b", "c", "d"])
}

#[test]
fn a_quoted_ellipsis_stands_for_any_number_of_lines() {
    assert!(shows_abcd(&["a", "b", "c", "d"]));
    assert!(!shows_abcd(&["a", "b", "c"]));
    assert!(shows_abcd(&["a", "b", "..."]));
    assert!(shows_abcd(&["a", "...", "c", "..."]));
    assert!(shows_abcd(&["a", "...", "d"]));
    assert!(shows_abcd(&["...", "d"]));
    assert!(shows_abcd(&["a", "...", "...", "d"]));
    assert!(shows_abcd(&["a", "...", "b", "c", "d"])); // "..." may stand for no line
    assert!(!shows_abcd(&["a", "...", "c"])); // the last part ends the output
    assert!(!shows_abcd(&["b", "..."])); // the first part begins it
    assert!(!shows_abcd(&["a", "...", "c", "b", "..."])); // the parts in order
    assert!(!shows_abcd(&["a", "...", "b", "c", "d", "e"]));
    assert!(!shows_abcd(&["a", "b", "c", "d", "e", "..."]));
}

/// Every `src/...rs` path named in the README and in the pages of docs/ (the guide and
/// the reference pages), found as a run of path characters after `src/` and ending in
/// `.rs`.
fn source_paths_named(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("src/") {
        let tail = &rest[i..];
        let end = tail
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '/' || c == '.'))
            .unwrap_or(tail.len());
        let path = tail[..end].trim_end_matches('.');
        if path.ends_with(".rs")
            && (i == 0 || !rest[..i].ends_with(|c: char| c.is_ascii_alphanumeric()))
        {
            out.push(path.to_string());
        }
        rest = &tail[4..];
    }
    out
}

#[test]
fn every_source_file_the_documentation_names_exists() {
    // the tree was reshaped twice (issues 10 and 21); a page that points at a file that is
    // gone sends its reader nowhere
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut pages = documents();
    pages.extend(
        std::fs::read_dir(root.join("docs"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "md")),
    );
    let mut missing = Vec::new();
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        for p in source_paths_named(&text) {
            if !root.join(&p).is_file() {
                missing.push(format!(
                    "{}: {p}",
                    page.strip_prefix(root).unwrap().display()
                ));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "named but not in the tree:\n{}",
        missing.join("\n")
    );
    assert_eq!(
        source_paths_named("see src/flight/fly.rs, and src/a.rs. not xsrc/b.rs"),
        ["src/flight/fly.rs", "src/a.rs"]
    );
}

#[test]
fn the_converted_files_first_lines_in_the_guide_are_what_convert_writes() {
    // the one quoted block that is not a command's stdout: `head -7 oun.csv | cut -c1-150`
    // after `lvwind convert` (docs/guide/real-soundings.md)
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(root.join("docs/guide/real-soundings.md")).unwrap();
    let at = page
        .find("`head -7 oun.csv | cut -c1-150`")
        .expect("the page quotes the file");
    let block: Vec<&str> = page[at..]
        .lines()
        .skip_while(|l| !l.starts_with("```"))
        .skip(1)
        .take_while(|l| !l.starts_with("```"))
        .collect();
    let dir = common::TempDir::new("converted");
    let out = dir.path().join("oun.csv");
    common::ok(
        common::lvwind([
            "convert".as_ref(),
            // as the page gives it, from the checkout (where lvwind() runs)
            std::ffi::OsStr::new("profiles/real/oun-20110522-12z-wyoming.txt"),
            "--out".as_ref(),
            out.as_os_str(),
        ]),
        "convert",
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let head: Vec<String> = text
        .lines()
        .take(7)
        .map(|l| l.chars().take(150).collect())
        .collect();
    assert_eq!(block, head, "the quoted first lines of oun.csv are stale");
}
