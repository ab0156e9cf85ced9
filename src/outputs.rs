//! The output policy: no command ever destroys a file the user made.
//!
//! Every command declares all the files it will write in one [`OutputPlan`] before it does any
//! work, so it fails whole (nothing written, exit 2) or succeeds whole. Each declaration is
//! checked at once:
//!
//! * its format follows its extension, and the command must be able to write that format
//!   (no xlsx bytes under an `.ods` name);
//! * it is not one of the command's inputs, by any spelling, nor another output of the same
//!   command;
//! * its directory exists and can be written to;
//! * an existing file is replaced only with `--force`, or when the new file is a
//!   [`Kind::Result`] and the existing one is a skyaero result of the same format — a marked
//!   workbook (skyaero's mark in its document properties), our JSON summary, our Solution or
//!   events CSV. A
//!   [`Kind::UserFile`] (a template, a deck) is the user's the moment it is written: it never
//!   replaces anything without `--force`.
//!
//! The writers themselves stay atomic and refuse inputs again ([`crate::files::write_atomically`],
//! [`crate::files::save_workbook`]); the plan only decides, up front, what may be written. A command
//! with several outputs stages them in one [`OutputSet`] and renames them into place together,
//! so a write that fails (a full disk) leaves none of them.
//!
//! A file is an input by identity, not only by spelling: a hard link to the input (the same
//! device and inode) is the input.
//!
//! A new command calls it like this, before reading its inputs:
//!
//! ```
//! use skyaero::outputs::{Format, Kind, OutputPlan};
//! # let dir = tempfile::tempdir().unwrap();
//! # let input = dir.path().join("deck.xlsx");
//! # let out = dir.path().join("batch.xlsx");
//! let mut plan = OutputPlan::new(&[&input], false);
//! let format = plan.file(&out, Kind::Result, &[Format::Xlsx])?;
//! assert_eq!(format, Format::Xlsx);
//! # Ok::<(), skyaero::outputs::OutputError>(())
//! ```

pub use crate::workbook::atomic::{
    file_id, remove_leftovers, remove_temporaries, same_file, FileId, OutputSet,
};

use std::fmt;
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

/// A file format an output can have, named by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// An Excel workbook, `.xlsx` (what rust_xlsxwriter writes; LibreOffice opens it too).
    Xlsx,
    /// `.json`: a JSON summary or a JSON deck.
    Json,
    /// `.toml`: a TOML deck.
    Toml,
    /// `.csv`: a table.
    Csv,
    /// `.md`: a Markdown table (`validate --markdown`).
    Markdown,
    /// `.png`: a plot (`validate --plot`, `dispersion --plot`).
    Png,
    /// `.kml`: a map for Google Earth (`--map`).
    Kml,
    /// `.geojson`: a map for QGIS and web maps (`--map`).
    GeoJson,
}

impl Format {
    /// The format an extension names (any case), if skyaero can write it.
    pub fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "xlsx" => Some(Format::Xlsx),
            "json" => Some(Format::Json),
            "toml" => Some(Format::Toml),
            "csv" => Some(Format::Csv),
            "md" => Some(Format::Markdown),
            "png" => Some(Format::Png),
            "kml" => Some(Format::Kml),
            "geojson" => Some(Format::GeoJson),
            _ => None,
        }
    }

    /// The extension, with its dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Xlsx => ".xlsx",
            Format::Json => ".json",
            Format::Toml => ".toml",
            Format::Csv => ".csv",
            Format::Markdown => ".md",
            Format::Png => ".png",
            Format::Kml => ".kml",
            Format::GeoJson => ".geojson",
        }
    }
}

/// Whose a written file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A result (`run`, `compare`, `dispersion` …): it may replace an earlier skyaero result.
    Result,
    /// A file the user goes on to edit (a template, a deck from `convert --into`): it replaces
    /// nothing without `--force`.
    UserFile,
}

/// Why an output was refused. Every message names the file and what to do.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The extension names a format this output cannot be written in.
    #[error("{path}: cannot write {found} here: {advice}")]
    Format {
        /// The output.
        path: String,
        /// The extension found, e.g. "an .ods file".
        found: String,
        /// The formats accepted and how to name the file.
        advice: String,
    },
    /// The output is one of the command's inputs.
    #[error("refusing to write {path}: it is the input {input}; choose a different output file")]
    IsInput {
        /// The output.
        path: String,
        /// The input it names.
        input: String,
    },
    /// Two outputs of one command name the same file.
    #[error("{path} is named for two outputs of this command; give each output its own file")]
    Twice {
        /// The output.
        path: String,
    },
    /// The directory to write into does not exist.
    #[error("cannot write {path}: the directory {dir} does not exist; create it or choose another output")]
    MissingDirectory {
        /// The output.
        path: String,
        /// Its directory.
        dir: String,
    },
    /// The directory exists but cannot be written to.
    #[error("cannot write {path}: the directory {dir} is not writable ({reason}); choose another output")]
    NotWritable {
        /// The output.
        path: String,
        /// Its directory.
        dir: String,
        /// What the system said.
        reason: String,
    },
    /// A file was named where a directory is needed, or the reverse.
    #[error("cannot write {path}: it is {found}; {advice}")]
    WrongType {
        /// The output.
        path: String,
        /// "a directory" or "a file".
        found: String,
        /// What to name instead.
        advice: String,
    },
    /// An existing file that is not ours (or not replaceable by this command).
    #[error(
        "refusing to replace {path}: {why}; choose another output, or add --force to replace it"
    )]
    Exists {
        /// The output.
        path: String,
        /// Why it is not replaced.
        why: String,
    },
}

/// The outputs of one command, checked as they are declared (see the module doc).
#[derive(Debug, Clone)]
pub struct OutputPlan {
    inputs: Vec<PathBuf>,
    /// Each input's file identity (device, inode), where it exists and the platform has one.
    input_ids: Vec<Option<FileId>>,
    force: bool,
    outputs: Vec<PathBuf>,
    output_ids: Vec<FileId>,
}

impl OutputPlan {
    /// A plan for a command reading `inputs`; `force` is the command's `--force`.
    pub fn new<P: AsRef<Path>>(inputs: &[P], force: bool) -> OutputPlan {
        OutputPlan {
            inputs: inputs.iter().map(|p| p.as_ref().to_path_buf()).collect(),
            input_ids: inputs.iter().map(|p| file_id(p.as_ref())).collect(),
            force,
            outputs: Vec::new(),
            output_ids: Vec::new(),
        }
    }

    /// Declare an output file the command can write in any of `accepts`; returns the format its
    /// extension names, which the command must then write.
    pub fn file(
        &mut self,
        path: &Path,
        kind: Kind,
        accepts: &[Format],
    ) -> Result<Format, OutputError> {
        let shown = path.display().to_string();
        let format = Format::of(path)
            .filter(|f| accepts.contains(f))
            .ok_or_else(|| format_error(path, accepts))?;
        let target = self.claim(path)?;
        match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => {
                return Err(OutputError::WrongType {
                    path: shown,
                    found: "a directory".into(),
                    advice: "name a file inside it".into(),
                })
            }
            Ok(_) => self.may_replace(path, format, kind)?,
            Err(_) => {}
        }
        check_writable(path, &directory_of(&target))?;
        Ok(format)
    }

    /// Declare a directory of result files (`run --csv DIR`): `dir` may exist (then it must be a
    /// directory) or be created in an existing directory; returns the files' paths.
    pub fn directory(
        &mut self,
        dir: &Path,
        files: &[&str],
        kind: Kind,
    ) -> Result<Vec<PathBuf>, OutputError> {
        let shown = dir.display().to_string();
        match std::fs::metadata(dir) {
            Ok(m) if !m.is_dir() => {
                return Err(OutputError::WrongType {
                    path: shown,
                    found: "a file".into(),
                    advice: "name a directory (it is created if missing)".into(),
                })
            }
            Ok(_) => {}
            Err(_) => {
                let target = canonical(dir)?;
                check_writable(dir, &directory_of(&target))?;
            }
        }
        let mut paths = Vec::new();
        for name in files {
            let path = dir.join(name);
            if dir.exists() {
                self.file(&path, kind, &[Format::of(&path).unwrap_or(Format::Csv)])?;
            } else {
                let target = canonical(dir)?.join(name);
                self.claim_canonical(&path, target)?;
            }
            paths.push(path);
        }
        Ok(paths)
    }

    /// Record `path` as an output: not an input, not declared twice. Returns its canonical form.
    fn claim(&mut self, path: &Path) -> Result<PathBuf, OutputError> {
        let target = canonical(path)?;
        self.claim_canonical(path, target)
    }

    fn claim_canonical(&mut self, path: &Path, target: PathBuf) -> Result<PathBuf, OutputError> {
        // A hard link to an input is that input: the same device and inode. An output that
        // does not exist yet has no identity and can only match by path.
        let id = file_id(path);
        for (input, input_id) in self.inputs.iter().zip(&self.input_ids) {
            let linked = id.is_some() && *input_id == id;
            if linked || canonical(input).is_ok_and(|i| i == target) {
                return Err(OutputError::IsInput {
                    path: path.display().to_string(),
                    input: input.display().to_string(),
                });
            }
        }
        if self.outputs.contains(&target) || id.is_some_and(|i| self.output_ids.contains(&i)) {
            return Err(OutputError::Twice {
                path: path.display().to_string(),
            });
        }
        self.outputs.push(target.clone());
        self.output_ids.extend(id);
        Ok(target)
    }

    fn may_replace(&self, path: &Path, format: Format, kind: Kind) -> Result<(), OutputError> {
        if self.force {
            return Ok(());
        }
        let why = match kind {
            Kind::UserFile => "it exists, and a template or deck may hold your inputs".to_string(),
            Kind::Result if is_skyaero_result(path, format) => return Ok(()),
            Kind::Result => format!("it exists and is not a skyaero result {}", what(format)),
        };
        Err(OutputError::Exists {
            path: path.display().to_string(),
            why,
        })
    }
}

/// What a skyaero result of a format looks like, for the refusal message.
fn what(format: Format) -> &'static str {
    match format {
        Format::Xlsx => "(its document properties carry no skyaero mark)",
        Format::Json => "(not a skyaero JSON summary)",
        Format::Csv => "(not a skyaero Solution, events, batch summary or dispersion runs table)",
        Format::Toml => "(skyaero writes no TOML results)",
        Format::Markdown => "(not a skyaero validation table)",
        Format::Png => "(a PNG carries no skyaero mark)",
        Format::Kml => "(not a skyaero KML map)",
        Format::GeoJson => "(not a skyaero GeoJSON map)",
    }
}

/// Whether an existing file is a result skyaero wrote in that format.
pub fn is_skyaero_result(path: &Path, format: Format) -> bool {
    match format {
        Format::Xlsx => crate::workbook::mark::is_marked_result(path),
        Format::Json => is_summary_json(path),
        Format::Csv => is_result_csv(path),
        Format::Toml | Format::Png => false,
        Format::Markdown => is_validation_markdown(path),
        Format::Kml => crate::map::is_skyaero_kml(path),
        Format::GeoJson => crate::map::is_skyaero_geojson(path),
    }
}

/// A first line longer than this is no header of ours (a runs file's study line, the longest,
/// is a few kB even with every uncertainty).
const HEADER_LIMIT: u64 = 1 << 20;

/// The first line of a file, without its line ending; `None` when it cannot be read.
fn first_line(path: &Path) -> Option<String> {
    let file = std::fs::File::open(path).ok()?;
    let mut line = String::new();
    std::io::BufReader::new(file.take(HEADER_LIMIT))
        .read_line(&mut line)
        .ok()?;
    Some(line.trim_end().to_string())
}

/// The first line of `validate --markdown`'s table ([`crate::validation::markdown`]).
fn is_validation_markdown(path: &Path) -> bool {
    first_line(path).is_some_and(|h| h.starts_with(crate::validation::MARKDOWN_HEADER))
}

/// A summary is far smaller than this; a larger JSON file is not one.
const SUMMARY_LIMIT: u64 = 64 << 20;

/// The top-level keys of [`crate::report::Summary`], of the `angles --json` document and of the
/// `dispersion --json` report (tests keep them in step by re-running each command onto its own
/// output).
const SUMMARY_KEYS: [&[&str]; 3] = [
    &["derived", "phases", "events", "apogee", "impact"],
    &[
        "d_c_ft",
        "zero_wind_sweep",
        "in_plane_wind_sweep",
        "t_t_deg",
    ],
    &[
        "study",
        "runs",
        "mean_impact",
        "ellipses",
        "apogee_percentiles",
        "workbook",
        "runs_csv",
    ],
];

/// One of our JSON documents: a summary or report object with all of one set of
/// [`SUMMARY_KEYS`], or `batch --json`'s array of rows, each with every summary column.
fn is_summary_json(path: &Path) -> bool {
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let Ok(value) = serde_json::from_reader::<_, serde_json::Value>(file.take(SUMMARY_LIMIT))
    else {
        return false;
    };
    let has_all = |o: &serde_json::Map<String, serde_json::Value>, keys: &[&str]| {
        keys.iter().all(|k| o.contains_key(*k))
    };
    match value {
        serde_json::Value::Object(o) => SUMMARY_KEYS.iter().any(|keys| has_all(&o, keys)),
        serde_json::Value::Array(rows) => {
            !rows.is_empty()
                && rows.iter().all(|r| {
                    r.as_object().is_some_and(|o| {
                        has_all(o, &crate::report::BATCH_SUMMARY_COLUMNS)
                            || has_all(o, &crate::report::EARLIER_BATCH_SUMMARY_COLUMNS)
                    })
                })
        }
        _ => false,
    }
}

/// Our tables, by their first line: `run --csv`'s solution.csv (first column `talo_s`) and
/// events.csv (`event,time_s,…`), all snake_case; the batch summary (exactly its columns); a
/// dispersion runs file (its `# skyaero-dispersion {…}` study line, which must parse).
fn is_result_csv(path: &Path) -> bool {
    let Some(header) = first_line(path) else {
        return false;
    };
    let snake = header.split(',').all(|c| {
        !c.is_empty()
            && c.bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
    });
    let run_table = snake && (header.starts_with("talo_s,") || header.starts_with("event,time_s,"));
    run_table
        || header == crate::report::BATCH_SUMMARY_COLUMNS.join(",")
        || header == crate::report::EARLIER_BATCH_SUMMARY_COLUMNS.join(",")
        || crate::dispersion::StudyHeader::from_line(&header).is_some_and(|h| h.is_ok())
}

fn format_error(path: &Path, accepts: &[Format]) -> OutputError {
    let found = match path.extension().and_then(|e| e.to_str()) {
        Some(e) => format!("a .{e} file"),
        None => "a file without an extension".to_string(),
    };
    let names: Vec<&str> = accepts.iter().map(|f| f.extension()).collect();
    let stem = path
        .file_stem()
        .map_or_else(|| "output".into(), |s| s.to_string_lossy().into_owned());
    let first = accepts.first().map_or(".xlsx", |f| f.extension());
    let mut advice = format!(
        "this output is written as {}; name it e.g. {stem}{first}",
        names.join(" or ")
    );
    if accepts.contains(&Format::Xlsx) {
        advice.push_str(" (Excel and LibreOffice open .xlsx and can save it as .xls or .ods)");
    }
    OutputError::Format {
        path: path.display().to_string(),
        found,
        advice,
    }
}

/// The canonical path of a file that may not exist yet (its directory canonicalised).
fn canonical(path: &Path) -> Result<PathBuf, OutputError> {
    if let Ok(p) = path.canonicalize() {
        return Ok(p);
    }
    let shown = path.display().to_string();
    let Some(name) = path.file_name() else {
        return Err(OutputError::WrongType {
            path: shown,
            found: "not a file name".into(),
            advice: "name a file".into(),
        });
    };
    let dir = directory_of(path);
    match dir.canonicalize() {
        Ok(d) => Ok(d.join(name)),
        Err(_) => Err(OutputError::MissingDirectory {
            path: shown,
            dir: dir.display().to_string(),
        }),
    }
}

fn directory_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Create and remove a probe file: the only test of writability that holds for every user
/// (root ignores permission bits) and every file system (a read-only mount).
fn check_writable(path: &Path, dir: &Path) -> Result<(), OutputError> {
    let probe = dir.join(format!(".skyaero-probe-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(OutputError::NotWritable {
            path: path.display().to_string(),
            dir: dir.display().to_string(),
            reason: e.to_string(),
        }),
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.extension())
    }
}

#[cfg(test)]
mod tests;
