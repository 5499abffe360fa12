//! The temporary file a regular output file is written to before it
//! replaces its target in one `rename`.
//!
//! It sits beside the target (a rename cannot cross file systems) and is
//! named `.NAME.dtcheck-tmp-PID`, so that it is recognisable and says which
//! process owns it. It is removed when the run fails, and by a signal
//! handler when the run is interrupted; after a SIGKILL, which no handler
//! sees, the next run writing to the same target removes the temporary
//! files whose process is gone.

use super::signals;
use std::ffi::{OsStr, OsString};
use std::fs::{self, File};
use std::io;
use std::os::unix::fs::{MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};

const MARK: &str = ".dtcheck-tmp-";

/// A temporary file that disappears unless [`Staged::replace`] renames it
/// over its target.
pub(super) struct Staged {
    path: PathBuf,
    renamed: bool,
}

/// `.NAME.dtcheck-tmp-`, which the PID follows.
fn prefix(target_name: &OsStr) -> OsString {
    let mut prefix = OsString::from(".");
    prefix.push(target_name);
    prefix.push(MARK);
    prefix
}

fn name_for(target_name: &OsStr, pid: u32) -> OsString {
    let mut name = prefix(target_name);
    name.push(pid.to_string());
    name
}

impl Staged {
    /// Creates the temporary file for `target` (a path whose last component
    /// is a file name, not a symlink) with the mode and owner of `existing`,
    /// the file it will replace; a new file gets the mode any new file gets
    /// (0666 less the umask).
    pub(super) fn create(
        target: &Path,
        existing: Option<&fs::Metadata>,
    ) -> io::Result<(Staged, File)> {
        let name = target
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
        let path = target.with_file_name(name_for(name, std::process::id()));
        // Registered first, so that no instant has the file on disk and no
        // one to remove it.
        signals::remove_on_signal(&path);
        let staged = Staged {
            path,
            renamed: false,
        };
        // A file of this name belongs to a dead process that had our PID.
        match fs::remove_file(&staged.path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
        let mode = if existing.is_some() { 0o600 } else { 0o666 };
        let file = File::options()
            .write(true)
            .create_new(true)
            .mode(mode)
            .open(&staged.path)?;
        if let Some(existing) = existing {
            // Only root may give a file away; anyone else keeps the file as
            // their own, which is what a rewrite by them would do too.
            if file.metadata()?.uid() != existing.uid() || file.metadata()?.gid() != existing.gid()
            {
                let _ =
                    std::os::unix::fs::fchown(&file, Some(existing.uid()), Some(existing.gid()));
            }
            // After the chown, which may clear set-id bits.
            file.set_permissions(fs::Permissions::from_mode(existing.mode() & 0o7777))?;
        }
        Ok((staged, file))
    }

    /// Renames the temporary file over `target`, then makes the rename
    /// durable by syncing the directory (where the file system allows).
    pub(super) fn replace(mut self, target: &Path) -> io::Result<()> {
        fs::rename(&self.path, target)?;
        self.renamed = true;
        signals::forget();
        if let Ok(dir) = File::open(target.parent().unwrap_or(Path::new("."))) {
            let _ = dir.sync_all();
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.renamed {
            let _ = fs::remove_file(&self.path);
            signals::forget();
        }
    }
}

/// Removes the temporary files for `target` left by runs that were killed:
/// those whose process no longer exists. A file of a live process is
/// another run's work in progress and is left alone. Failures are ignored:
/// this is housekeeping, and the run does not need it.
pub(super) fn reclaim_stale(target: &Path) {
    let Some(name) = target.file_name() else {
        return;
    };
    let prefix = prefix(name);
    let dir = match target.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(pid) = file_name
            .as_encoded_bytes()
            .strip_prefix(prefix.as_encoded_bytes())
            .and_then(|digits| std::str::from_utf8(digits).ok())
            .and_then(|digits| digits.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !process_exists(pid) {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Whether a process with this PID exists (signal 0 checks without
/// sending anything; EPERM means it exists but belongs to someone else).
fn process_exists(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if pid <= 0 {
        return true;
    }
    // SAFETY: kill with signal 0 sends nothing.
    if unsafe { libc::kill(pid, 0) } == 0 {
        return true;
    }
    io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}
