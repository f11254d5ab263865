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
/// error of the sync or the rename becomes the caller's error through `io_error`. A
/// symbolic link at `path` is followed (as a shell's `>` follows it): the file it names is
/// replaced and the link is kept.
pub fn write_atomic_with<T, E>(
    path: &Path,
    fill: impl FnOnce(&Path) -> Result<T, E>,
    io_error: impl Fn(std::io::Error) -> E,
) -> Result<T, E> {
    let target = followed(path);
    let path = target.as_path();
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

/// The file a chain of symbolic links at `path` ends in (`path` itself when it is no link;
/// a relative link is read from the link's directory; at most 40 links, as the kernel).
fn followed(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let is_link = std::fs::symlink_metadata(&p).is_ok_and(|m| m.file_type().is_symlink());
        let Some(to) = is_link.then(|| std::fs::read_link(&p).ok()).flatten() else {
            break;
        };
        p = match p.parent() {
            Some(dir) if to.is_relative() => dir.join(to),
            _ => to,
        };
    }
    p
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

    #[cfg(unix)]
    #[test]
    fn a_link_is_kept_and_the_file_it_names_replaced() {
        let dir = std::env::temp_dir().join(format!("lvwind-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("real")).unwrap();
        std::fs::write(dir.join("real/p.csv"), "old").unwrap();
        std::os::unix::fs::symlink("real/p.csv", dir.join("link.csv")).unwrap();
        std::os::unix::fs::symlink("link.csv", dir.join("link2.csv")).unwrap();
        write_atomic(&dir.join("link2.csv"), b"new").unwrap();
        for l in ["link.csv", "link2.csv"] {
            let m = std::fs::symlink_metadata(dir.join(l)).unwrap();
            assert!(m.file_type().is_symlink(), "{l} is still a link");
        }
        assert_eq!(std::fs::read(dir.join("real/p.csv")).unwrap(), b"new");
        // a broken link: the file it names is created
        std::os::unix::fs::symlink("real/q.csv", dir.join("broken.csv")).unwrap();
        write_atomic(&dir.join("broken.csv"), b"q").unwrap();
        assert_eq!(std::fs::read(dir.join("real/q.csv")).unwrap(), b"q");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
