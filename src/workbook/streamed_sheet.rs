//! A worksheet too long to hold in memory, streamed into a saved package.
//!
//! rust_xlsxwriter 0.79's constant-memory mode keeps its rows in a temporary file while they are
//! written but reads that whole file back into memory when it assembles the package (about
//! 1 KB per dispersion run, so peak memory grew with the study). Here the long sheet is saved by
//! rust_xlsxwriter with only its header row and its column formats, and [`splice_rows`] then
//! copies the small package part by part (compressed entries as they are, without
//! recompressing) into the output, writing that sheet's rows as they are produced. Memory stays
//! that of the small package plus one row, whatever the number of rows.

use std::io::{Read, Write};
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// Why a streamed sheet could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SpliceError {
    /// The package rust_xlsxwriter made could not be read or the output not be written.
    #[error("could not assemble the workbook package")]
    Zip(#[from] zip::result::ZipError),
    /// Writing a file failed.
    #[error("could not write the workbook")]
    Io(#[from] std::io::Error),
    /// rust_xlsxwriter rejected the small package.
    #[error("could not assemble the workbook")]
    Xlsx(#[from] rust_xlsxwriter::XlsxError),
    /// The output could not be put in place (or would overwrite an input).
    #[error(transparent)]
    Write(#[from] super::atomic::WriteError),
    /// The package has no such sheet part, or it lacks its `sheetData`.
    #[error("the workbook package has no sheet data in {0}")]
    NoSheet(String),
    /// A part to rewrite is missing or not as its edit expects.
    #[error("the workbook package's {0} is not as expected")]
    Edit(String),
    /// The rows could not be produced (their source failed).
    #[error("{0}")]
    Rows(String),
}

/// Writes the `<row>` elements of a streamed sheet (0-based rows and columns, as
/// rust_xlsxwriter counts them).
pub struct RowWriter<'a> {
    out: &'a mut dyn Write,
    styles: Vec<(u16, u16, u32)>,
    row: Option<u32>,
    rows: u32,
}

impl RowWriter<'_> {
    /// Start row `row` (closing the previous one); rows must come in increasing order.
    pub fn row(&mut self, row: u32) -> std::io::Result<()> {
        self.end_row()?;
        write!(self.out, "<row r=\"{}\">", row + 1)?;
        self.row = Some(row);
        self.rows += 1;
        Ok(())
    }

    fn end_row(&mut self) -> std::io::Result<()> {
        if self.row.take().is_some() {
            self.out.write_all(b"</row>")?;
        }
        Ok(())
    }

    fn cell_ref(&self, col: u16) -> String {
        format!(
            "{}{}",
            crate::layout::column_name(col),
            self.row.unwrap_or(0) + 1
        )
    }

    /// The style of column `col` as the saved sheet's `<cols>` gives it (its number format),
    /// so a streamed cell looks as rust_xlsxwriter would have written it.
    fn style(&self, col: u16) -> Option<u32> {
        let c = col + 1;
        self.styles
            .iter()
            .find(|&&(min, max, _)| (min..=max).contains(&c))
            .map(|&(_, _, s)| s)
    }

    /// A number in the current row, in its column's format; a non-finite value leaves the cell
    /// blank (the xlsx format has no NaN).
    pub fn number(&mut self, col: u16, value: f64) -> std::io::Result<()> {
        if !value.is_finite() {
            return Ok(());
        }
        let r = self.cell_ref(col);
        match self.style(col) {
            Some(s) => write!(self.out, "<c r=\"{r}\" s=\"{s}\"><v>{value}</v></c>"),
            None => write!(self.out, "<c r=\"{r}\"><v>{value}</v></c>"),
        }
    }

    /// A text cell in the current row (an inline string, so no shared-string table grows).
    pub fn text(&mut self, col: u16, text: &str) -> std::io::Result<()> {
        let r = self.cell_ref(col);
        write!(
            self.out,
            "<c r=\"{r}\" t=\"inlineStr\"><is><t xml:space=\"preserve\">{}</t></is></c>",
            escape(text)
        )
    }
}

/// Text as XML character data: markup escaped, characters XML 1.0 forbids dropped.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\t' | '\n' | '\r' => out.push(ch),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

/// The `(min, max, style)` of every styled `<col>` of a sheet's XML, 1-based columns.
fn column_styles(sheet: &str) -> Vec<(u16, u16, u32)> {
    let Ok(doc) = roxmltree::Document::parse(sheet) else {
        return Vec::new();
    };
    doc.descendants()
        .filter(|n| n.has_tag_name("col"))
        .filter_map(|n| {
            Some((
                n.attribute("min")?.parse().ok()?,
                n.attribute("max")?.parse().ok()?,
                n.attribute("style")?.parse().ok()?,
            ))
        })
        .collect()
}

/// A small part of the package rewritten on its way into the output: e.g. a chart whose
/// series cover the streamed rows, saved by rust_xlsxwriter over one row because it would
/// otherwise build a cache entry for every row of the range (memory growing with the rows).
pub struct PartEdit<'a> {
    /// The part, e.g. `xl/charts/chart1.xml`.
    pub part: &'a str,
    /// Its new text from its old, or `None` when the old is not as expected.
    pub edit: &'a dyn Fn(&str) -> Option<String>,
}

/// Copy the saved `package` into `dest`, with `write_rows` adding its rows to the end of the
/// sheet `part` (e.g. `xl/worksheets/sheet2.xml`) after the rows already there, the sheet's
/// dimension set to `dimension` (e.g. `A1:U20001`), and every part of `edits` rewritten (each
/// must be in the package). `size_bound` is an upper bound of the rows' XML in bytes. Returns
/// how many rows `write_rows` wrote.
pub fn splice_rows<E: std::fmt::Display>(
    package: &[u8],
    part: &str,
    dimension: &str,
    size_bound: u64,
    edits: &[PartEdit],
    dest: &Path,
    write_rows: impl FnOnce(&mut RowWriter) -> Result<(), E>,
) -> Result<u32, SpliceError> {
    let mut zip = ZipArchive::new(std::io::Cursor::new(package))?;
    if let Some(missing) = edits.iter().find(|e| zip.index_for_name(e.part).is_none()) {
        return Err(SpliceError::Edit(missing.part.into()));
    }
    let mut sheet = String::new();
    zip.by_name(part)?.read_to_string(&mut sheet)?;
    let end = sheet
        .find("</sheetData>")
        .ok_or_else(|| SpliceError::NoSheet(part.into()))?;
    let (head, tail) = sheet.split_at(end);
    let head = set_dimension(head, dimension);
    let file = std::fs::File::create(dest)?;
    let mut out = ZipWriter::new(std::io::BufWriter::new(file));
    let mut written = 0;
    let mut write_rows = Some(write_rows);
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i)?;
        if let Some(e) = edits.iter().find(|e| e.part == entry.name()) {
            drop(entry);
            let mut old = String::new();
            zip.by_index(i)?.read_to_string(&mut old)?;
            let new = (e.edit)(&old).ok_or_else(|| SpliceError::Edit(e.part.into()))?;
            let options =
                SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
            out.start_file(e.part, options)?;
            out.write_all(new.as_bytes())?;
            continue;
        }
        if entry.name() != part {
            out.raw_copy_file(entry)?;
            continue;
        }
        let Some(write_rows) = write_rows.take() else {
            // A package with the part twice: keep the first.
            continue;
        };
        drop(entry);
        // ZIP64 only when the sheet may pass 4 GiB: LibreOffice refuses a workbook whose
        // small parts carry ZIP64 fields. If a sheet outgrows the bound anyway, zip reports
        // an error rather than writing a broken file.
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .large_file(size_bound >= u64::from(u32::MAX))
            .compression_level(Some(STREAMED_SHEET_LEVEL));
        out.start_file(part, options)?;
        out.write_all(head.as_bytes())?;
        let styles = column_styles(&sheet);
        written = pipelined(&mut out, |chunks| {
            let mut rows = RowWriter {
                out: chunks,
                styles,
                row: None,
                rows: 0,
            };
            write_rows(&mut rows).map_err(|e| SpliceError::Rows(e.to_string()))?;
            rows.end_row()?;
            Ok(rows.rows)
        })?;
        out.write_all(tail.as_bytes())?;
    }
    let mut file = out.finish()?;
    file.flush()?;
    file.get_ref().sync_all()?;
    Ok(written)
}

/// Run `produce` with a writer whose bytes reach `out` on another thread, a chunk at a time, so
/// that producing the rows (reading the runs file, formatting the XML) and compressing them
/// (`out` is the zip entry) go on at once on two cores. `PIPELINE_CHUNKS` buffers of
/// `PIPELINE_CHUNK_BYTES` go round between the threads, the consumer handing each back once
/// written: memory is fixed and nothing is allocated per chunk.
fn pipelined<T>(
    out: &mut (dyn Write + Send),
    produce: impl FnOnce(&mut dyn Write) -> Result<T, SpliceError>,
) -> Result<T, SpliceError> {
    use std::sync::mpsc::sync_channel;
    let (full, full_rx) = sync_channel::<Vec<u8>>(PIPELINE_CHUNKS);
    let (empty, empty_rx) = sync_channel::<Vec<u8>>(PIPELINE_CHUNKS);
    for _ in 1..PIPELINE_CHUNKS {
        // Cannot fail: the receiver is alive and the channel has room.
        let _ = empty.send(Vec::with_capacity(PIPELINE_CHUNK_BYTES));
    }
    std::thread::scope(|scope| {
        let consumer = scope.spawn(move || -> std::io::Result<()> {
            for mut chunk in full_rx {
                out.write_all(&chunk)?;
                chunk.clear();
                // The producer may have finished and gone: then the buffer is simply dropped.
                let _ = empty.send(chunk);
            }
            Ok(())
        });
        let mut chunks = ChunkSender {
            buffer: Vec::with_capacity(PIPELINE_CHUNK_BYTES),
            full: Some(full),
            empty: empty_rx,
        };
        let produced = produce(&mut chunks).and_then(|t| {
            chunks.flush()?;
            Ok(t)
        });
        // Hang up, so the consumer ends once it has written what it was sent.
        chunks.full = None;
        let consumed = consumer
            .join()
            .unwrap_or_else(|_| Err(std::io::Error::other("the compressing thread panicked")));
        // A failed write on the consumer's side shows to the producer as a hung-up channel:
        // report the write's own error.
        consumed?;
        produced
    })
}

/// Bytes per chunk handed to the compressing thread.
const PIPELINE_CHUNK_BYTES: usize = 1 << 18;
/// Chunk buffers going round between the threads.
const PIPELINE_CHUNKS: usize = 3;

/// The producer's end of [`pipelined`]: fills a buffer, sends it, takes back an empty one.
struct ChunkSender {
    buffer: Vec<u8>,
    full: Option<std::sync::mpsc::SyncSender<Vec<u8>>>,
    empty: std::sync::mpsc::Receiver<Vec<u8>>,
}

impl Write for ChunkSender {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.buffer.extend_from_slice(bytes);
        if self.buffer.len() >= PIPELINE_CHUNK_BYTES {
            self.flush()?;
        }
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if self.buffer.is_empty() {
            return Ok(());
        }
        let stopped = || std::io::Error::other("the compressing thread stopped");
        let next = self.empty.recv().map_err(|_| stopped())?;
        let chunk = std::mem::replace(&mut self.buffer, next);
        self.full
            .as_ref()
            .and_then(|s| s.send(chunk).ok())
            .ok_or_else(stopped)
    }
}

/// The deflate level of the streamed sheet. The study's serial tail is mostly this sheet's
/// compression: for 20,000 runs level 3 took 0.63 s against level 6's 1.0–1.2 s (the default)
/// for a workbook 4 % larger (5.8 MB against 5.5 MB); level 1 saved little more and was 50 %
/// larger.
const STREAMED_SHEET_LEVEL: i64 = 3;

/// `head` with its `<dimension ref="..."/>` (if any) set to `dimension`.
fn set_dimension(head: &str, dimension: &str) -> String {
    let Some(start) = head.find("<dimension ") else {
        return head.to_string();
    };
    let Some(len) = head[start..].find("/>") else {
        return head.to_string();
    };
    format!(
        "{}<dimension ref=\"{dimension}\"/>{}",
        &head[..start],
        &head[start + len + 2..]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_control_characters_dropped() {
        assert_eq!(escape("a<b & \"c\"\n\u{1}d"), "a&lt;b &amp; \"c\"\nd");
    }

    #[test]
    fn the_dimension_is_replaced() {
        let h = r#"<worksheet><dimension ref="A1:C1"/><sheetViews/><sheetData><row r="1"/>"#;
        assert_eq!(
            set_dimension(h, "A1:C9"),
            r#"<worksheet><dimension ref="A1:C9"/><sheetViews/><sheetData><row r="1"/>"#
        );
    }

    #[test]
    fn column_styles_come_from_cols() {
        let s = r#"<worksheet xmlns="x"><cols><col min="1" max="2" width="9"/><col min="3" max="7" width="18" style="4"/></cols><sheetData/></worksheet>"#;
        assert_eq!(column_styles(s), vec![(3, 7, 4)]);
    }
}
