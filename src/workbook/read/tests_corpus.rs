//! A corpus of layouts: the template's Input sheet rewritten the ways real SKYAERO workbooks
//! differ (labels and headers reworded, units spelled otherwise, phase names numbered otherwise
//! or not at all, blocks moved, columns and rows inserted, merged titles, rich-text symbols,
//! decoy sheets, the manual's motor name under "Motor data here"). Each variant must read to
//! the very deck the template was written from, or be refused with a message naming the cell
//! that was changed. No variant may read to a different deck.

use super::tests::{load_sheets, save_deck, two_stage_deck, Sheet};
use crate::deck::example::manual_single_stage;
use crate::deck::{Deck, PhaseId, PHASE_NAMES};
use crate::layout::CellRef;
use calamine::Data;
use rust_xlsxwriter::{Format, Workbook};
use std::path::Path;

/// A rich-text cell: row, column and its runs (text, subscript).
type RichCell = (u32, u16, Vec<(String, bool)>);

/// What a variant does beyond rewriting cells.
#[derive(Clone, Default)]
struct Extras {
    /// Merged ranges on the Input sheet: (row, first col, last col, text).
    merges: Vec<(u32, u16, u16, String)>,
    /// Rich-text cells on the Input sheet: (row, col, [(text, subscript)]).
    rich: Vec<RichCell>,
}

/// One variant: a name, the rewritten sheets, and what a refusal must name.
struct Variant {
    name: String,
    sheets: Vec<Sheet>,
    extras: Extras,
    /// Texts of which a refusal must carry one (the cells changed).
    names: Vec<String>,
}

fn save(sheets: &[Sheet], extras: &Extras, path: &Path) {
    let mut wb = Workbook::new();
    let sub = Format::new().set_font_script(rust_xlsxwriter::FormatScript::Subscript);
    let plain = Format::new();
    for s in sheets {
        let ws = wb.add_worksheet();
        ws.set_name(&s.name).unwrap();
        let is_input = s.name == "Input";
        let skip = |r: u32, c: u16| {
            is_input
                && (extras
                    .merges
                    .iter()
                    .any(|m| m.0 == r && (m.1..=m.2).contains(&c))
                    || extras.rich.iter().any(|x| x.0 == r && x.1 == c))
        };
        for (r, c, d) in &s.cells {
            if skip(*r, *c) {
                continue;
            }
            match d {
                Data::Float(v) => ws.write_number(*r, *c, *v).map(|_| ()),
                Data::Int(v) => ws.write_number(*r, *c, *v as f64).map(|_| ()),
                Data::Bool(b) => ws.write_boolean(*r, *c, *b).map(|_| ()),
                Data::String(t) => ws.write_string(*r, *c, t).map(|_| ()),
                _ => Ok(()),
            }
            .unwrap();
        }
        if is_input {
            for (r, c1, c2, text) in &extras.merges {
                ws.merge_range(*r, *c1, *r, *c2, text, &plain).unwrap();
            }
            for (r, c, parts) in &extras.rich {
                let segments: Vec<(&Format, &str)> = parts
                    .iter()
                    .map(|(t, s)| (if *s { &sub } else { &plain }, t.as_str()))
                    .collect();
                ws.write_rich_string(*r, *c, &segments).unwrap();
            }
        }
    }
    wb.save(path).unwrap();
}

fn clone_sheets(sheets: &[Sheet]) -> Vec<Sheet> {
    sheets
        .iter()
        .map(|s| Sheet {
            name: s.name.clone(),
            cells: s.cells.clone(),
        })
        .collect()
}

fn input(sheets: &mut [Sheet]) -> &mut Sheet {
    sheets.iter_mut().find(|s| s.name == "Input").unwrap()
}

/// Replace every Input cell reading `from` with `to`; the changed cells' names.
fn relabel(sheets: &mut [Sheet], from: &str, to: &str) -> Vec<String> {
    let mut changed = Vec::new();
    for (r, c, d) in &mut input(sheets).cells {
        if matches!(d, Data::String(s) if s == from) {
            *d = Data::String(to.to_string());
            changed.push(format!("Input!{}", CellRef::new(*r, *c)));
        }
    }
    changed
}

/// The cells of the Input sheet reading `text`.
fn cells_reading(sheets: &[Sheet], text: &str) -> Vec<(u32, u16)> {
    sheets
        .iter()
        .find(|s| s.name == "Input")
        .unwrap()
        .cells
        .iter()
        .filter(|(_, _, d)| matches!(d, Data::String(s) if s == text))
        .map(|(r, c, _)| (*r, *c))
        .collect()
}

/// Labels and headers of the template reworded as other workbooks word them.
const REWORDINGS: &[(&str, &[&str])] = &[
    (
        "Nozzle Exit Area",
        &[
            "Engine Nozzle Exit Area, ft^2",
            "Nozzle Exit Area, ft²",
            "Exit Area of the Engine Nozzle",
            "NOZZLE EXIT AREA (ft^2)",
            "Nozzle exit area A_e, sq ft",
        ],
    ),
    (
        "S_ref",
        &[
            "Reference Area (Sref), ft^2",
            "Sref, ft2",
            "S ref",
            "Reference Area, ft^2",
            "S_ref, ft²",
        ],
    ),
    (
        "W_p",
        &[
            "Propellant Weight, Ibs",
            "Propellant Weight (lbs)",
            "Wp, lb",
            "Propellant Wt, lbf",
        ],
    ),
    ("W_S", &["Structure Weight, Ibs", "Structural Weight"]),
    ("W_PL", &["Payload Weight, lbs", "Payload Wt"]),
    (
        "Geodetic Latitude",
        &[
            "Launch Site Geodetic Latitude, deg",
            "Geodetic Latitude (deg)",
        ],
    ),
    (
        "Initial Altitude (MSL)",
        &["Initial Altitude (MSL), feet", "Initial Altitude MSL ft"],
    ),
    (
        "Physical Launcher Length",
        &["Physical Launcher Length, ft", "Launcher Rail Length"],
    ),
    (
        "Initial Yaw Wavelength",
        &["Initial Yaw Wavelength (ft)", "Yaw Wave Length"],
    ),
    (
        "Desired Trajectory Azimuth",
        &[
            "Desired Trajectory Azimuth, deg",
            "Trajectory Azimuth Angle",
        ],
    ),
    (
        "Launch Site Temperature, deg F (at 6ft AGL)",
        &["Launch Site Temp, deg F", "Launch Site Temperature, deg C"],
    ),
    (
        "General Integration Time Step",
        &["General Integration Time Step, dt", "Integration Time Step"],
    ),
    ("τ", &["Tau", "Chute Inflation Time Constant, s"]),
    ("D_MC", &["Main Parachute Diameter", "D MC"]),
    ("Cd main chute", &["Main Chute Cd", "Cd, main parachute"]),
    (
        "Is the Input Vacuum Thrust?",
        &[
            "Input Vacuum Thrust",
            "Is the input vacuum thrust? (TRUE/FALSE)",
        ],
    ),
    ("TRUE/FALSE", &["Phase Logic", "T/F", "On/Off", "Enabled?"]),
    (
        "Duration, s",
        &["Duration (sec)", "Phase Duration, seconds", "Length, s"],
    ),
    ("Phases/Events", &["Phase / Event", "Event"]),
    (
        "N-S component, ft/s",
        &["North-South Wind, ft/s", "N-S Wind (ft/s)", "N/S component"],
    ),
    ("E-W component, ft/s", &["East-West Wind, ft/s", "E-W wind"]),
    (
        "Sea Level/Vacuum Thrust Input, lbs",
        &[
            "Sea Level/Vacuum Thrust Input, Ibs",
            "Thrust Input, lbf",
            "Thrust (N)",
        ],
    ),
    ("Time, s", &["Time (sec)", "Time from ignition, s"]),
    ("Mach", &["Mach Number", "MACH"]),
    ("Power-on Cd", &["Cd (power on)", "Power On Cd"]),
];

/// Every variant of one deck's sheets.
fn variants(base: &[Sheet]) -> Vec<Variant> {
    let mut out = Vec::new();
    let plain = |name: String, sheets: Vec<Sheet>, names: Vec<String>| Variant {
        name,
        sheets,
        extras: Extras::default(),
        names,
    };
    for (from, tos) in REWORDINGS {
        for to in *tos {
            let mut sheets = clone_sheets(base);
            let changed = relabel(&mut sheets, from, to);
            assert!(
                !changed.is_empty(),
                "the template has no cell reading {from:?}"
            );
            out.push(plain(format!("{from:?} → {to:?}"), sheets, changed));
        }
    }
    // Phase names numbered otherwise, or not at all.
    type Naming = fn(usize, &str) -> String;
    let namings: [(&str, Naming); 6] = [
        ("names without numbers", |_, n| n.to_string()),
        ("numbers with an en dash", |i, n| format!("{} – {n}", i + 1)),
        ("numbers with a full stop", |i, n| format!("{}. {n}", i + 1)),
        ("numbers in brackets", |i, n| format!("({}) {n}", i + 1)),
        ("zero-padded numbers", |i, n| format!("{:02} - {n}", i + 1)),
        ("upper-case names", |_, n| n.to_uppercase()),
    ];
    for (what, naming) in namings {
        let mut sheets = clone_sheets(base);
        let mut changed = Vec::new();
        for (i, id) in PhaseId::all().enumerate() {
            changed.extend(relabel(
                &mut sheets,
                &id.to_string(),
                &naming(i, PHASE_NAMES[i]),
            ));
        }
        out.push(plain(format!("phase {what}"), sheets, changed));
    }
    // The phase table with neither its headers nor all its names as the layout has them: found
    // by its 13 rows of names (three misspelled, as OCR leaves them) and the booleans and
    // numbers beside them.
    for (on_off, duration) in [("T/F", "Time"), ("Phase Logic", "Seconds"), ("", "")] {
        let mut sheets = clone_sheets(base);
        let mut changed = relabel(&mut sheets, "TRUE/FALSE", on_off);
        changed.extend(relabel(&mut sheets, "Duration, s", duration));
        for (i, id) in PhaseId::all().enumerate() {
            let name = if i % 4 == 1 {
                PHASE_NAMES[i].replace('o', "0").replace('a', "q")
            } else {
                PHASE_NAMES[i].to_string()
            };
            changed.extend(relabel(&mut sheets, &id.to_string(), &name));
        }
        out.push(plain(
            format!("phase table headed {on_off:?} and {duration:?}, names misspelled"),
            sheets,
            changed,
        ));
    }
    // Blocks moved: the stage blocks, the wind block.
    for (dr, dc) in [(0, 2), (5, 0), (3, 4), (12, 1)] {
        let mut sheets = clone_sheets(base);
        for (r, c, _) in &mut input(&mut sheets).cells {
            if *c >= 16 {
                *r += dr;
                *c += dc;
            }
        }
        out.push(plain(
            format!("stage blocks moved by {dr},{dc}"),
            sheets,
            vec![],
        ));
    }
    for (dr, dc) in [(2, 0), (0, 1), (4, 2)] {
        let mut sheets = clone_sheets(base);
        for (r, c, _) in &mut input(&mut sheets).cells {
            match *c {
                16.. => *c += dc,
                7..=15 => {
                    *r += dr;
                    *c += dc;
                }
                _ => {}
            }
        }
        out.push(plain(
            format!("wind block moved by {dr},{dc}"),
            sheets,
            vec![],
        ));
    }
    // A column inserted, with notes in it.
    for at in [0u16, 5, 6, 12, 40] {
        let mut sheets = clone_sheets(base);
        let s = input(&mut sheets);
        for (_, c, _) in &mut s.cells {
            if *c >= at {
                *c += 1;
            }
        }
        s.cells.push((
            20,
            at,
            Data::String("checked by the range safety officer".into()),
        ));
        out.push(plain(format!("a column inserted at {at}"), sheets, vec![]));
    }
    // A blank row inserted across the sheet: where it cuts a table that goes on below, the
    // table is refused as ambiguous; elsewhere nothing changes.
    for at in [2u32, 30, 22, 24] {
        let mut sheets = clone_sheets(base);
        for (r, _, _) in &mut input(&mut sheets).cells {
            if *r >= at {
                *r += 1;
            }
        }
        out.push(plain(
            format!("a blank row inserted at {}", at + 1),
            sheets,
            vec!["blank row".into()],
        ));
    }
    // Notes and clutter beside values.
    {
        let mut sheets = clone_sheets(base);
        let s = input(&mut sheets);
        for (r, c, text) in [
            (150, 1, "Notes: see the flight card"),
            (0, 70, "rev 12"),
            (1, 60, "Exit Area is measured"),
            (2, 60, "Engine Nozzle Exit Area"),
        ] {
            assert!(
                !s.cells.iter().any(|x| (x.0, x.1) == (r, c)),
                "{r},{c} is taken"
            );
            s.cells.push((r, c, Data::String(text.into())));
        }
        s.cells.push((2, 61, Data::Float(7.0)));
        out.push(plain("clutter".into(), sheets, vec![]));
    }
    // Decoy sheets: an old copy with other values before the Input sheet, a notes sheet.
    {
        let mut sheets = clone_sheets(base);
        let mut old = clone_sheets(base)
            .into_iter()
            .find(|s| s.name == "Input")
            .unwrap();
        old.name = "Input (old)".into();
        for (_, _, d) in &mut old.cells {
            if let Data::Float(v) = d {
                *v += 1.0;
            }
        }
        sheets.insert(0, old);
        sheets.insert(
            0,
            Sheet {
                name: "Notes".into(),
                cells: vec![
                    (0, 0, Data::String("Nozzle Exit Area".into())),
                    (0, 1, Data::Float(9.0)),
                ],
            },
        );
        out.push(plain("decoy sheets".into(), sheets, vec![]));
    }
    // Merged titles and rich-text symbols.
    {
        let sheets = clone_sheets(base);
        let mut extras = Extras::default();
        for heading in [
            "Stage 1 (1st rocket section)",
            "Stage 2 (2nd rocket section)",
        ] {
            for (r, c) in cells_reading(&sheets, heading) {
                extras.merges.push((r, c, c + 3, heading.to_string()));
            }
        }
        for (r, c) in cells_reading(&sheets, "SKYAERO Input") {
            extras.merges.push((r, c, c + 4, "SKYAERO Input".into()));
        }
        for (label, head, tail) in [
            ("W_p", "W", "p"),
            ("S_ref", "S", "ref"),
            ("D_MC", "D", "MC"),
        ] {
            for (r, c) in cells_reading(&sheets, label) {
                extras.rich.push((
                    r,
                    c,
                    vec![(head.to_string(), false), (tail.to_string(), true)],
                ));
            }
        }
        out.push(Variant {
            name: "merged titles and rich-text symbols".into(),
            sheets,
            extras,
            names: vec![],
        });
    }
    // The manual's layout of the motor name: no "Motor Name" row, the name under "Motor data
    // here" above the thrust table.
    {
        let mut sheets = clone_sheets(base);
        let s = input(&mut sheets);
        let names: Vec<(u32, u16)> = s
            .cells
            .iter()
            .filter(|(_, _, d)| matches!(d, Data::String(t) if t == "Motor Name"))
            .map(|(r, c, _)| (*r, *c))
            .collect();
        let mut moved = Vec::new();
        for (r, c) in names {
            let value = s
                .cells
                .iter()
                .find(|(rr, cc, _)| *rr == r && *cc == c + 1)
                .map(|x| x.2.clone());
            s.cells
                .retain(|(rr, cc, _)| !(*rr == r && (c..=c + 3).contains(cc)));
            // The block's "Motor data here" is 7 rows below its "Motor Name" row.
            moved.push((r + 7, c + 1, value));
        }
        for (r, _, _) in &mut s.cells {
            if *r >= 20 {
                *r += 2;
            }
        }
        for (r, c, v) in moved {
            if let Some(Data::String(name)) = v {
                if !name.is_empty() {
                    s.cells.push((r + 2, c, Data::String(name)));
                }
            }
        }
        out.push(plain(
            "motor name under Motor data here".into(),
            sheets,
            vec![],
        ));
    }
    out.extend(table_variants(base));
    out
}

/// Remove every Input cell reading one of `texts`; the removed cells' names.
fn remove_texts(sheets: &mut [Sheet], texts: &[&str]) -> Vec<String> {
    let s = input(sheets);
    let names = s
        .cells
        .iter()
        .filter(|(_, _, d)| matches!(d, Data::String(t) if texts.contains(&t.as_str())))
        .map(|(r, c, _)| format!("Input!{}", CellRef::new(*r, *c)))
        .collect();
    s.cells
        .retain(|(_, _, d)| !matches!(d, Data::String(t) if texts.contains(&t.as_str())));
    names
}

const THRUST_HEADERS: [&str; 4] = [
    "Time, s",
    "Time+ignition",
    "Sea Level/Vacuum Thrust Input, lbs",
    "Vacuum Thrust, lbs",
];
const DRAG_HEADERS: [&str; 4] = [
    "Mach",
    "Power-on Cd",
    "Base pressure coefficient",
    "Power-off Cd",
];
const WIND_HEADERS: [&str; 3] = [
    "Altitude (AGL), ft",
    "N-S component, ft/s",
    "E-W component, ft/s",
];

/// The Input cells of the column under a header text, header row down (all of its blocks).
fn columns_under(sheets: &[Sheet], header: &str) -> Vec<(u32, u16)> {
    cells_reading(sheets, header)
}

/// Thrust, drag and wind tables found by what they hold: headers removed, reworded past
/// recognition, over a blank row, blocks moved, columns added, removed or swapped.
fn table_variants(base: &[Sheet]) -> Vec<Variant> {
    let mut out = Vec::new();
    let plain = |name: &str, sheets: Vec<Sheet>, names: Vec<String>| Variant {
        name: name.to_string(),
        sheets,
        extras: Extras::default(),
        names,
    };
    // Headers removed: the tables are the blocks under their headings (and the drag block right
    // of the thrust block when its heading is gone too).
    for (what, texts) in [
        ("thrust headers removed", THRUST_HEADERS.to_vec()),
        ("drag headers removed", DRAG_HEADERS.to_vec()),
        ("wind input headers removed", WIND_HEADERS[..3].to_vec()),
        (
            "thrust and drag headers removed",
            [THRUST_HEADERS, DRAG_HEADERS].concat(),
        ),
        (
            "drag headers and heading removed",
            [&DRAG_HEADERS[..], &["Drag data here: Cd vs Mach"]].concat(),
        ),
        (
            "thrust headers and heading removed",
            [
                &THRUST_HEADERS[..],
                &["Motor data here: thrust vs time from ignition"],
            ]
            .concat(),
        ),
    ] {
        let mut sheets = clone_sheets(base);
        let mut names = remove_texts(&mut sheets, &texts);
        // With neither headers nor heading nothing says where the thrust table is: the refusal
        // names the block's title as the place to look.
        names.extend(
            cells_reading(&sheets, "Thrust and Drag Data")
                .into_iter()
                .map(|(r, c)| format!("Input!{}", CellRef::new(r, c))),
        );
        out.push(plain(what, sheets, names));
    }
    // The wind table's headers and title both gone: nothing names the block, so a deck that
    // flies wind is refused naming the block's first cell, never flown without it.
    {
        let mut sheets = clone_sheets(base);
        let first_data = cells_reading(&sheets, WIND_HEADERS[0])
            .into_iter()
            .min_by_key(|(_, c)| *c)
            .map(|(r, c)| format!("Input!{}", CellRef::new(r + 1, c)));
        remove_texts(
            &mut sheets,
            &[&WIND_HEADERS[..], &["Wind Table of Input"]].concat(),
        );
        out.push(plain(
            "wind headers and title removed",
            sheets,
            first_data.into_iter().collect(),
        ));
    }
    // Headers reworded past recognition: the blocks' columns by the manual's order.
    for (what, words) in [
        ("thrust", &["t", "t + ign", "F", "F vac"][..]),
        ("drag", &["Ma", "CDon", "CPb", "CDoff"][..]),
        ("wind", &["h", "v", "u"][..]),
    ] {
        let headers: &[&str] = match what {
            "thrust" => &THRUST_HEADERS,
            "drag" => &DRAG_HEADERS,
            _ => &WIND_HEADERS,
        };
        let mut sheets = clone_sheets(base);
        let mut names = Vec::new();
        for (h, w) in headers.iter().zip(words) {
            names.extend(relabel(&mut sheets, h, w));
        }
        out.push(plain(
            &format!("{what} headers reworded past recognition"),
            sheets,
            names,
        ));
    }
    // One header reworded: the others name their columns, the order places the last.
    for (from, to) in [
        ("Sea Level/Vacuum Thrust Input, lbs", "Motor force"),
        ("Time, s", "Clock"),
        ("Mach", "Speed ratio"),
        ("Altitude (AGL), ft", "Height"),
    ] {
        let mut sheets = clone_sheets(base);
        let names = relabel(&mut sheets, from, to);
        out.push(plain(
            &format!("{from:?} reworded to {to:?}"),
            sheets,
            names,
        ));
    }
    // A blank row between the stage tables' headers and their data.
    {
        let mut sheets = clone_sheets(base);
        let header_rows: Vec<u32> = columns_under(&sheets, "Time, s")
            .into_iter()
            .map(|(r, _)| r)
            .collect();
        let row = header_rows[0];
        for (r, c, _) in &mut input(&mut sheets).cells {
            if *c >= 16 && *r > row {
                *r += 1;
            }
        }
        out.push(plain(
            "a blank row under the stage tables' headers",
            sheets,
            vec![],
        ));
    }
    // The drag block and its heading moved down, its headers removed.
    {
        let mut sheets = clone_sheets(base);
        let drag_cols: Vec<u16> = columns_under(&sheets, "Mach")
            .into_iter()
            .map(|(_, c)| c)
            .collect();
        let names = remove_texts(&mut sheets, &DRAG_HEADERS);
        for (r, c, _) in &mut input(&mut sheets).cells {
            if drag_cols.iter().any(|d| (*d..*d + 4).contains(c)) && *r >= 15 {
                *r += 3;
            }
        }
        out.push(plain(
            "drag block moved down, headers removed",
            sheets,
            names,
        ));
    }
    // A column of thrust in newtons inserted into the thrust block: with headers the table is
    // read by them; without, five columns say nothing and the block is refused.
    for keep_headers in [true, false] {
        let mut sheets = clone_sheets(base);
        let names = if keep_headers {
            vec![]
        } else {
            remove_texts(&mut sheets, &THRUST_HEADERS)
        };
        let thrust_cols: Vec<(u32, u16)> =
            columns_under(base, "Sea Level/Vacuum Thrust Input, lbs");
        let s = input(&mut sheets);
        let mut added = Vec::new();
        for (header_row, col) in &thrust_cols {
            for (r, c, d) in &mut s.cells {
                if *r >= *header_row && *r < header_row + 40 && *c >= *col && *c < col + 12 {
                    if let (true, Data::Float(v)) = (*c == *col, &d) {
                        added.push((*r, *col, Data::Float(v * 4.448_221_615_260_5)));
                    }
                    *c += 1;
                }
            }
            if keep_headers {
                added.push((*header_row, *col, Data::String("Thrust (N)".into())));
            }
        }
        s.cells.extend(added);
        let what = if keep_headers { "with" } else { "without" };
        out.push(plain(
            &format!("a newton column in the thrust block, {what} headers"),
            sheets,
            names,
        ));
    }
    // Time and thrust swapped in a header-less two-column block: the order says time first,
    // and a thrust column does not increase: refused.
    {
        let mut sheets = clone_sheets(base);
        let names = remove_texts(&mut sheets, &THRUST_HEADERS);
        let cols: Vec<(u32, u16)> = columns_under(base, "Time, s");
        let s = input(&mut sheets);
        for (row, col) in cols {
            let (tp, vac) = (col + 1, col + 3);
            s.cells
                .retain(|(r, c, _)| !(*r > row && (*c == tp || *c == vac)));
            for (r, c, _) in &mut s.cells {
                if *r > row && *c == col {
                    *c = col + 1;
                } else if *r > row && *c == col + 2 {
                    *c = col;
                }
            }
            // The drag block stays where it was: the two columns now sit at the block's left.
        }
        out.push(plain(
            "thrust before time in a header-less block",
            sheets,
            names,
        ));
    }
    out
}

#[test]
fn every_layout_variant_reads_to_the_same_deck_or_is_refused_naming_the_cell() {
    let dir = tempfile::tempdir().unwrap();
    let mut manual = manual_single_stage();
    manual.stages[0].motor_name = "Aero Tech M1939".into();
    let decks: [(&str, Deck); 2] = [("two-stage", two_stage_deck()), ("manual", manual)];
    let (mut read, mut refused, mut total) = (0, Vec::new(), 0);
    for (tag, deck) in &decks {
        let original = dir.path().join(format!("{tag}.xlsx"));
        save_deck(deck, &original);
        let base = load_sheets(&original);
        for (i, v) in variants(&base).into_iter().enumerate() {
            total += 1;
            let path = dir.path().join(format!("{tag}-{i}.xlsx"));
            save(&v.sheets, &v.extras, &path);
            match super::read_deck_file(&path) {
                Ok(r) => {
                    let mut got = r.deck;
                    got.initial.workbook_launcher_length_ft = None;
                    assert_eq!(&got, deck, "{tag}: {} read to a different deck", v.name);
                    read += 1;
                }
                Err(e) => {
                    let msg = e.to_string();
                    assert!(
                        v.names.iter().any(|n| msg.contains(n.as_str())),
                        "{tag}: {} is refused without naming {:?}: {msg}",
                        v.name,
                        v.names
                    );
                    refused.push(format!("{tag}: {}", v.name));
                }
            }
        }
    }
    assert!(total >= 100, "only {total} variants");
    // The variants a reader must refuse: a unit skyaero does not read, a word that is not the
    // label's, and rows inserted into the tables.
    eprintln!("{read} of {total} variants read; refused: {refused:#?}");
    assert!(
        read * 10 >= total * 8,
        "{read} of {total} read: {refused:#?}"
    );
}
