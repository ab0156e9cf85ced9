use super::*;
use std::io::{Cursor, Write};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(name)
}

/// A BIFF record.
fn rec(typ: u16, data: &[u8]) -> Vec<u8> {
    let mut v = typ.to_le_bytes().to_vec();
    v.extend((data.len() as u16).to_le_bytes());
    v.extend(data);
    v
}

/// An .xls (compound file, Workbook stream) whose one sheet holds `sheet_records`.
fn xls(dir: &Path, sheet_records: &[Vec<u8>]) -> PathBuf {
    let bof = rec(
        0x0809,
        &[0x00, 0x06, 0x05, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    );
    let eof = rec(0x000A, &[]);
    let mut sheet_name = vec![0, 0, 0, 0, 0, 0, 1, 0, b'S'];
    let globals_len = bof.len() + rec(0x0085, &sheet_name).len() + eof.len();
    sheet_name[..4].copy_from_slice(&(globals_len as u32).to_le_bytes());
    let mut stream = bof.clone();
    stream.extend(rec(0x0085, &sheet_name));
    stream.extend(&eof);
    stream.extend(&bof);
    for r in sheet_records {
        stream.extend(r);
    }
    stream.extend(&eof);
    let mut cfb = cfb::CompoundFile::create(Cursor::new(Vec::new())).unwrap();
    cfb.create_stream("Workbook")
        .unwrap()
        .write_all(&stream)
        .unwrap();
    cfb.flush().unwrap();
    let path = dir.join("crafted.xls");
    std::fs::write(&path, cfb.into_inner().into_inner()).unwrap();
    path
}

fn number(row: u16, col: u16) -> Vec<u8> {
    let mut d = row.to_le_bytes().to_vec();
    d.extend(col.to_le_bytes());
    d.extend([0, 0]);
    d.extend(1.0f64.to_le_bytes());
    rec(0x0203, &d)
}

#[test]
fn the_templates_libreoffice_wrote_pass() {
    for f in [
        "templates/skyaero-template.xlsx",
        "tests/data/workbooks/skyaero-template.xls",
        "tests/data/workbooks/skyaero-template.ods",
    ] {
        check_workbook(&fixture(f), true).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
}

#[test]
fn an_xls_sheet_that_declares_billions_of_cells_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut dims = 0u32.to_le_bytes().to_vec();
    dims.extend(u32::MAX.to_le_bytes());
    dims.extend([0, 0, 0xFF, 0, 0, 0]);
    let path = xls(dir.path(), &[rec(0x0200, &dims), number(0, 0)]);
    let e = check_workbook(&path, false).unwrap_err();
    assert!(e.to_string().contains("cells"), "{e}");
    // The same sheet with honest dimensions passes.
    let mut dims = 0u32.to_le_bytes().to_vec();
    dims.extend(1u32.to_le_bytes());
    dims.extend([0, 0, 1, 0, 0, 0]);
    let path = xls(dir.path(), &[rec(0x0200, &dims), number(0, 0)]);
    check_workbook(&path, false).unwrap();
}

#[test]
fn xls_cells_at_far_corners_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = xls(dir.path(), &[number(0, 0), number(65535, 0xFFFF)]);
    assert!(check_workbook(&path, false).is_err());
    let path = xls(dir.path(), &[number(0, 0), number(40, 3)]);
    check_workbook(&path, false).unwrap();
}

#[test]
fn an_xls_header_claiming_more_sectors_than_the_file_has_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = xls(dir.path(), &[number(0, 0)]);
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[44..48].copy_from_slice(&u32::MAX.to_le_bytes()); // FAT sector count
    std::fs::write(&path, bytes).unwrap();
    let e = check_workbook(&path, false).unwrap_err();
    assert!(e.to_string().contains("corrupted"), "{e}");
}

/// An .ods with `content` as its content.xml.
fn ods(dir: &Path, content: &str) -> PathBuf {
    let path = dir.join("crafted.ods");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    zip.start_file("mimetype", opts).unwrap();
    zip.write_all(b"application/vnd.oasis.opendocument.spreadsheet")
        .unwrap();
    zip.start_file("content.xml", opts).unwrap();
    zip.write_all(content.as_bytes()).unwrap();
    zip.finish().unwrap();
    path
}

fn ods_table(rows: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?><office:document-content><office:body><office:spreadsheet>\
         <table:table table:name=\"Input\">{rows}</table:table>\
         </office:spreadsheet></office:body></office:document-content>"
    )
}

#[test]
fn an_ods_cell_repeated_a_billion_times_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = ods(
        dir.path(),
        &ods_table(
            "<table:table-row><table:table-cell table:number-columns-repeated=\"1000000000\" \
             office:value-type=\"float\" office:value=\"1\"/></table:table-row>",
        ),
    );
    assert!(check_workbook(&path, false).is_err());
}

#[test]
fn an_ods_row_repeated_a_million_times_is_refused_but_empty_repeats_are_free() {
    let dir = tempfile::tempdir().unwrap();
    let full = "<table:table-row table:number-rows-repeated=\"1000000\">\
        <table:table-cell table:number-columns-repeated=\"10\" office:value-type=\"float\" \
        office:value=\"1\"/></table:table-row>";
    assert!(check_workbook(&ods(dir.path(), &ods_table(full)), false).is_err());
    // What LibreOffice writes after the last used cell: empty cells and rows repeated to the
    // sheet's edge, which calamine does not expand.
    let trailing = "<table:table-row><table:table-cell office:value-type=\"float\" \
        office:value=\"1\"/><table:table-cell table:number-columns-repeated=\"16383\"/>\
        </table:table-row><table:table-row table:number-rows-repeated=\"1048575\">\
        <table:table-cell table:number-columns-repeated=\"16384\"/></table:table-row>";
    check_workbook(&ods(dir.path(), &ods_table(trailing)), false).unwrap();
}

#[test]
fn a_zip_bomb_is_refused_after_the_inflation_budget() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bomb.xlsx");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    zip.start_file(
        "xl/sharedStrings.xml",
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    let zeros = vec![b' '; 1 << 20];
    for _ in 0..(MAX_INFLATED_BYTES >> 20) + 8 {
        zip.write_all(&zeros).unwrap();
    }
    zip.finish().unwrap();
    assert!(
        std::fs::metadata(&path).unwrap().len() < 4 << 20,
        "a small file"
    );
    let e = check_workbook(&path, false).unwrap_err();
    assert!(e.to_string().contains("zip bomb"), "{e}");
}

#[test]
fn an_xlsx_with_cells_at_opposite_corners_is_refused_for_dense_loading_only() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("corners.xlsx");
    let mut wb = rust_xlsxwriter::Workbook::new();
    let ws = wb.add_worksheet();
    ws.write_number(0, 0, 1.0).unwrap();
    ws.write_number(1_048_575, 16_383, 1.0).unwrap();
    wb.save(&path).unwrap();
    assert!(check_workbook(&path, true).is_err());
    // The deck reader streams .xlsx cells sparsely: two cells cost two cells.
    check_workbook(&path, false).unwrap();
}

#[test]
fn a_file_over_the_size_limit_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.xls");
    std::fs::File::create(&path)
        .unwrap()
        .set_len(MAX_FILE_BYTES + 1)
        .unwrap();
    let e = check_workbook(&path, false).unwrap_err();
    assert!(e.to_string().contains("MiB"), "{e}");
}

#[test]
fn an_encrypted_workbook_passes_to_calamine_and_a_corrupted_one_does_not() {
    let pw = fixture("tests/data/workbooks/password-protected.xlsx");
    check_workbook(&pw, false).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = std::fs::read(&pw).unwrap();
    bytes[44..48].copy_from_slice(&u32::MAX.to_le_bytes());
    let bad = dir.path().join("bad.xlsx");
    std::fs::write(&bad, bytes).unwrap();
    assert!(check_workbook(&bad, false).is_err());
}
