//! The reader: a deck from a SKYAERO workbook (.xlsx, .xlsm, .xls, .ods, read with calamine) or a
//! deck file (.json, .toml). Workbooks differ by SKYAERO version and by hand edits (model §12),
//! so every input is found by its label (`templates/layout.toml`), never by a fixed cell:
//!
//! * the input sheet is the one named "Input" (any case or spacing), else the sheet carrying
//!   the most known labels;
//! * a label matches when it normalises equal to the manual's text or an alternative (case,
//!   spacing, punctuation, unit suffixes, subscripts and Greek letters do not matter, see
//!   [`super::layout::Normalise::label`]);
//! * a value is the cell under the "Value" header of the label's block, or else the first
//!   non-empty cell right of the label (a units text there means the value is blank);
//! * a table is found by its header row and read down to the first empty row; stage blocks are
//!   told apart by the nearest "Stage N" heading above and left of a label or table;
//! * numbers may be stored as text ("12.5", " 12 "); text with a comma ("1,898") is rejected as
//!   ambiguous (thousands separator or decimal comma); booleans are Excel booleans or
//!   TRUE/FALSE text in any case; FALSE (or a blank) means "not given" for deployment times.
//!
//! Every value found records its cell in `deck.origins`, every computed (white) cell the
//! workbook carries goes to `deck.cached` for the engine to cross-check, every missing or
//! mistyped input is reported (all of them, with sheet, cell, label, what was found and what was
//! expected), and then the deck is validated. No file makes the reader panic.

use super::cell::{boolean, classify, number, number_text, shown, Cell};
use super::layout::{layout, CellRef, Class, Column, Kind, Layout, Row, Table};
use super::open::{find_sheet, guarded, open_workbook, OpenError};
use crate::deck::{Deck, DeckError, PhaseId, PHASE_COUNT};
use crate::label::squash;
use calamine::{Data, Range, Reader, Sheets, Xlsx, XlsxError};
use serde_json::{Map, Value as Json};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt;
use std::io::{Read, Seek};
use std::path::Path;
use std::sync::Arc;

/// One input found in a workbook, for the user to check what was read.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundInput {
    /// Deck field path, e.g. `initial.altitude_ft`, `stages[0].thrust`, `cached.<name>`.
    pub key: String,
    /// The label as the workbook spells it.
    pub label: String,
    /// Where the value is, e.g. `Input!C12`.
    pub cell: String,
    /// The value as read.
    pub value: String,
}

/// A deck and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadResult {
    /// The validated deck, with origins and cached white cells.
    pub deck: Deck,
    /// Every input found (empty for JSON and TOML decks).
    pub found: Vec<FoundInput>,
    /// What the user should know: repeated labels, ignored stage blocks, unreadable white cells.
    pub warnings: Vec<String>,
}

/// One missing or mistyped input.
#[derive(Debug, Clone, PartialEq)]
pub struct InputProblem {
    /// Deck field path.
    pub key: String,
    /// Sheet name.
    pub sheet: String,
    /// The cell, when the label was found.
    pub cell: Option<String>,
    /// The label found, or the labels searched for.
    pub label: String,
    /// What was found and what was expected.
    pub message: String,
}

impl fmt::Display for InputProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.cell {
            Some(cell) => write!(
                f,
                "{}!{} ({}): {}",
                self.sheet, cell, self.label, self.message
            ),
            None => write!(f, "{}: {}: {}", self.sheet, self.label, self.message),
        }
    }
}

/// Why no deck could be read. Every variant names the file; the sources are kept.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The extension names no format the reader knows.
    #[error(
        "{path}: unknown file type: expected a workbook (.xlsx, .xlsm, .xls, .ods) or a deck \
         (.json, .toml)"
    )]
    UnknownFileType {
        /// The file.
        path: String,
    },
    /// The workbook could not be opened or its sheets loaded.
    #[error(transparent)]
    Workbook(#[from] OpenError),
    /// A JSON or TOML deck file could not be read or parsed.
    #[error("{path}: cannot read it as a deck")]
    DeckFile {
        /// The file.
        path: String,
        /// The I/O or syntax error.
        #[source]
        source: Arc<dyn std::error::Error + Send + Sync>,
    },
    /// No sheet looks like SKYAERO's input sheet.
    #[error(
        "{path}: no input sheet: no sheet is named \"Input\" and none carries SKYAERO's input \
         labels (sheets: {sheets})"
    )]
    NoInputSheet {
        /// The file.
        path: String,
        /// The sheets it has.
        sheets: String,
    },
    /// Inputs are missing or mistyped.
    #[error("{path}: {} input problem(s):{}", .problems.len(), render(.problems))]
    Inputs {
        /// The file.
        path: String,
        /// Every problem found.
        problems: Vec<InputProblem>,
    },
    /// The deck was read but is invalid; the issues name their cells.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: String,
        /// The validation issues.
        source: DeckError,
    },
}

fn render(problems: &[InputProblem]) -> String {
    problems.iter().map(|p| format!("\n  {p}")).collect()
}

/// Read a deck from a workbook (.xlsx, .xlsm, .xls, .ods) or a deck file (.json, .toml).
pub fn read_deck_file(path: &Path) -> Result<ReadResult, ReadError> {
    let shown = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "xlsx" | "xlsm" | "xls" | "ods" => read_workbook_file(path, &shown),
        "json" | "toml" => read_deck_text(path, &shown, &ext),
        _ => Err(ReadError::UnknownFileType { path: shown }),
    }
}

/// A JSON or TOML deck, validated.
fn read_deck_text(path: &Path, shown: &str, ext: &str) -> Result<ReadResult, ReadError> {
    let unreadable = |source: Arc<dyn std::error::Error + Send + Sync>| ReadError::DeckFile {
        path: shown.to_string(),
        source,
    };
    let text = std::fs::read_to_string(path).map_err(|e| unreadable(Arc::new(e)))?;
    let deck = if ext == "json" {
        Deck::from_json(&text).map_err(|e| unreadable(Arc::new(e)))?
    } else {
        Deck::from_toml(&text).map_err(|e| unreadable(Arc::new(e)))?
    };
    validated(shown, deck, Vec::new(), Vec::new())
}

fn validated(
    path: &str,
    deck: Deck,
    found: Vec<FoundInput>,
    warnings: Vec<String>,
) -> Result<ReadResult, ReadError> {
    deck.validate().map_err(|source| ReadError::Invalid {
        path: path.to_string(),
        source,
    })?;
    Ok(ReadResult {
        deck,
        found,
        warnings,
    })
}

/// A workbook: find the input sheet, read it, validate.
fn read_workbook_file(path: &Path, shown: &str) -> Result<ReadResult, ReadError> {
    // calamine parses untrusted bytes; should it ever panic on a corrupted file, the user still
    // gets an error naming the file rather than a crash.
    let grid = guarded(path, || input_sheet(path, shown))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let sheet = SheetReader::new(layout(), &grid);
    let (deck, found, warnings) = sheet.read(&stem).map_err(|problems| ReadError::Inputs {
        path: shown.to_string(),
        problems,
    })?;
    validated(shown, deck, found, warnings)
}

/// The sheet named "Input" (any case or spacing), else the one with the most known labels
/// (sheets that cannot be loaded, such as chart sheets, count none).
fn input_sheet(path: &Path, shown: &str) -> Result<Grid, ReadError> {
    let mut wb = open_workbook(path)?;
    let l = layout();
    let names = wb.sheet_names();
    if let Some(name) = find_sheet(&names, &l.sheet) {
        return load_grid(&mut wb, name).map_err(|e| OpenError::sheet(path, name, e).into());
    }
    let labels = known_labels(l);
    let mut best: Option<(usize, Grid)> = None;
    for name in &names {
        let Ok(grid) = load_grid(&mut wb, name) else {
            continue;
        };
        let score = grid.count_labels(l, &labels);
        if score > 0 && best.as_ref().is_none_or(|(s, _)| score > *s) {
            best = Some((score, grid));
        }
    }
    best.map(|(_, g)| g).ok_or_else(|| ReadError::NoInputSheet {
        path: shown.to_string(),
        sheets: names.join(", "),
    })
}

/// One sheet's cells. An .xlsx/.xlsm sheet is streamed cell by cell, so a file with two cells
/// at opposite corners of the sheet costs two cells, not calamine's dense 17-billion-cell range;
/// the other formats come as calamine ranges.
fn load_grid<RS: Read + Seek>(wb: &mut Sheets<RS>, name: &str) -> Result<Grid, calamine::Error> {
    match wb {
        Sheets::Xlsx(x) => xlsx_grid(x, name).map_err(calamine::Error::Xlsx),
        other => other
            .worksheet_range(name)
            .map(|range| Grid::from_range(name, &range)),
    }
}

fn xlsx_grid<RS: Read + Seek>(x: &mut Xlsx<RS>, name: &str) -> Result<Grid, XlsxError> {
    let mut reader = x.worksheet_cells_reader(name)?;
    let mut grid = Grid::empty(name);
    while let Some(cell) = reader.next_cell()? {
        let (row, col) = cell.get_position();
        grid.insert(row, col, Data::from(cell.get_value().clone()));
    }
    Ok(grid)
}

/// Every label variant of every row, normalised.
fn known_labels(l: &Layout) -> HashSet<String> {
    l.all_rows()
        .flat_map(|r| r.labels().map(|t| l.normalise(t)))
        .collect()
}

/// The non-empty cells of one sheet at their absolute positions.
#[derive(Debug, Clone)]
struct Grid {
    name: String,
    cells: BTreeMap<CellRef, Data>,
    last_row: u32,
}

impl Grid {
    /// The cells of a calamine range. calamine 0.32 mis-sizes the blank rows of an ODS sheet
    /// whose first columns are empty (each blank row gets the leading empty columns again, which
    /// shifts every later row); a range whose cell count does not match its size is decoded
    /// with that in mind.
    fn from_range(name: &str, range: &Range<Data>) -> Grid {
        let (height, width) = range.get_size();
        let start = range.start().unwrap_or((0, 0));
        let flat: Vec<&Data> = range.cells().map(|(_, _, d)| d).collect();
        let rows = if flat.len() == height * width {
            flat.chunks(width.max(1)).map(<[&Data]>::to_vec).collect()
        } else {
            let leading = usize::try_from(start.1).unwrap_or(0);
            decode_padded_rows(&flat, width, leading)
                .unwrap_or_else(|| flat.chunks(width.max(1)).map(<[&Data]>::to_vec).collect())
        };
        let mut grid = Grid::empty(name);
        for (r, row) in rows.iter().enumerate() {
            for (c, d) in row.iter().enumerate() {
                let row = u32::try_from(r).ok().and_then(|r| r.checked_add(start.0));
                let col = u32::try_from(c).ok().and_then(|c| c.checked_add(start.1));
                if let (Some(row), Some(col)) = (row, col) {
                    grid.insert(row, col, (*d).clone());
                }
            }
        }
        grid
    }

    fn empty(name: &str) -> Grid {
        Grid {
            name: name.to_string(),
            cells: BTreeMap::new(),
            last_row: 0,
        }
    }

    /// Keep a non-empty cell (columns beyond what a sheet can have are dropped).
    fn insert(&mut self, row: u32, col: u32, d: Data) {
        if matches!(d, Data::Empty) {
            return;
        }
        if let Ok(col) = u16::try_from(col) {
            self.cells.insert(CellRef::new(row, col), d);
            self.last_row = self.last_row.max(row);
        }
    }

    fn get(&self, at: CellRef) -> &Data {
        self.cells.get(&at).unwrap_or(&Data::Empty)
    }

    fn is_blank(&self, at: CellRef) -> bool {
        matches!(classify(self.get(at)), Cell::Blank)
    }

    fn text(&self, at: CellRef) -> Option<&str> {
        match self.get(at) {
            Data::String(s) if !s.trim().is_empty() => Some(s.trim()),
            _ => None,
        }
    }

    /// How many distinct known labels the sheet carries.
    fn count_labels(&self, l: &Layout, labels: &HashSet<String>) -> usize {
        let found: HashSet<String> = self
            .cells
            .values()
            .filter_map(|d| match d {
                Data::String(s) => Some(l.normalise(s)),
                _ => None,
            })
            .filter(|n| labels.contains(n))
            .collect();
        found.len()
    }
}

/// Rows of width `width` from the flat cells of calamine's mis-sized ODS range: a row whose
/// first `width` cells are all empty can only be one of the padded blank rows (a data row has a
/// non-empty cell within its width), so it spans `width + leading` cells. `None` when the
/// cells do not decode that way.
fn decode_padded_rows<'d>(
    flat: &[&'d Data],
    width: usize,
    leading: usize,
) -> Option<Vec<Vec<&'d Data>>> {
    if width == 0 || leading == 0 {
        return None;
    }
    let mut rows = Vec::new();
    let mut i = 0;
    while i < flat.len() {
        let row = flat.get(i..i + width)?;
        if row.iter().all(|d| matches!(d, Data::Empty)) {
            i += width + leading;
            rows.push(vec![&Data::Empty; width]);
        } else {
            i += width;
            rows.push(row.to_vec());
        }
    }
    (i == flat.len()).then_some(rows)
}

/// What a row's value should be, for messages.
fn expected(r: &Row) -> String {
    let units = if r.units.is_empty() {
        String::new()
    } else {
        format!(" ({})", r.units)
    };
    match r.kind {
        Kind::Number => format!("a number{units}"),
        Kind::Bool => "TRUE or FALSE".into(),
        Kind::NumberOrFalse => format!("a number{units} or FALSE"),
        Kind::Text => "text".into(),
        Kind::WindSelector => "TRUE (in-plane), FALSE (cross-wind), none or both".into(),
        Kind::Choice => format!("one of {}", r.choices.join(", ")),
    }
}

/// A scalar's value as deck JSON; `Ok(None)` means "not given" (the deck's default applies).
fn parse_value(r: &Row, cell: &Cell, warnings: &mut Vec<String>) -> Result<Option<Json>, String> {
    let want = expected(r);
    match r.kind {
        Kind::Number => match number(cell, &want)? {
            Some(v) => Ok(Some(Json::from(v))),
            None => Err(format!("found a blank cell, expected {want}")),
        },
        Kind::Bool => match boolean(cell)? {
            Some(b) => Ok(Some(Json::Bool(b))),
            None => Err(format!("found a blank cell, expected {want}")),
        },
        Kind::NumberOrFalse => match cell {
            Cell::Bool(false) => Ok(None),
            Cell::Text(t) if squash(t) == "false" => Ok(None),
            _ => Ok(number(cell, &want)?.map(Json::from)),
        },
        Kind::Text => Ok(Some(Json::String(match cell {
            Cell::Blank => String::new(),
            Cell::Number(v) => v.to_string(),
            Cell::Bool(b) => if *b { "TRUE" } else { "FALSE" }.to_string(),
            Cell::Text(t) => t.to_string(),
            Cell::Error(e) => return Err(format!("found the Excel error {e}, expected text")),
        }))),
        Kind::WindSelector => wind_selector(cell, warnings).map(|s| Some(Json::from(s))),
        Kind::Choice => choice(r, cell).map(|s| Some(Json::from(s))),
    }
}

/// TRUE: in-plane, FALSE: cross-wind, none: no wind (manual Figure 3a).
fn wind_selector(cell: &Cell, warnings: &mut Vec<String>) -> Result<&'static str, String> {
    let word = match cell {
        Cell::Bool(true) => "true".to_string(),
        Cell::Bool(false) => "false".to_string(),
        Cell::Text(t) => squash(t),
        Cell::Blank => {
            warnings.push("the wind selector is blank: read as none (no wind)".into());
            return Ok("none");
        }
        other => {
            return Err(format!(
                "found {}, expected TRUE (in-plane), FALSE (cross-wind), none or both",
                shown(other)
            ))
        }
    };
    match word.as_str() {
        "true" | "inplane" => Ok("in_plane"),
        "false" | "crosswind" | "crossplane" => Ok("cross_plane"),
        "none" | "nowind" => Ok("none"),
        "both" | "inplaneandcross" => Ok("both"),
        _ => Err(format!(
            "found {}, expected TRUE (in-plane), FALSE (cross-wind), none or both",
            shown(cell)
        )),
    }
}

/// One of a row's choices, compared like labels ("Two-Layer" = "two_layer").
fn choice(r: &Row, cell: &Cell) -> Result<String, String> {
    let word = match cell {
        Cell::Text(t) => squash(t),
        other => return Err(format!("found {}, expected {}", shown(other), expected(r))),
    };
    r.choices
        .iter()
        .find(|c| squash(c) == word)
        .cloned()
        .ok_or_else(|| format!("found {}, expected {}", shown(cell), expected(r)))
}

/// Insert `v` at a dotted path, creating objects on the way.
fn set_path(root: &mut Map<String, Json>, path: &str, v: Json) {
    let mut node = root;
    let mut parts = path.split('.').peekable();
    while let Some(part) = parts.next() {
        if parts.peek().is_none() {
            node.insert(part.to_string(), v);
            return;
        }
        let entry = node
            .entry(part.to_string())
            .or_insert_with(|| Json::Object(Map::new()));
        if !entry.is_object() {
            *entry = Json::Object(Map::new());
        }
        match entry {
            Json::Object(m) => node = m,
            _ => return,
        }
    }
}

/// A value for messages and the found list.
fn display(v: Option<&Json>) -> String {
    match v {
        None | Some(Json::Null) => "FALSE".into(),
        Some(Json::String(s)) => s.clone(),
        Some(Json::Bool(b)) => if *b { "TRUE" } else { "FALSE" }.into(),
        Some(other) => other.to_string(),
    }
}

/// A label found on the sheet.
#[derive(Debug, Clone, Copy)]
struct Hit<'g> {
    at: CellRef,
    text: &'g str,
}

/// A table's header row found on the sheet: the anchor cell and its columns' absolute indices.
#[derive(Debug, Clone)]
struct TableHit {
    anchor: CellRef,
    columns: HashMap<String, u16>,
}

/// The stage blocks' labels and tables, each given to its stage.
#[derive(Default)]
struct StageHits<'g> {
    /// (stage 1..=3, row key) → label hits.
    rows: HashMap<(usize, String), Vec<Hit<'g>>>,
    /// (stage, table key) → header rows.
    tables: HashMap<(usize, String), Vec<CellRef>>,
}

/// Reads one sheet against the layout.
struct SheetReader<'a> {
    layout: &'a Layout,
    grid: &'a Grid,
    /// Normalised text of every text cell → its cells, row-major.
    by_text: HashMap<String, Vec<CellRef>>,
    labels: HashSet<String>,
    headings: Vec<(CellRef, usize)>,
}

/// What one stage block or the whole sheet produced.
#[derive(Default)]
struct Collected {
    json: Map<String, Json>,
    origins: BTreeMap<String, String>,
    /// Key → value cell and label text, for problems found after reading.
    cells: HashMap<String, (CellRef, String)>,
    found: Vec<FoundInput>,
    problems: Vec<InputProblem>,
    warnings: Vec<String>,
}

impl Collected {
    fn absorb(&mut self, other: Collected) {
        self.origins.extend(other.origins);
        self.found.extend(other.found);
        self.problems.extend(other.problems);
        self.warnings.extend(other.warnings);
    }
}

type Output = (Deck, Vec<FoundInput>, Vec<String>);

impl<'a> SheetReader<'a> {
    fn new(layout: &'a Layout, grid: &'a Grid) -> SheetReader<'a> {
        let mut by_text: HashMap<String, Vec<CellRef>> = HashMap::new();
        let mut headings = Vec::new();
        for (at, d) in &grid.cells {
            if let Data::String(s) = d {
                by_text.entry(layout.normalise(s)).or_default().push(*at);
                if let Some(n) = stage_heading(s) {
                    headings.push((*at, n));
                }
            }
        }
        SheetReader {
            layout,
            grid,
            by_text,
            labels: known_labels(layout),
            headings,
        }
    }

    /// The whole sheet: scalars, cached white cells, phases, wind, stages; then the deck.
    fn read(&self, default_title: &str) -> Result<Output, Vec<InputProblem>> {
        let mut c = Collected::default();
        let mut cached = BTreeMap::new();
        for r in &self.layout.rows {
            if r.class == Class::Input {
                self.read_row(r, &mut c);
            } else if let Some(name) = r.key.strip_prefix("cached.") {
                self.read_cached(r, name, &mut c, &mut cached);
            } else if r.key.starts_with("constant.") {
                self.check_constant(r, &mut c);
            }
        }
        self.check_triggers(&mut c);
        let flown = self.read_phases(&mut c);
        self.read_wind(&mut c);
        self.read_stages(flown, &mut c);
        if !c.json.contains_key("title") {
            c.json.insert("title".into(), Json::from(default_title));
        }
        if !c.problems.is_empty() {
            return Err(c.problems);
        }
        let mut deck: Deck = serde_json::from_value(Json::Object(c.json)).map_err(|e| {
            vec![InputProblem {
                key: String::new(),
                sheet: self.grid.name.clone(),
                cell: None,
                label: "the layout".into(),
                message: format!("the inputs read do not form a deck ({e}); this is a skyaero bug"),
            }]
        })?;
        deck.origins = c.origins;
        deck.cached = cached;
        Ok((deck, c.found, c.warnings))
    }

    /// A deployment trigger at a descent altitude needs its altitude; other triggers ignore one
    /// (model §7, the skyaero extension rows).
    fn check_triggers(&self, c: &mut Collected) {
        for name in ["drogue_trigger", "main_trigger"] {
            let at_key = format!("chutes.{name}.at");
            let altitude_key = format!("chutes.{name}.altitude_agl_ft");
            let Some(Json::Object(t)) = c.json.get_mut("chutes").and_then(|ch| ch.get_mut(name))
            else {
                continue;
            };
            let at = t
                .get("at")
                .and_then(Json::as_str)
                .unwrap_or("schedule")
                .to_string();
            let has_altitude = t.contains_key("altitude_agl_ft");
            if at == "descent_altitude" && !has_altitude {
                let (cell, label) = c.cells.get(&at_key).cloned().unwrap_or_default();
                c.problems.push(
                    self.problem(
                        &altitude_key,
                        Some(cell),
                        &label,
                        "descent_altitude needs a trigger altitude (AGL, ft) in its altitude row"
                            .into(),
                    ),
                );
            } else if at != "descent_altitude" && has_altitude {
                t.remove("altitude_agl_ft");
                let (cell, label) = c.cells.get(&altitude_key).cloned().unwrap_or_default();
                c.warnings.push(format!(
                    "{} ({label}): a trigger altitude is given but the trigger is {at}; it is \
                     ignored",
                    self.cell_name(cell)
                ));
            }
        }
    }

    /// "Input!C12".
    fn cell_name(&self, at: CellRef) -> String {
        format!("{}!{}", self.grid.name, at)
    }

    fn problem(
        &self,
        key: &str,
        at: Option<CellRef>,
        label: &str,
        message: String,
    ) -> InputProblem {
        InputProblem {
            key: key.to_string(),
            sheet: self.grid.name.clone(),
            cell: at.map(|a| a.to_string()),
            label: label.to_string(),
            message,
        }
    }

    /// The cells whose text matches a label or one of its alternatives, the first variant found.
    fn find_label<'s>(&'s self, variants: impl Iterator<Item = &'s str>) -> Vec<Hit<'a>> {
        for v in variants {
            if let Some(cells) = self.by_text.get(&self.layout.normalise(v)) {
                return cells
                    .iter()
                    .filter_map(|at| self.grid.text(*at).map(|text| Hit { at: *at, text }))
                    .collect();
            }
        }
        Vec::new()
    }

    /// One scalar input outside the stage blocks: find its label, then read it.
    fn read_row(&self, r: &Row, c: &mut Collected) {
        let hits = self.find_label(r.labels());
        self.read_row_at(r, &hits, r.key.clone(), c);
    }

    /// One scalar input at its label hits: parse, record. `key` is the full deck path.
    fn read_row_at(&self, r: &Row, hits: &[Hit], key: String, c: &mut Collected) {
        let Some(hit) = hits.first() else {
            if r.is_required_input() {
                c.problems
                    .push(self.problem(&key, None, &searched(r), self.missing(r)));
            }
            return;
        };
        if hits.len() > 1 {
            let all: Vec<String> = hits.iter().map(|h| h.at.to_string()).collect();
            c.warnings.push(format!(
                "{}: the label {:?} appears in {}; {} is used",
                self.grid.name,
                hit.text,
                all.join(", "),
                hit.at
            ));
        }
        let at = self.value_cell(hit.at, &r.units);
        match parse_value(r, &classify(self.grid.get(at)), &mut c.warnings) {
            Ok(v) => self.record(r, &key, hit, at, v, c),
            Err(m) => c.problems.push(self.problem(&key, Some(at), hit.text, m)),
        }
    }

    fn missing(&self, r: &Row) -> String {
        format!(
            "not found: expected {} in the cell right of it (or under the block's \"Value\" \
             header)",
            expected(r)
        )
    }

    /// A value read: into the JSON (at the row key, relative to a stage object), origins, found.
    fn record(
        &self,
        r: &Row,
        key: &str,
        hit: &Hit,
        at: CellRef,
        v: Option<Json>,
        c: &mut Collected,
    ) {
        c.origins.insert(
            key.to_string(),
            format!("{} ({})", self.cell_name(at), hit.text),
        );
        c.cells.insert(key.to_string(), (at, hit.text.to_string()));
        c.found.push(FoundInput {
            key: key.to_string(),
            label: hit.text.to_string(),
            cell: self.cell_name(at),
            value: display(v.as_ref()),
        });
        if let Some(v) = v {
            set_path(&mut c.json, &r.key, v);
        }
    }

    /// A white cell the workbook carries: into `cached` when it holds a number.
    fn read_cached(
        &self,
        r: &Row,
        name: &str,
        c: &mut Collected,
        cached: &mut BTreeMap<String, f64>,
    ) {
        let Some(hit) = self.find_label(r.labels()).first().copied() else {
            return;
        };
        let at = self.value_cell(hit.at, &r.units);
        let cell = classify(self.grid.get(at));
        match number(&cell, "a number") {
            Ok(None) => {}
            Ok(Some(v)) => {
                cached.insert(name.to_string(), v);
                let key = format!("cached.{name}");
                c.origins.insert(
                    key.clone(),
                    format!("{} ({})", self.cell_name(at), hit.text),
                );
                c.found.push(FoundInput {
                    key,
                    label: hit.text.to_string(),
                    cell: self.cell_name(at),
                    value: v.to_string(),
                });
            }
            Err(_) => c.warnings.push(format!(
                "{} ({}): the computed cell shows {}; not cross-checked",
                self.cell_name(at),
                hit.text,
                shown(&cell)
            )),
        }
    }

    /// A physical constant (magenta, manual Figure 2) that a workbook carries with another value
    /// is not applied — the physics uses the model's constants — so say so.
    fn check_constant(&self, r: &Row, c: &mut Collected) {
        let Some(ours) = r.value else {
            return;
        };
        let Some(hit) = self.find_label(r.labels()).first().copied() else {
            return;
        };
        let at = self.value_cell(hit.at, &r.units);
        if let Ok(Some(theirs)) = number(&classify(self.grid.get(at)), "a number") {
            if (theirs - ours).abs() > 1e-6 * ours.abs().max(1e-12) {
                c.warnings.push(format!(
                    "{} ({}): the workbook's constant is {theirs} but skyaero's physics uses \
                     {ours}; an edited constant is not applied",
                    self.cell_name(at),
                    hit.text
                ));
            }
        }
    }

    /// Where a label's value is: under the block's "Value" header, else the first non-empty
    /// cell to its right (a units text there means the value is blank: the cell right of the
    /// label).
    fn value_cell(&self, label: CellRef, units: &str) -> CellRef {
        if let Some(col) = self.value_column(label) {
            return CellRef::new(label.row, col);
        }
        let n = &self.layout.normalise;
        for k in 1..=n.value_search_columns {
            let at = label.right(k);
            if self.grid.is_blank(at) {
                continue;
            }
            let is_units = self
                .grid
                .text(at)
                .is_some_and(|t| n.is_unit(t) || (!units.is_empty() && squash(t) == squash(units)));
            return if is_units { label.right(1) } else { at };
        }
        self.value_left_of(label, units).unwrap_or(label.right(1))
    }

    /// Legacy rows put the description right of the value ("dt | 0.05 | s | General
    /// Integration Time Step", manual Figure 7): with nothing to the right of the label, the
    /// nearest number or boolean to its left (over a units text) is the value.
    fn value_left_of(&self, label: CellRef, units: &str) -> Option<CellRef> {
        let n = &self.layout.normalise;
        for k in 1..=n.value_search_columns.min(label.col) {
            let at = CellRef::new(label.row, label.col - k);
            match classify(self.grid.get(at)) {
                Cell::Blank => continue,
                Cell::Number(_) | Cell::Bool(_) => return Some(at),
                Cell::Text(t)
                    if n.is_unit(t) || (!units.is_empty() && squash(t) == squash(units)) =>
                {
                    continue
                }
                Cell::Text(t) if number_text(t, "").is_ok() => return Some(at),
                _ => return None,
            }
        }
        None
    }

    /// The "Value" column of the block a label is in: up the label column over labels and
    /// blanks to a "Parameter(s)" header whose row has a "Value" header to the right.
    fn value_column(&self, label: CellRef) -> Option<u16> {
        let n = &self.layout.normalise;
        let is = |words: &[String], text: &str| {
            let t = self.layout.normalise(text);
            words.iter().any(|w| self.layout.normalise(w) == t)
        };
        let top = label.row.saturating_sub(n.header_search_rows);
        for row in (top..label.row).rev() {
            let at = CellRef::new(row, label.col);
            if self.grid.is_blank(at) {
                continue;
            }
            let text = self.grid.text(at)?;
            if is(&n.parameter, text) {
                return (1..=n.value_search_columns).find_map(|k| {
                    let h = at.right(k);
                    self.grid.text(h).filter(|t| is(&n.value, t)).map(|_| h.col)
                });
            }
            if !self.labels.contains(&self.layout.normalise(text)) {
                return None;
            }
        }
        None
    }

    /// The phase table (manual Figure 6): 13 rows under its header. Returns which stages fly.
    fn read_phases(&self, c: &mut Collected) -> [bool; 3] {
        let t = &self.layout.phases;
        let mut flown = [false; 3];
        let Some(hit) = self.find_tables(t).into_iter().next() else {
            c.problems
                .push(self.problem("phases", None, &table_searched(t), table_missing(t)));
            return flown;
        };
        self.check_phase_numbers(t, &hit, c);
        let rows = self.read_table_rows(t, &hit, "phases", "the phase table", c);
        self.record_table(t, &hit, "phases", rows.len(), c);
        if rows.len() != PHASE_COUNT {
            return flown;
        }
        for (id, row) in PhaseId::all().zip(&rows) {
            let enabled = row.get("enabled").and_then(Json::as_bool).unwrap_or(false);
            if let (true, Some(n)) = (enabled, id.stage()) {
                flown[n - 1] = true;
            }
        }
        c.json.insert(
            "phases".into(),
            Json::Array(rows.into_iter().map(Json::Object).collect()),
        );
        flown
    }

    /// A phase row whose name starts with a number must be that phase ("3 - First Stage ..."):
    /// a deleted or moved row would otherwise shift every phase after it.
    fn check_phase_numbers(&self, t: &Table, hit: &TableHit, c: &mut Collected) {
        let label_col = t
            .columns
            .iter()
            .find(|col| col.class == Class::Label)
            .and_then(|col| hit.columns.get(&col.id));
        let Some(&k) = label_col else {
            return;
        };
        for (i, id) in (0u32..).zip(PhaseId::all()) {
            let at = CellRef::new(hit.anchor.row, k).down(1 + i);
            let Some(text) = self.grid.text(at) else {
                continue;
            };
            let digits: String = text.chars().take_while(char::is_ascii_digit).collect();
            if digits.parse::<u8>().is_ok_and(|n| n != id.0) {
                c.problems.push(self.problem(
                    &format!("phases[{}]", id.index()),
                    Some(at),
                    text,
                    format!("row {} of the phase table must be phase {id}", id.0),
                ));
            }
        }
    }

    /// The wind input table (manual Figure 3b); absent means no profile.
    fn read_wind(&self, c: &mut Collected) {
        let t = &self.layout.wind;
        let Some(hit) = self.find_tables(t).into_iter().next() else {
            return;
        };
        let rows = self.read_table_rows(t, &hit, "wind.profile", "the wind table", c);
        self.record_table(t, &hit, "wind.profile", rows.len(), c);
        let profile = Json::Array(rows.into_iter().map(Json::Object).collect());
        set_path(&mut c.json, "wind.profile", profile);
    }

    /// Every header row of a table on the sheet, with its columns found.
    fn find_tables(&self, t: &Table) -> Vec<TableHit> {
        let Some((_, anchor)) = t.anchor_column() else {
            return Vec::new();
        };
        let mut hits: Vec<CellRef> = anchor
            .headers()
            .filter_map(|h| self.by_text.get(&self.layout.normalise(h)))
            .flatten()
            .copied()
            .collect();
        hits.sort();
        hits.dedup();
        hits.into_iter()
            .map(|at| TableHit {
                anchor: at,
                columns: self.table_columns(t, at),
            })
            .collect()
    }

    /// Each column's header on the anchor's row: the matching cell nearest the anchor.
    fn table_columns(&self, t: &Table, anchor: CellRef) -> HashMap<String, u16> {
        let mut out = HashMap::new();
        for col in t.columns.iter().filter(|c| !c.is_spacer()) {
            let names: HashSet<String> = col.headers().map(|h| self.layout.normalise(h)).collect();
            let best = self
                .grid
                .cells
                .range(CellRef::new(anchor.row, 0)..=CellRef::new(anchor.row, u16::MAX))
                .filter(|(_, d)| matches!(d, Data::String(s) if names.contains(&self.layout.normalise(s))))
                .map(|(at, _)| at.col)
                .min_by_key(|c| c.abs_diff(anchor.col));
            if let Some(c) = best {
                out.insert(col.id.clone(), c);
            }
        }
        out
    }

    /// A table read: its origin (the header cell) and a found entry with its row count.
    fn record_table(&self, t: &Table, hit: &TableHit, key: &str, rows: usize, c: &mut Collected) {
        let label = self.grid.text(hit.anchor).unwrap_or(&t.anchor);
        let cell = self.cell_name(hit.anchor);
        c.origins
            .insert(key.to_string(), format!("{cell} ({label})"));
        c.found.push(FoundInput {
            key: key.to_string(),
            label: label.to_string(),
            cell,
            value: format!("{rows} rows"),
        });
    }

    /// The data rows under a table's header: until the first empty row, or the fixed count.
    fn read_table_rows(
        &self,
        t: &Table,
        hit: &TableHit,
        key: &str,
        what: &str,
        c: &mut Collected,
    ) -> Vec<Map<String, Json>> {
        let mut inputs = Vec::new();
        for col in t.input_columns() {
            match hit.columns.get(&col.id) {
                Some(&k) => inputs.push((col, k)),
                None => c.problems.push(self.problem(
                    key,
                    Some(hit.anchor),
                    &format!("header row of {what}"),
                    format!("no column headed {:?} in this header row", col.header),
                )),
            }
        }
        if inputs.len() != t.input_columns().count() {
            return Vec::new();
        }
        let label_col = t
            .columns
            .iter()
            .find(|col| col.class == Class::Label && !col.is_spacer())
            .and_then(|col| hit.columns.get(&col.id).copied());
        let mut rows = Vec::new();
        for row in hit.anchor.row.saturating_add(1)..=self.grid.last_row {
            if t.rows.is_some_and(|n| rows.len() >= n) {
                break;
            }
            let mut cols = inputs.iter().map(|(_, k)| *k).chain(label_col);
            if cols.all(|k| self.grid.is_blank(CellRef::new(row, k))) {
                break;
            }
            let index = rows.len();
            rows.push(self.read_table_row(&inputs, row, index, (key, what), c));
        }
        if let Some(n) = t.rows.filter(|n| rows.len() < *n) {
            c.problems.push(self.problem(
                key,
                Some(hit.anchor),
                &format!("header row of {what}"),
                format!("expected {n} rows under it, found {}", rows.len()),
            ));
        }
        rows
    }

    /// One data row; problems name the cell, the column and the row.
    fn read_table_row(
        &self,
        inputs: &[(&Column, u16)],
        row: u32,
        index: usize,
        (key, what): (&str, &str),
        c: &mut Collected,
    ) -> Map<String, Json> {
        let mut out = Map::new();
        let row_key = format!("{key}[{index}]");
        let first = inputs.iter().map(|(_, k)| *k).min().unwrap_or(0);
        let last = inputs.iter().map(|(_, k)| *k).max().unwrap_or(0);
        let span = if first == last {
            self.cell_name(CellRef::new(row, first))
        } else {
            format!(
                "{}:{}",
                self.cell_name(CellRef::new(row, first)),
                CellRef::new(row, last)
            )
        };
        c.origins.insert(
            row_key.clone(),
            format!("{span} ({what}, row {})", index + 1),
        );
        for (col, k) in inputs {
            let at = CellRef::new(row, *k);
            let cell = classify(self.grid.get(at));
            let label = format!("{} of {what}, row {}", col.header, index + 1);
            let field_key = format!("{row_key}.{}", col.field.as_deref().unwrap_or(""));
            match table_value(col, &cell) {
                Ok(v) => {
                    c.origins
                        .insert(field_key, format!("{} ({label})", self.cell_name(at)));
                    if let Some(f) = &col.field {
                        out.insert(f.clone(), v);
                    }
                }
                Err(m) => c
                    .problems
                    .push(self.problem(&field_key, Some(at), &label, m)),
            }
        }
        out
    }

    /// Stage blocks 1–3 (manual Figures 9–10): stage 1 always, the others when filled in. A
    /// block that is incomplete but flies no phase is ignored with a warning, as are the blocks
    /// after an empty one.
    fn read_stages(&self, flown: [bool; 3], c: &mut Collected) {
        let hits = self.stage_hits();
        let mut stages = Vec::new();
        for n in 1..=3 {
            if n > 1 && !self.stage_present(&hits, n) {
                if n < 3 && (n + 1..=3).any(|m| self.stage_present(&hits, m)) {
                    c.warnings.push(format!(
                        "{}: stage {} is filled in but stage {n} is empty; stages from {n} on \
                         are ignored",
                        self.grid.name,
                        n + 1
                    ));
                }
                break;
            }
            let mut sc = Collected::default();
            self.read_stage(&hits, n, &mut sc);
            if !sc.problems.is_empty() && !flown[n - 1] && n > 1 {
                c.warnings.push(format!(
                    "{}: stage {n} is incomplete and no phase of it is enabled, so it is \
                     ignored ({} problem(s), first: {})",
                    self.grid.name,
                    sc.problems.len(),
                    sc.problems[0]
                ));
                break;
            }
            stages.push(Json::Object(std::mem::take(&mut sc.json)));
            c.absorb(sc);
        }
        c.json.insert("stages".into(), Json::Array(stages));
    }

    /// Labels and tables of the stage blocks, each given to its stage.
    fn stage_hits(&self) -> StageHits<'a> {
        let s = &self.layout.stages;
        let mut out = StageHits::default();
        for r in &s.rows {
            for (n, hit) in self.assign(self.find_label(r.labels()), |h| h.at) {
                out.rows.entry((n, r.key.clone())).or_default().push(hit);
            }
        }
        for t in &s.tables {
            let anchors: Vec<CellRef> = self.find_tables(t).into_iter().map(|h| h.anchor).collect();
            for (n, at) in self.assign(anchors, |a| *a) {
                out.tables.entry((n, t.key.clone())).or_default().push(at);
            }
        }
        out
    }

    /// Give each item to the stage of the nearest heading above it; items no heading is above
    /// go, in sheet order, to stages 1, 2, 3.
    fn assign<T>(&self, items: Vec<T>, at: impl Fn(&T) -> CellRef) -> Vec<(usize, T)> {
        let mut next = 1;
        let mut out = Vec::new();
        for item in items {
            match self.nearest_heading(at(&item)) {
                Some(n) => out.push((n, item)),
                None if next <= 3 => {
                    out.push((next, item));
                    next += 1;
                }
                None => {}
            }
        }
        out
    }

    /// The stage of the nearest "Stage N" heading above a cell, preferring those above and left
    /// (a block's heading is its top-left cell); distance counts rows plus columns.
    fn nearest_heading(&self, at: CellRef) -> Option<usize> {
        let above = self.headings.iter().filter(|(h, _)| h.row <= at.row);
        let distance = |h: &CellRef| (at.row - h.row) + u32::from(h.col.abs_diff(at.col));
        let left = above
            .clone()
            .filter(|(h, _)| h.col <= at.col)
            .min_by_key(|(h, _)| distance(h));
        left.or_else(|| above.min_by_key(|(h, _)| distance(h)))
            .map(|(_, n)| *n)
    }

    /// A stage block is filled in when an input of it holds a value or a table of it has rows.
    fn stage_present(&self, hits: &StageHits, n: usize) -> bool {
        let s = &self.layout.stages;
        let scalar = s.rows.iter().filter(|r| r.class == Class::Input).any(|r| {
            hits.rows.get(&(n, r.key.clone())).is_some_and(|hs| {
                hs.iter()
                    .any(|h| !self.grid.is_blank(self.value_cell(h.at, &r.units)))
            })
        });
        let table = s.tables.iter().any(|t| {
            hits.tables
                .get(&(n, t.key.clone()))
                .is_some_and(|anchors| anchors.iter().any(|a| !self.grid.is_blank(a.down(1))))
        });
        scalar || table
    }

    /// One stage block into `sc.json` (a stage object).
    fn read_stage(&self, hits: &StageHits, n: usize, sc: &mut Collected) {
        let s = &self.layout.stages;
        let i = n - 1;
        for r in s.rows.iter().filter(|r| r.class == Class::Input) {
            let found = hits
                .rows
                .get(&(n, r.key.clone()))
                .map_or(&[][..], Vec::as_slice);
            let before = sc.problems.len();
            self.read_row_at(r, found, format!("stages[{i}].{}", r.key), sc);
            for p in &mut sc.problems[before..] {
                p.label = format!("stage {n} {}", p.label);
            }
        }
        for t in &s.tables {
            let key = format!("stages[{i}].{}", t.key);
            let what = format!("the stage {n} {} table", t.key);
            let anchors = hits.tables.get(&(n, t.key.clone()));
            let Some(&anchor) = anchors.and_then(|a| a.first()) else {
                let label = format!("stage {n} {}", table_searched(t));
                sc.problems
                    .push(self.problem(&key, None, &label, table_missing(t)));
                continue;
            };
            let hit = TableHit {
                anchor,
                columns: self.table_columns(t, anchor),
            };
            let rows = self.read_table_rows(t, &hit, &key, &what, sc);
            self.record_table(t, &hit, &key, rows.len(), sc);
            sc.json.insert(
                t.key.clone(),
                Json::Array(rows.into_iter().map(Json::Object).collect()),
            );
        }
    }
}

/// "label \"W_p\" (or \"Propellant Weight\")": what was searched for.
fn searched(r: &Row) -> String {
    let mut s = format!("label {:?}", r.label);
    if !r.alternatives.is_empty() {
        let alts: Vec<String> = r.alternatives.iter().map(|a| format!("{a:?}")).collect();
        s.push_str(&format!(" (or {})", alts.join(", ")));
    }
    s
}

/// The header row searched for.
fn table_searched(t: &Table) -> String {
    let headers: Vec<&str> = t
        .columns
        .iter()
        .filter(|c| !c.is_spacer())
        .map(|c| c.header.as_str())
        .collect();
    format!("table with the header row \"{}\"", headers.join(" | "))
}

fn table_missing(t: &Table) -> String {
    let anchor = t.anchor_column().map_or("", |(_, c)| c.header.as_str());
    format!("not found: no cell reads {anchor:?} (or an alternative)")
}

/// A table cell as deck JSON: a blank takes the column default or is an error.
fn table_value(col: &Column, cell: &Cell) -> Result<Json, String> {
    let want = match col.kind {
        Kind::Bool => "TRUE or FALSE",
        _ => "a number",
    };
    let parsed = match col.kind {
        Kind::Bool => boolean(cell)?.map(Json::Bool),
        _ => number(cell, want)?.map(Json::from),
    };
    parsed
        .or_else(|| col.default.map(Json::from))
        .ok_or_else(|| format!("found a blank cell, expected {want}"))
}

/// "Stage 2 (2nd rocket section)" → 2: a stage block heading.
fn stage_heading(text: &str) -> Option<usize> {
    let t = text.trim().to_lowercase();
    let rest = t.strip_prefix("stage")?.trim_start();
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    let n: usize = digits.parse().ok()?;
    (1..=3).contains(&n).then_some(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_headings() {
        assert_eq!(stage_heading("Stage 1 (1st rocket section)"), Some(1));
        assert_eq!(stage_heading("STAGE2"), Some(2));
        assert_eq!(stage_heading("stage 12"), None);
        assert_eq!(stage_heading("First Stage Coasting Flight"), None);
        assert_eq!(stage_heading("Stage"), None);
    }

    #[test]
    fn padded_ods_rows_decode() {
        let (e, x) = (Data::Empty, Data::Float(1.0));
        // Width 2, one leading empty column: a data row, a padded blank row (3 cells), a data row.
        let flat = vec![&x, &e, &e, &e, &e, &e, &x];
        let rows = decode_padded_rows(&flat, 2, 1).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2], vec![&e, &x]);
        assert!(decode_padded_rows(&flat[..6], 2, 1).is_none());
    }

    #[test]
    fn paths_build_nested_objects() {
        let mut m = Map::new();
        set_path(&mut m, "chutes.main.cd", Json::from(0.8));
        set_path(&mut m, "chutes.main.diameter_ft", Json::from(10.0));
        assert_eq!(
            Json::Object(m).to_string(),
            r#"{"chutes":{"main":{"cd":0.8,"diameter_ft":10.0}}}"#
        );
    }
}
