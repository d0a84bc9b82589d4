//! Lock files beside an output (`.NAME.lock`, holding the owner's PID) and the liveness test
//! that lets a later run remove what a dead one left.

use std::path::{Path, PathBuf};

/// Whether process `pid` is running, as far as this system can tell: on Linux from `/proc`;
/// elsewhere unknown, taken as running (so nothing is removed that might be in use).
pub fn pid_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if !Path::new("/proc/self").exists() {
        return true;
    }
    Path::new("/proc").join(pid.to_string()).exists()
}

/// The lock file of `target`: `.NAME.lock` in the same directory.
pub fn lock_path(target: &Path) -> PathBuf {
    sibling(target, "lock")
}

/// A hidden sibling `.NAME.<tag>` of `target`.
pub fn sibling(target: &Path, tag: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.{tag}"))
}

/// What taking a lock found.
#[derive(Debug)]
pub enum LockError {
    /// A running process holds it.
    Held(u32),
    /// The lock file could not be created (the directory is not writable, ...).
    Io(std::io::Error),
}

/// Takes the lock on `target` for this process, removing a lock whose owner is dead. The lock
/// appears with its PID already in it (written to `.NAME.lock.PID`, then hard-linked), so a
/// reader never sees an empty lock. Two processes that find the same dead lock at the same
/// instant can both remove it; the re-read at the end narrows that window to the rename.
pub fn acquire(target: &Path) -> Result<PathBuf, LockError> {
    let path = lock_path(target);
    let mine = sibling(target, &format!("lock.{}", std::process::id()));
    std::fs::write(&mine, std::process::id().to_string()).map_err(LockError::Io)?;
    let result = (|| {
        for _ in 0..3 {
            match std::fs::hard_link(&mine, &path) {
                Ok(()) => {
                    return match owner(&path) {
                        Some(pid) if pid == std::process::id() => Ok(path.clone()),
                        Some(pid) => Err(LockError::Held(pid)),
                        None => Err(LockError::Io(std::io::Error::other("lock vanished"))),
                    };
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => match owner(&path) {
                    Some(pid) if pid_alive(pid) => return Err(LockError::Held(pid)),
                    _ => {
                        let _ = std::fs::remove_file(&path);
                    }
                },
                Err(e) => return Err(LockError::Io(e)),
            }
        }
        Err(LockError::Io(std::io::Error::other(
            "lock file keeps reappearing",
        )))
    })();
    let _ = std::fs::remove_file(&mine);
    result
}

fn owner(lock: &Path) -> Option<u32> {
    std::fs::read_to_string(lock).ok()?.trim().parse().ok()
}

/// Removes the temporaries `.NAME.tmp-PID` (and `.NAME.lock.PID`, a lock being made) beside
/// `target` whose PID is not running.
pub fn remove_stale_temporaries(target: &Path) {
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    let dir = target.parent().filter(|p| !p.as_os_str().is_empty());
    let Ok(entries) = std::fs::read_dir(dir.unwrap_or(Path::new("."))) else {
        return;
    };
    let prefixes = [format!(".{name}.tmp-"), format!(".{name}.lock.")];
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let pid = prefixes
            .iter()
            .find_map(|p| file.strip_prefix(p.as_str()))
            .and_then(|p| p.parse::<u32>().ok());
        if pid.is_some_and(|pid| !pid_alive(pid)) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}
