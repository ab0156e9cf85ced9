//! Saving outputs atomically: an output is written to a temporary file beside it and renamed over
//! the target, so an interrupted run never leaves half a workbook (or half a JSON/CSV file) where
//! the user expects a result, and a run can never overwrite the workbook it read its inputs from.

use rust_xlsxwriter::Workbook;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output could not be written. Every variant names the file; I/O and xlsx failures keep
/// their source.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The output names the same file as one of the run's inputs.
    #[error(
        "refusing to write the output over the input {}: choose a different output file",
        input.display()
    )]
    WouldOverwriteInput {
        /// The output asked for.
        output: PathBuf,
        /// The input it would replace.
        input: PathBuf,
    },
    /// The path ends in no file name.
    #[error("{} does not name a file", path.display())]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
    /// The output's directory does not exist.
    #[error("the directory {} does not exist", directory.display())]
    NoDirectory {
        /// The directory.
        directory: PathBuf,
        /// Why it could not be resolved.
        #[source]
        source: std::io::Error,
    },
    /// rust_xlsxwriter rejected a sheet or the package.
    #[error("could not assemble the workbook for {}", path.display())]
    Workbook {
        /// The output.
        path: PathBuf,
        /// What rust_xlsxwriter said.
        #[source]
        source: rust_xlsxwriter::XlsxError,
    },
    /// Creating, writing or renaming a file failed.
    #[error("could not {action} {}", path.display())]
    Io {
        /// What was being done: "create", "write", "move the temporary file into place as".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}

/// Save a workbook to `output` atomically, refusing to overwrite any of `inputs`.
///
/// The workbook is assembled in memory first, so nothing touches the disk if rust_xlsxwriter
/// rejects it; then [`write_atomically`] puts the bytes in place.
pub fn save_workbook(wb: &mut Workbook, output: &Path, inputs: &[&Path]) -> Result<(), WriteError> {
    refuse_inputs(output, inputs)?;
    let bytes = wb.save_to_buffer().map_err(|source| WriteError::Workbook {
        path: output.to_path_buf(),
        source,
    })?;
    write_atomically(output, inputs, &bytes)
}

/// Let `write` create and fill a temporary file beside `output` (its path is passed), then
/// rename it over `output`; for outputs written as they are produced. Refuses to overwrite any
/// of `inputs`; on error the temporary file is removed. `write`'s own error type is kept, so a
/// caller that streams rows of its own can report its own failures.
pub fn write_atomically_with<E: From<WriteError>>(
    output: &Path,
    inputs: &[&Path],
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    refuse_inputs(output, inputs)?;
    let temp = temp_path(output)?;
    let result = write(&temp).and_then(|()| {
        fs::rename(&temp, output).map_err(|source| {
            E::from(WriteError::Io {
                action: "move the temporary file into place as",
                path: output.to_path_buf(),
                source,
            })
        })
    });
    if result.is_err() {
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Write `bytes` to `output` atomically (temporary file in the same directory, then rename), for
/// the text outputs (JSON, CSV). Refuses to overwrite any of `inputs`; on error the temporary
/// file is removed and an existing `output` is left as it was.
pub fn write_atomically(output: &Path, inputs: &[&Path], bytes: &[u8]) -> Result<(), WriteError> {
    write_atomically_with(output, inputs, |temp| write_and_sync(temp, bytes))
}

/// Error if `output` names the same file as one of `inputs`.
fn refuse_inputs(output: &Path, inputs: &[&Path]) -> Result<(), WriteError> {
    let target = canonical(output)?;
    for input in inputs {
        if canonical(input)? == target {
            return Err(WriteError::WouldOverwriteInput {
                output: output.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// The canonical path of a file that may not exist yet: its directory canonicalised, joined with
/// its name (a missing directory is an error, since the output could not be written there).
fn canonical(path: &Path) -> Result<PathBuf, WriteError> {
    if let Ok(p) = path.canonicalize() {
        return Ok(p);
    }
    let name = path.file_name().ok_or_else(|| WriteError::NotAFile {
        path: path.to_path_buf(),
    })?;
    let dir = directory_of(path);
    let dir = dir
        .canonicalize()
        .map_err(|source| WriteError::NoDirectory {
            directory: dir.to_path_buf(),
            source,
        })?;
    Ok(dir.join(name))
}

/// The directory a path's file lives in (`.` for a bare file name).
fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// `.name.tmp-<pid>` beside the output: the same directory, so the rename cannot cross file
/// systems, and a hidden name with the process id, so parallel runs do not collide.
fn temp_path(output: &Path) -> Result<PathBuf, WriteError> {
    let name = output.file_name().ok_or_else(|| WriteError::NotAFile {
        path: output.to_path_buf(),
    })?;
    let temp_name = format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id());
    Ok(directory_of(output).join(temp_name))
}

/// Create `path`, write `bytes` and flush them to the disk before the rename makes them visible.
fn write_and_sync(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let io = |action: &'static str| {
        move |source| WriteError::Io {
            action,
            path: path.to_path_buf(),
            source,
        }
    };
    let mut file = File::create(path).map_err(io("create"))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(io("write"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp-"))
            .collect()
    }

    #[test]
    fn writes_replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("run.json");
        write_atomically(&out, &[], b"first").unwrap();
        write_atomically(&out, &[], b"second").unwrap();
        assert_eq!(fs::read(&out).unwrap(), b"second");
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn refuses_to_overwrite_an_input_by_another_spelling() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("deck.xlsx");
        fs::write(&input, b"original").unwrap();
        let same = dir.path().join(".").join("deck.xlsx");
        let err = write_atomically(&same, &[&input], b"new").unwrap_err();
        assert!(err.to_string().contains("refusing"), "{err}");
        assert_eq!(fs::read(&input).unwrap(), b"original");
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn a_missing_input_does_not_block_a_new_output() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.csv");
        let other = dir.path().join("other.csv");
        write_atomically(&out, &[&other], b"a,b\n").unwrap();
        assert_eq!(fs::read(&out).unwrap(), b"a,b\n");
    }

    #[test]
    fn a_missing_directory_is_an_error_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("no such dir").join("out.json");
        assert!(write_atomically(&out, &[], b"{}").is_err());
        assert!(!out.exists());
    }

    #[test]
    fn a_failed_rename_removes_the_temp_file() {
        // Renaming a file over a non-empty directory fails on every platform.
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("taken");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("keep"), b"x").unwrap();
        assert!(write_atomically(&out, &[], b"data").is_err());
        assert!(leftovers(dir.path()).is_empty());
        assert!(out.join("keep").exists());
    }

    #[test]
    fn saves_a_workbook_and_refuses_its_input() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("result.xlsx");
        let mut wb = Workbook::new();
        wb.add_worksheet();
        save_workbook(&mut wb, &out, &[]).unwrap();
        let bytes = fs::read(&out).unwrap();
        assert!(bytes.starts_with(b"PK"), "an xlsx is a zip file");
        let err = save_workbook(&mut wb, &out, &[&out]).unwrap_err();
        assert!(err.to_string().contains("refusing"), "{err}");
        assert!(leftovers(dir.path()).is_empty());
    }
}
