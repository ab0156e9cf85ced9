//! Saving outputs atomically: an output is written to a temporary file beside it and renamed over
//! the target, so an interrupted run never leaves half a workbook (or half a JSON/CSV file) where
//! the user expects a result, and a run can never overwrite the workbook it read its inputs from.

use anyhow::{bail, Context, Result};
use rust_xlsxwriter::Workbook;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Save a workbook to `output` atomically, refusing to overwrite any of `inputs`.
///
/// The workbook is assembled in memory first, so nothing touches the disk if rust_xlsxwriter
/// rejects it; then [`write_atomically`] puts the bytes in place.
pub fn save_workbook(wb: &mut Workbook, output: &Path, inputs: &[&Path]) -> Result<()> {
    refuse_inputs(output, inputs)?;
    let bytes = wb
        .save_to_buffer()
        .with_context(|| format!("could not assemble the workbook for {}", output.display()))?;
    write_atomically(output, inputs, &bytes)
}

/// Save a workbook straight to a temporary file beside `output`, then rename it into place: for
/// workbooks with constant-memory sheets, which are never assembled in memory as a whole.
pub fn save_workbook_streaming(wb: &mut Workbook, output: &Path, inputs: &[&Path]) -> Result<()> {
    write_atomically_with(output, inputs, |temp| {
        wb.save(temp)
            .with_context(|| format!("could not write the workbook {}", output.display()))
    })
}

/// Let `write` create and fill a temporary file beside `output` (its path is passed), then
/// rename it over `output`; for outputs written as they are produced. Refuses to overwrite any
/// of `inputs`; on error the temporary file is removed.
pub fn write_atomically_with(
    output: &Path,
    inputs: &[&Path],
    write: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    refuse_inputs(output, inputs)?;
    let temp = temp_path(output)?;
    let result = write(&temp).and_then(|()| {
        fs::rename(&temp, output).with_context(|| {
            format!(
                "could not move {} into place as {}",
                temp.display(),
                output.display()
            )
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
pub fn write_atomically(output: &Path, inputs: &[&Path], bytes: &[u8]) -> Result<()> {
    refuse_inputs(output, inputs)?;
    let temp = temp_path(output)?;
    let result = write_and_sync(&temp, bytes).and_then(|()| {
        fs::rename(&temp, output).with_context(|| {
            format!(
                "could not move {} into place as {}",
                temp.display(),
                output.display()
            )
        })
    });
    if result.is_err() {
        // Best effort: the temporary file may not even exist if creating it failed.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Error if `output` names the same file as one of `inputs`.
fn refuse_inputs(output: &Path, inputs: &[&Path]) -> Result<()> {
    let target = canonical(output)?;
    for input in inputs {
        if canonical(input)? == target {
            bail!(
                "refusing to write the output over the input {}: choose a different output file",
                input.display()
            );
        }
    }
    Ok(())
}

/// The canonical path of a file that may not exist yet: its directory canonicalised, joined with
/// its name (a missing directory is an error, since the output could not be written there).
fn canonical(path: &Path) -> Result<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Ok(p);
    }
    let name = path
        .file_name()
        .with_context(|| format!("{} does not name a file", path.display()))?;
    let dir = directory_of(path);
    let dir = dir
        .canonicalize()
        .with_context(|| format!("the directory {} does not exist", dir.display()))?;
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
fn temp_path(output: &Path) -> Result<PathBuf> {
    let name = output
        .file_name()
        .with_context(|| format!("{} does not name a file", output.display()))?;
    let temp_name = format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id());
    Ok(directory_of(output).join(temp_name))
}

/// Create `path`, write `bytes` and flush them to the disk before the rename makes them visible.
fn write_and_sync(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut file =
        File::create(path).with_context(|| format!("could not create {}", path.display()))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .with_context(|| format!("could not write {}", path.display()))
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
