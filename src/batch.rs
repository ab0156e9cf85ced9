//! Many workbooks at once (`skyaero batch`): which files a batch flies, one summary row per
//! file, and the summary tables. Flying a file never panics and never stops the batch: a file
//! that cannot be read or flown becomes a row with its error message.

use crate::sim::{CriticalEvent, Fidelity, Run};
use crate::workbook::mark::{result_properties, ResultKind};
use crate::workbook::read::{read_deck_file_with_labels, LabelMap};
use rust_xlsxwriter::{Format, Workbook, XlsxError};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Extensions a batch picks up when it walks a directory (the formats `run` accepts).
const INPUT_EXTENSIONS: [&str; 6] = ["xlsx", "xlsm", "xls", "ods", "json", "toml"];

/// Suffixes of files skyaero itself writes, skipped when walking a directory so a second batch
/// over the same folder does not fly the first batch's outputs.
const OUTPUT_SUFFIXES: [&str; 3] = [".skyaero.xlsx", ".dispersion.xlsx", ".batch.xlsx"];

/// The summary of one file of a batch: what `run` reports for it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct BatchRow {
    /// The file as given or found.
    pub file: String,
    /// `ok` or `failed`.
    pub status: &'static str,
    /// The wind runs flown (`both`, `in_plane`, `cross_plane`, `none`).
    pub wind: Option<&'static str>,
    /// Apogee above the launch site, ft.
    pub apogee_agl_ft: Option<f64>,
    /// Apogee altitude, ft MSL.
    pub apogee_msl_ft: Option<f64>,
    /// Apogee TALO, s.
    pub apogee_time_s: Option<f64>,
    /// Predicted impact along the trajectory azimuth, ft (Coriolis applied).
    pub impact_downrange_ft: Option<f64>,
    /// Predicted impact to the right of the trajectory plane, ft.
    pub impact_crossrange_ft: Option<f64>,
    /// Predicted impact north of the launcher, ft.
    pub impact_north_ft: Option<f64>,
    /// Predicted impact east of the launcher, ft.
    pub impact_east_ft: Option<f64>,
    /// Predicted impact TALO, s.
    pub impact_time_s: Option<f64>,
    /// Speed at impact of the primary run, ft/s.
    pub impact_speed_fps: Option<f64>,
    /// Maximum Mach number (ascent).
    pub max_mach: Option<f64>,
    /// Maximum dynamic pressure (ascent), lbf/ft².
    pub max_q_psf: Option<f64>,
    /// How many warnings the run gave.
    pub warnings: Option<usize>,
    /// Why the file failed (empty when it flew).
    pub error: String,
}

impl BatchRow {
    /// True when the file flew.
    pub fn ok(&self) -> bool {
        self.error.is_empty()
    }

    fn failed(file: String, error: String) -> BatchRow {
        BatchRow {
            file,
            status: "failed",
            wind: None,
            apogee_agl_ft: None,
            apogee_msl_ft: None,
            apogee_time_s: None,
            impact_downrange_ft: None,
            impact_crossrange_ft: None,
            impact_north_ft: None,
            impact_east_ft: None,
            impact_time_s: None,
            impact_speed_fps: None,
            max_mach: None,
            max_q_psf: None,
            warnings: None,
            error,
        }
    }

    fn flown(file: String, run: &Run) -> BatchRow {
        let flight = run.primary();
        let max = |name: &str, f: fn(&CriticalEvent) -> f64| flight.event(name).map(f);
        let impact = run.impact();
        BatchRow {
            file,
            status: "ok",
            wind: Some(impact.wind.name()),
            apogee_agl_ft: Some(flight.apogee.altitude_ft - run.deck().initial.altitude_ft),
            apogee_msl_ft: Some(flight.apogee.altitude_ft),
            apogee_time_s: Some(flight.apogee.time_s),
            impact_downrange_ft: Some(impact.point.downrange_ft),
            impact_crossrange_ft: Some(impact.point.crossrange_ft),
            impact_north_ft: Some(impact.point.north_ft),
            impact_east_ft: Some(impact.point.east_ft),
            impact_time_s: Some(impact.predicted_time_s),
            impact_speed_fps: Some(flight.impact.velocity_fps),
            max_mach: max("max_mach", |e| e.mach),
            max_q_psf: max("max_q", |e| e.dynamic_pressure_psf),
            warnings: Some(run.warnings().len()),
            error: String::new(),
        }
    }

    /// The row's numbers in column order (the columns after `wind` up to `warnings`).
    fn numbers(&self) -> [Option<f64>; 12] {
        [
            self.apogee_agl_ft,
            self.apogee_msl_ft,
            self.apogee_time_s,
            self.impact_downrange_ft,
            self.impact_crossrange_ft,
            self.impact_north_ft,
            self.impact_east_ft,
            self.impact_time_s,
            self.impact_speed_fps,
            self.max_mach,
            self.max_q_psf,
            self.warnings.map(|n| n as f64),
        ]
    }
}

/// The input files of a batch: files as given, directories walked recursively for workbooks and
/// decks (skyaero's own outputs, by name or by their result mark, and Office lock files
/// skipped), sorted so the summary's order does not depend on the file system. A path that does
/// not exist is kept: flying it reports it. [`collect`] also returns what a walk skipped.
pub fn collect_inputs(paths: &[PathBuf]) -> Vec<PathBuf> {
    collect(paths).files
}

/// What a batch flies, and what its walks left out and why.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Collected {
    /// The files to fly, in order.
    pub files: Vec<PathBuf>,
    /// Entries a walk did not take that a user may have meant (an unreadable folder or link, a
    /// special file named like a workbook, a .json/.toml that is not a deck), each with the
    /// reason; the CLI prints one note per entry.
    pub skipped: Vec<Skipped>,
}

/// One entry a walk left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The entry.
    pub path: PathBuf,
    /// Why, e.g. "cannot read the folder: Permission denied (os error 13)".
    pub reason: String,
}

/// As [`collect_inputs`], with the entries the walks skipped. A walk follows a symbolic link to
/// a folder once (folders are told apart by device and inode, so a link loop is walked once),
/// takes only regular files (a FIFO would block the batch), and takes a .json or .toml file
/// only when it holds a deck (its top level has a deck's `stages` or `phases`): an
/// uncertainty model or a data file beside the decks is skipped with a note. A file named on
/// the command line is always flown.
pub fn collect(paths: &[PathBuf]) -> Collected {
    let mut out = Collected::default();
    let mut visited = Visited::default();
    for p in paths {
        if p.is_dir() {
            let mut found = Vec::new();
            walk(p, &mut found, &mut out.skipped, &mut visited);
            found.sort();
            out.files.extend(found);
        } else {
            out.files.push(p.clone());
        }
    }
    out
}

/// The folders a batch has walked, by identity.
#[derive(Default)]
struct Visited(std::collections::HashSet<(u64, u64)>, Vec<PathBuf>);

impl Visited {
    /// Whether `dir` is new (and now visited).
    fn first_visit(&mut self, dir: &Path) -> bool {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            if let Ok(m) = std::fs::metadata(dir) {
                return self.0.insert((m.dev(), m.ino()));
            }
        }
        match dir.canonicalize() {
            Ok(c) if self.1.contains(&c) => false,
            Ok(c) => {
                self.1.push(c);
                true
            }
            Err(_) => true,
        }
    }
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>, skipped: &mut Vec<Skipped>, visited: &mut Visited) {
    if !visited.first_visit(dir) {
        return;
    }
    let mut skip = |path: PathBuf, reason: String| skipped.push(Skipped { path, reason });
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => {
            skip(dir.to_path_buf(), format!("cannot read the folder: {e}"));
            return;
        }
    };
    let mut subdirs = Vec::new();
    for entry in entries {
        let entry = match entry {
            Ok(entry) => entry,
            Err(e) => {
                skip(
                    dir.to_path_buf(),
                    format!("cannot read an entry of the folder: {e}"),
                );
                continue;
            }
        };
        let path = entry.path();
        // A link is followed to what it names; a dangling or looping link cannot be.
        let meta = match std::fs::metadata(&path) {
            Ok(m) => m,
            Err(e) => {
                skip(path, format!("cannot read it: {e}"));
                continue;
            }
        };
        if meta.is_dir() {
            subdirs.push(path);
        } else if !meta.is_file() {
            if has_input_extension(&path) {
                skip(
                    path,
                    "not a regular file (a FIFO, socket or device): name a file".to_string(),
                );
            }
        } else if is_input(&path) {
            match not_a_deck(&path) {
                Some(reason) => skip(path, reason),
                None => out.push(path),
            }
        }
    }
    for sub in subdirs {
        walk(&sub, out, skipped, visited);
    }
}

/// A deck is far smaller than this; a larger .json/.toml is flown and its size reported there.
const DECK_SNIFF_LIMIT: u64 = 64 << 20;

/// Why a .json or .toml file found by a walk is not a deck, or `None` when it is one (or is not
/// a .json/.toml, or is too large to look into here). A file that does not parse is taken, so
/// the batch reports its error: it may be a deck with a typo.
fn not_a_deck(path: &Path) -> Option<String> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    if ext != "json" && ext != "toml" {
        return None;
    }
    if std::fs::metadata(path).ok()?.len() > DECK_SNIFF_LIMIT {
        return None;
    }
    let text = std::fs::read_to_string(path).ok()?;
    let keys: Vec<String> = if ext == "json" {
        match serde_json::from_str::<serde_json::Value>(&text).ok()? {
            serde_json::Value::Object(o) => o.keys().cloned().collect(),
            _ => return Some("not a deck: its top level is not an object".to_string()),
        }
    } else {
        toml::from_str::<toml::Table>(&text)
            .ok()?
            .keys()
            .cloned()
            .collect()
    };
    if keys.iter().any(|k| DECK_KEYS.contains(&k.as_str())) {
        return None;
    }
    let shown: Vec<&str> = keys.iter().take(5).map(String::as_str).collect();
    Some(format!(
        "not a deck (its top level has {}, no \"stages\" or \"phases\"); name it on the \
         command line to fly it anyway",
        if shown.is_empty() {
            "no keys".to_string()
        } else {
            shown.join(", ")
        }
    ))
}

/// The top-level keys that make a JSON/TOML file a deck (`Deck`'s stages and phases).
const DECK_KEYS: [&str; 2] = ["stages", "phases"];

fn has_input_extension(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| INPUT_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
}

fn is_input(path: &Path) -> bool {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    has_input_extension(path)
        && !name.starts_with("~$")
        && !OUTPUT_SUFFIXES.iter().any(|s| name.ends_with(s))
        && !is_our_result(path)
}

/// A result skyaero wrote under a name of the user's choosing (a summary saved into the folder
/// being batched, `run -o`, a shard): a batch never flies it, and a re-run may replace it.
fn is_our_result(path: &Path) -> bool {
    crate::outputs::Format::of(path).is_some_and(|f| crate::outputs::is_skyaero_result(path, f))
}

/// Read and fly one file exactly as `run` does (the wind runs its selector asks for, the
/// predicted impact point); `after` sees the run of a file that flew (to write its output
/// workbook) and may turn it into a failure.
pub fn fly_file<E: std::error::Error + 'static>(
    path: &Path,
    after: impl FnOnce(&Run) -> Result<(), E>,
) -> BatchRow {
    fly_file_with_labels(path, &LabelMap::default(), after)
}

/// [`fly_file`] with a user's label map placing the inputs it names in every workbook (a deck
/// file has no labels: the map does not apply to it).
pub fn fly_file_with_labels<E: std::error::Error + 'static>(
    path: &Path,
    map: &LabelMap,
    after: impl FnOnce(&Run) -> Result<(), E>,
) -> BatchRow {
    let file = path.display().to_string();
    let prepared = match read_deck_file_with_labels(path, map).and_then(|r| r.prepare()) {
        Ok(p) => p,
        Err(e) => return BatchRow::failed(file, crate::message::with_causes(&e)),
    };
    match prepared.fly(Fidelity::Full) {
        Ok(run) => match after(&run) {
            Ok(()) => BatchRow::flown(file, &run),
            Err(e) => BatchRow::failed(file, crate::message::with_causes(&e)),
        },
        Err(e) => BatchRow::failed(
            file,
            format!("cannot fly: {}", crate::message::with_causes(&e)),
        ),
    }
}

/// The summary as CSV, one row per file, under [`SUMMARY_COLUMNS`].
pub fn summary_csv(rows: &[BatchRow]) -> Result<String, csv::Error> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(SUMMARY_COLUMNS)?;
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Columns of the summary (sheet, CSV and the keys of each JSON row), with units; kept with the
/// other report vocabularies, so the output policy recognises a summary without this module.
pub use crate::report::BATCH_SUMMARY_COLUMNS as SUMMARY_COLUMNS;

/// The summary as a `Batch` sheet, marked as a result so a re-run replaces it.
pub fn summary_workbook(rows: &[BatchRow]) -> Result<Workbook, XlsxError> {
    let mut wb = Workbook::new();
    wb.set_properties(&result_properties(ResultKind::Batch));
    let ws = wb.add_worksheet();
    ws.set_name("Batch")?;
    let bold = Format::new().set_bold();
    let number = Format::new().set_num_format("#,##0.000");
    for (c, h) in SUMMARY_COLUMNS.iter().enumerate() {
        ws.write_string_with_format(0, c as u16, *h, &bold)?;
    }
    let count = Format::new().set_num_format("0");
    let last = SUMMARY_COLUMNS.len() as u16 - 1;
    for (i, r) in rows.iter().enumerate() {
        let row = i as u32 + 1;
        ws.write_string(row, 0, &r.file)?;
        ws.write_string(row, 1, r.status)?;
        ws.write_string(row, 2, r.wind.unwrap_or(""))?;
        let values = r.numbers();
        let n = values.len();
        for (k, v) in values.into_iter().enumerate() {
            if let Some(v) = v.filter(|v| v.is_finite()) {
                let f = if k + 1 == n { &count } else { &number };
                ws.write_number_with_format(row, k as u16 + 3, v, f)?;
            }
        }
        ws.write_string(row, last, &r.error)?;
    }
    ws.set_column_width(0, 40)?;
    ws.set_column_width(last, 80)?;
    for c in 2..last {
        ws.set_column_width(c, 16)?;
    }
    ws.set_freeze_panes(1, 0)?;
    // One page wide, landscape, the header on every page: a summary printed four pages wide
    // split each file's row from its figures.
    crate::workbook::print::whole_sheet(ws, true, Some((0, 0)))?;
    Ok(wb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walking_skips_our_outputs_and_lock_files() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("sub")).unwrap();
        for name in [
            "a.xlsx",
            "a.skyaero.xlsx",
            "~$a.xlsx",
            "b.JSON",
            "notes.txt",
            "sub/c.ods",
            "x.dispersion.xlsx",
        ] {
            std::fs::write(d.join(name), b"").unwrap();
        }
        let found = collect_inputs(&[d.to_path_buf()]);
        let names: Vec<String> = found
            .iter()
            .map(|p| p.strip_prefix(d).unwrap().display().to_string())
            .collect();
        assert_eq!(names, ["a.xlsx", "b.JSON", "sub/c.ods"]);
    }

    #[test]
    fn walking_skips_our_results_under_any_name_but_keeps_the_users_files() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let rows = vec![fly_file(&d.join("missing.json"), |_| {
            Ok::<(), std::convert::Infallible>(())
        })];
        summary_workbook(&rows)
            .unwrap()
            .save(d.join("my-summary.xlsx"))
            .unwrap();
        std::fs::write(d.join("rows.json"), serde_json::to_vec(&rows).unwrap()).unwrap();
        let deck = crate::deck::example::manual_single_stage();
        std::fs::write(d.join("deck.json"), deck.to_json()).unwrap();
        let mut plain = Workbook::new();
        plain.add_worksheet();
        plain.save(d.join("plain.xlsx")).unwrap();
        let found = collect_inputs(&[d.to_path_buf()]);
        assert_eq!(found, [d.join("deck.json"), d.join("plain.xlsx")]);
    }

    #[test]
    fn the_summary_csv_has_its_columns_even_without_rows() {
        let text = summary_csv(&[]).unwrap();
        assert_eq!(text.trim_end(), SUMMARY_COLUMNS.join(","));
        let row = fly_file(Path::new("missing.json"), |_| {
            Ok::<(), std::convert::Infallible>(())
        });
        let text = summary_csv(&[row]).unwrap();
        assert_eq!(
            text.lines().next(),
            Some(SUMMARY_COLUMNS.join(",").as_str())
        );
        assert_eq!(text.lines().count(), 2);
    }

    #[test]
    fn a_file_that_is_no_workbook_is_a_failed_row() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("broken.xlsx");
        std::fs::write(&p, b"not a zip").unwrap();
        let row = fly_file(&p, |_| Ok::<(), std::convert::Infallible>(()));
        assert_eq!(row.status, "failed");
        assert!(row.error.contains("broken.xlsx"), "{}", row.error);
        assert!(row.apogee_msl_ft.is_none());
    }
}
