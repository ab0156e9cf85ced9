//! Saving outputs atomically: an output is written to a temporary file beside it and renamed over
//! the target, so an interrupted run never leaves half a workbook (or half a JSON/CSV file) where
//! the user expects a result, and a run can never overwrite the workbook it read its inputs from.

use rust_xlsxwriter::Workbook;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};
use std::time::Duration;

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
    /// Two outputs of one set name the same file.
    #[error("{} is named for two outputs of this command; give each output its own file", path.display())]
    Twice {
        /// The output.
        path: PathBuf,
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
    let mut set = OutputSet::new(inputs);
    set.stage_with(output, write)?;
    set.commit().map_err(E::from)
}

/// Write `bytes` to `output` atomically (temporary file in the same directory, then rename), for
/// the text outputs (JSON, CSV). Refuses to overwrite any of `inputs`; on error the temporary
/// file is removed and an existing `output` is left as it was.
pub fn write_atomically(output: &Path, inputs: &[&Path], bytes: &[u8]) -> Result<(), WriteError> {
    let mut set = OutputSet::new(inputs);
    set.stage(output, bytes)?;
    set.commit()
}

/// Error if `output` names the same file as one of `inputs`.
fn refuse_inputs(output: &Path, inputs: &[&Path]) -> Result<(), WriteError> {
    let target = canonical(output)?;
    for input in inputs {
        if canonical(input)? == target || same_identity(output, input) {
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

/// The temporary files this process is writing, for [`remove_temporaries`] on an interrupt.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Held while an [`OutputSet`] renames its files into place, so an interrupt waits for the set
/// to be whole (all renamed or all rolled back) before it removes what is still temporary.
static COMMITTING: Mutex<()> = Mutex::new(());

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn register(temp: &Path) {
    lock(&TEMPORARIES).push(temp.to_path_buf());
}

fn unregister(temp: &Path) {
    let mut temps = lock(&TEMPORARIES);
    if let Some(i) = temps.iter().position(|t| t == temp) {
        temps.swap_remove(i);
    }
}

/// Remove every temporary file this process is still writing; for a signal handler, before the
/// process exits. Waits for a set being renamed into place to finish, so an interrupt never
/// leaves a mixed set of outputs. Returns how many files were removed.
pub fn remove_temporaries() -> usize {
    let _whole = lock(&COMMITTING);
    let mut temps = lock(&TEMPORARIES);
    let removed = temps.iter().filter(|t| fs::remove_file(t).is_ok()).count();
    temps.clear();
    removed
}

/// The outputs of one command, written together: each is staged in a temporary file beside it
/// ([`OutputSet::stage_with`]), and [`OutputSet::commit`] renames them all into place once every
/// one is complete. A failure before the commit removes every staged file and leaves the
/// targets as they were; a rename that fails during the commit puts back the files already
/// replaced. Dropping an uncommitted set removes its staged files.
///
/// The renames of a set hold an advisory lock on each output directory, so two commands writing
/// the same outputs at once leave the whole set of one of them, never a mix.
#[derive(Debug)]
pub struct OutputSet {
    inputs: Vec<PathBuf>,
    staged: Vec<Staged>,
}

#[derive(Debug)]
struct Staged {
    temp: PathBuf,
    target: PathBuf,
}

impl OutputSet {
    /// A set for a command reading `inputs`, none of which it may replace.
    pub fn new(inputs: &[&Path]) -> OutputSet {
        OutputSet {
            inputs: inputs.iter().map(|p| p.to_path_buf()).collect(),
            staged: Vec::new(),
        }
    }

    /// Let `write` create and fill the temporary file for `output` (its path is passed and
    /// returned, so a later output can read it back before the commit). On error the
    /// temporary file is removed, and so is every file staged before it.
    pub fn stage_with<E: From<WriteError>>(
        &mut self,
        output: &Path,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<PathBuf, E> {
        self.stage_named(output, None, write)
    }

    /// [`OutputSet::stage_with`] for a writer that knows a file's format by its extension
    /// (an image encoder): the temporary name ends in `.extension` too,
    /// `.name.tmp-<pid>.extension`.
    pub fn stage_as<E: From<WriteError>>(
        &mut self,
        output: &Path,
        extension: &str,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<PathBuf, E> {
        self.stage_named(output, Some(extension), write)
    }

    fn stage_named<E: From<WriteError>>(
        &mut self,
        output: &Path,
        extension: Option<&str>,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<PathBuf, E> {
        let inputs: Vec<&Path> = self.inputs.iter().map(PathBuf::as_path).collect();
        let staged = refuse_inputs(output, &inputs)
            .and_then(|()| self.refuse_twice(output))
            .and_then(|()| temp_path(output))
            .map(|t| match extension {
                Some(ext) => {
                    let mut name = t.into_os_string();
                    name.push(format!(".{ext}"));
                    PathBuf::from(name)
                }
                None => t,
            });
        let temp = match staged {
            Ok(t) => t,
            Err(e) => {
                self.roll_back();
                return Err(E::from(e));
            }
        };
        remove_leftovers(output);
        register(&temp);
        match write(&temp) {
            Ok(()) => {
                self.staged.push(Staged {
                    temp: temp.clone(),
                    target: output.to_path_buf(),
                });
                Ok(temp)
            }
            Err(e) => {
                let _ = fs::remove_file(&temp);
                unregister(&temp);
                self.roll_back();
                Err(e)
            }
        }
    }

    /// Stage `bytes` as `output` (written and flushed to the disk).
    pub fn stage(&mut self, output: &Path, bytes: &[u8]) -> Result<PathBuf, WriteError> {
        // The error names the output the user asked for, not its temporary name.
        self.stage_with(output, |temp| {
            write_and_sync(temp, bytes).map_err(|e| match e {
                WriteError::Io { action, source, .. } => WriteError::Io {
                    action,
                    path: output.to_path_buf(),
                    source,
                },
                other => other,
            })
        })
    }

    /// The temporary file staged for `output`, if any.
    pub fn staged(&self, output: &Path) -> Option<&Path> {
        self.staged
            .iter()
            .find(|s| s.target == output)
            .map(|s| s.temp.as_path())
    }

    /// Rename every staged file into place; on a failure, put back what was replaced and remove
    /// the rest, so the targets are as they were before the command.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let _whole = lock(&COMMITTING);
        let _locks = lock_directories(self.staged.iter().map(|s| s.target.as_path()));
        let staged = std::mem::take(&mut self.staged);
        // (target, its previous content kept under a second name, whether renamed yet)
        let mut done: Vec<(PathBuf, Option<PathBuf>)> = Vec::new();
        let mut failure = None;
        for (i, s) in staged.iter().enumerate() {
            let backup = keep_previous(&s.target);
            match fs::rename(&s.temp, &s.target) {
                Ok(()) => {
                    unregister(&s.temp);
                    done.push((s.target.clone(), backup));
                }
                Err(source) => {
                    if let Some(b) = backup {
                        let _ = fs::remove_file(&b);
                        unregister(&b);
                    }
                    failure = Some((i, source));
                    break;
                }
            }
        }
        let Some((failed, source)) = failure else {
            for (_, backup) in done {
                if let Some(b) = backup {
                    let _ = fs::remove_file(&b);
                    unregister(&b);
                }
            }
            return Ok(());
        };
        for (target, backup) in done.into_iter().rev() {
            match backup {
                Some(b) => {
                    let _ = fs::rename(&b, &target);
                    unregister(&b);
                }
                None => {
                    let _ = fs::remove_file(&target);
                }
            }
        }
        for s in &staged[failed..] {
            let _ = fs::remove_file(&s.temp);
            unregister(&s.temp);
        }
        Err(WriteError::Io {
            action: "move the temporary file into place as",
            path: staged[failed].target.clone(),
            source,
        })
    }

    fn refuse_twice(&self, output: &Path) -> Result<(), WriteError> {
        match self.staged.iter().find(|s| same_file(&s.target, output)) {
            Some(s) => Err(WriteError::Twice {
                path: s.target.clone(),
            }),
            None => Ok(()),
        }
    }

    fn roll_back(&mut self) {
        for s in self.staged.drain(..) {
            let _ = fs::remove_file(&s.temp);
            unregister(&s.temp);
        }
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        self.roll_back();
    }
}

/// A second name (a hard link `.name.old-<pid>`) for an existing target, so a failed commit can
/// put it back after the rename replaced it; `None` when there is no target or the file system
/// has no hard links (then a failed commit cannot restore it, but the rename that replaces it
/// is the last step that can fail).
fn keep_previous(target: &Path) -> Option<PathBuf> {
    let name = target.file_name()?;
    let backup = directory_of(target).join(format!(
        ".{}.old-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let _ = fs::remove_file(&backup);
    register(&backup);
    match fs::hard_link(target, &backup) {
        Ok(()) => Some(backup),
        Err(_) => {
            unregister(&backup);
            None
        }
    }
}

/// Advisory locks on the directories of `targets`, taken in one order (sorted) so two commands
/// cannot deadlock; released when the files are dropped. A directory that cannot be locked
/// (a platform or file system without directory locks) is left unlocked.
fn lock_directories<'a>(targets: impl Iterator<Item = &'a Path>) -> Vec<File> {
    let mut dirs: Vec<PathBuf> = targets
        .filter_map(|t| directory_of(t).canonicalize().ok())
        .collect();
    dirs.sort();
    dirs.dedup();
    dirs.iter()
        .filter_map(|d| {
            let f = File::open(d).ok()?;
            f.lock().ok()?;
            Some(f)
        })
        .collect()
}

/// Whether `a` and `b` name one file: the same canonical path, or (on Unix) the same device and
/// inode, so a hard link to an input is that input.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (canonical(a), canonical(b)) {
        (Ok(x), Ok(y)) if x == y => return true,
        _ => {}
    }
    same_identity(a, b)
}

fn same_identity(a: &Path, b: &Path) -> bool {
    matches!((file_id(a), file_id(b)), (Some(x), Some(y)) if x == y)
}

/// A file's identity: its device and inode.
pub type FileId = (u64, u64);

/// The identity of the file `path` names (links followed), on Unix; `None` when it does not
/// exist, or on a platform without inodes (where paths are compared instead).
pub fn file_id(path: &Path) -> Option<FileId> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// How long a leftover must have gone untouched before it is removed: a file another machine
/// is still writing into a shared folder keeps changing.
const LEFTOVER_AGE: Duration = Duration::from_secs(60);

/// Remove the temporary files that an earlier skyaero, since ended, left for `output` (it was
/// killed, or the machine stopped): `.name.tmp-<pid>`, `.name.old-<pid>` and the workbook
/// writer's `..name.tmp-<pid>.tmp-<pid>` (or `.name.tmp-<pid>.png`), whose process no longer runs on this machine and
/// which nothing has touched for a minute. Where a process cannot be looked up, nothing is
/// removed.
pub fn remove_leftovers(output: &Path) {
    let Some(name) = output.file_name().and_then(|n| n.to_str()) else {
        return;
    };
    let Ok(entries) = fs::read_dir(directory_of(output)) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(file) = file.to_str() else { continue };
        if !is_leftover_of(file, name) {
            continue;
        }
        let old = entry
            .metadata()
            .ok()
            .filter(|m| m.is_file())
            .and_then(|m| m.modified().ok())
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age >= LEFTOVER_AGE);
        if old {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Whether `file` is one of our temporary names for `name` whose every process has ended.
fn is_leftover_of(file: &str, name: &str) -> bool {
    let mut rest = file;
    for _ in 0..3 {
        let Some(inner) = rest.strip_prefix('.') else {
            return false;
        };
        let at = [".tmp-", ".old-"]
            .iter()
            .filter_map(|m| inner.rfind(m))
            .max();
        let Some(at) = at else { return false };
        let (base, pid) = (&inner[..at], &inner[at + 5..]);
        // `.name.tmp-<pid>.png`: a temporary named for an encoder that needs the extension.
        let pid = pid.split_once('.').map_or(pid, |(pid, _)| pid);
        let Ok(pid) = pid.parse::<u32>() else {
            return false;
        };
        if pid == std::process::id() || process_runs(pid) != Some(false) {
            return false;
        }
        if base == name {
            return true;
        }
        rest = base;
    }
    false
}

/// Whether a process runs, where the system shows it (Linux's /proc); `None` elsewhere.
fn process_runs(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return None;
    }
    Some(proc.join(pid.to_string()).exists())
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

    #[test]
    fn a_failed_stage_removes_the_files_staged_before_it() {
        let dir = tempfile::tempdir().unwrap();
        let first = dir.path().join("ok.xlsx");
        let second = dir.path().join("o.json");
        let mut set = OutputSet::new(&[]);
        set.stage(&first, b"workbook").unwrap();
        let failed = set.stage_with(&second, |_| {
            Err(WriteError::NotAFile {
                path: second.clone(),
            })
        });
        assert!(failed.is_err());
        assert!(set.commit().is_ok(), "nothing is left to commit");
        assert!(!first.exists());
        assert!(!second.exists());
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn nothing_is_visible_before_the_commit_and_a_dropped_set_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        let mut set = OutputSet::new(&[]);
        let temp = set.stage(&out, b"a\n").unwrap();
        assert!(temp.exists());
        assert!(!out.exists());
        assert_eq!(set.staged(&out), Some(temp.as_path()));
        drop(set);
        assert!(!out.exists());
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn a_failed_rename_puts_back_the_files_already_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let first = dir.path().join("run.json");
        fs::write(&first, b"old").unwrap();
        let fresh = dir.path().join("new.csv");
        // Renaming a file over a non-empty directory fails on every platform.
        let taken = dir.path().join("taken");
        fs::create_dir(&taken).unwrap();
        fs::write(taken.join("keep"), b"x").unwrap();
        let mut set = OutputSet::new(&[]);
        set.stage(&first, b"new").unwrap();
        set.stage(&fresh, b"new").unwrap();
        set.stage(&taken, b"new").unwrap();
        let err = set.commit().unwrap_err();
        assert!(err.to_string().contains("taken"), "{err}");
        assert_eq!(fs::read(&first).unwrap(), b"old");
        assert!(!fresh.exists());
        assert!(taken.join("keep").exists());
        let left: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn one_output_named_twice_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        let mut set = OutputSet::new(&[]);
        set.stage(&out, b"1").unwrap();
        let again = dir.path().join(".").join("a.csv");
        assert!(matches!(
            set.stage(&again, b"2"),
            Err(WriteError::Twice { .. })
        ));
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn a_file_staged_under_its_extension_is_known_to_the_interrupt_cleanup() {
        // An image encoder picks the format by the name's end: the temporary keeps `.png`.
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("altitude.png");
        let mut set = OutputSet::new(&[]);
        let temp = set
            .stage_as(&out, "png", |t| {
                fs::write(t, b"png").map_err(|source| WriteError::Io {
                    action: "write",
                    path: t.to_path_buf(),
                    source,
                })
            })
            .unwrap();
        let name = temp.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(
            name,
            format!(".altitude.png.tmp-{}.png", std::process::id())
        );
        assert!(lock(&TEMPORARIES).contains(&temp));
        // A dead process's such leftover is recognised as ours.
        assert!(
            is_leftover_of(".altitude.png.tmp-999999999.png", "altitude.png")
                || !Path::new("/proc/self").exists()
        );
        assert!(remove_temporaries() >= 1);
        assert!(!temp.exists());
        drop(set);
        assert!(!out.exists());
    }

    #[test]
    fn a_staged_file_is_known_to_the_interrupt_cleanup_until_committed() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("study.runs.csv");
        let mut set = OutputSet::new(&[]);
        let temp = set.stage(&out, b"runs").unwrap();
        assert!(lock(&TEMPORARIES).contains(&temp));
        set.commit().unwrap();
        assert!(!lock(&TEMPORARIES).contains(&temp));
        assert!(out.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_hard_link_to_an_input_is_that_input() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("deck.xlsx");
        fs::write(&input, b"original").unwrap();
        let link = dir.path().join("link.xlsx");
        fs::hard_link(&input, &link).unwrap();
        assert!(same_file(&input, &link));
        let err = write_atomically(&link, &[&input], b"new").unwrap_err();
        assert!(
            matches!(err, WriteError::WouldOverwriteInput { .. }),
            "{err}"
        );
        assert_eq!(fs::read(&input).unwrap(), b"original");
        let copy = dir.path().join("copy.xlsx");
        fs::copy(&input, &copy).unwrap();
        assert!(!same_file(&input, &copy), "equal content is not identity");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_commit_waits_for_another_commit_into_the_same_folder() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("study.xlsx");
        // Another command's commit holds the folder's lock.
        let held = File::open(dir.path()).unwrap();
        held.lock().unwrap();
        let path = out.clone();
        let writer = std::thread::spawn(move || write_atomically(&path, &[], b"mine"));
        std::thread::sleep(Duration::from_millis(300));
        assert!(
            !out.exists(),
            "renamed while the other commit held the lock"
        );
        held.unlock().unwrap();
        writer.join().unwrap().unwrap();
        assert_eq!(fs::read(&out).unwrap(), b"mine");
    }

    #[test]
    fn leftover_names_are_recognised_only_for_their_output() {
        let dead = u32::MAX - 7;
        assert!(is_leftover_of(&format!(".a.xlsx.tmp-{dead}"), "a.xlsx"));
        assert!(is_leftover_of(&format!(".a.xlsx.old-{dead}"), "a.xlsx"));
        assert!(is_leftover_of(
            &format!("..a.xlsx.tmp-{dead}.tmp-{dead}"),
            "a.xlsx"
        ));
        assert!(!is_leftover_of(&format!(".b.xlsx.tmp-{dead}"), "a.xlsx"));
        assert!(!is_leftover_of("a.xlsx", "a.xlsx"));
        assert!(!is_leftover_of(".a.xlsx.tmp-x", "a.xlsx"));
        let mine = std::process::id();
        assert!(!is_leftover_of(&format!(".a.xlsx.tmp-{mine}"), "a.xlsx"));
    }
}
