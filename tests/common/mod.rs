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
    let out = Command::new(env!("CARGO_BIN_EXE_lvwind"))
        .current_dir(dir)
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
