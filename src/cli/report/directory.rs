//! The report's output directory: which `--out` the report may write, and
//! how a new report replaces the previous one without a moment in which
//! neither is there.
//!
//! The report writes only into a directory that is missing, empty, or holds
//! a previous report and nothing else. A report is recognised by its marker
//! file, [`MARKER`], which lists every file the report wrote; a directory
//! with anything the marker does not list holds files the user owns, and is
//! refused. Nothing is ever deleted that a report did not write: removing
//! an old report removes the files its marker lists and then the
//! directories they leave empty, and leaves the rest where it is.
//!
//! Replacing: the new report is written into a hidden sibling,
//! `.NAME.new-PID`, which is then exchanged with `NAME` in one
//! `renameat2(RENAME_EXCHANGE)` on Linux, so that `NAME` is at every instant
//! the complete old or the complete new report; the old one, now at the
//! sibling's path, is removed afterwards. Where the exchange is not
//! available (another system, or a file system without it), the old report
//! is first moved aside to `.NAME.old-PID`; a run killed between the two
//! renames leaves it there, and the next run puts it back before anything
//! else. Writers take an exclusive lock on the parent directory for the
//! swap, so concurrent runs on one `--out` take turns, and each run begins
//! by clearing the debris of killed runs (siblings that hold a marker).

use crate::cli::{say, CliError};
use std::fs::{self, File};
use std::io;
use std::path::{Component, Path, PathBuf};

/// The marker file a report writes at its top, listing its files.
pub(super) const MARKER: &str = ".dtcheck-report";

/// The first line of a marker.
const MARKER_HEADER: &str = "dtcheck report";

/// A file of the report: its path relative to the report directory, and
/// its bytes.
pub(super) type OutputFile = (PathBuf, Vec<u8>);

/// Where the report goes: the directory as the user named it (for
/// messages) and as it is written (a symbolic link followed).
#[derive(Debug)]
pub(super) struct Destination {
    /// The path as given by `--out`.
    shown: PathBuf,
    /// The directory that is replaced: `shown`, or the target of the
    /// symbolic link `shown` is.
    path: PathBuf,
}

/// What a directory holds, as far as the report is concerned.
enum Contents {
    /// Nothing there yet.
    Missing,
    /// An empty directory.
    Empty,
    /// A previous report and nothing else.
    Report,
}

fn refuse(location: &Path, message: String, hint: &str) -> CliError {
    CliError::Located {
        location: location.display().to_string(),
        message,
        hint: Some(hint.to_string()),
    }
}

fn io_error(action: &'static str, path: &Path) -> impl FnOnce(io::Error) -> CliError {
    let path = path.to_path_buf();
    move |source| CliError::Io {
        action,
        path,
        source,
    }
}

impl Destination {
    /// Check that `--out` may receive the report, before any work is done:
    /// missing, empty or a previous report, and not the templates' directory
    /// nor inside it.
    pub(super) fn check(out: &Path, templates: Option<&Path>) -> Result<Destination, CliError> {
        if out.as_os_str().is_empty() {
            return Err(CliError::usage(
                "--out is empty",
                Some("name the directory to write the report into, e.g. --out reports/out".into()),
            ));
        }
        let path = match fs::symlink_metadata(out) {
            Ok(meta) if meta.file_type().is_symlink() => match fs::canonicalize(out) {
                Ok(target) => target,
                Err(_) => {
                    return Err(refuse(
                        out,
                        "is a symbolic link to something that does not exist".into(),
                        "create the directory it points to, or remove the link",
                    ))
                }
            },
            _ => absolute(out).map_err(io_error("resolve", out))?,
        };
        let destination = Destination {
            shown: out.to_path_buf(),
            path,
        };
        if let Some(templates) = templates {
            destination.check_outside(templates)?;
        }
        destination.contents()?;
        Ok(destination)
    }

    /// `--out` must not be the templates' directory or inside it: the
    /// report would replace the templates it is made from.
    fn check_outside(&self, templates: &Path) -> Result<(), CliError> {
        let (Ok(templates), Ok(out)) = (fs::canonicalize(templates), absolute(&self.path)) else {
            // A templates directory that cannot be resolved is reported
            // when it is read.
            return Ok(());
        };
        if out.starts_with(&templates) {
            let place = if out == templates {
                "is the templates directory"
            } else {
                "is inside the templates directory"
            };
            return Err(refuse(
                &self.shown,
                format!(
                    "{place} ({}); the report would replace the templates",
                    templates.display()
                ),
                "write the report somewhere else, e.g. --out reports/out",
            ));
        }
        Ok(())
    }

    /// What the directory holds, or why the report may not write it.
    fn contents(&self) -> Result<Contents, CliError> {
        let meta = match fs::metadata(&self.path) {
            Ok(meta) => meta,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Contents::Missing),
            Err(source) => {
                return Err(CliError::Io {
                    action: "inspect",
                    path: self.shown.clone(),
                    source,
                })
            }
        };
        if !meta.is_dir() {
            return Err(refuse(
                &self.shown,
                "exists and is not a directory; the report is a directory (index.html, \
                 report.json, figures/), so it would have to replace this file"
                    .into(),
                "choose a new or empty directory for --out",
            ));
        }
        let listed = match read_marker(&self.path) {
            Ok(Some(listed)) => listed,
            Ok(None) => {
                if is_empty(&self.path).map_err(io_error("read", &self.shown))? {
                    return Ok(Contents::Empty);
                }
                if adopt_unmarked_report(&self.path).map_err(io_error("read", &self.shown))? {
                    return Ok(Contents::Report);
                }
                return Err(refuse(
                    &self.shown,
                    format!(
                        "is not empty and holds no dtcheck report (no {MARKER} file): the \
                         report replaces the whole directory, and would delete what is there"
                    ),
                    &format!(
                        "choose a new or empty directory, e.g. --out {}",
                        self.shown.join("dtcheck-report").display()
                    ),
                ));
            }
            Err(source) => {
                return Err(CliError::Io {
                    action: "read",
                    path: self.shown.join(MARKER),
                    source,
                })
            }
        };
        let foreign =
            foreign_entries(&self.path, &listed).map_err(io_error("read", &self.shown))?;
        if !foreign.is_empty() {
            let mut names: Vec<String> = foreign
                .iter()
                .take(5)
                .map(|p| p.display().to_string())
                .collect();
            if foreign.len() > 5 {
                names.push(format!("and {} more", foreign.len() - 5));
            }
            return Err(refuse(
                &self.shown,
                format!(
                    "holds a previous report and files it did not write ({}); the report \
                     replaces the whole directory, and would delete them",
                    names.join(", ")
                ),
                "move those files elsewhere, or choose another --out",
            ));
        }
        Ok(Contents::Report)
    }

    /// Write `files` as the new report: afterwards the directory is the
    /// complete new report, or, if anything fails, still the previous one.
    pub(super) fn replace(&self, files: &[OutputFile]) -> Result<(), CliError> {
        let parent = parent_of(&self.path);
        let name = self
            .path
            .file_name()
            .map_or_else(|| "report".into(), |n| n.to_string_lossy().into_owned());
        fs::create_dir_all(&parent).map_err(io_error("create the directory", &parent))?;
        let _lock = lock(&parent, &self.shown)?;
        // Under the lock no other run is writing here: whatever hidden
        // siblings exist are a killed run's, and the directory may have
        // changed since it was checked.
        recover(&parent, &name, &self.path)?;
        let old = self.contents()?;
        let staging = parent.join(format!(".{name}.new-{}", std::process::id()));
        let written = write_tree(&staging, files);
        if let Err(e) = written {
            let _ = remove_report(&staging);
            return Err(e);
        }
        let swapped = match old {
            Contents::Missing => fs::rename(&staging, &self.path).map(|()| None),
            Contents::Empty | Contents::Report => exchange(&staging, &self.path, &parent, &name),
        };
        match swapped {
            Ok(previous) => {
                pause_for_tests("after the swap");
                // The previous report (or the empty directory) now lives at
                // a hidden path; only the files it wrote are removed.
                if let Some(dir) = previous {
                    if let Err(e) = remove_report(&dir) {
                        say!("dtcheck: note: could not remove {}: {e}", dir.display());
                    }
                }
                Ok(())
            }
            Err(source) => {
                let _ = remove_report(&staging);
                Err(CliError::Io {
                    action: "replace",
                    path: self.shown.clone(),
                    source,
                })
            }
        }
    }
}

/// The directory `path` lives in (`.` for a bare name).
fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// `path` made absolute and resolved as far as it exists: the longest
/// existing ancestor is canonicalised and the rest appended.
fn absolute(path: &Path) -> io::Result<PathBuf> {
    let path = std::path::absolute(path)?;
    let mut existing = path.as_path();
    let mut rest = Vec::new();
    loop {
        if let Ok(resolved) = fs::canonicalize(existing) {
            let mut result = resolved;
            result.extend(rest.iter().rev());
            return Ok(result);
        }
        match (existing.parent(), existing.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                existing = parent;
            }
            _ => return Ok(path),
        }
    }
}

fn is_empty(dir: &Path) -> io::Result<bool> {
    Ok(fs::read_dir(dir)?.next().is_none())
}

/// The files a report's marker lists, or `None` when `dir` has no marker.
fn read_marker(dir: &Path) -> io::Result<Option<Vec<PathBuf>>> {
    let text = match fs::read_to_string(dir.join(MARKER)) {
        Ok(text) => text,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
    };
    let mut lines = text.lines();
    if lines.next() != Some(MARKER_HEADER) {
        return Ok(None);
    }
    let listed = lines
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(PathBuf::from)
        // Only plain relative paths: a marker cannot make the report touch
        // anything outside its directory.
        .filter(|p| p.components().all(|c| matches!(c, Component::Normal(_))))
        .collect();
    Ok(Some(listed))
}

/// Reports written before the marker existed hold `index.html` made by
/// dtcheck, `report.json` and `figures/*.svg|png|pdf`, and nothing else. Such a
/// directory is given the marker it lacks (listing exactly what it holds),
/// so that it is replaced like any other report; returns whether it was one.
fn adopt_unmarked_report(dir: &Path) -> io::Result<bool> {
    let page = match fs::read_to_string(dir.join("index.html")) {
        Ok(page) => page,
        Err(e)
            if matches!(
                e.kind(),
                io::ErrorKind::NotFound | io::ErrorKind::InvalidData
            ) =>
        {
            return Ok(false)
        }
        Err(e) => return Err(e),
    };
    if !page.contains("<meta name=\"generator\" content=\"dtcheck ") {
        return Ok(false);
    }
    let mut files = Vec::new();
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let kind = entry.file_type()?;
        match name.as_str() {
            "index.html" | "report.json" if kind.is_file() => files.push(PathBuf::from(name)),
            "figures" if kind.is_dir() => {
                for figure in fs::read_dir(entry.path())? {
                    let figure = figure?;
                    let path = Path::new("figures").join(figure.file_name());
                    let is_figure = matches!(
                        path.extension().and_then(|e| e.to_str()),
                        Some("svg" | "png" | "pdf")
                    );
                    if !(figure.file_type()?.is_file() && is_figure) {
                        return Ok(false);
                    }
                    files.push(path);
                }
            }
            _ => return Ok(false),
        }
    }
    let listed: Vec<OutputFile> = files.into_iter().map(|p| (p, Vec::new())).collect();
    fs::write(dir.join(MARKER), marker_text(&listed))?;
    Ok(true)
}

fn marker_text(files: &[OutputFile]) -> String {
    let mut text = format!(
        "{MARKER_HEADER}\n# Written by `dtcheck report`. The next report replaces this directory,\n\
         # removing the files listed below; anything else found here makes it refuse.\n"
    );
    for (path, _) in files {
        text.push_str(&path.to_string_lossy());
        text.push('\n');
    }
    text
}

/// Entries of `dir` (relative paths) that are neither the marker, nor a
/// listed file, nor a directory on the way to one.
fn foreign_entries(dir: &Path, listed: &[PathBuf]) -> io::Result<Vec<PathBuf>> {
    let mut foreign = Vec::new();
    let mut pending = vec![PathBuf::new()];
    while let Some(rel) = pending.pop() {
        for entry in fs::read_dir(dir.join(&rel))? {
            let entry = entry?;
            let path = rel.join(entry.file_name());
            let kind = entry.file_type()?;
            if kind.is_dir() && listed.iter().any(|l| l.starts_with(&path) && *l != path) {
                pending.push(path);
            } else if !(kind.is_file() && (listed.contains(&path) || path == Path::new(MARKER))) {
                foreign.push(path);
            }
        }
    }
    foreign.sort();
    Ok(foreign)
}

/// Write the marker, then every file, into the new directory `dir`.
fn write_tree(dir: &Path, files: &[OutputFile]) -> Result<(), CliError> {
    fs::create_dir(dir).map_err(io_error("create the directory", dir))?;
    // The marker first: a run killed from here on leaves a directory its
    // successor recognises as debris.
    let marker = dir.join(MARKER);
    fs::write(&marker, marker_text(files)).map_err(io_error("write", &marker))?;
    for (rel, bytes) in files {
        let path = dir.join(rel);
        if let Some(sub) = path.parent() {
            fs::create_dir_all(sub).map_err(io_error("create the directory", sub))?;
        }
        let mut file = File::create(&path).map_err(io_error("write", &path))?;
        io::Write::write_all(&mut file, bytes).map_err(io_error("write", &path))?;
    }
    Ok(())
}

/// Remove a report directory: the files its marker lists, the marker, then
/// the directories left empty. Anything else stays (and so does the
/// directory holding it).
fn remove_report(dir: &Path) -> io::Result<()> {
    let listed = read_marker(dir)?.unwrap_or_default();
    for rel in &listed {
        match fs::remove_file(dir.join(rel)) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
    }
    match fs::remove_file(dir.join(MARKER)) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
        _ => {}
    }
    // Sub-directories deepest first; `remove_dir` only removes empty ones.
    let mut subdirs: Vec<PathBuf> = listed
        .iter()
        .flat_map(|rel| {
            rel.ancestors()
                .skip(1)
                .map(Path::to_path_buf)
                .collect::<Vec<_>>()
        })
        .filter(|p| !p.as_os_str().is_empty())
        .collect();
    subdirs.sort_by_key(|p| std::cmp::Reverse(p.components().count()));
    subdirs.dedup();
    for sub in subdirs {
        let _ = fs::remove_dir(dir.join(sub));
    }
    match fs::remove_dir(dir) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

/// An exclusive lock on `parent` for as long as the value lives; says so
/// when it has to wait for another run.
fn lock(parent: &Path, shown: &Path) -> Result<File, CliError> {
    let handle = File::open(parent).map_err(io_error("open the directory", parent))?;
    match handle.try_lock() {
        Ok(()) => return Ok(handle),
        Err(fs::TryLockError::WouldBlock) => {
            say!(
                "dtcheck: waiting for another dtcheck run writing next to {}",
                shown.display()
            );
        }
        Err(fs::TryLockError::Error(source)) => {
            return Err(CliError::Io {
                action: "lock the directory",
                path: parent.to_path_buf(),
                source,
            })
        }
    }
    handle
        .lock()
        .map_err(io_error("lock the directory", parent))?;
    Ok(handle)
}

/// Clear what killed runs left next to `target`: a previous report moved
/// aside and never put back is restored (when `target` is missing), and
/// hidden siblings that hold a report marker are removed.
fn recover(parent: &Path, name: &str, target: &Path) -> Result<(), CliError> {
    let new_prefix = format!(".{name}.new-");
    let old_prefix = format!(".{name}.old-");
    let entries = fs::read_dir(parent).map_err(io_error("read", parent))?;
    let mut debris: Vec<(bool, PathBuf)> = entries
        .filter_map(Result::ok)
        .filter_map(|e| {
            let file_name = e.file_name().to_string_lossy().into_owned();
            let old = file_name.starts_with(&old_prefix);
            (old || file_name.starts_with(&new_prefix)).then(|| (old, e.path()))
        })
        .collect();
    debris.sort();
    for (old, path) in debris {
        if old
            && fs::symlink_metadata(target).is_err()
            && read_marker(&path).ok().flatten().is_some()
        {
            fs::rename(&path, target)
                .map_err(io_error("restore the previous report to", target))?;
            say!(
                "dtcheck: restored the previous report {} (an earlier run was interrupted)",
                target.display()
            );
            continue;
        }
        // A sibling without a marker that is not empty is not ours to remove.
        if let Err(e) = remove_report(&path) {
            say!("dtcheck: note: left {} in place: {e}", path.display());
        }
    }
    Ok(())
}

/// Exchange `staging` and `target`; returns where the previous `target`
/// now is.
fn exchange(
    staging: &Path,
    target: &Path,
    parent: &Path,
    name: &str,
) -> io::Result<Option<PathBuf>> {
    pause_for_tests("before the swap");
    // The tests drive the fallback on Linux too.
    let exchange_wanted =
        !(cfg!(debug_assertions) && std::env::var_os("DTCHECK_TEST_NO_EXCHANGE").is_some());
    #[cfg(target_os = "linux")]
    if exchange_wanted {
        match exchange_linux(staging, target) {
            Ok(()) => return Ok(Some(staging.to_path_buf())),
            // Not supported by the kernel or the file system: fall back.
            Err(e)
                if matches!(
                    e.raw_os_error(),
                    Some(libc::EINVAL | libc::ENOSYS | libc::ENOTSUP)
                ) => {}
            Err(e) => return Err(e),
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = exchange_wanted;
    let aside = parent.join(format!(".{name}.old-{}", std::process::id()));
    fs::rename(target, &aside)?;
    pause_for_tests("between the renames");
    if let Err(e) = fs::rename(staging, target) {
        // Put the previous report back before giving up.
        let _ = fs::rename(&aside, target);
        return Err(e);
    }
    Ok(Some(aside))
}

#[cfg(target_os = "linux")]
fn exchange_linux(a: &Path, b: &Path) -> io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| CString::new(p.as_os_str().as_bytes()).map_err(io::Error::other);
    let (a, b) = (c(a)?, c(b)?);
    // SAFETY: both paths are NUL-terminated strings that outlive the call.
    let status = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if status == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

/// In debug builds, `DTCHECK_TEST_PAUSE_MS` makes the swap pause at each of
/// its steps, so that the tests can kill a run in the middle of it (and
/// `DTCHECK_TEST_NO_EXCHANGE` makes it take the fallback path).
fn pause_for_tests(_step: &str) {
    #[cfg(debug_assertions)]
    if let Some(ms) = std::env::var("DTCHECK_TEST_PAUSE_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}
