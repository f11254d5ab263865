//! Whole output sets: the files one command writes into its `--out` directory appear
//! together or not at all.
//!
//! # The scheme
//!
//! 1. **Lock.** `PARENT/.NAME.lvwind-lock` (beside `--out` = `PARENT/NAME`) is locked with
//!    `flock(2)`; a second run on the same `--out` is refused (exit code 1) while the first
//!    holds it. The lock file is removed when the run ends.
//! 2. **Leftovers.** A killed run (SIGKILL, a power cut) can leave staging directories
//!    `PARENT/.NAME.lvwind-new-PID` and `.NAME.lvwind-old-PID`, and `.FILE.partial-PID`
//!    files inside `--out`. Under the lock they can only be dead runs' leftovers: the next
//!    run on the same `--out` moves back into `--out` any entry of theirs that is not one
//!    of the command's own outputs (so no foreign file is ever lost) and removes the rest.
//! 3. **Stage.** The command writes its whole set into `PARENT/.NAME.lvwind-new-PID`.
//! 4. **Swap.** The staging directory and `--out` are exchanged in one atomic
//!    `renameat2(RENAME_EXCHANGE)` (Linux): a reader of `--out` sees the old complete set or
//!    the new complete one, never a mix. Where the exchange is not supported, the old
//!    directory is renamed away and the new one renamed into place: for that instant
//!    `--out` does not exist, but it is never mixed.
//! 5. **Carry over.** Entries of the old `--out` that are not the command's own outputs
//!    (another command's files, such as `out/batch/` under `lvwind run`'s `out/`) are moved
//!    into the new one; the old set is removed.
//!
//! SIGINT and SIGTERM ([`install_signal_cleanup`]) remove the staging directory, every
//! registered temporary file and the lock, then end the program by the same signal; a
//! swap in progress is finished first. `--out` may not be the current directory or one of
//! its parents.

use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Paths to remove if the program is interrupted (temporary files, staging directories,
/// lock files). Held during a swap, so that an interruption waits for it.
static CLEANUP: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn registry() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    CLEANUP.lock().unwrap_or_else(|p| p.into_inner())
}

/// Registers `path` (a file or a directory) for removal on SIGINT/SIGTERM.
pub fn register_temporary(path: &Path) {
    registry().push(path.to_path_buf());
}

/// Registers `path` for removal on SIGINT/SIGTERM and creates it with `create`, holding the
/// registry meanwhile: an interruption's clean-up (which takes the registry first) then
/// either comes before the registration, or waits for the creation and removes what it
/// made. (Registering, then creating, would leave a path created just after a clean-up
/// that had found nothing to remove.) On failure the path is forgotten again.
pub fn create_registered<T>(
    path: &Path,
    create: impl FnOnce(&Path) -> std::io::Result<T>,
) -> std::io::Result<T> {
    let mut r = registry();
    r.push(path.to_path_buf());
    let made = create(path);
    if made.is_err() {
        forget(&mut r, path);
    }
    made
}

/// Creates `dir` and its parents, as `std::fs::create_dir_all` does, under the registry's
/// lock. An interruption holds that lock from the moment it begins removing the temporary
/// paths to the end of the program, so a writer still running cannot make a staging
/// directory that has just been removed again (it waits, and the program ends): without
/// the lock, SIGTERM at the moment a batch began writing could leave an empty
/// `.OUT.lvwind-new-PID` behind.
pub fn create_dir_all_guarded(dir: &Path) -> std::io::Result<()> {
    let _held = registry();
    std::fs::create_dir_all(dir)
}

/// Removes the last registration of `path` from the registry `r`.
fn forget(r: &mut Vec<PathBuf>, path: &Path) {
    if let Some(i) = r.iter().rposition(|p| p == path) {
        r.remove(i);
    }
}

/// Forgets `path` (written and renamed, or removed).
pub fn unregister_temporary(path: &Path) {
    forget(&mut registry(), path);
}

fn remove_path(p: &Path) {
    for _ in 0..5 {
        let r = match std::fs::symlink_metadata(p) {
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(p),
            Ok(_) => std::fs::remove_file(p),
            Err(_) => return,
        };
        if r.is_ok() {
            return;
        }
    }
}

/// Removes every registered temporary path and returns the registry still locked, so
/// that nothing new can be registered (every path is registered before it is created).
fn cleanup_and_hold() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    let mut r = registry();
    for p in r.drain(..).rev() {
        remove_path(&p);
    }
    r
}

/// Removes every registered temporary path now (on an interruption or a fatal error).
pub fn cleanup_now() {
    drop(cleanup_and_hold());
}

#[cfg(unix)]
static SIGNAL_PIPE: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(-1);

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    let fd = SIGNAL_PIPE.load(std::sync::atomic::Ordering::Relaxed);
    let b = sig as u8;
    // SAFETY: write(2) is async-signal-safe; fd is the pipe's write end.
    unsafe {
        libc::write(fd, &b as *const u8 as *const libc::c_void, 1);
    }
}

/// Installs the SIGINT/SIGTERM handling: the handler only writes the signal's number into
/// a pipe; a thread reads it, removes the registered temporary paths ([`cleanup_now`],
/// after any swap in progress) and ends the program by the same signal (exit status 130 or
/// 143 in a shell). Without it (other platforms), an interruption leaves the leftovers that
/// the next run cleans.
pub fn install_signal_cleanup() {
    #[cfg(unix)]
    // SAFETY: pipe/sigaction with valid arguments; the handler is async-signal-safe.
    unsafe {
        let mut fds = [0 as libc::c_int; 2];
        if libc::pipe(fds.as_mut_ptr()) != 0 {
            return;
        }
        libc::fcntl(fds[0], libc::F_SETFD, libc::FD_CLOEXEC);
        libc::fcntl(fds[1], libc::F_SETFD, libc::FD_CLOEXEC);
        SIGNAL_PIPE.store(fds[1], std::sync::atomic::Ordering::Relaxed);
        let read_fd = fds[0];
        let spawned = std::thread::Builder::new()
            .name("lvwind-signals".into())
            .spawn(move || {
                let mut b = 0u8;
                loop {
                    // SAFETY: reading one byte into a local from our own pipe.
                    let n = libc::read(read_fd, &mut b as *mut u8 as *mut libc::c_void, 1);
                    if n == 1 {
                        break;
                    }
                    if n == 0 {
                        return;
                    }
                }
                // held until the end: no temporary can be registered, so none created
                let _held = cleanup_and_hold();
                let sig = b as libc::c_int;
                // SAFETY: restores the default action and re-raises it to end the process.
                libc::signal(sig, libc::SIG_DFL);
                libc::kill(libc::getpid(), sig);
                std::thread::sleep(std::time::Duration::from_secs(5));
                libc::_exit(128 + sig);
            });
        if spawned.is_err() {
            return;
        }
        for sig in [libc::SIGINT, libc::SIGTERM] {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
            sa.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}

/// A lock on an output directory, held by `flock(2)` on its lock file; released (and the
/// file removed) when dropped.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    #[allow(dead_code)]
    file: std::fs::File,
}

impl OutputLock {
    /// Takes the lock of `out` (the file `.NAME.lvwind-lock` beside it), or says who holds it.
    pub fn acquire(out: &Path) -> Result<OutputLock> {
        let (parent, name) = split(out)?;
        let path = parent.join(format!(".{name}.lvwind-lock"));
        for _ in 0..20 {
            // registered before it can be created (removed on an interruption); forgotten
            // again if another run holds it
            let file = create_registered(&path, |p| {
                std::fs::OpenOptions::new()
                    .read(true)
                    .write(true)
                    .create(true)
                    .truncate(false)
                    .open(p)
            })
            .map_err(|e| Error::Run(format!("{}: cannot create the lock: {e}", path.display())))?;
            #[cfg(unix)]
            {
                use std::os::unix::fs::MetadataExt;
                use std::os::unix::io::AsRawFd;
                // SAFETY: flock on an open descriptor.
                let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
                if r != 0 {
                    unregister_temporary(&path);
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    return Err(Error::Run(format!(
                        "{}: another lvwind (pid {}) is writing this output directory; wait for it to end or choose another --out",
                        out.display(),
                        holder.trim()
                    )));
                }
                // the file may have been removed by the previous holder between our open
                // and our lock: then lock the new one
                let same = match (file.metadata(), std::fs::metadata(&path)) {
                    (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
                    _ => false,
                };
                if !same {
                    unregister_temporary(&path);
                    continue;
                }
            }
            use std::io::Write;
            let mut f = &file;
            let _ = f.set_len(0);
            let _ = write!(f, "{}", std::process::id());
            return Ok(OutputLock { path, file });
        }
        Err(Error::Run(format!(
            "{}: cannot take the lock {}",
            out.display(),
            path.display()
        )))
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // removed while still locked: a waiting opener sees the inode change and retries
        let _ = std::fs::remove_file(&self.path);
        unregister_temporary(&self.path);
    }
}

/// The parent directory and the file name of `out` (an error for `/`, `.` or `..`).
fn split(out: &Path) -> Result<(PathBuf, String)> {
    let name = match out.file_name() {
        Some(n) => n.to_string_lossy().into_owned(),
        None => {
            return Err(Error::Input(format!(
                "--out {}: name an output directory (not '.', '..' or '/')",
                out.display()
            )))
        }
    };
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name))
}

/// An output set being written: the staging directory, the lock, the names the command
/// owns. [`OutputSet::commit`] swaps it into place; dropping it uncommitted removes it.
#[derive(Debug)]
pub struct OutputSet {
    out: PathBuf,
    stage: PathBuf,
    parent: PathBuf,
    name: String,
    owned: Vec<String>,
    committed: bool,
    _lock: OutputLock,
}

/// A temporary file of an atomic write ([`crate::io::temporary_sibling`]); the staging
/// directories and locks of nested output sets (`out/.batch.lvwind-*`) are not, and are
/// carried over like any other entry.
fn is_temporary_name(n: &str) -> bool {
    n.starts_with('.') && n.contains(".partial-")
}

impl OutputSet {
    /// Starts an output set for the directory `out`, whose own files are `owned` (names
    /// inside `out`): takes the lock, cleans dead runs' leftovers, creates the staging
    /// directory.
    pub fn begin(out: &Path, owned: &[&str]) -> Result<OutputSet> {
        // a symbolic link to a directory: the directory it names is swapped, the link kept
        let resolved;
        let out = match std::fs::symlink_metadata(out) {
            Ok(m) if m.file_type().is_symlink() => {
                resolved = std::fs::canonicalize(out).map_err(|e| {
                    Error::Input(format!("--out {}: a broken link: {e}", out.display()))
                })?;
                resolved.as_path()
            }
            _ => out,
        };
        let (parent, name) = split(out)?;
        if let (Ok(cwd), Ok(canon)) = (std::env::current_dir(), std::fs::canonicalize(out)) {
            if cwd.starts_with(&canon) {
                return Err(Error::Input(format!(
                    "--out {}: is the current directory or one of its parents; the output set is swapped into place as a whole, name a directory of its own",
                    out.display()
                )));
            }
        }
        if let Ok(m) = std::fs::metadata(out) {
            if !m.is_dir() {
                return Err(Error::Input(format!(
                    "--out {}: exists and is not a directory",
                    out.display()
                )));
            }
        }
        std::fs::create_dir_all(&parent)
            .map_err(|e| Error::Run(format!("{}: cannot create: {e}", parent.display())))?;
        let lock = OutputLock::acquire(out)?;
        let owned: Vec<String> = owned.iter().map(|s| s.to_string()).collect();
        recover_leftovers(out, &parent, &name, &owned);
        let stage = parent.join(format!(".{name}.lvwind-new-{}", std::process::id()));
        remove_path(&stage);
        create_registered(&stage, |p| std::fs::create_dir(p))
            .map_err(|e| Error::Run(format!("{}: cannot create: {e}", stage.display())))?;
        Ok(OutputSet {
            out: out.to_path_buf(),
            stage,
            parent,
            name,
            owned,
            committed: false,
            _lock: lock,
        })
    }

    /// The staging directory: write the set here.
    pub fn dir(&self) -> &Path {
        &self.stage
    }

    /// The final output directory.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// `message` with the staging directory's path shown as the final directory's: an error
    /// met while writing the set names the file the user asked for.
    pub fn shown(&self, message: &str) -> String {
        message.replace(
            &self.stage.display().to_string(),
            &self.out.display().to_string(),
        )
    }

    /// Whether `path` is inside the output directory (by its parent, canonically), and
    /// its name there.
    pub fn name_inside(&self, path: &Path) -> Option<String> {
        let name = path.file_name()?.to_string_lossy().into_owned();
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        // the directories need not exist yet (a first run into a new --out)
        let a = canonical_as_far_as_it_exists(&parent)?;
        let b = canonical_as_far_as_it_exists(&self.out)?;
        (a == b).then_some(name)
    }

    /// Swaps the staged set into place (see the module docs) and removes the old one.
    pub fn commit(mut self) -> Result<()> {
        let mut reg = registry();
        let err = |what: &str, e: std::io::Error| {
            Error::Run(format!("{}: cannot {what}: {e}", self.out.display()))
        };
        // make the staged files durable before they become visible
        if let Ok(d) = std::fs::File::open(&self.stage) {
            let _ = d.sync_all();
        }
        let old = self
            .parent
            .join(format!(".{}.lvwind-old-{}", self.name, std::process::id()));
        let exists = std::fs::symlink_metadata(&self.out).is_ok();
        let old_at = if !exists {
            std::fs::rename(&self.stage, &self.out)
                .map_err(|e| err("move the new outputs into place", e))?;
            None
        } else if exchange(&self.stage, &self.out).is_ok() {
            // the stage path now holds the old set
            Some(self.stage.clone())
        } else {
            remove_path(&old);
            std::fs::rename(&self.out, &old).map_err(|e| err("move the old outputs away", e))?;
            reg.push(old.clone());
            if let Err(e) = std::fs::rename(&self.stage, &self.out) {
                let _ = std::fs::rename(&old, &self.out);
                return Err(err("move the new outputs into place", e));
            }
            Some(old.clone())
        };
        self.committed = true;
        if let Some(o) = old_at {
            carry_over(&o, &self.out, &self.owned);
            remove_path(&o);
        }
        reg.retain(|p| *p != self.stage && *p != old);
        if let Ok(d) = std::fs::File::open(&self.parent) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.committed {
            remove_path(&self.stage);
            unregister_temporary(&self.stage);
        }
    }
}

/// `path` made absolute and canonical: its longest existing ancestor canonicalized, the
/// components below it appended as they are (None when no ancestor can be read).
fn canonical_as_far_as_it_exists(path: &Path) -> Option<PathBuf> {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().ok()?.join(path)
    };
    let mut rest = Vec::new();
    let mut at = absolute.as_path();
    loop {
        if let Ok(c) = std::fs::canonicalize(at) {
            return Some(rest.iter().rev().fold(c, |p, n| p.join(n)));
        }
        rest.push(at.file_name()?.to_os_string());
        at = at.parent()?;
    }
}

/// Moves the entries of `from` that are not owned outputs, not temporary and not already in
/// `to` into `to`.
fn carry_over(from: &Path, to: &Path, owned: &[String]) {
    let Ok(entries) = std::fs::read_dir(from) else {
        return;
    };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if owned.contains(&n) || is_temporary_name(&n) {
            continue;
        }
        let dest = to.join(e.file_name());
        if std::fs::symlink_metadata(&dest).is_err() {
            let _ = std::fs::rename(e.path(), dest);
        }
    }
}

/// Under the lock: the staging directories of dead runs on this `--out` give back their
/// foreign entries and are removed; temporary files of dead runs inside `--out` are removed.
fn recover_leftovers(out: &Path, parent: &Path, name: &str, owned: &[String]) {
    let prefixes = [
        format!(".{name}.lvwind-new-"),
        format!(".{name}.lvwind-old-"),
    ];
    if let Ok(entries) = std::fs::read_dir(parent) {
        for e in entries.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if prefixes.iter().any(|p| n.starts_with(p.as_str())) {
                if out.is_dir() {
                    carry_over(&e.path(), out, owned);
                }
                remove_path(&e.path());
            }
        }
    }
    if let Ok(entries) = std::fs::read_dir(out) {
        for e in entries.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if let Some((_, pid)) = n.rsplit_once(".partial-") {
                if n.starts_with('.') && !pid_alive(pid) {
                    remove_path(&e.path());
                }
            }
        }
    }
}

fn pid_alive(pid: &str) -> bool {
    let Ok(pid) = pid.parse::<i32>() else {
        return false;
    };
    if pid as u32 == std::process::id() {
        return true;
    }
    #[cfg(unix)]
    {
        // SAFETY: signal 0 only checks that the process exists.
        let r = unsafe { libc::kill(pid, 0) };
        r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        true
    }
}

/// Exchanges the directories `a` and `b` atomically (Linux `renameat2(RENAME_EXCHANGE)`).
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use std::ffi::CString;
        use std::os::unix::ffi::OsStrExt;
        let ca = CString::new(a.as_os_str().as_bytes())?;
        let cb = CString::new(b.as_os_str().as_bytes())?;
        // SAFETY: two valid NUL-terminated paths; RENAME_EXCHANGE = 2.
        let r = unsafe {
            libc::syscall(
                libc::SYS_renameat2,
                libc::AT_FDCWD,
                ca.as_ptr(),
                libc::AT_FDCWD,
                cb.as_ptr(),
                2 as libc::c_uint,
            )
        };
        if r == 0 {
            Ok(())
        } else {
            Err(std::io::Error::last_os_error())
        }
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = (a, b);
        Err(std::io::Error::new(
            std::io::ErrorKind::Unsupported,
            "no atomic exchange",
        ))
    }
}

/// The names `lvwind run` owns in its `--out`.
pub const RUN_OUTPUTS: [&str; 3] = ["timeseries.csv", "summary.json", "flight.rrd"];

/// The names `lvwind batch` (and `batch merge`) owns in its `--out`.
pub const BATCH_OUTPUTS: [&str; 6] = [
    "batch.csv",
    "batch.json",
    "shard.json",
    "stats.txt",
    "stats.json",
    "stats.rrd",
];
