//! Reading input files safely, and messages that show what is invisible.
//!
//! Every input file (wind profiles, vehicle files, synthetic-wind models, batch files read
//! back by a merge) is read through [`read_text`]:
//!
//! * only a regular file is read (a FIFO, a device, a socket or a directory is refused
//!   before any byte is read, so that a named pipe cannot block a run);
//! * at most [`MAX_INPUT_BYTES`] bytes;
//! * a UTF-8 byte-order mark is accepted and dropped (spreadsheets write one); a UTF-16 or
//!   UTF-32 byte-order mark, a NUL byte, a lone carriage return, another control character
//!   or bytes that are not UTF-8 are named with their line and column.
//!
//! [`shorten`] cuts echoed fields to about [`MAX_ECHO_CHARS`] characters and shows control
//! and invisible characters as `U+XXXX`; [`one_line`] makes any message one line.

use std::io::Read;
use std::path::Path;

/// The largest input file read (bytes): 100 MB, four times a profile of 1,000,000 rows.
pub const MAX_INPUT_BYTES: u64 = 100_000_000;

/// Echoed fields longer than this (characters) are cut, with the count of the rest.
pub const MAX_ECHO_CHARS: usize = 80;

/// A problem reading an input file: the message, and the 1-based line when it is on one.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadProblem {
    /// The 1-based line of the problem, if it is on a line.
    pub line: Option<u64>,
    /// What is wrong, in words.
    pub message: String,
}

impl std::fmt::Display for ReadProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "line {l}: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

fn problem(line: Option<u64>, message: impl Into<String>) -> ReadProblem {
    ReadProblem {
        line,
        message: message.into(),
    }
}

/// What kind of file `meta` describes, in words, when it is not a regular file.
fn not_regular(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a named pipe (FIFO)");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// The bytes of the regular file at `path` (at most [`MAX_INPUT_BYTES`]); anything else
/// is refused before a byte is read.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, ReadProblem> {
    // Open without blocking (a FIFO with no writer would block open(2)), then check what
    // was opened: no window between the check and the read.
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NONBLOCK);
    }
    let f = o
        .open(path)
        .map_err(|e| problem(None, format!("cannot read the file: {e}")))?;
    let meta = f
        .metadata()
        .map_err(|e| problem(None, format!("cannot read the file: {e}")))?;
    if let Some(kind) = not_regular(&meta) {
        return Err(problem(
            None,
            format!("is {kind}, not a regular file: only regular files are read"),
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(problem(
            None,
            format!(
                "is {} bytes, more than the limit of {MAX_INPUT_BYTES} bytes",
                meta.len()
            ),
        ));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    f.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| problem(None, format!("cannot read the file: {e}")))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(problem(
            None,
            format!("is more than the limit of {MAX_INPUT_BYTES} bytes"),
        ));
    }
    Ok(bytes)
}

/// The 1-based line and column (in characters, counting bytes after invalid UTF-8) of byte
/// offset `at` of `bytes`.
fn line_col(bytes: &[u8], at: usize) -> (u64, u64) {
    let before = &bytes[..at.min(bytes.len())];
    let line = 1 + before.iter().filter(|b| **b == b'\n').count() as u64;
    let start = before
        .iter()
        .rposition(|b| *b == b'\n')
        .map_or(0, |p| p + 1);
    let col = 1 + String::from_utf8_lossy(&before[start..]).chars().count() as u64;
    (line, col)
}

/// Checks and decodes the bytes of a text file: a UTF-8 byte-order mark is dropped; other
/// byte-order marks, NUL bytes, lone carriage returns, other control characters (all but
/// tab, line feed and the CR of CRLF) and invalid UTF-8 are named with line and column.
pub fn decode_text(bytes: &[u8]) -> Result<String, ReadProblem> {
    let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    for (bom, what) in [
        (&b"\x00\x00\xFE\xFF"[..], "a UTF-32 (big-endian)"),
        (&b"\xFF\xFE\x00\x00"[..], "a UTF-32 (little-endian)"),
        (&b"\xFE\xFF"[..], "a UTF-16 (big-endian)"),
        (&b"\xFF\xFE"[..], "a UTF-16 (little-endian)"),
    ] {
        if body.starts_with(bom) {
            return Err(problem(
                Some(1),
                format!("the file starts with {what} byte-order mark: save it as UTF-8 text"),
            ));
        }
    }
    if let Some(at) = body.iter().position(|b| *b == 0) {
        let (l, c) = line_col(body, at);
        let utf16 = body.len() >= 4 && (body[1] == 0 || body[0] == 0);
        return Err(problem(
            Some(l),
            format!(
                "NUL byte at column {c}{}",
                if utf16 {
                    " (the file looks like UTF-16 text: save it as UTF-8)"
                } else {
                    ""
                }
            ),
        ));
    }
    let text = match std::str::from_utf8(body) {
        Ok(t) => t,
        Err(e) => {
            let at = e.valid_up_to();
            let (l, c) = line_col(body, at);
            return Err(problem(
                Some(l),
                format!(
                    "byte 0x{:02X} at column {c} is not UTF-8 text (save the file as UTF-8)",
                    body[at]
                ),
            ));
        }
    };
    let b = text.as_bytes();
    for (i, ch) in text.char_indices() {
        let bad = match ch {
            '\r' => {
                if b.get(i + 1) == Some(&b'\n') {
                    continue;
                }
                Some("a lone carriage return (CR without LF)".to_string())
            }
            '\t' | '\n' => None,
            '\u{FEFF}' => Some("a byte-order mark (U+FEFF) inside the text".to_string()),
            c if c.is_control() => Some(format!("control character U+{:04X}", c as u32)),
            _ => None,
        };
        if let Some(what) = bad {
            let (l, c) = line_col(b, i);
            return Err(problem(Some(l), format!("{what} at column {c}")));
        }
    }
    Ok(text.to_string())
}

/// Reads the regular file at `path` as checked text ([`read_bytes`], [`decode_text`]).
pub fn read_text(path: &Path) -> Result<String, ReadProblem> {
    decode_text(&read_bytes(path)?)
}

/// The 1-based line of `text` where the TOML error `e` (from parsing `text`) points, when it
/// points anywhere.
pub fn toml_error_line(text: &str, e: &toml::de::Error) -> Option<usize> {
    e.span().map(|s| {
        1 + text.as_bytes()[..s.start.min(text.len())]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
    })
}

/// `s` with every control or invisible character shown as `U+XXXX` and every run of more
/// than [`MAX_ECHO_CHARS`] characters without a space cut, with the number of characters
/// left out.
pub fn shorten(s: &str) -> String {
    let mut out = String::with_capacity(s.len().min(4096));
    let mut run = 0usize;
    let mut skipped = 0usize;
    let flush = |out: &mut String, skipped: &mut usize| {
        if *skipped > 0 {
            out.push_str(&format!("...({} more characters)", *skipped));
            *skipped = 0;
        }
    };
    for ch in s.chars() {
        if ch == ' ' || ch == '\n' {
            flush(&mut out, &mut skipped);
            run = 0;
            out.push(ch);
            continue;
        }
        run += 1;
        if run > MAX_ECHO_CHARS {
            skipped += 1;
            continue;
        }
        let invisible = ch.is_control()
            || matches!(
                ch,
                '\u{FEFF}' | '\u{200B}'..='\u{200F}' | '\u{2028}' | '\u{2029}'
            );
        if invisible {
            out.push_str(&format!("<U+{:04X}>", ch as u32));
        } else {
            out.push(ch);
        }
    }
    flush(&mut out, &mut skipped);
    out
}

/// `s` on one line: its lines trimmed and joined by "; ", empty lines dropped.
pub fn one_line(s: &str) -> String {
    s.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// The SHA-256 of `bytes`, as 64 lower-case hexadecimal digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    let d = sha2::Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_what_is_invisible() {
        assert_eq!(decode_text(b"\xEF\xBB\xBFa,b\n").unwrap(), "a,b\n");
        let e = decode_text(b"\xFF\xFEa\x00").unwrap_err();
        assert!(e.message.contains("UTF-16"), "{e}");
        let e = decode_text(b"ab\x00c").unwrap_err();
        assert_eq!(e.to_string(), "line 1: NUL byte at column 3");
        let e = decode_text(b"a\nb\rc\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2: a lone carriage return (CR without LF) at column 2"
        );
        assert_eq!(decode_text(b"a\r\nb\r\n").unwrap(), "a\r\nb\r\n");
        let e = decode_text(b"x\n\xC3(").unwrap_err();
        assert!(
            e.to_string().starts_with("line 2: byte 0xC3 at column 1"),
            "{e}"
        );
    }

    #[test]
    fn shortens_long_fields_and_shows_controls() {
        let long = "x".repeat(10_000);
        let s = shorten(&format!("unknown column '{long}'"));
        assert!(s.len() < 140, "{s}");
        assert!(s.contains("(9922 more characters)"), "{s}");
        assert_eq!(shorten("a\u{FEFF}b"), "a<U+FEFF>b");
        assert_eq!(one_line("a\n  b\n\n c"), "a; b; c");
    }

    #[test]
    fn sha256_of_a_known_string() {
        // FIPS 180-2 example "abc"
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
