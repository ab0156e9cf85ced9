//! The manual rocket's output workbook, and reading its package: one part's XML and one
//! attribute of it.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The manual deck's output workbook, written as `skyaero run` writes it (in a temporary
/// folder, kept while the first value lives), and its flight.
pub fn written() -> (tempfile::TempDir, PathBuf, skyaero::Flight) {
    let deck = skyaero::example::manual_single_stage();
    let run = deck
        .prepare()
        .unwrap()
        .fly(skyaero::Fidelity::Full)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.xlsx");
    skyaero::write_output(&path, &[], &run).unwrap();
    (dir, path, run.primary().clone())
}

/// The text of the part `name` (`xl/worksheets/sheet1.xml`) of the package at `path`.
pub fn part(path: &Path, name: &str) -> String {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut xml = String::new();
    zip.by_name(name).unwrap().read_to_string(&mut xml).unwrap();
    xml
}

/// The attribute `name` of the first `<tag …>` in `xml`.
pub fn attribute(xml: &str, tag: &str, name: &str) -> Option<String> {
    let start = xml.find(&format!("<{tag} "))?;
    let element = &xml[start..start + xml[start..].find('>')?];
    let at = element.find(&format!(" {name}=\""))? + name.len() + 3;
    Some(element[at..at + element[at..].find('"')?].to_string())
}
