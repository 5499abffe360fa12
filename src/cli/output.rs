//! Where a command's output file goes, chosen so that nothing the user
//! owns is lost:
//!
//! - standard output (no `--output`, or `/dev/stdout`, `/dev/fd/N`): the
//!   descriptor the command was given, written as the result comes;
//! - a FIFO or a character device: opened and written through, as a shell
//!   redirection would (opening a FIFO waits for its reader);
//! - a regular file, or a name that does not exist yet: a temporary file
//!   beside it, renamed over it once the whole result is written and
//!   synced, so the file is either the old one or the complete new one; it
//!   keeps the replaced file's mode (and owner, where allowed). A symlink is
//!   followed: its target is replaced and the link kept;
//! - anything else (a directory, a block device, a socket) is refused, and
//!   so is an output that is one of the command's inputs, whatever hard or
//!   symbolic links lead to it.
//!
//! Errors name the file the user asked for, never the temporary file.

mod signals;
mod staged;

use crate::cli::CliError;
use staged::Staged;
use std::fs::{self, File};
use std::io::{self, Write};
use std::os::fd::{AsFd, FromRawFd, OwnedFd, RawFd};
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};

/// Where the output will go, decided (and refused, if it must be) before
/// the command reads its input, so that a refusal costs nothing.
pub(crate) struct Plan {
    name: PathBuf,
    destination: Destination,
}

enum Destination {
    Stdout,
    /// One of this process's own descriptors (`/dev/stdout`, `/dev/fd/N`),
    /// written through a duplicate so that its offset and append mode are
    /// the ones the shell set up.
    Descriptor(RawFd),
    /// A FIFO or character device, opened by name.
    Device,
    /// A regular file (or a new one) at `target`, the end of any symlinks.
    Replace {
        target: PathBuf,
        existing: Option<fs::Metadata>,
    },
}

/// An open output. Write to it, then [`Output::finish`]; dropped unfinished
/// (an error), a file that was to be replaced is left as it was.
pub(crate) struct Output {
    name: PathBuf,
    sink: Sink,
}

enum Sink {
    Stdout(io::StdoutLock<'static>),
    Through(File),
    Replace {
        file: File,
        staged: Staged,
        target: PathBuf,
    },
}

impl Plan {
    /// Decides where `requested` (standard output if `None`) is written,
    /// refusing it if it is one of `inputs` (each with its metadata, taken
    /// from the open file).
    pub(crate) fn new(
        requested: Option<&Path>,
        inputs: &[(&Path, &fs::Metadata)],
    ) -> Result<Plan, CliError> {
        let Some(requested) = requested else {
            if let Some(meta) = stdout_metadata() {
                refuse_an_input("standard output", &meta, inputs)?;
            }
            return Ok(Plan {
                name: PathBuf::from("<stdout>"),
                destination: Destination::Stdout,
            });
        };
        let shown = || format!("--output {}", requested.display());
        let io_error = |source| CliError::Io {
            action: "write",
            path: requested.to_path_buf(),
            source,
        };
        let existing = match fs::metadata(requested) {
            Ok(meta) => Some(meta),
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(io_error(e)),
        };
        if let Some(meta) = &existing {
            refuse_an_input(&shown(), meta, inputs)?;
        }
        let destination = match (resolve(requested).map_err(io_error)?, existing) {
            (Resolved::Descriptor(fd), _) => Destination::Descriptor(fd),
            (Resolved::Path(target), None) => Destination::Replace {
                target,
                existing: None,
            },
            (Resolved::Path(target), Some(meta)) => {
                let kind = meta.file_type();
                if kind.is_file() {
                    Destination::Replace {
                        target,
                        existing: Some(meta),
                    }
                } else if kind.is_fifo() || kind.is_char_device() {
                    Destination::Device
                } else if kind.is_dir() {
                    return Err(CliError::usage(
                        format!("{} is a directory", shown()),
                        Some(format!(
                            "name a file, e.g. --output {}",
                            requested.join("dt.csv").display()
                        )),
                    ));
                } else {
                    let what = if kind.is_block_device() {
                        "a block device"
                    } else {
                        "a socket"
                    };
                    return Err(CliError::usage(
                        format!(
                            "{} is {what}; the output can be a regular file, a FIFO or a \
                             character device",
                            shown()
                        ),
                        None,
                    ));
                }
            }
        };
        if let Destination::Replace { target, .. } = &destination {
            staged::reclaim_stale(target);
        }
        Ok(Plan {
            name: requested.to_path_buf(),
            destination,
        })
    }

    /// Opens the output.
    pub(crate) fn open(self) -> Result<Output, CliError> {
        let io_error = |source| CliError::Io {
            action: "write",
            path: self.name.clone(),
            source,
        };
        let sink = match self.destination {
            Destination::Stdout => Sink::Stdout(io::stdout().lock()),
            Destination::Descriptor(fd) => Sink::Through(duplicate(fd).map_err(io_error)?),
            Destination::Device => Sink::Through(
                File::options()
                    .write(true)
                    .open(&self.name)
                    .map_err(io_error)?,
            ),
            Destination::Replace { target, existing } => {
                let (staged, file) =
                    Staged::create(&target, existing.as_ref()).map_err(io_error)?;
                Sink::Replace {
                    file,
                    staged,
                    target,
                }
            }
        };
        Ok(Output {
            name: self.name,
            sink,
        })
    }
}

impl Output {
    /// The name errors should use: what the user asked for.
    pub(crate) fn name(&self) -> &Path {
        &self.name
    }

    /// Whether what is written appears at once (standard output, a FIFO, a
    /// device), rather than all at the end.
    pub(crate) fn is_streamed(&self) -> bool {
        !matches!(self.sink, Sink::Replace { .. })
    }

    /// Completes the output: flushes it, and puts a replaced file in place.
    pub(crate) fn finish(self) -> Result<(), CliError> {
        let io_error = |source| CliError::Io {
            action: "write",
            path: self.name.clone(),
            source,
        };
        match self.sink {
            Sink::Stdout(mut out) => out.flush().map_err(io_error),
            Sink::Through(mut file) => file.flush().map_err(io_error),
            Sink::Replace {
                file,
                staged,
                target,
            } => {
                file.sync_all().map_err(io_error)?;
                drop(file);
                staged.replace(&target).map_err(|source| CliError::Io {
                    action: "replace",
                    path: self.name.clone(),
                    source,
                })
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Stdout(out) => out.write(buf),
            Sink::Through(file) | Sink::Replace { file, .. } => file.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Stdout(out) => out.flush(),
            Sink::Through(file) | Sink::Replace { file, .. } => file.flush(),
        }
    }
}

/// Refuses an output that is the same file as one of the inputs. A
/// character device (a terminal, `/dev/null`) may be both.
fn refuse_an_input(
    output: &str,
    meta: &fs::Metadata,
    inputs: &[(&Path, &fs::Metadata)],
) -> Result<(), CliError> {
    if meta.file_type().is_char_device() {
        return Ok(());
    }
    match inputs
        .iter()
        .find(|(_, input)| input.dev() == meta.dev() && input.ino() == meta.ino())
    {
        Some((input, _)) => Err(CliError::usage(
            format!(
                "{output} is the input {} (the same file, perhaps through a link), which \
                 the result would overwrite",
                input.display()
            ),
            Some("write the result to another file".to_string()),
        )),
        None => Ok(()),
    }
}

/// What standard output is, if it is open.
fn stdout_metadata() -> Option<fs::Metadata> {
    let fd = io::stdout().as_fd().try_clone_to_owned().ok()?;
    File::from(fd).metadata().ok()
}

enum Resolved {
    /// The path ends at a regular file, or at a name to create.
    Path(PathBuf),
    /// The path names one of this process's descriptors.
    Descriptor(RawFd),
}

/// Follows the symlinks that `path` ends in, to the file a write must
/// replace (the directories on the way need no following: a rename
/// through them reaches the same place).
fn resolve(path: &Path) -> io::Result<Resolved> {
    let mut path = path.to_path_buf();
    for _ in 0..40 {
        let parent = match path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let Some(name) = path.file_name() else {
            return Ok(Resolved::Path(path));
        };
        if let Some(fd) = own_descriptor(&parent, name.to_str()) {
            return Ok(Resolved::Descriptor(fd));
        }
        match fs::symlink_metadata(&path) {
            Ok(meta) if meta.file_type().is_symlink() => {
                path = parent.join(fs::read_link(&path)?);
            }
            _ => return Ok(Resolved::Path(path)),
        }
    }
    Err(io::Error::from_raw_os_error(libc::ELOOP))
}

/// The descriptor that `dir/name` stands for, if `dir` is this process's
/// descriptor directory in /proc (where `/dev/stdout` and `/dev/fd` lead on
/// Linux). Those entries look like symlinks but are the open files
/// themselves, so following them by name would be wrong.
fn own_descriptor(dir: &Path, name: Option<&str>) -> Option<RawFd> {
    let dir = fs::canonicalize(dir).ok()?;
    let own = PathBuf::from(format!("/proc/{}", std::process::id()));
    let is_fd_dir =
        dir == own.join("fd") || (dir.starts_with(own.join("task")) && dir.file_name()? == "fd");
    if is_fd_dir {
        name?.parse().ok()
    } else {
        None
    }
}

/// A duplicate of one of this process's descriptors, as a file.
fn duplicate(fd: RawFd) -> io::Result<File> {
    // SAFETY: fcntl(F_DUPFD_CLOEXEC) creates a new descriptor (or fails
    // with EBADF if `fd` is not open); the new one is owned by nothing else.
    let copy = unsafe { libc::fcntl(fd, libc::F_DUPFD_CLOEXEC, 0) };
    if copy < 0 {
        return Err(io::Error::last_os_error());
    }
    // SAFETY: `copy` is a fresh descriptor that only this OwnedFd owns.
    Ok(File::from(unsafe { OwnedFd::from_raw_fd(copy) }))
}
