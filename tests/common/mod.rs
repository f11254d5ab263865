//! What the integration tests share: running the real binary and temporary directories.
#![allow(dead_code)] // each test file uses its own part of this module

pub mod rrd;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What one run of the binary did.
pub struct Run {
    /// Exit code (None: killed by a signal).
    pub code: Option<i32>,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Runs `lvwind` with `args` in `dir`; asserts that it did not panic, whatever else it did.
pub fn lvwind_in<I, S>(dir: &Path, args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let args: Vec<_> = args
        .into_iter()
        .map(|a| a.as_ref().to_os_string())
        .collect();
    // the default output directory where these tests have always found it: `out` in the
    // directory the command runs in (the program's own default is the user's data
    // directory, never the current one: tests/cli/usage.rs checks that)
    let out = Command::new(env!("CARGO_BIN_EXE_lvwind"))
        .current_dir(dir)
        .env("LVWIND_OUT", dir.join("out"))
        .args(&args)
        .output()
        .expect("cannot start lvwind");
    let run = Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "lvwind {args:?} panicked:\n{}",
        run.stderr
    );
    run
}

/// Runs `lvwind` with `args` from the package directory.
pub fn lvwind<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    lvwind_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Asserts that `run` succeeded and returns its stdout.
pub fn ok(run: Run, what: &str) -> String {
    assert_eq!(
        run.code,
        Some(0),
        "{what}: exit code {:?}, stderr:\n{}",
        run.code,
        run.stderr
    );
    run.stdout
}

/// Asserts that `run`'s stderr holds its warnings and exactly one error line
/// (`lvwind: error: ...`), and returns that line.
pub fn error_line(run: &Run, what: &str) -> String {
    let errors: Vec<&str> = run
        .stderr
        .lines()
        .filter(|l| l.starts_with("lvwind: error:"))
        .collect();
    assert_eq!(
        errors.len(),
        1,
        "{what}: one error line in:\n{}",
        run.stderr
    );
    for l in run.stderr.lines() {
        assert!(
            l.starts_with("lvwind: error:")
                || l.trim().is_empty()
                || l.contains("WARNING")
                || l.starts_with("  "),
            "{what}: neither a warning nor the error: {l}"
        );
    }
    errors[0].to_string()
}

/// Asserts that `run` printed exactly one line on stderr and returns that line.
pub fn one_line_error(run: &Run, what: &str) -> String {
    let lines: Vec<&str> = run.stderr.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "{what}: stderr should be one line, got:\n{}",
        run.stderr
    );
    assert!(run.stderr.ends_with('\n'), "{what}: {:?}", run.stderr);
    lines[0].to_string()
}

/// A fresh directory under the system temporary directory, removed on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    /// A new empty directory whose name carries `tag`.
    pub fn new(tag: &str) -> TempDir {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::SeqCst);
        let dir =
            std::env::temp_dir().join(format!("lvwind-test-{}-{n}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("cannot create the temporary directory");
        TempDir(dir)
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.0
    }

    /// Writes `bytes` to `name` in the directory and returns the path.
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).expect("cannot write a temporary file");
        p
    }

    /// The names of the files in the directory, sorted.
    pub fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .expect("cannot list the temporary directory")
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A shipped profile file, `profiles/<name>`.
pub fn shipped(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("profiles")
        .join(name)
}

/// The shipped profile `profiles/<name>`, loaded.
pub fn trail(name: &str) -> lvwind::wind::WindProfile {
    lvwind::wind::load_profile(&shipped(name)).unwrap()
}

/// A fresh empty temporary directory, kept (the caller removes it).
pub fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "lvwind-{tag}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `stdout` read as JSON; a panic naming `what` when it is not.
pub fn parse_json(stdout: &str, what: &str) -> serde_json::Value {
    serde_json::from_str(stdout).unwrap_or_else(|e| panic!("{what}: not JSON ({e}):\n{stdout}"))
}

/// `v` as a number; a panic naming `what` when it is not.
pub fn num(v: &serde_json::Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {v}"))
}

/// The rows (thickness, shear) of the "maximum shear by layer thickness" table of one
/// profile summary printed as text.
pub fn shear_rows(text: &str) -> Vec<(String, String)> {
    let mut lines = text.lines();
    lines
        .by_ref()
        .find(|l| l.trim() == "maximum shear by layer thickness:")
        .expect("no maximum shear table in the text report");
    let header = lines.next().expect("no header of the maximum shear table");
    assert!(header.contains("layer,"), "{header}");
    lines
        .take_while(|l| l.starts_with("    ") && !l.trim().is_empty())
        .map(|l| {
            let mut t = l.split_whitespace();
            (
                t.next().unwrap_or("").to_string(),
                t.next().unwrap_or("").to_string(),
            )
        })
        .collect()
}

/// The arguments of `lvwind profile --compare` over trails A, B and C in the paper's units.
pub fn compare_args(json: bool) -> Vec<std::ffi::OsString> {
    let mut a: Vec<std::ffi::OsString> = vec!["profile".into(), "--compare".into()];
    for t in ["trail-a.csv", "trail-b.csv", "trail-c.csv"] {
        a.push(shipped(t).into_os_string());
    }
    a.push("--units".into());
    a.push("us".into());
    if json {
        a.push("--json".into());
    }
    a
}

/// A CSV file's text (timeseries.csv) as its header's column names and its rows of numbers
/// (an empty or non-numeric field NaN).
pub fn csv_numbers(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header.split(',').map(String::from).collect(), rows)
}

/// The largest |f| over the samples of `t`.
pub fn peak(t: &lvwind::flight::Trajectory, f: impl Fn(&lvwind::flight::Sample) -> f64) -> f64 {
    t.samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
}

/// The shipped booster's file with both gyros moved to 16 m, behind mode 1's slope node,
/// where the flexible loop drives mode 1 unstable (the two lines replaced, checked).
pub fn gyro16_text() -> String {
    let mut n = 0;
    let out: Vec<String> = lvwind::vehicle::DEFAULT_BOOSTER_TOML
        .lines()
        .map(|l| {
            if l.starts_with("attitude_sensor_station_m") || l.starts_with("rate_sensor_station_m")
            {
                n += 1;
                format!("{} = 16.0", l.split('=').next().unwrap().trim())
            } else {
                l.to_string()
            }
        })
        .collect();
    assert_eq!(n, 2);
    out.join("\n")
}

/// A Python that can `import` each of `modules` (comma-separated, as Python writes them):
/// $LVWIND_PYTHON, else `python3` on PATH; None when there is none. Under CI (`CI=true`,
/// where `.ci/run` installs them) a missing one fails the test instead: `test` names it.
pub fn python_with(modules: &str, test: &str) -> Option<String> {
    let py = std::env::var("LVWIND_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&py)
        .args(["-c", &format!("import {modules}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{test}: python3 with {modules} is required under CI (see .ci/run)"
        );
        eprintln!("{test} skipped: no python3 with {modules} (set LVWIND_PYTHON)");
    }
    ok.then_some(py)
}

/// Runs the Python `script` with `python`, `input` (JSON) on its standard input, and reads
/// its standard output as JSON; panics with Python's stderr when it fails.
pub fn python_json(python: &str, script: &str, input: &serde_json::Value) -> serde_json::Value {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = Command::new(python)
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python starts");
    child
        .stdin
        .take()
        .expect("a piped stdin")
        .write_all(input.to_string().as_bytes())
        .expect("python reads its input");
    let out = child.wait_with_output().expect("python runs");
    assert!(
        out.status.success(),
        "{python}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("python writes JSON")
}
