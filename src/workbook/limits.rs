//! Size and cell-count limits checked before calamine loads a workbook.
//!
//! calamine trusts what a file says about itself: an .xls DIMENSIONS record or two cells at
//! opposite corners make it allocate rows × columns cells at once, an .ods
//! `number-columns-repeated="1000000000"` pushes a billion cells, a CFB header's sector counts
//! become allocation sizes, and a zip part is inflated without regard to the size it declares.
//! A crafted file can therefore make it allocate without limit, which aborts the process — no
//! `catch_unwind` helps. So before calamine sees a file, this module measures what loading it
//! would cost, reading the file the way calamine will (bounded in memory itself), and refuses
//! a file over the limits with a message that says so. The limits are far above any SKYAERO
//! workbook (a VBA run's Solution sheet is some 20 columns by a few thousand rows).

use std::io::{Read, Seek};
use std::path::Path;

/// Largest workbook file read, bytes.
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// Largest total of a zip workbook's parts once inflated, bytes.
pub const MAX_INFLATED_BYTES: u64 = 512 << 20;
/// Most cells calamine may allocate for one workbook (all its sheets).
pub const MAX_CELLS: u64 = 4_000_000;

/// Why a workbook is refused before loading.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LimitError {
    /// The file could not be measured (its metadata or bytes could not be read).
    #[error("{reason}")]
    Unreadable {
        /// The operating system's reason.
        reason: String,
    },
    /// The file is larger than a workbook may be.
    #[error(
        "the file is {mib} MiB, more than the {} MiB a workbook may have; delete what the \
         run does not need (old Solution sheets, pictures) and save it again",
        MAX_FILE_BYTES >> 20
    )]
    FileTooLarge {
        /// The file's size, MiB.
        mib: u64,
    },
    /// The zip parts inflate to more than a workbook may.
    #[error(
        "its parts inflate to more than {} MiB, more than a workbook may have (a zip bomb?)",
        MAX_INFLATED_BYTES >> 20
    )]
    Inflates,
    /// Loading it would allocate more cells than a workbook may have.
    #[error(
        "loading it would take about {cells} cells, more than the {MAX_CELLS} a workbook may \
         have (a sheet with content at its far corners or hugely repeated cells); delete the \
         unused rows and columns and save it again"
    )]
    TooManyCells {
        /// The cells loading would allocate.
        cells: u64,
    },
    /// An .ods cell's repeated spaces would expand past the limit.
    #[error("its cells would expand to more than {max} spaces")]
    TooManySpaces {
        /// The limit.
        max: u64,
    },
    /// An .xls compound file whose structure is inconsistent or unreadable.
    #[error("{what}")]
    CompoundFile {
        /// What is wrong with it.
        what: String,
    },
}

fn unreadable(e: std::io::Error) -> LimitError {
    LimitError::Unreadable {
        reason: e.to_string(),
    }
}

fn compound(what: impl Into<String>) -> LimitError {
    LimitError::CompoundFile { what: what.into() }
}

/// Check a workbook file before calamine opens it; its extension (any case) says how. `dense`
/// is for callers that load .xlsx sheets as calamine ranges (dense: rows × columns of the used
/// area), rather than streaming their cells.
pub fn check_workbook(path: &Path, dense: bool) -> Result<(), LimitError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let len = std::fs::metadata(path).map_err(unreadable)?.len();
    if len > MAX_FILE_BYTES {
        return Err(LimitError::FileTooLarge { mib: len >> 20 });
    }
    let mut file = std::fs::File::open(path).map_err(unreadable)?;
    // calamine looks inside any compound file (an encrypted .xlsx is one) with its own CFB
    // reader, whose header counts become allocation sizes.
    let mut head = [0u8; 512];
    if file.read_exact(&mut head).is_ok() && head[..8] == xls::SIGNATURE {
        xls::header(&head, len)?;
    }
    file.rewind().map_err(unreadable)?;
    match ext.as_str() {
        "xls" => xls::check(file, len),
        "ods" => zip_parts(file, Measure::Ods),
        _ if dense => zip_parts(file, Measure::XlsxRanges),
        _ => zip_parts(file, Measure::Bytes),
    }
}

/// What to measure in a zip workbook's parts besides their inflated size.
#[derive(Clone, Copy, PartialEq)]
enum Measure {
    Bytes,
    Ods,
    XlsxRanges,
}

/// Inflate every part of a zip workbook once, counting bytes, so that a zip bomb is refused
/// after at most [`MAX_INFLATED_BYTES`]; an .ods's content.xml and, for dense loading, an
/// .xlsx's worksheets are also measured in cells. A file that is not a zip passes: calamine
/// reports that better than we could.
fn zip_parts<R: Read + Seek>(file: R, measure: Measure) -> Result<(), LimitError> {
    let Ok(mut zip) = zip::ZipArchive::new(file) else {
        return Ok(());
    };
    let mut budget = MAX_INFLATED_BYTES;
    let mut cells: u64 = 0;
    for i in 0..zip.len() {
        let Ok(part) = zip.by_index(i) else {
            continue;
        };
        let name = part.name().map(|n| n.into_owned()).unwrap_or_default();
        let mut limited = part.take(budget + 1);
        let scan = match measure {
            Measure::Ods => name == "content.xml",
            Measure::XlsxRanges => name.starts_with("xl/worksheets/") && name.ends_with(".xml"),
            Measure::Bytes => false,
        };
        let used = if scan {
            let mut counter = Counting {
                inner: &mut limited,
                count: 0,
            };
            if measure == Measure::Ods {
                ods::check_cells(&mut counter)?;
            } else {
                cells = cells.saturating_add(xlsx::dense_cells(&mut counter));
                if cells > MAX_CELLS {
                    return Err(too_many_cells(cells));
                }
            }
            std::io::copy(&mut counter, &mut std::io::sink()).unwrap_or(0);
            counter.count
        } else {
            std::io::copy(&mut limited, &mut std::io::sink()).unwrap_or(0)
        };
        if used > budget {
            return Err(LimitError::Inflates);
        }
        budget -= used;
    }
    Ok(())
}

/// A reader that counts the bytes read through it.
struct Counting<'a, R> {
    inner: &'a mut R,
    count: u64,
}

impl<R: Read> Read for Counting<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.count += n as u64;
        Ok(n)
    }
}

fn too_many_cells(cells: u64) -> LimitError {
    LimitError::TooManyCells { cells }
}

mod xlsx {
    //! The dense range calamine (as of 0.32) builds for an .xlsx sheet: the bounding box of its
    //! cells.

    use quick_xml::events::Event;
    use std::io::{BufReader, Read};

    /// (row, column) of an A1 reference, 0-based, saturating (calamine reads any letters).
    fn a1(r: &[u8]) -> Option<(u64, u64)> {
        let split = r.iter().position(u8::is_ascii_digit)?;
        let (letters, digits) = r.split_at(split);
        let col = letters.iter().try_fold(0u64, |acc, &b| {
            b.is_ascii_alphabetic().then(|| {
                acc.saturating_mul(26)
                    .saturating_add(u64::from(b.to_ascii_uppercase() - b'A') + 1)
            })
        })?;
        let row: u64 = std::str::from_utf8(digits).ok()?.parse().ok()?;
        Some((row.saturating_sub(1), col.saturating_sub(1)))
    }

    /// Rows × columns of the sheet's used area.
    pub fn dense_cells<R: Read>(sheet: R) -> u64 {
        let mut reader = quick_xml::Reader::from_reader(BufReader::new(sheet));
        let mut buf = Vec::new();
        let mut bbox: Option<(u64, u64, u64, u64)> = None;
        loop {
            match reader.read_event_into(&mut buf) {
                Ok(Event::Eof) | Err(_) => break,
                Ok(Event::Start(e) | Event::Empty(e)) if e.name().as_ref() == "c" => {
                    let at = e
                        .attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == "r")
                        .and_then(|a| a1(a.value.as_bytes()));
                    if let Some((r, c)) = at {
                        bbox = Some(match bbox {
                            None => (r, r, c, c),
                            Some((r0, r1, c0, c1)) => (r0.min(r), r1.max(r), c0.min(c), c1.max(c)),
                        });
                    }
                }
                _ => {}
            }
            buf.clear();
        }
        bbox.map_or(0, |(r0, r1, c0, c1)| {
            (r1 - r0 + 1).saturating_mul(c1 - c0 + 1)
        })
    }
}

mod ods {
    //! What calamine's ODS reader allocates (as of 0.32): every cell of a row up to its last
    //! non-empty one (repeats expanded), then each table's non-empty area, row repeats expanded.

    use super::{too_many_cells, LimitError, MAX_CELLS};
    use quick_xml::events::{BytesStart, Event};
    use std::io::{BufReader, Read};

    #[derive(Default)]
    struct Table {
        /// Cells pushed while reading rows.
        pushed: u64,
        /// Widest row, cells.
        width: u64,
        /// Rows (repeats expanded) from the first non-empty row to the current one.
        span: u64,
        /// `span` at the last non-empty row.
        used_span: u64,
        /// A non-empty row was seen.
        started: bool,
    }

    impl Table {
        fn cost(&self) -> u64 {
            self.pushed
                .saturating_add(self.used_span.saturating_mul(self.width))
        }
    }

    fn repeats(e: &BytesStart<'_>, key: &str) -> u64 {
        e.attributes()
            .flatten()
            .find(|a| a.key.as_ref() == key)
            .and_then(|a| a.value.trim().parse().ok())
            .unwrap_or(1)
    }

    /// Whether calamine reads a value from the cell (conservatively: any value attribute).
    fn has_value(e: &BytesStart<'_>) -> bool {
        e.attributes().flatten().any(|a| {
            matches!(
                a.key.as_ref(),
                "office:value"
                    | "office:value-type"
                    | "office:string-value"
                    | "office:date-value"
                    | "office:time-value"
                    | "office:boolean-value"
                    | "table:formula"
            )
        })
    }

    /// Most spaces `<text:s text:c="N"/>` may expand to in one workbook.
    const MAX_SPACES: u64 = 16 << 20;

    /// Measure content.xml; stops at the first table over the limit, or at malformed XML
    /// (which calamine then reports).
    pub fn check_cells<R: Read>(content: R) -> Result<(), LimitError> {
        let mut reader = quick_xml::Reader::from_reader(BufReader::new(content));
        let mut buf = Vec::new();
        let mut total: u64 = 0;
        let mut spaces: u64 = 0;
        let mut table = Table::default();
        // The current row: its repeats, cells pushed so far, empty cells pending.
        let mut row: Option<(u64, u64, u64)> = None;
        loop {
            let (e, empty) = match reader.read_event_into(&mut buf) {
                Ok(Event::Eof) | Err(_) => break,
                Ok(Event::Start(e)) => (e, false),
                Ok(Event::Empty(e)) => (e, true),
                Ok(Event::End(e)) => {
                    match e.name().as_ref() {
                        "table:table-row" => end_row(&mut table, &mut row),
                        "table:table" => {
                            total = total.saturating_add(table.cost());
                            table = Table::default();
                        }
                        _ => {}
                    }
                    if total.saturating_add(table.cost()) > MAX_CELLS {
                        return Err(too_many_cells(total.saturating_add(table.cost())));
                    }
                    buf.clear();
                    continue;
                }
                Ok(_) => {
                    buf.clear();
                    continue;
                }
            };
            match e.name().as_ref() {
                "table:table-row" => {
                    row = Some((repeats(&e, "table:number-rows-repeated"), 0, 0));
                    if empty {
                        end_row(&mut table, &mut row);
                    }
                }
                "table:table-cell" | "table:covered-table-cell" => {
                    if let Some((_, pushed, pending)) = row.as_mut() {
                        let n = repeats(&e, "table:number-columns-repeated");
                        if has_value(&e) {
                            *pushed = pushed.saturating_add(*pending).saturating_add(n);
                            *pending = 0;
                        } else {
                            *pending = pending.saturating_add(n);
                        }
                    }
                }
                "text:s" => {
                    spaces = spaces.saturating_add(repeats(&e, "text:c"));
                    if spaces > MAX_SPACES {
                        return Err(LimitError::TooManySpaces { max: MAX_SPACES });
                    }
                }
                _ => {}
            }
            if total.saturating_add(table.cost()) > MAX_CELLS {
                return Err(too_many_cells(total.saturating_add(table.cost())));
            }
            buf.clear();
        }
        Ok(())
    }

    fn end_row(table: &mut Table, row: &mut Option<(u64, u64, u64)>) {
        let Some((reps, pushed, _)) = row.take() else {
            return;
        };
        table.pushed = table.pushed.saturating_add(pushed);
        if table.started {
            table.span = table.span.saturating_add(reps);
        }
        if pushed > 0 {
            if !table.started {
                table.started = true;
                table.span = reps;
            }
            table.used_span = table.span;
            table.width = table.width.max(pushed);
        }
    }
}

mod xls {
    //! What calamine's XLS reader allocates (as of 0.32): its CFB header's sector counts, each
    //! sheet's DIMENSIONS record, and each sheet's cell bounding box (its dense range).

    use super::{compound, too_many_cells, unreadable, LimitError, MAX_CELLS};
    use std::io::{Read, Seek};

    fn u16_at(d: &[u8], at: usize) -> Option<u64> {
        d.get(at..at + 2)
            .map(|b| u64::from(u16::from_le_bytes([b[0], b[1]])))
    }

    fn u32_at(d: &[u8], at: usize) -> Option<u64> {
        d.get(at..at + 4)
            .map(|b| u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])))
    }

    pub const SIGNATURE: [u8; 8] = [0xD0, 0xCF, 0x11, 0xE0, 0xA1, 0xB1, 0x1A, 0xE1];

    /// The CFB header fields calamine turns into allocation sizes must fit in the file.
    pub fn header(h: &[u8], len: u64) -> Result<(), LimitError> {
        let corrupted = || compound("its compound-file header is inconsistent (corrupted?)");
        if h.get(..8) != Some(&SIGNATURE[..]) {
            // Not a compound file at all: calamine says so.
            return Ok(());
        }
        let shift = u16_at(h, 30).ok_or_else(corrupted)?;
        if shift != 9 && shift != 12 {
            return Err(corrupted());
        }
        let sector = 1u64 << shift;
        for at in [40, 44, 64, 72] {
            let count = u32_at(h, at).ok_or_else(corrupted)?;
            if count.saturating_mul(sector) > len {
                return Err(corrupted());
            }
        }
        // calamine reads its DIFAT capacity from bytes 62..66 (u32 entries): the high half of
        // the mini-FAT start and the low half of its length, 65,536 for a typical file.
        if u32_at(h, 62).ok_or_else(corrupted)? > 1 << 28 {
            return Err(corrupted());
        }
        Ok(())
    }

    pub fn check<R: Read + Seek>(mut file: R, len: u64) -> Result<(), LimitError> {
        let mut h = [0u8; 512];
        if file.read_exact(&mut h).is_err() {
            return Ok(());
        }
        if h[..8] != SIGNATURE {
            return Ok(());
        }
        header(&h, len)?;
        file.rewind().map_err(unreadable)?;
        let mut cfb = cfb::CompoundFile::open(file)
            .map_err(|e| compound(format!("its compound-file structure is broken: {e}")))?;
        let name = ["/Workbook", "/Book"]
            .into_iter()
            .find(|n| cfb.is_stream(n))
            .ok_or_else(|| compound("it has no Workbook stream: not an Excel 97-2003 workbook"))?;
        let mut stream = Vec::new();
        cfb.open_stream(name)
            .and_then(|mut s| s.read_to_end(&mut stream))
            .map_err(|e| compound(format!("its Workbook stream cannot be read: {e}")))?;
        biff(&stream)
    }

    /// The records of a BIFF stream from `at` up to EOF: (type, data).
    fn records(stream: &[u8], at: usize) -> impl Iterator<Item = (u16, &[u8])> {
        let mut rest = stream.get(at..).unwrap_or(&[]);
        std::iter::from_fn(move || {
            let typ = u16::from_le_bytes([*rest.first()?, *rest.get(1)?]);
            let len = usize::from(u16::from_le_bytes([*rest.get(2)?, *rest.get(3)?]));
            let data = rest.get(4..4 + len)?;
            rest = &rest[4 + len..];
            Some((typ, data))
        })
    }

    fn biff(stream: &[u8]) -> Result<(), LimitError> {
        let mut sheets = Vec::new();
        for (typ, data) in records(stream, 0) {
            match typ {
                0x0085 => sheets.extend(u32_at(data, 0)),
                0x000A => break,
                _ => {}
            }
        }
        let mut total: u64 = 0;
        for pos in sheets {
            let Ok(pos) = usize::try_from(pos) else {
                continue;
            };
            total = total.saturating_add(sheet(stream, pos)?);
            if total > MAX_CELLS {
                return Err(too_many_cells(total));
            }
        }
        Ok(())
    }

    /// The cells loading one sheet costs: its cell bounding box (twice: values and formulas
    /// share it at most) and what its DIMENSIONS record reserves.
    fn sheet(stream: &[u8], pos: usize) -> Result<u64, LimitError> {
        let mut bbox: Option<(u64, u64, u64, u64)> = None;
        let mut add = |row: u64, col: u64| {
            bbox = Some(match bbox {
                None => (row, row, col, col),
                Some((r0, r1, c0, c1)) => (r0.min(row), r1.max(row), c0.min(col), c1.max(col)),
            });
        };
        let mut reserved: u64 = 0;
        for (typ, d) in records(stream, pos) {
            match typ {
                0x0200 => reserved = reserved.max(dimensions(d)),
                0x0203 | 0x0204 | 0x0205 | 0x027E | 0x00FD | 0x0006 => {
                    if let (Some(r), Some(c)) = (u16_at(d, 0), u16_at(d, 2)) {
                        add(r, c);
                    }
                }
                0x00BD if d.len() >= 6 => {
                    if let (Some(r), Some(c0), Some(c1)) =
                        (u16_at(d, 0), u16_at(d, 2), u16_at(d, d.len() - 2))
                    {
                        add(r, c0);
                        add(r, c1);
                    }
                }
                0x000A => break,
                _ => {}
            }
        }
        let dense = bbox.map_or(0, |(r0, r1, c0, c1)| (r1 - r0 + 1) * (c1 - c0 + 1));
        let cost = reserved.saturating_add(dense);
        if cost > MAX_CELLS {
            return Err(too_many_cells(cost));
        }
        Ok(cost)
    }

    /// rows × columns of a DIMENSIONS record, as calamine reads it.
    fn dimensions(d: &[u8]) -> u64 {
        let (rf, rl, mut cf, cl) = match d.len() {
            10 => (u16_at(d, 0), u16_at(d, 2), u16_at(d, 4), u16_at(d, 6)),
            14 => (u32_at(d, 0), u32_at(d, 4), u16_at(d, 8), u16_at(d, 10)),
            _ => return 0,
        };
        let (Some(rf), Some(rl), Some(c), Some(cl)) = (rf, rl, cf.take(), cl) else {
            return 0;
        };
        let cf = if c > 0xFF || cl < c { 0 } else { c };
        if rl >= 1 && cl >= 1 {
            let rows = (rl - 1).saturating_sub(rf) + 1;
            let cols = (cl - 1).saturating_sub(cf) + 1;
            rows.saturating_mul(cols)
        } else {
            1
        }
    }
}

#[cfg(test)]
mod tests;
