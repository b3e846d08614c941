//! Temporary folders removed also when `cosim` is stopped by a signal.
//!
//! Every FMU is unpacked into a `cosim-fmu-*` folder, removed when the FMU is dropped. A
//! process ended by SIGINT (Ctrl-C), SIGTERM (`kill`, a job scheduler) or SIGHUP runs no drop,
//! so [`install`] blocks these signals in every thread and waits for them in one thread of its
//! own, which removes the folders still registered and exits with status 128 + signal. SIGPIPE
//! (`cosim … | head`): Rust ignores it, a write to the closed pipe fails, and the error path
//! drops everything as usual.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

static FOLDERS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Registers a folder to remove if the process is stopped by a signal.
pub fn register(dir: &Path) {
    if let Ok(mut f) = FOLDERS.lock() {
        f.push(dir.to_path_buf());
    }
}

/// Forgets a folder (it is being removed normally).
pub fn unregister(dir: &Path) {
    if let Ok(mut f) = FOLDERS.lock() {
        f.retain(|d| d != dir);
    }
}

fn remove_all() {
    // A thread that panicked while holding the lock still leaves a usable list.
    let f = FOLDERS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    for d in f.iter() {
        let _ = std::fs::remove_dir_all(d);
    }
}

const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

/// Blocks SIGINT, SIGTERM and SIGHUP in this thread (and every thread it starts later) and
/// starts the thread that handles them. Call first thing in `main`, before any thread exists.
pub fn install() {
    // SAFETY: plain libc calls on a local, initialised signal set.
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for s in SIGNALS {
            libc::sigaddset(&mut set, s);
        }
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        set
    };
    let spawned = std::thread::Builder::new()
        .name("cosim-signals".into())
        .spawn(move || loop {
            let mut sig: libc::c_int = 0;
            // SAFETY: `set` is a valid signal set; sigwait only writes `sig`.
            if unsafe { libc::sigwait(&set, &mut sig) } == 0 {
                remove_all();
                eprintln!("cosim: stopped by signal {sig}; temporary folders removed");
                std::process::exit(128 + sig);
            }
        });
    if spawned.is_err() {
        // No handler thread: let the signals act as before.
        // SAFETY: as above.
        unsafe {
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}
