//! File-system helpers: atomic writes, so that no half-written output is ever left under
//! its final name. [`write_atomic_with`] is the one atomic write of the program; every
//! file lvwind writes whole goes through it.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary sibling used while `path` is being written.
pub fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

/// Writes the file `path` atomically: `fill` writes the whole content to the temporary
/// sibling it is given ([`temporary_sibling`], in the same directory, registered for
/// removal on SIGINT/SIGTERM with [`crate::io::register_temporary`]); the
/// temporary file is then synced to disk and renamed to `path`. On any failure (of `fill`,
/// the sync or the rename) the temporary file is removed and `path` is untouched. An I/O
/// error of the sync or the rename becomes the caller's error through `io_error`.
pub fn write_atomic_with<T, E>(
    path: &Path,
    fill: impl FnOnce(&Path) -> Result<T, E>,
    io_error: impl Fn(std::io::Error) -> E,
) -> Result<T, E> {
    let tmp = temporary_sibling(path);
    crate::io::register_temporary(&tmp);
    let result = fill(&tmp).and_then(|value| {
        std::fs::File::open(&tmp)
            .and_then(|f| f.sync_all())
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(&io_error)?;
        Ok(value)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    crate::io::unregister_temporary(&tmp);
    result
}

/// Writes `bytes` to `path` atomically ([`write_atomic_with`]): first to a temporary
/// sibling, synced, then renamed. On failure the temporary file is removed and `path` is
/// untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(
        path,
        |tmp| std::fs::File::create(tmp)?.write_all(bytes),
        |e| e,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("lvwind-fsutil-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.txt");
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"hello");
        assert!(!temporary_sibling(&p).exists());
        // a directory that does not exist: error, nothing left behind
        let q = dir.join("missing").join("b.txt");
        assert!(write_atomic(&q, b"x").is_err());
        assert!(!q.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
