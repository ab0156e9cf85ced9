//! The one description of SKYAERO's "Input" sheet (model §12, User's Manual §2): every input's
//! deck key, its label as the manual prints it and the alternatives other versions or hand edits
//! use, units, notes, value kind, template position and colour class, plus the tables, the stage
//! blocks and the "launcher angles" sheet. It lives in `templates/layout.toml`, embedded at build
//! time and parsed once; the template writer lays the sheet out from it and the reader finds the
//! inputs by its labels, so the two cannot drift apart (architecture.md "Workbook I/O").

use crate::deck::Deck;
use crate::label::squash;
use serde::Deserialize;
use serde_json::Value as Json;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::sync::OnceLock;

/// The layout file, embedded so a binary needs no data files.
const LAYOUT_TOML: &str = include_str!("../templates/layout.toml");

/// The parsed layout, parsed on first use.
pub fn layout() -> &'static Layout {
    static LAYOUT: OnceLock<Layout> = OnceLock::new();
    LAYOUT.get_or_init(|| {
        // The file is compiled in and parsed by the unit tests: a failure here is a build defect,
        // never a property of user input.
        toml::from_str(LAYOUT_TOML).expect("templates/layout.toml is a valid layout (unit-tested)")
    })
}

/// A cell position, zero-based (A1 is row 0, column 0). Inside a stage block it is relative to
/// the block's top-left cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Deserialize)]
#[serde(try_from = "String")]
pub struct CellRef {
    /// Row, zero-based.
    pub row: u32,
    /// Column, zero-based.
    pub col: u16,
}

impl CellRef {
    /// The cell at a zero-based row and column.
    pub fn new(row: u32, col: u16) -> CellRef {
        CellRef { row, col }
    }

    /// Parse an A1 reference ("C12", "AA5"); `None` for anything else.
    pub fn parse(a1: &str) -> Option<CellRef> {
        let split = a1.find(|c: char| c.is_ascii_digit())?;
        let (letters, digits) = a1.split_at(split);
        let col = column_index(letters)?;
        let row: u32 = digits.parse().ok()?;
        Some(CellRef::new(row.checked_sub(1)?, col))
    }

    /// This cell moved by a relative position (a stage block's origin plus an offset). Moves
    /// saturate at the sheet's edge: a hostile file's cell in the last column cannot overflow.
    pub fn offset(self, by: CellRef) -> CellRef {
        CellRef::new(
            self.row.saturating_add(by.row),
            self.col.saturating_add(by.col),
        )
    }

    /// The cell `n` columns to the right (saturating).
    pub fn right(self, n: u16) -> CellRef {
        CellRef::new(self.row, self.col.saturating_add(n))
    }

    /// The cell `n` rows below (saturating).
    pub fn down(self, n: u32) -> CellRef {
        CellRef::new(self.row.saturating_add(n), self.col)
    }
}

impl fmt::Display for CellRef {
    /// The A1 form, as Excel names the cell.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", column_name(self.col), u64::from(self.row) + 1)
    }
}

impl TryFrom<String> for CellRef {
    type Error = String;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        CellRef::parse(&s).ok_or_else(|| format!("not an A1 cell reference: {s:?}"))
    }
}

/// Zero-based column index of Excel column letters ("A" = 0, "AA" = 26).
pub fn column_index(letters: &str) -> Option<u16> {
    if letters.is_empty() || !letters.chars().all(|c| c.is_ascii_uppercase()) {
        return None;
    }
    let mut n: u32 = 0;
    for c in letters.bytes() {
        n = n.checked_mul(26)? + u32::from(c - b'A' + 1);
    }
    u16::try_from(n - 1).ok()
}

/// Excel column letters of a zero-based column index (0 = "A", 26 = "AA").
pub fn column_name(col: u16) -> String {
    let mut n = u32::from(col) + 1;
    let mut out = Vec::new();
    while n > 0 {
        let rem = (n - 1) % 26;
        out.push(b'A' + rem as u8);
        n = (n - 1) / 26;
    }
    out.reverse();
    String::from_utf8(out).unwrap_or_default()
}

/// A column given by its letters in the layout file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "String")]
pub struct ColumnRef(pub u16);

impl TryFrom<String> for ColumnRef {
    type Error = String;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        column_index(&s)
            .map(ColumnRef)
            .ok_or_else(|| format!("not column letters: {s:?}"))
    }
}

/// SKYAERO's colour code (manual §1, Figure 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// Light blue: a required user input.
    Input,
    /// Magenta: the physics of the problem (physical constants).
    Constant,
    /// White: computed by SKYAERO from the inputs.
    Computed,
    /// Green: table headers and symbols.
    Header,
    /// Orange: titles.
    Title,
    /// Grey: guidance on how to operate the workbook.
    Guidance,
    /// A row label or table label column (no fill).
    Label,
}

/// What a value cell holds and how the reader parses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A number (a number stored as text is accepted).
    #[default]
    Number,
    /// TRUE or FALSE (an Excel boolean or the text in any case).
    Bool,
    /// A number, or FALSE (or a blank cell) for "not given", e.g. the chute deployment times.
    NumberOrFalse,
    /// A number, or a blank cell for "not given" (0 is a number here, e.g. a longitude).
    OptionalNumber,
    /// Free text.
    Text,
    /// The wind selector: TRUE (in-plane), FALSE (cross-wind) or none (manual Figure 3a).
    WindSelector,
    /// One of the row's `choices`, written as serde names them.
    Choice,
}

/// Fill colours per class, "#RRGGBB".
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Colours {
    /// Inputs.
    pub input: String,
    /// Physical constants.
    pub constant: String,
    /// Computed cells.
    pub computed: String,
    /// Headers.
    pub header: String,
    /// Titles.
    pub title: String,
    /// Guidance.
    pub guidance: String,
    /// Labels.
    pub label: String,
}

impl Colours {
    /// The fill of a class.
    pub fn of(&self, class: Class) -> &str {
        match class {
            Class::Input => &self.input,
            Class::Constant => &self.constant,
            Class::Computed => &self.computed,
            Class::Header => &self.header,
            Class::Title => &self.title,
            Class::Guidance => &self.guidance,
            Class::Label => &self.label,
        }
    }
}

/// Settings of the label matching.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Normalise {
    /// Unit suffixes stripped from the end of a label (`, ft`, `(deg)`, `[lb]`).
    pub units: Vec<String>,
    /// Header words over a scalar block's label column.
    pub parameter: Vec<String>,
    /// Header words over a scalar block's value column.
    pub value: Vec<String>,
    /// How many columns right of a label the reader looks for the value.
    pub value_search_columns: u16,
    /// How many rows above a label the reader looks for its block's header row.
    pub header_search_rows: u32,
    /// Words that name the same thing, the canonical spelling first (`["lb", "lbs", "ibs"]`):
    /// labels compared by their words treat each group as one word.
    #[serde(default)]
    pub synonyms: Vec<Vec<String>>,
    /// Words that never tell labels apart ("the", "of"), dropped before labels are compared
    /// by their words.
    #[serde(default)]
    pub filler: Vec<String>,
    /// Units skyaero does not read ("N", "kg", "m"): a label matched by its words is refused
    /// when one of them is left over, so a thrust in newtons never reads as one in lbf.
    #[serde(default)]
    pub foreign_units: Vec<String>,
}

/// A template column width, in Excel character units.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnWidth {
    /// The column.
    pub col: ColumnRef,
    /// Its width.
    pub width: f64,
}

/// A fixed text: a title, a header or guidance.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Text {
    /// Where.
    pub at: CellRef,
    /// The text; `{n}` and `{ordinal}` name the stage inside a stage block.
    pub text: String,
    /// Its colour class.
    pub class: Class,
}

/// One labelled scalar: label at `at`, value in the next column, units and notes after it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// Deck field path (relative to `stages[i]` in a stage block), or `cached.<name>`,
    /// `display.<name>`, `constant.<name>`.
    pub key: String,
    /// The label as the manual prints it.
    pub label: String,
    /// Other texts the same label has in other SKYAERO versions or hand-edited workbooks.
    #[serde(default)]
    pub alternatives: Vec<String>,
    /// Units, shown in the units column.
    #[serde(default)]
    pub units: String,
    /// Note, shown in the notes column.
    #[serde(default)]
    pub note: String,
    /// Value kind.
    #[serde(default)]
    pub kind: Kind,
    /// The allowed values of a `choice`.
    #[serde(default)]
    pub choices: Vec<String>,
    /// Colour class of the value cell.
    pub class: Class,
    /// The label cell.
    pub at: CellRef,
    /// Excel formula of a computed cell (placeholders: see the layout file's header).
    #[serde(default)]
    pub formula: Option<String>,
    /// Per-stage formulas, stage 1 first, where the stages differ.
    #[serde(default)]
    pub stage_formulas: Vec<String>,
    /// Value of a constant.
    #[serde(default)]
    pub value: Option<f64>,
    /// Excel number format of the value cell.
    #[serde(default)]
    pub format: Option<String>,
    /// Template row height in points for a long label, which then wraps.
    #[serde(default)]
    pub height: Option<f64>,
    /// Whether the reader must find it (inputs only).
    #[serde(default = "default_true")]
    pub required: bool,
    /// A skyaero engine option SKYAERO has no cell for.
    #[serde(default)]
    pub extension: bool,
}

fn default_true() -> bool {
    true
}

impl Row {
    /// The label and its alternatives, the preferred first.
    pub fn labels(&self) -> impl Iterator<Item = &str> {
        std::iter::once(self.label.as_str()).chain(self.alternatives.iter().map(String::as_str))
    }

    /// The cell holding the value: right of the label.
    pub fn value_at(&self) -> CellRef {
        self.at.right(1)
    }

    /// True for an input the reader must find.
    pub fn is_required_input(&self) -> bool {
        self.class == Class::Input && self.required
    }

    /// The formula of stage `index` (0-based), or the common one.
    pub fn formula_for_stage(&self, index: usize) -> Option<&str> {
        self.stage_formulas
            .get(index)
            .or(self.formula.as_ref())
            .map(String::as_str)
    }
}

/// A table: a header row at `at` with the columns to its right, data rows below.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// Deck path of the array the rows fill (relative to `stages[i]` in a stage block).
    pub key: String,
    /// The header row's first cell.
    pub at: CellRef,
    /// Id of the column whose header locates the table.
    pub anchor: String,
    /// A fixed number of data rows (the 13 phases); `None` reads until the first empty row.
    #[serde(default)]
    pub rows: Option<usize>,
    /// Formatted empty input rows the template leaves below the data.
    #[serde(default)]
    pub spare_rows: u32,
    /// Template height of the header row in points, for wrapped headers.
    #[serde(default)]
    pub header_height: Option<f64>,
    /// The columns, left to right.
    pub columns: Vec<Column>,
}

impl Table {
    /// A column and its offset from the table's first column.
    pub fn column(&self, id: &str) -> Option<(u16, &Column)> {
        self.columns
            .iter()
            .enumerate()
            .find(|(_, c)| c.id == id)
            .and_then(|(i, c)| Some((u16::try_from(i).ok()?, c)))
    }

    /// The anchor column.
    pub fn anchor_column(&self) -> Option<(u16, &Column)> {
        self.column(&self.anchor)
    }

    /// The input columns: those the reader fills the deck from.
    pub fn input_columns(&self) -> impl Iterator<Item = &Column> {
        self.columns.iter().filter(|c| c.field.is_some())
    }
}

/// One table column.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Column {
    /// Id used by formulas and the writer.
    pub id: String,
    /// Header text; empty for a spacer column.
    pub header: String,
    /// Other header texts.
    #[serde(default)]
    pub alternatives: Vec<String>,
    /// Colour class of the data cells.
    pub class: Class,
    /// Value kind of an input column.
    #[serde(default)]
    pub kind: Kind,
    /// Deck field of the row object this column fills (input columns).
    #[serde(default)]
    pub field: Option<String>,
    /// Value of a blank cell in a non-empty row; `None` makes a blank an error.
    #[serde(default)]
    pub default: Option<f64>,
    /// Formula of a computed column.
    #[serde(default)]
    pub formula: Option<String>,
    /// Formulas for particular rows: "first", "last", or the 1-based row number.
    #[serde(default)]
    pub row_formulas: BTreeMap<String, String>,
    /// Excel number format.
    #[serde(default)]
    pub format: Option<String>,
}

impl Column {
    /// The header and its alternatives.
    pub fn headers(&self) -> impl Iterator<Item = &str> {
        std::iter::once(self.header.as_str()).chain(self.alternatives.iter().map(String::as_str))
    }

    /// True for a spacer column.
    pub fn is_spacer(&self) -> bool {
        self.header.is_empty()
    }

    /// The formula of data row `index` (0-based) of `count`.
    pub fn formula_for_row(&self, index: usize, count: usize) -> Option<&str> {
        let by_number = self.row_formulas.get(&(index + 1).to_string());
        let by_position = match index {
            0 => self.row_formulas.get("first"),
            _ if index + 1 == count => self.row_formulas.get("last"),
            _ => None,
        };
        by_number
            .or(by_position)
            .or(self.formula.as_ref())
            .map(String::as_str)
    }
}

/// The phases a stage's formulas refer to (model §7).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseRoles {
    /// Coasting before ignition.
    pub before: [u8; 3],
    /// Powered free flight.
    pub powered: [u8; 3],
    /// Coasting after burnout.
    pub after: [u8; 3],
}

impl PhaseRoles {
    /// The phase number of a role for stage `index` (0-based).
    pub fn phase(&self, role: &str, index: usize) -> Option<u8> {
        let list = match role {
            "before" => &self.before,
            "powered" => &self.powered,
            "after" => &self.after,
            _ => return None,
        };
        list.get(index).copied()
    }
}

/// The stage block, repeated for stages 1–3 (manual Figures 9–10).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stages {
    /// Top-left cell of each stage's block.
    pub origins: Vec<CellRef>,
    /// Heading text, with `{n}` and `{ordinal}`.
    pub heading: String,
    /// "1st", "2nd", "3rd".
    pub ordinals: Vec<String>,
    /// Phase roles for the formulas.
    pub phase_roles: PhaseRoles,
    /// Column widths, relative to the block.
    #[serde(default)]
    pub columns: Vec<ColumnWidth>,
    /// Fixed texts, relative.
    #[serde(default)]
    pub texts: Vec<Text>,
    /// Scalars, relative.
    pub rows: Vec<Row>,
    /// The thrust and drag tables, relative.
    pub tables: Vec<Table>,
}

impl Stages {
    /// `{n}` and `{ordinal}` of stage `index` (0-based) filled into a text.
    pub fn fill(&self, text: &str, index: usize) -> String {
        let ordinal = self.ordinals.get(index).map_or("", String::as_str);
        text.replace("{n}", &(index + 1).to_string())
            .replace("{ordinal}", ordinal)
    }

    /// The table with a key (`thrust`, `drag`).
    pub fn table(&self, key: &str) -> Option<&Table> {
        self.tables.iter().find(|t| t.key == key)
    }
}

/// The "launcher angles" sheet (manual Figure 15, model §11).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LauncherAnglesLayout {
    /// Sheet name.
    pub sheet: String,
    /// Column widths from column A.
    pub widths: Vec<f64>,
    /// Title (A1).
    pub title: String,
    /// Guidance (A2).
    pub guidance: String,
    /// Height of the (wrapped) header rows, points.
    pub header_height: f64,
    /// Header row of the cross-plane table.
    pub cross_at: CellRef,
    /// Group labels above the cross-plane headers.
    pub cross_groups: Vec<String>,
    /// Cross-plane table headers.
    pub cross_headers: Vec<String>,
    /// Header row of the in-plane table.
    pub in_plane_at: CellRef,
    /// Group labels above the in-plane headers.
    pub in_plane_groups: Vec<String>,
    /// In-plane table headers.
    pub in_plane_headers: Vec<String>,
    /// Example D_c, ft.
    pub cross_displacement_ft: f64,
    /// Example desired in-plane impact component, ft.
    pub desired_in_plane_ft: f64,
    /// Example desired cross-plane impact component, ft.
    pub desired_cross_plane_ft: f64,
    /// Example zero-wind (range ft, tilt deg) table.
    pub zero_wind: Vec<(f64, f64)>,
    /// Example in-plane-wind (range ft, tilt deg) table.
    pub in_plane_wind: Vec<(f64, f64)>,
}

/// The whole layout.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    /// Name of the input sheet.
    pub sheet: String,
    /// Colour code.
    pub colours: Colours,
    /// Label matching.
    pub normalise: Normalise,
    /// Column widths.
    #[serde(default)]
    pub columns: Vec<ColumnWidth>,
    /// Fixed texts.
    #[serde(default)]
    pub texts: Vec<Text>,
    /// Scalars outside the stage blocks.
    pub rows: Vec<Row>,
    /// The phase table (Figure 6).
    pub phases: Table,
    /// The phase weight and mass table (Figure 12).
    pub weights: Table,
    /// The wind input and resolved tables (Figures 3a/3b).
    pub wind: Table,
    /// The acknowledged warnings: code and reason (a skyaero extension).
    pub acknowledgements: Table,
    /// The stage blocks.
    pub stages: Stages,
    /// The launcher angles sheet.
    pub launcher_angles: LauncherAnglesLayout,
}

impl Layout {
    /// The global row with a key.
    pub fn row(&self, key: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.key == key)
    }

    /// Every row, global and stage, for label bookkeeping.
    pub fn all_rows(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().chain(self.stages.rows.iter())
    }

    /// A label normalised for matching (see [`Normalise::label`]).
    pub fn normalise(&self, text: &str) -> String {
        self.normalise.label(text)
    }

    /// Every deck field the Input sheet holds, as a path with array indices dropped
    /// (`stages[].thrust[].time_s`): the inputs' rows and the tables' input columns. The
    /// Simulation Launcher Length a workbook carries (`initial.workbook_launcher_length_ft`) is
    /// held by its computed cell.
    pub fn placed_fields(&self) -> BTreeSet<String> {
        let mut placed: BTreeSet<String> = self.rows.iter().map(|r| r.key.clone()).collect();
        placed.insert("initial.workbook_launcher_length_ft".into());
        placed.extend(
            self.stages
                .rows
                .iter()
                .map(|r| format!("stages[].{}", r.key)),
        );
        for (table, prefix) in [
            (&self.phases, "phases[]".to_string()),
            (&self.wind, "wind.profile[]".into()),
            (&self.acknowledgements, "acknowledged_warnings[]".into()),
        ] {
            placed.extend(
                table
                    .input_columns()
                    .filter_map(|c| c.field.as_ref().map(|f| format!("{prefix}.{f}"))),
            );
        }
        for t in &self.stages.tables {
            placed.extend(t.input_columns().filter_map(|c| {
                c.field
                    .as_ref()
                    .map(|f| format!("stages[].{}[].{f}", t.key))
            }));
        }
        placed
    }

    /// The deck's fields an Input sheet cannot hold, each with its value: a field with no cell
    /// whose value is not the one the deck takes when the field is left out (the reader of a
    /// workbook leaves it out). A workbook written from such a deck would fly differently, so
    /// the writers refuse it rather than lose the field.
    pub fn fields_without_a_cell(&self, deck: &Deck) -> Vec<(String, Json)> {
        // Every row of a table has the same fields: one row of each tells, so a table of any
        // length costs no JSON tree.
        let mut deck = deck.clone();
        for s in &mut deck.stages {
            s.thrust.truncate(1);
            s.drag.truncate(1);
        }
        deck.wind.profile.truncate(1);
        let Ok(json) = serde_json::to_value(&deck) else {
            return Vec::new();
        };
        let mut leaves = Vec::new();
        json_leaves(&json, "", "", &mut leaves);
        let placed = self.placed_fields();
        let unplaced: Vec<Leaf> = leaves
            .into_iter()
            .filter(|l| !placed.contains(&l.field))
            .collect();
        if unplaced.is_empty() {
            return Vec::new();
        }
        let mut stripped = json;
        for l in &unplaced {
            remove_at(&mut stripped, &l.pointer);
        }
        let back = serde_json::from_value::<Deck>(stripped)
            .ok()
            .and_then(|d| serde_json::to_value(d).ok());
        unplaced
            .into_iter()
            .filter(|l| {
                let now = back.as_ref().and_then(|b| b.pointer(&l.pointer));
                now.unwrap_or(&Json::Null) != &l.value
            })
            .map(|l| (l.field, l.value))
            .collect()
    }
}

/// One leaf of a deck's JSON: its field path (array indices dropped), its JSON pointer and value.
struct Leaf {
    field: String,
    pointer: String,
    value: Json,
}

fn json_leaves(v: &Json, field: &str, pointer: &str, out: &mut Vec<Leaf>) {
    match v {
        Json::Object(m) => {
            for (k, v) in m {
                let f = if field.is_empty() {
                    k.clone()
                } else {
                    format!("{field}.{k}")
                };
                let key = k.replace('~', "~0").replace('/', "~1");
                json_leaves(v, &f, &format!("{pointer}/{key}"), out);
            }
        }
        Json::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                json_leaves(v, &format!("{field}[]"), &format!("{pointer}/{i}"), out);
            }
        }
        _ => out.push(Leaf {
            field: field.to_string(),
            pointer: pointer.to_string(),
            value: v.clone(),
        }),
    }
}

/// Removes the object member a JSON pointer names (an array element is left in place).
fn remove_at(v: &mut Json, pointer: &str) {
    let Some((parent, key)) = pointer.rsplit_once('/') else {
        return;
    };
    let key = key.replace("~1", "/").replace("~0", "~");
    if let Some(Json::Object(m)) = v.pointer_mut(parent) {
        m.remove(&key);
    }
}

impl Normalise {
    /// A label reduced to what identifies it, so that the manual's text, other versions' texts
    /// and hand edits compare equal: Greek letters spelled out (τ → tau), super- and subscript
    /// digits made plain, ° → deg, lower case, trailing unit suffixes removed (", ft", "(deg)",
    /// `[lb]`, repeatedly), then everything but letters and digits dropped (W_p = Wp = "W p").
    pub fn label(&self, text: &str) -> String {
        let mut s: String = text.to_lowercase().chars().map(spell_out).collect();
        while let Some(stripped) = self.strip_unit_suffix(&s) {
            s = stripped;
        }
        squash(&s)
    }

    /// `s` without one trailing unit suffix, if it ends in one.
    fn strip_unit_suffix(&self, s: &str) -> Option<String> {
        let t = s.trim_end_matches(|c: char| c.is_whitespace() || c == '.' || c == ':');
        let (head, unit) = if let Some(inner) = t.strip_suffix(')') {
            let open = inner.rfind('(')?;
            (&inner[..open], &inner[open + 1..])
        } else if let Some(inner) = t.strip_suffix(']') {
            let open = inner.rfind('[')?;
            (&inner[..open], &inner[open + 1..])
        } else {
            let comma = t.rfind(',')?;
            (&t[..comma], &t[comma + 1..])
        };
        let unit = squash(unit);
        let is_unit = !unit.is_empty() && self.units.iter().any(|u| squash(u) == unit);
        is_unit.then(|| head.trim_end().to_string())
    }

    /// A label as its words, for matching a label that is not spelled as the manual or an
    /// alternative spells it ("Engine Nozzle Exit Area, ft^2" → engine, nozzle, exit, area):
    /// lower case, Greek letters spelled out, trailing unit suffixes removed, split at
    /// everything but letters and digits, filler words dropped. See [`Normalise::canonical`]
    /// for the synonyms.
    pub fn words(&self, text: &str) -> Vec<String> {
        let mut s: String = text.to_lowercase().chars().map(spell_out).collect();
        while let Some(stripped) = self.strip_unit_suffix(&s) {
            s = stripped;
        }
        s.split(|c: char| !c.is_alphanumeric())
            .filter(|w| !w.is_empty())
            .filter(|w| !self.filler.iter().any(|f| f == w))
            .map(str::to_string)
            .collect()
    }

    /// A word as its synonym group's first word ("ibs" → "lb"), or itself.
    pub fn canonical<'w>(&'w self, word: &'w str) -> &'w str {
        self.synonyms
            .iter()
            .find(|group| group.iter().any(|g| g == word))
            .and_then(|group| group.first())
            .map_or(word, String::as_str)
    }

    /// True for a unit skyaero does not read ("n", "kg").
    pub fn is_foreign_unit(&self, word: &str) -> bool {
        self.foreign_units.iter().any(|u| u == word)
    }

    /// True when a cell's text is a unit (a units column, not a value).
    pub fn is_unit(&self, text: &str) -> bool {
        let t = squash(
            &text
                .to_lowercase()
                .chars()
                .map(spell_out)
                .collect::<String>(),
        );
        !t.is_empty() && self.units.iter().any(|u| squash(u) == t)
    }
}

/// One character, Greek letters spelled out and special digits made plain (after lowercasing).
fn spell_out(c: char) -> String {
    let spelled = match c {
        'α' => "alpha",
        'β' => "beta",
        'γ' => "gamma",
        'δ' => "delta",
        'ε' => "epsilon",
        'θ' => "theta",
        'λ' => "lambda",
        'μ' => "mu",
        'π' => "pi",
        'ρ' => "rho",
        'σ' | 'ς' => "sigma",
        'τ' => "tau",
        'φ' | 'ϕ' => "phi",
        'ψ' => "psi",
        'ω' => "omega",
        '°' | 'º' => "deg",
        '⁰' | '₀' => "0",
        '¹' | '₁' => "1",
        '²' | '₂' => "2",
        '³' | '₃' => "3",
        '⁴' | '₄' => "4",
        '⁵' | '₅' => "5",
        '⁶' | '₆' => "6",
        '⁷' | '₇' => "7",
        '⁸' | '₈' => "8",
        '⁹' | '₉' => "9",
        _ => return c.to_string(),
    };
    spelled.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;
    use crate::deck::{DeployTrigger, WindComponent, WindPoint};
    use std::collections::HashMap;

    #[test]
    fn the_layout_parses() {
        let l = layout();
        assert_eq!(l.sheet, "Input");
        assert_eq!(l.stages.origins.len(), 3);
        assert_eq!(l.phases.rows, Some(crate::deck::PHASE_COUNT));
    }

    #[test]
    fn a1_references() {
        assert_eq!(CellRef::parse("A1"), Some(CellRef::new(0, 0)));
        assert_eq!(CellRef::parse("AA5"), Some(CellRef::new(4, 26)));
        assert_eq!(
            CellRef::parse("C12").map(|c| c.to_string()),
            Some("C12".into())
        );
        assert_eq!(CellRef::new(0, 701).to_string(), "ZZ1");
        assert_eq!(CellRef::new(0, 702).to_string(), "AAA1");
        assert_eq!(CellRef::parse("A0"), None);
        assert_eq!(CellRef::parse("12"), None);
        assert_eq!(CellRef::parse("c1"), None);
    }

    #[test]
    fn labels_normalise_across_spellings() {
        let n = |s: &str| layout().normalise(s);
        assert_eq!(n("W_p"), n("Wp"));
        assert_eq!(n("W p"), n("w_P"));
        assert_eq!(n("τ"), n("tau"));
        assert_eq!(n("ΔW/Δh"), "deltawdeltah");
        assert_eq!(n("Altitude (AGL), ft"), n("altitude (AGL)"));
        assert_eq!(
            n("Launch Site Temperature, deg F"),
            n("Launch Site Temperature")
        );
        assert_eq!(
            n("Sea Level Mass Density, sl/ft³"),
            n("Sea Level Mass Density")
        );
        assert_eq!(n("Initial Altitude (MSL)"), "initialaltitudemsl");
        assert_eq!(
            n("Physical Launcher Length (ft)"),
            n("Physical Launcher Length")
        );
        assert_eq!(n("Time, s"), "time");
        // A parenthesis that is not a unit stays: QE, MSL and the 6 ft note identify labels.
        assert_ne!(
            n("Launch Site Temperature, deg F (at 6ft AGL)"),
            n("Launch Site Temperature")
        );
        assert!(layout().normalise.is_unit(" ft/s "));
        assert!(!layout().normalise.is_unit("12"));
    }

    /// Every label variant of every row, normalised, with the row's key.
    fn label_index() -> Vec<(String, String)> {
        let l = layout();
        l.all_rows()
            .flat_map(|r| r.labels().map(move |t| (l.normalise(t), r.key.clone())))
            .collect()
    }

    #[test]
    fn labels_identify_one_row_each() {
        let mut seen: HashMap<String, String> = HashMap::new();
        for (label, key) in label_index() {
            assert!(!label.is_empty(), "{key} has an empty label");
            if let Some(other) = seen.insert(label.clone(), key.clone()) {
                assert_eq!(other, key, "label {label:?} names both {other} and {key}");
            }
        }
    }

    #[test]
    fn notes_and_units_are_never_labels_of_other_rows() {
        let labels = label_index();
        let l = layout();
        for r in l.all_rows() {
            let note = l.normalise(&l.stages.fill(&r.note, 0));
            let units = l.normalise(&r.units);
            for (label, key) in &labels {
                assert!(
                    (note != *label && units != *label) || *key == r.key,
                    "the note or units of {} read as the label of {key}",
                    r.key
                );
            }
        }
    }

    #[test]
    fn constants_are_the_engines() {
        use crate::physics::atmosphere as a;
        use crate::physics::gravity as g;
        let l = layout();
        let v = |k: &str| l.row(k).and_then(|r| r.value);
        assert_eq!(
            v("constant.standard_gravity_fps2"),
            Some(a::STANDARD_GRAVITY_FPS2)
        );
        assert_eq!(v("constant.polar_radius_ft"), Some(g::POLAR_RADIUS_FT));
        assert_eq!(
            v("constant.equatorial_radius_ft"),
            Some(g::EQUATORIAL_RADIUS_FT)
        );
        assert_eq!(
            v("constant.polar_tropopause_ft"),
            Some(a::POLAR_TROPOPAUSE_FT)
        );
        assert_eq!(
            v("constant.equatorial_tropopause_ft"),
            Some(a::EQUATORIAL_TROPOPAUSE_FT)
        );
        assert_eq!(
            v("constant.gas_constant"),
            Some(a::GAS_CONSTANT_FT_LBF_PER_SLUG_R)
        );
        assert_eq!(
            v("constant.heat_capacity_ratio"),
            Some(a::HEAT_CAPACITY_RATIO)
        );
        assert_eq!(
            v("constant.sea_level_pressure_psf"),
            Some(a::SEA_LEVEL_PRESSURE_PSF)
        );
        assert_eq!(
            v("constant.lapse_rate_r_per_ft"),
            Some(a::LAPSE_RATE_R_PER_FT)
        );
    }

    /// Every cell a block of the template occupies, relative to `origin`.
    fn occupied(
        texts: &[Text],
        rows: &[Row],
        tables: &[&Table],
        origin: CellRef,
    ) -> Vec<(CellRef, String)> {
        let mut out = Vec::new();
        for t in texts {
            out.push((origin.offset(t.at), format!("text {:?}", t.text)));
        }
        for r in rows {
            for k in 0..4 {
                out.push((origin.offset(r.at).right(k), format!("row {}", r.key)));
            }
        }
        for t in tables {
            let rows = t.rows.unwrap_or(1) as u32;
            for (i, _) in t.columns.iter().enumerate() {
                for k in 0..=rows {
                    let cell = origin.offset(t.at).right(i as u16).down(k);
                    out.push((cell, format!("table {}", t.key)));
                }
            }
        }
        out
    }

    #[test]
    fn nothing_overlaps_in_the_template() {
        let l = layout();
        let mut cells = occupied(
            &l.texts,
            &l.rows,
            &[&l.phases, &l.weights, &l.wind, &l.acknowledgements],
            CellRef::new(0, 0),
        );
        let s = &l.stages;
        let tables: Vec<&Table> = s.tables.iter().collect();
        for origin in &s.origins {
            cells.extend(occupied(&s.texts, &s.rows, &tables, *origin));
            cells.push((*origin, "stage heading".into()));
        }
        let mut seen: HashMap<CellRef, String> = HashMap::new();
        for (cell, what) in cells {
            if let Some(other) = seen.insert(cell, what.clone()) {
                assert_eq!(other, what, "{cell} holds both {other} and {what}");
            }
        }
    }

    /// A deck with every optional field given and every table non-empty, so that its JSON has
    /// every field a deck can have.
    fn deck_with_every_field() -> Deck {
        let mut deck = manual_single_stage();
        deck.site.longitude_deg = Some(-106.5);
        deck.initial.simulation_launcher_length_ft = Some(20.0);
        deck.initial.workbook_launcher_length_ft = Some(23.5);
        deck.chutes.main.deploy_time_s = Some(100.0);
        deck.chutes.drogue.deploy_time_s = Some(30.0);
        deck.chutes.pre_ignition.deploy_time_s = Some(1.0);
        deck.chutes.main_trigger = DeployTrigger::DescentAltitude {
            altitude_agl_ft: 500.0,
        };
        deck.chutes.drogue_trigger = DeployTrigger::DescentAltitude {
            altitude_agl_ft: 5000.0,
        };
        deck.chutes.drogue_trigger_delay_s = Some(1.5);
        deck.chutes.main_trigger_delay_s = Some(2.5);
        deck.wind.component = WindComponent::InPlane;
        deck.wind.profile.push(WindPoint {
            altitude_agl_ft: 0.0,
            north_fps: 1.0,
            east_fps: 2.0,
        });
        deck.acknowledged_warnings
            .push(crate::deck::Acknowledgement {
                code: crate::deck::WarningCode::MotorMismatch,
                reason: "the manual's own value".into(),
            });
        deck
    }

    #[test]
    fn every_deck_field_has_a_place() {
        let deck = deck_with_every_field();
        let mut fields = Vec::new();
        json_leaves(&serde_json::to_value(&deck).unwrap(), "", "", &mut fields);
        let placed = layout().placed_fields();
        let missing: Vec<&String> = fields
            .iter()
            .map(|l| &l.field)
            .filter(|f| !placed.contains(*f))
            .collect();
        assert!(
            missing.is_empty(),
            "deck fields without a place in the layout: {missing:?}"
        );
        assert_eq!(layout().fields_without_a_cell(&deck), Vec::new());
    }

    #[test]
    fn a_field_without_a_cell_is_lost_only_when_it_is_not_its_default() {
        let mut l = layout().clone();
        l.rows.retain(|r| r.key != "chutes.main_trigger_delay_s");
        l.rows.retain(|r| r.key != "options.max_time_s");
        let mut deck = manual_single_stage();
        // Left out, both fields read back as the deck's defaults: nothing is lost.
        assert_eq!(l.fields_without_a_cell(&deck), Vec::new());
        deck.chutes.main_trigger_delay_s = Some(2.5);
        deck.options.max_time_s = 600.0;
        assert_eq!(
            l.fields_without_a_cell(&deck),
            vec![
                ("chutes.main_trigger_delay_s".to_string(), Json::from(2.5)),
                ("options.max_time_s".to_string(), Json::from(600.0)),
            ]
        );
    }

    #[test]
    fn the_layout_places_every_computed_cell_and_only_those() {
        let prepared = crate::sim::Prepared::unvalidated(manual_single_stage(), Default::default());
        let ours: BTreeSet<String> = prepared
            .computed_cells()
            .map(|(k, _)| format!("cached.{k}"))
            .collect();
        let placed: BTreeSet<String> = layout()
            .all_rows()
            .filter(|r| r.key.starts_with("cached."))
            .map(|r| r.key.clone())
            .collect();
        assert_eq!(placed, ours);
    }
}
