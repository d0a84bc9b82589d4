//! SIGINT / SIGTERM / SIGHUP: remove this process's temporaries and locks, never interrupt a
//! commit half-way, exit 130.

use std::path::PathBuf;
use std::sync::{Mutex, Once};

/// Paths this process created and must remove if it is stopped (temporaries, lock files).
static OWNED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Held while a set of outputs is renamed into place, so a signal waits for the whole set.
static COMMIT: Mutex<()> = Mutex::new(());
static INSTALL: Once = Once::new();

/// The exit code after a signal (128 + SIGINT; SIGTERM and SIGHUP exit the same way).
pub const SIGNAL_EXIT: i32 = 130;

/// Installs the handler (idempotent). Without it (the handler could not be installed) a
/// signal kills the process and its temporaries stay; the next bake to the same output
/// removes them (see [`super::output`]).
pub fn install() {
    INSTALL.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            let _commit = COMMIT.lock().unwrap_or_else(|e| e.into_inner());
            let owned = OWNED.lock().unwrap_or_else(|e| e.into_inner());
            for p in owned.iter() {
                let _ = std::fs::remove_file(p);
            }
            eprintln!("error: interrupted; temporary files removed, no output replaced");
            std::process::exit(SIGNAL_EXIT);
        });
    });
}

/// Records a path to remove on a signal.
pub fn own(path: PathBuf) {
    OWNED.lock().unwrap_or_else(|e| e.into_inner()).push(path);
}

/// Forgets a path (renamed into place or removed).
pub fn disown(path: &std::path::Path) {
    OWNED
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .retain(|p| p != path);
}

/// Runs `f` with signals held off: a signal that arrives meanwhile takes effect after it.
pub fn uninterrupted<T>(f: impl FnOnce() -> T) -> T {
    let _commit = COMMIT.lock().unwrap_or_else(|e| e.into_inner());
    f()
}
