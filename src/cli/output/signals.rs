//! Removal of the temporary output file when the run is interrupted by
//! SIGINT, SIGTERM or SIGHUP. The handler unlinks the one registered path
//! and then dies of the same signal, so the exit status still says what
//! stopped the run. SIGKILL cannot be caught: the file it leaves is
//! reclaimed by the next run (see `staged`).
//!
//! A signal the run was started with ignored (`nohup`, a background job of
//! a non-interactive shell) stays ignored.

use std::ffi::{c_char, c_int, CString};
use std::os::unix::ffi::OsStrExt;
use std::path::Path;
use std::ptr;
use std::sync::atomic::{AtomicPtr, Ordering};
use std::sync::Once;

/// The path the handler removes, or null. Whoever swaps a non-null pointer
/// out owns the string: the handler only reads it (freeing memory is not
/// allowed in a signal handler), [`forget`] frees it.
static DOOMED: AtomicPtr<c_char> = AtomicPtr::new(ptr::null_mut());

const SIGNALS: [c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

/// Removes `path` if one of the signals arrives, until [`forget`].
pub(super) fn remove_on_signal(path: &Path) {
    install_handlers();
    // A path holding a NUL byte cannot name a file, so there is nothing to
    // remove for it either.
    if let Ok(path) = CString::new(path.as_os_str().as_bytes()) {
        let previous = DOOMED.swap(path.into_raw(), Ordering::SeqCst);
        free(previous);
    }
}

/// Stops removing the registered path (it was renamed or removed).
pub(super) fn forget() {
    free(DOOMED.swap(ptr::null_mut(), Ordering::SeqCst));
}

fn free(path: *mut c_char) {
    if !path.is_null() {
        // SAFETY: every non-null pointer in DOOMED comes from
        // `CString::into_raw`, and the swap made this call its only owner.
        drop(unsafe { CString::from_raw(path) });
    }
}

extern "C" fn on_signal(signal: c_int) {
    let path = DOOMED.swap(ptr::null_mut(), Ordering::SeqCst);
    // SAFETY: `unlink` and `raise` are async-signal-safe; `path` is a valid
    // C string that nothing frees any more (the swap took it out of reach).
    unsafe {
        if !path.is_null() {
            libc::unlink(path);
        }
        // SA_RESETHAND restored the default action, which ends the process
        // once this handler returns.
        libc::raise(signal);
    }
}

fn install_handlers() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        for signal in SIGNALS {
            // SAFETY: plain sigaction calls with zero-initialised structs (a
            // valid "no flags, empty mask" value) and a handler that only
            // makes async-signal-safe calls.
            unsafe {
                let mut current: libc::sigaction = std::mem::zeroed();
                if libc::sigaction(signal, ptr::null(), &mut current) != 0
                    || current.sa_sigaction == libc::SIG_IGN
                {
                    continue;
                }
                let mut action: libc::sigaction = std::mem::zeroed();
                action.sa_sigaction = on_signal as extern "C" fn(c_int) as libc::sighandler_t;
                action.sa_flags = libc::SA_RESETHAND;
                libc::sigemptyset(&mut action.sa_mask);
                libc::sigaction(signal, &action, ptr::null_mut());
            }
        }
    });
}
