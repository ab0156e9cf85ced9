//! The `Dispersion` table of an input workbook: a cell reading "Dispersion" on the input sheet,
//! a header row under it, one uncertainty per row down to the first blank Parameter cell:
//!
//! | Parameter | Stage | Chute | Distribution | 1 sigma |
//! | --- | --- | --- | --- | --- |
//! | thrust_scale | 1 | | normal | 0.02 |
//! | deployment_delay | | drogue | uniform | 0.5 |
//!
//! Parameter, chute and distribution names compare as the reader's labels do (case, spaces and
//! punctuation ignored: "Thrust scale" is `thrust_scale`); Stage, Chute and Distribution columns
//! are optional. Every problem names its cell.

use super::uncertainty::{ChuteId, Distribution, Parameter, Uncertainties, Uncertainty};
use crate::layout::column_name;
use calamine::{open_workbook_auto, Data, Reader, Sheets};
use std::collections::HashMap;
use std::path::Path;

/// Sheet cells by (row, column), 0-based.
type Cells = HashMap<(u32, u32), Data>;

fn squash(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

fn text(d: &Data) -> Option<String> {
    match d {
        Data::String(s) if !s.trim().is_empty() => Some(s.trim().to_string()),
        _ => None,
    }
}

fn load(wb: &mut Sheets<std::io::BufReader<std::fs::File>>, name: &str) -> Option<Cells> {
    let mut cells = Cells::new();
    match wb {
        // Streamed, so a sheet with two far-apart cells costs two cells.
        Sheets::Xlsx(x) => {
            let mut reader = x.worksheet_cells_reader(name).ok()?;
            while let Ok(Some(c)) = reader.next_cell() {
                let (r, col) = c.get_position();
                cells.insert((r, col), Data::from(c.get_value().clone()));
            }
        }
        other => {
            let range = other.worksheet_range(name).ok()?;
            let (r0, c0) = range.start().unwrap_or((0, 0));
            for (r, c, d) in range.used_cells() {
                cells.insert((r0 + r as u32, c0 + c as u32), d.clone());
            }
        }
    }
    Some(cells)
}

/// Why a workbook's Dispersion table cannot be read: the problem names the sheet and cell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{problem}")]
#[non_exhaustive]
pub struct DispersionTableError {
    /// The workbook, as the message names it.
    pub file: String,
    /// What is wrong, with the file, sheet and cell.
    pub problem: String,
}

/// The uncertainties of the workbook's Dispersion table; `Ok(None)` when it has none.
pub fn read_dispersion_table(path: &Path) -> Result<Option<Uncertainties>, DispersionTableError> {
    let shown = path.display().to_string();
    // calamine parses untrusted bytes: a panic on a corrupted file becomes an error.
    std::panic::catch_unwind(|| read(path, &shown))
        .unwrap_or_else(|_| Err(format!("{shown}: the workbook reader failed (corrupted?)")))
        .map_err(|problem| DispersionTableError {
            file: shown.clone(),
            problem,
        })
}

fn read(path: &Path, shown: &str) -> Result<Option<Uncertainties>, String> {
    let mut wb = open_workbook_auto(path).map_err(|e| format!("{shown}: {e}"))?;
    let mut names = wb.sheet_names();
    // The input sheet first, then the others.
    names.sort_by_key(|n| squash(n) != "input");
    for name in names {
        let Some(cells) = load(&mut wb, &name) else {
            continue;
        };
        let mut anchors: Vec<(u32, u32)> = cells
            .iter()
            .filter(|(_, d)| text(d).is_some_and(|t| squash(&t) == "dispersion"))
            .map(|(&k, _)| k)
            .collect();
        anchors.sort();
        if let Some(&at) = anchors.first() {
            return table(&cells, &name, at).map(Some);
        }
    }
    Ok(None)
}

fn a1(row: u32, col: u32) -> String {
    format!("{}{}", column_name(col as u16), row + 1)
}

fn table(cells: &Cells, sheet: &str, (r0, c0): (u32, u32)) -> Result<Uncertainties, String> {
    let header_row = r0 + 1;
    let mut columns: HashMap<&str, u32> = HashMap::new();
    for c in c0..c0 + 12 {
        let Some(h) = cells.get(&(header_row, c)).and_then(text) else {
            continue;
        };
        let id = match squash(&h).as_str() {
            "parameter" => "parameter",
            "stage" => "stage",
            "chute" => "chute",
            "distribution" => "distribution",
            "1sigma" | "sigma" | "1σ" | "σ" | "onesigma" => "sigma",
            _ => continue,
        };
        columns.entry(id).or_insert(c);
    }
    let need = |id: &str, label: &str| {
        columns.get(id).copied().ok_or_else(|| {
            format!(
                "{sheet}!{} (Dispersion table): no \"{label}\" column in the header row {}",
                a1(r0, c0),
                header_row + 1
            )
        })
    };
    let pc = need("parameter", "Parameter")?;
    let sc = need("sigma", "1 sigma")?;
    let mut out = Uncertainties::default();
    for row in header_row + 1.. {
        let Some(pname) = cells.get(&(row, pc)).and_then(text) else {
            break;
        };
        let cell = |c: u32| cells.get(&(row, c));
        let at = |c: u32| format!("{sheet}!{}", a1(row, c));
        let parameter = Parameter::ALL
            .into_iter()
            .find(|p| squash(p.name()) == squash(&pname))
            .ok_or_else(|| {
                let known: Vec<&str> = Parameter::ALL.iter().map(|p| p.name()).collect();
                format!(
                    "{} (Dispersion Parameter): unknown parameter {pname:?}, expected one of {}",
                    at(pc),
                    known.join(", ")
                )
            })?;
        let sigma = match cell(sc) {
            Some(Data::Float(v)) => *v,
            Some(Data::Int(v)) => *v as f64,
            Some(Data::String(s)) => s.trim().parse().map_err(|_| {
                format!(
                    "{} (Dispersion 1 sigma): found the text {s:?}, expected a number",
                    at(sc)
                )
            })?,
            _ => {
                return Err(format!(
                    "{} (Dispersion 1 sigma): expected a number",
                    at(sc)
                ))
            }
        };
        let stage = match columns.get("stage").and_then(|&c| cell(c).map(|d| (c, d))) {
            Some((_, Data::Float(v))) if v.fract() == 0.0 && *v >= 1.0 => Some(*v as usize),
            Some((_, Data::Int(v))) if *v >= 1 => Some(*v as usize),
            Some((_, Data::Empty)) | None => None,
            Some((_, Data::String(s))) if s.trim().is_empty() => None,
            Some((c, _)) => {
                return Err(format!(
                    "{} (Dispersion Stage): expected a stage number 1-3 or a blank",
                    at(c)
                ))
            }
        };
        let chute = match columns.get("chute").and_then(|&c| cell(c).and_then(text).map(|t| (c, t)))
        {
            None => None,
            Some((c, t)) => Some(
                [ChuteId::Drogue, ChuteId::Main, ChuteId::PreIgnition]
                    .into_iter()
                    .find(|id| squash(id.name()) == squash(&t))
                    .ok_or_else(|| {
                        format!(
                            "{} (Dispersion Chute): found {t:?}, expected drogue, main or pre_ignition",
                            at(c)
                        )
                    })?,
            ),
        };
        let distribution = match columns
            .get("distribution")
            .and_then(|&c| cell(c).and_then(text).map(|t| (c, t)))
        {
            None => Distribution::Normal,
            Some((_, t)) if squash(&t) == "normal" || squash(&t) == "gaussian" => {
                Distribution::Normal
            }
            Some((_, t)) if squash(&t) == "uniform" => Distribution::Uniform,
            Some((c, t)) => {
                return Err(format!(
                    "{} (Dispersion Distribution): found {t:?}, expected normal or uniform",
                    at(c)
                ))
            }
        };
        out.uncertainty.push(Uncertainty {
            parameter,
            sigma,
            distribution,
            stage,
            chute,
        });
    }
    Ok(out)
}
