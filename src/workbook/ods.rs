//! Numbers LibreOffice saved as .ods booleans: under a TRUE/FALSE number format (older copies of
//! the template formatted DT_MC and its kin so), a number typed into a cell is written
//! `office:value-type="boolean" office:boolean-value="60"`. calamine reads that as FALSE; the
//! cell holds 60, so the reader takes the number from the file itself.

use quick_xml::events::{BytesStart, Event};
use std::io::BufReader;
use std::path::Path;

/// The cells (0-based row, column) of sheet `sheet` whose boolean value is a number, with that
/// number. Anything that cannot be read gives no cells: calamine's reading then stands.
pub(crate) fn boolean_numbers(path: &Path, sheet: &str) -> Vec<(u32, u32, f64)> {
    scan(path, sheet).unwrap_or_default()
}

fn scan(path: &Path, sheet: &str) -> Option<Vec<(u32, u32, f64)>> {
    let file = std::fs::File::open(path).ok()?;
    let mut zip = zip::ZipArchive::new(file).ok()?;
    let content = zip.by_name("content.xml").ok()?;
    let mut reader = quick_xml::Reader::from_reader(BufReader::new(content));
    let mut buf = Vec::new();
    let mut found = Vec::new();
    let (mut in_sheet, mut row, mut col, mut rows_here) = (false, 0u32, 0u32, 1u32);
    loop {
        let event = reader.read_event_into(&mut buf).ok()?;
        let (start, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(e) => {
                match e.name().as_ref() {
                    "table:table" if in_sheet => return Some(found),
                    "table:table-row" if in_sheet => row = row.saturating_add(rows_here),
                    _ => {}
                }
                (None, false)
            }
            Event::Eof => return Some(found),
            _ => (None, false),
        };
        if let Some(e) = start {
            match e.name().as_ref() {
                "table:table" => {
                    in_sheet = attr(&e, "table:name").as_deref() == Some(sheet);
                    row = 0;
                }
                "table:table-row" if in_sheet => {
                    rows_here = repeat(&e, "table:number-rows-repeated");
                    col = 0;
                    if empty {
                        row = row.saturating_add(rows_here);
                    }
                }
                "table:table-cell" | "table:covered-table-cell" if in_sheet => {
                    let n = repeat(&e, "table:number-columns-repeated");
                    let boolean = attr(&e, "office:value-type").as_deref() == Some("boolean");
                    if boolean {
                        let value = attr(&e, "office:boolean-value").unwrap_or_default();
                        let word = value.trim().to_ascii_lowercase();
                        if word != "true" && word != "false" {
                            if let Ok(v) = value.trim().parse::<f64>() {
                                if v.is_finite() && n == 1 && rows_here == 1 {
                                    found.push((row, col, v));
                                }
                            }
                        }
                    }
                    col = col.saturating_add(n);
                }
                _ => {}
            }
        }
        buf.clear();
    }
}

fn attr(e: &BytesStart, key: &str) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == key)
        .map(|a| a.value.to_string())
}

fn repeat(e: &BytesStart, key: &str) -> u32 {
    attr(e, key)
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
        .max(1)
}
