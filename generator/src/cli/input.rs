//! Reading the files the user names: a clear error for a missing path or a directory, and never
//! more than a bound (so `/dev/zero` or a huge file cannot exhaust memory).

use std::io::{BufRead, Read};
use std::path::Path;

use super::CliError;

/// Reads `path` whole, refusing it (exit 2) when it is missing, a directory, unreadable or
/// longer than `cap` bytes (`what` names the kind of file in that message). A read that fails
/// after the file opened is an I/O error (exit 1).
pub fn read_capped(path: &Path, cap: usize, what: &str) -> Result<Vec<u8>, CliError> {
    let meta = std::fs::metadata(path).map_err(|e| CliError::input(path, e.to_string()))?;
    if meta.is_dir() {
        return Err(CliError::input(path, "is a directory, not a file"));
    }
    if meta.is_file() && meta.len() > cap as u64 {
        return Err(too_long(path, cap, what));
    }
    let f = std::fs::File::open(path).map_err(|e| CliError::input(path, e.to_string()))?;
    let mut bytes = Vec::new();
    f.take(cap as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| CliError::io_at(path, e))?;
    if bytes.len() > cap {
        return Err(too_long(path, cap, what));
    }
    Ok(bytes)
}

fn too_long(path: &Path, cap: usize, what: &str) -> CliError {
    CliError::input(
        path,
        format!("longer than the largest {what} ({cap} bytes); not a {what}"),
    )
}

/// Why a line could not be read.
#[derive(Debug)]
pub enum LineError {
    /// The line is longer than the cap.
    TooLong(usize),
    /// Not UTF-8.
    NotUtf8,
    /// The read failed.
    Io(std::io::Error),
}

impl std::fmt::Display for LineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LineError::TooLong(cap) => write!(f, "line longer than {cap} bytes"),
            LineError::NotUtf8 => f.write_str("line is not UTF-8"),
            LineError::Io(e) => write!(f, "{e}"),
        }
    }
}

/// Reads one line (without its `\n`) of at most `cap` bytes; `Ok(None)` at the end of input.
/// Memory stays within `cap` + one buffer however long the line is.
pub fn read_line_capped(input: &mut dyn BufRead, cap: usize) -> Result<Option<String>, LineError> {
    let mut line = Vec::new();
    let mut any = false;
    loop {
        let buf = match input.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(LineError::Io(e)),
        };
        if buf.is_empty() {
            break;
        }
        any = true;
        let (take, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (i, true),
            None => (buf.len(), false),
        };
        if line.len() + take > cap {
            return Err(LineError::TooLong(cap));
        }
        line.extend_from_slice(&buf[..take]);
        input.consume(take + usize::from(done));
        if done {
            break;
        }
    }
    if !any {
        return Ok(None);
    }
    if line.last() == Some(&b'\r') {
        line.pop();
    }
    String::from_utf8(line)
        .map(Some)
        .map_err(|_| LineError::NotUtf8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_capped_and_split() {
        let mut r = std::io::BufReader::with_capacity(4, &b"ab\ncdef\r\n\nxyz"[..]);
        let mut got = Vec::new();
        while let Some(l) = read_line_capped(&mut r, 8).unwrap() {
            got.push(l);
        }
        assert_eq!(got, ["ab", "cdef", "", "xyz"]);
        let long = [b'x'; 100];
        let mut r = std::io::BufReader::with_capacity(16, &long[..]);
        assert!(matches!(
            read_line_capped(&mut r, 50),
            Err(LineError::TooLong(50))
        ));
    }

    #[test]
    fn reads_are_capped() {
        let e = read_capped(Path::new("/dev/zero"), 1000, "table").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("/dev/zero"), "{e}");
        let e = read_capped(Path::new("/"), 1000, "table").unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
    }
}
