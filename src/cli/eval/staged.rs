//! A temporary output file next to its destination, removed unless the
//! run commits it.

use crate::cli::CliError;
use std::fs::{self, File};
use std::io;
use std::path::{Path, PathBuf};

/// A temporary output file that disappears unless [`Staged::commit`] is called.
pub(super) struct Staged {
    pub(super) path: PathBuf,
    committed: bool,
}

impl Staged {
    pub(super) fn create(dir: &Path, stem: &str) -> Result<(Staged, File), CliError> {
        for attempt in 0u32..100 {
            let path = dir.join(format!(".{stem}.{}.{attempt}.tmp", std::process::id()));
            match File::options().write(true).create_new(true).open(&path) {
                Ok(file) => {
                    return Ok((
                        Staged {
                            path,
                            committed: false,
                        },
                        file,
                    ))
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(source) => {
                    return Err(CliError::Io {
                        action: "create",
                        path,
                        source,
                    })
                }
            }
        }
        Err(CliError::Io {
            action: "create a temporary file in",
            path: dir.to_path_buf(),
            source: io::Error::from(io::ErrorKind::AlreadyExists),
        })
    }

    pub(super) fn commit(mut self) {
        self.committed = true;
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.path);
        }
    }
}
