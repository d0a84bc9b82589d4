//! A command's outputs as one set: checked and reserved before the work starts, written to
//! temporaries, then renamed into place together — or not at all.
//!
//! Rules (README "Reliability"):
//! - every output is checked before any work: its directory exists and is writable, it is not
//!   a directory, `.` or `/`, it is not an input and no two outputs are the same file
//!   (canonical paths, and device + inode for existing files, so hard links count) — exit 2;
//! - `-o LINK` where LINK is a symlink writes through it: the file it points to is replaced,
//!   the link stays;
//! - each output is locked (`.NAME.lock` beside it, holding the PID) from the check to the
//!   rename, so two runs writing any common output never interleave: the second fails at once
//!   with exit 1, and the outputs are always one run's set;
//! - temporaries are `.NAME.tmp-PID` beside each target, created empty at reservation (which is
//!   what proves the directory writable); a signal removes them, and a later run removes any
//!   whose PID is no longer running (so a `kill -9` leaves at most that until the next run);
//! - the renames run with signals held off, tables last; only a `kill -9` or a power cut
//!   inside that loop (microseconds) can leave a mixed set.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::CliError;
use super::lock::{LockError, acquire, remove_stale_temporaries, sibling};
use super::signals;

/// One output the command will write.
#[derive(Debug)]
struct Reserved {
    /// The option that named it (`-o`, `--exr`, ...).
    option: String,
    /// The path as given.
    given: PathBuf,
    /// The file that will be replaced (symlinks followed).
    target: PathBuf,
    /// The temporary beside it.
    tmp: PathBuf,
    /// Its lock file.
    lock: PathBuf,
}

/// A set of reserved outputs; dropping it without [`commit`](OutputSet::commit) removes the
/// temporaries and locks and leaves the targets untouched.
#[derive(Debug, Default)]
pub struct OutputSet {
    items: Vec<Reserved>,
}

/// Follows symlinks (even dangling ones) to the file that a write through `path` replaces.
fn resolve(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(to) => {
                    p = if to.is_absolute() {
                        to
                    } else {
                        p.parent().unwrap_or(Path::new("")).join(to)
                    }
                }
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

/// The canonical form of a path that may not exist yet: its directory canonicalized.
fn canonical_target(option: &str, given: &Path, target: &Path) -> Result<PathBuf, CliError> {
    let name = target
        .file_name()
        .filter(|n| *n != ".." && *n != ".")
        .ok_or_else(|| {
            CliError::output(
                given,
                format!("{option} needs a file name, not a directory"),
            )
        })?;
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let dir = dir.canonicalize().map_err(|e| {
        CliError::output(given, format!("{option}: directory {}: {e}", dir.display()))
    })?;
    if !dir.is_dir() {
        return Err(CliError::output(
            given,
            format!("{option}: {} is not a directory", dir.display()),
        ));
    }
    let full = dir.join(name);
    if full.is_dir() {
        return Err(CliError::output(
            given,
            format!("{option} is a directory; it needs a file name"),
        ));
    }
    Ok(full)
}

#[cfg(unix)]
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &Path, _: &Path) -> bool {
    false
}

impl OutputSet {
    /// Checks and reserves `outputs` (option name, path), none of which may be one of `inputs`
    /// or another output. Creates each temporary (empty) and lock.
    pub fn reserve(outputs: &[(&str, &Path)], inputs: &[&Path]) -> Result<OutputSet, CliError> {
        signals::install();
        let mut planned: Vec<(String, PathBuf, PathBuf)> = Vec::new();
        for &(option, given) in outputs {
            let target = canonical_target(option, given, &resolve(given))?;
            for (other, other_given, t) in &planned {
                if *t == target || same_file(t, &target) {
                    return Err(CliError::output(
                        given,
                        format!(
                            "{option} and {other} ({}) are the same file",
                            other_given.display()
                        ),
                    ));
                }
            }
            for &input in inputs {
                let same =
                    input.canonicalize().is_ok_and(|c| c == target) || same_file(input, &target);
                if same {
                    return Err(CliError::output(
                        given,
                        format!(
                            "{option} is the input {}; it would be overwritten",
                            input.display()
                        ),
                    ));
                }
            }
            planned.push((option.to_string(), given.to_path_buf(), target));
        }
        let mut set = OutputSet::default();
        for (option, given, target) in planned {
            let lock = match acquire(&target) {
                Ok(l) => l,
                Err(LockError::Held(pid)) => {
                    return Err(CliError::Locked { path: given, pid });
                }
                Err(LockError::Io(e)) => {
                    return Err(CliError::output(&given, format!("{option}: {e}")));
                }
            };
            signals::own(lock.clone());
            remove_stale_temporaries(&target);
            let tmp = sibling(&target, &format!("tmp-{}", std::process::id()));
            let created = std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .truncate(true)
                .open(&tmp);
            signals::own(tmp.clone());
            set.items.push(Reserved {
                option: option.clone(),
                given: given.clone(),
                target: target.clone(),
                tmp,
                lock,
            });
            if let Err(e) = created {
                return Err(CliError::output(&given, format!("{option}: {e}")));
            }
        }
        Ok(set)
    }

    /// Writes `contents[i]` to output `i`'s temporary (flushed to disk), then renames them all
    /// into place with signals held off, in reverse order of reservation (the first output —
    /// the table — last).
    pub fn commit(mut self, contents: &[&[u8]]) -> Result<(), CliError> {
        assert_eq!(contents.len(), self.items.len(), "one content per output");
        for (item, bytes) in self.items.iter().zip(contents) {
            let write = || -> std::io::Result<()> {
                let mut f = std::fs::OpenOptions::new()
                    .write(true)
                    .truncate(true)
                    .open(&item.tmp)?;
                f.write_all(bytes)?;
                f.sync_all()
            };
            write().map_err(|e| {
                CliError::Io(format!("{} {}: {e}", item.option, item.given.display()))
            })?;
        }
        let items = std::mem::take(&mut self.items);
        signals::uninterrupted(|| {
            let mut result = Ok(());
            for item in items.iter().rev() {
                if result.is_ok()
                    && let Err(e) = std::fs::rename(&item.tmp, &item.target)
                {
                    result = Err(CliError::Io(format!(
                        "{} {}: {e}",
                        item.option,
                        item.given.display()
                    )));
                }
            }
            for item in &items {
                let _ = std::fs::remove_file(&item.tmp);
                let _ = std::fs::remove_file(&item.lock);
                signals::disown(&item.tmp);
                signals::disown(&item.lock);
            }
            result
        })
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for item in &self.items {
            let _ = std::fs::remove_file(&item.tmp);
            let _ = std::fs::remove_file(&item.lock);
            signals::disown(&item.tmp);
            signals::disown(&item.lock);
        }
    }
}
